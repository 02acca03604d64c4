/* test_bondgraph.c - the bond-graph engine against closed forms and properties.
 *
 * Sources: Karnopp, Margolis & Rosenberg, "System Dynamics" (the mass-spring-damper state
 * equations dp/dt = F - (b/m) p - k q, dq/dt = p/m; SCAP); MODELS 6.3 (two inertias on a shaft:
 * w_n = sqrt(k (J1 + J2) / (J1 J2)) and the shaft-torque response J2 (k + j w c) /
 * (-w^2 J1 J2 + (k + j w c)(J1 + J2)); the three-inertia chain's quadratic in w^2); the DC motor's
 * steady speed K V / (R b + K^2). Tolerances: 1e-12 relative for matrix entries built from a few
 * divisions (a handful of roundings of O(1) numbers), 1e-9 for eigenvalues (dgeev's backward
 * error is about n eps |A|, |A| up to 1e4 here), and the integrator's tolerance scaled by the
 * size of the quantity for simulated values.
 */
#include "testutil.h"

#include "pt/pt_alloc.h"
#include "pt/pt_bondgraph.h"
#include "pt/pt_bondgraph_io.h"
#include "pt/pt_ode.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- building graphs -------------------------------------------------------------------- */

static int add(pt_bg_graph *g, pt_bg_kind kind, const char *name, double parameter)
{
    pt_bg_element_def d = pt_bg_element_def_default(kind);
    d.name = name;
    d.parameter = parameter;
    int k = -1;
    assert_int_equal(pt_bg_add_element(g, &d, &k, NULL), PT_OK);
    return k;
}

static void bond(pt_bg_graph *g, int from, int to) { assert_int_equal(pt_bg_add_bond(g, from, to, NULL, NULL), PT_OK); }

static pt_bg_model *compile(pt_bg_graph *g)
{
    pt_bg_model *m = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_bg_model_create(g, &m, &diag);
    if (st != PT_OK) fail_msg("model create: %s %s", diag.field, diag.reason ? diag.reason : "");
    pt_bg_graph_destroy(g);
    return m;
}

/* Se - 1 - {I m, C 1/k, R b}; the KMR example */
static pt_bg_model *msd(double m_kg, double k_npm, double b_nspm)
{
    pt_bg_graph *g = NULL;
    assert_int_equal(pt_bg_graph_create(&g, NULL), PT_OK);
    int f = add(g, PT_BG_SE, "F", 0), j = add(g, PT_BG_J1, "j1", 0);
    int m = add(g, PT_BG_I, "m", m_kg), k = add(g, PT_BG_C, "k", 1.0 / k_npm), b = add(g, PT_BG_R, "b", b_nspm);
    bond(g, f, j), bond(g, j, m), bond(g, j, k), bond(g, j, b);
    return compile(g);
}

/* T - 1(w1){J1} - 0(shaft) - 1(twist){k, c}, 0(shaft) - 1(w2){J2} */
static pt_bg_model *two_inertias(double j1, double j2, double k, double c)
{
    pt_bg_graph *g = NULL;
    assert_int_equal(pt_bg_graph_create(&g, NULL), PT_OK);
    int t = add(g, PT_BG_SE, "T", 0), w1 = add(g, PT_BG_J1, "w1", 0), J1 = add(g, PT_BG_I, "J1", j1);
    int sh = add(g, PT_BG_J0, "shaft", 0), dw = add(g, PT_BG_J1, "dw", 0), kk = add(g, PT_BG_C, "k", 1.0 / k);
    int cc = add(g, PT_BG_R, "c", c), w2 = add(g, PT_BG_J1, "w2", 0), J2 = add(g, PT_BG_I, "J2", j2);
    bond(g, t, w1), bond(g, w1, J1), bond(g, w1, sh), bond(g, sh, dw), bond(g, dw, kk), bond(g, dw, cc);
    bond(g, sh, w2), bond(g, w2, J2);
    return compile(g);
}

typedef struct lin {
    int ns, ni;
    double a[64], b[16], c[16], d[4], re[8], im[8];
} lin;

static lin linear_of(const pt_bg_model *m, const pt_bg_output *outs, int n_out)
{
    lin l;
    memset(&l, 0, sizeof l);
    l.ns = pt_bg_model_state_count(m);
    l.ni = pt_bg_model_input_count(m);
    assert_true(l.ns <= 8 && l.ni <= 2 && n_out <= 2);
    assert_int_equal(pt_bg_model_linear(m, outs, n_out, l.a, l.b, l.c, l.d, NULL), PT_OK);
    assert_int_equal(pt_bg_eigenvalues(l.ns, l.a, l.re, l.im, NULL), PT_OK);
    return l;
}

static pt_bg_output output(const pt_bg_model *m, const char *name)
{
    pt_bg_output o;
    assert_int_equal(pt_bg_model_output(m, name, &o, NULL), PT_OK);
    return o;
}

/* ---- closed forms ----------------------------------------------------------------------- */

static void test_msd_matrices_and_mode(void **state)
{
    (void)state;
    double mk = 2.0, k = 1000.0, b = 5.0;
    pt_bg_model *m = msd(mk, k, b);
    assert_int_equal(pt_bg_model_state_count(m), 2);
    assert_string_equal(pt_bg_model_state_name(m, 0), "p_m");
    assert_string_equal(pt_bg_model_state_name(m, 1), "q_k");
    pt_bg_output y = output(m, "m.f");
    lin l = linear_of(m, &y, 1);
    /* dp/dt = F - (b/m) p - k q, dq/dt = p/m; y = p/m */
    const double a_ref[4] = {-b / mk, -k, 1.0 / mk, 0.0}, b_ref[2] = {1.0, 0.0}, c_ref[2] = {1.0 / mk, 0.0};
    for (int i = 0; i < 4; i++) assert_near(l.a[i], a_ref[i], 1e-12 * (1.0 + fabs(a_ref[i])));
    for (int i = 0; i < 2; i++) assert_near(l.b[i], b_ref[i], 1e-12);
    for (int i = 0; i < 2; i++) assert_near(l.c[i], c_ref[i], 1e-12);
    assert_near(l.d[0], 0.0, 1e-15);
    double f_hz, zeta;
    assert_true(l.im[1] > 0.0);
    pt_bg_mode(l.re[1], l.im[1], &f_hz, &zeta);
    assert_rel(f_hz * 2.0 * PT_PI, sqrt(k / mk), 1e-9);
    assert_rel(zeta, b / (2.0 * sqrt(k * mk)), 1e-9);
    pt_bg_model_destroy(m);
}

static void test_two_inertias_mode_and_frf(void **state)
{
    (void)state;
    double j1 = 0.2, j2 = 1.5, k = 5000.0, c = 2.0;
    pt_bg_model *m = two_inertias(j1, j2, k, c);
    pt_bg_output y = output(m, "k.e"); /* the shaft's spring torque */
    /* the shaft torque is spring plus damper: the 0-junction's effort */
    pt_bg_output ys = output(m, "shaft.e");
    pt_bg_output outs[2] = {y, ys};
    lin l = linear_of(m, outs, 2);
    /* undamped frequency from the damped pair: |lambda| = w_n of the two-mass oscillator */
    int pair = -1;
    for (int i = 0; i < l.ns; i++)
        if (l.im[i] > 0.0) pair = i;
    assert_true(pair >= 0);
    double f_hz, zeta;
    pt_bg_mode(l.re[pair], l.im[pair], &f_hz, &zeta);
    double wn = sqrt(k * (j1 + j2) / (j1 * j2));
    assert_rel(2.0 * PT_PI * f_hz, wn, 1e-9);
    /* the rigid-body mode at 0 */
    int zero = 0;
    for (int i = 0; i < l.ns; i++) zero += fabs(l.re[i]) < 1e-9 * wn && l.im[i] == 0.0;
    assert_int_equal(zero, 1);
    /* FRF shaft torque / input torque: MODELS 6.3 closed form at a few frequencies */
    double f[4] = {0.01, 5.0, 26.0, 80.0}, mag[4], ph[4];
    assert_int_equal(pt_bg_frf(l.ns, l.ni, l.a, l.b, l.c, l.d, 0, 1, f, 4, mag, ph, NULL), PT_OK);
    for (int i = 0; i < 4; i++) {
        double w = 2.0 * PT_PI * f[i];
        /* H = N / D with N = j2 (k + j w c), D = -w^2 j1 j2 + (k + j w c)(j1 + j2) */
        double nr = j2 * k, ni = j2 * w * c, dr = -w * w * j1 * j2 + k * (j1 + j2), di = w * c * (j1 + j2);
        double dd = dr * dr + di * di, hr = (nr * dr + ni * di) / dd, hi = (ni * dr - nr * di) / dd;
        assert_rel(mag[i], hypot(hr, hi), 1e-9);
        assert_near(ph[i], atan2(hi, hr) * 180.0 / PT_PI, 1e-7);
    }
    assert_rel(mag[0], j2 / (j1 + j2), 1e-6); /* static value; 0.01 Hz is (w/w_n)^2 ~ 1e-8 away */
    pt_bg_model_destroy(m);
}

/* the chain of MODELS 6.2 undamped: the two non-zero frequencies from the quadratic of 6.3 */
static void test_three_inertia_quadratic(void **state)
{
    (void)state;
    double je = 0.25, kc = 800.0, jg = 0.05, n = 10.0, ks = 12000.0, jv = 120.0;
    pt_bg_graph *g = NULL;
    assert_int_equal(pt_bg_graph_create(&g, NULL), PT_OK);
    int te = add(g, PT_BG_SE, "Te", 0), we = add(g, PT_BG_J1, "we", 0), Je = add(g, PT_BG_I, "Je", je);
    int tc = add(g, PT_BG_J0, "tc", 0), Kc = add(g, PT_BG_C, "kc", 1.0 / kc), wg = add(g, PT_BG_J1, "wg", 0);
    int Jg = add(g, PT_BG_I, "Jg", jg), gear = add(g, PT_BG_TF, "gear", 1.0 / n), ts = add(g, PT_BG_J0, "ts", 0);
    int Ks = add(g, PT_BG_C, "ks", 1.0 / ks), wv = add(g, PT_BG_J1, "wv", 0), Jv = add(g, PT_BG_I, "Jv", jv);
    bond(g, te, we), bond(g, we, Je), bond(g, we, tc), bond(g, tc, Kc), bond(g, tc, wg), bond(g, wg, Jg);
    bond(g, wg, gear), bond(g, gear, ts), bond(g, ts, Ks), bond(g, ts, wv), bond(g, wv, Jv);
    pt_bg_model *m = compile(g);
    assert_int_equal(pt_bg_model_state_count(m), 5);
    lin l = linear_of(m, NULL, 0);
    double ksp = ks / (n * n), jvp = jv / (n * n);
    double sum = kc / je + kc / jg + ksp / jg + ksp / jvp, prod = kc * ksp * (je + jg + jvp) / (je * jg * jvp);
    double disc = sqrt(sum * sum - 4.0 * prod);
    double w_lo = sqrt((sum - disc) / 2.0), w_hi = sqrt((sum + disc) / 2.0);
    /* sorted by modulus: 0, then the pair of w_lo, then the pair of w_hi (undamped: re = 0) */
    assert_near(hypot(l.re[0], l.im[0]), 0.0, 1e-9 * w_hi);
    assert_rel(l.im[2], w_lo, 1e-9);
    assert_rel(l.im[4], w_hi, 1e-9);
    for (int i = 0; i < 5; i++) assert_near(l.re[i], 0.0, 1e-9 * w_hi);
    pt_bg_model_destroy(m);
}

static pt_bg_doc *parse(const char *text)
{
    pt_bg_doc *doc = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_io_bg_parse(text, strlen(text), "test.yaml", &doc, &diag);
    if (st != PT_OK) fail_msg("parse: %s:%d:%d: %s: %s", diag.file, diag.line, diag.column, diag.field, diag.reason);
    return doc;
}

static pt_bg_model *doc_model(const pt_bg_doc *doc)
{
    pt_bg_model *m = NULL;
    assert_int_equal(pt_bg_doc_model(doc, &m, NULL), PT_OK);
    return m;
}

static pt_bg_model *load_example(const char *name, pt_bg_doc **doc_out)
{
    char path[256];
    snprintf(path, sizeof path, "examples/bondgraph/%s", name);
    pt_bg_doc *doc = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_io_bg_load(pt_test_path(path), &doc, &diag) != PT_OK) fail_msg("%s: %s", path, diag.reason);
    pt_bg_model *m = doc_model(doc);
    if (doc_out)
        *doc_out = doc;
    else
        pt_bg_doc_destroy(doc);
    return m;
}

/* DC motor: the simulated steady speed and the linear model's DC gain against K V / (R b + K^2) */
static void test_dc_motor_steady_speed(void **state)
{
    (void)state;
    pt_bg_doc *doc = NULL;
    pt_bg_model *m = load_example("dc_motor.yaml", &doc);
    double v = 12.0, ra = 1.0, k = 0.05, b = 1.0e-5;
    double w_ref = k * v / (ra * b + k * k);
    pt_bg_output w = output(m, "J.f");
    pt_bg_sim_opts o = pt_bg_sim_opts_default();
    o.t_end_s = 0.5; /* the slow time constant is 1/134 s: e^-67 left */
    o.dt_out_s = 0.01;
    double final = 0.0;
    assert_int_equal(pt_bg_simulate(m, &o, &w, 1, NULL, NULL, &final, NULL), PT_OK);
    assert_rel(final, w_ref, 1e-6); /* rel_tol 1e-8 per step over ~ hundreds of steps */
    /* DC gain -C A^-1 B: solve A x = -B (2 x 2) */
    lin l = linear_of(m, &w, 1);
    double det = l.a[0] * l.a[3] - l.a[1] * l.a[2];
    double x0 = (-l.b[0] * l.a[3] + l.b[1] * l.a[1]) / det, x1 = (-l.a[0] * l.b[1] + l.a[2] * l.b[0]) / det;
    assert_rel((l.c[0] * x0 + l.c[1] * x1) * v, w_ref, 1e-12);
    pt_bg_model_destroy(m);
    pt_bg_doc_destroy(doc);
}

/* ---- properties ------------------------------------------------------------------------- */

static const char *const examples[] = {"mass_spring_damper.yaml", "dc_motor.yaml", "two_inertia_shaft.yaml",
                                       "driveline_3inertia.yaml", "resistor_loop.yaml"};

/* passive graphs (positive R, I, C): no eigenvalue in the right half-plane beyond roundoff */
static void test_passive_no_unstable_eigenvalue(void **state)
{
    (void)state;
    for (size_t e = 0; e < sizeof examples / sizeof examples[0]; e++) {
        pt_bg_model *m = load_example(examples[e], NULL);
        lin l = linear_of(m, NULL, 0);
        double scale = 0.0;
        for (int i = 0; i < l.ns; i++) scale = fmax(scale, hypot(l.re[i], l.im[i]));
        for (int i = 0; i < l.ns; i++)
            if (l.re[i] > 1e-12 * scale) fail_msg("%s: eigenvalue %g%+gj", examples[e], l.re[i], l.im[i]);
        pt_bg_model_destroy(m);
    }
}

/* A and B equal central differences of the state function at an operating point (the state
 * function is linear, so the differences are exact up to roundoff: 1e-7 relative) */
static void test_linear_equals_jacobian(void **state)
{
    (void)state;
    for (size_t e = 0; e < sizeof examples / sizeof examples[0]; e++) {
        pt_bg_model *m = load_example(examples[e], NULL);
        lin l = linear_of(m, NULL, 0);
        int ns = l.ns, ni = l.ni, nb = pt_bg_model_bond_count(m);
        double x[8], u[2], xp[8], xm[8], z[64];
        assert_true(2 * nb <= 64);
        for (int i = 0; i < ns; i++) x[i] = 0.3 + 0.1 * i;
        for (int i = 0; i < ni; i++) u[i] = 2.0 - i;
        for (int j = 0; j < ns + ni; j++) {
            double *v = j < ns ? &x[j] : &u[j - ns], v0 = *v, h = 1e-4 * (1.0 + fabs(v0));
            *v = v0 + h;
            pt_bg_model_eval(m, x, u, xp, z);
            *v = v0 - h;
            pt_bg_model_eval(m, x, u, xm, z);
            *v = v0;
            for (int i = 0; i < ns; i++) {
                double fd = (xp[i] - xm[i]) / (2.0 * h);
                double exact = j < ns ? l.a[i * ns + j] : l.b[i * ni + (j - ns)];
                assert_near(fd, exact, 1e-7 * (1.0 + fabs(exact)));
            }
        }
        pt_bg_model_destroy(m);
    }
}

/* energy balance: stored energy change = source work - R dissipation, integrated alongside */
typedef struct energy_ctx {
    const pt_bg_model *m;
    int ns;
    double z[64], u[2];
} energy_ctx;

static int energy_rhs(double t, const double *y, double *ydot, void *user)
{
    energy_ctx *c = user;
    const pt_bg_model *m = c->m;
    pt_bg_model_inputs(m, t, c->u);
    pt_bg_model_eval(m, y, c->u, ydot, c->z);
    int nb = pt_bg_model_bond_count(m);
    double src = 0.0, diss = 0.0;
    for (int b = 0; b < nb; b++) {
        int from, to;
        pt_bg_model_bond_ends(m, b, &from, &to);
        double p = c->z[b] * c->z[nb + b]; /* power from -> to */
        for (int end = 0; end < 2; end++) {
            int k = end ? to : from;
            double into = end ? p : -p;
            pt_bg_kind kind = pt_bg_model_element_kind(m, k);
            if (kind == PT_BG_SE || kind == PT_BG_SF) src -= into;
            if (kind == PT_BG_R) diss += into;
        }
    }
    ydot[c->ns] = src;
    ydot[c->ns + 1] = diss;
    return 0;
}

static double stored(const pt_bg_model *m, const double *x)
{
    double e = 0.0;
    for (int i = 0; i < pt_bg_model_state_count(m); i++) {
        int k = pt_bg_model_state_element(m, i);
        e += x[i] * x[i] / (2.0 * pt_bg_model_element_parameter(m, k)); /* p^2/2I, q^2/2C */
    }
    return e;
}

static void test_energy_balance(void **state)
{
    (void)state;
    const char *text = "elements:\n"
                       "  F: {type: Se, signal: {type: sine, amplitude: 3.0, freq_hz: 2.0}}\n"
                       "  V: {type: Sf, value: 0.2}\n"
                       "  m: {type: I, inertia: 2.0, initial: 0.5}\n"
                       "  k: {type: C, stiffness: 400.0, initial: 0.01}\n"
                       "  b: {type: R, resistance: 1.5}\n"
                       "  b2: {type: R, resistance: 4.0}\n"
                       "  j1: {type: '1'}\n"
                       "  j0: {type: '0'}\n"
                       "  g: {type: GY, modulus: 0.7}\n"
                       "  J: {type: I, inertia: 0.3}\n"
                       "  jw: {type: '1'}\n"
                       "bonds: [[F, j1], [j1, m], [j1, j0], [j0, k], [j0, b2], [V, j0], [j1, b], [j1, g], [g, jw], "
                       "[jw, J]]\n";
    pt_bg_doc *doc = parse(text);
    pt_bg_model *m = doc_model(doc);
    energy_ctx c;
    memset(&c, 0, sizeof c);
    c.m = m;
    c.ns = pt_bg_model_state_count(m);
    assert_int_equal(c.ns, 3);
    double y[5] = {0.5, 0.01, 0.0, 0.0, 0.0};
    double e0 = stored(m, y);
    pt_ode_opts oo = pt_ode_opts_default();
    oo.method = PT_ODE_DP5;
    oo.rel_tol = 1e-10;
    oo.abs_tol = 1e-12;
    pt_ode *ode = NULL;
    assert_int_equal(pt_ode_create(c.ns + 2, 0.0, y, energy_rhs, 0, NULL, &c, &oo, &ode, NULL), PT_OK);
    double t = 0.0;
    assert_int_equal(pt_ode_advance(ode, 3.0, &t, y, NULL, NULL, NULL), PT_OK);
    pt_ode_destroy(ode);
    double change = stored(m, y) - e0, work = y[c.ns], diss = y[c.ns + 1];
    /* rel_tol 1e-10 on terms of order 1 J over ~1e3 steps */
    assert_near(change, work - diss, 1e-7 * (fabs(work) + fabs(diss) + 1.0));
    assert_true(diss > 0.1); /* the test exercises dissipation */
    pt_bg_model_destroy(m);
    pt_bg_doc_destroy(doc);
}

/* ---- causality cases -------------------------------------------------------------------- */

static void test_derivative_causality_named(void **state)
{
    (void)state;
    pt_bg_model *m = load_example("rigid_gear_derivative.yaml", NULL);
    assert_int_equal(pt_bg_model_derivative_count(m), 1);
    assert_string_equal(pt_bg_model_element_name(m, pt_bg_model_derivative_element(m, 0)), "J2");
    assert_int_equal(pt_bg_model_state_count(m), 1);
    /* rigidly tied through the gear: folded in, J = J1 + n^2 J2 (f2 = n f1, TF modulus n = 3) */
    assert_true(pt_bg_model_has_equations(m));
    assert_true(pt_bg_model_simplified(m));
    const double n = 3.0, j1 = 0.1, j2 = 0.9, b = 0.2, jeq = j1 + n * n * j2;
    assert_near(pt_bg_model_mass_matrix(m, 0, 0), jeq, 1e-14);
    pt_bg_output outs[3] = {output(m, "J2.f"), output(m, "J2.e"), output(m, "J1.f")};
    double a[1], bb[1], c[3], d[3];
    assert_int_equal(pt_bg_model_linear(m, outs, 3, a, bb, c, d, NULL), PT_OK);
    assert_near(a[0], -b * n * n / jeq, 1e-14); /* dp/dt = T - b n^2 f1, f1 = p / Jeq */
    assert_near(bb[0], 1.0, 1e-14);
    assert_near(c[0], n / jeq, 1e-14);          /* J2.f = n f1 */
    assert_near(c[2], 1.0 / jeq, 1e-14);
    /* J2's own effort is J2 df2/dt = J2 n (T - b n^2 f1) / Jeq: per unit torque J2 n / Jeq */
    assert_near(d[1], j2 * n / jeq, 1e-14);
    /* simulated: the steady speed T / (b n^2) and the energy of both inertias */
    pt_bg_sim_opts so = pt_bg_sim_opts_default();
    so.t_end_s = 400.0, so.dt_out_s = 10.0;
    double fin[3];
    assert_int_equal(pt_bg_simulate(m, &so, outs, 3, NULL, NULL, fin, NULL), PT_OK);
    assert_near(fin[2], 10.0 / (b * n * n), 1e-6); /* 400 s is 90 time constants of Jeq / (b n^2) */
    assert_near(fin[0], n * fin[2], 1e-9);
    double p = jeq * fin[2];
    assert_near(pt_bg_model_stored_energy(m, &p), 0.5 * j1 * fin[2] * fin[2] + 0.5 * j2 * fin[0] * fin[0], 1e-9);
    pt_bg_model_destroy(m);
    /* an inertia driven by a flow source: its flow depends on the input, not simplified */
    m = load_example("flow_driven_inertia.yaml", NULL);
    assert_int_equal(pt_bg_model_derivative_count(m), 1);
    assert_false(pt_bg_model_has_equations(m));
    assert_false(pt_bg_model_simplified(m));
    assert_non_null(strstr(pt_bg_model_derivative_note(m), "depends on V"));
    assert_int_equal(pt_bg_model_linear(m, NULL, 0, a, a, NULL, NULL, NULL), PT_ERR_UNSUPPORTED);
    pt_bg_model_destroy(m);
}

static void test_algebraic_loop_named_and_solved(void **state)
{
    (void)state;
    pt_bg_model *m = load_example("resistor_loop.yaml", NULL);
    assert_int_equal(pt_bg_model_loop_count(m), 1);
    assert_int_equal(pt_bg_model_loop_size(m, 0), 2);
    assert_string_equal(pt_bg_model_element_name(m, pt_bg_model_loop_element(m, 0, 0)), "R1");
    assert_string_equal(pt_bg_model_element_name(m, pt_bg_model_loop_element(m, 0, 1)), "R2");
    /* dp/dt = (R2 F - R1 R2 p / m) / (R1 + R2) */
    lin l = linear_of(m, NULL, 0);
    assert_near(l.a[0], -2.0 * 3.0 / 5.0, 1e-12);
    assert_near(l.b[0], 3.0 / 5.0, 1e-12);
    pt_bg_model_destroy(m);
}

static void test_no_loop_in_plain_graphs(void **state)
{
    (void)state;
    pt_bg_model *m = msd(1.0, 1.0, 1.0);
    assert_int_equal(pt_bg_model_loop_count(m), 0);
    assert_int_equal(pt_bg_model_derivative_count(m), 0);
    /* the causal strokes of the KMR example: F sets the effort; the I receives it; C and R set it */
    const char *setter[4] = {"F", "j1", "k", "b"};
    for (int b = 0; b < 4; b++)
        assert_string_equal(pt_bg_model_element_name(m, pt_bg_model_bond_effort_from(m, b)), setter[b]);
    pt_bg_model_destroy(m);
}

static void expect_create_error(const char *text, pt_status status, const char *field, const char *got)
{
    pt_bg_doc *doc = parse(text);
    pt_bg_model *m = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_bg_doc_model(doc, &m, &diag), status);
    assert_null(m);
    assert_string_equal(diag.field, field);
    if (got) assert_string_equal(diag.got_text, got);
    assert_true(diag.line > 0);
    pt_bg_doc_destroy(doc);
}

static void test_conflicts_and_structure_errors(void **state)
{
    (void)state;
    /* two effort sources on one 0-junction */
    expect_create_error("elements: {E1: {type: Se}, E2: {type: Se}, j: {type: '0'}, c: {type: C, compliance: 1}}\n"
                        "bonds: [[E1, j], [E2, j], [j, c]]\n",
                        PT_ERR_INFEASIBLE, "bonds[1]", "E2");
    /* two flow sources on one 1-junction */
    expect_create_error("elements: {S1: {type: Sf}, S2: {type: Sf}, j: {type: '1'}, r: {type: R, resistance: 1}}\n"
                        "bonds: [[S1, j], [S2, j], [j, r]]\n",
                        PT_ERR_INFEASIBLE, "bonds[1]", "S2");
    /* a junction with one bond */
    expect_create_error("elements: {E: {type: Se}, j: {type: '1'}, m: {type: I, inertia: 1}, j2: {type: '0'}}\n"
                        "bonds: [[E, j], [j, m], [j, j2]]\n",
                        PT_ERR_INVALID_ARG, "elements.j2", NULL);
    /* a TF with both bonds pointing in */
    expect_create_error("elements: {E: {type: Se}, t: {type: TF, modulus: 2}, m: {type: I, inertia: 1}}\n"
                        "bonds: [[E, t], [m, t]]\n",
                        PT_ERR_INVALID_ARG, "elements.t", NULL);
}

static void test_reader_errors(void **state)
{
    (void)state;
    struct {
        const char *text, *field, *hint;
        int line;
    } cases[] = {
        {"elements: {m: {type: I, inertai: 1}}\nbonds: []\n", "elements.m.inertai", "did you mean 'inertia'?", 1},
        {"elements: {m: {type: Ii, inertia: 1}}\nbonds: []\n", "elements.m.type", "did you mean 'I'?", 1},
        {"elements:\n  m: {type: I, inertia: 1}\n  j: {type: '1'}\nbonds:\n  - [m, j]\n  - [j, mm]\n", "bonds[1]",
         "did you mean 'm'?", 6},
        {"elements: {b: {type: R, resistance: -1}}\nbonds: []\n", "elements.b.resistance", NULL, 1},
        {"elements: {k: {type: C, compliance: 1, stiffness: 2}}\nbonds: []\n", "elements.k", NULL, 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        pt_bg_doc *doc = NULL;
        pt_diag diag;
        pt_diag_clear(&diag);
        assert_int_not_equal(pt_io_bg_parse(cases[i].text, strlen(cases[i].text), "t.yaml", &doc, &diag), PT_OK);
        assert_null(doc);
        assert_string_equal(diag.field, cases[i].field);
        assert_int_equal(diag.line, cases[i].line);
        if (cases[i].hint) assert_string_equal(diag.hint, cases[i].hint);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_msd_matrices_and_mode),
        cmocka_unit_test(test_two_inertias_mode_and_frf),
        cmocka_unit_test(test_three_inertia_quadratic),
        cmocka_unit_test(test_dc_motor_steady_speed),
        cmocka_unit_test(test_passive_no_unstable_eigenvalue),
        cmocka_unit_test(test_linear_equals_jacobian),
        cmocka_unit_test(test_energy_balance),
        cmocka_unit_test(test_derivative_causality_named),
        cmocka_unit_test(test_algebraic_loop_named_and_solved),
        cmocka_unit_test(test_no_loop_in_plain_graphs),
        cmocka_unit_test(test_conflicts_and_structure_errors),
        cmocka_unit_test(test_reader_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
