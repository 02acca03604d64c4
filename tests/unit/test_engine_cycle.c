/* Air-standard cycles: Otto efficiency 1 - r^(1-gamma) (Heywood eq. 5.31), the ideal Diesel
 * worked example of Cengel & Boles (Thermodynamics: An Engineering Approach, ch. 9, "Analysis
 * of an ideal Diesel cycle": r = 18, r_c = 2, 14.7 psia, 80 F, cold air standard; published
 * eta = 63.2 %, MEP = 110 psia), dual-cycle limits, the work as the enclosed p-V area, and
 * the pumping loop of a throttled Otto engine. */
#include "testutil.h"

#include <math.h>

#include "pt/pt_engine.h"

static void test_otto_efficiency(void **state)
{
    (void)state;
    for (double r = 4.0; r <= 14.0; r += 2.0) {
        pt_air_cycle_def d = pt_air_cycle_def_default();
        d.compression_ratio = r;
        pt_air_cycle_result res;
        assert_int_equal(pt_air_cycle_compute(&d, &res, NULL), PT_OK);
        assert_near(res.thermal_efficiency, 1.0 - pow(r, 1.0 - 1.4), 1e-12);
        assert_rel(res.heat_input_j_per_kg, 1.8e6, 1e-12);
    }
}

static void test_diesel_cengel(void **state)
{
    (void)state;
    pt_air_cycle_def d = pt_air_cycle_def_default();
    d.kind = PT_AIR_DIESEL;
    d.compression_ratio = 18.0;
    d.cutoff_ratio = 2.0;
    d.inlet_pressure_pa = 14.7 * 6894.757;    /* psia */
    d.inlet_temperature_k = (80.0 + 459.67) / 1.8; /* 80 F */
    pt_air_cycle_result r;
    assert_int_equal(pt_air_cycle_compute(&d, &r, NULL), PT_OK);
    /* published to 3 figures: eta 63.2 % (+/- 0.05 %), MEP 110 psia (+/- 1 %: the book's cp, cv
     * of 0.240, 0.171 Btu/lbm R differ slightly from gamma 1.4, R 287) */
    assert_near(r.thermal_efficiency, 0.632, 0.0006);
    assert_rel(r.mep_pa / 6894.757, 110.0, 0.01);
    /* T2 = 1716 R, T3 = 3432 R published */
    assert_rel(r.t_k[1] * 1.8, 1716.0, 0.002);
    assert_rel(r.t_k[3] * 1.8, 3432.0, 0.002);
}

static void test_dual_limits_and_area(void **state)
{
    (void)state;
    pt_air_cycle_def d = pt_air_cycle_def_default();
    d.kind = PT_AIR_DUAL;
    d.compression_ratio = 15.0;
    d.pressure_ratio = 1.8;
    d.cutoff_ratio = 1.6;
    pt_air_cycle_result r;
    assert_int_equal(pt_air_cycle_compute(&d, &r, NULL), PT_OK);
    double a = 1.8, b = 1.6, g = 1.4;
    double eta = 1.0 - (a * pow(b, g) - 1.0) / (pow(15.0, g - 1.0) * ((a - 1.0) + g * a * (b - 1.0)));
    assert_near(r.thermal_efficiency, eta, 1e-12);
    /* the net work is the enclosed p-v area: trapezoid over 4000 points per process, error
     * ~ 1e-7 relative */
    enum { M = 4000 };
    static double v[6 * M + 8], p[6 * M + 8];
    int n = pt_air_cycle_pv(&d, &r, M, v, p, 6 * M + 8);
    double area = 0.0;
    for (int i = 0; i < n; i++) {
        int j = (i + 1) % n;
        area += 0.5 * (p[i] + p[j]) * (v[j] - v[i]);
    }
    assert_rel(area, r.net_work_j_per_kg, 1e-5);
    /* limits: beta = 1 is Otto, alpha = 1 is Diesel */
    d.cutoff_ratio = 1.0;
    assert_int_equal(pt_air_cycle_compute(&d, &r, NULL), PT_OK);
    assert_near(r.thermal_efficiency, 1.0 - pow(15.0, -0.4), 1e-12);
    d.pressure_ratio = 1.0;
    d.cutoff_ratio = 2.0;
    assert_int_equal(pt_air_cycle_compute(&d, &r, NULL), PT_OK);
    assert_near(r.thermal_efficiency, 1.0 - pow(15.0, -0.4) * (pow(2.0, 1.4) - 1.0) / (1.4 * 1.0), 1e-12);
}

static void test_part_throttle(void **state)
{
    (void)state;
    pt_air_cycle_def d = pt_air_cycle_def_default();
    d.compression_ratio = 9.0;
    d.inlet_pressure_pa = 40e3;
    d.exhaust_pressure_pa = 100e3;
    pt_air_cycle_result r, full;
    assert_int_equal(pt_air_cycle_compute(&d, &r, NULL), PT_OK);
    assert_near(r.pumping_mep_pa, 60e3, 1e-6);
    assert_near(r.mep_pa, r.gross_mep_pa - 60e3, 1e-6);
    assert_true(r.thermal_efficiency < r.gross_efficiency);
    d.inlet_pressure_pa = 100e3;
    assert_int_equal(pt_air_cycle_compute(&d, &full, NULL), PT_OK);
    assert_near(full.pumping_mep_pa, 0.0, 1e-9);
    /* same heat per kg: the gross mep scales with the trapped mass, i.e. with p_inlet */
    assert_rel(r.gross_mep_pa / full.gross_mep_pa, 0.4, 1e-12);
}

static void test_errors(void **state)
{
    (void)state;
    pt_air_cycle_def d = pt_air_cycle_def_default();
    pt_air_cycle_result r;
    pt_diag diag;
    pt_diag_clear(&diag);
    d.compression_ratio = 1.0;
    assert_int_equal(pt_air_cycle_compute(&d, &r, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "compression_ratio");
    d.compression_ratio = 8.0;
    d.cutoff_ratio = 2.0; /* an Otto cycle has no cut-off */
    assert_int_equal(pt_air_cycle_compute(&d, &r, &diag), PT_ERR_INVALID_ARG);
}

/* the ranges: every cycle either refuses with the field of the offending input or computes a
 * finite efficiency strictly between 0 and 1 (never 0 or NaN with PT_OK) */
static void expect_range(pt_air_cycle_kind kind, double r, double alpha, double beta, double q, double gamma,
                         const char *field)
{
    pt_air_cycle_def d = pt_air_cycle_def_default();
    d.kind = kind, d.compression_ratio = r, d.pressure_ratio = alpha, d.cutoff_ratio = beta;
    d.heat_input_j_per_kg = q, d.gamma = gamma;
    pt_air_cycle_result res;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_air_cycle_compute(&d, &res, &diag);
    if (field) {
        assert_int_equal(st, PT_ERR_OUT_OF_RANGE);
        assert_string_equal(diag.field, field);
    } else {
        assert_int_equal(st, PT_OK);
        assert_true(res.thermal_efficiency > 0.0 && res.thermal_efficiency < 1.0);
    }
}

static void test_extreme_ratios(void **state)
{
    (void)state;
    expect_range(PT_AIR_OTTO, 1e300, 0.0, 0.0, 1.8e6, 1.4, "compression_ratio");
    expect_range(PT_AIR_DIESEL, 1e300, 0.0, 0.0, 1.8e6, 1.4, "compression_ratio");
    expect_range(PT_AIR_DIESEL, 18.0, 0.0, 1e300, 1.8e6, 1.4, "cutoff_ratio");
    expect_range(PT_AIR_DIESEL, 18.0, 0.0, 18.5, 1.8e6, 1.4, "cutoff_ratio"); /* past BDC */
    expect_range(PT_AIR_DUAL, 18.0, 1.5, 1e300, 1.8e6, 1.4, "cutoff_ratio");
    expect_range(PT_AIR_OTTO, 10.0, 1e300, 0.0, 1.8e6, 1.4, "pressure_ratio");
    expect_range(PT_AIR_OTTO, 10.0, 0.0, 0.0, 1e300, 1.4, "heat_input_kj_per_kg");
    expect_range(PT_AIR_DIESEL, 18.0, 0.0, 0.0, 1e300, 1.4, "heat_input_kj_per_kg");
    expect_range(PT_AIR_OTTO, 10.0, 0.0, 0.0, 1.8e6, 1e300, "gamma");
    /* the edges of the range compute */
    expect_range(PT_AIR_OTTO, PT_AIR_CYCLE_MAX_RATIO, 0.0, 0.0, 1.8e6, 1.4, NULL);
    expect_range(PT_AIR_DIESEL, 18.0, 0.0, 18.0, 1.8e6, 1.4, NULL);
    expect_range(PT_AIR_OTTO, 10.0, PT_AIR_CYCLE_MAX_RATIO, 0.0, 1.8e6, 1.4, NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_otto_efficiency),    cmocka_unit_test(test_diesel_cengel),
        cmocka_unit_test(test_dual_limits_and_area), cmocka_unit_test(test_part_throttle),
        cmocka_unit_test(test_errors),     cmocka_unit_test(test_extreme_ratios),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
