/* cmd_fastsim.c - `ptsim fastsim run|batch`: FASTSim's 1-s model on one vehicle file, or on every
 * vehicle of a FASTSim database over udds, hwfet and us06 with worker threads.
 *
 * The batch builds every model first (immutable, shared), then workers take (vehicle, cycle)
 * pairs from an atomic counter; each run keeps its state on the worker's stack. No physics here.
 */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "commands.h"
#include "run_fastsim.h"

#include "pt/pt_fastsim.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BATCH_CYCLES 3
#define MAX_JOBS 64

static const char *const batch_cycle_names[BATCH_CYCLES] = {"udds", "hwfet", "us06"};

static int fastsim_run(int argc, char **argv)
{
    static const cli_command_info info = {
        "fastsim run", "VEHICLE.yaml --cycle NAME|FILE.csv [--label] [--json] [--out DIR] [--set KEY.PATH=VALUE]...",
        "Run FASTSim's 1-s model (the vehicle's fastsim: section) over a cycle: fuel (mpgge) or battery\n"
        "energy (kWh/mi), trace misses, the energy audit; --label adds FASTSim's label procedure.",
        "The same as 'ptsim run VEHICLE.yaml --model fastsim'. Every FASTSim powertrain: conventional,\n"
        "HEV (charge-balanced as FASTSim does), PHEV (from max_soc), BEV and fuel cell. See docs/fastsim.md.",
        1, 1};
    const char *cycle = NULL;
    int label = 0;
    cli_option opts[] = {
        {"--cycle", OPT_STRING, &cycle, "NAME|FILE.csv", "driving cycle: a built-in name or a CSV file", NULL},
        {"--label", OPT_FLAG, &label, NULL, "add the label fuel economy (udds + hwfet, EPA adjustment, 55/45)", NULL},
    };
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, (int)(sizeof opts / sizeof opts[0]), &c);
    if (rc) return rc;
    if (!cycle) return cli_usage_error("fastsim run: --cycle is required (a built-in name such as udds, or a CSV file)");
    return cli_run_fastsim(c.positional[0], cycle, &c, label);
}

typedef struct batch_item {
    int model;          /* index into models */
    int cycle;
    pt_fastsim_result res;
    pt_status st;
} batch_item;

typedef struct batch_ctx {
    pt_fastsim *const *models;
    pt_series *const *cycles;
    batch_item *items;
    int n_items;
    atomic_int next;
} batch_ctx;

static void *batch_worker(void *arg)
{
    batch_ctx *b = arg;
    for (;;) {
        int k = atomic_fetch_add(&b->next, 1);
        if (k >= b->n_items) break;
        batch_item *it = &b->items[k];
        it->st = pt_fastsim_run(b->models[it->model], b->cycles[it->cycle], (double)NAN, NULL, NULL, &it->res);
    }
    return NULL;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *pt_name(pt_fastsim_powertrain pt)
{
    static const char *const names[] = {"none", "conv", "hev", "phev", "bev"};
    return pt >= PT_FASTSIM_CONV && pt <= PT_FASTSIM_BEV ? names[pt] : "none";
}

static int fastsim_batch(int argc, char **argv)
{
    static const cli_command_info info = {
        "fastsim batch", "DB.csv [--jobs N] [--json] [--out DIR]",
        "Fleet run: every vehicle of a FASTSim database (conventional, HEV, PHEV, BEV, fuel cell) over\n"
        "udds, hwfet and us06 with FASTSim's 1-s model, on N worker threads (default 2).",
        "A row that cannot be read is listed as skipped, with its error. --out DIR writes\n"
        "fastsim_batch.csv. wall_s is the time of the runs alone (models built and cycles loaded before).\n"
        "A vehicle that burns no fuel on a cycle (BEV, a PHEV on the battery) shows kWh/mi there.",
        1, 1};
    int jobs = 2;
    cli_option opts[] = {{"--jobs", OPT_INT, &jobs, "N", "worker threads (1 to 64; default 2)", NULL}};
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, opts, 1, CLI_NO_SET, &c);
    if (rc) return rc;
    if (jobs < 1 || jobs > MAX_JOBS) return cli_usage_error("fastsim batch: --jobs: out of range (got %d, expected 1 to 64)", jobs);
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_fastsim_db *db = NULL;
    if (pt_io_fastsim_db_load(c.positional[0], &db, &diag) != PT_OK) {
        return cli_fail(&diag, CLI_BAD_INPUT);
    }
    int nrows = pt_fastsim_db_count(db);
    pt_series *cycles[BATCH_CYCLES] = {NULL, NULL, NULL};
    for (int k = 0; k < BATCH_CYCLES; k++)
        if (pt_io_cycle_load(batch_cycle_names[k], &cycles[k], &diag) != PT_OK) {
            cli_report(&diag);
            for (int j = 0; j < k; j++) pt_series_destroy(cycles[j]);
            pt_fastsim_db_destroy(db);
            return CLI_RUN_FAILED;
        }
    pt_fastsim **models = pt_calloc((size_t)nrows, sizeof *models);
    int *model_row = pt_calloc((size_t)nrows, sizeof *model_row);
    char (*why)[200] = pt_calloc((size_t)nrows, sizeof *why);
    batch_item *items = pt_calloc((size_t)nrows * BATCH_CYCLES, sizeof *items);
    if (!models || !model_row || !why || !items) {
        rc = cli_out_of_memory();
        goto done;
    }
    int nmodels = 0;
    for (int r = 0; r < nrows; r++) {
        pt_vehicle_def d;
        pt_fastsim_import_info inf;
        pt_diag_clear(&diag);
        if (pt_io_fastsim_db_vehicle(db, r, &d, &inf, &diag) != PT_OK) {
            if (diag.status == PT_ERR_NO_MEMORY) break; /* not a reason to skip a vehicle */
            pt_io_format_diag(&diag, why[r], sizeof why[r]);
            continue;
        }
        if (!inf.simulated) {
            snprintf(why[r], sizeof why[r], "skipped: %s", inf.note);
            continue;
        }
        pt_fastsim_body body;
        pt_fastsim_body_from_vehicle(&d, &body);
        if (pt_fastsim_create(&d.fastsim, &body, &models[nmodels], &diag) != PT_OK) {
            if (diag.status == PT_ERR_NO_MEMORY) break;
            pt_io_format_diag(&diag, why[r], sizeof why[r]);
            continue;
        }
        model_row[nmodels++] = r;
    }
    if (diag.status == PT_ERR_NO_MEMORY) {
        rc = cli_fail(&diag, CLI_RUN_FAILED);
        goto done;
    }
    int n_items = nmodels * BATCH_CYCLES;
    for (int k = 0; k < n_items; k++) {
        items[k].model = k / BATCH_CYCLES;
        items[k].cycle = k % BATCH_CYCLES;
    }
    batch_ctx ctx;
    ctx.models = models;
    ctx.cycles = cycles;
    ctx.items = items;
    ctx.n_items = n_items;
    atomic_init(&ctx.next, 0);
    pthread_t th[MAX_JOBS];
    int started = 0;
    double t0 = now_s();
    for (int j = 1; j < jobs; j++) {
        if (pthread_create(&th[started], NULL, batch_worker, &ctx) != 0) break;
        started++;
    }
    batch_worker(&ctx);
    for (int j = 0; j < started; j++) pthread_join(th[j], NULL);
    double wall = now_s() - t0;

    int failed = 0;
    for (int k = 0; k < n_items; k++)
        if (items[k].st != PT_OK) failed++;
    if (c.out_dir) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "id,name,powertrain,cycle,distance_mi,mpgge,battery_kwh_per_mi,trace_miss,trace_miss_max_mps\n");
        for (int k = 0; k < n_items; k++) {
            const batch_item *it = &items[k];
            int r = model_row[it->model];
            char name[160];
            snprintf(name, sizeof name, "%s", pt_fastsim_db_name(db, r));
            for (char *p = name; *p; p++)
                if (*p == ',' || *p == '"') *p = ' ';
            pt_strbuf_printf(&sb, "%d,%s,%s,%s,%.9g,%.9g,%.9g,%d,%.6g\n", pt_fastsim_db_id(db, r), name,
                             pt_name(it->res.powertrain), batch_cycle_names[it->cycle],
                             it->res.distance_mi, it->res.mpgge, it->res.battery_kwh_per_mi, it->res.trace_miss,
                             it->res.trace_miss_max_mps);
        }
        rc = cli_write_output(c.out_dir, "fastsim_batch.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc) goto done;
    }
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "database", c.positional[0]);
        cli_json_number(o, "jobs", jobs);
        cli_json_number(o, "vehicles", nrows);
        cli_json_number(o, "simulated", nmodels);
        cli_json_number(o, "runs", n_items);
        cli_json_number(o, "failed_runs", failed);
        cli_json_number(o, "wall_s", wall);
        cJSON *arr = cJSON_CreateArray();
        for (int k = 0; k < n_items; k++) {
            const batch_item *it = &items[k];
            int r = model_row[it->model];
            cJSON *e = cJSON_CreateObject();
            cJSON_AddNumberToObject(e, "id", pt_fastsim_db_id(db, r));
            cJSON_AddStringToObject(e, "name", pt_fastsim_db_name(db, r));
            cJSON_AddStringToObject(e, "powertrain", pt_name(it->res.powertrain));
            cJSON_AddStringToObject(e, "cycle", batch_cycle_names[it->cycle]);
            cli_json_number(e, "distance_mi", it->res.distance_mi);
            cli_json_number(e, "mpgge", it->res.mpgge);
            cli_json_number(e, "battery_kwh_per_mi", it->res.battery_kwh_per_mi);
            cJSON_AddBoolToObject(e, "trace_miss", it->res.trace_miss);
            cli_json_number(e, "trace_miss_max_mps", it->res.trace_miss_max_mps);
            cJSON_AddItemToArray(arr, e);
        }
        cJSON_AddItemToObject(o, "results", arr);
        cJSON *sk = cJSON_CreateArray();
        for (int r = 0; r < nrows; r++)
            if (why[r][0]) {
                cJSON *e = cJSON_CreateObject();
                cJSON_AddNumberToObject(e, "id", pt_fastsim_db_id(db, r));
                cJSON_AddStringToObject(e, "name", pt_fastsim_db_name(db, r));
                cJSON_AddStringToObject(e, "reason", why[r]);
                cJSON_AddItemToArray(sk, e);
            }
        cJSON_AddItemToObject(o, "skipped", sk);
        rc = cli_emit_json(o, &c);
    }
    if (!c.json && rc == CLI_OK) {
        printf("%4s  %-4s %-42s %12s %12s %12s\n", "id", "type", "name", "udds", "hwfet", "us06");
        for (int mdl = 0; mdl < nmodels; mdl++) {
            int r = model_row[mdl];
            printf("%4d  %-4s %-42.42s", pt_fastsim_db_id(db, r), pt_name(items[mdl * BATCH_CYCLES].res.powertrain),
                   cli_esc(pt_fastsim_db_name(db, r)));
            for (int k = 0; k < BATCH_CYCLES; k++) {
                const pt_fastsim_result *res = &items[mdl * BATCH_CYCLES + k].res;
                int bev = res->mpgge == 0.0 && res->powertrain != PT_FASTSIM_CONV;
                char cellv[40];
                snprintf(cellv, sizeof cellv, "%.4g%s%s", bev ? res->battery_kwh_per_mi : res->mpgge, bev ? " kWh/mi" : " mpg",
                         res->trace_miss ? "*" : "");
                printf(" %12s", cellv);
            }
            printf("\n");
        }
        for (int r = 0; r < nrows; r++)
            if (why[r][0]) printf("%4d  %-4s %-42.42s %s\n", pt_fastsim_db_id(db, r), "-", cli_esc(pt_fastsim_db_name(db, r)), why[r]);
        printf("%d runs (%d vehicles x %d cycles) on %d threads in %.3f ms; * = trace miss\n", n_items, nmodels, BATCH_CYCLES,
               jobs, wall * 1e3);
    }
    if (rc == CLI_OK && failed) rc = CLI_RUN_FAILED;
done:
    for (int k = 0; models && k < nrows; k++) pt_fastsim_destroy(models[k]);
    pt_free(models);
    pt_free(model_row);
    pt_free(why);
    pt_free(items);
    for (int k = 0; k < BATCH_CYCLES; k++) pt_series_destroy(cycles[k]);
    pt_fastsim_db_destroy(db);
    return rc;
}

int cmd_fastsim(int argc, char **argv)
{
    if (argc < 1 || strcmp(argv[0], "--help") == 0 || strcmp(argv[0], "-h") == 0) {
        FILE *f = argc < 1 ? stderr : stdout;
        fprintf(f, "usage: ptsim fastsim run VEHICLE.yaml --cycle NAME|FILE.csv [--label] [--json] [--out DIR]\n"
                   "       ptsim fastsim batch DB.csv [--jobs N] [--json] [--out DIR]\n\n"
                   "FASTSim's 1-s model: one vehicle file, or a whole FASTSim database over udds, hwfet, us06.\n"
                   "'ptsim fastsim run --help' and 'ptsim fastsim batch --help' describe each.\n");
        return argc < 1 ? CLI_BAD_INPUT : CLI_OK;
    }
    if (strcmp(argv[0], "run") == 0) return fastsim_run(argc - 1, argv + 1);
    if (strcmp(argv[0], "batch") == 0) return fastsim_batch(argc - 1, argv + 1);
    return cli_usage_error("fastsim: unknown subcommand '%s' (run, batch)", argv[0]);
}
