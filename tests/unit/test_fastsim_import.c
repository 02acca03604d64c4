/* FASTSim database import: the mass roll-up, the camelCase and snake_case files, the round trip
 * row -> vehicle file -> loader -> model, and bad input.
 *
 * The mass roll-up is FASTSim's (vehicle.py set_veh_mass), worked by hand for row 1 (tolerance
 * round-off, 1e-12). The round trip must be exact: numbers are written with enough digits to read
 * back bit for bit, so the run from the file equals the run from the row (==). The two database
 * files hold the same values (data/vehicles/fastsim/README.md), so they give the same results.
 */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pt/pt_fastsim.h"
#include "pt/pt_consumption.h"
#include "pt/pt_io.h"

static pt_fastsim_db *load_db(const char *rel)
{
    pt_fastsim_db *db = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_io_fastsim_db_load(pt_test_path(rel), &db, &diag), PT_OK);
    return db;
}

static double run_udds(const pt_vehicle_def *d, const pt_series *udds)
{
    pt_fastsim_body b;
    pt_fastsim_body_from_vehicle(d, &b);
    pt_fastsim *m;
    assert_int_equal(pt_fastsim_create(&d->fastsim, &b, &m, NULL), PT_OK);
    pt_fastsim_result r;
    assert_int_equal(pt_fastsim_run(m, udds, (double)NAN, NULL, NULL, &r), PT_OK);
    pt_fastsim_destroy(m);
    /* a PHEV drives udds on the battery alone (mpgge 0): its energy is the battery's */
    return r.powertrain == PT_FASTSIM_BEV || (r.powertrain == PT_FASTSIM_PHEV && r.mpgge == 0.0) ? r.battery_kwh_per_mi
                                                                                                 : r.mpgge;
}

static void test_mass_rollup(void **state)
{
    (void)state;
    pt_fastsim_db *db = load_db("data/vehicles/fastsim/FASTSim_py_veh_db.csv");
    assert_int_equal(pt_fastsim_db_count(db), 68);
    pt_vehicle_def d;
    pt_fastsim_import_info inf;
    assert_int_equal(pt_io_fastsim_db_vehicle(db, pt_fastsim_db_find(db, 1), &d, &inf, NULL), PT_OK);
    /* row 1: cargo 136, glider 1045.636, transKg 114, 98 kW engine at 2.13 kW/kg + 61 kg,
     * 441 kWh tank at 9.89 kWh/kg, multiplier 1.4; no battery, no motor */
    double m = 136 + 1045.636 + 114 * 1.4 + (98 / 2.13 + 61) * 1.4 + (441 / 9.89) * 1.4;
    assert_rel(inf.mass_kg, m, 1e-12);
    assert_rel(d.body.mass_kg, m, 1e-12);
    assert_int_equal(inf.mass_from_override, 0);
    assert_int_equal(d.fastsim.powertrain, PT_FASTSIM_CONV);
    assert_int_equal(d.fastsim.veh_year, 2016); /* from the name: vehYear is blank */
    assert_rel(d.tyres.wheels_inertia_kgm2, 0.815 * 4, 1e-12);
    assert_rel(d.environment.air_density_kg_m3, 1.2, 0);
    /* row 25 uses vehOverrideKg = 15076 */
    assert_int_equal(pt_io_fastsim_db_vehicle(db, pt_fastsim_db_find(db, 25), &d, &inf, NULL), PT_OK);
    assert_rel(d.body.mass_kg, 15076.0, 0);
    assert_int_equal(inf.mass_from_override, 1);
    /* row 9 is a hybrid, row 23 a fuel cell (stored as an HEV): both simulated */
    assert_int_equal(pt_io_fastsim_db_vehicle(db, pt_fastsim_db_find(db, 9), &d, &inf, NULL), PT_OK);
    assert_int_equal(d.fastsim.powertrain, PT_FASTSIM_HEV);
    assert_int_equal(inf.simulated, 1);
    assert_int_equal(pt_io_fastsim_db_vehicle(db, pt_fastsim_db_find(db, 23), &d, &inf, NULL), PT_OK);
    assert_int_equal(d.fastsim.fc_eff_type, PT_FASTSIM_FC_H2FC);
    assert_int_equal(inf.simulated, 1);
    /* row 29's mcPeKgPerKw is written "83%" */
    assert_int_equal(pt_io_fastsim_db_vehicle(db, pt_fastsim_db_find(db, 29), &d, &inf, NULL), PT_OK);
    pt_fastsim_db_destroy(db);
}

static void test_round_trip_all_rows(void **state)
{
    (void)state;
    pt_fastsim_db *db = load_db("data/vehicles/fastsim/FASTSim_py_veh_db.csv");
    pt_fastsim_db *db2 = load_db("data/vehicles/fastsim/fastsim-2/FASTSim_py_veh_db.csv");
    assert_int_equal(pt_fastsim_db_count(db2), pt_fastsim_db_count(db));
    pt_series *udds;
    assert_int_equal(pt_io_cycle_load("udds", &udds, NULL), PT_OK);
    int simulated = 0;
    for (int r = 0; r < pt_fastsim_db_count(db); r++) {
        pt_vehicle_def d, d2;
        pt_fastsim_import_info inf, inf2;
        pt_diag diag;
        pt_diag_clear(&diag);
        assert_int_equal(pt_io_fastsim_db_vehicle(db, r, &d, &inf, &diag), PT_OK);
        assert_int_equal(pt_io_fastsim_db_vehicle(db2, pt_fastsim_db_find(db2, inf.id), &d2, &inf2, &diag), PT_OK);
        assert_true(d.body.mass_kg == d2.body.mass_kg);
        assert_int_equal(d.fastsim.powertrain, d2.fastsim.powertrain);

        /* the vehicle file loads, passes the native validation (ptsim check) and keeps every value */
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        assert_int_equal(pt_io_fastsim_vehicle_yaml(&d, &inf, "db.csv", &sb), PT_OK);
        pt_vehicle_doc *doc = NULL;
        pt_status st = pt_io_vehicle_parse(sb.data, sb.len, "imported.yaml", NULL, NULL, &doc, &diag);
        if (st != PT_OK) {
            char line[512];
            pt_io_format_diag(&diag, line, sizeof line);
            fail_msg("row %d: %s", inf.id, line);
        }
        pt_model *native = NULL;
        st = pt_vehicle_doc_model(doc, &native, &diag);
        if (st != PT_OK) {
            char line[512];
            pt_io_format_diag(&diag, line, sizeof line);
            fail_msg("row %d native model: %s", inf.id, line);
        }
        pt_model_destroy(native);
        const pt_vehicle_def *back = pt_vehicle_doc_def(doc);
        assert_true(back->body.mass_kg == d.body.mass_kg);
        assert_int_equal(back->fastsim.powertrain, d.fastsim.powertrain);
        assert_int_equal(back->fastsim.n_fc_eff, d.fastsim.n_fc_eff);
        assert_int_equal(back->fastsim.n_mc_eff, d.fastsim.n_mc_eff);
        if (inf.simulated) {
            double direct = run_udds(&d, udds), via_file = run_udds(back, udds), snake = run_udds(&d2, udds);
            assert_true(direct == via_file);
            assert_true(direct == snake);
            assert_true(direct > 0.0);
            simulated++;
        }
        pt_vehicle_doc_destroy(doc);
        pt_strbuf_free(&sb);
    }
    print_message("%d of %d rows simulated\n", simulated, pt_fastsim_db_count(db));
    assert_int_equal(simulated, pt_fastsim_db_count(db)); /* every row, hybrids and fuel cells too */
    pt_series_destroy(udds);
    pt_fastsim_db_destroy(db);
    pt_fastsim_db_destroy(db2);
}

/* The native map-based model runs an imported file on a fuel map synthesised from the fastsim:
 * section. Row 1 (the Corolla) carries FASTSim's SI curve (parameters.py: efficiency
 * 0.10 ... 0.30 at output fractions 0, 0.005, ..., 1 of fc_max_kw = 98 kW) and idle_fc_kw = 1.96.
 * Expected values are that curve evaluated here by hand: at a grid node (w, T) the fuel rate is
 * T w / (eta(T w / P_max) LHV) with eta linear between the breakpoints, and at zero torque the
 * idle fuel power 1.96 kW / LHV. Tolerance: round-off of the interpolations (1e-12 relative). */
static double eta_si(double x)
{
    static const double xf[12] = {0, 0.005, 0.015, 0.04, 0.06, 0.10, 0.14, 0.20, 0.40, 0.60, 0.80, 1.00};
    static const double ef[12] = {0.10, 0.12, 0.16, 0.22, 0.28, 0.33, 0.35, 0.36, 0.35, 0.34, 0.32, 0.30};
    if (x >= 1.0) return ef[11];
    int k = 1;
    while (xf[k] < x) k++;
    return ef[k - 1] + (ef[k] - ef[k - 1]) * (x - xf[k - 1]) / (xf[k] - xf[k - 1]);
}

static void test_synthesised_fuel_map(void **state)
{
    (void)state;
    pt_fastsim_db *db = load_db("data/vehicles/fastsim/FASTSim_py_veh_db.csv");
    pt_vehicle_def d;
    pt_fastsim_import_info inf;
    assert_int_equal(pt_io_fastsim_db_vehicle(db, pt_fastsim_db_find(db, 1), &d, &inf, NULL), PT_OK);
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    assert_int_equal(pt_io_fastsim_vehicle_yaml(&d, &inf, "db.csv", &sb), PT_OK);
    pt_vehicle_doc *doc = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_io_vehicle_parse(sb.data, sb.len, "imported.yaml", NULL, NULL, &doc, &diag), PT_OK);
    pt_model *m = NULL;
    assert_int_equal(pt_vehicle_doc_model(doc, &m, &diag), PT_OK);
    const pt_table2d *map = pt_model_fuel_map(m);
    assert_non_null(map);
    double lhv = pt_model_fuel_properties(m).lhv_j_per_kg, pmax = 98e3;
    int checked_above = 0; /* nodes above the first breakpoint (every node but T = 0 on this grid) */
    for (int i = 0; i < map->nx; i++)
        for (int j = 0; j < map->ny; j++) {
            double p = map->x[i] * map->y[j], got = map->z[i * map->ny + j];
            if (j == 0) {
                assert_rel(got, 1960.0 / lhv, 1e-12);
            } else if (p / pmax >= 0.005) {
                assert_rel(got, p / (eta_si(p / pmax) * lhv), 1e-12);
                checked_above++;
            } else {
                double f1 = 0.005 * pmax / 0.12; /* the fuel power at the first breakpoint */
                assert_rel(got, (1960.0 + (f1 - 1960.0) * (p / pmax) / 0.005) / lhv, 1e-12);
            }
        }
    assert_true(checked_above > 100);
    /* the native map-based run of the imported file works, with a fuel use of the right size
     * (the FASTSim model of the same file, 6.35 l/100 km on udds, is not the native model: the
     * check is only that the synthesised map gives a plausible, finite figure) */
    pt_series *udds;
    assert_int_equal(pt_io_cycle_load("udds", &udds, NULL), PT_OK);
    pt_run_opts o = pt_run_opts_default();
    pt_drive *drv = NULL;
    pt_run_summary r;
    pt_diag_clear(&diag);
    pt_status st = pt_drive_create(m, &o, &drv, &diag);
    if (st == PT_OK) st = pt_drive_run(drv, udds, NULL, NULL, &r, &diag);
    if (st != PT_OK) {
        char line[512];
        pt_io_format_diag(&diag, line, sizeof line);
        fail_msg("native run: %s", line);
    }
    double l_per_100km = r.fuel_m3 * 1e3 / (r.distance_m / 1e5);
    assert_true(l_per_100km > 3.0 && l_per_100km < 12.0);
    pt_drive_destroy(drv);
    pt_series_destroy(udds);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    pt_strbuf_free(&sb);
    pt_fastsim_db_destroy(db);
}

static void test_bad_input(void **state)
{
    (void)state;
    pt_fastsim_db *db = NULL;
    pt_diag diag;
    /* not a FASTSim file */
    const char *other = "time_s,speed_mps\n0,0\n1,1\n";
    pt_diag_clear(&diag);
    assert_int_equal(pt_io_fastsim_db_parse(other, strlen(other), "x.csv", &db, &diag), PT_ERR_MISSING);
    assert_null(db);
    assert_string_equal(diag.file, "x.csv");
    /* a bad cell: take the real file and break row 1's dragCoef */
    char *data;
    size_t size;
    assert_int_equal(pt_io_read_file(pt_test_path("data/vehicles/fastsim/FASTSim_py_veh_db.csv"), 1u << 24, &data, &size, NULL),
                     PT_OK);
    char *p = strstr(data, "2016 TOYOTA Corolla 4cyl 2WD,,Conv,0.3,");
    assert_non_null(p);
    memcpy(p + strlen("2016 TOYOTA Corolla 4cyl 2WD,,Conv,"), "x.3", 3);
    assert_int_equal(pt_io_fastsim_db_parse(data, size, "db.csv", &db, &diag), PT_OK);
    pt_vehicle_def d;
    pt_diag_clear(&diag);
    assert_int_equal(pt_io_fastsim_db_vehicle(db, 0, &d, NULL, &diag), PT_ERR_PARSE);
    assert_string_equal(diag.field, "dragCoef");
    assert_int_equal(diag.line, 2);
    assert_int_equal(diag.column, 5);
    assert_string_equal(diag.got_text, "x.3");
    pt_fastsim_db_destroy(db);
    /* a ragged row */
    char *nl = strchr(data, '\n');
    nl = strchr(nl + 1, '\n');
    char *comma = nl;
    while (*comma != ',') comma--;
    *comma = ' '; /* row 1 loses a field */
    pt_diag_clear(&diag);
    assert_int_equal(pt_io_fastsim_db_parse(data, size, "db.csv", &db, &diag), PT_ERR_PARSE);
    assert_null(db);
    pt_free(data);
    /* binary */
    char bin[8] = {'a', 0, 'b', ',', 'c', '\n', 0, 0};
    assert_int_equal(pt_io_fastsim_db_parse(bin, sizeof bin, "b.csv", &db, &diag), PT_ERR_PARSE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_mass_rollup), cmocka_unit_test(test_round_trip_all_rows),
                                       cmocka_unit_test(test_synthesised_fuel_map), cmocka_unit_test(test_bad_input)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
