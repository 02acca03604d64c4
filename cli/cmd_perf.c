/* cmd_perf.c - `ptsim perf VEHICLE.yaml`: acceleration performance (WOT/FTP with gear shifts,
 * CPP, CTP, pedal cycle), top speed, gradeability, start-ability and the energy audit. */
#include "cli.h"
#include "commands.h"
#include "pt/pt_component.h"
#include "pt/pt_perf.h"
#include "pt/pt_plot.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PERF_MAX_SAMPLES 20000

int roadload_traction_diagram(const pt_model *m, const pt_perf_sim *sim, const char *dir, const char *name);

/* a 1-D table from two CSV columns; y_scale converts units (per cent to fraction) */
static int table_from_csv(const char *path, const char *xname, const char *const *ynames, const double *yscale,
                          int ny, int required, pt_table1d **out, int *which)
{
    *out = NULL;
    pt_csv *csv;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_csv_load(path, &csv, &diag) != PT_OK) {
        return cli_fail(&diag, CLI_BAD_INPUT);
    }
    int cx = pt_csv_column(csv, xname), cy = -1, k;
    for (k = 0; k < ny && cy < 0; k++) cy = pt_csv_column(csv, ynames[k]);
    k--;
    if (cx < 0 || cy < 0) {
        if (!required && cx >= 0) {
            pt_csv_destroy(csv);
            return CLI_OK;
        }
        fprintf(stderr, "%s:1:1: header: missing column (got '%s'%s, expected %s and %s", cli_esc(path),
                cli_esc(csv->ncols ? csv->names[0] : ""), csv->ncols > 1 ? ", ..." : "", xname, ynames[0]);
        for (int j = 1; j < ny; j++) fprintf(stderr, " or %s", ynames[j]);
        fprintf(stderr, ")\n");
        pt_csv_destroy(csv);
        return CLI_BAD_INPUT;
    }
    double *x = pt_malloc((size_t)(csv->nrows > 0 ? csv->nrows : 1) * 2 * sizeof *x);
    if (!x) {
        pt_csv_destroy(csv);
        return cli_out_of_memory();
    }
    double *y = x + csv->nrows;
    for (int i = 0; i < csv->nrows; i++) {
        x[i] = pt_csv_at(csv, i, cx);
        y[i] = pt_csv_at(csv, i, cy) * yscale[k];
        if (!isfinite(x[i]) || !isfinite(y[i])) {
            fprintf(stderr, "%s:%d:1: %s: empty or non-finite cell (expected a number)\n", cli_esc(path), csv->row_line[i],
                    !isfinite(x[i]) ? xname : ynames[k]);
            pt_free(x);
            pt_csv_destroy(csv);
            return CLI_BAD_INPUT;
        }
    }
    pt_status st = pt_table1d_create(csv->nrows, x, y, PT_OOR_CLAMP, out, &diag);
    if (st != PT_OK) {
        strncpy(diag.file, path, sizeof diag.file - 1);
        /* point at the offending row when the table names an index */
        diag.line = 0;
        cli_report(&diag);
    }
    if (which) *which = k;
    pt_free(x);
    pt_csv_destroy(csv);
    return st == PT_OK ? CLI_OK : st == PT_ERR_NO_MEMORY ? CLI_RUN_FAILED : CLI_BAD_INPUT;
}

static int write_outputs(const char *dir, const pt_model *m, const pt_perf_sim *sim)
{
    int n;
    const pt_perf_sample *tr = pt_perf_trace(sim, &n);
    if (n < 2) return CLI_OK;
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_strbuf_append(&sb, "time_s,speed_kmh,accel_mps2,distance_m,gear,engine_speed_rpm,engine_torque_nm,"
                          "tractive_force_n,resist_n,throttle,slip,overall_ratio\n");
    double *buf = pt_malloc((size_t)n * 7 * sizeof *buf);
    if (!buf) {
        pt_strbuf_free(&sb);
        return cli_out_of_memory();
    }
    double *t = buf, *v = buf + n, *a = buf + 2 * n, *g = buf + 3 * n, *we = buf + 4 * n;
    /* the clutch's driven side, v N / r, where a gear is engaged: its gap below the engine speed
     * is the launch slip */
    double *tc = buf + 5 * n, *wc = buf + 6 * n, r_m = pt_model_def(m)->tyres.rolling_radius_m;
    int nc = 0;
    for (int i = 0; i < n; i++) {
        const pt_perf_sample *p = &tr[i];
        t[i] = p->time_s;
        v[i] = pt_mps_to_kmh(p->speed_mps);
        a[i] = p->accel_mps2;
        g[i] = p->gear + 1;
        we[i] = pt_radps_to_rpm(p->engine_speed_radps);
        if (p->gear >= 0 && p->ratio > 0.0 && r_m > 0.0) {
            tc[nc] = p->time_s;
            wc[nc++] = pt_radps_to_rpm(p->speed_mps * p->ratio / r_m);
        }
        pt_strbuf_printf(&sb, "%.6f,%.6g,%.6g,%.6g,%d,%.6g,%.6g,%.6g,%.6g,%.4g,%.6g,%.6g\n", p->time_s, v[i], a[i],
                         p->distance_m, p->gear + 1, we[i], p->engine_torque_nm, p->tractive_force_n, p->resist_n,
                         p->throttle, p->slip, p->ratio);
    }
    int rc = cli_write_output(dir, "perf.csv", &sb);
    pt_strbuf_free(&sb);
    if (rc == CLI_OK) {
        int geared = pt_perf_gear_count(sim) > 0;
        pt_plot_series s1[2] = {{t, v, n, "speed", PT_PLOT_LINE, 0}, {t, g, n, "gear", PT_PLOT_STEP, 1}};
        pt_plot_spec sp = {0};
        sp.title = "Acceleration run: speed and gear";
        sp.x_label = "time [s]";
        sp.y_label = "speed [km/h]";
        sp.y2_label = "gear (0 = neutral / shifting)";
        sp.series = s1;
        sp.n_series = geared ? 2 : 1;
        rc = cli_write_plot(dir, "perf_speed", &sp);
        pt_plot_series s2[1] = {{t, a, n, "acceleration", PT_PLOT_LINE, 0}};
        pt_plot_spec sa = {0};
        sa.title = "Acceleration run: acceleration";
        sa.x_label = "time [s]";
        sa.y_label = "acceleration [m/s^2]";
        sa.series = s2;
        sa.n_series = 1;
        if (rc == CLI_OK) rc = cli_write_plot(dir, "perf_accel", &sa);
        pt_plot_series s3[2] = {{t, we, n, "engine speed", PT_PLOT_LINE, 0},
                                {tc, wc, nc, "clutch speed v N / r (in gear)", PT_PLOT_DASHED, 0}};
        pt_plot_spec se = {0};
        se.title = "Acceleration run: engine speed (launch slip, shift interruptions)";
        se.x_label = "time [s]";
        se.y_label = "speed [rpm]";
        se.series = s3;
        se.n_series = geared && pt_model_has_engine(m) ? 2 : 1;
        if (rc == CLI_OK) rc = cli_write_plot(dir, "perf_engine_speed", &se);
    }
    pt_free(buf);
    if (rc == CLI_OK) rc = roadload_traction_diagram(m, sim, dir, "traction_diagram");
    return rc;
}

/* gradeability against speed in each gear (power- and adhesion-limited), CSV and plot */
static int write_gradeability(const char *dir, const pt_model *m, const pt_perf_sim *sim, double v_top)
{
    enum { NV = 80 };
    int ng = pt_perf_gear_count(sim), nc = ng > 0 ? ng : 1;
    double *buf = pt_malloc((size_t)(nc + 1) * NV * sizeof *buf);
    pt_plot_series *ps = pt_calloc((size_t)nc, sizeof *ps);
    char (*labels)[24] = pt_calloc((size_t)nc, sizeof *labels);
    if (!buf || !ps || !labels) {
        pt_free(buf);
        pt_free(ps);
        pt_free(labels);
        return cli_out_of_memory();
    }
    const pt_vehicle_def *d = pt_model_def(m);
    double *x = buf;
    for (int i = 0; i < NV; i++) x[i] = pt_mps_to_kmh(v_top * i / (NV - 1));
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_strbuf_append(&sb, "speed_kmh");
    for (int g = 0; g < nc; g++) pt_strbuf_printf(&sb, ",gear%d_grade_pct,gear%d_traction_limited", g + 1, g + 1);
    pt_strbuf_append(&sb, "\n");
    int *tl = pt_calloc((size_t)nc * NV, sizeof *tl);
    for (int g = 0; g < nc && tl; g++) {
        double *y = buf + (size_t)(g + 1) * NV;
        for (int i = 0; i < NV; i++) {
            double v = pt_kmh_to_mps(x[i]), we = 0.0;
            pt_perf_tractive_force_n(sim, ng > 0 ? g : -1, v, &we);
            int valid = 1;
            if (ng > 0 && pt_model_has_engine(m))
                valid = we <= d->engine.max_speed_radps * 1.0001 && (g == 0 || we >= d->engine.idle_speed_radps);
            y[i] = valid ? 100.0 * pt_perf_gradeability_at(sim, ng > 0 ? g : -1, v, &tl[g * NV + i]) : (double)NAN;
        }
        snprintf(labels[g], sizeof labels[g], ng > 0 ? "gear %d" : "drive", g + 1);
        int i0 = 0;
        while (i0 < NV && isnan(y[i0])) i0++;
        int i1 = i0;
        while (i1 < NV && !isnan(y[i1])) i1++;
        ps[g] = (pt_plot_series){x + i0, y + i0, i1 - i0, labels[g], PT_PLOT_LINE, 0};
    }
    int rc = tl ? CLI_OK : cli_out_of_memory();
    for (int i = 0; rc == CLI_OK && i < NV; i++) {
        pt_strbuf_printf(&sb, "%.6g", x[i]);
        for (int g = 0; g < nc; g++)
            pt_strbuf_printf(&sb, ",%.6g,%d", buf[(size_t)(g + 1) * NV + (size_t)i], tl[g * NV + i]);
        pt_strbuf_append(&sb, "\n");
    }
    if (rc == CLI_OK) rc = cli_write_output(dir, "gradeability.csv", &sb);
    pt_strbuf_free(&sb);
    if (rc == CLI_OK) {
        pt_plot_spec sp = {0};
        sp.title = "Gradeability at steady speed (power- and adhesion-limited)";
        sp.x_label = "speed [km/h]";
        sp.y_label = "grade [%]";
        sp.series = ps;
        sp.n_series = nc;
        if (cli_write_plot(dir, "gradeability", &sp) != CLI_OK) rc = CLI_RUN_FAILED;
    }
    pt_free(tl);
    pt_free(buf);
    pt_free(ps);
    pt_free(labels);
    return rc;
}

static void audit_json(cJSON *o, const pt_perf_audit *a)
{
    cJSON *j = cJSON_AddObjectToObject(o, "energy_audit_j");
    cli_json_number(j, "engine", a->engine_j);
    cli_json_number(j, "driveline_loss", a->driveline_loss_j);
    cli_json_number(j, "clutch_loss", a->clutch_loss_j);
    cli_json_number(j, "slip_loss", a->slip_loss_j);
    cli_json_number(j, "shift_loss", a->shift_loss_j);
    cli_json_number(j, "aero", a->aero_j);
    cli_json_number(j, "rolling", a->rolling_j);
    cli_json_number(j, "grade", a->grade_j);
    cli_json_number(j, "kinetic_translational", a->kinetic_translational_j);
    cli_json_number(j, "kinetic_rotational", a->kinetic_rotational_j);
    cli_json_number(j, "residual", a->residual_j);
}

/* the JSON names of what sets a top speed and a gradeability (pt_vmax_limit, pt_grade_limit) */
static const char *const vmax_limit_name[] = {"power", "engine_speed", "search_limit"};
static const char *const grade_limit_name[] = {"power", "traction", "search_limit"};

/* "1st", "2nd", "3rd", "4th" ... */
static const char *ordinal(int n)
{
    static char buf[16];
    int t = n % 100;
    const char *suf = (t >= 11 && t <= 13) ? "th" : n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
    snprintf(buf, sizeof buf, "%d%s", n, suf);
    return buf;
}

/* the gear of the steepest gradeability (the first of equals) */
static int steepest_gear(const pt_perf_static *st)
{
    int best = 0;
    for (int g = 1; g < st->n_gears; g++)
        if (st->gradeability_gear[g] > st->gradeability_gear[best]) best = g;
    return best;
}

/* why gears g and g + 1 have no best-acceleration crossing */
static void best_shift_note(const pt_perf_static *st, int g, char *buf, size_t size)
{
    if (st->best_shift_kind[g] == PT_BEST_SHIFT_AT_LIMIT)
        snprintf(buf, size, "gear %d accelerates harder up to its maximum speed: shift there", g + 1);
    else
        snprintf(buf, size, "gear %d accelerates harder from the lowest speed it runs at: shift as soon as it can", g + 2);
}

/* a hybrid's figures in another mode (pt_hybrid_perf_mode): 0-100 km/h (NaN when not reached
 * or not asked), top speed and gradeability; PT_ERR_NO_MEMORY is the only failure reported */
typedef struct hybrid_figures {
    double t_0_100_s, v_max_mps, gradeability;
} hybrid_figures;

static pt_status hybrid_mode_figures(const pt_model *m, const pt_perf_opts *po, int mode, int accel,
                                     hybrid_figures *f, pt_diag *diag)
{
    f->t_0_100_s = f->v_max_mps = f->gradeability = NAN;
    pt_perf_opts o = *po;
    o.hybrid_mode = mode;
    o.sample_dt_s = 0.0;
    o.stop_speed_mps = pt_kmh_to_mps(100.0);
    pt_perf_sim *sim;
    pt_status st = pt_perf_sim_create(m, &o, 0, &sim, diag);
    if (st != PT_OK) return st;
    pt_perf_result r;
    pt_perf_static sa;
    if (accel) {
        st = pt_perf_run(sim, &r, diag);
        if (st == PT_OK) f->t_0_100_s = r.t_0_100_kmh_s;
        else if (st == PT_ERR_INFEASIBLE) st = PT_OK; /* cannot move off in this mode: no figure */
    }
    if (st == PT_OK) st = pt_perf_static_analysis(sim, &sa, diag);
    if (st == PT_OK) {
        f->v_max_mps = sa.v_max_mps;
        f->gradeability = sa.gradeability_max;
    }
    pt_perf_sim_destroy(sim);
    return st;
}

int cmd_perf(int argc, char **argv)
{
    const char *mode_s = NULL, *pedal = NULL, *shift_s = "max-speed", *grade_file = NULL;
    double power_w = 0.0, torque_nm = 0.0, grade_pct = 0.0, shift_time = -1.0, shift_rpm = 0.0, launch_rpm = 0.0;
    double throttle = 1.0, t_max = 120.0, target_s = 0.0, loss_t0 = 0.0, loss_kw = 0.0, loss_kt = 0.0, v0_kmh = 0.0;
    int no_rot = 0, no_tl = 0, no_slip = 0, power_given = 0, torque_given = 0;
    int loss_t0_given = 0, loss_kw_given = 0, loss_kt_given = 0;
    const char *pt_model_s = NULL, *hybrid_mode_s = "boost";
    double hybrid_soc = 0.0;
    cli_option opts[] = {
        {"--mode", OPT_STRING, &mode_s, "wot|cpp|ctp|pcp", "performance mode (default wot; pcp with --pedal)", NULL},
        {"--power-w", OPT_DOUBLE, &power_w, "P", "cpp: constant power at the engine (default: engine peak)", &power_given},
        {"--torque-nm", OPT_DOUBLE, &torque_nm, "T", "ctp: constant engine torque in first gear (default: peak)", &torque_given},
        {"--pedal", OPT_STRING, &pedal, "FILE.csv", "pcp: throttle history time_s, throttle (0-1) or throttle_pct [, gear]", NULL},
        {"--grade-pct", OPT_DOUBLE, &grade_pct, "G", "constant road grade in per cent, default 0", NULL},
        {"--grade-file", OPT_STRING, &grade_file, "FILE.csv", "grade varying with distance: distance_m, grade or grade_pct", NULL},
        {"--shift", OPT_STRING, &shift_s, "max-speed|best", "upshift at max engine speed or at the best-acceleration point", NULL},
        {"--shift-time-s", OPT_DOUBLE, &shift_time, "S", "torque interruption per shift (default: the file's shift_time_s)", NULL},
        {"--shift-rpm", OPT_DOUBLE, &shift_rpm, "N", "max-speed rule: upshift engine speed (default: engine max)", NULL},
        {"--launch-rpm", OPT_DOUBLE, &launch_rpm, "N", "clutch-slip launch engine speed (default: peak-torque speed)", NULL},
        {"--throttle", OPT_DOUBLE, &throttle, "U", "wot: fixed throttle 0-1 (FTP), default 1", NULL},
        {"--part-throttle", OPT_STRING, &pt_model_s, "mt|linear",
         "part-throttle torque model (default: the file's engine.part_throttle_model, mt)", NULL},
        {"--no-rotating-masses", OPT_FLAG, &no_rot, NULL, "ignore rotating inertias (mass factor 1)", NULL},
        {"--no-traction-limit", OPT_FLAG, &no_tl, NULL, "ignore the adhesion limit", NULL},
        {"--no-slip", OPT_FLAG, &no_slip, NULL, "ignore tyre slip (tyres.slip_model)", NULL},
        {"--t-max-s", OPT_DOUBLE, &t_max, "S", "longest run, default 120", NULL},
        {"--v0-kmh", OPT_DOUBLE, &v0_kmh, "V", "start the run from this speed, default 0 (times are from the start)", NULL},
        {"--target-0-100-s", OPT_DOUBLE, &target_s, "S", "cpp: also find the power for this 0-100 km/h time", NULL},
        {"--loss-torque-nm", OPT_DOUBLE, &loss_t0, "T0",
         "driveline loss model: constant loss torque at the input (overrides transmission.loss_torque_nm)", &loss_t0_given},
        {"--loss-nms", OPT_DOUBLE, &loss_kw, "K",
         "driveline loss model: loss torque per rad/s (overrides transmission.loss_nms_per_rad)", &loss_kw_given},
        {"--loss-fraction", OPT_DOUBLE, &loss_kt, "KT",
         "driveline loss model: loss torque per unit torque, < 1 (overrides transmission.loss_fraction)", &loss_kt_given},
        {"--hybrid-mode", OPT_STRING, &hybrid_mode_s, "boost|ev|sustained",
         "hybrids: engine and battery (default), electric only, or no net battery power", NULL},
        {"--soc", OPT_DOUBLE, &hybrid_soc, "S", "hybrids: battery SOC for its discharge limit (default battery.soc_initial)", NULL},
    };
    static const cli_command_info info = {
        "perf", "VEHICLE.yaml [--mode wot|cpp|ctp|pcp] [--power-w P] [--torque-nm T] [--pedal FILE.csv]\n"
                "       [--grade-pct G] [--shift max-speed|best] [--json] [--out DIR]",
        "Longitudinal performance: 0-100 km/h, 0-60 mph, 0-400 m, 80-120 km/h, shift speeds, top speed per\n"
        "gear, gradeability per gear and start-ability, energy audit. With --out: speed, acceleration,\n"
        "gear and engine speed against time (CSV and plots) and the traction diagram.",
        "Modes: wot = fixed throttle with discrete gears and shifts (a CVT holds the engine at peak\n"
        "power; a single-ratio electric drive uses the motor envelope); cpp = constant power with an\n"
        "ideal continuous ratio; ctp = constant engine torque in first gear; pcp = throttle pedal\n"
        "history. The launch slips the clutch at the launch speed until it locks. Gears in the\n"
        "output are 1-based (0 = neutral or shifting, continuous drives report gear 0).\n"
        "Hybrids (series, parallel, power split) run the envelope of their sources: the motor's constant\n"
        "torque and constant power, the engine where the architecture lets it drive, the battery's\n"
        "discharge limit at the SOC (--hybrid-mode, --soc); the output adds the electric-only and the\n"
        "sustained (no net battery power) figures: ev_0_100_s, ev_top_speed_kmh, sustained_top_speed_kmh.",
        1, 1};
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, (int)(sizeof opts / sizeof opts[0]), &c);
    if (rc) return rc;
    pt_perf_opts po = pt_perf_opts_default();
    if (!mode_s) mode_s = pedal ? "pcp" : "wot";
    if (strcmp(mode_s, "wot") == 0 || strcmp(mode_s, "ftp") == 0) po.mode = PT_PERF_WOT;
    else if (strcmp(mode_s, "cpp") == 0) po.mode = PT_PERF_CPP;
    else if (strcmp(mode_s, "ctp") == 0) po.mode = PT_PERF_CTP;
    else if (strcmp(mode_s, "pcp") == 0) po.mode = PT_PERF_PCP;
    else return cli_usage_error("--mode: unknown mode (got '%s', expected wot, cpp, ctp or pcp)", mode_s);
    if (strcmp(shift_s, "max-speed") == 0) po.shift = PT_SHIFT_MAX_SPEED;
    else if (strcmp(shift_s, "best") == 0) po.shift = PT_SHIFT_BEST;
    else return cli_usage_error("--shift: unknown rule (got '%s', expected max-speed or best)", shift_s);
    if (power_given && !(power_w > 0.0 && power_w < 1e8))
        return cli_usage_error("--power-w: out of range (got %g, expected > 0)", power_w);
    if (torque_given && !(torque_nm > 0.0 && torque_nm < 1e6))
        return cli_usage_error("--torque-nm: out of range (got %g, expected > 0)", torque_nm);
    if (!(grade_pct > -100.0 && grade_pct < 200.0))
        return cli_usage_error("--grade-pct: out of range (got %g, expected -100 to 200)", grade_pct);
    if (!(throttle >= 0.0 && throttle <= 1.0))
        return cli_usage_error("--throttle: out of range (got %g, expected 0 to 1)", throttle);
    if (!(t_max > 0.0 && t_max <= 1e5))
        return cli_usage_error("--t-max-s: out of range (got %g, expected > 0 and <= 1e5)", t_max);
    if (!(v0_kmh >= 0.0 && v0_kmh < 1000.0))
        return cli_usage_error("--v0-kmh: out of range (got %g, expected >= 0 and < 1000)", v0_kmh);
    if (power_given && po.mode != PT_PERF_CPP) return cli_usage_error("--power-w is not used by ptsim perf --mode %s (only cpp)", mode_s);
    if (torque_given && po.mode != PT_PERF_CTP)
        return cli_usage_error("--torque-nm is not used by ptsim perf --mode %s (only ctp)", mode_s);
    if (shift_rpm < 0.0 || launch_rpm < 0.0) return cli_usage_error("--shift-rpm / --launch-rpm must be positive");
    if (po.mode == PT_PERF_PCP && !pedal) return cli_usage_error("perf: --mode pcp needs --pedal FILE.csv");
    if (pedal && po.mode != PT_PERF_PCP) return cli_usage_error("perf: --pedal is for --mode pcp");
    if (target_s < 0.0 || (target_s > 0.0 && po.mode != PT_PERF_CPP))
        return cli_usage_error("--target-0-100-s: needs --mode cpp and a positive time (got %g)", target_s);
    if (loss_t0 < 0.0 || loss_kw < 0.0 || !(loss_kt >= 0.0 && loss_kt < 1.0))
        return cli_usage_error("--loss-*: out of range (got %g, %g, %g; expected >= 0, fraction < 1)", loss_t0, loss_kw, loss_kt);
    /* flags given override the vehicle's transmission.loss_*; the others stay < 0 (from the file) */
    if (loss_t0_given) po.loss_torque_nm = loss_t0;
    if (loss_kw_given) po.loss_nms_per_rad = loss_kw;
    if (loss_kt_given) po.loss_fraction = loss_kt;
    if (pt_model_s && strcmp(pt_model_s, "mt") == 0) po.part_throttle = pt_part_throttle_mt;
    else if (pt_model_s && strcmp(pt_model_s, "linear") == 0) po.part_throttle = pt_part_throttle_linear;
    else if (pt_model_s) return cli_usage_error("--part-throttle: unknown model (got '%s', expected mt or linear)", pt_model_s);
    if (strcmp(hybrid_mode_s, "boost") == 0) po.hybrid_mode = PT_HYBRID_PERF_BOOST;
    else if (strcmp(hybrid_mode_s, "ev") == 0) po.hybrid_mode = PT_HYBRID_PERF_EV;
    else if (strcmp(hybrid_mode_s, "sustained") == 0) po.hybrid_mode = PT_HYBRID_PERF_SUSTAINED;
    else return cli_usage_error("--hybrid-mode: unknown mode (got '%s', expected boost, ev or sustained)", hybrid_mode_s);
    if (!(hybrid_soc >= 0.0 && hybrid_soc <= 1.0))
        return cli_usage_error("--soc: out of range (got %g, expected 0 to 1)", hybrid_soc);
    po.hybrid_soc = hybrid_soc;
    po.power_w = power_w;
    po.torque_nm = torque_nm;
    po.grade = grade_pct / 100.0;
    po.shift_time_s = shift_time;
    po.shift_speed_radps = pt_rpm_to_radps(shift_rpm);
    po.launch_speed_radps = pt_rpm_to_radps(launch_rpm);
    po.throttle = throttle;
    po.rotating_masses = !no_rot;
    po.traction_limit = !no_tl;
    po.tyre_slip = !no_slip;
    po.t_max_s = t_max;
    po.v0_mps = pt_kmh_to_mps(v0_kmh);
    pt_table1d *grade_tab = NULL, *thr_tab = NULL, *gear_tab = NULL;
    if (grade_file) {
        const char *names[2] = {"grade", "grade_pct"};
        const double sc[2] = {1.0, 0.01};
        rc = table_from_csv(grade_file, "distance_m", names, sc, 2, 1, &grade_tab, NULL);
        if (rc) return rc;
        po.grade_by_distance = grade_tab;
    }
    if (pedal) {
        const char *names[4] = {"throttle", "throttle_pct", "pedal", "pedal_pct"};
        const double sc[4] = {1.0, 0.01, 1.0, 0.01};
        rc = table_from_csv(pedal, "time_s", names, sc, 4, 1, &thr_tab, NULL);
        const char *gn[1] = {"gear"};
        const double gs[1] = {1.0};
        if (rc == CLI_OK) rc = table_from_csv(pedal, "time_s", gn, gs, 1, 0, &gear_tab, NULL);
        if (rc) {
            pt_table1d_destroy(grade_tab);
            pt_table1d_destroy(thr_tab);
            return rc;
        }
        po.throttle_by_time = thr_tab;
        po.gear_by_time = gear_tab;
    }
    pt_vehicle_doc *doc;
    pt_model *m;
    rc = cli_load_model(c.positional[0], &c, &doc, &m);
    pt_perf_sim *sim = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_perf_result r;
    pt_perf_static st;
    double t_elast = NAN, p_target = NAN;
    if (rc == CLI_OK) {
        if (pt_perf_sim_create(m, &po, c.out_dir ? PERF_MAX_SAMPLES : 0, &sim, &diag) != PT_OK) {
            pt_vehicle_doc_locate(doc, &diag);
            if (!diag.file[0]) snprintf(diag.file, sizeof diag.file, "%s", c.positional[0]);
            rc = cli_fail(&diag, CLI_BAD_INPUT);
        }
    }
    if (rc == CLI_OK) {
        if (pt_perf_run(sim, &r, &diag) != PT_OK || pt_perf_static_analysis(sim, &st, &diag) != PT_OK) {
            rc = cli_fail(&diag, CLI_RUN_FAILED);
        }
    }
    /* in-gear elasticity 80-120 km/h in top gear */
    if (rc == CLI_OK && pt_perf_gear_count(sim) > 0 && po.mode == PT_PERF_WOT) {
        pt_perf_opts eo = po;
        eo.v0_mps = pt_kmh_to_mps(80.0);
        eo.start_gear = pt_perf_gear_count(sim) - 1;
        eo.shift_speed_radps = 1e9; /* stay in gear */
        eo.stop_speed_mps = pt_kmh_to_mps(120.0);
        eo.sample_dt_s = 0.0;
        pt_perf_sim *es;
        pt_perf_result er;
        /* a top gear that cannot reach 120 km/h has no figure; running out of memory is a failure */
        pt_status est = pt_perf_sim_create(m, &eo, 0, &es, NULL);
        if (est == PT_OK) {
            est = pt_perf_run(es, &er, NULL);
            if (est == PT_OK && er.v_end_mps >= eo.stop_speed_mps * (1 - 1e-9)) t_elast = er.t_end_s;
            pt_perf_sim_destroy(es);
        }
        if (est == PT_ERR_NO_MEMORY) rc = cli_out_of_memory();
    }
    /* a hybrid: the electric-only and the sustained figures beside the run's mode */
    int hybrid = 0;
    hybrid_figures hf_ev = {NAN, NAN, NAN}, hf_sus = {NAN, NAN, NAN};
    if (rc == CLI_OK) {
        pt_powertrain ptr;
        hybrid = pt_model_powertrain(m, &ptr, NULL) == PT_OK && ptr == PT_POWERTRAIN_HYBRID;
    }
    if (rc == CLI_OK && hybrid) {
        if (hybrid_mode_figures(m, &po, PT_HYBRID_PERF_EV, 1, &hf_ev, &diag) != PT_OK ||
            hybrid_mode_figures(m, &po, PT_HYBRID_PERF_SUSTAINED, 0, &hf_sus, &diag) != PT_OK)
            rc = cli_fail(&diag, CLI_RUN_FAILED);
    }
    if (rc == CLI_OK && target_s > 0.0) {
        if (pt_cpp_power_for_time(m, &po, pt_kmh_to_mps(100.0), target_s, &p_target, &diag) != PT_OK) {
            rc = cli_fail(&diag, CLI_RUN_FAILED);
        }
    }
    if (rc == CLI_OK && c.out_dir) rc = write_outputs(c.out_dir, m, sim);
    if (rc == CLI_OK && c.out_dir) rc = write_gradeability(c.out_dir, m, sim, st.v_max_mps > 5.0 ? st.v_max_mps : 50.0);
    if (rc == CLI_OK) {
        int ng = st.n_gears;
        int geared = pt_perf_gear_count(sim) > 0;
        double shift_kmh[PT_MAX_GEARS], vmax_kmh[PT_MAX_GEARS], grad_pct[PT_MAX_GEARS], best_kmh[PT_MAX_GEARS];
        for (int i = 0; i < r.n_shifts; i++) shift_kmh[i] = pt_mps_to_kmh(r.shift_speeds_mps[i]);
        for (int g = 0; g < ng; g++) {
            vmax_kmh[g] = pt_mps_to_kmh(st.v_max_gear_mps[g]);
            grad_pct[g] = 100.0 * st.gradeability_gear[g];
            best_kmh[g] = pt_mps_to_kmh(st.best_shift_speed_mps[g]);
        }
        if (c.json || c.out_dir) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "mode", mode_s);
            cJSON_AddStringToObject(o, "shift_rule", shift_s);
            cli_json_number(o, "v0_kmh", v0_kmh);
            {
                pt_part_throttle_fn ptf = po.part_throttle ? po.part_throttle : pt_part_throttle_default(m);
                cJSON_AddStringToObject(o, "part_throttle_model", ptf == pt_part_throttle_linear ? "linear" : "mt");
                const pt_transmission_def *td = &pt_model_def(m)->transmission;
                cli_json_number(o, "loss_torque_nm", po.loss_torque_nm >= 0.0 ? po.loss_torque_nm : td->loss_torque_nm);
                cli_json_number(o, "loss_nms_per_rad", po.loss_nms_per_rad >= 0.0 ? po.loss_nms_per_rad : td->loss_nms_per_rad);
                cli_json_number(o, "loss_fraction", po.loss_fraction >= 0.0 ? po.loss_fraction : td->loss_fraction);
            }
            cli_json_number(o, "t_0_100_kmh_s", r.t_0_100_kmh_s);
            cli_json_number(o, "t_0_60_mph_s", r.t_0_60_mph_s);
            cli_json_number(o, "t_0_400_m_s", r.t_0_400_m_s);
            cli_json_number(o, "t_0_1000_m_s", r.t_0_1000_m_s);
            cli_json_number(o, "t_80_120_kmh_s", r.t_80_120_kmh_s);
            cli_json_number(o, "t_80_120_kmh_top_gear_s", t_elast);
            cli_json_number(o, "speed_at_400_m_kmh", pt_mps_to_kmh(r.speed_at_400_m_mps));
            cli_json_number(o, "v_max_kmh", pt_mps_to_kmh(st.v_max_mps));
            cJSON_AddNumberToObject(o, "v_max_gear", geared ? st.v_max_gear + 1 : 0);
            cJSON_AddItemToObject(o, "v_max_by_gear_kmh", cli_json_array(vmax_kmh, geared ? ng : 0));
            cJSON_AddItemToObject(o, "shift_speeds_kmh", cli_json_array(shift_kmh, r.n_shifts));
            cJSON_AddStringToObject(o, "v_max_limited_by", vmax_limit_name[st.v_max_limited_by[st.v_max_gear]]);
            {
                cJSON *lb = cJSON_AddArrayToObject(o, "v_max_limited_by_gear");
                for (int g = 0; geared && g < ng; g++)
                    cJSON_AddItemToArray(lb, cJSON_CreateString(vmax_limit_name[st.v_max_limited_by[g]]));
            }
            /* a best-acceleration shift speed only where the curves cross; null with the reason
             * otherwise */
            {
                cJSON *bs = cJSON_AddArrayToObject(o, "best_shift_speeds_kmh");
                cJSON *notes = cJSON_AddArrayToObject(o, "best_shift_notes");
                for (int g = 0; geared && g + 1 < ng; g++) {
                    int cross = st.best_shift_kind[g] == PT_BEST_SHIFT_CROSSING;
                    cJSON_AddItemToArray(bs, cross ? cJSON_CreateNumber(best_kmh[g]) : cJSON_CreateNull());
                    char why[160];
                    best_shift_note(&st, g, why, sizeof why);
                    cJSON_AddItemToArray(notes, cross ? cJSON_CreateNull() : cJSON_CreateString(why));
                }
            }
            cli_json_number(o, "gradeability_pct", 100.0 * st.gradeability_max);
            cJSON_AddStringToObject(o, "gradeability_limited_by",
                                    grade_limit_name[st.gradeability_limited_by[steepest_gear(&st)]]);
            cJSON_AddItemToObject(o, "gradeability_by_gear_pct", cli_json_array(grad_pct, ng));
            cJSON *tl = cJSON_AddArrayToObject(o, "gradeability_traction_limited_by_gear");
            for (int g = 0; g < ng; g++) cJSON_AddItemToArray(tl, cJSON_CreateBool(st.gradeability_traction_limited[g]));
            cli_json_number(o, "startability_pct", 100.0 * st.startability);
            cli_json_number(o, "launch_lockup_s", r.launch_lockup_time_s);
            /* transmissions: the shift count, the torque interruption they cost; an automatic's
             * stall speed at the launch and its lock-up clutch (null without a converter) */
            cli_json_number(o, "shifts", r.n_shifts);
            cli_json_number(o, "shift_interruption_s", r.shift_interruption_s);
            cli_json_number(o, "launch_converter_stall_rpm", pt_radps_to_rpm(r.converter_stall_speed_radps));
            double lock_mps = pt_model_def(m)->transmission.converter_lockup_speed_mps;
            cli_json_number(o, "lockup_speed_kmh",
                            isfinite(r.converter_stall_speed_radps) && lock_mps > 0.0 ? pt_mps_to_kmh(lock_mps) : (double)NAN);
            cli_json_number(o, "lockup_time_s", r.converter_lockup_time_s);
            cli_json_number(o, "t_end_s", r.t_end_s);
            cli_json_number(o, "v_end_kmh", pt_mps_to_kmh(r.v_end_mps));
            cli_json_number(o, "distance_m", r.x_end_m);
            if (target_s > 0.0) cli_json_number(o, "power_for_target_w", p_target);
            if (hybrid) {
                cJSON_AddStringToObject(o, "hybrid_mode", hybrid_mode_s);
                cli_json_number(o, "ev_0_100_s", hf_ev.t_0_100_s);
                cli_json_number(o, "ev_top_speed_kmh", pt_mps_to_kmh(hf_ev.v_max_mps));
                cli_json_number(o, "ev_gradeability_pct", 100.0 * hf_ev.gradeability);
                cli_json_number(o, "sustained_top_speed_kmh", pt_mps_to_kmh(hf_sus.v_max_mps));
                cli_json_number(o, "sustained_gradeability_pct", 100.0 * hf_sus.gradeability);
            }
            audit_json(o, &r.audit);
            cJSON_AddNumberToObject(o, "integrator_steps", (double)r.steps);
            rc = cli_emit_json(o, &c);
        }
        /* text: the set (summary.json with it) committed before its files are named */
        if (!c.json && rc == CLI_OK && c.out_dir) rc = cli_outputs_commit();
        if (!c.json && rc == CLI_OK) {
            printf("%s: %s run%s\n", cli_esc(c.positional[0]), mode_s,
                   po.mode != PT_PERF_WOT ? ""
                   : !geared              ? " (continuous or single ratio, no gears)"
                   : po.shift == PT_SHIFT_BEST ? ", best-acceleration shifts"
                                               : ", shifts at max speed");
            printf("0-100 km/h        %8.2f s\n0-60 mph          %8.2f s\n0-400 m           %8.2f s (%.1f km/h)\n"
                   "80-120 km/h       %8.2f s",
                   r.t_0_100_kmh_s, r.t_0_60_mph_s, r.t_0_400_m_s, pt_mps_to_kmh(r.speed_at_400_m_mps), r.t_80_120_kmh_s);
            if (isfinite(t_elast)) printf("   (top gear: %.2f s)", t_elast);
            printf("\nv_max             %8.1f km/h", pt_mps_to_kmh(st.v_max_mps));
            if (geared) printf(" in gear %d", st.v_max_gear + 1);
            if (st.v_max_limited_by[st.v_max_gear] == PT_VMAX_ENGINE_SPEED && geared)
                printf(" (rev-limited in %s)", ordinal(st.v_max_gear + 1));
            else if (st.v_max_limited_by[st.v_max_gear] == PT_VMAX_ENGINE_SPEED && hybrid)
                printf(" (limited by the speed range of the engine and machines)");
            else if (st.v_max_limited_by[st.v_max_gear] == PT_VMAX_ENGINE_SPEED)
                printf(" (limited by the maximum speed of the %s)", pt_model_has_engine(m) ? "engine" : "motor");
            else if (st.v_max_limited_by[st.v_max_gear] == PT_VMAX_SEARCH_LIMIT)
                printf(" (a bound: still accelerating at the end of the speeds searched)");
            printf("\n");
            if (geared) {
                printf("shift speeds      ");
                for (int i = 0; i < r.n_shifts; i++) printf(" %.1f", shift_kmh[i]);
                printf(" km/h\n%-6s %12s %16s %18s\n", "gear", "v_max_kmh", "gradeability_pct", "best_shift_kmh");
                for (int g = 0; g < ng; g++) {
                    printf("%-6d %12.1f %16.1f", g + 1, vmax_kmh[g], grad_pct[g]);
                    if (g + 1 < ng && st.best_shift_kind[g] == PT_BEST_SHIFT_CROSSING) printf(" %18.1f\n", best_kmh[g]);
                    else printf(" %18s\n", "-");
                }
                for (int g = 0; g + 1 < ng; g++)
                    if (st.best_shift_kind[g] != PT_BEST_SHIFT_CROSSING) {
                        char why[160];
                        best_shift_note(&st, g, why, sizeof why);
                        printf("  best shift %d-%d: %s\n", g + 1, g + 2, why);
                    }
            } else {
                printf("gradeability      %8.1f %%\n", 100.0 * st.gradeability_max);
            }
            printf("start-ability     %8.1f %%\n", 100.0 * st.startability);
            if (target_s > 0.0) printf("power for 0-100 in %.2f s: %.1f kW\n", target_s, pt_w_to_kw(p_target));
            if (hybrid)
                printf("hybrid (%s): electric only 0-100 km/h %.2f s, top speed %.1f km/h, gradeability %.1f %%;\n"
                       "  sustained (no net battery power) top speed %.1f km/h, gradeability %.1f %%\n",
                       hybrid_mode_s, hf_ev.t_0_100_s, pt_mps_to_kmh(hf_ev.v_max_mps), 100.0 * hf_ev.gradeability,
                       pt_mps_to_kmh(hf_sus.v_max_mps), 100.0 * hf_sus.gradeability);
            const pt_perf_audit *a = &r.audit;
            printf("energy audit [kJ]: engine %.1f = driveline %.1f + clutch %.1f + slip %.1f + shifts %.1f + aero %.1f"
                   " + rolling %.1f + grade %.1f + kinetic %.1f + %.1f rotational (residual %.2g J)\n",
                   a->engine_j / 1e3, a->driveline_loss_j / 1e3, a->clutch_loss_j / 1e3, a->slip_loss_j / 1e3,
                   a->shift_loss_j / 1e3, a->aero_j / 1e3, a->rolling_j / 1e3, a->grade_j / 1e3,
                   a->kinetic_translational_j / 1e3, a->kinetic_rotational_j / 1e3, a->residual_j);
            if (c.out_dir)
                printf("wrote %s/perf.csv, gradeability.csv, perf_speed, perf_accel, perf_engine_speed, traction_diagram,"
                       " gradeability (.svg, .png)\n", cli_esc(c.out_dir));
        }
    }
    pt_perf_sim_destroy(sim);
    pt_model_destroy(m);
    pt_vehicle_doc_destroy(doc);
    pt_table1d_destroy(grade_tab);
    pt_table1d_destroy(thr_tab);
    pt_table1d_destroy(gear_tab);
    return rc;
}
