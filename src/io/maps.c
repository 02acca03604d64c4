/* maps.c - component maps from CSV: engine fuel maps and full-load curves, motor efficiency
 * maps and envelopes, battery OCV / resistance tables.
 *
 * Maps are long-form tables over a full rectangular grid (the data/components format: one row
 * per grid point, ordered by the first axis then the second). The grid is recovered by taking
 * the sorted unique values of each axis and checking that every (x, y) pair appears exactly
 * once. Column names may be the data/components ones (torque_Nm, speed_rad_s, fuel_g_per_s) or
 * the SI-suffixed ones of ptsim (torque_nm, speed_radps, fuel_rate_kgps); rpm columns are
 * converted here. Each reader returns what it allocates to its caller (the vehicle loader keeps
 * a doc's maps); nothing here knows about the doc.
 */
#define _POSIX_C_SOURCE 200809L
#include "io_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int pti_csv_find(const pt_csv *c, const char *const *names)
{
    for (int i = 0; names[i]; i++) {
        int k = pt_csv_column(c, names[i]);
        if (k >= 0) return k;
    }
    return -1;
}

static pt_status map_fail_at(pt_diag *diag, const pt_csv *c, int line, int column, const char *field,
                             const char *reason, const char *expected)
{
    pt_diag_fail(diag, PT_ERR_PARSE, field, reason, expected);
    if (diag) {
        snprintf(diag->file, sizeof diag->file, "%s", c->source);
        diag->line = line;
        diag->column = column;
    }
    return PT_ERR_PARSE;
}

static pt_status map_fail(pt_diag *diag, const pt_csv *c, int line, const char *field, const char *reason,
                          const char *expected)
{
    return map_fail_at(diag, c, line, 1, field, reason, expected);
}

/* a failure at cell (row, k), with the offending number */
static pt_status cell_fail(pt_diag *diag, const pt_csv *c, int row, int k, const char *reason, const char *expected)
{
    map_fail_at(diag, c, c->row_line[row], pt_csv_cell_column(c, row, k), c->names[k], reason, expected);
    double v = pt_csv_at(c, row, k);
    if (diag && !isnan(v)) {
        diag->has_got = 1;
        diag->got_value = v;
    }
    return PT_ERR_PARSE;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* unique sorted values of column k; returns count, or -1 on allocation failure */
static int unique_axis(const pt_csv *c, int k, double scale, double **out)
{
    double *v = pt_malloc((size_t)c->nrows * sizeof *v);
    if (!v) return -1;
    for (int i = 0; i < c->nrows; i++) v[i] = pt_csv_at(c, i, k) * scale;
    qsort(v, (size_t)c->nrows, sizeof *v, cmp_double);
    int n = 0;
    for (int i = 0; i < c->nrows; i++)
        if (n == 0 || v[i] > v[n - 1]) v[n++] = v[i];
    *out = v;
    return n;
}

static int index_of(const double *axis, int n, double v)
{
    int lo = 0, hi = n - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (axis[mid] == v) return mid;
        if (axis[mid] < v)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

/* Builds a grid from columns (kx, ky) with scales; value converts a row to the stored value.
 * The axes and values go into one allocation, *block (= out->x), owned by the caller. */
typedef double (*row_value_fn)(const pt_csv *c, int row, const int *cols, double speed_scale);

static pt_status build_grid(const pt_csv *c, int kx, double sx, int ky, double sy, row_value_fn value,
                            const int *cols, pt_grid *out, double **block, pt_diag *diag)
{
    double *x = NULL, *y = NULL, *all = NULL;
    char *seen = NULL;
    int nx = unique_axis(c, kx, sx, &x);
    int ny = nx < 0 ? -1 : unique_axis(c, ky, sy, &y);
    if (nx < 0 || ny < 0) goto oom;
    if (nx < 2 || ny < 2) {
        pt_free(x);
        pt_free(y);
        return map_fail(diag, c, c->row_line[0], "", "a map needs at least 2 values on each axis", ">= 2 x 2 grid");
    }
    if ((long)nx * ny != c->nrows) {
        pt_free(x);
        pt_free(y);
        map_fail(diag, c, c->row_line[0], "", "the rows do not form a full rectangular grid", NULL);
        if (diag) {
            char got[96];
            snprintf(got, sizeof got, "%d rows for %d x %d axis values", c->nrows, nx, ny);
            pt_diag_set_got_text(diag, got);
        }
        return PT_ERR_PARSE;
    }
    all = pt_malloc(((size_t)nx + (size_t)ny + (size_t)nx * (size_t)ny) * sizeof *all);
    seen = pt_calloc((size_t)nx * (size_t)ny, 1);
    if (!all || !seen) goto oom;
    double *z = all + nx + ny;
    for (int r = 0; r < c->nrows; r++) {
        int i = index_of(x, nx, pt_csv_at(c, r, kx) * sx);
        int j = index_of(y, ny, pt_csv_at(c, r, ky) * sy);
        double v = value(c, r, cols, sx);
        if (i < 0 || j < 0 || seen[i * ny + j] || !isfinite(v)) {
            pt_status e;
            if (i < 0 || j < 0) /* an empty axis cell (NaN) is not found on the axis */
                e = map_fail_at(diag, c, c->row_line[r], pt_csv_cell_column(c, r, i < 0 ? kx : ky),
                                c->names[i < 0 ? kx : ky], "axis value missing", "a number");
            else if (!isfinite(v))
                e = map_fail_at(diag, c, c->row_line[r], pt_csv_cell_column(c, r, cols[0]), c->names[cols[0]],
                                "map value missing or not finite", "a finite number");
            else {
                e = map_fail(diag, c, c->row_line[r], c->names[kx], "grid point listed twice", "each point once");
                if (diag) {
                    char got[96];
                    snprintf(got, sizeof got, "%s %.10g, %s %.10g again", c->names[kx], pt_csv_at(c, r, kx),
                             c->names[ky], pt_csv_at(c, r, ky));
                    pt_diag_set_got_text(diag, got);
                }
            }
            pt_free(seen);
            pt_free(x);
            pt_free(y);
            pt_free(all);
            return e;
        }
        seen[i * ny + j] = 1;
        z[i * ny + j] = v;
    }
    pt_free(seen);
    memcpy(all, x, (size_t)nx * sizeof *all);
    memcpy(all + nx, y, (size_t)ny * sizeof *all);
    pt_free(x);
    pt_free(y);
    out->nx = nx;
    out->ny = ny;
    out->x = all;
    out->y = all + nx;
    out->z = z;
    *block = all;
    return PT_OK;
oom:
    pt_free(seen);
    pt_free(x);
    pt_free(y);
    pt_free(all);
    return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
}

static const char *const speed_radps_names[] = {"speed_radps", "speed_rad_s", NULL};
static const char *const speed_rpm_names[] = {"speed_rpm", NULL};
static const char *const torque_names[] = {"torque_nm", "torque_Nm", NULL};

/* speed column in rad/s: prefers the rad/s column, else converts rpm */
static int speed_column(const pt_csv *c, double *scale)
{
    int k = pti_csv_find(c, speed_radps_names);
    *scale = 1.0;
    if (k < 0) {
        k = pti_csv_find(c, speed_rpm_names);
        *scale = PT_PI / 30.0;
    }
    return k;
}

/* every speed of column ks (scale ss to rad/s) at most PT_MAX_SPEED_RPM */
static pt_status check_speeds(const pt_csv *c, int ks, double ss, pt_diag *diag)
{
    for (int r = 0; r < c->nrows; r++)
        if (pt_csv_at(c, r, ks) * ss > pt_rpm_to_radps(PT_MAX_SPEED_RPM))
            return cell_fail(diag, c, r, ks, "speed beyond 100000 rpm", "<= 100000 rpm");
    return PT_OK;
}

/* fuel rates or BSFC: none negative, not all zero (an empty cell is left to build_grid) */
static pt_status check_fuel_values(const pt_csv *c, int k, pt_diag *diag)
{
    int any = 0;
    for (int r = 0; r < c->nrows; r++) {
        double v = pt_csv_at(c, r, k);
        if (v < 0.0) return cell_fail(diag, c, r, k, "fuel must not be negative", ">= 0");
        any |= v > 0.0;
    }
    if (!any)
        return map_fail_at(diag, c, c->row_line[0], pt_csv_cell_column(c, 0, k), c->names[k],
                           "every fuel value is zero: the engine would burn nothing", "some values > 0");
    return PT_OK;
}

static double fuel_gps_value(const pt_csv *c, int r, const int *cols, double sx)
{
    (void)sx;
    return pt_csv_at(c, r, cols[0]) * 1e-3;
}
static double fuel_kgps_value(const pt_csv *c, int r, const int *cols, double sx)
{
    (void)sx;
    return pt_csv_at(c, r, cols[0]);
}
/* BSFC (g/kWh) x power -> kg/s; zero fuel where power <= 0 */
static double fuel_from_bsfc(const pt_csv *c, int r, const int *cols, double sx)
{
    double bsfc = pt_csv_at(c, r, cols[0]);
    double p_w = pt_csv_at(c, r, cols[1]) * sx * pt_csv_at(c, r, cols[2]);
    if (p_w <= 0.0) return 0.0;
    return bsfc * 1e-3 * p_w / PT_J_PER_KWH;
}

static pt_status missing_cols(pt_diag *diag, const pt_csv *c, const char *reason, const char *expected)
{
    return map_fail(diag, c, c->header_line > 0 ? c->header_line : 1, "header", reason, expected);
}

pt_status pti_map_fuel_csv(const pt_csv *c, pt_grid *out, double **block, pt_diag *diag)
{
    pt_status st;
    double ss;
    int ks = speed_column(c, &ss), kt = pti_csv_find(c, torque_names);
    static const char *const gps[] = {"fuel_g_per_s", "fuel_gps", NULL};
    static const char *const kgps[] = {"fuel_rate_kgps", NULL};
    static const char *const bsfc[] = {"bsfc_g_per_kwh", "bsfc_g_per_kWh", NULL};
    int cols[3] = {-1, ks, kt};
    row_value_fn fn = NULL;
    if ((cols[0] = pti_csv_find(c, gps)) >= 0)
        fn = fuel_gps_value;
    else if ((cols[0] = pti_csv_find(c, kgps)) >= 0)
        fn = fuel_kgps_value;
    else if ((cols[0] = pti_csv_find(c, bsfc)) >= 0)
        fn = fuel_from_bsfc;
    if (ks < 0 || kt < 0 || !fn) {
        st = missing_cols(diag, c, "a fuel map needs speed, torque and fuel columns",
                          "speed_rpm or speed_radps, torque_nm, fuel_g_per_s or fuel_rate_kgps or bsfc_g_per_kwh");
    } else {
        st = check_speeds(c, ks, ss, diag);
        if (st == PT_OK) st = check_fuel_values(c, cols[0], diag);
        if (st == PT_OK) st = build_grid(c, ks, ss, kt, 1.0, fn, cols, out, block, diag);
    }
    return st;
}

/* the path loaders: the file as a table, then its reader, a grid reader (out, block) or, when
 * grid is NULL, a curves reader (a, b) */
typedef pt_status (*grid_reader)(const pt_csv *c, pt_grid *out, double **block, pt_diag *diag);
typedef pt_status (*curves_reader)(const pt_csv *c, pt_curve *a, pt_curve *b, pt_diag *diag);

static pt_status read_file(const char *path, grid_reader grid, pt_grid *out, double **block, curves_reader curves,
                           pt_curve *a, pt_curve *b, pt_diag *diag)
{
    pt_csv *c;
    pt_status st = pt_csv_load(path, &c, diag);
    if (st != PT_OK) return st;
    st = grid ? grid(c, out, block, diag) : curves(c, a, b, diag);
    pt_csv_destroy(c);
    return st;
}

pt_status pti_map_read_fuel(const char *path, pt_grid *out, double **block, pt_diag *diag)
{
    return read_file(path, pti_map_fuel_csv, out, block, NULL, NULL, NULL, diag);
}

static pt_status fill_curve(const pt_csv *c, int kx, double sx, int ky, double sy, pt_curve *out, pt_diag *diag)
{
    if (c->nrows > PT_MAX_CURVE)
        return map_fail(diag, c, c->row_line[PT_MAX_CURVE], "", "too many points for a curve", "at most 64");
    if (c->nrows < 2) return map_fail(diag, c, c->row_line[0], "", "a curve needs at least two points", ">= 2");
    pt_status st = check_speeds(c, kx, sx, diag);
    if (st != PT_OK) return st;
    for (int i = 0; i < c->nrows; i++) {
        out->x[i] = pt_csv_at(c, i, kx) * sx;
        out->y[i] = pt_csv_at(c, i, ky) * sy;
        if (!isfinite(out->x[i]) || !isfinite(out->y[i]))
            return cell_fail(diag, c, i, isfinite(out->x[i]) ? ky : kx, "empty cell", "a number");
        if (i > 0 && !(out->x[i] > out->x[i - 1]))
            return cell_fail(diag, c, i, kx, "axis must be strictly increasing", "a value above the previous row");
    }
    out->n = c->nrows;
    return PT_OK;
}

pt_status pti_map_full_load_csv(const pt_csv *c, pt_curve *full_load, pt_curve *closed_throttle, pt_diag *diag)
{
    pt_status st = PT_OK;
    double ss;
    static const char *const tq[] = {"max_torque_nm", "max_torque_Nm", "torque_nm", "torque_Nm", NULL};
    static const char *const ct[] = {"closed_throttle_torque_nm", "closed_throttle_torque_Nm", NULL};
    int ks = speed_column(c, &ss), kt = pti_csv_find(c, tq), kc = pti_csv_find(c, ct);
    if (ks < 0 || kt < 0)
        st = missing_cols(diag, c, "a full-load curve needs speed and torque columns",
                          "speed_rpm or speed_radps, max_torque_nm");
    if (st == PT_OK) st = fill_curve(c, ks, ss, kt, 1.0, full_load, diag);
    if (st == PT_OK && kc >= 0 && closed_throttle) st = fill_curve(c, ks, ss, kc, 1.0, closed_throttle, diag);
    return st;
}

pt_status pt_io_load_full_load(const char *path, pt_curve *full_load, pt_curve *closed_throttle, pt_diag *diag)
{
    return read_file(path, NULL, NULL, NULL, pti_map_full_load_csv, full_load, closed_throttle, diag);
}

static double eff_value(const pt_csv *c, int r, const int *cols, double sx)
{
    (void)sx;
    return pt_csv_at(c, r, cols[0]);
}

pt_status pti_map_efficiency_csv(const pt_csv *c, pt_grid *out, double **block, pt_diag *diag)
{
    pt_status st;
    double ss;
    static const char *const eff[] = {"efficiency", NULL};
    int ks = speed_column(c, &ss), kt = pti_csv_find(c, torque_names);
    int cols[1] = {pti_csv_find(c, eff)};
    if (ks < 0 || kt < 0 || cols[0] < 0)
        st = missing_cols(diag, c, "a motor map needs speed, torque and efficiency columns",
                          "speed_rpm or speed_radps, torque_nm, efficiency");
    else if ((st = check_speeds(c, ks, ss, diag)) == PT_OK)
        st = build_grid(c, ks, ss, kt, 1.0, eff_value, cols, out, block, diag);
    return st;
}

pt_status pti_map_read_efficiency(const char *path, pt_grid *out, double **block, pt_diag *diag)
{
    return read_file(path, pti_map_efficiency_csv, out, block, NULL, NULL, NULL, diag);
}

pt_status pti_map_envelope_csv(const pt_csv *c, pt_curve *motoring, pt_curve *generating, pt_diag *diag)
{
    pt_status st = PT_OK;
    double ss;
    static const char *const mot[] = {"max_torque_nm", "max_motoring_torque_nm", "max_motoring_torque_Nm",
                                      "max_motoring_torque_peak_Nm", NULL};
    static const char *const gen[] = {"max_regen_torque_nm", "max_generating_torque_nm", "max_generating_torque_Nm",
                                      "max_generating_torque_peak_Nm", NULL};
    int ks = speed_column(c, &ss), km = pti_csv_find(c, mot), kg = pti_csv_find(c, gen);
    if (ks < 0 || km < 0)
        st = missing_cols(diag, c, "a motor envelope needs speed and maximum torque columns",
                          "speed_rpm or speed_radps, max_torque_nm");
    if (st == PT_OK) st = fill_curve(c, ks, ss, km, 1.0, motoring, diag);
    /* generating torque is stored as a magnitude (the source files give it negative) */
    if (st == PT_OK && kg >= 0 && generating) {
        st = fill_curve(c, ks, ss, kg, 1.0, generating, diag);
        for (int i = 0; st == PT_OK && i < generating->n; i++) generating->y[i] = fabs(generating->y[i]);
    }
    return st;
}

pt_status pt_io_load_motor_envelope(const char *path, pt_curve *motoring, pt_curve *generating, pt_diag *diag)
{
    return read_file(path, NULL, NULL, NULL, pti_map_envelope_csv, motoring, generating, diag);
}

pt_status pti_map_battery_csv(const pt_csv *c, double temperature_c, pt_battery_def *b, pt_diag *diag)
{
    pt_status st = PT_OK;
    static const char *const tn[] = {"temperature_c", "temperature_C", NULL};
    static const char *const socn[] = {"soc", NULL};
    static const char *const ocvn[] = {"ocv_v", "ocv_V", NULL};
    static const char *const rdn[] = {"r_discharge_ohm", NULL};
    static const char *const rcn[] = {"r_charge_ohm", NULL};
    static const char *const capn[] = {"capacity_ah", "capacity_Ah", NULL};
    int kt = pti_csv_find(c, tn), ks = pti_csv_find(c, socn), ko = pti_csv_find(c, ocvn);
    int kd = pti_csv_find(c, rdn), kc = pti_csv_find(c, rcn), ka = pti_csv_find(c, capn);
    if (ks < 0 || ko < 0 || kd < 0) {
        st = missing_cols(diag, c, "a battery table needs soc, ocv and resistance columns",
                          "soc, ocv_v, r_discharge_ohm [, r_charge_ohm, capacity_ah, temperature_c]");
        return st;
    }
    /* the temperature nearest the one asked for */
    double best_t = NAN;
    if (kt >= 0) {
        for (int r = 0; r < c->nrows; r++) {
            double t = pt_csv_at(c, r, kt);
            if (isnan(best_t) || fabs(t - temperature_c) < fabs(best_t - temperature_c)) best_t = t;
        }
    }
    int ns = b->modules_series > 0 ? b->modules_series : 1, np = b->strings_parallel > 0 ? b->strings_parallel : 1;
    pt_curve ocv = {0}, rd = {0}, rc = {0};
    double cap = 0.0;
    for (int r = 0; r < c->nrows && st == PT_OK; r++) {
        if (kt >= 0 && pt_csv_at(c, r, kt) != best_t) continue;
        if (ocv.n >= PT_MAX_CURVE) {
            st = map_fail(diag, c, c->row_line[r], "soc", "too many SOC points", "at most 64");
            break;
        }
        double soc = pt_csv_at(c, r, ks);
        if (!isfinite(soc)) {
            st = cell_fail(diag, c, r, ks, "empty cell", "a number");
            break;
        }
        if (ocv.n > 0 && !(soc > ocv.x[ocv.n - 1])) {
            st = cell_fail(diag, c, r, ks, "SOC must increase within a temperature", "a value above the previous row");
            break;
        }
        double rch = kc >= 0 ? pt_csv_at(c, r, kc) : pt_csv_at(c, r, kd);
        if (!(pt_csv_at(c, r, ko) > 0.0)) { /* NaN (an empty cell) fails too */
            st = cell_fail(diag, c, r, ko, "open-circuit voltage must be positive", "> 0 V");
            break;
        }
        if (!(pt_csv_at(c, r, kd) >= 0.0) || (kc >= 0 && !(rch >= 0.0))) {
            st = cell_fail(diag, c, r, pt_csv_at(c, r, kd) >= 0.0 ? kc : kd, "resistance must not be negative",
                           ">= 0 ohm");
            break;
        }
        ocv.x[ocv.n] = rd.x[rd.n] = rc.x[rc.n] = soc;
        ocv.y[ocv.n++] = pt_csv_at(c, r, ko) * ns;
        rd.y[rd.n++] = pt_csv_at(c, r, kd) * ns / np;
        rc.y[rc.n++] = rch * ns / np;
        if (ka >= 0) cap = pt_csv_at(c, r, ka) * np;
    }
    if (st == PT_OK && ocv.n < 2) st = map_fail(diag, c, c->row_line[0], "soc", "need at least two SOC points", ">= 2");
    if (st == PT_OK) {
        b->ocv_v = ocv;
        b->r_discharge_ohm = rd;
        b->r_charge_ohm = rc;
        if (b->capacity_ah == 0.0) b->capacity_ah = cap;
    }
    return st;
}

pt_status pt_io_load_battery(const char *path, double temperature_c, pt_battery_def *b, pt_diag *diag)
{
    pt_csv *c;
    pt_status st = pt_csv_load(path, &c, diag);
    if (st != PT_OK) return st;
    st = pti_map_battery_csv(c, temperature_c, b, diag);
    pt_csv_destroy(c);
    return st;
}
