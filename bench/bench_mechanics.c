/* bench_mechanics.c - the mechanics engine: CoupledClutches (4 inertias, 3 clutches, 1.5 s,
 * output every 0.5 ms) and a 50-inertia chain of alternating clutches and spring-dampers over
 * 10 s, each built through the C API; and every shipped example model file
 * (the .yaml files of examples/mechanics) through the file reader. Each line gives the median time of a
 * whole simulate call (model create excluded; the output rows go to a callback that sums
 * them), with steps, right-hand-side evaluations and events per run. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "benchutil.h"
#include "pt/pt_io.h"
#include "pt/pt_mechanics.h"

typedef struct ctx {
    pt_mech_model *m;
    pt_mech_sim_opts opts;
    pt_mech_output outs[64];
    int n_out;
    double sum;
    pt_mech_result res;
} ctx;

static int on_row(void *u, double t, const double *v, int side)
{
    ctx *c = u;
    (void)side;
    c->sum += t;
    for (int i = 0; i < c->n_out; i++) c->sum += v[i] * 1e-9;
    return 0;
}

static void run(void *p)
{
    ctx *c = p;
    pt_diag dg = {0};
    c->sum = 0.0; /* the checksum of the last run */
    if (pt_mech_simulate(c->m, &c->opts, c->outs, c->n_out, on_row, NULL, c, NULL, &c->res, &dg) != PT_OK) {
        fprintf(stderr, "simulate failed: %s %s\n", dg.field, dg.reason ? dg.reason : "");
        abort();
    }
}

static void report(const char *name, ctx *c, int samples);
static void report(const char *name, ctx *c, int samples)
{
    double lo, hi;
    double med = bench_time(run, c, 1, samples, &lo, &hi);
    printf("%s: median %.3f ms (%.3f, %.3f), steps %ld, rhs %ld, events %d, checksum %.9g\n", name, med * 1e3,
           lo * 1e3, hi * 1e3, c->res.steps, c->res.rhs_evaluations, c->res.n_events, c->sum);
}

static int add(pt_mech_net *net, pt_mech_element_def d, const char *name)
{
    int id;
    d.name = name;
    if (pt_mech_add_element(net, &d, &id, NULL) != PT_OK) abort();
    return id;
}

static int sig(pt_mech_net *net, pt_signal_def s)
{
    int id;
    if (pt_mech_add_signal(net, &s, &id, NULL) != PT_OK) abort();
    return id;
}

static void all_outputs(ctx *c, int first_only_bodies)
{
    c->n_out = 0;
    int ne = pt_mech_model_element_count(c->m);
    for (int e = 0; e < ne && c->n_out < 64; e++) {
        char name[96];
        const char *q[] = {"phi", "w", "mode"};
        for (int k = 0; k < 3; k++) {
            snprintf(name, sizeof name, "%s.%s", pt_mech_model_element_name(c->m, e), q[k]);
            if (first_only_bodies && k == 2) continue;
            if (pt_mech_model_output(c->m, name, &c->outs[c->n_out], NULL) == PT_OK && c->n_out < 64) c->n_out++;
        }
    }
}

static void coupled_clutches(void)
{
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    pt_signal_def s = pt_signal_def_default(PT_SIGNAL_SINE);
    s.amplitude = 10.0, s.freq_hz = 5.0;
    int drive = sig(net, s);
    s = pt_signal_def_default(PT_SIGNAL_SINE);
    s.amplitude = 1.0, s.freq_hz = 0.2, s.phase_rad = 1.5707963267948966;
    int u[3];
    u[0] = sig(net, s);
    s = pt_signal_def_default(PT_SIGNAL_STEP);
    s.height = 1.0, s.start_s = 0.4;
    u[1] = sig(net, s);
    s.start_s = 0.9;
    u[2] = sig(net, s);
    int j[4], c[3];
    const char *jn[] = {"J1", "J2", "J3", "J4"}, *cn[] = {"clutch1", "clutch2", "clutch3"};
    for (int i = 0; i < 4; i++) {
        pt_mech_element_def d = pt_mech_element_def_default(PT_MECH_INERTIA);
        d.inertia_kgm2 = 1.0;
        j[i] = add(net, d, jn[i]);
    }
    for (int i = 0; i < 3; i++) {
        pt_mech_element_def d = pt_mech_element_def_default(PT_MECH_CLUTCH);
        d.table_value[0] = 0.5, d.peak = 1.1, d.fn_max_n = 20.0, d.signal = u[i];
        c[i] = add(net, d, cn[i]);
    }
    pt_mech_element_def ts = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
    ts.signal = drive;
    int src = add(net, ts, "torque");
    pt_mech_connect(net, src, PT_MECH_FLANGE_A, j[0], PT_MECH_FLANGE_A, NULL);
    for (int i = 0; i < 3; i++) {
        pt_mech_connect(net, j[i], PT_MECH_FLANGE_B, c[i], PT_MECH_FLANGE_A, NULL);
        pt_mech_connect(net, c[i], PT_MECH_FLANGE_B, j[i + 1], PT_MECH_FLANGE_A, NULL);
    }
    pt_mech_set_initial(net, j[0], PT_MECH_Q_W, 10.0, NULL);
    ctx cx = {0};
    if (pt_mech_model_create(net, &cx.m, NULL) != PT_OK) abort();
    pt_mech_net_destroy(net);
    cx.opts = pt_mech_sim_opts_default();
    cx.opts.t_end_s = 1.5, cx.opts.dt_out_s = 0.0005;
    all_outputs(&cx, 0);
    cx.opts.method = PT_ODE_DP5;
    report("coupled_clutches (C API, DP5, the default)", &cx, 21);
    cx.opts.method = PT_ODE_ADAMS_FIXED_POINT;
    report("coupled_clutches (C API, CVODE Adams fixed point)", &cx, 21);
    cx.opts.method = PT_ODE_ADAMS;
    report("coupled_clutches (C API, CVODE Adams Newton)", &cx, 21);
    pt_mech_model_destroy(cx.m);
}

/* J_k = 0.1 + 0.01 k; between J_k and J_k+1 a spring-damper (c 2000, d 2) for even k, a clutch
 * (mu 0.3, peak 1.2, cgeo 0.1, fn 2000 N, engaging at 0.2 k s) for odd k; a drive torque
 * 20 + 50 sin(2 pi 2 t) on J_0; 10 s, output every 1 ms. */
static void chain(void)
{
    enum { N = 50 };
    pt_mech_net *net;
    pt_mech_net_create(&net, NULL);
    pt_signal_def s = pt_signal_def_default(PT_SIGNAL_SINE);
    s.amplitude = 50.0, s.freq_hz = 2.0, s.offset = 20.0;
    int drive = sig(net, s);
    char names[2 * N][16];
    int j[N];
    for (int k = 0; k < N; k++) {
        pt_mech_element_def d = pt_mech_element_def_default(PT_MECH_INERTIA);
        d.inertia_kgm2 = 0.1 + 0.01 * k;
        snprintf(names[k], 16, "J%d", k);
        j[k] = add(net, d, names[k]);
    }
    for (int k = 0; k + 1 < N; k++) {
        pt_mech_element_def d;
        if (k % 2 == 0) {
            d = pt_mech_element_def_default(PT_MECH_SPRING_DAMPER);
            d.stiffness = 2000.0, d.damping = 2.0;
        } else {
            pt_signal_def st = pt_signal_def_default(PT_SIGNAL_STEP);
            st.height = 1.0, st.start_s = 0.2 * k;
            d = pt_mech_element_def_default(PT_MECH_CLUTCH);
            d.table_value[0] = 0.3, d.peak = 1.2, d.cgeo = 0.1, d.fn_max_n = 2000.0, d.signal = sig(net, st);
        }
        snprintf(names[N + k], 16, "c%d", k);
        int c = add(net, d, names[N + k]);
        pt_mech_connect(net, j[k], PT_MECH_FLANGE_B, c, PT_MECH_FLANGE_A, NULL);
        pt_mech_connect(net, c, PT_MECH_FLANGE_B, j[k + 1], PT_MECH_FLANGE_A, NULL);
    }
    pt_mech_element_def ts = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
    ts.signal = drive;
    int src = add(net, ts, "drive");
    pt_mech_connect(net, src, PT_MECH_FLANGE_A, j[0], PT_MECH_FLANGE_A, NULL);
    ctx cx = {0};
    pt_diag dg = {0};
    if (pt_mech_model_create(net, &cx.m, &dg) != PT_OK) {
        fprintf(stderr, "chain: %s %s\n", dg.field, dg.reason);
        abort();
    }
    pt_mech_net_destroy(net);
    cx.opts = pt_mech_sim_opts_default();
    cx.opts.t_end_s = 10.0, cx.opts.dt_out_s = 0.001;
    all_outputs(&cx, 1);
    cx.opts.method = PT_ODE_DP5;
    report("chain of 50 inertias, 25 clutches, 24 spring-dampers, 10 s (DP5, the default)", &cx, 7);
    cx.opts.method = PT_ODE_ADAMS_FIXED_POINT;
    report("chain of 50 inertias (CVODE Adams fixed point)", &cx, 5);
    if (getenv("PT_BENCH_NEWTON")) {
        cx.opts.method = PT_ODE_ADAMS;
        report("chain of 50 inertias (CVODE Adams, Newton with a dense Jacobian)", &cx, 3);
    }
    pt_mech_model_destroy(cx.m);
}

/* every shipped example, through the file reader, with the file's options (DP5) and CVODE */
static void examples(void)
{
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/examples/mechanics", PT_SOURCE_DIR);
    DIR *dh = opendir(dir);
    if (!dh) {
        fprintf(stderr, "bench_mechanics: no %s\n", dir);
        return;
    }
    char names[32][128];
    int nf = 0;
    struct dirent *de;
    while ((de = readdir(dh)) != NULL && nf < 32) {
        size_t l = strlen(de->d_name);
        if (l > 5 && strcmp(de->d_name + l - 5, ".yaml") == 0) snprintf(names[nf++], 128, "%s", de->d_name);
    }
    closedir(dh);
    qsort(names, (size_t)nf, sizeof names[0], (int (*)(const void *, const void *))strcmp);
    for (int i = 0; i < nf; i++) {
        char path[1200];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        pt_mech_doc *doc = NULL;
        pt_diag dg = {0};
        ctx cx = {0};
        if (pt_io_mech_load(path, &doc, &dg) != PT_OK || pt_mech_doc_model(doc, &cx.m, &dg) != PT_OK) {
            fprintf(stderr, "%s: %s %s\n", names[i], dg.field, dg.reason ? dg.reason : "");
            abort();
        }
        cx.opts = pt_mech_doc_sim_opts(doc);
        cx.n_out = pt_mech_doc_output_count(doc) < 64 ? pt_mech_doc_output_count(doc) : 64;
        memcpy(cx.outs, pt_mech_doc_outputs(doc), (size_t)cx.n_out * sizeof cx.outs[0]);
        char label[200];
        snprintf(label, sizeof label, "example %s (DP5)", names[i]);
        cx.opts.method = PT_ODE_DP5;
        report(label, &cx, 21);
        snprintf(label, sizeof label, "example %s (CVODE)", names[i]);
        cx.opts.method = PT_ODE_ADAMS_FIXED_POINT;
        report(label, &cx, 11);
        pt_mech_model_destroy(cx.m);
        pt_mech_doc_destroy(doc);
    }
}

int main(void)
{
    coupled_clutches();
    if (!getenv("PT_BENCH_ONLY_CC")) chain();
    examples();
    return 0;
}
