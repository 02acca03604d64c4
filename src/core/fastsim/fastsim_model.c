/* fastsim_model.c - FASTSim's vehicle: defaults (from PT_FASTSIM_DEF_FIELDS), validation and the
 * derived tables.
 *
 * Source: NREL FASTSim (fastsim-1 v1.3.2 vehicle.py / parameters.py, checked against fastsim-2),
 * as written up in ../shared/docs/FASTSIM_MODEL.md section 2. No FASTSim code is copied.
 *
 * Engine: the 12-point efficiency map eta(x), x = P / P_fc,max at fc_pwr_out_frac, is
 * interpolated linearly onto the fixed 100-point grid X_fc (0-2.9 % by 0.1 %, 3-6.5 % by 0.5 %,
 * 7-59 % by 1 %, 60-100 % by 5 %); fc_kw_out = P_fc,max X_fc. At run time FASTSim does not
 * interpolate: it takes the largest grid power <= P (the "floor" index), and the last element
 * when P reaches the maximum.
 * Motor: the 11-point map at mc_pwr_out_frac (or, when absent, alpha x (large curve shifted so its
 * peak is 0.95) + (1 - alpha) x small curve, alpha = clamp((P_mc,max - 7.5)/(75 - 7.5), 0, 1)) is
 * interpolated onto 101 points (0..100 % by 1 %); element 0 is forced to 0 and the last to the
 * map's last value; mc_kw_in = out / eff (element 0 = 0).
 * Traction: a_trac = mu w_drive g / (1 + h_cg mu / L_wb).
 */
#include "fastsim_internal.h"
#include "pt/pt_alloc.h"

#include "pt/pt_vehicle.h"

#include "../base/def_check.h"
#include "fastsim_curve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* FASTSim's fixed points and built-in curves (parameters.py) */
static const double fc_pwr_out_perc_default[PT_FASTSIM_FC_POINTS] = {0, 0.005, 0.015, 0.04, 0.06, 0.10,
                                                                     0.14, 0.20, 0.40, 0.60, 0.80, 1.00};
static const double fc_eff_builtin[5][PT_FASTSIM_FC_POINTS] = {
    {0.10, 0.12, 0.16, 0.22, 0.28, 0.33, 0.35, 0.36, 0.35, 0.34, 0.32, 0.30},   /* SI */
    {0.10, 0.12, 0.28, 0.35, 0.375, 0.39, 0.40, 0.40, 0.38, 0.37, 0.36, 0.35}, /* Atkinson */
    {0.10, 0.14, 0.20, 0.26, 0.32, 0.39, 0.41, 0.42, 0.41, 0.38, 0.36, 0.34},   /* Diesel */
    {0.10, 0.30, 0.36, 0.45, 0.50, 0.56, 0.58, 0.60, 0.58, 0.57, 0.55, 0.54},   /* H2 fuel cell */
    {0.10, 0.14, 0.20, 0.26, 0.32, 0.39, 0.41, 0.42, 0.41, 0.38, 0.36, 0.34}};  /* HD diesel */

void pti_fastsim_fc_curve(const pt_fastsim_def *d, const double **frac, const double **eff)
{
    *frac = d->n_fc_pwr_out_frac ? d->fc_pwr_out_frac : fc_pwr_out_perc_default;
    *eff = d->n_fc_eff ? d->fc_eff : fc_eff_builtin[d->fc_eff_type];
}

static const double mc_pwr_out_perc_default[PT_FASTSIM_MC_POINTS] = {0.00, 0.02, 0.04, 0.06, 0.08, 0.10,
                                                                     0.20, 0.40, 0.60, 0.80, 1.00};
static const double mc_large_baseline[PT_FASTSIM_MC_POINTS] = {0.83, 0.85, 0.87, 0.89, 0.90, 0.91,
                                                               0.93, 0.94, 0.94, 0.93, 0.92};
static const double mc_small_baseline[PT_FASTSIM_MC_POINTS] = {0.12, 0.16, 0.21, 0.29, 0.35, 0.42,
                                                               0.75, 0.92, 0.93, 0.93, 0.92};
#define MC_MODERN_MAX 0.95
#define MC_SMALL_KW 7.5
#define MC_LARGE_KW 75.0

pt_fastsim_def pt_fastsim_def_default(void)
{
    pt_fastsim_def pt_def_;
    memset(&pt_def_, 0, sizeof pt_def_);
    PT_FASTSIM_DEF_FIELDS(PT_DEF_FILL)
    return pt_def_;
}

void pt_fastsim_body_from_vehicle(const pt_vehicle_def *v, pt_fastsim_body *out)
{
    memset(out, 0, sizeof *out);
    out->mass_kg = v->body.mass_kg;
    out->drag_coefficient = v->body.drag_coefficient;
    out->frontal_area_m2 = v->body.frontal_area_m2;
    out->rolling_resistance_coefficient = v->body.rolling_resistance_coefficient;
    out->cg_height_m = v->body.cg_height_m;
    out->wheelbase_m = v->body.wheelbase_m;
    out->tyre_road_friction = v->body.tyre_road_friction;
    out->wheel_radius_m = v->tyres.rolling_radius_m;
    out->wheels_inertia_kgm2 = v->tyres.wheels_inertia_kgm2;
    out->trans_eff = v->transmission.efficiency;
    out->air_density_kg_m3 = v->environment.air_density_kg_m3;
    out->gravity_mps2 = v->environment.gravity_mps2;
}

int pti_fastsim_first_above(const double *a, int n, int sorted, double x)
{
    if (sorted) {
        /* upper bound: first a[k] > x */
        int lo = 0, hi = n;
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            if (a[mid] > x)
                hi = mid;
            else
                lo = mid + 1;
        }
        return lo < n ? lo : 0;
    }
    for (int k = 0; k < n; k++)
        if (a[k] > x) return k;
    return 0;
}

/* numpy.interp: linear, clamped to the end values outside xp */
static double interp(double x, const double *xp, const double *fp, int n)
{
    if (x <= xp[0]) return fp[0];
    if (x >= xp[n - 1]) return fp[n - 1];
    int k = 1;
    while (k < n - 1 && xp[k] <= x) k++;
    /* xp[k-1] <= x < xp[k] */
    if (x == xp[k - 1]) return fp[k - 1];
    double slope = (fp[k] - fp[k - 1]) / (xp[k] - xp[k - 1]); /* numpy's order of operations */
    return slope * (x - xp[k - 1]) + fp[k - 1];
}

/* The fixed engine grid (numpy r_[arange(0,3,.1), arange(3,7,.5), arange(7,60,1), arange(60,105,5)]/100) */
static void fc_grid(double *x)
{
    int k = 0;
    for (int i = 0; i < 30; i++) x[k++] = (0.0 + i * 0.1) / 100.0;
    for (int i = 0; i < 8; i++) x[k++] = (3.0 + i * 0.5) / 100.0;
    for (int i = 0; i < 53; i++) x[k++] = (7.0 + i * 1.0) / 100.0;
    for (int i = 0; i < 9; i++) x[k++] = (60.0 + i * 5.0) / 100.0;
}

#define TRY(expr)                                                                                \
    do {                                                                                         \
        pt_status st_ = (expr);                                                                  \
        if (st_ != PT_OK) return st_;                                                            \
    } while (0)

/* Offending values go into the diagnostic in SI; the loader shows them in the file's units. */
static pt_status validate(const pt_fastsim_def *d, const pt_fastsim_body *b, pt_diag *diag)
{
    if (d->powertrain == PT_FASTSIM_NONE)
        return pt_diag_fail(diag, PT_ERR_MISSING, "fastsim.powertrain",
                            "the vehicle has no fastsim section (import one with 'ptsim import fastsim')",
                            "conv, hev, phev or bev");
    if (d->powertrain != PT_FASTSIM_CONV && d->powertrain != PT_FASTSIM_BEV && d->powertrain != PT_FASTSIM_HEV &&
        d->powertrain != PT_FASTSIM_PHEV)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "fastsim.powertrain", "unknown powertrain", "conv, hev, phev or bev");
    if (d->fc_eff_type < PT_FASTSIM_FC_SI || d->fc_eff_type > PT_FASTSIM_FC_HD_DIESEL)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "fastsim.fc_eff_type", "unknown engine type", NULL);
    if (d->fc_eff_type == PT_FASTSIM_FC_H2FC && d->powertrain != PT_FASTSIM_HEV)
        return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "fastsim.fc_eff_type",
                            "a fuel cell (h2fc) is simulated in an hev powertrain only, as FASTSim stores it", "hev");
    TRY(pti_need_positive(b->mass_kg, "vehicle.mass_kg", diag));
    TRY(pti_need_positive(b->drag_coefficient, "vehicle.drag_coefficient", diag));
    TRY(pti_need_positive(b->frontal_area_m2, "vehicle.frontal_area_m2", diag));
    TRY(pti_need_range(b->rolling_resistance_coefficient, 0.0, 0.5, "vehicle.rolling_resistance_coefficient", "0 to 0.5", diag));
    if (d->veh_cg_m == 0.0) TRY(pti_need_positive(b->cg_height_m, "vehicle.cg_height_m", diag));
    TRY(pti_need_range(d->veh_cg_m, -1e3, 1e3, "fastsim.veh_cg_m", "a height in m", diag));
    TRY(pti_need_positive(b->wheelbase_m, "vehicle.wheelbase_m", diag));
    TRY(pti_need_positive(b->tyre_road_friction, "vehicle.tyre_road_friction", diag));
    {
        double cg = d->veh_cg_m != 0.0 ? d->veh_cg_m : b->cg_height_m;
        if (!(1.0 + cg * b->tyre_road_friction / b->wheelbase_m > 0.0))
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "fastsim.veh_cg_m",
                                      "the traction limit needs 1 + h mu / L > 0", cg, "> -L / mu");
    }
    TRY(pti_need_positive(b->wheel_radius_m, "tyres.rolling_radius_m", diag));
    TRY(pti_need_range(b->wheels_inertia_kgm2, 0.0, 1e6, "tyres.wheels_inertia_kgm2", ">= 0", diag));
    TRY(pti_need_range(b->trans_eff, 1e-6, 1.0, "transmission.efficiency", "0 < value <= 1", diag));
    TRY(pti_need_positive(b->air_density_kg_m3, "environment.air_density_kg_m3", diag));
    TRY(pti_need_positive(b->gravity_mps2, "environment.gravity_mps2", diag));

    TRY(pti_need_range(d->fs_max_w, 0.0, 1e12, "fastsim.fs_max_kw", ">= 0", diag));
    TRY(pti_need_range(d->fs_energy_j, 0.0, 1e15, "fastsim.fs_kwh", ">= 0", diag));
    TRY(pti_need_range(d->fc_max_w, 0.0, 1e12, "fastsim.fc_max_kw", ">= 0", diag));
    TRY(pti_need_range(d->mc_max_w, 0.0, 1e12, "fastsim.mc_max_kw", ">= 0", diag));
    TRY(pti_need_range(d->ess_max_w, 0.0, 1e12, "fastsim.ess_max_kw", ">= 0", diag));
    TRY(pti_need_range(d->ess_energy_j, 0.0, 1e15, "fastsim.ess_max_kwh", ">= 0", diag));
    TRY(pti_need_range(d->aux_w, 0.0, 1e12, "fastsim.aux_kw", ">= 0", diag));
    TRY(pti_need_range(d->max_regen, 0.0, 1.0, "fastsim.max_regen", "0 to 1", diag));
    TRY(pti_need_range(d->drive_axle_weight_frac, 0.0, 1.0, "fastsim.drive_axle_weight_frac", "0 to 1", diag));
    if (d->drive_axle_weight_frac == 0.0) /* no weight on the driven axle: no traction, the car cannot move */
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "fastsim.drive_axle_weight_frac",
                                  "the driven axle must carry some of the weight", 0.0, "0 < value <= 1");
    TRY(pti_need_range(d->min_soc, 0.0, 1.0, "fastsim.min_soc", "0 to 1", diag));
    TRY(pti_need_range(d->max_soc, 0.0, 1.0, "fastsim.max_soc", "0 to 1", diag));
    if (d->fs_max_w > 0.0) TRY(pti_need_positive(d->fs_secs_to_peak_s, "fastsim.fs_secs_to_peak_pwr_s", diag));
    if (d->n_fc_eff != 0 && d->n_fc_eff != PT_FASTSIM_FC_POINTS)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "fastsim.fc_eff_map", "needs 12 values", d->n_fc_eff, "12");
    if (d->n_fc_pwr_out_frac != 0 && d->n_fc_pwr_out_frac != PT_FASTSIM_FC_POINTS)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "fastsim.fc_pwr_out_frac", "needs 12 values",
                                  d->n_fc_pwr_out_frac, "12");
    if (d->n_mc_eff != 0 && d->n_mc_eff != PT_FASTSIM_MC_POINTS)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "fastsim.mc_eff_map", "needs 11 values", d->n_mc_eff, "11");
    if (d->n_mc_pwr_out_frac != 0 && d->n_mc_pwr_out_frac != PT_FASTSIM_MC_POINTS)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "fastsim.mc_pwr_out_frac", "needs 11 values",
                                  d->n_mc_pwr_out_frac, "11");
    for (int k = 0; k < d->n_fc_eff; k++)
        if (!(d->fc_eff[k] >= 0.0 && d->fc_eff[k] < 1.0)) {
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL, "efficiency must lie in [0, 1)", d->fc_eff[k], "0 <= eff < 1");
            pt_diag_set_field_index(diag, "fastsim.fc_eff_map", k, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
    for (int k = 0; k < d->n_mc_eff; k++)
        if (!(d->mc_eff[k] >= 0.0 && d->mc_eff[k] < 1.0)) {
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL, "efficiency must lie in [0, 1)", d->mc_eff[k], "0 <= eff < 1");
            pt_diag_set_field_index(diag, "fastsim.mc_eff_map", k, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
    /* the power-fraction breakpoints are look-up axes: finite and strictly increasing */
    TRY(pt_axis_validate(d->fc_pwr_out_frac, d->n_fc_pwr_out_frac, "fastsim.fc_pwr_out_frac", diag));
    TRY(pt_axis_validate(d->mc_pwr_out_frac, d->n_mc_pwr_out_frac, "fastsim.mc_pwr_out_frac", diag));
    if (d->powertrain == PT_FASTSIM_CONV) {
        TRY(pti_need_positive(d->fc_max_w, "fastsim.fc_max_kw", diag));
        TRY(pti_need_positive(d->fc_secs_to_peak_s, "fastsim.fc_sec_to_peak_pwr_s", diag));
        TRY(pti_need_range(d->alt_eff, 1e-6, 1.0, "fastsim.alt_eff", "0 < value <= 1", diag));
        if (d->mc_max_w != 0.0)
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "fastsim.mc_max_kw",
                                      "a conventional vehicle has no motor", d->mc_max_w, "0");
        if (d->ess_energy_j != 0.0 || d->ess_max_w != 0.0)
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "fastsim.ess_max_kwh",
                                      "a conventional vehicle has no traction battery", d->ess_energy_j, "0");
    } else {
        if (d->powertrain == PT_FASTSIM_BEV && d->fc_max_w != 0.0)
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "fastsim.fc_max_kw", "a BEV has no engine",
                                      d->fc_max_w, "0");
        if (d->powertrain == PT_FASTSIM_BEV && (d->fs_max_w != 0.0 || d->fs_energy_j != 0.0))
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "fastsim.fs_kwh", "a BEV has no fuel storage",
                                      d->fs_energy_j, "0");
        if (d->powertrain != PT_FASTSIM_BEV) {
            TRY(pti_need_positive(d->fc_max_w, "fastsim.fc_max_kw", diag));
            TRY(pti_need_positive(d->fc_secs_to_peak_s, "fastsim.fc_sec_to_peak_pwr_s", diag));
            TRY(pti_need_range(d->ess_to_fuel_ok_error, 1e-12, 1.0, "fastsim.ess_to_fuel_ok_error", "0 < value <= 1", diag));
        }
        TRY(pti_need_positive(d->mc_max_w, "fastsim.mc_max_kw", diag));
        TRY(pti_need_positive(d->mc_secs_to_peak_s, "fastsim.mc_sec_to_peak_pwr_s", diag));
        TRY(pti_need_positive(d->ess_max_w, "fastsim.ess_max_kw", diag));
        TRY(pti_need_positive(d->ess_energy_j, "fastsim.ess_max_kwh", diag));
        TRY(pti_need_range(d->ess_round_trip_eff, 1e-6, 1.0, "fastsim.ess_round_trip_eff", "0 < value <= 1", diag));
        TRY(pti_need_range(d->alt_eff, 1e-6, 1.0, "fastsim.alt_eff", "0 < value <= 1", diag));
        if (!(d->min_soc < d->max_soc))
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "fastsim.min_soc", "must be below max_soc", d->min_soc,
                                      "< max_soc");
        TRY(pti_need_positive(d->max_accel_buffer_mph, "fastsim.max_accel_buffer_mph", diag));
    }
    return PT_OK;
}

pt_status pt_fastsim_create(const pt_fastsim_def *d, const pt_fastsim_body *b, pt_fastsim **out, pt_diag *diag)
{
    if (!out || !d || !b) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL argument", NULL);
    *out = NULL;
    TRY(validate(d, b, diag));
    pt_fastsim *m = pt_calloc(1, sizeof *m);
    if (!m) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);

    m->powertrain = d->powertrain;
    m->veh_year = d->veh_year;
    m->veh_kg = b->mass_kg;
    m->drag_coef = b->drag_coefficient;
    m->frontal_area_m2 = b->frontal_area_m2;
    m->wheel_rr_coef = b->rolling_resistance_coefficient;
    m->wheel_radius_m = b->wheel_radius_m;
    m->wheels_inertia_kgm2 = b->wheels_inertia_kgm2;
    m->trans_eff = b->trans_eff;
    m->air_density = b->air_density_kg_m3;
    m->gravity = b->gravity_mps2;
    m->veh_cg_m = d->veh_cg_m != 0.0 ? d->veh_cg_m : b->cg_height_m;
    m->wheel_base_m = b->wheelbase_m;
    m->wheel_coef_of_fric = b->tyre_road_friction;
    m->drive_axle_weight_frac = d->drive_axle_weight_frac;

    m->fs_max_kw = d->fs_max_w / 1000.0;
    m->fs_secs = d->fs_secs_to_peak_s;
    m->fs_kwh = d->fs_energy_j / 3.6e6;
    m->fc_max_kw = d->fc_max_w / 1000.0;
    m->fc_secs = d->fc_secs_to_peak_s;
    m->mc_max_kw = d->mc_max_w / 1000.0;
    m->mc_secs = d->mc_secs_to_peak_s;
    m->ess_max_kw = d->ess_max_w / 1000.0;
    m->ess_max_kwh = d->ess_energy_j / 3.6e6;
    m->ess_round_trip_eff = d->ess_round_trip_eff;
    m->sqrt_rte = sqrt(d->ess_round_trip_eff);
    m->min_soc = d->min_soc;
    m->max_soc = d->max_soc;
    m->max_regen = d->max_regen;
    m->aux_kw = d->aux_w / 1000.0;
    m->alt_eff = d->alt_eff;
    m->chg_eff = d->chg_eff;
    m->min_fc_time_on = d->min_fc_time_on_s;
    m->idle_fc_kw = d->idle_fc_w / 1000.0;
    m->ess_dischg_to_fc_max_eff_perc = d->ess_dischg_to_fc_max_eff_frac;
    m->ess_chg_to_fc_max_eff_perc = d->ess_chg_to_fc_max_eff_frac;
    m->max_accel_buffer_mph = d->max_accel_buffer_mph;
    m->max_accel_buffer_perc_of_useable_soc = d->max_accel_buffer_frac_of_useable_soc;
    m->perc_high_acc_buf = d->frac_high_acc_buf;
    m->mph_fc_on = d->mph_fc_on;
    m->kw_demand_fc_on = d->kw_demand_fc_on_w / 1000.0;
    m->stop_start = d->stop_start != 0;
    m->force_aux_on_fc = d->force_aux_on_fc != 0;
    m->hybrid = m->powertrain == PT_FASTSIM_HEV || m->powertrain == PT_FASTSIM_PHEV;
    m->h2fc = d->fc_eff_type == PT_FASTSIM_FC_H2FC;
    m->ess_to_fuel_ok_error = d->ess_to_fuel_ok_error;
    m->regen_a = 500.0;
    m->regen_b = 0.99;

    m->no_elec_sys = m->ess_max_kwh == 0.0 || m->ess_max_kw == 0.0 || m->mc_max_kw == 0.0;
    m->no_elec_aux = m->no_elec_sys || m->mc_max_kw <= m->aux_kw || m->force_aux_on_fc;

    /* engine table on the fixed grid */
    const double *fxp, *ffp;
    pti_fastsim_fc_curve(d, &fxp, &ffp);
    double grid[PT_FASTSIM_FC_GRID];
    fc_grid(grid);
    int best = 0;
    for (int k = 0; k < PT_FASTSIM_FC_GRID; k++) {
        m->fc_kw_out[k] = m->fc_max_kw * grid[k];
        m->fc_eff[k] = interp(grid[k], fxp, ffp, PT_FASTSIM_FC_POINTS);
        if (m->fc_eff[k] > m->fc_eff[best]) best = k; /* numpy argmax: first maximum */
    }
    m->max_fc_eff_kw = m->fc_kw_out[best];

    /* motor table on the 1 % grid */
    const double *mxp = d->n_mc_pwr_out_frac ? d->mc_pwr_out_frac : mc_pwr_out_perc_default;
    double mc_eff_map[PT_FASTSIM_MC_POINTS];
    if (d->n_mc_eff) {
        memcpy(mc_eff_map, d->mc_eff, sizeof mc_eff_map);
    } else {
        double large_max = mc_large_baseline[0];
        for (int k = 1; k < PT_FASTSIM_MC_POINTS; k++)
            if (mc_large_baseline[k] > large_max) large_max = mc_large_baseline[k];
        double diff = MC_MODERN_MAX - large_max;
        double a = (m->mc_max_kw - MC_SMALL_KW) / (MC_LARGE_KW - MC_SMALL_KW);
        a = a < 1.0 ? a : 1.0;
        a = a > 0.0 ? a : 0.0;
        for (int k = 0; k < PT_FASTSIM_MC_POINTS; k++)
            mc_eff_map[k] = a * (mc_large_baseline[k] + diff) + (1.0 - a) * mc_small_baseline[k];
    }
    m->mc_kw_in_sorted = 1;
    m->mc_max_elec_in_kw = 0.0;
    for (int k = 0; k < PT_FASTSIM_MC_GRID; k++) {
        double x = k == PT_FASTSIM_MC_GRID - 1 ? 1.0 : k * 0.01; /* numpy linspace(0, 1, 101) */
        m->mc_kw_out[k] = x * m->mc_max_kw;
        m->mc_full_eff[k] = interp(x, mxp, mc_eff_map, PT_FASTSIM_MC_POINTS);
    }
    m->mc_full_eff[0] = 0.0;
    m->mc_full_eff[PT_FASTSIM_MC_GRID - 1] = mc_eff_map[PT_FASTSIM_MC_POINTS - 1];
    m->mc_peak_eff = 0.0;
    for (int k = 0; k < PT_FASTSIM_MC_GRID; k++) {
        m->mc_kw_in[k] = k == 0 ? 0.0 : m->mc_kw_out[k] / m->mc_full_eff[k];
        if (!isfinite(m->mc_kw_in[k])) m->mc_kw_in[k] = 0.0; /* zero efficiency: FASTSim would divide by 0 */
        if (k > 0 && !(m->mc_kw_in[k] > m->mc_kw_in[k - 1])) m->mc_kw_in_sorted = 0;
        if (m->mc_kw_in[k] > m->mc_max_elec_in_kw) m->mc_max_elec_in_kw = m->mc_kw_in[k];
        if (m->mc_full_eff[k] > m->mc_peak_eff) m->mc_peak_eff = m->mc_full_eff[k];
    }
    if (m->powertrain != PT_FASTSIM_CONV) {
        for (int k = 1; k < PT_FASTSIM_MC_GRID; k++)
            if (!(m->mc_full_eff[k] > 0.0)) {
                pt_free(m);
                return pt_diag_fail(diag, PT_ERR_OUT_OF_RANGE, "fastsim.mc_eff_map",
                                    "motor efficiency must be positive above zero power", "> 0");
            }
    }

    /* traction limits and derived energies */
    m->max_regen_kwh = 0.5 * m->veh_kg * (27.0 * 27.0) / (3600.0 * 1000.0);
    double mu = m->wheel_coef_of_fric;
    double w = m->drive_axle_weight_frac;
    m->max_trac_mps2 = (mu * w * m->veh_kg * m->gravity / (1.0 + m->veh_cg_m * mu / m->wheel_base_m)) /
                       (m->veh_kg * m->gravity) * m->gravity;
    m->trac_kw_per_mps = mu * w * m->veh_kg * m->gravity / (1.0 + m->veh_cg_m * mu / m->wheel_base_m) / 1000.0;

    /* step constants */
    m->inv_trans_eff = 1.0 / m->trans_eff;
    m->inv_wheel_radius = 1.0 / m->wheel_radius_m;
    m->half_rho_cda = 0.5 * m->air_density * m->drag_coef * m->frontal_area_m2;
    m->kg_g_crr = m->veh_kg * m->gravity * m->wheel_rr_coef;
    m->g_kg = m->gravity * m->veh_kg;
    m->half_kg = 0.5 * m->veh_kg;
    m->half_iw = 0.5 * m->wheels_inertia_kgm2;
    m->fc_rate_kw_per_s = m->fc_max_kw > 0.0 ? m->fc_max_kw / m->fc_secs : 0.0;
    m->fs_rate_kw_per_s = m->fs_max_kw > 0.0 ? m->fs_max_kw / m->fs_secs : 0.0;
    m->mc_rate_kw_per_s = m->mc_max_kw > 0.0 ? m->mc_max_kw / m->mc_secs : 0.0;
    m->aux_in_kw = m->no_elec_aux ? m->aux_kw / m->alt_eff : m->aux_kw;
    m->inv_fc_max_kw = m->fc_max_kw > 0.0 ? 1.0 / m->fc_max_kw : 0.0;
    m->inv_mc_max_kw = m->mc_max_kw > 0.0 ? 1.0 / m->mc_max_kw : 0.0;
    for (int k = 0; k < PT_FASTSIM_FC_GRID; k++) m->inv_fc_eff[k] = m->fc_eff[k] != 0.0 ? 1.0 / m->fc_eff[k] : 0.0;
    for (int k = 0; k < PT_FASTSIM_MC_GRID; k++) m->inv_mc_eff[k] = m->mc_full_eff[k] > 0.0 ? 1.0 / m->mc_full_eff[k] : 0.0;
    {
        int k = 0;
        for (int j = 0; j <= PT_FASTSIM_FC_GUESS; j++) {
            double x = (double)j / PT_FASTSIM_FC_GUESS;
            while (k + 1 < PT_FASTSIM_FC_GRID && grid[k + 1] <= x) k++;
            m->fc_guess[j] = (unsigned char)k;
        }
    }
    if (m->mc_kw_in_sorted && m->mc_max_elec_in_kw > 0.0) {
        m->in_bucket_scale = PT_FASTSIM_IN_BUCKETS / m->mc_max_elec_in_kw;
        int k = 0;
        for (int bkt = 0; bkt <= PT_FASTSIM_IN_BUCKETS; bkt++) {
            double lo = bkt / m->in_bucket_scale;
            while (k + 1 < PT_FASTSIM_MC_GRID && m->mc_kw_in[k + 1] <= lo) k++;
            m->in_bucket[bkt] = (unsigned char)k;
        }
    }
    if (m->ess_max_kwh > 0.0) {
        m->inv_kwh = 1.0 / m->ess_max_kwh;
        m->kwh_3600 = m->ess_max_kwh * 3600.0;
        m->kwh_sqrt_rte_3600 = m->ess_max_kwh * m->sqrt_rte * 3600.0;
        m->kwh_3600_over_sqrt_rte = m->ess_max_kwh / m->sqrt_rte * 3600.0;
        m->inv_sqrt_rte = 1.0 / m->sqrt_rte;
        m->regen_buff_c = 0.5 * m->veh_kg * (1.0 / 1000.0) * (1.0 / 3600.0) * m->mc_peak_eff * m->max_regen;
        double vb = m->max_accel_buffer_mph / PT_FASTSIM_MPH_PER_MPS;
        m->vb2 = vb * vb;
        m->inv_vb2 = m->vb2 > 0.0 ? 1.0 / m->vb2 : 0.0;
        double a1 = m->max_accel_buffer_perc_of_useable_soc * (m->max_soc - m->min_soc), a2 = m->max_regen_kwh / m->ess_max_kwh;
        m->accel_buf_frac = a2 < a1 ? a2 : a1;
    }
    *out = m;
    return PT_OK;
}

void pt_fastsim_destroy(pt_fastsim *model) { pt_free(model); }

pt_fastsim_powertrain pt_fastsim_powertrain_of(const pt_fastsim *model) { return model->powertrain; }

void pt_fastsim_get_tables(const pt_fastsim *m, pt_fastsim_tables *out)
{
    out->fc_out_kw = m->fc_kw_out;
    out->fc_eff = m->fc_eff;
    out->mc_out_kw = m->mc_kw_out;
    out->mc_eff = m->mc_full_eff;
    out->mc_in_kw = m->mc_kw_in;
    out->max_fc_eff_w = m->max_fc_eff_kw * 1000.0;
    out->mc_max_elec_in_w = m->mc_max_elec_in_kw * 1000.0;
    out->max_trac_accel_mps2 = m->max_trac_mps2;
}

double pt_fastsim_fc_eff_at(const pt_fastsim *m, double p_w)
{
    double p = p_w / 1000.0;
    double key = p < m->fc_max_kw ? p : m->fc_max_kw;
    int k = pti_fastsim_first_above(m->fc_kw_out, PT_FASTSIM_FC_GRID, m->fc_max_kw > 0.0, key) - 1;
    if (k < 0) k = PT_FASTSIM_FC_GRID - 1;
    return m->fc_eff[k];
}

double pt_fastsim_mc_eff_at(const pt_fastsim *m, double p_w)
{
    double p = p_w / 1000.0;
    if (p == m->mc_max_kw) return m->mc_full_eff[PT_FASTSIM_MC_GRID - 1];
    double key = m->mc_max_kw - 0.01 < p ? m->mc_max_kw - 0.01 : p;
    int k = pti_fastsim_first_above(m->mc_kw_out, PT_FASTSIM_MC_GRID, m->mc_max_kw > 0.0, key) - 1;
    if (k < 1) k = 1;
    return m->mc_full_eff[k];
}
