/* The design-study pieces that need no database: the Pareto front of a hand-checked set (with
 * ties and duplicates), the key setter against the YAML reader (the same def bytes as a --set
 * override), the spec's ranges (steps, step, a step that lands short of 'to'), and the designs
 * (full factorial order, Latin hypercube strata, the first Sobol points of GSL's sequence:
 * 0.5; 0.75, 0.25; 0.25, 0.75 in two dimensions, Bratley and Fox's direction numbers). */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "pt/pt_alloc.h"
#include "pt/pt_io.h"
#include "pt/pt_sweep.h"

static void test_pareto_hand_set(void **state)
{
    (void)state;
    /* minimise both. By hand: A(1,5) B(2,3) C(3,4: B dominates) D(4,1) E(2,3: equals B) F(1,6: A
     * dominates) G(5,1: D dominates, equal y) H(0.5,9) */
    const double x[] = {1, 2, 3, 4, 2, 1, 5, 0.5};
    const double y[] = {5, 3, 4, 1, 3, 6, 1, 9};
    const int expect[] = {1, 1, 0, 1, 1, 0, 0, 1};
    int on[8];
    assert_int_equal(pt_pareto_front(x, y, 8, on), 5);
    for (int i = 0; i < 8; i++) assert_int_equal(on[i], expect[i]);
    assert_int_equal(pt_pareto_front(x, y, 0, on), 0);
}

static void test_set_number_as_the_reader(void **state)
{
    (void)state;
    const char *sets[] = {"vehicle.mass_kg=1375.5", "transmission.gear_ratios=[3.5, 2.1, 1.4, 1.0, 0.71]",
                          "engine.idle_speed_rpm=850"};
    pt_test_vehicle a, b;
    pt_test_vehicle_load("data/vehicles/compact_gasoline.yaml", sets, 3, &a);
    pt_test_vehicle_load("data/vehicles/compact_gasoline.yaml", NULL, 0, &b);
    pt_vehicle_def d = *pt_vehicle_doc_def(b.doc);
    assert_int_equal(pt_vehicle_def_set_number(&d, "vehicle.mass_kg", 1375.5, NULL), PT_OK);
    assert_int_equal(pt_vehicle_def_set_number(&d, "transmission.gear_ratios[4]", 0.71, NULL), PT_OK);
    assert_int_equal(pt_vehicle_def_set_number(&d, "engine.idle_speed_rpm", 850, NULL), PT_OK); /* rpm -> rad/s */
    assert_int_equal(pt_vehicle_def_set_number(&d, "engine.cylinders", 6, NULL), PT_OK);
    const pt_vehicle_def *r = pt_vehicle_doc_def(a.doc);
    assert_true(d.body.mass_kg == r->body.mass_kg);
    assert_true(d.transmission.gear_ratios[4] == r->transmission.gear_ratios[4]);
    assert_true(d.transmission.gear_ratios[3] == r->transmission.gear_ratios[3]);
    assert_true(d.engine.idle_speed_radps == r->engine.idle_speed_radps);
    assert_int_equal(d.engine.cylinders, 6); /* a whole-number key (its firing order no longer fits: not loaded) */
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_vehicle_def_set_number(&d, "vehicle.mass_gk", 1, &diag), PT_ERR_UNKNOWN_KEY);
    assert_int_equal(pt_vehicle_def_set_number(&d, "transmission.gear_ratios[5]", 1, NULL), PT_ERR_SIZE);
    assert_int_equal(pt_vehicle_def_set_number(&d, "transmission.gear_ratios", 1, NULL), PT_ERR_TYPE);
    assert_int_equal(pt_vehicle_def_set_number(&d, "vehicle.mass_kg[0]", 1, NULL), PT_ERR_TYPE);
    assert_int_equal(pt_vehicle_def_set_number(&d, "engine.cylinders", 4.5, NULL), PT_ERR_TYPE);
    /* a key of named choices takes the index of a name ("gasoline|diesel|e10": 1 is diesel) */
    assert_int_equal(pt_vehicle_def_set_number(&d, "engine.fuel", 1, NULL), PT_OK);
    assert_int_equal(d.engine.fuel, PT_FUEL_DIESEL);
    assert_int_equal(pt_vehicle_def_set_number(&d, "engine.fuel", 3, NULL), PT_ERR_OUT_OF_RANGE);
    assert_int_equal(pt_vehicle_def_set_number(&d, "engine.fuel", 0.5, NULL), PT_ERR_OUT_OF_RANGE);
    assert_int_equal(pt_vehicle_def_set_number(&d, "name", 1, NULL), PT_ERR_TYPE); /* a text key */
    assert_int_equal(pt_vehicle_def_set_number(&d, "vehicle.mass_kg", NAN, NULL), PT_ERR_NOT_FINITE);
    pt_test_vehicle_free(&a);
    pt_test_vehicle_free(&b);
}

static pt_sweep_spec *parse(const char *text)
{
    pt_sweep_spec *s = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_sweep_spec_parse(text, strlen(text), "s.yaml", NULL, &s, &diag);
    if (st != PT_OK) {
        char line[512];
        pt_io_format_diag(&diag, line, sizeof line);
        fail_msg("%s", line);
    }
    return s;
}

static void test_ranges_and_designs(void **state)
{
    (void)state;
    pt_sweep_spec *s = parse("vehicle: v.yaml\nparameters:\n  a.x: {from: 1, to: 2, steps: 3}\n"
                             "  a.y: {from: 10, to: 10.75, step: 0.25}\n  a.z: {from: 0, to: 1, step: 0.4}\n"
                             "analyses: [{type: perf}]\noutputs: [v_max_kmh]\n");
    assert_int_equal(s->n_params, 3);
    const double x[] = {1, 1.5, 2}, y[] = {10, 10.25, 10.5, 10.75}, z[] = {0, 0.4, 0.8};
    assert_int_equal(s->params[0].n_values, 3);
    assert_int_equal(s->params[1].n_values, 4);
    assert_int_equal(s->params[2].n_values, 3); /* 1.2 would pass 'to' */
    for (int i = 0; i < 3; i++) assert_near(s->params[0].values[i], x[i], 1e-15);
    for (int i = 0; i < 4; i++) assert_near(s->params[1].values[i], y[i], 1e-15);
    for (int i = 0; i < 3; i++) assert_near(s->params[2].values[i], z[i], 1e-15);
    double *v;
    int n;
    assert_int_equal(pt_sweep_designs(s, &v, &n, NULL), PT_OK);
    assert_int_equal(n, 36);
    /* the last parameter fastest: design 5 = (x0, y1, z2), design 35 = (x2, y3, z2) */
    assert_true(v[5 * 3 + 0] == 1 && v[5 * 3 + 1] == 10.25 && v[5 * 3 + 2] == s->params[2].values[2]);
    assert_true(v[35 * 3 + 0] == 2 && v[35 * 3 + 1] == 10.75);
    pt_free(v);
    pt_sweep_spec_destroy(s);

    s = parse("vehicle: v.yaml\nparameters:\n  a.x: {from: 0, to: 10}\n  a.y: [1, 2, 3, 4]\n"
              "design: {type: latin_hypercube, n: 8, seed: 3}\nanalyses: [{type: perf}]\noutputs: [v_max_kmh]\n");
    assert_int_equal(pt_sweep_designs(s, &v, &n, NULL), PT_OK);
    assert_int_equal(n, 8);
    int strata[8] = {0}, counts[4] = {0};
    for (int i = 0; i < 8; i++) {
        strata[(int)floor(v[i * 2] / 10 * 8)]++;
        counts[(int)v[i * 2 + 1] - 1]++;
    }
    for (int i = 0; i < 8; i++) assert_int_equal(strata[i], 1);
    for (int i = 0; i < 4; i++) assert_int_equal(counts[i], 2); /* 8 strata over 4 values: 2 each */
    pt_free(v);
    pt_sweep_spec_destroy(s);

    s = parse("vehicle: v.yaml\nparameters:\n  a.x: {from: 0, to: 1}\n  a.y: {from: 0, to: 1}\n"
              "design: {type: sobol, n: 3}\nanalyses: [{type: perf}]\noutputs: [v_max_kmh]\n");
    assert_int_equal(pt_sweep_designs(s, &v, &n, NULL), PT_OK);
    const double sob[] = {0.5, 0.5, 0.75, 0.25, 0.25, 0.75};
    for (int i = 0; i < 6; i++) assert_near(v[i], sob[i], 1e-15);
    pt_free(v);
    pt_sweep_spec_destroy(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pareto_hand_set),
        cmocka_unit_test(test_set_number_as_the_reader),
        cmocka_unit_test(test_ranges_and_designs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
