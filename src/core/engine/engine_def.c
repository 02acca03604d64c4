/* engine_def.c - the engine def: its defaults (from PT_ENGINE_DEF_FIELDS), its validation, and
 * the engine built from it (geometry, two-mass rod, layout; see layout.c for the layout rules).
 *
 * Validation happens once, here, for the engine section of a vehicle and for an engine-only file;
 * every failure names the field path of the YAML format. Lengths and the compression ratio of an
 * engine with geometry are positive, masses and inertias non-negative, curves have strictly
 * increasing speeds and non-negative full-load torque, the firing order lists each cylinder
 * once and fits the crank layout, and the gas, friction and MT constants lie in their ranges.
 */
#include "pt/pt_engine.h"
#include "pt/pt_units.h"

#include <math.h>
#include <string.h>

#include "../base/def_check.h"

#define DEG (PT_PI / 180.0)
#define TWO_PI (2.0 * PT_PI)

pt_engine_def pt_engine_def_default(void)
{
    pt_engine_def pt_def_;
    memset(&pt_def_, 0, sizeof pt_def_);
    PT_ENGINE_DEF_FIELDS(PT_DEF_FILL)
    return pt_def_;
}

static pt_status check_engine_geometry(const pt_engine_def *e, pt_diag *diag);

pt_status pt_engine_def_validate(const pt_engine_def *e, pt_diag *diag)
{
    PTI_CHECK(check_engine_geometry(e, diag));
    if (e->full_load_torque.n == 0) return PT_OK; /* no torque curve: geometry only */
    PTI_CHECK(pti_check_curve(&e->full_load_torque, "engine.full_load_torque", "speed_rpm", "torque_nm", 2, diag));
    for (int i = 0; i < e->full_load_torque.n; i++) {
        if (e->full_load_torque.x[i] < 0.0) {
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL, "engine speed must not be negative",
                               e->full_load_torque.x[i], ">= 0 rpm");
            pt_diag_set_field_index(diag, "engine.full_load_torque.speed_rpm", i, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
        if (e->full_load_torque.x[i] > pt_rpm_to_radps(PT_MAX_SPEED_RPM)) {
            /* got in rad/s, the SI value: the loader prints it in the file's unit */
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL, "speed beyond 100000 rpm", e->full_load_torque.x[i],
                               "<= 100000 rpm");
            pt_diag_set_field_index(diag, "engine.full_load_torque.speed_rpm", i, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
        if (!(e->full_load_torque.y[i] >= 0.0)) {
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL, "full-load torque must not be negative",
                               e->full_load_torque.y[i], ">= 0");
            pt_diag_set_field_index(diag, "engine.full_load_torque.torque_nm", i, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
    }
    if (e->closed_throttle_torque.n)
        PTI_CHECK(pti_check_curve(&e->closed_throttle_torque, "engine.closed_throttle_torque", "speed_rpm",
                          "torque_nm", 2, diag));
    PTI_CHECK(pti_check_grid(&e->fuel_map, "engine.fuel_map_file", diag));
    if (e->fuel_map.nx) {
        int any = 0;
        for (int k = 0; k < e->fuel_map.nx * e->fuel_map.ny; k++) {
            if (e->fuel_map.z[k] < 0.0)
                return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.fuel_map_file",
                                          "fuel rate must not be negative", e->fuel_map.z[k], ">= 0");
            any |= e->fuel_map.z[k] > 0.0;
        }
        if (!any)
            return pt_diag_fail(diag, PT_ERR_OUT_OF_RANGE, "engine.fuel_map_file",
                                "every fuel value is zero: the engine would burn nothing", "some values > 0");
    }
    PTI_CHECK(pti_need_positive(e->idle_speed_radps, "engine.idle_speed_rpm", diag));
    PTI_CHECK(pti_need_nonneg(e->max_speed_radps, "engine.max_speed_rpm", diag));
    PTI_CHECK(pti_need_nonneg(e->idle_fuel_rate_kgps, "engine.idle_fuel_rate_gps", diag));
    PTI_CHECK(pti_need_nonneg(e->inertia_kgm2, "engine.inertia_kgm2", diag));
    PTI_CHECK(pti_need_nonneg(e->accessory_power_w, "engine.accessory_power_w", diag));
    if (e->fuel < PT_FUEL_GASOLINE || e->fuel > PT_FUEL_E10)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "engine.fuel", "unknown fuel", "gasoline, diesel or e10");
    return PT_OK;
}

static pt_status check_engine_geometry(const pt_engine_def *e, pt_diag *diag)
{
    if (e->cylinders == 0) return PT_OK;
    if (e->cylinders < 1 || e->cylinders > PT_MAX_CYLINDERS)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.cylinders", "unsupported cylinder count",
                                  (double)e->cylinders, "1 to 16");
    if (e->strokes != 2 && e->strokes != 4)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.strokes", "an engine has 2 or 4 strokes",
                                  (double)e->strokes, "2 or 4");
    PTI_CHECK(pti_need_positive(e->bore_m, "engine.bore_m", diag));
    PTI_CHECK(pti_need_positive(e->stroke_m, "engine.stroke_m", diag));
    PTI_CHECK(pti_need_positive(e->conrod_length_m, "engine.conrod_length_m", diag));
    if (!(e->conrod_length_m > 0.5 * e->stroke_m))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.conrod_length_m",
                                  "the connecting rod must be longer than the crank radius",
                                  e->conrod_length_m, "> stroke_m / 2");
    PTI_CHECK(pti_need_positive(e->compression_ratio, "engine.compression_ratio", diag));
    if (!(e->compression_ratio > 1.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.compression_ratio",
                                  "compression ratio must exceed 1", e->compression_ratio, "> 1");
    PTI_CHECK(pti_need_nonneg(e->reciprocating_mass_kg, "engine.reciprocating_mass_kg", diag));
    PTI_CHECK(pti_need_nonneg(e->conrod_mass_kg, "engine.conrod_mass_kg", diag));
    PTI_CHECK(pti_need_nonneg(e->conrod_cg_from_big_end_m, "engine.conrod_cg_from_big_end_m", diag));
    if (e->conrod_cg_from_big_end_m > e->conrod_length_m)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.conrod_cg_from_big_end_m",
                                  "the centre of gravity must lie on the rod", e->conrod_cg_from_big_end_m,
                                  "<= conrod_length_m");
    PTI_CHECK(pti_need_nonneg(e->conrod_inertia_kgm2, "engine.conrod_inertia_kgm2", diag));
    PTI_CHECK(pti_need_finite(e->bank_angle_rad, "engine.bank_angle_deg", diag));
    if (e->layout == PT_LAYOUT_V && !(e->bank_angle_rad > 0.0 && e->bank_angle_rad < PT_PI))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.bank_angle_deg",
                                  "a V engine needs a bank angle", pt_rad_to_deg(e->bank_angle_rad),
                                  "0 < angle < 180");
    if ((e->layout == PT_LAYOUT_V || e->layout == PT_LAYOUT_BOXER) && e->cylinders % 2)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.cylinders",
                                  "V and boxer engines have an even number of cylinders", (double)e->cylinders,
                                  "even");
    if (e->n_firing_order) {
        int seen[PT_MAX_CYLINDERS + 1] = {0};
        if (e->n_firing_order != e->cylinders)
            return pt_diag_fail_value(diag, PT_ERR_SIZE, "engine.firing_order",
                                      "the firing order must list every cylinder once",
                                      (double)e->n_firing_order, "as many entries as cylinders");
        for (int i = 0; i < e->n_firing_order; i++) {
            int c = e->firing_order[i];
            if (c < 1 || c > e->cylinders || seen[c]) {
                pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL,
                                   c < 1 || c > e->cylinders ? "no such cylinder" : "cylinder listed twice",
                                   (double)c, "each of 1..cylinders once");
                pt_diag_set_field_index(diag, "engine.firing_order", i, NULL);
                return PT_ERR_OUT_OF_RANGE;
            }
            seen[c] = 1;
        }
    }
    if (e->n_crank_angles && e->n_crank_angles != e->cylinders)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "engine.crank_angles_deg",
                                  "one crank angle per cylinder", (double)e->n_crank_angles,
                                  "as many entries as cylinders");
    for (int i = 0; i < e->n_crank_angles; i++) {
        if (!isfinite(e->crank_angles_rad[i])) {
            pt_diag_fail(diag, PT_ERR_NOT_FINITE, NULL, "must be a finite number", "finite");
            pt_diag_set_field_index(diag, "engine.crank_angles_deg", i, NULL);
            return PT_ERR_NOT_FINITE;
        }
    }
    /* firing order against the crank layout, and the gas, friction and MT constants */
    return pt_engine_chapter_validate(e, diag);
}

/* The friction fmep = a + b w + c w^2 must not turn negative between standstill and the top
 * speed (engine.max_speed_rpm, else the last full-load point, else PT_MAX_SPEED_RPM): a negative
 * friction makes the indicated torque smaller than the gross one, a mechanical efficiency above 1.
 * A quadratic's minimum on [0, top] is at an end or at its vertex. */
static pt_status check_fmep(const pt_engine_def *d, pt_diag *diag)
{
    double top = d->max_speed_radps > 0.0 ? d->max_speed_radps
                 : d->full_load_torque.n ? d->full_load_torque.x[d->full_load_torque.n - 1]
                                         : pt_rpm_to_radps(PT_MAX_SPEED_RPM);
    double w[3] = {0.0, top, 0.0};
    int n = 2;
    if (d->fmep_c_pa_per_radps2 > 0.0) {
        double v = -d->fmep_b_pa_per_radps / (2.0 * d->fmep_c_pa_per_radps2);
        if (v > 0.0 && v < top) w[n++] = v;
    }
    for (int i = 0; i < n; i++) {
        double f = pt_engine_fmep_pa(d, w[i]);
        if (f < 0.0)
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE,
                                      d->fmep_b_pa_per_radps < 0.0 ? "engine.fmep_b_pa_per_radps"
                                                                   : "engine.fmep_c_pa_per_radps2",
                                      "friction (fmep) turns negative below the top engine speed: a mechanical "
                                      "efficiency above 1",
                                      f, "fmep >= 0 Pa up to the top speed");
    }
    return PT_OK;
}

pt_status pt_engine_chapter_validate(const pt_engine_def *d, pt_diag *diag)
{
    int fo[PT_MAX_CYLINDERS];
    double th[PT_MAX_CYLINDERS], ax[PT_MAX_CYLINDERS], ph[PT_MAX_CYLINDERS];
    pt_status st = PT_OK;
    if (d->cylinders > 0) st = pt_engine_layout_resolve(d, fo, th, ax, ph, diag);
    if (st == PT_OK) st = pti_need_range(d->cylinder_spacing_m, 0.0, 10.0, "engine.cylinder_spacing_m", "0 to 10", diag);
    if (st == PT_OK)
        st = pti_need_range(d->combustion_start_rad / DEG, -90.0, 90.0, "engine.combustion_start_deg", "-90 to 90", diag);
    if (st == PT_OK)
        st = pti_need_range(d->combustion_duration_rad / DEG, 1.0, 180.0, "engine.combustion_duration_deg", "1 to 180",
                        diag);
    if (st == PT_OK) st = pti_need_range(d->wiebe_a, 1e-3, 100.0, "engine.wiebe_a", "0 < a <= 100", diag);
    if (st == PT_OK) st = pti_need_range(d->wiebe_m, 0.0, 20.0, "engine.wiebe_m", "0 to 20", diag);
    if (st == PT_OK)
        st = pti_need_range(d->polytropic_exponent, 1.0001, 1.67, "engine.polytropic_exponent", "1 < n <= 1.67", diag);
    if (st == PT_OK) st = pti_need_range(d->heat_release_j, 0.0, 1e9, "engine.heat_release_j", ">= 0", diag);
    if (st == PT_OK)
        st = pti_need_range(d->cylinder_inlet_pressure_pa, 1.0, 1e8, "engine.cylinder_inlet_pressure_pa", "> 0", diag);
    if (st == PT_OK)
        st = pti_need_range(d->cylinder_exhaust_pressure_pa, 1.0, 1e8, "engine.cylinder_exhaust_pressure_pa", "> 0", diag);
    if (st == PT_OK) st = pti_need_range(d->fmep_a_pa, 0.0, 1e8, "engine.fmep_a_pa", ">= 0", diag);
    if (st == PT_OK) st = pti_need_range(d->fmep_b_pa_per_radps, -1e8, 1e8, "engine.fmep_b_pa_per_radps", "finite", diag);
    if (st == PT_OK)
        st = pti_need_range(d->fmep_c_pa_per_radps2, -1e8, 1e8, "engine.fmep_c_pa_per_radps2", "finite", diag);
    if (st == PT_OK) st = check_fmep(d, diag);
    if (st == PT_OK) st = pti_need_range(d->accessory_torque_nm, 0.0, 1e6, "engine.accessory_torque_nm", ">= 0", diag);
    if (st == PT_OK) {
        pt_mt_params mt = pt_mt_from_def(d);
        st = pt_mt_validate(&mt, diag);
    }
    return st;
}

pt_status pt_engine_build(const pt_engine_def *d, pt_engine *o, pt_diag *diag)
{
    if (!d || !o) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL argument", NULL);
    memset(o, 0, sizeof *o);
    if (d->cylinders == 0)
        return pt_diag_fail(diag, PT_ERR_MISSING, "engine.cylinders",
                            "the engine has no geometry (cylinders, bore_m, stroke_m, conrod_length_m, ...)",
                            "an engine section with its geometry");
    pt_status st = pt_engine_def_validate(d, diag);
    if (st != PT_OK) return st;
    o->def = *d;
    memset(&o->def.fuel_map, 0, sizeof o->def.fuel_map);
    o->cylinders = d->cylinders;
    o->strokes = d->strokes;
    o->cycle_rad = d->strokes == 2 ? TWO_PI : 2.0 * TWO_PI;
    o->crank_radius_m = 0.5 * d->stroke_m;
    o->conrod_length_m = d->conrod_length_m;
    o->lambda = o->crank_radius_m / o->conrod_length_m;
    o->piston_area_m2 = 0.25 * PT_PI * d->bore_m * d->bore_m;
    o->swept_volume_m3 = o->piston_area_m2 * d->stroke_m;
    o->clearance_volume_m3 = o->swept_volume_m3 / (d->compression_ratio - 1.0);
    o->displacement_m3 = o->swept_volume_m3 * d->cylinders;
    double lb = d->conrod_cg_from_big_end_m, la = d->conrod_length_m - lb, l = d->conrod_length_m;
    o->rod_small_end_kg = d->conrod_mass_kg * lb / l;
    o->rod_big_end_kg = d->conrod_mass_kg * la / l;
    o->reciprocating_kg = d->reciprocating_mass_kg + o->rod_small_end_kg;
    o->rod_inertia_correction_kgm2 = d->conrod_inertia_kgm2 > 0.0 ? d->conrod_inertia_kgm2 - d->conrod_mass_kg * la * lb : 0.0;
    st = pt_engine_layout_resolve(d, o->firing_order, o->throw_rad, o->axis_rad, o->phase_rad, diag);
    if (st != PT_OK) return st;
    double pitch = d->cylinder_spacing_m > 0.0 ? d->cylinder_spacing_m : 1.2 * d->bore_m;
    int n = d->cylinders, inl = d->layout == PT_LAYOUT_INLINE, per_bank = inl ? n : (n + 1) / 2;
    /* inline: one pitch apart; V: the two banks side by side on shared pins; boxer: the right
     * bank staggered by half a pitch (each cylinder on its own throw) */
    double stagger = d->layout == PT_LAYOUT_BOXER ? 0.5 * pitch : 0.0;
    for (int i = 0; i < n; i++) {
        int k = inl ? i : i % per_bank;
        o->axial_m[i] = (k - 0.5 * (per_bank - 1)) * pitch + (i >= per_bank ? 0.5 : -0.5) * (inl ? 0.0 : stagger);
    }
    o->heat_release_j = d->heat_release_j > 0.0 ? d->heat_release_j
                                                : 2.8e6 * o->swept_volume_m3 * d->cylinder_inlet_pressure_pa / 1e5;
    return PT_OK;
}
