/* ode_internal.h - the explicit Dormand-Prince method of the ODE layer (ode_dp5.c), used by
 * ode.c for PT_ODE_DP5 (not installed). */
#ifndef PT_ODE_INTERNAL_H
#define PT_ODE_INTERNAL_H

#include "pt/pt_ode.h"

#include <stddef.h>

/* return codes of pti_dp5_reset / pti_dp5_advance */
enum { PT_DP5_RHS_FAIL = -1, PT_DP5_EVENT_FAIL = -2, PT_DP5_STEP_UNDERFLOW = -3, PT_DP5_TOO_MANY = -4 };

typedef struct pt_dp5 {
    int n, n_ev, n_ctrl;           /* states, events, leading states under error control */
    double rtol, atol, h, h_max, h_init, h_prev;
    long max_attempts;             /* step attempts per advance */
    double t, *y;
    double *k[7];                  /* stages; k[0] is f(t, y) */
    double *y0, *y1, hs;           /* last accepted step, for the dense output */
    double *tmp;                   /* stage argument, dense-output point */
    double *g, *gnew, *gt;         /* event values at t, at the step's end, at a trial point */
    double *rc, rc_t0, rc_h;       /* dense output of the last step taken in one-step mode */
    long steps, nrhs;
    pt_ode_rhs_fn rhs;
    pt_ode_event_fn ev;
    pt_ode_step_limit_fn hlim;     /* may be NULL */
    void *user;
} pt_dp5;

/* Doubles of scratch pti_dp5_init needs for n states and n_ev events. */
size_t pti_dp5_doubles(int n, int n_ev);
/* Sets up d over mem (pti_dp5_doubles(n, n_ev) doubles, owned by the caller); h_max, h_init,
 * max_attempts and hlim are set by the caller afterwards. */
void pti_dp5_init(pt_dp5 *d, double *mem, int n, int n_ev, int n_ctrl, double rtol, double atol, pt_ode_rhs_fn rhs,
                  pt_ode_event_fn evf, void *user);
/* Restarts at (t, y): the derivative and the event values there, and the first step (capped by
 * the last step taken, h_prev, unless that is 0). Returns 0 or a PT_DP5_* code. */
int pti_dp5_reset(pt_dp5 *d, double t, const double *y);
/* Integrates to t_out or the first event (index in *event, -1 if none). 0 or a PT_DP5_* code. */
int pti_dp5_advance(pt_dp5 *d, double t_out, double *t_s, double *y, int *event, int *direction, int one_step);
/* The state at t within the last step of a one-step advance (4th-order continuous extension). */
void pti_dp5_dense(const pt_dp5 *d, double t, double *out);

#endif
