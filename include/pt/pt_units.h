/* pt_units.h - named unit conversions, used only at the edges (files, CLI, reports).
 *
 * Everything inside ptsim is SI: m, kg, s, N, W, J, rad, rad/s, Pa, K. These inline functions
 * are the only place where rpm, km/h, mph, kW, litres, gallons, g/kWh and friends appear.
 * Constants are exact by definition unless a comment says otherwise.
 */
#ifndef PT_UNITS_H
#define PT_UNITS_H

#ifdef __cplusplus
extern "C" {
#endif

#define PT_PI 3.14159265358979323846
#define PT_MPS_PER_KMH (1.0 / 3.6)
#define PT_M_PER_MILE 1609.344          /* international mile, exact */
#define PT_MPS_PER_MPH (1609.344 / 3600.0)
#define PT_N_PER_LBF 4.4482216152605    /* exact: 0.45359237 kg x 9.80665 m/s^2 */
#define PT_M3_PER_GALLON_US 3.785411784e-3 /* exact */
#define PT_J_PER_KWH 3.6e6
#define PT_KWH_PER_GALLON_GASOLINE_EQ 33.7 /* EPA MPGe convention */
#define PT_PA_PER_KPA 1000.0
#define PT_K_AT_0C 273.15
/* the fastest a speed axis (engine or motor map, curve) may go: a faster value is a unit mistake */
#define PT_MAX_SPEED_RPM 100000.0

static inline double pt_rpm_to_radps(double rpm) { return rpm * (PT_PI / 30.0); }
static inline double pt_radps_to_rpm(double radps) { return radps * (30.0 / PT_PI); }
static inline double pt_kmh_to_mps(double kmh) { return kmh / 3.6; }
static inline double pt_mps_to_kmh(double mps) { return mps * 3.6; }
static inline double pt_mph_to_mps(double mph) { return mph * PT_MPS_PER_MPH; }
static inline double pt_mps_to_mph(double mps) { return mps / PT_MPS_PER_MPH; }
static inline double pt_deg_to_rad(double deg) { return deg * (PT_PI / 180.0); }
static inline double pt_rad_to_deg(double rad) { return rad * (180.0 / PT_PI); }
static inline double pt_kw_to_w(double kw) { return kw * 1000.0; }
static inline double pt_w_to_kw(double w) { return w / 1000.0; }
static inline double pt_kwh_to_j(double kwh) { return kwh * PT_J_PER_KWH; }
static inline double pt_j_to_kwh(double j) { return j / PT_J_PER_KWH; }
static inline double pt_celsius_to_kelvin(double c) { return c + PT_K_AT_0C; }
static inline double pt_kelvin_to_celsius(double k) { return k - PT_K_AT_0C; }
static inline double pt_kpa_to_pa(double kpa) { return kpa * PT_PA_PER_KPA; }
static inline double pt_pa_to_kpa(double pa) { return pa / PT_PA_PER_KPA; }
static inline double pt_lbf_to_n(double lbf) { return lbf * PT_N_PER_LBF; }
/* EPA road-load coefficients: B in lbf/mph -> N/(m/s); C in lbf/mph^2 -> N/(m/s)^2 */
static inline double pt_lbf_per_mph_to_n_per_mps(double b) { return b * PT_N_PER_LBF / PT_MPS_PER_MPH; }
static inline double pt_lbf_per_mph2_to_n_per_mps2(double c)
{
    return c * PT_N_PER_LBF / (PT_MPS_PER_MPH * PT_MPS_PER_MPH);
}
/* g/kWh -> kg/J */
static inline double pt_gpkwh_to_kgpj(double g_per_kwh) { return g_per_kwh * 1e-3 / PT_J_PER_KWH; }
static inline double pt_kgpj_to_gpkwh(double kg_per_j) { return kg_per_j * 1e3 * PT_J_PER_KWH; }
/* litres per 100 km <-> miles per US gallon (235.2146 = 100 km / (1 mile / 1 US gal)) */
static inline double pt_l_per_100km_to_mpg_us(double l100)
{
    return l100 > 0.0 ? (100.0e3 / PT_M_PER_MILE) * (PT_M3_PER_GALLON_US * 1e3) / l100 : 0.0;
}

#ifdef __cplusplus
}
#endif
#endif
