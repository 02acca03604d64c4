/* Ambient corrections (MODELS.md 2.8): CF = 1 at each standard's reference conditions (SAE
 * J1349 and ISO 1585: 99 kPa dry, 25 C; DIN 70020: 1013 mbar, 20 C), the SAE J1349 form at a
 * hand-computed condition, direction of the corrections, the Magnus vapour pressure against the
 * steam table (2.339 kPa at 20 C, 4.247 kPa at 30 C; IAPWS-IF97), the ISA pressure at 1000 m
 * (89.876 kPa, ICAO standard atmosphere table), diesel forms, the plain density correction
 * (the ideal-gas ratio (p_ref / p_d)(T / T_ref), 1 at its reference, the same for both
 * ignitions), and the input errors. */
#include "testutil.h"

#include <math.h>

#include "pt/pt_engine.h"
#include "pt/pt_units.h"

static double cf(pt_correction_standard s, pt_ignition ign, double p_kpa, double t_c, double rh)
{
    pt_correction_opts o = {ign, 0, 0.0, 0.0, 0.0};
    pt_ambient a = {p_kpa * 1e3, t_c + 273.15, rh};
    double c = NAN;
    assert_int_equal(pt_correction_factor(s, &o, &a, &c, NULL, NULL), PT_OK);
    return c;
}

static void test_reference_conditions(void **state)
{
    (void)state;
    /* 298 K = 24.85 C; formulas are exact there: 1e-12 */
    for (int ign = 0; ign <= 1; ign++) {
        assert_near(cf(PT_CORR_SAE_J1349, (pt_ignition)ign, 99.0, 24.85, 0.0), 1.0, 1e-12);
        assert_near(cf(PT_CORR_SAE_J1349_1990, (pt_ignition)ign, 99.0, 24.85, 0.0), 1.0, 1e-12);
        assert_near(cf(PT_CORR_ISO_1585, (pt_ignition)ign, 99.0, 24.85, 0.0), 1.0, 1e-12);
        assert_near(cf(PT_CORR_DIN_70020, (pt_ignition)ign, 101.3, 19.85, 0.0), 1.0, 1e-12);
    }
}

static void test_values_and_direction(void **state)
{
    (void)state;
    /* 97 kPa, 28 C, dry: 1.176 x 99/97 x sqrt(301.15/298) - 0.176 = 1.030574 (hand computation) */
    assert_near(cf(PT_CORR_SAE_J1349, PT_IGNITION_SPARK, 97.0, 28.0, 0.0), 1.030574, 1e-6);
    assert_near(cf(PT_CORR_SAE_J1349_1990, PT_IGNITION_SPARK, 97.0, 28.0, 0.0),
                1.18 * 99.0 / 97.0 * sqrt(301.15 / 298.0) - 0.18, 1e-12);
    /* thinner or hotter air: a larger factor; humidity lowers the dry-air pressure */
    for (int s = 0; s < 4; s++) {
        pt_correction_standard st = (pt_correction_standard)s;
        assert_true(cf(st, PT_IGNITION_SPARK, 90.0, 25.0, 0.0) > cf(st, PT_IGNITION_SPARK, 100.0, 25.0, 0.0));
        assert_true(cf(st, PT_IGNITION_SPARK, 99.0, 35.0, 0.0) > cf(st, PT_IGNITION_SPARK, 99.0, 15.0, 0.0));
        if (st != PT_CORR_DIN_70020)
            assert_true(cf(st, PT_IGNITION_SPARK, 99.0, 30.0, 0.8) > cf(st, PT_IGNITION_SPARK, 99.0, 30.0, 0.0));
    }
    /* diesel, naturally aspirated, f_m = 1.2: ((99/90) (308.15/298)^0.7)^1.2 */
    assert_near(cf(PT_CORR_ISO_1585, PT_IGNITION_COMPRESSION, 90.0, 35.0, 0.0),
                pow(99.0 / 90.0 * pow(308.15 / 298.0, 0.7), 1.2), 1e-12);
}

static void test_density(void **state)
{
    (void)state;
    /* 60 F = 288.7056 K, 29.92 inHg = 101.3206 kPa (1 inHg = 3.38639 kPa) */
    pt_correction_opts o = {PT_IGNITION_SPARK, 0, 0.0, 101.3206e3, 288.7056};
    pt_ambient a = {101.3206e3, 288.7056, 0.0};
    double c = NAN, pd = NAN;
    assert_int_equal(pt_correction_factor(PT_CORR_DENSITY, &o, &a, &c, &pd, NULL), PT_OK);
    assert_near(c, 1.0, 1e-15);
    /* 95 kPa, 30 C, 40 % humidity: the dry-air pressure 95 - 0.4 p_sat(30 C) */
    a = (pt_ambient){95e3, 303.15, 0.4};
    assert_int_equal(pt_correction_factor(PT_CORR_DENSITY, &o, &a, &c, &pd, NULL), PT_OK);
    assert_near(pd, 95e3 - 0.4 * pt_vapour_pressure_pa(303.15), 1e-9);
    assert_near(c, 101.3206e3 / pd * 303.15 / 288.7056, 1e-14);
    o.ignition = PT_IGNITION_COMPRESSION;
    double cd = NAN;
    assert_int_equal(pt_correction_factor(PT_CORR_DENSITY, &o, &a, &cd, NULL, NULL), PT_OK);
    assert_true(cd == c);
    /* no reference: an error naming it */
    pt_diag diag;
    pt_diag_clear(&diag);
    o.reference_pressure_pa = 0.0;
    assert_int_equal(pt_correction_factor(PT_CORR_DENSITY, &o, &a, &c, NULL, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "reference_pressure_kpa");
    o.reference_pressure_pa = 1e5;
    o.reference_temperature_k = 0.0;
    assert_int_equal(pt_correction_factor(PT_CORR_DENSITY, &o, &a, &c, NULL, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "reference_temperature_c");
    assert_int_equal(pt_correction_factor(PT_CORR_DENSITY, NULL, &a, &c, NULL, &diag), PT_ERR_OUT_OF_RANGE);
}

static void test_vapour_isa(void **state)
{
    (void)state;
    /* Magnus (Alduchov & Eskridge) against IAPWS: within 0.3 % from 0 to 40 C */
    assert_rel(pt_vapour_pressure_pa(293.15), 2339.3, 3e-3);
    assert_rel(pt_vapour_pressure_pa(303.15), 4246.9, 3e-3);
    assert_rel(pt_isa_pressure_pa(0.0), 101325.0, 1e-12);
    assert_rel(pt_isa_pressure_pa(1000.0), 89876.0, 5e-4);
}

static void test_errors(void **state)
{
    (void)state;
    pt_correction_opts o = {PT_IGNITION_SPARK, 0, 0.0, 0.0, 0.0};
    pt_ambient a = {99e3, 298.0, 1.5};
    double c;
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_correction_factor(PT_CORR_SAE_J1349, &o, &a, &c, NULL, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "humidity_pct");
    a.relative_humidity = 0.0;
    a.pressure_pa = -1.0;
    assert_int_equal(pt_correction_factor(PT_CORR_SAE_J1349, &o, &a, &c, NULL, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "pressure_kpa");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_conditions),
        cmocka_unit_test(test_values_and_direction),
        cmocka_unit_test(test_density),
        cmocka_unit_test(test_vapour_isa),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
