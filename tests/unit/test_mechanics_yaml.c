/* The mechanics model file reader (src/io/mechanics_yaml.c) through its API: the simulation
 * options and their defaults, the outputs (given and default), signals of every type feeding the
 * network in the order of the file, an input given as a number, table files relative to the
 * base folder, and the place (file, line, column, field) of errors found by the reader and by
 * the core's builder. The expected values are the numbers written in each test's YAML text; the
 * only derived one is the default output interval t_end_s / 500, compared exactly (one division).
 */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pt/pt_io.h"
#include "pt/pt_mechanics.h"

static const char model_yaml[] = "name: pair\n"                                                      /* 1 */
                                 "simulation: {t_end_s: 2.5, rel_tol: 1e-6, method: dp5}\n"           /* 2 */
                                 "signals:\n"                                                         /* 3 */
                                 "  s: {type: step, height: 2, start_s: 0.5}\n"                       /* 4 */
                                 "  r: {type: ramp, height: 1, duration_s: 0.2}\n"                    /* 5 */
                                 "  p: {type: product, terms: [s, r], offset: 1}\n"                   /* 6 */
                                 "elements:\n"                                                        /* 7 */
                                 "  src: {type: torque_source, input: p}\n"                           /* 8 */
                                 "  J1: {type: inertia, inertia_kgm2: 1}\n"                           /* 9 */
                                 "  c: {type: clutch, mu: 0.3, fn_max_n: 10, input: 0.5}\n"           /* 10 */
                                 "  J2: {type: inertia, inertia_kgm2: 2}\n"                           /* 11 */
                                 "connections:\n"                                                     /* 12 */
                                 "  - [src.flange, J1.flange_a]\n"                                    /* 13 */
                                 "  - [J1.flange_b, c.flange_a]\n"                                    /* 14 */
                                 "  - [c.flange_b, J2.flange_a]\n"                                    /* 15 */
                                 "initial: {J1.w: 3}\n";                                              /* 16 */

static pt_mech_doc *parse_ok(const char *text, const char *base_dir)
{
    pt_mech_doc *doc = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_io_mech_parse(text, strlen(text), "m.yaml", base_dir, &doc, &diag);
    if (st != PT_OK) {
        char line[512];
        pt_io_format_diag(&diag, line, sizeof line);
        fail_msg("parse failed: %s", line);
    }
    assert_non_null(doc);
    return doc;
}

/* parses text that must fail; returns the one-line message */
static pt_status parse_bad(const char *text, pt_diag *diag)
{
    static char marker;
    pt_mech_doc *doc = (pt_mech_doc *)(void *)&marker; /* the parser must set NULL */
    pt_diag_clear(diag);
    pt_status st = pt_io_mech_parse(text, strlen(text), "m.yaml", NULL, &doc, diag);
    assert_int_not_equal(st, PT_OK);
    assert_null(doc);
    assert_int_equal(diag->status, st);
    return st;
}

static void test_options_and_default_outputs(void **state)
{
    (void)state;
    pt_mech_doc *doc = parse_ok(model_yaml, NULL);
    assert_string_equal(pt_mech_doc_name(doc), "pair");
    pt_mech_sim_opts o = pt_mech_doc_sim_opts(doc);
    assert_true(o.t_end_s == 2.5);
    assert_true(o.dt_out_s == 2.5 / 500.0);
    assert_true(o.rel_tol == 1e-6);
    assert_true(o.abs_tol == pt_mech_sim_opts_default().abs_tol);
    assert_int_equal(o.method, PT_ODE_DP5);
    assert_true(pt_mech_doc_has_sim(doc, "t_end_s"));
    assert_false(pt_mech_doc_has_sim(doc, "dt_out_s"));
    assert_true(pt_mech_doc_has_sim(doc, "method"));
    assert_false(pt_mech_doc_has_sim(doc, "no_such_key"));
    /* phi and w of the bodies, then the clutch's mode */
    static const char *const expect[] = {"J1.phi", "J1.w", "J2.phi", "J2.w", "c.mode"};
    assert_int_equal(pt_mech_doc_output_count(doc), 5);
    for (int i = 0; i < 5; i++) {
        assert_string_equal(pt_mech_doc_output_name(doc, i), expect[i]);
        pt_mech_output o2;
        assert_int_equal(pt_mech_net_output(pt_mech_doc_net(doc), expect[i], &o2, NULL), PT_OK);
        assert_int_equal(pt_mech_doc_outputs(doc)[i].element, o2.element);
        assert_int_equal(pt_mech_doc_outputs(doc)[i].quantity, o2.quantity);
    }
    assert_null(pt_mech_doc_output_name(doc, 5));
    assert_string_equal(pt_mech_doc_element_name(doc, 0), "src");
    assert_string_equal(pt_mech_doc_element_name(doc, 3), "J2");
    assert_null(pt_mech_doc_element_name(doc, 4));
    pt_mech_doc_destroy(doc);
    pt_mech_doc_destroy(NULL);
}

static void test_given_outputs_and_name_default(void **state)
{
    (void)state;
    char text[2048];
    /* no name: the file name; no simulation: t_end 1 s, dt_out 1/500 */
    const char *body = strstr(model_yaml, "signals:");
    snprintf(text, sizeof text, "%soutputs: [c.w_rel, J2.w, c.tau]\n", body);
    pt_mech_doc *doc = NULL;
    assert_int_equal(pt_io_mech_parse(text, strlen(text), "dir/file.yaml", NULL, &doc, NULL), PT_OK);
    assert_string_equal(pt_mech_doc_name(doc), "file.yaml");
    assert_true(pt_mech_doc_sim_opts(doc).t_end_s == 1.0);
    assert_true(pt_mech_doc_sim_opts(doc).dt_out_s == 1.0 / 500.0);
    assert_int_equal(pt_mech_doc_output_count(doc), 3);
    assert_string_equal(pt_mech_doc_output_name(doc, 0), "c.w_rel");
    assert_int_equal(pt_mech_doc_outputs(doc)[0].quantity, PT_MECH_Q_W_REL);
    assert_int_equal(pt_mech_doc_outputs(doc)[2].quantity, PT_MECH_Q_TAU);
    pt_mech_doc_destroy(doc);
}

static void test_table_file_relative_to_base(void **state)
{
    (void)state;
    char dir[] = "/tmp/pt_mech_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[64];
    snprintf(path, sizeof path, "%s/t.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("time_s,value\n0,1\n1,2\n", f);
    fclose(f);
    char text[2048];
    const char *from = "  s: {type: step, height: 2, start_s: 0.5}";
    const char *at = strstr(model_yaml, from);
    assert_non_null(at);
    snprintf(text, sizeof text, "%.*s  s: {type: table, file: t.csv}%s", (int)(at - model_yaml), model_yaml,
             at + strlen(from));
    pt_mech_doc *doc = parse_ok(text, dir);
    pt_mech_doc_destroy(doc);
    /* the same file from elsewhere is not found: the error points at the file key */
    pt_diag diag;
    assert_int_equal(parse_bad(text, &diag), PT_ERR_IO);
    assert_string_equal(diag.file, "m.yaml");
    assert_int_equal(diag.line, 4);
    assert_int_equal(diag.column, 26);
    assert_string_equal(diag.field, "signals.s.file");
    remove(path);
    rmdir(dir);
}

/* the reader's own checks and the core's, each at its node */
/* base with from replaced by to must fail with status at line:column, field */
static void check_error_case(const char *base, const char *from, const char *to, pt_status status, int line_no, int column,
                             const char *field)
{
    char text[2048];
    const char *at = strstr(base, from);
    assert_non_null(at);
    snprintf(text, sizeof text, "%.*s%s%s", (int)(at - base), base, to, at + strlen(from));
    pt_diag diag;
    pt_status st = parse_bad(text, &diag);
    char line[512];
    pt_io_format_diag(&diag, line, sizeof line);
    print_message("%s\n", line);
    assert_int_equal(st, status);
    assert_string_equal(diag.file, "m.yaml");
    assert_int_equal(diag.line, line_no);
    assert_int_equal(diag.column, column);
    assert_string_equal(diag.field, field);
    assert_null(strchr(line, '\n'));
}

static void test_error_places(void **state)
{
    (void)state;
    static const struct {
        const char *from, *to; /* replace in model_yaml */
        pt_status status;
        int line, column;
        const char *field;
    } cases[] = {
        {"inertia_kgm2: 2", "inertia_kgm2: -2", PT_ERR_OUT_OF_RANGE, 11, 37, "elements.J2.inertia_kgm2"},
        {"mu: 0.3", "mu: -0.3", PT_ERR_OUT_OF_RANGE, 10, 25, "elements.c.mu"},
        {"mu: 0.3", "mu_table: [[0, 0.3], [1, -0.3]]", PT_ERR_OUT_OF_RANGE, 10, 46, "elements.c.mu_table[1]"},
        {"fn_max_n: 10", "fn_max_n: -10", PT_ERR_OUT_OF_RANGE, 10, 40, "elements.c.fn_max_n"},
        {"duration_s: 0.2", "duration_s: 0", PT_ERR_OUT_OF_RANGE, 5, 42, "signals.r.duration_s"},
        {"type: inertia, inertia_kgm2: 1", "type: inertia, inertia: 1", PT_ERR_UNKNOWN_KEY, 9, 23, "elements.J1.inertia"},
        {"[c.flange_b, J2.flange_a]", "[c.flange_b, c.flange_b]", PT_ERR_INVALID_ARG, 15, 5, "connections[2]"},
        {"{J1.w: 3}", "{J1.phi_rel: 3}", PT_ERR_INVALID_ARG, 16, 11, "initial.J1.phi_rel"},
        {"terms: [s, r]", "terms: [s, q]", PT_ERR_UNKNOWN_KEY, 6, 33, "signals.p.terms[1]"},
        {"name: pair", "nmae: pair", PT_ERR_UNKNOWN_KEY, 1, 1, "nmae"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        check_error_case(model_yaml, cases[i].from, cases[i].to, cases[i].status, cases[i].line, cases[i].column,
                         cases[i].field);
}

/* a torque converter element: its characteristic rows reach the core (the stall torque at the
 * first row: the pump at 100 rad/s absorbs (100 / 10)^2 = 100 N m), and its errors' places */
static const char conv_yaml[] = "simulation: {t_end_s: 0.001}\n"                                       /* 1 */
                                "elements:\n"                                                          /* 2 */
                                "  P: {type: inertia, inertia_kgm2: 1e12}\n"                           /* 3 */
                                "  tc: {type: torque_converter, characteristic: [[0, 10, 2], [0.9, 20, 1]]}\n" /* 4 */
                                "  T: {type: inertia, inertia_kgm2: 0.5}\n"                            /* 5 */
                                "connections: [[P.flange_b, tc.flange_a], [tc.flange_b, T.flange_a]]\n" /* 6 */
                                "initial: {P.w: 100}\n"                                               /* 7 */
                                "outputs: [tc.tau, T.a]\n";                                           /* 8 */

static int first_rows(void *u, double t, const double *v, int side)
{
    double *f = u;
    (void)t, (void)side;
    if (f[2] == 0.0) f[0] = v[0], f[1] = v[1], f[2] = 1.0;
    return 0;
}

static void test_torque_converter_element(void **state)
{
    (void)state;
    pt_mech_doc *doc = parse_ok(conv_yaml, NULL);
    pt_mech_model *m = NULL;
    assert_int_equal(pt_mech_model_create(pt_mech_doc_net(doc), &m, NULL), PT_OK);
    assert_int_equal(pt_mech_model_element_kind(m, 1), PT_MECH_TORQUE_CONVERTER);
    pt_mech_sim_opts o = pt_mech_doc_sim_opts(doc);
    double f[3] = {0, 0, 0};
    pt_mech_result r;
    assert_int_equal(pt_mech_simulate(m, &o, pt_mech_doc_outputs(doc), 2, first_rows, NULL, f, NULL, &r, NULL), PT_OK);
    assert_true(f[2] == 1.0);
    assert_rel(-f[0], 100.0, 1e-12);      /* T_p = (w_p / K(0))^2 */
    assert_rel(0.5 * f[1], 200.0, 1e-12); /* T_t = TR(0) T_p */
    pt_mech_model_destroy(m);
    pt_mech_doc_destroy(doc);
    static const struct {
        const char *from, *to;
        pt_status status;
        int line, column;
        const char *field;
    } cases[] = {
        {"[0.9, 20, 1]", "[0.9, 20]", PT_ERR_TYPE, 4, 61, "elements.tc.characteristic[1]"},
        {"[0.9, 20, 1]", "[0, 20, 1]", PT_ERR_NOT_MONOTONIC, 4, 61, "elements.tc.characteristic[1]"},
        {"[0.9, 20, 1]", "[0.9, -20, 1]", PT_ERR_OUT_OF_RANGE, 4, 61, "elements.tc.characteristic[1]"},
        {"characteristic: [[0, 10, 2], [0.9, 20, 1]]", "characteristic: [[0, 10, 2]]", PT_ERR_SIZE, 4, 48,
         "elements.tc.characteristic"},
        {"type: torque_converter, characteristic: [[0, 10, 2], [0.9, 20, 1]]", "type: torque_converter", PT_ERR_MISSING, 4,
         3, "elements.tc.characteristic"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        check_error_case(conv_yaml, cases[i].from, cases[i].to, cases[i].status, cases[i].line, cases[i].column,
                         cases[i].field);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_options_and_default_outputs),
        cmocka_unit_test(test_given_outputs_and_name_default),
        cmocka_unit_test(test_table_file_relative_to_base),
        cmocka_unit_test(test_error_places),
        cmocka_unit_test(test_torque_converter_element),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
