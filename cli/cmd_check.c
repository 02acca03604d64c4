/* cmd_check.c - `ptsim check VEHICLE.yaml`: validate a vehicle file and describe it. */
#include "cli.h"
#include "commands.h"
#include "run_fastsim.h"
#include "pt/pt_fastsim.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const drive_names[] = {"front", "rear", "all"};
static const char *const trans_names[] = {"manual", "amt", "dct", "automatic", "cvt"};
static const char *const arch_names[] = {"conventional", "bev", "series", "parallel", "power_split"};
static const char *const fuel_names[] = {"gasoline", "diesel", "e10"};

static const char *architecture_name(const pt_model *m)
{
    const pt_vehicle_def *d = pt_model_def(m);
    if (d->hybrid.architecture != PT_ARCH_CONVENTIONAL) return arch_names[d->hybrid.architecture];
    if (!pt_model_has_engine(m)) return "bev";
    if (pt_model_has_motor(m)) return "hybrid (architecture not given)";
    return "conventional";
}

/* What is valid but likely wrong: each a line for stderr (text) or the JSON `warnings` list. */
#define CHECK_MAX_WARNINGS 8
typedef struct warnings {
    int n;
    char text[CHECK_MAX_WARNINGS][160];
    int loader_said[CHECK_MAX_WARNINGS]; /* the loader printed it already (text mode) */
} warnings;

static void collect_warnings(const pt_model *m, warnings *w)
{
    const pt_vehicle_def *d = pt_model_def(m);
    memset(w, 0, sizeof *w);
    const pt_table2d *fm = pt_model_fuel_map(m);
    if (pt_model_has_engine(m) && fm && fm->nx > 0 && d->engine.idle_speed_radps < fm->x[0] * (1.0 - 1e-6)) /* maps give speeds to 6-8 digits */
        snprintf(w->text[w->n++], sizeof w->text[0],
                 "engine.idle_speed_rpm (%.0f rpm) is below the fuel map's lowest speed (%.0f rpm): idle fuel is "
                 "extrapolated", pt_radps_to_rpm(d->engine.idle_speed_radps), pt_radps_to_rpm(fm->x[0]));
    const pt_transmission_def *t = &d->transmission;
    int g = cli_first_undescending_gear(t);
    if (g && w->n < CHECK_MAX_WARNINGS) {
        w->loader_said[w->n] = 1; /* cli_load_model warned already */
        snprintf(w->text[w->n++], sizeof w->text[0],
                 "transmission.gear_ratios is not descending: gear %d (%.3f) is not below gear %d (%.3f)", g + 1,
                 t->gear_ratios[g], g, t->gear_ratios[g - 1]);
    }
}

int cmd_check(int argc, char **argv)
{
    static const cli_command_info info = {
        "check", "VEHICLE.yaml [--json] [--set KEY.PATH=VALUE]...",
        "Validate a vehicle file and print a one-screen description: mass, road load, engine peaks,\n"
        "gear and overall ratios, electric parts.",
        "Every error is one line, FILE:LINE:COL: key.path: what is wrong (got X, expected Y), exit code 2.",
        1, 1};
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, NULL, 0, CLI_NO_OUT, &c);
    if (rc) return rc;
    pt_vehicle_doc *doc;
    pt_model *m;
    rc = cli_load_model(c.positional[0], &c, &doc, &m);
    if (rc) return rc;
    /* a fastsim: section is checked as `run --model fastsim` checks it */
    if (pt_vehicle_doc_has(doc, "fastsim")) {
        pt_fastsim *fm = NULL;
        rc = cli_fastsim_model(doc, c.positional[0], &fm);
        pt_fastsim_destroy(fm);
        if (rc) {
            pt_model_destroy(m);
            pt_vehicle_doc_destroy(doc);
            return rc;
        }
    }
    const pt_vehicle_def *d = pt_model_def(m);
    double a, b, cc;
    pt_model_road_load_coefficients(m, &a, &b, &cc);
    pt_engine_summary es;
    pt_model_engine_summary(m, &es);
    int ng = pt_model_gear_count(m);
    int cvt = d->transmission.kind == PT_TRANS_CVT && ng == 0;
    warnings w;
    collect_warnings(m, &w);
    if (c.json) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", d->name);
        cJSON_AddStringToObject(o, "architecture", architecture_name(m));
        cli_json_number(o, "mass_kg", d->body.mass_kg);
        cli_json_number(o, "road_load_a_n", a);
        cli_json_number(o, "road_load_b_n_per_mps", b);
        cli_json_number(o, "road_load_c_n_per_mps2", cc);
        cli_json_number(o, "rolling_radius_m", d->tyres.rolling_radius_m);
        if (es.present) {
            cli_json_number(o, "engine_peak_torque_nm", es.peak_torque_nm);
            cli_json_number(o, "engine_peak_torque_speed_rpm", pt_radps_to_rpm(es.peak_torque_speed_radps));
            cli_json_number(o, "engine_peak_power_w", es.peak_power_w);
            cli_json_number(o, "engine_peak_power_speed_rpm", pt_radps_to_rpm(es.peak_power_speed_radps));
            cJSON_AddBoolToObject(o, "engine_fuel_map", pt_model_fuel_map(m) != NULL);
            cJSON_AddBoolToObject(o, "engine_fuel_map_synthesised", pt_model_fuel_map_synthesised(m));
            if (es.min_bsfc_kg_per_j > 0.0) cli_json_number(o, "engine_min_bsfc_g_per_kwh", pt_kgpj_to_gpkwh(es.min_bsfc_kg_per_j));
        }
        cJSON_AddItemToObject(o, "gear_ratios", cli_json_array(d->transmission.gear_ratios, ng));
        double overall[PT_MAX_GEARS];
        for (int g = 0; g < ng; g++) overall[g] = pt_model_overall_ratio(m, g);
        cJSON_AddItemToObject(o, "overall_ratios", cli_json_array(overall, ng));
        cli_json_number(o, "final_drive_ratio", d->transmission.final_drive_ratio);
        cJSON_AddStringToObject(o, "transmission_type", trans_names[d->transmission.kind]);
        if (cvt) {
            cli_json_number(o, "cvt_ratio_min", d->transmission.cvt_ratio_min);
            cli_json_number(o, "cvt_ratio_max", d->transmission.cvt_ratio_max);
        }
        cli_json_number(o, "mass_factor_neutral", pt_model_mass_factor(m, -1));
        double mf[PT_MAX_GEARS];
        for (int g = 0; g < ng; g++) mf[g] = pt_model_mass_factor(m, g);
        cJSON_AddItemToObject(o, "mass_factors", cli_json_array(mf, ng));
        cJSON *wa = cJSON_AddArrayToObject(o, "warnings");
        for (int k = 0; k < w.n && wa; k++) cJSON_AddItemToArray(wa, cJSON_CreateString(w.text[k]));
        if (pt_model_has_motor(m)) cli_json_number(o, "motor_max_power_w", d->motor.max_power_w);
        if (pt_model_has_battery(m)) cli_json_number(o, "battery_capacity_ah", d->battery.capacity_ah);
        rc = cli_print_json(o);
    } else {
        printf("%s  (%s)\n", cli_esc(d->name), cli_esc(c.positional[0]));
        printf("  architecture   %s\n", architecture_name(m));
        printf("  mass           %.1f kg, mass factor %.4f (neutral)\n", d->body.mass_kg, pt_model_mass_factor(m, -1));
        if (d->body.rolling_model == PT_ROLLING_ROAD_LOAD)
            printf("  road load      A %.2f N, B %.4f N/(m/s), C %.5f N/(m/s)^2 (given)\n", a, b, cc);
        else
            printf("  road load      A %.2f N, B %.4f N/(m/s), C %.5f N/(m/s)^2 (Cd %.3f, area %.2f m^2)\n", a, b, cc,
                   d->body.drag_coefficient, d->body.frontal_area_m2);
        double rr, ra;
        pt_model_road_load(m, pt_kmh_to_mps(100.0), 0.0, &rr, &ra, NULL);
        printf("  at 100 km/h    rolling %.1f N + aero %.1f N = %.1f N, %.2f kW at the wheels\n", rr, ra, rr + ra,
               (rr + ra) * pt_kmh_to_mps(100.0) / 1000.0);
        printf("  tyres          rolling radius %.3f m, wheels %.2f kg m^2, drive %s\n", d->tyres.rolling_radius_m,
               d->tyres.wheels_inertia_kgm2, drive_names[d->body.drive]);
        if (es.present) {
            printf("  engine         %s, peak torque %.1f N m at %.0f rpm, peak power %.1f kW at %.0f rpm\n",
                   fuel_names[d->engine.fuel], es.peak_torque_nm, pt_radps_to_rpm(es.peak_torque_speed_radps),
                   es.peak_power_w / 1000.0, pt_radps_to_rpm(es.peak_power_speed_radps));
            printf("                 speed %.0f to %.0f rpm, idle %.0f rpm, inertia %.3f kg m^2", pt_radps_to_rpm(es.min_speed_radps),
                   pt_radps_to_rpm(es.max_speed_radps), pt_radps_to_rpm(d->engine.idle_speed_radps), d->engine.inertia_kgm2);
            if (d->engine.cylinders) printf(", %d cylinders", d->engine.cylinders);
            printf("\n");
            if (pt_model_fuel_map(m))
                printf("                 fuel map %d x %d, best BSFC %.1f g/kWh at %.0f rpm, %.0f N m\n",
                       pt_model_fuel_map(m)->nx, pt_model_fuel_map(m)->ny, pt_kgpj_to_gpkwh(es.min_bsfc_kg_per_j),
                       pt_radps_to_rpm(es.min_bsfc_speed_radps), es.min_bsfc_torque_nm);
            if (pt_model_fuel_map_synthesised(m))
                printf("                 (synthesised from fastsim.fc_eff_map: efficiency against power alone)\n");
            if (!pt_model_fuel_map(m))
                printf("                 no fuel map (ptsim run --fuel-model willans runs without one)\n");
        }
        if (ng) {
            printf("  transmission   %s, %d gears, final drive %.3f, efficiency %.3f\n",
                   trans_names[d->transmission.kind], ng, d->transmission.final_drive_ratio, d->transmission.efficiency);
            printf("  gear ratios   ");
            for (int g = 0; g < ng; g++) printf(" %7.3f", d->transmission.gear_ratios[g]);
            printf("\n  overall       ");
            for (int g = 0; g < ng; g++) printf(" %7.3f", pt_model_overall_ratio(m, g));
            if (es.present) {
                printf("\n  km/h per 1000 rpm");
                for (int g = 0; g < ng; g++)
                    printf(" %4.1f", pt_mps_to_kmh(pt_rpm_to_radps(1000.0) * d->tyres.rolling_radius_m / pt_model_overall_ratio(m, g)));
            }
            printf("\n  mass factor   ");
            for (int g = 0; g < ng; g++) printf(" %7.4f", pt_model_mass_factor(m, g));
            printf("\n");
            if (d->transmission.kind == PT_TRANS_AUTOMATIC && d->transmission.n_converter_speed_ratios > 0) {
                const pt_transmission_def *t = &d->transmission;
                printf("  converter      stall torque ratio %.2f, capacity factor %.1f rpm/sqrt(N m) at stall",
                       t->converter_torque_ratio[0], pt_radps_to_rpm(t->converter_capacity_factor[0]));
                if (t->converter_lockup_speed_mps > 0.0)
                    printf(", lock-up from %.0f km/h in gear %d and up\n", pt_mps_to_kmh(t->converter_lockup_speed_mps),
                           t->converter_lockup_gear);
                else
                    printf(", no lock-up\n");
            }
        } else if (cvt) {
            const pt_transmission_def *t = &d->transmission;
            printf("  transmission   cvt, ratio %.3f to %.3f (overall %.3f to %.3f), final drive %.3f, efficiency %.3f\n",
                   t->cvt_ratio_min, t->cvt_ratio_max, t->cvt_ratio_min * t->final_drive_ratio,
                   t->cvt_ratio_max * t->final_drive_ratio, t->final_drive_ratio, t->efficiency);
        } else {
            printf("  transmission   single reduction %.3f\n", d->transmission.final_drive_ratio);
        }
        if (pt_model_has_motor(m)) {
            printf("  motor          %.1f kW", d->motor.max_power_w / 1000.0);
            if (d->motor.max_torque_nm > 0) printf(", %.0f N m", d->motor.max_torque_nm);
            if (d->motor.max_speed_radps > 0) printf(", up to %.0f rpm", pt_radps_to_rpm(d->motor.max_speed_radps));
            printf("%s%s\n", d->motor.envelope_torque.n ? ", envelope" : "", d->motor.efficiency_map.nx ? ", efficiency map" : "");
        }
        if (pt_model_has_battery(m)) {
            printf("  battery        %.2f A h, %d x %d modules", d->battery.capacity_ah, d->battery.modules_series,
                   d->battery.strings_parallel);
            if (d->battery.ocv_v.n) {
                double v_mid = d->battery.ocv_v.y[d->battery.ocv_v.n / 2];
                printf(", OCV %.1f V at SOC %.2f, about %.2f kWh", v_mid, d->battery.ocv_v.x[d->battery.ocv_v.n / 2],
                       v_mid * d->battery.capacity_ah / 1000.0);
            }
            printf(", SOC window %.2f to %.2f\n", d->battery.soc_min, d->battery.soc_max);
        }
        for (int k = 0; k < w.n; k++)
            if (!w.loader_said[k]) fprintf(stderr, "ptsim: warning: %s\n", w.text[k]);
        printf("ok: %s is a valid vehicle file\n", cli_esc(c.positional[0]));
    }
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return rc;
}
