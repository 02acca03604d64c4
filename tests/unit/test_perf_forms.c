/* The vehicle-file forms of the performance chapter:
 *  - part throttle: the MT model (the engine chapter's formula, normalised to the full-load curve)
 *    and the linear model both give the full-load torque at full throttle; the MT torque equals
 *    the formula T_ct + (T_fl - T_ct) F(w, 100u) / F(w, 100), F = [1 + exp(A - B th)]^(-C w^D),
 *    written out here; it rises with throttle; engine.part_throttle_model picks the default; a
 *    pedal-cycle run at part throttle with the MT model is never faster than WOT, and a wider
 *    fixed throttle is never slower;
 *  - rolling resistance: vehicle.rolling_resistance.model power_law equals the SAE J2452 form
 *    n p^alpha Z^beta (a + b V + c V^2) (written out, and pt_rolling_force_sae_j2452) on a flat
 *    road, and the polynomial times cos(theta) on a grade (the documented approximation); wong
 *    equals pt_rolling_coefficient_wong m g; constant uses the coefficient; bad constants fail
 *    with their field;
 *  - the torque-loss driveline model from transmission.loss_* equals the same terms given as
 *    options, and options >= 0 override the file.
 * Tolerances: 1e-12 relative where the same arithmetic is rearranged (a few roundings); 1e-9
 * for two coast-downs of equations equal to rounding; 1e-6 where a pedal-cycle run is compared
 * with WOT (the same equations integrated with restarts at the pedal breakpoints, rel_tol 1e-8
 * accumulated over the run, as in test_perf_props). */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "pt/pt_perf.h"
#include "pt/pt_units.h"

static pt_vehicle_def car_def(void)
{
    static const double tq[6] = {110, 150, 170, 175, 165, 145}; /* 1000-6000 rpm */
    static const double ct[2] = {-12.0, -40.0};                /* motoring torque, 1000 and 6000 rpm */
    pt_vehicle_def d = pt_vehicle_def_default();
    d.body.mass_kg = 1400.0;
    d.body.frontal_area_m2 = 2.2;
    d.body.drag_coefficient = 0.3;
    d.body.rolling_resistance_coefficient = 0.01;
    d.tyres.rolling_radius_m = 0.31;
    d.tyres.wheels_inertia_kgm2 = 2.8;
    d.engine.full_load_torque.n = 6;
    for (int i = 0; i < 6; i++) {
        d.engine.full_load_torque.x[i] = pt_rpm_to_radps(1000.0 + 1000.0 * i);
        d.engine.full_load_torque.y[i] = tq[i];
    }
    d.engine.closed_throttle_torque.n = 2;
    for (int i = 0; i < 2; i++) {
        d.engine.closed_throttle_torque.x[i] = pt_rpm_to_radps(1000.0 + 5000.0 * i);
        d.engine.closed_throttle_torque.y[i] = ct[i];
    }
    d.engine.inertia_kgm2 = 0.18;
    const double g[] = {3.6, 2.1, 1.4, 1.03, 0.81};
    d.transmission.n_gears = 5;
    memcpy(d.transmission.gear_ratios, g, sizeof g);
    d.transmission.final_drive_ratio = 4.06;
    d.transmission.efficiency = 0.94;
    d.transmission.shift_time_s = 0.3;
    return d;
}

/* ---- part throttle ------------------------------------------------------------------------- */

static double mt_formula(const pt_engine_def *e, double w, double th_pct)
{
    return pow(1.0 + exp(e->mt_a - e->mt_b_per_pct * th_pct), -e->mt_c * pow(w, e->mt_d));
}

static void test_part_throttle_models(void **state)
{
    (void)state;
    pt_vehicle_def d = car_def();
    pt_model *m = pt_test_model(&d);
    const pt_engine_def *e = &pt_model_def(m)->engine;
    assert_true(pt_part_throttle_default(m) == pt_part_throttle_mt); /* the default model */
    for (int i = 0; i <= 20; i++) {
        double w = pt_rpm_to_radps(1000.0 + 250.0 * i);
        double tfl = pt_engine_full_load_nm(m, w);
        double tct = pt_table1d_eval(pt_model_closed_throttle(m), w, NULL);
        /* full throttle: the full-load curve in both models (exact: both return it) */
        assert_true(pt_part_throttle_mt(m, w, 1.0, NULL) == tfl);
        assert_true(pt_part_throttle_linear(m, w, 1.0, NULL) == tfl);
        double prev = -INFINITY;
        for (int k = 0; k <= 20; k++) {
            double u = k / 20.0;
            double t = pt_part_throttle_mt(m, w, u, NULL);
            double f = mt_formula(e, w, 100.0 * u) / mt_formula(e, w, 100.0);
            /* 1e-12: the same expression, pow/exp rounding */
            assert_near(t, tct + f * (tfl - tct), 1e-12 * fabs(tfl - tct) + 1e-12);
            assert_true(t > prev); /* rises with throttle (B > 0, C > 0) */
            assert_true(t <= tfl && t >= tct);
            prev = t;
        }
    }
    pt_model_destroy(m);
    d.engine.part_throttle_model = PT_PART_THROTTLE_LINEAR;
    m = pt_test_model(&d);
    assert_true(pt_part_throttle_default(m) == pt_part_throttle_linear);
    pt_model_destroy(m);
    d.engine.part_throttle_model = 7;
    pt_model *bad = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_model_create(&d, &bad, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "engine.part_throttle_model");
}

static void test_pcp_mt_not_faster_than_wot(void **state)
{
    (void)state;
    pt_vehicle_def d = car_def();
    pt_model *m = pt_test_model(&d);
    pt_perf_opts o = pt_perf_opts_default();
    o.sample_dt_s = 0.0;
    o.t_max_s = 40.0;
    pt_perf_result wot = pt_test_perf_run(m, &o);
    double prev_x = 0.0, prev_v = 0.0;
    for (int k = 1; k <= 5; k++) {
        double u = 0.2 * k;
        double tx[2] = {0.0, 40.0}, ty[2] = {u, u};
        pt_table1d *thr = NULL;
        assert_int_equal(pt_table1d_create(2, tx, ty, PT_OOR_CLAMP, &thr, NULL), PT_OK);
        pt_perf_opts p = o;
        p.mode = PT_PERF_PCP;
        p.throttle_by_time = thr;
        assert_true(p.part_throttle == NULL); /* the vehicle's default: mt */
        pt_perf_result r = pt_test_perf_run(m, &p);
        /* never faster than WOT; a wider pedal never slower. 1e-6: u = 1 is the WOT run integrated
         * with the pedal's restarts (rel_tol 1e-8 accumulated over the run, as test_perf_props) */
        assert_true(r.x_end_m <= wot.x_end_m * (1.0 + 1e-6));
        assert_true(r.v_end_mps <= wot.v_end_mps * (1.0 + 1e-6));
        assert_true(r.x_end_m >= prev_x && r.v_end_mps >= prev_v); /* 20 %: may not move off (T < 0) */
        if (!isnan(r.t_0_100_kmh_s)) assert_true(r.t_0_100_kmh_s >= wot.t_0_100_kmh_s * (1.0 - 1e-6));
        prev_x = r.x_end_m;
        prev_v = r.v_end_mps;
        /* fixed throttle (FTP) with the same throttle: the same run */
        pt_perf_opts f = o;
        f.throttle = u;
        pt_perf_sim *fs;
        assert_int_equal(pt_perf_sim_create(m, &f, 0, &fs, NULL), PT_OK);
        pt_perf_result rf;
        pt_status st = pt_perf_run(fs, &rf, NULL);
        pt_perf_sim_destroy(fs);
        if (st == PT_ERR_INFEASIBLE) assert_true(r.x_end_m == 0.0); /* neither moves off */
        else assert_true(st == PT_OK && rf.x_end_m <= wot.x_end_m * (1.0 + 1e-6));
        pt_table1d_destroy(thr);
    }
    assert_true(prev_x > 0.5 * wot.x_end_m); /* the full pedal did move the car */
    /* the two models differ at part throttle and agree at full throttle */
    pt_perf_opts a = o, b = o;
    a.throttle = b.throttle = 0.5;
    b.part_throttle = pt_part_throttle_linear;
    pt_perf_result ra = pt_test_perf_run(m, &a), rb = pt_test_perf_run(m, &b);
    assert_true(fabs(ra.x_end_m - rb.x_end_m) > 1.0);
    a.throttle = b.throttle = 1.0;
    ra = pt_test_perf_run(m, &a);
    rb = pt_test_perf_run(m, &b);
    assert_true(ra.x_end_m == rb.x_end_m);
    pt_model_destroy(m);
}

/* ---- rolling-resistance forms -------------------------------------------------------------- */

static void test_rolling_power_law(void **state)
{
    (void)state;
    pt_vehicle_def d = car_def();
    d.body.rolling_model = PT_ROLLING_POLYNOMIAL; /* what the loader sets for the section */
    d.body.rolling_form = PT_ROLLING_FORM_POWER_LAW;
    d.body.rolling_tyre_pressure_pa = 220e3;
    d.body.rolling_tyre_count = 4;
    /* constants of the SAE J2452 form's size (alpha, beta as in the standard's examples) */
    d.body.rolling_pl_alpha = -0.4;
    d.body.rolling_pl_beta = 0.85;
    d.body.rolling_pl_a = 0.0666;
    d.body.rolling_pl_b_h_per_km = 1.6e-5;
    d.body.rolling_pl_c_h2_per_km2 = 5.9e-7;
    pt_model *m = pt_test_model(&d);
    double mg = d.body.mass_kg * d.environment.gravity_mps2, z = mg / 4.0;
    for (int i = 0; i <= 12; i++) {
        double v = 5.0 * i, vk = 3.6 * v;
        double expect = 4.0 * pow(220.0, -0.4) * pow(z, 0.85) * (0.0666 + 1.6e-5 * vk + 5.9e-7 * vk * vk);
        double lib = 4.0 * pt_rolling_force_sae_j2452(220e3, z, -0.4, 0.85, 0.0666, 1.6e-5, 5.9e-7, v);
        double fr;
        pt_model_road_load(m, v, 0.0, &fr, NULL, NULL);
        assert_rel(fr, expect, 1e-12); /* rearranged products: a few roundings */
        assert_rel(fr, lib, 1e-12);
        /* on a grade: the flat value times cos(theta) */
        double fg;
        pt_model_road_load(m, v, 0.2, &fg, NULL, NULL);
        assert_rel(fg, expect * cos(atan(0.2)), 1e-12);
        pt_road_forces rf;
        pt_road_forces_eval(m, v, 0.0, &rf);
        assert_rel(rf.rolling_n, expect, 1e-12);
    }
    pt_model_destroy(m);

    /* bad constants fail with their field */
    pt_diag diag;
    pt_model *bad = NULL;
    pt_vehicle_def e = d;
    e.body.rolling_tyre_pressure_pa = 0.0;
    pt_diag_clear(&diag);
    assert_int_equal(pt_model_create(&e, &bad, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "vehicle.rolling_resistance.tyre_pressure_kpa");
    e = d;
    e.body.rolling_pl_a = -1.0;
    pt_diag_clear(&diag);
    assert_int_equal(pt_model_create(&e, &bad, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "vehicle.rolling_resistance.a");
    e = d;
    e.body.f0 = 0.012;
    pt_diag_clear(&diag);
    assert_int_equal(pt_model_create(&e, &bad, &diag), PT_ERR_INVALID_ARG);
    assert_string_equal(diag.field, "vehicle.rolling_resistance.f0");
    e = d;
    e.body.rolling_tyre_count = 40;
    pt_diag_clear(&diag);
    assert_int_equal(pt_model_create(&e, &bad, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "vehicle.rolling_resistance.tyre_count");
    e = d;
    e.body.rolling_model = PT_ROLLING_ROAD_LOAD;
    e.body.road_load_a_n = 150.0;
    e.body.road_load_c_n_per_mps2 = 0.4;
    pt_diag_clear(&diag);
    assert_int_equal(pt_model_create(&e, &bad, &diag), PT_ERR_INVALID_ARG);
    assert_string_equal(diag.field, "vehicle.rolling_resistance.model");
    assert_null(bad);
}

static void test_rolling_wong_and_constant(void **state)
{
    (void)state;
    pt_vehicle_def d = car_def();
    d.body.rolling_model = PT_ROLLING_POLYNOMIAL;
    d.body.rolling_form = PT_ROLLING_FORM_WONG;
    pt_model *m = pt_test_model(&d);
    double mg = d.body.mass_kg * d.environment.gravity_mps2;
    for (int i = 0; i <= 12; i++) {
        double v = 5.0 * i, fr;
        pt_model_road_load(m, v, 0.0, &fr, NULL, NULL);
        assert_rel(fr, pt_rolling_coefficient_wong(v) * mg, 1e-12);
        assert_rel(fr, 0.01 * (1.0 + 3.6 * v / 160.0) * mg, 1e-12); /* Wong's law written out */
    }
    pt_model_destroy(m);
    /* constant: the coefficient, although the section (polynomial) was given */
    d.body.rolling_form = PT_ROLLING_FORM_CONSTANT;
    d.body.rolling_resistance_coefficient = 0.013;
    m = pt_test_model(&d);
    double fr;
    pt_model_road_load(m, 30.0, 0.0, &fr, NULL, NULL);
    assert_rel(fr, 0.013 * mg, 1e-15);
    pt_model_destroy(m);
    /* the default form leaves the polynomial as it was (existing files unchanged) */
    d.body.rolling_form = PT_ROLLING_FORM_AS_GIVEN;
    d.body.f0 = 0.009;
    d.body.f2_s2_per_m2 = 2e-6;
    m = pt_test_model(&d);
    pt_model_road_load(m, 30.0, 0.0, &fr, NULL, NULL);
    assert_true(fr == (0.009 + 0.0 * 30.0 + 2e-6 * 30.0 * 30.0) * mg * cos(atan(0.0)));
    pt_model_destroy(m);
}

static void test_coastdown_power_law(void **state)
{
    (void)state;
    /* a coast-down with the power law equals one with its polynomial written by hand */
    pt_vehicle_def d = car_def();
    d.body.rolling_model = PT_ROLLING_POLYNOMIAL;
    d.body.rolling_form = PT_ROLLING_FORM_POWER_LAW;
    d.body.rolling_pl_beta = 1.0; /* F = (a + b V + c V^2) m g with alpha = 0: f0 = a, ... */
    d.body.rolling_pl_a = 0.011;
    d.body.rolling_pl_c_h2_per_km2 = 1e-7;
    pt_model *m = pt_test_model(&d);
    pt_vehicle_def q = car_def();
    q.body.rolling_model = PT_ROLLING_POLYNOMIAL;
    q.body.f0 = 0.011;
    q.body.f2_s2_per_m2 = 1e-7 * 3.6 * 3.6;
    pt_model *mq = pt_test_model(&q);
    pt_coastdown_opts co = pt_coastdown_opts_default();
    double t1[400], v1[400], x1[400], t2[400], v2[400], x2[400];
    int n1, n2;
    assert_int_equal(pt_coastdown_simulate(m, &co, 400, t1, v1, x1, &n1, NULL), PT_OK);
    assert_int_equal(pt_coastdown_simulate(mq, &co, 400, t2, v2, x2, &n2, NULL), PT_OK);
    assert_int_equal(n1, n2);
    /* 1e-9: the same equations, coefficients equal to rounding */
    assert_rel(t1[n1 - 1], t2[n2 - 1], 1e-9);
    assert_rel(x1[n1 - 1], x2[n2 - 1], 1e-9);
    pt_model_destroy(m);
    pt_model_destroy(mq);
}

/* ---- torque-loss driveline model from the file ------------------------------------------- */

static void test_loss_keys(void **state)
{
    (void)state;
    pt_vehicle_def d = car_def();
    d.transmission.efficiency = 1.0;
    pt_model *m0 = pt_test_model(&d);
    pt_perf_opts o = pt_perf_opts_default();
    o.sample_dt_s = 0.0;
    o.stop_speed_mps = pt_kmh_to_mps(100.0);
    pt_perf_result base = pt_test_perf_run(m0, &o);
    pt_perf_opts ol = o;
    ol.loss_torque_nm = 4.0;
    ol.loss_nms_per_rad = 0.01;
    ol.loss_fraction = 0.05;
    pt_perf_result by_opts = pt_test_perf_run(m0, &ol);
    d.transmission.loss_torque_nm = 4.0;
    d.transmission.loss_nms_per_rad = 0.01;
    d.transmission.loss_fraction = 0.05;
    pt_model *m1 = pt_test_model(&d);
    pt_perf_result by_file = pt_test_perf_run(m1, &o);
    assert_true(by_file.t_0_100_kmh_s == by_opts.t_0_100_kmh_s); /* the same terms, the same run */
    assert_true(by_file.t_0_100_kmh_s > base.t_0_100_kmh_s);     /* losses slow the car */
    /* options >= 0 override the file: all three 0 switch the loss model off */
    pt_perf_opts off = o;
    off.loss_torque_nm = off.loss_nms_per_rad = off.loss_fraction = 0.0;
    pt_perf_result r_off = pt_test_perf_run(m1, &off);
    assert_true(r_off.t_0_100_kmh_s == base.t_0_100_kmh_s);
    /* bad file values fail with their field */
    pt_diag diag;
    pt_model *bad = NULL;
    d.transmission.loss_fraction = 1.0;
    pt_diag_clear(&diag);
    assert_int_equal(pt_model_create(&d, &bad, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "transmission.loss_fraction");
    d.transmission.loss_fraction = 0.0;
    d.transmission.loss_torque_nm = -1.0;
    pt_diag_clear(&diag);
    assert_int_equal(pt_model_create(&d, &bad, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "transmission.loss_torque_nm");
    pt_model_destroy(m0);
    pt_model_destroy(m1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_part_throttle_models), cmocka_unit_test(test_pcp_mt_not_faster_than_wot),
        cmocka_unit_test(test_rolling_power_law),    cmocka_unit_test(test_rolling_wong_and_constant),
        cmocka_unit_test(test_coastdown_power_law),  cmocka_unit_test(test_loss_keys),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
