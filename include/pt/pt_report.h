/* pt_report.h - one self-contained HTML page of tables and inline SVG figures (ptsim report).
 *
 * The page is built in a pt_strbuf, in document order: pt_report_begin, then sections holding
 * notes, tables and figures (optionally in a grid of columns), then pt_report_end with the
 * page's data as JSON. Everything the page shows is inline: a small style sheet (responsive,
 * with print rules), the figures as SVG text (from pt_plot_svg), the data block and a tiny
 * self-check script; it loads nothing (no scripts, style sheets, fonts or images from
 * elsewhere). Text arguments are plain text (escaped here). A failed allocation sets
 * sb->failed; the caller checks it once at the end.
 */
#ifndef PT_REPORT_H
#define PT_REPORT_H

#include "pt/pt_export.h"

#include <stddef.h>

#include "pt/pt_io.h"
#include "pt/pt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One table cell. key (NULL: none) is written as data-key, so that a reader (the tests, a
 * script) can find the number behind the text; scale (0: none) as data-scale, the factor from
 * that number to the value shown (1000 W shown as 1 kW: 0.001). header: a row header (th). */
typedef struct pt_report_cell {
    const char *text;
    const char *key;
    double scale;
    int header;
} pt_report_cell;

/* The page head (title, style sheet, self-check script), an h1 with title and a subtitle
 * paragraph (NULL: none), and a table of contents of the n sections to come (ids[k] is the
 * section's id, titles[k] its heading). */
PT_API void pt_report_begin(pt_strbuf *sb, const char *title, const char *subtitle, const char *const *ids,
                            const char *const *titles, int n);

/* Closes the section before (if any) and opens the next one, with its h2. */
PT_API void pt_report_section(pt_strbuf *sb, const char *id, const char *title);

/* A sub-heading (h3) inside a section. */
PT_API void pt_report_heading(pt_strbuf *sb, const char *text);

/* A paragraph; note = 1 marks it as a notice (an analysis that did not run, and why). */
PT_API void pt_report_paragraph(pt_strbuf *sb, const char *text, int note);

/* A table in a horizontally scrolling box: caption (NULL: none) and n column headers. */
PT_API void pt_report_table_begin(pt_strbuf *sb, const char *caption, const char *const *headers, int n);
PT_API void pt_report_table_row(pt_strbuf *sb, const pt_report_cell *cells, int n);
PT_API void pt_report_table_end(pt_strbuf *sb);

/* A grid of columns for the figures between begin and end (one column on a narrow screen). */
PT_API void pt_report_grid_begin(pt_strbuf *sb, int columns);
PT_API void pt_report_grid_end(pt_strbuf *sb);

/* A figure: the SVG document svg[0..n) inlined (its XML prologue and namespace declarations
 * dropped, indentation collapsed, its ids prefixed with "f<index>-" so that they are unique in
 * the page: give each figure its own index; sized to the width of its column) with a caption
 * (NULL: none). Errors: PT_ERR_INVALID_ARG when svg holds no <svg element. */
PT_API pt_status pt_report_figure(pt_strbuf *sb, int index, const char *svg, size_t n, const char *caption,
                                  pt_diag *diag);

/* A paragraph in a grid cell where a figure would be (the figure does not exist, and why). */
PT_API void pt_report_figure_missing(pt_strbuf *sb, const char *text);

/* Closes the page: the data block <script type="application/json" id="ptsim-data"> holding
 * data_json (a JSON text, made safe for the HTML parser here; NULL: null), the self-check's
 * output element and the end tags. */
PT_API void pt_report_end(pt_strbuf *sb, const char *data_json);

#ifdef __cplusplus
}
#endif
#endif
