/* The dry clutch (pt_clutch.h): capacity under both pressure laws against the closed forms
 * written out here (Shigley, "Disk clutches"; MODELS.md 4.4), uniform wear below uniform pressure
 * for one clamp force, the optimum R_i/R_o = 1/sqrt(3), the inverses; the diaphragm spring
 * (Almen-Laszlo) at its flat point, its point symmetry about it, its peak where dF/ds = 0, DIN
 * 2092 within 1 %; the engagement against its analytic solution (constant engine, clutch and
 * load torques: two linear equations of motion), the energy balance of a launch, the full-load
 * table given to the mechanics engine, a stall and a gear change (the shipped diesel car, which
 * has no clutch data, so its clutch is the sized default).
 *
 * No published worked example of the Almen-Laszlo load was found with figures we could check, so
 * the spring is checked against its own closed-form properties.
 *
 * Tolerances: closed forms of the same expressions agree to rounding (1e-12 relative); the
 * engagement runs at rel_tol 1e-10, where the mechanics engine locates events to ~1e-9 s
 * (test_mechanics.c), so lock-up times within 1e-7 s; between output rows the slip power of
 * the constant-torque case is linear in time, so its trapezoid is exact to rounding.
 */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "pt/pt_clutch.h"
#include "pt/pt_component.h"
#include "pt/pt_perf.h"
#include "pt/pt_units.h"

static pt_clutch_geometry geom(double ro, double ri, double mu, int n)
{
    pt_clutch_geometry g = {ro, ri, mu, n};
    return g;
}

static void test_capacity_closed_forms(void **state)
{
    (void)state;
    pt_clutch_geometry g = geom(0.12, 0.08, 0.3, 2);
    double F = 5000.0, ro = 0.12, ri = 0.08;
    double t_uw = 2 * 0.3 * F * (ro + ri) / 2.0;
    double t_up = 2 * 0.3 * F * (2.0 / 3.0) * (ro * ro * ro - ri * ri * ri) / (ro * ro - ri * ri);
    assert_rel(pt_clutch_torque_nm(&g, PT_CLUTCH_UNIFORM_WEAR, F), t_uw, 1e-12);
    assert_rel(pt_clutch_torque_nm(&g, PT_CLUTCH_UNIFORM_PRESSURE, F), t_up, 1e-12);
    assert_true(t_uw < t_up);
    assert_true(pt_clutch_torque_nm(&g, PT_CLUTCH_UNIFORM_WEAR, F) < pt_clutch_torque_nm(&g, PT_CLUTCH_UNIFORM_PRESSURE, F));
    /* clamp force at a pressure limit and back */
    double p = 0.25e6;
    assert_rel(pt_clutch_force_at_pressure_n(&g, PT_CLUTCH_UNIFORM_WEAR, p), 2 * PT_PI * p * ri * (ro - ri), 1e-12);
    assert_rel(pt_clutch_force_at_pressure_n(&g, PT_CLUTCH_UNIFORM_PRESSURE, p), PT_PI * p * (ro * ro - ri * ri), 1e-12);
    assert_rel(pt_clutch_max_pressure_pa(&g, PT_CLUTCH_UNIFORM_WEAR, F), F / (2 * PT_PI * ri * (ro - ri)), 1e-12);
    /* the checks name the field */
    pt_diag dg = {0};
    pt_clutch_geometry bad = geom(0.08, 0.1, 0.3, 2);
    assert_int_equal(pt_clutch_geometry_check(&bad, PT_CLUTCH_UNIFORM_WEAR, &dg), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(dg.field, "outer_radius_m");
    bad = geom(0.12, 0.08, 0.0, 2);
    assert_int_equal(pt_clutch_geometry_check(&bad, PT_CLUTCH_UNIFORM_WEAR, &dg), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(dg.field, "friction_coefficient");
    bad = geom(0.12, 0.0, 0.3, 2);
    assert_int_equal(pt_clutch_geometry_check(&bad, PT_CLUTCH_UNIFORM_WEAR, &dg), PT_ERR_OUT_OF_RANGE);
    assert_int_equal(pt_clutch_geometry_check(&bad, PT_CLUTCH_UNIFORM_PRESSURE, &dg), PT_OK);
}

/* uniform wear at the pressure limit: T(R_i) = n mu pi p R_i (R_o^2 - R_i^2), largest at R_o/sqrt 3 */
static double uw_torque_at_limit(double ro, double ri, double mu, int n, double p)
{
    return n * mu * PT_PI * p * ri * (ro * ro - ri * ri);
}

static void test_optimum_and_inverse(void **state)
{
    (void)state;
    assert_rel(pt_clutch_optimum_radius_ratio(), 1.0 / sqrt(3.0), 1e-15);
    double ro = 0.12, mu = 0.3, p = 0.3e6;
    int n = 2;
    double best = 0.0, best_ratio = 0.0;
    for (int i = 1; i < 100000; i++) {
        double ratio = i / 100000.0;
        double t = uw_torque_at_limit(ro, ro * ratio, mu, n, p);
        if (t > best) best = t, best_ratio = ratio;
    }
    assert_near(best_ratio, 1.0 / sqrt(3.0), 1e-5);
    /* the library's force and torque at the limit give the same curve */
    pt_clutch_geometry g = geom(ro, ro / sqrt(3.0), mu, n);
    double f = pt_clutch_force_at_pressure_n(&g, PT_CLUTCH_UNIFORM_WEAR, p);
    assert_rel(pt_clutch_torque_nm(&g, PT_CLUTCH_UNIFORM_WEAR, f), uw_torque_at_limit(ro, ro / sqrt(3.0), mu, n, p), 1e-12);
    /* inverse: the narrowest lining that carries T */
    double T = 0.8 * best, ri = 0.0;
    pt_diag dg = {0};
    assert_int_equal(pt_clutch_inner_radius_for_torque(&g, PT_CLUTCH_UNIFORM_WEAR, p, T, &ri, &dg), PT_OK);
    assert_true(ri > ro / sqrt(3.0) && ri < ro);
    assert_rel(uw_torque_at_limit(ro, ri, mu, n, p), T, 1e-12);
    assert_int_equal(pt_clutch_inner_radius_for_torque(&g, PT_CLUTCH_UNIFORM_WEAR, p, 1.001 * best, &ri, &dg),
                     PT_ERR_INFEASIBLE);
    assert_string_equal(dg.field, "required_torque_nm");
    /* uniform pressure: T = n mu pi p (2/3)(R_o^3 - R_i^3) */
    double Tp = 0.5 * n * mu * PT_PI * p * (2.0 / 3.0) * ro * ro * ro;
    assert_int_equal(pt_clutch_inner_radius_for_torque(&g, PT_CLUTCH_UNIFORM_PRESSURE, p, Tp, &ri, &dg), PT_OK);
    assert_rel(n * mu * PT_PI * p * (2.0 / 3.0) * (ro * ro * ro - ri * ri * ri), Tp, 1e-12);
    /* sizing: the sized clutch carries the torque at the limit, at the optimum ratio */
    pt_clutch_geometry s;
    double fs = 0.0;
    assert_int_equal(pt_clutch_size_for_torque(300.0, mu, n, p, &s, &fs, &dg), PT_OK);
    assert_rel(s.inner_radius_m / s.outer_radius_m, 1.0 / sqrt(3.0), 1e-14);
    assert_rel(pt_clutch_torque_nm(&s, PT_CLUTCH_UNIFORM_WEAR, fs), 300.0, 1e-12);
    assert_rel(pt_clutch_max_pressure_pa(&s, PT_CLUTCH_UNIFORM_WEAR, fs), p, 1e-12);
}

static pt_diaphragm_def spring(void)
{
    pt_diaphragm_def d = pt_diaphragm_def_default();
    d.outer_diameter_m = 0.22, d.inner_diameter_m = 0.16, d.thickness_m = 2.2e-3, d.cone_height_m = 3.5e-3;
    return d;
}

static void test_spring_almen_laszlo(void **state)
{
    (void)state;
    pt_diaphragm_def d = spring();
    pt_diag dg = {0};
    assert_int_equal(pt_diaphragm_check(&d, &dg), PT_OK);
    double E = 206e9, nu = 0.3, Do = 0.22, a = 0.22 / 0.16, t = 2.2e-3, h = 3.5e-3;
    double M = 6.0 / (PT_PI * log(a)) * pow((a - 1) / a, 2);
    assert_rel(pt_diaphragm_constant(&d), M, 1e-14);
    /* the flat position: F(h) = 4 E h t^3 / ((1 - nu^2) M D_o^2) */
    double f_flat = 4 * E * h * t * t * t / ((1 - nu * nu) * M * Do * Do);
    assert_rel(pt_diaphragm_force_n(&d, h), f_flat, 1e-12);
    /* point symmetry about the flat position: F(h + u) + F(h - u) = 2 F(h) */
    for (int i = 1; i <= 5; i++) {
        double u = 0.5e-3 * i;
        assert_rel(pt_diaphragm_force_n(&d, h + u) + pt_diaphragm_force_n(&d, h - u), 2 * f_flat, 1e-12);
    }
    /* h/t = 1.59 > sqrt(2): a peak where dF/ds = 0, s = h - sqrt(3h^2 - 6t^2)/3 */
    double s_peak = h - sqrt(3 * h * h - 6 * t * t) / 3.0, best = 0.0, s_best = 0.0;
    for (int i = 0; i <= 70000; i++) {
        double s = h * i / 70000.0;
        double f = pt_diaphragm_force_n(&d, s);
        if (f > best) best = f, s_best = s;
    }
    assert_near(s_best, s_peak, h / 70000.0);
    /* h/t < sqrt(2): rising everywhere */
    pt_diaphragm_def flat = d;
    flat.cone_height_m = 1.3 * t;
    for (int i = 1; i <= 200; i++)
        assert_true(pt_diaphragm_force_n(&flat, 2 * flat.cone_height_m * i / 200.0) >
                    pt_diaphragm_force_n(&flat, 2 * flat.cone_height_m * (i - 1) / 200.0));
    /* stress at the upper inner edge, compressive */
    double C1 = 6 / (PT_PI * log(a)) * ((a - 1) / log(a) - 1), C2 = 6 / (PT_PI * log(a)) * (a - 1) / 2;
    double s = 2e-3;
    assert_rel(pt_diaphragm_stress_pa(&d, s), -4 * E * s / ((1 - nu * nu) * M * Do * Do) * (C1 * (h - s / 2) + C2 * t),
               1e-12);
    assert_true(pt_diaphragm_stress_pa(&d, s) < 0.0);
}

static void test_spring_din_and_override(void **state)
{
    (void)state;
    /* DIN 2092's K1 against Almen-Laszlo's M: within 1 % for D_o/D_i from 1.2 to 2 (clutch
     * diaphragms are near 1.3-1.6; the gap grows to 2 % at 3) */
    for (double a = 1.2; a <= 2.001; a += 0.1) {
        pt_diaphragm_def d = spring();
        d.inner_diameter_m = d.outer_diameter_m / a;
        double f_al = pt_diaphragm_force_n(&d, 2e-3);
        d.form = PT_SPRING_DIN2092;
        double K1 = (1 / PT_PI) * pow((a - 1) / a, 2) / ((a + 1) / (a - 1) - 2 / log(a));
        assert_rel(pt_diaphragm_constant(&d), K1, 1e-12);
        double f_din = pt_diaphragm_force_n(&d, 2e-3);
        assert_true(fabs(f_din / f_al - 1.0) < 0.01);
        assert_true(f_din != f_al);
    }
    /* a configured constant replaces the form's */
    pt_diaphragm_def d = spring();
    double f = pt_diaphragm_force_n(&d, 2e-3), M = pt_diaphragm_constant(&d);
    d.k_override = 2.0 * M;
    assert_rel(pt_diaphragm_force_n(&d, 2e-3), 0.5 * f, 1e-14);
}

static void test_spring_operating_points(void **state)
{
    (void)state;
    pt_diaphragm_def d = spring();
    pt_diaphragm_points p;
    pt_diag dg = {0};
    /* installed past the peak, on the falling branch: wear (the spring relaxing) raises the load */
    assert_int_equal(pt_diaphragm_operating_points(&d, 4.5e-3, 1.0e-3, 4.0, &p, &dg), PT_OK);
    assert_rel(p.new_force_n, pt_diaphragm_force_n(&d, 4.5e-3), 1e-15);
    assert_rel(p.worn_force_n, pt_diaphragm_force_n(&d, 3.5e-3), 1e-15);
    assert_true(p.worn_force_n > p.new_force_n);
    assert_rel(p.release_force_n, p.new_force_n / 4.0, 1e-15);
    assert_int_equal(pt_diaphragm_operating_points(&d, 4.5e-3, 5e-3, 4.0, &p, &dg), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(dg.field, "wear_m");
    d.thickness_m = 0.0;
    assert_int_equal(pt_diaphragm_operating_points(&d, 4.5e-3, 1e-3, 4.0, &p, &dg), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(dg.field, "thickness_m");
}

/* ---- engagement -------------------------------------------------------------------------- */

/* a car with a flat full-load curve (te N m), constant road load a_n, no wheel-side inertia, so
 * J_v = m r^2 / N^2 and T_L = a r / (N eta) */
static pt_model *flat_car(double te, double a_n, double eta)
{
    pt_vehicle_def d = pt_vehicle_def_default();
    d.body.mass_kg = 1200.0;
    d.body.rolling_model = PT_ROLLING_ROAD_LOAD;
    d.body.road_load_a_n = a_n;
    d.tyres.rolling_radius_m = 0.3;
    d.engine.full_load_torque.n = 2;
    d.engine.full_load_torque.x[0] = pt_rpm_to_radps(500), d.engine.full_load_torque.y[0] = te;
    d.engine.full_load_torque.x[1] = pt_rpm_to_radps(7000), d.engine.full_load_torque.y[1] = te;
    d.engine.inertia_kgm2 = 0.2;
    d.transmission.n_gears = 2;
    d.transmission.gear_ratios[0] = 3.5, d.transmission.gear_ratios[1] = 2.0;
    d.transmission.final_drive_ratio = 4.0;
    d.transmission.efficiency = eta;
    d.transmission.clutch_friction_coefficient = 0.3;
    d.transmission.clutch_static_friction_coefficient = 0.4;
    d.transmission.clutch_outer_radius_m = 0.11, d.transmission.clutch_inner_radius_m = 0.075;
    d.transmission.clutch_surfaces = 2;
    d.transmission.clutch_clamp_force_n = 4000.0;
    return pt_test_model(&d);
}

typedef struct trace {
    int n;
    double t_last, we_last;
} trace;

static int count_rows(void *user, const pt_clutch_sample *s)
{
    trace *tr = user;
    tr->n++;
    tr->t_last = s->t_s;
    tr->we_last = s->engine_speed_radps;
    return 0;
}

/* constant engine, clutch and load torques from w_e0 and rest: pt_test_engage_closed_form */
static void test_engage_constant_torques(void **state)
{
    (void)state;
    double te = 100.0, tc = 150.0, a_n = 300.0, eta = 0.9;
    pt_model *m = flat_car(te, a_n, eta);
    pt_clutch_engage_opts o = pt_clutch_engage_opts_default();
    o.gear = 0;
    o.throttle = 1.0;
    o.clutch_torque_nm = tc;
    o.engine_speed_radps = 200.0;
    o.t_end_s = 2.0;
    o.rel_tol = 1e-10;
    pt_clutch_engage_result r;
    pt_diag dg = {0};
    trace tr = {0};
    pt_status st = pt_clutch_engage(m, &o, count_rows, NULL, &tr, &r, &dg);
    if (st != PT_OK) fail_msg("engage: %s %s", pt_status_name(st), dg.field);
    double N = 3.5 * 4.0, rr = 0.3, je = 0.2, jv = 1200.0 * rr * rr / (N * N);
    double tl = a_n * rr / (N * eta);
    pt_test_engage_closed cf = pt_test_engage_closed_form(je, jv, te, tc, tl, 200.0);
    assert_int_equal(r.locked, 1);
    assert_near(r.lockup_time_s, cf.lockup_time_s, 1e-7);
    assert_rel(r.lockup_speed_radps, 200.0 + cf.engine_speed_change_radps, 1e-7);
    assert_rel(r.slip_energy_j, cf.slip_energy_j, 1e-7);
    assert_rel(r.lockup_torque_nm, cf.lockup_torque_nm, 1e-7);
    assert_int_equal(r.stalled, 0);
    assert_true(tr.n > 2000);
    assert_near(tr.t_last, 2.0, 1e-12);
    /* the network's parameters are those of the derivation */
    pt_clutch_network net;
    assert_int_equal(pt_clutch_network_setup(m, &o, &net, &dg), PT_OK);
    assert_rel(net.output_inertia_kgm2, jv, 1e-12);
    for (int i = 0; i < net.load_rows; i++) assert_rel(net.load_torque_nm[i], tl, 1e-12);
    assert_rel(net.capacity_nm, tc, 1e-12);
    assert_rel(net.mu_static / net.mu, 0.4 / 0.3, 1e-12);
    pt_model_destroy(m);
}

/* break-away: locked at half throttle (T_e = 50 N m, clutch 65 N m sliding), the throttle then
 * opens fully: the locked clutch must carry (J_v 100 + J_e T_L)/(J_e + J_v) = 75.3 N m, above its
 * sliding torque but within its static one (mu_s / mu = 4/3: 86.7 N m), so it stays locked; with
 * mu_s = mu it breaks away for good (the engine then out-accelerates the car) */
static void test_engage_static_friction(void **state)
{
    (void)state;
    const double tt[] = {0.0, 1.5, 1.51}, tu[] = {0.5, 0.5, 1.0};
    for (int same = 0; same < 2; same++) {
        pt_model *m0 = flat_car(100.0, 300.0, 0.9);
        pt_vehicle_def d = *pt_model_def(m0); /* no maps: nothing points into m0 */
        pt_model_destroy(m0);
        if (same) d.transmission.clutch_static_friction_coefficient = 0.0;
        pt_model *m = pt_test_model(&d);
        pt_clutch_engage_opts o = pt_clutch_engage_opts_default();
        o.throttle_n = 3, o.throttle_t_s = tt, o.throttle_u = tu;
        o.clutch_torque_nm = 65.0;
        o.engine_speed_radps = 200.0;
        o.t_end_s = 2.5;
        pt_clutch_engage_result r;
        pt_diag dg = {0};
        assert_int_equal(pt_clutch_engage(m, &o, NULL, NULL, NULL, &r, &dg), PT_OK);
        assert_int_equal(r.locked, same ? 0 : 1);
        pt_model_destroy(m);
    }
}

/* the table the engine's torque source gets is the engine component's law at every speed */
static double table_at(const pt_clutch_network *n, double w)
{
    int i = 0;
    while (i < n->engine_rows - 2 && w > n->engine_speed_radps[i + 1]) i++;
    double x0 = n->engine_speed_radps[i], x1 = n->engine_speed_radps[i + 1];
    return n->engine_torque_nm[i] + (n->engine_torque_nm[i + 1] - n->engine_torque_nm[i]) * (w - x0) / (x1 - x0);
}

/* a shipped car without clutch data (the clutch is sized), loaded once per test */
static pt_test_vehicle diesel;
static pt_model *diesel_car(void)
{
    pt_test_vehicle_load("data/vehicles/diesel_car.yaml", NULL, 0, &diesel);
    return diesel.model;
}
static void diesel_free(void) { pt_test_vehicle_free(&diesel); }

static void test_engine_table_exact(void **state)
{
    (void)state;
    pt_model *m = diesel_car();
    pt_clutch_engage_opts o = pt_clutch_engage_opts_default();
    pt_clutch_network n;
    pt_diag dg = {0};
    assert_int_equal(pt_clutch_network_setup(m, &o, &n, &dg), PT_OK);
    for (int i = 0; i <= 8000; i++) {
        double w = pt_rpm_to_radps(7000.0) * i / 8000.0;
        assert_near(table_at(&n, w), pt_engine_full_load_nm(m, w), 1e-9);
    }
    /* no clutch data: a clutch sized for 1.4 x the peak torque is assumed */
    pt_engine_summary es;
    pt_model_engine_summary(m, &es);
    assert_true(n.assumed & PT_CLUTCH_ASSUMED_GEOMETRY);
    assert_true(n.assumed & PT_CLUTCH_ASSUMED_CLAMP_FORCE);
    assert_rel(n.capacity_nm, 1.4 * es.peak_torque_nm, 1e-12);
    diesel_free();
}

/* a launch with the pedal released over 1 s: the slip energy closes the energy balance
 * E_slip = W_engine - W_load - (KE_end - KE_start). Both sides are trapezoids over the same
 * rows (dt_out 0.1 ms): their error shrinks with the row interval (the mismatch is 1.2e-2 J at 1 ms
 * and 4e-4 J at 0.1 ms, of 2.2e4 J slipped and 5.9e4 J of engine work), the solver's
 * (rel_tol 1e-10) is far below; the bound, 1e-7 of the engine work, 5.9e-3 J, is
 * 14 times the mismatch at 0.1 ms. */
static void test_engage_energy_balance(void **state)
{
    (void)state;
    pt_model *m = diesel_car();
    pt_clutch_engage_opts o = pt_clutch_engage_opts_default();
    o.gear = 0;
    o.throttle = 0.6;
    o.engine_speed_radps = pt_rpm_to_radps(2000.0);
    o.t_end_s = 2.5;
    o.dt_out_s = 1e-4;
    o.rel_tol = 1e-10;
    pt_clutch_engage_result r;
    pt_diag dg = {0};
    assert_int_equal(pt_clutch_engage(m, &o, NULL, NULL, NULL, &r, &dg), PT_OK);
    assert_int_equal(r.locked, 1);
    assert_int_equal(r.stalled, 0);
    assert_true(r.lockup_time_s > 0.1 && r.lockup_time_s < 2.5);
    double balance = r.engine_work_j - r.load_work_j - (r.kinetic_end_j - r.kinetic_start_j);
    assert_true(r.slip_energy_j > 100.0);
    assert_near(r.slip_energy_j, balance, 1e-7 * r.engine_work_j);
    assert_true(r.max_jerk_mps3 > 0.0);
    diesel_free();
}

/* the compact car's clutch disc has a torsional damper (800 N m/rad, 5 N m s/rad on a 0.02 kg m^2
 * disc): the energy balance closes with the spring's energy and the damping loss counted (same
 * bound as above), and the damper takes the step of acceleration at lock-up out (the rigid
 * disc's jerk is the step over dt_out; with the damper it is bounded by its dynamics) */
static void test_engage_damper(void **state)
{
    (void)state;
    double jerk[2];
    for (int rigid = 0; rigid < 2; rigid++) {
        const char *sets[] = {"driveline.clutch_stiffness_nm_per_rad=0"};
        pt_test_vehicle v;
        pt_test_vehicle_load("data/vehicles/compact_gasoline.yaml", rigid ? sets : NULL, rigid, &v);
        pt_clutch_engage_opts o = pt_clutch_engage_opts_default();
        o.throttle = 0.6;
        o.engine_speed_radps = pt_rpm_to_radps(2000.0);
        o.t_end_s = 2.5;
        o.dt_out_s = 1e-4;
        o.rel_tol = 1e-10;
        pt_clutch_network n;
        pt_diag dg = {0};
        assert_int_equal(pt_clutch_network_setup(v.model, &o, &n, &dg), PT_OK);
        assert_true(rigid ? n.disc_inertia_kgm2 == 0.0 : n.disc_inertia_kgm2 == 0.02);
        pt_clutch_engage_result r;
        assert_int_equal(pt_clutch_engage_network(&n, &o, NULL, NULL, NULL, &r, &dg), PT_OK);
        assert_int_equal(r.locked, 1);
        double balance = r.engine_work_j - r.load_work_j - (r.kinetic_end_j - r.kinetic_start_j);
        assert_near(r.slip_energy_j, balance, 1e-7 * r.engine_work_j);
        jerk[rigid] = r.max_jerk_mps3;
        pt_test_vehicle_free(&v);
    }
    assert_true(jerk[0] < 0.2 * jerk[1]);
}

/* a clutch dumped at idle with no throttle stalls the engine */
static void test_engage_stall(void **state)
{
    (void)state;
    pt_model *m = diesel_car();
    pt_clutch_engage_opts o = pt_clutch_engage_opts_default();
    o.throttle = 0.0;
    o.engine_speed_radps = pt_rpm_to_radps(900.0);
    o.clutch_torque_nm = 200.0;
    pt_clutch_engage_result r;
    pt_diag dg = {0};
    trace tr = {0};
    assert_int_equal(pt_clutch_engage(m, &o, count_rows, NULL, &tr, &r, &dg), PT_OK);
    assert_int_equal(r.stalled, 1);
    assert_true(r.stall_time_s > 0.0 && r.stall_time_s < 1.0);
    assert_true(tr.we_last < pt_rpm_to_radps(400.0));
    assert_near(r.t_end_s, r.stall_time_s, 1e-12);
    diesel_free();
}

/* a gear change 1 -> 2 at 30 km/h: the engine, at 2500 rpm, is pulled down to the new gear's
 * speed; at lock-up both shafts turn together, and the vehicle kept moving */
static void test_engage_gear_change(void **state)
{
    (void)state;
    pt_model *m = diesel_car();
    pt_clutch_engage_opts o = pt_clutch_engage_opts_default();
    o.gear = 1;
    o.vehicle_speed_mps = 30.0 / 3.6;
    o.engine_speed_radps = pt_rpm_to_radps(2500.0);
    o.throttle = 0.2;
    o.release_time_s = 0.3;
    o.t_end_s = 1.5;
    pt_clutch_engage_result r;
    pt_diag dg = {0};
    assert_int_equal(pt_clutch_engage(m, &o, NULL, NULL, NULL, &r, &dg), PT_OK);
    double w_c0 = 30.0 / 3.6 * pt_model_overall_ratio(m, 1) / pt_model_def(m)->tyres.rolling_radius_m;
    assert_int_equal(r.locked, 1);
    assert_true(r.lockup_speed_radps < pt_rpm_to_radps(2500.0) && r.lockup_speed_radps > 0.9 * w_c0);
    assert_true(r.slip_energy_j > 0.0);
    /* errors name the option */
    o.gear = 7;
    assert_int_equal(pt_clutch_engage(m, &o, NULL, NULL, NULL, &r, &dg), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(dg.field, "gear");
    o.gear = 0;
    o.throttle = 1.5;
    assert_int_equal(pt_clutch_engage(m, &o, NULL, NULL, NULL, &r, &dg), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(dg.field, "throttle");
    diesel_free();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_capacity_closed_forms),   cmocka_unit_test(test_optimum_and_inverse),
        cmocka_unit_test(test_spring_almen_laszlo),     cmocka_unit_test(test_spring_din_and_override),
        cmocka_unit_test(test_spring_operating_points), cmocka_unit_test(test_engage_constant_torques),
        cmocka_unit_test(test_engine_table_exact),      cmocka_unit_test(test_engage_energy_balance),
        cmocka_unit_test(test_engage_stall),            cmocka_unit_test(test_engage_gear_change),
        cmocka_unit_test(test_engage_static_friction), cmocka_unit_test(test_engage_damper),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
