/* distance_internal.h - the distance a run covered, with the round-off of "did not move" taken
 * out (not installed). Every model sums its distance step by step, and the fast paths add a
 * trace's step distance and later take it back where the vehicle fell behind; a vehicle that
 * never moves then ends with a sum of rounding errors (e.g. -3.9e-16 m) instead of 0, and every
 * per-distance figure divides by it. The rounding of n additions and subtractions of terms
 * whose magnitudes sum to S is at most about n * eps * S (Higham, "Accuracy and Stability of
 * Numerical Algorithms", 4.2); the terms are step distances of the trace and of the vehicle,
 * so S <= 2 x the trace's distance and the bound is 2 n eps x target. A distance at or below it
 * is no distance: exactly 0. A vehicle that does move covers at least one step's distance at the
 * trace's speed resolution, many orders above this bound. */
#ifndef PT_DISTANCE_INTERNAL_H
#define PT_DISTANCE_INTERNAL_H

#include <float.h>
#include <math.h>

static inline double pti_moved_distance_m(double distance_m, double target_distance_m, int steps)
{
    double tol_m = 2.0 * (double)(steps > 1 ? steps : 1) * DBL_EPSILON * fabs(target_distance_m);
    return distance_m <= tol_m ? 0.0 : distance_m;
}

#endif
