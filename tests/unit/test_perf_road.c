/* Road, tyre and torque-generator basics:
 *  - static axle loads (W_f = W c / L) and their sum W cos(theta) on a grade;
 *  - the adhesion limit against Gillespie's closed forms (Fundamentals of Vehicle Dynamics,
 *    ch. 2, traction-limited acceleration, rolling and aero neglected):
 *      front drive  F = mu W (c/L) / (1 + mu h/L),   rear drive  F = mu W (b/L) / (1 - mu h/L),
 *    all-wheel drive F = mu W;
 *  - Wong's rolling coefficient 0.01 (1 + V/160) at 160 km/h is 0.02 (Theory of Ground
 *    Vehicles, ch. 1), Gillespie's f0 + 3.24 fs (V/100)^2.5 at 100 mph is f0 + 3.24 fs;
 *  - Magic Formula: peak force D = mu Fz (C > 1), slip stiffness B C D at zero slip, the
 *    inverse round trip; the linear model and its cap;
 *  - motor: constant torque to the base speed, constant power above, zero above max speed;
 *  - the default part-throttle model interpolates linearly between closed throttle and WOT. */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "pt/pt_perf.h"
#include "pt/pt_units.h"

static pt_vehicle_def base_def(void)
{
    pt_vehicle_def d = pt_vehicle_def_default();
    d.body.mass_kg = 1500.0;
    d.body.frontal_area_m2 = 2.2;
    d.body.drag_coefficient = 0.3;
    d.body.cg_height_m = 0.55;
    d.body.wheelbase_m = 2.7;
    d.body.cg_to_front_axle_m = 1.2;
    d.body.tyre_road_friction = 0.85;
    d.tyres.rolling_radius_m = 0.31;
    d.transmission.final_drive_ratio = 9.0;
    d.motor.max_power_w = 80000.0;
    d.motor.max_torque_nm = 250.0;
    d.motor.max_speed_radps = pt_rpm_to_radps(12000.0);
    return d;
}

static void test_axle_loads(void **state)
{
    (void)state;
    pt_vehicle_def d = base_def();
    pt_model *m = pt_test_model(&d);
    double w = 1500.0 * 9.81, f, r;
    pt_axle_loads(m, 0.0, 0.0, 0.0, &f, &r);
    assert_rel(f, w * (2.7 - 1.2) / 2.7, 1e-12);
    assert_rel(r, w * 1.2 / 2.7, 1e-12);
    /* acceleration moves m a h / L to the rear */
    double f2, r2;
    pt_axle_loads(m, 3.0, 0.0, 0.0, &f2, &r2);
    assert_rel(f - f2, 1500.0 * 3.0 * 0.55 / 2.7, 1e-12);
    /* on a 20 % grade the loads sum to W cos(theta) */
    pt_axle_loads(m, 0.0, 0.2, 0.0, &f2, &r2);
    assert_rel(f2 + r2, w * cos(atan(0.2)), 1e-12);
    pt_model_destroy(m);
}

static void test_traction_limit_gillespie(void **state)
{
    (void)state;
    const double mu = 0.85, h = 0.55, L = 2.7, b = 1.2, c = L - b, w = 1500.0 * 9.81;
    pt_vehicle_def d = base_def();
    d.body.drive = PT_DRIVE_FRONT;
    pt_model *m = pt_test_model(&d);
    assert_rel(pt_traction_limit_n(m, 0.0, 0.0, 0.0, 1500.0), mu * w * (c / L) / (1.0 + mu * h / L), 1e-12);
    pt_model_destroy(m);
    d.body.drive = PT_DRIVE_REAR;
    m = pt_test_model(&d);
    assert_rel(pt_traction_limit_n(m, 0.0, 0.0, 0.0, 1500.0), mu * w * (b / L) / (1.0 - mu * h / L), 1e-12);
    /* the limit is consistent: F = mu W_r(a(F)) */
    double fl = pt_traction_limit_n(m, 0.1, 300.0, 100.0, 1550.0);
    double a = (fl - 300.0) / 1550.0;
    assert_rel(fl, mu * pt_driven_axle_load(m, a, 0.1, 100.0), 1e-12);
    pt_model_destroy(m);
    d.body.drive = PT_DRIVE_ALL;
    m = pt_test_model(&d);
    assert_rel(pt_traction_limit_n(m, 0.0, 0.0, 0.0, 1500.0), mu * w, 1e-12);
    pt_model_destroy(m);
}

static void test_rolling_correlations(void **state)
{
    (void)state;
    assert_near(pt_rolling_coefficient_wong(pt_kmh_to_mps(160.0)), 0.02, 1e-15);
    assert_near(pt_rolling_coefficient_wong(0.0), 0.01, 1e-15);
    assert_near(pt_rolling_coefficient_gillespie(0.009, 0.0025, pt_mph_to_mps(100.0)), 0.009 + 3.24 * 0.0025, 1e-14);
    /* SAE J2452 with alpha = beta = 0 reduces to the quadratic in km/h */
    assert_near(pt_rolling_force_sae_j2452(220e3, 4000.0, 0.0, 0.0, 40.0, 0.1, 0.001, pt_kmh_to_mps(100.0)),
                40.0 + 10.0 + 10.0, 1e-10);
    /* beta = 1, alpha = 0: proportional to load */
    assert_near(pt_rolling_force_sae_j2452(220e3, 4000.0, 0.0, 1.0, 0.01, 0.0, 0.0, 0.0), 40.0, 1e-10);
    pt_vehicle_def d = base_def();
    pt_model *m = pt_test_model(&d);
    pt_road_forces rf;
    pt_road_forces_eval(m, 30.0, 0.0, &rf);
    assert_rel(rf.aero_n, 0.5 * 1.225 * 0.3 * 2.2 * 900.0, 1e-12);
    assert_rel(rf.rolling_n, 0.01 * 1500.0 * 9.81, 1e-12);
    assert_rel(rf.power_w, rf.total_n * 30.0, 1e-12);
    pt_model_destroy(m);
    /* head wind of 5 m/s: air speed 35 m/s; tail wind 5 m/s: 25 m/s */
    d.environment.wind_speed_mps = 5.0;
    m = pt_test_model(&d);
    pt_road_forces_eval(m, 30.0, 0.0, &rf);
    assert_rel(rf.aero_n, 0.5 * 1.225 * 0.3 * 2.2 * 35.0 * 35.0, 1e-12);
    pt_model_destroy(m);
    d.environment.wind_speed_mps = -5.0;
    m = pt_test_model(&d);
    pt_road_forces_eval(m, 30.0, 0.0, &rf);
    assert_rel(rf.aero_n, 0.5 * 1.225 * 0.3 * 2.2 * 25.0 * 25.0, 1e-12);
    pt_model_destroy(m);
}

static void test_magic_formula(void **state)
{
    (void)state;
    pt_tyre_def t = base_def().tyres;
    t.slip_model = PT_SLIP_MAGIC; /* defaults B 10, C 1.9, E 0.97 (Pacejka's illustration) */
    const double mu = 0.9, fz = 4000.0;
    double fp, sp;
    pt_tyre_peak(&t, mu, fz, &fp, &sp);
    assert_rel(fp, mu * fz, 1e-9);
    assert_true(sp > 0.02 && sp < 0.3);
    /* the peak is where the sine's argument reaches pi/2 (about 0.182 slip for these factors) */
    double bs = t.magic_b * sp;
    assert_near(t.magic_c * atan(bs - t.magic_e * (bs - atan(bs))), 1.5707963267948966, 1e-6);
    assert_near(sp, 0.182, 0.002);
    /* slip stiffness B C D at zero slip */
    double h = 1e-7;
    assert_rel(pt_tyre_force_n(&t, mu, h, fz) / h, t.magic_b * t.magic_c * mu * fz, 1e-5);
    /* inverse round trip on the rising branch */
    for (double f = 200.0; f < 3500.0; f += 500.0) {
        double s;
        assert_int_equal(pt_tyre_slip_for_force(&t, mu, f, fz, &s), PT_OK);
        assert_rel(pt_tyre_force_n(&t, mu, s, fz), f, 1e-9);
    }
    double s;
    assert_int_equal(pt_tyre_slip_for_force(&t, mu, 1.01 * mu * fz, fz, &s), PT_ERR_INFEASIBLE);
    /* linear model: k Fz s, capped at mu Fz */
    t.slip_model = PT_SLIP_LINEAR;
    assert_rel(pt_tyre_force_n(&t, mu, 0.01, fz), t.slip_stiffness * fz * 0.01, 1e-12);
    assert_rel(pt_tyre_force_n(&t, mu, 0.5, fz), mu * fz, 1e-12);
    /* SAE slip: w r = 1.1 v gives 0.1/1.1 */
    assert_rel(pt_tyre_slip(110.0 / 0.3, 0.3, 100.0), 10.0 / 110.0, 1e-12);
    assert_near(pt_tyre_slip(0.0, 0.3, 0.0), 0.0, 0.0);
}

static void test_motor_and_throttle(void **state)
{
    (void)state;
    pt_vehicle_def d = base_def();
    pt_model *m = pt_test_model(&d);
    double wb = 80000.0 / 250.0; /* base speed */
    assert_near(pt_motor_max_torque_nm(m, 0.5 * wb), 250.0, 1e-12);
    assert_rel(pt_motor_max_torque_nm(m, 2.0 * wb), 80000.0 / (2.0 * wb), 1e-12);
    assert_near(pt_motor_max_torque_nm(m, pt_rpm_to_radps(12001.0)), 0.0, 0.0);
    pt_model_destroy(m);
    /* engine: linear part throttle between closed throttle and WOT */
    d.engine.full_load_torque.n = 2;
    d.engine.full_load_torque.x[0] = 100.0, d.engine.full_load_torque.x[1] = 600.0;
    d.engine.full_load_torque.y[0] = 100.0, d.engine.full_load_torque.y[1] = 150.0;
    d.engine.closed_throttle_torque.n = 2;
    d.engine.closed_throttle_torque.x[0] = 100.0, d.engine.closed_throttle_torque.x[1] = 600.0;
    d.engine.closed_throttle_torque.y[0] = -10.0, d.engine.closed_throttle_torque.y[1] = -30.0;
    d.transmission.n_gears = 1;
    d.transmission.gear_ratios[0] = 1.0;
    m = pt_test_model(&d);
    assert_near(pt_part_throttle_linear(m, 350.0, 1.0, NULL), 125.0, 1e-12);
    assert_near(pt_part_throttle_linear(m, 350.0, 0.0, NULL), -20.0, 1e-12);
    assert_near(pt_part_throttle_linear(m, 350.0, 0.5, NULL), 52.5, 1e-12);
    /* the governor takes the torque to 0 within 2 % above max speed */
    assert_near(pt_engine_full_load_nm(m, 600.0 * 1.021), 0.0, 0.0);
    assert_near(pt_engine_full_load_nm(m, 600.0 * 1.01), 75.0, 1e-9);
    pt_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axle_loads),          cmocka_unit_test(test_traction_limit_gillespie),
        cmocka_unit_test(test_rolling_correlations), cmocka_unit_test(test_magic_formula),
        cmocka_unit_test(test_motor_and_throttle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
