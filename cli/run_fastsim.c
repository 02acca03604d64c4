/* run_fastsim.c - `--model fastsim`: load a vehicle, run FASTSim's 1-s model, report.
 *
 * Fuel is reported as FASTSim reports it, in gasoline-gallon equivalents: 33.7 kWh (LHV) per
 * gallon, 3.785 L per gallon and 0.75 kg/L (FASTSim PhysicalProperties), so fuel_l and fuel_kg are
 * gasoline-equivalent for every engine type; CO2 uses EPA's 8887 g per gallon of gasoline.
 * Distances per mile use FASTSim's 1609.00 m mile, as mpgge does. No physics here.
 */
#include "run_fastsim.h"

#include "pt/pt_fastsim.h"
#include "pt/pt_plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define L_PER_GAL 3.785          /* FASTSim parameters.py */
#define FUEL_KG_PER_L 0.75       /* FASTSim PhysicalProperties.fuel_rho_kg__L */
#define CO2_G_PER_GAL 8887.0     /* EPA, gasoline */

typedef struct recording {
    int n, cap;
    double *t, *v_target, *v, *fc_out, *fc_in, *mc_mech, *mc_elec, *ess_out, *soc, *trans_out, *fric, *regen, *drag,
        *aux;
} recording;

static void rec_free(recording *r)
{
    double **cols[] = {&r->t, &r->v_target, &r->v, &r->fc_out, &r->fc_in, &r->mc_mech, &r->mc_elec,
                       &r->ess_out, &r->soc, &r->trans_out, &r->fric, &r->regen, &r->drag, &r->aux};
    for (size_t k = 0; k < sizeof cols / sizeof cols[0]; k++) {
        pt_free(*cols[k]);
        *cols[k] = NULL;
    }
}

static int rec_alloc(recording *r, int cap)
{
    memset(r, 0, sizeof *r);
    r->cap = cap;
    double **cols[] = {&r->t, &r->v_target, &r->v, &r->fc_out, &r->fc_in, &r->mc_mech, &r->mc_elec,
                       &r->ess_out, &r->soc, &r->trans_out, &r->fric, &r->regen, &r->drag, &r->aux};
    for (size_t k = 0; k < sizeof cols / sizeof cols[0]; k++) {
        *cols[k] = pt_calloc((size_t)cap, sizeof(double));
        if (!*cols[k]) {
            rec_free(r);
            return -1;
        }
    }
    return 0;
}

static void recorder(void *ctx, const pt_fastsim_step *s)
{
    recording *r = ctx;
    if (r->n >= r->cap) return;
    int k = r->n++;
    r->t[k] = s->time_s;
    r->v_target[k] = s->speed_target_mps;
    r->v[k] = s->speed_mps;
    r->fc_out[k] = s->fc_out_w;
    r->fc_in[k] = s->fc_in_w;
    r->mc_mech[k] = s->mc_mech_w;
    r->mc_elec[k] = s->mc_elec_w;
    r->ess_out[k] = s->ess_out_w;
    r->soc[k] = s->soc;
    r->trans_out[k] = s->trans_out_w;
    r->fric[k] = s->friction_brake_w;
    r->regen[k] = s->regen_brake_w;
    r->drag[k] = s->drag_w;
    r->aux[k] = s->aux_w;
}

static int write_outputs(const char *dir, const recording *r, int bev, const char *title_name)
{
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_strbuf_append(&sb, "time_s,speed_target_mps,speed_mps,engine_out_w,fuel_power_w,motor_mech_w,motor_elec_w,"
                          "battery_out_w,soc,driveline_out_w,friction_brake_w,regen_brake_w,aero_w,accessory_w\n");
    for (int k = 0; k < r->n; k++)
        pt_strbuf_printf(&sb, "%.6g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", r->t[k],
                         r->v_target[k], r->v[k], r->fc_out[k], r->fc_in[k], r->mc_mech[k], r->mc_elec[k], r->ess_out[k],
                         isfinite(r->soc[k]) ? r->soc[k] : 0.0, r->trans_out[k], r->fric[k], r->regen[k], r->drag[k],
                         r->aux[k]);
    int rc = cli_write_output(dir, "fastsim_timeseries.csv", &sb);
    pt_strbuf_free(&sb);
    if (rc) return rc;

    double *kmh_t = pt_malloc((size_t)r->n * sizeof *kmh_t), *kmh = pt_malloc((size_t)r->n * sizeof *kmh);
    double *kw_a = pt_malloc((size_t)r->n * sizeof *kw_a), *kw_b = pt_malloc((size_t)r->n * sizeof *kw_b);
    if (!kmh_t || !kmh || !kw_a || !kw_b) {
        pt_free(kmh_t);
        pt_free(kmh);
        pt_free(kw_a);
        pt_free(kw_b);
        fprintf(stderr, "ptsim: out of memory while plotting\n");
        return CLI_RUN_FAILED;
    }
    for (int k = 0; k < r->n; k++) {
        kmh_t[k] = r->v_target[k] * 3.6;
        kmh[k] = r->v[k] * 3.6;
        kw_a[k] = (bev ? r->mc_mech[k] : r->fc_out[k]) / 1000.0;
        kw_b[k] = -r->fric[k] / 1000.0;
    }
    char title[256];
    snprintf(title, sizeof title, "FASTSim model: %s, speed", title_name);
    pt_plot_series sp[2] = {{r->t, kmh_t, r->n, "target", PT_PLOT_DASHED, 0}, {r->t, kmh, r->n, "achieved", PT_PLOT_LINE, 0}};
    pt_plot_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.title = title;
    spec.x_label = "time [s]";
    spec.y_label = "speed [km/h]";
    spec.series = sp;
    spec.n_series = 2;
    rc = cli_write_plot(dir, "fastsim_speed", &spec);
    if (rc == CLI_OK) {
        snprintf(title, sizeof title, "FASTSim model: %s, power", title_name);
        pt_plot_series pp[3] = {{r->t, kw_a, r->n, bev ? "motor output" : "engine output", PT_PLOT_LINE, 0},
                                {r->t, kw_b, r->n, "friction brake (negative)", PT_PLOT_LINE, 0},
                                {r->t, r->soc, r->n, "SOC", PT_PLOT_DASHED, 1}};
        spec.title = title;
        spec.y_label = "power [kW]";
        spec.y2_label = "state of charge [-]";
        spec.series = pp;
        spec.n_series = bev ? 3 : 2;
        rc = cli_write_plot(dir, "fastsim_power", &spec);
    }
    pt_free(kmh_t);
    pt_free(kmh);
    pt_free(kw_a);
    pt_free(kw_b);
    return rc;
}

static cJSON *label_entry(double unadj, double adj, const char *unit)
{
    cJSON *o = cJSON_CreateObject();
    cli_json_number(o, "unadjusted", unadj);
    cli_json_number(o, "adjusted", adj);
    cJSON_AddStringToObject(o, "unit", unit);
    return o;
}

int cli_fastsim_model(const pt_vehicle_doc *doc, const char *vehicle_path, pt_fastsim **out)
{
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_fastsim_body body;
    pt_fastsim_body_from_vehicle(pt_vehicle_doc_def(doc), &body);
    if (pt_fastsim_create(&pt_vehicle_doc_def(doc)->fastsim, &body, out, &diag) != PT_OK) {
        pt_vehicle_doc_locate(doc, &diag);
        if (!diag.file[0]) snprintf(diag.file, sizeof diag.file, "%s", vehicle_path);
        return cli_fail(&diag, CLI_BAD_INPUT);
    }
    return CLI_OK;
}

int cli_run_fastsim(const char *vehicle_path, const char *cycle_arg, const cli_common *c, int label)
{
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_vehicle_load_opts opts = {c->sets, c->n_sets, 0};
    pt_vehicle_doc *doc = NULL;
    if (pt_io_vehicle_load(vehicle_path, &opts, &doc, &diag) != PT_OK) {
        return cli_fail(&diag, CLI_BAD_INPUT);
    }
    cli_note_doc_inputs(doc);
    const pt_vehicle_def *def = pt_vehicle_doc_def(doc);
    pt_fastsim *m = NULL;
    int frc = cli_fastsim_model(doc, vehicle_path, &m);
    if (frc != CLI_OK) {
        pt_vehicle_doc_destroy(doc);
        return frc;
    }
    pt_series *cyc = NULL;
    if (pt_io_cycle_load(cycle_arg, &cyc, &diag) != PT_OK) {
        cli_report(&diag);
        pt_fastsim_destroy(m);
        pt_vehicle_doc_destroy(doc);
        return CLI_BAD_INPUT;
    }
    int rc = CLI_OK;
    recording rec;
    memset(&rec, 0, sizeof rec);
    if (c->out_dir && rec_alloc(&rec, cyc->n) != 0) {
        fprintf(stderr, "ptsim: out of memory\n");
        rc = CLI_RUN_FAILED;
    }
    pt_fastsim_result res;
    memset(&res, 0, sizeof res);
    if (rc == CLI_OK && pt_fastsim_run(m, cyc, (double)NAN, c->out_dir ? recorder : NULL, &rec, &res) != PT_OK) {
        fprintf(stderr, "ptsim: the fastsim run failed\n");
        rc = CLI_RUN_FAILED;
    }
    pt_fastsim_label lab;
    memset(&lab, 0, sizeof lab);
    if (rc == CLI_OK && label) {
        pt_series *udds = NULL, *hwfet = NULL;
        if (pt_io_cycle_load("udds", &udds, &diag) != PT_OK || pt_io_cycle_load("hwfet", &hwfet, &diag) != PT_OK) {
            rc = cli_fail(&diag, CLI_RUN_FAILED);
        } else if (pt_fastsim_label_run(m, udds, hwfet, &lab) != PT_OK) {
            fprintf(stderr, "ptsim: the label runs failed\n");
            rc = CLI_RUN_FAILED;
        }
        pt_series_destroy(udds);
        pt_series_destroy(hwfet);
    }
    int bev = res.powertrain == PT_FASTSIM_BEV;
    int hybrid = res.powertrain == PT_FASTSIM_HEV || res.powertrain == PT_FASTSIM_PHEV;
    static const char *const pt_json[] = {"none", "conv", "hev", "phev", "bev"};
    static const char *const pt_text[] = {"none", "conventional", "HEV", "PHEV", "BEV"};
    const char *pt_name = res.powertrain >= PT_FASTSIM_CONV && res.powertrain <= PT_FASTSIM_BEV ? pt_json[res.powertrain] : "none";
    const char *pt_long = res.powertrain >= PT_FASTSIM_CONV && res.powertrain <= PT_FASTSIM_BEV ? pt_text[res.powertrain] : "none";
    int fuel_cell = def->fastsim.fc_eff_type == PT_FASTSIM_FC_H2FC;
    if (rc == CLI_OK && c->out_dir) rc = write_outputs(c->out_dir, &rec, bev, def->name);
    if (rc == CLI_OK) {
        double km = res.distance_m / 1000.0;
        double gal = res.fuel_j / 3.6e6 / PT_FASTSIM_KWH_PER_GGE;
        double fuel_l = gal * L_PER_GAL;
        double batt_kwh = res.ess_dischg_j / 3.6e6;
        double chg = def->fastsim.chg_eff > 0.0 ? def->fastsim.chg_eff : PT_FASTSIM_CHARGER_EFF;
        if (c->json || c->out_dir) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "model", "fastsim");
            cJSON_AddStringToObject(o, "vehicle", def->name);
            cJSON_AddStringToObject(o, "powertrain", pt_name);
            cJSON_AddBoolToObject(o, "fuel_cell", fuel_cell);
            cJSON_AddStringToObject(o, "cycle", cycle_arg);
            cli_json_number(o, "distance_km", km);
            cli_json_number(o, "distance_mi", res.distance_mi);
            cli_json_number(o, "duration_s", res.duration_s);
            cli_json_number(o, "fuel_kg", fuel_l * FUEL_KG_PER_L);
            cli_json_number(o, "fuel_l", fuel_l);
            cli_json_number(o, "fuel_kwh", res.fuel_j / 3.6e6);
            int moved = cli_json_per_distance_reason(o, res.distance_m);
            double none = (double)NAN; /* a per-distance figure over no distance */
            cli_json_number(o, "fuel_l_per_100km", moved ? fuel_l / km * 100.0 : none);
            cli_json_number(o, "co2_g_per_km", moved ? gal * CO2_G_PER_GAL / km : none);
            cli_json_number(o, "mpg_us", moved ? res.mpgge : none);
            cli_json_number(o, "mpgge", moved ? res.mpgge : none);
            cli_json_number(o, "battery_kwh_per_km", moved ? batt_kwh / km : none);
            cli_json_number(o, "battery_kwh_per_mi", moved ? res.battery_kwh_per_mi : none);
            cli_json_number(o, "wall_kwh_per_100km", moved ? batt_kwh / chg / km * 100.0 : none);
            cli_json_number(o, "soc_start", res.soc_start);
            cli_json_number(o, "soc_end", res.soc_end);
            if (hybrid) {
                /* FASTSim's SOC-corrected fuel (estimate_soc_corrected_fuel_kJ) beside the raw figure */
                double corr_l = res.soc_corrected_fuel_j / 3.6e6 / PT_FASTSIM_KWH_PER_GGE * L_PER_GAL;
                cli_json_number(o, "charge_balance_runs", res.charge_balance_runs);
                cli_json_number(o, "soc_corrected_fuel_l", corr_l);
                cli_json_number(o, "soc_corrected_fuel_l_per_100km", moved ? corr_l / km * 100.0 : none);
                cli_json_number(o, "soc_corrected_mpgge", moved ? res.soc_corrected_mpgge : none);
            }
            cli_json_number(o, "trace_miss_max_mps", res.trace_miss_max_mps);
            cli_json_number(o, "trace_miss_steps", res.trace_miss_steps);
            cli_json_number(o, "trace_miss_distance_frac", res.trace_miss_dist_frac);
            cJSON_AddBoolToObject(o, "trace_miss", res.trace_miss);
            cJSON *e = cJSON_CreateObject();
            cli_json_number(e, "aero_j", res.drag_j);
            cli_json_number(e, "rolling_j", res.rolling_j);
            cli_json_number(e, "grade_j", res.ascent_j);
            cli_json_number(e, "braking_j", res.friction_brake_j);
            cli_json_number(e, "driveline_loss_j", res.trans_loss_j);
            cli_json_number(e, "engine_loss_j", res.fc_loss_j);
            cli_json_number(e, "motor_loss_j", res.mc_loss_j);
            cli_json_number(e, "battery_loss_j", res.ess_loss_j);
            cli_json_number(e, "accessory_j", res.aux_j);
            cli_json_number(e, "regen_j", res.regen_j);
            cli_json_number(e, "wheel_inertia_j", res.wheel_inertia_j);
            cli_json_number(e, "fuel_j", res.fuel_j);
            cli_json_number(e, "battery_j", res.ess_dischg_j);
            cli_json_number(e, "kinetic_j", res.ke_j);
            cli_json_number(e, "audit_error", res.energy_audit_error);
            cJSON_AddItemToObject(o, "energy", e);
            if (label) {
                const char *unit = bev ? "kwh_per_mi" : "mpgge";
                if (bev) {
                    cJSON_AddItemToObject(o, "label_city", label_entry(lab.lab_city_kwh_per_mi, lab.adj_city_kwh_per_mi, unit));
                    cJSON_AddItemToObject(o, "label_highway",
                                          label_entry(lab.lab_highway_kwh_per_mi, lab.adj_highway_kwh_per_mi, unit));
                    cJSON_AddItemToObject(o, "label_combined",
                                          label_entry(lab.lab_combined_kwh_per_mi, lab.adj_combined_kwh_per_mi, unit));
                } else {
                    cJSON_AddItemToObject(o, "label_city", label_entry(lab.lab_city_mpgge, lab.adj_city_mpgge, unit));
                    cJSON_AddItemToObject(o, "label_highway", label_entry(lab.lab_highway_mpgge, lab.adj_highway_mpgge, unit));
                    cJSON_AddItemToObject(o, "label_combined",
                                          label_entry(lab.lab_combined_mpgge, lab.adj_combined_mpgge, unit));
                }
                cli_json_number(o, "label_range_mi", lab.range_mi);
                /* BEV: the whole battery over the adjusted energy per mile, FASTSim's Python figure
                 * (label_range_mi is the usable window, as FASTSim's Excel results); others equal */
                cli_json_number(o, "label_range_python_mi", lab.range_python_mi);
                if (res.powertrain == PT_FASTSIM_PHEV) {
                    cli_json_number(o, "label_utility_factor", lab.utility_factor);
                    cli_json_number(o, "label_cd_miles", lab.cd_miles);
                    cli_json_number(o, "label_adj_cd_combined_mpgge", lab.adj_cd_combined_mpgge);
                    cli_json_number(o, "label_adj_cs_combined_mpgge", lab.adj_cs_combined_mpgge);
                }
                cJSON_AddStringToObject(o, "label_adjustment_set", lab.adj_set_2017 ? "2017" : "2008");
            }
            rc = cli_emit_json(o, c);
        }
        /* text: the set (summary.json with it) committed before its files are named */
        if (!c->json && rc == CLI_OK && c->out_dir) rc = cli_outputs_commit();
        if (!c->json && rc == CLI_OK) {
            printf("vehicle                %s (fastsim model, %s%s)\n", cli_esc(def->name), pt_long,
                   fuel_cell ? ", fuel cell" : "");
            printf("cycle                  %s: %.3f km in %.0f s\n", cli_esc(cycle_arg), km, res.duration_s);
            if (bev) {
                printf("battery                %.4f kWh/mi DC, %.2f kWh/100 km at the wall, SOC %.4f -> %.4f\n",
                       res.battery_kwh_per_mi, km > 0.0 ? batt_kwh / chg / km * 100.0 : 0.0, res.soc_start, res.soc_end);
            } else {
                printf("fuel                   %.4f L gasoline-equivalent, %.3f L/100 km, %.3f mpgge\n", fuel_l,
                       km > 0.0 ? fuel_l / km * 100.0 : 0.0, res.mpgge);
            }
            if (hybrid) {
                printf("battery                %.4f kWh/mi DC, SOC %.4f -> %.4f", res.battery_kwh_per_mi, res.soc_start, res.soc_end);
                if (res.charge_balance_runs) printf(" (charge balance: %d runs before this one)", res.charge_balance_runs);
                printf("\n");
                if (res.powertrain == PT_FASTSIM_HEV)
                    printf("SOC-corrected fuel     %.3f mpgge (FASTSim's estimate; the line above is raw, as FASTSim reports)\n",
                           res.soc_corrected_mpgge);
            }
            printf("trace miss             max %.3f m/s, %d steps not met%s\n", res.trace_miss_max_mps, res.trace_miss_steps,
                   res.trace_miss ? " (FASTSim would flag a trace miss)" : "");
            printf("energy [kJ]            aero %.1f, rolling %.1f, grade %.1f, friction brake %.1f, driveline %.1f,\n"
                   "                       engine loss %.1f, motor loss %.1f, battery loss %.1f, accessories %.1f\n",
                   res.drag_j / 1e3, res.rolling_j / 1e3, res.ascent_j / 1e3, res.friction_brake_j / 1e3,
                   res.trans_loss_j / 1e3, res.fc_loss_j / 1e3, res.mc_loss_j / 1e3, res.ess_loss_j / 1e3, res.aux_j / 1e3);
            if (label) {
                if (res.powertrain == PT_FASTSIM_PHEV)
                    printf("label                  mpgge city %.3f / %.3f, highway %.3f / %.3f, combined %.3f / %.3f; "
                           "kWh/mi combined %.4f / %.4f (unadjusted / adjusted); utility factor %.3f over %.1f mi "
                           "charge-depleting, range %.1f mi\n",
                           lab.lab_city_mpgge, lab.adj_city_mpgge, lab.lab_highway_mpgge, lab.adj_highway_mpgge,
                           lab.lab_combined_mpgge, lab.adj_combined_mpgge, lab.lab_combined_kwh_per_mi,
                           lab.adj_combined_kwh_per_mi, lab.utility_factor, lab.cd_miles, lab.range_mi);
                else if (bev)
                    printf("label (kWh/mi)         city %.4f / %.4f, highway %.4f / %.4f, combined %.4f / %.4f "
                           "(unadjusted DC / adjusted wall), range %.1f mi\n",
                           lab.lab_city_kwh_per_mi, lab.adj_city_kwh_per_mi, lab.lab_highway_kwh_per_mi,
                           lab.adj_highway_kwh_per_mi, lab.lab_combined_kwh_per_mi, lab.adj_combined_kwh_per_mi, lab.range_mi);
                else
                    printf("label (mpgge)          city %.3f / %.3f, highway %.3f / %.3f, combined %.3f / %.3f "
                           "(unadjusted / adjusted)\n",
                           lab.lab_city_mpgge, lab.adj_city_mpgge, lab.lab_highway_mpgge, lab.adj_highway_mpgge,
                           lab.lab_combined_mpgge, lab.adj_combined_mpgge);
            }
            if (c->out_dir) printf("wrote                  %s/fastsim_timeseries.csv, fastsim_speed.svg/png, fastsim_power.svg/png\n", cli_esc(c->out_dir));
        }
    }
    rec_free(&rec);
    pt_series_destroy(cyc);
    pt_fastsim_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return rc;
}
