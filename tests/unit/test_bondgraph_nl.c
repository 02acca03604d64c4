/* test_bondgraph_nl.c - the bond-graph engine's nonlinear laws, modulated TF and GY, the
 * linearisation at an operating point and the energy balance of a nonlinear graph.
 *
 * Closed forms: a mass driven through an MTF by a constant force, m dv/dt = F / n(t) - b v
 * (TF law e1 = n e2), piecewise exponential for a step modulus; a table law that is a straight
 * line equals the linear R. Tolerances are stated where used: central differences of step h
 * have error h^2 |f'''| / 6 + eps |f| / h; the integrator's rel_tol scaled by the quantity.
 */
#include "testutil.h"

#include "pt/pt_bondgraph.h"
#include "pt/pt_bondgraph_io.h"
#include "pt/pt_ode.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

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
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_bg_doc_model(doc, &m, &diag) != PT_OK) fail_msg("model: %s: %s", diag.field, diag.reason);
    return m;
}

/* a mass-spring-damper with every nonlinear law: hardening spring, Coulomb and quadratic drag */
static const char *const nl_msd =
    "elements:\n"
    "  F: {type: Se, signal: {type: sine, amplitude: 30.0, freq_hz: 1.5}}\n"
    "  m: {type: I, inertia: 2.0, initial: 0.4}\n"
    "  k: {type: C, law: cubic, stiffness: 400.0, cubic: 2.0e5, initial: 0.02}\n"
    "  fr: {type: R, law: coulomb, friction: 3.0, v_reg: 0.05, resistance: 0.5}\n"
    "  dr: {type: R, law: quadratic, coefficient: 4.0}\n"
    "  j1: {type: '1'}\n"
    "bonds: [[F, j1], [j1, m], [j1, k], [j1, fr], [j1, dr]]\n";

/* the linearisation at a point equals central differences of the state function there */
static void check_linear_at_is_jacobian(const pt_bg_model *m, double t_s, const double *x0, const double *u0)
{
    int ns = pt_bg_model_state_count(m), ni = pt_bg_model_input_count(m), nb = pt_bg_model_bond_count(m);
    double a[64], b[16], x[8], u[4], xp[8], xm[8], z[128];
    assert_true(ns <= 8 && ni <= 4 && 2 * nb <= 128);
    assert_int_equal(pt_bg_model_linear_at(m, t_s, x0, u0, NULL, 0, a, b, NULL, NULL, NULL), PT_OK);
    memcpy(x, x0, (size_t)ns * sizeof *x);
    memcpy(u, u0, (size_t)ni * sizeof *u);
    for (int j = 0; j < ns + ni; j++) {
        double *v = j < ns ? &x[j] : &u[j - ns], v0 = *v, h = 1e-6 * (1.0 + fabs(v0));
        *v = v0 + h;
        pt_bg_model_eval_at(m, t_s, x, u, xp, z);
        *v = v0 - h;
        pt_bg_model_eval_at(m, t_s, x, u, xm, z);
        *v = v0;
        for (int i = 0; i < ns; i++) {
            double fd = (xp[i] - xm[i]) / (2.0 * h);
            double exact = j < ns ? a[i * ns + j] : b[i * ni + (j - ns)];
            /* h = 1e-6: truncation h^2 |f'''| / 6 with |f'''| up to ~1e5 here (the Coulomb tanh over
             * v_reg^3, the cubic spring) is ~2e-8; rounding eps |f| / h ~ 1e-9: 1e-6 relative */
            assert_near(fd, exact, 1e-6 * (1.0 + fabs(exact)));
        }
    }
}

static void test_nonlinear_linearisation_equals_jacobian(void **state)
{
    (void)state;
    pt_bg_doc *doc = parse(nl_msd);
    pt_bg_model *m = doc_model(doc);
    assert_false(pt_bg_model_is_linear(m));
    assert_int_equal(pt_bg_model_state_count(m), 2);
    const double points[3][3] = {{0.4, 0.02, 5.0}, {-0.1, -0.03, -12.0}, {0.0, 0.0, 0.0}};
    for (int p = 0; p < 3; p++) check_linear_at_is_jacobian(m, 0.0, points[p], points[p] + 2);
    /* the slope differs from point to point: the linearisation is not the same everywhere */
    double a1[4], a2[4], b[2];
    assert_int_equal(pt_bg_model_linear_at(m, 0.0, points[0], points[0] + 2, NULL, 0, a1, b, NULL, NULL, NULL), PT_OK);
    assert_int_equal(pt_bg_model_linear_at(m, 0.0, points[1], points[1] + 2, NULL, 0, a2, b, NULL, NULL, NULL), PT_OK);
    assert_true(fabs(a1[1] - a2[1]) > 1.0); /* the spring: 400 + 6e5 q^2 */
    /* pt_bg_model_linear: at the initial states and u(0) */
    double a0[4], b0[2], ai[4], bi[2], u0 = 0.0;
    assert_int_equal(pt_bg_model_linear(m, NULL, 0, a0, b0, NULL, NULL, NULL), PT_OK);
    assert_int_equal(pt_bg_model_linear_at(m, 0.0, pt_bg_model_initial_states(m), &u0, NULL, 0, ai, bi, NULL, NULL, NULL),
                     PT_OK);
    for (int i = 0; i < 4; i++) assert_true(a0[i] == ai[i]);
    pt_bg_model_destroy(m);
    pt_bg_doc_destroy(doc);
}

/* a linear graph: the linearisation is the exact A anywhere */
static void test_linear_graph_same_everywhere(void **state)
{
    (void)state;
    pt_bg_doc *doc = parse("elements:\n"
                           "  F: {type: Se, value: 1.0}\n"
                           "  m: {type: I, inertia: 2.0}\n"
                           "  k: {type: C, stiffness: 400.0}\n"
                           "  b: {type: R, resistance: 3.0}\n"
                           "  j1: {type: '1'}\n"
                           "bonds: [[F, j1], [j1, m], [j1, k], [j1, b]]\n");
    pt_bg_model *m = doc_model(doc);
    assert_true(pt_bg_model_is_linear(m));
    const double x[2] = {0.7, -0.2}, u[1] = {3.0};
    double a[4], b[2], a0[4], b0[2];
    assert_int_equal(pt_bg_model_linear(m, NULL, 0, a0, b0, NULL, NULL, NULL), PT_OK);
    assert_int_equal(pt_bg_model_linear_at(m, 0.0, x, u, NULL, 0, a, b, NULL, NULL, NULL), PT_OK);
    for (int i = 0; i < 4; i++) assert_true(a[i] == a0[i]);
    /* dp/dt = -b/m p - k q + F; dq/dt = p/m */
    assert_near(a0[0], -1.5, 1e-15), assert_near(a0[1], -400.0, 1e-12), assert_near(a0[2], 0.5, 1e-15);
    check_linear_at_is_jacobian(m, 0.0, x, u);
    pt_bg_model_destroy(m);
    pt_bg_doc_destroy(doc);
}

/* a table law that is a straight line is the linear law: the same simulation */
static double final_speed(const char *r_line)
{
    char text[1024];
    snprintf(text, sizeof text,
             "elements:\n"
             "  F: {type: Se, signal: {type: step, height: 10.0, start_s: 0.1}}\n"
             "  m: {type: I, inertia: 2.0}\n"
             "  b: %s\n"
             "  j1: {type: '1'}\n"
             "bonds: [[F, j1], [j1, m], [j1, b]]\n",
             r_line);
    pt_bg_doc *doc = parse(text);
    pt_bg_model *m = doc_model(doc);
    pt_bg_output o;
    assert_int_equal(pt_bg_model_output(m, "m.f", &o, NULL), PT_OK);
    pt_bg_sim_opts so = pt_bg_sim_opts_default();
    so.t_end_s = 1.0, so.dt_out_s = 0.1;
    double v = 0.0;
    assert_int_equal(pt_bg_simulate(m, &so, &o, 1, NULL, NULL, &v, NULL), PT_OK);
    pt_bg_model_destroy(m);
    pt_bg_doc_destroy(doc);
    return v;
}

static void test_table_law_line_is_linear(void **state)
{
    (void)state;
    double lin = final_speed("{type: R, resistance: 5.0}");
    double tab = final_speed("{type: R, law: table, points: [[-10, -50], [0, 0], [10, 50]]}");
    double closed = 10.0 / 5.0 * (1.0 - exp(-5.0 / 2.0 * 0.9)); /* v = F/b (1 - e^{-b t / m}) */
    assert_near(lin, closed, 1e-7 * closed);
    assert_near(tab, lin, 1e-9 * lin); /* same equations, same steps up to the Newton's rounding */
    /* quadratic drag, terminal speed sqrt(F / c) reached after ~10 time constants */
    double quad = final_speed("{type: R, law: quadratic, coefficient: 0.4}");
    assert_true(quad > 0.0 && quad < sqrt(10.0 / 0.4));
}

/* an MTF with a step modulus: m dv/dt = F / n(t) - b v, piecewise exponential */
static void test_mtf_step_modulus(void **state)
{
    (void)state;
    pt_bg_doc *doc = parse("elements:\n"
                           "  F: {type: Se, value: 6.0}\n"
                           "  n: {type: MTF, modulus: {type: step, offset: 1.0, height: 1.0, start_s: 0.5}}\n"
                           "  m: {type: I, inertia: 2.0}\n"
                           "  b: {type: R, resistance: 4.0}\n"
                           "  j1: {type: '1'}\n"
                           "bonds: [[F, n], [n, j1], [j1, m], [j1, b]]\n");
    pt_bg_model *m = doc_model(doc);
    assert_false(pt_bg_model_is_linear(m));
    assert_true(pt_bg_model_element_modulated(m, 1));
    pt_bg_output o;
    assert_int_equal(pt_bg_model_output(m, "m.f", &o, NULL), PT_OK);
    pt_bg_sim_opts so = pt_bg_sim_opts_default();
    so.t_end_s = 1.0, so.dt_out_s = 0.25;
    double v = 0.0;
    assert_int_equal(pt_bg_simulate(m, &so, &o, 1, NULL, NULL, &v, NULL), PT_OK);
    double tau = 2.0 / 4.0, v1 = 6.0 / 4.0 * (1.0 - exp(-0.5 / tau)); /* n = 1 to 0.5 s */
    double vinf = 6.0 / 2.0 / 4.0, expect = vinf + (v1 - vinf) * exp(-0.5 / tau);
    assert_near(v, expect, 1e-7);
    /* the linear analyses take the modulus at t = 0 (n = 1): dp/dt = F - b/m p */
    double a[1], b[1];
    assert_int_equal(pt_bg_model_linear(m, NULL, 0, a, b, NULL, NULL, NULL), PT_OK);
    assert_near(a[0], -2.0, 1e-14);
    assert_near(b[0], 1.0, 1e-14);
    pt_bg_model_destroy(m);
    pt_bg_doc_destroy(doc);
}

/* energy balance of the nonlinear graph: stored change = source work - dissipation */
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
    pt_bg_model_eval_at(m, t, y, c->u, ydot, c->z);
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

static void test_nonlinear_energy_balance(void **state)
{
    (void)state;
    pt_bg_doc *doc = parse(nl_msd);
    pt_bg_model *m = doc_model(doc);
    energy_ctx c;
    memset(&c, 0, sizeof c);
    c.m = m;
    c.ns = pt_bg_model_state_count(m);
    double y[4] = {0.4, 0.02, 0.0, 0.0};
    double e0 = pt_bg_model_stored_energy(m, y);
    /* the cubic spring's energy: k q^2 / 2 + a q^4 / 4 plus the mass's p^2 / 2m */
    assert_near(e0, 0.4 * 0.4 / 4.0 + 400.0 * 0.02 * 0.02 / 2.0 + 2.0e5 * pow(0.02, 4) / 4.0, 1e-15);
    pt_ode_opts oo = pt_ode_opts_default();
    oo.method = PT_ODE_DP5;
    oo.rel_tol = 1e-10;
    oo.abs_tol = 1e-12;
    pt_ode *ode = NULL;
    assert_int_equal(pt_ode_create(c.ns + 2, 0.0, y, energy_rhs, 0, NULL, &c, &oo, &ode, NULL), PT_OK);
    double t = 0.0;
    assert_int_equal(pt_ode_advance(ode, 3.0, &t, y, NULL, NULL, NULL), PT_OK);
    pt_ode_destroy(ode);
    double change = pt_bg_model_stored_energy(m, y) - e0, work = y[c.ns], diss = y[c.ns + 1];
    /* rel_tol 1e-10 per step on energies of order 1 J over ~1e4 steps (the Coulomb law's
     * v_reg makes the steps short): 1e-6 of the energies that flow */
    assert_near(change, work - diss, 1e-6 * (fabs(work) + fabs(diss) + 1.0));
    assert_true(diss > 1.0);
    pt_bg_model_destroy(m);
    pt_bg_doc_destroy(doc);
}

/* the laws evaluate as documented */
static void test_law_values(void **state)
{
    (void)state;
    pt_bg_law l = {PT_BG_LAW_COULOMB, 3.0, 0.1, NULL, NULL, 0};
    double s;
    assert_near(pt_bg_law_effort(&l, 0.5, 0.2, &s), 3.0 * tanh(2.0) + 0.1, 1e-15);
    assert_near(s, 3.0 * (1.0 - tanh(2.0) * tanh(2.0)) / 0.1 + 0.5, 1e-13);
    l.kind = PT_BG_LAW_QUADRATIC;
    assert_near(pt_bg_law_effort(&l, 0.0, -2.0, &s), -12.0, 1e-15);
    assert_near(s, 12.0, 1e-15);
    const double v[3] = {-1.0, 0.0, 2.0}, e[3] = {-4.0, 0.0, 2.0};
    pt_bg_law t = {PT_BG_LAW_TABLE, 0.0, 0.0, v, e, 3};
    assert_near(pt_bg_law_effort(&t, 0.0, 1.0, &s), 1.0, 1e-15);
    assert_near(s, 1.0, 1e-15);
    assert_near(pt_bg_law_effort(&t, 0.0, -3.0, &s), -12.0, 1e-15); /* the end segment continued */
    pt_bg_law_kind k;
    assert_int_equal(pt_bg_law_from_name("coulomb", &k), PT_OK);
    assert_int_equal(k, PT_BG_LAW_COULOMB);
    assert_int_equal(pt_bg_law_from_name("cubik", &k), PT_ERR_UNKNOWN_KEY);
}

/* reader errors of the new keys: one line each, at the place */
static void expect_parse_error(const char *text, pt_status status, const char *field, int line)
{
    pt_bg_doc *doc = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_io_bg_parse(text, strlen(text), "t.yaml", &doc, &diag), status);
    assert_null(doc);
    assert_string_equal(diag.field, field);
    assert_int_equal(diag.line, line);
}

static void test_reader_errors(void **state)
{
    (void)state;
    expect_parse_error("elements:\n  b: {type: R, law: coulom, friction: 1}\nbonds: []\n", PT_ERR_UNKNOWN_KEY,
                       "elements.b.law", 2);
    expect_parse_error("elements:\n  b: {type: R, law: table, points: [[0, 0], [2, 1], [1, 3]]}\nbonds: []\n",
                       PT_ERR_NOT_MONOTONIC, "elements.b.points[2]", 2);
    expect_parse_error("elements:\n  n: {type: MTF, modulus: 2.0}\nbonds: []\n", PT_ERR_TYPE, "elements.n.modulus", 2);
    expect_parse_error("elements:\n  n: {type: MGY}\nbonds: []\n", PT_ERR_MISSING, "elements.n.modulus", 2);
    expect_parse_error("elements:\n  b: {type: R, resistance: 1, friction: 2}\nbonds: []\n", PT_ERR_INVALID_ARG,
                       "elements.b.friction", 2);
    expect_parse_error("elements:\n  k: {type: C, law: coulomb}\nbonds: []\n", PT_ERR_UNKNOWN_KEY,
                       "elements.k.law", 2);
    expect_parse_error("elements:\n  b: {type: R, law: coulomb, friction: 2, v_reg: 0}\nbonds: []\n",
                       PT_ERR_OUT_OF_RANGE, "elements.b.v_reg", 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nonlinear_linearisation_equals_jacobian),
        cmocka_unit_test(test_linear_graph_same_everywhere),
        cmocka_unit_test(test_table_law_line_is_linear),
        cmocka_unit_test(test_mtf_step_modulus),
        cmocka_unit_test(test_nonlinear_energy_balance),
        cmocka_unit_test(test_law_values),
        cmocka_unit_test(test_reader_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
