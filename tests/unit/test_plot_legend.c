/* Plot legends keep off the data (src/io/plot.c): the legend goes into the corner of the panel
 * with the least data under it, and when every corner has data (and the y range is automatic)
 * the y range grows at the top so the legend sits above all of it.
 *
 * Each case draws a figure with pt_plot_write and reads the SVG that PLplot wrote: a text is
 * placed by its transform's translation inside PLplot's group, which flips y (x to the right, y
 * up from the bottom of the page); the label's text is written as character references
 * (&#x..;). The page is 900 x 600 px. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pt/pt_io.h"
#include "pt/pt_plot.h"

#define PROBE "legend-probe"

static char dir[256];

/* the translation of the <text> element that holds the character at hit (its opening tag
 * before it has transform="matrix(a b c d tx ty)"); 0 when found */
static int text_translation(const char *data, const char *hit, double *x, double *y)
{
    const char *tag = hit;
    while (tag > data && strncmp(tag, "<text", 5) != 0) tag--;
    const char *m = strstr(tag, "matrix(");
    double a, b, c, d;
    return m && m < hit && sscanf(m, "matrix(%lf %lf %lf %lf %lf %lf", &a, &b, &c, &d, x, y) == 6 ? 0 : -1;
}

/* the translation of the text whose content is PROBE; 0 when found */
static int probe_position(const char *svg_path, double *x, double *y)
{
    char *data;
    size_t size;
    if (pt_io_read_file(svg_path, 1 << 26, &data, &size, NULL) != PT_OK) return -1;
    char ref[256] = "";
    for (const char *c = PROBE; *c; c++) snprintf(ref + strlen(ref), sizeof ref - strlen(ref), "&#x%x;", *c);
    const char *hit = strstr(data, ref);
    int rc = hit ? text_translation(data, hit, x, y) : -1;
    pt_free(data);
    return rc;
}

static void draw(const double *x, const double *y, int n, double *px, double *py)
{
    pt_plot_series s = {x, y, n, PROBE, PT_PLOT_POINTS, 0};
    pt_plot_spec spec = {0};
    spec.title = "legend placement";
    spec.x_label = "x";
    spec.y_label = "y";
    spec.series = &s;
    spec.n_series = 1;
    pt_diag diag;
    pt_diag_clear(&diag);
    assert_int_equal(pt_plot_write(dir, "legend", &spec, &diag), PT_OK);
    char path[300];
    snprintf(path, sizeof path, "%s/legend.svg", dir);
    assert_int_equal(probe_position(path, px, py), 0);

}

/* data only in the upper right: the legend moves to the left */
static void test_data_top_right(void **state)
{
    (void)state;
    double x[40], y[40];
    for (int i = 0; i < 39; i++) x[i] = 0.7 + 0.3 * i / 38.0, y[i] = 0.8 + 0.2 * (i % 5) / 4.0;
    x[39] = 0.0, y[39] = 0.0; /* sets the range; bottom left */
    double px, py;
    draw(x, y, 40, &px, &py);
    assert_true(px < 450.0); /* left half of the 900 px page */
}

/* data along the top edge: the legend goes to a bottom corner */
static void test_data_along_top(void **state)
{
    (void)state;
    double x[41], y[41];
    for (int i = 0; i < 40; i++) x[i] = i / 39.0, y[i] = 0.9 + 0.1 * (i % 3) / 2.0;
    x[40] = 0.5, y[40] = 0.0; /* the range, in the middle of the bottom edge */
    double px, py;
    draw(x, y, 41, &px, &py);
    assert_true(py < 300.0); /* lower half (y up from the bottom) */
}

/* the highest data point drawn: a point is a short polyline 3 px wide (stroke-width 3, the
 * only lines that wide) in the same y-up group as the texts */
static double top_point_y(const char *svg_path)
{
    char *data;
    size_t size;
    assert_int_equal(pt_io_read_file(svg_path, 1 << 26, &data, &size, NULL), PT_OK);
    double top = -1.0;
    for (const char *hit = strstr(data, "stroke-width=\"3.000000e+00\""); hit;
         hit = strstr(hit + 1, "stroke-width=\"3.000000e+00\"")) {
        const char *pts = strstr(hit, "points=\"");
        double x0, y0, x1, y1;
        if (pts && sscanf(pts, "points=\"%lf,%lf %lf,%lf", &x0, &y0, &x1, &y1) == 4 && y0 > top) top = y0;
    }
    pt_free(data);
    return top;
}

/* data in every corner: the range grows at the top and the legend sits above all the data */
static void test_data_everywhere(void **state)
{
    (void)state;
    double x[400], y[400];
    for (int i = 0; i < 400; i++) x[i] = (i % 20) / 19.0, y[i] = (i / 20) / 19.0;
    double px, py;
    draw(x, y, 400, &px, &py);
    char path[300];
    snprintf(path, sizeof path, "%s/legend.svg", dir);
    double top = top_point_y(path);
    assert_true(top > 0.0);
    /* the label's baseline at least half a line (8 px of its 16 px text) above the top row */
    assert_true(py > top + 8.0);
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/pt_legend_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char p[300];
    snprintf(p, sizeof p, "%s/legend.svg", dir);
    unlink(p);
    snprintf(p, sizeof p, "%s/legend.png", dir);
    unlink(p);
    rmdir(dir);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_data_top_right),
        cmocka_unit_test(test_data_along_top),
        cmocka_unit_test(test_data_everywhere),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
