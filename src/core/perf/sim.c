/* sim.c - performance runs: the longitudinal equation of motion integrated with CVODE.
 *
 * Equation of motion (Gillespie ch. 2, Wong ch. 3, MODELS.md 3.1-3.7):
 *   m_eff dv/dt = F_x - F_r - F_a - F_g,      dx/dt = v
 * Tractive force from the torque source through the driveline (ratio N = n_g n_f):
 *   drive  (T >= 0): F = T N eta_d / r        overrun (T < 0): F = T N / (eta_o r)
 * and, with the adhesion limit, F_x = min(F, F_adh) (pt_traction_limit_n, load transfer
 * included). With a tyre slip model the wheel turns faster than the road, v = (1 - s) w r; the
 * slip s is found quasi-statically (fixed-point iteration of engine speed, torque, normal load
 * and the tyre curve) and F_x is the tyre force.
 * Drivetrains: discrete gears (engine or motor at the gearbox input), an ideal CVT (engine held
 * at its peak-power speed within the ratio range; a motor, when present, adds its torque at the
 * final drive, capped by the battery's discharge power), a single-ratio electric drive, and the
 * idealised CPP (F = P eta / v) and CTP (F = T N_1 eta / r) sources.
 * Phases: LOCKED (clutch closed), LAUNCH (clutch slipping with the engine held at the launch
 * speed until the clutch speed reaches it), SHIFT (torque interrupted for the shift time; the
 * input side is decoupled and the next gear engages synchronised), NEUTRAL.
 * Mass factor: m_eff = m + [I_wheels + I_axle + I_prop n_f^2 + (I_e + I_clutch + I_gbox + I_gear)
 * N^2] / r^2 in LOCKED; the engine term drops out in LAUNCH (engine at constant speed) and the
 * whole input side in SHIFT / NEUTRAL / CPP / CVT. Efficiency is not applied to inertia terms.
 * Integration: the ODE layer (pt_ode.h), explicit Dormand-Prince 5(4) (default) or CVODE, both
 * locating events on their dense output. Events: upshift (engine speed reaches the shift speed, or the
 * acceleration of the next gear overtakes this one), clutch lock-up, target speeds (100 km/h,
 * 60 mph, 80 and 120 km/h), distances (400 m, 1000 m), a stop speed, PCP downshifts, and (DP5)
 * the breakpoints of the full-load curve, which a step limit lands just past.
 * Energy audit: source work, driveline, clutch, slip and shift losses and the road-load work are
 * integrated as extra ODE states; kinetic energy is evaluated from the state at both ends,
 * so the balance closes to the integrator's tolerance (with tyre slip too: rotating energy is
 * counted at the no-slip speeds the mass factor uses, and the lock-up jump is clutch work).
 */
#include "perf_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

pt_perf_opts pt_perf_opts_default(void)
{
    pt_perf_opts o;
    memset(&o, 0, sizeof o);
    o.mode = PT_PERF_WOT;
    o.shift = PT_SHIFT_MAX_SPEED;
    o.throttle = 1.0;
    o.rotating_masses = 1;
    o.traction_limit = 1;
    o.tyre_slip = 1;
    o.shift_time_s = -1.0;
    o.start_gear = -1;
    o.t_max_s = 120.0;
    o.sample_dt_s = 0.05;
    o.rel_tol = 1e-8;
    o.loss_torque_nm = -1.0; /* from transmission.loss_* */
    o.loss_nms_per_rad = -1.0;
    o.loss_fraction = -1.0;
    return o;
}

/* ---- torque source -------------------------------------------------------------------- */

static double src_torque(const pt_perf_sim *s, double w_in, double u)
{
    if (s->src == SRC_ENGINE) return s->ptf(s->m, w_in, u, s->ptu);
    double gm = s->m->def.motor.gear_ratio;
    return u * pti_machine_envelope_nm(&s->m->motor, w_in * gm, NULL) * gm;
}

static double throttle_at(const pt_perf_sim *s, double t)
{
    if (s->o.mode == PT_PERF_PCP && s->o.throttle_by_time) {
        double u = pt_table1d_eval(s->o.throttle_by_time, t, NULL);
        return u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    }
    return s->o.throttle;
}

/* ---- torque converter (automatic) -------------------------------------------------------- */

typedef struct conv_ctx {
    const pt_perf_sim *s;
    double u;
} conv_ctx;

static double conv_engine_nm(double w, void *user)
{
    const conv_ctx *c = user;
    return src_torque(c->s, w, c->u);
}

/* the engine at full load (throttle u) matched to the converter at turbine speed w_t
 * (pt_converter_match_engine): pump speed and torque, turbine torque, and with deriv the slope
 * dw_p / dw_t by a central difference (the engine side's inertia power in the audit) */
typedef struct conv_pt {
    double w_p, t_p, t_t, dwp_dwt;
} conv_pt;

static void conv_match(const pt_perf_sim *s, double w_t, double u, int deriv, conv_pt *c)
{
    conv_ctx cx = {s, u};
    double w_max = s->m->def.engine.max_speed_radps;
    pt_converter_match_engine(s->tdef, w_t, conv_engine_nm, &cx, w_max, &c->w_p, &c->t_p, &c->t_t);
    c->dwp_dwt = 0.0;
    if (!deriv) return;
    double h = 1e-7 * (w_t > 1.0 ? w_t : 1.0), lo = w_t - h > 0.0 ? w_t - h : 0.0, a, b, d;
    double w_lo, w_hi;
    pt_converter_match_engine(s->tdef, lo, conv_engine_nm, &cx, w_max, &w_lo, &a, &d);
    pt_converter_match_engine(s->tdef, w_t + h, conv_engine_nm, &cx, w_max, &w_hi, &b, &d);
    c->dwp_dwt = (w_hi - w_lo) / (w_t + h - lo);
}

/* the input-side inertia coupled to the wheels in a phase and gear: gearbox and source with the
 * clutch locked, the gearbox alone while it slips (the engine held at the launch speed), none in
 * a shift, in neutral or for the CPP and CVT sources */
static double input_inertia(const pt_perf_sim *s, int phase, int gear)
{
    if (s->kind == DT_GEARED && gear >= 0) {
        if (phase == PH_LOCKED) return s->i_gs[gear] + s->i_e;
        if (phase == PH_LAUNCH || phase == PH_CONV) return s->i_gs[gear];
        if (phase == PH_TORQUE) return s->i_gs[gear] + (s->conv_locked ? s->i_e : 0.0);
    } else if (s->kind == DT_ELECTRIC || s->kind == DT_CTP) {
        if (phase == PH_LOCKED) return s->i_gs[0] + s->i_e;
    } else if (s->kind == DT_HYBRID && gear >= 0) {
        if (phase == PH_LOCKED) return s->i_gs[gear];
    }
    return 0.0;
}

/* a hybrid's gear (parallel: the one of the most force; else 0) and overall ratio at speed v */
static int hybrid_gear(const pt_perf_sim *s, double v, double *n)
{
    pti_hforce hf;
    pti_perf_hybrid_force(s, v, s->o.throttle, &hf);
    if (n) *n = hf.ratio;
    return hf.gear;
}

/* m_eff = m gamma with the mass factor of the inertia component */
static double mass_eff(const pt_perf_sim *s, int phase, int gear, double n)
{
    if (!s->o.rotating_masses) return s->mass;
    return s->mass * pti_mass_factor(s->mass, s->r, s->i_ws, input_inertia(s, phase, gear), n);
}

static double kinetic_rot(const pt_perf_sim *s, double v, int phase, int gear, double n)
{
    if (!s->o.rotating_masses) return 0.0;
    if (s->kind == DT_HYBRID) gear = hybrid_gear(s, v, &n);
    double ww = v / s->r, wc = ww * n;
    double e = 0.5 * s->i_ws * ww * ww + 0.5 * input_inertia(s, phase, gear) * wc * wc;
    /* a slipping clutch: the engine turns on its own at the launch speed */
    if (s->kind == DT_GEARED && gear >= 0 && phase == PH_LAUNCH) e += 0.5 * s->i_e * s->w_launch * s->w_launch;
    /* behind a slipping converter: the engine side at the pump speed of the match */
    if (s->kind == DT_GEARED && gear >= 0 && (phase == PH_CONV || (phase == PH_TORQUE && !s->conv_locked))) {
        conv_pt c;
        conv_match(s, wc, s->o.throttle, 0, &c);
        e += 0.5 * s->i_e * c.w_p * c.w_p;
    }
    return e;
}

static double grade_at(const pt_perf_sim *s, double x)
{
    return s->o.grade_by_distance ? pt_table1d_eval(s->o.grade_by_distance, x, NULL) : s->o.grade;
}

/* the overall ratio in use for a phase / gear at speed v */
double pti_perf_ratio_of(const pt_perf_sim *s, int gear, double v)
{
    switch (s->kind) {
    case DT_GEARED: return gear >= 0 ? s->ratio[gear] : 0.0;
    case DT_CVT: {
        double n = v > 0.0 ? s->w_pp * s->r / v : s->cvt_max;
        return n > s->cvt_max ? s->cvt_max : (n < s->cvt_min ? s->cvt_min : n);
    }
    case DT_ELECTRIC:
    case DT_CTP: return s->ratio[0];
    case DT_HYBRID: {
        double n;
        hybrid_gear(s, v, &n);
        return n;
    }
    case DT_CPP: break;
    }
    return 0.0;
}

static int auto_gears(const pt_perf_sim *s);
static int engage_phase(const pt_perf_sim *s, int g, double v, double u);

/* the drive side at a given tyre slip: source torque, speeds, available force, powers */
static void drive_at(const pt_perf_sim *s, ev *e, double v, double n, int phase, int gear, double slip, int dyn)
{
    double vw = v / (1.0 - slip); /* wheel circumferential speed */
    double fav = 0.0, psrc = 0.0, pdl = 0.0, pcl = 0.0, tq = 0.0, we = 0.0, wc = 0.0;
    if (s->kind == DT_CPP) {
        double vv = vw > CPP_V_START_MPS ? vw : CPP_V_START_MPS;
        psrc = s->power_w;
        fav = s->power_w * s->eta / vv;
        pdl = psrc * (1.0 - s->eta);
        if (vw < vv) psrc = fav * vw / s->eta, pdl = psrc * (1.0 - s->eta);
    } else if (s->kind == DT_CTP) {
        wc = vw * n / s->r;
        we = wc;
        tq = s->ctp_force_n * s->r / (n * s->eta);
        fav = s->ctp_force_n;
        psrc = tq * wc;
        pdl = psrc * (1.0 - s->eta);
    } else if (s->kind == DT_GEARED && gear >= 0 && (phase == PH_CONV || phase == PH_TORQUE || phase == PH_INERTIA)) {
        /* the converter slipping, or a clutch-to-clutch shift (pti_shift_profile): the input
         * (gearbox input shaft; the turbine) turns at v n_old / r, or in the inertia phase at the
         * prescribed (1 - g) w_sync + g v n_new / r; behind a slipping converter the engine is
         * matched to it at full load (quasi-static; the turbine at the no-slip speed); the output
         * ratio is n_old, ((1 - h) n_old + h n_new) in the torque phase (h: handover), n_new in
         * the inertia phase, where the input side's inertia J (engine with it when locked) is
         * decoupled from the wheels and its torque J dw_in/dt goes through the oncoming clutch */
        int unl = phase == PH_CONV || !s->conv_locked;
        double n_old = s->ratio[gear];
        int gn = phase == PH_CONV ? gear : s->next_gear;
        double n_new = s->ratio[gn];
        pti_shift_point sp = {1.0, 0.0, 0.0};
        if (phase != PH_CONV) sp = pti_shift_profile(s->tdef, e->t - s->t_shift_start);
        double w_in, dw_known = 0.0, dw_per_a = 0.0;
        if (phase == PH_INERTIA) {
            double g = sp.inertia, w_new = v * n_new / s->r;
            w_in = (1.0 - g) * s->w_sync + g * w_new;
            dw_known = (w_new - s->w_sync) / s->tdef->shift_inertia_phase_s;
            dw_per_a = g * n_new / s->r;
        } else {
            w_in = (unl ? v : vw) * n_old / s->r;
        }
        double t_in;
        if (unl) {
            conv_pt c;
            conv_match(s, w_in, e->u, 0, &c);
            we = c.w_p;
            tq = c.t_p;
            t_in = c.t_t;
        } else {
            we = w_in;
            tq = src_torque(s, we, e->u);
            t_in = tq;
        }
        double n_out = n_old, tc = t_in, ed = s->eta_d[gear], eo = s->eta_o[gear];
        if (phase == PH_TORQUE) {
            n_out = (1.0 - sp.handover) * n_old + sp.handover * n_new;
        } else if (phase == PH_INERTIA) {
            double j = s->i_gs[gn] + (unl ? 0.0 : s->i_e);
            n_out = n_new;
            ed = s->eta_d[gn];
            eo = s->eta_o[gn];
            tc = t_in - j * dw_known;
            if (s->o.rotating_masses) e->p_cl_per_a = j * dw_per_a * v * n_new / s->r;
        }
        wc = vw * n_out / s->r;
        fav = (s->loss_model ? pti_loss_output_nm(&s->loss, tc, w_in) : pti_eff_output_nm(tc, ed, eo)) * n_out / s->r;
        psrc = tq * we;
        pcl = psrc - tc * wc;
        pdl = tc * wc - fav * vw;
        e->w_in = w_in;
    } else if (s->kind == DT_HYBRID) {
        /* the envelope of the hybrid's sources (perf_hybrid.c): force, shaft powers, engine point */
        pti_hforce hf;
        pti_perf_hybrid_force(s, vw, e->u, &hf);
        fav = hf.f_n;
        psrc = hf.p_src_w;
        pdl = psrc - fav * vw;
        tq = hf.t_e;
        we = hf.w_e;
        wc = vw * hf.ratio / s->r;
    } else if (phase == PH_LOCKED || phase == PH_LAUNCH) {
        wc = vw * n / s->r;
        we = phase == PH_LAUNCH ? s->w_launch : wc;
        /* below the shift speed of an automatic upshift the governor is never reached: the
         * curve is held at max speed there, so a step that overshoots the shift stays smooth
         * (dynamic runs only; the static analyses keep the governor) */
        double w_eval = we;
        if (dyn && s->kind == DT_GEARED && s->src == SRC_ENGINE && auto_gears(s) && gear + 1 < s->n_gears &&
            s->w_shift <= s->m->def.engine.max_speed_radps && w_eval > s->m->def.engine.max_speed_radps)
            w_eval = s->m->def.engine.max_speed_radps;
        tq = src_torque(s, w_eval, e->u);
        if (s->loss_model) {
            /* the same loss at rest as just above it (the driveline component; a loss that
             * vanished at rest made the net force jump from positive at rest to negative when
             * moving, and the integrator chatter at v = 0 without end); at rest a net backward
             * force is held by the clamp a >= 0 in pti_perf_eval */
            fav = pti_loss_output_nm(&s->loss, tq, wc) * n / s->r;
        } else {
            double ed = s->kind == DT_GEARED ? s->eta_d[gear] : s->eta;
            double eo = s->kind == DT_GEARED ? s->eta_o[gear] : s->eta;
            fav = pti_eff_output_nm(tq, ed, eo) * n / s->r;
        }
        psrc = tq * we;
        pcl = tq * (we - wc);
        pdl = tq * wc - fav * vw;
    }
    e->torque = tq;
    e->we = we;
    e->wc = wc;
    e->f_avail = fav;
    e->p_src = psrc;
    e->p_dl = pdl;
    e->p_cl = pcl;
    e->slip = slip;
}

/* tyre force at a slip minus the force the drive delivers at that slip */
static double slip_balance(const pt_perf_sim *s, ev *e, double v, double n, int phase, int gear, double slip)
{
    drive_at(s, e, v, n, phase, gear, slip, 1);
    double a = (e->f_avail - e->resist) / e->meff;
    double fz = pt_driven_axle_load(s->m, a, e->grade, e->fa);
    return pt_tyre_force_n(&s->m->def.tyres, s->mu, slip, fz) - e->f_avail;
}

void pti_perf_eval(const pt_perf_sim *s, double t, double v, double x, int phase, int gear, int limits, ev *e)
{
    memset(e, 0, sizeof *e);
    if (v < 0.0) v = 0.0;
    e->v = v;
    if (s->o.grade_by_distance) {
        e->grade = grade_at(s, x);
        double th = atan(e->grade);
        e->cth = cos(th), e->sth = sin(th);
    } else {
        e->grade = s->o.grade, e->cth = s->cos_grade, e->sth = s->sin_grade;
    }
    pt_model_road_load_angle(s->m, v, e->cth, e->sth, &e->fr, &e->fa, &e->fg);
    if (v <= 0.0 && e->fr < 0.0) e->fr = -e->fr;
    e->resist = e->fr + e->fa + e->fg;
    e->u = throttle_at(s, t);
    e->t = t;
    double n;
    if (s->kind == DT_HYBRID) gear = hybrid_gear(s, v, &n);
    else n = pti_perf_ratio_of(s, gear, v);
    e->ratio = n;
    e->meff = mass_eff(s, phase, gear, n);
    if (phase == PH_INERTIA && s->o.rotating_masses && gear >= 0) {
        /* the prescribed input speed's share g v n_new / r: its inertia acts as a mass */
        double nn = s->ratio[s->next_gear], j = s->i_gs[s->next_gear] + (s->conv_locked ? s->i_e : 0.0);
        double g = pti_shift_profile(s->tdef, t - s->t_shift_start).inertia;
        e->meff += j * g * nn * nn / (s->r * s->r);
    }
    const pt_vehicle_def *d = &s->m->def;
    int use_slip = limits && s->o.tyre_slip && d->tyres.slip_model != PT_SLIP_NONE;
    int use_adh = limits && s->o.traction_limit;
    drive_at(s, e, v, n, phase, gear, 0.0, limits);
    double fx = e->f_avail;
    if (use_slip && fx > 0.0) {
        /* quasi-static slip: the tyre force at slip s equals the drive force at s (the engine
         * turns faster by 1/(1 - s)); bisection on [0, peak slip], else adhesion-limited */
        double sp;
        pt_tyre_peak(&d->tyres, s->mu, 1.0, NULL, &sp);
        if (sp > 0.9) sp = 0.9;
        if (slip_balance(s, e, v, n, phase, gear, sp) < 0.0) {
            fx = pti_traction_limit_cs(s->m, e->cth, e->sth, e->resist, e->fa, e->meff);
            if (fx > e->f_avail) fx = e->f_avail;
        } else {
            double lo = 0.0, hi = sp;
            for (int k = 0; k < 44; k++) {
                double mid = 0.5 * (lo + hi);
                if (slip_balance(s, e, v, n, phase, gear, mid) < 0.0)
                    lo = mid;
                else
                    hi = mid;
            }
            drive_at(s, e, v, n, phase, gear, hi, 1);
            fx = e->f_avail;
        }
    } else if (use_adh && fx > 0.0) {
        double fl = pti_traction_limit_cs(s->m, e->cth, e->sth, e->resist, e->fa, e->meff);
        if (fx > fl) fx = fl;
    }
    e->fx = fx;
    double vw = v / (1.0 - e->slip);
    e->p_slip = e->f_avail * vw - e->fx * v;
    e->a = (e->fx - e->resist) / e->meff;
    if (v <= 0.0 && e->a < 0.0) e->a = 0.0;
    if (s->kind == DT_GEARED && gear >= 0 && s->o.rotating_masses &&
        (phase == PH_CONV || (phase == PH_TORQUE && !s->conv_locked))) {
        /* the match takes no inertia torque from the engine: the audit books the work that moves
         * the engine side along it, I_e w_p (dw_p/dw_t) (n / r) a, as source work */
        conv_pt c;
        conv_match(s, v * n / s->r, e->u, 1, &c);
        e->p_src_per_a = s->i_e * c.w_p * c.dwp_dwt * n / s->r;
    }
    e->p_src += e->p_src_per_a * e->a;
    e->p_cl += e->p_cl_per_a * e->a;
}

/* ---- integrator callbacks ------------------------------------------------------------- */

static int rhs(double t, const double *y, double *yd, void *user)
{
    const pt_perf_sim *s = user;
    ev e;
    pti_perf_eval(s, t, y[0], y[1], s->phase, s->gear, 1, &e);
    yd[0] = e.a;
    yd[1] = e.v;
    yd[2] = e.p_src;
    yd[3] = e.p_dl;
    int in_shift = s->phase == PH_TORQUE || s->phase == PH_INERTIA;
    yd[4] = in_shift ? 0.0 : e.p_cl;
    yd[9] = in_shift ? e.p_cl : 0.0;
    yd[5] = e.p_slip;
    yd[6] = e.fa * e.v;
    yd[7] = e.fr * e.v;
    yd[8] = e.fg * e.v;
    return isfinite(e.a) ? 0 : -1;
}

static int auto_gears(const pt_perf_sim *s)
{
    return s->kind == DT_GEARED && !(s->o.mode == PT_PERF_PCP && s->o.gear_by_time);
}

static int events(double t, const double *y, double *g, void *user)
{
    const pt_perf_sim *s = user;
    double v = y[0] > 0.0 ? y[0] : 0.0, x = y[1];
    for (int k = 0; k < NEV; k++) g[k] = 1.0;
    /* with tyre slip the input shaft turns faster than v N / r */
    double slip_f = 1.0;
    if (s->o.tyre_slip && s->m->def.tyres.slip_model != PT_SLIP_NONE && (s->phase == PH_LOCKED || s->phase == PH_LAUNCH)) {
        ev e;
        pti_perf_eval(s, t, v, x, s->phase, s->gear, 1, &e);
        slip_f = 1.0 / (1.0 - e.slip);
    }
    if ((s->phase == PH_LOCKED || s->phase == PH_CONV) && auto_gears(s) && s->gear + 1 < s->n_gears) {
        double wc = v * slip_f * s->ratio[s->gear] / s->r;
        if (s->phase == PH_CONV) {
            /* behind the converter the engine (pump) speed reaches the shift speed */
            ev c;
            pti_perf_eval(s, t, v, x, PH_CONV, s->gear, 1, &c);
            wc = c.we;
        }
        g[EV_PHASE] = s->w_shift - wc;
        if (s->o.shift == PT_SHIFT_BEST) {
            ev a, b;
            pti_perf_eval(s, t, v, x, s->phase, s->gear, 1, &a);
            pti_perf_eval(s, t, v, x, s->conv ? engage_phase(s, s->gear + 1, v, 1.0) : PH_LOCKED, s->gear + 1, 1, &b);
            double w_next = v * s->ratio[s->gear + 1] / s->r;
            /* only once the next gear's engine speed is usable */
            if (w_next >= s->w_launch || w_next >= s->w_idle * 1.5) {
                double da = a.a - b.a;
                if (da < g[EV_PHASE]) g[EV_PHASE] = da;
            }
        }
    } else if (s->phase == PH_LAUNCH) {
        g[EV_PHASE] = s->w_launch - v * slip_f * pti_perf_ratio_of(s, s->gear, v) / s->r;
    }
    if (s->phase == PH_CONV && s->tdef->converter_lockup_speed_mps > 0.0 && s->gear + 1 >= s->tdef->converter_lockup_gear)
        g[EV_LOCKUP] = s->tdef->converter_lockup_speed_mps - v;
    static const double targets_kmh[4] = {100.0, 0.0, 80.0, 120.0};
    for (int k = EV_V100; k <= EV_V120; k++) {
        if (s->target_t[k] != -1.0) continue; /* reached, or below the initial speed */
        double vt = k == EV_V60MPH ? pt_mph_to_mps(60.0) : pt_kmh_to_mps(targets_kmh[k - EV_V100]);
        g[k] = v - vt;
    }
    if (s->target_t[EV_X400] < 0.0) g[EV_X400] = x - 400.0;
    if (s->target_t[EV_X1000] < 0.0) g[EV_X1000] = x - 1000.0;
    if (s->o.stop_speed_mps > 0.0) g[EV_STOP] = v - s->o.stop_speed_mps;
    if (s->phase == PH_LOCKED && s->kind == DT_GEARED && s->src == SRC_ENGINE && s->o.integrator != PT_PERF_INTEGRATOR_CVODE) {
        double we = v * slip_f * s->ratio[s->gear] / s->r;
        g[EV_KINK] = (we - s->kink_lo) * (s->kink_hi - we);
    }
    if (s->o.mode == PT_PERF_PCP && auto_gears(s)) {
        double u = throttle_at(s, t);
        if (s->phase == PH_LOCKED) {
            double wc = v * slip_f * s->ratio[s->gear] / s->r;
            g[EV_DOWN] = s->gear > 0 ? wc - s->w_down : wc - s->w_idle;
        } else if (s->phase == PH_LAUNCH) {
            g[EV_DOWN] = u - 0.01;
        } else if (s->phase == PH_NEUTRAL) {
            g[EV_DOWN] = 0.01 - u;
        }
    }
    return 0;
}

/* ---- creation ------------------------------------------------------------------------- */

static double step_limit(double t, const double *y, const double *yd, void *user);

static pt_status setup_ratios(pt_perf_sim *s, int n_gears, const double *gears, double fd, pt_diag *diag)
{
    const pt_vehicle_def *d = &s->m->def;
    const pt_transmission_def *tr = &d->transmission;
    if (n_gears > PT_MAX_GEARS)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "perf.n_gears", "too many gears", n_gears, "<= 16");
    /* validate before changing anything, so a failed call leaves the sim as it was */
    for (int i = 0; i < n_gears; i++) {
        if (!(gears[i] > 0.0) || !isfinite(gears[i])) {
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL, "gear ratio must be positive", gears[i], "> 0");
            pt_diag_set_field_index(diag, "perf.gear_ratios", i, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
    }
    if (!(fd > 0.0 ? isfinite(fd) : tr->final_drive_ratio > 0.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "transmission.final_drive_ratio",
                                  "final drive ratio must be positive", fd, "> 0");
    s->fd = fd > 0.0 ? fd : tr->final_drive_ratio;
    if (n_gears > 0) {
        s->n_gears = n_gears;
        for (int i = 0; i < n_gears; i++) s->gear_ratio[i] = gears[i];
    } else {
        s->n_gears = tr->n_gears;
        for (int i = 0; i < tr->n_gears; i++) s->gear_ratio[i] = tr->gear_ratios[i];
    }
    for (int i = 0; i < s->n_gears; i++) {
        if (!(s->gear_ratio[i] > 0.0) || !isfinite(s->gear_ratio[i])) {
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL, "gear ratio must be positive", s->gear_ratio[i], "> 0");
            pt_diag_set_field_index(diag, "perf.gear_ratios", i, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
        s->ratio[i] = s->gear_ratio[i] * s->fd;
        int gi = i < tr->n_gears ? i : tr->n_gears - 1;
        s->eta_d[i] = pt_model_driveline_efficiency(s->m, gi, 1);
        s->eta_o[i] = pt_model_driveline_efficiency(s->m, gi, 0);
        s->i_gs[i] = pti_gear_inertia_kgm2(tr, gi);
    }
    if (!(s->fd > 0.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "transmission.final_drive_ratio",
                                  "final drive ratio must be positive", s->fd, "> 0");
    s->i_ws = pti_wheel_side_inertia_kgm2(d, s->fd);
    return PT_OK;
}

static void setup_speeds(pt_perf_sim *s)
{
    const pt_vehicle_def *d = &s->m->def;
    if (s->src == SRC_ENGINE) {
        pt_engine_summary es;
        pt_model_engine_summary(s->m, &es);
        s->w_idle = d->engine.idle_speed_radps;
        s->w_shift = s->o.shift_speed_radps > 0.0 ? s->o.shift_speed_radps : d->engine.max_speed_radps;
        s->w_launch = s->o.launch_speed_radps > 0.0 ? s->o.launch_speed_radps : es.peak_torque_speed_radps;
        if (s->w_launch < s->w_idle) s->w_launch = s->w_idle;
        if (s->w_launch > s->w_shift) s->w_launch = s->w_shift;
        s->w_pp = es.peak_power_speed_radps;
        s->w_down = s->o.downshift_speed_radps > 0.0 ? s->o.downshift_speed_radps : 1.2 * s->w_idle;
    } else {
        double gm = d->motor.gear_ratio;
        s->w_idle = 0.0;
        s->w_launch = 0.0;
        s->w_shift = s->o.shift_speed_radps > 0.0 ? s->o.shift_speed_radps : pti_machine_max_speed_radps(&s->m->motor) / gm;
        s->w_down = s->o.downshift_speed_radps;
        s->w_pp = s->w_shift;
    }
}

pt_status pt_perf_sim_set_ratios(pt_perf_sim *s, int n_gears, const double *gears, double fd, pt_diag *diag)
{
    pt_status st = setup_ratios(s, n_gears, gears, fd, diag);
    if (st != PT_OK) return st;
    if (s->kind == DT_CTP && s->n_gears > 0) {
        s->ratio[0] = s->gear_ratio[0] * s->fd;
        s->ctp_force_n = s->o.torque_nm * s->ratio[0] * s->eta / s->r;
    }
    return PT_OK;
}

pt_status pt_perf_sim_create(const pt_model *m, const pt_perf_opts *opts, int max_samples, pt_perf_sim **out,
                             pt_diag *diag)
{
    if (!out || !m) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL argument", NULL);
    *out = NULL;
    pt_perf_opts o = opts ? *opts : pt_perf_opts_default();
    if (!(o.throttle >= 0.0 && o.throttle <= 1.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "perf.throttle", "throttle must be in [0, 1]", o.throttle, "0 to 1");
    if (!isfinite(o.grade) || o.grade <= -1.0 || o.grade >= 2.0)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "perf.grade", "grade out of range", o.grade, "-1 to 2 (rise/run)");
    if (!(o.power_w >= 0.0) || !isfinite(o.power_w))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "perf.power_w", "power must be positive", o.power_w, "> 0");
    if (!(o.torque_nm >= 0.0) || !isfinite(o.torque_nm))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "perf.torque_nm", "torque must be positive", o.torque_nm, "> 0");
    if (!(o.t_max_s > 0.0) || !isfinite(o.t_max_s))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "perf.t_max_s", "run length must be positive", o.t_max_s, "> 0");
    if (!(o.v0_mps >= 0.0) || !isfinite(o.v0_mps))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "perf.v0_mps", "initial speed must be >= 0", o.v0_mps, ">= 0");
    if (!(o.rel_tol > 0.0 && o.rel_tol < 1e-2))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "perf.rel_tol", "tolerance out of range", o.rel_tol, "0 to 1e-2");
    if (o.mode == PT_PERF_PCP && !o.throttle_by_time)
        return pt_diag_fail(diag, PT_ERR_MISSING, "perf.pedal", "pedal-cycle mode needs a throttle history", NULL);
    pt_perf_sim *s = pt_calloc(1, sizeof *s);
    if (!s) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    s->m = m;
    s->o = o;
    s->ptf = o.part_throttle ? o.part_throttle : pt_part_throttle_default(m);
    s->cos_grade = cos(atan(o.grade));
    s->sin_grade = sin(atan(o.grade));
    s->ptu = o.part_throttle_user;
    const pt_vehicle_def *d = &m->def;
    s->r = d->tyres.rolling_radius_m;
    s->mass = d->body.mass_kg;
    s->mu = d->body.tyre_road_friction;
    s->eta = d->transmission.efficiency;
    /* the one decision of what is simulated (pt_model_powertrain, as the cycle run) */
    pt_powertrain ptr;
    pt_status pst = pt_model_powertrain(m, &ptr, diag);
    int hybrid = pst == PT_OK && ptr == PT_POWERTRAIN_HYBRID;
    if (hybrid && o.mode != PT_PERF_WOT)
        pst = pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "perf.mode",
                           "a hybrid's performance run is the envelope of its sources (mode wot); cpp and ctp "
                           "are idealised single sources",
                           "wot");
    if (pst != PT_OK) {
        pt_free(s);
        return pst;
    }
    int has_e = ptr == PT_POWERTRAIN_ENGINE, has_m = ptr == PT_POWERTRAIN_ELECTRIC;
    s->src = has_e ? SRC_ENGINE : SRC_MOTOR;
    s->i_e = has_e ? d->engine.inertia_kgm2 : pti_machine_inertia_kgm2(&d->motor);
    pt_status st = PT_OK;
    if (d->transmission.final_drive_ratio > 0.0 || o.final_drive_ratio > 0.0 || o.n_gears > 0)
        st = setup_ratios(s, o.n_gears, o.gear_ratios, o.final_drive_ratio, diag);
    if (st != PT_OK) {
        pt_free(s);
        return st;
    }
    if (!hybrid && !has_e && !has_m && !((o.mode == PT_PERF_CPP && o.power_w > 0.0) || (o.mode == PT_PERF_CTP && o.torque_nm > 0.0))) {
        pt_free(s);
        return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "engine", "the vehicle has neither an engine nor a motor",
                            "an engine full-load curve or motor.max_power_w");
    }
    setup_speeds(s);
    pt_engine_summary es;
    pt_model_engine_summary(m, &es);
    if (hybrid) {
        st = pti_perf_hybrid_setup(s, diag);
        if (st != PT_OK) {
            pt_free(s);
            return st;
        }
    } else if (o.mode == PT_PERF_CPP) {
        s->kind = DT_CPP;
        s->power_w = o.power_w > 0.0 ? o.power_w : (has_e ? es.peak_power_w : d->motor.max_power_w);
        s->n_gears = 0;
    } else if (o.mode == PT_PERF_CTP) {
        s->kind = DT_CTP;
        s->ctp_gear = s->n_gears > 0 ? 0 : -1;
        if (s->n_gears == 0) {
            /* no gears: the CVT's lowest ratio, a motor's reduction, or direct drive */
            s->gear_ratio[0] = has_e || !has_m ? 1.0 : d->motor.gear_ratio;
            if (has_e && d->transmission.kind == PT_TRANS_CVT && d->transmission.cvt_ratio_max > 0.0)
                s->gear_ratio[0] = d->transmission.cvt_ratio_max;
            if (!(s->fd > 0.0)) s->fd = 1.0;
            s->i_gs[0] = 0.0;
            if (s->i_ws == 0.0) s->i_ws = pti_wheel_side_inertia_kgm2(d, 0.0);
        }
        s->ratio[0] = s->gear_ratio[0] * s->fd;
        s->o.torque_nm = o.torque_nm > 0.0 ? o.torque_nm : (has_e ? es.peak_torque_nm : d->motor.max_torque_nm * d->motor.gear_ratio);
        s->ctp_force_n = s->o.torque_nm * s->ratio[0] * s->eta / s->r;
        s->n_gears = 0;
    } else if (s->src == SRC_ENGINE && s->n_gears > 0) {
        s->kind = DT_GEARED;
    } else if (s->src == SRC_ENGINE && d->transmission.kind == PT_TRANS_CVT && d->transmission.cvt_ratio_max > 0.0 &&
               s->fd > 0.0) {
        s->kind = DT_CVT;
        s->cvt_min = d->transmission.cvt_ratio_min * s->fd;
        s->cvt_max = d->transmission.cvt_ratio_max * s->fd;
    } else if (s->src == SRC_MOTOR && s->n_gears > 0) {
        s->kind = DT_GEARED;
    } else if (s->src == SRC_MOTOR && s->fd > 0.0) {
        s->kind = DT_ELECTRIC;
        s->ratio[0] = s->fd;
        s->gear_ratio[0] = 1.0;
        s->i_gs[0] = 0.0;
    } else {
        pt_free(s);
        return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "transmission.gear_ratios",
                            "fixed-throttle runs need gear ratios (or a CVT ratio range) and a final drive",
                            "gear_ratios and final_drive_ratio; or use --mode cpp / ctp");
    }
    s->shift_time_s = o.shift_time_s >= 0.0 ? o.shift_time_s : d->transmission.shift_time_s;
    s->tdef = &d->transmission;
    if (s->kind == DT_GEARED && s->src == SRC_ENGINE) {
        s->c2c = pti_shift_kind_of(s->tdef) == PTI_SHIFT_CLUTCH_TO_CLUTCH;
        s->conv = d->transmission.kind == PT_TRANS_AUTOMATIC && d->transmission.n_converter_speed_ratios > 0;
    }
    if (s->conv && o.mode == PT_PERF_PCP) {
        pt_free(s);
        return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "perf.pedal",
                            "the pedal-cycle mode does not model a torque converter (type automatic)",
                            "--mode wot, cpp or ctp");
    }
    if (s->conv) {
        /* the pump turns with the engine, the turbine with the gearbox input */
        s->i_e += d->transmission.converter_pump_inertia_kgm2;
        for (int g = 0; g < s->n_gears; g++) s->i_gs[g] += d->transmission.converter_turbine_inertia_kgm2;
    }
    /* loss terms < 0 come from the vehicle file (validated by pt_model_create) */
    if (o.loss_torque_nm < 0.0) o.loss_torque_nm = d->transmission.loss_torque_nm;
    if (o.loss_nms_per_rad < 0.0) o.loss_nms_per_rad = d->transmission.loss_nms_per_rad;
    if (o.loss_fraction < 0.0) o.loss_fraction = d->transmission.loss_fraction;
    s->o.loss_torque_nm = o.loss_torque_nm;
    s->o.loss_nms_per_rad = o.loss_nms_per_rad;
    s->o.loss_fraction = o.loss_fraction;
    if (!(o.loss_torque_nm >= 0.0 && o.loss_nms_per_rad >= 0.0 && o.loss_fraction >= 0.0 && o.loss_fraction < 1.0)) {
        pt_free(s->trace);
        pt_free(s);
        return pt_diag_fail(diag, PT_ERR_OUT_OF_RANGE, "perf.loss", "loss model terms must be >= 0 (fraction < 1)", ">= 0");
    }
    s->loss = (pti_loss){o.loss_torque_nm, o.loss_nms_per_rad, o.loss_fraction};
    s->loss_model = pti_loss_active(&s->loss) && (s->kind == DT_GEARED || s->kind == DT_ELECTRIC || s->kind == DT_CVT);
    if (max_samples > 0) {
        s->trace = pt_malloc((size_t)max_samples * sizeof *s->trace);
        if (!s->trace) {
            pt_free(s);
            return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        }
        s->cap = max_samples;
    }
    double y0[NY] = {0};
    pt_ode_opts oo = pt_ode_opts_default();
    oo.rel_tol = o.rel_tol;
    oo.abs_tol = o.rel_tol * 1e-2;
    oo.max_steps = 200000;
    if (o.integrator != PT_PERF_INTEGRATOR_CVODE) {
        /* error control on speed and distance; the energies are quadratures riding along */
        oo.method = PT_ODE_DP5;
        oo.n_controlled = s->conv ? 3 : 2; /* with a converter the source work too: the match has kinks */
        if (!(o.tyre_slip && d->tyres.slip_model != PT_SLIP_NONE)) oo.step_limit = step_limit;
    }
    st = pt_ode_create(NY, 0.0, y0, rhs, NEV, events, s, &oo, &s->ode, diag);
    if (st != PT_OK) {
        pt_free(s->trace);
        pt_free(s);
        return st;
    }
    *out = s;
    return PT_OK;
}

void pt_perf_sim_destroy(pt_perf_sim *s)
{
    if (!s) return;
    pt_ode_destroy(s->ode);
    pt_free(s->trace);
    pt_free(s);
}

const pt_perf_sample *pt_perf_trace(const pt_perf_sim *s, int *n)
{
    if (n) *n = s->n_trace;
    return s->trace;
}

int pt_perf_gear_count(const pt_perf_sim *s) { return s->kind == DT_GEARED ? s->n_gears : 0; }

int pti_perf_static_phase(const pt_perf_sim *s, int g, double v)
{
    if (s->conv) return pti_converter_locked(s->tdef, g, v) ? PH_LOCKED : PH_CONV;
    /* the clutch slips only when moving off in first gear (or through the CVT's launch device) */
    if (((s->kind == DT_GEARED && g == 0) || s->kind == DT_CVT) && v * pti_perf_ratio_of(s, g, v) / s->r < s->w_launch)
        return PH_LAUNCH;
    return PH_LOCKED;
}

double pt_perf_tractive_force_n(const pt_perf_sim *s, int gear, double v, double *we)
{
    ev e;
    int g = s->kind == DT_GEARED ? gear : 0;
    if (s->kind == DT_GEARED && (g < 0 || g >= s->n_gears)) g = 0;
    int phase = pti_perf_static_phase(s, g, v);
    pti_perf_eval(s, 0.0, v, 0.0, phase, g, 0, &e);
    if (we) *we = s->kind == DT_CPP ? 0.0 : e.we;
    return e.f_avail;
}

/* ---- the run -------------------------------------------------------------------------- */

/* The engine's speed during a synchronised shift, for the trace only: decoupled from the
 * wheels (no torque, its energy accounted at the ends of the shift), it goes from its speed at
 * the shift's start to the next gear's speed at the road speed v, which it reaches as the gear
 * engages; taken as linear in time between the two, like the inertia phase of a
 * clutch-to-clutch shift. */
static double shift_engine_speed(const pt_perf_sim *s, double t, double v)
{
    double span = s->t_shift_end - s->t_shift_start;
    double g = span > 0.0 ? (t - s->t_shift_start) / span : 1.0;
    if (g < 0.0) g = 0.0;
    if (g > 1.0) g = 1.0;
    return (1.0 - g) * s->w_shift_from + g * v * s->ratio[s->next_gear] / s->r;
}

static void record(pt_perf_sim *s, double t, const double *y, pt_perf_result *r)
{
    if (s->n_trace >= s->cap) {
        if (s->cap > 0) r->trace_truncated = 1;
        return;
    }
    ev e;
    pti_perf_eval(s, t, y[0], y[1], s->phase, s->gear, 1, &e);
    pt_perf_sample *p = &s->trace[s->n_trace++];
    p->time_s = t;
    p->speed_mps = e.v;
    p->accel_mps2 = e.a;
    p->distance_m = y[1];
    /* constant tractive torque runs in first gear's ratio: it reports gear 1 (0 here) */
    p->gear = (s->kind == DT_GEARED && s->phase != PH_SHIFT && s->phase != PH_NEUTRAL) ? s->gear
              : s->kind == DT_CTP ? s->ctp_gear
                                  : -1;
    p->engine_speed_radps = s->phase == PH_SHIFT ? shift_engine_speed(s, t, e.v) : e.we;
    p->engine_torque_nm = e.torque;
    p->tractive_force_n = e.fx;
    p->resist_n = e.resist;
    p->throttle = e.u;
    p->slip = e.slip;
    p->ratio = e.ratio;
}

static double kinetic_total(const pt_perf_sim *s, double v)
{
    return 0.5 * s->mass * v * v + kinetic_rot(s, v, s->phase, s->gear, pti_perf_ratio_of(s, s->gear, v));
}

static int lowest_gear_for(const pt_perf_sim *s, double v)
{
    /* the highest gear keeping the engine above the downshift speed (PCP re-engagement) */
    for (int g = s->n_gears - 1; g > 0; g--)
        if (v * s->ratio[g] / s->r >= 1.2 * s->w_down) return g;
    return 0;
}

/* a rolling start of a wot or ctp run: the lowest gear whose engine speed stays below the
 * upshift speed (the gear the run would be in had it accelerated to v) */
static int start_gear_for(const pt_perf_sim *s, double v)
{
    for (int g = 0; g < s->n_gears; g++)
        if (v * s->ratio[g] / s->r < s->w_shift) return g;
    return s->n_gears - 1;
}

static int gear_from_table(const pt_perf_sim *s, double t)
{
    const pt_table1d *tb = s->o.gear_by_time;
    int k = 0;
    while (k + 1 < tb->n && tb->x[k + 1] <= t) k++;
    int g = (int)lround(tb->y[k]) - 1;
    return g >= s->n_gears ? s->n_gears - 1 : g; /* -1 neutral */
}

/* phase for engaging gear g at speed v with throttle u */
static int engage_phase(const pt_perf_sim *s, int g, double v, double u)
{
    if (s->kind != DT_GEARED && s->kind != DT_CVT) return PH_LOCKED;
    if (g < 0) return PH_NEUTRAL;
    if (s->conv) return pti_converter_locked(s->tdef, g, v) ? PH_LOCKED : PH_CONV;
    double wc = v * pti_perf_ratio_of(s, g, v) / s->r;
    if (wc < s->w_launch && (g == 0 || s->kind == DT_CVT)) {
        if (s->o.mode == PT_PERF_PCP && u <= 0.01) return PH_NEUTRAL;
        return wc < s->w_launch ? PH_LAUNCH : PH_LOCKED;
    }
    return PH_LOCKED;
}

/* The breakpoints of the full-load curve (and the governor's) around the engine speed: the
 * explicit integrator stops at them (event EV_KINK) instead of stepping across the kinks of
 * the piecewise-linear curve, which would cost rejected steps and accuracy. */
static void set_kinks(pt_perf_sim *s, double t, const double *y)
{
    s->kink_lo = -HUGE_VAL;
    s->kink_hi = HUGE_VAL;
    if (!(s->phase == PH_LOCKED && s->kind == DT_GEARED && s->src == SRC_ENGINE) || s->o.integrator == PT_PERF_INTEGRATOR_CVODE) return;
    double v = y[0] > 0.0 ? y[0] : 0.0, slip_f = 1.0;
    if (s->o.tyre_slip && s->m->def.tyres.slip_model != PT_SLIP_NONE) {
        ev e;
        pti_perf_eval(s, t, v, y[1], s->phase, s->gear, 1, &e);
        slip_f = 1.0 / (1.0 - e.slip);
    }
    double we = v * slip_f * s->ratio[s->gear] / s->r;
    const pt_table1d *fl = s->m->full_load;
    double wmax = s->m->def.engine.max_speed_radps;
    for (int i = 0; i < fl->n + 2; i++) {
        double x = i < fl->n ? fl->x[i] : (i == fl->n ? wmax : 1.02 * wmax);
        if (i < fl->n && x >= wmax) continue;
        /* the upshift event owns the shift speed */
        if (auto_gears(s) && s->gear + 1 < s->n_gears && x >= s->w_shift * (1.0 - 1e-9)) continue;
        if (x <= we && x > s->kink_lo) s->kink_lo = x;
        if (x > we && x < s->kink_hi) s->kink_hi = x;
    }
}

/* step limit: land just past the next kink or the shift speed, predicted from dw/dt */
static double step_limit(double t, const double *y, const double *yd, void *user)
{
    (void)t;
    const pt_perf_sim *s = user;
    if (!(s->phase == PH_LOCKED && s->kind == DT_GEARED && s->src == SRC_ENGINE)) return HUGE_VAL;
    double k = s->ratio[s->gear] / s->r, we = y[0] * k, dw = yd[0] * k;
    double h = HUGE_VAL;
    if (dw > 0.0) {
        double target = s->kink_hi;
        if (auto_gears(s) && s->gear + 1 < s->n_gears && s->w_shift < target) target = s->w_shift;
        if (isfinite(target)) h = (target - we) / dw;
    } else if (dw < 0.0 && isfinite(s->kink_lo)) {
        h = (we - s->kink_lo) / -dw;
    }
    if (!(h > 0.0)) return HUGE_VAL;
    return 1.02 * h + 1e-6;
}

/* fresh: the start of a run (counts from 0, no step size carried over) */
static pt_status integ_reset(pt_perf_sim *s, double t, const double *y, int fresh, pt_diag *diag)
{
    set_kinks(s, t, y);
    return fresh ? pt_ode_reinit(s->ode, t, y, diag) : pt_ode_reset(s->ode, t, y, diag);
}

static pt_status integ_advance(pt_perf_sim *s, double t_out, double *t, double *y, int *evk, int *dir, pt_diag *diag)
{
    return pt_ode_advance(s->ode, t_out, t, y, evk, dir, diag);
}

pt_status pt_perf_run(pt_perf_sim *s, pt_perf_result *r, pt_diag *diag)
{
    memset(r, 0, sizeof *r);
    r->converter_stall_speed_radps = NAN;
    r->converter_lockup_time_s = NAN;
    for (int k = 0; k < NEV; k++) s->target_t[k] = -1.0;
    {
        const double vt[4] = {pt_kmh_to_mps(100.0), pt_mph_to_mps(60.0), pt_kmh_to_mps(80.0), pt_kmh_to_mps(120.0)};
        for (int k = 0; k < 4; k++)
            if (s->o.v0_mps >= vt[k] - 1e-9) s->target_t[EV_V100 + k] = -2.0; /* not applicable */
    }
    s->n_trace = 0;
    double y[NY] = {0};
    double t = 0.0;
    y[0] = s->o.v0_mps;
    if (s->kind == DT_CPP && !s->o.traction_limit && y[0] < CPP_V_START_MPS) {
        /* F = P eta / v is singular at rest: start from the closed form of the first 1 cm/s */
        double me = mass_eff(s, PH_LOCKED, -1, 0.0), pw = s->power_w * s->eta;
        t = me * (CPP_V_START_MPS * CPP_V_START_MPS - y[0] * y[0]) / (2.0 * pw);
        y[1] = me * (pow(CPP_V_START_MPS, 3) - pow(y[0], 3)) / (3.0 * pw);
        y[2] = s->power_w * t;
        y[3] = y[2] * (1.0 - s->eta);
        y[0] = CPP_V_START_MPS;
    }
    double u0 = throttle_at(s, t);
    if (s->kind == DT_GEARED) {
        if (s->o.mode == PT_PERF_PCP && s->o.gear_by_time)
            s->gear = gear_from_table(s, t);
        else if (s->o.start_gear >= 0)
            s->gear = s->o.start_gear < s->n_gears ? s->o.start_gear : s->n_gears - 1;
        else
            s->gear = !(y[0] > 0.0)                ? 0
                      : s->o.mode == PT_PERF_PCP ? lowest_gear_for(s, y[0])
                                                 : start_gear_for(s, y[0]);
    } else {
        s->gear = 0;
    }
    s->phase = (s->kind == DT_GEARED || s->kind == DT_CVT) ? engage_phase(s, s->gear, y[0], u0) : PH_LOCKED;
    if (s->conv) {
        ev e0;
        pti_perf_eval(s, t, y[0], y[1], s->phase, s->gear, 1, &e0);
        r->converter_stall_speed_radps = e0.we;
        if (s->phase == PH_LOCKED) r->converter_lockup_time_s = t;
    }
    double ke_t0 = 0.5 * s->mass * y[0] * y[0], ke_r0 = kinetic_rot(s, y[0], s->phase, s->gear, pti_perf_ratio_of(s, s->gear, y[0]));
    if (s->kind == DT_CPP && !s->o.traction_limit && s->o.v0_mps < CPP_V_START_MPS) {
        ke_t0 = 0.5 * s->mass * s->o.v0_mps * s->o.v0_mps;
        /* the closed-form start put 1/2 m_eff v^2 into the audit's source work */
        ke_r0 = kinetic_rot(s, s->o.v0_mps, s->phase, s->gear, 0.0);
    }
    /* a PCP history defines the run length */
    double t_end = s->o.t_max_s;
    if (s->o.mode == PT_PERF_PCP) t_end = s->o.throttle_by_time->x[s->o.throttle_by_time->n - 1];
    pt_status st = integ_reset(s, t, y, 1, diag);
    if (st != PT_OK) return st;
    double shift_loss = 0.0, lock_loss = 0.0;
    double dt = s->o.sample_dt_s;
    double t_next_sample = t;
    if (dt > 0.0) {
        record(s, t, y, r);
        t_next_sample = t + dt;
    }
    double t_all_done = -1.0;
    int done = 0, guard = 0;
    while (!done) {
        if (++guard > 100000) return pt_diag_fail_value(diag, PT_ERR_SOLVER, "perf", "too many events", t, NULL);
        double t_stop = t_end;
        if (dt > 0.0 && t_next_sample < t_stop) t_stop = t_next_sample;
        if ((s->phase == PH_SHIFT || s->phase == PH_TORQUE || s->phase == PH_INERTIA) && s->t_shift_end < t_stop)
            t_stop = s->t_shift_end;
        /* PCP breakpoints: throttle kinks and gear changes restart the integrator */
        const pt_table1d *bps[2] = {s->o.mode == PT_PERF_PCP ? s->o.throttle_by_time : NULL,
                                    s->o.mode == PT_PERF_PCP ? s->o.gear_by_time : NULL};
        for (int b = 0; b < 2; b++) {
            if (!bps[b]) continue;
            for (int k = 0; k < bps[b]->n; k++)
                if (bps[b]->x[k] > t + 1e-12) {
                    if (bps[b]->x[k] < t_stop) t_stop = bps[b]->x[k];
                    break;
                }
        }
        int evk = -1, dir = 0;
        double tn;
        st = integ_advance(s, t_stop, &tn, y, &evk, &dir, diag);
        if (st != PT_OK) return st;
        t = tn;
        int restart = 0;
        if (evk >= 0) {
            if (evk == EV_PHASE && (s->phase == PH_LOCKED || s->phase == PH_CONV) && s->kind == DT_GEARED) {
                double ke0 = kinetic_total(s, y[0]);
                if (r->n_shifts < PT_MAX_GEARS) {
                    r->shift_speeds_mps[r->n_shifts] = y[0];
                    r->shift_times_s[r->n_shifts] = t;
                    r->shift_from_gear[r->n_shifts] = s->gear;
                    r->n_shifts++;
                }
                s->next_gear = s->gear + 1;
                if (s->c2c) {
                    /* clutch to clutch: the torque phase, then the inertia phase (no interruption) */
                    s->conv_locked = s->phase == PH_LOCKED;
                    s->t_shift_start = t;
                    if (s->tdef->shift_torque_phase_s > 0.0) {
                        s->phase = PH_TORQUE;
                        s->t_shift_end = t + s->tdef->shift_torque_phase_s;
                    } else {
                        ev e;
                        pti_perf_eval(s, t, y[0], y[1], PH_TORQUE, s->gear, 1, &e);
                        s->w_sync = e.w_in;
                        s->phase = PH_INERTIA;
                        s->t_shift_end = t + s->tdef->shift_inertia_phase_s;
                    }
                } else if (s->shift_time_s > 0.0) {
                    ev e0;
                    pti_perf_eval(s, t, y[0], y[1], s->phase, s->gear, 1, &e0);
                    s->w_shift_from = e0.we;
                    s->t_shift_start = t;
                    s->phase = PH_SHIFT;
                    s->t_shift_end = t + s->shift_time_s;
                    r->shift_interruption_s += s->shift_time_s;
                } else {
                    s->gear = s->next_gear;
                }
                shift_loss += ke0 - kinetic_total(s, y[0]);
                restart = 1;
            } else if (evk == EV_PHASE && s->phase == PH_LAUNCH) {
                /* with tyre slip the clutch locks before v N / r reaches the launch speed: the
                 * small jump of the rotating energy is clutch work */
                double ke0 = kinetic_total(s, y[0]);
                s->phase = PH_LOCKED;
                lock_loss += ke0 - kinetic_total(s, y[0]);
                r->launch_lockup_time_s = t;
                restart = 1;
            } else if (evk == EV_LOCKUP && s->phase == PH_CONV) {
                /* the lock-up clutch closes: the engine side drops to the turbine speed, the
                 * jump of its energy is the lock-up clutch's work */
                double ke0 = kinetic_total(s, y[0]);
                s->phase = PH_LOCKED;
                lock_loss += ke0 - kinetic_total(s, y[0]);
                r->converter_lockup_time_s = t;
                restart = 1;
            } else if (evk >= EV_V100 && evk <= EV_X1000) {
                if (dir > 0 && s->target_t[evk] == -1.0) s->target_t[evk] = t;
                if (evk == EV_X400) r->speed_at_400_m_mps = y[0];
            } else if (evk == EV_STOP) {
                done = 1;
            } else if (evk == EV_KINK) {
                restart = 1;
            } else if (evk == EV_DOWN) {
                double ke0 = kinetic_total(s, y[0]);
                double u = throttle_at(s, t);
                if (s->phase == PH_LOCKED && s->gear > 0) {
                    s->gear--;
                    s->phase = PH_LOCKED;
                } else if (s->phase == PH_LOCKED) {
                    s->phase = u > 0.01 ? PH_LAUNCH : PH_NEUTRAL;
                } else if (s->phase == PH_LAUNCH) {
                    s->phase = PH_NEUTRAL;
                } else if (s->phase == PH_NEUTRAL) {
                    s->gear = lowest_gear_for(s, y[0]);
                    s->phase = engage_phase(s, s->gear, y[0], u);
                }
                shift_loss += ke0 - kinetic_total(s, y[0]);
                restart = 1;
            }
            /* roots located at the same instant are reported one at a time: check the others */
            const double vt[4] = {pt_kmh_to_mps(100.0), pt_mph_to_mps(60.0), pt_kmh_to_mps(80.0), pt_kmh_to_mps(120.0)};
            for (int k = 0; k < 4; k++)
                if (s->target_t[EV_V100 + k] == -1.0 && y[0] >= vt[k] * (1.0 - 1e-12)) s->target_t[EV_V100 + k] = t;
            if (s->target_t[EV_X400] == -1.0 && y[1] >= 400.0 * (1.0 - 1e-12)) {
                s->target_t[EV_X400] = t;
                r->speed_at_400_m_mps = y[0];
            }
            if (s->target_t[EV_X1000] == -1.0 && y[1] >= 1000.0 * (1.0 - 1e-12)) s->target_t[EV_X1000] = t;
            if (s->o.stop_speed_mps > 0.0 && y[0] >= s->o.stop_speed_mps * (1.0 - 1e-12)) done = 1;
            if (dt > 0.0) record(s, t, y, r);
        }
        if (s->phase == PH_SHIFT && t >= s->t_shift_end - 1e-12) {
            double ke0 = kinetic_total(s, y[0]);
            s->gear = s->next_gear;
            s->phase = PH_LOCKED;
            shift_loss += ke0 - kinetic_total(s, y[0]);
            restart = 1;
        } else if (s->phase == PH_TORQUE && t >= s->t_shift_end - 1e-12) {
            double ke0 = kinetic_total(s, y[0]);
            ev e;
            pti_perf_eval(s, t, y[0], y[1], PH_TORQUE, s->gear, 1, &e);
            s->w_sync = e.w_in;
            s->phase = PH_INERTIA;
            s->t_shift_end = t + s->tdef->shift_inertia_phase_s;
            shift_loss += ke0 - kinetic_total(s, y[0]);
            restart = 1;
        } else if (s->phase == PH_INERTIA && t >= s->t_shift_end - 1e-12) {
            double ke0 = kinetic_total(s, y[0]);
            s->gear = s->next_gear;
            s->phase = s->conv && !s->conv_locked ? engage_phase(s, s->gear, y[0], throttle_at(s, t)) : PH_LOCKED;
            if (s->conv && !s->conv_locked && s->phase == PH_LOCKED) r->converter_lockup_time_s = t;
            shift_loss += ke0 - kinetic_total(s, y[0]);
            restart = 1;
        }
        if (s->o.mode == PT_PERF_PCP && s->o.gear_by_time && s->kind == DT_GEARED) {
            int g = gear_from_table(s, t);
            int cur = (s->phase == PH_NEUTRAL) ? -1 : s->gear;
            if (s->phase == PH_SHIFT) cur = s->next_gear;
            if (g != cur) {
                double ke0 = kinetic_total(s, y[0]);
                if (g >= 0 && cur >= 0 && r->n_shifts < PT_MAX_GEARS) {
                    r->shift_speeds_mps[r->n_shifts] = y[0];
                    r->shift_times_s[r->n_shifts] = t;
                    r->shift_from_gear[r->n_shifts] = cur;
                    r->n_shifts++;
                }
                if (g >= 0 && cur >= 0 && s->shift_time_s > 0.0) {
                    s->next_gear = g;
                    s->phase = PH_SHIFT;
                    s->t_shift_end = t + s->shift_time_s;
                } else {
                    s->gear = g >= 0 ? g : s->gear;
                    s->phase = engage_phase(s, g, y[0], throttle_at(s, t));
                }
                shift_loss += ke0 - kinetic_total(s, y[0]);
                restart = 1;
            }
        }
        if (y[0] < 0.0) {
            y[0] = 0.0;
            restart = 1;
        }
        if (s->o.mode == PT_PERF_PCP) restart = 1; /* kinks of the pedal history */
        if (restart) {
            st = integ_reset(s, t, y, 0, diag);
            if (st != PT_OK) return st;
        }
        if (dt > 0.0 && t >= t_next_sample - 1e-12) {
            if (evk < 0) record(s, t, y, r);
            while (t_next_sample <= t + 1e-12) t_next_sample += dt;
        }
        if (t >= t_end - 1e-12) done = 1;
        if (s->o.mode != PT_PERF_PCP && s->o.stop_speed_mps <= 0.0) {
            int all = 1;
            for (int k = EV_V100; k <= EV_X1000; k++)
                if (s->target_t[k] == -1.0) all = 0;
            if (all && t_all_done < 0.0) t_all_done = t;
            ev e;
            pti_perf_eval(s, t, y[0], y[1], s->phase, s->gear, 1, &e);
            if (all && t > t_all_done + 10.0) done = 1;
            if (t > 5.0 && (s->phase == PH_LOCKED || s->phase == PH_CONV) && e.a < 0.02 &&
                (s->kind != DT_GEARED || s->gear == s->n_gears - 1 || e.a < 0.0)) done = 1;
            if (t > 5.0 && e.a <= 0.0 && y[0] <= 1e-6) done = 1;
        }
    }
    pt_ode_counts(s->ode, &r->steps, &r->rhs_evals);
    double nanv = NAN;
    r->t_0_100_kmh_s = s->target_t[EV_V100] >= 0.0 ? s->target_t[EV_V100] : nanv;
    r->t_0_60_mph_s = s->target_t[EV_V60MPH] >= 0.0 ? s->target_t[EV_V60MPH] : nanv;
    r->t_0_400_m_s = s->target_t[EV_X400] >= 0.0 ? s->target_t[EV_X400] : nanv;
    r->t_0_1000_m_s = s->target_t[EV_X1000] >= 0.0 ? s->target_t[EV_X1000] : nanv;
    r->t_80_120_kmh_s = (s->target_t[EV_V80] >= 0.0 && s->target_t[EV_V120] >= 0.0)
                            ? s->target_t[EV_V120] - s->target_t[EV_V80]
                            : nanv;
    if (s->o.v0_mps > 0.0) {
        /* the 0-X times are meaningless from a rolling start */
        if (s->o.v0_mps > pt_kmh_to_mps(80.0)) r->t_80_120_kmh_s = nanv;
    }
    r->t_end_s = t;
    r->v_end_mps = y[0];
    r->x_end_m = y[1];
    pt_perf_audit *a = &r->audit;
    a->engine_j = y[2];
    a->driveline_loss_j = y[3];
    a->clutch_loss_j = y[4] + lock_loss;
    a->slip_loss_j = y[5];
    a->aero_j = y[6];
    a->rolling_j = y[7];
    a->grade_j = y[8];
    a->shift_loss_j = shift_loss + y[9];
    a->kinetic_translational_j = 0.5 * s->mass * y[0] * y[0] - ke_t0;
    a->kinetic_rotational_j = kinetic_rot(s, y[0], s->phase, s->gear, pti_perf_ratio_of(s, s->gear, y[0])) - ke_r0;
    a->residual_j = a->engine_j - (a->driveline_loss_j + a->clutch_loss_j + a->slip_loss_j + a->shift_loss_j +
                                   a->aero_j + a->rolling_j + a->grade_j + a->kinetic_translational_j +
                                   a->kinetic_rotational_j);
    if (!(r->x_end_m > 0.0) && s->o.mode != PT_PERF_PCP)
        return pt_diag_fail(diag, PT_ERR_INFEASIBLE, "perf", "the vehicle cannot move off (resistance exceeds tractive force)",
                            NULL);
    return PT_OK;
}
