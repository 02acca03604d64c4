/* The mechanics writer (pt_mechanics_write.h): a network written and read back is the same
 * network (every element parameter, signal, connection and initial value equal, bit for bit:
 * the numbers carry 17 digits), and writing that again gives the same text. Checked on every
 * shipped mechanics example and on the driveline's exports (the tip-in with backlash, the
 * engagement with its friction clutch), whose read-back simulates to the same bits.
 */
#include "testutil.h"

#include "mechanics/mech_internal.h"
#include "pt/pt.h"
#include "pt/pt_alloc.h"
#include "pt/pt_driveline.h"
#include "pt/pt_io.h"
#include "pt/pt_mechanics_write.h"

#include <stdio.h>
#include <string.h>

#define SAME(field) assert_true(a->field == b->field)

static void same_element(const pt_mech_element_def *a, const pt_mech_element_def *b)
{
    SAME(kind), SAME(domain), SAME(inertia_kgm2), SAME(mass_kg), SAME(stiffness), SAME(damping), SAME(backlash);
    SAME(ratio), SAME(radius_m), SAME(fn_max_n), SAME(cgeo), SAME(peak), SAME(n_table), SAME(stribeck);
    SAME(f_coulomb), SAME(f_stribeck), SAME(fexp), SAME(f_prop), SAME(eta1), SAME(eta2), SAME(tau_bf1_nm);
    SAME(tau_bf2_nm), SAME(signal), SAME(tau_nominal), SAME(w_nominal), SAME(odd_law), SAME(s_min_m), SAME(s_max_m);
    SAME(fixed_position);
    for (int i = 0; i < a->n_table; i++) SAME(table_speed[i]), SAME(table_value[i]);
}

static void same_signal(const pti_signal *sa, const pti_signal *sb)
{
    const pt_signal_def *a = &sa->def, *b = &sb->def;
    SAME(kind), SAME(offset), SAME(start_s), SAME(height), SAME(duration_s), SAME(amplitude), SAME(freq_hz);
    SAME(phase_rad), SAME(width_pct), SAME(period_s), SAME(n_points), SAME(extrapolation), SAME(n_terms);
    for (int i = 0; i < a->n_terms; i++) SAME(terms[i]);
    if (a->kind == PT_SIGNAL_TABLE)
        for (int i = 0; i < a->n_points; i++) assert_true(sa->t[i] == sb->t[i] && sa->y[i] == sb->y[i]);
}

static void same_net(const pt_mech_net *a, const pt_mech_net *b)
{
    SAME(n_el), SAME(n_sig), SAME(n_conn), SAME(n_init);
    for (int i = 0; i < a->n_el; i++) {
        assert_string_equal(a->el[i].name, b->el[i].name);
        same_element(&a->el[i].def, &b->el[i].def);
    }
    for (int i = 0; i < a->n_sig; i++) same_signal(&a->sig[i], &b->sig[i]);
    for (int i = 0; i < a->n_conn; i++) SAME(conn[i].a), SAME(conn[i].fa), SAME(conn[i].b), SAME(conn[i].fb);
    for (int i = 0; i < a->n_init; i++) SAME(init[i].element), SAME(init[i].quantity), SAME(init[i].value);
}

/* writes net, reads it back (the doc, owned by the caller) and checks both ways */
static pt_mech_doc *round_trip(const pt_mech_net *net, const char *const *outputs, int n_outputs)
{
    pt_mech_write_opts o = pt_mech_write_opts_default();
    o.outputs = outputs;
    o.n_outputs = n_outputs;
    o.name = "round trip";
    o.t_end_s = 0.5;
    char *t1 = NULL, *t2 = NULL;
    size_t n1 = 0, n2 = 0;
    assert_int_equal(pt_mech_write(net, &o, &t1, &n1, NULL), PT_OK);
    assert_int_equal(strlen(t1), n1);
    pt_mech_doc *doc = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_io_mech_parse(t1, n1, "written.yaml", ".", &doc, &diag);
    if (st != PT_OK) fail_msg("read back: %s line %d: %s\n%s", diag.field, diag.line, diag.reason ? diag.reason : "", t1);
    same_net(net, pt_mech_doc_net(doc));
    assert_int_equal(pt_mech_write(pt_mech_doc_net(doc), &o, &t2, &n2, NULL), PT_OK);
    assert_string_equal(t1, t2);
    pt_free(t1);
    pt_free(t2);
    return doc;
}

static void test_examples(void **state)
{
    (void)state;
    static const char *const files[] = {"backlash",        "coupled_clutches", "first",        "friction",
                                        "lossy_gear_demo1", "lossy_gear_demo2", "one_way_clutch", "simple_gear_shift"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char rel[128];
        snprintf(rel, sizeof rel, "examples/mechanics/%s.yaml", files[i]);
        pt_mech_doc *d1 = NULL;
        assert_int_equal(pt_io_mech_load(pt_test_path(rel), &d1, NULL), PT_OK);
        /* the file's outputs (a one-way clutch has no default outputs the reader takes back) */
        const char *outs[32];
        int n = pt_mech_doc_output_count(d1);
        assert_true(n <= 32);
        for (int k = 0; k < n; k++) outs[k] = pt_mech_doc_output_name(d1, k);
        pt_mech_doc *d2 = round_trip(pt_mech_doc_net(d1), outs, n);
        assert_int_equal(pt_mech_doc_output_count(d2), n);
        for (int k = 0; k < n; k++) assert_string_equal(pt_mech_doc_output_name(d2, k), outs[k]);
        pt_mech_doc_destroy(d2);
        pt_mech_doc_destroy(d1);
    }
}

/* the final values of a few outputs of a network and of its read-back are the same bits */
static void same_simulation(const pt_mech_net *net, const pt_mech_net *back, const char *const *names, int n)
{
    pt_mech_model *ma = NULL, *mb = NULL;
    assert_int_equal(pt_mech_model_create(net, &ma, NULL), PT_OK);
    assert_int_equal(pt_mech_model_create(back, &mb, NULL), PT_OK);
    pt_mech_output oa[8], ob[8];
    for (int i = 0; i < n; i++) {
        assert_int_equal(pt_mech_model_output(ma, names[i], &oa[i], NULL), PT_OK);
        assert_int_equal(pt_mech_model_output(mb, names[i], &ob[i], NULL), PT_OK);
    }
    pt_mech_sim_opts so = pt_mech_sim_opts_default();
    so.t_end_s = 2.0;
    so.dt_out_s = 0.001;
    double fa[8], fb[8];
    pt_mech_result ra, rb;
    assert_int_equal(pt_mech_simulate(ma, &so, oa, n, NULL, NULL, NULL, fa, &ra, NULL), PT_OK);
    assert_int_equal(pt_mech_simulate(mb, &so, ob, n, NULL, NULL, NULL, fb, &rb, NULL), PT_OK);
    for (int i = 0; i < n; i++) assert_true(fa[i] == fb[i]);
    assert_int_equal(ra.n_events, rb.n_events);
    pt_mech_model_destroy(ma);
    pt_mech_model_destroy(mb);
}

static void test_driveline_exports(void **state)
{
    (void)state;
    pt_test_vehicle v;
    pt_test_vehicle_load("data/vehicles/compact_gasoline.yaml", NULL, 0, &v);
    pt_dl_opts o = pt_dl_opts_default();
    o.kind = PT_DL_FULL;
    o.engine_torque = pt_signal_def_default(PT_SIGNAL_RAMP);
    o.engine_torque.height = 60.0;
    o.engine_torque.duration_s = 0.05;
    pt_dl *dl = NULL;
    assert_int_equal(pt_dl_create(v.model, &o, &dl, NULL), PT_OK);
    pt_mech_net *net = NULL;
    assert_int_equal(pt_dl_mech_net(dl, 0.03, &net, NULL), PT_OK);
    static const char *const tip[] = {"shaft.tau", "vehicle.a", "engine.w", "shaft.mode"};
    pt_mech_doc *doc = round_trip(net, tip, 4);
    same_simulation(net, pt_mech_doc_net(doc), tip, 4);
    pt_mech_doc_destroy(doc);
    pt_mech_net_destroy(net);
    pt_dl_engage_opts e = pt_dl_engage_opts_default();
    e.ramp_s = 0.2;
    assert_int_equal(pt_dl_engage_net(dl, &e, &net, NULL), PT_OK);
    static const char *const eng[] = {"clutch.tau", "clutch.mode", "disc.w", "vehicle.w"};
    doc = round_trip(net, eng, 4);
    same_simulation(net, pt_mech_doc_net(doc), eng, 4);
    pt_mech_doc_destroy(doc);
    pt_mech_net_destroy(net);
    pt_dl_destroy(dl);
    pt_test_vehicle_free(&v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_examples),
        cmocka_unit_test(test_driveline_exports),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
