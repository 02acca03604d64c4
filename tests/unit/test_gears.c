/* Gear-ratio design, tooth numbers and planetary sets (pt_gears.h), against closed forms written
 * out here (MODELS.md 4.1-4.3):
 *  - the progressions: geometric has one constant step (n_1/n_z)^(1/(z-1)); the Jante series is
 *    n_j = n_z phi1^(z-j) phi2^((z-j)(z-j-1)/2) with phi1 from the spread, so successive steps
 *    shrink by exactly phi2; equal-dv has 1/n linear in the gear number;
 *  - the first gear of the contract vehicle from a 30 % grade computed by hand,
 *    n_1 n_f = W r (f_r cos th + sin th) / (T_max eta), and the adhesion cap with a low mu;
 *  - the top gear: the power balance P_max eta = F_RL(v) v holds at the top speed used, the
 *    ratio is w_P r / v, a given speed and the overdrive factor enter as written;
 *  - Willis: ring fixed 1 + k, carrier fixed (ring in, sun out) -1/k, sun fixed (ring in,
 *    carrier out) (1 + k)/k, two members at one speed: 1; a lossless set conserves power, a
 *    lossy one has the basic-efficiency closed forms (ring fixed: (1 + eta0 k)/(1 + k);
 *    carrier fixed: eta0);
 *  - Simpson and Ravigneaux example files against their hand-derived ratios, the torque balance
 *    of the whole box, an under- and an over-determined gear;
 *  - tooth pairs: one tooth sum, the least ratio error over every pair (brute force here);
 *  - the rewrite of a vehicle file's gear ratios keeps every other line and loads.
 * Tolerances: 1e-12 relative for formulas evaluated in another order (a few roundings); 1e-9
 * for the power balance at the top speed found by perf's root finder (Illinois iteration to
 * 1e-11 of v, road load of order 1e3 N); 1e-10 for the compound sets (an SVD null vector,
 * singular values of order 1, 1e-16 relative each). */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pt/pt_alloc.h"
#include "pt/pt_gears.h"
#include "pt/pt_gearset_io.h"
#include "pt/pt_io.h"
#include "pt/pt_units.h"

/* the contract checker's vehicle (its full-load curve peaks at 175 N m, 4000 rpm; the power at
 * 6000 rpm, 145 N m, on a falling segment whose power still rises) */
static pt_vehicle_def contract_def(void)
{
    static const double tq[6] = {110, 150, 170, 175, 165, 145};
    pt_vehicle_def d = pt_vehicle_def_default();
    d.environment.air_density_kg_m3 = 1.2;
    d.environment.gravity_mps2 = 9.81;
    d.body.mass_kg = 1400.0;
    d.body.frontal_area_m2 = 2.2;
    d.body.drag_coefficient = 0.30;
    d.body.rolling_resistance_coefficient = 0.010;
    d.tyres.rolling_radius_m = 0.31;
    d.tyres.wheels_inertia_kgm2 = 2.8;
    d.engine.full_load_torque.n = 6;
    for (int i = 0; i < 6; i++) {
        d.engine.full_load_torque.x[i] = pt_rpm_to_radps(1000.0 + 1000.0 * i);
        d.engine.full_load_torque.y[i] = tq[i];
    }
    const double g[] = {3.6, 2.1, 1.4, 1.03, 0.81};
    d.transmission.n_gears = 5;
    memcpy(d.transmission.gear_ratios, g, sizeof g);
    d.transmission.final_drive_ratio = 4.06;
    d.transmission.efficiency = 0.94;
    return d;
}

/* ---- progressions ----------------------------------------------------------------------- */

static void test_geometric(void **state)
{
    (void)state;
    double r[PT_MAX_GEARS];
    assert_int_equal(pt_gear_progression_ratios(PT_PROGRESSION_GEOMETRIC, 6, 3.8, 0.7, 1.1, r, NULL), PT_OK);
    double k = pow(3.8 / 0.7, 1.0 / 5.0);
    assert_rel(r[0], 3.8, 1e-15);
    assert_rel(r[5], 0.7, 1e-15);
    for (int i = 0; i < 5; i++) assert_rel(r[i] / r[i + 1], k, 1e-12);
}

static void test_progressive_jante(void **state)
{
    (void)state;
    const int z = 5;
    const double n1 = 3.5, nz = 0.8, phi2 = 1.1;
    double r[PT_MAX_GEARS];
    assert_int_equal(pt_gear_progression_ratios(PT_PROGRESSION_PROGRESSIVE, z, n1, nz, phi2, r, NULL), PT_OK);
    double phi1 = pow((n1 / nz) / pow(phi2, 0.5 * (z - 1) * (z - 2)), 1.0 / (z - 1));
    for (int j = 1; j <= z; j++)
        assert_rel(r[j - 1], nz * pow(phi1, z - j) * pow(phi2, 0.5 * (z - j) * (z - j - 1)), 1e-12);
    assert_rel(r[0], n1, 1e-15);
    assert_rel(r[z - 1], nz, 1e-15);
    /* the steps narrow towards top gear by phi2 each */
    for (int j = 0; j + 2 < z; j++) assert_rel((r[j] / r[j + 1]) / (r[j + 1] / r[j + 2]), phi2, 1e-12);
    /* phi2 so large that phi1 < 1 */
    pt_diag d;
    pt_diag_clear(&d);
    assert_int_equal(pt_gear_progression_ratios(PT_PROGRESSION_PROGRESSIVE, 6, 2.0, 1.0, 1.2, r, &d), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(d.field, "phi2");
    /* phi2 = 1 is the geometric series */
    double gm[PT_MAX_GEARS];
    pt_gear_progression_ratios(PT_PROGRESSION_PROGRESSIVE, z, n1, nz, 1.0, r, NULL);
    pt_gear_progression_ratios(PT_PROGRESSION_GEOMETRIC, z, n1, nz, 1.0, gm, NULL);
    for (int j = 0; j < z; j++) assert_rel(r[j], gm[j], 1e-12);
}

static void test_equal_dv(void **state)
{
    (void)state;
    double r[PT_MAX_GEARS];
    assert_int_equal(pt_gear_progression_ratios(PT_PROGRESSION_EQUAL_DV, 6, 3.6, 0.75, 0.0, r, NULL), PT_OK);
    double d0 = 1.0 / r[1] - 1.0 / r[0];
    assert_rel(d0, (1.0 / 0.75 - 1.0 / 3.6) / 5.0, 1e-12);
    for (int i = 1; i + 1 < 6; i++) assert_rel(1.0 / r[i + 1] - 1.0 / r[i], d0, 1e-12);
}

static void test_progression_errors(void **state)
{
    (void)state;
    double r[PT_MAX_GEARS];
    pt_diag d;
    pt_diag_clear(&d);
    assert_int_equal(pt_gear_progression_ratios(PT_PROGRESSION_GEOMETRIC, 5, 0.7, 0.8, 1.1, r, &d), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(d.field, "first_ratio");
    assert_int_equal(pt_gear_progression_ratios(PT_PROGRESSION_GEOMETRIC, 1, 3.0, 0.8, 1.1, r, &d), PT_ERR_OUT_OF_RANGE);
    assert_int_equal(pt_gear_progression_parse("equal-dv"), PT_PROGRESSION_EQUAL_DV);
    assert_int_equal(pt_gear_progression_parse("jante"), -1);
}

/* ---- design from a vehicle ---------------------------------------------------------------- */

static void test_first_gear_by_hand(void **state)
{
    (void)state;
    pt_vehicle_def def = contract_def();
    pt_gear_design_opts o = pt_gear_design_opts_default();
    pt_gear_design g;
    assert_int_equal(pt_gear_design_from_def(&def, &o, &g, NULL), PT_OK);
    double th = atan(0.30), w = 1400.0 * 9.81;
    double n1_overall = w * 0.31 * (0.010 * cos(th) + sin(th)) / (175.0 * 0.94);
    assert_rel(g.first_ratio_grade, n1_overall / 4.06, 1e-12);
    assert_int_equal(g.first_adhesion_limited, 0);
    assert_rel(g.first_ratio, g.first_ratio_grade, 1e-15);
    assert_rel(g.ratios[0], g.first_ratio, 1e-15);
    assert_int_equal(g.n_gears, 5); /* the vehicle's own count */
    assert_rel(g.peak_torque_nm, 175.0, 1e-12);
    /* a 40 % grade asks 40/30-ish more */
    o.grade = 0.40;
    assert_int_equal(pt_gear_design_from_def(&def, &o, &g, NULL), PT_OK);
    assert_rel(g.first_ratio_grade * 4.06, w * 0.31 * (0.010 * cos(atan(0.4)) + sin(atan(0.4))) / (175.0 * 0.94), 1e-12);
}

static void test_adhesion_cap(void **state)
{
    (void)state;
    pt_vehicle_def def = contract_def();
    def.body.tyre_road_friction = 0.45; /* a wet road: adhesion below what a 30 % grade needs */
    pt_gear_design_opts o = pt_gear_design_opts_default();
    pt_gear_design g;
    assert_int_equal(pt_gear_design_from_def(&def, &o, &g, NULL), PT_OK);
    assert_int_equal(g.first_adhesion_limited, 1);
    assert_rel(g.first_ratio, g.first_ratio_adhesion, 1e-15);
    assert_true(g.first_ratio_adhesion < g.first_ratio_grade);
    /* the force of the capped ratio is below mu times the whole weight (the driven axle carries part) */
    double f = g.first_ratio * 4.06 * 175.0 * 0.94 / 0.31;
    assert_true(f > 0.0 && f < 0.45 * 1400.0 * 9.81 * cos(atan(0.3)));
    /* a given first ratio is kept */
    o.first_ratio = 3.0;
    assert_int_equal(pt_gear_design_from_def(&def, &o, &g, NULL), PT_OK);
    assert_rel(g.ratios[0], 3.0, 1e-15);
}

static void test_top_gear(void **state)
{
    (void)state;
    pt_vehicle_def def = contract_def();
    pt_model *m = pt_test_model(&def);
    pt_gear_design_opts o = pt_gear_design_opts_default();
    pt_gear_design g;
    assert_int_equal(pt_gear_design_compute(m, &o, &g, NULL), PT_OK);
    double wp = pt_rpm_to_radps(6000.0);
    assert_rel(g.peak_power_speed_radps, wp, 1e-9);
    double pmax = 145.0 * wp;
    assert_rel(g.peak_power_w, pmax, 1e-9);
    /* the power balance holds at the top speed used: P_max eta = (F_roll + F_aero) v */
    double fr, fa;
    pt_model_road_load(m, g.v_max_mps, 0.0, &fr, &fa, NULL);
    assert_rel(pmax * 0.94, (fr + fa) * g.v_max_mps, 1e-9);
    /* and by hand: 0.01 W + 0.5 rho Cd A v^2 */
    assert_rel(fr + fa, 0.01 * 1400.0 * 9.81 + 0.5 * 1.2 * 0.3 * 2.2 * g.v_max_mps * g.v_max_mps, 1e-12);
    assert_rel(g.top_ratio, wp * 0.31 / g.v_max_mps / 4.06, 1e-12);
    assert_rel(g.ratios[4], g.top_ratio, 1e-15);
    double top_vmax = g.top_ratio;
    /* a given top speed: the engine at w_P there */
    o.top_rule = PT_TOP_AT_SPEED;
    o.top_speed_mps = pt_kmh_to_mps(180.0);
    assert_int_equal(pt_gear_design_compute(m, &o, &g, NULL), PT_OK);
    assert_rel(g.top_ratio, wp * 0.31 / pt_kmh_to_mps(180.0) / 4.06, 1e-12);
    /* overdrive: the engine at 0.8 w_P at v_max */
    o.top_rule = PT_TOP_OVERDRIVE;
    o.overdrive_factor = 0.8;
    assert_int_equal(pt_gear_design_compute(m, &o, &g, NULL), PT_OK);
    assert_rel(g.top_ratio, 0.8 * top_vmax, 1e-12);
    /* the shift speeds at the engine's maximum speed (the curve's last point, 6000 rpm) */
    for (int i = 0; i + 1 < g.n_gears; i++) assert_rel(g.shift_speed_mps[i], wp * 0.31 / (g.ratios[i] * 4.06), 1e-12);
    /* bad options */
    pt_diag d;
    pt_diag_clear(&d);
    o = pt_gear_design_opts_default();
    o.first_ratio = 0.5; /* below the top gear */
    assert_int_equal(pt_gear_design_compute(m, &o, &g, &d), PT_ERR_INFEASIBLE);
    assert_string_equal(d.field, "gears.first_ratio");
    o = pt_gear_design_opts_default();
    o.n_gears = 17;
    assert_int_equal(pt_gear_design_compute(m, &o, &g, &d), PT_ERR_OUT_OF_RANGE);
    pt_model_destroy(m);
}

/* ---- Willis ------------------------------------------------------------------------------ */

static pt_epicyclic_result willis(int zs, int zr, int fixed, int in, double w_in, int given2, double w2)
{
    pt_epicyclic_opts o = pt_epicyclic_opts_default();
    o.sun_teeth = zs;
    o.ring_teeth = zr;
    o.fixed = fixed;
    o.speed_given[in] = 1;
    o.speed_radps[in] = w_in;
    if (given2 >= 0) {
        o.speed_given[given2] = 1;
        o.speed_radps[given2] = w2;
    }
    pt_epicyclic_result r;
    assert_int_equal(pt_epicyclic_solve(&o, &r, NULL), PT_OK);
    return r;
}

static void test_willis_standard(void **state)
{
    (void)state;
    double k = 78.0 / 30.0;
    pt_epicyclic_result r = willis(30, 78, PT_RING, PT_SUN, 100.0, -1, 0.0);
    assert_rel(r.ratio, 1.0 + k, 1e-12);
    assert_int_equal(r.ratio_output, PT_CARRIER);
    r = willis(30, 78, PT_CARRIER, PT_RING, 100.0, -1, 0.0);
    assert_rel(r.ratio, -1.0 / k, 1e-12);
    assert_int_equal(r.ratio_output, PT_SUN);
    r = willis(30, 78, PT_SUN, PT_RING, 100.0, -1, 0.0);
    assert_rel(r.ratio, (1.0 + k) / k, 1e-12);
    assert_int_equal(r.ratio_output, PT_CARRIER);
    /* sun and ring at one speed: the set turns as a block */
    r = willis(30, 78, -1, PT_SUN, 100.0, PT_RING, 100.0);
    assert_rel(r.speed_radps[PT_CARRIER], 100.0, 1e-12);
    assert_true(isnan(r.ratio));
    /* the Prius set, engine on the carrier: w_sun = 3.6 w_c - 2.6 w_r (MODELS.md 7.2) */
    r = willis(30, 78, -1, PT_CARRIER, 200.0, PT_RING, 300.0);
    assert_rel(r.speed_radps[PT_SUN], 3.6 * 200.0 - 2.6 * 300.0, 1e-12);
    /* planets and spacing */
    assert_rel(r.planet_teeth, 24.0, 0.0);
    assert_int_equal(r.planet_teeth_integral, 1);
}

static void test_willis_power(void **state)
{
    (void)state;
    /* lossless, two speeds free, input torque on each member in turn */
    for (int in = 0; in < 3; in++) {
        pt_epicyclic_opts o = pt_epicyclic_opts_default();
        o.sun_teeth = 31;
        o.ring_teeth = 83;
        o.speed_given[PT_SUN] = o.speed_given[PT_RING] = 1;
        o.speed_radps[PT_SUN] = 317.3;
        o.speed_radps[PT_RING] = -41.9;
        o.input = in;
        o.input_torque_nm = 87.5;
        pt_epicyclic_result r;
        assert_int_equal(pt_epicyclic_solve(&o, &r, NULL), PT_OK);
        double sum = 0.0, mag = 0.0;
        for (int i = 0; i < 3; i++) sum += r.torque_nm[i] * r.speed_radps[i], mag += fabs(r.torque_nm[i] * r.speed_radps[i]);
        assert_true(fabs(sum) <= 1e-12 * mag);
        assert_rel(r.torque_nm[PT_RING], (83.0 / 31.0) * r.torque_nm[PT_SUN], 1e-12);
        assert_rel(r.torque_nm[PT_CARRIER], -(1.0 + 83.0 / 31.0) * r.torque_nm[PT_SUN], 1e-12);
        assert_rel(r.efficiency, 1.0, 1e-12);
    }
    /* basic efficiency: ring fixed, sun in: (1 + eta0 k) / (1 + k); carrier fixed: eta0 */
    pt_epicyclic_opts o = pt_epicyclic_opts_default();
    o.sun_teeth = 30;
    o.ring_teeth = 78;
    o.fixed = PT_RING;
    o.speed_given[PT_SUN] = 1;
    o.speed_radps[PT_SUN] = 300.0;
    o.input = PT_SUN;
    o.input_torque_nm = 50.0;
    o.efficiency = 0.97;
    pt_epicyclic_result r;
    assert_int_equal(pt_epicyclic_solve(&o, &r, NULL), PT_OK);
    double k = 2.6;
    assert_rel(r.efficiency, (1.0 + 0.97 * k) / (1.0 + k), 1e-12);
    assert_int_equal(r.mesh_loss_sun_driving, 1);
    o.fixed = PT_CARRIER;
    assert_int_equal(pt_epicyclic_solve(&o, &r, NULL), PT_OK);
    assert_rel(r.efficiency, 0.97, 1e-12);
    /* carrier fixed, ring in, sun out: the ring drives in the carrier frame, eta0 again */
    o.speed_given[PT_SUN] = 0;
    o.speed_given[PT_RING] = 1;
    o.speed_radps[PT_RING] = 300.0;
    o.input = PT_RING;
    assert_int_equal(pt_epicyclic_solve(&o, &r, NULL), PT_OK);
    assert_int_equal(r.mesh_loss_sun_driving, 0);
    assert_rel(r.efficiency, 0.97, 1e-12);
    /* bad input */
    pt_diag d;
    pt_diag_clear(&d);
    o.speed_given[PT_SUN] = 1; /* three speeds */
    assert_int_equal(pt_epicyclic_solve(&o, &r, &d), PT_ERR_INVALID_ARG);
    o = pt_epicyclic_opts_default();
    o.sun_teeth = 40;
    o.ring_teeth = 30;
    assert_int_equal(pt_epicyclic_solve(&o, &r, &d), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(d.field, "ring_teeth");
}

/* ---- compound sets ---------------------------------------------------------------------- */

static pt_gearset_doc *load_set(const char *rel)
{
    pt_gearset_doc *doc = NULL;
    pt_diag d;
    pt_diag_clear(&d);
    pt_status st = pt_io_gearset_load(pt_test_path(rel), &doc, &d);
    if (st != PT_OK) fail_msg("%s: %s %s", rel, d.field, d.reason ? d.reason : "");
    return doc;
}

static void check_gear(const pt_gearset_doc *doc, const char *name, double ratio, double torque)
{
    const pt_gearset_def *d = pt_gearset_doc_def(doc);
    int g = pt_gearset_doc_find_gear(doc, name);
    assert_true(g >= 0);
    pt_gearset_gear r;
    assert_int_equal(pt_gearset_solve(d, g, torque, &r, NULL), PT_OK);
    assert_rel(r.ratio, ratio, 1e-10);
    assert_rel(r.output_torque_nm, torque * ratio, 1e-10);
    assert_rel(r.efficiency, 1.0, 1e-12); /* a lossless set conserves power */
    /* the whole box: input + brake reactions on the shafts = torque delivered */
    double sum = torque - r.output_torque_nm;
    for (int e = 0; e < d->n_elements; e++)
        if (d->elements[e].shaft_b < 0) sum += r.element_torque_nm[e];
    assert_true(fabs(sum) <= 1e-10 * fabs(torque) * (1.0 + fabs(ratio)));
    /* every stage: lossless, its member torques 1 : k : -(1 + k) (simple) do no work */
    for (int s = 0; s < d->n_stages; s++) {
        double p = 0.0, mag = 0.0;
        for (int q = 0; q < 3; q++) {
            double pw = r.member_torque_nm[s][q] * r.shaft_speed[d->stages[s].shaft[q]];
            p += pw, mag += fabs(pw);
        }
        assert_true(fabs(p) <= 1e-10 * (mag + 1e-300));
    }
}

static void test_simpson(void **state)
{
    (void)state;
    pt_gearset_doc *doc = load_set("examples/gearsets/simpson_3speed.yaml");
    double k = 73.0 / 33.0;
    check_gear(doc, "1", (1.0 + 2.0 * k) / k, 100.0);
    check_gear(doc, "2", (1.0 + k) / k, 100.0);
    check_gear(doc, "3", 1.0, 100.0);
    check_gear(doc, "R", -k, 100.0);
    /* the classic figures the teeth were chosen for: 2.45, 1.45, 1.00, R 2.20, within 1 % */
    assert_near((1.0 + 2.0 * k) / k, 2.45, 0.0245);
    assert_near(k, 2.20, 0.022);
    pt_gearset_doc_destroy(doc);
}

static void test_ravigneaux(void **state)
{
    (void)state;
    pt_gearset_doc *doc = load_set("examples/gearsets/ravigneaux_4speed.yaml");
    double ks = 72.0 / 30.0, kl = 72.0 / 36.0;
    check_gear(doc, "1", ks, 150.0);
    check_gear(doc, "2", ks - (ks - 1.0) * kl / (1.0 + kl), 150.0);
    check_gear(doc, "3", 1.0, 150.0);
    check_gear(doc, "4", kl / (1.0 + kl), 150.0);
    check_gear(doc, "R", -kl, 150.0);
    pt_gearset_doc_destroy(doc);
    doc = load_set("examples/gearsets/simple_2speed.yaml");
    check_gear(doc, "low", 1.0 + 78.0 / 30.0, 10.0);
    check_gear(doc, "high", 1.0, 10.0);
    pt_gearset_doc_destroy(doc);
}

/* gear g of a set with every stage's basic efficiency eta0: its efficiency; the power balance of
 * the box (input - output = the sum of the stages' mesh losses) and every stage's loss >= 0 */
static double lossy_gear(const pt_gearset_doc *doc, const char *name, double eta0)
{
    pt_gearset_def d = *pt_gearset_doc_def(doc);
    for (int s = 0; s < d.n_stages; s++) d.stages[s].efficiency = eta0;
    int g = pt_gearset_doc_find_gear(doc, name);
    assert_true(g >= 0);
    pt_gearset_gear r;
    const double t_in = 100.0;
    assert_int_equal(pt_gearset_solve(&d, g, t_in, &r, NULL), PT_OK);
    double p_in = t_in * 1.0, p_out = r.output_torque_nm * r.shaft_speed[d.output_shaft], loss = 0.0;
    for (int s = 0; s < d.n_stages; s++) {
        double p = 0.0; /* power into the stage from outside = its mesh loss */
        for (int q = 0; q < 3; q++) p += r.member_torque_nm[s][q] * r.shaft_speed[d.stages[s].shaft[q]];
        assert_true(p >= -1e-12 * p_in);
        loss += p;
    }
    assert_near(p_in - p_out, loss, 1e-12 * p_in);
    assert_rel(r.efficiency, p_out / p_in, 1e-12);
    return r.efficiency;
}

/* The lossy compound sets by the basic-efficiency (power-flow) method, each stage's mesh loss in
 * the direction its power flows in its carrier frame. Closed forms by the same method, worked by
 * hand (docs/transmissions.md writes them out): the simple set (ring held, sun in) is
 * (1 + eta0 k)/(1 + k), as pt_epicyclic_solve gives it; the Simpson set's first gear, where the
 * front stage's ring drives its sun (driven: / eta0) and the rear stage's sun drives its ring
 * (carrier held: x eta0), is (k (1 + eta0^2) + eta0)/(1 + 2k); its second gear (front stage, sun
 * held, ring in) (k + eta0)/(1 + k); third gear (the block) 1; reverse (rear stage, carrier held)
 * eta0. Tolerances: linear algebra on numbers of order 1, 1e-12. */
static void test_lossy_gearsets(void **state)
{
    (void)state;
    const double e = 0.97;
    pt_gearset_doc *doc = load_set("examples/gearsets/simple_2speed.yaml");
    double k = 78.0 / 30.0;
    double low = lossy_gear(doc, "low", e);
    assert_rel(low, (1.0 + e * k) / (1.0 + k), 1e-12);
    pt_epicyclic_opts o = pt_epicyclic_opts_default();
    o.sun_teeth = 30, o.ring_teeth = 78, o.fixed = PT_RING, o.input = PT_SUN;
    o.speed_given[PT_SUN] = 1, o.speed_radps[PT_SUN] = 100.0, o.input_torque_nm = 100.0, o.efficiency = e;
    pt_epicyclic_result er;
    assert_int_equal(pt_epicyclic_solve(&o, &er, NULL), PT_OK);
    assert_rel(low, er.efficiency, 1e-12);
    assert_rel(lossy_gear(doc, "high", e), 1.0, 1e-12);
    pt_gearset_doc_destroy(doc);
    doc = load_set("examples/gearsets/simpson_3speed.yaml");
    k = 73.0 / 33.0;
    assert_rel(lossy_gear(doc, "1", e), (k * (1.0 + e * e) + e) / (1.0 + 2.0 * k), 1e-12);
    assert_rel(lossy_gear(doc, "2", e), (k + e) / (1.0 + k), 1e-12);
    assert_rel(lossy_gear(doc, "3", e), 1.0, 1e-12);
    assert_rel(lossy_gear(doc, "R", e), e, 1e-12);
    /* eta0 = 1 in the file's form: lossless */
    assert_rel(lossy_gear(doc, "1", 1.0), 1.0, 1e-12);
    pt_gearset_doc_destroy(doc);
    /* the Ravigneaux set: every gear loses, none more than its meshes allow (at most two stages,
     * each at most 1 - eta0 of the power it passes: efficiency >= eta0^2), the block none */
    doc = load_set("examples/gearsets/ravigneaux_4speed.yaml");
    const char *names[] = {"1", "2", "4", "R"};
    for (int i = 0; i < 4; i++) {
        double eff = lossy_gear(doc, names[i], e);
        print_message("Ravigneaux gear %s: efficiency %.6f\n", names[i], eff);
        assert_true(eff < 1.0 && eff >= e * e * (1.0 - 1e-12));
    }
    assert_rel(lossy_gear(doc, "3", e), 1.0, 1e-12);
    pt_gearset_doc_destroy(doc);
}

static void test_gearset_determinacy(void **state)
{
    (void)state;
    pt_gearset_doc *doc = load_set("examples/gearsets/simpson_3speed.yaml");
    pt_gearset_def d = *pt_gearset_doc_def(doc);
    pt_gearset_gear r;
    pt_diag diag;
    pt_diag_clear(&diag);
    d.engaged[0] = 1u; /* the forward clutch alone: neutral */
    assert_int_equal(pt_gearset_solve(&d, 0, 100.0, &r, &diag), PT_ERR_INFEASIBLE);
    assert_non_null(strstr(diag.reason, "under-determined"));
    assert_string_equal(diag.field, "gears[0]");
    pt_gearset_doc_locate(doc, &diag);
    assert_string_equal(diag.field, "gears.1");
    assert_true(diag.line > 1);
    d.engaged[0] = 1u | 4u | 8u; /* forward clutch and both brakes: a tie-up */
    pt_diag_clear(&diag);
    assert_int_equal(pt_gearset_solve(&d, 0, 100.0, &r, &diag), PT_ERR_INFEASIBLE);
    assert_non_null(strstr(diag.reason, "over-determined"));
    d.engaged[0] = 4u | 8u; /* both brakes, no clutch: the input is not connected */
    pt_diag_clear(&diag);
    assert_int_equal(pt_gearset_solve(&d, 0, 100.0, &r, &diag), PT_ERR_INFEASIBLE);
    pt_gearset_doc_destroy(doc);
}

static void test_gearset_file_errors(void **state)
{
    (void)state;
    const char *bad = "shafts: [a, b, c]\ninput: a\noutput: c\nstages:\n"
                      "  s: {sun_teeth: 30, ring_teeth: 70, sun: a, ring: bb, carrier: c}\ngears:\n  '1': []\n";
    pt_gearset_doc *doc;
    pt_diag d;
    pt_diag_clear(&d);
    assert_int_equal(pt_io_gearset_parse(bad, strlen(bad), "bad.yaml", &doc, &d), PT_ERR_INVALID_ARG);
    assert_string_equal(d.field, "stages.s.ring");
    assert_int_equal(d.line, 5);
    const char *teeth = "shafts: [a, b, c]\ninput: a\noutput: c\nstages:\n"
                        "  s: {sun_teeth: 30, ring_teeth: 20, sun: a, ring: b, carrier: c}\ngears:\n  '1': []\n";
    pt_diag_clear(&d);
    assert_int_equal(pt_io_gearset_parse(teeth, strlen(teeth), "bad.yaml", &doc, &d), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(d.field, "stages.s.ring_teeth");
    assert_int_equal(d.line, 5);
}

/* ---- teeth ------------------------------------------------------------------------------ */

static void test_teeth_brute_force(void **state)
{
    (void)state;
    const double want[4] = {3.5, 2.1, 1.4, 0.93};
    /* a helical sum (61.6, rounded down to 61, a prime) and a spur one with many factors (64) */
    const double center_m[2] = {0.081, 0.080}, helix_deg[2] = {18.0, 0.0};
    for (int run = 0; run < 4; run++) {
        int hunting = run % 2, c = run / 2;
        pt_teeth_opts o = pt_teeth_opts_default();
        o.module_m = 2.5e-3;
        o.center_distance_m = center_m[c];
        o.helix_rad = pt_deg_to_rad(helix_deg[c]);
        o.hunting = hunting;
        pt_teeth_pair p[4];
        pt_teeth_result r;
        assert_int_equal(pt_teeth_design(want, 4, &o, p, &r, NULL), PT_OK);
        double exact = 2.0 * center_m[c] * cos(pt_deg_to_rad(helix_deg[c])) / 2.5e-3;
        assert_rel(r.tooth_sum_exact, exact, 1e-12);
        assert_int_equal(r.tooth_sum, c ? 64 : (int)floor(exact));
        assert_int_equal(r.sum_integral, c);
        assert_rel(cos(r.helix_for_sum_rad), r.tooth_sum * 2.5e-3 / (2.0 * center_m[c]), 1e-12);
        for (int i = 0; i < 4; i++) {
            assert_int_equal(p[i].driver_teeth + p[i].driven_teeth, r.tooth_sum);
            assert_true(p[i].driver_teeth >= 13 && p[i].driven_teeth >= 13);
            if (hunting) assert_int_equal(pt_gcd(p[i].driver_teeth, p[i].driven_teeth), 1);
            double best = INFINITY;
            for (int z1 = 13; z1 <= r.tooth_sum - 13; z1++) {
                int z2 = r.tooth_sum - z1, g = z1, b = z2;
                while (b) {
                    int t = g % b;
                    g = b, b = t;
                }
                if (hunting && g != 1) continue;
                best = fmin(best, fabs((double)z2 / z1 - want[i]));
            }
            assert_rel(fabs(p[i].ratio - want[i]), best, 1e-15);
            assert_rel(p[i].error_pct, 100.0 * (p[i].ratio - want[i]) / want[i], 1e-12);
        }
    }
}

static void test_teeth_errors(void **state)
{
    (void)state;
    pt_teeth_opts o = pt_teeth_opts_default();
    o.module_m = 2.5e-3;
    o.center_distance_m = 0.08;
    pt_teeth_pair p[2];
    pt_teeth_result r;
    pt_diag d;
    pt_diag_clear(&d);
    const double bad[2] = {2.0, -1.0};
    assert_int_equal(pt_teeth_design(bad, 2, &o, p, &r, &d), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(d.field, "ratios[1]");
    const double ok[1] = {2.0};
    o.min_teeth = 33; /* sum 64 */
    assert_int_equal(pt_teeth_design(ok, 1, &o, p, &r, &d), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(d.field, "min_teeth");
    o.min_teeth = 13;
    o.module_m = 0.0;
    assert_int_equal(pt_teeth_design(ok, 1, &o, p, &r, &d), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(d.field, "module_m");
}

/* ---- the vehicle file's ratios ------------------------------------------------------------ */

static void replace_and_load(const char *text, int n, const double *ratios)
{
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    assert_int_equal(pt_io_vehicle_replace_gear_ratios(text, strlen(text), "v.yaml", ratios, n, NULL, &sb, NULL), PT_OK);
    pt_vehicle_doc *doc;
    pt_diag d;
    pt_diag_clear(&d);
    pt_status st = pt_io_vehicle_parse(sb.data, sb.len, "v.yaml", ".", NULL, &doc, &d);
    if (st != PT_OK) fail_msg("%s\n%s: %s", sb.data, d.field, d.reason ? d.reason : "");
    const pt_vehicle_def *def = pt_vehicle_doc_def(doc);
    assert_int_equal(def->transmission.n_gears, n);
    for (int i = 0; i < n; i++) assert_rel(def->transmission.gear_ratios[i], ratios[i], 1e-5);
    assert_rel(def->transmission.final_drive_ratio, 4.1, 1e-15);
    assert_non_null(strstr(sb.data, "# keep me"));
    assert_non_null(strstr(sb.data, "  final_drive_ratio: 4.1 # and me"));
    pt_vehicle_doc_destroy(doc);
    pt_strbuf_free(&sb);
}

static void test_replace_ratios(void **state)
{
    (void)state;
    static const char *const head = "# keep me\nname: t\nvehicle: {mass_kg: 1200, frontal_area_m2: 2, drag_coefficient: 0.3}\n"
                                    "tyres: {rolling_radius_m: 0.3}\n"
                                    "engine:\n  full_load_torque: {speed_rpm: [1000, 6000], torque_nm: [100, 120]}\n";
    char text[1024];
    const double r6[6] = {3.1, 2.2, 1.6, 1.2, 0.95, 0.77};
    snprintf(text, sizeof text, "%stransmission:\n  gear_ratios: [3.5, 2.1,\n    1.4, 1.0]\n  final_drive_ratio: 4.1 # and me\n", head);
    replace_and_load(text, 6, r6);
    snprintf(text, sizeof text, "%stransmission:\n  gear_ratios:\n    - 3.5\n    - 2.1\n  final_drive_ratio: 4.1 # and me\n", head);
    replace_and_load(text, 6, r6);
    snprintf(text, sizeof text, "%stransmission:\n  gear_ratios:\n  - 3.5\n  - 2.1\n  final_drive_ratio: 4.1 # and me\n", head);
    replace_and_load(text, 3, r6);
    /* map-file paths joined to a base folder when asked, absolute ones kept */
    const char *files = "engine: {fuel_map_file: maps/a b.csv, full_load_torque_file: /abs/wot.csv}\n"
                        "battery:\n  file: ../cells.csv\ntransmission: {gear_ratios: [2, 1]}\n";
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    assert_int_equal(pt_io_vehicle_replace_gear_ratios(files, strlen(files), "v.yaml", r6, 2, "/base/dir", &sb, NULL), PT_OK);
    assert_string_equal(sb.data, "engine: {fuel_map_file: \"/base/dir/maps/a b.csv\", full_load_torque_file: /abs/wot.csv}\n"
                                 "battery:\n  file: \"/base/dir/../cells.csv\"\ntransmission: {gear_ratios: [3.1, 2.2]}\n");
    pt_strbuf_free(&sb);
    pt_strbuf_init(&sb);
    const char *none = "name: t\ntransmission: {final_drive_ratio: 4}\n";
    pt_diag d;
    pt_diag_clear(&d);
    assert_int_equal(pt_io_vehicle_replace_gear_ratios(none, strlen(none), "v.yaml", r6, 6, NULL, &sb, &d), PT_ERR_MISSING);
    pt_strbuf_free(&sb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_geometric),          cmocka_unit_test(test_progressive_jante),
        cmocka_unit_test(test_equal_dv),           cmocka_unit_test(test_progression_errors),
        cmocka_unit_test(test_first_gear_by_hand), cmocka_unit_test(test_adhesion_cap),
        cmocka_unit_test(test_top_gear),           cmocka_unit_test(test_willis_standard),
        cmocka_unit_test(test_willis_power),       cmocka_unit_test(test_simpson),
        cmocka_unit_test(test_ravigneaux),         cmocka_unit_test(test_gearset_determinacy),
        cmocka_unit_test(test_lossy_gearsets),
        cmocka_unit_test(test_gearset_file_errors), cmocka_unit_test(test_teeth_brute_force),
        cmocka_unit_test(test_teeth_errors),       cmocka_unit_test(test_replace_ratios),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
