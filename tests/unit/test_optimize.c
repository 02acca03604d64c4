/* Base numerics of pt_optimize.h. Golden section: the bracket shrinks by exactly g = 0.618...
 * per iteration (width w0 g^iters to round-off, 1e-12 relative), always contains the extremum
 * of a unimodal function (so the midpoint is within half the width), costs 2 + iters
 * evaluations, resolves ties as documented, and the best-point tracking keeps a feasible point
 * when part of the bracket is infeasible. The forward-difference Jacobian of
 * r_i = p0 exp(p1 t_i) - y_i against the analytic one: the truncation error is h/2 |d2r/dp2|,
 * with h = 1e-6 |p| that is ~1e-6 relative, so 1e-5 is asserted. */
#include "testutil.h"

#include <math.h>

#include "pt/pt_optimize.h"

static const double G = 0.6180339887498949;
#define HALF_PI 1.5707963267948966

typedef struct counted {
    int calls;
    double c;
} counted;

static double parabola(double x, void *user)
{
    counted *k = user;
    k->calls++;
    return (x - k->c) * (x - k->c) + 1.0;
}

static double sine(double x, void *user)
{
    counted *k = user;
    k->calls++;
    return sin(x);
}

static double flat(double x, void *user)
{
    (void)x;
    counted *k = user;
    k->calls++;
    return 3.0;
}

/* (x - 1)^2 for x <= 1, infeasible beyond */
static double walled(double x, void *user)
{
    counted *k = user;
    k->calls++;
    return x <= 1.0 ? (x - 1.0) * (x - 1.0) : (double)INFINITY;
}

static void test_golden_minimum_and_maximum(void **state)
{
    (void)state;
    for (int iters = 10; iters <= 30; iters += 10) {
        counted k = {0, 2.0};
        double a = 0.0, b = 5.0;
        double x = pt_golden_section(parabola, &k, 0, iters, &a, &b, NULL, NULL);
        double w = 5.0 * pow(G, iters);
        assert_rel(b - a, w, 1e-12 * iters);
        assert_true(a <= 2.0 && 2.0 <= b);
        assert_true(fabs(x - 2.0) <= 0.5 * w);
        assert_true(x == 0.5 * (a + b));
        assert_int_equal(k.calls, 2 + iters);
    }
    counted k = {0, 0.0};
    double a = 0.0, b = 3.0;
    double x = pt_golden_section(sine, &k, 1, 25, &a, &b, NULL, NULL);
    assert_true(a <= HALF_PI && HALF_PI <= b);
    assert_near(x, HALF_PI, 0.5 * 3.0 * pow(G, 25));
    /* ties: minimising keeps [x1, b] (ends at b), maximising keeps [a, x2] (ends at a) */
    a = 0.0, b = 1.0;
    x = pt_golden_section(flat, &k, 0, 40, &a, &b, NULL, NULL);
    assert_near(x, 1.0, 1e-8);
    a = 0.0, b = 1.0;
    x = pt_golden_section(flat, &k, 1, 40, &a, &b, NULL, NULL);
    assert_near(x, 0.0, 1e-8);
}

static void test_golden_best_point(void **state)
{
    (void)state;
    counted k = {0, 0.0};
    /* the minimum sits on the wall: the bracket closes on x = 1 from both sides, its midpoint
     * may be infeasible, the tracked best is feasible and close */
    double a = 0.0, b = 1.5, bx = 0.0, bf = walled(0.0, &k);
    double x = pt_golden_section(walled, &k, 0, 40, &a, &b, &bx, &bf);
    assert_true(a <= 1.0 && 1.0 <= b);
    assert_true(fabs(x - 1.0) < 1e-7);
    assert_true(bx <= 1.0);
    assert_true(isfinite(bf) && bf == walled(bx, &k));
    assert_true(1.0 - bx < 1e-7);
    /* a caller's point better than every interior point stays */
    a = 0.0, b = 5.0;
    counted p = {0, 2.0};
    bx = 2.0;
    bf = 0.5; /* below the parabola's minimum 1 */
    pt_golden_section(parabola, &p, 0, 20, &a, &b, &bx, &bf);
    assert_true(bx == 2.0 && bf == 0.5);
    /* strictly better only: on a flat function the caller's point wins the ties */
    for (int mx = 0; mx <= 1; mx++) {
        a = 0.0, b = 1.0;
        bx = -5.0;
        bf = 3.0;
        pt_golden_section(flat, &p, mx, 10, &a, &b, &bx, &bf);
        assert_true(bx == -5.0);
    }
    /* maximising, from -INFINITY: the best is an evaluated point near the peak */
    a = 0.0, b = 3.0;
    bx = -1.0;
    bf = -(double)INFINITY;
    pt_golden_section(sine, &p, 1, 30, &a, &b, &bx, &bf);
    assert_true(bf == sin(bx));
    assert_near(bx, HALF_PI, 1e-5);
}

typedef struct expo {
    const double *t, *y;
    int n, fail;
} expo;

static int expo_residuals(const double *p, double *r, void *user)
{
    const expo *e = user;
    if (e->fail) return 7;
    for (int i = 0; i < e->n; i++) r[i] = p[0] * exp(p[1] * e->t[i]) - e->y[i];
    return 0;
}

static void test_jacobian_fd(void **state)
{
    (void)state;
    enum { N = 6 };
    double t[N], y[N];
    for (int i = 0; i < N; i++) {
        t[i] = 0.5 * i;
        y[i] = 2.0 * exp(-0.3 * t[i]) + 0.01 * (i % 2);
    }
    expo e = {t, y, N, 0};
    const double p[2] = {1.7, -0.25};
    double r0[N], h[2], pw[2], rw[N], jac[N * 2];
    expo_residuals(p, r0, &e);
    for (int k = 0; k < 2; k++) h[k] = 1e-6 * (fabs(p[k]) + 1e-3);
    assert_int_equal(pt_lsq_jacobian_fd(expo_residuals, &e, N, 2, p, r0, h, pw, rw, jac), 0);
    for (int i = 0; i < N; i++) {
        double d0 = exp(p[1] * t[i]), d1 = p[0] * t[i] * exp(p[1] * t[i]);
        assert_rel(jac[i * 2 + 0], d0, 1e-5);
        if (i == 0)
            assert_near(jac[i * 2 + 1], 0.0, 1e-9);
        else
            assert_rel(jac[i * 2 + 1], d1, 1e-5);
    }
    assert_true(pw[0] == p[0] && pw[1] == p[1]); /* the scratch ends at p */
    e.fail = 1;
    assert_int_equal(pt_lsq_jacobian_fd(expo_residuals, &e, N, 2, p, r0, h, pw, rw, jac), 7);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_golden_minimum_and_maximum),
        cmocka_unit_test(test_golden_best_point),
        cmocka_unit_test(test_jacobian_fd),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
