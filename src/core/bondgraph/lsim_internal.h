/* lsim_internal.h - the exact discrete-time step of a linear model (lsim.c), shared by the
 * public pt_bg_discretize and the driveline's tip-in, which keeps its workspace out of the time
 * loop. */
#ifndef PT_LSIM_INTERNAL_H
#define PT_LSIM_INTERNAL_H

#include <stddef.h>

/* Doubles of workspace pti_bg_discretize_ws needs for n states and m inputs. */
size_t pti_bg_discretize_ws_size(int n, int m);

/* phi = e^(A h), gamma0, gamma1 (n x m) of x(t + h) = phi x(t) + gamma0 u(t) + gamma1 du/dt for
 * an input linear over the step (pt_bg_discretize); ws of pti_bg_discretize_ws_size doubles. */
void pti_bg_discretize_ws(int n, int m, const double *a, const double *b, double h_s, double *phi, double *gamma0,
                          double *gamma1, double *ws);

#endif
