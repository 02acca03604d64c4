/* cmd_report.c - `ptsim report VEHICLE.yaml [--cycles LIST] [--compare OTHER.yaml] --out DIR`: one
 * self-contained HTML page (DIR/index.html) of what check, perf and run say of a vehicle, or of
 * two side by side.
 *
 * The analyses are the commands themselves: each runs in this process with its outputs captured
 * (cli_capture, cli/common.c): the result object its --json prints and the figures its --out
 * draws, as SVG text. So the page's numbers are those commands' JSON objects and its figures
 * their plots, by construction; nothing is computed here. A performance analysis or a cycle run
 * that refuses the vehicle (perf does not drive hybrids yet) becomes a notice in its section; a
 * vehicle file or cycle that cannot be read fails the report (one line, exit 2, no page). The
 * page (src/io/report_html.c) goes through the command's output set: a temporary in DIR renamed
 * into place, so a failed report leaves no index.html behind.
 */
#include "cli.h"
#include "commands.h"
#include "pt/pt_report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REPORT_MAX_CYCLES 8
#define REPORT_MAX_VEHICLES 2
#define REPORT_NONE "\xe2\x80\x94" /* an em dash: no value */

typedef struct vehicle_result {
    const char *path;
    cli_capture check, perf, run[REPORT_MAX_CYCLES];
    int perf_rc, run_rc[REPORT_MAX_CYCLES];
    char header[160]; /* the column heading */
} vehicle_result;

typedef struct report {
    vehicle_result v[REPORT_MAX_VEHICLES];
    int n_vehicles;
    const char *cycles[REPORT_MAX_CYCLES];
    int n_cycles;
    int n_figures;
} report;

/* ---- the analyses: commands run with their outputs captured ---------------------------- */

/* The argument strings of the captured commands: cli_parse keeps pointers to them as the
 * process's inputs (cli_note_input), so they live as long as the process. */
static char arg_store[16384];
static size_t arg_used;

typedef struct sub_args {
    char *argv[2 * CLI_MAX_SETS + 16];
    int argc;
} sub_args;

static int arg_add(sub_args *a, const char *s)
{
    size_t n = strlen(s) + 1;
    if (a->argc + 2 > (int)(sizeof a->argv / sizeof a->argv[0]) || arg_used + n > sizeof arg_store) return -1;
    memcpy(arg_store + arg_used, s, n);
    a->argv[a->argc++] = arg_store + arg_used;
    a->argv[a->argc] = NULL;
    arg_used += n;
    return 0;
}

/* Runs cmd on the vehicle (with --json, --out dir when given, and --set from c when sets) into
 * cap; extra holds further arguments (NULL-terminated, may be NULL). Returns its exit code. */
static int analyse(int (*cmd)(int, char **), const char *vehicle, const char *const *extra, const char *dir,
                   const cli_common *c, int sets, int quiet, cli_capture *cap)
{
    sub_args a = {{NULL}, 0};
    int bad = arg_add(&a, vehicle);
    for (int k = 0; extra && extra[k]; k++) bad |= arg_add(&a, extra[k]);
    bad |= arg_add(&a, "--json");
    if (dir) bad |= arg_add(&a, "--out") | arg_add(&a, dir);
    for (int k = 0; sets && k < c->n_sets; k++) bad |= arg_add(&a, "--set") | arg_add(&a, c->sets[k]);
    if (bad) return cli_usage_error("report: the arguments are too long");
    cli_capture_begin(cap, quiet);
    int rc = cmd(a.argc, a.argv);
    cli_capture_end();
    if (rc == CLI_HELP_SHOWN) rc = CLI_OK;
    return rc;
}

/* A refusal the page shows (1), or a failure of the report (0: reported here). */
static int refusal_shown(const cli_capture *cap, int rc)
{
    if (rc == CLI_OK) return 1;
    if (cap->out_of_memory || !cap->message[0]) {
        fprintf(stderr, "%s\n", cap->message[0] ? cap->message : "ptsim: report: an analysis failed");
        return 0;
    }
    return 1;
}

static void free_report(report *r)
{
    for (int i = 0; i < r->n_vehicles; i++) {
        cli_capture_free(&r->v[i].check);
        cli_capture_free(&r->v[i].perf);
        for (int k = 0; k < r->n_cycles; k++) cli_capture_free(&r->v[i].run[k]);
    }
}

/* check, perf and each cycle run of vehicle i; returns 0 or the report's exit code */
static int analyse_vehicle(report *r, int i, const cli_common *c)
{
    vehicle_result *v = &r->v[i];
    /* check: not quiet, its messages (a bad file, warnings) are the report's own */
    int rc = analyse(cmd_check, v->path, NULL, NULL, c, i == 0, 0, &v->check);
    if (rc) return rc;
    if (!v->check.result) return cli_out_of_memory();
    v->perf_rc = analyse(cmd_perf, v->path, NULL, c->out_dir, c, i == 0, 1, &v->perf);
    if (!refusal_shown(&v->perf, v->perf_rc)) return v->perf_rc ? v->perf_rc : CLI_RUN_FAILED;
    for (int k = 0; k < r->n_cycles; k++) {
        const char *extra[3] = {"--cycle", r->cycles[k], NULL};
        v->run_rc[k] = analyse(cmd_run, v->path, extra, c->out_dir, c, i == 0, 1, &v->run[k]);
        /* a cycle that cannot be read is bad input to the report; a run that fails is shown */
        if (v->run_rc[k] == CLI_BAD_INPUT || !refusal_shown(&v->run[k], v->run_rc[k])) {
            if (v->run_rc[k] == CLI_BAD_INPUT) fprintf(stderr, "%s\n", v->run[k].message);
            return v->run_rc[k] ? v->run_rc[k] : CLI_RUN_FAILED;
        }
    }
    return CLI_OK;
}

/* ---- the page ------------------------------------------------------------------------- */

static double json_number(const cJSON *item)
{
    if (cJSON_IsRaw(item) && item->valuestring) return strtod(item->valuestring, NULL);
    if (cJSON_IsNumber(item)) return item->valuedouble;
    return (double)NAN;
}

/* the text of item: a number with decimals (times scale, when not 0), a string, numbers of an
 * array joined; REPORT_NONE for null, an empty array or a missing item */
static void cell_text(const cJSON *item, int decimals, double scale, char *buf, size_t cap)
{
    if (cJSON_IsString(item)) {
        snprintf(buf, cap, "%s", item->valuestring);
        return;
    }
    if (cJSON_IsArray(item) && item->child) {
        size_t used = 0;
        buf[0] = '\0';
        for (const cJSON *e = item->child; e && used + 1 < cap; e = e->next) {
            double x = json_number(e);
            int n = isfinite(x) ? snprintf(buf + used, cap - used, "%s%.*f", used ? ", " : "", decimals, x)
                                : snprintf(buf + used, cap - used, "%s%s", used ? ", " : "", REPORT_NONE);
            if (n < 0) break;
            used += (size_t)n;
        }
        return;
    }
    double x = json_number(item);
    if (!isfinite(x)) snprintf(buf, cap, "%s", REPORT_NONE);
    else snprintf(buf, cap, "%.*f", decimals, scale != 0.0 ? x * scale : x);
}

/* one row of the vehicle or performance table: label, then each vehicle's item key of what */
typedef struct row_spec {
    const char *label, *key;
    int decimals;
    double scale;
} row_spec;

static void table_rows(pt_strbuf *sb, const report *r, const char *what, const row_spec *rows, int n_rows)
{
    for (int j = 0; j < n_rows; j++) {
        pt_report_cell cells[1 + REPORT_MAX_VEHICLES];
        char text[REPORT_MAX_VEHICLES][512], key[REPORT_MAX_VEHICLES][128];
        cells[0] = (pt_report_cell){rows[j].label, NULL, 0.0, 1};
        for (int i = 0; i < r->n_vehicles; i++) {
            const cli_capture *cap = strcmp(what, "check") == 0 ? &r->v[i].check : &r->v[i].perf;
            if (!cap->result) { /* the analysis did not run: the section's notice says why */
                cells[1 + i] = (pt_report_cell){"not computed", NULL, 0.0, 0};
                continue;
            }
            cell_text(cJSON_GetObjectItemCaseSensitive(cap->result, rows[j].key), rows[j].decimals, rows[j].scale,
                      text[i], sizeof text[i]);
            snprintf(key[i], sizeof key[i], "%d/%s/%s", i, what, rows[j].key);
            cells[1 + i] = (pt_report_cell){text[i], key[i], rows[j].scale, 0};
        }
        pt_report_table_row(sb, cells, 1 + r->n_vehicles);
    }
}

static void vehicle_headers(const report *r, const char *first, const char *headers[1 + REPORT_MAX_VEHICLES])
{
    headers[0] = first;
    for (int i = 0; i < r->n_vehicles; i++) headers[1 + i] = r->v[i].header;
}

/* the figures name of each vehicle's capture side by side (name NULL: the run's map, the
 * engine's BSFC map or else the motor's efficiency map) */
static int figure_row(pt_strbuf *sb, report *r, cli_capture *const caps[REPORT_MAX_VEHICLES], const char *name,
                      const char *caption)
{
    pt_report_grid_begin(sb, r->n_vehicles);
    for (int i = 0; i < r->n_vehicles; i++) {
        const char *own = name;
        if (!own) own = cli_capture_figure(caps[i], "run_bsfc_map") ? "run_bsfc_map" : "run_motor_map";
        const pt_strbuf *svg = cli_capture_figure(caps[i], own);
        char text[400];
        if (!svg) {
            snprintf(text, sizeof text, "%s: no figure (%s)", r->v[i].header,
                     caps[i]->result ? "not drawn for this vehicle" : "the analysis did not run");
            pt_report_figure_missing(sb, text);
            continue;
        }
        if (!name)
            caption = strcmp(own, "run_bsfc_map") == 0 ? "engine operating points on the BSFC map"
                                                       : "motor operating points on the efficiency map";
        snprintf(text, sizeof text, "%s: %s", r->v[i].header, caption);
        pt_diag diag;
        pt_diag_clear(&diag);
        if (pt_report_figure(sb, r->n_figures++, svg->data, svg->len, text, &diag) != PT_OK) return cli_fail(&diag, CLI_RUN_FAILED);
    }
    pt_report_grid_end(sb);
    return CLI_OK;
}

/* 1 when some vehicle has the figure name in the run of cycle k */
static int any_run_figure(const report *r, int k, const char *name)
{
    for (int i = 0; i < r->n_vehicles; i++)
        if (cli_capture_figure(&r->v[i].run[k], name)) return 1;
    return 0;
}

static const row_spec vehicle_rows[] = {
    {"name", "name", 0, 0.0},
    {"architecture", "architecture", 0, 0.0},
    {"mass [kg]", "mass_kg", 0, 0.0},
    {"road load A [N]", "road_load_a_n", 1, 0.0},
    {"road load B [N/(m/s)]", "road_load_b_n_per_mps", 4, 0.0},
    {"road load C, drag [N/(m/s)\xc2\xb2]", "road_load_c_n_per_mps2", 4, 0.0},
    {"rolling radius [m]", "rolling_radius_m", 3, 0.0},
    {"engine peak power [kW]", "engine_peak_power_w", 1, 1e-3},
    {"engine peak torque [N m]", "engine_peak_torque_nm", 1, 0.0},
    {"engine best BSFC [g/kWh]", "engine_min_bsfc_g_per_kwh", 1, 0.0},
    {"motor power [kW]", "motor_max_power_w", 1, 1e-3},
    {"battery capacity [A h]", "battery_capacity_ah", 2, 0.0},
    {"transmission", "transmission_type", 0, 0.0},
    {"gear ratios", "gear_ratios", 3, 0.0},
    {"final drive ratio", "final_drive_ratio", 3, 0.0},
};

static const row_spec perf_rows[] = {
    {"0-100 km/h [s]", "t_0_100_kmh_s", 2, 0.0},
    {"0-400 m [s]", "t_0_400_m_s", 2, 0.0},
    {"80-120 km/h [s]", "t_80_120_kmh_s", 2, 0.0},
    {"top speed [km/h]", "v_max_kmh", 1, 0.0},
    {"top speed in gear", "v_max_gear", 0, 0.0},
    {"top speed limited by", "v_max_limited_by", 0, 0.0},
    {"gradeability [%]", "gradeability_pct", 1, 0.0},
    {"gradeability limited by", "gradeability_limited_by", 0, 0.0},
    {"start-ability [%]", "startability_pct", 1, 0.0},
};

/* the cycle table's columns after cycle and vehicle: run --json key, decimals, scale */
static const row_spec cycle_cols[] = {
    {"distance [km]", "distance_km", 2, 0.0},
    {"fuel [L/100 km]", "fuel_l_per_100km", 3, 0.0},
    {"battery energy [kWh/100 km]", "battery_kwh_per_km", 2, 100.0},
    {"CO2 [g/km]", "co2_g_per_km", 1, 0.0},
    {"largest trace miss [m/s]", "trace_miss_max_mps", 3, 0.0},
    {"trace-miss samples", "trace_miss_steps", 0, 0.0},
    {"SOC start", "soc_start", 3, 0.0},
    {"SOC end", "soc_end", 3, 0.0},
};

#define N_OF(a) ((int)(sizeof(a) / sizeof((a)[0])))

static void cycle_table(pt_strbuf *sb, const report *r)
{
    const char *headers[2 + N_OF(cycle_cols)] = {"cycle", "vehicle"};
    for (int j = 0; j < N_OF(cycle_cols); j++) headers[2 + j] = cycle_cols[j].label;
    pt_report_table_begin(sb, "Cycle results (ptsim run, backward method, default shifting)", headers, 2 + N_OF(cycle_cols));
    for (int k = 0; k < r->n_cycles; k++)
        for (int i = 0; i < r->n_vehicles; i++) {
            pt_report_cell cells[2 + N_OF(cycle_cols)];
            char text[N_OF(cycle_cols)][64], key[N_OF(cycle_cols)][96];
            cells[0] = (pt_report_cell){r->cycles[k], NULL, 0.0, 1};
            cells[1] = (pt_report_cell){r->v[i].header, NULL, 0.0, 0};
            const cJSON *o = r->v[i].run[k].result;
            for (int j = 0; j < N_OF(cycle_cols); j++) {
                if (!o) {
                    cells[2 + j] = (pt_report_cell){j == 0 ? "run failed" : "", NULL, 0.0, 0};
                    continue;
                }
                cell_text(cJSON_GetObjectItemCaseSensitive(o, cycle_cols[j].key), cycle_cols[j].decimals,
                          cycle_cols[j].scale, text[j], sizeof text[j]);
                snprintf(key[j], sizeof key[j], "%d/runs/%d/%s", i, k, cycle_cols[j].key);
                cells[2 + j] = (pt_report_cell){text[j], key[j], cycle_cols[j].scale, 0};
            }
            pt_report_table_row(sb, cells, 2 + N_OF(cycle_cols));
        }
    pt_report_table_end(sb);
}

/* notices: each refused analysis with the message it gave */
static void notices(pt_strbuf *sb, const report *r, int perf, cJSON *notes)
{
    for (int i = 0; i < r->n_vehicles; i++)
        for (int k = perf ? -1 : 0; k < (perf ? 0 : r->n_cycles); k++) {
            const cli_capture *cap = k < 0 ? &r->v[i].perf : &r->v[i].run[k];
            int rc = k < 0 ? r->v[i].perf_rc : r->v[i].run_rc[k];
            if (rc == CLI_OK) continue;
            char text[2400];
            snprintf(text, sizeof text, "%s: %s%s not computed: %s", r->v[i].header, k < 0 ? "performance" : "run over ",
                     k < 0 ? "" : r->cycles[k], cap->message);
            pt_report_paragraph(sb, text, 1);
            if (notes) cJSON_AddItemToArray(notes, cJSON_CreateString(text));
        }
}

static int build_page(pt_strbuf *sb, report *r, cJSON *notes)
{
    static const char *const ids[] = {"vehicle", "performance", "cycles", "energy", "maps", "traces"};
    static const char *const titles[] = {"Vehicle", "Performance", "Cycles", "Energy breakdown", "Operating points",
                                         "Speed traces"};
    char title[400], sub[1200];
    if (r->n_vehicles == 2) snprintf(title, sizeof title, "ptsim report: %s vs %s", r->v[0].header, r->v[1].header);
    else snprintf(title, sizeof title, "ptsim report: %s", r->v[0].header);
    size_t used = (size_t)snprintf(sub, sizeof sub, "ptsim %s; vehicle file%s ", PTSIM_VERSION, r->n_vehicles > 1 ? "s" : "");
    for (int i = 0; i < r->n_vehicles && used < sizeof sub; i++)
        used += (size_t)snprintf(sub + used, sizeof sub - used, "%s%s", i ? ", " : "", r->v[i].path);
    if (used < sizeof sub) snprintf(sub + used, sizeof sub - used, "; %d cycle%s", r->n_cycles, r->n_cycles > 1 ? "s" : "");
    pt_report_begin(sb, title, sub, ids, titles, N_OF(ids));
    const char *headers[1 + REPORT_MAX_VEHICLES];
    cli_capture *caps[REPORT_MAX_VEHICLES];

    pt_report_section(sb, ids[0], titles[0]);
    vehicle_headers(r, "", headers);
    pt_report_table_begin(sb, "What ptsim check reports", headers, 1 + r->n_vehicles);
    table_rows(sb, r, "check", vehicle_rows, N_OF(vehicle_rows));
    pt_report_table_end(sb);

    pt_report_section(sb, ids[1], titles[1]);
    notices(sb, r, 1, notes);
    pt_report_table_begin(sb, "Full-throttle acceleration, top speed, gradeability (ptsim perf)", headers, 1 + r->n_vehicles);
    table_rows(sb, r, "perf", perf_rows, N_OF(perf_rows));
    pt_report_table_end(sb);
    for (int i = 0; i < r->n_vehicles; i++) caps[i] = &r->v[i].perf;
    int rc = figure_row(sb, r, caps, "traction_diagram", "traction diagram");
    if (!rc) rc = figure_row(sb, r, caps, "perf_speed", "speed over time at full throttle");
    if (!rc) rc = figure_row(sb, r, caps, "gradeability", "gradeability in each gear");

    pt_report_section(sb, ids[2], titles[2]);
    notices(sb, r, 0, notes);
    cycle_table(sb, r);
    /* one heading per cycle, the vehicles side by side below it */
    static const char *const run_figs[3][2] = {{"run_energy", "energy breakdown"},
                                               {NULL, NULL}, /* figure_row: the engine's or the motor's map */
                                               {"run_speed", "target and achieved speed"}};
    for (int s = 0; s < 3 && !rc; s++) {
        pt_report_section(sb, ids[3 + s], titles[3 + s]);
        for (int k = 0; k < r->n_cycles && !rc; k++) {
            pt_report_heading(sb, r->cycles[k]);
            for (int i = 0; i < r->n_vehicles; i++) caps[i] = &r->v[i].run[k];
            rc = figure_row(sb, r, caps, run_figs[s][0], run_figs[s][1]);
            if (!rc && s == 2 && any_run_figure(r, k, "run_battery"))
                rc = figure_row(sb, r, caps, "run_battery", "battery state of charge and power");
        }
    }
    return rc;
}

/* the page's data block: each vehicle's check, perf and run objects (moved out of the captures) */
static char *page_data(report *r)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddNumberToObject(root, "ptsim_report", 1);
    cJSON *cy = cJSON_AddArrayToObject(root, "cycles");
    for (int k = 0; k < r->n_cycles; k++) cJSON_AddItemToArray(cy, cJSON_CreateString(r->cycles[k]));
    cJSON *vs = cJSON_AddArrayToObject(root, "vehicles");
    for (int i = 0; i < r->n_vehicles; i++) {
        vehicle_result *v = &r->v[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "file", v->path);
        cJSON_AddItemToObject(o, "check", v->check.result ? v->check.result : cJSON_CreateNull());
        v->check.result = NULL;
        cJSON_AddItemToObject(o, "perf", v->perf.result ? v->perf.result : cJSON_CreateNull());
        v->perf.result = NULL;
        if (v->perf_rc) cJSON_AddStringToObject(o, "perf_error", v->perf.message);
        else cJSON_AddNullToObject(o, "perf_error");
        cJSON *runs = cJSON_AddArrayToObject(o, "runs"), *errs = cJSON_AddArrayToObject(o, "run_errors");
        for (int k = 0; k < r->n_cycles; k++) {
            cJSON_AddItemToArray(runs, v->run[k].result ? v->run[k].result : cJSON_CreateNull());
            v->run[k].result = NULL;
            cJSON_AddItemToArray(errs, v->run_rc[k] ? cJSON_CreateString(v->run[k].message) : cJSON_CreateNull());
        }
        cJSON_AddItemToArray(vs, o);
    }
    char *text = cJSON_PrintUnformatted(root);
    cJSON_Delete(root);
    return text;
}

static int parse_cycles(char *list, report *r)
{
    for (char *p = list, *next; p; p = next) {
        next = strchr(p, ',');
        if (next) *next++ = '\0';
        if (!*p) return cli_usage_error("report: --cycles: an empty name in the list (expected NAME,NAME,...)");
        if (r->n_cycles == REPORT_MAX_CYCLES)
            return cli_usage_error("report: --cycles: too many cycles (at most %d)", REPORT_MAX_CYCLES);
        r->cycles[r->n_cycles++] = p;
    }
    return CLI_OK;
}

int cmd_report(int argc, char **argv)
{
    static const cli_command_info info = {
        "report", "VEHICLE.yaml --out DIR [--cycles NAME,NAME,...] [--compare OTHER.yaml]",
        "Write DIR/index.html: one self-contained page with the vehicle, its performance, its cycle results, "
        "energy breakdowns, operating points on the maps and speed traces.",
        "The page holds everything inline (SVG figures, its style sheet); it loads nothing from elsewhere and\n"
        "prints with a section per page. Its numbers are those of ptsim check, ptsim perf and ptsim run --cycle\n"
        "(backward method, default shifting), also embedded as JSON in <script id=\"ptsim-data\">.\n"
        "--compare puts a second vehicle beside the first; --set changes the first vehicle only.\n"
        "An analysis that refuses the vehicle (perf does not drive hybrids yet) is a notice in its section.\n"
        "See docs/report.md.",
        1, 1};
    const char *cycles = "udds,hwfet,wltc3b", *compare = NULL;
    cli_option opts[] = {
        {"--cycles", OPT_STRING, &cycles, "LIST", "comma-separated cycles: built-in names or CSV files (default udds,hwfet,wltc3b)", NULL},
        {"--compare", OPT_STRING, &compare, "OTHER.yaml", "a second vehicle, side by side with the first", NULL},
    };
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, N_OF(opts), &c);
    if (rc) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    if (!c.out_dir) return cli_usage_error("report: --out DIR is required (the page is written as DIR/index.html)");
    report *r = pt_calloc(1, sizeof *r);
    char *cycle_list = pt_malloc(strlen(cycles) + 1);
    if (!r || !cycle_list) {
        pt_free(r);
        pt_free(cycle_list);
        return cli_out_of_memory();
    }
    memcpy(cycle_list, cycles, strlen(cycles) + 1);
    rc = parse_cycles(cycle_list, r);
    r->v[0].path = c.positional[0];
    r->v[1].path = compare;
    for (int i = 0; !rc && i < (compare ? 2 : 1); i++) {
        r->n_vehicles = i + 1;
        rc = analyse_vehicle(r, i, &c);
    }
    for (int i = 0; !rc && i < r->n_vehicles; i++) {
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(r->v[i].check.result, "name");
        const char *s = cJSON_IsString(name) ? name->valuestring : r->v[i].path;
        int same = i == 1 && strcmp(s, r->v[0].header) == 0;
        snprintf(r->v[i].header, sizeof r->v[i].header, "%s%s", s, same ? " (compared)" : "");
    }
    pt_strbuf page;
    pt_strbuf_init(&page);
    cJSON *out = NULL, *notes = NULL;
    if (!rc) {
        out = cJSON_CreateObject();
        notes = cJSON_CreateArray();
        rc = build_page(&page, r, notes);
    }
    char *data = rc ? NULL : page_data(r);
    if (!rc && !data) rc = cli_out_of_memory();
    if (!rc) {
        pt_report_end(&page, data);
        rc = cli_write_output(c.out_dir, "index.html", &page);
    }
    if (!rc) {
        char path[4200];
        snprintf(path, sizeof path, "%s/index.html", c.out_dir);
        cJSON_AddStringToObject(out, "path", path);
        cJSON *cy = cJSON_AddArrayToObject(out, "cycles");
        for (int k = 0; k < r->n_cycles; k++) cJSON_AddItemToArray(cy, cJSON_CreateString(r->cycles[k]));
        cJSON *vs = cJSON_AddArrayToObject(out, "vehicles");
        for (int i = 0; i < r->n_vehicles; i++) cJSON_AddItemToArray(vs, cJSON_CreateString(r->v[i].header));
        cJSON_AddNumberToObject(out, "figures", r->n_figures);
        cJSON_AddNumberToObject(out, "bytes", (double)page.len);
        cJSON_AddItemToObject(out, "notes", notes);
        notes = NULL;
        int json = c.json;
        int n_figs = r->n_figures;
        size_t bytes = page.len;
        rc = cli_emit_json(out, &c); /* printed with --json; summary.json beside the page */
        out = NULL;
        if (!rc && !json) rc = cli_outputs_commit();
        if (!rc && !json) printf("wrote %s (%d figures, %.0f kB)\n", cli_esc(path), n_figs, (double)bytes / 1024.0);
        for (int i = 0; !rc && !json && i < r->n_vehicles; i++) {
            if (r->v[i].perf_rc) printf("note: %s: performance not computed: %s\n", cli_esc(r->v[i].header), r->v[i].perf.message);
            for (int k = 0; k < r->n_cycles; k++)
                if (r->v[i].run_rc[k])
                    printf("note: %s: run over %s not computed: %s\n", cli_esc(r->v[i].header), cli_esc(r->cycles[k]),
                           r->v[i].run[k].message);
        }
    }
    cJSON_Delete(out);
    cJSON_Delete(notes);
    cJSON_free(data);
    pt_strbuf_free(&page);
    free_report(r);
    pt_free(r);
    pt_free(cycle_list);
    return rc;
}
