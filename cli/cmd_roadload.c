/* cmd_roadload.c - `ptsim roadload VEHICLE.yaml [--speed-kmh V]`: resistive forces and power
 * against speed, and the traction diagram (tractive force in each gear with the resistance
 * curves at several grades). */
#include "cli.h"
#include "commands.h"
#include "traction_diagram.h"
#include "pt/pt_perf.h"
#include "pt/pt_plot.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RL_N 81
#define TD_N 120
#define TD_GRADES 5

static const double td_grades_pct[TD_GRADES] = {0.0, 5.0, 10.0, 20.0, 30.0};

/* Traction diagram (traction_diagram.h): tractive force of each gear (or the continuous drive)
 * against speed with the road load at several grades. Shared with `ptsim perf` through a copy of
 * this small function would duplicate it; perf calls it through roadload_traction_diagram below,
 * and `ptsim gears design` through roadload_traction_diagram_with (its own grades, the ideal
 * constant-power hyperbola, room for the legend above the curves). */
int roadload_traction_diagram(const pt_model *m, const pt_perf_sim *sim, const char *dir, const char *name)
{
    /* the ideal hyperbola from the peak power of the engine (else the motor) through the
     * driveline efficiency of first gear */
    pt_engine_summary es;
    pt_model_engine_summary(m, &es);
    double p_max = pt_model_has_engine(m) ? es.peak_power_w : pt_model_def(m)->motor.max_power_w;
    const roadload_traction_opts o = {td_grades_pct, TD_GRADES,
                                      p_max > 0.0 ? p_max * pt_model_driveline_efficiency(m, 0, 1) : 0.0, 0,
                                      "Traction diagram: tractive force per gear and road load at grades"};
    return roadload_traction_diagram_with(m, sim, dir, name, &o);
}

int roadload_traction_diagram_with(const pt_model *m, const pt_perf_sim *sim, const char *dir, const char *name,
                                   const roadload_traction_opts *o)
{
    int ng = pt_perf_gear_count(sim);
    int ncurves = ng > 0 ? ng : 1;
    pt_perf_static stat;
    pt_perf_static_analysis(sim, &stat, NULL);
    double v_top = stat.v_max_mps * 1.15;
    if (!(v_top > 5.0)) v_top = 60.0;
    int ideal = o->ideal_power_w > 0.0;
    int nser = ncurves + o->n_grades + ideal;
    /* one more series for the plot only: the adhesion limit (not in the CSV) */
    double *buf = pt_malloc((size_t)(nser + 2) * TD_N * sizeof *buf);
    pt_plot_series *ps = pt_calloc((size_t)nser + 1, sizeof *ps);
    char (*labels)[32] = pt_calloc((size_t)nser + 1, sizeof *labels);
    int *colours = pt_calloc((size_t)nser + 1, sizeof *colours);
    if (!buf || !ps || !labels || !colours) {
        pt_free(buf);
        pt_free(ps);
        pt_free(labels);
        pt_free(colours);
        return cli_out_of_memory();
    }
    double *x = buf;
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_strbuf_append(&sb, "speed_kmh");
    for (int g = 0; g < ncurves; g++) {
        if (ng > 0) pt_strbuf_printf(&sb, ",gear%d_force_n", g + 1);
        else pt_strbuf_append(&sb, ",drive_force_n");
    }
    for (int k = 0; k < o->n_grades; k++) pt_strbuf_printf(&sb, ",road_load_%gpct_n", o->grades_pct[k]);
    if (ideal) pt_strbuf_append(&sb, ",ideal_force_n");
    pt_strbuf_append(&sb, "\n");
    for (int i = 0; i < TD_N; i++) x[i] = pt_mps_to_kmh(v_top * (i + 0.5) / TD_N);
    for (int g = 0; g < ncurves; g++) {
        double *y = buf + (size_t)(g + 1) * TD_N;
        for (int i = 0; i < TD_N; i++) {
            double we;
            double v = pt_kmh_to_mps(x[i]);
            double f = pt_perf_tractive_force_n(sim, ng > 0 ? g : -1, v, &we);
            const pt_vehicle_def *d = pt_model_def(m);
            /* the curve ends at the governor, and below idle except in first gear (clutch slip) */
            if (ng > 0 && pt_model_has_engine(m) &&
                (we > d->engine.max_speed_radps * 1.0001 || (g > 0 && we < d->engine.idle_speed_radps)))
                f = NAN;
            y[i] = f;
        }
        snprintf(labels[g], sizeof labels[g], ng > 0 ? "gear %d" : "drive", g + 1);
        ps[g] = (pt_plot_series){x, y, TD_N, labels[g], PT_PLOT_LINE, 0};
        colours[g] = 1 + g % 7;
    }
    for (int k = 0; k < o->n_grades; k++) {
        double *y = buf + (size_t)(ncurves + k + 1) * TD_N;
        for (int i = 0; i < TD_N; i++) {
            pt_road_forces rf;
            pt_road_forces_eval(m, pt_kmh_to_mps(x[i]), o->grades_pct[k] / 100.0, &rf);
            y[i] = rf.total_n;
        }
        snprintf(labels[ncurves + k], sizeof labels[0], "road load %g %%", o->grades_pct[k]);
        /* grey, in three patterns: the grades rise in order, the gears keep the colours */
        static const pt_plot_style grade_styles[3] = {PT_PLOT_DASHED, PT_PLOT_LONG_DASHED, PT_PLOT_DASH_DOT};
        ps[ncurves + k] = (pt_plot_series){x, y, TD_N, labels[ncurves + k], grade_styles[k % 3], 0};
        colours[ncurves + k] = 8;
    }
    if (ideal) {
        double *y = buf + (size_t)nser * TD_N;
        for (int i = 0; i < TD_N; i++) y[i] = o->ideal_power_w / pt_kmh_to_mps(x[i]);
        snprintf(labels[nser - 1], sizeof labels[0], "ideal P_max eta / v");
        ps[nser - 1] = (pt_plot_series){x, y, TD_N, labels[nser - 1], PT_PLOT_LONG_DASHED, 0};
        colours[nser - 1] = 9;
    }
    /* the adhesion limit on a level road: mu times the driven axle's load with the load
     * transfer of the acceleration it allows (pt_traction_limit_n, the bound the perf
     * simulation applies; mass factor 1, the rotating inertia left out) */
    double *adh = buf + (size_t)(nser + 1) * TD_N;
    for (int i = 0; i < TD_N; i++) {
        pt_road_forces rf;
        pt_road_forces_eval(m, pt_kmh_to_mps(x[i]), 0.0, &rf);
        adh[i] = pt_traction_limit_n(m, 0.0, rf.total_n, rf.aero_n, pt_model_def(m)->body.mass_kg);
    }
    snprintf(labels[nser], sizeof labels[0], "adhesion limit (mu %g)", pt_model_def(m)->body.tyre_road_friction);
    ps[nser] = (pt_plot_series){x, adh, TD_N, labels[nser], PT_PLOT_DASH_DOT, 0};
    colours[nser] = 9;
    for (int i = 0; i < TD_N; i++) {
        pt_strbuf_printf(&sb, "%.6g", x[i]);
        for (int s = 0; s < nser; s++) pt_strbuf_printf(&sb, ",%.6g", buf[(size_t)(s + 1) * TD_N + (size_t)i]);
        pt_strbuf_append(&sb, "\n");
    }
    /* the plot shows each curve's valid stretch */
    for (int g = 0; g < ncurves; g++) {
        const double *y = ps[g].y;
        int i0 = 0;
        while (i0 < TD_N && isnan(y[i0])) i0++;
        int i1 = i0;
        while (i1 < TD_N && !isnan(y[i1])) i1++;
        ps[g].x = x + i0;
        ps[g].y = y + i0;
        ps[g].n = i1 - i0;
    }
    char csvname[128];
    snprintf(csvname, sizeof csvname, "%s.csv", name);
    int rc = cli_write_output(dir, csvname, &sb);
    pt_strbuf_free(&sb);
    if (rc == CLI_OK) {
        double fmax = 0.0;
        for (int g = 0; g < ncurves; g++)
            for (int i = 0; i < ps[g].n; i++)
                if (ps[g].y[i] > fmax) fmax = ps[g].y[i];
        if (o->legend_room) {
            /* the rising resistance curves and the falling hyperbola stop just above the tractive
             * curves, leaving the top half of the frame to the legend */
            for (int k = ncurves; k < ncurves + o->n_grades; k++)
                while (ps[k].n > 0 && ps[k].y[ps[k].n - 1] > 1.05 * fmax) ps[k].n--;
            for (int k = ideal ? nser - 1 : nser; k < nser; k++)
                while (ps[k].n > 0 && ps[k].y[0] > 1.05 * fmax) ps[k].x++, ps[k].y++, ps[k].n--;
        }
        pt_plot_spec spec = {0};
        spec.title = o->title;
        spec.x_label = "speed [km/h]";
        spec.y_label = "force [N]";
        spec.series = ps;
        spec.n_series = nser + 1;
        spec.series_colours = colours;
        spec.legend_outside = 1; /* a dozen entries: inside, they would cover curves */
        spec.x_min = 0.0;
        spec.x_max = pt_mps_to_kmh(v_top);
        spec.y_min = 0.0;
        spec.y_max = fmax > 0.0 ? fmax * (o->legend_room ? 2.1 : 1.1) : 0.0;
        if (spec.y_max == 0.0) spec.x_min = spec.x_max = 0.0;
        if (cli_write_plot(dir, name, &spec) != CLI_OK) rc = CLI_RUN_FAILED;
    }
    pt_free(buf);
    pt_free(ps);
    pt_free(labels);
    pt_free(colours);
    return rc;
}

static int write_roadload(const pt_model *m, const char *dir, double grade, double v_max)
{
    double *buf = pt_malloc(6 * RL_N * sizeof *buf);
    if (!buf) return cli_out_of_memory();
    double *x = buf, *fr = buf + RL_N, *fa = buf + 2 * RL_N, *fg = buf + 3 * RL_N, *ft = buf + 4 * RL_N,
           *pk = buf + 5 * RL_N;
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_strbuf_append(&sb, "speed_kmh,speed_mps,rolling_n,aero_n,grade_n,total_n,power_w\n");
    for (int i = 0; i < RL_N; i++) {
        double v = v_max * i / (RL_N - 1);
        pt_road_forces r;
        pt_road_forces_eval(m, v, grade, &r);
        x[i] = pt_mps_to_kmh(v);
        fr[i] = r.rolling_n, fa[i] = r.aero_n, fg[i] = r.grade_n, ft[i] = r.total_n, pk[i] = pt_w_to_kw(r.power_w);
        pt_strbuf_printf(&sb, "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", x[i], v, r.rolling_n, r.aero_n, r.grade_n,
                         r.total_n, r.power_w);
    }
    int rc = cli_write_output(dir, "roadload.csv", &sb);
    pt_strbuf_free(&sb);
    if (rc == CLI_OK) {
        pt_plot_series ps[4] = {{x, fr, RL_N, "rolling", PT_PLOT_LINE, 0},
                                {x, fa, RL_N, "aerodynamic", PT_PLOT_LINE, 0},
                                {x, ft, RL_N, "total", PT_PLOT_LINE, 0},
                                {x, fg, RL_N, "grade", PT_PLOT_DASHED, 0}};
        pt_plot_spec spec = {0};
        spec.title = "Resistive forces";
        spec.x_label = "speed [km/h]";
        spec.y_label = "force [N]";
        spec.series = ps;
        spec.n_series = grade != 0.0 ? 4 : 3;
        rc = cli_write_plot(dir, "roadload_forces", &spec);
        pt_plot_series pp[1] = {{x, pk, RL_N, "road-load power", PT_PLOT_LINE, 0}};
        pt_plot_spec sp = {0};
        sp.title = "Road-load power";
        sp.x_label = "speed [km/h]";
        sp.y_label = "power [kW]";
        sp.series = pp;
        sp.n_series = 1;
        if (rc == CLI_OK) rc = cli_write_plot(dir, "roadload_power", &sp);
    }
    pt_free(buf);
    return rc;
}

int cmd_roadload(int argc, char **argv)
{
    double speed_kmh = 0.0, grade_pct = 0.0, vmax_kmh = 200.0;
    int speed_given = 0;
    cli_option opts[] = {
        {"--speed-kmh", OPT_DOUBLE, &speed_kmh, "V", "forces and power at this one speed", &speed_given},
        {"--grade-pct", OPT_DOUBLE, &grade_pct, "G", "road grade in per cent (100 x rise/run), default 0", NULL},
        {"--max-kmh", OPT_DOUBLE, &vmax_kmh, "V", "top of the speed sweep, default 200", NULL},
    };
    static const cli_command_info info = {
        "roadload", "VEHICLE.yaml [--speed-kmh V] [--grade-pct G] [--json] [--out DIR]",
        "Resistive forces (rolling, aerodynamic with the file's wind, grade) and road-load power against\n"
        "speed; with --out also the traction diagram: tractive force in each gear at full load with\n"
        "the road load at 0, 5, 10, 20 and 30 % grade.",
        "Rolling resistance follows the vehicle file (constant, polynomial or A-B-C road load, also in\n"
        "EPA units). Wind: environment.wind_speed_mps, positive against the vehicle (--set to vary).\n"
        "JSON at one speed: rolling_n, aero_n, grade_n, total_n, power_w; over the sweep: arrays.",
        1, 1};
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, 3, &c);
    if (rc) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    if (speed_given && !(speed_kmh >= 0.0 && speed_kmh <= 1000.0))
        return cli_usage_error("--speed-kmh: out of range (got %g, expected 0 to 1000)", speed_kmh);
    if (!(grade_pct > -100.0 && grade_pct < 200.0))
        return cli_usage_error("--grade-pct: out of range (got %g, expected -100 to 200)", grade_pct);
    if (!(vmax_kmh > 0.0 && vmax_kmh <= 1000.0))
        return cli_usage_error("--max-kmh: out of range (got %g, expected 0 to 1000)", vmax_kmh);
    pt_vehicle_doc *doc;
    pt_model *m;
    rc = cli_load_model(c.positional[0], &c, &doc, &m);
    if (rc) return rc;
    double grade = grade_pct / 100.0;
    double a, b, cc;
    pt_model_road_load_coefficients(m, &a, &b, &cc);
    if (c.out_dir) {
        rc = write_roadload(m, c.out_dir, grade, pt_kmh_to_mps(speed_given && speed_kmh > vmax_kmh ? speed_kmh : vmax_kmh));
        if (rc == CLI_OK) {
            pt_perf_opts po = pt_perf_opts_default();
            pt_perf_sim *sim;
            pt_diag diag;
            pt_diag_clear(&diag);
            if (pt_perf_sim_create(m, &po, 0, &sim, &diag) == PT_OK) {
                rc = roadload_traction_diagram(m, sim, c.out_dir, "traction_diagram");
                pt_perf_sim_destroy(sim);
            } else if (!c.json) {
                printf("note: no traction diagram (%s)\n", diag.reason ? diag.reason : pt_status_message(diag.status));
            }
        }
        if (rc) {
            pt_model_destroy(m);
            pt_vehicle_doc_destroy(doc);
            return rc;
        }
    }
    /* the rolling-resistance form of the file (vehicle.rolling_resistance.model) */
    const pt_body_def *bd = &pt_model_def(m)->body;
    const char *rolling_model = bd->rolling_form == PT_ROLLING_FORM_POWER_LAW ? "power_law"
                                : bd->rolling_form == PT_ROLLING_FORM_WONG    ? "wong"
                                : bd->rolling_model == PT_ROLLING_ROAD_LOAD   ? "road_load"
                                : bd->rolling_model == PT_ROLLING_POLYNOMIAL  ? "polynomial"
                                                                              : "constant";
    if (speed_given) {
        pt_road_forces r;
        pt_road_forces_eval(m, pt_kmh_to_mps(speed_kmh), grade, &r);
        if (c.json || c.out_dir) {
            cJSON *o = cJSON_CreateObject();
            cli_json_number(o, "speed_kmh", speed_kmh);
            cJSON_AddStringToObject(o, "rolling_model", rolling_model);
            cli_json_number(o, "grade_pct", grade_pct);
            cli_json_number(o, "rolling_n", r.rolling_n);
            cli_json_number(o, "aero_n", r.aero_n);
            cli_json_number(o, "grade_n", r.grade_n);
            cli_json_number(o, "total_n", r.total_n);
            cli_json_number(o, "power_w", r.power_w);
            cli_json_number(o, "a_n", a);
            cli_json_number(o, "b_n_per_mps", b);
            cli_json_number(o, "c_n_per_mps2", cc);
            rc = cli_emit_json(o, &c);
        }
        if (!c.json && rc == CLI_OK) {
            printf("%s at %.1f km/h, grade %.1f %%\n", cli_esc(c.positional[0]), speed_kmh, grade_pct);
            printf("rolling     %10.1f N\naero        %10.1f N\ngrade       %10.1f N\ntotal       %10.1f N\n"
                   "power       %10.2f kW\n",
                   r.rolling_n, r.aero_n, r.grade_n, r.total_n, pt_w_to_kw(r.power_w));
        }
    } else {
        const int n = 21;
        double sp[21], fr[21], fa[21], fg[21], ft[21], pw[21];
        for (int i = 0; i < n; i++) {
            pt_road_forces r;
            sp[i] = vmax_kmh * i / (n - 1);
            pt_road_forces_eval(m, pt_kmh_to_mps(sp[i]), grade, &r);
            fr[i] = r.rolling_n, fa[i] = r.aero_n, fg[i] = r.grade_n, ft[i] = r.total_n, pw[i] = r.power_w;
        }
        if (c.json || c.out_dir) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "rolling_model", rolling_model);
            cli_json_number(o, "grade_pct", grade_pct);
            cli_json_number(o, "a_n", a);
            cli_json_number(o, "b_n_per_mps", b);
            cli_json_number(o, "c_n_per_mps2", cc);
            cJSON_AddItemToObject(o, "speed_kmh", cli_json_array(sp, n));
            cJSON_AddItemToObject(o, "rolling_n", cli_json_array(fr, n));
            cJSON_AddItemToObject(o, "aero_n", cli_json_array(fa, n));
            cJSON_AddItemToObject(o, "grade_n", cli_json_array(fg, n));
            cJSON_AddItemToObject(o, "total_n", cli_json_array(ft, n));
            cJSON_AddItemToObject(o, "power_w", cli_json_array(pw, n));
            rc = cli_emit_json(o, &c);
        }
        if (!c.json && rc == CLI_OK) {
            printf("%s: road load, grade %.1f %% (A %.1f N, B %.3f N/(m/s), C %.4f N/(m/s)^2)\n", cli_esc(c.positional[0]),
                   grade_pct, a, b, cc);
            printf("%10s %10s %10s %10s %10s %10s\n", "speed_kmh", "rolling_n", "aero_n", "grade_n", "total_n", "power_kw");
            for (int i = 0; i < n; i++)
                printf("%10.0f %10.1f %10.1f %10.1f %10.1f %10.2f\n", sp[i], fr[i], fa[i], fg[i], ft[i], pt_w_to_kw(pw[i]));
        }
    }
    if (!c.json && c.out_dir && cli_outputs_commit() == CLI_OK)
        printf("wrote %s/roadload.csv, roadload_forces, roadload_power, traction_diagram (.svg, .png)\n", cli_esc(c.out_dir));
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    return rc;
}
