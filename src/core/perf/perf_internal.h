/* perf_internal.h - the layout of pt_perf_sim, shared by the performance files (not installed). */
#ifndef PT_PERF_INTERNAL_H
#define PT_PERF_INTERNAL_H

#include "../vehicle/model_internal.h"
#include "pt/pt_component.h"
#include "pt/pt_ode.h"
#include "pt/pt_perf.h"

enum { DT_GEARED, DT_CVT, DT_ELECTRIC, DT_CPP, DT_CTP };
enum { PH_LOCKED, PH_LAUNCH, PH_SHIFT, PH_NEUTRAL };
enum { SRC_ENGINE, SRC_MOTOR };
enum { NY = 9 };
enum { EV_PHASE, EV_V100, EV_V60MPH, EV_V80, EV_V120, EV_X400, EV_X1000, EV_STOP, EV_DOWN, EV_KINK, NEV };

#define CPP_V_START_MPS 0.01

struct pt_perf_sim {
    const pt_model *m;
    pt_perf_opts o;
    int kind, src;
    int n_gears;
    double gear_ratio[PT_MAX_GEARS], fd;
    double ratio[PT_MAX_GEARS]; /* overall */
    double eta_d[PT_MAX_GEARS], eta_o[PT_MAX_GEARS];
    double eta;                 /* overall drive efficiency (CPP, CTP, CVT, electric) */
    double cvt_min, cvt_max;    /* overall CVT ratios */
    double r, mass, mu;
    double i_ws, i_gs[PT_MAX_GEARS], i_e;
    double w_shift, w_down, w_launch, w_idle, w_pp;
    double power_w, ctp_force_n;
    double shift_time_s;
    int loss_model;              /* torque-loss model instead of efficiencies */
    pti_loss loss;               /* its terms (the driveline component) */
    double cos_grade, sin_grade; /* of the constant grade */
    pt_part_throttle_fn ptf;
    void *ptu;
    /* run state */
    int phase, gear, next_gear;
    double t_shift_end;
    double target_t[NEV];
    pt_ode *ode;                 /* DP5, or CVODE when opts.integrator = PT_PERF_INTEGRATOR_CVODE */
    double kink_lo, kink_hi;     /* torque-curve breakpoints around the engine speed (DP5) */
    pt_perf_sample *trace;
    int n_trace, cap;
};

typedef struct ev {
    double v, grade, cth, sth, fr, fa, fg, resist;
    double u, we, wc, torque, ratio;
    double f_avail, fx, slip;
    double p_src, p_dl, p_cl, p_slip;
    double meff, a;
} ev;

/* Evaluates forces, powers and acceleration at (t, v, x) in a phase and gear; limits = 1
 * applies the adhesion limit and tyre slip. */
void pti_perf_eval(const pt_perf_sim *s, double t, double v, double x, int phase, int gear, int limits, ev *e);
double pti_perf_ratio_of(const pt_perf_sim *s, int gear, double v);
/* pt_traction_limit_n with the road angle as cosine and sine */
double pti_traction_limit_cs(const pt_model *m, double cos_theta, double sin_theta, double resist_n, double aero_n,
                             double mass_eff_kg);

#endif
