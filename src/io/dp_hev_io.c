/* dp_hev_io.c - the reference DP problems from their data folders (pt_dp_io.h).
 *
 * parameters.json is read with cJSON (the numbers only; its text fields document the source);
 * the tables are numeric CSVs read with pt_csv. Every number the models use comes from these
 * files; nothing is written into the code except the names of files, keys and columns.
 */
#include "pt/pt_dp_io.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_io.h"

typedef struct loader {
    char dir[PT_DIAG_FILE_MAX];
    char path[PT_DIAG_FILE_MAX];
    char file[64]; /* the JSON file being read */
    pt_diag *diag;
} loader;

static pt_status fail_in(loader *L, const char *file, pt_status st, const char *field, const char *reason)
{
    pt_diag_fail(L->diag, st, field, reason, NULL);
    if (L->diag) {
        pti_path_join(L->diag->file, sizeof L->diag->file, L->dir, file);
        L->diag->line = 0;
        L->diag->column = 0;
    }
    return st;
}

static pt_status load_csv(loader *L, const char *file, pt_csv **out)
{
    pti_path_join(L->path, sizeof L->path, L->dir, file);
    return pt_csv_load(L->path, out, L->diag);
}

static pt_status load_json(loader *L, cJSON **out)
{
    char *data = NULL;
    size_t size = 0;
    pti_path_join(L->path, sizeof L->path, L->dir, L->file);
    pt_status st = pt_io_read_file(L->path, PT_IO_MAX_TEXT_BYTES, &data, &size, L->diag);
    if (st != PT_OK) return st;
    *out = cJSON_ParseWithLength(data, size);
    pt_free(data);
    if (!*out) return fail_in(L, L->file, PT_ERR_PARSE, "", "not valid JSON");
    return PT_OK;
}

/* the node at a dotted path ("vehicle.mass_kg"), or NULL */
static const cJSON *jpath(const cJSON *root, const char *path)
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", path);
    const cJSON *node = root;
    for (char *tok = buf, *dot; node && tok; tok = dot ? dot + 1 : NULL) {
        dot = strchr(tok, '.');
        if (dot) *dot = '\0';
        node = cJSON_GetObjectItemCaseSensitive(node, tok);
    }
    return node;
}

/* the number at a dotted path */
static pt_status jnum(loader *L, const cJSON *root, const char *path, double *out)
{
    const cJSON *node = jpath(root, path);
    if (!node) return fail_in(L, L->file, PT_ERR_MISSING, path, "key missing");
    if (!cJSON_IsNumber(node)) return fail_in(L, L->file, PT_ERR_TYPE, path, "must be a number");
    *out = node->valuedouble;
    return PT_OK;
}

/* a numeric array at a dotted path into out[0..max-1]; *n receives the length */
static pt_status jarr(loader *L, const cJSON *root, const char *path, double *out, int max, int *n)
{
    const cJSON *node = jpath(root, path);
    if (!node) return fail_in(L, L->file, PT_ERR_MISSING, path, "key missing");
    if (!cJSON_IsArray(node)) return fail_in(L, L->file, PT_ERR_TYPE, path, "must be an array of numbers");
    int k = 0;
    const cJSON *it;
    cJSON_ArrayForEach(it, node)
    {
        if (k >= max) return fail_in(L, L->file, PT_ERR_SIZE, path, "too many values");
        if (!cJSON_IsNumber(it)) return fail_in(L, L->file, PT_ERR_TYPE, path, "must be an array of numbers");
        out[k++] = it->valuedouble;
    }
    *n = k;
    return PT_OK;
}

static pt_status col(loader *L, const pt_csv *c, const char *file, const char *name, int *out)
{
    *out = pt_csv_column(c, name);
    if (*out < 0) return fail_in(L, file, PT_ERR_MISSING, name, "column missing");
    return PT_OK;
}

/* y(x) from two columns of a CSV */
static pt_status csv_curve(loader *L, const pt_csv *c, const char *file, const char *xn, const char *yn, double scale,
                           pt_dp_curve *out)
{
    int ix, iy;
    pt_status st;
    if ((st = col(L, c, file, xn, &ix)) != PT_OK || (st = col(L, c, file, yn, &iy)) != PT_OK) return st;
    if (c->nrows > PT_DP_HEV_MAX_AXIS) return fail_in(L, file, PT_ERR_SIZE, yn, "too many rows");
    out->n = c->nrows;
    for (int r = 0; r < c->nrows; r++) {
        out->x[r] = pt_csv_at(c, r, ix);
        out->y[r] = pt_csv_at(c, r, iy) * scale;
    }
    return PT_OK;
}

/* a map CSV: header "rowaxis\colaxis,c1,c2,...", then rows "r, z..." */
static pt_status csv_map(loader *L, const pt_csv *c, const char *file, double *rows, int *nr, double *cols, int *nc,
                         double *z)
{
    if (c->ncols - 1 > PT_DP_HEV_MAX_AXIS || c->nrows > PT_DP_HEV_MAX_AXIS || c->ncols < 3 || c->nrows < 2)
        return fail_in(L, file, PT_ERR_SIZE, "", "map must be 2 .. 64 by 2 .. 64");
    *nr = c->nrows;
    *nc = c->ncols - 1;
    for (int j = 1; j < c->ncols; j++) {
        char *end = NULL;
        cols[j - 1] = strtod(c->names[j], &end);
        if (end == c->names[j] || *end) return fail_in(L, file, PT_ERR_PARSE, c->names[j], "header cell must be a number");
    }
    for (int r = 0; r < c->nrows; r++) {
        rows[r] = pt_csv_at(c, r, 0);
        for (int j = 1; j < c->ncols; j++) z[r * (c->ncols - 1) + j - 1] = pt_csv_at(c, r, j);
    }
    return PT_OK;
}

static void apply_opts(const pt_dp_hev_load_opts *o, int *soc_points, int *split_points, double *fmin, double *fmax)
{
    if (!o) return;
    if (o->soc_points > 0) *soc_points = o->soc_points;
    if (o->split_points > 0) *split_points = o->split_points;
    if (!isnan(o->soc_final_min)) *fmin = o->soc_final_min;
    if (!isnan(o->soc_final_max)) *fmax = o->soc_final_max;
}

pt_dp_hev_load_opts pt_dp_hev_load_opts_default(void)
{
    pt_dp_hev_load_opts o = {0, 0, NAN, NAN};
    return o;
}

static pt_status jcurve(loader *L, const cJSON *j, const char *xp, const char *yp, pt_dp_curve *c)
{
    int nx, ny;
    pt_status st;
    if ((st = jarr(L, j, xp, c->x, PT_DP_HEV_MAX_AXIS, &nx)) != PT_OK) return st;
    if ((st = jarr(L, j, yp, c->y, PT_DP_HEV_MAX_AXIS, &ny)) != PT_OK) return st;
    if (nx != ny) return fail_in(L, L->file, PT_ERR_SIZE, yp, "length differs from its axis");
    c->n = nx;
    return PT_OK;
}

static pt_status load_a(loader *L, const pt_dp_hev_load_opts *o, pt_dp_hev **out)
{
    pt_dp_hev_a_def *d = pt_calloc(1, sizeof *d);
    cJSON *j = NULL;
    pt_csv *cyc = NULL;
    double *buf = NULL;
    int *gear = NULL;
    if (!d) return pt_diag_fail(L->diag, PT_ERR_NO_MEMORY, NULL, NULL, NULL);
    pt_status st = load_json(L, &j);
    double tmp[PT_DP_HEV_MAX_AXIS * PT_DP_HEV_MAX_AXIS];
    int n = 0, n2 = 0;
    double pts = 0, ctrl = 0, win[2] = {0, 0};
    if (st == PT_OK) st = jnum(L, j, "time_step_s", &d->time_step_s);
    if (st == PT_OK) st = jnum(L, j, "vehicle.wheel_radius_m", &d->wheel_radius_m);
    if (st == PT_OK) st = jnum(L, j, "vehicle.rolling_force_N", &d->rolling_force_n);
    if (st == PT_OK) st = jnum(L, j, "vehicle.aero_coeff_Ns2pm2", &d->aero_coeff_ns2pm2);
    if (st == PT_OK) st = jnum(L, j, "vehicle.mass_kg", &d->mass_kg);
    if (st == PT_OK) st = jarr(L, j, "transmission.gear_ratios_total_incl_final_drive", d->gear_ratio, 8, &d->gear_count);
    if (st == PT_OK) st = jnum(L, j, "transmission.efficiency", &d->gear_efficiency);
    if (st == PT_OK) st = jnum(L, j, "torque_split.engine_inertia_kgm2", &d->engine_inertia_kgm2);
    if (st == PT_OK) st = jnum(L, j, "torque_split.motor_inertia_kgm2", &d->motor_inertia_kgm2);
    if (st == PT_OK)
        st = jcurve(L, j, "torque_split.engine_drag_speed_radps", "torque_split.engine_drag_torque_Nm", &d->engine_drag_nm);
    if (st == PT_OK) st = jcurve(L, j, "engine.speed_radps", "engine.efficiency", &d->engine_efficiency);
    if (st == PT_OK) st = jcurve(L, j, "engine.speed_radps", "engine.max_torque_Nm", &d->engine_max_torque_nm);
    if (st == PT_OK) st = jnum(L, j, "engine.fuel_lhv_Jpkg", &d->fuel_lhv_jpkg);
    if (st == PT_OK) st = jarr(L, j, "motor.speed_radps", d->motor_speed_radps, PT_DP_HEV_MAX_AXIS, &d->motor_speeds);
    if (st == PT_OK) st = jarr(L, j, "motor.torque_Nm", d->motor_torque_nm, PT_DP_HEV_MAX_AXIS, &d->motor_torques);
    if (st == PT_OK) st = jcurve(L, j, "motor.speed_radps", "motor.max_torque_Nm", &d->motor_max_torque_nm);
    if (st == PT_OK) {
        const cJSON *rows = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(j, "motor"),
                                                             "efficiency_rows_speed_cols_abs_torque");
        if (!cJSON_IsArray(rows) || cJSON_GetArraySize(rows) != d->motor_speeds)
            st = fail_in(L, L->file, PT_ERR_SIZE, "motor.efficiency_rows_speed_cols_abs_torque",
                         "needs one row per motor speed");
        for (int r = 0; st == PT_OK && r < d->motor_speeds; r++) {
            const cJSON *row = cJSON_GetArrayItem(rows, r);
            int k = 0;
            const cJSON *it;
            if (!cJSON_IsArray(row) || cJSON_GetArraySize(row) != d->motor_torques) {
                st = fail_in(L, L->file, PT_ERR_SIZE, "motor.efficiency_rows_speed_cols_abs_torque",
                             "needs one value per motor torque in each row");
                break;
            }
            cJSON_ArrayForEach(it, row)
            {
                if (!cJSON_IsNumber(it)) {
                    st = fail_in(L, L->file, PT_ERR_TYPE, "motor.efficiency_rows_speed_cols_abs_torque",
                                 "must hold numbers");
                    break;
                }
                d->motor_efficiency[r * d->motor_torques + k++] = it->valuedouble;
            }
        }
    }
    if (st == PT_OK) st = jcurve(L, j, "battery.soc", "battery.open_circuit_voltage_V", &d->battery_ocv_v);
    if (st == PT_OK) st = jcurve(L, j, "battery.soc", "battery.discharge_resistance_ohm", &d->battery_r_dis_ohm);
    if (st == PT_OK) st = jcurve(L, j, "battery.soc", "battery.charge_resistance_ohm", &d->battery_r_chg_ohm);
    if (st == PT_OK) st = jnum(L, j, "battery.capacity_Ah", &d->battery_capacity_ah);
    if (st == PT_OK) st = jnum(L, j, "battery.coulombic_eff_charge", &d->coulombic_eff_charge);
    if (st == PT_OK) st = jnum(L, j, "battery.max_discharge_current_A", &d->max_discharge_a);
    if (st == PT_OK) st = jnum(L, j, "battery.max_charge_current_A", &d->max_charge_a);
    if (st == PT_OK) st = jnum(L, j, "problem.soc_grid.lo", &d->soc_min);
    if (st == PT_OK) st = jnum(L, j, "problem.soc_grid.hi", &d->soc_max);
    if (st == PT_OK) st = jnum(L, j, "problem.soc_grid.points", &pts);
    if (st == PT_OK) st = jnum(L, j, "problem.control_grid.points", &ctrl);
    if (st == PT_OK) st = jnum(L, j, "problem.soc_initial", &d->soc_initial);
    if (st == PT_OK) st = jarr(L, j, "problem.soc_final_window", win, 2, &n2);
    if (st == PT_OK && n2 != 2) st = fail_in(L, L->file, PT_ERR_SIZE, "problem.soc_final_window", "needs [lo, hi]");
    if (st == PT_OK) st = jnum(L, j, "problem.options.MyInf", &d->my_inf);
    (void)tmp;
    (void)n;
    /* the engine may not be fuelled below this crank speed: the model's "wg < 100" */
    d->engine_on_min_speed_radps = 100.0;
    if (st == PT_OK) {
        d->soc_points = (int)pts;
        d->split_points = (int)ctrl;
        d->soc_final_min = win[0];
        d->soc_final_max = win[1];
        apply_opts(o, &d->soc_points, &d->split_points, &d->soc_final_min, &d->soc_final_max);
        st = load_csv(L, "cycle_jn1015.csv", &cyc);
    }
    int it_ = 0, iv = 0, ia = 0, ig = 0;
    if (st == PT_OK) st = col(L, cyc, "cycle_jn1015.csv", "time_s", &it_);
    if (st == PT_OK) st = col(L, cyc, "cycle_jn1015.csv", "speed_mps", &iv);
    if (st == PT_OK) st = col(L, cyc, "cycle_jn1015.csv", "accel_mps2", &ia);
    if (st == PT_OK) st = col(L, cyc, "cycle_jn1015.csv", "gear", &ig);
    if (st == PT_OK) {
        int N = cyc->nrows;
        buf = pt_malloc((size_t)(2 * N + 1) * sizeof(double));
        gear = pt_malloc((size_t)(N + 1) * sizeof(int));
        if (!buf || !gear) st = pt_diag_fail(L->diag, PT_ERR_NO_MEMORY, NULL, NULL, NULL);
        for (int r = 0; st == PT_OK && r < N; r++) {
            double g = pt_csv_at(cyc, r, ig);
            if (!(g >= 0.0 && g <= 8.0) || g != floor(g)) {
                st = fail_in(L, "cycle_jn1015.csv", PT_ERR_INVALID_ARG, "gear", "must be a whole number 0 .. 8");
                if (L->diag) {
                    L->diag->line = cyc->row_line[r];
                    L->diag->column = pt_csv_cell_column(cyc, r, ig);
                }
                break;
            }
            buf[r] = pt_csv_at(cyc, r, iv);
            buf[N + r] = pt_csv_at(cyc, r, ia);
            gear[r] = (int)g;
        }
        d->stage_count = N;
        d->speed_mps = buf;
        d->accel_mps2 = buf + N;
        d->gear = gear;
    }
    if (st == PT_OK) st = pt_dp_hev_a_create(d, out, L->diag);
    pt_free(buf);
    pt_free(gear);
    pt_csv_destroy(cyc);
    cJSON_Delete(j);
    pt_free(d);
    return st;
}

static pt_status load_b(loader *L, const pt_dp_hev_load_opts *o, pt_dp_hev **out)
{
    pt_dp_hev_b_def *d = pt_calloc(1, sizeof *d);
    cJSON *j = NULL;
    pt_csv *cyc = NULL, *fuel = NULL, *etl = NULL, *mot = NULL, *mtl = NULL, *gb = NULL, *bat = NULL;
    double *speed = NULL, *gmap = NULL;
    if (!d) return pt_diag_fail(L->diag, PT_ERR_NO_MEMORY, NULL, NULL, NULL);
    pt_status st = load_json(L, &j);
    double caph = 0;
    int nratio = 0;
    if (st == PT_OK) st = jnum(L, j, "vehicle.mass_kg", &d->mass_kg);
    if (st == PT_OK) st = jnum(L, j, "vehicle.gravity", &d->gravity_mps2);
    if (st == PT_OK) st = jnum(L, j, "vehicle.aero_coeff_Ns2pm2", &d->aero_coeff_ns2pm2);
    if (st == PT_OK) st = jnum(L, j, "vehicle.rrc_first", &d->rrc_first);
    if (st == PT_OK) st = jnum(L, j, "vehicle.rrc_second_spm", &d->rrc_second_spm);
    if (st == PT_OK) st = jnum(L, j, "vehicle.wheel_radius_m", &d->wheel_radius_m);
    if (st == PT_OK) st = jnum(L, j, "vehicle.axle_loss_Nm", &d->axle_loss_nm);
    if (st == PT_OK) st = jarr(L, j, "gearbox.speed_ratios_incl_final_drive", d->gear_ratio, 8, &nratio);
    if (st == PT_OK) st = jnum(L, j, "engine.inertia_kgm2", &d->engine_inertia_kgm2);
    if (st == PT_OK) st = jnum(L, j, "motor.inertia_kgm2", &d->motor_inertia_kgm2);
    if (st == PT_OK) st = jnum(L, j, "motor.torque_coupler_ratio", &d->coupler_ratio);
    if (st == PT_OK) st = jnum(L, j, "battery.capacity_Ah", &caph);
    if (st == PT_OK) st = jnum(L, j, "battery.coulombic_eff_charge", &d->coulombic_eff_charge);
    if (st == PT_OK) st = jnum(L, j, "electrical.accessory_load_W", &d->accessory_w);
    if (st == PT_OK) st = jnum(L, j, "electrical.inverter_eff", &d->inverter_eff);
    d->gear_count = nratio;
    d->battery_capacity_ah = caph;
    d->time_step_s = 1.0;
    /* the problem set-up of the example script: problem.json */
    cJSON *pj = NULL;
    double pts = 0, ctrl = 0, win[2] = {0, 0};
    int n2 = 0;
    if (st == PT_OK) {
        snprintf(L->file, sizeof L->file, "problem.json");
        st = load_json(L, &pj);
    }
    if (st == PT_OK) st = jnum(L, pj, "soc_grid.lo", &d->soc_min);
    if (st == PT_OK) st = jnum(L, pj, "soc_grid.hi", &d->soc_max);
    if (st == PT_OK) st = jnum(L, pj, "soc_grid.points", &pts);
    if (st == PT_OK) st = jnum(L, pj, "split_grid.points", &ctrl);
    if (st == PT_OK) st = jnum(L, pj, "soc_initial", &d->soc_initial);
    if (st == PT_OK) st = jarr(L, pj, "soc_final_window", win, 2, &n2);
    if (st == PT_OK && n2 != 2) st = fail_in(L, L->file, PT_ERR_SIZE, "soc_final_window", "needs [lo, hi]");
    if (st == PT_OK) st = jnum(L, pj, "rift", &d->rift);
    cJSON_Delete(pj);
    snprintf(L->file, sizeof L->file, "parameters.json");
    d->soc_points = (int)pts;
    d->split_points = (int)ctrl;
    d->soc_final_min = win[0];
    d->soc_final_max = win[1];
    apply_opts(o, &d->soc_points, &d->split_points, &d->soc_final_min, &d->soc_final_max);
    /* cycle */
    if (st == PT_OK) st = load_csv(L, "cycle_udds.csv", &cyc);
    int it_ = 0, iv = 0;
    if (st == PT_OK) st = col(L, cyc, "cycle_udds.csv", "time_s", &it_);
    if (st == PT_OK) st = col(L, cyc, "cycle_udds.csv", "speed_kmh", &iv);
    if (st == PT_OK) {
        speed = pt_malloc((size_t)(cyc->nrows + 1) * sizeof(double));
        if (!speed) st = pt_diag_fail(L->diag, PT_ERR_NO_MEMORY, NULL, NULL, NULL);
        for (int r = 0; st == PT_OK && r < cyc->nrows; r++) speed[r] = pt_csv_at(cyc, r, iv) / 3.6;
        if (st == PT_OK && cyc->nrows >= 2)
            d->time_step_s = pt_csv_at(cyc, 1, it_) - pt_csv_at(cyc, 0, it_);
        d->stage_count = cyc->nrows;
        d->speed_mps = speed;
    }
    /* engine */
    if (st == PT_OK) st = load_csv(L, "engine_fuel_map_gps.csv", &fuel);
    if (st == PT_OK)
        st = csv_map(L, fuel, "engine_fuel_map_gps.csv", d->fuel_speed_radps, &d->fuel_speeds, d->fuel_torque_nm,
                     &d->fuel_torques, d->fuel_gps);
    if (st == PT_OK) st = load_csv(L, "engine_torque_limits.csv", &etl);
    if (st == PT_OK)
        st = csv_curve(L, etl, "engine_torque_limits.csv", "speed_radps", "max_torque_Nm", 1.0, &d->engine_max_torque_nm);
    /* motor */
    if (st == PT_OK) st = load_csv(L, "motor_efficiency_map.csv", &mot);
    if (st == PT_OK)
        st = csv_map(L, mot, "motor_efficiency_map.csv", d->motor_speed_radps, &d->motor_speeds, d->motor_torque_nm,
                     &d->motor_torques, d->motor_efficiency);
    if (st == PT_OK) st = load_csv(L, "motor_torque_limits.csv", &mtl);
    if (st == PT_OK)
        st = csv_curve(L, mtl, "motor_torque_limits.csv", "speed_radps", "max_torque_Nm", 1.0, &d->motor_max_torque_nm);
    if (st == PT_OK)
        st = csv_curve(L, mtl, "motor_torque_limits.csv", "speed_radps", "min_torque_Nm", 1.0, &d->motor_min_torque_nm);
    /* battery pack */
    if (st == PT_OK) st = load_csv(L, "battery_pack_tables.csv", &bat);
    if (st == PT_OK) st = csv_curve(L, bat, "battery_pack_tables.csv", "soc", "ocv_V", 1.0, &d->battery_ocv_v);
    if (st == PT_OK)
        st = csv_curve(L, bat, "battery_pack_tables.csv", "soc", "discharge_res_ohm", 1.0, &d->battery_r_dis_ohm);
    if (st == PT_OK) st = csv_curve(L, bat, "battery_pack_tables.csv", "soc", "charge_res_ohm", 1.0, &d->battery_r_chg_ohm);
    if (st == PT_OK)
        st = csv_curve(L, bat, "battery_pack_tables.csv", "soc", "min_current_A", 1.0, &d->battery_min_current_a);
    if (st == PT_OK)
        st = csv_curve(L, bat, "battery_pack_tables.csv", "soc", "max_discharge_power_W", 1.0, &d->battery_max_power_w);
    /* gearbox: long format (speed, torque, gear, efficiency), speed-major then torque then gear */
    if (st == PT_OK) st = load_csv(L, "gearbox_efficiency_map_long.csv", &gb);
    if (st == PT_OK) {
        const char *f = "gearbox_efficiency_map_long.csv";
        int cs = 0, ct = 0, cg = 0, ce = 0;
        if ((st = col(L, gb, f, "output_speed_radps", &cs)) == PT_OK && (st = col(L, gb, f, "output_torque_Nm", &ct)) == PT_OK &&
            (st = col(L, gb, f, "gear", &cg)) == PT_OK && (st = col(L, gb, f, "efficiency", &ce)) == PT_OK) {
            /* the file's order: speed fastest, then torque, then gear (MATLAB's column order of
             * the 3-D array); the speed axis is the first run of increasing speeds */
            int ns = 1, nt = 0;
            while (ns < gb->nrows && pt_csv_at(gb, ns, cs) > pt_csv_at(gb, ns - 1, cs)) ns++;
            if (ns > PT_DP_HEV_MAX_AXIS || d->gear_count < 1 || gb->nrows % (ns * d->gear_count) != 0)
                st = fail_in(L, f, PT_ERR_SIZE, "efficiency", "rows must be speeds x torques x gears");
            else nt = gb->nrows / (ns * d->gear_count);
            if (st == PT_OK && nt > PT_DP_HEV_MAX_AXIS) st = fail_in(L, f, PT_ERR_SIZE, "output_torque_Nm", "too many torques");
            for (int i = 0; st == PT_OK && i < ns; i++) d->gb_speed_radps[i] = pt_csv_at(gb, i, cs);
            for (int t = 0; st == PT_OK && t < nt; t++) d->gb_torque_nm[t] = pt_csv_at(gb, t * ns, ct);
            d->gb_speeds = ns;
            d->gb_torques = nt;
            if (st == PT_OK && !(gmap = pt_malloc((size_t)gb->nrows * sizeof(double))))
                st = pt_diag_fail(L->diag, PT_ERR_NO_MEMORY, NULL, NULL, NULL);
            for (int r = 0; st == PT_OK && r < gb->nrows; r++) {
                int i = r % ns, t = (r / ns) % nt, g = r / (ns * nt);
                if (pt_csv_at(gb, r, cs) != d->gb_speed_radps[i] || pt_csv_at(gb, r, ct) != d->gb_torque_nm[t] ||
                    pt_csv_at(gb, r, cg) != (double)(g + 1)) {
                    st = fail_in(L, f, PT_ERR_INVALID_ARG, "gear", "rows must be ordered: speed fastest, then torque, then gear");
                    if (L->diag) L->diag->line = gb->row_line[r];
                    break;
                }
                gmap[((size_t)i * (size_t)nt + (size_t)t) * (size_t)d->gear_count + (size_t)g] = pt_csv_at(gb, r, ce);
            }
            d->gb_efficiency = gmap;
        }
    }
    if (st == PT_OK) st = pt_dp_hev_b_create(d, out, L->diag);
    pt_free(speed);
    pt_free(gmap);
    pt_csv_destroy(cyc);
    pt_csv_destroy(fuel);
    pt_csv_destroy(etl);
    pt_csv_destroy(mot);
    pt_csv_destroy(mtl);
    pt_csv_destroy(gb);
    pt_csv_destroy(bat);
    cJSON_Delete(j);
    pt_free(d);
    return st;
}

pt_status pt_io_dp_hev_load(const char *dir, const pt_dp_hev_load_opts *opts, pt_dp_hev **out, int *kind,
                            pt_diag *diag)
{
    if (!dir || !out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "dir", "must not be NULL", NULL);
    *out = NULL;
    loader L;
    snprintf(L.dir, sizeof L.dir, "%s", dir);
    L.diag = diag;
    snprintf(L.file, sizeof L.file, "parameters.json");
    char p[PT_DIAG_FILE_MAX];
    FILE *f;
    pti_path_join(p, sizeof p, dir, "cycle_jn1015.csv");
    if ((f = fopen(p, "rb")) != NULL) {
        fclose(f);
        if (kind) *kind = 'A';
        return load_a(&L, opts, out);
    }
    pti_path_join(p, sizeof p, dir, "cycle_udds.csv");
    if ((f = fopen(p, "rb")) != NULL) {
        fclose(f);
        if (kind) *kind = 'B';
        return load_b(&L, opts, out);
    }
    pt_diag_fail(diag, PT_ERR_IO, "", "not a DP problem folder (no cycle_jn1015.csv or cycle_udds.csv)", NULL);
    if (diag) snprintf(diag->file, sizeof diag->file, "%s", dir);
    return PT_ERR_IO;
}
