/* plot.c - line, scatter and contour figures through PLplot.
 *
 * Theme: white background, dark grey axes, a colour-blind-safe palette (Okabe-Ito), one figure
 * size (900 x 600 px). PLplot's default is red on black, so the palette is set before every
 * plinit. Each figure is drawn twice, once for the svg device and once for pngcairo.
 *
 * PLplot never opens a file here: it draws into memory (open_memstream handed over with
 * plsfile; PLplot closes it in plend1, which hands the bytes back), and the bytes go through an
 * output set (outset.c) like every other output, checked, fsync'ed and renamed with the rest of
 * the command's files. PLplot's fatal errors call plexit, which prints "*** PLPLOT ERROR,
 * IMMEDIATE EXIT ***" and exits the process unless the handler installed with plsexit does not
 * return: ours jumps back to the figure being drawn (longjmp), which reports PT_ERR_IO with
 * PLplot's message. Errors that make PLplot skip one operation (plabort) are caught with plsabort
 * and fail the figure too: a figure with a missing part is not written. PLplot's stream state is
 * global, so figures are drawn from one thread only.
 */
#define _POSIX_C_SOURCE 200809L
#include "pt/pt_plot.h"
#include "pt/pt_alloc.h"
#include "pt/pt_io.h"

#include "io_internal.h"

#include <math.h>
#include <plplot.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const int palette[][3] = {
    {255, 255, 255}, /* 0 background */
    {40, 40, 40},    /* 1 axes and text */
    {0, 114, 178},   /* 2 blue */
    {213, 94, 0},    /* 3 vermillion */
    {0, 158, 115},   /* 4 green */
    {230, 159, 0},   /* 5 orange */
    {204, 121, 167}, /* 6 purple */
    {86, 180, 233},  /* 7 sky blue */
    {240, 228, 66},  /* 8 yellow */
    {120, 120, 120}, /* 9 grey */
    {200, 200, 200}, /* 10 light grey (grid) */
};
#define N_COLOURS ((int)(sizeof palette / sizeof palette[0]))
#define FIRST_SERIES_COLOUR 2
#define N_SERIES_COLOURS 7

static void range_of(const pt_plot_spec *s, int right, double *lo, double *hi, int axis_x)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int k = 0; k < s->n_series; k++) {
        const pt_plot_series *p = &s->series[k];
        if (!axis_x && p->right_axis != right) continue;
        const double *v = axis_x ? p->x : p->y;
        for (int i = 0; i < p->n; i++) {
            if (!isfinite(v[i])) continue;
            if (v[i] < *lo) *lo = v[i];
            if (v[i] > *hi) *hi = v[i];
        }
    }
    if (axis_x && s->contour) {
        if (s->contour->x[0] < *lo) *lo = s->contour->x[0];
        if (s->contour->x[s->contour->nx - 1] > *hi) *hi = s->contour->x[s->contour->nx - 1];
    }
    if (!axis_x && !right && s->contour) {
        if (s->contour->y[0] < *lo) *lo = s->contour->y[0];
        if (s->contour->y[s->contour->ny - 1] > *hi) *hi = s->contour->y[s->contour->ny - 1];
    }
    if (!isfinite(*lo)) {
        *lo = 0.0;
        *hi = 1.0;
    }
    if (*hi - *lo < 1e-12 * (fabs(*hi) + 1.0)) {
        *lo -= 0.5;
        *hi += 0.5;
    }
    if (!axis_x) {
        double pad = 0.05 * (*hi - *lo);
        *lo -= pad;
        *hi += pad;
    }
}

/* PLplot's built-in line pattern of a style (pllsty: 1 continuous, 2 short dashes, 3 long
 * dashes, 5 long-short dashes), the same in the figure and its legend */
static int line_pattern(pt_plot_style style)
{
    return style == PT_PLOT_DASHED ? 2 : style == PT_PLOT_LONG_DASHED ? 3 : style == PT_PLOT_DASH_DOT ? 5 : 1;
}

/* the palette index of series k */
static int series_colour(const pt_plot_spec *s, int k)
{
    int c = s->series_colours ? s->series_colours[k] : 0;
    if (c == N_SERIES_COLOURS + 1) return 9; /* grey */
    if (c == N_SERIES_COLOURS + 2) return 1; /* dark grey */
    return FIRST_SERIES_COLOUR + (c >= 1 && c <= N_SERIES_COLOURS ? c - 1 : k % N_SERIES_COLOURS);
}

/* Points as small dots (a segment 2 px long and 3 px wide, the smallest element an SVG can
 * hold: a square in the SVG, rounded by the PNG's line caps) or open crosses (marks), each drawn once per cell of a grid over the window about the
 * size of the glyph (dots 200 x 200 cells, 3.8 x 2.4 px; crosses 120 x 120, 6.4 x 3.9 px in
 * the 900 x 600 figure): a long run puts thousands of points on a few spots, every one drawn is
 * an element of the SVG, and a point inside a glyph already drawn adds nothing to the figure.
 * Returns -1 when the grid cannot be allocated. */
static int draw_marks(const pt_plot_series *p)
{
    int cross = p->style == PT_PLOT_MARKS, cells = cross ? 120 : 200;
    unsigned char *seen = pt_calloc((size_t)cells * (size_t)cells, 1);
    if (!seen) return -1;
    PLFLT wx0, wx1, wy0, wy1;
    plgvpw(&wx0, &wx1, &wy0, &wy1);
    double rx = 0.0045 * (wx1 - wx0), ry = 0.0070 * (wy1 - wy0); /* about 3.4 px each way */
    plwidth(cross ? 1.5 : 3.0);
    for (int i = 0; i < p->n; i++) {
        double x = p->x[i], y = p->y[i];
        if (!isfinite(x) || !isfinite(y)) continue;
        double u = (x - wx0) / (wx1 - wx0), w = (y - wy0) / (wy1 - wy0);
        if (u < 0.0 || u > 1.0 || w < 0.0 || w > 1.0) continue;
        int cu = (int)(u * (cells - 1)), cw = (int)(w * (cells - 1));
        if (seen[cu * cells + cw]) continue;
        seen[cu * cells + cw] = 1;
        if (cross) {
            PLFLT cx[5] = {x - rx, x + rx, x, x - rx, x + rx}, cy[5] = {y - ry, y + ry, y, y + ry, y - ry};
            plline(5, cx, cy);
        } else {
            PLFLT dx[2] = {x - 0.3 * rx, x + 0.3 * rx}, dy[2] = {y, y};
            plline(2, dx, dy);
        }
    }
    plwidth(1.0);
    pt_free(seen);
    return 0;
}

/* Returns 0, or -1 when its scratch cannot be allocated (the series is not drawn). */
static int draw_series(const pt_plot_series *p, int colour)
{
    if (p->n <= 0) return 0;
    plcol0(colour);
    if (p->style == PT_PLOT_POINTS || p->style == PT_PLOT_MARKS) return draw_marks(p);
    if (p->style == PT_PLOT_BARS) {
        double top = 0.0;
        for (int i = 0; i < p->n; i++) top = fmax(top, fabs(p->y[i]));
        for (int i = 0; i < p->n; i++) {
            PLFLT bx[4] = {p->x[i] - 0.35, p->x[i] - 0.35, p->x[i] + 0.35, p->x[i] + 0.35};
            PLFLT by[4] = {0.0, p->y[i], p->y[i], 0.0};
            plcol0(FIRST_SERIES_COLOUR + i % N_SERIES_COLOURS);
            plfill(4, bx, by);
            plcol0(1);
            plline(4, bx, by);
            char text[32];
            /* a sum that cancels (net kinetic energy over a cycle) leaves round-off: shown as 0 */
            snprintf(text, sizeof text, "%.3g", fabs(p->y[i]) < 1e-9 * top ? 0.0 : p->y[i]);
            plschr(0.0, 0.7);
            PLFLT wx0, wx1, wy0, wy1;
            plgvpw(&wx0, &wx1, &wy0, &wy1);
            double lift = 0.012 * (wy1 - wy0);
            plptex(p->x[i], p->y[i] >= 0.0 ? p->y[i] + lift : p->y[i] - 3.0 * lift, 1.0, 0.0, 0.5, text);
            plschr(0.0, 0.9);
        }
        return 0;
    }
    PLFLT *x = pt_malloc((size_t)p->n * 2 * sizeof *x), *y = pt_malloc((size_t)p->n * 2 * sizeof *y);
    if (!x || !y) {
        pt_free(x);
        pt_free(y);
        return -1;
    }
    int m = 0;
    for (int i = 0; i < p->n; i++) {
        if (p->style == PT_PLOT_STEP && i > 0) {
            x[m] = p->x[i];
            y[m++] = p->y[i - 1];
        }
        x[m] = p->x[i];
        y[m++] = p->y[i];
    }
    pllsty(line_pattern(p->style));
    plwidth(p->style == PT_PLOT_LINE || p->style == PT_PLOT_STEP ? 2.0 : 1.5);
    plline(m, x, y);
    pllsty(1);
    plwidth(1.0);
    pt_free(x);
    pt_free(y);
    return 0;
}

/* y of the curve at x (linear between its points); NaN outside its x range */
static double curve_at(const pt_plot_series *c, double x)
{
    if (c->n < 1 || !(x >= c->x[0] - 1e-9 * fabs(c->x[0])) || !(x <= c->x[c->n - 1] + 1e-9 * fabs(c->x[c->n - 1])))
        return NAN;
    if (c->n == 1) return c->y[0];
    int k = 0;
    while (k < c->n - 2 && x > c->x[k + 1]) k++;
    double dx = c->x[k + 1] - c->x[k];
    double f = dx > 0.0 ? (x - c->x[k]) / dx : 0.0;
    if (f < 0.0) f = 0.0;
    if (f > 1.0) f = 1.0;
    return c->y[k] + f * (c->y[k + 1] - c->y[k]);
}

/* 1 when y at x is above the upper bound or below the lower one (a NaN bound, outside the
 * curve's x range, masks too) */
static int masked_at(const pt_plot_spec *s, double x, double y)
{
    double hi = s->contour_upper ? curve_at(s->contour_upper, x) : (double)INFINITY;
    double lo = s->contour_lower ? curve_at(s->contour_lower, x) : -(double)INFINITY;
    return !(y <= hi) || !(y >= lo);
}

int pti_plot_contour_grid(const pt_plot_spec *s, double *z)
{
    const pt_table2d *t = s->contour;
    int finite = 0;
    for (int i = 0; i < t->nx; i++)
        for (int j = 0; j < t->ny; j++) {
            double v = masked_at(s, t->x[i], t->y[j]) ? (double)NAN : t->z[i * t->ny + j];
            z[i * t->ny + j] = v;
            finite += isfinite(v) != 0;
        }
    return finite;
}

int pt_plot_outside_contour(const pt_plot_spec *spec, double x, double y)
{
    if (!spec || !spec->contour) return 0;
    const pt_table2d *t = spec->contour;
    if (!(x >= t->x[0] && x <= t->x[t->nx - 1] && y >= t->y[0] && y <= t->y[t->ny - 1])) return 1;
    /* a point on a bound (full load) is inside: the bound and the point come from the same
     * curve through different unit conversions, so allow their round-off (1e-9 relative) */
    double hi = spec->contour_upper ? curve_at(spec->contour_upper, x) : (double)INFINITY;
    double lo = spec->contour_lower ? curve_at(spec->contour_lower, x) : -(double)INFINITY;
    return !(y <= hi + 1e-9 * fabs(hi)) || !(y >= lo - 1e-9 * fabs(lo));
}

/* the least and greatest finite value of the masked grid (NaN when none) */
static void masked_range(const pt_plot_spec *s, const double *z, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int i = 0; i < s->contour->nx * s->contour->ny; i++)
        if (isfinite(z[i])) {
            if (z[i] < *lo) *lo = z[i];
            if (z[i] > *hi) *hi = z[i];
        }
    if (*lo > *hi) *lo = *hi = NAN;
}

/* contour level k of nl: the spec's own, or evenly spaced inside the grid's range */
static double contour_level(const pt_plot_spec *s, int k, int nl, double lo, double hi)
{
    return s->levels ? s->levels[k] : lo + (hi - lo) * (k + 0.5) / nl;
}

int pt_plot_contour_levels_drawn(const pt_plot_spec *spec, double *level_lo, double *level_hi, double *z_lo,
                                 double *z_hi)
{
    double l = NAN, h = NAN, zlo = NAN, zhi = NAN;
    int count = 0;
    if (spec && spec->contour) {
        const pt_table2d *t = spec->contour;
        double *z = pt_malloc((size_t)t->nx * (size_t)t->ny * sizeof *z);
        if (z) {
            pti_plot_contour_grid(spec, z);
            masked_range(spec, z, &zlo, &zhi);
            int nl = spec->n_levels > 1 ? spec->n_levels : 12;
            for (int k = 0; isfinite(zlo) && k < nl; k++) {
                double v = contour_level(spec, k, nl, zlo, zhi);
                if (v < zlo || v > zhi) continue;
                if (!count || v < l) l = v;
                if (!count || v > h) h = v;
                count++;
            }
            pt_free(z);
        }
    }
    if (level_lo) *level_lo = l;
    if (level_hi) *level_hi = h;
    if (z_lo) *z_lo = zlo;
    if (z_hi) *z_hi = zhi;
    return count;
}

/* Returns 0, or -1 when its scratch cannot be allocated (the contours are not drawn). */
static int draw_contour(const pt_plot_spec *s)
{
    const pt_table2d *t = s->contour;
    int nx = t->nx, ny = t->ny;
    PLFLT **z;
    plAlloc2dGrid(&z, nx, ny);
    PLcGrid cg;
    cg.nx = nx;
    cg.ny = ny;
    cg.nz = 0;
    cg.zg = NULL;
    cg.xg = pt_malloc((size_t)nx * sizeof(PLFLT));
    cg.yg = pt_malloc((size_t)ny * sizeof(PLFLT));
    int nl = s->n_levels > 1 ? s->n_levels : 12;
    PLFLT *lev = pt_malloc((size_t)nl * sizeof *lev);
    double *masked = pt_malloc((size_t)nx * (size_t)ny * sizeof *masked);
    int rc = -1;
    if (!cg.xg || !cg.yg || !lev || !masked) goto done;
    for (int i = 0; i < nx; i++) cg.xg[i] = t->x[i];
    for (int j = 0; j < ny; j++) cg.yg[j] = t->y[j];
    pti_plot_contour_grid(s, masked);
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ny; j++) z[i][j] = masked[i * ny + j];
    double lo, hi;
    masked_range(s, masked, &lo, &hi);
    for (int k = 0; k < nl; k++) lev[k] = contour_level(s, k, nl, lo, hi);
    plcol0(9);
    pllsty(1);
    plwidth(1.0);
    /* labelled contours: a reader must be able to tell the levels apart */
    pl_setcontlabelformat(4, 3);
    pl_setcontlabelparam(0.006, 0.45, 0.35, 1);
    plcont((PLFLT_MATRIX)z, nx, ny, 1, nx, 1, ny, lev, nl, pltr1, &cg);
    pl_setcontlabelparam(0.006, 0.45, 0.35, 0);
    rc = 0;
done:
    pt_free(masked);
    pt_free(cg.xg);
    pt_free(cg.yg);
    pt_free(lev);
    plFree2dGrid(z, nx, ny);
    return rc;
}

/* Draws one panel of the figure in the viewport rows vy0..vy1: its axes (x numbers and the x
 * label when x_numbers, the title when title), series and legend; returns -1 when some part
 * could not be drawn for lack of memory. */
/* The legend's box as fractions of the panel's viewport, estimated from PLplot's character
 * height and the legend's own layout (text scale 0.8, line spacing 1.5, a sample line 0.1 of
 * the width, offsets 0.02): enough to keep data out from under it. */
static void legend_extent(const pt_plot_spec *s, double vx0, double vx1, double vy0, double vy1, double *wf,
                          double *hf)
{
    PLFLT def_mm, ht_mm, px0, px1, py0, py1;
    plgchr(&def_mm, &ht_mm);
    plgspa(&px0, &px1, &py0, &py1);
    double vw_mm = (vx1 - vx0) * (px1 - px0), vh_mm = (vy1 - vy0) * (py1 - py0);
    int m = 0;
    size_t longest = 0;
    for (int k = 0; k < s->n_series; k++)
        if (s->series[k].label) {
            m++;
            size_t len = strlen(s->series[k].label);
            if (len > longest) longest = len;
        }
    double ch = 0.8 * ht_mm;
    *hf = vh_mm > 0.0 ? ((1.5 * m + 0.6) * ch) / vh_mm + 0.03 : 1.0;
    *wf = vw_mm > 0.0 ? 0.1 + (2.2 + 0.62 * (double)longest) * ch / vw_mm + 0.03 : 1.0;
}

/* data of the series on one axis (window x0..x1, y0..y1) inside each corner box of the viewport
 * (wf x hf): points and the midpoints of segments, so a line crossing a corner counts */
static void corner_counts(const pt_plot_spec *s, int right, double x0, double x1, double y0, double y1, double wf,
                          double hf, long count[4])
{
    for (int k = 0; k < s->n_series; k++) {
        const pt_plot_series *p = &s->series[k];
        if (p->right_axis != right) continue;
        for (int i = 0; i < p->n; i++)
            for (int h = 0; h < (i + 1 < p->n && p->style != PT_PLOT_POINTS && p->style != PT_PLOT_MARKS ? 4 : 1); h++) {
                double f = 0.25 * h;
                double x = h ? p->x[i] + f * (p->x[i + 1] - p->x[i]) : p->x[i];
                double y = h ? p->y[i] + f * (p->y[i + 1] - p->y[i]) : p->y[i];
                if (!isfinite(x) || !isfinite(y)) continue;
                double u = (x - x0) / (x1 - x0), w = (y - y0) / (y1 - y0);
                int top = w > 1.0 - hf, bottom = w < hf, rgt = u > 1.0 - wf, lft = u < wf;
                count[0] += top && rgt;
                count[1] += top && lft;
                count[2] += bottom && rgt;
                count[3] += bottom && lft;
            }
    }
}

static int draw_panel(const pt_plot_spec *s, double vy0, double vy1, int x_numbers, int title)
{
    int rc = 0;
    int has_right = 0;
    for (int k = 0; k < s->n_series; k++) has_right |= s->series[k].right_axis;
    double vx0 = 0.10, vx1 = (has_right ? 0.88 : 0.95) - (s->legend_outside ? 0.24 : 0.0);
    plvpor(vx0, vx1, vy0, vy1);
    double x0, x1, y0, y1, r0 = 0.0, r1 = 1.0;
    range_of(s, 0, &x0, &x1, 1);
    range_of(s, 0, &y0, &y1, 0);
    if (has_right) range_of(s, 1, &r0, &r1, 0);
    if (s->x_min != 0.0 || s->x_max != 0.0) {
        x0 = s->x_min;
        x1 = s->x_max;
    }
    int fixed_y = s->y_min != 0.0 || s->y_max != 0.0;
    if (fixed_y) {
        y0 = s->y_min;
        y1 = s->y_max;
    }
    /* the legend goes into the corner with the least data under it; when every corner has some
     * (and the y range is automatic), the y ranges grow at the top by the legend's height so that
     * the top corners are free */
    int n_labels = 0;
    for (int k = 0; k < s->n_series; k++) n_labels += s->series[k].label != NULL;
    PLINT legend_pos = PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE;
    if (n_labels > 0 && s->legend_outside) {
        legend_pos = PL_POSITION_RIGHT | PL_POSITION_OUTSIDE;
    } else if (n_labels > 0) {
        double wf, hf;
        legend_extent(s, vx0, vx1, vy0, vy1, &wf, &hf);
        long count[4] = {0, 0, 0, 0};
        corner_counts(s, 0, x0, x1, y0, y1, wf, hf, count);
        if (has_right) corner_counts(s, 1, x0, x1, r0, r1, wf, hf, count);
        static const PLINT corner[4] = {PL_POSITION_TOP | PL_POSITION_RIGHT, PL_POSITION_TOP | PL_POSITION_LEFT,
                                        PL_POSITION_BOTTOM | PL_POSITION_RIGHT, PL_POSITION_BOTTOM | PL_POSITION_LEFT};
        int best = 0;
        for (int c = 1; c < 4; c++)
            if (count[c] < count[best]) best = c;
        if (count[best] > 0 && !fixed_y && hf < 0.5) {
            y1 = y0 + (y1 - y0) / (1.0 - hf);
            r1 = r0 + (r1 - r0) / (1.0 - hf);
            best = 0;
        }
        legend_pos = corner[best] | PL_POSITION_INSIDE;
    }
    plwind(x0, x1, y0, y1);
    plcol0(10);
    plbox("g", s->x_tick > 0.0 ? s->x_tick : 0.0, 0, "g", 0.0, 0);
    plcol0(1);
    plbox(s->x_categories ? "bc" : x_numbers ? "bcnst" : "bcst", s->x_tick > 0.0 ? s->x_tick : 0.0, 0,
          has_right ? "bnstv" : "bcnstv", 0.0, 0);
    for (int k = 0; s->x_categories && k < s->n_categories; k++) {
        double pos = (k + 1 - x0) / (x1 - x0);
        if (pos < 0.0 || pos > 1.0 || !s->x_categories[k]) continue;
        plmtex("b", k % 2 ? 2.6 : 1.2, pos, 0.5, s->x_categories[k]); /* two rows so long labels fit */
    }
    pllab(s->x_label && x_numbers ? s->x_label : "", s->y_label ? s->y_label : "", s->title && title ? s->title : "");
    if (s->contour) rc |= draw_contour(s);
    int n_legend = 0;
    int colours[64];
    for (int k = 0; k < s->n_series && k < 64; k++) {
        colours[k] = series_colour(s, k);
        if (!s->series[k].right_axis) rc |= draw_series(&s->series[k], colours[k]);
        if (s->series[k].label) n_legend++;
    }
    if (has_right) {
        plwind(x0, x1, r0, r1);
        plcol0(1);
        plbox("", 0.0, 0, "cmstv", 0.0, 0);
        plmtex("r", 3.5, 0.5, 0.5, s->y2_label ? s->y2_label : "");
        for (int k = 0; k < s->n_series && k < 64; k++)
            if (s->series[k].right_axis) rc |= draw_series(&s->series[k], colours[k]);
    }
    if (n_legend > 0 && n_legend <= 32) {
        PLINT opt[32], tcol[32], lcol[32], lsty[32], scol[32], snum[32];
        PLFLT lw[32], sscale[32];
        const char *text[32], *sym[32];
        int m = 0;
        for (int k = 0; k < s->n_series && k < 64 && m < 32; k++) {
            if (!s->series[k].label) continue;
            int pts = s->series[k].style == PT_PLOT_POINTS || s->series[k].style == PT_PLOT_MARKS;
            opt[m] = pts ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
            tcol[m] = 1;
            lcol[m] = scol[m] = colours[k];
            lsty[m] = line_pattern(s->series[k].style);
            lw[m] = 2.0;
            snum[m] = 1;
            sscale[m] = s->series[k].style == PT_PLOT_MARKS ? 0.9 : 0.6;
            sym[m] = s->series[k].style == PT_PLOT_MARKS ? "x" : "#(728)";
            text[m] = s->series[k].label;
            m++;
        }
        PLFLT lw_out, lh_out;
        plscol0a(0, 255, 255, 255, 0.85);
        pllegend(&lw_out, &lh_out, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, legend_pos,
                 s->legend_outside && has_right ? 0.12 : 0.02, s->legend_outside ? 0.0 : 0.02,
                 s->legend_outside ? 0.05 : 0.1, 0, 1, 1, 0, 0, m, opt, 1.0, 0.8, 1.5, s->legend_outside ? 0.0 : 1.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty, lw, scol,
                 sscale, snum, sym);
    }
    return rc;
}

/* Draws the figure on the initialised stream: one panel, or n_panels stacked ones sharing the x
 * axis (the x range of all the series, numbers and label under the lowest panel, the title
 * above the highest); returns -1 when some part could not be drawn for lack of memory. */
static int draw(const pt_plot_spec *s)
{
    plfontld(1);
    plschr(0.0, 0.9);
    pladv(0);
    if (s->n_panels <= 1 || !s->series_panel) return draw_panel(s, 0.12, 0.90, 1, 1);
    pt_plot_series *sub = pt_malloc((size_t)s->n_series * sizeof *sub);
    int *sub_colours = pt_malloc((size_t)s->n_series * sizeof *sub_colours);
    if (!sub || !sub_colours) {
        pt_free(sub);
        pt_free(sub_colours);
        return -1;
    }
    double x0, x1;
    range_of(s, 0, &x0, &x1, 1);
    int rc = 0;
    const double top = 0.92, bottom = 0.10, gap = 0.02;
    double h = (top - bottom - gap * (s->n_panels - 1)) / s->n_panels;
    for (int p = 0; p < s->n_panels; p++) {
        pt_plot_spec one = *s;
        one.series = sub;
        one.series_colours = s->series_colours ? sub_colours : NULL;
        one.n_series = 0;
        for (int k = 0; k < s->n_series; k++)
            if (s->series_panel[k] == p) {
                if (s->series_colours) sub_colours[one.n_series] = s->series_colours[k];
                sub[one.n_series++] = s->series[k];
            }
        if (!one.n_series) continue;
        one.x_min = s->x_min != 0.0 || s->x_max != 0.0 ? s->x_min : x0;
        one.x_max = s->x_min != 0.0 || s->x_max != 0.0 ? s->x_max : x1;
        one.y_label = s->panel_labels ? s->panel_labels[p] : NULL;
        double vy1 = top - p * (h + gap);
        plschr(0.0, s->n_panels > 3 ? 0.7 : 0.8);
        rc |= draw_panel(&one, vy1 - h, vy1, p == s->n_panels - 1, p == 0);
    }
    pt_free(sub);
    pt_free(sub_colours);
    return rc;
}

/* the error handlers: PLplot is single-threaded, so is this state */
static jmp_buf plot_jump;
static int plot_jump_set;
static char plot_error[PT_DIAG_TEXT_MAX];

static int on_plexit(PLCHAR_VECTOR message)
{
    snprintf(plot_error, sizeof plot_error, "%s", message && *message ? message : "fatal error");
    if (plot_jump_set) longjmp(plot_jump, 1);
    return 1; /* outside a figure: PLplot's own exit */
}

static void on_plabort(PLCHAR_VECTOR message)
{
    if (!plot_error[0]) snprintf(plot_error, sizeof plot_error, "%s", message && *message ? message : "error");
}

pt_status pti_plot_render(const pt_plot_spec *spec, const char *device, const char *file, char **data, size_t *size,
                         pt_diag *diag)
{
    *data = NULL;
    *size = 0;
    const char *load_error = pti_plplot_load();
    if (load_error) return pt_diag_fail(diag, PT_ERR_IO, "plot", "the plotting library cannot be loaded", load_error);
    char *buf = NULL;
    size_t len = 0;
    FILE *volatile mem = NULL; /* set before setjmp, read after */
    volatile int drawn = 0;
    if (!file && !(mem = open_memstream(&buf, &len))) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "plot", NULL, NULL);
    plot_error[0] = '\0';
    plsexit(on_plexit);
    plsabort(on_plabort);
    plsstrm(0);
    if (setjmp(plot_jump) == 0) {
        plot_jump_set = 1;
        plsdev(device);
        if (mem)
            plsfile(mem);
        else
            plsfnam(file);
        plspage(0.0, 0.0, 900, 600, 0, 0);
        for (int i = 0; i < N_COLOURS; i++) plscol0(i, palette[i][0], palette[i][1], palette[i][2]);
        plsetopt("bg", "FFFFFF_1.0"); /* with the alpha: without it PLplot 5.15 warns on stderr */
        plinit();
        drawn = draw(spec);
        plend1(); /* closes mem: buf and len now hold the figure */
        plot_jump_set = 0;
    } else {
        /* a fatal error: PLplot's stream is abandoned. Whether it closed mem is unknown, so buf
         * may be stale: it is neither used nor freed (a bounded leak on a path that ends the
         * command), and the stream is ended so that the next figure starts afresh. */
        plot_jump_set = 0;
        plend1();
        pt_diag_fail(diag, PT_ERR_IO, "plot", "the plotting library failed", NULL);
        pt_diag_set_got_text(diag, plot_error);
        return PT_ERR_IO;
    }
    if (drawn != 0 && !plot_error[0]) {
        free(buf); /* open_memstream's buffer: the C library's free, never an allocator hook */
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "plot", NULL, NULL);
    }
    if (plot_error[0] || (mem && len == 0)) {
        free(buf); /* open_memstream's buffer: the C library's free, never an allocator hook */
        pt_diag_fail(diag, PT_ERR_IO, "plot", plot_error[0] ? "the plotting library failed" : "the plot is empty", NULL);
        if (plot_error[0]) pt_diag_set_got_text(diag, plot_error);
        return PT_ERR_IO;
    }
    *data = buf;
    *size = len;
    return PT_OK;
}

pt_status pt_plot_add(pt_io_outset *set, const char *name, const pt_plot_spec *spec, pt_diag *diag)
{
    if (!spec || (spec->n_series <= 0 && !spec->contour))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "plot", "nothing to plot", NULL);
    static const char *const devices[][2] = {{"svg", "svg"}, {"pngcairo", "png"}};
    for (int d = 0; d < 2; d++) {
        char file[512];
        if ((size_t)snprintf(file, sizeof file, "%s.%s", name, devices[d][1]) >= sizeof file)
            return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "plot", "name too long", NULL);
        char *data;
        size_t size;
        pt_status st = pti_plot_render(spec, devices[d][0], NULL, &data, &size, diag);
        if (st != PT_OK) {
            if (diag) snprintf(diag->file, sizeof diag->file, "%s/%s", pt_io_outset_dir(set), file);
            return st;
        }
        st = pt_io_outset_add(set, file, data, size, diag);
        free(data); /* open_memstream's buffer: the C library's free */
        if (st != PT_OK) return st;
    }
    return PT_OK;
}

pt_status pt_plot_write(const char *dir, const char *name, const pt_plot_spec *spec, pt_diag *diag)
{
    pt_io_outset *set;
    pt_status st = pt_io_outset_create(dir, &set, diag);
    if (st == PT_OK) st = pt_plot_add(set, name, spec, diag);
    if (st == PT_OK) st = pt_io_outset_commit(set, diag);
    pt_io_outset_destroy(set);
    return st;
}

/* ---- a second sink: the SVG text in memory (ptsim report inlines it in its page) ---------- */

pt_status pt_plot_svg(const pt_plot_spec *spec, pt_strbuf *out, pt_diag *diag)
{
    if (!spec || (spec->n_series <= 0 && !spec->contour))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "plot", "nothing to plot", NULL);
    char *data;
    size_t size;
    pt_status st = pti_plot_render(spec, "svg", NULL, &data, &size, diag);
    if (st != PT_OK) return st;
    size_t before = out->len;
    for (size_t at = 0; at < size && !out->failed; at += 1u << 30) /* %.*s takes an int */
        pt_strbuf_printf(out, "%.*s", (int)(size - at < (1u << 30) ? size - at : (1u << 30)), data + at);
    free(data); /* open_memstream's buffer: the C library's free */
    if (out->failed || out->len != before + size) {
        out->failed = 1;
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "plot", NULL, NULL);
    }
    return PT_OK;
}
