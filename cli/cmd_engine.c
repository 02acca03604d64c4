/* cmd_engine.c - `ptsim engine ...`: the engine chapter (docs/engine.md).
 *
 * Subcommands: cycle, kinematics, torque, flywheel, multi, map, fit-mt, table, net, correct, mep,
 * efcc.
 * Engine files are the engine: section of a vehicle file, or a file of engine keys only. All
 * physics lives in pt_core (include/pt/pt_engine.h); this file reads inputs, prints, writes
 * CSV and plots. Everything is computed before anything is written.
 */
#include "cli.h"
#include "commands.h"
#include "pt/pt_consumption.h"
#include "pt/pt_engine.h"
#include "pt/pt_perf.h"
#include "pt/pt_plot.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NCYC 720 /* points per cycle for torque traces: 1 deg (four strokes) */

/* ---- helpers -------------------------------------------------------------------------------- */

static int load_engine(const char *path, const cli_common *c, pt_vehicle_doc **doc, pt_engine *eng)
{
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_vehicle_load_opts opts = {c->sets, c->n_sets, 1};
    *doc = NULL;
    if (pt_io_vehicle_load(path, &opts, doc, &diag) != PT_OK) {
        return cli_fail(&diag, CLI_BAD_INPUT);
    }
    cli_note_doc_inputs(*doc);
    if (pt_engine_build(&pt_vehicle_doc_def(*doc)->engine, eng, &diag) != PT_OK) {
        pt_vehicle_doc_locate(*doc, &diag);
        if (!diag.file[0]) snprintf(diag.file, sizeof diag.file, "%s", path);
        int rc = cli_fail(&diag, CLI_BAD_INPUT);
        pt_vehicle_doc_destroy(*doc);
        *doc = NULL;
        return rc;
    }
    return CLI_OK;
}

static int report_plain(const pt_diag *d, int rc) { return cli_fail(d, rc); }

/* load_engine for the commands that need only the full-load curve: an engine file with the
 * curve and no geometry loads too (*geometry = 0; e->def holds the def, nothing else is set). */
static int load_engine_curve(const char *path, const cli_common *c, pt_vehicle_doc **doc, pt_engine *e, int *geometry)
{
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_vehicle_load_opts opts = {c->sets, c->n_sets, 1};
    *doc = NULL;
    *geometry = 1;
    if (pt_io_vehicle_load(path, &opts, doc, &diag) != PT_OK) return cli_fail(&diag, CLI_BAD_INPUT);
    const pt_engine_def *d = &pt_vehicle_doc_def(*doc)->engine;
    if (d->cylinders == 0 && d->full_load_torque.n >= 2) {
        memset(e, 0, sizeof *e);
        e->def = *d;
        *geometry = 0;
        return CLI_OK;
    }
    pt_vehicle_doc_destroy(*doc);
    *doc = NULL;
    return load_engine(path, c, doc, e);
}

static int plot(const char *dir, const char *name, const char *title, const char *xl, const char *yl, const char *y2l,
                const pt_plot_series *s, int ns)
{
    pt_plot_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.title = title;
    spec.x_label = xl;
    spec.y_label = yl;
    spec.y2_label = y2l;
    spec.series = s;
    spec.n_series = ns;
    /* every figure over crank angle: ticks at TDC, BDC and between (90 deg) */
    spec.x_tick = strncmp(xl, "crank angle", 11) == 0 ? 90.0 : 0.0;
    return cli_write_plot(dir, name, &spec);
}

static int need_speed(double rpm, int given)
{
    if (!given) return cli_usage_error("--speed-rpm is required (the crank speed, rpm)");
    if (!(rpm > 0.0)) return cli_usage_error("--speed-rpm: must be positive (got %g, expected > 0)", rpm);
    return 0;
}

/* Cylinder pressure over the cycle grid: a measured CSV (crank_deg, pressure_pa | pressure_bar |
 * pressure_kpa) or the built-in model at the given load. */
static int cycle_pressure(const pt_engine *e, const char *file, double load, int n, double *p)
{
    pt_diag d;
    pt_diag_clear(&d);
    if (!file) {
        if (pt_engine_pressure_model(e, load, n, p, &d) != PT_OK) return report_plain(&d, CLI_BAD_INPUT);
        return CLI_OK;
    }
    pt_csv *csv;
    if (pt_csv_load(file, &csv, &d) != PT_OK) return report_plain(&d, CLI_BAD_INPUT);
    int ca = pt_csv_column(csv, "crank_deg"), cp = pt_csv_column(csv, "pressure_pa");
    double scale = 1.0;
    if (cp < 0 && (cp = pt_csv_column(csv, "pressure_bar")) >= 0) scale = 1e5;
    if (cp < 0 && (cp = pt_csv_column(csv, "pressure_kpa")) >= 0) scale = 1e3;
    if (ca < 0 || cp < 0) {
        fprintf(stderr, "%s:1:1: header: missing column (got '%s%s%s', expected crank_deg and pressure_pa, "
                        "pressure_kpa or pressure_bar)\n",
                cli_esc(file), cli_esc(csv->ncols > 0 ? csv->names[0] : ""), csv->ncols > 1 ? "," : "",
                cli_esc(csv->ncols > 1 ? csv->names[1] : ""));
        pt_csv_destroy(csv);
        return CLI_BAD_INPUT;
    }
    int m = csv->nrows;
    double *th = pt_malloc((size_t)(m > 0 ? m : 1) * sizeof *th), *pp = pt_malloc((size_t)(m > 0 ? m : 1) * sizeof *pp);
    int rc = CLI_OK;
    if (!th || !pp) rc = cli_out_of_memory();
    for (int i = 0; rc == CLI_OK && i < m; i++) {
        th[i] = pt_deg_to_rad(pt_csv_at(csv, i, ca));
        pp[i] = pt_csv_at(csv, i, cp) * scale;
        const char *what = NULL, *exp_ = NULL;
        double got = 0.0;
        if (!isfinite(th[i]) || (i > 0 && !(th[i] > th[i - 1])))
            what = "crank_deg: angles must be finite and strictly increasing", got = pt_csv_at(csv, i, ca),
            exp_ = "above the previous row";
        else if (!isfinite(pp[i]) || pp[i] < 0.0)
            what = "pressure: must be a non-negative number", got = pt_csv_at(csv, i, cp), exp_ = ">= 0";
        if (what) {
            fprintf(stderr, "%s:%d:1: %s (got %g, expected %s)\n", cli_esc(file), csv->row_line[i], what, got, exp_);
            rc = CLI_BAD_INPUT;
        }
    }
    if (rc == CLI_OK && pt_engine_pressure_resample(e, m, th, pp, n, p, &d) != PT_OK) {
        snprintf(d.file, sizeof d.file, "%s", file);
        d.line = 1;
        d.column = 1;
        rc = cli_fail(&d, CLI_BAD_INPUT);
    }
    pt_free(th);
    pt_free(pp);
    pt_csv_destroy(csv);
    return rc;
}

static const char *layout_name(const pt_engine_def *d)
{
    return d->layout == PT_LAYOUT_V ? "v" : d->layout == PT_LAYOUT_BOXER ? "boxer" : "inline";
}

/* ---- cycle ---------------------------------------------------------------------------------- */

static int engine_cycle(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine cycle", "--type otto|diesel|dual --compression-ratio R [options] [--json] [--out DIR]",
        "Air-standard Otto, Diesel and dual cycles: efficiency, work, mean effective pressure, peak\n"
        "pressure and temperature, the p-V diagram; part-throttle Otto with its pumping loop when the\n"
        "inlet pressure is below the exhaust pressure.",
        "A ratio left out is derived from --heat-input-kj-per-kg (default 1800): Otto pressure ratio,\n"
        "Diesel cut-off ratio, dual cut-off ratio (dual pressure ratio default 1.5). Cold air standard:\n"
        "gamma 1.4, R 287 J/(kg K). Specific values are per kg of trapped air.",
        0, 0};
    const char *type = NULL;
    pt_air_cycle_def d = pt_air_cycle_def_default();
    double pin_kpa = 100.0, pex_kpa = 0.0, q_kj = 1800.0;
    int have_r = 0, have_pex = 0;
    const cli_option opts[] = {
        {"--type", OPT_STRING, &type, "KIND", "otto, diesel or dual", NULL},
        {"--compression-ratio", OPT_DOUBLE, &d.compression_ratio, "R", "compression ratio V1/V2 (required)", &have_r},
        {"--cutoff-ratio", OPT_DOUBLE, &d.cutoff_ratio, "B", "cut-off ratio V4/V3 (diesel, dual)", NULL},
        {"--pressure-ratio", OPT_DOUBLE, &d.pressure_ratio, "A", "pressure ratio p3/p2 (otto, dual)", NULL},
        {"--heat-input-kj-per-kg", OPT_DOUBLE, &q_kj, "Q", "heat added per kg of air when a ratio is not given (1800)", NULL},
        {"--inlet-pressure-kpa", OPT_DOUBLE, &pin_kpa, "P", "inlet pressure p1 (100 kPa)", NULL},
        {"--exhaust-pressure-kpa", OPT_DOUBLE, &pex_kpa, "P", "exhaust stroke pressure (default: 100 kPa when\n"
                                                              "                             --inlet-pressure-kpa is below it, else the inlet)", &have_pex},
        {"--inlet-temperature-k", OPT_DOUBLE, &d.inlet_temperature_k, "T", "inlet temperature T1 (300 K)", NULL},
        {"--gamma", OPT_DOUBLE, &d.gamma, "G", "ratio of specific heats (1.4)", NULL},
    };
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, opts, (int)(sizeof opts / sizeof opts[0]), CLI_NO_SET, &c);
    if (rc) return rc;
    if (!type) return cli_usage_error("engine cycle: --type is required (otto, diesel or dual)");
    if (strcmp(type, "otto") == 0)
        d.kind = PT_AIR_OTTO;
    else if (strcmp(type, "diesel") == 0)
        d.kind = PT_AIR_DIESEL;
    else if (strcmp(type, "dual") == 0)
        d.kind = PT_AIR_DUAL;
    else
        return cli_usage_error("--type: unknown cycle (got '%s', expected otto, diesel or dual)", type);
    if (!have_r) return cli_usage_error("engine cycle: --compression-ratio is required");
    d.inlet_pressure_pa = pt_kpa_to_pa(pin_kpa);
    /* a throttled inlet pumps against the atmosphere */
    d.exhaust_pressure_pa = have_pex ? pt_kpa_to_pa(pex_kpa) : (pin_kpa < 100.0 ? 100e3 : 0.0);
    if (have_pex && !(pex_kpa > 0.0)) return cli_usage_error("--exhaust-pressure-kpa: must be positive (got %g)", pex_kpa);
    d.heat_input_j_per_kg = q_kj * 1e3;
    pt_air_cycle_result r;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_air_cycle_compute(&d, &r, &diag) != PT_OK) return report_plain(&diag, CLI_BAD_INPUT);
    double v[64], p[64];
    int npv = pt_air_cycle_pv(&d, &r, 8, v, p, 64);
    if (c.out_dir) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "specific_volume_m3_per_kg,pressure_pa\n");
        for (int i = 0; i < npv; i++) pt_strbuf_printf(&sb, "%.10g,%.10g\n", v[i], p[i]);
        rc = cli_write_output(c.out_dir, "pv_diagram.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc) return rc;
        double pk[64];
        for (int i = 0; i < npv; i++) pk[i] = p[i] / 1e3;
        pt_plot_series s = {v, pk, npv, type, PT_PLOT_LINE, 0};
        char title[96];
        snprintf(title, sizeof title, "Air-standard %s cycle, r = %g", type, d.compression_ratio);
        rc = plot(c.out_dir, "pv_diagram", title, "specific volume [m^3/kg]", "pressure [kPa]", NULL, &s, 1);
        if (rc) return rc;
    }
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "type", type);
        cli_json_number(o, "compression_ratio", d.compression_ratio);
        cli_json_number(o, "pressure_ratio", r.pressure_ratio);
        cli_json_number(o, "cutoff_ratio", r.cutoff_ratio);
        cli_json_number(o, "thermal_efficiency", r.thermal_efficiency);
        cli_json_number(o, "gross_efficiency", r.gross_efficiency);
        cli_json_number(o, "heat_input_j_per_kg", r.heat_input_j_per_kg);
        cli_json_number(o, "net_work_j_per_kg", r.net_work_j_per_kg);
        cli_json_number(o, "gross_work_j_per_kg", r.gross_work_j_per_kg);
        cli_json_number(o, "pumping_work_j_per_kg", r.pumping_work_j_per_kg);
        cli_json_number(o, "mep_pa", r.mep_pa);
        cli_json_number(o, "gross_mep_pa", r.gross_mep_pa);
        cli_json_number(o, "pumping_mep_pa", r.pumping_mep_pa);
        cli_json_number(o, "peak_pressure_pa", r.peak_pressure_pa);
        cli_json_number(o, "peak_temperature_k", r.peak_temperature_k);
        cJSON_AddItemToObject(o, "state_pressure_pa", cli_json_array(r.p_pa, 5));
        cJSON_AddItemToObject(o, "state_temperature_k", cli_json_array(r.t_k, 5));
        cJSON_AddItemToObject(o, "state_volume_m3_per_kg", cli_json_array(r.v_m3_per_kg, 5));
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("air-standard %s cycle, compression ratio %g (pressure ratio %.4g, cut-off ratio %.4g)\n", type,
           d.compression_ratio, r.pressure_ratio, r.cutoff_ratio);
    printf("thermal efficiency   %.4f (closed cycle %.4f)\n", r.thermal_efficiency, r.gross_efficiency);
    printf("heat input           %.1f kJ/kg\n", r.heat_input_j_per_kg / 1e3);
    printf("net work             %.1f kJ/kg (pumping %.1f kJ/kg)\n", r.net_work_j_per_kg / 1e3, r.pumping_work_j_per_kg / 1e3);
    printf("mep                  %.1f kPa (gross %.1f, pumping %.1f)\n", r.mep_pa / 1e3, r.gross_mep_pa / 1e3,
           r.pumping_mep_pa / 1e3);
    printf("peak pressure        %.1f kPa\n", r.peak_pressure_pa / 1e3);
    printf("peak temperature     %.1f K\n", r.peak_temperature_k);
    if (c.out_dir && cli_outputs_commit() == CLI_OK) printf("wrote                %s/pv_diagram.csv, pv_diagram.svg/.png\n", cli_esc(c.out_dir));
    return CLI_OK;
}

/* ---- kinematics ------------------------------------------------------------------------------ */

static void kin_json(cJSON *o, const pt_kinematics *k)
{
    cli_json_number(o, "piston_position_m", k->position_m);
    cli_json_number(o, "piston_velocity_mps", k->velocity_mps);
    cli_json_number(o, "piston_accel_mps2", k->accel_mps2);
    cli_json_number(o, "conrod_angle_rad", k->rod_angle_rad);
    cli_json_number(o, "conrod_angular_velocity_radps", k->rod_angular_velocity_radps);
    cli_json_number(o, "conrod_angular_accel_radps2", k->rod_angular_accel_radps2);
}

static int engine_kinematics(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine kinematics", "ENGINE.yaml --speed-rpm N [--crank-deg A] [--approximate] [--json] [--out DIR]",
        "Slider-crank kinematics: piston position (from TDC), velocity and acceleration, connecting-rod\n"
        "angle, angular velocity and angular acceleration, exact or two-term approximate.",
        "Without --crank-deg, the whole revolution at 1 deg steps (arrays in --json; CSV and plots\n"
        "with --out, exact and approximate side by side). Constant crank speed.",
        1, 1};
    double rpm = 0.0, deg = 0.0;
    int have_rpm = 0, have_deg = 0, approx = 0;
    const cli_option opts[] = {
        {"--speed-rpm", OPT_DOUBLE, &rpm, "N", "crank speed (required)", &have_rpm},
        {"--crank-deg", OPT_DOUBLE, &deg, "A", "crank angle from TDC", &have_deg},
        {"--approximate", OPT_FLAG, &approx, NULL, "two-term (binomial) approximation", NULL},
    };
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, 3, &c);
    if (rc) return rc;
    if ((rc = need_speed(rpm, have_rpm))) return rc;
    pt_vehicle_doc *doc;
    pt_engine e;
    if ((rc = load_engine(c.positional[0], &c, &doc, &e))) return rc;
    pt_vehicle_doc_destroy(doc);
    double w = pt_rpm_to_radps(rpm), r = e.crank_radius_m, l = e.conrod_length_m;
    double mean_speed = 2.0 * e.def.stroke_m * rpm / 60.0;
    if (have_deg) {
        pt_kinematics k;
        pt_slider_crank(r, l, pt_deg_to_rad(deg), w, approx, &k);
        if (c.json || c.out_dir) {
            cJSON *o = cJSON_CreateObject();
            cli_json_number(o, "crank_deg", deg);
            cli_json_number(o, "speed_rpm", rpm);
            cJSON_AddBoolToObject(o, "approximate", approx);
            kin_json(o, &k);
            cli_json_number(o, "ds_dtheta_m", k.ds_dtheta_m);
            cli_json_number(o, "lambda", e.lambda);
            cli_json_number(o, "mean_piston_speed_mps", mean_speed);
            int jrc = cli_emit_json(o, &c);
            if (c.json || jrc != CLI_OK) return jrc;
        }
        printf("crank angle %g deg at %g rpm (%s, lambda = r/l = %.4f)\n", deg, rpm, approx ? "two-term" : "exact", e.lambda);
        printf("piston position      %.6f m from TDC\n", k.position_m);
        printf("piston velocity      %.4f m/s\n", k.velocity_mps);
        printf("piston acceleration  %.2f m/s^2\n", k.accel_mps2);
        printf("rod angle            %.6f rad\n", k.rod_angle_rad);
        printf("rod angular velocity %.4f rad/s\n", k.rod_angular_velocity_radps);
        printf("rod angular accel    %.2f rad/s^2\n", k.rod_angular_accel_radps2);
        printf("mean piston speed    %.3f m/s\n", mean_speed);
        return CLI_OK;
    }
    enum { NK = 361 };
    static double a[NK], s[NK], v[NK], acc[NK], phi[NK], wr[NK], ar[NK], sa[NK], va[NK], aa[NK];
    double vmax = 0.0, amax = -HUGE_VAL, amin = HUGE_VAL;
    for (int i = 0; i < NK; i++) {
        pt_kinematics k, ka;
        a[i] = i;
        pt_slider_crank(r, l, pt_deg_to_rad(i), w, approx, &k);
        pt_slider_crank(r, l, pt_deg_to_rad(i), w, 1, &ka);
        s[i] = k.position_m, v[i] = k.velocity_mps, acc[i] = k.accel_mps2;
        phi[i] = k.rod_angle_rad, wr[i] = k.rod_angular_velocity_radps, ar[i] = k.rod_angular_accel_radps2;
        sa[i] = ka.position_m, va[i] = ka.velocity_mps, aa[i] = ka.accel_mps2;
        vmax = fmax(vmax, fabs(v[i]));
        amax = fmax(amax, acc[i]);
        amin = fmin(amin, acc[i]);
    }
    if (c.out_dir) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "crank_deg,piston_position_m,piston_velocity_mps,piston_accel_mps2,conrod_angle_rad,"
                              "conrod_angular_velocity_radps,conrod_angular_accel_radps2,approx_position_m,"
                              "approx_velocity_mps,approx_accel_mps2\n");
        for (int i = 0; i < NK; i++)
            pt_strbuf_printf(&sb, "%g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", a[i], s[i], v[i], acc[i],
                             phi[i], wr[i], ar[i], sa[i], va[i], aa[i]);
        rc = cli_write_output(c.out_dir, "kinematics.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc) return rc;
        static double smm[NK], samm[NK];
        for (int i = 0; i < NK; i++) smm[i] = 1e3 * s[i], samm[i] = 1e3 * sa[i];
        pt_plot_series ps[] = {{a, v, NK, "velocity", PT_PLOT_LINE, 0},
                               {a, va, NK, "velocity, two-term", PT_PLOT_DASHED, 0},
                               {a, acc, NK, "acceleration", PT_PLOT_LINE, 1},
                               {a, aa, NK, "acceleration, two-term", PT_PLOT_DASHED, 1}};
        char title[128];
        snprintf(title, sizeof title, "Piston kinematics at %g rpm", rpm);
        if ((rc = plot(c.out_dir, "piston_kinematics", title, "crank angle from TDC [deg]", "piston velocity [m/s]",
                       "piston acceleration [m/s^2]", ps, 4)))
            return rc;
        pt_plot_series pp[] = {{a, smm, NK, "exact", PT_PLOT_LINE, 0}, {a, samm, NK, "two-term", PT_PLOT_DASHED, 0}};
        if ((rc = plot(c.out_dir, "piston_position", "Piston position from TDC", "crank angle from TDC [deg]",
                       "position [mm]", NULL, pp, 2)))
            return rc;
        pt_plot_series pr[] = {{a, wr, NK, "rod angular velocity", PT_PLOT_LINE, 0},
                               {a, ar, NK, "rod angular acceleration", PT_PLOT_LINE, 1}};
        if ((rc = plot(c.out_dir, "conrod_kinematics", "Connecting rod", "crank angle from TDC [deg]",
                       "angular velocity [rad/s]", "angular acceleration [rad/s^2]", pr, 2)))
            return rc;
    }
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "speed_rpm", rpm);
        cJSON_AddBoolToObject(o, "approximate", approx);
        cli_json_number(o, "lambda", e.lambda);
        cli_json_number(o, "mean_piston_speed_mps", mean_speed);
        cli_json_number(o, "max_piston_velocity_mps", vmax);
        cli_json_number(o, "max_piston_accel_mps2", amax);
        cli_json_number(o, "min_piston_accel_mps2", amin);
        cJSON_AddItemToObject(o, "crank_deg", cli_json_array(a, NK));
        cJSON_AddItemToObject(o, "piston_position_m", cli_json_array(s, NK));
        cJSON_AddItemToObject(o, "piston_velocity_mps", cli_json_array(v, NK));
        cJSON_AddItemToObject(o, "piston_accel_mps2", cli_json_array(acc, NK));
        cJSON_AddItemToObject(o, "conrod_angle_rad", cli_json_array(phi, NK));
        cJSON_AddItemToObject(o, "conrod_angular_velocity_radps", cli_json_array(wr, NK));
        cJSON_AddItemToObject(o, "conrod_angular_accel_radps2", cli_json_array(ar, NK));
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("slider crank at %g rpm (%s): r = %.4f m, l = %.4f m, lambda = %.4f\n", rpm, approx ? "two-term" : "exact", r, l,
           e.lambda);
    printf("mean piston speed      %.3f m/s\n", mean_speed);
    printf("max piston speed       %.3f m/s\n", vmax);
    printf("piston acceleration    %.1f (TDC) to %.1f m/s^2\n", amax, amin);
    if (c.out_dir && cli_outputs_commit() == CLI_OK) printf("wrote                  %s/kinematics.csv and plots\n", cli_esc(c.out_dir));
    return CLI_OK;
}

/* ---- torque (single cylinder) --------------------------------------------------------------- */

typedef struct torque_opts {
    double rpm, load;
    int have_rpm;
    const char *pressure;
    const char *preset;
} torque_opts;

/* gas, inertia and total torque of one cylinder on the cycle grid */
static int single_cylinder(const pt_engine *e, const torque_opts *t, double *p, double *tg, double *ti, double *tt)
{
    int rc = cycle_pressure(e, t->pressure, t->load, NCYC, p);
    if (rc) return rc;
    pt_engine_cylinder_torque(e, pt_rpm_to_radps(t->rpm), NCYC, p, tg, ti, tt);
    return CLI_OK;
}

static int engine_torque(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine torque", "ENGINE.yaml --speed-rpm N [--pressure FILE.csv] [--load F] [--json] [--out DIR]",
        "Single-cylinder torque over a cycle: gas torque from the cylinder pressure, inertia torque of\n"
        "the reciprocating masses with the two-mass connecting rod and its dynamic correction, side\n"
        "thrust, rod force and bearing loads.",
        "Pressure: a measured table (CSV crank_deg,pressure_pa; crank_deg from firing TDC; periodic\n"
        "linear interpolation) or the built-in model (polytropic compression and expansion with a\n"
        "Wiebe heat release; keys engine.wiebe_a, wiebe_m, combustion_start_deg, ...).\n"
        "mean/max/min_torque_nm are those of one cylinder; engine_mean_torque_nm of all cylinders.",
        1, 1};
    torque_opts t = {0.0, 1.0, 0, NULL, NULL};
    const cli_option opts[] = {
        {"--speed-rpm", OPT_DOUBLE, &t.rpm, "N", "crank speed (required)", &t.have_rpm},
        {"--pressure", OPT_STRING, &t.pressure, "FILE.csv", "measured cylinder pressure p(theta)", NULL},
        {"--load", OPT_DOUBLE, &t.load, "F", "heat-release scale of the built-in model (1 = full load)", NULL},
    };
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, 3, &c);
    if (rc) return rc;
    if ((rc = need_speed(t.rpm, t.have_rpm))) return rc;
    pt_vehicle_doc *doc;
    pt_engine e;
    if ((rc = load_engine(c.positional[0], &c, &doc, &e))) return rc;
    pt_vehicle_doc_destroy(doc);
    static double p[NCYC], tg[NCYC], ti[NCYC], tt[NCYC], deg[NCYC], side[NCYC], rod[NCYC], mb[NCYC], corr[NCYC],
        vol[NCYC], pk[NCYC], pin[NCYC];
    if ((rc = single_cylinder(&e, &t, p, tg, ti, tt))) return rc;
    double w = pt_rpm_to_radps(t.rpm), pmax = 0.0, pmax_deg = 0.0, smax = 0.0, rmax = 0.0, bmax = 0.0, cmax = 0.0,
           pinmax = 0.0;
    for (int k = 0; k < NCYC; k++) {
        deg[k] = pt_rad_to_deg(k * e.cycle_rad / NCYC);
        pt_cylinder_forces f;
        pt_engine_cylinder_forces(&e, k * e.cycle_rad / NCYC, w, p[k], &f);
        side[k] = f.side_thrust_n, rod[k] = f.rod_force_n, mb[k] = f.main_bearing_n, corr[k] = f.rod_correction_torque_nm;
        pin[k] = hypot(f.crankpin_tangential_n, f.crankpin_radial_n);
        pt_kinematics kin;
        pt_slider_crank(e.crank_radius_m, e.conrod_length_m, k * e.cycle_rad / NCYC, w, 0, &kin);
        vol[k] = 1e6 * (e.clearance_volume_m3 + e.piston_area_m2 * kin.position_m);
        pk[k] = p[k] / 1e5;
        if (p[k] > pmax) pmax = p[k], pmax_deg = deg[k];
        smax = fmax(smax, fabs(side[k]));
        rmax = fmax(rmax, fabs(rod[k]));
        bmax = fmax(bmax, mb[k]);
        cmax = fmax(cmax, fabs(corr[k]));
        pinmax = fmax(pinmax, pin[k]);
    }
    pt_torque_stats st, sg, si;
    pt_torque_stats_compute(NCYC, tt, e.cycle_rad, &st);
    pt_torque_stats_compute(NCYC, tg, e.cycle_rad, &sg);
    pt_torque_stats_compute(NCYC, ti, e.cycle_rad, &si);
    double imep = pt_engine_torque_to_mep(&e, sg.mean_nm * e.cylinders);
    if (c.out_dir) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "crank_deg,pressure_pa,volume_cm3,gas_torque_nm,inertia_torque_nm,rod_correction_torque_nm,"
                              "torque_nm,side_thrust_n,rod_force_n,crankpin_load_n,main_bearing_load_n\n");
        for (int k = 0; k < NCYC; k++)
            pt_strbuf_printf(&sb, "%g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g\n", deg[k], p[k], vol[k], tg[k],
                             ti[k], corr[k], tt[k], side[k], rod[k], pin[k], mb[k]);
        rc = cli_write_output(c.out_dir, "cylinder_torque.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc) return rc;
        char title[128];
        snprintf(title, sizeof title, "Single-cylinder torque at %g rpm", t.rpm);
        pt_plot_series s1[] = {{deg, tg, NCYC, "gas", PT_PLOT_LINE, 0},
                               {deg, ti, NCYC, "inertia", PT_PLOT_LINE, 0},
                               {deg, tt, NCYC, "total", PT_PLOT_LINE, 0}};
        if ((rc = plot(c.out_dir, "cylinder_torque", title, "crank angle from firing TDC [deg]", "torque [N m]", NULL, s1, 3)))
            return rc;
        pt_plot_series s2[] = {{deg, pk, NCYC, "cylinder pressure", PT_PLOT_LINE, 0}};
        if ((rc = plot(c.out_dir, "cylinder_pressure", "Cylinder pressure", "crank angle from firing TDC [deg]",
                       "pressure [bar]", NULL, s2, 1)))
            return rc;
        pt_plot_series s3[] = {{vol, pk, NCYC, "cycle", PT_PLOT_LINE, 0}};
        if ((rc = plot(c.out_dir, "pv_diagram", "p-V diagram", "cylinder volume [cm^3]", "pressure [bar]", NULL, s3, 1)))
            return rc;
        pt_plot_series s4[] = {{deg, rod, NCYC, "rod force", PT_PLOT_LINE, 0},
                               {deg, side, NCYC, "side thrust", PT_PLOT_LINE, 0},
                               {deg, mb, NCYC, "main bearing", PT_PLOT_DASHED, 0}};
        if ((rc = plot(c.out_dir, "bearing_loads", "Rod force, side thrust and bearing load", "crank angle from firing TDC [deg]",
                       "force [N]", NULL, s4, 3)))
            return rc;
    }
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "speed_rpm", t.rpm);
        cJSON_AddStringToObject(o, "pressure_source", t.pressure ? t.pressure : "model");
        cli_json_number(o, "mean_torque_nm", st.mean_nm);
        cli_json_number(o, "max_torque_nm", st.max_nm);
        cli_json_number(o, "min_torque_nm", st.min_nm);
        cli_json_number(o, "mean_gas_torque_nm", sg.mean_nm);
        cli_json_number(o, "mean_inertia_torque_nm", si.mean_nm);
        cli_json_number(o, "engine_mean_torque_nm", st.mean_nm * e.cylinders);
        cli_json_number(o, "imep_pa", imep);
        cli_json_number(o, "peak_pressure_pa", pmax);
        cli_json_number(o, "peak_pressure_deg", pmax_deg);
        cli_json_number(o, "max_side_thrust_n", smax);
        cli_json_number(o, "max_rod_force_n", rmax);
        cli_json_number(o, "max_crankpin_load_n", pinmax);
        cli_json_number(o, "max_main_bearing_load_n", bmax);
        cli_json_number(o, "max_rod_correction_torque_nm", cmax);
        cli_json_number(o, "rod_small_end_mass_kg", e.rod_small_end_kg);
        cli_json_number(o, "rod_big_end_mass_kg", e.rod_big_end_kg);
        cli_json_number(o, "reciprocating_mass_kg", e.reciprocating_kg);
        cli_json_number(o, "rod_inertia_correction_kgm2", e.rod_inertia_correction_kgm2);
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("single cylinder at %g rpm, pressure from %s\n", t.rpm, t.pressure ? cli_esc(t.pressure) : "the built-in model");
    printf("torque mean / max / min   %.2f / %.1f / %.1f N m (engine mean %.1f N m)\n", st.mean_nm, st.max_nm, st.min_nm,
           st.mean_nm * e.cylinders);
    printf("imep                      %.1f kPa; peak pressure %.1f bar at %g deg\n", imep / 1e3, pmax / 1e5, pmax_deg);
    printf("two-mass rod              small end %.3f kg, big end %.3f kg, inertia correction %.5f kg m^2\n",
           e.rod_small_end_kg, e.rod_big_end_kg, e.rod_inertia_correction_kgm2);
    printf("max side thrust / rod force / main bearing  %.0f / %.0f / %.0f N\n", smax, rmax, bmax);
    if (c.out_dir && cli_outputs_commit() == CLI_OK) printf("wrote                     %s/cylinder_torque.csv and plots\n", cli_esc(c.out_dir));
    return CLI_OK;
}

/* ---- multi ---------------------------------------------------------------------------------- */

static int apply_preset(const char *preset, pt_vehicle_doc *doc)
{
    if (!preset) return CLI_OK;
    if (pt_engine_layout_preset(preset, &pt_vehicle_doc_def_mut(doc)->engine) != PT_OK) {
        char list[256] = "";
        for (int i = 0; pt_engine_layout_presets[i]; i++) {
            strcat(list, i ? ", " : "");
            strcat(list, pt_engine_layout_presets[i]);
        }
        return cli_usage_error("--preset: unknown layout (got '%s', expected one of %s)", preset, list);
    }
    return CLI_OK;
}

static int engine_multi(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine multi", "ENGINE.yaml --speed-rpm N [--preset LAYOUT] [--pressure FILE.csv] [--load F] [--json] [--out DIR]",
        "Multi-cylinder engine: crank layout and firing order, total torque against crank angle, mean\n"
        "torque, non-uniformity, and the primary and secondary shaking forces and moments.",
        "--preset replaces the file's layout: inline1..inline6, v6-60, v6-90, v8-cross, v8-flat, boxer4,\n"
        "boxer6. Cylinder numbering: inline front to rear; V and boxer left bank 1..n/2, right bank\n"
        "n/2+1..n. Shaking forces: reciprocating masses only (rotating masses counterweighted).",
        1, 1};
    torque_opts t = {0.0, 1.0, 0, NULL, NULL};
    const cli_option opts[] = {
        {"--speed-rpm", OPT_DOUBLE, &t.rpm, "N", "crank speed (required)", &t.have_rpm},
        {"--preset", OPT_STRING, &t.preset, "LAYOUT", "use a named crank layout and firing order", NULL},
        {"--pressure", OPT_STRING, &t.pressure, "FILE.csv", "measured cylinder pressure p(theta)", NULL},
        {"--load", OPT_DOUBLE, &t.load, "F", "heat-release scale of the built-in model (1 = full load)", NULL},
    };
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, 4, &c);
    if (rc) return rc;
    if ((rc = need_speed(t.rpm, t.have_rpm))) return rc;
    pt_vehicle_doc *doc;
    pt_engine e;
    if ((rc = load_engine(c.positional[0], &c, &doc, &e))) return rc;
    if (t.preset) {
        if ((rc = apply_preset(t.preset, doc))) {
            pt_vehicle_doc_destroy(doc);
            return rc;
        }
        pt_diag d;
        pt_diag_clear(&d);
        if (pt_engine_build(&pt_vehicle_doc_def(doc)->engine, &e, &d) != PT_OK) {
            pt_vehicle_doc_destroy(doc);
            return report_plain(&d, CLI_BAD_INPUT);
        }
    }
    pt_vehicle_doc_destroy(doc);
    static double p[NCYC], tg[NCYC], ti[NCYC], t1[NCYC], tot[NCYC], deg[NCYC];
    static double per[PT_MAX_CYLINDERS * NCYC];
    if ((rc = single_cylinder(&e, &t, p, tg, ti, t1))) return rc;
    pt_engine_multi_torque(&e, NCYC, t1, tot, per);
    pt_torque_stats st;
    pt_torque_stats_compute(NCYC, tot, e.cycle_rad, &st);
    double w = pt_rpm_to_radps(t.rpm);
    pt_balance b;
    pt_engine_balance(&e, w, &b);
    for (int k = 0; k < NCYC; k++) deg[k] = pt_rad_to_deg(k * e.cycle_rad / NCYC);
    double fo[PT_MAX_CYLINDERS], ph[PT_MAX_CYLINDERS], thr[PT_MAX_CYLINDERS];
    for (int i = 0; i < e.cylinders; i++) {
        fo[i] = e.firing_order[i];
        ph[i] = pt_rad_to_deg(e.phase_rad[i]);
        thr[i] = fmod(fmod(pt_rad_to_deg(e.throw_rad[i]), 360.0) + 360.0, 360.0);
        if (thr[i] > 359.9999999) thr[i] = 0.0;
    }
    /* firing intervals along the order */
    double imin = HUGE_VAL, imax = 0.0;
    for (int k = 0; k < e.cylinders; k++) {
        double a0 = e.phase_rad[e.firing_order[k] - 1];
        double a1 = k + 1 < e.cylinders ? e.phase_rad[e.firing_order[k + 1] - 1] : e.cycle_rad;
        imin = fmin(imin, pt_rad_to_deg(a1 - a0));
        imax = fmax(imax, pt_rad_to_deg(a1 - a0));
    }
    if (c.out_dir) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "crank_deg,total_torque_nm");
        for (int i = 0; i < e.cylinders; i++) pt_strbuf_printf(&sb, ",cyl%d_torque_nm", i + 1);
        pt_strbuf_append(&sb, ",primary_force_x_n,primary_force_y_n,secondary_force_x_n,secondary_force_y_n\n");
        for (int k = 0; k < NCYC; k++) {
            pt_strbuf_printf(&sb, "%g,%.8g", deg[k], tot[k]);
            for (int i = 0; i < e.cylinders; i++) pt_strbuf_printf(&sb, ",%.8g", per[i * NCYC + k]);
            double f1[2], f2[2];
            pt_engine_shaking(&e, k * e.cycle_rad / NCYC, w, f1, f2, NULL, NULL);
            pt_strbuf_printf(&sb, ",%.8g,%.8g,%.8g,%.8g\n", f1[0], f1[1], f2[0], f2[1]);
        }
        rc = cli_write_output(c.out_dir, "multi_torque.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc) return rc;
        pt_plot_series s[PT_MAX_CYLINDERS + 1];
        static char labels[PT_MAX_CYLINDERS][16];
        for (int i = 0; i < e.cylinders; i++) {
            snprintf(labels[i], sizeof labels[i], "cyl %d", i + 1);
            s[i] = (pt_plot_series){deg, per + i * NCYC, NCYC, labels[i], PT_PLOT_DASHED, 0};
        }
        s[e.cylinders] = (pt_plot_series){deg, tot, NCYC, "total", PT_PLOT_LINE, 0};
        char title[128];
        snprintf(title, sizeof title, "%d-cylinder %s engine at %g rpm", e.cylinders, layout_name(&e.def), t.rpm);
        if ((rc = plot(c.out_dir, "multi_torque", title, "crank angle [deg]", "torque [N m]", NULL, s, e.cylinders + 1)))
            return rc;
        static double f1y[NCYC], f2y[NCYC], f1x[NCYC], f2x[NCYC];
        for (int k = 0; k < NCYC; k++) {
            double f1[2], f2[2];
            pt_engine_shaking(&e, k * e.cycle_rad / NCYC, w, f1, f2, NULL, NULL);
            f1x[k] = f1[0], f1y[k] = f1[1], f2x[k] = f2[0], f2y[k] = f2[1];
        }
        pt_plot_series sf[] = {{deg, f1y, NCYC, "primary, vertical", PT_PLOT_LINE, 0},
                               {deg, f1x, NCYC, "primary, horizontal", PT_PLOT_DASHED, 0},
                               {deg, f2y, NCYC, "secondary, vertical", PT_PLOT_LINE, 0},
                               {deg, f2x, NCYC, "secondary, horizontal", PT_PLOT_DASHED, 0}};
        if ((rc = plot(c.out_dir, "shaking_forces", "Shaking forces of the reciprocating masses", "crank angle [deg]",
                       "force [N]", NULL, sf, 4)))
            return rc;
    }
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "speed_rpm", t.rpm);
        cJSON_AddStringToObject(o, "layout", layout_name(&e.def));
        cli_json_number(o, "cylinders", e.cylinders);
        cli_json_number(o, "bank_angle_deg", pt_rad_to_deg(e.def.bank_angle_rad));
        cJSON_AddItemToObject(o, "firing_order", cli_json_array(fo, e.cylinders));
        cJSON_AddItemToObject(o, "firing_phases_deg", cli_json_array(ph, e.cylinders));
        cJSON_AddItemToObject(o, "crank_throws_deg", cli_json_array(thr, e.cylinders));
        cli_json_number(o, "min_firing_interval_deg", imin);
        cli_json_number(o, "max_firing_interval_deg", imax);
        cli_json_number(o, "mean_torque_nm", st.mean_nm);
        cli_json_number(o, "max_torque_nm", st.max_nm);
        cli_json_number(o, "min_torque_nm", st.min_nm);
        cli_json_number(o, "non_uniformity", st.non_uniformity);
        cli_json_number(o, "energy_fluctuation_j", st.energy_fluctuation_j);
        cli_json_number(o, "primary_force_n", b.primary_force_n);
        cli_json_number(o, "secondary_force_n", b.secondary_force_n);
        cli_json_number(o, "primary_moment_nm", b.primary_moment_nm);
        cli_json_number(o, "secondary_moment_nm", b.secondary_moment_nm);
        cli_json_number(o, "single_cylinder_primary_force_n", b.primary_force_ref_n);
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("%d-cylinder %s engine at %g rpm, firing order", e.cylinders, layout_name(&e.def), t.rpm);
    for (int i = 0; i < e.cylinders; i++) printf("%s%d", i ? "-" : " ", e.firing_order[i]);
    printf(" (intervals %.0f to %.0f deg)\n", imin, imax);
    printf("torque mean / max / min  %.1f / %.1f / %.1f N m, non-uniformity %.3f\n", st.mean_nm, st.max_nm, st.min_nm,
           st.non_uniformity);
    printf("energy fluctuation       %.1f J\n", st.energy_fluctuation_j);
    printf("primary force / moment   %.1f N / %.2f N m\n", b.primary_force_n, b.primary_moment_nm);
    printf("secondary force / moment %.1f N / %.2f N m (one cylinder's primary: %.1f N)\n", b.secondary_force_n,
           b.secondary_moment_nm, b.primary_force_ref_n);
    if (c.out_dir && cli_outputs_commit() == CLI_OK) printf("wrote                    %s/multi_torque.csv and plots\n", cli_esc(c.out_dir));
    return CLI_OK;
}

/* ---- flywheel ------------------------------------------------------------------------------- */

/* The inertia for a given energy fluctuation (no engine): I = dE / (C_s w^2). */
static int flywheel_for_energy(const cli_common *c, double energy_j, double cs, double rpm, int engine_options)
{
    if (c->n_positional) return cli_usage_error("engine flywheel --energy-j takes no ENGINE.yaml (got '%s')", c->positional[0]);
    if (engine_options)
        return cli_usage_error("engine flywheel --energy-j: --inertia-kgm2, --cycles, --pressure and --load are for an "
                               "engine's own torque");
    if (c->out_dir) return cli_usage_error("--out is not used by ptsim engine flywheel --energy-j");
    if (c->n_sets) return cli_usage_error("--set is not used by ptsim engine flywheel --energy-j");
    if (!(energy_j > 0.0)) return cli_usage_error("--energy-j: must be positive (got %g, expected > 0)", energy_j);
    double ireq = pt_flywheel_required_inertia(energy_j, cs, pt_rpm_to_radps(rpm));
    if (c->json || c->out_dir) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "energy_fluctuation_j", energy_j);
        cli_json_number(o, "fluctuation", cs);
        cli_json_number(o, "speed_rpm", rpm);
        cli_json_number(o, "required_inertia_kgm2", ireq);
        int jrc = cli_emit_json(o, c);
        if (c->json || jrc != CLI_OK) return jrc;
    }
    printf("required inertia for %g J at %g rpm, C_s = %g: %.6g kg m^2\n", energy_j, rpm, cs, ireq);
    return CLI_OK;
}

static int engine_flywheel(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine flywheel", "ENGINE.yaml --speed-rpm N --fluctuation CS [--inertia-kgm2 I] [--json] [--out DIR]\n"
                           "       ptsim engine flywheel --energy-j E --fluctuation CS --speed-rpm N [--json]",
        "Flywheel: mean torque, energy fluctuation of the engine torque over a cycle, the inertia\n"
        "needed for a coefficient of speed fluctuation, and the crank speed ripple with the given\n"
        "inertia, by integrating the crank dynamics under a constant load equal to the mean torque.",
        "Inertia: --inertia-kgm2, else engine.inertia_kgm2, else the required inertia. The integration\n"
        "(SUNDIALS CVODE) runs --cycles cycles (default 3) and reports the ripple of the last one,\n"
        "started where the cycle-mean speed is --speed-rpm; speed_ripple_analytic is dE / (I w^2).\n"
        "With --energy-j and no ENGINE.yaml: the inertia for a given energy fluctuation E (J),\n"
        "I = E / (C_s w^2), w the mean speed (no engine needed).",
        0, 1};
    torque_opts t = {0.0, 1.0, 0, NULL, NULL};
    double cs = 0.0, inertia = 0.0, energy_j = 0.0;
    int have_cs = 0, have_i = 0, cycles = 3, have_e = 0, have_cycles = 0;
    const cli_option opts[] = {
        {"--energy-j", OPT_DOUBLE, &energy_j, "E", "energy fluctuation to absorb, instead of an engine's torque", &have_e},
        {"--speed-rpm", OPT_DOUBLE, &t.rpm, "N", "mean crank speed (required)", &t.have_rpm},
        {"--fluctuation", OPT_DOUBLE, &cs, "CS", "target coefficient of speed fluctuation (required)", &have_cs},
        {"--inertia-kgm2", OPT_DOUBLE, &inertia, "I", "crank and flywheel inertia for the ripple", &have_i},
        {"--cycles", OPT_INT, &cycles, "N", "cycles to integrate (3)", &have_cycles},
        {"--pressure", OPT_STRING, &t.pressure, "FILE.csv", "measured cylinder pressure p(theta)", NULL},
        {"--load", OPT_DOUBLE, &t.load, "F", "heat-release scale of the built-in model (1 = full load)", NULL},
    };
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, (int)(sizeof opts / sizeof opts[0]), &c);
    if (rc) return rc;
    if ((rc = need_speed(t.rpm, t.have_rpm))) return rc;
    if (!have_cs) return cli_usage_error("--fluctuation is required (coefficient of speed fluctuation, e.g. 0.02)");
    if (!(cs > 0.0 && cs < 1.0)) return cli_usage_error("--fluctuation: must lie between 0 and 1 (got %g)", cs);
    if (have_e) return flywheel_for_energy(&c, energy_j, cs, t.rpm, have_i || have_cycles || t.pressure || t.load != 1.0);
    if (c.n_positional != 1)
        return cli_usage_error("engine flywheel: missing ENGINE.yaml (or --energy-j E for a given energy fluctuation)");
    if (have_i && !(inertia > 0.0)) return cli_usage_error("--inertia-kgm2: must be positive (got %g)", inertia);
    if (cycles < 1 || cycles > 1000) return cli_usage_error("--cycles: must be 1 to 1000 (got %d)", cycles);
    pt_vehicle_doc *doc;
    pt_engine e;
    if ((rc = load_engine(c.positional[0], &c, &doc, &e))) return rc;
    pt_vehicle_doc_destroy(doc);
    static double p[NCYC], tg[NCYC], ti[NCYC], t1[NCYC], gas[NCYC], iner[NCYC], tot[NCYC], g[NCYC];
    if ((rc = single_cylinder(&e, &t, p, tg, ti, t1))) return rc;
    pt_engine_multi_torque(&e, NCYC, tg, gas, NULL);
    pt_engine_multi_torque(&e, NCYC, ti, iner, NULL);
    double w = pt_rpm_to_radps(t.rpm);
    for (int k = 0; k < NCYC; k++) {
        tot[k] = gas[k] + iner[k];
        g[k] = iner[k] / (w * w);
    }
    pt_torque_stats st;
    pt_torque_stats_compute(NCYC, tot, e.cycle_rad, &st);
    double ireq = pt_flywheel_required_inertia(st.energy_fluctuation_j, cs, w);
    const char *src = have_i ? "option" : e.def.inertia_kgm2 > 0.0 ? "engine.inertia_kgm2" : "required";
    double ia = have_i ? inertia : e.def.inertia_kgm2 > 0.0 ? e.def.inertia_kgm2 : ireq;
    enum { NOUT = 720 };
    static double tho[NOUT], wo[NOUT], rpmo[NOUT], dego[NOUT];
    pt_flywheel_sim sim;
    pt_diag d;
    pt_diag_clear(&d);
    /* the load is the mean gas torque (the inertia torque has zero mean) */
    if (pt_flywheel_simulate(NCYC, gas, g, e.cycle_rad, ia, w, st.mean_nm, cycles, NOUT, tho, wo, &sim, &d) != PT_OK)
        return report_plain(&d, CLI_RUN_FAILED);
    /* start again at the speed that puts the cycle mean on the requested speed */
    double w0 = w + (w - sim.omega_mean_radps);
    if (w0 > 0.0 && pt_flywheel_simulate(NCYC, gas, g, e.cycle_rad, ia, w0, st.mean_nm, cycles, NOUT, tho, wo, &sim, &d) != PT_OK)
        return report_plain(&d, CLI_RUN_FAILED);
    for (int k = 0; k < NOUT; k++) rpmo[k] = pt_radps_to_rpm(wo[k]), dego[k] = pt_rad_to_deg(tho[k]);
    if (c.out_dir) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "crank_deg,speed_rpm,speed_radps\n");
        for (int k = 0; k < NOUT; k++) pt_strbuf_printf(&sb, "%.6g,%.10g,%.10g\n", dego[k], rpmo[k], wo[k]);
        rc = cli_write_output(c.out_dir, "flywheel.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc) return rc;
        static double deg[NCYC];
        for (int k = 0; k < NCYC; k++) deg[k] = pt_rad_to_deg(k * e.cycle_rad / NCYC);
        pt_plot_series s[] = {{dego, rpmo, NOUT, "crank speed", PT_PLOT_LINE, 0},
                              {deg, tot, NCYC, "engine torque", PT_PLOT_DASHED, 1}};
        char title[128];
        snprintf(title, sizeof title, "Crank speed ripple, I = %.3g kg m^2, at %g rpm", ia, t.rpm);
        if ((rc = plot(c.out_dir, "flywheel_speed", title, "crank angle [deg]", "speed [rpm]", "torque [N m]", s, 2)))
            return rc;
    }
    double ripple_a = pt_flywheel_ripple(st.energy_fluctuation_j, ia, w);
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "speed_rpm", t.rpm);
        cli_json_number(o, "mean_torque_nm", st.mean_nm);
        cli_json_number(o, "energy_fluctuation_j", st.energy_fluctuation_j);
        cli_json_number(o, "fluctuation", cs);
        cli_json_number(o, "required_inertia_kgm2", ireq);
        cli_json_number(o, "inertia_kgm2", ia);
        cJSON_AddStringToObject(o, "inertia_source", src);
        cli_json_number(o, "speed_ripple", sim.speed_ripple);
        cli_json_number(o, "speed_ripple_analytic", ripple_a);
        cli_json_number(o, "min_speed_rpm", pt_radps_to_rpm(sim.omega_min_radps));
        cli_json_number(o, "max_speed_rpm", pt_radps_to_rpm(sim.omega_max_radps));
        cli_json_number(o, "energy_balance_error_j", sim.energy_error_j);
        cli_json_number(o, "solver_steps", (double)sim.steps);
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("flywheel at %g rpm: mean torque %.2f N m, energy fluctuation %.2f J\n", t.rpm, st.mean_nm,
           st.energy_fluctuation_j);
    printf("required inertia for C_s = %g: %.4f kg m^2\n", cs, ireq);
    printf("with I = %.4f kg m^2 (%s): speed ripple %.5f (simulated), %.5f (dE / I w^2)\n", ia, src, sim.speed_ripple,
           ripple_a);
    printf("speed %.1f to %.1f rpm\n", pt_radps_to_rpm(sim.omega_min_radps), pt_radps_to_rpm(sim.omega_max_radps));
    if (c.out_dir && cli_outputs_commit() == CLI_OK) printf("wrote %s/flywheel.csv, flywheel_speed.svg/.png\n", cli_esc(c.out_dir));
    return CLI_OK;
}

/* ---- maps: full-load curve, MT family, tables ------------------------------------------------ */

/* The full-load curve: the engine's, else from the cycle model between idle and max speed. */
static int full_load_curve(const pt_engine *e, double *w, double *t, int *n, const char **src)
{
    const pt_curve *fl = &e->def.full_load_torque;
    if (fl->n >= 2) {
        *n = fl->n;
        memcpy(w, fl->x, (size_t)fl->n * sizeof *w);
        memcpy(t, fl->y, (size_t)fl->n * sizeof *t);
        *src = "engine.full_load_torque";
        return CLI_OK;
    }
    double lo = e->def.idle_speed_radps, hi = e->def.max_speed_radps > lo ? e->def.max_speed_radps : pt_rpm_to_radps(6000.0);
    *n = 21;
    for (int i = 0; i < *n; i++) w[i] = lo + (hi - lo) * i / (*n - 1);
    pt_diag d;
    pt_diag_clear(&d);
    if (pt_engine_full_load_from_cycle(e, *n, w, t, NULL, &d) != PT_OK) return report_plain(&d, CLI_RUN_FAILED);
    *src = "cycle model";
    return CLI_OK;
}

/* Reads a long-form map CSV with the given column names into x, y, z arrays (malloc'd). */
static int read_map_csv(const char *file, const char *xn, const char *yn, const char *zn, int by_position, int *n,
                        double **x, double **y, double **z, char names[3][64])
{
    pt_csv *csv;
    pt_diag d;
    pt_diag_clear(&d);
    if (pt_csv_load(file, &csv, &d) != PT_OK) return report_plain(&d, CLI_BAD_INPUT);
    int cx = by_position ? 0 : pt_csv_column(csv, xn), cy = by_position ? 1 : pt_csv_column(csv, yn),
        cz = by_position ? 2 : pt_csv_column(csv, zn);
    if (cx < 0 || cy < 0 || cz < 0 || cz >= csv->ncols || cy >= csv->ncols) {
        if (by_position)
            fprintf(stderr, "%s:1:1: header: a table needs three columns (got %d, expected speed, load, value)\n", cli_esc(file),
                    csv->ncols);
        else
            fprintf(stderr, "%s:1:1: header: missing column (got '%s', expected %s, %s, %s)\n", cli_esc(file),
                    cli_esc(csv->ncols ? csv->names[0] : ""), xn, yn, zn);
        pt_csv_destroy(csv);
        return CLI_BAD_INPUT;
    }
    if (names) {
        snprintf(names[0], 64, "%s", csv->names[cx]);
        snprintf(names[1], 64, "%s", csv->names[cy]);
        snprintf(names[2], 64, "%s", csv->names[cz]);
    }
    int m = csv->nrows;
    *x = pt_malloc((size_t)(m + 1) * sizeof **x);
    *y = pt_malloc((size_t)(m + 1) * sizeof **y);
    *z = pt_malloc((size_t)(m + 1) * sizeof **z);
    int rc = (*x && *y && *z) ? CLI_OK : cli_out_of_memory();
    for (int i = 0; rc == CLI_OK && i < m; i++) {
        (*x)[i] = pt_csv_at(csv, i, cx), (*y)[i] = pt_csv_at(csv, i, cy), (*z)[i] = pt_csv_at(csv, i, cz);
        if (!isfinite((*x)[i]) || !isfinite((*y)[i]) || !isfinite((*z)[i])) {
            fprintf(stderr, "%s:%d:1: row: every cell must be a number (got an empty or non-finite cell)\n", cli_esc(file),
                    csv->row_line[i]);
            rc = CLI_BAD_INPUT;
        }
    }
    *n = m;
    pt_csv_destroy(csv);
    if (rc) {
        pt_free(*x), pt_free(*y), pt_free(*z);
        *x = *y = *z = NULL;
    }
    return rc;
}

static int engine_map(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine map", "ENGINE.yaml [--map FILE.csv] [--speed-rpm N --torque-nm T] [--json] [--out DIR]",
        "Quasi-steady torque: the full-load curve (from the file, else from the cycle model), peak\n"
        "torque and power with their speeds, engine flexibility, and the part-throttle family from the\n"
        "MT formula (engine.mt_a .. mt_d) or from a measured map.",
        "--map is a long-form CSV speed_rpm, throttle_pct, torque_nm over a full grid (bilinear\n"
        "interpolation). --speed-rpm with --torque-nm gives the throttle that delivers that torque\n"
        "(the inverse). MT substitute formula: T = T_wot [1 + exp(A - B th)]^(-C w^D), w in rad/s.\n"
        "--out writes torque_map.csv and the plots torque_family and torque_map_contour.",
        1, 1};
    const char *mapf = NULL;
    double rpm = 0.0, tq = 0.0;
    int have_rpm = 0, have_tq = 0;
    const cli_option opts[] = {
        {"--map", OPT_STRING, &mapf, "FILE.csv", "measured part-throttle map speed_rpm,throttle_pct,torque_nm", NULL},
        {"--speed-rpm", OPT_DOUBLE, &rpm, "N", "speed for the inverse (throttle for a torque)", &have_rpm},
        {"--torque-nm", OPT_DOUBLE, &tq, "T", "torque for the inverse", &have_tq},
    };
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, 3, &c);
    if (rc) return rc;
    if (have_rpm != have_tq) return cli_usage_error("engine map: --speed-rpm and --torque-nm go together (the inverse)");
    if (have_rpm && !(rpm > 0.0)) return cli_usage_error("--speed-rpm: must be positive (got %g)", rpm);
    pt_vehicle_doc *doc;
    pt_engine e;
    /* a full-load curve is enough: without the geometry there is no cycle model to compare */
    int geometry = 1;
    if ((rc = load_engine_curve(c.positional[0], &c, &doc, &e, &geometry))) return rc;
    pt_vehicle_doc_destroy(doc);
    double w[PT_MAX_CURVE], t[PT_MAX_CURVE], wc[21], tc[21];
    int n = 0;
    const char *src;
    if ((rc = full_load_curve(&e, w, t, &n, &src))) return rc;
    pt_table1d *fl = NULL;
    pt_table2d *map = NULL;
    pt_diag d;
    pt_diag_clear(&d);
    if (pt_table1d_create(n, w, t, PT_OOR_CLAMP, &fl, &d) != PT_OK) return report_plain(&d, CLI_BAD_INPUT);
    /* the cycle-model curve too, for comparison */
    double lo = w[0] > 0.0 ? w[0] : e.def.idle_speed_radps, hi = w[n - 1];
    for (int i = 0; i < 21; i++) wc[i] = lo + (hi - lo) * i / 20.0;
    if (geometry) pt_engine_full_load_from_cycle(&e, 21, wc, tc, NULL, NULL);
    if (mapf) {
        double *x, *y, *z;
        int m;
        if ((rc = read_map_csv(mapf, "speed_rpm", "throttle_pct", "torque_nm", 0, &m, &x, &y, &z, NULL))) {
            pt_table1d_destroy(fl);
            return rc;
        }
        for (int i = 0; i < m; i++) x[i] = pt_rpm_to_radps(x[i]);
        pt_status st = pt_grid_from_rows(m, x, y, z, PT_OOR_CLAMP, &map, &d);
        pt_free(x), pt_free(y), pt_free(z);
        if (st != PT_OK) {
            snprintf(d.file, sizeof d.file, "%s", mapf);
            pt_table1d_destroy(fl);
            return report_plain(&d, CLI_BAD_INPUT);
        }
    }
    pt_mt_params mt = pt_mt_from_def(&e.def);
    pt_curve_stats cs, ccs;
    pt_curve_stats_compute(n, w, t, &cs);
    if (geometry) pt_curve_stats_compute(21, wc, tc, &ccs);
    else ccs.peak_torque_nm = ccs.peak_power_w = NAN;
    double thr = NAN;
    int inverse_ok = 1;
    if (have_rpm) {
        double ww = pt_rpm_to_radps(rpm);
        pt_status st = map ? pt_map_throttle_for_torque(map, ww, tq, &thr)
                           : pt_mt_throttle_for_torque(&mt, pt_table1d_eval(fl, ww, NULL), 0.0, ww, tq, &thr);
        inverse_ok = st == PT_OK;
    }
    /* the family: 10 .. 100 % throttle on 41 speeds */
    enum { NF = 10, NS = 41 };
    static double fw[NS], frpm[NS], fam[NF][NS], flt[NS], pow_kw[NS];
    for (int i = 0; i < NS; i++) {
        double lo2 = map ? map->x[0] : w[0], hi2 = map ? map->x[map->nx - 1] : w[n - 1];
        fw[i] = lo2 + (hi2 - lo2) * i / (NS - 1);
        frpm[i] = pt_radps_to_rpm(fw[i]);
        flt[i] = pt_table1d_eval(fl, fw[i], NULL);
        pow_kw[i] = flt[i] * fw[i] / 1e3;
        for (int j = 0; j < NF; j++) {
            double th = 10.0 * (j + 1);
            fam[j][i] = map ? pt_table2d_eval(map, fw[i], th, NULL) : pt_mt_torque(&mt, flt[i], 0.0, fw[i], th);
        }
    }
    if (c.out_dir) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "speed_rpm,full_load_torque_nm,full_load_power_w");
        for (int j = 0; j < NF; j++) pt_strbuf_printf(&sb, ",torque_%dpct_nm", 10 * (j + 1));
        pt_strbuf_append(&sb, "\n");
        for (int i = 0; i < NS; i++) {
            pt_strbuf_printf(&sb, "%.6g,%.8g,%.8g", frpm[i], flt[i], 1e3 * pow_kw[i]);
            for (int j = 0; j < NF; j++) pt_strbuf_printf(&sb, ",%.8g", fam[j][i]);
            pt_strbuf_append(&sb, "\n");
        }
        rc = cli_write_output(c.out_dir, "torque_map.csv", &sb);
        pt_strbuf_free(&sb);
        if (!rc) {
            pt_plot_series s[NF + 2];
            static char lab[NF][16];
            for (int j = 0; j < NF; j++) {
                snprintf(lab[j], sizeof lab[j], "%d %%", 10 * (j + 1));
                s[j] = (pt_plot_series){frpm, fam[j], NS, lab[j], PT_PLOT_DASHED, 0};
            }
            s[NF] = (pt_plot_series){frpm, flt, NS, "full load", PT_PLOT_LINE, 0};
            s[NF + 1] = (pt_plot_series){frpm, pow_kw, NS, "full-load power", PT_PLOT_LINE, 1};
            rc = plot(c.out_dir, "torque_family", map ? "Part-throttle torque (map)" : "Part-throttle torque (MT formula)",
                      "engine speed [rpm]", "torque [N m]", "power [kW]", s, NF + 2);
        }
        if (!rc) {
            /* the same family as a speed x throttle contour map */
            static double ths[NF], zz[NS * NF];
            for (int j = 0; j < NF; j++) ths[j] = 10.0 * (j + 1);
            for (int i = 0; i < NS; i++)
                for (int j = 0; j < NF; j++) zz[i * NF + j] = fam[j][i];
            pt_table2d *ct = NULL;
            pt_diag dd;
            pt_diag_clear(&dd);
            if (pt_table2d_create(NS, frpm, NF, ths, zz, PT_OOR_CLAMP, &ct, &dd) == PT_OK) {
                pt_plot_spec spec;
                memset(&spec, 0, sizeof spec);
                spec.title = "Part-throttle torque map";
                spec.x_label = "engine speed [rpm]";
                spec.y_label = "throttle [%]";
                spec.contour = ct;
                spec.n_levels = 12;
                spec.contour_label = "torque [N m]";
                if (cli_write_plot(c.out_dir, "torque_map_contour", &spec) != CLI_OK) rc = CLI_RUN_FAILED;
            }
            pt_table2d_destroy(ct);
        }
        if (rc) {
            pt_table1d_destroy(fl);
            pt_table2d_destroy(map);
            return rc;
        }
    }
    pt_table1d_destroy(fl);
    pt_table2d_destroy(map);
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "full_load_source", src);
        cJSON_AddStringToObject(o, "part_throttle_model", mapf ? "map" : "mt");
        cli_json_number(o, "peak_torque_nm", cs.peak_torque_nm);
        cli_json_number(o, "peak_torque_speed_rpm", pt_radps_to_rpm(cs.peak_torque_speed_radps));
        cli_json_number(o, "peak_power_w", cs.peak_power_w);
        cli_json_number(o, "peak_power_speed_rpm", pt_radps_to_rpm(cs.peak_power_speed_radps));
        cli_json_number(o, "torque_flexibility", cs.torque_flexibility);
        cli_json_number(o, "speed_flexibility", cs.speed_flexibility);
        cli_json_number(o, "flexibility", cs.flexibility);
        cli_json_number(o, "cycle_model_peak_torque_nm", ccs.peak_torque_nm);
        cli_json_number(o, "cycle_model_peak_power_w", ccs.peak_power_w);
        if (geometry) cJSON_AddNullToObject(o, "cycle_model_null_reason");
        else cJSON_AddStringToObject(o, "cycle_model_null_reason", "the engine has no geometry (cylinders, bore_m, ...)");
        cli_json_number(o, "mt_a", mt.a);
        cli_json_number(o, "mt_b_per_pct", mt.b_per_pct);
        cli_json_number(o, "mt_c", mt.c);
        cli_json_number(o, "mt_d", mt.d);
        if (have_rpm) {
            cli_json_number(o, "throttle_pct", thr);
            cJSON_AddBoolToObject(o, "torque_reachable", inverse_ok);
        }
        cJSON_AddItemToObject(o, "speed_rpm", cli_json_array(frpm, NS));
        cJSON_AddItemToObject(o, "full_load_torque_nm", cli_json_array(flt, NS));
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("full-load curve from %s\n", cli_esc(src));
    printf("peak torque   %.1f N m at %.0f rpm\n", cs.peak_torque_nm, pt_radps_to_rpm(cs.peak_torque_speed_radps));
    printf("peak power    %.1f kW at %.0f rpm\n", cs.peak_power_w / 1e3, pt_radps_to_rpm(cs.peak_power_speed_radps));
    printf("flexibility   torque %.3f, speed %.3f, engine %.3f\n", cs.torque_flexibility, cs.speed_flexibility,
           cs.flexibility);
    if (geometry)
        printf("cycle model   peak torque %.1f N m, peak power %.1f kW\n", ccs.peak_torque_nm, ccs.peak_power_w / 1e3);
    else
        printf("cycle model   none (the engine has no geometry)\n");
    if (have_rpm)
        printf("throttle for %g N m at %g rpm: %.2f %%%s\n", tq, rpm, thr, inverse_ok ? "" : " (torque out of reach)");
    if (c.out_dir && cli_outputs_commit() == CLI_OK) printf("wrote         %s/torque_map.csv, torque_family and torque_map_contour (.svg/.png)\n", cli_esc(c.out_dir));
    return CLI_OK;
}

static int engine_fit_mt(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine fit-mt", "MAP.csv [--engine ENGINE.yaml] [--json] [--out DIR]",
        "Least-squares fit (NLopt BOBYQA) of the MT part-throttle constants A, B, C, D to a measured\n"
        "map, with the fit error.",
        "MAP.csv: speed_rpm, throttle_pct, torque_nm (long form). The full-load torque at each speed\n"
        "is the map's 100 % row at that speed, else the --engine full-load curve. Example map:\n"
        "data/components/engines/example_part_throttle_map.csv (synthetic, see its header).",
        1, 1};
    const char *engf = NULL;
    const cli_option opts[] = {
        {"--engine", OPT_STRING, &engf, "ENGINE.yaml", "engine whose full-load curve gives T_wot", NULL},
    };
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, 1, &c);
    if (rc) return rc;
    if (c.n_sets && !engf) return cli_usage_error("--set is not used by ptsim engine fit-mt without --engine (no file to change)");
    double *x, *y, *z;
    int m;
    if ((rc = read_map_csv(c.positional[0], "speed_rpm", "throttle_pct", "torque_nm", 0, &m, &x, &y, &z, NULL))) return rc;
    pt_table1d *fl = NULL;
    pt_vehicle_doc *doc = NULL;
    if (engf) {
        pt_diag d;
        pt_diag_clear(&d);
        pt_vehicle_load_opts lo = {c.sets, c.n_sets, 1};
        if (pt_io_vehicle_load(engf, &lo, &doc, &d) != PT_OK) {
            pt_free(x), pt_free(y), pt_free(z);
            return report_plain(&d, CLI_BAD_INPUT);
        }
        cli_note_doc_inputs(doc);
        const pt_curve *cu = &pt_vehicle_doc_def(doc)->engine.full_load_torque;
        pt_status fst = cu->n >= 2 ? pt_table1d_create(cu->n, cu->x, cu->y, PT_OOR_CLAMP, &fl, NULL) : PT_OK;
        pt_vehicle_doc_destroy(doc);
        if (fst == PT_ERR_NO_MEMORY) {
            pt_free(x), pt_free(y), pt_free(z);
            return cli_out_of_memory();
        }
    }
    double *tw = pt_malloc((size_t)(m + 1) * sizeof *tw), *wr = pt_malloc((size_t)(m + 1) * sizeof *wr);
    rc = tw && wr ? CLI_OK : cli_out_of_memory();
    for (int i = 0; rc == CLI_OK && i < m; i++) {
        wr[i] = pt_rpm_to_radps(x[i]);
        tw[i] = NAN;
        for (int j = 0; j < m; j++)
            if (fabs(x[j] - x[i]) < 1e-9 && fabs(y[j] - 100.0) < 1e-9) tw[i] = z[j];
        if (isnan(tw[i]) && fl) tw[i] = pt_table1d_eval(fl, wr[i], NULL);
        if (isnan(tw[i])) {
            fprintf(stderr, "%s: row %d: no full-load torque at %g rpm (got no 100 %% throttle row, expected one "
                            "per speed or --engine with a full-load curve)\n",
                    cli_esc(c.positional[0]), i + 1, x[i]);
            rc = CLI_BAD_INPUT;
        }
    }
    pt_mt_fit_result fr;
    pt_diag d;
    pt_diag_clear(&d);
    if (rc == CLI_OK && pt_mt_fit(m, wr, y, z, tw, NULL, NULL, &fr, &d) != PT_OK) {
        snprintf(d.file, sizeof d.file, "%s", c.positional[0]);
        rc = cli_fail(&d, d.status == PT_ERR_SOLVER ? CLI_RUN_FAILED : CLI_BAD_INPUT);
    }
    pt_table1d_destroy(fl);
    if (rc == CLI_OK && c.out_dir) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "speed_rpm,throttle_pct,torque_nm,fitted_torque_nm,error_nm\n");
        for (int i = 0; i < m; i++) {
            double f = pt_mt_torque(&fr.params, tw[i], 0.0, wr[i], y[i]);
            pt_strbuf_printf(&sb, "%.6g,%.6g,%.8g,%.8g,%.6g\n", x[i], y[i], z[i], f, f - z[i]);
        }
        rc = cli_write_output(c.out_dir, "mt_fit.csv", &sb);
        pt_strbuf_free(&sb);
        double *fz = pt_malloc((size_t)(m + 1) * sizeof *fz);
        if (!rc && !fz) rc = cli_out_of_memory();
        if (!rc) {
            for (int i = 0; i < m; i++) fz[i] = pt_mt_torque(&fr.params, tw[i], 0.0, wr[i], y[i]);
            pt_plot_series s[] = {{z, fz, m, "points", PT_PLOT_POINTS, 0}, {z, z, m, "perfect fit", PT_PLOT_LINE, 0}};
            rc = plot(c.out_dir, "mt_fit", "MT fit: fitted against measured torque", "measured torque [N m]",
                      "fitted torque [N m]", NULL, s, 2);
        }
        pt_free(fz);
    }
    pt_free(x), pt_free(y), pt_free(z), pt_free(tw), pt_free(wr);
    if (rc) return rc;
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "points", m);
        cli_json_number(o, "mt_a", fr.params.a);
        cli_json_number(o, "mt_b_per_pct", fr.params.b_per_pct);
        cli_json_number(o, "mt_c", fr.params.c);
        cli_json_number(o, "mt_d", fr.params.d);
        cli_json_number(o, "rms_error_nm", fr.rms_error_nm);
        cli_json_number(o, "max_error_nm", fr.max_error_nm);
        cli_json_number(o, "r_squared", fr.r_squared);
        if (isfinite(fr.r_squared)) cJSON_AddNullToObject(o, "r_squared_null_reason");
        else cJSON_AddStringToObject(o, "r_squared_null_reason", "the measured torques do not vary: R^2 is undefined");
        cli_json_number(o, "evaluations", fr.evaluations);
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("MT fit to %d points: A = %.5g, B = %.5g /%%, C = %.5g, D = %.5g\n", m, fr.params.a, fr.params.b_per_pct,
           fr.params.c, fr.params.d);
    if (isfinite(fr.r_squared))
        printf("rms error %.3f N m, max error %.3f N m, R^2 %.5f (%d evaluations)\n", fr.rms_error_nm,
               fr.max_error_nm, fr.r_squared, fr.evaluations);
    else
        printf("rms error %.3f N m, max error %.3f N m, R^2 undefined (the measured torques do not vary; %d "
               "evaluations)\n",
               fr.rms_error_nm, fr.max_error_nm, fr.evaluations);
    printf("vehicle-file keys: engine.mt_a: %.6g, mt_b_per_pct: %.6g, mt_c: %.6g, mt_d: %.6g\n", fr.params.a,
           fr.params.b_per_pct, fr.params.c, fr.params.d);
    return CLI_OK;
}

static int engine_table(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine table", "FILE.csv [--speed-rpm N --load X] [--json] [--out DIR]",
        "An engine-management look-up table (speed x load: spark advance, fuelling, lambda, ...):\n"
        "its axes and range, a value by bilinear interpolation, and a contour plot.",
        "FILE.csv is long form: the first column is the speed (speed_rpm), the second the load (any\n"
        "name: load_pct, torque_nm, bmep_pa ...), the third the value; a full grid. Outside the grid the\n"
        "value is clamped to the edge (out_of_range in --json says so).",
        1, 1};
    double rpm = 0.0, load = 0.0;
    int have_rpm = 0, have_load = 0;
    const cli_option opts[] = {
        {"--speed-rpm", OPT_DOUBLE, &rpm, "N", "speed of the query", &have_rpm},
        {"--load", OPT_DOUBLE, &load, "X", "load of the query (in the file's unit)", &have_load},
    };
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, opts, 2, CLI_NO_SET, &c);
    if (rc) return rc;
    if (have_rpm != have_load) return cli_usage_error("engine table: --speed-rpm and --load go together");
    double *x, *y, *z;
    int m;
    char names[3][64];
    if ((rc = read_map_csv(c.positional[0], NULL, NULL, NULL, 1, &m, &x, &y, &z, names))) return rc;
    pt_table2d *t = NULL;
    pt_diag d;
    pt_diag_clear(&d);
    pt_status st = pt_grid_from_rows(m, x, y, z, PT_OOR_CLAMP, &t, &d);
    pt_free(x), pt_free(y), pt_free(z);
    if (st != PT_OK) {
        snprintf(d.file, sizeof d.file, "%s", c.positional[0]);
        return report_plain(&d, CLI_BAD_INPUT);
    }
    double zmin, zmax, val = NAN;
    pt_table2d_range(t, &zmin, &zmax);
    pt_table_hint h;
    pt_table_hint_init(&h);
    if (have_rpm) val = pt_table2d_eval(t, rpm, load, &h);
    if (c.out_dir) {
        pt_plot_series s[16];
        static char lab[16][64];
        static double col[16][256];
        int ns = 0;
        for (int j = 0; j < t->ny && ns < 16; j += (t->ny + 15) / 16) {
            for (int i = 0; i < t->nx && i < 256; i++) col[ns][i] = t->z[i * t->ny + j];
            snprintf(lab[ns], sizeof lab[ns], "%s = %g", names[1], t->y[j]);
            s[ns] = (pt_plot_series){t->x, col[ns], t->nx < 256 ? t->nx : 256, lab[ns], PT_PLOT_LINE, 0};
            ns++;
        }
        char title[200];
        snprintf(title, sizeof title, "%s", names[2]);
        rc = plot(c.out_dir, "table_lines", title, names[0], names[2], NULL, s, ns);
        if (!rc) {
            pt_plot_spec spec;
            memset(&spec, 0, sizeof spec);
            spec.title = title;
            spec.x_label = names[0];
            spec.y_label = names[1];
            spec.contour = t;
            spec.n_levels = 12;
            spec.contour_label = names[2];
            if (cli_write_plot(c.out_dir, "table_contour", &spec) != CLI_OK) rc = CLI_RUN_FAILED;
        }
        if (rc) {
            pt_table2d_destroy(t);
            return rc;
        }
    }
    int nx = t->nx, ny = t->ny;
    double x0 = t->x[0], x1 = t->x[nx - 1], y0 = t->y[0], y1 = t->y[ny - 1];
    pt_table2d_destroy(t);
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "x_name", names[0]);
        cJSON_AddStringToObject(o, "y_name", names[1]);
        cJSON_AddStringToObject(o, "value_name", names[2]);
        cli_json_number(o, "nx", nx);
        cli_json_number(o, "ny", ny);
        cli_json_number(o, "x_min", x0);
        cli_json_number(o, "x_max", x1);
        cli_json_number(o, "y_min", y0);
        cli_json_number(o, "y_max", y1);
        cli_json_number(o, "min_value", zmin);
        cli_json_number(o, "max_value", zmax);
        if (have_rpm) {
            cli_json_number(o, "value", val);
            cJSON_AddBoolToObject(o, "out_of_range", h.out_of_range_count > 0);
        }
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("table %s: %s over %s (%d points, %g to %g) x %s (%d points, %g to %g)\n", cli_esc(c.positional[0]),
           cli_esc(names[2]), cli_esc(names[0]), nx, x0, x1, cli_esc(names[1]), ny, y0, y1);
    printf("values %g to %g\n", zmin, zmax);
    if (have_rpm)
        printf("%s at %s = %g, %s = %g: %g%s\n", cli_esc(names[2]), cli_esc(names[0]), rpm, cli_esc(names[1]), load, val,
               h.out_of_range_count ? " (outside the grid: clamped)" : "");
    return CLI_OK;
}

/* ---- net power ------------------------------------------------------------------------------ */

static int engine_net(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine net", "ENGINE.yaml [--fmep FILE.csv] [--json] [--out DIR]",
        "Gross and net output: friction mean effective pressure (speed model or table), indicated\n"
        "torque, mechanical efficiency, accessory loads and the gross and net torque and power curves.",
        "The full-load curve is the gross (bare-engine brake) torque. fmep = a + b w + c w^2 with\n"
        "engine.fmep_a_pa, fmep_b_pa_per_radps, fmep_c_pa_per_radps2 (Barnes-Moss defaults), or a CSV\n"
        "speed_rpm,fmep_pa. Accessories: engine.accessory_power_w + engine.accessory_torque_nm x w.",
        1, 1};
    const char *fmepf = NULL;
    const cli_option opts[] = {{"--fmep", OPT_STRING, &fmepf, "FILE.csv", "friction table speed_rpm,fmep_pa", NULL}};
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, 1, &c);
    if (rc) return rc;
    pt_vehicle_doc *doc;
    pt_engine e;
    if ((rc = load_engine(c.positional[0], &c, &doc, &e))) return rc;
    pt_vehicle_doc_destroy(doc);
    pt_table1d *ft = NULL;
    pt_diag d;
    pt_diag_clear(&d);
    if (fmepf) {
        pt_csv *csv;
        if (pt_csv_load(fmepf, &csv, &d) != PT_OK) return report_plain(&d, CLI_BAD_INPUT);
        int cx = pt_csv_column(csv, "speed_rpm"), cy = pt_csv_column(csv, "fmep_pa");
        if (cx < 0 || cy < 0 || csv->nrows < 2) {
            fprintf(stderr, "%s:1:1: header: a friction table needs columns speed_rpm and fmep_pa and 2 rows or more\n",
                    cli_esc(fmepf));
            pt_csv_destroy(csv);
            return CLI_BAD_INPUT;
        }
        double xs[256], ys[256];
        int m = csv->nrows < 256 ? csv->nrows : 256;
        for (int i = 0; i < m; i++) xs[i] = pt_rpm_to_radps(pt_csv_at(csv, i, cx)), ys[i] = pt_csv_at(csv, i, cy);
        /* a negative friction would make the mechanical efficiency exceed 1 */
        for (int i = 0; i < m; i++) {
            if (ys[i] < 0.0) {
                fprintf(stderr, "%s:%d:%d: fmep_pa: friction must not be negative, a mechanical efficiency above 1 "
                                "(got %.10g, expected >= 0)\n",
                        cli_esc(fmepf), csv->row_line[i], pt_csv_cell_column(csv, i, cy), ys[i]);
                pt_csv_destroy(csv);
                return CLI_BAD_INPUT;
            }
        }
        pt_status st = pt_table1d_create(m, xs, ys, PT_OOR_CLAMP, &ft, &d);
        pt_csv_destroy(csv);
        if (st != PT_OK) {
            snprintf(d.file, sizeof d.file, "%s", fmepf);
            return report_plain(&d, CLI_BAD_INPUT);
        }
    }
    double w[PT_MAX_CURVE], t[PT_MAX_CURVE];
    int n;
    const char *src;
    if ((rc = full_load_curve(&e, w, t, &n, &src))) {
        pt_table1d_destroy(ft);
        return rc;
    }
    static double rpm[PT_MAX_CURVE], gt[PT_MAX_CURVE], nt[PT_MAX_CURVE], it[PT_MAX_CURVE], gp[PT_MAX_CURVE],
        np[PT_MAX_CURVE], eta[PT_MAX_CURVE], fm[PT_MAX_CURVE], acc[PT_MAX_CURVE];
    for (int i = 0; i < n; i++) {
        double f = ft ? pt_table1d_eval(ft, w[i], NULL) : pt_engine_fmep_pa(&e.def, w[i]);
        pt_net_point np1;
        pt_engine_net_point(&e, w[i], t[i], f, &np1);
        rpm[i] = pt_radps_to_rpm(w[i]), gt[i] = t[i], nt[i] = np1.net_torque_nm, it[i] = np1.indicated_torque_nm;
        gp[i] = np1.gross_power_w / 1e3, np[i] = np1.net_power_w / 1e3, eta[i] = np1.mechanical_efficiency, fm[i] = f;
        acc[i] = np1.accessory_power_w;
    }
    pt_table1d_destroy(ft);
    pt_curve_stats g, ne;
    pt_curve_stats_compute(n, w, gt, &g);
    pt_curve_stats_compute(n, w, nt, &ne);
    int ip = 0;
    for (int i = 0; i < n; i++)
        if (gp[i] > gp[ip]) ip = i;
    if (c.out_dir) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "speed_rpm,indicated_torque_nm,gross_torque_nm,net_torque_nm,gross_power_w,net_power_w,"
                              "fmep_pa,mechanical_efficiency,accessory_power_w\n");
        for (int i = 0; i < n; i++)
            pt_strbuf_printf(&sb, "%.6g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.6g,%.6g\n", rpm[i], it[i], gt[i], nt[i],
                             1e3 * gp[i], 1e3 * np[i], fm[i], eta[i], acc[i]);
        rc = cli_write_output(c.out_dir, "net_power.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc) return rc;
        pt_plot_series s[] = {{rpm, it, n, "indicated torque", PT_PLOT_DASHED, 0}, {rpm, gt, n, "gross torque", PT_PLOT_LINE, 0},
                              {rpm, nt, n, "net torque", PT_PLOT_LINE, 0},        {rpm, gp, n, "gross power", PT_PLOT_LINE, 1},
                              {rpm, np, n, "net power", PT_PLOT_DASHED, 1}};
        if ((rc = plot(c.out_dir, "net_power", "Gross and net output", "engine speed [rpm]", "torque [N m]", "power [kW]", s, 5)))
            return rc;
    }
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "full_load_source", src);
        cJSON_AddStringToObject(o, "friction_model", fmepf ? fmepf : "fmep = a + b w + c w^2");
        cli_json_number(o, "peak_gross_power_w", g.peak_power_w);
        cli_json_number(o, "peak_gross_power_speed_rpm", pt_radps_to_rpm(g.peak_power_speed_radps));
        cli_json_number(o, "peak_net_power_w", ne.peak_power_w);
        cli_json_number(o, "peak_net_power_speed_rpm", pt_radps_to_rpm(ne.peak_power_speed_radps));
        cli_json_number(o, "peak_gross_torque_nm", g.peak_torque_nm);
        cli_json_number(o, "peak_net_torque_nm", ne.peak_torque_nm);
        cli_json_number(o, "mechanical_efficiency_at_peak_power", eta[ip]);
        cli_json_number(o, "fmep_at_peak_power_pa", fm[ip]);
        cli_json_number(o, "accessory_power_at_peak_power_w", acc[ip]);
        cJSON_AddItemToObject(o, "speed_rpm", cli_json_array(rpm, n));
        cJSON_AddItemToObject(o, "indicated_torque_nm", cli_json_array(it, n));
        cJSON_AddItemToObject(o, "gross_torque_nm", cli_json_array(gt, n));
        cJSON_AddItemToObject(o, "net_torque_nm", cli_json_array(nt, n));
        cJSON_AddItemToObject(o, "mechanical_efficiency", cli_json_array(eta, n));
        cJSON_AddItemToObject(o, "fmep_pa", cli_json_array(fm, n));
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("gross curve from %s; friction from %s\n", cli_esc(src), fmepf ? cli_esc(fmepf) : "the fmep model");
    printf("%8s %10s %10s %10s %10s %10s %8s\n", "rpm", "T_ind", "T_gross", "T_net", "P_gross_kW", "P_net_kW", "eta_m");
    for (int i = 0; i < n; i++)
        printf("%8.0f %10.1f %10.1f %10.1f %10.2f %10.2f %8.3f\n", rpm[i], it[i], gt[i], nt[i], gp[i], np[i], eta[i]);
    printf("peak power gross %.2f kW, net %.2f kW\n", g.peak_power_w / 1e3, ne.peak_power_w / 1e3);
    return CLI_OK;
}

/* ---- ambient correction --------------------------------------------------------------------- */

static int engine_correct(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine correct",
        "--standard S (--pressure-kpa P | --altitude-m H) --temperature-c T [--humidity-pct H] [--engine ENGINE.yaml] "
        "[--reverse]\n       [--reference-temperature-c T --reference-pressure-kpa P] [--json] [--out DIR]",
        "Ambient correction factor of engine power and torque (corrected = CF x observed): SAE J1349\n"
        "(current and JUN90), DIN 70020, ISO 1585 / 80/1269/EEC, spark and compression ignition, with\n"
        "the dry-air pressure from the humidity, or a plain air-density correction to reference\n"
        "conditions of your choice. With --engine, the corrected full-load curve.",
        "Standards: sae-j1349, sae-j1349-1990, din70020, iso1585 (= eec80-1269), density. density is\n"
        "CF = (p_ref / p_d) (T / T_ref), the dry-air density ratio, with the reference from\n"
        "--reference-temperature-c and --reference-pressure-kpa (both required; e.g. 15.556 C and\n"
        "101.32 kPa for the older 60 F and 29.92 inHg). --engine's full-load\n"
        "curve is taken as observed at the given conditions and corrected to the standard's reference;\n"
        "with --reverse it is taken as the reference curve and the expected curve at the given\n"
        "conditions (e.g. an altitude) is printed, T / CF. Ignition comes from the engine, else\n"
        "--ignition. Diesel: --turbocharged and --engine-factor (f_m, default 1.2).",
        0, 0};
    const char *stdn = NULL, *engf = NULL, *ign = NULL;
    double pk = 0.0, alt = 0.0, tc = 0.0, rh = 0.0, fmv = 0.0, ref_tc = 0.0, ref_pk = 0.0;
    int have_p = 0, have_alt = 0, have_t = 0, reverse = 0, turbo = 0, have_ref_t = 0, have_ref_p = 0;
    const cli_option opts[] = {
        {"--standard", OPT_STRING, &stdn, "S", "sae-j1349, sae-j1349-1990, din70020 or iso1585", NULL},
        {"--pressure-kpa", OPT_DOUBLE, &pk, "P", "barometric pressure", &have_p},
        {"--altitude-m", OPT_DOUBLE, &alt, "H", "altitude (ISA pressure) instead of --pressure-kpa", &have_alt},
        {"--temperature-c", OPT_DOUBLE, &tc, "T", "intake air temperature (required)", &have_t},
        {"--humidity-pct", OPT_DOUBLE, &rh, "H", "relative humidity (0)", NULL},
        {"--engine", OPT_STRING, &engf, "ENGINE.yaml", "correct this engine's full-load curve", NULL},
        {"--reverse", OPT_FLAG, &reverse, NULL, "expected curve at the given conditions from a reference curve", NULL},
        {"--ignition", OPT_STRING, &ign, "KIND", "spark or compression (default: the engine's, else spark)", NULL},
        {"--turbocharged", OPT_FLAG, &turbo, NULL, "compression ignition: turbocharged atmospheric factor", NULL},
        {"--engine-factor", OPT_DOUBLE, &fmv, "FM", "compression ignition: engine factor f_m (1.2)", NULL},
        {"--reference-temperature-c", OPT_DOUBLE, &ref_tc, "T", "density: reference air temperature", &have_ref_t},
        {"--reference-pressure-kpa", OPT_DOUBLE, &ref_pk, "P", "density: reference dry-air pressure", &have_ref_p},
    };
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, (int)(sizeof opts / sizeof opts[0]), &c);
    if (rc) return rc;
    if (!stdn)
        return cli_usage_error("engine correct: --standard is required (sae-j1349, sae-j1349-1990, din70020, iso1585, "
                               "density)");
    pt_correction_standard sd;
    if (strcmp(stdn, "sae-j1349") == 0)
        sd = PT_CORR_SAE_J1349;
    else if (strcmp(stdn, "sae-j1349-1990") == 0)
        sd = PT_CORR_SAE_J1349_1990;
    else if (strcmp(stdn, "din70020") == 0)
        sd = PT_CORR_DIN_70020;
    else if (strcmp(stdn, "iso1585") == 0 || strcmp(stdn, "eec80-1269") == 0)
        sd = PT_CORR_ISO_1585;
    else if (strcmp(stdn, "density") == 0)
        sd = PT_CORR_DENSITY;
    else
        return cli_usage_error("--standard: unknown standard (got '%s', expected sae-j1349, sae-j1349-1990, din70020, "
                               "iso1585 or density)", stdn);
    if (sd == PT_CORR_DENSITY && !(have_ref_t && have_ref_p))
        return cli_usage_error("engine correct: --standard density needs --reference-temperature-c and "
                               "--reference-pressure-kpa");
    if (sd != PT_CORR_DENSITY && (have_ref_t || have_ref_p))
        return cli_usage_error("%s is not used by ptsim engine correct --standard %s (only by --standard density)",
                               have_ref_t ? "--reference-temperature-c" : "--reference-pressure-kpa", stdn);
    if (c.out_dir && !engf) return cli_usage_error("--out is not used by ptsim engine correct without --engine (no curve to write)");
    if (c.n_sets && !engf) return cli_usage_error("--set is not used by ptsim engine correct without --engine (no file to change)");
    if (have_p == have_alt) return cli_usage_error("engine correct: give one of --pressure-kpa or --altitude-m");
    if (!have_t) return cli_usage_error("engine correct: --temperature-c is required");
    if (have_alt && !(alt > -500.0 && alt < 11000.0))
        return cli_usage_error("--altitude-m: outside the ISA troposphere (got %g, expected -500 to 11000)", alt);
    if (fmv < 0.0) return cli_usage_error("--engine-factor: must be positive (got %g)", fmv);
    pt_correction_opts co = {PT_IGNITION_SPARK, turbo, fmv, pt_kpa_to_pa(ref_pk), pt_celsius_to_kelvin(ref_tc)};
    pt_vehicle_doc *doc = NULL;
    pt_engine_def ed = pt_engine_def_default();
    if (engf) {
        pt_diag d;
        pt_diag_clear(&d);
        pt_vehicle_load_opts lo = {c.sets, c.n_sets, 1};
        if (pt_io_vehicle_load(engf, &lo, &doc, &d) != PT_OK) return report_plain(&d, CLI_BAD_INPUT);
        cli_note_doc_inputs(doc);
        ed = pt_vehicle_doc_def(doc)->engine;
        pt_vehicle_doc_destroy(doc);
        co.ignition = ed.ignition;
        if (ed.full_load_torque.n < 2) {
            fprintf(stderr, "%s: engine.full_load_torque: the engine has no full-load curve to correct\n", cli_esc(engf));
            return CLI_BAD_INPUT;
        }
    }
    if (ign) {
        if (strcmp(ign, "spark") == 0)
            co.ignition = PT_IGNITION_SPARK;
        else if (strcmp(ign, "compression") == 0)
            co.ignition = PT_IGNITION_COMPRESSION;
        else
            return cli_usage_error("--ignition: unknown (got '%s', expected spark or compression)", ign);
    }
    pt_ambient am = {have_p ? pt_kpa_to_pa(pk) : pt_isa_pressure_pa(alt), pt_celsius_to_kelvin(tc), rh / 100.0};
    double cf, pd;
    pt_diag d;
    pt_diag_clear(&d);
    if (pt_correction_factor(sd, &co, &am, &cf, &pd, &d) != PT_OK) return report_plain(&d, CLI_BAD_INPUT);
    int n = ed.full_load_torque.n;
    static double rpm[PT_MAX_CURVE], obs[PT_MAX_CURVE], cor[PT_MAX_CURVE], po[PT_MAX_CURVE], pc[PT_MAX_CURVE];
    double peak_o = 0.0, peak_c = 0.0;
    for (int i = 0; i < n; i++) {
        rpm[i] = pt_radps_to_rpm(ed.full_load_torque.x[i]);
        obs[i] = ed.full_load_torque.y[i];
        cor[i] = reverse ? obs[i] / cf : obs[i] * cf;
        po[i] = obs[i] * ed.full_load_torque.x[i] / 1e3;
        pc[i] = cor[i] * ed.full_load_torque.x[i] / 1e3;
        peak_o = fmax(peak_o, po[i]);
        peak_c = fmax(peak_c, pc[i]);
    }
    if (c.out_dir && n) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_printf(&sb, "speed_rpm,%s_torque_nm,%s_torque_nm\n", reverse ? "reference" : "observed",
                         reverse ? "expected" : "corrected");
        for (int i = 0; i < n; i++) pt_strbuf_printf(&sb, "%.6g,%.8g,%.8g\n", rpm[i], obs[i], cor[i]);
        rc = cli_write_output(c.out_dir, "corrected_curve.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc) return rc;
        pt_plot_series s[] = {{rpm, obs, n, reverse ? "reference torque" : "observed torque", PT_PLOT_DASHED, 0},
                              {rpm, cor, n, reverse ? "expected torque" : "corrected torque", PT_PLOT_LINE, 0},
                              {rpm, po, n, reverse ? "reference power" : "observed power", PT_PLOT_DASHED, 1},
                              {rpm, pc, n, reverse ? "expected power" : "corrected power", PT_PLOT_LINE, 1}};
        char title[128];
        snprintf(title, sizeof title, "%s correction, CF = %.4f", stdn, cf);
        if ((rc = plot(c.out_dir, "corrected_curve", title, "engine speed [rpm]", "torque [N m]", "power [kW]", s, 4)))
            return rc;
    }
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "standard", stdn);
        cJSON_AddStringToObject(o, "ignition", co.ignition == PT_IGNITION_COMPRESSION ? "compression" : "spark");
        cli_json_number(o, "correction_factor", cf);
        cli_json_number(o, "pressure_kpa", am.pressure_pa / 1e3);
        cli_json_number(o, "dry_pressure_kpa", pd / 1e3);
        cli_json_number(o, "vapour_pressure_kpa", (am.pressure_pa - pd) / 1e3);
        cli_json_number(o, "temperature_k", am.temperature_k);
        if (sd == PT_CORR_DENSITY) {
            cli_json_number(o, "reference_temperature_c", ref_tc);
            cli_json_number(o, "reference_pressure_kpa", ref_pk);
        }
        if (n) {
            cJSON_AddBoolToObject(o, "reverse", reverse);
            cJSON_AddItemToObject(o, "speed_rpm", cli_json_array(rpm, n));
            cJSON_AddItemToObject(o, reverse ? "reference_torque_nm" : "observed_torque_nm", cli_json_array(obs, n));
            cJSON_AddItemToObject(o, reverse ? "expected_torque_nm" : "corrected_torque_nm", cli_json_array(cor, n));
            cli_json_number(o, reverse ? "reference_peak_power_w" : "observed_peak_power_w", 1e3 * peak_o);
            cli_json_number(o, reverse ? "expected_peak_power_w" : "corrected_peak_power_w", 1e3 * peak_c);
        }
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    if (sd == PT_CORR_DENSITY)
        printf("density (to %.6g kPa dry air, %.6g C): correction factor %.5f\n", ref_pk, ref_tc, cf);
    else
        printf("%s (%s ignition): correction factor %.5f\n", stdn,
               co.ignition == PT_IGNITION_COMPRESSION ? "compression" : "spark", cf);
    printf("barometric %.3f kPa, dry air %.3f kPa, intake %.2f K\n", am.pressure_pa / 1e3, pd / 1e3, am.temperature_k);
    if (n)
        printf("peak power %s %.2f kW -> %s %.2f kW\n", reverse ? "reference" : "observed", peak_o,
               reverse ? "expected" : "corrected", peak_c);
    return CLI_OK;
}

/* ---- mean effective pressure ---------------------------------------------------------------- */

static int engine_mep(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine mep", "--torque-nm T --displacement-l V [--strokes 4] [--json]\n"
                      "       ptsim engine mep --bmep-pa P --displacement-l V [--strokes 4] [--json]",
        "Brake mean effective pressure of a torque, or the torque of a mean effective pressure:\n"
        "T = mep V_d / (2 pi n_R), n_R = strokes / 2 crank revolutions per cycle.",
        "The law is the one the engine chapter's friction and net-power analysis uses; no engine file\n"
        "is needed.",
        0, 0};
    double tq = 0.0, mep = 0.0, vl = 0.0;
    int strokes = 4, have_t = 0, have_m = 0, have_v = 0;
    const cli_option opts[] = {
        {"--torque-nm", OPT_DOUBLE, &tq, "T", "brake torque (gives bmep_pa)", &have_t},
        {"--bmep-pa", OPT_DOUBLE, &mep, "P", "brake mean effective pressure (gives torque_nm, the inverse)", &have_m},
        {"--displacement-l", OPT_DOUBLE, &vl, "V", "displacement of all cylinders, litres (required)", &have_v},
        {"--strokes", OPT_INT, &strokes, "N", "strokes per cycle, 2 or 4 (4)", NULL},
    };
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, opts, 4, CLI_NO_OUT | CLI_NO_SET, &c);
    if (rc) return rc;
    if (have_t == have_m) return cli_usage_error("engine mep: give one of --torque-nm or --bmep-pa");
    if (!have_v) return cli_usage_error("engine mep: --displacement-l is required");
    if (!(vl > 0.0 && vl <= 1000.0)) return cli_usage_error("--displacement-l: out of range (got %g, expected > 0 to 1000)", vl);
    if (strokes != 2 && strokes != 4) return cli_usage_error("--strokes: must be 2 or 4 (got %d)", strokes);
    /* the engine as far as the law needs it: displacement and strokes */
    pt_engine e;
    memset(&e, 0, sizeof e);
    e.displacement_m3 = vl * 1e-3;
    e.strokes = strokes;
    if (have_t) mep = pt_engine_torque_to_mep(&e, tq);
    else tq = pt_engine_mep_to_torque(&e, mep);
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "torque_nm", tq);
        cli_json_number(o, "bmep_pa", mep);
        cli_json_number(o, "displacement_l", vl);
        cJSON_AddNumberToObject(o, "strokes", strokes);
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("torque %.6g N m <-> bmep %.6g Pa (%.4g bar), %g L, %d-stroke\n", tq, mep, mep / 1e5, vl, strokes);
    return CLI_OK;
}

/* ---- efficient fuel consumption curve -------------------------------------------------------- */

static int engine_efcc(int argc, char **argv)
{
    static const cli_command_info info = {
        "engine efcc", "VEHICLE.yaml [--points N] [--fuel-model map|willans] [--json] [--out DIR]",
        "The efficient fuel consumption curve: for powers from 0 to the engine's peak, the speed and\n"
        "torque of least fuel rate on the curve T = P / w under full load, w from idle to max speed,\n"
        "with the BSFC there. It is the curve the efcc shift strategy of 'ptsim run' follows.",
        "The fuel rate is the engine's fuel map (or the Willans line with --fuel-model willans); each\n"
        "point is searched over speed and refined by golden section. bsfc_g_per_kwh is null at zero\n"
        "power (no brake work). --out writes efcc.csv and the plot efcc (.svg, .png) with the\n"
        "full-load curve.",
        1, 1};
    int npts = 21;
    const char *fm = NULL;
    const cli_option opts[] = {
        {"--points", OPT_INT, &npts, "N", "powers on the curve, 2 to 64 (21)", NULL},
        {"--fuel-model", OPT_STRING, &fm, "map|willans", "fuel model (default map)", NULL},
    };
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, 2, &c);
    if (rc) return rc;
    if (npts < 2 || npts > PT_EFCC_MAX) return cli_usage_error("--points: out of range (got %d, expected 2 to %d)", npts, PT_EFCC_MAX);
    pt_run_opts ro = pt_run_opts_default();
    if (fm && strcmp(fm, "willans") == 0) ro.fuel_model = PT_FUEL_MODEL_WILLANS;
    else if (fm && strcmp(fm, "map") != 0)
        return cli_usage_error("--fuel-model: unknown model (got '%s', expected map or willans)", fm);
    pt_vehicle_doc *doc;
    pt_model *m;
    if ((rc = cli_load_model(c.positional[0], &c, &doc, &m))) return rc;
    static pt_efcc ef;
    pt_diag d;
    pt_diag_clear(&d);
    if (pt_efcc_compute(m, &ro, npts, &ef, &d) != PT_OK) {
        pt_vehicle_doc_locate(doc, &d);
        if (!d.file[0]) snprintf(d.file, sizeof d.file, "%s", c.positional[0]);
        rc = cli_fail(&d, CLI_BAD_INPUT);
        pt_model_destroy(m);
        pt_vehicle_doc_destroy(doc);
        return rc;
    }
    static double rpm[PT_EFCC_MAX], bsfc[PT_EFCC_MAX], fl_rpm[41], fl_nm[41];
    for (int k = 0; k < ef.n; k++) {
        rpm[k] = pt_radps_to_rpm(ef.speed_radps[k]);
        bsfc[k] = ef.power_w[k] > 0.0 ? pt_kgpj_to_gpkwh(ef.fuel_rate_kgps[k] / ef.power_w[k]) : (double)NAN;
    }
    const pt_engine_def *ed = &pt_model_def(m)->engine;
    double w_lo = ed->idle_speed_radps, w_hi = ed->max_speed_radps;
    for (int i = 0; i < 41; i++) {
        double w = w_lo + (w_hi - w_lo) * i / 40.0;
        fl_rpm[i] = pt_radps_to_rpm(w);
        fl_nm[i] = pt_engine_full_load_nm(m, w);
    }
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    if (c.out_dir) {
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "speed_rpm,torque_nm,power_w,fuel_rate_g_per_s,bsfc_g_per_kwh\n");
        for (int k = 0; k < ef.n; k++) {
            pt_strbuf_printf(&sb, "%.10g,%.10g,%.10g,%.10g,", rpm[k], ef.torque_nm[k], ef.power_w[k],
                             1e3 * ef.fuel_rate_kgps[k]);
            if (isfinite(bsfc[k])) pt_strbuf_printf(&sb, "%.10g", bsfc[k]);
            pt_strbuf_append(&sb, "\n");
        }
        rc = cli_write_output(c.out_dir, "efcc.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc) return rc;
        pt_plot_series s[] = {{rpm, ef.torque_nm, ef.n, "efficient fuel consumption curve", PT_PLOT_LINE, 0},
                              {fl_rpm, fl_nm, 41, "full load", PT_PLOT_DASHED, 0}};
        if ((rc = plot(c.out_dir, "efcc", "Efficient fuel consumption curve", "engine speed [rpm]", "torque [N m]", NULL, s, 2)))
            return rc;
    }
    if (c.json || c.out_dir) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "fuel_model", ro.fuel_model == PT_FUEL_MODEL_WILLANS ? "willans" : "map");
        cJSON_AddItemToObject(o, "speed_rpm", cli_json_array(rpm, ef.n));
        cJSON_AddItemToObject(o, "torque_nm", cli_json_array(ef.torque_nm, ef.n));
        cJSON_AddItemToObject(o, "power_w", cli_json_array(ef.power_w, ef.n));
        cJSON_AddItemToObject(o, "bsfc_g_per_kwh", cli_json_array(bsfc, ef.n));
        cJSON_AddStringToObject(o, "bsfc_null_reason", "no brake work at zero power");
        int jrc = cli_emit_json(o, &c);
        if (c.json || jrc != CLI_OK) return jrc;
    }
    printf("efficient fuel consumption curve (%s fuel model):\n%10s %10s %10s %14s\n",
           ro.fuel_model == PT_FUEL_MODEL_WILLANS ? "Willans" : "map", "power_kw", "speed_rpm", "torque_nm",
           "bsfc_g_per_kwh");
    for (int k = 0; k < ef.n; k++) {
        printf("%10.2f %10.0f %10.2f ", ef.power_w[k] / 1e3, rpm[k], ef.torque_nm[k]);
        if (isfinite(bsfc[k])) printf("%14.1f\n", bsfc[k]);
        else printf("%14s\n", "-");
    }
    if (c.out_dir && cli_outputs_commit() == CLI_OK) printf("wrote %s/efcc.csv, efcc (.svg, .png)\n", c.out_dir);
    return CLI_OK;
}

/* ---- dispatch ------------------------------------------------------------------------------- */

int cmd_engine(int argc, char **argv)
{
    static const struct {
        const char *name;
        int (*fn)(int, char **);
    } subs[] = {{"cycle", engine_cycle},   {"kinematics", engine_kinematics}, {"torque", engine_torque},
                {"flywheel", engine_flywheel}, {"multi", engine_multi},       {"map", engine_map},
                {"fit-mt", engine_fit_mt}, {"table", engine_table},           {"net", engine_net},
                {"correct", engine_correct}, {"mep", engine_mep},         {"efcc", engine_efcc}};
    const int n = (int)(sizeof subs / sizeof subs[0]);
    if (argc < 1 || strcmp(argv[0], "--help") == 0 || strcmp(argv[0], "-h") == 0) {
        FILE *f = argc < 1 ? stderr : stdout;
        fprintf(f, "usage: ptsim engine SUBCOMMAND ... [--json] [--out DIR]\n\n"
                   "The engine chapter: air-standard cycles, slider-crank kinematics, single-cylinder torque,\n"
                   "flywheel, multi-cylinder balance, torque maps and the MT formula, look-up tables, net\n"
                   "power, ambient corrections, mean effective pressure and the efficient fuel consumption\n"
                   "curve.\n\nsubcommands:");
        for (int i = 0; i < n; i++) fprintf(f, " %s", subs[i].name);
        fprintf(f, "\n'ptsim engine SUBCOMMAND --help' describes each.\n");
        return argc < 1 ? CLI_BAD_INPUT : CLI_OK;
    }
    for (int i = 0; i < n; i++)
        if (strcmp(argv[0], subs[i].name) == 0) return subs[i].fn(argc - 1, argv + 1);
    return cli_usage_error("engine: unknown subcommand '%s' (cycle, kinematics, torque, flywheel, multi, map, fit-mt, "
                           "table, net, correct, mep, efcc)", argv[0]);
}
