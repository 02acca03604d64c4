/* bench_run.c - one drive-cycle run, alone (the vehicle, model, run set-up and cycle are loaded
 * and built before timing): UDDS with the conventional compact car and the native map-based
 * backward model (target <= 20 us), the same with the forward model, the EFCC shift strategy,
 * the torque-loss driveline (general code), and the battery-electric car over UDDS (target
 * <= 30 us). Prints medians and a checksum. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "benchutil.h"
#include "pt/pt_consumption.h"
#include "pt/pt_io.h"

typedef struct ctx {
    const pt_drive *drive;
    const pt_series *cycle;
    double sum;
} ctx;

static void one_run(void *p)
{
    ctx *c = p;
    pt_run_summary s;
    if (pt_drive_run(c->drive, c->cycle, NULL, NULL, &s, NULL) != PT_OK) abort();
    c->sum += s.fuel_kg + s.battery_out_j * 1e-9;
}

static void setup(const char *rel, const char *const *sets, int n_sets, pt_vehicle_doc **doc, pt_model **m)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", PT_SOURCE_DIR, rel);
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_vehicle_load_opts lo = {sets, n_sets, 0};
    if (pt_io_vehicle_load(path, &lo, doc, &diag) != PT_OK || pt_vehicle_doc_model(*doc, m, &diag) != PT_OK) {
        fprintf(stderr, "bench_run: cannot load %s (%s)\n", path, diag.field);
        exit(1);
    }
}

static const char *filter; /* argv[1]: run only the benchmarks whose name contains it */

/* CPU time of this thread: on a shared machine the wall clock also counts the time other
 * processes held the core; this does not */
static double cpu_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void bench(const char *name, const pt_model *m, const pt_run_opts *o, const pt_series *cyc)
{
    if (filter && !strstr(name, filter)) return;
    pt_drive *d;
    if (pt_drive_create(m, o, &d, NULL) != PT_OK) abort();
    ctx c = {d, cyc, 0.0};
    double mn, mx;
    double med = bench_time(one_run, &c, 20, 51, &mn, &mx);
    bench_report(name, med, mn, mx, "us", 1e6, c.sum);
    enum { NS = 51, INNER = 20 };
    double t[NS];
    for (int k = 0; k < NS; k++) {
        double t0 = cpu_now_s();
        for (int i = 0; i < INNER; i++) one_run(&c);
        t[k] = (cpu_now_s() - t0) / INNER;
    }
    double cm = bench_median(t, NS);
    bench_report("  same, thread CPU time", cm, t[0], t[NS - 1], "us", 1e6, c.sum);
    pt_drive_destroy(d);
}

int main(int argc, char **argv)
{
    filter = argc > 1 ? argv[1] : NULL;
    /* the Willans fit calls LAPACK; keep OpenBLAS from starting threads that spin on the 2 cores */
    setenv("OPENBLAS_NUM_THREADS", "1", 0);
    pt_series *udds;
    if (pt_io_cycle_load("udds", &udds, NULL) != PT_OK) return 1;
    pt_vehicle_doc *doc, *bdoc, *ldoc;
    pt_model *m, *bm, *lm;
    static const char *const lossy[] = {"transmission.loss_torque_nm=4", "transmission.loss_fraction=0.03"};
    setup("data/vehicles/compact_gasoline.yaml", NULL, 0, &doc, &m);
    setup("data/vehicles/bev_compact.yaml", NULL, 0, &bdoc, &bm);
    setup("data/vehicles/compact_gasoline.yaml", lossy, 2, &ldoc, &lm);
    pt_run_opts o = pt_run_opts_default();
    bench("udds conventional, backward, map (per run)", m, &o, udds);
    o.shift = PT_SHIFT_EFCC;
    bench("udds conventional, backward, efcc shift", m, &o, udds);
    o.shift = PT_SHIFT_ECONOMY;
    bench("udds conventional, backward, economy shift", m, &o, udds);
    o = pt_run_opts_default();
    o.fuel_model = PT_FUEL_MODEL_WILLANS;
    bench("udds conventional, backward, Willans", m, &o, udds);
    o = pt_run_opts_default();
    bench("udds conventional, backward, torque-loss driveline (general code)", lm, &o, udds);
    o.method = PT_METHOD_FORWARD;
    bench("udds conventional, forward (0.1 s steps)", m, &o, udds);
    o = pt_run_opts_default();
    bench("udds BEV, backward", bm, &o, udds);
    o.method = PT_METHOD_FORWARD;
    bench("udds BEV, forward (0.1 s steps)", bm, &o, udds);
    /* transmissions over the WLTC: the manual car (lean loop, its interruptions included) against
     * the automatic (torque converter, clutch-to-clutch shifts) and the dual-clutch car, both in
     * the lean loop's converter / clutch-to-clutch step (drive_automatic.inc) */
    pt_series *wltc;
    if (pt_io_cycle_load("wltc3b", &wltc, NULL) != PT_OK) return 1;
    pt_vehicle_doc *adoc;
    pt_model *am;
    setup("data/vehicles/compact_automatic.yaml", NULL, 0, &adoc, &am);
    o = pt_run_opts_default();
    bench("wltc3b manual gearbox, backward", m, &o, wltc);
    bench("wltc3b automatic (converter, lean loop), backward", am, &o, wltc);
    pt_vehicle_doc *ddoc;
    pt_model *dm;
    setup("data/vehicles/compact_dct.yaml", NULL, 0, &ddoc, &dm);
    bench("wltc3b dual-clutch (lean loop), backward", dm, &o, wltc);
    pt_model_destroy(dm);
    pt_vehicle_doc_destroy(ddoc);
    pt_model_destroy(am);
    pt_vehicle_doc_destroy(adoc);
    pt_series_destroy(wltc);
    /* hybrids (docs/hybrids.md): the power split under the rules, and ECMS with its search for the
     * charge-balancing equivalence factor (every run of the search in the time) */
    pt_vehicle_doc *hdoc;
    pt_model *hm;
    setup("data/vehicles/prius_hybrid.yaml", NULL, 0, &hdoc, &hm);
    o = pt_run_opts_default();
    bench("udds power-split HEV, backward, rules", hm, &o, udds);
    o.controller = PT_CONTROL_ECMS;
    bench("udds power-split HEV, backward, ECMS with its equivalence search", hm, &o, udds);
    o.controller = PT_CONTROL_AECMS;
    bench("udds power-split HEV, backward, adaptive ECMS", hm, &o, udds);
    pt_model_destroy(hm);
    pt_vehicle_doc_destroy(hdoc);
    pt_model_destroy(m);
    pt_model_destroy(bm);
    pt_model_destroy(lm);
    pt_vehicle_doc_destroy(ldoc);
    pt_vehicle_doc_destroy(doc);
    pt_vehicle_doc_destroy(bdoc);
    pt_series_destroy(udds);
    return 0;
}
