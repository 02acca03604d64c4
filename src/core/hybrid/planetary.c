/* planetary.c - the simple planetary of a power-split device (Willis; MODELS.md 7.2) and the
 * charge-balance correction of a hybrid's fuel (pt_hybrid.h). */
#include "pt/pt_hybrid.h"

double pt_planetary_sun_speed_radps(double k, double carrier_radps, double ring_radps)
{
    return (1.0 + k) * carrier_radps - k * ring_radps;
}

double pt_planetary_carrier_speed_radps(double k, double sun_radps, double ring_radps)
{
    return (sun_radps + k * ring_radps) / (1.0 + k);
}

void pt_planetary_torque_shares(double k, double *sun_share, double *ring_share)
{
    *sun_share = 1.0 / (1.0 + k);
    *ring_share = k / (1.0 + k);
}

double pt_soc_corrected_fuel_kg(double fuel_kg, double battery_j, double mean_efficiency, double lhv_j_per_kg)
{
    if (!(mean_efficiency > 0.0) || !(lhv_j_per_kg > 0.0)) return fuel_kg;
    return fuel_kg + battery_j / (mean_efficiency * lhv_j_per_kg);
}
