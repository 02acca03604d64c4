/* Fuel-use building blocks: fuel properties and BSFC <-> efficiency, the Willans line, the
 * constant-speed consumption from a BSFC point (a hand-worked example), the EFCC on an analytic
 * map whose optimum is known in closed form, and the battery/motor helpers.
 * Tolerances: closed forms evaluated in double precision agree to round-off (1e-12 relative)
 * unless a comment names another source of error. */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "pt/pt_consumption.h"
#include "pt/pt_electric.h"
#include "pt/pt_units.h"
#include "pt/pt_vehicle.h"

/* ---- an analytic test vehicle ------------------------------------------------------------ */

#define NW 13
#define NT 11
static double g_w[NW], g_t[NT], g_z[NW * NT];

/* flat full load 150 N m from 80 to 600 rad/s; five gears */
static pt_vehicle_def analytic_def(void)
{
    pt_vehicle_def d = pt_vehicle_def_default();
    d.body.mass_kg = 1200.0;
    d.body.frontal_area_m2 = 2.0;
    d.body.drag_coefficient = 0.3;
    d.body.rolling_resistance_coefficient = 0.01;
    d.environment.air_density_kg_m3 = 1.2;
    d.tyres.rolling_radius_m = 0.3;
    d.engine.full_load_torque.n = 2;
    d.engine.full_load_torque.x[0] = 80.0;
    d.engine.full_load_torque.x[1] = 600.0;
    d.engine.full_load_torque.y[0] = 150.0;
    d.engine.full_load_torque.y[1] = 150.0;
    d.engine.idle_speed_radps = 80.0;
    d.engine.max_speed_radps = 600.0;
    d.transmission.n_gears = 5;
    double gr[5] = {3.5, 2.1, 1.4, 1.0, 0.8};
    memcpy(d.transmission.gear_ratios, gr, sizeof gr);
    d.transmission.final_drive_ratio = 4.0;
    d.transmission.efficiency = 0.9;
    d.engine.fuel_map.nx = NW;
    d.engine.fuel_map.ny = NT;
    d.engine.fuel_map.x = g_w;
    d.engine.fuel_map.y = g_t;
    d.engine.fuel_map.z = g_z;
    return d;
}

/* constant BSFC b: fuel rate = b w T, which bilinear interpolation reproduces exactly */
static void fill_constant_bsfc(double b_kg_per_j)
{
    for (int i = 0; i < NW; i++) g_w[i] = 50.0 + 50.0 * i; /* 50..650 */
    for (int j = 0; j < NT; j++) g_t[j] = 16.0 * j;        /* 0..160 */
    for (int i = 0; i < NW; i++)
        for (int j = 0; j < NT; j++) g_z[i * NT + j] = b_kg_per_j * g_w[i] * g_t[j];
}

static void test_fuel_properties_and_bsfc(void **state)
{
    (void)state;
    pt_fuel_props g = pt_fuel_properties(PT_FUEL_GASOLINE), dsl = pt_fuel_properties(PT_FUEL_DIESEL),
                  e10 = pt_fuel_properties(PT_FUEL_E10);
    /* MODELS.md 5.1: gasoline 42-44 MJ/kg and 0.72-0.75 kg/L, diesel 42.5-43 MJ/kg and 0.83-0.84 kg/L */
    assert_true(g.lhv_j_per_kg >= 42e6 && g.lhv_j_per_kg <= 44e6);
    assert_true(g.density_kg_per_m3 >= 720.0 && g.density_kg_per_m3 <= 750.0);
    assert_true(dsl.lhv_j_per_kg >= 42.5e6 && dsl.lhv_j_per_kg <= 43.0e6);
    assert_true(dsl.density_kg_per_m3 >= 830.0 && dsl.density_kg_per_m3 <= 840.0);
    /* E10 carries less energy per kg than gasoline (ethanol 26.8 MJ/kg) */
    assert_true(e10.lhv_j_per_kg < g.lhv_j_per_kg && e10.lhv_j_per_kg > 40e6);
    /* MODELS.md 5.3: CO2 23.7 g/km per L/100 km for gasoline, 26.5 for diesel */
    assert_rel(g.co2_kg_per_kg * g.density_kg_per_m3 * 1e-3, 2.37, 1e-12);
    assert_rel(dsl.co2_kg_per_kg * dsl.density_kg_per_m3 * 1e-3, 2.65, 1e-12);
    /* MODELS.md 5.1: eta_b = 3600 / (b[g/kWh] Q[MJ/kg]); 250 g/kWh at 42.6 MJ/kg = 0.338028... */
    double b = pt_gpkwh_to_kgpj(250.0);
    assert_rel(pt_bsfc_to_efficiency(b, 42.6e6), 3600.0 / (250.0 * 42.6), 1e-12);
    assert_rel(pt_efficiency_to_bsfc(pt_bsfc_to_efficiency(b, 42.6e6), 42.6e6), b, 1e-12);
    assert_near(pt_bsfc_to_efficiency(0.0, 42.6e6), 0.0, 0.0);
}

static void test_willans_line(void **state)
{
    (void)state;
    /* P_f = (P_e + (t0 + t1 w) w) / e: e = 0.4, t0 = 10, t1 = 0.02, w = 200, P_e = 20 kW
     * -> loss torque 14 N m, loss 2800 W, fuel power 22800 / 0.4 = 57000 W (by hand) */
    pt_willans_def w = {0.4, 10.0, 0.02, 0.0};
    assert_rel(pt_willans_fuel_power_w(&w, 200.0, 20000.0), 57000.0, 1e-12);
    /* motoring beyond the friction loss: no fuel */
    assert_near(pt_willans_fuel_power_w(&w, 200.0, -5000.0), 0.0, 0.0);
    /* the default fit reproduces a closed-throttle curve that is exactly quadratic */
    pt_vehicle_def d = analytic_def();
    fill_constant_bsfc(pt_gpkwh_to_kgpj(250.0));
    d.engine.closed_throttle_torque.n = 5;
    for (int i = 0; i < 5; i++) {
        double x = 100.0 + 100.0 * i;
        d.engine.closed_throttle_torque.x[i] = x;
        d.engine.closed_throttle_torque.y[i] = -(8.0 + 0.03 * x + 1e-4 * x * x);
    }
    pt_model *m = pt_test_model(&d);
    pt_willans_def f = pt_willans_def_default(m);
    /* least squares on exact data: round-off of a 5x3 QR (1e-9 absolute is ample) */
    assert_near(f.loss_torque_nm, 8.0, 1e-9);
    assert_near(f.loss_torque_nm_per_radps, 0.03, 1e-11);
    assert_near(f.loss_torque_nm_per_radps2, 1e-4, 1e-13);
    assert_near(f.efficiency, 0.38, 0.0);
    pt_model_destroy(m);
}

static void test_constant_speed_worked_example(void **state)
{
    (void)state;
    /* Worked by hand (MODELS.md 5.3, constant-speed consumption): m = 1200 kg, c_r = 0.01,
     * g = 9.81, rho = 1.2, Cd A = 0.6 m^2, v = 25 m/s:
     *   F_r = 0.01 x 1200 x 9.81 = 117.72 N; F_a = 0.5 x 1.2 x 0.6 x 625 = 225 N; F = 342.72 N
     *   P_w = 342.72 x 25 = 8568 W; eta = 0.9 -> P_e = 9520 W (no accessories)
     *   b = 250 g/kWh = 6.9444e-8 kg/J -> fuel rate 6.6111e-4 kg/s -> 2.64444e-5 kg/m
     *   gasoline 749 kg/m^3 -> 3.53063e-8 m^3/m = 3.5306 L/100 km. */
    pt_vehicle_def d = analytic_def();
    fill_constant_bsfc(pt_gpkwh_to_kgpj(250.0));
    pt_model *m = pt_test_model(&d);
    pt_run_opts o = pt_run_opts_default();
    o.accessory_power_w = 0.0;
    double kgpm, w, t;
    assert_int_equal(pt_constant_speed_fuel(m, &o, 25.0, 4, &kgpm, &w, &t), PT_OK);
    assert_rel(kgpm, 250.0 / 3.6e9 * 9520.0 / 25.0, 1e-12);
    assert_rel(kgpm / 749.0 * 1e5 * 1e3, 3.53063, 1e-5); /* the hand value has 6 digits */
    /* engine point: w = 25 x 3.2 / 0.3 = 266.67 rad/s */
    assert_rel(w, 25.0 * 3.2 / 0.3, 1e-12);
    /* first gear at 25 m/s over-speeds the engine: infeasible, not an error */
    assert_int_equal(pt_constant_speed_fuel(m, &o, 25.0, 0, &kgpm, &w, &t), PT_ERR_INFEASIBLE);
    assert_true(isnan(kgpm));

    /* the backward run at constant speed reaches the same steady fuel rate once in top gear */
    pt_drive *dr;
    o.min_dwell_s = 0.0;
    o.shift = PT_SHIFT_ECONOMY; /* constant BSFC: the highest gear (least driveline... same eta) */
    assert_int_equal(pt_drive_create(m, &o, &dr, NULL), PT_OK);
    double ts[3] = {0, 50, 100}, vs[3] = {25, 25, 25};
    pt_series *c;
    assert_int_equal(pt_series_create(3, ts, vs, NULL, &c, NULL), PT_OK);
    pt_run_summary s;
    assert_int_equal(pt_drive_run(dr, c, NULL, NULL, &s, NULL), PT_OK);
    /* constant BSFC and one efficiency: fuel = b P_e t in any gear, exactly */
    assert_rel(s.fuel_kg, 250.0 / 3.6e9 * 9520.0 * 100.0, 1e-12);
    assert_rel(s.distance_m, 2500.0, 1e-12);
    pt_series_destroy(c);
    pt_drive_destroy(dr);
    pt_model_destroy(m);
}

static void test_efcc_analytic(void **state)
{
    (void)state;
    /* fuel rate = c1 w T + c2 (w - w_opt)^2 with w_opt = 300 rad/s on a grid breakpoint. On the
     * constant-power curve the first term is c1 P, so the optimum is w_opt when P / w_opt fits
     * under the flat 150 N m full load, else the lowest feasible speed w = P / 150 (the full
     * load). Bilinear interpolation keeps c1 w T exact and the quadratic piecewise linear with
     * its minimum at the breakpoint, so the EFCC is exact up to the golden-section tolerance. */
    const double c1 = pt_gpkwh_to_kgpj(230.0), c2 = 1e-9, w_opt = 300.0;
    for (int i = 0; i < NW; i++) g_w[i] = 50.0 + 50.0 * i;
    for (int j = 0; j < NT; j++) g_t[j] = 16.0 * j;
    for (int i = 0; i < NW; i++)
        for (int j = 0; j < NT; j++)
            g_z[i * NT + j] = c1 * g_w[i] * g_t[j] + c2 * (g_w[i] - w_opt) * (g_w[i] - w_opt);
    pt_vehicle_def d = analytic_def();
    pt_model *m = pt_test_model(&d);
    pt_run_opts o = pt_run_opts_default();
    pt_efcc e;
    assert_int_equal(pt_efcc_compute(m, &o, 32, &e, NULL), PT_OK);
    assert_int_equal(e.n, 32);
    int both = 0;
    for (int k = 1; k < e.n; k++) {
        double p = e.power_w[k];
        double want = p / w_opt <= 150.0 ? w_opt : p / 150.0;
        /* golden section over a 1.3 rad/s bracket, 40 steps: far below 1e-6 rad/s; the
         * full-load branch is found from the infeasible side, within 1e-6 relative */
        assert_rel(e.speed_radps[k], want, 1e-6);
        assert_rel(e.torque_nm[k] * e.speed_radps[k], p, 1e-12);
        assert_true(e.torque_nm[k] <= 150.0 * (1.0 + 1e-12));
        both |= (want == w_opt) ? 1 : 2;
    }
    assert_int_equal(both, 3); /* both branches were exercised */
    /* the map model without a map is a clear error */
    pt_vehicle_def d2 = analytic_def();
    memset(&d2.engine.fuel_map, 0, sizeof d2.engine.fuel_map);
    pt_model *m2;
    assert_int_equal(pt_model_create(&d2, &m2, NULL), PT_OK);
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_efcc_compute(m2, &o, 8, &e, &diag), PT_ERR_MISSING);
    pt_drive *dr;
    pt_diag_clear(&diag);
    assert_int_equal(pt_drive_create(m2, &o, &dr, &diag), PT_ERR_MISSING);
    assert_string_equal(diag.field, "engine.fuel_map_file");
    /* the Willans model needs no map */
    o.fuel_model = PT_FUEL_MODEL_WILLANS;
    assert_int_equal(pt_drive_create(m2, &o, &dr, NULL), PT_OK);
    pt_drive_destroy(dr);
    pt_model_destroy(m2);
    pt_model_destroy(m);
}

static void test_battery_helpers(void **state)
{
    (void)state;
    /* I from P = V_oc I - R I^2: V_oc = 400, R = 0.1, P = 40 kW -> I = (400 - sqrt(144000)) / 0.2 */
    double i = pt_battery_current_a(400.0, 0.1, 40000.0, NULL);
    assert_rel(i, (400.0 - sqrt(144000.0)) / 0.2, 1e-12);
    assert_rel((400.0 - 0.1 * i) * i, 40000.0, 1e-12);
    /* charging: negative current, and the terminal power still balances */
    double ic = pt_battery_current_a(400.0, 0.1, -30000.0, NULL);
    assert_true(ic < 0.0);
    assert_rel((400.0 - 0.1 * ic) * ic, -30000.0, 1e-12);
    /* beyond the matched load V^2 / 4R = 400 kW: limited */
    int lim = 0;
    assert_rel(pt_battery_current_a(400.0, 0.1, 5e5, &lim), 2000.0, 1e-12);
    assert_int_equal(lim, 1);
    assert_rel(pt_battery_max_discharge_w(400.0, 0.1, 0.0), 4e5, 1e-12);
    assert_rel(pt_battery_max_discharge_w(400.0, 0.1, 100.0), 400.0 * 100.0 - 0.1 * 1e4, 1e-12);
    assert_rel(pt_battery_max_charge_w(400.0, 0.1, 100.0), 400.0 * 100.0 + 0.1 * 1e4, 1e-12);

    /* usable energy: the integral of a piecewise-linear OCV, here 300 + 100 SOC over [0.2, 0.9]:
     * Q x [300 s + 50 s^2] = 50 A h x 3600 x (210 + 50 x 0.77) = 50 x 3600 x 248.5 J */
    pt_vehicle_def d = pt_vehicle_def_default();
    d.body.mass_kg = 1000;
    d.body.frontal_area_m2 = 2;
    d.body.drag_coefficient = 0.3;
    d.tyres.rolling_radius_m = 0.3;
    d.transmission.final_drive_ratio = 5;
    d.motor.max_power_w = 50000;
    d.motor.max_torque_nm = 200;
    d.motor.max_speed_radps = 1000;
    d.battery.capacity_ah = 50;
    d.battery.ocv_v.n = d.battery.r_discharge_ohm.n = d.battery.r_charge_ohm.n = 3;
    for (int k = 0; k < 3; k++) {
        double s = 0.5 * k;
        d.battery.ocv_v.x[k] = d.battery.r_discharge_ohm.x[k] = d.battery.r_charge_ohm.x[k] = s;
        d.battery.ocv_v.y[k] = 300.0 + 100.0 * s;
        d.battery.r_discharge_ohm.y[k] = d.battery.r_charge_ohm.y[k] = 0.1;
    }
    d.hybrid.architecture = PT_ARCH_BEV;
    pt_model *m = pt_test_model(&d);
    assert_rel(pt_battery_usable_energy_j(m, 0.2, 0.9), 50.0 * 3600.0 * 248.5, 1e-12);
    /* envelope without a table: T_max up to P_max / T_max = 250 rad/s, then P_max / w */
    assert_rel(pt_motor_envelope_torque_nm(m, 100.0, NULL), 200.0, 1e-12);
    assert_rel(pt_motor_envelope_torque_nm(m, 500.0, NULL), 100.0, 1e-12);
    assert_near(pt_motor_envelope_torque_nm(m, 1001.0, NULL), 0.0, 0.0);
    /* constant efficiency 0.9: motoring draws P/0.9, generating returns 0.9 P */
    assert_rel(pt_motor_electric_power_w(m, 100.0, 90.0, NULL), 10000.0, 1e-12);
    assert_rel(pt_motor_electric_power_w(m, 100.0, -100.0, NULL), -9000.0, 1e-12);
    pt_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fuel_properties_and_bsfc),
        cmocka_unit_test(test_willans_line),
        cmocka_unit_test(test_constant_speed_worked_example),
        cmocka_unit_test(test_efcc_analytic),
        cmocka_unit_test(test_battery_helpers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
