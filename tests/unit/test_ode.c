/* The ODE layer. CVODE: exponential decay and a harmonic oscillator against their closed forms,
 * tolerance-driven convergence (tighter tolerance, smaller error), and event location on a
 * falling body (t = sqrt(2 h / g) to 1e-8 s).
 * DP5 (PT_ODE_DP5): convergence order on y' = -y and on the oscillator (fixed steps: the global
 * error of a 5th-order method falls 2^5 = 32 times per halving; 4.5..5.5 is asserted, the
 * asymptotic range being reached at these steps), tolerance-driven accuracy, event location on
 * the falling body (the solution is quadratic, so the 4th-order dense output is exact and the
 * root is found to the Illinois tolerance, 1e-13 of a step; 1e-10 s is asserted), the
 * step-limit hook, states outside the error control, the recoverable right-hand-side error
 * (> 0: retry with a smaller step), reinit giving the same bits twice, and agreement with CVODE
 * (whose counts add up over resets as DP5's). */
#include "testutil.h"

#include <math.h>

#include "pt/pt_ode.h"

static int decay(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    ydot[0] = -*(const double *)user * y[0];
    return 0;
}

static void test_decay_convergence(void **state)
{
    (void)state;
    double k = 0.7, err_prev = INFINITY;
    for (int p = 4; p <= 10; p += 2) {
        pt_ode_opts o = pt_ode_opts_default();
        o.rel_tol = pow(10.0, -p);
        o.abs_tol = o.rel_tol * 1e-3;
        double y0 = 2.0, y[1], t;
        pt_ode *ode;
        assert_int_equal(pt_ode_create(1, 0.0, &y0, decay, 0, NULL, &k, &o, &ode, NULL), PT_OK);
        assert_int_equal(pt_ode_advance(ode, 5.0, &t, y, NULL, NULL, NULL), PT_OK);
        double err = fabs(y[0] - 2.0 * exp(-k * 5.0));
        assert_true(err < 50.0 * o.rel_tol);
        assert_true(err < err_prev);
        err_prev = err;
        pt_ode_destroy(ode);
    }
}

static int oscillator(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    double w = *(const double *)user;
    ydot[0] = y[1];
    ydot[1] = -w * w * y[0];
    return 0;
}

static void test_oscillator_bdf(void **state)
{
    (void)state;
    double w = 3.0, y0[2] = {1.0, 0.0}, y[2], t;
    pt_ode_opts o = pt_ode_opts_default();
    o.method = PT_ODE_BDF;
    o.rel_tol = 1e-10;
    o.abs_tol = 1e-12;
    pt_ode *ode;
    assert_int_equal(pt_ode_create(2, 0.0, y0, oscillator, 0, NULL, &w, &o, &ode, NULL), PT_OK);
    for (double tout = 0.5; tout <= 4.0; tout += 0.5) {
        assert_int_equal(pt_ode_advance(ode, tout, &t, y, NULL, NULL, NULL), PT_OK);
        assert_near(y[0], cos(w * tout), 1e-6);
        assert_near(y[1], -w * sin(w * tout), 3e-6);
    }
    /* restart from a new state */
    double y1[2] = {0.0, 1.0};
    assert_int_equal(pt_ode_reset(ode, 0.0, y1, NULL), PT_OK);
    assert_int_equal(pt_ode_advance(ode, 1.0, &t, y, NULL, NULL, NULL), PT_OK);
    assert_near(y[0], sin(w) / w, 1e-6);
    long steps, evals;
    pt_ode_counts(ode, &steps, &evals);
    assert_true(steps > 0 && evals >= steps);
    pt_ode_destroy(ode);
}

static int fall(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    (void)user;
    ydot[0] = y[1];
    ydot[1] = -9.81;
    return 0;
}

static int ground(double t, const double *y, double *g, void *user)
{
    (void)t;
    (void)user;
    g[0] = y[0];
    g[1] = y[0] - 5.0; /* passes 5 m on the way down */
    g[2] = y[1] + 20.0; /* never crosses: the ball lands at -14 m/s */
    return 0;
}

static void test_event_location(void **state)
{
    (void)state;
    double y0[2] = {10.0, 0.0}, y[2], t;
    pt_ode *ode;
    assert_int_equal(pt_ode_create(2, 0.0, y0, fall, 3, ground, NULL, NULL, &ode, NULL), PT_OK);
    int ev, dir;
    assert_int_equal(pt_ode_advance(ode, 10.0, &t, y, &ev, &dir, NULL), PT_OK);
    assert_int_equal(ev, 1);
    assert_int_equal(dir, -1);
    assert_near(t, sqrt(2.0 * 5.0 / 9.81), 1e-8);
    assert_int_equal(pt_ode_advance(ode, 10.0, &t, y, &ev, &dir, NULL), PT_OK);
    assert_int_equal(ev, 0);
    assert_near(t, sqrt(2.0 * 10.0 / 9.81), 1e-8);
    pt_ode_destroy(ode);
}

static int failing(double t, const double *y, double *ydot, void *user)
{
    (void)y;
    (void)user;
    ydot[0] = 1.0;
    return t > 0.5 ? -1 : 0;
}

static void test_errors(void **state)
{
    (void)state;
    double y0 = 0.0, y, t;
    pt_ode *ode;
    pt_diag d;
    pt_diag_clear(&d);
    assert_int_equal(pt_ode_create(0, 0.0, &y0, failing, 0, NULL, NULL, NULL, &ode, &d), PT_ERR_INVALID_ARG);
    double bad = NAN;
    assert_int_equal(pt_ode_create(1, 0.0, &bad, failing, 0, NULL, NULL, NULL, &ode, &d), PT_ERR_NOT_FINITE);
    assert_int_equal(pt_ode_create(1, 0.0, &y0, failing, 0, NULL, NULL, NULL, &ode, &d), PT_OK);
    pt_diag_clear(&d);
    assert_int_equal(pt_ode_advance(ode, 2.0, &t, &y, NULL, NULL, &d), PT_ERR_SOLVER);
    assert_int_equal(d.status, PT_ERR_SOLVER);
    pt_ode_destroy(ode);
    pt_ode_destroy(NULL);
}

static double one = 1.0;

/* fixed steps h: huge tolerances accept every step, max_step_s = init_step_s = h */
static pt_ode_opts fixed_step(double h)
{
    pt_ode_opts o = pt_ode_opts_default();
    o.method = PT_ODE_DP5;
    o.rel_tol = 1e6;
    o.abs_tol = 1e6;
    o.init_step_s = h;
    o.max_step_s = h;
    return o;
}

static double decay_error(double h)
{
    double y0 = 1.0, y, t;
    pt_ode *ode;
    pt_ode_opts o = fixed_step(h);
    assert_int_equal(pt_ode_create(1, 0.0, &y0, decay, 0, NULL, &one, &o, &ode, NULL), PT_OK);
    assert_int_equal(pt_ode_advance(ode, 2.0, &t, &y, NULL, NULL, NULL), PT_OK);
    assert_true(t == 2.0);
    long steps;
    pt_ode_counts(ode, &steps, NULL);
    assert_true(steps >= (long)(2.0 / h) - 1 && steps <= (long)(2.0 / h) + 1);
    pt_ode_destroy(ode);
    return fabs(y - exp(-2.0));
}

static void test_decay_order(void **state)
{
    (void)state;
    double e1 = decay_error(0.2), e2 = decay_error(0.1), e3 = decay_error(0.05);
    double p1 = log2(e1 / e2), p2 = log2(e2 / e3);
    assert_true(p1 > 4.5 && p1 < 5.5);
    assert_true(p2 > 4.5 && p2 < 5.5);
    assert_true(e3 < 1e-10);
}

static double oscillator_error(double h, double w)
{
    double y0[2] = {1.0, 0.0}, y[2], t;
    pt_ode *ode;
    pt_ode_opts o = fixed_step(h);
    assert_int_equal(pt_ode_create(2, 0.0, y0, oscillator, 0, NULL, &w, &o, &ode, NULL), PT_OK);
    assert_int_equal(pt_ode_advance(ode, 3.0, &t, y, NULL, NULL, NULL), PT_OK);
    pt_ode_destroy(ode);
    return fabs(y[0] - cos(w * 3.0)) + fabs(y[1] / w + sin(w * 3.0));
}

static void test_oscillator_order_and_tolerance(void **state)
{
    (void)state;
    double w = 2.0;
    double e1 = oscillator_error(0.1, w), e2 = oscillator_error(0.05, w), e3 = oscillator_error(0.025, w);
    double p1 = log2(e1 / e2), p2 = log2(e2 / e3);
    assert_true(p1 > 4.5 && p1 < 5.5);
    assert_true(p2 > 4.5 && p2 < 5.5);
    /* adaptive: the error follows the tolerance (two decades tighter, a smaller error), and over
     * 12 periods stays within 100 x rel_tol (global error grows with time) */
    double err_prev = INFINITY;
    for (int k = 0; k < 3; k++) {
        double tol = pow(10.0, -6.0 - 2.0 * k), y0[2] = {1.0, 0.0}, y[2], t;
        pt_ode_opts o = pt_ode_opts_default();
        o.method = PT_ODE_DP5;
        o.rel_tol = tol;
        o.abs_tol = tol * 1e-2;
        pt_ode *ode;
        assert_int_equal(pt_ode_create(2, 0.0, y0, oscillator, 0, NULL, &w, &o, &ode, NULL), PT_OK);
        double err = 0.0;
        for (double tout = 0.5; tout <= 36.0; tout += 0.5) {
            assert_int_equal(pt_ode_advance(ode, tout, &t, y, NULL, NULL, NULL), PT_OK);
            assert_true(t == tout);
            err = fmax(err, fabs(y[0] - cos(w * tout)));
        }
        assert_true(err < 100.0 * tol);
        assert_true(err < err_prev);
        err_prev = err;
        pt_ode_destroy(ode);
    }
}

static void test_event_location_dp5(void **state)
{
    (void)state;
    double y0[2] = {10.0, 0.0}, y[2], t;
    pt_ode_opts o = pt_ode_opts_default();
    o.method = PT_ODE_DP5;
    pt_ode *ode;
    assert_int_equal(pt_ode_create(2, 0.0, y0, fall, 3, ground, NULL, &o, &ode, NULL), PT_OK);
    int ev, dir;
    assert_int_equal(pt_ode_advance(ode, 10.0, &t, y, &ev, &dir, NULL), PT_OK);
    assert_int_equal(ev, 1);
    assert_int_equal(dir, -1);
    assert_near(t, sqrt(2.0 * 5.0 / 9.81), 1e-10);
    assert_near(y[0], 5.0, 1e-9);
    assert_int_equal(pt_ode_advance(ode, 10.0, &t, y, &ev, &dir, NULL), PT_OK);
    assert_int_equal(ev, 0);
    assert_int_equal(dir, -1);
    assert_near(t, sqrt(2.0 * 10.0 / 9.81), 1e-10);
    /* on the way up from below ground the first root rises */
    double up[2] = {-1.0, 10.0};
    assert_int_equal(pt_ode_reset(ode, 0.0, up, NULL), PT_OK);
    assert_int_equal(pt_ode_advance(ode, 10.0, &t, y, &ev, &dir, NULL), PT_OK);
    assert_int_equal(ev, 0);
    assert_int_equal(dir, 1);
    /* y = -1 + 10 t - 4.905 t^2 = 0 */
    assert_near(t, (10.0 - sqrt(100.0 - 4.0 * 4.905)) / (2.0 * 4.905), 1e-10);
    pt_ode_destroy(ode);
}

static double limit_step(double t, const double *y, const double *ydot, void *user)
{
    (void)t;
    (void)y;
    (void)ydot;
    return ((const double *)user)[1];
}

static void test_step_limit_and_errors(void **state)
{
    (void)state;
    double y0 = 1.0, y, t, kl[2] = {1.0, 0.01}; /* decay rate (decay), step limit (limit_step) */
    pt_ode_opts o = pt_ode_opts_default();
    o.method = PT_ODE_DP5;
    o.step_limit = limit_step;
    pt_ode *ode;
    assert_int_equal(pt_ode_create(1, 0.0, &y0, decay, 0, NULL, kl, &o, &ode, NULL), PT_OK);
    assert_int_equal(pt_ode_advance(ode, 1.0, &t, &y, NULL, NULL, NULL), PT_OK);
    long steps, evals;
    pt_ode_counts(ode, &steps, &evals);
    assert_true(steps >= 100); /* without the limit a dozen steps do (tested below) */
    assert_int_equal(evals, 1 + 6 * steps);
    assert_near(y, exp(-1.0), 1e-12);
    pt_ode_destroy(ode);
    o.step_limit = NULL;
    assert_int_equal(pt_ode_create(1, 0.0, &y0, decay, 0, NULL, kl, &o, &ode, NULL), PT_OK);
    assert_int_equal(pt_ode_advance(ode, 1.0, &t, &y, NULL, NULL, NULL), PT_OK);
    pt_ode_counts(ode, &steps, NULL);
    assert_true(steps < 50);
    /* too few step attempts: an error, not a silent stop */
    pt_ode_destroy(ode);
    o.max_steps = 3;
    pt_diag d;
    pt_diag_clear(&d);
    assert_int_equal(pt_ode_create(1, 0.0, &y0, decay, 0, NULL, kl, &o, &ode, NULL), PT_OK);
    assert_int_equal(pt_ode_advance(ode, 100.0, &t, &y, NULL, NULL, &d), PT_ERR_SOLVER);
    assert_int_equal(d.status, PT_ERR_SOLVER);
    pt_ode_destroy(ode);
    /* the DP5-only options with CVODE, an unknown method, n_controlled out of range */
    o = pt_ode_opts_default();
    o.step_limit = limit_step;
    assert_int_equal(pt_ode_create(1, 0.0, &y0, decay, 0, NULL, kl, &o, &ode, NULL), PT_ERR_INVALID_ARG);
    o.step_limit = NULL;
    o.n_controlled = 2;
    assert_int_equal(pt_ode_create(1, 0.0, &y0, decay, 0, NULL, kl, &o, &ode, NULL), PT_ERR_INVALID_ARG);
    o.n_controlled = 0;
    o.method = (pt_ode_method)7;
    assert_int_equal(pt_ode_create(1, 0.0, &y0, decay, 0, NULL, kl, &o, &ode, NULL), PT_ERR_INVALID_ARG);
}

/* y0' = -y0 under error control, y1' = 1000 cos(1000 t) riding along */
static int fast_rider(double t, const double *y, double *ydot, void *user)
{
    (void)user;
    ydot[0] = -y[0];
    ydot[1] = 1000.0 * cos(1000.0 * t);
    return 0;
}

static void test_uncontrolled_states(void **state)
{
    (void)state;
    long steps_all = 0, steps_one = 0;
    for (int nc = 0; nc <= 1; nc++) {
        double y0[2] = {1.0, 0.0}, y[2], t;
        pt_ode_opts o = pt_ode_opts_default();
        o.method = PT_ODE_DP5;
        o.rel_tol = 1e-8;
        o.n_controlled = nc;
        pt_ode *ode;
        assert_int_equal(pt_ode_create(2, 0.0, y0, fast_rider, 0, NULL, NULL, &o, &ode, NULL), PT_OK);
        assert_int_equal(pt_ode_advance(ode, 2.0, &t, y, NULL, NULL, NULL), PT_OK);
        assert_near(y[0], exp(-2.0), 1e-7);
        pt_ode_counts(ode, nc ? &steps_one : &steps_all, NULL);
        pt_ode_destroy(ode);
    }
    /* resolving sin(1000 t) needs hundreds of steps; the controlled decay a few dozen */
    assert_true(steps_all > 300);
    assert_true(steps_one < 60);
}

/* refuses (> 0, recoverable) any stage where the decaying state would be negative */
static int picky(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    int *refused = user;
    if (y[0] < 0.0) {
        (*refused)++;
        return 1;
    }
    ydot[0] = -y[0];
    return 0;
}

static void test_recoverable_rhs_and_reinit(void **state)
{
    (void)state;
    int refused = 0;
    double y0 = 1.0, y, t;
    pt_ode_opts o = pt_ode_opts_default();
    o.method = PT_ODE_DP5;
    o.rel_tol = 1e-9;
    o.init_step_s = 20.0; /* the first stage at t + h/5 would be 1 - 4 < 0 */
    pt_ode *ode;
    assert_int_equal(pt_ode_create(1, 0.0, &y0, picky, 0, NULL, &refused, &o, &ode, NULL), PT_OK);
    assert_int_equal(pt_ode_advance(ode, 5.0, &t, &y, NULL, NULL, NULL), PT_OK);
    assert_true(refused > 0);
    assert_rel(y, exp(-5.0), 1e-7);
    long s1, f1, s2, f2;
    pt_ode_counts(ode, &s1, &f1);
    double first = y;
    /* reinit: the same run again, the same bits and counts */
    assert_int_equal(pt_ode_reinit(ode, 0.0, &y0, NULL), PT_OK);
    assert_int_equal(pt_ode_advance(ode, 5.0, &t, &y, NULL, NULL, NULL), PT_OK);
    pt_ode_counts(ode, &s2, &f2);
    assert_true(y == first);
    assert_int_equal(s1, s2);
    assert_int_equal(f1, f2);
    /* reset: counts run on */
    assert_int_equal(pt_ode_reset(ode, 0.0, &y0, NULL), PT_OK);
    assert_int_equal(pt_ode_advance(ode, 5.0, &t, &y, NULL, NULL, NULL), PT_OK);
    pt_ode_counts(ode, &s2, NULL);
    assert_true(s2 > s1);
    pt_ode_destroy(ode);
}

/* DP5 and CVODE agree on the oscillator at tight tolerances; CVODE's counts add up over
 * resets and restart at reinit, as DP5's */
static void test_agrees_with_cvode(void **state)
{
    (void)state;
    double w = 3.0, out[2][2];
    for (int m = 0; m < 2; m++) {
        double y0[2] = {1.0, 0.0}, y[2], t;
        pt_ode_opts o = pt_ode_opts_default();
        o.method = m ? PT_ODE_ADAMS : PT_ODE_DP5;
        o.rel_tol = 1e-11;
        o.abs_tol = 1e-13;
        pt_ode *ode;
        assert_int_equal(pt_ode_create(2, 0.0, y0, oscillator, 0, NULL, &w, &o, &ode, NULL), PT_OK);
        assert_int_equal(pt_ode_advance(ode, 1.0, &t, y, NULL, NULL, NULL), PT_OK);
        long sa, sb, sc;
        pt_ode_counts(ode, &sa, NULL);
        assert_int_equal(pt_ode_reset(ode, t, y, NULL), PT_OK);
        assert_int_equal(pt_ode_advance(ode, 2.0, &t, y, NULL, NULL, NULL), PT_OK);
        pt_ode_counts(ode, &sb, NULL);
        assert_true(sb > sa);
        out[m][0] = y[0];
        out[m][1] = y[1];
        assert_int_equal(pt_ode_reinit(ode, 0.0, y0, NULL), PT_OK);
        pt_ode_counts(ode, &sc, NULL);
        assert_int_equal(sc, 0);
        pt_ode_destroy(ode);
    }
    assert_near(out[0][0], cos(2.0 * w), 1e-9);
    assert_near(out[0][0], out[1][0], 1e-8);
    assert_near(out[0][1], out[1][1], 3e-8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decay_convergence),
        cmocka_unit_test(test_oscillator_bdf),
        cmocka_unit_test(test_event_location),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_decay_order),
        cmocka_unit_test(test_oscillator_order_and_tolerance),
        cmocka_unit_test(test_event_location_dp5),
        cmocka_unit_test(test_step_limit_and_errors),
        cmocka_unit_test(test_uncontrolled_states),
        cmocka_unit_test(test_recoverable_rhs_and_reinit),
        cmocka_unit_test(test_agrees_with_cvode),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
