/* pt_mechanics_write.h - writes a mechanics network (pt_mechanics.h) as a model file of the
 * format docs/mechanics.md describes ("The model file"), the inverse of pt_io_mech_parse: the
 * written text parses back into an equal network (the same elements with the same parameters,
 * signals, connections and initial values; numbers with 17 significant digits, so exactly).
 * src/io/mechanics_write.c.
 */
#ifndef PT_MECHANICS_WRITE_H
#define PT_MECHANICS_WRITE_H

#include "pt/pt_export.h"

#include "pt/pt_mechanics.h"
#include "pt/pt_status.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pt_mech_write_opts {
    const char *name;        /* the model's name (NULL: none written) */
    const char *description; /* free text (NULL: none) */
    double t_end_s;          /* > 0: a simulation section with t_end_s, dt_out_s, rel_tol, abs_tol */
    double dt_out_s, rel_tol, abs_tol; /* written when > 0 */
    const char *const *outputs; /* n_outputs "element.quantity" names (may be NULL) */
    int n_outputs;
} pt_mech_write_opts;

/* Everything 0 / NULL: no name, no simulation section, no outputs. */
PT_API pt_mech_write_opts pt_mech_write_opts_default(void);

/* The model file of net as NUL-terminated text in *text (pt_malloc; the caller pt_frees it) and
 * its length in *size (may be NULL). A signal whose name is no identifier (a constant the parser
 * made from a number, "clutch.input") is written under the name signal_<index>. Errors:
 * PT_ERR_INVALID_ARG, PT_ERR_NO_MEMORY. */
PT_API pt_status pt_mech_write(const pt_mech_net *net, const pt_mech_write_opts *opts, char **text, size_t *size,
                               pt_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
