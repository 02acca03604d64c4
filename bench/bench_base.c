/* bench_base.c - the foundation's hot pieces: 2-D table look-up (sequential and random queries,
 * with and without the hint), 1-D look-up, cycle loading (parse of an embedded cycle) and the
 * vehicle file load. Prints medians over repeated samples and a checksum of the results. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "benchutil.h"
#include "pt/pt_io.h"
#include "pt/pt_table.h"

#define NQ 100000

typedef struct ctx {
    pt_table2d *t2;
    pt_table1d *t1;
    double *qx, *qy;
    pt_table_hint hint;
    int use_hint;
    double sum;
    const char *cycle;
    const char *vehicle;
} ctx;

static void eval2d(void *p)
{
    ctx *c = p;
    double s = 0.0;
    pt_table_hint *h = c->use_hint ? &c->hint : NULL;
    for (int i = 0; i < NQ; i++) s += pt_table2d_eval(c->t2, c->qx[i], c->qy[i], h);
    c->sum += s;
}

static void eval1d(void *p)
{
    ctx *c = p;
    double s = 0.0;
    for (int i = 0; i < NQ; i++) s += pt_table1d_eval(c->t1, c->qx[i], &c->hint);
    c->sum += s;
}

static void load_cycle(void *p)
{
    ctx *c = p;
    pt_series *s;
    if (pt_io_cycle_load(c->cycle, &s, NULL) != PT_OK) abort();
    c->sum += s->n;
    pt_series_destroy(s);
}

static void load_vehicle(void *p)
{
    ctx *c = p;
    pt_vehicle_doc *d;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_io_vehicle_load(c->vehicle, NULL, &d, &diag) != PT_OK) abort();
    c->sum += pt_vehicle_doc_def(d)->body.mass_kg;
    pt_vehicle_doc_destroy(d);
}

int main(void)
{
    /* a 16 x 16 map like an engine fuel map (speed 50..650 rad/s, torque 0..200 N m) */
    enum { NX = 16, NY = 16 };
    double x[NX], y[NY], z[NX * NY];
    for (int i = 0; i < NX; i++) x[i] = 50.0 + 40.0 * i;
    for (int j = 0; j < NY; j++) y[j] = 200.0 * j / (NY - 1);
    for (int i = 0; i < NX; i++)
        for (int j = 0; j < NY; j++) z[i * NY + j] = 1e-6 * x[i] * (y[j] + 20.0) * (1.0 + 0.1 * sin(0.3 * i + 0.2 * j));
    ctx c = {0};
    if (pt_table2d_create(NX, x, NY, y, z, PT_OOR_CLAMP, &c.t2, NULL) != PT_OK) return 1;
    if (pt_table1d_create(NX, x, y, PT_OOR_CLAMP, &c.t1, NULL) != PT_OK) return 1;
    c.qx = malloc(NQ * sizeof *c.qx);
    c.qy = malloc(NQ * sizeof *c.qy);
    if (!c.qx || !c.qy) return 1;
    double mn, mx, med;

    /* sequential: a slowly moving operating point, as in a 1 s drive-cycle simulation */
    for (int i = 0; i < NQ; i++) {
        c.qx[i] = 350.0 + 290.0 * sin(i * 1e-3);
        c.qy[i] = 100.0 + 95.0 * sin(i * 1.7e-3);
    }
    c.use_hint = 1;
    pt_table_hint_init(&c.hint);
    med = bench_time(eval2d, &c, 5, 31, &mn, &mx);
    bench_report("table2d 16x16 sequential, hint (per eval)", med / NQ, mn / NQ, mx / NQ, "ns", 1e9, c.sum);
    c.use_hint = 0;
    med = bench_time(eval2d, &c, 5, 31, &mn, &mx);
    bench_report("table2d 16x16 sequential, no hint", med / NQ, mn / NQ, mx / NQ, "ns", 1e9, c.sum);

    /* random: uniform over the map, fixed seed */
    srand(12345);
    for (int i = 0; i < NQ; i++) {
        c.qx[i] = 50.0 + 600.0 * rand() / (double)RAND_MAX;
        c.qy[i] = 200.0 * rand() / (double)RAND_MAX;
    }
    c.use_hint = 1;
    med = bench_time(eval2d, &c, 5, 31, &mn, &mx);
    bench_report("table2d 16x16 random, hint", med / NQ, mn / NQ, mx / NQ, "ns", 1e9, c.sum);
    c.use_hint = 0;
    med = bench_time(eval2d, &c, 5, 31, &mn, &mx);
    bench_report("table2d 16x16 random, no hint", med / NQ, mn / NQ, mx / NQ, "ns", 1e9, c.sum);
    med = bench_time(eval1d, &c, 5, 31, &mn, &mx);
    bench_report("table1d 16 points random, hint", med / NQ, mn / NQ, mx / NQ, "ns", 1e9, c.sum);

    c.cycle = "udds";
    med = bench_time(load_cycle, &c, 20, 31, &mn, &mx);
    bench_report("cycle load udds (1370 samples, embedded)", med, mn, mx, "us", 1e6, c.sum);
    c.cycle = "wltc3b";
    med = bench_time(load_cycle, &c, 20, 31, &mn, &mx);
    bench_report("cycle load wltc3b (1801 samples)", med, mn, mx, "us", 1e6, c.sum);
    c.cycle = "long_haul_truck";
    med = bench_time(load_cycle, &c, 1, 11, &mn, &mx);
    bench_report("cycle load long_haul_truck (83043 samples)", med, mn, mx, "ms", 1e3, c.sum);
    c.cycle = PT_SOURCE_DIR "/data/cycles/udds.csv";
    med = bench_time(load_cycle, &c, 20, 31, &mn, &mx);
    bench_report("cycle load udds.csv from a file", med, mn, mx, "us", 1e6, c.sum);
    /* a user's long cycle: 1 million rows "t,speed" written to a temporary file */
    char big[] = "/tmp/ptsim-bench-cycle-XXXXXX";
    int fd = mkstemp(big);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) return 1;
    enum { BIG_ROWS = 1000000 };
    fputs("time_s,speed_kmh\n", f);
    for (int i = 0; i < BIG_ROWS; i++) fprintf(f, "%d,%.2f\n", i, 50.0 + 40.0 * sin(i / 100.0));
    if (fclose(f) != 0) return 1;
    c.cycle = big;
    med = bench_time(load_cycle, &c, 1, 7, &mn, &mx);
    remove(big);
    bench_report("cycle load 1 M rows from a file (per load)", med, mn, mx, "ms", 1e3, c.sum);
    printf("  = %.2f million rows per second (median)\n", BIG_ROWS / med / 1e6);
    c.vehicle = PT_SOURCE_DIR "/data/vehicles/compact_gasoline.yaml";
    med = bench_time(load_vehicle, &c, 5, 21, &mn, &mx);
    bench_report("vehicle load compact_gasoline.yaml + maps", med, mn, mx, "us", 1e6, c.sum);

    pt_table2d_destroy(c.t2);
    pt_table1d_destroy(c.t1);
    free(c.qx);
    free(c.qy);
    return 0;
}
