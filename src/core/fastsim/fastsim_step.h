/* fastsim_step.h - FASTSim's step physics, written once (not installed).
 *
 * Every formula of a FASTSim step that more than one time loop needs is a static inline
 * function here: the component limits (engine ramp, battery discharge and charge, the motor's
 * electrical-input, ramp and regen limits, the driveline limit), the road load, the regen share
 * and the friction brake, the driveline losses, the motor's electrical power, the battery's
 * energy and loss, the engine's fuel power, and the grid look-ups they stand on. The reference
 * path of fastsim_run.c (FASTSim's step functions in order, for any vehicle the model accepts),
 * the conventional loop (fastsim_conv_loop.inc) and the battery-electric block loop
 * (fastsim_bev_lean.inc) all call these, so they are the same operations in the same order and
 * give the same bits (tests/unit/test_fastsim_model.c compares them exactly). A caller passing
 * dt = 1 or inv_dt = 1 as a constant gets the products by 1 folded away, exactly.
 *
 * Units as in FASTSim: kW, kWh, s, m/s (fastsim_internal.h). Python's builtin min/max are
 * reproduced (pmin/pmax: the first argument wins ties and NaN handling matches), and so are
 * numpy's argmax-of-mask index rules (the floor look-ups; see FASTSIM_MODEL.md section 2).
 */
#ifndef PT_FASTSIM_STEP_H
#define PT_FASTSIM_STEP_H

#include "fastsim_internal.h"

#include <math.h>

static inline double pmax(double a, double b) { return b > a ? b : a; }
static inline double pmin(double a, double b) { return b < a ? b : a; }

#define MC_LAST (PT_FASTSIM_MC_GRID - 1)

/* ---- grid look-ups -------------------------------------------------------------------- */

/* largest k with a[k] <= key on an increasing grid, from a guess g (-1: none, as FASTSim's
 * argmax(a > key) - 1 before its wrap-around) */
static inline int floor_from_guess(const double *a, int n, int g, double key)
{
    if (g < 0) g = 0;
    if (g > n - 1) g = n - 1;
    if (g + 1 < n && a[g + 1] <= key) {
        do g++;
        while (g + 1 < n && a[g + 1] <= key);
    } else {
        while (g >= 0 && a[g] > key) g--;
    }
    return g;
}

/* the engine grid's index guess from a table at 0.1 % of power (no branches on the regime) */
static inline int fc_guess(const pt_fastsim *m, double p_kw)
{
    double x = p_kw * m->inv_fc_max_kw * PT_FASTSIM_FC_GUESS;
    int j = x > 0.0 ? (x < PT_FASTSIM_FC_GUESS ? (int)x : PT_FASTSIM_FC_GUESS) : 0;
    return m->fc_guess[j];
}

/* the floor of key on the motor output grid (largest k with mc_kw_out[k] <= key, -1 when none)
 * for key < mc_max_kw, without a search: the grid is mc_max k/100, so the guess key/mc_max*100
 * is within one of the floor (the rounding of both is ~1e-15 relative, far below one grid
 * step) and one comparison on each side makes it exact */
static inline int mc_out_floor(const pt_fastsim *m, double key)
{
    double g = key * m->inv_mc_max_kw * 100.0;
    int k = g > 0.0 ? (g < 99.0 ? (int)g : 99) : 0;
    return k + (m->mc_kw_out[k + 1] <= key) - (m->mc_kw_out[k] > key);
}

/* index of the "floor" of x on the motor output grid, clamped to >= 1 (k == -1, no grid point
 * <= key: FASTSim gives 1) */
static inline int mc_out_idx(const pt_fastsim *m, double x)
{
    int k = mc_out_floor(m, pmin(m->mc_max_kw - 0.01, x));
    return k < 1 ? 1 : k;
}

/* argmax(mc_kw_in > key) - 1 (before numpy's wrap of -1): the largest k with mc_kw_in[k] <= key
 * when the grid increases (bucket start, then corrected against the grid: exact), else a scan */
static inline int mc_in_floor(const pt_fastsim *m, double key)
{
    if (!m->mc_kw_in_sorted) return pti_fastsim_first_above(m->mc_kw_in, PT_FASTSIM_MC_GRID, 0, key) - 1;
    double b = key * m->in_bucket_scale;
    int g = b > 0.0 ? (b < PT_FASTSIM_IN_BUCKETS ? m->in_bucket[(int)b] : m->in_bucket[PT_FASTSIM_IN_BUCKETS]) : 0;
    g = floor_from_guess(m->mc_kw_in, PT_FASTSIM_MC_GRID, g, key);
    /* no element above the key: numpy's argmax is 0, so the index is -1 */
    return g == PT_FASTSIM_MC_GRID - 1 ? -1 : g;
}

/* the same on the motor input grid (generating paths), clamped to >= 1 */
static inline int mc_in_idx(const pt_fastsim *m, double x)
{
    int k = mc_in_floor(m, pmin(m->mc_max_elec_in_kw - 0.01, x));
    return k < 1 ? 1 : k;
}

/* ---- limits (set_misc_calcs, set_comp_lims) -------------------------------------------- */

/* the engine is forced on for high acceleration below the SOC buffer (high_acc_fc_on) */
static inline int fs_high_acc_fc_on(const pt_fastsim *m, double soc0, int high_prev)
{
    return soc0 < m->min_soc || (high_prev && soc0 < m->min_soc + m->perc_high_acc_buf);
}

/* engine output limit after its ramp (cur_max_fc_kw_out) */
static inline double fs_fc_limit_kw(const pt_fastsim *m, double fc_prev_kw, double dt)
{
    return pmin(m->fc_max_kw, fc_prev_kw + m->fc_rate_kw_per_s * dt);
}

/* battery discharge limit at the previous SOC (cur_ess_max_kw_out), for a vehicle with an
 * electrical system (FASTSim's test of ess_max_kwh == 0 is then always false: no_elec_sys) */
static inline double fs_ess_discharge_limit_kw(const pt_fastsim *m, double soc0, double inv_dt)
{
    double cap = soc0 < m->min_soc ? 0.0 : m->kwh_sqrt_rte_3600 * (soc0 - m->min_soc) * inv_dt;
    return pmin(m->ess_max_kw, cap);
}

/* battery charge limit at the previous SOC (cur_max_ess_chg_kw) */
static inline double fs_ess_charge_limit_kw(const pt_fastsim *m, double soc0, double inv_dt)
{
    return pmin(pmax((m->max_soc - soc0) * m->kwh_3600_over_sqrt_rte * inv_dt, 0.0), m->ess_max_kw);
}

/* the motor output the electrical power available allows (mc_elec_in_lim_kw) */
static inline double fs_mc_elec_in_limit_kw(const pt_fastsim *m, double cur_elec_kw)
{
    if (!(cur_elec_kw > 0.0)) return 0.0;
    double max_in = m->mc_max_elec_in_kw, avail = pmin(cur_elec_kw, max_in);
    if (avail == max_in) return pmin(m->mc_kw_out[MC_LAST], m->mc_max_kw);
    int k = mc_in_floor(m, pmin(max_in - 0.01, avail));
    if (k < 0) k = MC_LAST; /* numpy index -1 */
    return pmin(m->mc_kw_out[k], m->mc_max_kw);
}

/* the motor output limit after its ramp (cur_max_mc_kw_out) */
static inline double fs_mc_out_limit_kw(const pt_fastsim *m, double elec_in_lim_kw, double mc_prev_kw, double dt)
{
    double transi = fabs(mc_prev_kw) + m->mc_rate_kw_per_s * dt;
    return pmax(pmin(pmin(elec_in_lim_kw, transi), (m->stop_start ? 0.0 : 1.0) * m->mc_max_kw), -m->mc_max_kw);
}

/* the regen the motor and battery accept at the charge limit (cur_max_mech_mc_kw_in) */
static inline double fs_regen_acceptance_kw(const pt_fastsim *m, double chg_lim_kw)
{
    double mc_max = m->mc_max_kw, lim;
    if (chg_lim_kw == 0.0)
        lim = 0.0;
    else if (mc_max == chg_lim_kw)
        lim = pmin(mc_max, chg_lim_kw * m->inv_mc_eff[MC_LAST]);
    else
        lim = pmin(mc_max, chg_lim_kw * m->inv_mc_eff[mc_out_idx(m, chg_lim_kw)]);
    return pmin(lim, mc_max);
}

/* the driveline output limit (cur_max_trans_kw_out): the motor and engine limits less X (the
 * accessories when the engine carries them, else the battery's shortfall), and tyre grip at the
 * speed the traction limit allows */
static inline double fs_trans_limit_kw(const pt_fastsim *m, double mc_lim_kw, double fc_lim_kw, double x_kw, double v0,
                                       double dt)
{
    return pmin((mc_lim_kw + fc_lim_kw - x_kw) * m->trans_eff,
                m->trac_kw_per_mps * (v0 + m->max_trac_mps2 * dt) * m->inv_trans_eff);
}

/* ---- road load, braking, driveline (set_power_calcs) ------------------------------------ */

typedef struct fs_road {
    double drag, accel, ascent, rr, tire, whl; /* kW; whl = the wheel demand (cyc_whl_kw_req) */
} fs_road;

/* the grade's forces (N): climbing m g sin(atan grade) and rolling m g Crr cos(atan grade) */
static inline double fs_ascent_n(const pt_fastsim *m, double sin_g) { return m->g_kg * sin_g; }
static inline double fs_rolling_n(const pt_fastsim *m, double cos_g) { return m->kg_g_crr * cos_g; }

/* road load from v0 to v over one step (vbar the mean speed, its cube for the drag), with the
 * grade's forces of fs_ascent_n and fs_rolling_n */
static inline fs_road fs_road_load(const pt_fastsim *m, double v0, double v, double inv_dt, double ascent_n,
                                   double rolling_n)
{
    fs_road r;
    double vbar = (v0 + v) * 0.5;
    r.drag = m->half_rho_cda * (vbar * vbar * vbar) * 1e-3;
    r.accel = m->half_kg * inv_dt * (v * v - v0 * v0) * 1e-3;
    r.ascent = ascent_n * vbar * 1e-3;
    r.rr = rolling_n * vbar * 1e-3;
    double w = v * m->inv_wheel_radius, w0 = v0 * m->inv_wheel_radius;
    r.tire = m->half_iw * inv_dt * (w * w - w0 * w0) * 1e-3;
    r.whl = r.drag + r.accel + r.ascent + r.rr + r.tire;
    return r;
}

/* exp of the regen curve's argument; below -50 the term 500 exp(x) < 1e-19 no longer changes
 * 1 + 500 exp(x) (half an ulp of 1 is 1.1e-16), so 0 gives the identical result without exp */
static inline double regen_exp(double x) { return x < -50.0 ? 0.0 : exp(x); }

/* FASTSim's regen share at the target (mph) with the previous achieved speed v0 */
static inline double fs_regen_perc(const pt_fastsim *m, double mph, double v0)
{
    return m->max_regen / (1.0 + m->regen_a * regen_exp(-m->regen_b * ((mph + v0 * PT_FASTSIM_MPH_PER_MPS) / 2.0 + 1.0)));
}

/* regen at the wheels for a braking demand whl < 0: the share of it, within the acceptance */
static inline double fs_regen_kw(double accept_kw, double perc, double whl_kw)
{
    return pmax(pmin(accept_kw, perc * -whl_kw), 0.0);
}

/* the friction brake takes what regen does not */
static inline double fs_fric_kw(double regen_kw, double whl_kw) { return -pmin(regen_kw + whl_kw, 0.0); }

/* driveline input for its output (losses both ways) */
static inline double fs_trans_in_kw(const pt_fastsim *m, double trans_out_kw)
{
    return trans_out_kw * (trans_out_kw > 0.0 ? m->inv_trans_eff : m->trans_eff);
}

/* ---- motor, battery, engine ------------------------------------------------------------ */

/* the accessory-free SOC the drive aims to keep for accelerating at speed v (accel_buff_soc) */
static inline double fs_accel_buff_soc(const pt_fastsim *m, double v)
{
    return pmin(pmax((m->vb2 - v * v) * m->inv_vb2 * m->accel_buf_frac + m->min_soc, m->min_soc), m->max_soc);
}

/* the motor's mechanical power when the driveline needs trans_in <= 0: regen within its
 * acceptance (vehicles without an engine) */
static inline double fs_mc_regen_mech_kw(double accept_kw, double trans_in_kw)
{
    return pmin(-pmin(accept_kw, -trans_in_kw), -trans_in_kw);
}

/* the motor's electrical power for its mechanical power (efficiency by the floor look-ups) */
static inline double fs_mc_elec_kw(const pt_fastsim *m, double mc_mech_kw)
{
    if (mc_mech_kw == 0.0) return 0.0;
    if (mc_mech_kw < 0.0)
        return mc_mech_kw * -1.0 == m->mc_max_elec_in_kw ? mc_mech_kw * m->mc_full_eff[MC_LAST]
                                                         : mc_mech_kw * m->mc_full_eff[mc_in_idx(m, mc_mech_kw * -1.0)];
    return m->mc_max_kw == mc_mech_kw ? mc_mech_kw * m->inv_mc_eff[MC_LAST]
                                      : mc_mech_kw * m->inv_mc_eff[mc_out_idx(m, mc_mech_kw)];
}

/* battery output for the motor's electrical power, with the accessories unless the engine
 * carries them (aux_on_fc) */
static inline double fs_ess_out_kw(const pt_fastsim *m, double mc_elec_kw, int aux_on_fc)
{
    return aux_on_fc ? mc_elec_kw - 0.0 : mc_elec_kw + m->aux_in_kw - 0.0;
}

/* the battery energy (kWh) a step of dt with output ess_out takes, sqrt(round-trip efficiency)
 * each way, and its loss (kW) */
static inline double fs_ess_kwh_used(const pt_fastsim *m, double ess_out_kw, double dt, double *loss_kw)
{
    if (ess_out_kw < 0.0) {
        *loss_kw = -ess_out_kw - (-ess_out_kw * m->sqrt_rte);
        return ess_out_kw * dt * (1.0 / 3.6e3) * m->sqrt_rte;
    }
    *loss_kw = ess_out_kw * m->inv_sqrt_rte - ess_out_kw;
    return ess_out_kw * dt * (1.0 / 3.6e3) * m->inv_sqrt_rte;
}

/* engine output: what the driveline needs beyond the motor, with the accessories when the
 * engine carries them (aux_kw, else 0), within the engine's limit (set_fc_power) */
static inline double fs_fc_out_kw(double fc_lim_kw, double trans_in_kw, double mc_mech_kw, double aux_kw)
{
    return pmin(fc_lim_kw, pmax(0.0, trans_in_kw - mc_mech_kw + aux_kw));
}

/* fuel power for the engine output (efficiency by the floor look-up; 0 where it is 0) */
static inline double fs_fc_in_kw(const pt_fastsim *m, double fc_out_kw)
{
    if (fc_out_kw == 0.0) return 0.0;
    double key = pmin(fc_out_kw, m->fc_max_kw);
    int k = floor_from_guess(m->fc_kw_out, PT_FASTSIM_FC_GRID, fc_guess(m, key), key);
    if (k < 0) k = PT_FASTSIM_FC_GRID - 1; /* numpy index -1 */
    return fc_out_kw * m->inv_fc_eff[k];
}

#endif
