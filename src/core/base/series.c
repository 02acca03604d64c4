/* series.c - validated time series (driving cycles) and their statistics.
 *
 * Invariant after create: n >= 2, times finite and strictly increasing, speeds finite and
 * non-negative and at most 1000 km/h (PTI_SERIES_MAX_SPEED_MPS), grades finite with |grade| <= 1
 * (100 %).
 *
 * Statistics (see docs/models/cycles.md):
 *   distance      = sum over intervals of (v[i] + v[i+1]) / 2 * dt    (trapezoid)
 *   a_i           = (v[i+1] - v[i]) / dt                              (forward difference)
 *   PKE           = sum of max(0, v[i+1]^2 - v[i]^2) / distance       [m/s^2]
 *   RMS accel     = sqrt(sum a_i^2 dt / duration)
 *   idle          = intervals whose both ends are below the stop speed
 *   stops         = moving intervals followed by a sample at standstill
 */
#include "pt/pt_series.h"
#include "pt/pt_alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* no road vehicle reaches 1000 km/h: a faster sample is a unit or column mistake */
#define PTI_SERIES_MAX_SPEED_MPS (1000.0 / 3.6)

static pt_status fail_at(pt_diag *diag, pt_status st, const char *name, int i, const char *reason,
                         double got, const char *expected)
{
    pt_diag_fail_value(diag, st, NULL, reason, got, expected);
    pt_diag_set_field_index(diag, name, i, NULL);
    return st;
}

/* The checks pt_series_create documents, on the caller's arrays. */
static pt_status series_check(int n, const double *time_s, const double *speed_mps, const double *grade,
                              pt_diag *diag)
{
    if (n < 2)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "time_s", "a cycle needs at least two samples",
                                  (double)n, ">= 2 samples");
    if (!time_s || !speed_mps) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL data", NULL);
    for (int i = 0; i < n; i++) {
        if (!isfinite(time_s[i]))
            return fail_at(diag, PT_ERR_NOT_FINITE, "time_s", i, "must be a finite number", time_s[i],
                           "finite");
        if (i > 0 && !(time_s[i] > time_s[i - 1]))
            return fail_at(diag, PT_ERR_NOT_MONOTONIC, "time_s", i,
                           "time must increase strictly from sample to sample", time_s[i],
                           "a time after the previous sample");
        if (!isfinite(speed_mps[i]))
            return fail_at(diag, PT_ERR_NOT_FINITE, "speed_mps", i, "must be a finite number",
                           speed_mps[i], "finite");
        if (speed_mps[i] < 0.0)
            return fail_at(diag, PT_ERR_OUT_OF_RANGE, "speed_mps", i, "speed must not be negative",
                           speed_mps[i], ">= 0");
        if (speed_mps[i] > PTI_SERIES_MAX_SPEED_MPS)
            return fail_at(diag, PT_ERR_OUT_OF_RANGE, "speed_mps", i, "speed beyond 1000 km/h",
                           speed_mps[i], "<= 1000 km/h");
        if (grade && !isfinite(grade[i]))
            return fail_at(diag, PT_ERR_NOT_FINITE, "grade", i, "must be a finite number", grade[i],
                           "finite");
        if (grade && fabs(grade[i]) > 1.0)
            return fail_at(diag, PT_ERR_OUT_OF_RANGE, "grade", i,
                           "grade steeper than 100 % (the rise exceeds the run)", grade[i],
                           "-1 <= grade <= 1");
    }
    return PT_OK;
}

pt_status pt_series_adopt(int n, double *time_s, double *speed_mps, double *grade, pt_series **out,
                          pt_diag *diag)
{
    pt_status st = out ? PT_OK : pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "output pointer is NULL", NULL);
    if (st == PT_OK) {
        *out = NULL;
        st = series_check(n, time_s, speed_mps, grade, diag);
    }
    pt_series *s = st == PT_OK ? pt_calloc(1, sizeof *s) : NULL;
    double *g = st == PT_OK && !grade ? pt_calloc((size_t)n, sizeof *g) : grade;
    if (st == PT_OK && (!s || !g)) st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    if (st != PT_OK) {
        pt_free(s);
        if (g != grade) pt_free(g);
        pt_free(time_s);
        pt_free(speed_mps);
        pt_free(grade);
        return st;
    }
    s->n = n;
    s->time_s = time_s;
    s->speed_mps = speed_mps;
    s->grade = g;
    s->has_grade = grade != NULL;
    *out = s;
    return PT_OK;
}

pt_status pt_series_create(int n, const double *time_s, const double *speed_mps,
                           const double *grade, pt_series **out, pt_diag *diag)
{
    if (!out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "output pointer is NULL", NULL);
    *out = NULL;
    pt_status st = series_check(n, time_s, speed_mps, grade, diag);
    if (st != PT_OK) return st;
    size_t bytes = (size_t)n * sizeof(double);
    double *t = pt_malloc(bytes), *v = pt_malloc(bytes), *g = grade ? pt_malloc(bytes) : NULL;
    if (!t || !v || (grade && !g)) {
        pt_free(t);
        pt_free(v);
        pt_free(g);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    memcpy(t, time_s, bytes);
    memcpy(v, speed_mps, bytes);
    if (grade) memcpy(g, grade, bytes);
    return pt_series_adopt(n, t, v, g, out, diag);
}

void pt_series_destroy(pt_series *s)
{
    if (!s) return;
    pt_free(s->time_s);
    pt_free(s->speed_mps);
    pt_free(s->grade);
    pt_free(s);
}

double pt_series_duration_s(const pt_series *s) { return s->time_s[s->n - 1] - s->time_s[0]; }

pt_status pt_cycle_stats_compute(const pt_series *c, pt_cycle_stats *out)
{
    if (!c || !out) return PT_ERR_INVALID_ARG;
    memset(out, 0, sizeof *out);
    const double stop = PT_CYCLE_STOP_SPEED_MPS, accel_band = 0.1;
    double dist = 0.0, moving_time = 0.0, idle_time = 0.0, pke = 0.0, a2 = 0.0;
    double acc_t = 0.0, dec_t = 0.0, cruise_t = 0.0, acc_sum = 0.0, dec_sum = 0.0;
    double vmax = c->speed_mps[0], amax = 0.0, dmax = 0.0;
    double gmin = c->grade[0], gmax = c->grade[0];
    int stops = 0;
    for (int i = 0; i + 1 < c->n; i++) {
        double dt = c->time_s[i + 1] - c->time_s[i];
        double v0 = c->speed_mps[i], v1 = c->speed_mps[i + 1];
        double a = (v1 - v0) / dt;
        dist += 0.5 * (v0 + v1) * dt;
        if (v1 > vmax) vmax = v1;
        if (c->grade[i + 1] > gmax) gmax = c->grade[i + 1];
        if (c->grade[i + 1] < gmin) gmin = c->grade[i + 1];
        if (a > amax) amax = a;
        if (-a > dmax) dmax = -a;
        a2 += a * a * dt;
        if (v1 * v1 > v0 * v0) pke += v1 * v1 - v0 * v0;
        if (v0 < stop && v1 < stop) {
            idle_time += dt;
            continue;
        }
        moving_time += dt;
        if (v1 < stop) stops++;
        if (a > accel_band) {
            acc_t += dt;
            acc_sum += a * dt;
        } else if (a < -accel_band) {
            dec_t += dt;
            dec_sum += -a * dt;
        } else {
            cruise_t += dt;
        }
    }
    double dur = pt_series_duration_s(c);
    out->duration_s = dur;
    out->distance_m = dist;
    out->mean_speed_mps = dist / dur;
    out->mean_running_speed_mps = moving_time > 0.0 ? dist / moving_time : 0.0;
    out->max_speed_mps = vmax;
    out->max_accel_mps2 = amax;
    out->max_decel_mps2 = dmax;
    out->mean_accel_mps2 = acc_t > 0.0 ? acc_sum / acc_t : 0.0;
    out->mean_decel_mps2 = dec_t > 0.0 ? dec_sum / dec_t : 0.0;
    out->idle_fraction = idle_time / dur;
    out->accel_fraction = acc_t / dur;
    out->decel_fraction = dec_t / dur;
    out->cruise_fraction = cruise_t / dur;
    out->stops = stops;
    out->positive_kinetic_energy_mps2 = dist > 0.0 ? pke / dist : 0.0;
    out->rms_accel_mps2 = sqrt(a2 / dur);
    out->max_grade = gmax;
    out->min_grade = gmin;
    return PT_OK;
}

void pt_series_eval(const pt_series *s, double t, int *hint, double *speed_mps, double *grade)
{
    int n = s->n, i = hint ? *hint : 0;
    if (t <= s->time_s[0]) {
        i = 0;
        t = s->time_s[0];
    } else if (t >= s->time_s[n - 1]) {
        i = n - 2;
        t = s->time_s[n - 1];
    } else {
        if (i < 0 || i > n - 2) i = 0;
        if (!(t >= s->time_s[i] && t <= s->time_s[i + 1])) {
            if (i < n - 2 && t > s->time_s[i + 1] && t <= s->time_s[i + 2]) {
                i++;
            } else {
                int lo = 0, hi = n - 2;
                while (lo < hi) {
                    int mid = lo + (hi - lo + 1) / 2;
                    if (s->time_s[mid] <= t)
                        lo = mid;
                    else
                        hi = mid - 1;
                }
                i = lo;
            }
        }
    }
    if (hint) *hint = i;
    double w = (t - s->time_s[i]) / (s->time_s[i + 1] - s->time_s[i]);
    if (speed_mps) *speed_mps = s->speed_mps[i] + w * (s->speed_mps[i + 1] - s->speed_mps[i]);
    if (grade) *grade = s->grade[i] + w * (s->grade[i + 1] - s->grade[i]);
}
