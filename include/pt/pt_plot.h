/* pt_plot.h - plots through PLplot (SVG and PNG), with one light theme for every figure.
 *
 * A figure is drawn once per device (svg, pngcairo) into memory and written as files of an
 * output set (pt_io.h), so no half-written plot is left behind. PLplot's fatal errors come back
 * as PT_ERR_IO instead of ending the process. PLplot keeps global state: call these from one
 * thread only (the CLI does).
 */
#ifndef PT_PLOT_H
#define PT_PLOT_H

#include "pt/pt_export.h"

#include "pt/pt_io.h"
#include "pt/pt_status.h"
#include "pt/pt_table.h"

#ifdef __cplusplus
extern "C" {
#endif

/* PT_PLOT_BARS: one filled bar per point, centred on x, from 0 to y, each point in the next
 * palette colour and labelled with its value; pair it with pt_plot_spec.x_categories.
 * PT_PLOT_POINTS: a filled dot per point; PT_PLOT_MARKS: an open cross per point (points flagged
 * apart from the rest). Points that fall on the same spot of the figure (a cell about the
 * glyph's size, 2 to 6 px) are drawn once. PT_PLOT_LONG_DASHED and PT_PLOT_DASH_DOT: two more line patterns, for figures
 * with several families of lines. */
typedef enum pt_plot_style {
    PT_PLOT_LINE = 0, PT_PLOT_POINTS = 1, PT_PLOT_DASHED = 2, PT_PLOT_STEP = 3, PT_PLOT_BARS = 4,
    PT_PLOT_MARKS = 5, PT_PLOT_LONG_DASHED = 6, PT_PLOT_DASH_DOT = 7
} pt_plot_style;

typedef struct pt_plot_series {
    const double *x, *y;
    int n;
    const char *label; /* legend text; NULL = no legend entry */
    pt_plot_style style;
    int right_axis;    /* 1: plotted against the right-hand y axis */
} pt_plot_series;

typedef struct pt_plot_spec {
    const char *title;
    const char *x_label, *y_label;
    const char *y2_label;     /* right axis label; used when a series has right_axis */
    const pt_plot_series *series;
    int n_series;
    double x_min, x_max, y_min, y_max; /* all 0: automatic */
    /* optional contour background (maps): grid z over x, y with n_levels levels */
    const pt_table2d *contour;
    int n_levels;
    const double *levels;     /* NULL: evenly spaced */
    const char *contour_label; /* colour-bar label */
    /* optional contour mask: grid points above contour_upper (y over x, x ascending) or below
     * contour_lower, or outside the curve's x range, hold no value, so no contour is drawn
     * there (a full-load curve, a motor's torque envelope); NULL: no bound */
    const pt_plot_series *contour_upper, *contour_lower;
    double x_tick;            /* > 0: the x axis's major tick interval; 0: automatic */
    int legend_outside;       /* 1: the legend right of the plotting area (a long legend), the
                                 area narrower; 0: inside, in the emptiest corner */
    /* optional colours: series k in palette colour series_colours[k] (1..7: blue, vermillion,
     * green, orange, purple, sky blue, yellow; 8: grey; 9: the dark grey of the axes); 0 or
     * NULL: the palette's k-th colour (k mod 7) */
    const int *series_colours;
    /* optional category labels: x_categories[i] is written under x = i + 1 instead of numbers */
    const char *const *x_categories;
    int n_categories;
    /* optional stacked panels sharing the x axis: with n_panels > 1 and series_panel given,
     * series k is drawn in panel series_panel[k] (0 at the top), each panel with its own y range,
     * legend and axis label panel_labels[p] in place of y_label (none when panel_labels is NULL);
     * the x numbers and label go under the lowest panel, the title above the highest. */
    int n_panels;
    const int *series_panel;
    const char *const *panel_labels;
} pt_plot_spec;

/* What the figure's contours show, for its title: the least and greatest value of the grid
 * where the mask leaves it (*z_lo, *z_hi) and the least and greatest level between them
 * (*level_lo, *level_hi). Returns the count of those levels (0 without a contour, when no level
 * falls inside, or when the scratch cannot be allocated; the values not found are NaN). Any of
 * the pointers may be NULL. */
PT_API int pt_plot_contour_levels_drawn(const pt_plot_spec *spec, double *level_lo, double *level_hi, double *z_lo,
                                        double *z_hi);

/* 1 when the point (x, y) lies outside what spec's contour shows: outside the grid's x or y
 * range, above contour_upper or below contour_lower (the rule that masks the grid); 0 inside
 * or without a contour. For flagging operating points off the map. */
PT_API int pt_plot_outside_contour(const pt_plot_spec *spec, double x, double y);

/* Adds name.svg and name.png to the output set (renamed into place by pt_io_outset_commit).
 * Errors: PT_ERR_IO (PLplot failed, or a temporary cannot be written), PT_ERR_INVALID_ARG (no
 * data, or a name refused by pt_io_outset_add), PT_ERR_NO_MEMORY (a part of the plot could not be
 * drawn; the figure is not added). */
PT_API pt_status pt_plot_add(pt_io_outset *set, const char *name, const pt_plot_spec *spec, pt_diag *diag);

/* Writes dir/name.svg and dir/name.png as one output set: both or neither. Errors as
 * pt_plot_add, and PT_ERR_IO when dir cannot be created or a rename fails. */
PT_API pt_status pt_plot_write(const char *dir, const char *name, const pt_plot_spec *spec, pt_diag *diag);

/* Appends the figure as SVG text to out (the same drawing pt_plot_add writes to name.svg):
 * for a page that inlines its figures. Errors as pt_plot_add; PT_ERR_NO_MEMORY also when out
 * could not grow (out->failed set). */
PT_API pt_status pt_plot_svg(const pt_plot_spec *spec, pt_strbuf *out, pt_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
