/* pt_ode.h - ODE integration with event location: SUNDIALS CVODE (Adams, BDF) or an explicit
 * Dormand-Prince 5(4) method, behind one interface.
 *
 * A thin layer so models never touch SUNDIALS types: a right-hand side callback with a user
 * context, optional event (root) functions, and an advance call that stops at the requested
 * time or at the first event, whichever comes first. After a discontinuity (a gear shift, a
 * clutch locking) the caller re-initialises the state with pt_ode_reset. The caller picks the
 * method in pt_ode_opts: CVODE for stiff or larger systems, PT_ODE_DP5 for small non-stiff ones
 * whose right-hand side has kinks (it needs no Jacobian, so short segments between events are
 * cheap); both locate events on their dense output.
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
/* Largest step (s) the model allows from (t_s, y) with derivative ydot, e.g. to land just past
 * a known kink of the right-hand side; HUGE_VAL for no limit. PT_ODE_DP5 only. */
typedef double (*pt_ode_step_limit_fn)(double t_s, const double *y, const double *ydot, void *user);

typedef enum pt_ode_method {
    PT_ODE_ADAMS = 0, /* CVODE, non-stiff: Adams-Moulton (Newton iteration, dense solver) */
    PT_ODE_BDF = 1,   /* CVODE, stiff: backward differentiation formulas, dense Newton solver */
    PT_ODE_DP5 = 2,   /* explicit Dormand-Prince 5(4), 4th-order dense output (Hairer's DOPRI5) */
    PT_ODE_ADAMS_FIXED_POINT = 3 /* CVODE Adams-Moulton with fixed-point (functional) iteration: no
                                  * Jacobian, for non-stiff systems with many states and restarts */
} pt_ode_method;

typedef struct pt_ode_opts {
    pt_ode_method method;
    double rel_tol;       /* relative tolerance, default 1e-8 */
    double abs_tol;       /* absolute tolerance applied to every component, default 1e-10 */
    double max_step_s;    /* 0 = no limit */
    double init_step_s;   /* 0 = solver's choice */
    long max_steps;       /* step attempts allowed per advance call, default 100000 */
    /* PT_ODE_DP5 only (CVODE rejects other values with PT_ERR_INVALID_ARG): */
    int n_controlled;     /* the leading states under error control, 0 = all; the others (e.g.
                           * quadratures that do not feed back) ride along */
    pt_ode_step_limit_fn step_limit; /* NULL = none; called with the create's user pointer */
} pt_ode_opts;

PT_API pt_ode_opts pt_ode_opts_default(void);

typedef struct pt_ode pt_ode;

/* Creates an integrator for n states starting at (t0_s, y0). n_events may be 0 (event NULL).
 * The callbacks and user pointer are kept and called during pt_ode_advance (DP5 evaluates the
 * right-hand side at the start on the first advance, not here). opts may be NULL (defaults).
 * Errors: PT_ERR_INVALID_ARG (n < 1, NULL rhs, bad tolerances, an unknown method, n_controlled
 * outside 0..n, or a DP5-only option with CVODE), PT_ERR_NOT_FINITE (y0), PT_ERR_NO_MEMORY,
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

/* Restarts the integration from (t_s, y) after a discontinuity. The counts run on; DP5 takes
 * as its first step at most the last step it took (the scale of the solution is known).
 * Errors: PT_ERR_NOT_FINITE (y), PT_ERR_SOLVER (the restart failed; DP5: the right-hand side
 * or an event function failed at (t_s, y)). */
PT_API pt_status pt_ode_reset(pt_ode *ode, double t_s, const double *y, pt_diag *diag);

/* Takes one step towards t_out (CVODE's one-step mode; DP5 one accepted step), stopping at an
 * event or at the stop time as advance does: *t_s is the time reached. The states between the
 * step's start and *t_s are then available through pt_ode_dense. Errors as advance. */
PT_API pt_status pt_ode_step(pt_ode *ode, double t_out, double *t_s, double *y, int *event, int *direction,
                             pt_diag *diag);

/* The interpolated state (n values into y) at t_s within the last step (CVODE's interpolating
 * polynomial, DP5's 4th-order continuous extension). Errors: PT_ERR_SOLVER (t_s outside the
 * step, CVODE). */
PT_API pt_status pt_ode_dense(pt_ode *ode, double t_s, double *y, pt_diag *diag);

/* After an advance that stopped at an event: flags[k] (n_events values) is +1 or -1 for each
 * event function that crossed zero there (rising, falling) and 0 for the others. CVODE reports
 * every function that changed sign within its root tolerance; DP5 the one it located. All 0
 * after an advance without an event. */
PT_API void pt_ode_event_flags(const pt_ode *ode, int *flags);

/* The integration does not step past t_stop_s (a known discontinuity of the right-hand side)
 * until a later call moves it; advance returns at t_stop_s when t_out lies beyond it. DP5
 * steps exactly onto every t_out, so for it the stop time only clips t_out. Errors:
 * PT_ERR_SOLVER (CVODE refused the time: it lies behind the current one). */
PT_API pt_status pt_ode_set_stop_time(pt_ode *ode, double t_stop_s, pt_diag *diag);

/* Starts a new integration from (t_s, y): as pt_ode_reset, but the counts start from 0 and no
 * step size is carried over, so repeated runs from the same state give the same bits. */
PT_API pt_status pt_ode_reinit(pt_ode *ode, double t_s, const double *y, pt_diag *diag);

/* Number of accepted steps and right-hand-side evaluations since creation or the last
 * pt_ode_reinit. */
PT_API void pt_ode_counts(const pt_ode *ode, long *steps, long *rhs_evals);

#ifdef __cplusplus
}
#endif
#endif
