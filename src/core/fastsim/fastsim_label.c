/* fastsim_label.c - FASTSim's label fuel economy (simdrivelabel.get_label_fe) for Conv and BEV.
 *
 * Source: NREL FASTSim simdrivelabel.py and longparams.json (LD_FE_Adj_Coef), as written up in
 * ../shared/docs/FASTSIM_MODEL.md section 9.
 *   lab (unadjusted) city = udds mpgge, highway = hwfet mpgge, combined = 1/(0.55/city + 0.45/hwy);
 *   adjusted = 1/(a + b/lab) with (a, b) = city (0.003259, 1.1805), highway (0.001376, 1.3466)
 *   for model years before 2017 (the "2008" set), city (0.004091, 1.1601), highway
 *   (0.003191, 1.2945) from 2017; adjusted combined = 1/(0.55/city + 0.45/hwy).
 *   BEV: lab kWh/mi = DC battery energy per mile; mpge = 33.7/(kWh/mi); adjusted mpge =
 *   max(1/(a + b/mpge), 0.7 mpge) (the adjustment capped at 30 %); wall kWh/mi =
 *   33.7/adjusted/0.86; combined kWh/mi = 0.55 city + 0.45 highway; range = usable battery energy
 *   (max_soc - min_soc) E_max / (adjusted combined x 0.86), as in FASTSim's Excel results.
 *   Conventional range = tank kWh / 33.7 x adjusted combined mpgge.
 *   PHEV: FASTSim's charge-depleting / charge-sustaining procedure (get_label_fe_phev), below.
 * The 0-60 mph acceleration test of get_label_fe is not reproduced.
 */
#include "fastsim_internal.h"

#include <math.h>
#include <string.h>

#include "fastsim_uf.inc"

static const double adj_2008[4] = {0.003259, 1.1805, 0.001376, 1.3466};
static const double adj_2017[4] = {0.004091, 1.1601, 0.003191, 1.2945};

double pt_fastsim_epa_adjust(double lab_mpgge, int veh_year, int highway)
{
    const double *c = veh_year < 2017 ? adj_2008 : adj_2017;
    int k = highway ? 2 : 0;
    return 1.0 / (c[k] + c[k + 1] / lab_mpgge);
}

static double bev_adjust_kwh_per_mi(double lab_kwh_per_mi, int veh_year, int highway)
{
    double mpge = (1.0 / lab_kwh_per_mi) * PT_FASTSIM_KWH_PER_GGE;
    double adj = pt_fastsim_epa_adjust(mpge, veh_year, highway);
    double capped = mpge * (1.0 - PT_FASTSIM_MAX_EPA_ADJ);
    double best = capped > adj ? capped : adj;
    return (1.0 / best) * PT_FASTSIM_KWH_PER_GGE / PT_FASTSIM_CHARGER_EFF;
}

/* FASTSim's utility factor at a charge-depleting distance: the table value at the largest
 * tabulated distance <= miles (scipy interp1d kind "previous"); FASTSim raises an error outside
 * the table, here the ends hold */
double pti_fastsim_utility_factor(double miles)
{
    int lo = 0, hi = FASTSIM_UF_POINTS - 1;
    if (!(miles >= fastsim_uf_miles[0])) return fastsim_uf[0];
    if (miles >= fastsim_uf_miles[hi]) return fastsim_uf[hi];
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (fastsim_uf_miles[mid] <= miles)
            lo = mid;
        else
            hi = mid;
    }
    return fastsim_uf[lo];
}

int pti_fastsim_uf_table(const double **miles, const double **uf)
{
    *miles = fastsim_uf_miles;
    *uf = fastsim_uf;
    return FASTSIM_UF_POINTS;
}

#define PHEV_MAX_CYCS 250 /* charge-depleting cycles a label may need (a 1000-mile battery on udds: 134) */

/* one cycle's PHEV label figures (get_label_fe_phev, per cycle) */
typedef struct phev_cycle {
    double lab_mpgge, lab_kwh_per_mi, adj_mpgge, adj_kwh_per_mi, adj_cd_mpgge, adj_cs_mpgge, adj_cd_miles;
} phev_cycle;

/* adjusted mpgge of a run's fuel over the cycle's distance, within FASTSim's 30 % cap */
static double phev_adj_mpgge(double dist_mi, double fs_kwh, const double *c, int highway)
{
    double lab = dist_mi / (fs_kwh / PT_FASTSIM_KWH_PER_GGE);
    int k = highway ? 2 : 0;
    double adj = 1.0 / (c[k] + c[k + 1] / lab);
    double cap = lab * (1.0 - PT_FASTSIM_MAX_EPA_ADJ);
    return adj > cap ? adj : cap;
}

/* adjusted (DC) kWh per mile of a lab figure, within the 30 % cap; 0 stays 0 */
static double phev_adj_kwh(double lab_kwh, const double *c, int highway)
{
    if (lab_kwh == 0.0) return 0.0;
    double mpge = (1.0 / lab_kwh) * PT_FASTSIM_KWH_PER_GGE;
    int k = highway ? 2 : 0;
    double adj = 1.0 / (c[k] + c[k + 1] / mpge);
    double cap = (1.0 - PT_FASTSIM_MAX_EPA_ADJ) * mpge;
    return 1.0 / (adj > cap ? adj : cap) * PT_FASTSIM_KWH_PER_GGE;
}

/* The charge-depleting run cd (from max_soc) gives the battery energy per mile; the number of
 * cycles the usable window lasts, n = (max_soc - min_soc) E / (kWh/mi x cycle miles), splits
 * into floor(n) depleting cycles and a transition cycle of which frac = n mod floor(n) is
 * electric. The transition and the charge-sustaining run (from min_soc + 0.01) give the fuel.
 * Each cycle's share of driving comes from the utility factor at the distance driven so far;
 * the lab and adjusted figures weight the depleting and sustaining parts by it. */
static pt_status phev_cycle_label(const pt_fastsim *m, const pt_series *cyc, int highway, double regen_soc_buffer,
                                  pt_fastsim_result *cd, pt_fastsim_result *cs, phev_cycle *o)
{
    const double *c = m->veh_year < 2017 ? adj_2008 : adj_2017;
    pt_status st = pt_fastsim_run(m, cyc, m->max_soc, NULL, NULL, cd);
    if (st != PT_OK) return st;
    double total_cd_miles = (m->max_soc - m->min_soc) * m->ess_max_kwh / cd->battery_kwh_per_mi;
    double cd_cycs = total_cd_miles / cd->distance_mi;
    if (!(cd_cycs >= 0.0) || cd_cycs > PHEV_MAX_CYCS) return PT_ERR_OUT_OF_RANGE;
    double n_full = floor(cd_cycs);
    int nf = (int)n_full, nc = (int)ceil(cd_cycs);
    /* a whole number of depleting cycles (or none) leaves FASTSim's arrays of unequal length */
    if (nc < 1 || nc != nf + 1) return PT_ERR_OUT_OF_RANGE;
    double frac = fmod(cd_cycs, n_full);
    double cd_ess_kwh_per_mi = cd->battery_kwh_per_mi;
    double lab_iter_uf[PHEV_MAX_CYCS + 2];
    for (int k = 0; k <= nc; k++) lab_iter_uf[k] = pti_fastsim_utility_factor((double)k * cd->distance_mi);
    /* FASTSim also runs a transition cycle from max_soc - floor(n) x (the depleting run's SOC
     * drop) and uses none of its figures (the Excel method): it is not run here */
    double trans_ess_kwh_per_mi = cd_ess_kwh_per_mi * frac;
    st = pt_fastsim_run(m, cyc, m->min_soc + 0.01, NULL, NULL, cs);
    if (st != PT_OK) return st;
    double dist = cs->distance_mi;
    double cs_fs_kwh = cs->fuel_j / 3.6e6;
    double cs_fs_gal = cs_fs_kwh / PT_FASTSIM_KWH_PER_GGE;
    double trans_fs_gal = cs_fs_gal * (1.0 - frac);
    double trans_fs_kwh = cs_fs_kwh * (1.0 - frac);
    double lab_uf_gpm_trans = trans_fs_gal * (lab_iter_uf[nc] - lab_iter_uf[nc - 1]) / dist;
    int flat = m->max_soc - regen_soc_buffer - cs->soc_min < 0.01;
    double cd_miles = flat ? 1000.0 : ceil(cd_cycs) * dist;
    double cs_mpg = dist / cs_fs_gal;
    double lab_uf = pti_fastsim_utility_factor(cd_miles);
    double uf_max = lab_iter_uf[0];
    for (int k = 1; k <= nc; k++) uf_max = lab_iter_uf[k] > uf_max ? lab_iter_uf[k] : uf_max;
    double cd_mpg = uf_max / lab_uf_gpm_trans;
    o->lab_mpgge = 1.0 / (lab_uf / cd_mpg + (1.0 - lab_uf) / cs_mpg);
    /* battery energy per mile of each cycle: 0, floor(n) depleting cycles, the transition, 0 */
    double lab_iter_kwh[PHEV_MAX_CYCS + 3];
    int nk = nf + 3;
    lab_iter_kwh[0] = 0.0;
    for (int k = 1; k <= nf; k++) lab_iter_kwh[k] = cd_ess_kwh_per_mi;
    lab_iter_kwh[nf + 1] = trans_ess_kwh_per_mi;
    lab_iter_kwh[nf + 2] = 0.0;
    double lab_kwh_sum = 0.0;
    for (int k = 1; k <= nf + 1; k++) lab_kwh_sum += lab_iter_kwh[k] * (lab_iter_uf[k] - lab_iter_uf[k - 1]);
    o->lab_kwh_per_mi = (0.0 + lab_kwh_sum + 0.0) / uf_max;
    /* adjusted: each cycle's figures through the EPA adjustment, the depleting distance again */
    double adj_trans_mpgge = phev_adj_mpgge(dist, trans_fs_kwh, c, highway);
    double adj_cs_mpgge_it = phev_adj_mpgge(dist, cs_fs_kwh, c, highway);
    double adj_iter_kwh[PHEV_MAX_CYCS + 3];
    for (int k = 0; k < nk; k++) adj_iter_kwh[k] = phev_adj_kwh(lab_iter_kwh[k], c, highway);
    double adj_iter_cd_miles[PHEV_MAX_CYCS + 3];
    adj_iter_cd_miles[0] = 0.0;
    for (int k = 1; k < nc + 2; k++) {
        if (k <= nf)
            adj_iter_cd_miles[k] = adj_iter_cd_miles[k - 1] + cd_ess_kwh_per_mi * dist / adj_iter_kwh[k];
        else if (k == nf + 1)
            adj_iter_cd_miles[k] = adj_iter_cd_miles[k - 1] + trans_ess_kwh_per_mi * dist / adj_iter_kwh[k];
        else
            adj_iter_cd_miles[k] = 0.0;
    }
    double adj_cd_max = adj_iter_cd_miles[0];
    for (int k = 1; k < nc + 2; k++) adj_cd_max = adj_iter_cd_miles[k] > adj_cd_max ? adj_iter_cd_miles[k] : adj_cd_max;
    o->adj_cd_miles = flat ? 1000.0 : adj_cd_max;
    double adj_iter_uf[PHEV_MAX_CYCS + 3] = {0};
    for (int k = 0; k < nc + 2; k++) adj_iter_uf[k] = pti_fastsim_utility_factor(adj_iter_cd_miles[k]);
    double adj_uf_max = adj_iter_uf[0];
    for (int k = 1; k < nc + 2; k++) adj_uf_max = adj_iter_uf[k] > adj_uf_max ? adj_iter_uf[k] : adj_uf_max;
    /* the last depleting step's share (diff()[-2]) and what the sustaining part keeps */
    double gpm_trans = (1.0 / adj_trans_mpgge) * (adj_iter_uf[nc] - adj_iter_uf[nc - 1]);
    double gpm_cs = (1.0 / adj_cs_mpgge_it) * (1.0 - adj_iter_uf[nc]);
    double adj_kwh_sum = 0.0;
    for (int k = 0; k < nk; k++) adj_kwh_sum += adj_iter_kwh[k] * (k == 0 ? 0.0 : adj_iter_uf[k] - adj_iter_uf[k - 1]);
    o->adj_cd_mpgge = 1.0 / gpm_trans * adj_uf_max;
    o->adj_cs_mpgge = 1.0 / gpm_cs * (1.0 - adj_uf_max);
    double adj_uf = pti_fastsim_utility_factor(o->adj_cd_miles);
    o->adj_mpgge = 1.0 / (adj_uf / o->adj_cd_mpgge + (1.0 - adj_uf) / o->adj_cs_mpgge);
    o->adj_kwh_per_mi = adj_kwh_sum / adj_uf_max / m->chg_eff;
    return PT_OK;
}

static pt_status phev_label(const pt_fastsim *m, const pt_series *udds, const pt_series *hwfet, pt_fastsim_label *out)
{
    double mph60 = 60.0 * (1.0 / PT_FASTSIM_MPH_PER_MPS);
    double a = (0.5 * m->veh_kg * (mph60 * mph60)) * (1.0 / 3600.0) * (1.0 / 1000.0) * m->max_regen * m->mc_peak_eff /
               m->ess_max_kwh;
    double b = (m->max_soc - m->min_soc) / 2.0;
    double regen_soc_buffer = b < a ? b : a;
    phev_cycle pc, ph;
    pt_status st = phev_cycle_label(m, udds, 0, regen_soc_buffer, &out->city, &out->city_cs, &pc);
    if (st == PT_OK) st = phev_cycle_label(m, hwfet, 1, regen_soc_buffer, &out->highway, &out->highway_cs, &ph);
    if (st != PT_OK) return st;
    out->lab_city_mpgge = pc.lab_mpgge;
    out->lab_highway_mpgge = ph.lab_mpgge;
    out->lab_combined_mpgge = 1.0 / (0.55 / pc.lab_mpgge + 0.45 / ph.lab_mpgge);
    out->lab_city_kwh_per_mi = pc.lab_kwh_per_mi;
    out->lab_highway_kwh_per_mi = ph.lab_kwh_per_mi;
    out->lab_combined_kwh_per_mi = 0.55 * pc.lab_kwh_per_mi + 0.45 * ph.lab_kwh_per_mi;
    out->adj_city_mpgge = pc.adj_mpgge;
    out->adj_highway_mpgge = ph.adj_mpgge;
    out->adj_combined_mpgge = 1.0 / (0.55 / pc.adj_mpgge + 0.45 / ph.adj_mpgge);
    out->adj_cs_combined_mpgge = 1.0 / (0.55 / pc.adj_cs_mpgge + 0.45 / ph.adj_cs_mpgge);
    out->adj_cd_combined_mpgge = 1.0 / (0.55 / pc.adj_cd_mpgge + 0.45 / ph.adj_cd_mpgge);
    out->adj_city_kwh_per_mi = pc.adj_kwh_per_mi;
    out->adj_highway_kwh_per_mi = ph.adj_kwh_per_mi;
    out->adj_combined_kwh_per_mi = 0.55 * pc.adj_kwh_per_mi + 0.45 * ph.adj_kwh_per_mi;
    out->cd_miles = 0.55 * pc.adj_cd_miles + 0.45 * ph.adj_cd_miles;
    out->utility_factor = pti_fastsim_utility_factor(out->cd_miles);
    out->range_mi = (m->fs_kwh / PT_FASTSIM_KWH_PER_GGE - out->cd_miles / out->adj_cd_combined_mpgge) *
                        out->adj_cs_combined_mpgge +
                    out->cd_miles;
    out->range_python_mi = out->range_mi;
    return PT_OK;
}

pt_status pt_fastsim_label_run(const pt_fastsim *m, const pt_series *udds, const pt_series *hwfet, pt_fastsim_label *out)
{
    if (!m || !udds || !hwfet || !out) return PT_ERR_INVALID_ARG;
    memset(out, 0, sizeof *out);
    out->adj_set_2017 = m->veh_year >= 2017;
    if (m->powertrain == PT_FASTSIM_PHEV) return phev_label(m, udds, hwfet, out);
    pt_status st = pt_fastsim_run(m, udds, (double)NAN, NULL, NULL, &out->city);
    if (st != PT_OK) return st;
    st = pt_fastsim_run(m, hwfet, (double)NAN, NULL, NULL, &out->highway);
    if (st != PT_OK) return st;
    out->adj_set_2017 = m->veh_year >= 2017;
    if (m->powertrain == PT_FASTSIM_BEV) {
        double c = out->city.battery_kwh_per_mi, h = out->highway.battery_kwh_per_mi;
        out->lab_city_kwh_per_mi = c;
        out->lab_highway_kwh_per_mi = h;
        out->lab_combined_kwh_per_mi = 0.55 * c + 0.45 * h;
        out->adj_city_kwh_per_mi = bev_adjust_kwh_per_mi(c, m->veh_year, 0);
        out->adj_highway_kwh_per_mi = bev_adjust_kwh_per_mi(h, m->veh_year, 1);
        out->adj_combined_kwh_per_mi = 0.55 * out->adj_city_kwh_per_mi + 0.45 * out->adj_highway_kwh_per_mi;
        /* usable window, as the FASTSim Excel reference (res_excel.json netRangeMiles) has it; FASTSim's
         * Python divides the whole capacity instead */
        out->range_mi = (m->max_soc - m->min_soc) * m->ess_max_kwh / (out->adj_combined_kwh_per_mi * PT_FASTSIM_CHARGER_EFF);
        out->range_python_mi = m->ess_max_kwh / (out->adj_combined_kwh_per_mi * PT_FASTSIM_CHARGER_EFF);
    } else {
        double c = out->city.mpgge, h = out->highway.mpgge;
        out->lab_city_mpgge = c;
        out->lab_highway_mpgge = h;
        out->lab_combined_mpgge = 1.0 / (0.55 / c + 0.45 / h);
        out->adj_city_mpgge = pt_fastsim_epa_adjust(c, m->veh_year, 0);
        out->adj_highway_mpgge = pt_fastsim_epa_adjust(h, m->veh_year, 1);
        out->adj_combined_mpgge = 1.0 / (0.55 / out->adj_city_mpgge + 0.45 / out->adj_highway_mpgge);
        /* range on the tank at the adjusted combined figure (FASTSim reports it from Excel only) */
        out->range_mi = m->fs_kwh > 0.0 ? m->fs_kwh / PT_FASTSIM_KWH_PER_GGE * out->adj_combined_mpgge : 0.0;
        out->range_python_mi = out->range_mi;
    }
    return PT_OK;
}
