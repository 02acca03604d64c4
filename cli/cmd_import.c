/* cmd_import.c - `ptsim import fastsim DB.csv --id N -o VEHICLE.yaml`: a row of FASTSim's vehicle
 * database as a native vehicle file with a fastsim: section. No physics here (src/io/fastsim_import.c). */
#include "cli.h"
#include "commands.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *const pt_names[] = {"none", "conv", "hev", "phev", "bev"};

/* -o PATH: a regular file (or a new name) is written as an output set of one file, through an
 * exclusive temporary renamed into place; an existing FIFO or device is opened and written,
 * never replaced; a directory is refused, and so is the database itself (the set protects the
 * command's inputs). */
static int write_vehicle_file(const char *output, const pt_strbuf *sb)
{
    struct stat st;
    if (stat(output, &st) == 0 && S_ISDIR(st.st_mode))
        return cli_usage_error("import fastsim: -o: '%s' is a directory (expected a file name)", output);
    if (stat(output, &st) == 0 && !S_ISREG(st.st_mode)) {
        pt_diag diag;
        pt_diag_clear(&diag);
        if (pt_io_write_device(output, sb->data ? sb->data : "", sb->len, &diag) != PT_OK) {
            cli_report(&diag);
            return CLI_RUN_FAILED;
        }
        return CLI_OK;
    }
    char dir[PT_DIAG_FILE_MAX];
    const char *slash = strrchr(output, '/');
    const char *base = slash ? slash + 1 : output;
    if (!*base) return cli_usage_error("import fastsim: -o needs a file name (got '%s')", output);
    if (slash) {
        size_t n = (size_t)(slash - output);
        if (n >= sizeof dir) return cli_usage_error("import fastsim: -o: path too long");
        memcpy(dir, output, n);
        dir[n] = '\0';
        if (!n) snprintf(dir, sizeof dir, "/");
    } else {
        snprintf(dir, sizeof dir, ".");
    }
    int rc = cli_write_output(dir, base, sb);
    return rc ? rc : cli_outputs_commit();
}

static int import_fastsim(int argc, char **argv)
{
    static const cli_command_info info = {
        "import fastsim", "DB.csv (--id N [-o VEHICLE.yaml] | --list) [--json]",
        "Convert one row of FASTSim's vehicle database (FASTSim_py_veh_db.csv, fastsim-1 camelCase or\n"
        "fastsim-2 snake_case header) into a ptsim vehicle file: the native keys where they map (mass,\n"
        "drag, frontal area, rolling resistance, wheel radius and inertia, ...), a fastsim: section with\n"
        "every FASTSim parameter of the 1-s model, and synthesized native parts (engine curve, gears,\n"
        "motor torque, battery voltage) so that the file passes 'ptsim check'.",
        "The test mass is FASTSim's: vehOverrideKg when given, else its component roll-up.\n"
        "Every powertrain (Conv, HEV, PHEV, BEV, fuel cell) imports and runs with the fastsim model.\n"
        "Without -o the file is printed on stdout. --list prints the rows.\n"
        "Example: ptsim import fastsim data/vehicles/fastsim/FASTSim_py_veh_db.csv --id 1 -o corolla.yaml",
        1, 1};
    int id = -1, id_given = 0, list = 0;
    const char *output = NULL;
    cli_option opts[] = {
        {"--id", OPT_INT, &id, "N", "the row's Selection number", &id_given},
        {"-o", OPT_STRING, &output, "FILE", "write the vehicle file here (atomically; - for stdout)", NULL},
        {"--output", OPT_STRING, &output, "FILE", "same as -o", NULL},
        {"--list", OPT_FLAG, &list, NULL, "list the vehicles of the database", NULL},
    };
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, opts, (int)(sizeof opts / sizeof opts[0]), CLI_NO_OUT | CLI_NO_SET, &c);
    if (rc) return rc;
    if (!list && !id_given) return cli_usage_error("import fastsim: --id N is required (or --list)");
    cli_note_output(output); /* -o names the output, not an input to protect */
    if (output && strcmp(output, "-") == 0) {
        if (c.json) return cli_usage_error("import fastsim: -o - (the file on stdout) and --json cannot be combined");
        output = NULL; /* stdout, as without -o */
    }
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_fastsim_db *db = NULL;
    if (pt_io_fastsim_db_load(c.positional[0], &db, &diag) != PT_OK) {
        return cli_fail(&diag, CLI_BAD_INPUT);
    }
    if (list) {
        cJSON *arr = c.json ? cJSON_CreateArray() : NULL;
        for (int r = 0; r < pt_fastsim_db_count(db); r++) {
            pt_vehicle_def d;
            pt_fastsim_import_info inf;
            pt_diag_clear(&diag);
            pt_status st = pt_io_fastsim_db_vehicle(db, r, &d, &inf, &diag);
            const char *pt = st == PT_OK ? pt_names[d.fastsim.powertrain] : "error";
            if (arr) {
                cJSON *o = cJSON_CreateObject();
                cJSON_AddNumberToObject(o, "id", pt_fastsim_db_id(db, r));
                cJSON_AddStringToObject(o, "name", pt_fastsim_db_name(db, r));
                cJSON_AddStringToObject(o, "powertrain", pt);
                if (st == PT_OK) {
                    cli_json_number(o, "mass_kg", inf.mass_kg);
                    cJSON_AddBoolToObject(o, "simulated", inf.simulated);
                }
                cJSON_AddItemToArray(arr, o);
            } else {
                printf("%4d  %-5s %s%s\n", pt_fastsim_db_id(db, r), pt, cli_esc(pt_fastsim_db_name(db, r)),
                       st == PT_OK && !inf.simulated ? "  (not yet simulated)" : "");
            }
        }
        pt_fastsim_db_destroy(db);
        if (arr) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddItemToObject(o, "vehicles", arr);
            return cli_print_json(o);
        }
        return CLI_OK;
    }
    int row = pt_fastsim_db_find(db, id);
    if (row < 0) {
        int n = pt_fastsim_db_count(db);
        fprintf(stderr, "ptsim: %s: --id: no vehicle with Selection %d (got %d, expected %d to %d)\n", cli_esc(c.positional[0]), id,
                id, n ? pt_fastsim_db_id(db, 0) : 0, n ? pt_fastsim_db_id(db, n - 1) : 0);
        pt_fastsim_db_destroy(db);
        return CLI_BAD_INPUT;
    }
    pt_vehicle_def d;
    pt_fastsim_import_info inf;
    if (pt_io_fastsim_db_vehicle(db, row, &d, &inf, &diag) != PT_OK) {
        rc = cli_fail(&diag, CLI_BAD_INPUT);
        pt_fastsim_db_destroy(db);
        return rc;
    }
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_io_fastsim_vehicle_yaml(&d, &inf, c.positional[0], &sb);
    pt_fastsim_db_destroy(db);
    if (sb.failed) {
        pt_strbuf_free(&sb);
        fprintf(stderr, "ptsim: out of memory\n");
        return CLI_RUN_FAILED;
    }
    if (output) {
        rc = write_vehicle_file(output, &sb);
    } else if (!c.json) {
        fputs(sb.data ? sb.data : "", stdout);
    }
    pt_strbuf_free(&sb);
    if (rc) return rc;
    if (!inf.simulated) fprintf(stderr, "ptsim: note: %s: %s\n", cli_esc(d.name), inf.note);
    if (c.json) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "id", inf.id);
        cJSON_AddStringToObject(o, "name", d.name);
        cJSON_AddStringToObject(o, "powertrain", pt_names[d.fastsim.powertrain]);
        cli_json_number(o, "mass_kg", inf.mass_kg);
        cJSON_AddStringToObject(o, "mass_source", inf.mass_from_override ? "vehOverrideKg" : "component roll-up");
        cJSON_AddBoolToObject(o, "simulated", inf.simulated);
        if (!inf.simulated) cJSON_AddStringToObject(o, "note", inf.note);
        if (output) cJSON_AddStringToObject(o, "file", output);
        return cli_print_json(o);
    }
    if (output) printf("wrote %s: %s (%s, %.1f kg)\n", cli_esc(output), cli_esc(d.name), pt_names[d.fastsim.powertrain], inf.mass_kg);
    return CLI_OK;
}

int cmd_import(int argc, char **argv)
{
    if (argc < 1 || strcmp(argv[0], "--help") == 0 || strcmp(argv[0], "-h") == 0) {
        FILE *f = argc < 1 ? stderr : stdout;
        fprintf(f, "usage: ptsim import fastsim DB.csv --id N [-o VEHICLE.yaml] [--json]\n"
                   "       ptsim import fastsim DB.csv --list [--json]\n\n"
                   "Import vehicles from other tools. 'ptsim import fastsim --help' describes the FASTSim import.\n");
        return argc < 1 ? CLI_BAD_INPUT : CLI_OK;
    }
    if (strcmp(argv[0], "fastsim") == 0) return import_fastsim(argc - 1, argv + 1);
    return cli_usage_error("import: unknown format '%s' (fastsim)", argv[0]);
}
