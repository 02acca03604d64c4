/* test_driveline.c - the driveline models of a vehicle (pt_driveline.h) against closed forms and
 * properties.
 *
 * Sources: MODELS 6.1 (the rigid model m_eff dv/dt = T n / r - F(v): one real mode
 * -(dF/dv) / m_eff, m_eff = m times the mass factor, Gillespie eq. 2-8); MODELS 6.3 (two inertias
 * on a shaft: w_n = sqrt(k (J1 + J2) / (J1 J2)), the shaft-torque response
 * J2 (k + j w c) / (-w^2 J1 J2 + (k + j w c)(J1 + J2)) with static value J2 / (J1 + J2); the
 * three-inertia chain's quadratic in w^2 with k_s' = k_s / n^2, J_v' = J_v / n^2). A vehicle
 * with no linear road-load term parked (v0 = 0: dF/dv = B = 0) makes the chain free-free.
 * Tolerances: 1e-12 relative for sums of a few products (a handful of roundings); 1e-9 for
 * eigenvalues and frequency responses (dgeev / the Hessenberg solve: backward error about n eps
 * |A| with |A| up to 1e5 here, against frequencies of 1 to 100 rad/s); simulated values at
 * the integrators' tolerance scaled as said at each check.
 */
#include "testutil.h"

#include "components/components_inline.h"

#include "pt/pt.h"
#include "pt/pt_alloc.h"
#include "pt/pt_component.h"
#include "pt/pt_driveline.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* a small car whose parameters the closed forms use; f0 only (no B term) */
static pt_vehicle_def car(void)
{
    pt_vehicle_def d = pt_vehicle_def_default();
    d.body.mass_kg = 1200.0;
    d.body.frontal_area_m2 = 2.0;
    d.body.drag_coefficient = 0.3;
    d.tyres.rolling_radius_m = 0.3;
    d.tyres.wheels_inertia_kgm2 = 3.0;
    d.engine.inertia_kgm2 = 0.2;
    d.engine.full_load_torque.n = 2;
    d.engine.full_load_torque.x[0] = pt_rpm_to_radps(800), d.engine.full_load_torque.y[0] = 150.0;
    d.engine.full_load_torque.x[1] = pt_rpm_to_radps(6000), d.engine.full_load_torque.y[1] = 150.0;
    static const double ratios[] = {3.5, 2.0, 1.3, 1.0};
    d.transmission.n_gears = 4;
    memcpy(d.transmission.gear_ratios, ratios, sizeof ratios);
    d.transmission.final_drive_ratio = 4.0;
    d.transmission.gearbox_inertia_kgm2 = 0.03;
    d.transmission.clutch_inertia_kgm2 = 0.02;
    d.driveline.axle_inertia_kgm2 = 0.4;
    d.driveline.clutch_stiffness_nm_per_rad = 900.0;
    d.driveline.clutch_damping_nms_per_rad = 4.0;
    d.driveline.shaft_stiffness_nm_per_rad = 15000.0;
    d.driveline.shaft_damping_nms_per_rad = 25.0;
    return d;
}

static pt_dl *make(const pt_model *m, pt_dl_kind kind, int gear, double speed_mps)
{
    pt_dl_opts o = pt_dl_opts_default();
    o.kind = kind;
    o.gear = gear;
    o.speed_mps = speed_mps;
    pt_dl *dl = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_dl_create(m, &o, &dl, &diag);
    if (st != PT_OK) fail_msg("pt_dl_create: %s: %s", diag.field, diag.reason ? diag.reason : pt_status_message(st));
    return dl;
}

static double frf_at(const pt_dl *dl, pt_dl_input in, pt_dl_output out, double f_hz, double *phase)
{
    double mag = 0.0, ph = 0.0;
    assert_int_equal(pt_dl_frf(dl, in, out, &f_hz, 1, &mag, &ph, NULL), PT_OK);
    if (phase) *phase = ph;
    return mag;
}

/* the lumped inertias reflected to the body add up to m times the mass factor, in every model */
static void test_inertias_mass_factor(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    pt_model *m = pt_test_model(&d);
    for (int kind = 0; kind < PT_DL_KIND_COUNT_; kind++)
        for (int g = 0; g < 4; g++) {
            pt_dl *dl = make(m, (pt_dl_kind)kind, g, 10.0);
            double n = pt_model_overall_ratio(m, g), r = d.tyres.rolling_radius_m, sum = 0.0;
            assert_rel(pt_dl_overall_ratio(dl), n, 1e-15);
            double body_ratio = r / n;
            for (int k = 0; k < pt_dl_inertia_count(dl); k++) {
                double q = pt_dl_inertia_speed_ratio(dl, k) / body_ratio;
                sum += pt_dl_inertia_value(dl, k) * q * q;
            }
            assert_rel(sum, d.body.mass_kg * pt_model_mass_factor(m, g), 1e-12);
            int expect[PT_DL_KIND_COUNT_] = {1, 2, 2, 3};
            assert_int_equal(pt_dl_inertia_count(dl), expect[kind]);
            assert_int_equal(pt_dl_state_count(dl), 2 * expect[kind] - 1);
            pt_dl_destroy(dl);
        }
    pt_model_destroy(m);
}

/* one inertia: the rigid model's single real mode is the road load's time constant
 * m gamma / (B + 2 C v0), with the mass factor and road-load coefficients of the component
 * layer; its FRFs: accel / T = (n / r) j w / (m_eff j w + R), shaft torque / T -> n at DC */
static void test_rigid_one_inertia(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    pt_model *m = pt_test_model(&d);
    double v0 = 25.0;
    pt_dl *dl = make(m, PT_DL_RIGID, 1, v0);
    double a, b, c;
    pt_model_road_load_coefficients(m, &a, &b, &c);
    double res = b + 2.0 * c * v0, meff = d.body.mass_kg * pt_model_mass_factor(m, 1);
    assert_rel(pt_dl_road_resistance_nspm(dl), res, 1e-15);
    pt_dl_mode md;
    assert_int_equal(pt_dl_modes(dl, &md, NULL, NULL), PT_OK);
    assert_near(md.im, 0.0, 0.0);
    assert_rel(md.time_constant_s, meff / res, 1e-12);
    double n = pt_model_overall_ratio(m, 1), r = d.tyres.rolling_radius_m;
    for (double f = 0.001; f < 100.0; f *= 7.0) {
        double w = 2.0 * PT_PI * f;
        double mag = frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_VEHICLE_ACCEL, f, NULL);
        assert_rel(mag, (n / r) * w / hypot(meff * w, res), 1e-9);
        /* speeds: v = (n / r) T / (m_eff j w + R), the engine n / r times faster */
        double mv = frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_VEHICLE_SPEED, f, NULL);
        assert_rel(mv, (n / r) / hypot(meff * w, res), 1e-9);
        assert_rel(frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_ENGINE_SPEED, f, NULL), (n / r) * mv, 1e-9);
        /* the road load resists: -1 / (m_eff j w + R) in velocity, times j w */
        double ph = 0.0, mr = frf_at(dl, PT_DL_IN_ROAD_LOAD, PT_DL_OUT_VEHICLE_ACCEL, f, &ph);
        assert_rel(mr, w / hypot(meff * w, res), 1e-9);
        /* -j w / (R + j w m_eff): 180 + 90 - atan(w m / R), wrapped into (-180, 180] */
        assert_near(ph, -90.0 - atan2(w * meff, res) * 180.0 / PT_PI, 1e-6);
    }
    assert_rel(frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_SHAFT_TORQUE, 1e-7, NULL), n, 1e-9);
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

/* the rigid model's shaft torque: n (T - J_up dw_e/dt) with dw_e/dt = (n / r) a, so
 * H = n (1 - J_up (n / r)^2 j w / (m_eff j w + R)) */
static void test_rigid_shaft_torque(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    pt_model *m = pt_test_model(&d);
    double v0 = 15.0, a, b, c;
    pt_model_road_load_coefficients(m, &a, &b, &c);
    double res = b + 2.0 * c * v0, n = pt_model_overall_ratio(m, 2), r = d.tyres.rolling_radius_m;
    double meff = d.body.mass_kg * pt_model_mass_factor(m, 2);
    double jup = d.engine.inertia_kgm2 + d.transmission.gearbox_inertia_kgm2 + d.transmission.clutch_inertia_kgm2;
    pt_dl *dl = make(m, PT_DL_RIGID, 2, v0);
    for (double f = 0.01; f < 50.0; f *= 3.1) {
        double w = 2.0 * PT_PI * f, q = jup * (n / r) * (n / r);
        /* 1 - q j w / (R + j w m) = (R + j w (m - q)) / (R + j w m) */
        double h = n * hypot(res, w * (meff - q)) / hypot(res, w * meff);
        assert_rel(frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_SHAFT_TORQUE, f, NULL), h, 1e-9);
    }
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

/* the tyre's slip between the wheels (m1 = wheel-side and upstream inertia / r^2) and the body
 * (m2): a resistance R_t = C_x / v0, C_x = slip_stiffness F_z; the two real modes solve
 * l^2 + (R_t / m1 + (R_t + R) / m2) l + R_t R / (m1 m2) = 0 */
static void test_tyre_two_masses(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    pt_model *m = pt_test_model(&d);
    double v0 = 12.0, a, b, c, aero = 0.0;
    pt_model_road_load_coefficients(m, &a, &b, &c);
    pt_model_road_load(m, v0, 0.0, NULL, &aero, NULL);
    pt_dl_opts o = pt_dl_opts_default();
    o.kind = PT_DL_RIGID, o.gear = 1, o.speed_mps = v0, o.tyre_slip = 1;
    pt_dl *dl = NULL;
    assert_int_equal(pt_dl_create(m, &o, &dl, NULL), PT_OK);
    double n = pt_model_overall_ratio(m, 1), r = d.tyres.rolling_radius_m, res = b + 2.0 * c * v0;
    double jin = d.engine.inertia_kgm2 + d.transmission.gearbox_inertia_kgm2 + d.transmission.clutch_inertia_kgm2;
    double m1 = (d.tyres.wheels_inertia_kgm2 + d.driveline.axle_inertia_kgm2 + jin * n * n) / (r * r), m2 = d.body.mass_kg;
    double rt = d.tyres.slip_stiffness * pt_driven_axle_load(m, 0.0, 0.0, aero) / v0;
    double p = rt / m1 + (rt + res) / m2, q = rt * res / (m1 * m2), disc = sqrt(p * p - 4.0 * q);
    pt_dl_mode md[3];
    assert_int_equal(pt_dl_state_count(dl), 2);
    assert_int_equal(pt_dl_modes(dl, md, NULL, NULL), PT_OK);
    assert_rel(md[0].re, -0.5 * (p - disc), 1e-7); /* the slow root loses digits to cancellation */
    assert_rel(md[1].re, -0.5 * (p + disc), 1e-9);
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

/* two inertias (shaft model, parked, undamped shaft): the free-free frequency and the shaft
 * torque response of MODELS 6.3 referred to the engine (times n at the wheels) */
static void test_shaft_two_inertias(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    d.driveline.shaft_damping_nms_per_rad = 0.0;
    pt_model *m = pt_test_model(&d);
    int g = 0;
    pt_dl *dl = make(m, PT_DL_SHAFT, g, 0.0);
    assert_near(pt_dl_road_resistance_nspm(dl), 0.0, 0.0);
    double n = pt_model_overall_ratio(m, g), r = d.tyres.rolling_radius_m;
    double j1 = d.engine.inertia_kgm2 + d.transmission.gearbox_inertia_kgm2 + d.transmission.clutch_inertia_kgm2;
    double jv = d.body.mass_kg * r * r + d.tyres.wheels_inertia_kgm2 + d.driveline.axle_inertia_kgm2;
    double j2 = jv / (n * n), k = d.driveline.shaft_stiffness_nm_per_rad / (n * n);
    double wn = sqrt(k * (j1 + j2) / (j1 * j2));
    pt_dl_mode md[3];
    assert_int_equal(pt_dl_modes(dl, md, NULL, NULL), PT_OK);
    assert_near(md[0].re, 0.0, 1e-9);
    assert_near(md[0].im, 0.0, 1e-9);
    assert_rel(md[2].im, wn, 1e-9);
    assert_rel(md[2].freq_hz, wn / (2.0 * PT_PI), 1e-9);
    assert_near(md[2].damping_ratio, 0.0, 1e-9);
    for (double f = 0.3; f < 60.0; f *= 2.3) {
        double w = 2.0 * PT_PI * f;
        double h = n * j2 * k / fabs(-w * w * j1 * j2 + k * (j1 + j2));
        assert_rel(frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_SHAFT_TORQUE, f, NULL), h, 1e-9);
    }
    /* static value n J2 / (J1 + J2): the response well below the mode */
    assert_rel(frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_SHAFT_TORQUE, 1e-6, NULL), n * j2 / (j1 + j2), 1e-9);
    pt_dl_destroy(dl);
    /* with damping the same response J2 (k + j w c) / (-w^2 J1 J2 + (k + j w c)(J1 + J2)) */
    pt_model_destroy(m);
    d = car();
    m = pt_test_model(&d);
    dl = make(m, PT_DL_SHAFT, g, 0.0);
    double cs = d.driveline.shaft_damping_nms_per_rad / (n * n);
    for (double f = 0.3; f < 60.0; f *= 2.3) {
        double w = 2.0 * PT_PI * f;
        double nr = j2 * k, ni = j2 * w * cs, dr = -w * w * j1 * j2 + k * (j1 + j2), di = w * cs * (j1 + j2);
        double h = n * hypot(nr, ni) / hypot(dr, di);
        assert_rel(frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_SHAFT_TORQUE, f, NULL), h, 1e-9);
    }
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

/* three inertias (full model, parked, undamped): the roots of
 * l^2 - (kc/Je + kc/Jg + ks'/Jg + ks'/Jv') l + kc ks' (Je + Jg + Jv') / (Je Jg Jv') = 0 */
static void test_full_three_inertias(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    d.driveline.shaft_damping_nms_per_rad = 0.0;
    d.driveline.clutch_damping_nms_per_rad = 0.0;
    pt_model *m = pt_test_model(&d);
    for (int g = 0; g < 4; g++) {
        pt_dl *dl = make(m, PT_DL_FULL, g, 0.0);
        double n = pt_model_overall_ratio(m, g), r = d.tyres.rolling_radius_m;
        double je = d.engine.inertia_kgm2, jg = d.transmission.gearbox_inertia_kgm2 + d.transmission.clutch_inertia_kgm2;
        double jv = (d.body.mass_kg * r * r + d.tyres.wheels_inertia_kgm2 + d.driveline.axle_inertia_kgm2) / (n * n);
        double kc = d.driveline.clutch_stiffness_nm_per_rad, ks = d.driveline.shaft_stiffness_nm_per_rad / (n * n);
        double p = kc / je + kc / jg + ks / jg + ks / jv, q = kc * ks * (je + jg + jv) / (je * jg * jv);
        double disc = sqrt(p * p - 4.0 * q), l1 = 0.5 * (p - disc), l2 = 0.5 * (p + disc);
        pt_dl_mode md[5];
        assert_int_equal(pt_dl_modes(dl, md, NULL, NULL), PT_OK);
        assert_rel(md[2].im, sqrt(l1), 1e-9);
        assert_rel(md[4].im, sqrt(l2), 1e-9);
        assert_near(md[0].im, 0.0, 1e-9);
        pt_dl_destroy(dl);
    }
    pt_model_destroy(m);
}

/* passive: no eigenvalue of any model, gear, speed or tyre option with a positive real part */
static void test_passive(void **state)
{
    (void)state;
    pt_test_vehicle v;
    pt_test_vehicle_load("data/vehicles/compact_gasoline.yaml", NULL, 0, &v);
    for (int kind = 0; kind < PT_DL_KIND_COUNT_; kind++)
        for (int g = 0; g < pt_model_gear_count(v.model); g++)
            for (int tyre = 0; tyre < 2; tyre++) {
                pt_dl_opts o = pt_dl_opts_default();
                o.kind = (pt_dl_kind)kind, o.gear = g, o.tyre_slip = tyre, o.speed_mps = 3.0 + 7.0 * g;
                pt_dl *dl = NULL;
                assert_int_equal(pt_dl_create(v.model, &o, &dl, NULL), PT_OK);
                int n = pt_dl_state_count(dl);
                pt_dl_mode md[16];
                assert_true(n <= 16);
                assert_int_equal(pt_dl_modes(dl, md, NULL, NULL), PT_OK);
                /* |A| up to about 1e5 here: round-off leaves eigenvalues near 0 at 1e-9 |A| */
                for (int i = 0; i < n; i++) assert_true(md[i].re < 1e-9 * 1e5);
                for (int i = 0; i < n; i++) assert_true(md[i].re < 0.0); /* the road load damps every mode */
                pt_dl_destroy(dl);
            }
    pt_test_vehicle_free(&v);
}

/* pt_bg_eigenvectors: A v = lambda v for each column, the eigenvalues those of pt_bg_eigenvalues */
static void test_eigenvectors(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    pt_model *m = pt_test_model(&d);
    pt_dl *dl = make(m, PT_DL_FULL, 0, 12.0);
    int n = pt_dl_state_count(dl);
    const double *a = pt_dl_a(dl);
    double re[5], im[5], re2[5], im2[5], vr[25], vi[25];
    assert_int_equal(pt_bg_eigenvectors(n, a, re, im, vr, vi, NULL), PT_OK);
    assert_int_equal(pt_bg_eigenvalues(n, a, re2, im2, NULL), PT_OK);
    double anorm = 0.0;
    for (int i = 0; i < n * n; i++) anorm = fmax(anorm, fabs(a[i]));
    for (int k = 0; k < n; k++) {
        assert_near(re[k], re2[k], 1e-9 * anorm);
        assert_near(im[k], im2[k], 1e-9 * anorm);
        double norm = 0.0;
        for (int i = 0; i < n; i++) {
            double sr = 0.0, si = 0.0;
            for (int j = 0; j < n; j++) sr += a[i * n + j] * vr[j * n + k], si += a[i * n + j] * vi[j * n + k];
            /* (re + j im)(vr + j vi) */
            assert_near(sr, re[k] * vr[i * n + k] - im[k] * vi[i * n + k], 1e-10 * anorm);
            assert_near(si, re[k] * vi[i * n + k] + im[k] * vr[i * n + k], 1e-10 * anorm);
            norm += vr[i * n + k] * vr[i * n + k] + vi[i * n + k] * vi[i * n + k];
        }
        assert_rel(norm, 1.0, 1e-12);
    }
    /* mode shapes: one entry 1, the shuffle mode (lowest pair) moves engine and vehicle apart */
    pt_dl_mode md[5];
    double sh[15];
    assert_int_equal(pt_dl_modes(dl, md, sh, NULL), PT_OK);
    for (int k = 0; k < n; k++) {
        double big = 0.0;
        for (int s = 0; s < 3; s++) big = fmax(big, fabs(sh[k * 3 + s]));
        assert_rel(big, 1.0, 1e-12);
    }
    assert_true(md[2].im > 0.0);
    assert_true(sh[2 * 3 + 0] * sh[2 * 3 + 2] < 0.0);
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

/* ---- simulation --------------------------------------------------------------------------- */

typedef struct energy {
    double t_prev, p_prev, e_in, e_diss, e_store_end;
    int first;
    const pt_bg_model *bg;
    double params[32];
    int n_out;
} energy;

/* outputs: engine_torque e, f; then each R's e, f; then each state */
static int energy_row(void *user, double t, const double *v)
{
    energy *en = user;
    double p_in = v[0] * v[1], p_d = 0.0;
    int k = 2;
    for (; k < en->n_out && en->params[k] < 0.0; k += 2) p_d += v[k] * v[k + 1];
    double store = 0.0;
    for (; k < en->n_out; k++) {
        double x = v[k], c = en->params[k];
        store += 0.5 * x * x / c; /* p^2 / 2I or q^2 / 2C */
    }
    double p = p_in - p_d;
    if (!en->first) en->e_in += 0.5 * (p + en->p_prev) * (t - en->t_prev);
    en->first = 0;
    en->p_prev = p, en->t_prev = t, en->e_store_end = store;
    return 0;
}

/* energy balance of a simulated tip-in: the energy put in by the engine torque minus the energy
 * dissipated equals the energy stored (p^2 / 2I, q^2 / 2C) at the end */
static void test_energy_balance(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    pt_model *m = pt_test_model(&d);
    pt_dl_opts o = pt_dl_opts_default();
    o.kind = PT_DL_FULL;
    o.tyre_slip = 1;
    o.speed_mps = 8.0;
    o.engine_torque = pt_signal_def_default(PT_SIGNAL_RAMP);
    o.engine_torque.height = 80.0;
    o.engine_torque.duration_s = 0.05;
    pt_dl *dl = NULL;
    assert_int_equal(pt_dl_create(m, &o, &dl, NULL), PT_OK);
    const pt_bg_model *bg = pt_dl_bg_model(dl);
    pt_bg_output outs[32];
    energy en;
    memset(&en, 0, sizeof en);
    en.first = 1;
    int n = 0, te = -1;
    for (int e = 0; e < pt_bg_model_element_count(bg); e++)
        if (strcmp(pt_bg_model_element_name(bg, e), "engine_torque") == 0) te = e;
    assert_true(te >= 0);
    outs[n++] = (pt_bg_output){te, PT_BG_Q_E};
    outs[n++] = (pt_bg_output){te, PT_BG_Q_F};
    for (int e = 0; e < pt_bg_model_element_count(bg); e++)
        if (pt_bg_model_element_kind(bg, e) == PT_BG_R) {
            en.params[n] = -1.0;
            outs[n++] = (pt_bg_output){e, PT_BG_Q_E};
            en.params[n] = -1.0;
            outs[n++] = (pt_bg_output){e, PT_BG_Q_F};
        }
    for (int s = 0; s < pt_bg_model_state_count(bg); s++) {
        int e = pt_bg_model_state_element(bg, s);
        int is_i = pt_bg_model_element_kind(bg, e) == PT_BG_I;
        en.params[n] = pt_bg_model_element_parameter(bg, e);
        outs[n++] = (pt_bg_output){e, is_i ? PT_BG_Q_P : PT_BG_Q_Q};
    }
    en.n_out = n;
    pt_bg_sim_opts so = pt_bg_sim_opts_default();
    so.t_end_s = 1.0;
    so.dt_out_s = 1e-5;
    assert_int_equal(pt_bg_simulate(bg, &so, outs, n, energy_row, &en, NULL, NULL), PT_OK);
    /* the trapezoid over 1e-5 s rows of a response whose fastest mode is about 40 Hz: error
     * (dt w)^2 / 12 of order 1e-7 relative; the integrator's 1e-8 below that */
    assert_true(en.e_in > 1.0);
    assert_rel(en.e_store_end, en.e_in, 1e-6);
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

typedef struct rows {
    double t[4096], y[4096][4];
    int n;
} rows;

static int keep_row(void *user, double t_s, const double *y, double jerk)
{
    (void)jerk;
    rows *r = user;
    if (r->n >= 4096) return 1;
    r->t[r->n] = t_s;
    memcpy(r->y[r->n], y, 4 * sizeof *y);
    r->n++;
    return 0;
}

/* two runs of one tip-in agree at every row: the times, and each output within tol of its
 * largest magnitude over the run; the peak shaft torque within tol */
static void same_rows(const rows *a, const rows *b, const pt_dl_tip_result *ra, const pt_dl_tip_result *rb, double tol)
{
    assert_int_equal(a->n, b->n);
    double big[4] = {0};
    for (int i = 0; i < a->n; i++)
        for (int k = 0; k < 4; k++) big[k] = fmax(big[k], fabs(a->y[i][k]));
    for (int i = 0; i < a->n; i++) {
        assert_near(a->t[i], b->t[i], 1e-12);
        for (int k = 0; k < 4; k++) assert_near(a->y[i][k], b->y[i][k], tol * big[k]);
    }
    assert_rel(ra->peak_shaft_torque_nm, rb->peak_shaft_torque_nm, tol);
}

/* the bond-graph driveline and its mechanics export (no backlash) give the same tip-in */
static void test_bond_graph_vs_mechanics(void **state)
{
    (void)state;
    pt_test_vehicle v;
    pt_test_vehicle_load("data/vehicles/compact_gasoline.yaml", NULL, 0, &v);
    for (int tyre = 0; tyre < 2; tyre++) {
        pt_dl_opts o = pt_dl_opts_default();
        o.kind = PT_DL_FULL;
        o.tyre_slip = tyre;
        o.engine_torque = pt_signal_def_default(PT_SIGNAL_RAMP);
        o.engine_torque.height = 60.0;
        o.engine_torque.duration_s = 0.1;
        pt_dl *dl = NULL;
        assert_int_equal(pt_dl_create(v.model, &o, &dl, NULL), PT_OK);
        pt_dl_tip_opts t = pt_dl_tip_opts_default();
        t.dt_out_s = 1e-3;
        t.rel_tol = 1e-10;
        t.method = PT_DL_SIM_BONDGRAPH;
        static rows a, b;
        a.n = b.n = 0;
        pt_dl_tip_result ra, rb;
        pt_diag diag;
        pt_diag_clear(&diag);
        assert_int_equal(pt_dl_tip_in(dl, &t, keep_row, &a, &ra, &diag), PT_OK);
        t.method = PT_DL_SIM_MECHANICS;
        pt_status st = pt_dl_tip_in(dl, &t, keep_row, &b, &rb, &diag);
        if (st != PT_OK) fail_msg("mechanics: %s: %s", diag.field, diag.reason ? diag.reason : "");
        /* both integrate by DP5; their difference is the integration error: it shrinks with
         * rel_tol (max 1.2e-3 N m at 1e-8, 1.4e-5 at 1e-10, 1.8e-6 at 1e-11 of a 1165 N m peak),
         * so at 1e-10 it is about 1.2e-8 of the peak: bound 1e-7 */
        same_rows(&a, &b, &ra, &rb, 1e-7);
        assert_rel(ra.final_shaft_torque_nm, rb.final_shaft_torque_nm, 1e-7);
        pt_dl_destroy(dl);
    }
    pt_test_vehicle_free(&v);
}

/* the exact discrete-time solution and the bond graph's simulation agree, with a step and with a
 * ramp whose end falls between two rows (a cut step); rows, outputs and figures */
static void test_exact_vs_simulation(void **state)
{
    (void)state;
    pt_test_vehicle v;
    pt_test_vehicle_load("data/vehicles/compact_gasoline.yaml", NULL, 0, &v);
    for (int kind = 0; kind < PT_DL_KIND_COUNT_; kind++)
        for (int ramp = 0; ramp < 2; ramp++) {
            pt_dl_opts o = pt_dl_opts_default();
            o.kind = (pt_dl_kind)kind;
            o.engine_torque = pt_signal_def_default(ramp ? PT_SIGNAL_RAMP : PT_SIGNAL_STEP);
            o.engine_torque.height = -45.0;
            o.engine_torque.start_s = 0.0104;
            o.engine_torque.duration_s = 0.0833;
            pt_dl *dl = NULL;
            assert_int_equal(pt_dl_create(v.model, &o, &dl, NULL), PT_OK);
            pt_dl_tip_opts t = pt_dl_tip_opts_default();
            t.t_end_s = 1.0005; /* a last row off the grid */
            t.dt_out_s = 1e-3;
            t.rel_tol = 1e-11;
            t.abs_tol = 1e-12;
            static rows a, b;
            a.n = b.n = 0;
            pt_dl_tip_result ra, rb;
            assert_int_equal(pt_dl_tip_in(dl, &t, keep_row, &a, &ra, NULL), PT_OK);
            t.method = PT_DL_SIM_BONDGRAPH;
            assert_int_equal(pt_dl_tip_in(dl, &t, keep_row, &b, &rb, NULL), PT_OK);
            assert_int_equal(a.n, 1002);
            assert_int_equal(b.n, 1002);
            /* the integrator at rel_tol 1e-11 (its error about 1e-9 of the response, scaled from
             * the 1e-8 -> 1e-3 N m of test_bond_graph_vs_mechanics); the exact route's error is
             * rounding: bound 1e-7 of the peak */
            same_rows(&a, &b, &ra, &rb, 1e-7);
            assert_rel(ra.peak_jerk_mps3, rb.peak_jerk_mps3, 1e-6);
            pt_dl_destroy(dl);
        }
    pt_test_vehicle_free(&v);
}

/* pt_bg_discretize: e^(A h) of a scalar, and the integrals of a first-order lag */
static void test_discretize(void **state)
{
    (void)state;
    double a = -3.0, b = 2.0, h = 0.7, phi, g0, g1;
    assert_int_equal(pt_bg_discretize(1, 1, &a, &b, h, &phi, &g0, &g1, NULL), PT_OK);
    assert_rel(phi, exp(a * h), 1e-14);
    /* g0 = (e^(a h) - 1) b / a; g1 = int_0^h e^(a (h - s)) s ds b = b (e^(a h) - 1 - a h) / a^2 */
    assert_rel(g0, (exp(a * h) - 1.0) * b / a, 1e-14);
    assert_rel(g1, b * (exp(a * h) - 1.0 - a * h) / (a * a), 1e-13);
}

/* tip-in figures: a step through a lightly damped shaft overshoots; the final shaft torque is the
 * share n T J_down / J_total of the quasi-steady acceleration (the road's slow mode aside) */
static void test_tip_in_figures(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    d.driveline.shaft_damping_nms_per_rad = 200.0;
    pt_model *m = pt_test_model(&d);
    pt_dl_opts o = pt_dl_opts_default();
    o.kind = PT_DL_SHAFT;
    o.speed_mps = 0.0;
    o.engine_torque = pt_signal_def_default(PT_SIGNAL_STEP);
    o.engine_torque.height = 100.0;
    pt_dl *dl = NULL;
    assert_int_equal(pt_dl_create(m, &o, &dl, NULL), PT_OK);
    pt_dl_tip_opts t = pt_dl_tip_opts_default();
    t.t_end_s = 10.0;
    pt_dl_tip_result r;
    assert_int_equal(pt_dl_tip_in(dl, &t, NULL, NULL, &r, NULL), PT_OK);
    double n = pt_model_overall_ratio(m, 0), rr = d.tyres.rolling_radius_m;
    double j1 = d.engine.inertia_kgm2 + d.transmission.gearbox_inertia_kgm2 + d.transmission.clutch_inertia_kgm2;
    double j2 = (d.body.mass_kg * rr * rr + d.tyres.wheels_inertia_kgm2 + d.driveline.axle_inertia_kgm2) / (n * n);
    double fin = 100.0 * n * j2 / (j1 + j2);
    /* parked, no road resistance: the quasi-static value is n T J2 / (J1 + J2) exactly, and the
     * simulated torque reaches it once the shaft mode has decayed (zeta 0.14 at 3.4 Hz: e^-29
     * after 10 s) */
    assert_rel(r.final_shaft_torque_nm, fin, 1e-12);
    assert_true(r.settled);
    /* an undamped step would overshoot 100 %; damping takes some off */
    assert_true(r.overshoot_pct > 50.0 && r.overshoot_pct < 100.0);
    assert_rel(r.peak_shaft_torque_nm, fin * (1.0 + r.overshoot_pct / 100.0), 1e-12);
    assert_true(r.settling_time_s > 0.1 && r.settling_time_s < 10.0);
    assert_true(r.peak_jerk_mps3 > 0.0);
    assert_int_equal(r.rows, 10001);
    pt_dl_destroy(dl);
    /* a slow ramp (5 s): the band follows the quasi-static torque, so the response settles on it
     * long before the ramp ends (its tracking lag 2 zeta / w_n x 194 N m/s, about 2.5 N m, is
     * inside 2 % of 972 N m) */
    o.engine_torque = pt_signal_def_default(PT_SIGNAL_RAMP);
    o.engine_torque.height = 100.0;
    o.engine_torque.duration_s = 5.0;
    assert_int_equal(pt_dl_create(m, &o, &dl, NULL), PT_OK);
    assert_int_equal(pt_dl_tip_in(dl, &t, NULL, NULL, &r, NULL), PT_OK);
    assert_rel(r.final_shaft_torque_nm, fin, 1e-12);
    assert_true(r.settled);
    assert_true(r.settling_time_s < 4.0);
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

/* bad input: the gear, a compliant model without its stiffness, no gearbox */
static void test_errors(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    d.driveline.shaft_stiffness_nm_per_rad = 0.0;
    pt_model *m = pt_test_model(&d);
    pt_dl_opts o = pt_dl_opts_default();
    pt_dl *dl = NULL;
    pt_diag diag;
    o.gear = 4;
    pt_diag_clear(&diag);
    assert_int_equal(pt_dl_create(m, &o, &dl, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "gear");
    assert_null(dl);
    o.gear = 0;
    o.kind = PT_DL_FULL;
    pt_diag_clear(&diag);
    assert_int_equal(pt_dl_create(m, &o, &dl, &diag), PT_ERR_MISSING);
    assert_string_equal(diag.field, "driveline.shaft_stiffness_nm_per_rad");
    o.kind = PT_DL_CLUTCH;
    assert_int_equal(pt_dl_create(m, &o, &dl, NULL), PT_OK);
    pt_dl_tip_opts t = pt_dl_tip_opts_default();
    t.backlash_rad = 0.01;
    pt_dl_tip_result r;
    pt_diag_clear(&diag);
    assert_int_equal(pt_dl_tip_in(dl, &t, NULL, NULL, &r, &diag), PT_ERR_UNSUPPORTED);
    assert_string_equal(diag.field, "backlash_rad");
    pt_dl_destroy(dl);
    o.kind = PT_DL_RIGID;
    o.tyre_slip = 1;
    o.speed_mps = 0.0;
    pt_diag_clear(&diag);
    assert_int_equal(pt_dl_create(m, &o, &dl, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "speed_mps");
    pt_model_destroy(m);
    pt_dl_kind k;
    assert_int_equal(pt_dl_kind_from_name("full", &k), PT_OK);
    assert_int_equal(k, PT_DL_FULL);
    assert_int_equal(pt_dl_kind_from_name("stiff", &k), PT_ERR_UNKNOWN_KEY);
    pt_dl_output out;
    assert_int_equal(pt_dl_output_from_name("vehicle_accel", &out), PT_OK);
    assert_int_equal(out, PT_DL_OUT_VEHICLE_ACCEL);
}

/* backlash: the gap delays the shaft torque, and its closing hits harder than without it */
static void test_backlash(void **state)
{
    (void)state;
    pt_test_vehicle v;
    pt_test_vehicle_load("data/vehicles/compact_gasoline.yaml", NULL, 0, &v);
    pt_dl_opts o = pt_dl_opts_default();
    o.kind = PT_DL_SHAFT;
    o.engine_torque = pt_signal_def_default(PT_SIGNAL_RAMP);
    o.engine_torque.height = 60.0;
    o.engine_torque.duration_s = 0.05;
    pt_dl *dl = NULL;
    assert_int_equal(pt_dl_create(v.model, &o, &dl, NULL), PT_OK);
    pt_dl_tip_opts t = pt_dl_tip_opts_default();
    pt_dl_tip_result r0, r1;
    assert_int_equal(pt_dl_tip_in(dl, &t, NULL, NULL, &r0, NULL), PT_OK);
    t.backlash_rad = 0.05;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_dl_tip_in(dl, &t, NULL, NULL, &r1, &diag);
    if (st != PT_OK) fail_msg("backlash: %s: %s", diag.field, diag.reason ? diag.reason : "");
    assert_true(r1.peak_shaft_torque_nm > r0.peak_shaft_torque_nm);
    assert_rel(r1.final_shaft_torque_nm, r0.final_shaft_torque_nm, 0.02);
    pt_dl_destroy(dl);
    pt_test_vehicle_free(&v);
}

/* engagement of the rigid driveline parked (no road resistance at rest: the car has no B term)
 * against the closed form of two inertias and a constant clutch torque (the one the clutch
 * tests use); the tolerance is the event location's and the integrator's at rel_tol 1e-10 */
static void test_engage_rigid_closed_form(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    pt_model *m = pt_test_model(&d);
    pt_dl *dl = make(m, PT_DL_RIGID, 0, 0.0);
    assert_true(pt_dl_road_resistance_nspm(dl) == 0.0);
    pt_dl_engage_opts o = pt_dl_engage_opts_default();
    o.slip_speed_radps = 150.0;
    o.engine_torque_nm = 60.0;
    o.clutch_torque_nm = 140.0;
    o.t_end_s = 1.5;
    o.rel_tol = 1e-10;
    pt_dl_engage_result r;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_dl_engage(dl, &o, NULL, NULL, &r, &diag);
    if (st != PT_OK) fail_msg("engage: %s: %s", diag.field, diag.reason ? diag.reason : "");
    double k = pt_dl_inertia_speed_ratio(dl, 0), je = d.engine.inertia_kgm2;
    double jv = pt_dl_inertia_value(dl, 0) * k * k - je; /* the rest at engine speed */
    pt_test_engage_closed cf = pt_test_engage_closed_form(je, jv, o.engine_torque_nm, o.clutch_torque_nm, 0.0, 150.0);
    assert_int_equal(r.locked, 1);
    assert_near(r.lockup_time_s, cf.lockup_time_s, 1e-7);
    assert_rel(r.slip_energy_j, cf.slip_energy_j, 1e-7);
    /* slipping, the shaft carries n (T_c - J_g dw_g/dt) with dw_g/dt = (T_c - 0) / J_v; locked,
     * n (T_lock - J_g T_lock / J_v); the peak is the slipping value */
    double n = pt_dl_overall_ratio(dl), jg = pti_gear_inertia_kgm2(&d.transmission, 0);
    assert_rel(r.peak_shaft_torque_nm, n * (o.clutch_torque_nm - jg * o.clutch_torque_nm / jv), 1e-7);
    /* a ramp of the normal force locks later, with more slip energy */
    pt_dl_engage_result rr;
    o.ramp_s = 0.3;
    assert_int_equal(pt_dl_engage(dl, &o, NULL, NULL, &rr, NULL), PT_OK);
    assert_true(rr.locked && rr.lockup_time_s > r.lockup_time_s && rr.slip_energy_j > r.slip_energy_j);
    /* bad options name their field */
    o.clutch_torque_nm = 0.0;
    assert_int_equal(pt_dl_engage(dl, &o, NULL, NULL, &rr, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "clutch_torque_nm");
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

/* the full model engages too (the disc between the friction and the damper); without the
 * disc's inertia it cannot */
static void test_engage_full(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    pt_model *m = pt_test_model(&d);
    pt_dl *dl = make(m, PT_DL_FULL, 0, 0.0);
    pt_dl_engage_opts o = pt_dl_engage_opts_default();
    o.slip_speed_radps = 150.0;
    pt_dl_engage_result r;
    assert_int_equal(pt_dl_engage(dl, &o, NULL, NULL, &r, NULL), PT_OK);
    assert_int_equal(r.locked, 1);
    assert_true(r.lockup_time_s > 0.0 && r.slip_energy_j > 0.0 && r.peak_jerk_mps3 > 0.0);
    pt_dl_destroy(dl);
    pt_model_destroy(m);
    d.transmission.clutch_inertia_kgm2 = 0.0;
    d.transmission.gearbox_inertia_kgm2 = 0.05;
    m = pt_test_model(&d);
    dl = make(m, PT_DL_FULL, 0, 0.0);
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_dl_engage(dl, &o, NULL, NULL, &r, &diag), PT_ERR_MISSING);
    assert_string_equal(diag.field, "transmission.clutch_inertia_kgm2");
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

/* a rectangular road-force pulse F over D on the rigid driveline parked (no road resistance):
 * the body decelerates at F / (m gamma) during it and ends F D / (m gamma) slower, and the shaft
 * carries the torque that decelerates the engine and gearbox, n (0 - J_up n a / r) =
 * n^2 J_up F / (r m gamma); the pulse's edges lie between the rows (the exact route cuts its
 * steps there), and the route is exact for the steps (to rounding: 1e-12) */
static int last_speed(void *user, double t_s, const double *y, double jerk)
{
    (void)t_s, (void)jerk;
    *(double *)user = y[PT_DL_OUT_VEHICLE_SPEED];
    return 0;
}

static void test_bump_rigid_pulse(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    pt_model *m = pt_test_model(&d);
    double f = 800.0, dur = 0.05043;
    pt_dl_opts o = pt_dl_opts_default();
    o.speed_mps = 0.0;
    o.road_load = pt_dl_bump_signal(PT_DL_BUMP_PULSE, f, dur, 0.10031, NULL, NULL);
    pt_dl *dl = NULL;
    assert_int_equal(pt_dl_create(m, &o, &dl, NULL), PT_OK);
    pt_dl_tip_opts t = pt_dl_tip_opts_default();
    t.t_end_s = 0.5;
    pt_dl_bump_result r;
    double v_end = 0.0;
    assert_int_equal(pt_dl_bump(dl, &t, last_speed, &v_end, &r, NULL), PT_OK);
    double meff = pt_dl_inertia_value(dl, 0), n = pt_dl_overall_ratio(dl);
    double jup = d.engine.inertia_kgm2 + pti_gear_inertia_kgm2(&d.transmission, 0);
    assert_rel(r.peak_accel_mps2, -f / meff, 1e-12);
    assert_rel(v_end, -f * dur / meff, 1e-12);
    assert_rel(r.peak_shaft_torque_nm, n * n * jup * f / (d.tyres.rolling_radius_m * meff), 1e-12);
    /* rigid: the shaft follows its quasi-static torque exactly, nothing dynamic to settle */
    assert_true(fabs(r.peak_dynamic_torque_nm) < 1e-9 * fabs(r.peak_shaft_torque_nm));
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

typedef struct bump_rows {
    int n;
    double t[3100], ts[3100];
} bump_rows;

static int bump_row(void *user, double t_s, const double *y, double jerk)
{
    (void)jerk;
    bump_rows *b = user;
    if (b->n < 3100) b->t[b->n] = t_s, b->ts[b->n] = y[PT_DL_OUT_SHAFT_TORQUE], b->n++;
    return 0;
}

/* a half-sine bump on the full model at 40 km/h: the exact route, the bond graph's DP5 and the
 * mechanics engine (the road force a source through a gear of -1) give the same shaft torque,
 * to 1e-6 of its peak (the two integrators at rel_tol 1e-10); the bump excites the shuffle, so
 * the shaft swings well past its quasi-static torque */
static void test_bump_three_routes(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    pt_model *m = pt_test_model(&d);
    double tt[PT_DL_BUMP_POINTS], ty[PT_DL_BUMP_POINTS];
    pt_dl_opts o = pt_dl_opts_default();
    o.kind = PT_DL_FULL;
    o.speed_mps = 40.0 / 3.6;
    o.road_load = pt_dl_bump_signal(PT_DL_BUMP_HALF_SINE, 1500.0, 0.08, 0.05, tt, ty);
    pt_dl *dl = NULL;
    assert_int_equal(pt_dl_create(m, &o, &dl, NULL), PT_OK);
    memset(tt, 0, sizeof tt); /* the driveline holds its own copy */
    static bump_rows b[3];
    pt_dl_bump_result r[3];
    pt_dl_sim_method how[3] = {PT_DL_SIM_EXACT, PT_DL_SIM_BONDGRAPH, PT_DL_SIM_MECHANICS};
    for (int k = 0; k < 3; k++) {
        pt_dl_tip_opts t = pt_dl_tip_opts_default();
        t.t_end_s = 3.0;
        t.method = how[k];
        t.rel_tol = 1e-10;
        t.abs_tol = 1e-12;
        b[k].n = 0;
        pt_diag diag;
        pt_diag_clear(&diag);
        pt_status st = pt_dl_bump(dl, &t, bump_row, &b[k], &r[k], &diag);
        if (st != PT_OK) fail_msg("bump %d: %s: %s", k, diag.field, diag.reason ? diag.reason : "");
    }
    double peak = fabs(r[0].peak_shaft_torque_nm);
    assert_true(peak > 1.0);
    for (int k = 1; k < 3; k++) {
        assert_int_equal(b[k].n, b[0].n);
        for (int i = 0; i < b[0].n; i++) {
            assert_near(b[k].t[i], b[0].t[i], 1e-12);
            assert_near(b[k].ts[i], b[0].ts[i], 1e-6 * peak);
        }
    }
    /* the light shuffle damping of this car (4 and 25 N m s/rad) rings beyond 3 s: not settled */
    assert_true(!r[0].settled && r[0].settling_time_s == 3.0);
    assert_true(fabs(r[0].peak_dynamic_torque_nm) > 0.1 * peak);
    pt_dl_destroy(dl);
    pt_model_destroy(m);
}

/* the gears' efficiency: the drive shaft model parked and undamped is the two-inertia chain
 * J1 (engine side, at n times the wheel speed) passing eta of its torque through the gear onto
 * the shaft k and the wheel side J2: w_n^2 = k (1 / (eta n^2 J1) + 1 / J2); the static shaft-torque
 * gain is eta n J2 / (eta n^2 J1 + J2) (the engine's torque passed on through the gear at eta);
 * the rigid model accelerates at eta n T / (r (eta J_up n^2 / r^2 + m + J_w / r^2)); eta is the
 * vehicle's transmission efficiency (0.95 here; the loss-torque model's 1 - f otherwise).
 * Without the option the model stays lossless (the tests above). */
static void test_efficiency(void **state)
{
    (void)state;
    pt_vehicle_def d = car();
    d.driveline.shaft_damping_nms_per_rad = 0.0;
    d.transmission.efficiency = 0.95;
    d.transmission.overrun_efficiency = 0.9;
    pt_model *m = pt_test_model(&d);
    pt_dl_opts o = pt_dl_opts_default();
    o.kind = PT_DL_SHAFT;
    o.speed_mps = 0.0;
    o.efficiency = 1;
    pt_dl *dl = NULL;
    assert_int_equal(pt_dl_create(m, &o, &dl, NULL), PT_OK);
    double eta = 0.95;
    assert_rel(pt_dl_efficiency(dl), eta, 1e-12);
    double n = pt_model_overall_ratio(m, 0), r = d.tyres.rolling_radius_m;
    double j1 = d.engine.inertia_kgm2 + d.transmission.gearbox_inertia_kgm2 + d.transmission.clutch_inertia_kgm2;
    double j2 = d.body.mass_kg * r * r + d.tyres.wheels_inertia_kgm2 + d.driveline.axle_inertia_kgm2; /* at the wheels */
    double k = d.driveline.shaft_stiffness_nm_per_rad;
    double wn = sqrt(k * (1.0 / (eta * n * n * j1) + 1.0 / j2));
    pt_dl_mode md[3];
    assert_int_equal(pt_dl_modes(dl, md, NULL, NULL), PT_OK);
    assert_rel(md[2].im, wn, 1e-9);
    assert_rel(frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_SHAFT_TORQUE, 1e-6, NULL), eta * n * j2 / (eta * n * n * j1 + j2),
               1e-9);
    pt_dl_destroy(dl);
    o.kind = PT_DL_RIGID;
    assert_int_equal(pt_dl_create(m, &o, &dl, NULL), PT_OK);
    double jup = j1, mw = d.body.mass_kg + (d.tyres.wheels_inertia_kgm2 + d.driveline.axle_inertia_kgm2) / (r * r);
    double acc = eta * n / (r * (eta * jup * n * n / (r * r) + mw));
    assert_rel(frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_VEHICLE_ACCEL, 1.0, NULL), acc, 1e-9);
    /* the shaft torque of the rigid model: eta n (T - J_up n a / r) */
    assert_rel(frf_at(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_SHAFT_TORQUE, 1.0, NULL), eta * n * (1.0 - jup * n * acc / r),
               1e-9);
    pt_dl_destroy(dl);
    /* the tip-in's quasi-static torque is the same rigid value (a step of 100 N m) */
    o.kind = PT_DL_SHAFT;
    o.engine_torque = pt_signal_def_default(PT_SIGNAL_STEP);
    o.engine_torque.height = 100.0;
    assert_int_equal(pt_dl_create(m, &o, &dl, NULL), PT_OK);
    pt_dl_tip_opts t = pt_dl_tip_opts_default();
    pt_dl_tip_result tr;
    assert_int_equal(pt_dl_tip_in(dl, &t, NULL, NULL, &tr, NULL), PT_OK);
    assert_rel(tr.final_shaft_torque_nm, 100.0 * eta * n * (1.0 - jup * n * acc / r), 1e-9);
    pt_dl_destroy(dl);
    o.kind = PT_DL_RIGID;
    pt_model_destroy(m);
    /* a speed-dependent loss has no place in the linear model */
    d.transmission.loss_nms_per_rad = 0.01;
    m = pt_test_model(&d);
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_dl_create(m, &o, &dl, &diag), PT_ERR_UNSUPPORTED);
    assert_string_equal(diag.field, "transmission.loss_nms_per_rad");
    pt_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_inertias_mass_factor),  cmocka_unit_test(test_rigid_one_inertia),
        cmocka_unit_test(test_shaft_two_inertias),    cmocka_unit_test(test_full_three_inertias),
        cmocka_unit_test(test_passive),               cmocka_unit_test(test_eigenvectors),
        cmocka_unit_test(test_energy_balance),        cmocka_unit_test(test_bond_graph_vs_mechanics),
        cmocka_unit_test(test_tip_in_figures),        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_backlash),             cmocka_unit_test(test_exact_vs_simulation),
        cmocka_unit_test(test_discretize),           cmocka_unit_test(test_rigid_shaft_torque),
        cmocka_unit_test(test_tyre_two_masses),      cmocka_unit_test(test_engage_rigid_closed_form),
        cmocka_unit_test(test_engage_full),          cmocka_unit_test(test_bump_rigid_pulse),
        cmocka_unit_test(test_bump_three_routes),    cmocka_unit_test(test_efficiency),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
