/* test_alloc_fail.c - allocation-failure injection (SQLite's fault-injection idea).
 *
 * A counting allocator installed with pt_set_allocator fails the k-th allocation. For every
 * create function of the public API, every parser fed from a memory buffer, and the library
 * sequence that each ptsim command runs, the sequence is repeated for k = 1, 2, ... until it
 * completes without reaching the k-th allocation. Each failing run must
 *  - return PT_ERR_NO_MEMORY, with the diagnostic (when one is given) saying so;
 *  - free everything it allocated (the allocator counts live blocks; ASan checks the rest);
 *  - not crash.
 * Two modes: "once" fails only the k-th allocation (the later ones succeed, so a failure that
 * is swallowed shows up as a wrong status), "from" fails the k-th and every later one (so a
 * cleanup path that itself allocates is caught).
 *
 * Third-party libraries (libyaml, libcsv, SUNDIALS, NLopt) allocate with the C library
 * directly; their failures cannot be injected here. The sequences are kept small (short
 * cycles, few samples) because each is run once per allocation it makes.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pt/pt.h"
#include "pt/pt_shift.h"
#include "pt/pt_bondgraph_io.h"
#include "pt/pt_dp.h"
#include "pt/pt_dp_io.h"
#include "pt/pt_driveline.h"
#include "pt/pt_sweep.h"

/* ---- the counting allocator ---------------------------------------------------------- */

typedef struct fault_state {
    long calls;    /* allocation requests so far */
    long fail_at;  /* the request that fails (1-based); 0 = none */
    int from;      /* 1: fail_at and every later request fail */
    long failed;   /* requests refused */
    long live;     /* blocks allocated and not yet freed */
} fault_state;

static fault_state F;

static int refuse(void)
{
    F.calls++;
    if (F.fail_at > 0 && (F.calls == F.fail_at || (F.from && F.calls > F.fail_at))) {
        F.failed++;
        return 1;
    }
    return 0;
}

static void *f_malloc(size_t n, void *ctx)
{
    (void)ctx;
    if (refuse()) return NULL;
    void *p = malloc(n);
    if (p) F.live++;
    return p;
}

static void *f_calloc(size_t count, size_t n, void *ctx)
{
    (void)ctx;
    if (refuse()) return NULL;
    void *p = calloc(count, n);
    if (p) F.live++;
    return p;
}

static void *f_realloc(void *p, size_t n, void *ctx)
{
    (void)ctx;
    if (refuse()) return NULL;
    void *q = realloc(p, n);
    if (q && !p) F.live++;
    return q;
}

static void f_free(void *p, void *ctx)
{
    (void)ctx;
    if (p) F.live--;
    free(p);
}

static const pt_allocator fault_allocator = {f_malloc, f_calloc, f_realloc, f_free, NULL};

/* ---- the sweep ------------------------------------------------------------------------ */

typedef pt_status (*sequence_fn)(pt_diag *diag);

/* One run of seq with allocation fail_at refused (0: none); returns its status. */
static pt_status run_once(sequence_fn seq, long fail_at, int from, pt_diag *diag)
{
    pt_diag_clear(diag);
    F = (fault_state){0, fail_at, from, 0, 0};
    assert_int_equal(pt_set_allocator(&fault_allocator), PT_OK);
    pt_status st = seq(diag);
    assert_int_equal(pt_set_allocator(NULL), PT_OK);
    return st;
}

/* Runs seq once clean (n allocations), then with allocation k failing for k = 1 .. n. A
 * failing run must return PT_ERR_NO_MEMORY, except in "once" mode when the callee asked again
 * and recovered: libcsv answers a refused buffer growth by asking for half as much, so such a
 * run succeeds with more requests than the clean one. A failure that is swallowed succeeds with
 * no extra request (and in "from" mode, where the retry fails too, cannot succeed at all). */
static long sweep_mode(const char *name, sequence_fn seq, int from)
{
    pt_diag diag;
    pt_status st = run_once(seq, 0, from, &diag);
    long n = F.calls;
    if (st != PT_OK) fail_msg("%s: no allocation failed, but %s", name, pt_status_name(st));
    if (F.live != 0) fail_msg("%s: %ld blocks leaked by the clean run", name, F.live);
    const char *mode = from ? "from" : "once";
    for (long k = 1; k <= n; k++) {
        st = run_once(seq, k, from, &diag);
        if (F.live != 0) fail_msg("%s: allocation %ld failed (%s): %ld blocks leaked", name, k, mode, F.live);
        if (F.failed == 0) fail_msg("%s: allocation %ld was never asked for (the sequence is not deterministic)", name, k);
        if (st == PT_OK && !from && F.calls > n) continue; /* recovered by asking again */
        if (st != PT_ERR_NO_MEMORY)
            fail_msg("%s: allocation %ld failed (%s), but the status is %s (field '%s')", name, k, mode,
                     pt_status_name(st), diag.field);
        /* the command line turns the diagnostic into its message and exit code */
        if (diag.status != PT_ERR_NO_MEMORY)
            fail_msg("%s: allocation %ld failed, but the diagnostic says %s", name, k, pt_status_name(diag.status));
    }
    return n;
}

static void sweep(const char *name, sequence_fn seq)
{
    long n = sweep_mode(name, seq, 0);
    sweep_mode(name, seq, 1);
    if (n < 1) fail_msg("%s: the sequence allocates nothing, so the test checks nothing", name);
    print_message("%-24s %5ld allocations, each failed in turn\n", name, n);
}

/* ---- inputs, read before any allocation is counted ------------------------------------ */

static char *gasoline_yaml, *db_csv;
static size_t gasoline_size, db_size;

/* a 30 s trace with a grade column: idle, accelerate, cruise, brake */
static const char short_cycle_csv[] =
    "# name: alloc test\n# source: hand-made\ntime_s,speed_kmh,grade_pct\n"
    "0,0,0\n2,0,0\n4,8,0\n6,16,0.5\n8,24,1\n10,32,1\n12,38,1\n14,42,0.5\n16,45,0\n18,46,0\n20,46,0\n"
    "22,40,0\n24,30,0\n26,18,0\n28,6,0\n30,0,0\n";

/* The header and the rows Selection 1 (conventional) and 17 (battery-electric) of the FASTSim
 * database: a batch of two vehicles. */
static char *two_vehicle_db(size_t *size)
{
    char *out = malloc(db_size + 1);
    assert_non_null(out);
    size_t n = 0;
    const char *p = db_csv, *end = db_csv + db_size;
    int line = 0;
    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        size_t len = nl ? (size_t)(nl - p) + 1 : (size_t)(end - p);
        if (line == 0 || strncmp(p, "1,", 2) == 0 || strncmp(p, "17,", 3) == 0) {
            memcpy(out + n, p, len);
            n += len;
        }
        line++;
        p += len;
    }
    out[n] = '\0';
    *size = n;
    return out;
}

static char *db2;
static size_t db2_size;
static pt_vehicle_doc *gasoline_doc; /* its def feeds pt_model_create */
static pt_strbuf corolla_yaml;       /* Selection 1 imported, for the FASTSim run */
static pt_model *gasoline_model;     /* for the sequences that start from a model */
static pt_vehicle_doc *corolla_doc;  /* corolla_yaml loaded: its fastsim def */
static char plot_dir[64];            /* a temporary directory for the plots */

static int setup(void **state)
{
    (void)state;
    assert_int_equal(pt_io_read_file(pt_test_path("data/vehicles/compact_gasoline.yaml"), PT_IO_MAX_YAML_BYTES,
                                     &gasoline_yaml, &gasoline_size, NULL),
                     PT_OK);
    assert_int_equal(pt_io_read_file(pt_test_path("data/vehicles/fastsim/FASTSim_py_veh_db.csv"), PT_IO_MAX_TEXT_BYTES,
                                     &db_csv, &db_size, NULL),
                     PT_OK);
    db2 = two_vehicle_db(&db2_size);
    assert_int_equal(pt_io_vehicle_parse(gasoline_yaml, gasoline_size, "compact_gasoline.yaml", pt_test_path("data/vehicles"),
                                         NULL, &gasoline_doc, NULL),
                     PT_OK);
    pt_fastsim_db *db = NULL;
    assert_int_equal(pt_io_fastsim_db_parse(db2, db2_size, "db.csv", &db, NULL), PT_OK);
    pt_vehicle_def d;
    pt_fastsim_import_info inf;
    assert_int_equal(pt_io_fastsim_db_vehicle(db, pt_fastsim_db_find(db, 1), &d, &inf, NULL), PT_OK);
    pt_strbuf_init(&corolla_yaml);
    assert_int_equal(pt_io_fastsim_vehicle_yaml(&d, &inf, "db.csv", &corolla_yaml), PT_OK);
    pt_fastsim_db_destroy(db);
    assert_int_equal(pt_io_vehicle_parse(corolla_yaml.data, corolla_yaml.len, "corolla.yaml", NULL, NULL, &corolla_doc, NULL),
                     PT_OK);
    assert_int_equal(pt_vehicle_doc_model(gasoline_doc, &gasoline_model, NULL), PT_OK);
    snprintf(plot_dir, sizeof plot_dir, "/tmp/pt_alloc_plot.XXXXXX");
    assert_non_null(mkdtemp(plot_dir));
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    pt_free(gasoline_yaml);
    pt_free(db_csv);
    free(db2);
    pt_model_destroy(gasoline_model);
    pt_vehicle_doc_destroy(corolla_doc);
    pt_vehicle_doc_destroy(gasoline_doc);
    pt_strbuf_free(&corolla_yaml);
    char path[128];
    snprintf(path, sizeof path, "%s/alloc.svg", plot_dir);
    remove(path);
    snprintf(path, sizeof path, "%s/alloc.png", plot_dir);
    remove(path);
    rmdir(plot_dir);
    return 0;
}

/* ---- create functions and parsers ----------------------------------------------------- */

static pt_status seq_table1d(pt_diag *diag)
{
    const double x[] = {0, 1, 2}, y[] = {1, 3, 2};
    pt_table1d *t = NULL;
    pt_status st = pt_table1d_create(3, x, y, PT_OOR_CLAMP, &t, diag);
    pt_table1d_destroy(t);
    return st;
}

static pt_status seq_table2d(pt_diag *diag)
{
    const double x[] = {0, 1}, y[] = {0, 1, 2}, z[] = {1, 2, 3, 4, 5, 6};
    pt_table2d *t = NULL;
    pt_status st = pt_table2d_create(2, x, 3, y, z, PT_OOR_CLAMP, &t, diag);
    pt_table2d_destroy(t);
    return st;
}

static pt_status seq_series(pt_diag *diag)
{
    const double t[] = {0, 1, 2}, v[] = {0, 1, 0}, g[] = {0, 0.01, 0};
    pt_series *s = NULL;
    pt_status st = pt_series_create(3, t, v, g, &s, diag);
    pt_series_destroy(s);
    return st;
}

static int decay_rhs(double t, const double *y, double *dy, void *user)
{
    (void)t;
    (void)user;
    dy[0] = -y[0];
    return 0;
}

static int decay_event(double t, const double *y, double *g, void *user)
{
    (void)t;
    (void)user;
    g[0] = y[0] - 0.5;
    return 0;
}

static pt_status seq_ode(pt_diag *diag)
{
    const double y0[] = {1.0};
    pt_ode_opts o = pt_ode_opts_default();
    pt_ode *ode = NULL;
    pt_status st = pt_ode_create(1, 0.0, y0, decay_rhs, 1, decay_event, NULL, &o, &ode, diag);
    pt_ode_destroy(ode);
    return st;
}

static pt_status seq_grid_from_rows(pt_diag *diag)
{
    const double x[] = {0, 0, 1, 1, 2, 2}, y[] = {0, 1, 0, 1, 0, 1}, z[] = {1, 2, 3, 4, 5, 6};
    pt_table2d *t = NULL;
    pt_status st = pt_grid_from_rows(6, x, y, z, PT_OOR_CLAMP, &t, diag);
    pt_table2d_destroy(t);
    return st;
}

static pt_status seq_csv_parse(pt_diag *diag)
{
    pt_csv *c = NULL;
    pt_status st = pt_csv_parse(short_cycle_csv, sizeof short_cycle_csv - 1, "cycle.csv", &c, diag);
    pt_csv_destroy(c);
    return st;
}

static pt_status seq_cycle_parse(pt_diag *diag)
{
    pt_series *s = NULL;
    pt_status st = pt_io_cycle_parse(short_cycle_csv, sizeof short_cycle_csv - 1, "cycle.csv", &s, diag);
    pt_series_destroy(s);
    return st;
}

static pt_status seq_vehicle_parse(pt_diag *diag)
{
    static const char *const sets[] = {"vehicle.mass_kg=1300", "transmission.gear_ratios=[3.5, 2.0, 1.3, 1.0, 0.8]"};
    pt_vehicle_load_opts o = {sets, 2, 0};
    pt_vehicle_doc *doc = NULL;
    pt_status st = pt_io_vehicle_parse(gasoline_yaml, gasoline_size, "compact_gasoline.yaml",
                                       pt_test_path("data/vehicles"), &o, &doc, diag);
    pt_vehicle_doc_destroy(doc);
    return st;
}

/* ptsim mechanics, the reader: signals of several types, a number as an input (a constant
 * signal), connections, initial values, default outputs */
static const char mech_yaml[] = "signals:\n"
                                "  s: {type: step, height: 2, start_s: 0.5}\n"
                                "  t: {type: table, points: [[0, 0], [1, 2]]}\n"
                                "  f: {type: table, file: ece15.csv}\n"
                                "  p: {type: product, terms: [s, t]}\n"
                                "elements:\n"
                                "  src: {type: torque_source, input: p}\n"
                                "  J1: {type: inertia, inertia_kgm2: 1}\n"
                                "  c: {type: clutch, mu_table: [[0, 0.3], [5, 0.2]], fn_max_n: 10, input: 0.5}\n"
                                "  J2: {type: inertia, inertia_kgm2: 2}\n"
                                "connections:\n"
                                "  - [src.flange, J1.flange_a]\n"
                                "  - [J1.flange_b, c.flange_a]\n"
                                "  - [c.flange_b, J2.flange_a]\n"
                                "initial: {J1.w: 3, c.w_rel: -3}\n";

static pt_status seq_mech_parse(pt_diag *diag)
{
    pt_mech_doc *doc = NULL;
    /* a table file: a cycle has the two numeric columns (time_s, speed) */
    pt_status st = pt_io_mech_parse(mech_yaml, sizeof mech_yaml - 1, "mech.yaml", pt_test_path("data/cycles"), &doc, diag);
    pt_mech_doc_destroy(doc);
    return st;
}

/* the mechanics engine: the model of the reader's file created and simulated over 1 s (events at
 * the step, the clutch sliding and locking) */
static pt_status seq_mech_run(pt_diag *diag)
{
    pt_mech_doc *doc = NULL;
    pt_mech_model *m = NULL;
    pt_status st = pt_io_mech_parse(mech_yaml, sizeof mech_yaml - 1, "mech.yaml", pt_test_path("data/cycles"), &doc, diag);
    if (st == PT_OK) st = pt_mech_doc_model(doc, &m, diag);
    if (st == PT_OK) {
        pt_mech_sim_opts o = pt_mech_doc_sim_opts(doc);
        o.t_end_s = 1.0, o.dt_out_s = 0.1;
        st = pt_mech_simulate(m, &o, pt_mech_doc_outputs(doc), pt_mech_doc_output_count(doc), NULL, NULL, NULL, NULL,
                              NULL, diag);
    }
    pt_mech_model_destroy(m);
    pt_mech_doc_destroy(doc);
    return st;
}

/* ptsim clutch engage: the launch network of the gasoline car built, compiled and simulated
 * over 1 s (the clutch slipping and locking) */
static pt_status seq_clutch_engage(pt_diag *diag)
{
    pt_clutch_engage_opts o = pt_clutch_engage_opts_default();
    o.t_end_s = 1.0, o.dt_out_s = 0.1, o.release_time_s = 0.5;
    pt_clutch_engage_result r;
    return pt_clutch_engage(gasoline_model, &o, NULL, NULL, NULL, &r, diag);
}

static pt_status seq_fastsim_db_parse(pt_diag *diag)
{
    pt_fastsim_db *db = NULL;
    pt_status st = pt_io_fastsim_db_parse(db2, db2_size, "db.csv", &db, diag);
    pt_fastsim_db_destroy(db);
    return st;
}

static pt_status seq_model_create(pt_diag *diag)
{
    pt_model *m = NULL;
    pt_status st = pt_model_create(pt_vehicle_doc_def(gasoline_doc), &m, diag);
    pt_model_destroy(m);
    return st;
}

static pt_status seq_drive_create(pt_diag *diag)
{
    pt_run_opts o = pt_run_opts_default();
    pt_drive *d = NULL;
    pt_status st = pt_drive_create(gasoline_model, &o, &d, diag);
    pt_drive_destroy(d);
    return st;
}

static pt_status seq_perf_sim_create(pt_diag *diag)
{
    pt_perf_opts o = pt_perf_opts_default();
    pt_perf_sim *s = NULL;
    pt_status st = pt_perf_sim_create(gasoline_model, &o, 100, &s, diag);
    pt_perf_sim_destroy(s);
    return st;
}

/* ptsim gears design: the ratio design (a CPP perf sim for the top speed) */
static pt_status seq_gear_design(pt_diag *diag)
{
    pt_gear_design_opts o = pt_gear_design_opts_default();
    pt_gear_design g;
    return pt_gear_design_compute(gasoline_model, &o, &g, diag);
}

/* ptsim gears epicyclic --set: the gear-set file from memory */
static pt_status seq_gearset_parse(pt_diag *diag)
{
    static const char set[] = "shafts: [input, ring, output]\ninput: input\noutput: output\nstages:\n"
                              "  s: {sun_teeth: 30, ring_teeth: 78, sun: input, ring: ring, carrier: output}\n"
                              "elements:\n  b: {type: brake, shaft: ring}\ngears:\n  low: [b]\n";
    pt_gearset_doc *doc = NULL;
    pt_status st = pt_io_gearset_parse(set, sizeof set - 1, "set.yaml", &doc, diag);
    pt_gearset_doc_destroy(doc);
    return st;
}

static pt_status seq_fastsim_create(pt_diag *diag)
{
    const pt_vehicle_def *d = pt_vehicle_doc_def(corolla_doc);
    pt_fastsim_body body;
    pt_fastsim_body_from_vehicle(d, &body);
    pt_fastsim *m = NULL;
    pt_status st = pt_fastsim_create(&d->fastsim, &body, &m, diag);
    pt_fastsim_destroy(m);
    return st;
}

/* ---- the command sequences ------------------------------------------------------------ */

/* cli_load_model: the vehicle file, then its model */
static pt_status load_model(const char *file, pt_vehicle_doc **doc, pt_model **m, pt_diag *diag)
{
    *doc = NULL;
    *m = NULL;
    pt_vehicle_load_opts o = {NULL, 0, 0};
    pt_status st = pt_io_vehicle_load(pt_test_path(file), &o, doc, diag);
    if (st == PT_OK) st = pt_vehicle_doc_model(*doc, m, diag);
    return st;
}

/* ptsim run VEHICLE --cycle FILE: model, cycle, drive, run */
static pt_status run_sequence(const char *vehicle, pt_diag *diag)
{
    pt_vehicle_doc *doc;
    pt_model *m;
    pt_series *cyc = NULL;
    pt_drive *d = NULL;
    pt_run_opts o = pt_run_opts_default();
    pt_status st = load_model(vehicle, &doc, &m, diag);
    if (st == PT_OK) st = pt_io_cycle_parse(short_cycle_csv, sizeof short_cycle_csv - 1, "cycle.csv", &cyc, diag);
    if (st == PT_OK) st = pt_drive_create(m, &o, &d, diag);
    pt_run_summary s;
    if (st == PT_OK) st = pt_drive_run(d, cyc, NULL, NULL, &s, diag);
    pt_drive_destroy(d);
    pt_series_destroy(cyc);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return st;
}

static pt_status seq_run_conventional(pt_diag *diag) { return run_sequence("data/vehicles/compact_gasoline.yaml", diag); }
static pt_status seq_run_bev(pt_diag *diag) { return run_sequence("data/vehicles/bev_compact.yaml", diag); }

/* ptsim run --shift efcc: the economy curve and a drive that follows it */
static pt_status seq_run_efcc(pt_diag *diag)
{
    pt_vehicle_doc *doc;
    pt_model *m;
    pt_drive *d = NULL;
    pt_run_opts o = pt_run_opts_default();
    o.shift = PT_SHIFT_EFCC;
    pt_efcc e;
    pt_status st = load_model("data/vehicles/diesel_car.yaml", &doc, &m, diag);
    if (st == PT_OK) st = pt_efcc_compute(m, &o, 8, &e, diag);
    if (st == PT_OK) st = pt_drive_create(m, &o, &d, diag);
    pt_drive_destroy(d);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return st;
}

/* ptsim perf VEHICLE --out DIR: the simulator with a trace, the run, the static analysis */
static pt_status seq_perf(pt_diag *diag)
{
    pt_vehicle_doc *doc;
    pt_model *m;
    pt_perf_sim *sim = NULL;
    pt_perf_opts o = pt_perf_opts_default();
    o.stop_speed_mps = pt_kmh_to_mps(60.0); /* short run */
    pt_perf_result r;
    pt_perf_static sa;
    pt_status st = load_model("data/vehicles/compact_gasoline.yaml", &doc, &m, diag);
    if (st == PT_OK) st = pt_perf_sim_create(m, &o, 400, &sim, diag);
    if (st == PT_OK) st = pt_perf_run(sim, &r, diag);
    if (st == PT_OK) st = pt_perf_static_analysis(sim, &sa, diag);
    pt_perf_sim_destroy(sim);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return st;
}

/* ptsim coastdown VEHICLE: the simulated coast-down and its A, B, C fit */
static pt_status seq_coastdown(pt_diag *diag)
{
    enum { N = 4000 };
    static double t[N], v[N], x[N];
    pt_vehicle_doc *doc;
    pt_model *m;
    pt_coastdown_opts o = pt_coastdown_opts_default();
    o.v0_mps = pt_kmh_to_mps(100.0);
    o.v_end_mps = pt_kmh_to_mps(20.0);
    o.sample_dt_s = 1.0;
    int n = 0;
    pt_coastdown_fit f;
    pt_status st = load_model("data/vehicles/compact_gasoline.yaml", &doc, &m, diag);
    if (st == PT_OK) st = pt_coastdown_simulate(m, &o, N, t, v, x, &n, diag);
    if (st == PT_OK)
        st = pt_coastdown_fit_data(t, v, n, pt_model_def(m)->body.mass_kg, 1, 9.81, 1.225, &f, diag);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return st;
}

/* ptsim engine flywheel ENGINE.yaml: the engine alone, then the crank speed over cycles */
static pt_status seq_engine_flywheel(pt_diag *diag)
{
    enum { NC = 72 };
    pt_vehicle_load_opts lo = {NULL, 0, 1};
    pt_vehicle_doc *doc = NULL;
    pt_engine e;
    pt_status st = pt_io_vehicle_load(pt_test_path("data/vehicles/compact_gasoline.yaml"), &lo, &doc, diag);
    if (st == PT_OK) st = pt_engine_build(&pt_vehicle_doc_def(doc)->engine, &e, diag);
    pt_vehicle_doc_destroy(doc);
    if (st != PT_OK) return st;
    /* a four-stroke gas torque with a mean of 40 N m and a constant reflected inertia */
    double gas[NC], g[NC];
    for (int k = 0; k < NC; k++) {
        gas[k] = 40.0 + 120.0 * sin(2.0 * 3.141592653589793 * 2.0 * k / NC);
        g[k] = 0.0;
    }
    pt_flywheel_sim fs;
    return pt_flywheel_simulate(NC, gas, g, e.cycle_rad, 0.2, pt_rpm_to_radps(2000.0), 40.0, 2, 0, NULL, NULL, &fs, diag);
}

/* ptsim engine map: a long-form map turned into a table */
static pt_status seq_engine_map(pt_diag *diag)
{
    pt_csv *c = NULL;
    pt_table2d *t = NULL;
    pt_status st = pt_csv_load(pt_test_path("data/components/engines/example_part_throttle_map.csv"), &c, diag);
    if (st == PT_OK) {
        int n = c->nrows;
        double *x = pt_malloc((size_t)n * 3 * sizeof *x);
        if (!x) st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        if (x) {
            for (int i = 0; i < n; i++) {
                x[i] = pt_csv_at(c, i, 0);
                x[n + i] = pt_csv_at(c, i, 1);
                x[2 * n + i] = pt_csv_at(c, i, 2);
            }
            st = pt_grid_from_rows(n, x, x + n, x + 2 * n, PT_OOR_CLAMP, &t, diag);
        }
        pt_free(x);
    }
    pt_table2d_destroy(t);
    pt_csv_destroy(c);
    return st;
}

/* ptsim fastsim batch DB (two vehicles): the database, a model per vehicle, a run each */
static pt_status seq_fastsim_batch(pt_diag *diag)
{
    pt_fastsim_db *db = NULL;
    pt_series *cyc = NULL;
    pt_fastsim *models[2] = {NULL, NULL};
    pt_status st = pt_io_fastsim_db_parse(db2, db2_size, "db.csv", &db, diag);
    if (st == PT_OK) st = pt_io_cycle_parse(short_cycle_csv, sizeof short_cycle_csv - 1, "cycle.csv", &cyc, diag);
    if (st == PT_OK && pt_fastsim_db_count(db) != 2) st = PT_ERR_SIZE;
    for (int r = 0; st == PT_OK && r < 2; r++) {
        pt_vehicle_def d;
        pt_fastsim_import_info inf;
        st = pt_io_fastsim_db_vehicle(db, r, &d, &inf, diag);
        pt_fastsim_body body;
        if (st == PT_OK) pt_fastsim_body_from_vehicle(&d, &body);
        if (st == PT_OK) st = pt_fastsim_create(&d.fastsim, &body, &models[r], diag);
        pt_fastsim_result res;
        if (st == PT_OK) st = pt_fastsim_run(models[r], cyc, (double)NAN, NULL, NULL, &res);
    }
    for (int r = 0; r < 2; r++) pt_fastsim_destroy(models[r]);
    pt_series_destroy(cyc);
    pt_fastsim_db_destroy(db);
    return st;
}

/* ptsim import fastsim DB --id 17: the database row written as a vehicle file */
static pt_status seq_import(pt_diag *diag)
{
    pt_fastsim_db *db = NULL;
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_status st = pt_io_fastsim_db_parse(db2, db2_size, "db.csv", &db, diag);
    int row = st == PT_OK ? pt_fastsim_db_find(db, 17) : -1;
    if (st == PT_OK && row < 0) st = PT_ERR_MISSING;
    pt_vehicle_def d;
    pt_fastsim_import_info inf;
    if (st == PT_OK) st = pt_io_fastsim_db_vehicle(db, row, &d, &inf, diag);
    if (st == PT_OK) st = pt_io_fastsim_vehicle_yaml(&d, &inf, "db.csv", &sb);
    if (st == PT_ERR_NO_MEMORY) pt_diag_fail(diag, st, "", NULL, NULL); /* it takes no diagnostic */
    /* the file must load back */
    pt_vehicle_doc *doc = NULL;
    pt_vehicle_load_opts o = {NULL, 0, 0};
    if (st == PT_OK) st = pt_io_vehicle_parse(sb.data, sb.len, "imported.yaml", NULL, &o, &doc, diag);
    pt_vehicle_doc_destroy(doc);
    pt_strbuf_free(&sb);
    pt_fastsim_db_destroy(db);
    return st;
}

/* ptsim run VEHICLE --model fastsim --label: the FASTSim model of an imported file, two cycles */
static pt_status seq_run_fastsim_label(pt_diag *diag)
{
    pt_vehicle_load_opts lo = {NULL, 0, 0};
    pt_vehicle_doc *doc = NULL;
    pt_fastsim *m = NULL;
    pt_series *c1 = NULL, *c2 = NULL;
    pt_status st = pt_io_vehicle_parse(corolla_yaml.data, corolla_yaml.len, "corolla.yaml", NULL, &lo, &doc, diag);
    pt_fastsim_body body;
    if (st == PT_OK) pt_fastsim_body_from_vehicle(pt_vehicle_doc_def(doc), &body);
    if (st == PT_OK) st = pt_fastsim_create(&pt_vehicle_doc_def(doc)->fastsim, &body, &m, diag);
    if (st == PT_OK) st = pt_io_cycle_parse(short_cycle_csv, sizeof short_cycle_csv - 1, "a.csv", &c1, diag);
    if (st == PT_OK) st = pt_io_cycle_parse(short_cycle_csv, sizeof short_cycle_csv - 1, "b.csv", &c2, diag);
    pt_fastsim_label lab;
    if (st == PT_OK) st = pt_fastsim_label_run(m, c1, c2, &lab);
    pt_series_destroy(c1);
    pt_series_destroy(c2);
    pt_fastsim_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return st;
}

/* ptsim perf --target-s: the constant power for a 0-100 km/h time (many runs of one simulator) */
static pt_status seq_perf_target(pt_diag *diag)
{
    double p_w = 0.0;
    return pt_cpp_power_for_time(gasoline_model, NULL, pt_kmh_to_mps(100.0), 12.0, &p_w, diag);
}

/* the plots of --out DIR: two series (one on the right axis) over a contour map */
static pt_status seq_plot(pt_diag *diag)
{
    const double x[] = {0, 1, 2, 3}, y[] = {1, 2, 1.5, 3}, ax[] = {0, 3}, ay[] = {0, 3}, z[] = {0, 1, 1, 2};
    pt_table2d *map = NULL;
    pt_status st = pt_table2d_create(2, ax, 2, ay, z, PT_OOR_CLAMP, &map, diag);
    pt_plot_series ps[2] = {{x, y, 4, "a", PT_PLOT_LINE, 0}, {x, x, 4, "b", PT_PLOT_STEP, 1}};
    pt_plot_spec sp = {0};
    sp.title = "alloc";
    sp.series = ps;
    sp.n_series = 2;
    sp.contour = map;
    sp.n_levels = 3;
    if (st == PT_OK) st = pt_plot_write(plot_dir, "alloc", &sp, diag);
    /* the same series in two stacked panels (their scratch is allocated) */
    const int panel[2] = {0, 1};
    const char *const labels[2] = {"top", "bottom"};
    sp.contour = NULL;
    sp.n_panels = 2;
    sp.series_panel = panel;
    sp.panel_labels = labels;
    if (st == PT_OK) st = pt_plot_write(plot_dir, "alloc_panels", &sp, diag);
    pt_table2d_destroy(map);
    return st;
}

/* ptsim cycle stats NAME: a built-in cycle (embedded CSV) */
static pt_status seq_builtin_cycle(pt_diag *diag)
{
    pt_series *s = NULL;
    pt_status st = pt_io_cycle_load("hwfet", &s, diag);
    pt_cycle_stats cs;
    if (st == PT_OK) st = pt_cycle_stats_compute(s, &cs);
    pt_series_destroy(s);
    return st;
}

/* ptsim shift: the shift network, its run and the ideal reference run (a DCT and an AMT) */
static pt_status seq_shift(pt_diag *diag)
{
    pt_shift_opts o = pt_shift_opts_default();
    o.t_end_s = 0.3;
    pt_shift_result r;
    pt_status st = pt_shift_simulate(gasoline_model, &o, NULL, NULL, &r, diag);
    if (st != PT_OK) return st;
    o.type = PT_SHIFT_AMT;
    return pt_shift_simulate(gasoline_model, &o, NULL, NULL, &r, diag);
}

/* ptsim bondgraph: the reader, the model (causality, equations), the linear matrices,
 * eigenvalues, a frequency response and a short simulation of a two-inertia shaft */
static const char bg_yaml[] = "elements:\n"
                              "  T: {type: Se, input: torque, signal: {type: step, height: 5, start_s: 0.01}}\n"
                              "  J1: {type: I, inertia: 0.2}\n  J2: {type: I, inertia: 1.5}\n"
                              "  k: {type: C, stiffness: 5000}\n  c: {type: R, resistance: 2}\n"
                              "  w1: {type: '1'}\n  w2: {type: '1'}\n  s: {type: '0'}\n  dw: {type: '1'}\n"
                              "bonds: [[T, w1], [w1, J1], [w1, s], [s, dw], [dw, k], [dw, c], [s, w2], [w2, J2]]\n"
                              "outputs: [k.e, J2.f]\n";

static pt_status seq_bondgraph(pt_diag *diag)
{
    pt_bg_doc *doc = NULL;
    pt_bg_model *m = NULL;
    pt_status st = pt_io_bg_parse(bg_yaml, sizeof bg_yaml - 1, "bg.yaml", &doc, diag);
    if (st == PT_OK) st = pt_bg_doc_model(doc, &m, diag);
    pt_bg_output outs[2];
    double a[9], b[3], c[6], d[2], re[3], im[3], f[4] = {0.1, 1, 10, 100}, mag[4], ph[4];
    if (st == PT_OK) st = pt_bg_doc_outputs(doc, m, outs, diag);
    if (st == PT_OK) st = pt_bg_model_linear(m, outs, 2, a, b, c, d, diag);
    if (st == PT_OK) st = pt_bg_eigenvalues(3, a, re, im, diag);
    if (st == PT_OK) st = pt_bg_frf(3, 1, a, b, c, d, 0, 0, f, 4, mag, ph, diag);
    if (st == PT_OK) {
        pt_bg_sim_opts o = pt_bg_sim_opts_default();
        o.t_end_s = 0.05;
        st = pt_bg_simulate(m, &o, outs, 2, NULL, NULL, NULL, diag);
    }
    pt_bg_model_destroy(m);
    pt_bg_doc_destroy(doc);
    return st;
}

/* the DP sequence of `ptsim hybrid dp`: problem A read from its folder (a coarse SOC grid) and
 * solved; the solve itself allocates nothing */
static pt_status seq_dp(pt_diag *diag)
{
    pt_dp_hev_load_opts lo = pt_dp_hev_load_opts_default();
    lo.soc_points = 11;
    lo.split_points = 5;
    pt_dp_hev *m = NULL;
    int kind = 0;
    pt_status st = pt_io_dp_hev_load(PT_SOURCE_DIR "/data/hev_dp/dpm_jn1015_parallel", &lo, &m, &kind, diag);
    pt_dp_solver *s = NULL;
    if (st == PT_OK) {
        pt_dp_problem p = pt_dp_hev_problem(m);
        pt_dp_opts o = pt_dp_opts_default();
        st = pt_dp_create(&p, &o, &s, diag);
    }
    pt_dp_result r;
    if (st == PT_OK) st = pt_dp_solve(s, &r, diag);
    pt_dp_destroy(s);
    pt_dp_hev_destroy(m);
    return st;
}

/* ptsim driveline: the full driveline with the tyre's slip, its modes, an FRF, a short tip-in on
 * the bond graph and one with backlash on the mechanics export */
static pt_status seq_driveline(pt_diag *diag)
{
    pt_dl_opts o = pt_dl_opts_default();
    o.kind = PT_DL_FULL;
    o.tyre_slip = 1;
    o.engine_torque = pt_signal_def_default(PT_SIGNAL_STEP);
    o.engine_torque.height = 50.0;
    pt_dl *dl = NULL;
    pt_status st = pt_dl_create(gasoline_model, &o, &dl, diag);
    pt_dl_mode modes[6];
    double shapes[24], f[3] = {0.5, 5, 50}, mag[3], ph[3];
    if (st == PT_OK) st = pt_dl_modes(dl, modes, shapes, diag);
    if (st == PT_OK) st = pt_dl_frf(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_SHAFT_TORQUE, f, 3, mag, ph, diag);
    pt_dl_tip_opts t = pt_dl_tip_opts_default();
    t.t_end_s = 0.02;
    pt_dl_tip_result r;
    if (st == PT_OK) st = pt_dl_tip_in(dl, &t, NULL, NULL, &r, diag);
    t.backlash_rad = 0.01;
    if (st == PT_OK) st = pt_dl_tip_in(dl, &t, NULL, NULL, &r, diag);
    pt_dl_destroy(dl);
    return st;
}

/* ptsim sweep: the spec, its base (vehicle, cycle, designs), then two designs of a run and a perf
 * analysis into a database (removed after each pass), and one design through the optimiser */
static pt_status seq_sweep(pt_diag *diag)
{
    char text[1024], db[160];
    snprintf(text, sizeof text,
             "vehicle: %s\nparameters:\n  transmission.final_drive_ratio: [3.5, 4.1]\n"
             "analyses: [{cycle: hwfet}, {type: perf}]\noutputs: [fuel_kg, v_max_kmh]\nchunk: 1\n",
             pt_test_path("data/vehicles/compact_gasoline.yaml"));
    snprintf(db, sizeof db, "%s/alloc.sqlite", plot_dir);
    pt_sweep_spec *spec = NULL;
    pt_sweep_base *base = NULL;
    pt_status st = pt_sweep_spec_parse(text, strlen(text), "sweep.yaml", NULL, &spec, diag);
    if (st == PT_OK) st = pt_sweep_base_create(spec, &base, diag);
    pt_sweep_run_opts ro = {1, 0, NULL, NULL, NULL}; /* one thread: the counting allocator is not shared */
    pt_sweep_run_info ri;
    if (st == PT_OK) st = pt_sweep_run(base, db, &ro, &ri, diag);
    remove(db);
    snprintf(db + strlen(db), sizeof db - strlen(db), ".partial");
    remove(db);
    pt_sweep_base_destroy(base);
    pt_sweep_spec_destroy(spec);
    return st;
}

/* ---- tests ---------------------------------------------------------------------------- */

#define SWEEP_TEST(fn)                                                                                                 \
    static void test_##fn(void **state)                                                                                \
    {                                                                                                                  \
        (void)state;                                                                                                   \
        sweep(#fn, seq_##fn);                                                                                          \
    }
SWEEP_TEST(table1d)
SWEEP_TEST(table2d)
SWEEP_TEST(series)
SWEEP_TEST(ode)
SWEEP_TEST(grid_from_rows)
SWEEP_TEST(csv_parse)
SWEEP_TEST(cycle_parse)
SWEEP_TEST(vehicle_parse)
SWEEP_TEST(mech_parse)
SWEEP_TEST(mech_run)
SWEEP_TEST(clutch_engage)
SWEEP_TEST(bondgraph)
SWEEP_TEST(driveline)
SWEEP_TEST(fastsim_db_parse)
SWEEP_TEST(model_create)
SWEEP_TEST(drive_create)
SWEEP_TEST(perf_sim_create)
SWEEP_TEST(fastsim_create)
SWEEP_TEST(sweep)
SWEEP_TEST(run_conventional)
SWEEP_TEST(run_bev)
SWEEP_TEST(run_efcc)
SWEEP_TEST(perf)
SWEEP_TEST(coastdown)
SWEEP_TEST(engine_flywheel)
SWEEP_TEST(engine_map)
SWEEP_TEST(fastsim_batch)
SWEEP_TEST(import)
SWEEP_TEST(run_fastsim_label)
SWEEP_TEST(shift)
SWEEP_TEST(builtin_cycle)
SWEEP_TEST(perf_target)
SWEEP_TEST(plot)
SWEEP_TEST(gear_design)
SWEEP_TEST(gearset_parse)
SWEEP_TEST(dp)

/* the hook itself: an incomplete allocator is refused, NULL restores the C library's */
static void test_set_allocator(void **state)
{
    (void)state;
    pt_allocator bad = fault_allocator;
    bad.free_fn = NULL;
    assert_int_equal(pt_set_allocator(&bad), PT_ERR_INVALID_ARG);
    pt_allocator no_calloc = fault_allocator;
    no_calloc.calloc_fn = NULL;
    F = (fault_state){0, 0, 0, 0, 0};
    assert_int_equal(pt_set_allocator(&no_calloc), PT_OK);
    unsigned char *p = pt_calloc(16, 4);
    assert_non_null(p);
    for (int i = 0; i < 64; i++) assert_int_equal(p[i], 0);
    assert_null(pt_calloc((size_t)-1 / 2, 4)); /* count * size overflows */
    pt_free(p);
    assert_int_equal(F.live, 0);
    assert_int_equal(pt_set_allocator(NULL), PT_OK);
    p = pt_malloc(8);
    assert_non_null(p);
    pt_free(p);
    assert_int_equal(F.calls, 1); /* the overflowing request never reached the allocator, nor the libc one */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_set_allocator),
        cmocka_unit_test(test_table1d),
        cmocka_unit_test(test_table2d),
        cmocka_unit_test(test_series),
        cmocka_unit_test(test_ode),
        cmocka_unit_test(test_grid_from_rows),
        cmocka_unit_test(test_csv_parse),
        cmocka_unit_test(test_cycle_parse),
        cmocka_unit_test(test_vehicle_parse),
        cmocka_unit_test(test_mech_parse),
        cmocka_unit_test(test_mech_run),
        cmocka_unit_test(test_clutch_engage),
        cmocka_unit_test(test_bondgraph),
        cmocka_unit_test(test_driveline),
        cmocka_unit_test(test_fastsim_db_parse),
        cmocka_unit_test(test_model_create),
        cmocka_unit_test(test_drive_create),
        cmocka_unit_test(test_perf_sim_create),
        cmocka_unit_test(test_fastsim_create),
        cmocka_unit_test(test_sweep),
        cmocka_unit_test(test_run_conventional),
        cmocka_unit_test(test_run_bev),
        cmocka_unit_test(test_run_efcc),
        cmocka_unit_test(test_perf),
        cmocka_unit_test(test_coastdown),
        cmocka_unit_test(test_engine_flywheel),
        cmocka_unit_test(test_engine_map),
        cmocka_unit_test(test_fastsim_batch),
        cmocka_unit_test(test_import),
        cmocka_unit_test(test_run_fastsim_label),
        cmocka_unit_test(test_builtin_cycle),
        cmocka_unit_test(test_perf_target),
        cmocka_unit_test(test_plot),
        cmocka_unit_test(test_gear_design),
        cmocka_unit_test(test_gearset_parse),
        cmocka_unit_test(test_shift),
        cmocka_unit_test(test_dp),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
