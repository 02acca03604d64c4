/* pt_ode.h - ODE integration with event location, over SUNDIALS CVODE.
 *
 * A thin layer so models never touch SUNDIALS types: a right-hand side callback with a user
 * context, optional event (root) functions, and an advance call that stops at the requested
 * time or at the first event, whichever comes first. After a discontinuity (a gear shift, a
 * clutch locking) the caller re-initialises the state with pt_ode_reset.
 *
 * Callback convention (as SUNDIALS): return 0 on success, > 0 for a recoverable error (the
 * solver retries with a smaller step), < 0 to stop the integration.
 *
 * All memory is allocated in pt_ode_create; pt_ode_advance and pt_ode_reset do not allocate.
 */
#ifndef PT_ODE_H
#define PT_ODE_H

#include "pt/pt_export.h"

#include "pt/pt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef int (*pt_ode_rhs_fn)(double t_s, const double *y, double *ydot, void *user);
/* Writes n_events values into g; an event is located where one of them crosses zero. */
typedef int (*pt_ode_event_fn)(double t_s, const double *y, double *g, void *user);

typedef enum pt_ode_method {
    PT_ODE_ADAMS = 0, /* non-stiff: Adams-Moulton, functional iteration free (Newton, dense) */
    PT_ODE_BDF = 1    /* stiff: backward differentiation formulas with a dense Newton solver */
} pt_ode_method;

typedef struct pt_ode_opts {
    pt_ode_method method;
    double rel_tol;       /* relative tolerance, default 1e-8 */
    double abs_tol;       /* absolute tolerance applied to every component, default 1e-10 */
    double max_step_s;    /* 0 = no limit */
    double init_step_s;   /* 0 = solver's choice */
    long max_steps;       /* steps allowed per advance call, default 100000 */
} pt_ode_opts;

PT_API pt_ode_opts pt_ode_opts_default(void);

typedef struct pt_ode pt_ode;

/* Creates an integrator for n states starting at (t0_s, y0). n_events may be 0 (event NULL).
 * The callbacks and user pointer are kept and called during pt_ode_advance.
 * Errors: PT_ERR_INVALID_ARG (n < 1, NULL rhs, non-finite y0 or tolerances), PT_ERR_NO_MEMORY,
 * PT_ERR_SOLVER. */
PT_API pt_status pt_ode_create(int n, double t0_s, const double *y0, pt_ode_rhs_fn rhs, int n_events,
                               pt_ode_event_fn event, void *user, const pt_ode_opts *opts, pt_ode **out,
                               pt_diag *diag);
PT_API void pt_ode_destroy(pt_ode *ode);

/* Integrates towards t_out_s. On return *t_s is the time reached and y (n values) the state.
 * When an event stops the integration first, *event is the index of the event function that
 * crossed zero and *direction its sign of change (+1 rising, -1 falling); otherwise *event is
 * -1. event and direction may be NULL. Errors: PT_ERR_SOLVER (the step failed, too many steps,
 * or a callback returned < 0). */
PT_API pt_status pt_ode_advance(pt_ode *ode, double t_out_s, double *t_s, double *y, int *event,
                                int *direction, pt_diag *diag);

/* Restarts the integration from (t_s, y), for instance after a discontinuity. */
PT_API pt_status pt_ode_reset(pt_ode *ode, double t_s, const double *y, pt_diag *diag);

/* Number of internal steps and right-hand-side evaluations since creation. */
PT_API void pt_ode_counts(const pt_ode *ode, long *steps, long *rhs_evals);

#ifdef __cplusplus
}
#endif
#endif
