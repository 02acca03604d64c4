/* correct.c - ambient corrections of engine power and torque.
 *
 * corrected = CF x observed, with the dry-air pressure p_d = p - RH p_sat(T) in kPa and the
 * intake air temperature T in K (MODELS.md 2.8):
 *   SAE J1349 (current, 2004 on), spark ignition:  CF = 1.176 (99 / p_d) sqrt(T / 298) - 0.176
 *   SAE J1349 JUN90, spark ignition:                CF = 1.18 (99 / p_d) sqrt(T / 298) - 0.18
 *   ISO 1585 = 80/1269/EEC (as amended), spark:      CF = (99 / p_d)^1.2 (T / 298)^0.6
 *   DIN 70020 (total pressure, 20 C):               CF = (101.3 / p) sqrt(T / 293)
 *   compression ignition (ISO 1585, SAE J1349 current): CF = f_a^f_m, with
 *     f_a = (99 / p_d) (T / 298)^0.7 naturally aspirated, (99 / p_d)^0.7 (T / 298)^1.5 turbocharged,
 *     and the engine factor f_m (0.036 q_c - 1.14 within 0.3..1.2; 1.2 by default)
 *   SAE J1349 JUN90, compression ignition:          CF = (99 / p_d)^0.65 (T / 298)^0.5
 *   plain air density at reference conditions (p_ref, T_ref), any ignition: CF = rho_ref / rho =
 *     (p_ref / p_d) (T / T_ref), the ideal-gas density ratio of the dry air (older standards such as
 *     SAE J607 and the DIN/SAE forms of before 1970 refer to 60 F and 29.92 inHg)
 * Saturation vapour pressure: Magnus form with the coefficients of Alduchov & Eskridge (1996),
 *   p_sat = 610.94 exp(17.625 t / (t + 243.04)) Pa, t in C.
 * ISA troposphere: p = 101325 (1 - 2.25577e-5 h)^5.25588 Pa.
 */
#include "pt/pt_engine.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stddef.h>

double pt_vapour_pressure_pa(double t_k)
{
    double t = t_k - PT_K_AT_0C;
    return 610.94 * exp(17.625 * t / (t + 243.04));
}

double pt_isa_pressure_pa(double h) { return 101325.0 * pow(1.0 - 2.25577e-5 * h, 5.25588); }

pt_status pt_correction_factor(pt_correction_standard std, const pt_correction_opts *opts, const pt_ambient *a, double *cf,
                               double *pd_out, pt_diag *diag)
{
    if (!a || !cf) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL argument", NULL);
    if (!isfinite(a->pressure_pa) || !(a->pressure_pa > 0.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "pressure_kpa", "must be positive", a->pressure_pa / 1e3, "> 0");
    if (!isfinite(a->temperature_k) || !(a->temperature_k > 150.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "temperature_c", "must be above -123 C",
                                  a->temperature_k - PT_K_AT_0C, "> -123");
    if (!isfinite(a->relative_humidity) || a->relative_humidity < 0.0 || a->relative_humidity > 1.0)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "humidity_pct", "must lie between 0 and 100",
                                  100.0 * a->relative_humidity, "0 to 100");
    double pd = a->pressure_pa - a->relative_humidity * pt_vapour_pressure_pa(a->temperature_k);
    if (!(pd > 0.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "humidity_pct",
                                  "the vapour pressure exceeds the barometric pressure", 100.0 * a->relative_humidity,
                                  "a drier air");
    if (std == PT_CORR_DENSITY) {
        double pr = opts ? opts->reference_pressure_pa : 0.0, tr = opts ? opts->reference_temperature_k : 0.0;
        if (!isfinite(pr) || !(pr > 0.0))
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "reference_pressure_kpa", "must be positive", pr / 1e3,
                                      "> 0");
        if (!isfinite(tr) || !(tr > 150.0))
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "reference_temperature_c", "must be above -123 C",
                                      tr - PT_K_AT_0C, "> -123");
        *cf = (pr / pd) * (a->temperature_k / tr);
        if (pd_out) *pd_out = pd;
        return PT_OK;
    }
    double pdk = pd / 1e3, t = a->temperature_k;
    int ci = opts && opts->ignition == PT_IGNITION_COMPRESSION;
    double fm = opts && opts->engine_factor > 0.0 ? opts->engine_factor : 1.2;
    double fa = opts && opts->turbocharged ? pow(99.0 / pdk, 0.7) * pow(t / 298.0, 1.5)
                                           : (99.0 / pdk) * pow(t / 298.0, 0.7);
    switch (std) {
    case PT_CORR_SAE_J1349:
        *cf = ci ? pow(fa, fm) : 1.176 * (99.0 / pdk) * sqrt(t / 298.0) - 0.176;
        break;
    case PT_CORR_SAE_J1349_1990:
        *cf = ci ? pow(99.0 / pdk, 0.65) * sqrt(t / 298.0) : 1.18 * (99.0 / pdk) * sqrt(t / 298.0) - 0.18;
        break;
    case PT_CORR_DIN_70020:
        *cf = (101.3 / (a->pressure_pa / 1e3)) * sqrt(t / 293.0);
        break;
    case PT_CORR_ISO_1585:
        *cf = ci ? pow(fa, fm) : pow(99.0 / pdk, 1.2) * pow(t / 298.0, 0.6);
        break;
    default:
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "standard", "unknown standard",
                            "sae-j1349, sae-j1349-1990, din70020, iso1585 or density");
    }
    if (pd_out) *pd_out = pd;
    return PT_OK;
}
