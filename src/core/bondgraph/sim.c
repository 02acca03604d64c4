/* sim.c - simulating a bond graph: the state function (pt_bg_model_eval) integrated by the ODE
 * layer's Dormand-Prince 5(4) method from the elements' initial states, the inputs from their
 * signals. The breaks of the input signals (a step, the corners of a ramp or pulse) are
 * integration boundaries: the integrator advances to each and restarts there, so no step
 * straddles a jump. All memory is allocated before the time loop.
 */
#include "bg_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_ode.h"

#include <math.h>
#include <string.h>

pt_bg_sim_opts pt_bg_sim_opts_default(void)
{
    pt_bg_sim_opts o;
    o.t_end_s = 1.0;
    o.dt_out_s = 0.01;
    o.rel_tol = 1e-8;
    o.abs_tol = 1e-10;
    return o;
}

typedef struct sim {
    const pt_bg_model *m;
    double *u, *z;
} sim;

static int rhs(double t_s, const double *y, double *ydot, void *user)
{
    sim *s = user;
    pt_bg_model_inputs(s->m, t_s, s->u);
    pt_bg_model_eval_at(s->m, t_s, y, s->u, ydot, s->z);
    return isfinite(ydot[0]) || s->m->n_states == 0 ? 0 : -1;
}

/* the outputs at (t, y) */
static void outputs_at(sim *s, double t_s, const double *y, double *ydot, const pt_bg_output *outs, int n_out,
                       double *vals)
{
    rhs(t_s, y, ydot, s);
    for (int i = 0; i < n_out; i++) vals[i] = pt_bg_output_value(s->m, outs[i], y, s->z);
}

pt_status pt_bg_simulate(const pt_bg_model *m, const pt_bg_sim_opts *opts, const pt_bg_output *outputs, int n_outputs,
                         pt_bg_record_fn record, void *user, double *final, pt_diag *diag)
{
    if (!m || !opts) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "opts", "must not be NULL", NULL);
    if (!(opts->t_end_s > 0.0) || !isfinite(opts->t_end_s))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "t_end_s", "must be positive", opts->t_end_s, "> 0");
    if (!(opts->dt_out_s > 0.0) || !isfinite(opts->dt_out_s))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "dt_out_s", "must be positive", opts->dt_out_s, "> 0");
    if (n_outputs < 0 || (n_outputs > 0 && !outputs))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "outputs", "must be given", NULL);
    if (!m->has_equations)
        return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, m->n_deriv ? m->el[m->deriv[0]].name : "graph",
                            "storage in derivative causality: no state equations", NULL);
    int ns = m->n_states, n_sig = m->n_inputs + m->n_mod; /* the inputs' and the moduli's signals */
    size_t n_y = (size_t)(ns > 0 ? ns : 1);
    double *buf = pt_malloc((2 * n_y + (size_t)m->nz + (size_t)m->n_inputs + (size_t)n_outputs + 1) * sizeof *buf);
    if (!buf) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    double *y = buf, *ydot = y + n_y, *vals = ydot + n_y;
    sim s = {m, vals + n_outputs, vals + n_outputs + m->n_inputs};
    memcpy(y, m->x0, n_y * sizeof *y);
    if (ns == 0) y[0] = 0.0;
    pt_ode *ode = NULL;
    pt_status st = PT_OK;
    if (ns > 0) {
        pt_ode_opts oo = pt_ode_opts_default();
        oo.method = PT_ODE_DP5;
        oo.rel_tol = opts->rel_tol > 0.0 ? opts->rel_tol : 1e-8;
        oo.abs_tol = opts->abs_tol > 0.0 ? opts->abs_tol : 1e-10;
        oo.max_steps = 1000000;
        oo.max_step_s = fmin(pti_signals_time_scale(m->signals, n_sig), opts->t_end_s / 50.0);
        st = pt_ode_create(ns, 0.0, y, rhs, 0, NULL, &s, &oo, &ode, diag);
        if (st != PT_OK) {
            pt_free(buf);
            return st;
        }
    }
    double t = 0.0, t_end = opts->t_end_s, dt = opts->dt_out_s;
    long k_last = (long)floor(t_end / dt + 1e-9);
    long k_end = t_end - (double)k_last * dt > 1e-12 * (1.0 + t_end) ? k_last + 1 : k_last;
    double t_break = pti_signals_next_break(m->signals, n_sig, 0.0);
    outputs_at(&s, 0.0, y, ydot, outputs, n_outputs, vals);
    if (record && record(user, 0.0, vals) != 0) st = pt_diag_fail(diag, PT_ERR_INFEASIBLE, "record", "stopped", NULL);
    for (long k = 1; k <= k_end && st == PT_OK; k++) {
        double tg = k <= k_last ? (double)k * dt : t_end;
        /* the breaks before the row: advance to each and restart there */
        while (ode && t_break < tg - 1e-12 * (1.0 + tg) && st == PT_OK) {
            st = pt_ode_advance(ode, t_break, &t, y, NULL, NULL, diag);
            if (st == PT_OK) st = pt_ode_reset(ode, t, y, diag);
            t_break = pti_signals_next_break(m->signals, n_sig, t_break);
        }
        if (st != PT_OK) break;
        if (ode)
            st = pt_ode_advance(ode, tg, &t, y, NULL, NULL, diag);
        else
            t = tg;
        if (st != PT_OK) break;
        if (t_break <= tg + 1e-12 * (1.0 + tg)) t_break = pti_signals_next_break(m->signals, n_sig, tg);
        outputs_at(&s, t, y, ydot, outputs, n_outputs, vals);
        if (record && record(user, t, vals) != 0)
            st = pt_diag_fail(diag, PT_ERR_INFEASIBLE, "record", "the caller stopped the simulation", NULL);
    }
    if (st == PT_OK && final) memcpy(final, vals, (size_t)n_outputs * sizeof *final);
    pt_ode_destroy(ode);
    pt_free(buf);
    return st;
}
