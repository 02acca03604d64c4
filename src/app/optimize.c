/* optimize.c - minimise one output of a design study subject to bounds on others (NLopt).
 *
 * The variables are the spec's continuous parameters (ranges without steps: the bounds); the
 * discrete ones (lists, stepped ranges) form a grid, and each grid point is one local NLopt run
 * (COBYLA with the constraints, or BOBYQA without) from the middle of the bounds with an initial
 * step of a quarter of each range. Every evaluation is one design through pt_sweep_eval_design,
 * the function the sweep calls, so an optimum can be checked against a sweep of the same spec.
 * Constraints are written g(x) <= 0 scaled by max(1, |limit|): value - limit for max:, limit -
 * value for min:. A design that fails, or an output without a value (a 0-100 km/h time the car
 * never reaches), is infeasible: objective and constraints get a large penalty. NLopt asks for
 * the objective and then each constraint at the same point: the last point is kept, so each
 * point costs one evaluation.
 */
#include "pt/pt_alloc.h"
#include "pt/pt_sweep.h"
#include "sweep_internal.h"

#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <string.h>

#define PENALTY 1e10

typedef struct opt_ctx {
    const pt_sweep_base *base;
    pt_sweep_eval *ev;
    int n_cont, cont[PT_SWEEP_MAX_PARAMS]; /* parameter index of each variable */
    double values[PT_SWEEP_MAX_PARAMS];    /* the design: discrete from the grid, continuous from x */
    int obj_col, obj_an;
    int con_col[PT_SWEEP_MAX_CONSTRAINTS], con_an[PT_SWEEP_MAX_CONSTRAINTS];
    double *outputs;                       /* n_analyses x n_outputs */
    pt_status status[PT_SWEEP_MAX_ANALYSES];
    double last_x[PT_SWEEP_MAX_PARAMS];
    int have_last, evaluations, failed_memory;
} opt_ctx;

static void evaluate(opt_ctx *c, const double *x)
{
    if (c->have_last && (c->n_cont == 0 || memcmp(x, c->last_x, (size_t)c->n_cont * sizeof *x) == 0)) return;
    for (int k = 0; k < c->n_cont; k++) {
        c->values[c->cont[k]] = x[k];
        c->last_x[k] = x[k];
    }
    if (pt_sweep_eval_design(c->ev, c->values, c->outputs, c->status, NULL, 0) != PT_OK) c->failed_memory = 1;
    c->have_last = 1;
    c->evaluations++;
}

static double output_of(const opt_ctx *c, int an, int col)
{
    if (c->status[an] != PT_OK) return (double)NAN;
    return c->outputs[an * c->base->spec->n_outputs + col];
}

static double objective_fn(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad; /* derivative-free algorithms only */
    opt_ctx *c = data;
    evaluate(c, x);
    double v = output_of(c, c->obj_an, c->obj_col);
    return isfinite(v) ? v : PENALTY;
}

typedef struct con_ref {
    opt_ctx *ctx;
    int index;
} con_ref;

static double constraint_g(const opt_ctx *c, int i)
{
    const pt_sweep_constraint *k = &c->base->spec->constraints[i];
    double v = output_of(c, c->con_an[i], c->con_col[i]);
    if (!isfinite(v)) return PENALTY;
    double scale = fabs(k->limit) > 1.0 ? fabs(k->limit) : 1.0;
    return (k->upper ? v - k->limit : k->limit - v) / scale;
}

static double constraint_fn(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad;
    con_ref *r = data;
    evaluate(r->ctx, x);
    return constraint_g(r->ctx, r->index);
}

pt_status pt_sweep_optimize(const pt_sweep_base *base, double active_tol, pt_sweep_opt_result *out, pt_diag *diag)
{
    const pt_sweep_spec *s = base->spec;
    memset(out, 0, sizeof *out);
    out->objective = (double)NAN;
    if (!s->has_optimize || !s->objective[0])
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "optimize", "the spec has no optimize: section", "optimize: {objective: ...}");
    opt_ctx c;
    memset(&c, 0, sizeof c);
    c.base = base;
    c.obj_col = pt_sweep_resolve_output(s, s->objective, &c.obj_an, diag);
    if (c.obj_col < 0) return PT_ERR_INVALID_ARG;
    for (int i = 0; i < s->n_constraints; i++) {
        c.con_col[i] = pt_sweep_resolve_output(s, s->constraints[i].output, &c.con_an[i], diag);
        if (c.con_col[i] < 0) return PT_ERR_INVALID_ARG;
    }
    int n_grid = 1, disc[PT_SWEEP_MAX_PARAMS], n_disc = 0;
    double lo[PT_SWEEP_MAX_PARAMS], hi[PT_SWEEP_MAX_PARAMS], step[PT_SWEEP_MAX_PARAMS];
    for (int j = 0; j < s->n_params; j++) {
        const pt_sweep_param *p = &s->params[j];
        if (p->continuous) {
            int k = c.n_cont++;
            c.cont[k] = j;
            lo[k] = p->from;
            hi[k] = p->to;
            step[k] = 0.25 * (p->to - p->from);
        } else {
            disc[n_disc++] = j;
            if (n_grid > 100000 / p->n_values)
                return pt_diag_fail(diag, PT_ERR_SIZE, "optimize", "the grid of discrete parameters is too large", "at most 100000 points");
            n_grid *= p->n_values;
        }
    }
    c.outputs = pt_malloc((size_t)s->n_analyses * (size_t)s->n_outputs * sizeof *c.outputs);
    pt_status st = c.outputs ? pt_sweep_eval_create(base, &c.ev, diag) : pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    nlopt_algorithm alg = s->n_constraints > 0 || strcmp(s->algorithm, "bobyqa") != 0 ? NLOPT_LN_COBYLA : NLOPT_LN_BOBYQA;
    if (c.n_cont == 1 && alg == NLOPT_LN_BOBYQA) alg = NLOPT_LN_COBYLA; /* BOBYQA needs two variables */
    snprintf(out->algorithm, sizeof out->algorithm, "%s", c.n_cont ? nlopt_algorithm_name(alg) : "grid");
    double best = INFINITY;
    int have_best = 0;
    con_ref refs[PT_SWEEP_MAX_CONSTRAINTS];
    for (int g = 0; st == PT_OK && g < n_grid; g++) {
        int rest = g;
        for (int d = n_disc - 1; d >= 0; d--) {
            const pt_sweep_param *p = &s->params[disc[d]];
            c.values[disc[d]] = p->values[rest % p->n_values];
            rest /= p->n_values;
        }
        double x[PT_SWEEP_MAX_PARAMS];
        for (int k = 0; k < c.n_cont; k++) x[k] = 0.5 * (lo[k] + hi[k]);
        c.have_last = 0;
        if (c.n_cont > 0) {
            nlopt_opt o = nlopt_create(alg, (unsigned)c.n_cont);
            if (!o) {
                st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
                break;
            }
            nlopt_set_lower_bounds(o, lo);
            nlopt_set_upper_bounds(o, hi);
            nlopt_set_initial_step(o, step);
            nlopt_set_min_objective(o, objective_fn, &c);
            for (int i = 0; i < s->n_constraints; i++) {
                refs[i] = (con_ref){&c, i};
                nlopt_add_inequality_constraint(o, constraint_fn, &refs[i], 0.0);
            }
            nlopt_set_xtol_rel(o, s->xtol_rel);
            nlopt_set_maxeval(o, s->max_evaluations);
            double f = 0.0;
            nlopt_optimize(o, x, &f); /* a stop at maxeval or a roundoff limit still leaves x the best point */
            nlopt_destroy(o);
            c.have_last = 0;
        }
        evaluate(&c, x); /* the point returned, for its constraints */
        if (c.failed_memory) {
            st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
            break;
        }
        double f = output_of(&c, c.obj_an, c.obj_col);
        int feasible = isfinite(f);
        for (int i = 0; i < s->n_constraints; i++) feasible &= constraint_g(&c, i) <= 1e-6;
        if (feasible && f < best) {
            best = f;
            have_best = 1;
            out->objective = f;
            for (int j = 0; j < s->n_params; j++) out->optimum[j] = c.values[j];
            for (int i = 0; i < s->n_constraints; i++) {
                double v = output_of(&c, c.con_an[i], c.con_col[i]), lim = s->constraints[i].limit;
                out->constraint_value[i] = v;
                out->constraint_active[i] = fabs(v - lim) <= active_tol * (fabs(lim) > 1.0 ? fabs(lim) : 1.0);
            }
        }
    }
    out->evaluations = c.evaluations;
    out->feasible = have_best;
    pt_sweep_eval_destroy(c.ev);
    pt_free(c.outputs);
    return st;
}
