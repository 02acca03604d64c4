/* Performance runs against closed forms (MODELS.md 3.3-3.5):
 *  - CPP without resistance, t = m v^2/(2P), x = m v^3/(3P) (Stephenson, Am. J. Phys. 50, 1982);
 *  - CPP with F0 + C v^2 (partial-fraction closed form), itself checked against Simpson quadrature
 *    of t = int m v / (P - F0 v - C v^3) dv;
 *  - CTP with F0 + C v^2: t = m/sqrt(KC) atanh(v sqrt(C/K)), x = -(m/2C) ln(1 - C v^2/K);
 *  - coast-down with F0 + C v^2: v(t) = sqrt(F0/C) tan(atan(v0 sqrt(C/F0)) - sqrt(F0 C) t/m);
 *  - the power for a target 0-100 km/h time with no resistance, P = m v^2/(2 t);
 *  - the published worked example of Stephenson's equations (E. Shore, "Equations of Motion
 *    Under Constant Power", HP Museum forum thread 1619 and blog, 2014-06-14, after Stephenson,
 *    "Constant power equations of motion", 1982): 100 hp, 4000 lb, from rest, after 10 s:
 *    64.1339193918 mph and 627.087211833 ft;
 *  - 0-100 km/h of a WOT run with shifts: the explicit Dormand-Prince integrator (default) and
 *    CVODE both within 0.1 % (in fact 1e-6) of a converged CVODE reference at 1e-12.
 * The issue asks for 0.1 % agreement; the integrator runs at rel_tol 1e-8, so 1e-6 is used
 * where the comparison is with an exact formula. */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "pt/pt_perf.h"
#include "pt/pt_units.h"

static pt_model *road_load_car(double mass, double a, double b, double c)
{
    pt_vehicle_def d = pt_vehicle_def_default();
    d.body.mass_kg = mass;
    d.body.rolling_model = PT_ROLLING_ROAD_LOAD;
    d.body.road_load_a_n = a;
    d.body.road_load_b_n_per_mps = b;
    d.body.road_load_c_n_per_mps2 = c;
    d.tyres.rolling_radius_m = 0.3;
    d.transmission.n_gears = 2;
    d.transmission.gear_ratios[0] = 3.0;
    d.transmission.gear_ratios[1] = 1.5;
    d.transmission.final_drive_ratio = 4.0;
    d.transmission.efficiency = 1.0;
    /* a motor so the vehicle validates; CPP and CTP runs take their power / torque from the options */
    d.motor.max_power_w = 50000.0;
    d.motor.max_torque_nm = 200.0;
    d.motor.max_speed_radps = 1000.0;
    return pt_test_model(&d);
}

static pt_perf_opts ideal_opts(pt_perf_mode mode)
{
    pt_perf_opts o = pt_perf_opts_default();
    o.mode = mode;
    o.rotating_masses = 0;
    o.traction_limit = 0;
    o.tyre_slip = 0;
    o.sample_dt_s = 0.0;
    o.t_max_s = 200.0;
    return o;
}

static void test_cpp_no_resistance(void **state)
{
    (void)state;
    pt_model *m = road_load_car(1200.0, 0.0, 0.0, 0.0);
    pt_perf_opts o = ideal_opts(PT_PERF_CPP);
    o.power_w = 60000.0;
    o.stop_speed_mps = pt_kmh_to_mps(150.0); /* past 400 m (141 km/h) */
    pt_perf_sim *s;
    assert_int_equal(pt_perf_sim_create(m, &o, 0, &s, NULL), PT_OK);
    pt_perf_result r;
    assert_int_equal(pt_perf_run(s, &r, NULL), PT_OK);
    double v = pt_kmh_to_mps(100.0);
    assert_rel(r.t_0_100_kmh_s, pt_cpp_time_no_resistance_s(1200.0, 60000.0, v), 1e-6);
    assert_rel(r.t_0_100_kmh_s, 1200.0 * v * v / (2.0 * 60000.0), 1e-6);
    /* 400 m: v = (3 P x / m)^(1/3), t = m v^2 / (2P) */
    double v400 = cbrt(3.0 * 60000.0 * 400.0 / 1200.0);
    assert_rel(r.t_0_400_m_s, 1200.0 * v400 * v400 / 120000.0, 1e-6);
    assert_rel(pt_cpp_distance_no_resistance_m(1200.0, 60000.0, v400), 400.0, 1e-12);
    /* audit: all of the source work is kinetic energy (no resistance, eta = 1) */
    assert_rel(r.audit.engine_j, r.audit.kinetic_translational_j, 1e-6);
    pt_perf_sim_destroy(s);
    pt_model_destroy(m);
}

static void test_cpp_published_example(void **state)
{
    (void)state;
    const double hp_w = 745.69987158227022; /* 550 ft lbf/s */
    const double mass = 4000.0 * 0.45359237, p = 100.0 * hp_w;
    pt_model *m = road_load_car(mass, 0.0, 0.0, 0.0);
    pt_perf_opts o = ideal_opts(PT_PERF_CPP);
    o.power_w = p;
    o.t_max_s = 10.0;
    pt_perf_sim *s;
    assert_int_equal(pt_perf_sim_create(m, &o, 0, &s, NULL), PT_OK);
    pt_perf_result r;
    assert_int_equal(pt_perf_run(s, &r, NULL), PT_OK);
    assert_near(r.t_end_s, 10.0, 1e-12);
    /* the published figures carry 12 digits; the integrator's tolerance is 1e-8 */
    assert_rel(pt_mps_to_mph(r.v_end_mps), 64.1339193918, 1e-6);
    assert_rel(r.x_end_m / 0.3048, 627.087211833, 1e-6);
    pt_perf_sim_destroy(s);
    pt_model_destroy(m);
}

static double simpson_cpp(double mass, double p, double f0, double c, double v)
{
    /* t = int_0^v m u / (P - F0 u - C u^3) du, composite Simpson, 20000 intervals */
    const int n = 20000;
    double h = v / n, sum = 0.0;
    for (int i = 0; i <= n; i++) {
        double u = i * h;
        double f = mass * u / (p - f0 * u - c * u * u * u);
        sum += (i == 0 || i == n) ? f : (i % 2 ? 4.0 * f : 2.0 * f);
    }
    return sum * h / 3.0;
}

static void test_cpp_with_resistance(void **state)
{
    (void)state;
    const double mass = 1400.0, p = 70000.0, f0 = 150.0, c = 0.42;
    double vmax;
    double v = pt_kmh_to_mps(100.0);
    double t_cf = pt_cpp_time_s(mass, p, f0, c, v, &vmax);
    /* the closed form against quadrature (Simpson error ~ h^4, far below 1e-8 here) */
    assert_rel(t_cf, simpson_cpp(mass, p, f0, c, v), 1e-8);
    assert_near(p - f0 * vmax - c * vmax * vmax * vmax, 0.0, 1e-6);
    /* the simulator against the closed form */
    pt_model *m = road_load_car(mass, f0, 0.0, c);
    pt_perf_opts o = ideal_opts(PT_PERF_CPP);
    o.power_w = p;
    o.stop_speed_mps = pt_kmh_to_mps(121.0);
    pt_perf_sim *s;
    assert_int_equal(pt_perf_sim_create(m, &o, 0, &s, NULL), PT_OK);
    pt_perf_result r;
    assert_int_equal(pt_perf_run(s, &r, NULL), PT_OK);
    assert_rel(r.t_0_100_kmh_s, t_cf, 1e-6);
    assert_rel(r.t_80_120_kmh_s,
               pt_cpp_time_s(mass, p, f0, c, pt_kmh_to_mps(120.0), NULL) - pt_cpp_time_s(mass, p, f0, c, pt_kmh_to_mps(80.0), NULL),
               1e-5);
    pt_perf_static st;
    assert_int_equal(pt_perf_static_analysis(s, &st, NULL), PT_OK);
    assert_rel(st.v_max_mps, vmax, 1e-7);
    pt_perf_sim_destroy(s);
    pt_model_destroy(m);
}

static void test_ctp(void **state)
{
    (void)state;
    const double mass = 1300.0, f0 = 140.0, c = 0.4, torque = 100.0;
    pt_model *m = road_load_car(mass, f0, 0.0, c);
    pt_perf_opts o = ideal_opts(PT_PERF_CTP);
    o.torque_nm = torque;
    o.stop_speed_mps = pt_kmh_to_mps(180.0); /* past 400 m (165 km/h) */
    pt_perf_sim *s;
    assert_int_equal(pt_perf_sim_create(m, &o, 0, &s, NULL), PT_OK);
    pt_perf_result r;
    assert_int_equal(pt_perf_run(s, &r, NULL), PT_OK);
    double f = torque * 3.0 * 4.0 / 0.3; /* T N_1 eta / r with eta = 1 */
    assert_rel(r.t_0_100_kmh_s, pt_ctp_time_s(mass, f, f0, c, pt_kmh_to_mps(100.0)), 1e-6);
    /* x(v) inverted: the speed at 400 m is sqrt(K/C (1 - exp(-2 C x / m))) */
    double k = f - f0;
    double v400 = sqrt(k / c * (1.0 - exp(-2.0 * c * 400.0 / mass)));
    assert_rel(pt_ctp_distance_m(mass, f, f0, c, v400), 400.0, 1e-10);
    assert_rel(r.t_0_400_m_s, pt_ctp_time_s(mass, f, f0, c, v400), 1e-6);
    pt_perf_static st;
    assert_int_equal(pt_perf_static_analysis(s, &st, NULL), PT_OK);
    assert_rel(st.v_max_mps, sqrt(k / c), 1e-7);
    pt_perf_sim_destroy(s);
    pt_model_destroy(m);
}

static void test_coastdown_closed_form(void **state)
{
    (void)state;
    const double mass = 1500.0, f0 = 160.0, c = 0.45;
    pt_model *m = road_load_car(mass, f0, 0.0, c);
    pt_coastdown_opts o = pt_coastdown_opts_default();
    o.rotating_masses = 0;
    o.v0_mps = pt_kmh_to_mps(120.0);
    o.v_end_mps = 0.5;
    o.sample_dt_s = 1.0;
    double t[1000], v[1000], x[1000];
    int n = 0;
    assert_int_equal(pt_coastdown_simulate(m, &o, 1000, t, v, x, &n, NULL), PT_OK);
    assert_true(n > 50);
    for (int i = 0; i < n; i++) assert_near(v[i], pt_coastdown_speed_mps(mass, f0, c, o.v0_mps, t[i]), 1e-6);
    /* stop time and distance: the end-speed event at 0.5 m/s lies just before the stop */
    double ts = pt_coastdown_stop_time_s(mass, f0, c, o.v0_mps);
    assert_true(t[n - 1] < ts && ts - t[n - 1] < 0.5 * mass / f0 * 1.01);
    assert_near(pt_coastdown_speed_mps(mass, f0, c, o.v0_mps, ts), 0.0, 1e-9);
    double xs = pt_coastdown_stop_distance_m(mass, f0, c, o.v0_mps);
    assert_true(x[n - 1] < xs && xs - x[n - 1] < 2.0);
    pt_model_destroy(m);
}

static void test_power_for_target(void **state)
{
    (void)state;
    pt_model *m = road_load_car(1200.0, 0.0, 0.0, 0.0);
    pt_perf_opts o = ideal_opts(PT_PERF_CPP);
    double p;
    assert_int_equal(pt_cpp_power_for_time(m, &o, pt_kmh_to_mps(100.0), 8.0, &p, NULL), PT_OK);
    double v = pt_kmh_to_mps(100.0);
    assert_rel(p, 1200.0 * v * v / (2.0 * 8.0), 1e-5); /* bisection to 1e-7, integrator 1e-8 */
    pt_model_destroy(m);
}

static pt_model *engine_car(void)
{
    pt_vehicle_def d = pt_vehicle_def_default();
    d.body.mass_kg = 1400.0;
    d.body.frontal_area_m2 = 2.2;
    d.body.drag_coefficient = 0.3;
    d.body.rolling_resistance_coefficient = 0.01;
    d.tyres.rolling_radius_m = 0.31;
    d.tyres.wheels_inertia_kgm2 = 2.8;
    const double rpm[] = {1000, 2000, 3000, 4000, 5000, 6000}, tq[] = {110, 150, 170, 175, 165, 145};
    d.engine.full_load_torque.n = 6;
    for (int i = 0; i < 6; i++) {
        d.engine.full_load_torque.x[i] = pt_rpm_to_radps(rpm[i]);
        d.engine.full_load_torque.y[i] = tq[i];
    }
    d.engine.inertia_kgm2 = 0.18;
    const double g[] = {3.6, 2.1, 1.4, 1.03, 0.81};
    d.transmission.n_gears = 5;
    memcpy(d.transmission.gear_ratios, g, sizeof g);
    d.transmission.final_drive_ratio = 4.06;
    d.transmission.efficiency = 0.94;
    d.transmission.shift_time_s = 0.3;
    return pt_test_model(&d);
}

static double wot_time(const pt_model *m, pt_perf_integrator integ, double tol)
{
    pt_perf_opts o = pt_perf_opts_default();
    o.integrator = integ;
    o.rel_tol = tol;
    o.sample_dt_s = 0.0;
    pt_perf_sim *s;
    assert_int_equal(pt_perf_sim_create(m, &o, 0, &s, NULL), PT_OK);
    pt_perf_result r;
    assert_int_equal(pt_perf_run(s, &r, NULL), PT_OK);
    assert_true(r.n_shifts >= 2);
    pt_perf_sim_destroy(s);
    return r.t_0_100_kmh_s;
}

static void test_wot_converged(void **state)
{
    (void)state;
    pt_model *m = engine_car();
    /* converged reference: CVODE (BDF/Adams through pt_ode.h) at 1e-12 */
    double ref = wot_time(m, PT_PERF_INTEGRATOR_CVODE, 1e-12);
    double dp5 = wot_time(m, PT_PERF_INTEGRATOR_DP5, 1e-8), cv = wot_time(m, PT_PERF_INTEGRATOR_CVODE, 1e-8);
    double dp5_tight = wot_time(m, PT_PERF_INTEGRATOR_DP5, 1e-12);
    assert_true(ref > 5.0 && ref < 20.0);
    assert_rel(dp5, ref, 1e-3); /* the 0.1 % */
    assert_rel(cv, ref, 1e-3);
    assert_rel(dp5, ref, 1e-6); /* what the default tolerance actually gives */
    assert_rel(dp5_tight, ref, 1e-9); /* both integrators converge to the same answer */
    pt_model_destroy(m);
}

static void test_cvode_closed_form(void **state)
{
    (void)state;
    /* the CVODE path against the CPP closed form as well */
    const double mass = 1400.0, p = 70000.0, f0 = 150.0, c = 0.42;
    pt_model *m = road_load_car(mass, f0, 0.0, c);
    pt_perf_opts o = ideal_opts(PT_PERF_CPP);
    o.integrator = PT_PERF_INTEGRATOR_CVODE;
    o.power_w = p;
    o.stop_speed_mps = pt_kmh_to_mps(101.0);
    pt_perf_sim *s;
    assert_int_equal(pt_perf_sim_create(m, &o, 0, &s, NULL), PT_OK);
    pt_perf_result r;
    assert_int_equal(pt_perf_run(s, &r, NULL), PT_OK);
    assert_rel(r.t_0_100_kmh_s, pt_cpp_time_s(mass, p, f0, c, pt_kmh_to_mps(100.0), NULL), 1e-6);
    pt_perf_sim_destroy(s);
    pt_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cpp_no_resistance), cmocka_unit_test(test_cpp_published_example),
        cmocka_unit_test(test_cpp_with_resistance),
        cmocka_unit_test(test_ctp),               cmocka_unit_test(test_coastdown_closed_form),
        cmocka_unit_test(test_power_for_target),  cmocka_unit_test(test_wot_converged),
        cmocka_unit_test(test_cvode_closed_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
