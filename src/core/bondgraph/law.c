/* law.c - the constitutive laws of R and C elements (pt_bg_law): the effort and its slope at a
 * flow or displacement, and the energy a nonlinear C stores. Every user of a law (the state
 * function, the linearisation, the energy balance, the printed equations) goes through these.
 */
#include "bg_internal.h"

#include <math.h>
#include <string.h>

static const char *const law_names[PT_BG_LAW_COUNT_] = {"linear", "coulomb", "quadratic", "cubic", "table"};

pt_status pt_bg_law_from_name(const char *name, pt_bg_law_kind *kind)
{
    int k = pti_bg_name_index(law_names, PT_BG_LAW_COUNT_, name);
    if (k < 0) return PT_ERR_UNKNOWN_KEY;
    *kind = (pt_bg_law_kind)k;
    return PT_OK;
}

const char *pt_bg_law_name(pt_bg_law_kind kind)
{
    return kind >= 0 && kind < PT_BG_LAW_COUNT_ ? law_names[kind] : "?";
}

/* the table segment used at v: i with v[i] <= v < v[i+1], the end segments beyond the ends */
static int segment(const pt_bg_law *law, double v)
{
    int lo = 0, hi = law->n_points - 1;
    if (v <= law->v[0]) return 0;
    if (v >= law->v[hi]) return hi - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (law->v[mid] <= v)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

double pt_bg_law_effort(const pt_bg_law *law, double k, double v, double *slope)
{
    double e, de;
    switch (law->kind) {
    case PT_BG_LAW_COULOMB: {
        double th = tanh(v / law->b);
        e = law->a * th + k * v;
        de = law->a * (1.0 - th * th) / law->b + k;
        break;
    }
    case PT_BG_LAW_QUADRATIC:
        e = law->a * v * fabs(v) + k * v;
        de = 2.0 * law->a * fabs(v) + k;
        break;
    case PT_BG_LAW_CUBIC:
        e = k * v + law->a * v * v * v;
        de = k + 3.0 * law->a * v * v;
        break;
    case PT_BG_LAW_TABLE: {
        int i = segment(law, v);
        de = (law->e[i + 1] - law->e[i]) / (law->v[i + 1] - law->v[i]);
        e = law->e[i] + de * (v - law->v[i]);
        break;
    }
    default:
        e = k * v;
        de = k;
    }
    if (slope) *slope = de;
    return e;
}

/* the integral of the law from 0 to q (the energy a C stores at displacement q) */
double pti_bg_law_energy(const pt_bg_law *law, double k, double q)
{
    switch (law->kind) {
    case PT_BG_LAW_CUBIC: return 0.5 * k * q * q + 0.25 * law->a * q * q * q * q;
    case PT_BG_LAW_TABLE: {
        /* piecewise linear: the trapezoids between 0, the points in between and q (exact) */
        double lo = fmin(0.0, q), hi = fmax(0.0, q), sum = 0.0, x = lo;
        double ex = pt_bg_law_effort(law, k, x, NULL);
        for (int i = 0; i < law->n_points; i++) {
            if (!(law->v[i] > x && law->v[i] < hi)) continue;
            double ei = pt_bg_law_effort(law, k, law->v[i], NULL);
            sum += 0.5 * (ex + ei) * (law->v[i] - x);
            x = law->v[i], ex = ei;
        }
        sum += 0.5 * (ex + pt_bg_law_effort(law, k, hi, NULL)) * (hi - x);
        return q >= 0.0 ? sum : -sum;
    }
    default: return 0.5 * k * q * q;
    }
}
