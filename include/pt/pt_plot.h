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
 * palette colour and labelled with its value; pair it with pt_plot_spec.x_categories. */
typedef enum pt_plot_style {
    PT_PLOT_LINE = 0, PT_PLOT_POINTS = 1, PT_PLOT_DASHED = 2, PT_PLOT_STEP = 3, PT_PLOT_BARS = 4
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
