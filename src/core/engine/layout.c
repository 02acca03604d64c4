/* layout.c - the engine built from its def: geometry, two-mass rod, crank layout and firing
 * order, multi-cylinder torque, and the shaking forces and moments of the reciprocating masses.
 *
 * Layout (MODELS.md 2.5): cylinder i has a crank throw at angle alpha_i and its axis at angle
 * beta_i from the vertical (inline 0; V: cylinders 1..n/2 on the left bank at -V/2, the rest on
 * the right bank at +V/2; boxer: -90 and +90 deg). Its local crank angle is
 * theta_i = theta + alpha_i - beta_i, so its TDCs fall at theta = beta_i - alpha_i (mod 360 deg).
 * Walking along the firing order, each cylinder fires at its first TDC after the previous one;
 * the firing order matches the crank when the whole order fits in one cycle (720 deg for four
 * strokes, 360 for two). Phases are measured from the first cylinder of the order.
 * Default cranks: inline 1..6 and boxer 2, 4, 6 the standard balanced cranks, a 90-deg V8 the
 * cross-plane crank (pins 0, 90, 270, 180 deg); otherwise throws designed for even firing in the
 * given order, alpha_i = beta_i - psi_i with psi = k 720/n.
 *
 * Shaking (Taylor vol. 2 ch. 8; MODELS.md 2.5): each cylinder's reciprocating mass gives along
 * its axis a primary force m r w^2 cos theta_i and a secondary m r w^2 lambda cos 2 theta_i;
 * forces add as vectors in the plane normal to the crank, moments are taken about the middle of
 * the crank with cylinders at a pitch along it (V pairs share a position on their pin; a boxer's
 * right bank is staggered by half a pitch).
 */
#include "pt/pt_engine.h"
#include "pt/pt_units.h"

#include <math.h>
#include <string.h>

#define DEG (PT_PI / 180.0)
#define TWO_PI (2.0 * PT_PI)

static double wrap(double a, double period)
{
    double r = fmod(a, period);
    if (r < 0.0) r += period;
    if (r >= period - 1e-12) r = 0.0;
    return r;
}

static void default_firing_order(const pt_engine_def *d, int *fo)
{
    static const int i4[] = {1, 3, 4, 2}, i5[] = {1, 2, 4, 5, 3}, i6[] = {1, 5, 3, 6, 2, 4};
    static const int b4[] = {1, 4, 3, 2}, b6[] = {1, 6, 2, 4, 3, 5}, v8[] = {1, 5, 4, 8, 6, 3, 7, 2};
    int n = d->cylinders, h = n / 2;
    const int *src = NULL;
    if (d->layout == PT_LAYOUT_INLINE) src = n == 4 ? i4 : n == 5 ? i5 : n == 6 ? i6 : NULL;
    if (d->layout == PT_LAYOUT_BOXER) src = n == 4 ? b4 : n == 6 ? b6 : NULL;
    if (d->layout == PT_LAYOUT_V && n == 8 && fabs(d->bank_angle_rad - 90.0 * DEG) < 1e-9) src = v8;
    for (int i = 0; i < n; i++) {
        if (src)
            fo[i] = src[i];
        else if (d->layout == PT_LAYOUT_V)
            fo[i] = (i % 2 == 0) ? i / 2 + 1 : h + i / 2 + 1; /* alternate banks: 1, h+1, 2, h+2, ... */
        else
            fo[i] = i + 1;
    }
}

/* standard crank throws (deg) of common layouts; NULL when the throws follow the firing order */
static const double *standard_throws(const pt_engine_def *d)
{
    static const double i1[] = {0}, i2[] = {0, 0}, i3[] = {0, 120, 240}, i4[] = {0, 180, 180, 0},
                        i5[] = {0, 216, 144, 72, 288}, i6[] = {0, 240, 120, 120, 240, 0};
    static const double b2[] = {-90, 90}, b4[] = {-90, 90, 90, -90}, b6[] = {-90, 30, 150, 90, 210, -30};
    static const double v8[] = {0, 90, 270, 180, 0, 90, 270, 180};
    int n = d->cylinders;
    if (d->strokes != 4) return NULL;
    if (d->layout == PT_LAYOUT_INLINE) {
        const double *t[] = {NULL, i1, i2, i3, i4, i5, i6};
        return n <= 6 ? t[n] : NULL;
    }
    if (d->layout == PT_LAYOUT_BOXER) return n == 2 ? b2 : n == 4 ? b4 : n == 6 ? b6 : NULL;
    if (n == 8 && fabs(d->bank_angle_rad - 90.0 * DEG) < 1e-9) return v8;
    return NULL;
}

static double axis_angle(const pt_engine_def *d, int i)
{
    int left = i < d->cylinders / 2;
    if (d->layout == PT_LAYOUT_V) return left ? -0.5 * d->bank_angle_rad : 0.5 * d->bank_angle_rad;
    if (d->layout == PT_LAYOUT_BOXER) return left ? -0.5 * PT_PI : 0.5 * PT_PI;
    return 0.0;
}

pt_status pt_engine_layout_resolve(const pt_engine_def *d, int *fo, double *throw_rad, double *axis, double *phase,
                                   pt_diag *diag)
{
    int n = d->cylinders;
    if (n < 1 || n > PT_MAX_CYLINDERS)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.cylinders", "unsupported cylinder count",
                                  (double)n, "1 to 16");
    double cycle = d->strokes == 2 ? TWO_PI : 2.0 * TWO_PI;
    if (d->n_firing_order == n)
        memcpy(fo, d->firing_order, (size_t)n * sizeof *fo);
    else
        default_firing_order(d, fo);
    int seen[PT_MAX_CYLINDERS + 1] = {0};
    for (int k = 0; k < n; k++) {
        if (fo[k] < 1 || fo[k] > n || seen[fo[k]]) {
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL, "the firing order must list every cylinder once",
                               (double)fo[k], "each of 1..cylinders once");
            pt_diag_set_field_index(diag, "engine.firing_order", k, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
        seen[fo[k]] = 1;
    }
    for (int i = 0; i < n; i++) axis[i] = axis_angle(d, i);
    if (d->n_crank_angles == n) {
        memcpy(throw_rad, d->crank_angles_rad, (size_t)n * sizeof *throw_rad);
    } else {
        const double *std = standard_throws(d);
        for (int k = 0; k < n; k++) {
            int i = fo[k] - 1;
            throw_rad[i] = std ? std[i] * DEG : axis[i] - k * cycle / n;
        }
    }
    /* firing phases along the order */
    double prev = 0.0, first = 0.0;
    for (int k = 0; k < n; k++) {
        int i = fo[k] - 1;
        double tdc = wrap(axis[i] - throw_rad[i], TWO_PI);
        double ps;
        if (k == 0) {
            ps = tdc;
            first = tdc;
        } else {
            ps = tdc + TWO_PI * floor((prev - tdc) / TWO_PI);
            while (ps <= prev + 1e-9) ps += TWO_PI;
        }
        if (ps - first >= cycle - 1e-9) {
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL,
                               "the firing order does not match the crank layout (this cylinder cannot fire next "
                               "within one cycle)",
                               (double)fo[k], "an order that follows the crank throws, e.g. 1-3-4-2 for an inline four");
            pt_diag_set_field_index(diag, "engine.firing_order", k, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
        phase[i] = ps - first;
        prev = ps;
    }
    return PT_OK;
}

const char *const pt_engine_layout_presets[] = {"inline1", "inline2", "inline3", "inline4", "inline5", "inline6",
                                                "v6-60",   "v6-90",   "v8-cross", "v8-flat", "boxer4",  "boxer6",
                                                NULL};

pt_status pt_engine_layout_preset(const char *name, pt_engine_def *d)
{
    if (!name || !d) return PT_ERR_INVALID_ARG;
    d->n_firing_order = 0;
    d->n_crank_angles = 0;
    d->bank_angle_rad = 0.0;
    if (strncmp(name, "inline", 6) == 0 && name[6] >= '1' && name[6] <= '6' && name[7] == '\0') {
        d->layout = PT_LAYOUT_INLINE;
        d->cylinders = name[6] - '0';
    } else if (strcmp(name, "v6-60") == 0 || strcmp(name, "v6-90") == 0) {
        d->layout = PT_LAYOUT_V;
        d->cylinders = 6;
        d->bank_angle_rad = (name[3] == '6' ? 60.0 : 90.0) * DEG;
    } else if (strcmp(name, "v8-cross") == 0 || strcmp(name, "v8-flat") == 0) {
        d->layout = PT_LAYOUT_V;
        d->cylinders = 8;
        d->bank_angle_rad = 90.0 * DEG;
        if (name[3] == 'f') {
            static const int fo[] = {1, 5, 3, 7, 4, 8, 2, 6};
            static const double th[] = {0, 180, 180, 0, 0, 180, 180, 0};
            d->n_firing_order = d->n_crank_angles = 8;
            for (int i = 0; i < 8; i++) {
                d->firing_order[i] = fo[i];
                d->crank_angles_rad[i] = th[i] * DEG;
            }
        }
    } else if (strcmp(name, "boxer4") == 0 || strcmp(name, "boxer6") == 0) {
        d->layout = PT_LAYOUT_BOXER;
        d->cylinders = name[5] - '0';
    } else {
        return PT_ERR_INVALID_ARG;
    }
    d->strokes = 4;
    return PT_OK;
}

pt_status pt_engine_multi_torque(const pt_engine *e, int n, const double *t1, double *total, double *per_cyl)
{
    if (!e || !t1 || !total) return PT_ERR_INVALID_ARG;
    if (n < 8) return PT_ERR_SIZE;
    const double dth = e->cycle_rad / n;
    for (int k = 0; k < n; k++) total[k] = 0.0;
    for (int i = 0; i < e->cylinders; i++) {
        double sh = e->phase_rad[i] / dth;
        int s0 = (int)floor(sh);
        double f = sh - s0;
        if (f < 1e-9) f = 0.0;
        if (f > 1.0 - 1e-9) {
            f = 0.0;
            s0 += 1;
        }
        s0 %= n;
        double *row = per_cyl ? per_cyl + (size_t)i * (size_t)n : NULL;
        /* cylinder i at engine angle theta sees local angle theta - phase_i */
        if (f == 0.0) {
            /* whole-step shift: two contiguous runs, no wrap test per point */
            for (int k = s0; k < n; k++) total[k] += t1[k - s0];
            for (int k = 0; k < s0; k++) total[k] += t1[k - s0 + n];
            if (row) {
                for (int k = s0; k < n; k++) row[k] = t1[k - s0];
                for (int k = 0; k < s0; k++) row[k] = t1[k - s0 + n];
            }
            continue;
        }
        for (int k = 0; k < n; k++) {
            int j = k - s0;
            if (j < 0) j += n;
            int jm = j == 0 ? n - 1 : j - 1;
            double v = (1.0 - f) * t1[j] + f * t1[jm];
            total[k] += v;
            if (row) row[k] = v;
        }
    }
    return PT_OK;
}

void pt_engine_shaking(const pt_engine *e, double th, double w, double f1[2], double f2[2], double m1[2], double m2[2])
{
    double a = e->reciprocating_kg * e->crank_radius_m * w * w, lam = e->lambda;
    double F1[2] = {0, 0}, F2[2] = {0, 0}, M1[2] = {0, 0}, M2[2] = {0, 0};
    for (int i = 0; i < e->cylinders; i++) {
        double loc = th - e->phase_rad[i];
        double ex = sin(e->axis_rad[i]), ey = cos(e->axis_rad[i]), z = e->axial_m[i];
        double p = a * cos(loc), s = a * lam * cos(2.0 * loc);
        F1[0] += p * ex;
        F1[1] += p * ey;
        F2[0] += s * ex;
        F2[1] += s * ey;
        M1[0] += z * p * ey; /* pitch: vertical force times axial arm */
        M1[1] += z * p * ex; /* yaw: horizontal force times axial arm */
        M2[0] += z * s * ey;
        M2[1] += z * s * ex;
    }
    for (int k = 0; k < 2; k++) {
        if (f1) f1[k] = F1[k];
        if (f2) f2[k] = F2[k];
        if (m1) m1[k] = M1[k];
        if (m2) m2[k] = M2[k];
    }
}

void pt_engine_balance(const pt_engine *e, double w, pt_balance *o)
{
    memset(o, 0, sizeof *o);
    o->primary_force_ref_n = e->reciprocating_kg * e->crank_radius_m * w * w;
    for (int k = 0; k < 720; k++) {
        double f1[2], f2[2], m1[2], m2[2];
        pt_engine_shaking(e, k * TWO_PI / 720.0, w, f1, f2, m1, m2);
        o->primary_force_n = fmax(o->primary_force_n, hypot(f1[0], f1[1]));
        o->secondary_force_n = fmax(o->secondary_force_n, hypot(f2[0], f2[1]));
        o->primary_moment_nm = fmax(o->primary_moment_nm, hypot(m1[0], m1[1]));
        o->secondary_moment_nm = fmax(o->secondary_moment_nm, hypot(m2[0], m2[1]));
    }
}
