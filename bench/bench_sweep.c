/* bench_sweep.c - a design sweep of the issue: UDDS runs of designs of the compact car differing
 * in mass, drag coefficient and final drive (a Latin hypercube), each design built from the base
 * def (parameters set, model created, run set-up created, run), target: 100 000 designs <= 10 s
 * on the two cores including model creation. Prints (1) one design's parts on one thread (model
 * creation, run set-up, the run), medians of thread CPU time; (2) the whole sweep into an SQLite
 * database with 1 and 2 threads, wall time, designs per second and the time 100 000 designs take
 * at that rate. BENCH_SWEEP_N sets the number of designs of (2) (default 20 000). The MPI overhead
 * is measured with the command line (docs/sweeps.md, "Scaling"). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "benchutil.h"
#include "pt/pt_alloc.h"
#include "pt/pt_consumption.h"
#include "pt/pt_io.h"
#include "pt/pt_sweep.h"

static double cpu_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static pt_sweep_spec *make_spec(int n)
{
    char text[1024];
    snprintf(text, sizeof text,
             "vehicle: %s/data/vehicles/compact_gasoline.yaml\n"
             "parameters:\n  vehicle.mass_kg: {from: 1100, to: 1500}\n  vehicle.drag_coefficient: {from: 0.26, to: 0.36}\n"
             "  transmission.final_drive_ratio: {from: 3.0, to: 4.6}\n"
             "design: {type: latin_hypercube, n: %d, seed: 1}\nanalyses: [{cycle: udds}]\noutputs: [fuel_l_per_100km]\n"
             "chunk: 1024\n",
             PT_SOURCE_DIR, n);
    pt_sweep_spec *s = NULL;
    pt_diag d;
    pt_diag_clear(&d);
    if (pt_sweep_spec_parse(text, strlen(text), "bench.yaml", NULL, &s, &d) != PT_OK) {
        fprintf(stderr, "bench_sweep: spec: %s %s\n", d.field, d.reason ? d.reason : "");
        exit(1);
    }
    return s;
}

int main(void)
{
    const char *env_n = getenv("BENCH_SWEEP_N");
    int n = env_n ? atoi(env_n) : 20000;
    if (n < 100) n = 100;
    pt_sweep_spec *spec = make_spec(n);
    pt_sweep_base *base = NULL;
    pt_diag d;
    pt_diag_clear(&d);
    if (pt_sweep_base_create(spec, &base, &d) != PT_OK) {
        fprintf(stderr, "bench_sweep: base: %s\n", d.field);
        return 1;
    }
    /* (1) the parts of one design, the first 200 designs, thread CPU time */
    char path[1024];
    snprintf(path, sizeof path, "%s/data/vehicles/compact_gasoline.yaml", PT_SOURCE_DIR);
    pt_vehicle_doc *doc = NULL;
    pt_series *udds = NULL;
    if (pt_io_vehicle_load(path, NULL, &doc, NULL) != PT_OK || pt_io_cycle_load("udds", &udds, NULL) != PT_OK) return 1;
    double *values = NULL;
    int nd = 0;
    if (pt_sweep_designs(spec, &values, &nd, NULL) != PT_OK) return 1;
    enum { M = 200 };
    static double t_model[M], t_drive[M], t_run[M], t_eval[M];
    double sum = 0.0;
    pt_sweep_eval *ev = NULL;
    if (pt_sweep_eval_create(base, &ev, NULL) != PT_OK) return 1;
    for (int i = 0; i < M; i++) {
        pt_vehicle_def def = *pt_vehicle_doc_def(doc);
        double t0 = cpu_now_s();
        for (int j = 0; j < 3; j++) pt_vehicle_def_set_number(&def, spec->params[j].path, values[i * 3 + j], NULL);
        pt_model *m = NULL;
        if (pt_model_create(&def, &m, NULL) != PT_OK) return 1;
        double t1 = cpu_now_s();
        pt_run_opts o = pt_run_opts_default();
        pt_drive *dr = NULL;
        if (pt_drive_create(m, &o, &dr, NULL) != PT_OK) return 1;
        double t2 = cpu_now_s();
        pt_run_summary s;
        if (pt_drive_run(dr, udds, NULL, NULL, &s, NULL) != PT_OK) return 1;
        double t3 = cpu_now_s();
        sum += s.fuel_kg;
        pt_drive_destroy(dr);
        pt_model_destroy(m);
        double out[1];
        pt_status stv[1];
        double t4 = cpu_now_s();
        if (pt_sweep_eval_design(ev, values + i * 3, out, stv, NULL, 0) != PT_OK) return 1;
        double t5 = cpu_now_s();
        sum += out[0];
        t_model[i] = t1 - t0;
        t_drive[i] = t2 - t1;
        t_run[i] = t3 - t2;
        t_eval[i] = t5 - t4;
    }
    pt_sweep_eval_destroy(ev);
    printf("one design (median of %d, thread CPU time): set + model create %.1f us, run set-up %.1f us, UDDS run %.1f us, "
           "pt_sweep_eval_design %.1f us; checksum %.9g\n",
           M, 1e6 * bench_median(t_model, M), 1e6 * bench_median(t_drive, M), 1e6 * bench_median(t_run, M),
           1e6 * bench_median(t_eval, M), sum);
    /* (2) the whole sweep into SQLite, wall time */
    for (int jobs = 1; jobs <= 2; jobs++) {
        char db[256];
        snprintf(db, sizeof db, "/tmp/bench_sweep_%d.sqlite", (int)getpid());
        remove(db);
        pt_sweep_run_opts ro = {jobs, 0, NULL, NULL, NULL};
        pt_sweep_run_info ri;
        double w0 = bench_now_s();
        if (pt_sweep_run(base, db, &ro, &ri, &d) != PT_OK) {
            fprintf(stderr, "bench_sweep: run: %s\n", d.field);
            return 1;
        }
        double w = bench_now_s() - w0;
        printf("sweep of %d designs x UDDS into SQLite, %d thread%s: %.2f s wall, %.0f designs/s, 100 000 designs in %.1f s "
               "(target <= 10 s on 2 threads)\n",
               n, jobs, jobs > 1 ? "s" : "", w, n / w, 1e5 / (n / w));
        remove(db);
    }
    pt_free(values);
    pt_series_destroy(udds);
    pt_vehicle_doc_destroy(doc);
    pt_sweep_base_destroy(base);
    pt_sweep_spec_destroy(spec);
    return 0;
}
