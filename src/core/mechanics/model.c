/* model.c - compiling a mechanics network into an immutable model (being written). */
#include "mech_internal.h"

#include <stddef.h>

pt_status pt_mech_model_create(const pt_mech_net *net, pt_mech_model **out, pt_diag *diag)
{
    (void)net;
    if (out) *out = NULL;
    return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "mechanics", "the solver is not built yet", NULL);
}
void pt_mech_model_destroy(pt_mech_model *model) { (void)model; }
int pt_mech_model_element_count(const pt_mech_model *m) { return m ? m->n_el : 0; }
const char *pt_mech_model_element_name(const pt_mech_model *m, int e) { return m ? m->el[e].name : ""; }
pt_mech_kind pt_mech_model_element_kind(const pt_mech_model *m, int e) { return m->el[e].def.kind; }
pt_status pt_mech_model_output(const pt_mech_model *m, const char *name, pt_mech_output *out, pt_diag *diag)
{
    return pti_mech_output_lookup(m->el, m->n_el, name, out, diag);
}
void pt_mech_output_name(const pt_mech_model *m, pt_mech_output o, char *buf, int n) { (void)m; (void)o; if (n > 0) buf[0] = 0; }
pt_mech_sim_opts pt_mech_sim_opts_default(void)
{
    pt_mech_sim_opts o = {1.0, 0.002, 1e-8, 1e-10, PT_ODE_ADAMS, 100000};
    return o;
}
pt_status pt_mech_simulate(const pt_mech_model *model, const pt_mech_sim_opts *opts, const pt_mech_output *outputs,
                           int n_outputs, pt_mech_record_fn record, pt_mech_event_fn on_event, void *user,
                           double *final, pt_mech_result *result, pt_diag *diag)
{
    (void)model; (void)opts; (void)outputs; (void)n_outputs; (void)record; (void)on_event; (void)user; (void)final; (void)result;
    return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "mechanics", "the solver is not built yet", NULL);
}
