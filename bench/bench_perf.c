/* bench_perf.c - performance-run benchmarks:
 *   1. a full-throttle 0-100 km/h run with gear shifts (compact_gasoline.yaml, CVODE, events,
 *      launch and two shifts), target <= 200 us median;
 *   2. a design sweep of 10 000 final-drive x top-gear combinations, each with its 0-100 km/h
 *      time, top speed and gradeability, on one core, target <= 2 s;
 *   3. a fixed part-throttle (70 %) 0-100 km/h run with the MT part-throttle model (the default)
 *      and with the linear one, for the cost of the MT formula in the right-hand side;
 *   4. hybrids: a boosted 0-100 km/h run of the power split (prius_hybrid.yaml: the engine speed
 *      of the most force searched at each evaluation) and a `hybrid size` of the parallel P2 car
 *      (0-100 km/h in 9 s and 170 km/h sustained: scale searches on perf runs of scaled models). */
#include "benchutil.h"
#include "pt/pt_hybrid_size.h"
#include "pt/pt_io.h"
#include "pt/pt_perf.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct ctx {
    pt_perf_sim *sim;
    double checksum;
} ctx;

static void one_run(void *p);

typedef struct size_ctx {
    const pt_model *m;
    pt_hybrid_size_opts o;
    double checksum;
} size_ctx;

static void one_size(void *p)
{
    size_ctx *c = p;
    pt_hybrid_size_result r;
    if (pt_hybrid_size(c->m, &c->o, &r, NULL) == PT_OK) c->checksum += r.motor_power_w;
}

static int load(const char *path, pt_vehicle_doc **doc, pt_model **m)
{
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_io_vehicle_load(path, NULL, doc, &diag) != PT_OK || pt_vehicle_doc_model(*doc, m, &diag) != PT_OK) {
        fprintf(stderr, "bench_perf: cannot load %s\n", path);
        return 1;
    }
    return 0;
}

/* 4. hybrids */
static int bench_hybrids(void)
{
    pt_vehicle_doc *doc;
    pt_model *m;
    if (load(PT_SOURCE_DIR "/data/vehicles/prius_hybrid.yaml", &doc, &m)) return 1;
    pt_perf_opts o = pt_perf_opts_default();
    o.stop_speed_mps = pt_kmh_to_mps(100.0);
    o.sample_dt_s = 0.0;
    ctx c = {NULL, 0.0};
    if (pt_perf_sim_create(m, &o, 0, &c.sim, NULL) != PT_OK) return 1;
    double lo, hi;
    double med = bench_time(one_run, &c, 5, 15, &lo, &hi);
    pt_perf_result r;
    pt_perf_run(c.sim, &r, NULL);
    bench_report("perf power split (prius) 0-100 km/h, boost", med, lo, hi, "ms", 1e3, r.t_0_100_kmh_s);
    pt_perf_sim_destroy(c.sim);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    if (load(PT_SOURCE_DIR "/data/vehicles/parallel_p2.yaml", &doc, &m)) return 1;
    size_ctx sc = {m, pt_hybrid_size_opts_default(), 0.0};
    sc.o.target_0_100_s = 9.0;
    sc.o.top_speed_mps = pt_kmh_to_mps(170.0);
    med = bench_time(one_size, &sc, 1, 7, &lo, &hi);
    pt_hybrid_size_result sr;
    pt_hybrid_size(m, &sc.o, &sr, NULL);
    bench_report("hybrid size parallel_p2 (9 s, 170 km/h)", med, lo, hi, "ms", 1e3, sr.motor_power_w);
    printf("  (%d perf runs)\n", sr.evaluations);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return 0;
}

static void one_run(void *p)
{
    ctx *c = p;
    pt_perf_result r;
    if (pt_perf_run(c->sim, &r, NULL) == PT_OK) c->checksum += r.t_0_100_kmh_s;
}

int main(void)
{
    const char *path = PT_SOURCE_DIR "/data/vehicles/compact_gasoline.yaml";
    pt_vehicle_doc *doc;
    pt_model *m;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_io_vehicle_load(path, NULL, &doc, &diag) != PT_OK || pt_vehicle_doc_model(doc, &m, &diag) != PT_OK) {
        fprintf(stderr, "bench_perf: cannot load %s\n", path);
        return 1;
    }
    pt_perf_opts o = pt_perf_opts_default();
    o.stop_speed_mps = pt_kmh_to_mps(100.0);
    o.sample_dt_s = 0.0;
    ctx c = {NULL, 0.0};
    if (pt_perf_sim_create(m, &o, 0, &c.sim, &diag) != PT_OK) return 1;
    double lo, hi;
    double med = bench_time(one_run, &c, 20, 25, &lo, &hi);
    pt_perf_result r;
    pt_perf_run(c.sim, &r, NULL);
    bench_report("perf wot 0-100 km/h with shifts", med, lo, hi, "us", 1e6, r.t_0_100_kmh_s);
    printf("  (%d shifts, %ld steps, %ld rhs evaluations)\n", r.n_shifts, r.steps, r.rhs_evals);

    /* part throttle: MT (default) and linear */
    for (int k = 0; k < 2; k++) {
        pt_perf_opts po = o;
        po.throttle = 0.7;
        po.part_throttle = k == 0 ? pt_part_throttle_mt : pt_part_throttle_linear;
        ctx pc = {NULL, 0.0};
        if (pt_perf_sim_create(m, &po, 0, &pc.sim, &diag) != PT_OK) return 1;
        double plo, phi;
        double pmed = bench_time(one_run, &pc, 20, 25, &plo, &phi);
        pt_perf_result pr;
        pt_perf_run(pc.sim, &pr, NULL);
        bench_report(k == 0 ? "perf 70 % throttle 0-100 km/h, MT model" : "perf 70 % throttle 0-100 km/h, linear model",
                     pmed, plo, phi, "us", 1e6, pr.t_0_100_kmh_s);
        printf("  (%d shifts, %ld steps, %ld rhs evaluations)\n", pr.n_shifts, pr.steps, pr.rhs_evals);
        pt_perf_sim_destroy(pc.sim);
    }

    /* design sweep: final drive 3.0-5.0 x top gear 0.6-1.0, 100 x 100 */
    const pt_vehicle_def *d = pt_model_def(m);
    double gears[PT_MAX_GEARS];
    int ng = d->transmission.n_gears;
    double sweep[5];
    for (int rep = 0; rep < 5; rep++) {
        double t0 = bench_now_s(), sum = 0.0;
        int ok = 0;
        for (int i = 0; i < 100; i++) {
            double fd = 3.0 + 2.0 * i / 99.0;
            for (int j = 0; j < 100; j++) {
                memcpy(gears, d->transmission.gear_ratios, sizeof gears);
                gears[ng - 1] = 0.6 + 0.4 * j / 99.0;
                if (pt_perf_sim_set_ratios(c.sim, ng, gears, fd, NULL) != PT_OK) continue;
                double vmax, grade;
                if (pt_perf_run(c.sim, &r, NULL) != PT_OK) continue;
                if (pt_perf_design_figures(c.sim, &vmax, &grade, NULL) != PT_OK) continue;
                sum += r.t_0_100_kmh_s + vmax + grade;
                ok++;
            }
        }
        sweep[rep] = bench_now_s() - t0;
        if (rep == 0) printf("  sweep: %d of 10000 combinations, checksum %.10g\n", ok, sum);
    }
    double smed = bench_median(sweep, 5);
    bench_report("perf design sweep 10000 (0-100, v_max, grade)", smed, sweep[0], sweep[4], "s", 1.0, 0.0);
    pt_perf_sim_destroy(c.sim);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return bench_hybrids();
}
