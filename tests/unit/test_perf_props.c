/* Properties of performance runs:
 *  - the energy audit closes (source work = losses + road work + kinetic change) to 1e-6 of the
 *    source work, the integrator's tolerance being 1e-8 (with shifts, launch, grade, rotating
 *    masses; and for a pedal-cycle run);
 *  - a heavier car is never faster; a wider throttle is never slower;
 *  - best-acceleration shifts are never slower than shifts at max engine speed (zero shift time:
 *    picking the gear with the larger acceleration at every speed minimises t = int dv / a);
 *  - gradeability without the adhesion limit equals the closed form of
 *    F - F_a = m g (f cos th + sin th), th = asin((F - F_a)/(m g sqrt(1 + f^2))) - atan(f);
 *  - at each gear's top speed the tractive force equals the road load;
 *  - a constant grade table behaves as the constant grade; a constant full pedal as WOT;
 *  - with the Magic Formula tyre the slip stays below its peak slip and costs energy;
 *  - the torque-loss driveline model with only a proportional term k equals the efficiency
 *    1 - k while the engine drives, and its audit closes too. */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "pt/pt_perf.h"
#include "pt/pt_units.h"

static pt_vehicle_def car_def(const double *tq, int n, double max_rpm)
{
    pt_vehicle_def d = pt_vehicle_def_default();
    d.body.mass_kg = 1400.0;
    d.body.frontal_area_m2 = 2.2;
    d.body.drag_coefficient = 0.3;
    d.body.rolling_resistance_coefficient = 0.01;
    d.tyres.rolling_radius_m = 0.31;
    d.tyres.wheels_inertia_kgm2 = 2.8;
    d.driveline.axle_inertia_kgm2 = 0.2;
    d.engine.full_load_torque.n = n;
    for (int i = 0; i < n; i++) {
        d.engine.full_load_torque.x[i] = pt_rpm_to_radps(1000.0 + (max_rpm - 1000.0) * i / (n - 1));
        d.engine.full_load_torque.y[i] = tq[i];
    }
    d.engine.inertia_kgm2 = 0.18;
    const double g[] = {3.6, 2.1, 1.4, 1.03, 0.81};
    d.transmission.n_gears = 5;
    memcpy(d.transmission.gear_ratios, g, sizeof g);
    d.transmission.final_drive_ratio = 4.06;
    d.transmission.efficiency = 0.94;
    d.transmission.gearbox_inertia_kgm2 = 0.02;
    d.transmission.clutch_inertia_kgm2 = 0.02;
    d.transmission.shift_time_s = 0.3;
    return d;
}

static const double petrol_tq[6] = {110, 150, 170, 175, 165, 145};  /* 1000-6000 rpm */
static const double diesel_tq[6] = {180, 250, 250, 210, 150, 100};  /* 1000-4500 rpm, falls steeply */

static double audit_sum(const pt_perf_audit *a)
{
    return a->driveline_loss_j + a->clutch_loss_j + a->slip_loss_j + a->shift_loss_j + a->aero_j + a->rolling_j +
           a->grade_j + a->kinetic_translational_j + a->kinetic_rotational_j;
}

static void test_audit_closes(void **state)
{
    (void)state;
    pt_vehicle_def d = car_def(petrol_tq, 6, 6000.0);
    pt_model *m = pt_test_model(&d);
    pt_perf_opts o = pt_perf_opts_default();
    o.sample_dt_s = 0.0;
    o.grade = 0.03;
    pt_perf_result r = pt_test_perf_run(m, &o);
    assert_true(r.n_shifts >= 3);
    assert_true(r.audit.clutch_loss_j > 0.0 && r.audit.shift_loss_j > 0.0 && r.audit.grade_j > 0.0);
    assert_near(r.audit.engine_j, audit_sum(&r.audit), 1e-6 * r.audit.engine_j);
    /* zero shift time and no rotating masses */
    o.shift_time_s = 0.0;
    o.rotating_masses = 0;
    r = pt_test_perf_run(m, &o);
    assert_near(r.audit.engine_j, audit_sum(&r.audit), 1e-6 * r.audit.engine_j);
    /* a pedal cycle: full pedal, lift, coast, pedal again */
    double tt[] = {0, 8, 9, 15, 16, 25}, uu[] = {1, 1, 0, 0, 0.6, 0.6};
    pt_table1d *thr;
    assert_int_equal(pt_table1d_create(6, tt, uu, PT_OOR_CLAMP, &thr, NULL), PT_OK);
    pt_perf_opts p = pt_perf_opts_default();
    p.mode = PT_PERF_PCP;
    p.throttle_by_time = thr;
    p.sample_dt_s = 0.0;
    r = pt_test_perf_run(m, &p);
    assert_near(r.t_end_s, 25.0, 1e-9);
    assert_near(r.audit.engine_j, audit_sum(&r.audit), 1e-6 * fabs(r.audit.engine_j) + 1e-3);
    pt_table1d_destroy(thr);
    pt_model_destroy(m);
}

static void test_mass_and_throttle_monotonic(void **state)
{
    (void)state;
    double prev = 0.0;
    for (double mass = 900.0; mass <= 2400.0; mass += 150.0) {
        pt_vehicle_def d = car_def(petrol_tq, 6, 6000.0);
        d.body.mass_kg = mass;
        pt_model *m = pt_test_model(&d);
        pt_perf_opts o = pt_perf_opts_default();
        o.sample_dt_s = 0.0;
        pt_perf_result r = pt_test_perf_run(m, &o);
        assert_true(r.t_0_100_kmh_s > prev);
        prev = r.t_0_100_kmh_s;
        pt_model_destroy(m);
    }
    pt_vehicle_def d = car_def(petrol_tq, 6, 6000.0);
    pt_model *m = pt_test_model(&d);
    prev = INFINITY;
    for (double u = 0.6; u <= 1.0 + 1e-12; u += 0.1) {
        pt_perf_opts o = pt_perf_opts_default();
        o.sample_dt_s = 0.0;
        o.throttle = u;
        pt_perf_result r = pt_test_perf_run(m, &o);
        assert_true(r.t_0_100_kmh_s < prev);
        prev = r.t_0_100_kmh_s;
    }
    pt_model_destroy(m);
}

static void test_best_shift_not_slower(void **state)
{
    (void)state;
    const double *curves[2] = {petrol_tq, diesel_tq};
    const double max_rpm[2] = {6000.0, 4500.0};
    for (int k = 0; k < 2; k++) {
        for (int rot = 0; rot <= 1; rot++) {
            pt_vehicle_def d = car_def(curves[k], 6, max_rpm[k]);
            pt_model *m = pt_test_model(&d);
            pt_perf_opts o = pt_perf_opts_default();
            o.sample_dt_s = 0.0;
            o.shift_time_s = 0.0;
            o.rotating_masses = rot;
            pt_perf_result a = pt_test_perf_run(m, &o);
            o.shift = PT_SHIFT_BEST;
            pt_perf_result b = pt_test_perf_run(m, &o);
            /* 1e-7 s: event location and integration noise at rel_tol 1e-8 */
            assert_true(b.t_0_100_kmh_s <= a.t_0_100_kmh_s + 1e-7);
            assert_true(b.t_0_400_m_s <= a.t_0_400_m_s + 1e-7);
            if (k == 1) assert_true(b.t_0_100_kmh_s < a.t_0_100_kmh_s - 1e-3); /* the diesel's curves cross */
            pt_model_destroy(m);
        }
    }
}

static void test_gradeability_and_top_speed(void **state)
{
    (void)state;
    pt_vehicle_def d = car_def(petrol_tq, 6, 6000.0);
    pt_model *m = pt_test_model(&d);
    pt_perf_opts o = pt_perf_opts_default();
    o.traction_limit = 0;
    pt_perf_sim *s;
    assert_int_equal(pt_perf_sim_create(m, &o, 0, &s, NULL), PT_OK);
    const double mg = 1400.0 * 9.81, f = 0.01;
    for (int g = 0; g < 5; g++) {
        double v = pt_rpm_to_radps(3500.0) * 0.31 / (d.transmission.gear_ratios[g] * 4.06);
        double ft = pt_perf_tractive_force_n(s, g, v, NULL);
        double fa = 0.5 * 1.225 * 0.3 * 2.2 * v * v;
        double th = asin((ft - fa) / (mg * sqrt(1.0 + f * f))) - atan(f);
        assert_rel(pt_perf_gradeability_at(s, g, v, NULL), tan(th), 1e-9);
    }
    pt_perf_static st;
    assert_int_equal(pt_perf_static_analysis(s, &st, NULL), PT_OK);
    for (int g = 0; g < 5; g++) {
        double v = st.v_max_gear_mps[g];
        pt_road_forces rf;
        pt_road_forces_eval(m, v, 0.0, &rf);
        if (!st.v_max_engine_limited[g]) assert_rel(pt_perf_tractive_force_n(s, g, v, NULL), rf.total_n, 1e-6);
        if (g > 0) assert_true(st.gradeability_gear[g] < st.gradeability_gear[g - 1]);
    }
    assert_true(st.v_max_gear == 4 || st.v_max_gear == 3);
    assert_true(st.startability > 0.0);
    /* the sweep's cheaper figures agree with the full analysis */
    double vq, gq;
    assert_int_equal(pt_perf_design_figures(s, &vq, &gq, NULL), PT_OK);
    assert_rel(vq, st.v_max_mps, 1e-9);
    assert_rel(gq, st.gradeability_gear[0], 1e-4); /* golden section with fewer iterations */
    /* new ratios: a longer final drive raises the top-gear gradeability's speed range, lowers first-gear grade */
    double g5[5] = {3.6, 2.1, 1.4, 1.03, 0.81};
    assert_int_equal(pt_perf_sim_set_ratios(s, 5, g5, 3.2, NULL), PT_OK);
    double vq2, gq2;
    assert_int_equal(pt_perf_design_figures(s, &vq2, &gq2, NULL), PT_OK);
    assert_true(gq2 < gq);
    g5[0] = -1.0;
    assert_int_equal(pt_perf_sim_set_ratios(s, 5, g5, 3.2, NULL), PT_ERR_OUT_OF_RANGE);
    pt_perf_sim_destroy(s);
    /* the adhesion limit can only lower the gradeability */
    o.traction_limit = 1;
    pt_perf_static st2;
    assert_int_equal(pt_perf_sim_create(m, &o, 0, &s, NULL), PT_OK);
    assert_int_equal(pt_perf_static_analysis(s, &st2, NULL), PT_OK);
    for (int g = 0; g < 5; g++) assert_true(st2.gradeability_gear[g] <= st.gradeability_gear[g] + 1e-12);
    pt_perf_sim_destroy(s);
    pt_model_destroy(m);
}

static void test_tables_match_constants(void **state)
{
    (void)state;
    pt_vehicle_def d = car_def(petrol_tq, 6, 6000.0);
    pt_model *m = pt_test_model(&d);
    pt_perf_opts o = pt_perf_opts_default();
    o.sample_dt_s = 0.0;
    o.grade = 0.04;
    pt_perf_result a = pt_test_perf_run(m, &o);
    double x[2] = {0.0, 5000.0}, g[2] = {0.04, 0.04};
    pt_table1d *gt;
    assert_int_equal(pt_table1d_create(2, x, g, PT_OOR_CLAMP, &gt, NULL), PT_OK);
    o.grade = 0.0;
    o.grade_by_distance = gt;
    pt_perf_result b = pt_test_perf_run(m, &o);
    assert_rel(a.t_0_100_kmh_s, b.t_0_100_kmh_s, 1e-9);
    /* a grade that steepens after 100 m slows the car down */
    double x2[3] = {0.0, 100.0, 200.0}, g2[3] = {0.0, 0.0, 0.08};
    pt_table1d *gt2;
    assert_int_equal(pt_table1d_create(3, x2, g2, PT_OOR_CLAMP, &gt2, NULL), PT_OK);
    o.grade_by_distance = gt2;
    pt_perf_result c = pt_test_perf_run(m, &o);
    o.grade_by_distance = NULL;
    pt_perf_result flat = pt_test_perf_run(m, &o);
    assert_true(c.t_0_400_m_s > flat.t_0_400_m_s);
    assert_rel(c.audit.grade_j, 1400.0 * 9.81 * (sin(atan(0.08)) * (c.x_end_m - 200.0) + 0.5 * 100.0 * 0.08 / sqrt(1 + 0.0064)), 0.05);
    /* full pedal as a history is the WOT run */
    double tt[2] = {0.0, 60.0}, uu[2] = {1.0, 1.0};
    pt_table1d *thr;
    assert_int_equal(pt_table1d_create(2, tt, uu, PT_OOR_CLAMP, &thr, NULL), PT_OK);
    pt_perf_opts p = pt_perf_opts_default();
    p.mode = PT_PERF_PCP;
    p.throttle_by_time = thr;
    p.sample_dt_s = 0.1;
    pt_perf_result e = pt_test_perf_run(m, &p);
    assert_rel(e.t_0_100_kmh_s, flat.t_0_100_kmh_s, 1e-6);
    pt_table1d_destroy(thr);
    pt_table1d_destroy(gt);
    pt_table1d_destroy(gt2);
    pt_model_destroy(m);
}

static void test_tyre_slip_run(void **state)
{
    (void)state;
    pt_vehicle_def d = car_def(petrol_tq, 6, 6000.0);
    d.tyres.slip_model = PT_SLIP_MAGIC;
    pt_model *m = pt_test_model(&d);
    pt_perf_opts o = pt_perf_opts_default();
    pt_perf_sim *s;
    assert_int_equal(pt_perf_sim_create(m, &o, 5000, &s, NULL), PT_OK);
    pt_perf_result r;
    assert_int_equal(pt_perf_run(s, &r, NULL), PT_OK);
    int n;
    const pt_perf_sample *tr = pt_perf_trace(s, &n);
    double smax = 0.0;
    for (int i = 0; i < n; i++) smax = fmax(smax, tr[i].slip);
    double sp;
    pt_tyre_peak(&d.tyres, 0.9, 1.0, NULL, &sp);
    assert_true(smax > 0.0 && smax <= sp + 1e-9);
    assert_true(r.audit.slip_loss_j > 0.0);
    /* quasi-static slip: the audit still closes to the integrator's tolerance */
    assert_near(r.audit.engine_j, audit_sum(&r.audit), 1e-6 * r.audit.engine_j);
    pt_perf_sim_destroy(s);
    pt_model_destroy(m);
}

static void test_loss_model(void **state)
{
    (void)state;
    pt_vehicle_def d = car_def(petrol_tq, 6, 6000.0);
    pt_model *m = pt_test_model(&d);
    pt_perf_opts o = pt_perf_opts_default();
    o.sample_dt_s = 0.0;
    o.stop_speed_mps = pt_kmh_to_mps(100.0);
    pt_perf_result a = pt_test_perf_run(m, &o); /* efficiency 0.94 */
    o.loss_fraction = 0.06;
    pt_perf_result b = pt_test_perf_run(m, &o);
    assert_rel(a.t_0_100_kmh_s, b.t_0_100_kmh_s, 1e-9);
    o.loss_torque_nm = 3.0;
    o.loss_nms_per_rad = 0.01;
    pt_perf_result c = pt_test_perf_run(m, &o);
    assert_true(c.t_0_100_kmh_s > b.t_0_100_kmh_s);
    assert_near(c.audit.engine_j, audit_sum(&c.audit), 1e-6 * c.audit.engine_j);
    /* a loss that leaves less than the resistance: the run says the car cannot move off (it
     * used to chatter at v = 0 without end when the loss vanished at rest) */
    o.loss_fraction = 0.99;
    pt_perf_sim *s;
    assert_int_equal(pt_perf_sim_create(m, &o, 0, &s, NULL), PT_OK);
    pt_perf_result r;
    assert_int_equal(pt_perf_run(s, &r, NULL), PT_ERR_INFEASIBLE);
    pt_perf_sim_destroy(s);
    o.loss_fraction = 1.5;
    assert_int_equal(pt_perf_sim_create(m, &o, 0, &s, NULL), PT_ERR_OUT_OF_RANGE);
    pt_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_audit_closes),          cmocka_unit_test(test_mass_and_throttle_monotonic),
        cmocka_unit_test(test_best_shift_not_slower), cmocka_unit_test(test_gradeability_and_top_speed),
        cmocka_unit_test(test_tables_match_constants), cmocka_unit_test(test_tyre_slip_run),
        cmocka_unit_test(test_loss_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
