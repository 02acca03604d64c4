/* bench_driveline.c - driveline dynamics of the compact car (data/vehicles/compact_gasoline.yaml)
 * in first gear, full model (engine | clutch damper | gearbox | drive shaft | vehicle: 5
 * states): the modal analysis (pt_dl_modes: eigenvalues, eigenvectors, mode shapes), a
 * 200-point frequency response (pt_dl_frf, engine torque to shaft torque, 0.1 to 100 Hz) and a
 * 2 s tip-in (pt_dl_tip_in: a 50 N m ramp over 0.1 s, rows every 1 ms, with its figures) by
 * the exact discrete-time route (the default) and, for comparison, through pt_bg_simulate.
 * Then a 2 s road bump (pt_dl_bump: a 1000 N half-sine over 0.1 s, its 41 table points as
 * breaks of the exact route) and a clutch engagement on the mechanics engine (pt_dl_engage:
 * 1500 rpm of slip, the vehicle's 222 N m clutch at once, 2 s).
 * Medians of repeated calls; the targets are 100 us, 200 us and 2 ms. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "benchutil.h"
#include "pt/pt.h"
#include "pt/pt_driveline.h"

typedef struct ctx {
    pt_dl *dl, *bump;
    pt_dl_mode modes[8];
    double shapes[32];
    double f_hz[200], mag[200], phase[200];
    double sum;
} ctx;

static void modes(void *p)
{
    ctx *c = p;
    if (pt_dl_modes(c->dl, c->modes, c->shapes, NULL) != PT_OK) abort();
    c->sum = c->modes[2].freq_hz + c->shapes[7];
}

static void frf(void *p)
{
    ctx *c = p;
    if (pt_dl_frf(c->dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_SHAFT_TORQUE, c->f_hz, 200, c->mag, c->phase, NULL) != PT_OK)
        abort();
    c->sum = c->mag[0] + c->mag[199] + c->phase[100];
}

static void tip_in_bg(void *p)
{
    ctx *c = p;
    pt_dl_tip_opts o = pt_dl_tip_opts_default();
    o.method = PT_DL_SIM_BONDGRAPH;
    pt_dl_tip_result r;
    if (pt_dl_tip_in(c->dl, &o, NULL, NULL, &r, NULL) != PT_OK) abort();
    c->sum = r.peak_shaft_torque_nm + r.peak_jerk_mps3;
}

static void tip_in(void *p)
{
    ctx *c = p;
    pt_dl_tip_opts o = pt_dl_tip_opts_default();
    pt_dl_tip_result r;
    if (pt_dl_tip_in(c->dl, &o, NULL, NULL, &r, NULL) != PT_OK) abort();
    c->sum = r.peak_shaft_torque_nm + r.peak_jerk_mps3;
}

static void bump(void *p)
{
    ctx *c = p;
    pt_dl_tip_opts o = pt_dl_tip_opts_default();
    pt_dl_bump_result r;
    if (pt_dl_bump(c->bump, &o, NULL, NULL, &r, NULL) != PT_OK) abort();
    c->sum = r.peak_shaft_torque_nm + r.peak_jerk_mps3;
}

static void engage(void *p)
{
    ctx *c = p;
    pt_dl_engage_opts o = pt_dl_engage_opts_default();
    o.clutch_torque_nm = 222.0;
    pt_dl_engage_result r;
    if (pt_dl_engage(c->dl, &o, NULL, NULL, &r, NULL) != PT_OK) abort();
    c->sum = r.lockup_time_s + r.slip_energy_j;
}

int main(void)
{
    static ctx c;
    pt_vehicle_doc *doc = NULL;
    pt_model *m = NULL;
    if (pt_io_vehicle_load(PT_SOURCE_DIR "/data/vehicles/compact_gasoline.yaml", NULL, &doc, NULL) != PT_OK) abort();
    if (pt_vehicle_doc_model(doc, &m, NULL) != PT_OK) abort();
    pt_dl_opts o = pt_dl_opts_default();
    o.kind = PT_DL_FULL;
    o.engine_torque = pt_signal_def_default(PT_SIGNAL_RAMP);
    o.engine_torque.height = 50.0;
    o.engine_torque.duration_s = 0.1;
    if (pt_dl_create(m, &o, &c.dl, NULL) != PT_OK) abort();
    for (int i = 0; i < 200; i++) c.f_hz[i] = 0.1 * pow(1e3, i / 199.0);
    double lo, hi, med = bench_time(modes, &c, 100, 31, &lo, &hi);
    bench_report("driveline full, 5 states: modes (eigenvalues, eigenvectors, shapes)", med, lo, hi, "us", 1e6, c.sum);
    med = bench_time(frf, &c, 20, 31, &lo, &hi);
    bench_report("driveline full: 200-point FRF", med, lo, hi, "us", 1e6, c.sum);
    med = bench_time(tip_in, &c, 1, 21, &lo, &hi);
    bench_report("driveline full: 2 s tip-in (2001 rows, figures), exact", med, lo, hi, "ms", 1e3, c.sum);
    med = bench_time(tip_in_bg, &c, 1, 5, &lo, &hi);
    bench_report("driveline full: 2 s tip-in through pt_bg_simulate (DP5)", med, lo, hi, "ms", 1e3, c.sum);
    double bt[PT_DL_BUMP_POINTS], by[PT_DL_BUMP_POINTS];
    o.engine_torque = pt_signal_def_default(PT_SIGNAL_CONSTANT);
    o.road_load = pt_dl_bump_signal(PT_DL_BUMP_HALF_SINE, 1000.0, 0.1, 0.0, bt, by);
    if (pt_dl_create(m, &o, &c.bump, NULL) != PT_OK) abort();
    med = bench_time(bump, &c, 1, 21, &lo, &hi);
    bench_report("driveline full: 2 s road bump (half-sine, 41 breaks), exact", med, lo, hi, "ms", 1e3, c.sum);
    med = bench_time(engage, &c, 1, 5, &lo, &hi);
    bench_report("driveline full: 2 s clutch engagement, mechanics engine (DP5)", med, lo, hi, "ms", 1e3, c.sum);
    pt_dl_destroy(c.bump);
    pt_dl_destroy(c.dl);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return 0;
}
