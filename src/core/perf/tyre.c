/* tyre.c - longitudinal tyre slip and force (Pacejka, Tyre and Vehicle Dynamics; SAE J670).
 *
 * Slip, traction positive: s = (w r - v) / max(|v|, |w r|); below 0.5 m/s the denominator is
 * held at 0.5 m/s so slip stays finite at standstill.
 * Linear model: F = k Fz s, capped at mu Fz. Magic Formula (no shifts): F = D sin(C atan(B s -
 * E (B s - atan(B s)))), D = mu Fz; its slip stiffness at s = 0 is B C D. The inverse (slip for a
 * force) is taken on the rising branch up to the peak, by bisection (the branch is monotonic).
 */
#include "../base/optimize_internal.h"
#include "pt/pt_perf.h"

#include <math.h>

#define SLIP_BLEND_MPS 0.5

double pt_tyre_slip(double w, double r, double v)
{
    double wr = w * r;
    double den = fmax(fabs(v), fabs(wr));
    if (den < SLIP_BLEND_MPS) den = SLIP_BLEND_MPS;
    return (wr - v) / den;
}

static double magic(const pt_tyre_def *t, double d, double s)
{
    double bs = t->magic_b * s;
    return d * sin(t->magic_c * atan(bs - t->magic_e * (bs - atan(bs))));
}

double pt_tyre_force_n(const pt_tyre_def *t, double mu, double s, double fz)
{
    double d = mu * fz;
    switch (t->slip_model) {
    case PT_SLIP_LINEAR: {
        double f = t->slip_stiffness * fz * s;
        return f > d ? d : (f < -d ? -d : f);
    }
    case PT_SLIP_MAGIC: return magic(t, d, s);
    case PT_SLIP_NONE: break;
    }
    return s > 0.0 ? d : (s < 0.0 ? -d : 0.0);
}

typedef struct tyre_at {
    const pt_tyre_def *t;
} tyre_at;

/* the normalised curve (peak 1) at slip s */
static double magic_unit(double s, void *user) { return magic(((const tyre_at *)user)->t, 1.0, s); }

void pt_tyre_peak(const pt_tyre_def *t, double mu, double fz, double *force, double *slip)
{
    double d = mu * fz;
    if (t->slip_model == PT_SLIP_LINEAR) {
        if (force) *force = d;
        if (slip) *slip = mu / t->slip_stiffness;
        return;
    }
    if (t->slip_model != PT_SLIP_MAGIC) {
        if (force) *force = d;
        if (slip) *slip = 0.0;
        return;
    }
    /* golden-section search of the first maximum on (0, 1] (unimodal on the rising part) */
    double lo = 0.0, hi = 1.0;
    tyre_at at = {t};
    double s = pt_golden_section_(magic_unit, &at, 1, 80, &lo, &hi, NULL, NULL);
    if (force) *force = magic(t, d, s);
    if (slip) *slip = s;
}

pt_status pt_tyre_slip_for_force(const pt_tyre_def *t, double mu, double f, double fz, double *slip)
{
    double fp, sp;
    pt_tyre_peak(t, mu, fz, &fp, &sp);
    if (f >= fp || fz <= 0.0) {
        *slip = sp;
        return f <= fp && fz > 0.0 ? PT_OK : PT_ERR_INFEASIBLE;
    }
    if (f <= 0.0) {
        *slip = 0.0;
        return PT_OK;
    }
    if (t->slip_model == PT_SLIP_LINEAR) {
        *slip = f / (t->slip_stiffness * fz);
        return PT_OK;
    }
    if (t->slip_model != PT_SLIP_MAGIC) {
        *slip = 0.0;
        return PT_OK;
    }
    double lo = 0.0, hi = sp;
    for (int i = 0; i < 60; i++) {
        double mid = 0.5 * (lo + hi);
        if (magic(t, mu * fz, mid) < f)
            lo = mid;
        else
            hi = mid;
    }
    *slip = 0.5 * (lo + hi);
    return PT_OK;
}
