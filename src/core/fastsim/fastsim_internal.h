/* fastsim_internal.h - the private layout of pt_fastsim (FASTSim's derived vehicle, in kW).
 *
 * Powers are in kW and energies in kWh here, as in FASTSim, so that its fixed 0.01 kW offsets
 * and its equality tests (P == mc_max_kw) act the same; the public API is SI.
 */
#ifndef PT_FASTSIM_INTERNAL_H
#define PT_FASTSIM_INTERNAL_H

#include "pt/pt_fastsim.h"

struct pt_fastsim {
    pt_fastsim_powertrain powertrain;
    int veh_year;
    /* body (native keys) */
    double veh_kg, drag_coef, frontal_area_m2, wheel_rr_coef, wheel_radius_m, wheels_inertia_kgm2;
    double trans_eff, air_density, gravity;
    double veh_cg_m, wheel_base_m, wheel_coef_of_fric, drive_axle_weight_frac;
    /* components, kW / kWh / s */
    double fs_max_kw, fs_secs, fs_kwh;
    double fc_max_kw, fc_secs;
    double mc_max_kw, mc_secs;
    double ess_max_kw, ess_max_kwh, ess_round_trip_eff, sqrt_rte, min_soc, max_soc;
    double max_regen, aux_kw, alt_eff, chg_eff;
    double min_fc_time_on, idle_fc_kw;
    double ess_dischg_to_fc_max_eff_perc, ess_chg_to_fc_max_eff_perc;
    double max_accel_buffer_mph, max_accel_buffer_perc_of_useable_soc, perc_high_acc_buf;
    double mph_fc_on, kw_demand_fc_on, ess_to_fuel_ok_error;
    int stop_start, force_aux_on_fc;
    int hybrid; /* HEV or PHEV: the forced-on engine states apply */
    int h2fc;   /* fuel cell (fc_eff_type H2FC): it feeds the motor's bus, not the driveline */
    /* derived */
    int no_elec_sys, no_elec_aux;
    double fc_kw_out[PT_FASTSIM_FC_GRID];
    double fc_eff[PT_FASTSIM_FC_GRID];
    double max_fc_eff_kw;
    double mc_kw_out[PT_FASTSIM_MC_GRID];
    double mc_full_eff[PT_FASTSIM_MC_GRID];
    double mc_kw_in[PT_FASTSIM_MC_GRID];
    int mc_kw_in_sorted;          /* 1: strictly increasing, binary search is exact */
    double mc_max_elec_in_kw;
    double mc_peak_eff;
    double max_regen_kwh;
    double max_trac_mps2;
    double trac_kw_per_mps;       /* mu w m g / (1 + h mu / L) / 1000 */
    double regen_a, regen_b;
    /* constants of the step, precomputed so that the time loop multiplies instead of dividing */
    double inv_trans_eff, inv_wheel_radius, half_rho_cda, kg_g_crr, g_kg, half_kg, half_iw;
    double fc_rate_kw_per_s, fs_rate_kw_per_s, mc_rate_kw_per_s, aux_in_kw;
    double inv_fc_max_kw, inv_mc_max_kw;
    double inv_fc_eff[PT_FASTSIM_FC_GRID];   /* 0 where the efficiency is 0 (no fuel, as FASTSim) */
    double inv_mc_eff[PT_FASTSIM_MC_GRID];   /* element 0 unused (0) */
    double inv_kwh, kwh_3600, kwh_sqrt_rte_3600, kwh_3600_over_sqrt_rte, inv_sqrt_rte;
    double regen_buff_c, inv_vb2, vb2, accel_buf_frac;
    /* O(1) start for the floor look-up on the (increasing) motor input grid: bucket b covers
     * [b, b+1) / in_bucket_scale and holds the largest k with mc_kw_in[k] <= its lower end */
#define PT_FASTSIM_FC_GUESS 1000
    unsigned char fc_guess[PT_FASTSIM_FC_GUESS + 1]; /* floor index at power fraction j / 1000 */
#define PT_FASTSIM_IN_BUCKETS 512
    double in_bucket_scale;
    unsigned char in_bucket[PT_FASTSIM_IN_BUCKETS + 1];
};

/* pt_fastsim_run through FASTSim's step functions in order (no fast path); for tests. */
pt_status pti_fastsim_run_reference(const pt_fastsim *m, const pt_series *cycle, double init_soc,
                                   pt_fastsim_recorder recorder, void *ctx, pt_fastsim_result *out);

/* FASTSim's PHEV utility factor at a charge-depleting distance (miles), and its table (the
 * number of points; the arrays point into static data) */
double pti_fastsim_utility_factor(double miles);
int pti_fastsim_uf_table(const double **miles, const double **uf);

/* First index k with a[k] > x, or 0 when there is none (numpy argmax of a boolean mask). */
int pti_fastsim_first_above(const double *a, int n, int sorted, double x);

#endif
