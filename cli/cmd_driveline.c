/* cmd_driveline.c - `ptsim driveline VEHICLE.yaml`: the driveline of a vehicle in one gear as a
 * bond graph (docs/driveline.md): its modes (natural frequencies, damping ratios, mode shapes),
 * a frequency response between a named input and output, and the response to a tip-in (an
 * engine torque step or ramp; a negative torque is a tip-out), on the bond graph or, with
 * backlash in the drive shaft, on its mechanics export. --out writes summary.json, modes.csv
 * and the mode-shape plot, frf.csv and the Bode plot, tip_in.csv and its plot.
 */
#include "cli.h"
#include "commands.h"
#include "pt/pt_clutch.h"
#include "pt/pt_driveline.h"
#include "pt/pt_mechanics_write.h"
#include "pt/pt_plot.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DL_MAX_STATES 16

typedef struct dl_run {
    const pt_dl *dl;
    int ns, ni;
    pt_dl_mode modes[DL_MAX_STATES];
    double shapes[DL_MAX_STATES * 4];
    pt_dl_input frf_in;
    pt_dl_output frf_out;
    int n_f;
    double *f_hz, *mag, *phase;
    /* tip-in rows: time, the four outputs, jerk */
    double *rows;
    long n_rows, cap_rows;
    pt_dl_tip_result tip;
    double tip_nm, ramp_s, backlash_rad;
    /* the engagement (--engage): rows of time and the six outputs */
    int engage;
    pt_dl_engage_opts eng;
    pt_dl_engage_result er;
    double *erows;
    long n_erows, cap_erows;
    /* the road bump (--bump-n): its own driveline and rows (ROW_WIDTH) */
    int bump;
    double bump_n, bump_s;
    const char *bump_shape;
    pt_dl_bump_result br;
    double *brows;
    long n_brows;
} dl_run;

#define ROW_WIDTH 6

/* "ptsim driveline: --opt: what is wrong" on stderr; returns CLI_BAD_INPUT */
static int dl_usage(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
static int dl_usage(const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    fprintf(stderr, "ptsim driveline: %s\n", buf);
    return CLI_BAD_INPUT;
}

static int put_row(double *rows, long *n, long cap, double t_s, const double *y, double jerk)
{
    if (*n == cap) return 1; /* sized for every row up front: cannot happen */
    double *row = rows + (size_t)*n * ROW_WIDTH;
    row[0] = t_s;
    memcpy(row + 1, y, PT_DL_OUTPUT_COUNT_ * sizeof *y);
    row[5] = jerk;
    (*n)++;
    return 0;
}

static int on_row(void *user, double t_s, const double *y, double jerk)
{
    dl_run *r = user;
    return put_row(r->rows, &r->n_rows, r->cap_rows, t_s, y, jerk);
}

static int on_bump_row(void *user, double t_s, const double *y, double jerk)
{
    dl_run *r = user;
    return put_row(r->brows, &r->n_brows, r->cap_rows, t_s, y, jerk);
}

#define EROW_WIDTH (1 + PT_DL_ENGAGE_OUTPUTS)

static int on_engage_row(void *user, double t_s, const double *y, double jerk)
{
    dl_run *r = user;
    (void)jerk;
    if (r->n_erows == r->cap_erows) return 1; /* sized for every row up front: cannot happen */
    double *row = r->erows + (size_t)r->n_erows * EROW_WIDTH;
    row[0] = t_s;
    memcpy(row + 1, y, PT_DL_ENGAGE_OUTPUTS * sizeof *y);
    r->n_erows++;
    return 0;
}

/* ---- files -------------------------------------------------------------------------------- */

static int write_modes(const dl_run *r, const char *dir)
{
    int ni = r->ni;
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_strbuf_append(&sb, "mode,re_per_s,im_per_s,freq_hz,damping_ratio,time_constant_s");
    for (int i = 0; i < ni; i++) pt_strbuf_printf(&sb, ",shape_%s", pt_dl_inertia_name(r->dl, i));
    pt_strbuf_append(&sb, "\n");
    for (int k = 0; k < r->ns; k++) {
        const pt_dl_mode *m = &r->modes[k];
        pt_strbuf_printf(&sb, "%d,%.17g,%.17g,%.17g,%.17g,%.17g", k, m->re, m->im, m->freq_hz, m->damping_ratio,
                         m->time_constant_s);
        for (int i = 0; i < ni; i++) pt_strbuf_printf(&sb, ",%.17g", r->shapes[k * ni + i]);
        pt_strbuf_append(&sb, "\n");
    }
    int rc = cli_write_output(dir, "modes.csv", &sb);
    pt_strbuf_free(&sb);
    if (rc != CLI_OK) return rc;
    /* the shapes of the oscillating modes (one per pair) over the inertias, engine first */
    static double x[4] = {1, 2, 3, 4};
    pt_plot_series s[DL_MAX_STATES];
    char labels[DL_MAX_STATES][48];
    const char *cats[4];
    int n = 0;
    for (int i = 0; i < ni; i++) cats[i] = pt_dl_inertia_name(r->dl, i);
    for (int k = 0; k < r->ns; k++) {
        const pt_dl_mode *m = &r->modes[k];
        int real_mode = m->im == 0.0;
        if (!(m->im > 0.0) && !(real_mode && m->re != 0.0)) continue;
        if (real_mode)
            snprintf(labels[n], sizeof labels[n], "real mode, tau %.3g s", m->time_constant_s);
        else
            snprintf(labels[n], sizeof labels[n], "%.3g Hz, zeta %.3f", m->freq_hz, m->damping_ratio);
        s[n] = (pt_plot_series){x, r->shapes + (size_t)k * (size_t)ni, ni, labels[n], PT_PLOT_LINE, 0};
        n++;
    }
    if (n == 0 || ni < 2) return CLI_OK; /* one inertia: no shape to draw */
    pt_plot_spec sp = {0};
    sp.title = "Mode shapes (speeds referred to the engine)";
    sp.y_label = "relative speed";
    sp.series = s;
    sp.n_series = n;
    sp.x_categories = cats;
    sp.n_categories = ni;
    sp.x_min = 0.5;
    sp.x_max = ni + 0.5;
    return cli_write_plot(dir, "mode_shapes", &sp);
}

static int write_frf(const dl_run *r, const char *dir)
{
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_strbuf_append(&sb, "f_hz,magnitude,phase_deg\n");
    for (int p = 0; p < r->n_f; p++) pt_strbuf_printf(&sb, "%.17g,%.17g,%.17g\n", r->f_hz[p], r->mag[p], r->phase[p]);
    int rc = cli_write_output(dir, "frf.csv", &sb);
    pt_strbuf_free(&sb);
    if (rc != CLI_OK) return rc;
    /* Bode: the magnitude in dB and the phase over log10 of the frequency */
    double *lf = pt_malloc(2 * (size_t)r->n_f * sizeof *lf);
    if (!lf) return cli_out_of_memory();
    double *db = lf + r->n_f;
    for (int p = 0; p < r->n_f; p++) {
        lf[p] = log10(r->f_hz[p]);
        db[p] = r->mag[p] > 0.0 ? 20.0 * log10(r->mag[p]) : -400.0;
    }
    char title[160];
    snprintf(title, sizeof title, "Bode plot: %s to %s", pt_dl_input_name(r->frf_in), pt_dl_output_name(r->frf_out));
    pt_plot_series s[2] = {{lf, db, r->n_f, NULL, PT_PLOT_LINE, 0}, {lf, r->phase, r->n_f, NULL, PT_PLOT_LINE, 0}};
    const int panel[2] = {0, 1};
    const char *const labels[2] = {"magnitude [dB]", "phase [deg]"};
    pt_plot_spec sp = {0};
    sp.title = title;
    sp.x_label = "log10 frequency [Hz]";
    sp.series = s;
    sp.n_series = 2;
    sp.n_panels = 2;
    sp.series_panel = panel;
    sp.panel_labels = labels;
    rc = cli_write_plot(dir, "bode", &sp);
    pt_free(lf);
    return rc;
}

/* a response's rows (ROW_WIDTH) as STEM.csv and the plot STEM */
static int write_response(const double *rows, long n_rows, const char *dir, const char *stem, const char *title)
{
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_strbuf_append(&sb, "time_s,shaft_torque_nm,vehicle_accel_mps2,engine_speed_radps,vehicle_speed_mps,jerk_mps3\n");
    for (long i = 0; i < n_rows; i++) {
        const double *row = rows + (size_t)i * ROW_WIDTH;
        pt_strbuf_printf(&sb, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", row[0], row[1], row[2], row[3], row[4], row[5]);
    }
    char csv[64];
    snprintf(csv, sizeof csv, "%s.csv", stem);
    int rc = cli_write_output(dir, csv, &sb);
    pt_strbuf_free(&sb);
    if (rc != CLI_OK || n_rows < 2) return rc;
    int n = (int)n_rows;
    double *cols = pt_malloc(4 * (size_t)n * sizeof *cols);
    if (!cols) return cli_out_of_memory();
    for (int k = 0; k < 4; k++)
        for (int i = 0; i < n; i++) cols[(size_t)k * (size_t)n + (size_t)i] = rows[(size_t)i * ROW_WIDTH + (size_t)k];
    pt_plot_series s[3] = {{cols, cols + n, n, NULL, PT_PLOT_LINE, 0},
                           {cols, cols + 2 * (size_t)n, n, NULL, PT_PLOT_LINE, 0},
                           {cols, cols + 3 * (size_t)n, n, NULL, PT_PLOT_LINE, 0}};
    const int panel[3] = {0, 1, 2};
    const char *const labels[3] = {"shaft torque [N m]", "acceleration [m/s^2]", "engine speed [rad/s]"};
    pt_plot_spec sp = {0};
    sp.title = title;
    sp.x_label = "time [s]";
    sp.series = s;
    sp.n_series = 3;
    sp.n_panels = 3;
    sp.series_panel = panel;
    sp.panel_labels = labels;
    rc = cli_write_plot(dir, stem, &sp);
    pt_free(cols);
    return rc;
}

static int write_tip(const dl_run *r, const char *dir)
{
    char title[128];
    snprintf(title, sizeof title, "Tip-in: %.4g N m %s%s", r->tip_nm, r->ramp_s > 0.0 ? "ramp" : "step",
             r->backlash_rad > 0.0 ? ", shaft backlash" : "");
    int rc = write_response(r->rows, r->n_rows, dir, "tip_in", title);
    if (rc != CLI_OK || !r->bump) return rc;
    snprintf(title, sizeof title, "Road bump: %.4g N %s over %.4g s%s", r->bump_n, r->bump_shape, r->bump_s,
             r->backlash_rad > 0.0 ? ", shaft backlash" : "");
    return write_response(r->brows, r->n_brows, dir, "bump", title);
}

static int write_engage(const dl_run *r, const char *dir)
{
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_strbuf_append(&sb, "time_s,shaft_torque_nm,vehicle_accel_mps2,engine_speed_radps,vehicle_speed_mps,"
                          "clutch_slip_radps,clutch_torque_nm\n");
    for (long i = 0; i < r->n_erows; i++) {
        const double *row = r->erows + (size_t)i * EROW_WIDTH;
        pt_strbuf_printf(&sb, "%.17g", row[0]);
        for (int k = 1; k < EROW_WIDTH; k++) pt_strbuf_printf(&sb, ",%.17g", row[k]);
        pt_strbuf_append(&sb, "\n");
    }
    int rc = cli_write_output(dir, "engage.csv", &sb);
    pt_strbuf_free(&sb);
    if (rc != CLI_OK || r->n_erows < 2) return rc;
    int n = (int)r->n_erows;
    double *cols = pt_malloc(5 * (size_t)n * sizeof *cols);
    if (!cols) return cli_out_of_memory();
    static const int pick[5] = {0, 1, 2, 5, 6}; /* time, shaft torque, accel, slip, clutch torque */
    for (int k = 0; k < 5; k++)
        for (int i = 0; i < n; i++) cols[(size_t)k * (size_t)n + (size_t)i] = r->erows[(size_t)i * EROW_WIDTH + (size_t)pick[k]];
    pt_plot_series s[4] = {{cols, cols + n, n, "shaft", PT_PLOT_LINE, 0},
                           {cols, cols + 4 * (size_t)n, n, "clutch", PT_PLOT_LINE, 0},
                           {cols, cols + 2 * (size_t)n, n, NULL, PT_PLOT_LINE, 0},
                           {cols, cols + 3 * (size_t)n, n, NULL, PT_PLOT_LINE, 0}};
    const int panel[4] = {0, 0, 1, 2};
    const char *const labels[3] = {"torque [N m]", "acceleration [m/s^2]", "clutch slip [rad/s]"};
    char title[160];
    snprintf(title, sizeof title, "Clutch engagement: %.4g N m clutch%s, lock-up %.3g s", r->eng.clutch_torque_nm,
             r->eng.ramp_s > 0.0 ? " (ramped)" : "", r->er.lockup_time_s);
    pt_plot_spec sp = {0};
    sp.title = title;
    sp.x_label = "time [s]";
    sp.series = s;
    sp.n_series = 4;
    sp.n_panels = 3;
    sp.series_panel = panel;
    sp.panel_labels = labels;
    rc = cli_write_plot(dir, "engage", &sp);
    pt_free(cols);
    return rc;
}

/* --export-mechanics: the tip-in network (or with --engage the engagement's) as a model file of
 * `ptsim mechanics`, checked to load back before it is written */
static int export_mechanics(const dl_run *r, const char *path, double t_end_s)
{
    pt_mech_net *net = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st =
        r->engage ? pt_dl_engage_net(r->dl, &r->eng, &net, &diag) : pt_dl_mech_net(r->dl, r->backlash_rad, &net, &diag);
    if (st != PT_OK) return cli_fail(&diag, st == PT_ERR_NO_MEMORY ? CLI_RUN_FAILED : CLI_BAD_INPUT);
    char names[6][PT_BG_NAME_MAX + 8];
    const char *outs[6];
    int n = 0;
    const char *first = r->engage ? "engine" : pt_dl_inertia_name(r->dl, 0), *last = pt_dl_inertia_name(r->dl, r->ni - 1);
    if (pt_dl_get_kind(r->dl) == PT_DL_SHAFT || pt_dl_get_kind(r->dl) == PT_DL_FULL) snprintf(names[n++], sizeof names[0], "shaft.tau");
    snprintf(names[n++], sizeof names[0], "%s.a", last);
    snprintf(names[n++], sizeof names[0], "%s.w", first);
    snprintf(names[n++], sizeof names[0], "%s.w", last);
    if (r->engage) {
        snprintf(names[n++], sizeof names[0], "clutch.w_rel");
        snprintf(names[n++], sizeof names[0], "clutch.tau");
    }
    for (int i = 0; i < n; i++) outs[i] = names[i];
    char title[160];
    snprintf(title, sizeof title, "driveline %s, gear %d: %s", pt_dl_kind_name(pt_dl_get_kind(r->dl)), pt_dl_gear(r->dl) + 1,
             r->engage ? "clutch engagement" : (r->backlash_rad > 0.0 ? "tip-in with shaft backlash" : "tip-in"));
    pt_mech_write_opts wo = pt_mech_write_opts_default();
    wo.name = title;
    wo.description = "written by ptsim driveline --export-mechanics; deviations from the operating point";
    wo.t_end_s = t_end_s;
    wo.dt_out_s = t_end_s / 2000.0;
    wo.rel_tol = r->engage ? r->eng.rel_tol : 1e-8;
    wo.abs_tol = r->engage ? r->eng.abs_tol : 1e-10;
    wo.outputs = outs;
    wo.n_outputs = n;
    char *text = NULL;
    size_t len = 0;
    st = pt_mech_write(net, &wo, &text, &len, &diag);
    pt_mech_net_destroy(net);
    if (st != PT_OK) return cli_fail(&diag, CLI_RUN_FAILED);
    /* it must load back: parse and compile it */
    pt_mech_doc *doc = NULL;
    pt_mech_model *mm = NULL;
    st = pt_io_mech_parse(text, len, path, ".", &doc, &diag);
    if (st == PT_OK) st = pt_mech_doc_model(doc, &mm, &diag);
    pt_mech_model_destroy(mm);
    pt_mech_doc_destroy(doc);
    int rc = CLI_OK;
    if (st != PT_OK) {
        rc = st == PT_ERR_NO_MEMORY ? cli_out_of_memory() : cli_fail(&diag, CLI_RUN_FAILED);
    } else {
        char dir[4096];
        const char *slash = strrchr(path, '/');
        snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path) : 1, slash ? path : ".");
        if (slash && slash == path) snprintf(dir, sizeof dir, "/");
        if (pt_io_write_file(dir, slash ? slash + 1 : path, text, len, &diag) != PT_OK) rc = cli_fail(&diag, CLI_RUN_FAILED);
    }
    pt_free(text);
    return rc;
}

/* ---- the summary -------------------------------------------------------------------------- */

/* obj[key] = the list v[n]; the list freed when obj is NULL or cannot take it (out of memory) */
static void add_array(cJSON *obj, const char *key, const double *v, int n)
{
    cJSON *item = cli_json_array(v, n);
    if (item && !(obj && cJSON_AddItemToObject(obj, key, item))) cJSON_Delete(item);
}

/* obj[key] = v when known, null otherwise (not settled, not locked) */
static void number_or_null(cJSON *obj, const char *key, double v, int known)
{
    if (known)
        cli_json_number(obj, key, v);
    else
        cJSON_AddNullToObject(obj, key);
}

static int print_json(const dl_run *r, const cli_common *c, const char *model_name, double speed_kmh)
{
    const pt_bg_model *bg = pt_dl_bg_model(r->dl);
    int ni = r->ni;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "model", model_name);
    cJSON_AddNumberToObject(o, "gear", pt_dl_gear(r->dl) + 1);
    cli_json_number(o, "overall_ratio", pt_dl_overall_ratio(r->dl));
    cli_json_number(o, "speed_kmh", speed_kmh);
    cli_json_number(o, "road_resistance_nspm", pt_dl_road_resistance_nspm(r->dl));
    cli_json_number(o, "gear_efficiency", pt_dl_efficiency(r->dl));
    cJSON *st = cJSON_AddArrayToObject(o, "states");
    for (int i = 0; i < r->ns && st; i++) cJSON_AddItemToArray(st, cJSON_CreateString(pt_bg_model_state_name(bg, i)));
    cJSON *in = cJSON_AddArrayToObject(o, "inertias");
    for (int i = 0; i < ni && in; i++) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "name", pt_dl_inertia_name(r->dl, i));
        cli_json_number(e, "value", pt_dl_inertia_value(r->dl, i));
        cli_json_number(e, "speed_ratio", pt_dl_inertia_speed_ratio(r->dl, i));
        cJSON_AddItemToArray(in, e);
    }
    cJSON *fn = cJSON_AddArrayToObject(o, "natural_frequencies_hz");
    cJSON *zr = cJSON_AddArrayToObject(o, "damping_ratios");
    cJSON *ms = cJSON_AddArrayToObject(o, "mode_shapes");
    cJSON *ev = cJSON_AddArrayToObject(o, "eigenvalues");
    for (int k = 0; k < r->ns && fn && zr && ms && ev; k++) {
        const pt_dl_mode *m = &r->modes[k];
        cJSON *e = cJSON_CreateObject();
        cli_json_number(e, "re", m->re);
        cli_json_number(e, "im", m->im);
        if (m->im == 0.0) cli_json_number(e, "time_constant_s", m->time_constant_s);
        cJSON_AddItemToArray(ev, e);
        if (!(m->im > 0.0)) continue; /* one entry per oscillating pair */
        cJSON_AddItemToArray(fn, cli_json_value(m->freq_hz));
        cJSON_AddItemToArray(zr, cli_json_value(m->damping_ratio));
        cJSON *shape = cJSON_CreateObject();
        cli_json_number(shape, "freq_hz", m->freq_hz);
        cli_json_number(shape, "damping_ratio", m->damping_ratio);
        cJSON *sh = cJSON_AddObjectToObject(shape, "shape");
        for (int i = 0; i < ni && sh; i++) cli_json_number(sh, pt_dl_inertia_name(r->dl, i), r->shapes[k * ni + i]);
        cJSON_AddItemToArray(ms, shape);
    }
    cJSON *f = cJSON_AddObjectToObject(o, "frf");
    cJSON_AddStringToObject(f, "input", pt_dl_input_name(r->frf_in));
    cJSON_AddStringToObject(f, "output", pt_dl_output_name(r->frf_out));
    add_array(f, "f_hz", r->f_hz, r->n_f);
    add_array(f, "magnitude", r->mag, r->n_f);
    add_array(f, "phase_deg", r->phase, r->n_f);
    cli_json_number(o, "tip_in_nm", r->tip_nm);
    cli_json_number(o, "ramp_s", r->ramp_s);
    cli_json_number(o, "backlash_rad", r->backlash_rad);
    cli_json_number(o, "peak_shaft_torque_nm", r->tip.peak_shaft_torque_nm);
    cli_json_number(o, "final_shaft_torque_nm", r->tip.final_shaft_torque_nm);
    cli_json_number(o, "overshoot_pct", r->tip.overshoot_pct);
    number_or_null(o, "settling_time_s", r->tip.settling_time_s, r->tip.settled);
    cJSON_AddBoolToObject(o, "settled", r->tip.settled);
    cli_json_number(o, "peak_jerk_mps3", r->tip.peak_jerk_mps3);
    if (r->bump) {
        cJSON *b = cJSON_AddObjectToObject(o, "bump");
        cJSON_AddStringToObject(b, "shape", r->bump_shape);
        cli_json_number(b, "force_n", r->bump_n);
        cli_json_number(b, "duration_s", r->bump_s);
        cli_json_number(b, "peak_shaft_torque_nm", r->br.peak_shaft_torque_nm);
        cli_json_number(b, "peak_dynamic_torque_nm", r->br.peak_dynamic_torque_nm);
        number_or_null(b, "settling_time_s", r->br.settling_time_s, r->br.settled);
        cJSON_AddBoolToObject(b, "settled", r->br.settled);
        cli_json_number(b, "peak_accel_mps2", r->br.peak_accel_mps2);
        cli_json_number(b, "peak_jerk_mps3", r->br.peak_jerk_mps3);
    }
    if (r->engage) {
        cJSON *e = cJSON_AddObjectToObject(o, "engage");
        cli_json_number(e, "slip_speed_radps", r->eng.slip_speed_radps);
        cli_json_number(e, "engine_torque_nm", r->eng.engine_torque_nm);
        cli_json_number(e, "clutch_torque_nm", r->eng.clutch_torque_nm);
        cli_json_number(e, "clutch_ramp_s", r->eng.ramp_s);
        cJSON_AddBoolToObject(e, "locked", r->er.locked);
        number_or_null(e, "lockup_time_s", r->er.lockup_time_s, r->er.locked);
        cli_json_number(e, "slip_energy_j", r->er.slip_energy_j);
        cli_json_number(e, "peak_shaft_torque_nm", r->er.peak_shaft_torque_nm);
        cli_json_number(e, "peak_jerk_mps3", r->er.peak_jerk_mps3);
    }
    return cli_emit_json(o, c);
}

static void print_text(const dl_run *r, const char *path, const char *model_name, double speed_kmh, int modes)
{
    const pt_bg_model *bg = pt_dl_bg_model(r->dl);
    int ni = r->ni;
    printf("%s: driveline model %s, gear %d (overall ratio %.4g), linearised at %.4g km/h (road %.4g N s/m)\n",
           cli_esc(path), model_name, pt_dl_gear(r->dl) + 1, pt_dl_overall_ratio(r->dl), speed_kmh,
           pt_dl_road_resistance_nspm(r->dl));
    if (pt_dl_efficiency(r->dl) != 1.0)
        printf("gear efficiency %.5g (linearised in drive; the inertias behind the gear are their equivalents / eta)\n",
               pt_dl_efficiency(r->dl));
    printf("inertias:");
    for (int i = 0; i < ni; i++)
        printf(" %s %.5g %s%s", pt_dl_inertia_name(r->dl, i), pt_dl_inertia_value(r->dl, i),
               i == ni - 1 ? "kg" : "kg m^2", i + 1 < ni ? "," : "");
    printf("\nstates (%d):", r->ns);
    for (int i = 0; i < r->ns; i++) printf(" %s", pt_bg_model_state_name(bg, i));
    printf("\nmodes:\n");
    for (int k = 0; k < r->ns; k++) {
        const pt_dl_mode *m = &r->modes[k];
        if (m->im < 0.0) continue;
        if (m->im == 0.0)
            printf("  real   %.6g 1/s%s", m->re, m->re != 0.0 ? "" : " (free rigid-body motion)");
        else
            printf("  %8.4f Hz  zeta %.4f", m->freq_hz, m->damping_ratio);
        if (m->im == 0.0 && m->re != 0.0) printf("  time constant %.5g s", m->time_constant_s);
        if (modes && ni > 1) {
            printf("  shape:");
            for (int i = 0; i < ni; i++) printf(" %s %+.4f", pt_dl_inertia_name(r->dl, i), r->shapes[k * ni + i]);
        }
        printf("\n");
    }
    /* the FRF at a handful of its points */
    printf("frf %s -> %s (%d points, %.4g to %.4g Hz):\n", pt_dl_input_name(r->frf_in), pt_dl_output_name(r->frf_out),
           r->n_f, r->f_hz[0], r->f_hz[r->n_f - 1]);
    int step = r->n_f > 8 ? (r->n_f - 1) / 8 : 1;
    for (int p = 0; p < r->n_f; p += step) printf("  %10.4g Hz  |H| %-12.6g phase %8.2f deg\n", r->f_hz[p], r->mag[p], r->phase[p]);
    printf("tip-in %.4g N m %s%s:\n", r->tip_nm, r->ramp_s > 0.0 ? "ramp" : "step",
           r->backlash_rad > 0.0 ? " (mechanics engine, shaft backlash)" : "");
    printf("  peak shaft torque %.6g N m, final (quasi-static) %.6g N m, overshoot %.4g %%\n",
           r->tip.peak_shaft_torque_nm, r->tip.final_shaft_torque_nm, r->tip.overshoot_pct);
    if (r->tip.settled)
        printf("  settling time (2 %%) %.4g s, peak jerk %.5g m/s^3\n", r->tip.settling_time_s, r->tip.peak_jerk_mps3);
    else
        printf("  not settled within 2 %% by %.4g s (a longer --t-end-s), peak jerk %.5g m/s^3\n",
               r->tip.settling_time_s, r->tip.peak_jerk_mps3);
    if (r->bump) {
        printf("road bump %.4g N %s over %.4g s:\n  peak shaft torque %.6g N m (dynamic part %.6g N m), peak "
               "acceleration %.5g m/s^2, peak jerk %.5g m/s^3\n",
               r->bump_n, r->bump_shape, r->bump_s, r->br.peak_shaft_torque_nm, r->br.peak_dynamic_torque_nm,
               r->br.peak_accel_mps2, r->br.peak_jerk_mps3);
        if (r->br.settled)
            printf("  settling time (2 %% of the dynamic peak) %.4g s\n", r->br.settling_time_s);
        else
            printf("  not settled within 2 %% of the dynamic peak by %.4g s (a longer --t-end-s)\n", r->br.settling_time_s);
    }
    if (r->engage) {
        printf("clutch engagement (mechanics engine): %.4g rad/s of slip, clutch %.4g N m%s, engine %.4g N m:\n",
               r->eng.slip_speed_radps, r->eng.clutch_torque_nm, r->eng.ramp_s > 0.0 ? " (ramped)" : "",
               r->eng.engine_torque_nm);
        if (r->er.locked)
            printf("  lock-up at %.5g s, slip energy %.6g J", r->er.lockup_time_s, r->er.slip_energy_j);
        else
            printf("  not locked by the end, slip energy %.6g J", r->er.slip_energy_j);
        printf(", peak shaft torque %.6g N m, peak jerk %.5g m/s^3\n", r->er.peak_shaft_torque_nm, r->er.peak_jerk_mps3);
    }
}

/* 1 when the option was given (a value 0 can then be told from the default) */
static int has_option(int argc, char **argv, const char *name)
{
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], name) == 0 || (strncmp(argv[i], name, strlen(name)) == 0 && argv[i][strlen(name)] == '='))
            return 1;
    return 0;
}

static int resolve_frf(dl_run *r, const char *spec)
{
    const char *colon = strchr(spec, ':');
    if (!colon) return dl_usage("--frf: expected INPUT:OUTPUT (got '%s')", cli_esc(spec));
    char in[64];
    size_t len = (size_t)(colon - spec);
    snprintf(in, sizeof in, "%.*s", (int)(len < sizeof in ? len : sizeof in - 1), spec);
    if (pt_dl_input_from_name(in, &r->frf_in) != PT_OK)
        return dl_usage("--frf: unknown input '%s' (expected engine_torque or road_load)", cli_esc(in));
    if (pt_dl_output_from_name(colon + 1, &r->frf_out) != PT_OK)
        return dl_usage("--frf: unknown output '%s' (expected shaft_torque, vehicle_accel, engine_speed or "
                               "vehicle_speed)",
                               cli_esc(colon + 1));
    return CLI_OK;
}

int cmd_driveline(int argc, char **argv)
{
    const char *model_name = "full", *frf = "engine_torque:shaft_torque";
    int gear = 1, points = 200, modes = 0, tyre = 0, efficiency = 0;
    double speed_kmh = 20.0, f_min = 0.1, f_max = 100.0, tip_nm = 50.0, ramp_s = 0.1, t_end = 2.0, backlash = 0.0;
    int engage = 0;
    double engine_rpm = 0.0, engage_torque = 50.0, clutch_nm = 0.0, clutch_ramp = 0.0;
    const char *export_path = NULL, *bump_shape = "half-sine";
    double bump_n = 0.0, bump_s = 0.1;
    cli_option opts[] = {
        {"--model", OPT_STRING, &model_name, "rigid|clutch|shaft|full", "the driveline model (default full)", NULL},
        {"--gear", OPT_INT, &gear, "N", "the gear in use, 1 = first (default 1)", NULL},
        {"--speed-kmh", OPT_DOUBLE, &speed_kmh, "V", "operating speed where the road load is linearised (default 20)",
         NULL},
        {"--tyre", OPT_FLAG, &tyre, NULL, "the tyre's longitudinal slip as a resistance between wheels and body", NULL},
        {"--efficiency", OPT_FLAG, &efficiency, NULL,
         "the gears' efficiency from the vehicle file, linearised in drive (default: lossless gears)", NULL},
        {"--modes", OPT_FLAG, &modes, NULL, "print each mode's shape (the JSON always has them)", NULL},
        {"--frf", OPT_STRING, &frf, "IN:OUT",
         "frequency response, IN engine_torque|road_load, OUT shaft_torque|vehicle_accel|engine_speed|vehicle_speed "
         "(default engine_torque:shaft_torque)",
         NULL},
        {"--f-min-hz", OPT_DOUBLE, &f_min, "F", "lowest frequency of the response (default 0.1)", NULL},
        {"--f-max-hz", OPT_DOUBLE, &f_max, "F", "highest frequency of the response (default 100)", NULL},
        {"--points", OPT_INT, &points, "N", "frequencies, logarithmically spaced (default 200)", NULL},
        {"--tip-in-nm", OPT_DOUBLE, &tip_nm, "T", "engine torque change of the tip-in, negative for a tip-out (default 50)",
         NULL},
        {"--ramp-s", OPT_DOUBLE, &ramp_s, "R", "the torque rises over R seconds; 0 is a step (default 0.1)", NULL},
        {"--t-end-s", OPT_DOUBLE, &t_end, "T", "length of the tip-in simulation (default 2)", NULL},
        {"--backlash-rad", OPT_DOUBLE, &backlash, "B",
         "total backlash of the drive shaft: the tip-in runs on the mechanics engine (shaft or full model)", NULL},
        {"--engage", OPT_FLAG, &engage, NULL,
         "also simulate a clutch engagement (friction clutch, stick-slip) on the mechanics engine", NULL},
        {"--engine-rpm", OPT_DOUBLE, &engine_rpm, "N", "engine speed at the start of the engagement (default 1500, or 500 above the gearbox input's "
         "when that turns faster)", NULL},
        {"--engine-torque-nm", OPT_DOUBLE, &engage_torque, "T",
         "engine torque during the engagement, above the steady drive's (default 50)", NULL},
        {"--clutch-torque-nm", OPT_DOUBLE, &clutch_nm, "T",
         "the clutch's sliding torque (default: the vehicle's clutch capacity)", NULL},
        {"--clutch-ramp-s", OPT_DOUBLE, &clutch_ramp, "R",
         "the clutch's normal force rises over R seconds; 0 engages at once (default 0)", NULL},
        {"--bump-n", OPT_DOUBLE, &bump_n, "F",
         "also simulate a road bump: a force F at the tyres resisting the motion (0: none; default 0)", NULL},
        {"--bump-s", OPT_DOUBLE, &bump_s, "D", "the bump's duration (default 0.1)", NULL},
        {"--bump-shape", OPT_STRING, &bump_shape, "half-sine|pulse", "the bump's shape (default half-sine)", NULL},
        {"--export-mechanics", OPT_STRING, &export_path, "FILE.yaml",
         "write the tip-in network (with --engage the engagement's) as a model file of ptsim mechanics", NULL},
    };
    static const cli_command_info info = {
        "driveline",
        "VEHICLE.yaml [--model rigid|clutch|shaft|full] [--gear N] [--speed-kmh V] [--tyre] [--efficiency] [--modes] "
        "[--frf IN:OUT --f-min-hz A --f-max-hz B --points N] [--tip-in-nm T [--ramp-s R] [--t-end-s T]] "
        "[--backlash-rad B] [--engage [--engine-rpm N] [--engine-torque-nm T] [--clutch-torque-nm T] "
        "[--clutch-ramp-s R]] [--bump-n F [--bump-s D] [--bump-shape half-sine|pulse]] [--export-mechanics FILE.yaml] [--json] [--out DIR]",
        "Driveline dynamics: torsional modes, frequency response and tip-in of the vehicle's driveline in one gear.",
        "The driveline is built from the vehicle file as a bond graph (docs/driveline.md): rigid\n"
        "(one inertia: the vehicle with the mass factor), clutch (the clutch torsional damper\n"
        "between engine and gearbox), shaft (the drive-shaft compliance) or full (both), with the\n"
        "road load linearised at --speed-kmh. Every quantity is a deviation from that steady state.\n"
        "The text gives the modes (natural frequency, damping ratio; real modes with their time\n"
        "constant), the frequency response and the tip-in figures: the peak shaft torque, its\n"
        "overshoot over the quasi-static one, the 2 % settling time and the peak jerk. --out writes\n"
        "summary.json, modes.csv and mode_shapes (.svg, .png), frf.csv and bode (.svg, .png),\n"
        "tip_in.csv and tip_in (.svg, .png). --engage adds a clutch engagement simulated with\n"
        "friction on the mechanics engine (lock-up time, slip energy, peak shaft torque and jerk;\n"
        "engage.csv and engage (.svg, .png)). --bump-n adds the response to a road bump through the\n"
        "linear model (bump.csv and bump (.svg, .png)).",
        1, 1};
    cli_common c;
    int rc = cli_parse(argc, argv, &info, opts, (int)(sizeof opts / sizeof opts[0]), &c);
    if (rc) return rc;
    pt_dl_opts o = pt_dl_opts_default();
    if (pt_dl_kind_from_name(model_name, &o.kind) != PT_OK)
        return dl_usage("--model: unknown model '%s' (expected rigid, clutch, shaft or full)", cli_esc(model_name));
    if (!(speed_kmh >= 0.0) || !isfinite(speed_kmh) || speed_kmh > 500.0)
        return dl_usage("--speed-kmh: out of range (got %g, expected 0 to 500)", speed_kmh);
    if (tyre && !(speed_kmh > 0.0))
        return dl_usage("--speed-kmh: --tyre needs a moving vehicle (got %g, expected > 0)", speed_kmh);
    if (!(f_min > 0.0) || !isfinite(f_min)) return dl_usage("--f-min-hz: must be positive (got %g, expected > 0)", f_min);
    if (!(f_max > f_min) || !isfinite(f_max))
        return dl_usage("--f-max-hz: must exceed --f-min-hz (got %g, expected > %g)", f_max, f_min);
    if (points < 2 || points > 100000) return dl_usage("--points: out of range (got %d, expected 2..100000)", points);
    if (!isfinite(tip_nm)) return dl_usage("--tip-in-nm: must be finite (got %g)", tip_nm);
    if (!(ramp_s >= 0.0) || !isfinite(ramp_s)) return dl_usage("--ramp-s: must be >= 0 (got %g, expected >= 0)", ramp_s);
    if (!(t_end > 0.0) || !(t_end <= 1000.0))
        return dl_usage("--t-end-s: out of range (got %g, expected > 0 and <= 1000)", t_end);
    if (!(backlash >= 0.0) || !isfinite(backlash) || backlash > 1.0)
        return dl_usage("--backlash-rad: out of range (got %g, expected 0 to 1)", backlash);
    if (backlash > 0.0 && o.kind != PT_DL_SHAFT && o.kind != PT_DL_FULL)
        return dl_usage("--backlash-rad: the backlash sits in the drive shaft: use --model shaft or full");
    if (export_path && !engage && o.kind != PT_DL_SHAFT && o.kind != PT_DL_FULL)
        return dl_usage("--export-mechanics: the tip-in network needs a compliant drive shaft: use --model shaft or "
                        "full, or --engage");
    if (export_path && !*export_path) return dl_usage("--export-mechanics: needs a file name");
    pt_dl_bump_shape shape = PT_DL_BUMP_HALF_SINE;
    if (strcmp(bump_shape, "pulse") == 0)
        shape = PT_DL_BUMP_PULSE;
    else if (strcmp(bump_shape, "half-sine") != 0)
        return dl_usage("--bump-shape: unknown shape '%s' (expected half-sine or pulse)", cli_esc(bump_shape));
    if (!isfinite(bump_n) || fabs(bump_n) > 1e7) return dl_usage("--bump-n: out of range (got %g, expected |F| <= 1e7)", bump_n);
    if (!(bump_s > 0.0) || !(bump_s <= 100.0))
        return dl_usage("--bump-s: out of range (got %g, expected > 0 and <= 100)", bump_s);
    if (!(engine_rpm >= 0.0) || !(engine_rpm <= 20000.0) || (engine_rpm == 0.0 && has_option(argc, argv, "--engine-rpm")))
        return dl_usage("--engine-rpm: out of range (got %g, expected > 0 and <= 20000)", engine_rpm);
    if (!isfinite(engage_torque)) return dl_usage("--engine-torque-nm: must be finite (got %g)", engage_torque);
    if (!(clutch_nm >= 0.0) || !isfinite(clutch_nm))
        return dl_usage("--clutch-torque-nm: must be positive (got %g, expected > 0)", clutch_nm);
    if (!(clutch_ramp >= 0.0) || !(clutch_ramp <= 100.0))
        return dl_usage("--clutch-ramp-s: out of range (got %g, expected 0 to 100)", clutch_ramp);
    dl_run r;
    memset(&r, 0, sizeof r);
    if ((rc = resolve_frf(&r, frf)) != CLI_OK) return rc;

    pt_vehicle_doc *doc = NULL;
    pt_model *model = NULL;
    pt_dl *dl = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    if ((rc = cli_load_model(c.positional[0], &c, &doc, &model)) != CLI_OK) return rc;
    int n_gears = pt_model_gear_count(model);
    if (n_gears > 0 && (gear < 1 || gear > n_gears)) {
        rc = dl_usage("--gear: out of range (got %d, expected 1 to %d)", gear, n_gears);
        goto done;
    }
    o.gear = gear - 1;
    o.speed_mps = speed_kmh * PT_MPS_PER_KMH;
    o.tyre_slip = tyre;
    o.efficiency = efficiency;
    o.engine_torque = pt_signal_def_default(ramp_s > 0.0 ? PT_SIGNAL_RAMP : PT_SIGNAL_STEP);
    o.engine_torque.height = tip_nm;
    if (ramp_s > 0.0) o.engine_torque.duration_s = ramp_s;
    r.tip_nm = tip_nm, r.ramp_s = ramp_s, r.backlash_rad = backlash;
    r.engage = engage;
    r.bump = bump_n != 0.0, r.bump_n = bump_n, r.bump_s = bump_s, r.bump_shape = bump_shape;
    if (engage) {
        r.eng = pt_dl_engage_opts_default();
        /* the gearbox input turns at n v / r at the operating speed: the engine's slip above it */
        double n_all = pt_model_overall_ratio(model, o.gear), radius = pt_model_def(model)->tyres.rolling_radius_m;
        double w_in = radius > 0.0 ? n_all * o.speed_mps / radius : 0.0;
        if (engine_rpm == 0.0) engine_rpm = fmax(1500.0, pt_radps_to_rpm(w_in) + 500.0);
        r.eng.slip_speed_radps = pt_rpm_to_radps(engine_rpm) - w_in;
        if (!(r.eng.slip_speed_radps > 0.0)) {
            rc = dl_usage("--engine-rpm: the engine must turn faster than the gearbox input (got %g, expected > %.5g "
                          "at %g km/h in gear %d)",
                          engine_rpm, pt_radps_to_rpm(w_in), speed_kmh, gear);
            goto done;
        }
        r.eng.engine_torque_nm = engage_torque;
        r.eng.ramp_s = clutch_ramp;
        r.eng.backlash_rad = backlash;
        r.eng.t_end_s = t_end;
        r.eng.dt_out_s = t_end / 2000.0;
        if (clutch_nm > 0.0) {
            r.eng.clutch_torque_nm = clutch_nm;
        } else {
            /* the vehicle's clutch (sized from the engine when the file gives none) */
            pt_clutch_engage_opts co = pt_clutch_engage_opts_default();
            co.gear = o.gear;
            pt_clutch_network cn;
            if (pt_clutch_network_setup(model, &co, &cn, &diag) != PT_OK) {
                pt_vehicle_doc_locate(doc, &diag);
                rc = cli_fail(&diag, CLI_BAD_INPUT);
                goto done;
            }
            r.eng.clutch_torque_nm = cn.capacity_nm;
        }
    }

    if (pt_dl_create(model, &o, &dl, &diag) != PT_OK) {
        pt_vehicle_doc_locate(doc, &diag);
        rc = cli_fail(&diag, CLI_BAD_INPUT);
        goto done;
    }
    r.dl = dl;
    r.ns = pt_dl_state_count(dl);
    r.ni = pt_dl_inertia_count(dl);
    if (r.ns > DL_MAX_STATES) {
        rc = dl_usage("%d states exceed the command's %d", r.ns, DL_MAX_STATES);
        goto done_dl;
    }
    if (pt_dl_modes(dl, r.modes, r.shapes, &diag) != PT_OK) {
        rc = cli_fail(&diag, CLI_RUN_FAILED);
        goto done_dl;
    }
    r.n_f = points;
    r.f_hz = pt_malloc(3 * (size_t)points * sizeof *r.f_hz);
    pt_dl_tip_opts to = pt_dl_tip_opts_default();
    to.t_end_s = t_end;
    to.dt_out_s = t_end / 2000.0;
    to.backlash_rad = backlash;
    r.cap_rows = (long)floor(to.t_end_s / to.dt_out_s + 1e-9) + 2;
    r.rows = pt_malloc((size_t)r.cap_rows * ROW_WIDTH * sizeof *r.rows);
    if (r.bump) r.brows = pt_malloc((size_t)r.cap_rows * ROW_WIDTH * sizeof *r.brows);
    if (engage) {
        r.cap_erows = (long)floor(r.eng.t_end_s / r.eng.dt_out_s + 1e-9) + 2;
        r.erows = pt_malloc((size_t)r.cap_erows * EROW_WIDTH * sizeof *r.erows);
    }
    if (!r.f_hz || !r.rows || (engage && !r.erows) || (r.bump && !r.brows)) {
        rc = cli_out_of_memory();
        goto done_dl;
    }
    r.mag = r.f_hz + points, r.phase = r.mag + points;
    for (int p = 0; p < points; p++) r.f_hz[p] = f_min * pow(f_max / f_min, (double)p / (double)(points - 1));
    if (pt_dl_frf(dl, r.frf_in, r.frf_out, r.f_hz, points, r.mag, r.phase, &diag) != PT_OK ||
        pt_dl_tip_in(dl, &to, on_row, &r, &r.tip, &diag) != PT_OK) {
        rc = cli_fail(&diag, CLI_RUN_FAILED);
        goto done_dl;
    }
    if (r.bump) {
        /* the same driveline with the engine torque held and the bump in the road load */
        double bt[PT_DL_BUMP_POINTS], by[PT_DL_BUMP_POINTS];
        pt_dl_opts bo = o;
        bo.engine_torque = pt_signal_def_default(PT_SIGNAL_CONSTANT);
        bo.road_load = pt_dl_bump_signal(shape, bump_n, bump_s, 0.0, bt, by);
        pt_dl *bdl = NULL;
        pt_status bst = pt_dl_create(model, &bo, &bdl, &diag);
        if (bst == PT_OK) bst = pt_dl_bump(bdl, &to, on_bump_row, &r, &r.br, &diag);
        pt_dl_destroy(bdl);
        if (bst != PT_OK) {
            rc = cli_fail(&diag, CLI_RUN_FAILED);
            goto done_dl;
        }
    }
    if (engage && pt_dl_engage(dl, &r.eng, on_engage_row, &r, &r.er, &diag) != PT_OK) {
        pt_vehicle_doc_locate(doc, &diag);
        rc = cli_fail(&diag, diag.status == PT_ERR_SOLVER || diag.status == PT_ERR_NO_MEMORY ? CLI_RUN_FAILED : CLI_BAD_INPUT);
        goto done_dl;
    }
    if (export_path && (rc = export_mechanics(&r, export_path, t_end)) != CLI_OK) goto done_dl;
    if (c.out_dir) {
        rc = write_modes(&r, c.out_dir);
        if (rc == CLI_OK) rc = write_frf(&r, c.out_dir);
        if (rc == CLI_OK) rc = write_tip(&r, c.out_dir);
        if (rc == CLI_OK && engage) rc = write_engage(&r, c.out_dir);
    }
    if (rc == CLI_OK && (c.json || c.out_dir)) rc = print_json(&r, &c, model_name, speed_kmh);
    if (rc == CLI_OK && !c.json && c.out_dir) rc = cli_outputs_commit();
    if (rc == CLI_OK && !c.json) {
        print_text(&r, c.positional[0], model_name, speed_kmh, modes);
        if (c.out_dir)
            printf("wrote %s/summary.json, modes.csv, %sfrf.csv, bode (.svg, .png), tip_in.csv, tip_in (.svg, .png)%s\n",
                   cli_esc(c.out_dir), r.ni > 1 ? "mode_shapes (.svg, .png), " : "",
                   engage ? ", engage.csv, engage (.svg, .png)" : "");
        if (c.out_dir && r.bump) printf("wrote %s/bump.csv, bump (.svg, .png)\n", cli_esc(c.out_dir));
    }
done_dl:
    pt_free(r.f_hz);
    pt_free(r.rows);
    pt_free(r.erows);
    pt_free(r.brows);
    pt_dl_destroy(dl);
done:
    pt_model_destroy(model);
    pt_vehicle_doc_destroy(doc);
    return rc;
}
