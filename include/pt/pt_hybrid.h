/* pt_hybrid.h - hybrid electric vehicles (book chapter 7; MODELS.md 7.1-7.6; docs/hybrids.md):
 * the simple planetary of a power-split device, and the charge-balance correction of a hybrid's
 * cycle fuel. The cycle run of a hybrid (series, parallel P0-P4, power split) is pt_drive_run
 * (pt_consumption.h) with pt_run_opts.controller choosing the energy management.
 *
 * Planetary (Willis): with the engine on the carrier (speed w_c), MG1 on the sun (w_s) and the
 * ring (w_r) to the wheels, and k = Z_ring / Z_sun:
 *   w_s = (1 + k) w_c - k w_r,
 * and, steady and loss-free, a carrier torque T_c splits into T_c / (1 + k) on the sun (MG1
 * reacts it) and k T_c / (1 + k) on the ring, so T_c w_c = T_sun w_s + T_ring w_r.
 * SI units throughout; all functions are pure.
 */
#ifndef PT_HYBRID_H
#define PT_HYBRID_H

#include "pt/pt_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sun speed from carrier and ring speeds (Willis), rad/s. k = ring_teeth / sun_teeth > 0. */
PT_API double pt_planetary_sun_speed_radps(double k, double carrier_radps, double ring_radps);
/* Carrier speed from sun and ring speeds, rad/s. */
PT_API double pt_planetary_carrier_speed_radps(double k, double sun_radps, double ring_radps);
/* The shares of a carrier torque on the sun, 1 / (1 + k), and on the ring, k / (1 + k). */
PT_API void pt_planetary_torque_shares(double k, double *sun_share, double *ring_share);

/* The SOC-corrected fuel of a hybrid's run (SAE J1711-style linear correction): the fuel the
 * engine would burn to restore the net electrochemical energy battery_j drawn from the pack
 * (> 0 when the run ended below its start), at the engine's mean efficiency over the run:
 *   fuel_corrected = fuel_kg + battery_j / (mean_efficiency x LHV).
 * battery_j is integral V_oc I dt = Q integral V_oc(SOC) dSOC, the "delta SOC x battery energy" of
 * J1711 with the pack's own OCV curve. Returns fuel_kg when mean_efficiency is not > 0. */
PT_API double pt_soc_corrected_fuel_kg(double fuel_kg, double battery_j, double mean_efficiency,
                                       double lhv_j_per_kg);

#ifdef __cplusplus
}
#endif
#endif
