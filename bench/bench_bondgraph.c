/* bench_bondgraph.c - the bond-graph engine: a 20-element driveline chain (a torque source, four
 * inertias on 1-junctions, three shafts as 0-junction / 1-junction pairs with a spring and,
 * for two of them, a damper) built through the C API. Lines: causality + states + structure
 * equations (pt_bg_model_create) with the linear matrices (pt_bg_model_linear), and a
 * 200-point frequency response (pt_bg_frf) of its 7 states; and the nonlinear laws: the friction
 * oscillator of examples/bondgraph/friction_oscillator.yaml (a mass on a hardening spring with
 * Coulomb friction and quadratic drag, shaken by a sine) built through the C API, simulated
 * over 4 s with 401 rows (pt_bg_simulate, DP5 at rel_tol 1e-8). Medians of repeated calls. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "benchutil.h"
#include "pt/pt_bondgraph.h"

typedef struct ctx {
    pt_bg_graph *g;
    pt_bg_output out;
    double a[64], b[8], c[8], d[1];
    double f_hz[200], mag[200], phase[200];
    int ns;
    double sum;
} ctx;

static int add(pt_bg_graph *g, pt_bg_kind kind, const char *name, double p)
{
    pt_bg_element_def d = pt_bg_element_def_default(kind);
    d.name = name;
    d.parameter = p;
    int k;
    if (pt_bg_add_element(g, &d, &k, NULL) != PT_OK) abort();
    return k;
}

static void bond(pt_bg_graph *g, int a, int b)
{
    if (pt_bg_add_bond(g, a, b, NULL, NULL) != PT_OK) abort();
}

static void build(ctx *c)
{
    static const char *const names[][6] = {{"w0", "J0", "s0", "t0", "k0", "c0"},
                                           {"w1", "J1", "s1", "t1", "k1", "c1"},
                                           {"w2", "J2", "s2", "t2", "k2", "c2"},
                                           {"w3", "J3", NULL, NULL, NULL, NULL}};
    if (pt_bg_graph_create(&c->g, NULL) != PT_OK) abort();
    int src = add(c->g, PT_BG_SE, "T", 0.0), prev = -1;
    for (int i = 0; i < 4; i++) {
        int w = add(c->g, PT_BG_J1, names[i][0], 0.0), J = add(c->g, PT_BG_I, names[i][1], 0.1 + 0.2 * i);
        bond(c->g, i == 0 ? src : prev, w);
        bond(c->g, w, J);
        if (i == 3) break;
        int s = add(c->g, PT_BG_J0, names[i][2], 0.0), t = add(c->g, PT_BG_J1, names[i][3], 0.0);
        int k = add(c->g, PT_BG_C, names[i][4], 1e-3 * (1 + i));
        bond(c->g, w, s), bond(c->g, s, t), bond(c->g, t, k);
        if (i < 2) bond(c->g, t, add(c->g, PT_BG_R, names[i][5], 0.5));
        prev = s;
    }
    if (pt_bg_graph_element_count(c->g) != 20) abort();
}

/* the friction oscillator: F -> 1 <- m, k (cubic), fr (Coulomb), dr (quadratic) */
typedef struct nl_ctx {
    pt_bg_model *m;
    pt_bg_output out[3];
    double final[3];
    double sum;
} nl_ctx;

static void build_nonlinear(nl_ctx *c)
{
    pt_bg_graph *g = NULL;
    if (pt_bg_graph_create(&g, NULL) != PT_OK) abort();
    pt_bg_element_def d = pt_bg_element_def_default(PT_BG_SE);
    d.name = "F";
    d.input = pt_signal_def_default(PT_SIGNAL_SINE);
    d.input.amplitude = 30.0;
    d.input.freq_hz = 1.5;
    int f, j;
    if (pt_bg_add_element(g, &d, &f, NULL) != PT_OK) abort();
    j = add(g, PT_BG_J1, "j1", 0.0);
    bond(g, f, j);
    d = pt_bg_element_def_default(PT_BG_I);
    d.name = "m", d.parameter = 2.0, d.initial = 0.4;
    int e;
    if (pt_bg_add_element(g, &d, &e, NULL) != PT_OK) abort();
    bond(g, j, e);
    d = pt_bg_element_def_default(PT_BG_C);
    d.name = "k", d.parameter = 1.0 / 400.0, d.initial = 0.02;
    d.law.kind = PT_BG_LAW_CUBIC, d.law.a = 2.0e5;
    if (pt_bg_add_element(g, &d, &e, NULL) != PT_OK) abort();
    bond(g, j, e);
    d = pt_bg_element_def_default(PT_BG_R);
    d.name = "fr", d.parameter = 0.5;
    d.law.kind = PT_BG_LAW_COULOMB, d.law.a = 3.0, d.law.b = 0.05;
    if (pt_bg_add_element(g, &d, &e, NULL) != PT_OK) abort();
    bond(g, j, e);
    d = pt_bg_element_def_default(PT_BG_R);
    d.name = "dr", d.parameter = 0.0;
    d.law.kind = PT_BG_LAW_QUADRATIC, d.law.a = 4.0;
    if (pt_bg_add_element(g, &d, &e, NULL) != PT_OK) abort();
    bond(g, j, e);
    if (pt_bg_model_create(g, &c->m, NULL) != PT_OK) abort();
    pt_bg_graph_destroy(g);
    if (pt_bg_model_output(c->m, "m.f", &c->out[0], NULL) != PT_OK || pt_bg_model_output(c->m, "k.e", &c->out[1], NULL) != PT_OK ||
        pt_bg_model_output(c->m, "fr.e", &c->out[2], NULL) != PT_OK)
        abort();
}

static int nl_row(void *user, double t_s, const double *v)
{
    nl_ctx *c = user;
    (void)t_s;
    c->sum += 1e-3 * v[0];
    return 0;
}

static void simulate_nonlinear(void *p)
{
    nl_ctx *c = p;
    pt_bg_sim_opts o = pt_bg_sim_opts_default();
    o.t_end_s = 4.0;
    o.dt_out_s = 0.01;
    c->sum = 0.0;
    if (pt_bg_simulate(c->m, &o, c->out, 3, nl_row, c, c->final, NULL) != PT_OK) abort();
    c->sum += c->final[0] + c->final[1] + c->final[2];
}

static void create_and_linear(void *p)
{
    ctx *c = p;
    pt_bg_model *m = NULL;
    if (pt_bg_model_create(c->g, &m, NULL) != PT_OK) abort();
    if (pt_bg_model_output(m, "k1.e", &c->out, NULL) != PT_OK) abort();
    if (pt_bg_model_linear(m, &c->out, 1, c->a, c->b, c->c, c->d, NULL) != PT_OK) abort();
    c->ns = pt_bg_model_state_count(m);
    c->sum = c->a[0] + c->b[0] + c->c[1];
    pt_bg_model_destroy(m);
}

static void frf(void *p)
{
    ctx *c = p;
    if (pt_bg_frf(c->ns, 1, c->a, c->b, c->c, c->d, 0, 0, c->f_hz, 200, c->mag, c->phase, NULL) != PT_OK) abort();
    c->sum = c->mag[0] + c->mag[199] + c->phase[100];
}

int main(void)
{
    static ctx c;
    build(&c);
    for (int i = 0; i < 200; i++) c.f_hz[i] = 0.1 * pow(1e4, i / 199.0);
    double lo, hi, med = bench_time(create_and_linear, &c, 100, 31, &lo, &hi);
    bench_report("bondgraph 20 elements: causality + states + A B C D", med, lo, hi, "us", 1e6, c.sum);
    med = bench_time(frf, &c, 20, 31, &lo, &hi);
    bench_report("bondgraph 200-point FRF, 7 states", med, lo, hi, "us", 1e6, c.sum);
    pt_bg_graph_destroy(c.g);
    static nl_ctx nl;
    build_nonlinear(&nl);
    med = bench_time(simulate_nonlinear, &nl, 1, 15, &lo, &hi);
    bench_report("bondgraph nonlinear (Coulomb, quadratic, cubic): 4 s, 401 rows, DP5", med, lo, hi, "ms", 1e3, nl.sum);
    pt_bg_model_destroy(nl.m);
    return 0;
}
