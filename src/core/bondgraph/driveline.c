/* driveline.c - the driveline of a vehicle model in one gear as a bond graph (book chapter 6,
 * MODELS 6.1-6.3; docs/driveline.md).
 *
 * Positions p = 0..3: engine, gearbox input, wheels, body, with the inertias J_e
 * (engine.inertia_kgm2), J_g (the component layer's gear inertia: clutch disc, gearbox, gear),
 * J_w (the component layer's wheel-side inertia: wheels, axles, propeller shaft through the
 * final drive) and the mass m, turning at k_p times the engine speed: k = 1, 1, 1/n, r/n (n the
 * overall ratio, r the rolling radius). Couplings sit between p-1 and p at position p's speed:
 * the clutch damper (k_c, c_c; p = 1), the drive shaft (k_s, c_s; p = 2) and the tyre's slip
 * (p = 3: a force C_x (w r - v) / v0, a resistance C_x / v0 with C_x = slip_stiffness F_z of
 * the driven axle). Positions between two couplings the model has form one section, lumped at
 * the speed of its last position: J = sum J_p (k_p / k_last)^2, so the rigid model is m times
 * the mass factor (pt_model_mass_factor; a unit test holds the two equal).
 *
 * The graph: per section a 1-junction w_NAME with its I; the engine torque an Se (through a TF
 * of modulus k_last when the first section is not at engine speed); per coupling a 0-junction
 * t_NAME (its effort the coupling torque) between TFs of the speed ratios (f2 = n f1), with a
 * 1-junction dw_NAME carrying C (1/k) and R (c), or the tyre's R alone; on the last section the
 * road load's resistance dF/dv = B + 2 C v0 and the road-load input (an Se through a TF of -1,
 * so a positive input resists). The outputs are combinations of bond-graph outputs: the body's
 * acceleration its I's effort / m; the engine speed the first I's flow / k; the shaft torque
 * t_shaft's effort, or inside a rigid section n (T_in - J_up dw_g/dt) with T_in the section's
 * driving torque (engine or clutch) and J_up its inertia up to the gearbox.
 */
#include "pt/pt_driveline.h"

#include "../components/components_inline.h"
#include "lsim_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_component.h"
#include "pt/pt_perf.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DL_POS 4
enum { POS_ENGINE = 0, POS_GEARBOX, POS_WHEELS, POS_BODY };
static const char *const pos_names[DL_POS] = {"engine", "gearbox", "wheels", "vehicle"};
static const char *const coupling_names[DL_POS] = {"", "clutch", "shaft", "tyre"};
static const char *const kind_names[PT_DL_KIND_COUNT_] = {"rigid", "clutch", "shaft", "full"};
static const char *const input_names[PT_DL_INPUT_COUNT_] = {"engine_torque", "road_load"};
static const char *const output_names[PT_DL_OUTPUT_COUNT_] = {"shaft_torque", "vehicle_accel", "engine_speed",
                                                              "vehicle_speed"};

#define DL_BASE_OUTPUTS 5 /* bond-graph outputs the four are combined from */

typedef struct dl_section {
    char name[16];
    int first, last;   /* positions */
    double value;      /* lumped inertia at the speed of `last` (kg m^2, or kg for the body) */
    double ratio;      /* k_last */
} dl_section;

struct pt_dl {
    pt_dl_kind kind;
    int gear, tyre_slip;
    double speed_mps, n, radius_m, road_nspm;
    double m_eff_kg; /* mass times the mass factor (the rigid model's inertia; the equivalent one
                      * with a gear efficiency) */
    double eta;      /* the gears' linearised efficiency (1: lossless) */
    double j[DL_POS], k[DL_POS];
    double j_disc; /* the clutch disc's inertia (part of j[POS_GEARBOX]; the engagement's disc) */
    int coupled[DL_POS];        /* 1: a coupling between p-1 and p */
    double stiffness[DL_POS];   /* N m/rad (0 for the tyre) */
    double damping[DL_POS];     /* N m s/rad; the tyre's N s/m */
    int n_sec;
    dl_section sec[DL_POS];
    pt_signal_def torque, road; /* the two inputs' signals (tables: copies in tables) */
    double *tables;
    pt_bg_model *bg;
    int ns;
    int in_col[PT_DL_INPUT_COUNT_]; /* the bond graph's input index of each input */
    double *a, *b, *c, *d;          /* one block */
    pt_bg_output *xout;             /* the states as outputs (p or q), for the simulation */
};

/* ---- names -------------------------------------------------------------------------------- */

static pt_status find_name(const char *name, const char *const *names, int n, int *out)
{
    for (int i = 0; name && i < n; i++)
        if (strcmp(name, names[i]) == 0) {
            *out = i;
            return PT_OK;
        }
    return PT_ERR_UNKNOWN_KEY;
}

pt_status pt_dl_kind_from_name(const char *name, pt_dl_kind *kind)
{
    int i = 0;
    pt_status st = find_name(name, kind_names, PT_DL_KIND_COUNT_, &i);
    if (st == PT_OK) *kind = (pt_dl_kind)i;
    return st;
}

pt_status pt_dl_input_from_name(const char *name, pt_dl_input *input)
{
    int i = 0;
    pt_status st = find_name(name, input_names, PT_DL_INPUT_COUNT_, &i);
    if (st == PT_OK) *input = (pt_dl_input)i;
    return st;
}

pt_status pt_dl_output_from_name(const char *name, pt_dl_output *output)
{
    int i = 0;
    pt_status st = find_name(name, output_names, PT_DL_OUTPUT_COUNT_, &i);
    if (st == PT_OK) *output = (pt_dl_output)i;
    return st;
}

const char *pt_dl_kind_name(pt_dl_kind kind) { return kind >= 0 && kind < PT_DL_KIND_COUNT_ ? kind_names[kind] : "?"; }
const char *pt_dl_input_name(pt_dl_input input)
{
    return input >= 0 && input < PT_DL_INPUT_COUNT_ ? input_names[input] : "?";
}
const char *pt_dl_output_name(pt_dl_output output)
{
    return output >= 0 && output < PT_DL_OUTPUT_COUNT_ ? output_names[output] : "?";
}

pt_dl_opts pt_dl_opts_default(void)
{
    pt_dl_opts o;
    memset(&o, 0, sizeof o);
    o.kind = PT_DL_RIGID;
    o.gear = 0;
    o.speed_mps = 20.0 * PT_MPS_PER_KMH;
    o.tyre_slip = 0;
    o.engine_torque = pt_signal_def_default(PT_SIGNAL_CONSTANT);
    o.road_load = pt_signal_def_default(PT_SIGNAL_CONSTANT);
    return o;
}

/* ---- parameters from the model ------------------------------------------------------------ */

static pt_status need_positive(double v, const char *field, const char *why, pt_diag *diag)
{
    if (v > 0.0 && isfinite(v)) return PT_OK;
    /* no offending value: the file may simply not give the key (the reason says what needs it) */
    return pt_diag_fail(diag, PT_ERR_MISSING, field, why, "> 0");
}

/* The gears' efficiency linearised at the operating point, from the component layer's
 * transfer (pt_driveline_output_nm): the slope dT_out/dT_in at the steady input torque T0 (the
 * road load's at the operating speed, driving: T0 >= 0) by a secant inside the drive branch,
 * exact for its piecewise-linear laws (efficiency: eta_d; loss torque: 1 - f). A loss that
 * depends on speed (the loss model's c w_in) would be a resistance the linear model leaves out:
 * refused. */
static pt_status linear_efficiency(const pt_model *model, const pt_dl_opts *o, double n, double radius_m,
                                   double *eta, pt_diag *diag)
{
    double roll = 0.0, aero = 0.0, grade = 0.0;
    pt_model_road_load(model, o->speed_mps, 0.0, &roll, &aero, &grade);
    double t0 = fmax(0.0, (roll + aero + grade) * radius_m / n), w0 = n * o->speed_mps / radius_m;
    double h = fmax(1.0, t0) * 1e-3;
    double y0 = pt_driveline_output_nm(model, o->gear, t0, w0), y1 = pt_driveline_output_nm(model, o->gear, t0 + h, w0);
    double yw = pt_driveline_output_nm(model, o->gear, t0, w0 + 1.0);
    if (yw != y0)
        return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "transmission.loss_nms_per_rad",
                            "the linear model takes a torque-proportional gear loss, not a speed-dependent one", "0");
    *eta = (y1 - y0) / h;
    if (!(*eta > 0.0 && *eta <= 1.0 + 1e-12))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "transmission.efficiency",
                                  "the linearised gear efficiency must lie in (0, 1]", *eta, "(0, 1]");
    if (*eta > 1.0) *eta = 1.0;
    return PT_OK;
}

static pt_status parameters(pt_dl *dl, const pt_model *model, const pt_dl_opts *o, pt_diag *diag)
{
    const pt_vehicle_def *d = pt_model_def(model);
    const pt_transmission_def *t = &d->transmission;
    if (!pt_model_has_engine(model) || pt_model_gear_count(model) < 1)
        return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "transmission.gear_ratios",
                            "the driveline models need an engine and a geared transmission", NULL);
    if (o->gear < 0 || o->gear >= t->n_gears)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "gear", "no such gear", o->gear + 1.0,
                                  "1 to the number of gear_ratios");
    if (!(o->speed_mps >= 0.0) || !isfinite(o->speed_mps))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "speed_mps", "must be finite and >= 0", o->speed_mps,
                                  ">= 0");
    if (o->kind < 0 || o->kind >= PT_DL_KIND_COUNT_)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "model", "unknown driveline model", "rigid|clutch|shaft|full");
    dl->kind = o->kind;
    dl->gear = o->gear;
    dl->tyre_slip = o->tyre_slip != 0;
    dl->speed_mps = o->speed_mps;
    dl->n = pt_model_overall_ratio(model, o->gear);
    dl->radius_m = d->tyres.rolling_radius_m;
    dl->j[POS_ENGINE] = d->engine.inertia_kgm2;
    dl->j[POS_GEARBOX] = pti_gear_inertia_kgm2(t, o->gear);
    dl->j_disc = t->clutch_inertia_kgm2;
    dl->j[POS_WHEELS] = pti_wheel_side_inertia_kgm2(d, t->final_drive_ratio);
    dl->j[POS_BODY] = d->body.mass_kg;
    dl->k[POS_ENGINE] = 1.0;
    dl->k[POS_GEARBOX] = 1.0;
    dl->k[POS_WHEELS] = 1.0 / dl->n;
    dl->k[POS_BODY] = dl->radius_m / dl->n;
    dl->m_eff_kg = d->body.mass_kg * pt_model_mass_factor(model, o->gear);
    /* the road load linearised at v0 */
    double ra, rb, rc;
    pt_model_road_load_coefficients(model, &ra, &rb, &rc);
    dl->road_nspm = rb + 2.0 * rc * o->speed_mps;
    if (dl->road_nspm < 0.0) dl->road_nspm = 0.0; /* a falling road load is not a source here */
    dl->eta = 1.0;
    if (o->efficiency) {
        pt_status se = linear_efficiency(model, o, dl->n, dl->radius_m, &dl->eta, diag);
        if (se != PT_OK) return se;
    }

    int clutch = o->kind == PT_DL_CLUTCH || o->kind == PT_DL_FULL;
    int shaft = o->kind == PT_DL_SHAFT || o->kind == PT_DL_FULL;
    pt_status st = PT_OK;
    if (clutch) {
        dl->coupled[1] = 1;
        dl->stiffness[1] = d->driveline.clutch_stiffness_nm_per_rad;
        dl->damping[1] = d->driveline.clutch_damping_nms_per_rad;
        st = need_positive(dl->stiffness[1], "driveline.clutch_stiffness_nm_per_rad",
                           "the clutch and full models need the clutch damper's stiffness", diag);
        if (st == PT_OK)
            st = need_positive(dl->j[POS_ENGINE], "engine.inertia_kgm2", "a compliant clutch needs the engine's inertia",
                               diag);
        if (st == PT_OK)
            st = need_positive(dl->j[POS_GEARBOX], "transmission.gearbox_inertia_kgm2",
                               "a compliant clutch needs an inertia behind it (gearbox, clutch or gear inertias)", diag);
    }
    if (st == PT_OK && shaft) {
        dl->coupled[2] = 1;
        dl->stiffness[2] = d->driveline.shaft_stiffness_nm_per_rad;
        dl->damping[2] = d->driveline.shaft_damping_nms_per_rad;
        st = need_positive(dl->stiffness[2], "driveline.shaft_stiffness_nm_per_rad",
                           "the shaft and full models need the drive shaft's stiffness", diag);
    }
    if (st == PT_OK && dl->tyre_slip) {
        if (!(o->speed_mps > 0.0))
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "speed_mps",
                                      "the tyre's slip resistance C_x / v needs a moving vehicle", o->speed_mps, "> 0");
        double aero = 0.0;
        pt_model_road_load(model, o->speed_mps, 0.0, NULL, &aero, NULL);
        double cx = d->tyres.slip_stiffness * pt_driven_axle_load(model, 0.0, 0.0, aero);
        dl->coupled[3] = 1;
        dl->damping[3] = cx / o->speed_mps;
        st = need_positive(dl->j[POS_WHEELS], "tyres.wheels_inertia_kgm2", "the tyre's slip needs the wheels' inertia",
                           diag);
    }
    if (st != PT_OK) return st;
    if (o->kind == PT_DL_SHAFT && !(dl->j[POS_ENGINE] + dl->j[POS_GEARBOX] > 0.0))
        return need_positive(0.0, "engine.inertia_kgm2", "a compliant shaft needs an inertia before it", diag);
    if (dl->eta != 1.0) {
        /* a gear of efficiency eta passes eta of the torque on: seen from the engine every
         * impedance behind it (inertias, stiffnesses, dampings, the road) is 1 / eta larger, the
         * speeds unchanged; the equivalent lossless network carries those, and the torques behind
         * the gear are eta times its efforts (docs/driveline.md, "Gear efficiency") */
        double s = 1.0 / dl->eta;
        dl->m_eff_kg += (s - 1.0) * (dl->j[POS_BODY] + dl->j[POS_WHEELS] / (dl->radius_m * dl->radius_m));
        for (int p = POS_WHEELS; p < DL_POS; p++) dl->j[p] *= s, dl->stiffness[p] *= s, dl->damping[p] *= s;
    }

    /* the sections */
    dl->n_sec = 0;
    for (int p = 0; p < DL_POS; p++) {
        if (p == 0 || dl->coupled[p]) {
            dl_section *s = &dl->sec[dl->n_sec++];
            s->first = p;
        }
        dl->sec[dl->n_sec - 1].last = p;
    }
    for (int s = 0; s < dl->n_sec; s++) {
        dl_section *sc = &dl->sec[s];
        sc->ratio = dl->k[sc->last];
        sc->value = 0.0;
        for (int p = sc->first; p <= sc->last; p++) {
            double kr = dl->k[p] / sc->ratio;
            sc->value += dl->j[p] * kr * kr;
        }
        const char *name = sc->last == POS_BODY ? pos_names[POS_BODY] : pos_names[sc->first];
        snprintf(sc->name, sizeof sc->name, "%s", name);
    }
    return PT_OK;
}

/* ---- the bond graph ----------------------------------------------------------------------- */

typedef struct builder {
    pt_bg_graph *g;
    pt_diag *diag;
    pt_status st;
} builder;

static int el(builder *bl, pt_bg_kind kind, const char *name, double parameter)
{
    if (bl->st != PT_OK) return -1;
    pt_bg_element_def d = pt_bg_element_def_default(kind);
    d.name = name;
    d.parameter = parameter;
    int k = -1;
    bl->st = pt_bg_add_element(bl->g, &d, &k, bl->diag);
    return k;
}

static int el_source(builder *bl, const char *name, const pt_signal_def *signal)
{
    /* the field of a bad signal: the option that gave it */
    if (bl->st != PT_OK) return -1;
    pt_bg_element_def d = pt_bg_element_def_default(PT_BG_SE);
    d.name = name;
    d.input = *signal;
    int k = -1;
    bl->st = pt_bg_add_element(bl->g, &d, &k, bl->diag);
    if (bl->st != PT_OK) pt_diag_prefix_field(bl->diag, name);
    return k;
}

static void bond(builder *bl, int from, int to)
{
    if (bl->st == PT_OK) bl->st = pt_bg_add_bond(bl->g, from, to, NULL, bl->diag);
}

/* from -> (a TF of modulus ratio when it is not 1) -> to */
static void bond_ratio(builder *bl, int from, int to, double ratio, const char *tf_name)
{
    if (ratio == 1.0) {
        bond(bl, from, to);
        return;
    }
    int tf = el(bl, PT_BG_TF, tf_name, ratio);
    bond(bl, from, tf);
    bond(bl, tf, to);
}

static void build_graph(const pt_dl *dl, builder *bl)
{
    char name[PT_BG_NAME_MAX];
    int w[DL_POS];
    int te = el_source(bl, input_names[PT_DL_IN_ENGINE_TORQUE], &dl->torque);
    for (int s = 0; s < dl->n_sec; s++) {
        snprintf(name, sizeof name, "w_%s", dl->sec[s].name);
        w[s] = el(bl, PT_BG_J1, name, 0.0);
        bond(bl, w[s], el(bl, PT_BG_I, dl->sec[s].name, dl->sec[s].value));
    }
    bond_ratio(bl, te, w[0], dl->sec[0].ratio, "engine_ratio");
    for (int s = 1; s < dl->n_sec; s++) {
        int p = dl->sec[s].first;
        const char *cn = coupling_names[p];
        snprintf(name, sizeof name, "t_%s", cn);
        int t = el(bl, PT_BG_J0, name, 0.0);
        snprintf(name, sizeof name, "%s_in", cn);
        bond_ratio(bl, w[s - 1], t, dl->k[p] / dl->sec[s - 1].ratio, name);
        if (dl->stiffness[p] > 0.0) {
            snprintf(name, sizeof name, "dw_%s", cn);
            int dw = el(bl, PT_BG_J1, name, 0.0);
            bond(bl, t, dw);
            snprintf(name, sizeof name, "%s_spring", cn);
            bond(bl, dw, el(bl, PT_BG_C, name, 1.0 / dl->stiffness[p]));
            snprintf(name, sizeof name, "%s_damper", cn);
            bond(bl, dw, el(bl, PT_BG_R, name, dl->damping[p]));
        } else {
            snprintf(name, sizeof name, "%s_slip", cn);
            bond(bl, t, el(bl, PT_BG_R, name, dl->damping[p]));
        }
        snprintf(name, sizeof name, "%s_out", cn);
        bond_ratio(bl, t, w[s], dl->sec[s].ratio / dl->k[p], name);
    }
    int last = w[dl->n_sec - 1];
    bond(bl, last, el(bl, PT_BG_R, "road", dl->road_nspm / dl->eta));
    int rl = el_source(bl, input_names[PT_DL_IN_ROAD_LOAD], &dl->road);
    bond_ratio(bl, rl, last, -dl->eta, "road_sign"); /* the force / eta behind the gear */
}

/* the bond-graph outputs and the weights that combine them into the three outputs */
static pt_status output_rows(const pt_dl *dl, pt_bg_output *base, double w[PT_DL_OUTPUT_COUNT_][DL_BASE_OUTPUTS],
                             pt_diag *diag)
{
    char name[PT_BG_NAME_MAX + 4];
    const dl_section *body = &dl->sec[dl->n_sec - 1], *first = &dl->sec[0];
    memset(w, 0, sizeof(double) * PT_DL_OUTPUT_COUNT_ * DL_BASE_OUTPUTS);
    snprintf(name, sizeof name, "%s.e", body->name);
    pt_status st = pt_bg_model_output(dl->bg, name, &base[0], diag);
    w[PT_DL_OUT_VEHICLE_ACCEL][0] = 1.0 / body->value;
    snprintf(name, sizeof name, "%s.f", first->name);
    if (st == PT_OK) st = pt_bg_model_output(dl->bg, name, &base[1], diag);
    w[PT_DL_OUT_ENGINE_SPEED][1] = 1.0 / first->ratio;
    snprintf(name, sizeof name, "%s.f", body->name);
    if (st == PT_OK) st = pt_bg_model_output(dl->bg, name, &base[4], diag);
    w[PT_DL_OUT_VEHICLE_SPEED][4] = 1.0;
    if (dl->coupled[POS_WHEELS]) {
        if (st == PT_OK) st = pt_bg_model_output(dl->bg, "t_shaft.e", &base[2], diag);
        w[PT_DL_OUT_SHAFT_TORQUE][2] = dl->eta;
        base[3] = base[2];
        return st;
    }
    /* the shaft inside a rigid section S: n (T_in - J_up dw_g/dt), dw_g/dt = (k_g / k_S) a_S */
    int s = 0;
    while (dl->sec[s].last < POS_WHEELS) s++;
    const dl_section *sc = &dl->sec[s];
    double j_up = 0.0;
    for (int p = sc->first; p <= POS_GEARBOX; p++) j_up += dl->j[p];
    snprintf(name, sizeof name, "%s.e", sc->first == POS_ENGINE ? input_names[PT_DL_IN_ENGINE_TORQUE] : "t_clutch");
    if (st == PT_OK) st = pt_bg_model_output(dl->bg, name, &base[2], diag);
    snprintf(name, sizeof name, "%s.e", sc->name);
    if (st == PT_OK) st = pt_bg_model_output(dl->bg, name, &base[3], diag);
    w[PT_DL_OUT_SHAFT_TORQUE][2] = dl->eta * dl->n;
    w[PT_DL_OUT_SHAFT_TORQUE][3] = -dl->eta * dl->n * j_up * (dl->k[POS_GEARBOX] / sc->ratio) / sc->value;
    return st;
}

static pt_status linearise(pt_dl *dl, pt_diag *diag)
{
    int n = dl->ns, ni = pt_bg_model_input_count(dl->bg);
    size_t nn = (size_t)n, m = (size_t)ni, nu = PT_DL_INPUT_COUNT_, no = PT_DL_OUTPUT_COUNT_;
    pt_bg_output base[DL_BASE_OUTPUTS];
    double w[PT_DL_OUTPUT_COUNT_][DL_BASE_OUTPUTS];
    pt_status st = output_rows(dl, base, w, diag);
    if (st != PT_OK) return st;
    /* the bond graph's matrices over the base outputs (scratch), then ours */
    double *ab = pt_calloc(nn * nn + nn * m + (size_t)DL_BASE_OUTPUTS * (nn + m) + 1, sizeof *ab);
    dl->a = pt_calloc(nn * nn + nn * nu + no * (nn + nu) + 1, sizeof *dl->a);
    if (!ab || !dl->a) {
        pt_free(ab);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    double *bb = ab + nn * nn, *cb = bb + nn * m, *db = cb + DL_BASE_OUTPUTS * nn;
    st = pt_bg_model_linear(dl->bg, base, DL_BASE_OUTPUTS, ab, bb, cb, db, diag);
    if (st == PT_OK) {
        /* a; b with the inputs in pt_dl_input order; c = W C, d = W D */
        dl->b = dl->a + nn * nn;
        dl->c = dl->b + nn * nu;
        dl->d = dl->c + no * nn;
        memcpy(dl->a, ab, nn * nn * sizeof *ab);
        for (size_t i = 0; i < nn; i++)
            for (size_t u = 0; u < nu; u++) dl->b[i * nu + u] = bb[i * m + (size_t)dl->in_col[u]];
        for (size_t o = 0; o < no; o++)
            for (size_t q = 0; q < DL_BASE_OUTPUTS; q++) {
                if (w[o][q] == 0.0) continue;
                for (size_t i = 0; i < nn; i++) dl->c[o * nn + i] += w[o][q] * cb[q * nn + i];
                for (size_t u = 0; u < nu; u++) dl->d[o * nu + u] += w[o][q] * db[q * m + (size_t)dl->in_col[u]];
            }
    }
    pt_free(ab);
    return st;
}

pt_status pt_dl_create(const pt_model *model, const pt_dl_opts *opts, pt_dl **out, pt_diag *diag)
{
    if (!model || !opts || !out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "needs a model, options and out", NULL);
    *out = NULL;
    pt_dl *dl = pt_calloc(1, sizeof *dl);
    if (!dl) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    dl->torque = opts->engine_torque;
    dl->road = opts->road_load;
    /* the tables of the signals: copies the driveline owns (the breaks of the exact route) */
    size_t nt = (dl->torque.kind == PT_SIGNAL_TABLE && dl->torque.n_points > 0 ? (size_t)dl->torque.n_points : 0);
    size_t nr = (dl->road.kind == PT_SIGNAL_TABLE && dl->road.n_points > 0 ? (size_t)dl->road.n_points : 0);
    if (nt + nr > 0) {
        if ((nt && (!dl->torque.table_t_s || !dl->torque.table_y)) || (nr && (!dl->road.table_t_s || !dl->road.table_y))) {
            pt_free(dl);
            return pt_diag_fail(diag, PT_ERR_INVALID_ARG, nt ? "engine_torque" : "road_load", "a table needs its points", NULL);
        }
        dl->tables = pt_malloc(2 * (nt + nr) * sizeof *dl->tables);
        if (!dl->tables) {
            pt_free(dl);
            return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        }
        double *q = dl->tables;
        if (nt) {
            memcpy(q, dl->torque.table_t_s, nt * sizeof *q), memcpy(q + nt, dl->torque.table_y, nt * sizeof *q);
            dl->torque.table_t_s = q, dl->torque.table_y = q + nt, q += 2 * nt;
        }
        if (nr) {
            memcpy(q, dl->road.table_t_s, nr * sizeof *q), memcpy(q + nr, dl->road.table_y, nr * sizeof *q);
            dl->road.table_t_s = q, dl->road.table_y = q + nr;
        }
    }
    pt_status st = parameters(dl, model, opts, diag);
    builder bl = {NULL, diag, PT_OK};
    if (st == PT_OK) st = pt_bg_graph_create(&bl.g, diag);
    if (st == PT_OK) {
        build_graph(dl, &bl);
        st = bl.st;
    }
    if (st == PT_OK) st = pt_bg_model_create(bl.g, &dl->bg, diag);
    pt_bg_graph_destroy(bl.g);
    if (st == PT_OK && !pt_bg_model_has_equations(dl->bg))
        st = pt_diag_fail(diag, PT_ERR_SOLVER, "model", "the driveline graph has storage in derivative causality", NULL);
    if (st == PT_OK) {
        dl->ns = pt_bg_model_state_count(dl->bg);
        for (int u = 0; u < PT_DL_INPUT_COUNT_; u++) dl->in_col[u] = pt_bg_model_find_input(dl->bg, input_names[u]);
        dl->xout = pt_malloc(((size_t)dl->ns + 1) * sizeof *dl->xout);
        if (!dl->xout) st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    if (st == PT_OK) {
        for (int i = 0; i < dl->ns; i++) {
            int e = pt_bg_model_state_element(dl->bg, i);
            dl->xout[i].element = e;
            dl->xout[i].quantity = pt_bg_model_element_kind(dl->bg, e) == PT_BG_I ? PT_BG_Q_P : PT_BG_Q_Q;
        }
        st = linearise(dl, diag);
    }
    if (st != PT_OK) {
        pt_dl_destroy(dl);
        return st;
    }
    *out = dl;
    return PT_OK;
}

void pt_dl_destroy(pt_dl *dl)
{
    if (!dl) return;
    pt_bg_model_destroy(dl->bg);
    pt_free(dl->a);
    pt_free(dl->xout);
    pt_free(dl->tables);
    pt_free(dl);
}

/* ---- accessors ---------------------------------------------------------------------------- */

pt_dl_kind pt_dl_get_kind(const pt_dl *dl) { return dl->kind; }
int pt_dl_gear(const pt_dl *dl) { return dl->gear; }
double pt_dl_overall_ratio(const pt_dl *dl) { return dl->n; }
const pt_bg_model *pt_dl_bg_model(const pt_dl *dl) { return dl->bg; }
int pt_dl_state_count(const pt_dl *dl) { return dl->ns; }
int pt_dl_inertia_count(const pt_dl *dl) { return dl->n_sec; }
const char *pt_dl_inertia_name(const pt_dl *dl, int k) { return k >= 0 && k < dl->n_sec ? dl->sec[k].name : ""; }
double pt_dl_inertia_value(const pt_dl *dl, int k) { return k >= 0 && k < dl->n_sec ? dl->sec[k].value : 0.0; }
double pt_dl_inertia_speed_ratio(const pt_dl *dl, int k) { return k >= 0 && k < dl->n_sec ? dl->sec[k].ratio : 0.0; }
double pt_dl_road_resistance_nspm(const pt_dl *dl) { return dl->road_nspm; }
double pt_dl_efficiency(const pt_dl *dl) { return dl->eta; }
const double *pt_dl_a(const pt_dl *dl) { return dl->a; }
const double *pt_dl_b(const pt_dl *dl) { return dl->b; }
const double *pt_dl_c(const pt_dl *dl) { return dl->c; }
const double *pt_dl_d(const pt_dl *dl) { return dl->d; }

/* ---- analyses ----------------------------------------------------------------------------- */

pt_status pt_dl_modes(const pt_dl *dl, pt_dl_mode *modes, double *shapes, pt_diag *diag)
{
    int n = dl->ns;
    size_t nn = (size_t)n;
    double *work = pt_malloc((2 * nn * nn + 2 * nn + 1) * sizeof *work);
    if (!work) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    double *vr = work, *vi = vr + nn * nn, *re = vi + nn * nn, *im = re + nn;
    pt_status st = pt_bg_eigenvectors(n, dl->a, re, im, vr, vi, diag);
    if (st == PT_OK) {
        for (size_t k = 0; k < nn; k++) {
            pt_dl_mode *md = &modes[k];
            md->re = re[k], md->im = im[k];
            pt_bg_mode(re[k], im[k], &md->freq_hz, &md->damping_ratio);
            md->time_constant_s = im[k] == 0.0 && re[k] != 0.0 ? -1.0 / re[k] : 0.0;
            if (!shapes) continue;
            /* each inertia's speed p / J referred to the engine (/ k), relative to the largest */
            double *row = shapes + k * (size_t)dl->n_sec;
            double zr[DL_POS], zi[DL_POS], big = -1.0;
            int ib = 0;
            for (int s = 0; s < dl->n_sec; s++) zr[s] = zi[s] = 0.0;
            for (int i = 0, s = 0; i < n; i++) {
                int e = pt_bg_model_state_element(dl->bg, i);
                if (pt_bg_model_element_kind(dl->bg, e) != PT_BG_I) continue;
                double f = 1.0 / (dl->sec[s].value * dl->sec[s].ratio);
                zr[s] = vr[(size_t)i * nn + k] * f, zi[s] = vi[(size_t)i * nn + k] * f;
                double mod = hypot(zr[s], zi[s]);
                if (mod > big) big = mod, ib = s;
                s++;
            }
            double br = zr[ib], bi = zi[ib], b2 = br * br + bi * bi;
            for (int s = 0; s < dl->n_sec; s++) row[s] = b2 > 0.0 ? (zr[s] * br + zi[s] * bi) / b2 : 0.0;
        }
    }
    pt_free(work);
    return st;
}

pt_status pt_dl_frf(const pt_dl *dl, pt_dl_input input, pt_dl_output output, const double *f_hz, int n_points,
                    double *magnitude, double *phase_deg, pt_diag *diag)
{
    if (input < 0 || input >= PT_DL_INPUT_COUNT_ || output < 0 || output >= PT_DL_OUTPUT_COUNT_)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "frf", "unknown input or output", NULL);
    return pt_bg_frf(dl->ns, PT_DL_INPUT_COUNT_, dl->a, dl->b, dl->c, dl->d, (int)input, (int)output, f_hz, n_points,
                     magnitude, phase_deg, diag);
}

/* ---- tip-in ------------------------------------------------------------------------------- */

pt_dl_tip_opts pt_dl_tip_opts_default(void)
{
    pt_dl_tip_opts o;
    memset(&o, 0, sizeof o);
    o.t_end_s = 2.0;
    o.dt_out_s = 1e-3;
    o.rel_tol = 1e-8;
    o.abs_tol = 1e-10;
    return o;
}

typedef struct tip_run {
    const pt_dl *dl;
    pt_dl_record_fn record;
    void *user;
    double *torque, *t_qs; /* per row: the shaft torque and the quasi-static one */
    long n, cap;
    double peak_jerk, a_prev, t_prev, dt;
    double peak_accel; /* of the largest modulus, with its sign */
} tip_run;

/* du/dt of the engine torque signal (a ramp's slope inside it; a step's jump is not counted) */
static double signal_rate(const pt_signal_def *s, double t_s)
{
    if (s->kind == PT_SIGNAL_RAMP && t_s > s->start_s && t_s < s->start_s + s->duration_s)
        return s->height / s->duration_s;
    if (s->kind == PT_SIGNAL_TABLE)
        for (int i = 0; i + 1 < s->n_points; i++)
            if (t_s > s->table_t_s[i] && t_s < s->table_t_s[i + 1])
                return (s->table_y[i + 1] - s->table_y[i]) / (s->table_t_s[i + 1] - s->table_t_s[i]);
    return 0.0;
}

/* the inputs at t in pt_dl_input order */
static void dl_inputs(const pt_dl *dl, double t_s, double *u)
{
    double ub[8] = {0};
    pt_bg_model_inputs(dl->bg, t_s, ub);
    for (int k = 0; k < PT_DL_INPUT_COUNT_; k++) u[k] = ub[dl->in_col[k]];
}

/* the rigid driveline's shaft torque at engine torque te and vehicle speed v (pt_dl_tip_result) */
static double quasi_static_nm(const pt_dl *dl, double te_nm, double f_road_n, double v_mps)
{
    double a = (dl->n * te_nm / dl->radius_m - (f_road_n + dl->road_nspm * v_mps) / dl->eta) / dl->m_eff_kg;
    return dl->eta * dl->n * (te_nm - (dl->j[POS_ENGINE] + dl->j[POS_GEARBOX]) * dl->n * a / dl->radius_m);
}

static int tip_row(tip_run *r, double t_s, const double *y, double jerk)
{
    if (r->n < r->cap) {
        double u[PT_DL_INPUT_COUNT_];
        dl_inputs(r->dl, t_s, u);
        r->torque[r->n] = y[PT_DL_OUT_SHAFT_TORQUE];
        r->t_qs[r->n] = quasi_static_nm(r->dl, u[PT_DL_IN_ENGINE_TORQUE], u[PT_DL_IN_ROAD_LOAD], y[PT_DL_OUT_VEHICLE_SPEED]);
        r->n++;
    }
    if (fabs(jerk) > r->peak_jerk) r->peak_jerk = fabs(jerk);
    if (fabs(y[PT_DL_OUT_VEHICLE_ACCEL]) > fabs(r->peak_accel)) r->peak_accel = y[PT_DL_OUT_VEHICLE_ACCEL];
    return r->record ? r->record(r->user, t_s, y, jerk) : 0;
}

/* the outputs y = C x + D u and the jerk C_a (A x + B u) + D_a du/dt at state x and time t */
static int linear_row(tip_run *r, double t_s, const double *x)
{
    const pt_dl *dl = r->dl;
    size_t n = (size_t)dl->ns;
    double u[PT_DL_INPUT_COUNT_], y[PT_DL_OUTPUT_COUNT_];
    dl_inputs(dl, t_s, u);
    for (int o = 0; o < PT_DL_OUTPUT_COUNT_; o++) {
        double v = 0.0;
        for (size_t i = 0; i < n; i++) v += dl->c[(size_t)o * n + i] * x[i];
        for (int k = 0; k < PT_DL_INPUT_COUNT_; k++) v += dl->d[o * PT_DL_INPUT_COUNT_ + k] * u[k];
        y[o] = v;
    }
    const double *ca = dl->c + (size_t)PT_DL_OUT_VEHICLE_ACCEL * n;
    const double *da = dl->d + PT_DL_OUT_VEHICLE_ACCEL * PT_DL_INPUT_COUNT_;
    double jerk = da[PT_DL_IN_ENGINE_TORQUE] * signal_rate(&dl->torque, t_s) + da[PT_DL_IN_ROAD_LOAD] * signal_rate(&dl->road, t_s);
    for (size_t i = 0; i < n; i++) {
        if (ca[i] == 0.0) continue;
        double xd = 0.0;
        for (size_t j = 0; j < n; j++) xd += dl->a[i * n + j] * x[j];
        for (int k = 0; k < PT_DL_INPUT_COUNT_; k++) xd += dl->b[i * PT_DL_INPUT_COUNT_ + (size_t)k] * u[k];
        jerk += ca[i] * xd;
    }
    return tip_row(r, t_s, y, jerk);
}

/* the bond graph's simulation hands over the states (p, q) as its outputs */
static int bg_row(void *user, double t_s, const double *x) { return linear_row(user, t_s, x); }

/* the most breaks signal_breaks gives a signal before t_end */
static size_t signal_break_cap(const pt_signal_def *s, double t_end_s)
{
    if (s->kind == PT_SIGNAL_TABLE) return (size_t)(s->n_points > 0 ? s->n_points : 0);
    if (s->kind == PT_SIGNAL_PULSE && s->period_s > 0.0) return 2 * (size_t)(fmax(0.0, (t_end_s - s->start_s) / s->period_s) + 2.0);
    return 2;
}

/* the breaks of a signal before t_end, where it stops being linear: a step's start, a ramp's
 * start and end, a pulse's edges, a table's points */
static int signal_breaks(const pt_signal_def *s, double t_end_s, double *breaks)
{
    int n = 0;
    if (s->kind == PT_SIGNAL_STEP || s->kind == PT_SIGNAL_RAMP) breaks[n++] = s->start_s;
    if (s->kind == PT_SIGNAL_RAMP) breaks[n++] = s->start_s + s->duration_s;
    if (s->kind == PT_SIGNAL_TABLE)
        for (int i = 0; i < s->n_points; i++) breaks[n++] = s->table_t_s[i];
    if (s->kind == PT_SIGNAL_PULSE && s->period_s > 0.0)
        for (double t0 = s->start_s; t0 < t_end_s; t0 += s->period_s) {
            breaks[n++] = t0;
            breaks[n++] = t0 + s->period_s * s->width_pct / 100.0;
        }
    return n;
}

/* the breaks of both inputs, sorted */
static int input_breaks(const pt_dl *dl, double t_end_s, double *breaks)
{
    int n = signal_breaks(&dl->torque, t_end_s, breaks);
    n += signal_breaks(&dl->road, t_end_s, breaks + n);
    for (int i = 1; i < n; i++) /* insertion sort: a handful, or a table's already sorted points */
        for (int j = i; j > 0 && breaks[j - 1] > breaks[j]; j--) {
            double x = breaks[j];
            breaks[j] = breaks[j - 1], breaks[j - 1] = x;
        }
    return n;
}

/* x over [t0, t1] with the input linear on it: one exact step (phi of this length) */
static void exact_step(const pt_dl *dl, double t0, double t1, double *x, const double *phi, const double *g0,
                       const double *g1, double *xn)
{
    size_t n = (size_t)dl->ns, m = PT_DL_INPUT_COUNT_;
    double u0[PT_DL_INPUT_COUNT_], um[PT_DL_INPUT_COUNT_];
    dl_inputs(dl, t0, u0);
    dl_inputs(dl, 0.5 * (t0 + t1), um); /* the slope from the midpoint: the end may be a step's jump */
    for (size_t i = 0; i < n; i++) {
        double v = 0.0;
        for (size_t j = 0; j < n; j++) v += phi[i * n + j] * x[j];
        for (size_t k = 0; k < m; k++) v += g0[i * m + k] * u0[k] + g1[i * m + k] * 2.0 * (um[k] - u0[k]) / (t1 - t0);
        xn[i] = v;
    }
    memcpy(x, xn, n * sizeof *x);
}

/* the exact solution at the rows 0, dt, 2 dt, ... and t_end: one phi for dt, others for the
 * pieces a break of the signal cuts a step into (computed then, in the preallocated workspace) */
static pt_status exact_simulate(const pt_dl *dl, const pt_dl_tip_opts *o, tip_run *r, pt_diag *diag)
{
    size_t n = (size_t)dl->ns, m = PT_DL_INPUT_COUNT_;
    size_t nbc = signal_break_cap(&dl->torque, o->t_end_s) + signal_break_cap(&dl->road, o->t_end_s);
    size_t need = 2 * (n * n + 2 * n * m) + 2 * n + pti_bg_discretize_ws_size(dl->ns, PT_DL_INPUT_COUNT_) + nbc;
    double *w = pt_malloc(need * sizeof *w);
    if (!w) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    double *phi = w, *g0 = phi + n * n, *g1 = g0 + n * m, *phi2 = g1 + n * m, *h0 = phi2 + n * n, *h1 = h0 + n * m;
    double *x = h1 + n * m, *xn = x + n, *ws = xn + n;
    double dt = o->dt_out_s, *breaks = ws + pti_bg_discretize_ws_size(dl->ns, PT_DL_INPUT_COUNT_);
    int nb = input_breaks(dl, o->t_end_s, breaks);
    pti_bg_discretize_ws(dl->ns, PT_DL_INPUT_COUNT_, dl->a, dl->b, dt, phi, g0, g1, ws);
    memset(x, 0, n * sizeof *x);
    long k_last = (long)floor(o->t_end_s / dt + 1e-9);
    int with_end = (double)k_last * dt < o->t_end_s * (1.0 - 1e-12);
    pt_status st = PT_OK;
    if (linear_row(r, 0.0, x) != 0) st = pt_diag_fail(diag, PT_ERR_INFEASIBLE, "record", "stopped by the caller", NULL);
    for (long k = 1; st == PT_OK && k <= k_last + with_end; k++) {
        double t0 = (double)(k - 1) * dt, t1 = k <= k_last ? (double)k * dt : o->t_end_s;
        double a = t0;
        /* the breaks strictly inside the step cut it into pieces */
        for (int q = 0; q < nb; q++) {
            double tb = breaks[q];
            if (!(tb > a && tb < t1)) continue;
            pti_bg_discretize_ws(dl->ns, PT_DL_INPUT_COUNT_, dl->a, dl->b, tb - a, phi2, h0, h1, ws);
            exact_step(dl, a, tb, x, phi2, h0, h1, xn);
            a = tb;
        }
        if (a == t0 && k <= k_last) { /* a whole step of dt (t1 - t0 = dt to rounding) */
            exact_step(dl, t0, t1, x, phi, g0, g1, xn);
        } else {
            pti_bg_discretize_ws(dl->ns, PT_DL_INPUT_COUNT_, dl->a, dl->b, t1 - a, phi2, h0, h1, ws);
            exact_step(dl, a, t1, x, phi2, h0, h1, xn);
        }
        if (linear_row(r, t1, x) != 0)
            st = pt_diag_fail(diag, PT_ERR_INFEASIBLE, "record", "stopped by the caller", NULL);
    }
    pt_free(w);
    return st;
}

static int mech_row(void *user, double t_s, const double *v, int side)
{
    tip_run *r = user;
    /* the grid rows only: an event's right-limit row (+1) stands for a grid row at a break */
    double k = t_s / r->dt;
    if (side < 0 || (side > 0 && fabs(k - floor(k + 0.5)) > 1e-9 * (1.0 + k))) return 0;
    /* v: the shaft's element torque (acting on its upstream flange: minus the torque passed on),
     * the body's acceleration, the first inertia's speed, the body's speed */
    double y[PT_DL_OUTPUT_COUNT_] = {-v[0] * r->dl->eta, v[1], v[2] / r->dl->sec[0].ratio, v[3]};
    double jerk = r->n > 0 && t_s > r->t_prev ? (v[1] - r->a_prev) / (t_s - r->t_prev) : 0.0;
    r->a_prev = v[1], r->t_prev = t_s;
    return tip_row(r, t_s, y, jerk);
}

static pt_status mech_simulate(const pt_dl *dl, const pt_dl_tip_opts *o, tip_run *r, pt_diag *diag)
{
    pt_mech_net *net = NULL;
    pt_mech_model *mm = NULL;
    pt_status st = pt_dl_mech_net(dl, o->backlash_rad, &net, diag);
    if (st == PT_OK) st = pt_mech_model_create(net, &mm, diag);
    pt_mech_net_destroy(net);
    pt_mech_output outs[4];
    char body[32], first[32], speed[32];
    snprintf(body, sizeof body, "%s.a", dl->sec[dl->n_sec - 1].name);
    snprintf(speed, sizeof speed, "%s.w", dl->sec[dl->n_sec - 1].name);
    snprintf(first, sizeof first, "%s.w", dl->sec[0].name);
    if (st == PT_OK) st = pt_mech_model_output(mm, "shaft.tau", &outs[0], diag);
    if (st == PT_OK) st = pt_mech_model_output(mm, body, &outs[1], diag);
    if (st == PT_OK) st = pt_mech_model_output(mm, first, &outs[2], diag);
    if (st == PT_OK) st = pt_mech_model_output(mm, speed, &outs[3], diag);
    if (st == PT_OK) {
        pt_mech_sim_opts so = pt_mech_sim_opts_default();
        so.t_end_s = o->t_end_s;
        so.dt_out_s = o->dt_out_s;
        so.rel_tol = o->rel_tol;
        so.abs_tol = o->abs_tol;
        pt_mech_result res;
        st = pt_mech_simulate(mm, &so, outs, 4, mech_row, NULL, r, NULL, &res, diag);
    }
    pt_mech_model_destroy(mm);
    return st;
}

/* the response to the driveline's input signals by the route the options choose: the rows'
 * shaft torque and its quasi-static value in r (allocated here, freed by the caller) */
static pt_status run_response(const pt_dl *dl, const pt_dl_tip_opts *o, tip_run *r, pt_diag *diag)
{
    if (!o) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "needs options and a result", NULL);
    if (!(o->t_end_s > 0.0) || !isfinite(o->t_end_s))
        return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "t_end_s", "must be positive", o->t_end_s, "> 0");
    if (!(o->dt_out_s > 0.0) || !(o->t_end_s / o->dt_out_s < 1e7))
        return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "dt_out_s", "must be positive, at most 1e7 rows",
                                  o->dt_out_s, "> t_end / 1e7");
    if (!(o->backlash_rad >= 0.0) || !isfinite(o->backlash_rad))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "backlash_rad", "must be >= 0", o->backlash_rad, ">= 0");
    r->cap = (long)floor(o->t_end_s / o->dt_out_s + 1e-9) + 2;
    r->torque = pt_malloc(2 * (size_t)r->cap * sizeof *r->torque);
    if (!r->torque) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    r->t_qs = r->torque + r->cap;
    if (o->method == PT_DL_SIM_MECHANICS || o->backlash_rad > 0.0) return mech_simulate(dl, o, r, diag);
    if (o->method == PT_DL_SIM_EXACT) return exact_simulate(dl, o, r, diag);
    pt_bg_sim_opts so = pt_bg_sim_opts_default();
    so.t_end_s = o->t_end_s;
    so.dt_out_s = o->dt_out_s;
    so.rel_tol = o->rel_tol;
    so.abs_tol = o->abs_tol;
    return pt_bg_simulate(dl->bg, &so, dl->xout, dl->ns, bg_row, r, NULL, diag);
}

/* the settling of the rows onto their quasi-static torque: the first row time after which
 * |T_s - T_qs| stays within band (0 when always; *settled 0 when the last row is outside) */
static double settling_s(const tip_run *r, double band, double dt_s, double t_end_s, int *settled)
{
    long last_out = -1;
    for (long i = 0; i < r->n; i++)
        if (fabs(r->torque[i] - r->t_qs[i]) > band) last_out = i;
    *settled = last_out < r->n - 1;
    /* rows are at i dt (the last at t_end): the first row back inside the band for good */
    return last_out < 0 ? 0.0 : fmin((double)(last_out + 1) * dt_s, t_end_s);
}

pt_status pt_dl_tip_in(const pt_dl *dl, const pt_dl_tip_opts *o, pt_dl_record_fn record, void *user,
                       pt_dl_tip_result *result, pt_diag *diag)
{
    if (!result) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "needs options and a result", NULL);
    memset(result, 0, sizeof *result);
    tip_run r = {dl, record, user, NULL, NULL, 0, 0, 0.0, 0.0, 0.0, o ? o->dt_out_s : 0.0, 0.0};
    pt_status st = run_response(dl, o, &r, diag);
    if (st == PT_OK && r.n > 0) {
        double fin = r.t_qs[r.n - 1], dir = fin < 0.0 ? -1.0 : 1.0, peak = fin;
        for (long i = 0; i < r.n; i++)
            if (dir * r.torque[i] > dir * peak) peak = r.torque[i];
        result->peak_shaft_torque_nm = peak;
        result->final_shaft_torque_nm = fin;
        result->overshoot_pct = fin != 0.0 ? 100.0 * (peak - fin) / fin : 0.0;
        result->settling_time_s = settling_s(&r, 0.02 * fabs(fin), o->dt_out_s, o->t_end_s, &result->settled);
        result->peak_jerk_mps3 = r.peak_jerk;
        result->rows = r.n;
    }
    pt_free(r.torque);
    return st;
}

pt_signal_def pt_dl_bump_signal(pt_dl_bump_shape shape, double force_n, double duration_s, double start_s,
                                double *table_t_s, double *table_y)
{
    pt_signal_def s;
    if (shape == PT_DL_BUMP_PULSE) {
        /* one pulse: a period far beyond any simulation */
        s = pt_signal_def_default(PT_SIGNAL_PULSE);
        s.amplitude = force_n;
        s.period_s = 1e6 * duration_s;
        s.width_pct = 100.0 * duration_s / s.period_s;
    } else {
        s = pt_signal_def_default(PT_SIGNAL_TABLE);
        for (int i = 0; i < PT_DL_BUMP_POINTS; i++) {
            double f = (double)i / (PT_DL_BUMP_POINTS - 1);
            table_t_s[i] = f * duration_s;
            table_y[i] = force_n * sin(PT_PI * f);
        }
        table_y[0] = table_y[PT_DL_BUMP_POINTS - 1] = 0.0;
        s.table_t_s = table_t_s;
        s.table_y = table_y;
        s.n_points = PT_DL_BUMP_POINTS;
        s.extrapolation = PT_EXTRAP_HOLD;
    }
    s.start_s = start_s;
    if (shape != PT_DL_BUMP_PULSE)
        for (int i = 0; i < PT_DL_BUMP_POINTS; i++) table_t_s[i] += start_s;
    return s;
}

pt_status pt_dl_bump(const pt_dl *dl, const pt_dl_tip_opts *o, pt_dl_record_fn record, void *user,
                     pt_dl_bump_result *result, pt_diag *diag)
{
    if (!result) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "needs options and a result", NULL);
    memset(result, 0, sizeof *result);
    tip_run r = {dl, record, user, NULL, NULL, 0, 0, 0.0, 0.0, 0.0, o ? o->dt_out_s : 0.0, 0.0};
    pt_status st = run_response(dl, o, &r, diag);
    if (st == PT_OK && r.n > 0) {
        double peak = 0.0, dev = 0.0;
        for (long i = 0; i < r.n; i++) {
            if (fabs(r.torque[i]) > fabs(peak)) peak = r.torque[i];
            if (fabs(r.torque[i] - r.t_qs[i]) > fabs(dev)) dev = r.torque[i] - r.t_qs[i];
        }
        result->peak_shaft_torque_nm = peak;
        result->peak_dynamic_torque_nm = dev;
        result->settling_time_s = settling_s(&r, 0.02 * fabs(dev), o->dt_out_s, o->t_end_s, &result->settled);
        result->peak_accel_mps2 = r.peak_accel;
        result->peak_jerk_mps3 = r.peak_jerk;
        result->rows = r.n;
    }
    pt_free(r.torque);
    return st;
}

/* ---- the mechanics export ----------------------------------------------------------------- */

/* The chain the mechanics network is built from: bodies (inertias at a speed ratio) joined by
 * couplings (at their own speed ratio). The tip-in export is the bond graph's sections and
 * couplings one to one; the engagement's splits the engine from what the clutch drives (and,
 * with the clutch damper, puts the clutch disc between the friction and the damper). */
#define MECH_MAX_BODIES (DL_POS + 1)
enum { MC_SPRING, MC_DAMPER, MC_FRICTION };
typedef struct mchain_body {
    char name[16];
    double value, ratio;
} mchain_body;
typedef struct mchain_coupling {
    char name[16];
    int kind;
    double stiffness, damping, ratio;
} mchain_coupling;
typedef struct mchain {
    int n;                                 /* bodies; coupling i joins body i - 1 and body i */
    mchain_body body[MECH_MAX_BODIES];
    mchain_coupling coup[MECH_MAX_BODIES]; /* [0] unused */
    int wheel_body;                        /* the body that holds the wheels */
    double j_up_kgm2;                      /* its inertia up to the gearbox (engine coordinate) */
} mchain;

typedef struct mbuild {
    pt_mech_net *net;
    pt_diag *diag;
    pt_status st;
} mbuild;

static int mel(mbuild *mb, const pt_mech_element_def *d)
{
    int k = -1;
    if (mb->st == PT_OK) mb->st = pt_mech_add_element(mb->net, d, &k, mb->diag);
    return k;
}

static void mconnect(mbuild *mb, int a, int fa, int b, int fb)
{
    if (mb->st == PT_OK) mb->st = pt_mech_connect(mb->net, a, fa, b, fb, mb->diag);
}

/* flange (el, fl) at speed ratio k_from -> an ideal gear to k_to when they differ; returns the
 * element whose flange B is at k_to (el itself when no gear) */
static int mech_ratio(mbuild *mb, int el_a, int fl_a, double k_from, double k_to, const char *name, int *fl_out)
{
    if (k_from == k_to) {
        *fl_out = fl_a;
        return el_a;
    }
    pt_mech_element_def d = pt_mech_element_def_default(PT_MECH_IDEAL_GEAR);
    d.name = name;
    d.ratio = k_from / k_to; /* phi_a = ratio phi_b */
    int g = mel(mb, &d);
    mconnect(mb, el_a, fl_a, g, PT_MECH_FLANGE_A);
    *fl_out = PT_MECH_FLANGE_B;
    return g;
}

static void chain_body(mchain *c, const char *name, double value, double ratio)
{
    mchain_body *b = &c->body[c->n++];
    snprintf(b->name, sizeof b->name, "%s", name);
    b->value = value, b->ratio = ratio;
}

static void chain_coupling(mchain *c, const char *name, int kind, double k, double d, double ratio)
{
    mchain_coupling *q = &c->coup[c->n]; /* the coupling before the next body */
    snprintf(q->name, sizeof q->name, "%s", name);
    q->kind = kind, q->stiffness = k, q->damping = d, q->ratio = ratio;
}

/* the sections as bodies; engage: the engine on its own behind a friction clutch */
static pt_status make_chain(const pt_dl *dl, int engage, mchain *c, pt_diag *diag)
{
    memset(c, 0, sizeof *c);
    for (int s = 0; s < dl->n_sec; s++) {
        const dl_section *sc = &dl->sec[s];
        if (s > 0) {
            int p = sc->first;
            int kind = dl->stiffness[p] > 0.0 ? MC_SPRING : MC_DAMPER;
            if (engage && p == POS_GEARBOX) {
                /* the friction, the disc, then the damper */
                double disc = dl->j_disc;
                if (!(disc > 0.0 && disc < sc->value * sc->ratio * sc->ratio))
                    return pt_diag_fail(diag, PT_ERR_MISSING, "transmission.clutch_inertia_kgm2",
                                        "an engagement with the clutch damper needs the clutch disc's inertia (less "
                                        "than the gearbox side's)",
                                        "> 0");
                chain_coupling(c, "clutch", MC_FRICTION, 0.0, 0.0, 1.0);
                chain_body(c, "disc", disc, 1.0);
                chain_coupling(c, "damper", kind, dl->stiffness[p], dl->damping[p], dl->k[p]);
                chain_body(c, sc->name, sc->value - disc / (sc->ratio * sc->ratio), sc->ratio);
            } else {
                chain_coupling(c, coupling_names[p], kind, dl->stiffness[p], dl->damping[p], dl->k[p]);
                chain_body(c, sc->name, sc->value, sc->ratio);
            }
        } else if (engage && sc->last > POS_ENGINE) {
            double je = dl->j[POS_ENGINE];
            chain_body(c, pos_names[POS_ENGINE], je, 1.0);
            chain_coupling(c, "clutch", MC_FRICTION, 0.0, 0.0, 1.0);
            chain_body(c, sc->last == POS_BODY ? pos_names[POS_BODY] : pos_names[POS_GEARBOX],
                       sc->value - je / (sc->ratio * sc->ratio), sc->ratio);
        } else {
            chain_body(c, sc->name, sc->value, sc->ratio);
        }
        if (sc->first <= POS_WHEELS && sc->last >= POS_WHEELS) {
            c->wheel_body = c->n - 1;
            c->j_up_kgm2 = 0.0;
            for (int p = sc->first; p <= POS_GEARBOX; p++) c->j_up_kgm2 += dl->j[p];
            if (engage && sc->first == POS_ENGINE) c->j_up_kgm2 -= dl->j[POS_ENGINE];
            if (engage && sc->first == POS_GEARBOX && dl->coupled[POS_GEARBOX]) c->j_up_kgm2 -= dl->j_disc;
        }
    }
    return PT_OK;
}

/* The network of a chain: the engine torque (signal torque) on body 0, the couplings (the
 * shaft an elasto-backlash when backlash_rad > 0; the friction clutch of capacity fn_max_n
 * with the normal-force signal engage_signal), the road damper to ground. */
typedef struct mech_spec {
    double backlash_rad;
    const pt_signal_def *torque;
    double capacity_nm;           /* the friction clutch's sliding torque at full normal force */
    const pt_signal_def *normal;  /* the clutch's normal-force fraction (0..1); NULL: 1 */
    double slip0_radps;           /* the engine's initial speed (the rest at 0) */
} mech_spec;

static pt_status build_mech(const pt_dl *dl, const mchain *c, const mech_spec *sp, pt_mech_net **out, pt_diag *diag)
{
    *out = NULL;
    mbuild mb = {NULL, diag, PT_OK};
    mb.st = pt_mech_net_create(&mb.net, diag);
    char name[64];
    int body[MECH_MAX_BODIES];
    for (int s = 0; s < c->n; s++) {
        pt_mech_element_def d = pt_mech_element_def_default(PT_MECH_INERTIA);
        d.name = c->body[s].name;
        d.inertia_kgm2 = c->body[s].value;
        body[s] = mel(&mb, &d);
    }
    int sig = -1, nsig = -1;
    pt_signal_def ts = *sp->torque;
    ts.name = "engine_torque_in";
    if (mb.st == PT_OK) mb.st = pt_mech_add_signal(mb.net, &ts, &sig, diag);
    if (mb.st == PT_OK && sp->normal) {
        pt_signal_def ns = *sp->normal;
        ns.name = "clutch_normal";
        mb.st = pt_mech_add_signal(mb.net, &ns, &nsig, diag);
    }
    pt_mech_element_def src = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
    src.name = input_names[PT_DL_IN_ENGINE_TORQUE];
    src.signal = sig;
    int fl = 0;
    int te = mel(&mb, &src);
    int at = mech_ratio(&mb, te, PT_MECH_FLANGE_A, 1.0, c->body[0].ratio, "engine_ratio", &fl);
    mconnect(&mb, at, fl, body[0], PT_MECH_FLANGE_A);
    for (int s = 1; s < c->n; s++) {
        const mchain_coupling *q = &c->coup[s];
        pt_mech_element_def d;
        if (q->kind == MC_FRICTION) {
            d = pt_mech_element_def_default(PT_MECH_CLUTCH);
            d.fn_max_n = sp->capacity_nm; /* cgeo 1, mu 1: the capacity itself */
            d.signal = nsig;
        } else if (q->kind == MC_SPRING) {
            int lash = strcmp(q->name, "shaft") == 0 && sp->backlash_rad > 0.0;
            d = pt_mech_element_def_default(lash ? PT_MECH_ELASTO_BACKLASH : PT_MECH_SPRING_DAMPER);
            d.stiffness = q->stiffness;
            d.backlash = lash ? sp->backlash_rad : 0.0;
            d.damping = q->damping;
        } else {
            d = pt_mech_element_def_default(PT_MECH_DAMPER);
            d.damping = q->damping;
        }
        d.name = q->name;
        int ce = mel(&mb, &d);
        snprintf(name, sizeof name, "%s_in", q->name);
        at = mech_ratio(&mb, body[s - 1], PT_MECH_FLANGE_B, c->body[s - 1].ratio, q->ratio, name, &fl);
        mconnect(&mb, at, fl, ce, PT_MECH_FLANGE_A);
        snprintf(name, sizeof name, "%s_out", q->name);
        at = mech_ratio(&mb, ce, PT_MECH_FLANGE_B, q->ratio, c->body[s].ratio, name, &fl);
        mconnect(&mb, at, fl, body[s], PT_MECH_FLANGE_A);
    }
    if (!(dl->road.kind == PT_SIGNAL_CONSTANT && dl->road.offset == 0.0)) {
        /* the road-load input resists: its force through a gear of -1 onto the last body */
        int rs = -1;
        pt_signal_def rsig = dl->road;
        rsig.name = "road_load_in";
        if (mb.st == PT_OK) mb.st = pt_mech_add_signal(mb.net, &rsig, &rs, diag);
        pt_mech_element_def d = pt_mech_element_def_default(PT_MECH_TORQUE_SOURCE);
        d.name = input_names[PT_DL_IN_ROAD_LOAD];
        d.signal = rs;
        int re = mel(&mb, &d);
        at = mech_ratio(&mb, re, PT_MECH_FLANGE_A, 1.0, -1.0 / dl->eta, "road_load_sign", &fl);
        mconnect(&mb, at, fl, body[c->n - 1], PT_MECH_FLANGE_B);
    }
    if (dl->road_nspm > 0.0) {
        pt_mech_element_def r = pt_mech_element_def_default(PT_MECH_DAMPER);
        r.name = "road";
        r.damping = dl->road_nspm / dl->eta;
        pt_mech_element_def g = pt_mech_element_def_default(PT_MECH_FIXED);
        g.name = "ground";
        int re = mel(&mb, &r), ge = mel(&mb, &g);
        mconnect(&mb, body[c->n - 1], PT_MECH_FLANGE_B, re, PT_MECH_FLANGE_A);
        mconnect(&mb, re, PT_MECH_FLANGE_B, ge, PT_MECH_FLANGE_A);
    }
    if (mb.st == PT_OK && sp->slip0_radps != 0.0)
        mb.st = pt_mech_set_initial(mb.net, body[0], PT_MECH_Q_W, sp->slip0_radps, diag);
    if (mb.st != PT_OK) {
        pt_mech_net_destroy(mb.net);
        return mb.st;
    }
    *out = mb.net;
    return PT_OK;
}

pt_status pt_dl_mech_net(const pt_dl *dl, double backlash_rad, pt_mech_net **out, pt_diag *diag)
{
    *out = NULL;
    if (!dl->coupled[POS_WHEELS])
        return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "backlash_rad",
                            "the mechanics export needs a compliant drive shaft (model shaft or full)", NULL);
    if (!(backlash_rad >= 0.0) || !isfinite(backlash_rad))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "backlash_rad", "must be >= 0", backlash_rad, ">= 0");
    mchain c;
    pt_status st = make_chain(dl, 0, &c, diag);
    mech_spec sp = {backlash_rad, &dl->torque, 0.0, NULL, 0.0};
    return st == PT_OK ? build_mech(dl, &c, &sp, out, diag) : st;
}

/* ---- clutch engagement -------------------------------------------------------------------- */

pt_dl_engage_opts pt_dl_engage_opts_default(void)
{
    pt_dl_engage_opts o;
    memset(&o, 0, sizeof o);
    o.slip_speed_radps = pt_rpm_to_radps(1500.0);
    o.engine_torque_nm = 50.0;
    o.clutch_torque_nm = 150.0;
    o.ramp_s = 0.0;
    o.backlash_rad = 0.0;
    o.t_end_s = 2.0;
    o.dt_out_s = 1e-3;
    o.rel_tol = 1e-8;
    o.abs_tol = 1e-10;
    return o;
}

static pt_status engage_check(const pt_dl_engage_opts *o, pt_diag *diag)
{
    if (!(o->slip_speed_radps > 0.0) || !isfinite(o->slip_speed_radps))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "slip_speed_radps",
                                  "the engine must turn faster than the gearbox input", o->slip_speed_radps, "> 0");
    if (!isfinite(o->engine_torque_nm))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine_torque_nm", "must be finite", o->engine_torque_nm,
                                  "finite");
    if (!(o->clutch_torque_nm > 0.0) || !isfinite(o->clutch_torque_nm))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "clutch_torque_nm", "must be positive",
                                  o->clutch_torque_nm, "> 0");
    if (!(o->ramp_s >= 0.0) || !isfinite(o->ramp_s))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "ramp_s", "must be >= 0", o->ramp_s, ">= 0");
    if (!(o->backlash_rad >= 0.0) || !isfinite(o->backlash_rad))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "backlash_rad", "must be >= 0", o->backlash_rad, ">= 0");
    if (!(o->t_end_s > 0.0) || !isfinite(o->t_end_s))
        return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "t_end_s", "must be positive", o->t_end_s, "> 0");
    if (!(o->dt_out_s > 0.0) || !(o->t_end_s / o->dt_out_s < 1e7))
        return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "dt_out_s", "must be positive, at most 1e7 rows",
                                  o->dt_out_s, "> t_end / 1e7");
    return PT_OK;
}

pt_status pt_dl_engage_net(const pt_dl *dl, const pt_dl_engage_opts *o, pt_mech_net **out, pt_diag *diag)
{
    *out = NULL;
    pt_status st = engage_check(o, diag);
    if (st != PT_OK) return st;
    if (o->backlash_rad > 0.0 && !dl->coupled[POS_WHEELS])
        return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "backlash_rad",
                            "the backlash sits in the drive shaft (model shaft or full)", NULL);
    mchain c;
    if ((st = make_chain(dl, 1, &c, diag)) != PT_OK) return st;
    pt_signal_def torque = pt_signal_def_default(PT_SIGNAL_CONSTANT);
    torque.offset = o->engine_torque_nm;
    pt_signal_def normal = pt_signal_def_default(o->ramp_s > 0.0 ? PT_SIGNAL_RAMP : PT_SIGNAL_CONSTANT);
    if (o->ramp_s > 0.0)
        normal.height = 1.0, normal.duration_s = o->ramp_s;
    else
        normal.offset = 1.0;
    mech_spec sp = {o->backlash_rad, &torque, o->clutch_torque_nm, &normal, o->slip_speed_radps};
    return build_mech(dl, &c, &sp, out, diag);
}

enum { EO_CLUTCH_TAU, EO_SLIP, EO_SHAFT, EO_ACCEL, EO_ENGINE_W, EO_SPEED, EO_WHEEL_A, EO_COUNT };

typedef struct engage_run {
    const pt_dl *dl;
    const mchain *c;
    const pt_dl_engage_opts *o;
    pt_dl_record_fn record;
    void *user;
    pt_dl_engage_result *res;
    double t_prev, p_prev, a_prev;
    int have_prev, have_row;
    double t_row, a_row;
    int clutch_el;
} engage_run;

/* the shaft torque: the shaft element's, or inside a rigid section n (T_in - J_up dw_g/dt) */
static double engage_shaft_nm(const engage_run *r, const double *v)
{
    if (r->dl->coupled[POS_WHEELS]) return -v[EO_SHAFT] * r->dl->eta;
    const mchain_body *b = &r->c->body[r->c->wheel_body];
    /* the coupling before the wheel body passes -tau onto it (at engine speed: the clutch) */
    return r->dl->eta * r->dl->n * (-v[EO_SHAFT] - r->c->j_up_kgm2 * v[EO_WHEEL_A] / b->ratio);
}

static int engage_row(void *user, double t_s, const double *v, int side)
{
    engage_run *r = user;
    pt_dl_engage_result *res = r->res;
    /* the slip power T_c |w_rel| by the trapezoid over every row (an event's two limits too) */
    double p = fabs(v[EO_CLUTCH_TAU] * v[EO_SLIP]);
    if (r->have_prev && t_s > r->t_prev) res->slip_energy_j += 0.5 * (p + r->p_prev) * (t_s - r->t_prev);
    r->t_prev = t_s, r->p_prev = p, r->have_prev = 1;
    double ts = engage_shaft_nm(r, v);
    if (fabs(ts) > fabs(res->peak_shaft_torque_nm)) res->peak_shaft_torque_nm = ts;
    if (side != 0) return 0; /* the grid rows only from here */
    double jerk = r->have_row && t_s > r->t_row ? (v[EO_ACCEL] - r->a_row) / (t_s - r->t_row) : 0.0;
    if (fabs(jerk) > res->peak_jerk_mps3) res->peak_jerk_mps3 = fabs(jerk);
    r->t_row = t_s, r->a_row = v[EO_ACCEL], r->have_row = 1;
    res->rows++;
    if (!r->record) return 0;
    double y[PT_DL_ENGAGE_OUTPUTS] = {ts, v[EO_ACCEL], v[EO_ENGINE_W], v[EO_SPEED], -v[EO_SLIP], -v[EO_CLUTCH_TAU]};
    return r->record(r->user, t_s, y, jerk);
}

static int engage_event(void *user, double t_s, int element, const char *from, const char *to)
{
    engage_run *r = user;
    (void)from;
    if (element != r->clutch_el) return 0;
    r->res->n_clutch_events++;
    if (strcmp(to, "stuck") == 0) {
        r->res->lockup_time_s = t_s;
        r->res->locked = 1;
    } else {
        r->res->locked = 0;
    }
    return 0;
}

pt_status pt_dl_engage(const pt_dl *dl, const pt_dl_engage_opts *o, pt_dl_record_fn record, void *user,
                       pt_dl_engage_result *res, pt_diag *diag)
{
    if (!dl || !o || !res) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "needs a driveline, options and a result", NULL);
    memset(res, 0, sizeof *res);
    res->lockup_time_s = -1.0;
    pt_mech_net *net = NULL;
    pt_mech_model *mm = NULL;
    mchain c;
    pt_status st = make_chain(dl, 1, &c, diag);
    if (st == PT_OK) st = pt_dl_engage_net(dl, o, &net, diag);
    if (st == PT_OK) st = pt_mech_model_create(net, &mm, diag);
    pt_mech_net_destroy(net);
    pt_mech_output outs[EO_COUNT];
    char name[EO_COUNT][40];
    const mchain_body *last = &c.body[c.n - 1], *wheel = &c.body[c.wheel_body];
    snprintf(name[EO_CLUTCH_TAU], sizeof name[0], "clutch.tau");
    snprintf(name[EO_SLIP], sizeof name[0], "clutch.w_rel");
    /* the shaft's torque, or the torque into the wheels' body */
    if (dl->coupled[POS_WHEELS])
        snprintf(name[EO_SHAFT], sizeof name[0], "shaft.tau");
    else
        snprintf(name[EO_SHAFT], sizeof name[0], "%s.tau", c.coup[c.wheel_body].name);
    snprintf(name[EO_ACCEL], sizeof name[0], "%s.a", last->name);
    snprintf(name[EO_ENGINE_W], sizeof name[0], "%s.w", c.body[0].name);
    snprintf(name[EO_SPEED], sizeof name[0], "%s.w", last->name);
    snprintf(name[EO_WHEEL_A], sizeof name[0], "%s.a", wheel->name);
    for (int k = 0; st == PT_OK && k < EO_COUNT; k++) st = pt_mech_model_output(mm, name[k], &outs[k], diag);
    if (st == PT_OK) {
        engage_run r = {dl, &c, o, record, user, res, 0.0, 0.0, 0.0, 0, 0, 0.0, 0.0, outs[EO_CLUTCH_TAU].element};
        pt_mech_sim_opts so = pt_mech_sim_opts_default();
        so.t_end_s = o->t_end_s;
        so.dt_out_s = o->dt_out_s;
        so.rel_tol = o->rel_tol;
        so.abs_tol = o->abs_tol;
        pt_mech_result mr;
        st = pt_mech_simulate(mm, &so, outs, EO_COUNT, engage_row, engage_event, &r, NULL, &mr, diag);
        if (!res->locked) res->lockup_time_s = -1.0;
    }
    pt_mech_model_destroy(mm);
    return st;
}
