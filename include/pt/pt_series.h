/* pt_series.h - time series with strictly increasing, possibly uneven time; driving cycles.
 *
 * A driving cycle is a pt_series of speed (m/s) and road grade (rise/run, a fraction) against
 * time (s). Creation validates and copies; the series is immutable afterwards. Cycle statistics
 * follow the definitions in docs/models/cycles.md (trapezoidal distance, forward-difference
 * acceleration per interval).
 */
#ifndef PT_SERIES_H
#define PT_SERIES_H

#include "pt/pt_export.h"

#include "pt/pt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pt_series {
    int n;
    double *time_s;    /* n strictly increasing times */
    double *speed_mps; /* n speeds >= 0 */
    double *grade;     /* n grades (rise/run); all zero when the source had none */
    int has_grade;     /* 1 when the source gave a grade column */
} pt_series;

/* Creates a cycle from n >= 2 samples, copying the arrays. grade may be NULL (zero grade).
 * Errors: PT_ERR_SIZE (n < 2), PT_ERR_NOT_FINITE, PT_ERR_NOT_MONOTONIC (time_s[i] not above
 * time_s[i-1]), PT_ERR_OUT_OF_RANGE (negative speed, |grade| > 1), PT_ERR_NO_MEMORY.
 * The diag field is "time_s[i]", "speed_mps[i]" or "grade[i]" (0-based sample index). */
PT_API pt_status pt_series_create(int n, const double *time_s, const double *speed_mps,
                                  const double *grade, pt_series **out, pt_diag *diag);
/* As pt_series_create, but takes the arrays (allocated with pt_malloc) instead of copying them:
 * on success the series owns them, on any error they are freed. A NULL grade is zero grade. */
PT_API pt_status pt_series_adopt(int n, double *time_s, double *speed_mps, double *grade, pt_series **out,
                                 pt_diag *diag);
PT_API void pt_series_destroy(pt_series *series);

/* Duration (last minus first time), in s. */
PT_API double pt_series_duration_s(const pt_series *series);

/* Speed below which a vehicle counts as stopped in the statistics, m/s. */
#define PT_CYCLE_STOP_SPEED_MPS 0.01

typedef struct pt_cycle_stats {
    double duration_s;
    double distance_m;             /* trapezoidal integral of speed */
    double mean_speed_mps;         /* distance / duration, idle included */
    double mean_running_speed_mps; /* distance / time moving */
    double max_speed_mps;
    double max_accel_mps2;         /* largest forward-difference acceleration, >= 0 */
    double max_decel_mps2;         /* magnitude of the most negative acceleration, >= 0 */
    double mean_accel_mps2;        /* mean of the positive accelerations (time-weighted) */
    double mean_decel_mps2;        /* mean magnitude of the negative accelerations */
    double idle_fraction;          /* share of time with speed below the stop speed at both ends */
    double accel_fraction;         /* share of time accelerating (a > 0.1 m/s^2) */
    double decel_fraction;         /* share of time decelerating (a < -0.1 m/s^2) */
    double cruise_fraction;        /* share of time moving with |a| <= 0.1 m/s^2 */
    int stops;                     /* moving-to-standstill transitions */
    double positive_kinetic_energy_mps2; /* sum of positive (v[i+1]^2 - v[i]^2) / distance */
    double rms_accel_mps2;         /* sqrt(time-weighted mean of a^2) over the whole cycle */
    double max_grade;              /* largest grade */
    double min_grade;              /* smallest grade */
} pt_cycle_stats;

/* Computes the statistics of a cycle. Returns PT_ERR_INVALID_ARG for NULL pointers. */
PT_API pt_status pt_cycle_stats_compute(const pt_series *cycle, pt_cycle_stats *out);

/* Speed and grade at time t by linear interpolation (clamped outside the time range).
 * hint may be NULL; it holds the last interval index for O(1) sequential access. */
PT_API void pt_series_eval(const pt_series *series, double t_s, int *hint, double *speed_mps,
                           double *grade);

#ifdef __cplusplus
}
#endif
#endif
