/* vehicle_def.c - defaults and validation of the vehicle description.
 *
 * Validation happens once, here; models built from a valid def never re-check. Every failure
 * names the field path used by the YAML format so the loader can point at the line and column.
 * Rules: masses, lengths, ratios and radii are finite and positive where required, inertias and
 * compliances finite and non-negative, efficiencies in (0, 1], curves with strictly increasing
 * axes, gear ratios positive (usually decreasing; not enforced, a user may study odd designs).
 */
#include "pt/pt_vehicle.h"
#include "pt/pt_units.h"
#include "pt/pt_engine.h"

#include <math.h>
#include <string.h>

pt_engine_def pt_engine_def_default(void)
{
    pt_engine_def e;
    memset(&e, 0, sizeof e);
    e.fuel = PT_FUEL_GASOLINE;
    e.ignition = PT_IGNITION_SPARK;
    e.idle_speed_radps = pt_rpm_to_radps(800.0);
    e.strokes = 4;
    e.layout = PT_LAYOUT_INLINE;
    /* engine chapter models (pt_engine.h, docs/engine.md) */
    e.combustion_start_rad = pt_deg_to_rad(-15.0);
    e.combustion_duration_rad = pt_deg_to_rad(60.0);
    e.wiebe_a = 5.0;
    e.wiebe_m = 2.0;
    e.polytropic_exponent = 1.32;
    e.cylinder_inlet_pressure_pa = 100e3;
    e.cylinder_exhaust_pressure_pa = 105e3;
    e.fmep_a_pa = 0.97e5;                      /* Barnes-Moss SI friction, Heywood ch. 13 */
    e.fmep_b_pa_per_radps = 0.15e5 * 30.0 / (1000.0 * PT_PI);
    e.fmep_c_pa_per_radps2 = 0.05e5 * (30.0 / (1000.0 * PT_PI)) * (30.0 / (1000.0 * PT_PI));
    e.mt_a = 5.0;
    e.mt_b_per_pct = 0.12;
    e.mt_c = 0.05;
    e.mt_d = 0.5;
    return e;
}

pt_motor_def pt_motor_def_default(void)
{
    pt_motor_def m;
    memset(&m, 0, sizeof m);
    m.efficiency = 0.9;
    m.gear_ratio = 1.0;
    return m;
}

pt_battery_def pt_battery_def_default(void)
{
    pt_battery_def b;
    memset(&b, 0, sizeof b);
    b.modules_series = 1;
    b.strings_parallel = 1;
    b.soc_initial = 0.9;
    b.soc_min = 0.1;
    b.soc_max = 0.95;
    b.charger_efficiency = 0.9;
    b.temperature_k = 298.15;
    return b;
}

pt_vehicle_def pt_vehicle_def_default(void)
{
    pt_vehicle_def d;
    memset(&d, 0, sizeof d);
    d.environment.air_density_kg_m3 = 1.225;
    d.environment.gravity_mps2 = 9.81;
    d.environment.ambient_pressure_pa = 101325.0;
    d.environment.ambient_temperature_k = 298.15;
    d.body.rolling_model = PT_ROLLING_CONSTANT;
    d.body.rolling_resistance_coefficient = 0.01;
    d.body.cg_height_m = 0.5;
    d.body.wheelbase_m = 2.6;
    d.body.drive = PT_DRIVE_FRONT;
    d.body.tyre_road_friction = 0.9;
    d.tyres.slip_model = PT_SLIP_NONE;
    d.tyres.slip_stiffness = 10.0;
    d.tyres.magic_b = 10.0;
    d.tyres.magic_c = 1.9;
    d.tyres.magic_e = 0.97;
    d.engine = pt_engine_def_default();
    d.transmission.kind = PT_TRANS_MANUAL;
    d.transmission.efficiency = 1.0;
    d.motor = pt_motor_def_default();
    d.battery = pt_battery_def_default();
    d.hybrid.generator = pt_motor_def_default();
    return d;
}

/* value checks ---------------------------------------------------------------------------- */

static pt_status need_positive(double v, const char *field, pt_diag *diag)
{
    if (!isfinite(v))
        return pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, field, "must be a finite number", v, "> 0");
    if (!(v > 0.0)) return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, field, "must be positive", v, "> 0");
    return PT_OK;
}

static pt_status need_nonneg(double v, const char *field, pt_diag *diag)
{
    if (!isfinite(v))
        return pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, field, "must be a finite number", v, ">= 0");
    if (v < 0.0) return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, field, "must not be negative", v, ">= 0");
    return PT_OK;
}

static pt_status need_finite(double v, const char *field, pt_diag *diag)
{
    if (!isfinite(v))
        return pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, field, "must be a finite number", v, "finite");
    return PT_OK;
}

static pt_status need_fraction(double v, const char *field, pt_diag *diag)
{
    if (!isfinite(v) || !(v > 0.0) || v > 1.0)
        return pt_diag_fail_value(diag, isfinite(v) ? PT_ERR_OUT_OF_RANGE : PT_ERR_NOT_FINITE, field,
                                  "must be a fraction", v, "0 < value <= 1");
    return PT_OK;
}

static pt_status need_unit_interval(double v, const char *field, pt_diag *diag)
{
    if (!isfinite(v) || v < 0.0 || v > 1.0)
        return pt_diag_fail_value(diag, isfinite(v) ? PT_ERR_OUT_OF_RANGE : PT_ERR_NOT_FINITE, field,
                                  "must lie between 0 and 1", v, "0 <= value <= 1");
    return PT_OK;
}

#define CHECK(expr)                                                                              \
    do {                                                                                         \
        pt_status st_ = (expr);                                                                  \
        if (st_ != PT_OK) return st_;                                                            \
    } while (0)

/* A curve: n points, x strictly increasing, y finite; field names "<name>.<xname>[i]". */
static pt_status check_curve(const pt_curve *c, const char *name, const char *xname,
                             const char *yname, int min_points, pt_diag *diag)
{
    char field[PT_DIAG_FIELD_MAX];
    size_t n = strlen(name);
    if (n + strlen(xname) + 2 >= sizeof field || n + strlen(yname) + 2 >= sizeof field)
        return PT_ERR_INVALID_ARG;
    if (c->n < min_points || c->n > PT_MAX_CURVE) {
        memcpy(field, name, n + 1);
        return pt_diag_fail_value(diag, PT_ERR_SIZE, field, "wrong number of points", (double)c->n,
                                  min_points >= 2 ? "2 to 64 points" : "up to 64 points");
    }
    memcpy(field, name, n);
    field[n] = '.';
    strcpy(field + n + 1, xname);
    CHECK(pt_axis_validate(c->x, c->n, field, diag));
    strcpy(field + n + 1, yname);
    for (int i = 0; i < c->n; i++) {
        if (!isfinite(c->y[i])) {
            pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, NULL, "must be a finite number", c->y[i], "finite");
            pt_diag_set_field_index(diag, field, i, NULL);
            return PT_ERR_NOT_FINITE;
        }
    }
    return PT_OK;
}

static pt_status check_grid(const pt_grid *g, const char *field, pt_diag *diag)
{
    if (g->nx == 0 && g->ny == 0) return PT_OK;
    if (g->nx < 2 || g->ny < 2 || !g->x || !g->y || !g->z)
        return pt_diag_fail(diag, PT_ERR_SIZE, field, "a map needs at least 2 x 2 points", ">= 2 x 2");
    pt_status st = pt_axis_validate(g->x, g->nx, "x", diag);
    if (st == PT_OK) st = pt_axis_validate(g->y, g->ny, "y", diag);
    if (st == PT_OK) {
        for (int k = 0; k < g->nx * g->ny; k++) {
            if (!isfinite(g->z[k])) {
                st = pt_diag_fail(diag, PT_ERR_NOT_FINITE, "z", "map value must be finite", "finite");
                break;
            }
        }
    }
    if (st != PT_OK) pt_diag_prefix_field(diag, field);
    return st;
}

static pt_status check_engine_geometry(const pt_engine_def *e, pt_diag *diag);

pt_status pt_engine_def_validate(const pt_engine_def *e, pt_diag *diag)
{
    CHECK(check_engine_geometry(e, diag));
    if (e->full_load_torque.n == 0) return PT_OK; /* no torque curve: geometry only */
    CHECK(check_curve(&e->full_load_torque, "engine.full_load_torque", "speed_rpm", "torque_nm", 2, diag));
    for (int i = 0; i < e->full_load_torque.n; i++) {
        if (e->full_load_torque.x[i] < 0.0) {
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL, "engine speed must not be negative",
                               pt_radps_to_rpm(e->full_load_torque.x[i]), ">= 0 rpm");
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
        CHECK(check_curve(&e->closed_throttle_torque, "engine.closed_throttle_torque", "speed_rpm",
                          "torque_nm", 2, diag));
    CHECK(check_grid(&e->fuel_map, "engine.fuel_map_file", diag));
    if (e->fuel_map.nx) {
        for (int k = 0; k < e->fuel_map.nx * e->fuel_map.ny; k++)
            if (e->fuel_map.z[k] < 0.0)
                return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.fuel_map_file",
                                          "fuel rate must not be negative", e->fuel_map.z[k], ">= 0");
    }
    CHECK(need_positive(e->idle_speed_radps, "engine.idle_speed_rpm", diag));
    CHECK(need_nonneg(e->max_speed_radps, "engine.max_speed_rpm", diag));
    CHECK(need_nonneg(e->idle_fuel_rate_kgps, "engine.idle_fuel_rate_gps", diag));
    CHECK(need_nonneg(e->inertia_kgm2, "engine.inertia_kgm2", diag));
    CHECK(need_nonneg(e->accessory_power_w, "engine.accessory_power_w", diag));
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
    CHECK(need_positive(e->bore_m, "engine.bore_m", diag));
    CHECK(need_positive(e->stroke_m, "engine.stroke_m", diag));
    CHECK(need_positive(e->conrod_length_m, "engine.conrod_length_m", diag));
    if (!(e->conrod_length_m > 0.5 * e->stroke_m))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.conrod_length_m",
                                  "the connecting rod must be longer than the crank radius",
                                  e->conrod_length_m, "> stroke_m / 2");
    CHECK(need_positive(e->compression_ratio, "engine.compression_ratio", diag));
    if (!(e->compression_ratio > 1.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.compression_ratio",
                                  "compression ratio must exceed 1", e->compression_ratio, "> 1");
    CHECK(need_nonneg(e->reciprocating_mass_kg, "engine.reciprocating_mass_kg", diag));
    CHECK(need_nonneg(e->conrod_mass_kg, "engine.conrod_mass_kg", diag));
    CHECK(need_nonneg(e->conrod_cg_from_big_end_m, "engine.conrod_cg_from_big_end_m", diag));
    if (e->conrod_cg_from_big_end_m > e->conrod_length_m)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.conrod_cg_from_big_end_m",
                                  "the centre of gravity must lie on the rod", e->conrod_cg_from_big_end_m,
                                  "<= conrod_length_m");
    CHECK(need_nonneg(e->conrod_inertia_kgm2, "engine.conrod_inertia_kgm2", diag));
    CHECK(need_finite(e->bank_angle_rad, "engine.bank_angle_deg", diag));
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

static pt_status check_motor(const pt_motor_def *m, const char *section, pt_diag *diag)
{
    pt_status st = PT_OK;
    if (m->max_power_w == 0.0 && m->envelope_torque.n == 0) return PT_OK;
    if (st == PT_OK) st = need_nonneg(m->max_power_w, "max_power_w", diag);
    if (st == PT_OK) st = need_nonneg(m->max_torque_nm, "max_torque_nm", diag);
    if (st == PT_OK) st = need_nonneg(m->max_speed_radps, "max_speed_rpm", diag);
    if (st == PT_OK && m->envelope_torque.n)
        st = check_curve(&m->envelope_torque, "envelope", "speed_rpm", "max_torque_nm", 2, diag);
    if (st == PT_OK && m->envelope_regen_torque.n)
        st = check_curve(&m->envelope_regen_torque, "envelope", "speed_rpm", "max_regen_torque_nm", 2, diag);
    if (st == PT_OK && m->envelope_torque.n == 0) {
        if (!(m->max_torque_nm > 0.0))
            st = pt_diag_fail_value(diag, PT_ERR_MISSING, "max_torque_nm",
                                    "a motor without an envelope file needs its maximum torque",
                                    m->max_torque_nm, "> 0");
        else if (!(m->max_speed_radps > 0.0))
            st = pt_diag_fail_value(diag, PT_ERR_MISSING, "max_speed_rpm",
                                    "a motor without an envelope file needs its maximum speed",
                                    m->max_speed_radps, "> 0");
    }
    if (st == PT_OK) st = check_grid(&m->efficiency_map, "map_file", diag);
    if (st == PT_OK && m->efficiency_map.nx) {
        for (int k = 0; k < m->efficiency_map.nx * m->efficiency_map.ny; k++)
            if (!(m->efficiency_map.z[k] > 0.0 && m->efficiency_map.z[k] <= 1.0)) {
                st = pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "map_file", "efficiency must be a fraction",
                                        m->efficiency_map.z[k], "0 < efficiency <= 1");
                break;
            }
    }
    if (st == PT_OK) st = need_fraction(m->efficiency, "efficiency", diag);
    if (st == PT_OK) st = need_nonneg(m->inertia_kgm2, "inertia_kgm2", diag);
    if (st == PT_OK) st = need_positive(m->gear_ratio, "gear_ratio", diag);
    if (st != PT_OK) pt_diag_prefix_field(diag, section);
    return st;
}

static pt_status check_battery(const pt_battery_def *b, pt_diag *diag)
{
    if (b->capacity_ah == 0.0 && b->ocv_v.n == 0) return PT_OK;
    CHECK(need_positive(b->capacity_ah, "battery.capacity_ah", diag));
    if (b->ocv_v.n) {
        CHECK(check_curve(&b->ocv_v, "battery.ocv", "soc", "ocv_v", 2, diag));
        CHECK(check_curve(&b->r_discharge_ohm, "battery.r_discharge", "soc", "r_ohm", 2, diag));
        CHECK(check_curve(&b->r_charge_ohm, "battery.r_charge", "soc", "r_ohm", 2, diag));
    } else {
        CHECK(need_positive(b->nominal_voltage_v, "battery.nominal_voltage_v", diag));
        CHECK(need_nonneg(b->resistance_ohm, "battery.resistance_ohm", diag));
    }
    if (b->modules_series < 1)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "battery.modules_series", "must be at least 1",
                                  (double)b->modules_series, ">= 1");
    if (b->strings_parallel < 1)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "battery.strings_parallel", "must be at least 1",
                                  (double)b->strings_parallel, ">= 1");
    CHECK(need_unit_interval(b->soc_initial, "battery.soc_initial", diag));
    CHECK(need_unit_interval(b->soc_min, "battery.soc_min", diag));
    CHECK(need_unit_interval(b->soc_max, "battery.soc_max", diag));
    if (!(b->soc_min < b->soc_max))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "battery.soc_min", "must be below soc_max",
                                  b->soc_min, "< soc_max");
    CHECK(need_nonneg(b->max_discharge_power_w, "battery.max_discharge_power_w", diag));
    CHECK(need_nonneg(b->max_charge_power_w, "battery.max_charge_power_w", diag));
    CHECK(need_fraction(b->charger_efficiency, "battery.charger_efficiency", diag));
    return PT_OK;
}

static pt_status check_transmission(const pt_transmission_def *t, pt_diag *diag)
{
    if (t->n_gears < 0 || t->n_gears > PT_MAX_GEARS)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "transmission.gear_ratios", "too many gears",
                                  (double)t->n_gears, "at most 16");
    for (int i = 0; i < t->n_gears; i++) {
        double r = t->gear_ratios[i];
        if (!isfinite(r) || !(r > 0.0)) {
            pt_diag_fail_value(diag, isfinite(r) ? PT_ERR_OUT_OF_RANGE : PT_ERR_NOT_FINITE, NULL,
                               "gear ratio must be positive", r, "> 0");
            pt_diag_set_field_index(diag, "transmission.gear_ratios", i, NULL);
            return diag ? diag->status : PT_ERR_OUT_OF_RANGE;
        }
    }
    if (t->n_gears || t->final_drive_ratio != 0.0)
        CHECK(need_positive(t->final_drive_ratio, "transmission.final_drive_ratio", diag));
    CHECK(need_fraction(t->efficiency, "transmission.efficiency", diag));
    if (t->n_gear_efficiencies && t->n_gear_efficiencies != t->n_gears)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "transmission.gear_efficiencies",
                                  "one efficiency per gear", (double)t->n_gear_efficiencies,
                                  "as many entries as gear_ratios");
    for (int i = 0; i < t->n_gear_efficiencies; i++) {
        if (need_fraction(t->gear_efficiencies[i], "", diag) != PT_OK) {
            pt_diag_set_field_index(diag, "transmission.gear_efficiencies", i, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
    }
    if (t->overrun_efficiency != 0.0) CHECK(need_fraction(t->overrun_efficiency, "transmission.overrun_efficiency", diag));
    if (t->n_gear_inertias && t->n_gear_inertias != t->n_gears)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "transmission.gear_inertias_kgm2",
                                  "one inertia per gear", (double)t->n_gear_inertias,
                                  "as many entries as gear_ratios");
    for (int i = 0; i < t->n_gear_inertias; i++) {
        if (need_nonneg(t->gear_inertias_kgm2[i], "", diag) != PT_OK) {
            pt_diag_set_field_index(diag, "transmission.gear_inertias_kgm2", i, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
    }
    CHECK(need_nonneg(t->gearbox_inertia_kgm2, "transmission.gearbox_inertia_kgm2", diag));
    CHECK(need_nonneg(t->clutch_inertia_kgm2, "transmission.clutch_inertia_kgm2", diag));
    CHECK(need_nonneg(t->shift_time_s, "transmission.shift_time_s", diag));
    CHECK(need_nonneg(t->loss_torque_nm, "transmission.loss_torque_nm", diag));
    CHECK(need_nonneg(t->loss_nms_per_rad, "transmission.loss_nms_per_rad", diag));
    CHECK(need_unit_interval(t->loss_fraction, "transmission.loss_fraction", diag));
    if (t->loss_fraction == 1.0)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "transmission.loss_fraction", "must be below 1",
                                  t->loss_fraction, "0 <= value < 1");
    if (t->kind == PT_TRANS_CVT) {
        CHECK(need_positive(t->cvt_ratio_min, "transmission.cvt_ratio_min", diag));
        CHECK(need_positive(t->cvt_ratio_max, "transmission.cvt_ratio_max", diag));
        if (!(t->cvt_ratio_max > t->cvt_ratio_min))
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "transmission.cvt_ratio_max",
                                      "must exceed cvt_ratio_min", t->cvt_ratio_max, "> cvt_ratio_min");
    }
    CHECK(need_nonneg(t->clutch_friction_coefficient, "transmission.clutch.friction_coefficient", diag));
    CHECK(need_nonneg(t->clutch_inner_radius_m, "transmission.clutch.inner_radius_m", diag));
    CHECK(need_nonneg(t->clutch_outer_radius_m, "transmission.clutch.outer_radius_m", diag));
    if (t->clutch_outer_radius_m > 0.0 && !(t->clutch_outer_radius_m > t->clutch_inner_radius_m))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "transmission.clutch.outer_radius_m",
                                  "must exceed the inner radius", t->clutch_outer_radius_m, "> inner_radius_m");
    if (t->clutch_surfaces < 0)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "transmission.clutch.surfaces",
                                  "must not be negative", (double)t->clutch_surfaces, ">= 0");
    CHECK(need_nonneg(t->clutch_clamp_force_n, "transmission.clutch.clamp_force_n", diag));
    return PT_OK;
}

pt_status pt_vehicle_def_validate(const pt_vehicle_def *d, pt_diag *diag)
{
    if (!d) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL vehicle description", NULL);
    const pt_environment_def *env = &d->environment;
    CHECK(need_positive(env->air_density_kg_m3, "environment.air_density_kg_m3", diag));
    CHECK(need_positive(env->gravity_mps2, "environment.gravity_mps2", diag));
    CHECK(need_positive(env->ambient_pressure_pa, "environment.ambient_pressure_pa", diag));
    CHECK(need_positive(env->ambient_temperature_k, "environment.ambient_temperature_k", diag));
    CHECK(need_finite(env->wind_speed_mps, "environment.wind_speed_mps", diag));

    const pt_body_def *b = &d->body;
    CHECK(need_positive(b->mass_kg, "vehicle.mass_kg", diag));
    switch (b->rolling_model) {
    case PT_ROLLING_CONSTANT:
        CHECK(need_nonneg(b->rolling_resistance_coefficient, "vehicle.rolling_resistance_coefficient", diag));
        if (b->rolling_resistance_coefficient > 0.5)
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "vehicle.rolling_resistance_coefficient",
                                      "implausibly large rolling resistance coefficient",
                                      b->rolling_resistance_coefficient, "0 to 0.5");
        break;
    case PT_ROLLING_POLYNOMIAL:
        CHECK(need_nonneg(b->f0, "vehicle.rolling_resistance.f0", diag));
        CHECK(need_finite(b->f1_s_per_m, "vehicle.rolling_resistance.f1_s_per_m", diag));
        CHECK(need_nonneg(b->f2_s2_per_m2, "vehicle.rolling_resistance.f2_s2_per_m2", diag));
        break;
    case PT_ROLLING_ROAD_LOAD:
        CHECK(need_nonneg(b->road_load_a_n, "vehicle.road_load.a_n", diag));
        CHECK(need_finite(b->road_load_b_n_per_mps, "vehicle.road_load.b_n_per_mps", diag));
        CHECK(need_nonneg(b->road_load_c_n_per_mps2, "vehicle.road_load.c_n_per_mps2", diag));
        break;
    default:
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "vehicle.rolling_resistance", "unknown model", NULL);
    }
    if (b->rolling_model != PT_ROLLING_ROAD_LOAD) {
        CHECK(need_positive(b->frontal_area_m2, "vehicle.frontal_area_m2", diag));
        CHECK(need_positive(b->drag_coefficient, "vehicle.drag_coefficient", diag));
        if (b->drag_coefficient > 3.0)
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "vehicle.drag_coefficient",
                                      "implausibly large drag coefficient", b->drag_coefficient, "0 to 3");
    }
    CHECK(need_positive(b->cg_height_m, "vehicle.cg_height_m", diag));
    CHECK(need_positive(b->wheelbase_m, "vehicle.wheelbase_m", diag));
    CHECK(need_nonneg(b->cg_to_front_axle_m, "vehicle.cg_to_front_axle_m", diag));
    if (b->cg_to_front_axle_m > b->wheelbase_m)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "vehicle.cg_to_front_axle_m",
                                  "the centre of gravity must lie between the axles", b->cg_to_front_axle_m,
                                  "<= wheelbase_m");
    CHECK(need_positive(b->tyre_road_friction, "vehicle.tyre_road_friction", diag));

    const pt_tyre_def *t = &d->tyres;
    CHECK(need_positive(t->rolling_radius_m, "tyres.rolling_radius_m", diag));
    if (t->rolling_radius_m > 3.0)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "tyres.rolling_radius_m",
                                  "implausibly large wheel radius", t->rolling_radius_m, "0 to 3 m");
    CHECK(need_nonneg(t->wheels_inertia_kgm2, "tyres.wheels_inertia_kgm2", diag));
    CHECK(need_positive(t->slip_stiffness, "tyres.slip_stiffness", diag));
    CHECK(need_positive(t->magic_b, "tyres.magic_b", diag));
    CHECK(need_positive(t->magic_c, "tyres.magic_c", diag));
    CHECK(need_finite(t->magic_e, "tyres.magic_e", diag));

    CHECK(pt_engine_def_validate(&d->engine, diag));
    CHECK(check_transmission(&d->transmission, diag));

    const pt_driveline_def *dl = &d->driveline;
    CHECK(need_nonneg(dl->propshaft_inertia_kgm2, "driveline.propshaft_inertia_kgm2", diag));
    CHECK(need_nonneg(dl->axle_inertia_kgm2, "driveline.axle_inertia_kgm2", diag));
    CHECK(need_nonneg(dl->clutch_stiffness_nm_per_rad, "driveline.clutch_stiffness_nm_per_rad", diag));
    CHECK(need_nonneg(dl->clutch_damping_nms_per_rad, "driveline.clutch_damping_nms_per_rad", diag));
    CHECK(need_nonneg(dl->shaft_stiffness_nm_per_rad, "driveline.shaft_stiffness_nm_per_rad", diag));
    CHECK(need_nonneg(dl->shaft_damping_nms_per_rad, "driveline.shaft_damping_nms_per_rad", diag));

    CHECK(check_motor(&d->motor, "motor", diag));
    CHECK(check_motor(&d->hybrid.generator, "hybrid.generator", diag));
    CHECK(check_battery(&d->battery, diag));
    if (d->hybrid.architecture < PT_ARCH_CONVENTIONAL || d->hybrid.architecture > PT_ARCH_POWER_SPLIT)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "hybrid.architecture", "unknown architecture", NULL);
    if (d->hybrid.ring_teeth < 0 || d->hybrid.sun_teeth < 0)
        return pt_diag_fail(diag, PT_ERR_OUT_OF_RANGE, "hybrid.ring_teeth", "tooth numbers must be positive", "> 0");

    /* a vehicle needs something that drives it */
    int has_engine = d->engine.full_load_torque.n > 0;
    int has_motor = d->motor.max_power_w > 0.0 || d->motor.envelope_torque.n > 0;
    if (!has_engine && !has_motor)
        return pt_diag_fail(diag, PT_ERR_MISSING, "engine",
                            "the vehicle has neither an engine (engine.full_load_torque) nor a motor",
                            "an engine or a motor section");
    int split = d->hybrid.architecture == PT_ARCH_SERIES || d->hybrid.architecture == PT_ARCH_POWER_SPLIT;
    if (has_engine && !split && d->transmission.n_gears == 0 && d->transmission.kind != PT_TRANS_CVT)
        return pt_diag_fail(diag, PT_ERR_MISSING, "transmission.gear_ratios",
                            "an engine needs a gearbox: list its gear ratios", "at least one ratio");
    if (d->transmission.final_drive_ratio == 0.0)
        return pt_diag_fail(diag, PT_ERR_MISSING, "transmission.final_drive_ratio",
                            "the final drive ratio is required", "> 0");
    return PT_OK;
}
