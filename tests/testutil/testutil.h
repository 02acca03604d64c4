/* testutil.h - helpers for the cmocka unit tests. */
#ifndef PT_TESTUTIL_H
#define PT_TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

/* Fails the test unless |a - b| <= tol (absolute). */
#define assert_near(a, b, tol) pt_assert_near((double)(a), (double)(b), (double)(tol), #a, #b, __FILE__, __LINE__)
/* Fails the test unless |a - b| <= rel * max(|a|, |b|). */
#define assert_rel(a, b, rel) pt_assert_rel((double)(a), (double)(b), (double)(rel), #a, #b, __FILE__, __LINE__)

void pt_assert_near(double a, double b, double tol, const char *ea, const char *eb, const char *file, int line);
void pt_assert_rel(double a, double b, double rel, const char *ea, const char *eb, const char *file, int line);

/* Path of a file in the source tree ("data/cycles/udds.csv"), in a static buffer. */
const char *pt_test_path(const char *relative);

#include "pt/pt_perf.h"
#include "pt/pt_vehicle.h"

/* The model of a def; fails the test unless pt_model_create succeeds. */
pt_model *pt_test_model(const pt_vehicle_def *def);
/* A shipped vehicle file (path relative to the source tree) loaded with --set style overrides
 * sets[n_sets] (may be NULL) and its model; fails the test on an error. pt_test_vehicle_free
 * releases both. */
typedef struct pt_test_vehicle {
    struct pt_vehicle_doc *doc;
    pt_model *model;
} pt_test_vehicle;
void pt_test_vehicle_load(const char *relative, const char *const *sets, int n_sets, pt_test_vehicle *out);
void pt_test_vehicle_free(pt_test_vehicle *v);

/* One performance run of m with o (a fresh simulator, no trace); fails the test on an error. */
pt_perf_result pt_test_perf_run(const pt_model *m, const pt_perf_opts *o);

#endif
