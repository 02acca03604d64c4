/* pt_bondgraph_io.h - bond-graph files (src/io/bondgraph_yaml.c; docs/bondgraph.md "The file").
 *
 * A file names the graph, its elements (a mapping name: {type: ..., parameters}), its bonds (a
 * list of [from, to] pairs, power from -> to), the outputs and the simulation options. The
 * reader builds the pt_bg_graph as it reads; every error is one line FILE:LINE:COL: field: what
 * is wrong, with "did you mean" for a misspelt key, type or element name.
 */
#ifndef PT_BONDGRAPH_IO_H
#define PT_BONDGRAPH_IO_H

#include <stddef.h>

#include "pt/pt_bondgraph.h"
#include "pt/pt_export.h"
#include "pt/pt_io.h"
#include "pt/pt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pt_bg_doc pt_bg_doc;

/* Parses a file's text (size bytes; source names it in messages). Errors: PT_ERR_PARSE, TYPE,
 * MISSING, UNKNOWN_KEY, INVALID_ARG, OUT_OF_RANGE, NOT_FINITE (diag at the file's place),
 * PT_ERR_NO_MEMORY. */
PT_API pt_status pt_io_bg_parse(const char *data, size_t size, const char *source, pt_bg_doc **out, pt_diag *diag);
/* Reads and parses a file. Errors as parse, and PT_ERR_IO. */
PT_API pt_status pt_io_bg_load(const char *path, pt_bg_doc **out, pt_diag *diag);
PT_API void pt_bg_doc_destroy(pt_bg_doc *doc);

PT_API const pt_bg_graph *pt_bg_doc_graph(const pt_bg_doc *doc);
PT_API const char *pt_bg_doc_name(const pt_bg_doc *doc);
/* simulation.t_end_s (default 1) and dt_out_s (default t_end / 500), tolerances */
PT_API pt_bg_sim_opts pt_bg_doc_sim_opts(const pt_bg_doc *doc);
/* 1 when the file gave simulation.dt_out_s */
PT_API int pt_bg_doc_has_dt_out(const pt_bg_doc *doc);
/* The outputs the file lists ("m.f"); without an outputs key the flow of every I and the
 * effort of every C. */
PT_API int pt_bg_doc_output_count(const pt_bg_doc *doc);
PT_API const char *pt_bg_doc_output_name(const pt_bg_doc *doc, int index);

/* Creates the model (pt_bg_model_create); an error naming an element or a bond is placed at it
 * in the file. */
PT_API pt_status pt_bg_doc_model(const pt_bg_doc *doc, pt_bg_model **out, pt_diag *diag);
/* Resolves the file's outputs against the model into outs (pt_bg_doc_output_count entries; with
 * no outputs key the defaults above). An unknown output is placed at its item in the file. */
PT_API pt_status pt_bg_doc_outputs(const pt_bg_doc *doc, const pt_bg_model *model, pt_bg_output *outs, pt_diag *diag);
/* Places an error whose field starts with an element name or "bonds[i]" at it in the file. */
PT_API void pt_bg_doc_locate(const pt_bg_doc *doc, pt_diag *diag);

/* ---- drawing (src/io/bondgraph_dot.c) ----------------------------------------------------- */

/* The graph in Graphviz DOT: one node per element ("TYPE: NAME", an MTF/MGY so named, a
 * nonlinear law in brackets), one edge per bond from -> to with a half arrow at the head and the
 * causal stroke (a bar) at the end that receives the effort: arrowhead=teelhalfopen when the
 * head does, arrowtail=tee when the tail does. Appends to sb. */
PT_API void pt_io_bg_dot(const pt_bg_model *model, const char *title, pt_strbuf *sb);

/* Renders DOT text as SVG (appended to svg) with the Graphviz program `dot` found on PATH.
 * Errors: PT_ERR_UNSUPPORTED (no `dot` program), PT_ERR_IO (it failed), PT_ERR_NO_MEMORY. */
PT_API pt_status pt_io_dot_render_svg(const char *dot, size_t len, pt_strbuf *svg, pt_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
