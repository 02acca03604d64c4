/* Prepared maps of the lean drive-cycle loops (src/core/consumption: pti_lmap_build,
 * pti_lmap_eval): against pt_table2d_eval on axes that take each of the interval paths (one step
 * from a bucket, a walk from a bucket, bisection beyond 255 breakpoints), inside, on the
 * breakpoints and outside, under each out-of-range policy. The cell coefficients are the table's
 * interpolant without its divisions, so the values agree to rounding: 1e-12 of the map's scale
 * (the z values are O(1)); out-of-range counts must be equal. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>

#include "consumption/drive_internal.h"
#include "pt/pt_table.h"

static double f(double x, double y) { return 1.0 + 0.3 * sin(x) * cos(0.7 * y) + 0.01 * x * y; }

/* a deterministic sequence in [0, 1) (no libc rand: the same numbers everywhere) */
static double uniform(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

static void check_map(int nx, const double *x, int ny, const double *y, pt_oor_policy policy, int expect_nb_zero,
                      int expect_one)
{
    double *z = malloc((size_t)nx * (size_t)ny * sizeof *z);
    assert_non_null(z);
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ny; j++) z[(size_t)i * (size_t)ny + j] = f(x[i], y[j]);
    pt_table2d *t;
    assert_int_equal(pt_table2d_create(nx, x, ny, y, z, policy, &t, NULL), PT_OK);
    pti_lmap lm;
    assert_int_equal(pti_lmap_build(t, &lm), PT_OK);
    /* the axis paths this case is meant to exercise */
    assert_int_equal(lm.ax[0].nb == 0, expect_nb_zero);
    if (!expect_nb_zero) assert_int_equal(lm.ax[0].one, expect_one);
    unsigned long long seed = 12345;
    double span_x = x[nx - 1] - x[0], span_y = y[ny - 1] - y[0];
    long oor_lean = 0;
    pt_table_hint h;
    pt_table_hint_init(&h);
    for (int k = 0; k < 20000; k++) {
        double qx, qy;
        if (k < nx * ny) { /* every breakpoint pair exactly */
            qx = x[k / ny];
            qy = y[k % ny];
        } else { /* inside, and a tenth of the span beyond each side */
            qx = x[0] + span_x * (1.2 * uniform(&seed) - 0.1);
            qy = y[0] + span_y * (1.2 * uniform(&seed) - 0.1);
        }
        double want = pt_table2d_eval(t, qx, qy, &h);
        double got = pti_lmap_eval(&lm, qx, qy, &oor_lean);
        if (isnan(want)) {
            assert_true(isnan(got));
        } else if (fabs(got - want) > 1e-12) {
            print_error("(%.17g, %.17g): lean %.17g table %.17g\n", qx, qy, got, want);
            fail();
        }
    }
    assert_int_equal(oor_lean, h.out_of_range_count);
    assert_true(oor_lean > 0);
    pti_lmap_free(&lm);
    pt_table2d_destroy(t);
    free(z);
}

static void test_uniform_axes(void **state)
{
    (void)state;
    double x[12], y[9];
    for (int i = 0; i < 12; i++) x[i] = 100.0 * i;
    for (int j = 0; j < 9; j++) y[j] = -20.0 + 15.0 * j;
    check_map(12, x, 9, y, PT_OOR_CLAMP, 0, 1);
    check_map(12, x, 9, y, PT_OOR_EXTRAPOLATE, 0, 1);
    check_map(12, x, 9, y, PT_OOR_ERROR, 0, 1);
}

static void test_clustered_axis_walks(void **state)
{
    (void)state;
    /* 40 breakpoints within the first 1e-4 of the span: no bucket count up to 1024 gives every
     * bucket at most one breakpoint, so queries walk on from the bucket's interval */
    double x[48], y[5] = {0.0, 1.0, 2.0, 4.0, 8.0};
    for (int i = 0; i < 40; i++) x[i] = 2.5e-6 * i;
    for (int i = 40; i < 48; i++) x[i] = 1.0 + (i - 40);
    check_map(48, x, 5, y, PT_OOR_CLAMP, 0, 0);
}

static void test_long_axis_bisects(void **state)
{
    (void)state;
    /* more than 255 breakpoints: no bucket index, bisection */
    enum { N = 300 };
    double x[N], y[4] = {0.0, 0.5, 1.5, 3.0};
    for (int i = 0; i < N; i++) x[i] = 0.01 * i + 1e-4 * (i % 7);
    check_map(N, x, 4, y, PT_OOR_CLAMP, 1, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_uniform_axes),
        cmocka_unit_test(test_clustered_axis_walks),
        cmocka_unit_test(test_long_axis_bisects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
