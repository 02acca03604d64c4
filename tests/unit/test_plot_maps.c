/* Contour maps and point clouds (src/io/plot.c): the mask that keeps contours off the region
 * above a bound (full load) and below another (a motor's generating limit), the levels a title
 * reports, the rule that flags points off the map, and the drawing of a point cloud (each spot
 * once, as one short segment).
 *
 * The grid is z(x, y) = x + y on x = 0..4, y = 0..4 (unit steps), so every value is exact and
 * the expected masks follow by hand from the bounds given. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io_internal.h"
#include "pt/pt_io.h"
#include "pt/pt_plot.h"

static char dir[256];

enum { N = 5 };
static double gx[N] = {0, 1, 2, 3, 4}, gy[N] = {0, 1, 2, 3, 4}, gz[N * N];

static pt_table2d *grid(void)
{
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) gz[i * N + j] = gx[i] + gy[j];
    pt_table2d *t = NULL;
    assert_int_equal(pt_table2d_create(N, gx, N, gy, gz, PT_OOR_CLAMP, &t, NULL), PT_OK);
    return t;
}

/* upper bound y = 3 - 0.5 x (3, 2.5, 2, 1.5, 1 at the grid's x): grid points above it hold NaN,
 * those on or below keep their value */
static void test_mask_above_upper(void **state)
{
    (void)state;
    pt_table2d *t = grid();
    double ux[2] = {0.0, 4.0}, uy[2] = {3.0, 1.0};
    pt_plot_series upper = {ux, uy, 2, NULL, PT_PLOT_LINE, 0};
    pt_plot_spec spec = {0};
    spec.contour = t;
    spec.contour_upper = &upper;
    double z[N * N];
    int finite = pti_plot_contour_grid(&spec, z);
    int expected = 0;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
            double bound = 3.0 - 0.5 * gx[i];
            if (gy[j] > bound) {
                assert_true(isnan(z[i * N + j]));
            } else {
                assert_true(z[i * N + j] == gx[i] + gy[j]);
                expected++;
            }
        }
    assert_int_equal(finite, expected);
    assert_int_equal(expected, 4 + 3 + 3 + 2 + 2); /* y <= 3, 2.5, 2, 1.5, 1 */
    pt_table2d_destroy(t);
}

/* a lower bound y = 1 and an upper bound that covers only x = 1..3: below the lower one and in
 * the columns outside the upper one's x range nothing is left */
static void test_mask_lower_and_range(void **state)
{
    (void)state;
    pt_table2d *t = grid();
    double ux[2] = {1.0, 3.0}, uy[2] = {10.0, 10.0}, lx[2] = {0.0, 4.0}, ly[2] = {1.0, 1.0};
    pt_plot_series upper = {ux, uy, 2, NULL, PT_PLOT_LINE, 0}, lower = {lx, ly, 2, NULL, PT_PLOT_LINE, 0};
    pt_plot_spec spec = {0};
    spec.contour = t;
    spec.contour_upper = &upper;
    spec.contour_lower = &lower;
    double z[N * N];
    assert_int_equal(pti_plot_contour_grid(&spec, z), 3 * 4); /* x = 1, 2, 3; y = 1..4 */
    for (int j = 0; j < N; j++) {
        assert_true(isnan(z[0 * N + j]));
        assert_true(isnan(z[4 * N + j]));
    }
    for (int i = 1; i < 4; i++) assert_true(isnan(z[i * N + 0]));
    /* flagging uses the same rule: outside the grid, above or below a bound */
    assert_int_equal(pt_plot_outside_contour(&spec, 2.0, 2.0), 0);
    assert_int_equal(pt_plot_outside_contour(&spec, 2.0, 0.5), 1);  /* below the lower bound */
    assert_int_equal(pt_plot_outside_contour(&spec, 0.5, 2.0), 1);  /* left of the upper bound's range */
    assert_int_equal(pt_plot_outside_contour(&spec, 2.0, 4.5), 1);  /* above the grid */
    assert_int_equal(pt_plot_outside_contour(&spec, -1.0, 2.0), 1); /* left of the grid */
    pt_table2d_destroy(t);
}

/* the levels a title reports are those inside the masked grid's range: unmasked the values run
 * 0..8 (levels 1..7 of 1, 3, 5, 7, 9); with y <= 3 - 0.5 x they run 0..5 (the greatest at x = 4,
 * y = 1), levels 1..5 */
static void test_levels_drawn(void **state)
{
    (void)state;
    pt_table2d *t = grid();
    double ux[2] = {0.0, 4.0}, uy[2] = {3.0, 1.0};
    pt_plot_series upper = {ux, uy, 2, NULL, PT_PLOT_LINE, 0};
    static const double levels[5] = {1, 3, 5, 7, 9};
    pt_plot_spec spec = {0};
    spec.contour = t;
    spec.levels = levels;
    spec.n_levels = 5;
    double l0, l1, z0, z1;
    assert_int_equal(pt_plot_contour_levels_drawn(&spec, &l0, &l1, &z0, &z1), 4); /* 0..8 unmasked */
    assert_true(l0 == 1.0 && l1 == 7.0 && z0 == 0.0 && z1 == 8.0);
    spec.contour_upper = &upper;
    assert_int_equal(pt_plot_contour_levels_drawn(&spec, &l0, &l1, &z0, &z1), 3);
    assert_true(l0 == 1.0 && l1 == 5.0 && z0 == 0.0 && z1 == 5.0);
    pt_plot_spec none = {0};
    assert_int_equal(pt_plot_contour_levels_drawn(&none, &l0, &l1, NULL, NULL), 0);
    assert_true(isnan(l0) && isnan(l1));
    pt_table2d_destroy(t);
}

/* the count of polylines 3 px wide (the points) in the figure's SVG */
static int count_points(const char *name)
{
    char path[300];
    snprintf(path, sizeof path, "%s/%s.svg", dir, name);
    char *data;
    size_t size;
    assert_int_equal(pt_io_read_file(path, 1 << 26, &data, &size, NULL), PT_OK);
    int n = 0;
    for (const char *hit = strstr(data, "stroke-width=\"3.000000e+00\""); hit;
         hit = strstr(hit + 1, "stroke-width=\"3.000000e+00\""))
        n++;
    pt_free(data);
    return n;
}

/* 2000 points on 10 spots are drawn as 10 dots; 10 points far apart as 10. The spots sit at
 * x = k + 0.5 in a fixed window 0..10, inside a cell of the dedup grid (a spot straddling a
 * cell's edge would be drawn twice) */
static void test_points_once_per_spot(void **state)
{
    (void)state;
    static double x[2000], y[2000];
    for (int i = 0; i < 2000; i++) {
        int spot = i % 10;
        x[i] = spot + 0.5 + 1e-7 * (i / 10); /* within 2e-5 of the spot: the same pixel */
        y[i] = spot * spot;
    }
    pt_plot_series s = {x, y, 2000, "points", PT_PLOT_POINTS, 0};
    pt_plot_spec spec = {0};
    spec.title = "points";
    spec.x_min = 0.0;
    spec.x_max = 10.0;
    spec.series = &s;
    spec.n_series = 1;
    assert_int_equal(pt_plot_write(dir, "points", &spec, NULL), PT_OK);
    assert_int_equal(count_points("points"), 10);
    s.n = 10;
    assert_int_equal(pt_plot_write(dir, "points", &spec, NULL), PT_OK);
    assert_int_equal(count_points("points"), 10);
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/pt_maps_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char p[300];
    snprintf(p, sizeof p, "%s/points.svg", dir);
    unlink(p);
    snprintf(p, sizeof p, "%s/points.png", dir);
    unlink(p);
    rmdir(dir);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mask_above_upper),
        cmocka_unit_test(test_mask_lower_and_range),
        cmocka_unit_test(test_levels_drawn),
        cmocka_unit_test(test_points_once_per_spot),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
