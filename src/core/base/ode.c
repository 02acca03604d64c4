/* ode.c - the ODE layer: SUNDIALS CVODE (6.x API) or the explicit Dormand-Prince method of
 * ode_dp5.c, behind pt_ode.h.
 *
 * For CVODE the pt_ode object owns the SUNDIALS context, the state vector, the dense matrix and
 * linear solver, and a root-info buffer; for DP5 one block of scratch doubles. Everything is
 * allocated in create. CVODE's own error printer is replaced by a handler that only records
 * that an error happened, so the core writes nothing to any stream; the caller gets a pt_status
 * and a diag. CVODE zeroes its counters on every re-initialisation; the object adds them up
 * across pt_ode_reset so that both methods count since create or pt_ode_reinit.
 */
#include "ode_internal.h"
#include "pt/pt_ode.h"
#include "pt/pt_alloc.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunmatrix/sunmatrix_dense.h>

struct pt_ode {
    int n, n_events;
    pt_ode_method method;
    /* DP5 */
    pt_dp5 dp5;
    double *dp5_mem;
    int dp5_started;             /* 0: the first advance starts from the create's state */
    /* CVODE */
    long steps_base, rhs_base;   /* counts before the last CVodeReInit */
    pt_ode_rhs_fn rhs;
    pt_ode_event_fn event;
    void *user;
    SUNContext ctx;
    void *cvode;
    N_Vector y, yd;             /* the state; a scratch vector for the dense output */
    SUNMatrix jac;
    SUNLinearSolver ls;
    SUNNonlinearSolver nls;
    double t_stop;               /* +inf when none */
    int root_event, root_dir;    /* the last advance's event (-1 none) and its direction */
    int *roots;
    int last_error_code;
};

pt_ode_opts pt_ode_opts_default(void)
{
    pt_ode_opts o = {.method = PT_ODE_ADAMS, .rel_tol = 1e-8, .abs_tol = 1e-10, .max_step_s = 0.0,
                     .init_step_s = 0.0, .max_steps = 100000, .n_controlled = 0, .step_limit = NULL};
    return o;
}

static int rhs_tramp(sunrealtype t, N_Vector y, N_Vector ydot, void *data)
{
    pt_ode *o = data;
    return o->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), o->user);
}

static int event_tramp(sunrealtype t, N_Vector y, sunrealtype *g, void *data)
{
    pt_ode *o = data;
    return o->event(t, N_VGetArrayPointer(y), g, o->user);
}

static void silent_error_handler(int error_code, const char *module, const char *function,
                                 char *msg, void *data)
{
    (void)module;
    (void)function;
    (void)msg;
    pt_ode *o = data;
    o->last_error_code = error_code;
}

void pt_ode_destroy(pt_ode *o)
{
    if (!o) return;
    if (o->cvode) CVodeFree(&o->cvode);
    if (o->nls) SUNNonlinSolFree(o->nls);
    if (o->ls) SUNLinSolFree(o->ls);
    if (o->jac) SUNMatDestroy(o->jac);
    if (o->y) N_VDestroy(o->y);
    if (o->yd) N_VDestroy(o->yd);
    if (o->ctx) SUNContext_Free(&o->ctx);
    pt_free(o->roots);
    pt_free(o->dp5_mem);
    pt_free(o);
}

static pt_status dp5_create(pt_ode *s, double t0, const double *y0, const pt_ode_opts *o, pt_diag *diag)
{
    s->dp5_mem = pt_calloc(pti_dp5_doubles(s->n, s->n_events), sizeof *s->dp5_mem);
    if (!s->dp5_mem) {
        pt_ode_destroy(s);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    pti_dp5_init(&s->dp5, s->dp5_mem, s->n, s->n_events, o->n_controlled > 0 ? o->n_controlled : s->n, o->rel_tol,
                 o->abs_tol, s->rhs, s->event, s->user);
    s->dp5.h_max = o->max_step_s;
    s->dp5.h_init = o->init_step_s;
    s->dp5.max_attempts = o->max_steps > 0 ? o->max_steps : 100000;
    s->dp5.hlim = o->step_limit;
    s->dp5.t = t0;
    for (int i = 0; i < s->n; i++) s->dp5.y[i] = y0[i];
    return PT_OK;
}

/* a DP5 return code as a status */
static pt_status dp5_fail(int rc, double t, pt_diag *diag)
{
    const char *why = rc == PT_DP5_RHS_FAIL     ? "the model's right-hand side failed"
                      : rc == PT_DP5_EVENT_FAIL ? "an event function failed"
                      : rc == PT_DP5_TOO_MANY   ? "too many steps before the output time"
                                                : "the step size fell below the minimum (stiff or discontinuous model)";
    return pt_diag_fail_value(diag, PT_ERR_SOLVER, "ode", why, t, NULL);
}

pt_status pt_ode_create(int n, double t0, const double *y0, pt_ode_rhs_fn rhs, int n_events,
                        pt_ode_event_fn event, void *user, const pt_ode_opts *opts, pt_ode **out,
                        pt_diag *diag)
{
    if (!out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "output pointer is NULL", NULL);
    *out = NULL;
    if (n < 1 || !rhs || !y0 || n_events < 0 || (n_events > 0 && !event))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "ode", "bad integrator arguments", NULL);
    pt_ode_opts o = opts ? *opts : pt_ode_opts_default();
    if (!(o.rel_tol > 0.0) || !(o.abs_tol > 0.0) || !isfinite(o.rel_tol) || !isfinite(o.abs_tol))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "ode.tolerance", "tolerances must be positive",
                            "> 0");
    if (o.method != PT_ODE_ADAMS && o.method != PT_ODE_BDF && o.method != PT_ODE_DP5 &&
        o.method != PT_ODE_ADAMS_FIXED_POINT)
        return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "ode.method", "unknown method", (double)o.method,
                                  NULL);
    if (o.n_controlled < 0 || o.n_controlled > n)
        return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "ode.n_controlled", "out of range", o.n_controlled,
                                  "0 .. number of states");
    if (o.method != PT_ODE_DP5 && ((o.n_controlled != 0 && o.n_controlled != n) || o.step_limit))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "ode.method",
                            "n_controlled and step_limit need the DP5 method", NULL);
    for (int i = 0; i < n; i++)
        if (!isfinite(y0[i]) || !isfinite(t0))
            return pt_diag_fail(diag, PT_ERR_NOT_FINITE, "ode.y0", "initial state must be finite",
                                "finite");

    pt_ode *s = pt_calloc(1, sizeof *s);
    if (!s) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    s->n = n;
    s->n_events = n_events;
    s->rhs = rhs;
    s->event = event;
    s->user = user;
    s->method = o.method;
    s->t_stop = HUGE_VAL;
    s->root_event = -1;
    if (o.method == PT_ODE_DP5) {
        pt_status st = dp5_create(s, t0, y0, &o, diag);
        if (st == PT_OK) *out = s;
        return st;
    }
    if (SUNContext_Create(NULL, &s->ctx) != 0) goto solver_fail;
    s->y = N_VNew_Serial(n, s->ctx);
    s->yd = N_VNew_Serial(n, s->ctx);
    if (!s->y || !s->yd) goto solver_fail;
    double *yv = N_VGetArrayPointer(s->y);
    for (int i = 0; i < n; i++) yv[i] = y0[i];
    s->cvode = CVodeCreate(o.method == PT_ODE_BDF ? CV_BDF : CV_ADAMS, s->ctx);
    if (!s->cvode) goto solver_fail;
    if (CVodeSetErrHandlerFn(s->cvode, silent_error_handler, s) != CV_SUCCESS) goto solver_fail;
    if (CVodeInit(s->cvode, rhs_tramp, t0, s->y) != CV_SUCCESS) goto solver_fail;
    if (CVodeSetUserData(s->cvode, s) != CV_SUCCESS) goto solver_fail;
    if (CVodeSStolerances(s->cvode, o.rel_tol, o.abs_tol) != CV_SUCCESS) goto solver_fail;
    if (o.max_step_s > 0.0 && CVodeSetMaxStep(s->cvode, o.max_step_s) != CV_SUCCESS) goto solver_fail;
    if (o.init_step_s > 0.0 && CVodeSetInitStep(s->cvode, o.init_step_s) != CV_SUCCESS) goto solver_fail;
    if (CVodeSetMaxNumSteps(s->cvode, o.max_steps > 0 ? o.max_steps : 100000) != CV_SUCCESS)
        goto solver_fail;
    if (o.method == PT_ODE_ADAMS_FIXED_POINT) {
        s->nls = SUNNonlinSol_FixedPoint(s->y, 0, s->ctx);
        if (!s->nls || CVodeSetNonlinearSolver(s->cvode, s->nls) != CV_SUCCESS) goto solver_fail;
    } else {
        s->jac = SUNDenseMatrix(n, n, s->ctx);
        if (!s->jac) goto solver_fail;
        s->ls = SUNLinSol_Dense(s->y, s->jac, s->ctx);
        if (!s->ls) goto solver_fail;
        if (CVodeSetLinearSolver(s->cvode, s->ls, s->jac) != CV_SUCCESS) goto solver_fail;
    }
    if (n_events > 0) {
        s->roots = pt_calloc((size_t)n_events, sizeof *s->roots);
        if (!s->roots) {
            pt_ode_destroy(s);
            return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        }
        if (CVodeRootInit(s->cvode, n_events, event_tramp) != CV_SUCCESS) goto solver_fail;
    }
    *out = s;
    return PT_OK;

solver_fail:
    pt_ode_destroy(s);
    return pt_diag_fail(diag, PT_ERR_SOLVER, "ode", "the integrator could not be set up", NULL);
}

static pt_status advance(pt_ode *o, double t_out, double *t_s, double *y, int *event, int *direction, int one_step,
                         pt_diag *diag)
{
    sunrealtype t = 0.0;
    if (event) *event = -1;
    if (direction) *direction = 0;
    if (t_out > o->t_stop) t_out = o->t_stop;
    o->root_event = -1;
    if (o->method == PT_ODE_DP5) {
        pt_dp5 *d = &o->dp5;
        int ev = -1, rc = 0, dloc = 0;
        if (!o->dp5_started) {
            rc = pti_dp5_reset(d, d->t, d->y);
            o->dp5_started = rc == 0;
        }
        if (rc == 0) rc = pti_dp5_advance(d, t_out, &t, y, &ev, &dloc, one_step);
        if (direction) *direction = dloc;
        if (rc != 0) {
            for (int i = 0; i < o->n; i++) y[i] = d->y[i];
            if (t_s) *t_s = d->t;
            return dp5_fail(rc, d->t, diag);
        }
        if (t_s) *t_s = t;
        if (event) *event = ev;
        o->root_event = ev;
        o->root_dir = dloc;
        return PT_OK;
    }
    if (o->t_stop < HUGE_VAL) {
        sunrealtype t_cur = 0.0;
        CVodeGetCurrentTime(o->cvode, &t_cur);
        if (o->t_stop > t_cur && CVodeSetStopTime(o->cvode, o->t_stop) != CV_SUCCESS)
            return pt_diag_fail_value(diag, PT_ERR_SOLVER, "ode", "the stop time was refused", o->t_stop, NULL);
    }
    int flag = CVode(o->cvode, t_out, o->y, &t, one_step ? CV_ONE_STEP : CV_NORMAL);
    const double *yv = N_VGetArrayPointer(o->y);
    for (int i = 0; i < o->n; i++) y[i] = yv[i];
    if (t_s) *t_s = t;
    if (flag == CV_ROOT_RETURN) {
        CVodeGetRootInfo(o->cvode, o->roots);
        o->root_event = 0;
        for (int k = 0; k < o->n_events; k++) {
            if (o->roots[k] != 0) {
                if (event) *event = k;
                if (direction) *direction = o->roots[k];
                break;
            }
        }
        return PT_OK;
    }
    if (flag < 0) {
        const char *why = flag == CV_TOO_MUCH_WORK ? "too many steps before the output time"
                          : flag == CV_RHSFUNC_FAIL || flag == CV_UNREC_RHSFUNC_ERR
                              ? "the model's right-hand side failed"
                          : flag == CV_CONV_FAILURE || flag == CV_ERR_FAILURE
                              ? "the step size fell below the minimum (stiff or discontinuous model)"
                              : "the integrator stopped";
        return pt_diag_fail_value(diag, PT_ERR_SOLVER, "ode", why, t, NULL);
    }
    return PT_OK;
}

pt_status pt_ode_advance(pt_ode *o, double t_out, double *t_s, double *y, int *event, int *direction, pt_diag *diag)
{
    return advance(o, t_out, t_s, y, event, direction, 0, diag);
}

pt_status pt_ode_step(pt_ode *o, double t_out, double *t_s, double *y, int *event, int *direction, pt_diag *diag)
{
    return advance(o, t_out, t_s, y, event, direction, 1, diag);
}

pt_status pt_ode_dense(pt_ode *o, double t_s, double *y, pt_diag *diag)
{
    if (o->method == PT_ODE_DP5) {
        pti_dp5_dense(&o->dp5, t_s, y);
        return PT_OK;
    }
    if (CVodeGetDky(o->cvode, t_s, 0, o->yd) != CV_SUCCESS)
        return pt_diag_fail_value(diag, PT_ERR_SOLVER, "ode", "the time lies outside the last step", t_s, NULL);
    const double *v = N_VGetArrayPointer(o->yd);
    for (int i = 0; i < o->n; i++) y[i] = v[i];
    return PT_OK;
}

static void cvode_counts(const pt_ode *o, long *steps, long *rhs_evals)
{
    long ns = 0, nf = 0;
    CVodeGetNumSteps(o->cvode, &ns);
    CVodeGetNumRhsEvals(o->cvode, &nf);
    *steps = ns;
    *rhs_evals = nf;
}

static pt_status restart(pt_ode *o, double t_s, const double *y, int fresh, pt_diag *diag)
{
    for (int i = 0; i < o->n; i++)
        if (!isfinite(y[i]))
            return pt_diag_fail(diag, PT_ERR_NOT_FINITE, "ode.y", "state must be finite", "finite");
    if (o->method == PT_ODE_DP5) {
        pt_dp5 *d = &o->dp5;
        if (fresh) {
            d->steps = d->nrhs = 0;
            d->h_prev = 0.0;
        }
        int rc = pti_dp5_reset(d, t_s, y);
        o->dp5_started = rc == 0;
        return rc == 0 ? PT_OK : dp5_fail(rc, t_s, diag);
    }
    long ns, nf;
    cvode_counts(o, &ns, &nf);
    o->steps_base = fresh ? 0 : o->steps_base + ns;
    o->rhs_base = fresh ? 0 : o->rhs_base + nf;
    double *yv = N_VGetArrayPointer(o->y);
    for (int i = 0; i < o->n; i++) yv[i] = y[i];
    if (CVodeReInit(o->cvode, t_s, o->y) != CV_SUCCESS)
        return pt_diag_fail(diag, PT_ERR_SOLVER, "ode", "the integrator could not restart", NULL);
    return PT_OK;
}

void pt_ode_event_flags(const pt_ode *o, int *flags)
{
    for (int k = 0; k < o->n_events; k++) flags[k] = 0;
    if (o->root_event < 0) return;
    if (o->method == PT_ODE_DP5) {
        flags[o->root_event] = o->root_dir;
        return;
    }
    for (int k = 0; k < o->n_events; k++) flags[k] = o->roots[k];
}

pt_status pt_ode_set_stop_time(pt_ode *o, double t_stop_s, pt_diag *diag)
{
    if (!(t_stop_s == t_stop_s))
        return pt_diag_fail(diag, PT_ERR_NOT_FINITE, "ode.t_stop", "stop time must be a number", NULL);
    o->t_stop = t_stop_s;
    return PT_OK;
}

pt_status pt_ode_reset(pt_ode *o, double t_s, const double *y, pt_diag *diag) { return restart(o, t_s, y, 0, diag); }

pt_status pt_ode_reinit(pt_ode *o, double t_s, const double *y, pt_diag *diag) { return restart(o, t_s, y, 1, diag); }

void pt_ode_counts(const pt_ode *o, long *steps, long *rhs_evals)
{
    long ns, nf;
    if (o->method == PT_ODE_DP5) {
        ns = o->dp5.steps;
        nf = o->dp5.nrhs;
    } else {
        cvode_counts(o, &ns, &nf);
        ns += o->steps_base;
        nf += o->rhs_base;
    }
    if (steps) *steps = ns;
    if (rhs_evals) *rhs_evals = nf;
}
