/* Coast-down fit:
 *  - round trip on real road-load coefficients: the EPA test-car list
 *    (data/vehicles/fastsim/epa_vehdb/22-tstcar.csv, columns 'Target Coef A (lbf)',
 *    'Target Coef B (lbf/mph)', 'Target Coef C (lbf/mph**2)', 'Equivalent Test Weight (lbs.)'),
 *    every 150th row: simulate the coast-down 130 -> 15 km/h with those A, B, C and fit them
 *    back within the 0.5 %;
 *  - with deterministic noise (sigma 0.03 m/s, a fixed-seed generator) the true values lie
 *    within 4 standard errors of the fit, and the rms residual is near sigma;
 *  - bad data are rejected (too few points, times not increasing, non-positive speed). */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pt/pt_perf.h"
#include "pt/pt_units.h"

/* splits one CSV line with quoted fields into at most max fields (in place) */
static int split_csv(char *line, char **fields, int max)
{
    int n = 0;
    char *p = line;
    while (*p && n < max) {
        if (*p == '"') {
            p++;
            fields[n++] = p;
            while (*p && !(*p == '"' && (p[1] == ',' || p[1] == '\n' || p[1] == '\r' || p[1] == 0))) p++;
            if (*p) *p++ = 0;
        } else {
            fields[n++] = p;
        }
        while (*p && *p != ',' && *p != '\n' && *p != '\r') p++;
        if (*p == ',') *p++ = 0;
        else if (*p) *p++ = 0, p += strlen(p);
    }
    return n;
}

static pt_model *road_load_car(double mass, double a, double b, double c)
{
    pt_vehicle_def d = pt_vehicle_def_default();
    d.body.mass_kg = mass;
    d.body.rolling_model = PT_ROLLING_ROAD_LOAD;
    d.body.road_load_a_n = a;
    d.body.road_load_b_n_per_mps = b;
    d.body.road_load_c_n_per_mps2 = c;
    d.tyres.rolling_radius_m = 0.3;
    d.transmission.final_drive_ratio = 8.0;
    d.motor.max_power_w = 50000.0;
    d.motor.max_torque_nm = 200.0;
    d.motor.max_speed_radps = 1000.0;
    return pt_test_model(&d);
}

#define NMAX 4000

static void test_epa_round_trip(void **state)
{
    (void)state;
    FILE *f = fopen(pt_test_path("data/vehicles/fastsim/epa_vehdb/22-tstcar.csv"), "r");
    assert_non_null(f);
    static char line[8192];
    char *fl[128];
    assert_non_null(fgets(line, sizeof line, f));
    int nh = split_csv(line, fl, 128), ia = -1, ib = -1, ic = -1, iw = -1;
    for (int i = 0; i < nh; i++) {
        if (strcmp(fl[i], "Target Coef A (lbf)") == 0) ia = i;
        if (strcmp(fl[i], "Target Coef B (lbf/mph)") == 0) ib = i;
        if (strcmp(fl[i], "Target Coef C (lbf/mph**2)") == 0) ic = i;
        if (strcmp(fl[i], "Equivalent Test Weight (lbs.)") == 0) iw = i;
    }
    assert_true(ia >= 0 && ib >= 0 && ic >= 0 && iw >= 0);
    static double t[NMAX], v[NMAX], x[NMAX];
    int row = 0, tested = 0;
    while (fgets(line, sizeof line, f)) {
        if (row++ % 150) continue;
        int n = split_csv(line, fl, 128);
        if (n <= ic || !*fl[ia] || !*fl[ic] || !*fl[iw]) continue;
        double a = pt_lbf_to_n(atof(fl[ia])), b = pt_lbf_per_mph_to_n_per_mps(atof(fl[ib]));
        double c = pt_lbf_per_mph2_to_n_per_mps2(atof(fl[ic])), mass = atof(fl[iw]) * 0.45359237;
        if (!(a > 0.0 && c > 0.0 && mass > 0.0)) continue;
        pt_model *m = road_load_car(mass, a, b, c);
        pt_coastdown_opts o = pt_coastdown_opts_default();
        o.rotating_masses = 0;
        o.v0_mps = pt_kmh_to_mps(130.0);
        o.v_end_mps = pt_kmh_to_mps(15.0);
        o.sample_dt_s = 0.5;
        int np = 0;
        assert_int_equal(pt_coastdown_simulate(m, &o, NMAX, t, v, x, &np, NULL), PT_OK);
        pt_coastdown_fit fit;
        assert_int_equal(pt_coastdown_fit_data(t, v, np, mass, 1, 9.81, 1.2, &fit, NULL), PT_OK);
        assert_rel(fit.a_n, a, 5e-3);
        assert_rel(fit.c_n_per_mps2, c, 5e-3);
        /* B is often near zero: 0.5 % of its size, or of the force it makes at 30 m/s relative to A */
        assert_near(fit.b_n_per_mps, b, fmax(5e-3 * fabs(b), 5e-3 * a / 30.0 * 0.1));
        assert_true(fit.rms_residual_mps < 1e-6);
        pt_model_destroy(m);
        tested++;
    }
    fclose(f);
    assert_true(tested >= 20);
}

static void test_noisy_fit_spread(void **state)
{
    (void)state;
    const double mass = 1500.0, a = 150.0, b = 2.0, c = 0.42, sigma = 0.03;
    pt_model *m = road_load_car(mass, a, b, c);
    pt_coastdown_opts o = pt_coastdown_opts_default();
    o.rotating_masses = 0;
    o.sample_dt_s = 0.5;
    static double t[NMAX], v[NMAX], x[NMAX];
    int n = 0;
    assert_int_equal(pt_coastdown_simulate(m, &o, NMAX, t, v, x, &n, NULL), PT_OK);
    /* fixed-seed Box-Muller noise */
    unsigned long long s = 12345u;
    for (int i = 0; i < n; i++) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        double u1 = ((s >> 11) + 0.5) / 9007199254740992.0;
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        double u2 = ((s >> 11) + 0.5) / 9007199254740992.0;
        v[i] += sigma * sqrt(-2.0 * log(u1)) * cos(2.0 * 3.14159265358979323846 * u2);
    }
    pt_coastdown_fit fit;
    assert_int_equal(pt_coastdown_fit_data(t, v, n - 1, mass, 1, 9.81, 1.2, &fit, NULL), PT_OK);
    assert_true(fit.sd_a_n > 0.0 && fit.sd_b_n_per_mps > 0.0 && fit.sd_c_n_per_mps2 > 0.0);
    assert_true(fabs(fit.a_n - a) < 4.0 * fit.sd_a_n);
    assert_true(fabs(fit.b_n_per_mps - b) < 4.0 * fit.sd_b_n_per_mps);
    assert_true(fabs(fit.c_n_per_mps2 - c) < 4.0 * fit.sd_c_n_per_mps2);
    assert_rel(fit.rms_residual_mps, sigma, 0.15); /* sample rms of ~400 normal draws: +-5 % at 1 sd */
    /* A and C only */
    pt_coastdown_fit f2;
    assert_int_equal(pt_coastdown_fit_data(t, v, n - 1, mass, 0, 9.81, 1.2, &f2, NULL), PT_OK);
    assert_near(f2.b_n_per_mps, 0.0, 0.0);
    assert_rel(f2.cda_m2, 2.0 * f2.c_n_per_mps2 / 1.2, 1e-12);
    pt_model_destroy(m);
}

static void test_bad_data(void **state)
{
    (void)state;
    double t[6] = {0, 1, 2, 3, 4, 5}, v[6] = {30, 29, 28, 27, 26, 25};
    pt_coastdown_fit fit;
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_coastdown_fit_data(t, v, 4, 1000.0, 1, 9.81, 1.2, &fit, &diag), PT_ERR_SIZE);
    t[3] = 2.0;
    assert_int_equal(pt_coastdown_fit_data(t, v, 6, 1000.0, 1, 9.81, 1.2, &fit, &diag), PT_ERR_INVALID_ARG);
    assert_string_equal(diag.field, "coastdown.data[3].time_s");
    t[3] = 3.0;
    v[5] = 0.0;
    assert_int_equal(pt_coastdown_fit_data(t, v, 6, 1000.0, 1, 9.81, 1.2, &fit, &diag), PT_ERR_INVALID_ARG);
    v[5] = 25.0;
    assert_int_equal(pt_coastdown_fit_data(t, v, 6, -1.0, 1, 9.81, 1.2, &fit, &diag), PT_ERR_INVALID_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_epa_round_trip),
        cmocka_unit_test(test_noisy_fit_spread),
        cmocka_unit_test(test_bad_data),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
