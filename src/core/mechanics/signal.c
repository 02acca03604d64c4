/* signal.c - the input signals of a mechanics network: constant, step, ramp, sine, pulse,
 * table, sum and product.
 *
 * Each signal is a function of time with a known set of break times (where it or its
 * derivative jumps): the simulation stops the integrator on each of them so that no step
 * straddles a discontinuity, and writes both sides there. The value at a break time is the
 * right limit (a step is `height` for t >= start); `left` asks for the left limit. Sums and
 * products refer to earlier signals only, so one pass in index order evaluates them all; the
 * product's derivative follows the product rule.
 */
#include "mech_internal.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stddef.h>

pt_signal_def pt_signal_def_default(pt_signal_kind kind)
{
    pt_signal_def d = {0};
    d.kind = kind;
    d.duration_s = 1.0;
    d.width_pct = 50.0;
    d.period_s = 1.0;
    d.extrapolation = PT_EXTRAP_HOLD;
    return d;
}

static pt_status bad(pt_diag *diag, pt_status st, const char *name, const char *key, const char *reason,
                     const char *expected, double got)
{
    pt_diag_fail_value(diag, st, key, reason, got, expected);
    pt_diag_prefix_field(diag, name);
    return st;
}

pt_status pti_signal_check(const pt_signal_def *d, int n_before, const char *name, pt_diag *diag)
{
    const double scalars[] = {d->offset, d->start_s, d->height, d->duration_s, d->amplitude,
                              d->freq_hz, d->phase_rad, d->width_pct, d->period_s};
    const char *keys[] = {"offset", "start_s", "height", "duration_s", "amplitude",
                          "freq_hz", "phase_rad", "width_pct", "period_s"};
    for (int i = 0; i < 9; i++)
        if (!isfinite(scalars[i]))
            return bad(diag, PT_ERR_NOT_FINITE, name, keys[i], "must be a finite number", "finite", scalars[i]);
    switch (d->kind) {
    case PT_SIGNAL_CONSTANT:
    case PT_SIGNAL_STEP:
    case PT_SIGNAL_SINE:
        break;
    case PT_SIGNAL_RAMP:
        if (!(d->duration_s > 0.0))
            return bad(diag, PT_ERR_OUT_OF_RANGE, name, "duration_s", "must be positive", "> 0", d->duration_s);
        break;
    case PT_SIGNAL_PULSE:
        if (!(d->period_s > 0.0))
            return bad(diag, PT_ERR_OUT_OF_RANGE, name, "period_s", "must be positive", "> 0", d->period_s);
        if (!(d->width_pct > 0.0 && d->width_pct <= 100.0))
            return bad(diag, PT_ERR_OUT_OF_RANGE, name, "width_pct", "out of range", "0 < width_pct <= 100",
                       d->width_pct);
        break;
    case PT_SIGNAL_TABLE:
        if (d->n_points < 2 || !d->table_t_s || !d->table_y)
            return bad(diag, PT_ERR_SIZE, name, "points", "needs at least two points", ">= 2",
                       (double)d->n_points);
        for (int i = 0; i < d->n_points; i++) {
            if (!isfinite(d->table_t_s[i]) || !isfinite(d->table_y[i])) {
                pt_diag_fail(diag, PT_ERR_NOT_FINITE, "", "must be finite", "finite");
                pt_diag_set_field_index(diag, "points", i, "");
                pt_diag_prefix_field(diag, name);
                return PT_ERR_NOT_FINITE;
            }
            if (i > 0 && !(d->table_t_s[i] > d->table_t_s[i - 1])) {
                pt_diag_fail_value(diag, PT_ERR_NOT_MONOTONIC, "", "times must be strictly increasing",
                                   d->table_t_s[i], "strictly increasing");
                pt_diag_set_field_index(diag, "points", i, "");
                pt_diag_prefix_field(diag, name);
                return PT_ERR_NOT_MONOTONIC;
            }
        }
        if (d->extrapolation != PT_EXTRAP_HOLD && d->extrapolation != PT_EXTRAP_LINEAR &&
            d->extrapolation != PT_EXTRAP_PERIODIC)
            return bad(diag, PT_ERR_INVALID_ARG, name, "extrapolation", "unknown extrapolation",
                       "hold, linear or periodic", (double)d->extrapolation);
        break;
    case PT_SIGNAL_SUM:
    case PT_SIGNAL_PRODUCT:
        if (d->n_terms < 1 || d->n_terms > PT_SIGNAL_MAX_TERMS)
            return bad(diag, PT_ERR_SIZE, name, "terms", "needs 1 to 8 terms", "1..8", (double)d->n_terms);
        for (int i = 0; i < d->n_terms; i++)
            if (d->terms[i] < 0 || d->terms[i] >= n_before) {
                pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "", "must name a signal defined before this one",
                                   (double)d->terms[i], "an earlier signal");
                pt_diag_set_field_index(diag, "terms", i, "");
                pt_diag_prefix_field(diag, name);
                return PT_ERR_INVALID_ARG;
            }
        break;
    default:
        return bad(diag, PT_ERR_INVALID_ARG, name, "type", "unknown signal type", NULL, (double)d->kind);
    }
    return PT_OK;
}

/* table value and slope at t (left: the segment ending at t when t is a point) */
static void table_eval(const pti_signal *s, double t, int left, double *v, double *dv)
{
    const double *x = s->t, *y = s->y;
    int n = s->def.n_points;
    double t0 = x[0], t1 = x[n - 1];
    if (s->def.extrapolation == PT_EXTRAP_PERIODIC) {
        double p = t1 - t0;
        double u = fmod(t - t0, p);
        if (u < 0.0) u += p;
        if (left && u == 0.0) u = p;
        t = t0 + u;
    } else if (t < t0 || t > t1 || (left && t == t0) || (!left && t == t1)) {
        int lo = t <= t0 ? 0 : n - 2;
        double slope = (y[lo + 1] - y[lo]) / (x[lo + 1] - x[lo]);
        if (s->def.extrapolation == PT_EXTRAP_HOLD) {
            *v = t <= t0 ? y[0] : y[n - 1];
            *dv = 0.0;
        } else {
            double tr = t <= t0 ? t0 : t1;
            *v = (t <= t0 ? y[0] : y[n - 1]) + slope * (t - tr);
            *dv = slope;
        }
        return;
    }
    /* segment i with x[i] <= t < x[i+1] (left: x[i] < t <= x[i+1]) */
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (left ? x[mid] < t : x[mid] <= t) lo = mid;
        else hi = mid;
    }
    double slope = (y[lo + 1] - y[lo]) / (x[lo + 1] - x[lo]);
    *v = y[lo] + slope * (t - x[lo]);
    *dv = slope;
}

void pti_signals_eval(const pti_signal *sig, int n, double t, int left, double *val, double *der)
{
    for (int k = 0; k < n; k++) {
        const pt_signal_def *d = &sig[k].def;
        double v = 0.0, dv = 0.0;
        int on = left ? t > d->start_s : t >= d->start_s;
        switch (d->kind) {
        case PT_SIGNAL_CONSTANT:
            break;
        case PT_SIGNAL_STEP:
            v = on ? d->height : 0.0;
            break;
        case PT_SIGNAL_RAMP: {
            double u = (t - d->start_s) / d->duration_s;
            int rising = left ? (u > 0.0 && u <= 1.0) : (u >= 0.0 && u < 1.0);
            v = d->height * (u <= 0.0 ? 0.0 : u >= 1.0 ? 1.0 : u);
            dv = rising ? d->height / d->duration_s : 0.0;
            break;
        }
        case PT_SIGNAL_SINE:
            if (on) {
                double w = 2.0 * PT_PI * d->freq_hz;
                double arg = w * (t - d->start_s) + d->phase_rad;
                v = d->amplitude * sin(arg);
                if (der) dv = d->amplitude * w * cos(arg);
            }
            break;
        case PT_SIGNAL_PULSE:
            if (on) {
                double u = fmod(t - d->start_s, d->period_s);
                double w = d->width_pct / 100.0 * d->period_s;
                if (left && u == 0.0) u = d->period_s;
                int high = left ? (u > 0.0 && u <= w) : u < w;
                v = high ? d->amplitude : 0.0;
            }
            break;
        case PT_SIGNAL_TABLE:
            table_eval(&sig[k], t, left, &v, &dv);
            break;
        case PT_SIGNAL_SUM:
            for (int i = 0; i < d->n_terms; i++) {
                v += val[d->terms[i]];
                if (der) dv += der[d->terms[i]];
            }
            break;
        case PT_SIGNAL_PRODUCT:
            v = 1.0;
            for (int i = 0; i < d->n_terms; i++) {
                double f = val[d->terms[i]];
                if (der) dv = dv * f + v * der[d->terms[i]];
                v *= f;
            }
            break;
        }
        val[k] = d->offset + v;
        if (der) der[k] = dv;
    }
}

/* the first break of one signal after t (strictly, by more than eps) */
static double next_break(const pti_signal *s, double t, double eps)
{
    const pt_signal_def *d = &s->def;
    switch (d->kind) {
    case PT_SIGNAL_STEP:
    case PT_SIGNAL_SINE:
        return d->start_s > t + eps ? d->start_s : HUGE_VAL;
    case PT_SIGNAL_RAMP:
        if (d->start_s > t + eps) return d->start_s;
        return d->start_s + d->duration_s > t + eps ? d->start_s + d->duration_s : HUGE_VAL;
    case PT_SIGNAL_PULSE: {
        if (d->start_s > t + eps) return d->start_s;
        double w = d->width_pct / 100.0 * d->period_s;
        double k = floor((t - d->start_s) / d->period_s);
        for (int i = 0; i < 3; i++, k += 1.0) {
            double p0 = d->start_s + k * d->period_s;
            if (p0 > t + eps) return p0;
            if (w < d->period_s && p0 + w > t + eps) return p0 + w;
        }
        return HUGE_VAL;
    }
    case PT_SIGNAL_TABLE: {
        int n = d->n_points;
        double t0 = s->t[0], t1 = s->t[n - 1], shift = 0.0;
        if (d->extrapolation == PT_EXTRAP_PERIODIC) {
            double p = t1 - t0;
            shift = floor((t - t0) / p) * p;
            for (int rep = 0; rep < 2; rep++, shift += p)
                for (int i = 0; i < n; i++)
                    if (s->t[i] + shift > t + eps) return s->t[i] + shift;
            return HUGE_VAL;
        }
        for (int i = 0; i < n; i++)
            if (s->t[i] > t + eps) return s->t[i];
        return HUGE_VAL;
    }
    default:
        return HUGE_VAL;
    }
}

double pti_signals_next_break(const pti_signal *sig, int n, double t)
{
    double eps = 1e-12 * (1.0 + fabs(t));
    double best = HUGE_VAL;
    for (int k = 0; k < n; k++) {
        double b = next_break(&sig[k], t, eps);
        if (b < best) best = b;
    }
    return best;
}

double pti_signals_time_scale(const pti_signal *sig, int n)
{
    double h = HUGE_VAL;
    for (int k = 0; k < n; k++) {
        const pt_signal_def *d = &sig[k].def;
        double hk = HUGE_VAL;
        if (d->kind == PT_SIGNAL_SINE && d->freq_hz > 0.0 && d->amplitude != 0.0) hk = 1.0 / (16.0 * d->freq_hz);
        if (d->kind == PT_SIGNAL_RAMP) hk = d->duration_s / 4.0;
        if (d->kind == PT_SIGNAL_PULSE) {
            double w = d->width_pct / 100.0 * d->period_s, off = d->period_s - w;
            hk = (off > 0.0 && off < w ? off : w) / 4.0;
        }
        if (d->kind == PT_SIGNAL_TABLE)
            for (int i = 1; i < d->n_points; i++) hk = fmin(hk, (sig[k].t[i] - sig[k].t[i - 1]) / 2.0);
        h = fmin(h, hk);
    }
    return h;
}
