/* pt_driveline.h - driveline dynamics from a vehicle model (book chapter 6): the driveline in one
 * gear as a bond graph (pt_bondgraph.h), its modes, frequency responses and tip-in response,
 * and the same network exported to the mechanics engine (pt_mechanics.h) for backlash.
 * docs/driveline.md writes out the four models, the parameters and the analyses.
 *
 *   pt_dl_opts o = pt_dl_opts_default();  o.kind = PT_DL_FULL;  o.gear = 0;
 *   pt_dl *dl;  pt_dl_create(model, &o, &dl, diag);
 *   pt_dl_modes(dl, modes, shapes, diag);     eigenvalues, frequencies, damping, mode shapes
 *   pt_dl_frf(dl, PT_DL_IN_ENGINE_TORQUE, PT_DL_OUT_SHAFT_TORQUE, f_hz, n, mag, phase, diag);
 *   pt_dl_tip_in(dl, &tip, record, user, &result, diag);
 *
 * The positions along the driveline are the engine (engine.inertia_kgm2), the gearbox input
 * (clutch disc, gearbox and gear inertias: the component layer's gear inertia), the wheels (the
 * component layer's wheel-side inertia: wheels, axles, propeller shaft) and the vehicle body
 * (vehicle.mass_kg). The couplings between them are the clutch torsional damper (engine |
 * gearbox), the drive shaft (gearbox | wheels, at wheel speed) and the tyre's longitudinal slip
 * (wheels | body). A coupling the model leaves rigid joins its neighbours into one inertia
 * (lumped at the speed of its last position), so the rigid model is the vehicle's mass times
 * the mass factor. Every quantity is a deviation from the steady state at the operating speed:
 * the road load is linearised there as a resistance dF/dv = B + 2 C v. Gears are ideal
 * (lossless) transformers unless opts.efficiency (pt_dl_efficiency). SI units; the driveline is
 * immutable after create.
 */
#ifndef PT_DRIVELINE_H
#define PT_DRIVELINE_H

#include "pt/pt_export.h"

#include "pt/pt_bondgraph.h"
#include "pt/pt_mechanics.h"
#include "pt/pt_status.h"
#include "pt/pt_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pt_dl_kind {
    PT_DL_RIGID = 0, /* one inertia: the vehicle with everything reflected (the mass factor) */
    PT_DL_CLUTCH,    /* engine | clutch damper | the rest */
    PT_DL_SHAFT,     /* engine and gearbox | drive shaft | the rest */
    PT_DL_FULL,      /* engine | clutch damper | gearbox | drive shaft | the rest */
    PT_DL_KIND_COUNT_
} pt_dl_kind;

/* "rigid", "clutch", "shaft", "full" and back; PT_ERR_UNKNOWN_KEY otherwise. */
PT_API pt_status pt_dl_kind_from_name(const char *name, pt_dl_kind *kind);
PT_API const char *pt_dl_kind_name(pt_dl_kind kind);

/* Inputs (the model's two sources) and outputs. */
typedef enum pt_dl_input {
    PT_DL_IN_ENGINE_TORQUE = 0, /* "engine_torque": N m on the crankshaft, driving */
    PT_DL_IN_ROAD_LOAD,         /* "road_load": N on the body, resisting */
    PT_DL_INPUT_COUNT_
} pt_dl_input;

typedef enum pt_dl_output {
    PT_DL_OUT_SHAFT_TORQUE = 0, /* "shaft_torque": N m in the drive shafts (all wheels together) */
    PT_DL_OUT_VEHICLE_ACCEL,    /* "vehicle_accel": m/s^2 of the body */
    PT_DL_OUT_ENGINE_SPEED,     /* "engine_speed": rad/s of the engine (a deviation) */
    PT_DL_OUT_VEHICLE_SPEED,    /* "vehicle_speed": m/s of the body (a deviation) */
    PT_DL_OUTPUT_COUNT_
} pt_dl_output;

/* By name; PT_ERR_UNKNOWN_KEY otherwise. */
PT_API pt_status pt_dl_input_from_name(const char *name, pt_dl_input *input);
PT_API pt_status pt_dl_output_from_name(const char *name, pt_dl_output *output);
PT_API const char *pt_dl_input_name(pt_dl_input input);
PT_API const char *pt_dl_output_name(pt_dl_output output);

typedef struct pt_dl_opts {
    pt_dl_kind kind;
    int gear;                    /* 0-based gear in use */
    double speed_mps;            /* operating speed (>= 0) where the road load is linearised */
    int tyre_slip;               /* 1: the tyre's linear slip stiffness as a resistance between the
                                  * wheels and the body (needs speed_mps > 0) */
    pt_signal_def engine_torque; /* the engine torque over time for pt_dl_tip_in (constant 0 by
                                  * default: a step or ramp of the tip-in torque) */
    int efficiency;              /* 1: the gears' efficiency (the vehicle's transmission efficiency
                                  * keys, linearised in the drive direction; pt_dl_efficiency) */
    pt_signal_def road_load;     /* the road-load input over time, N resisting at the body (constant
                                  * 0 by default; a bump: pt_dl_bump_signal). Tables are copied */
} pt_dl_opts;

/* rigid, gear 0, 20 km/h, no tyre slip, lossless gears, engine torque and road load constant 0. */
PT_API pt_dl_opts pt_dl_opts_default(void);

typedef struct pt_dl pt_dl;

/* Builds the driveline of model (an engine with a geared transmission) and its linear model.
 * Errors (field in the vehicle file's terms): PT_ERR_UNSUPPORTED (no engine or no gears;
 * "transmission.gear_ratios"), PT_ERR_OUT_OF_RANGE ("gear", "speed_mps"), PT_ERR_MISSING (a
 * compliant model without its stiffness, "driveline.clutch_stiffness_nm_per_rad" or
 * "driveline.shaft_stiffness_nm_per_rad"; an inertia the model needs is 0, e.g.
 * "engine.inertia_kgm2"), PT_ERR_INVALID_ARG (the signal, "engine_torque"), PT_ERR_NO_MEMORY,
 * and the bond-graph engine's errors. model must outlive nothing: the driveline copies what it
 * uses. */
PT_API pt_status pt_dl_create(const pt_model *model, const pt_dl_opts *opts, pt_dl **out, pt_diag *diag);
PT_API void pt_dl_destroy(pt_dl *dl);

PT_API pt_dl_kind pt_dl_get_kind(const pt_dl *dl);
PT_API int pt_dl_gear(const pt_dl *dl);          /* 0-based */
PT_API double pt_dl_overall_ratio(const pt_dl *dl); /* gear x final drive */
/* The bond graph's model (states, elements; owned by dl). */
PT_API const pt_bg_model *pt_dl_bg_model(const pt_dl *dl);
PT_API int pt_dl_state_count(const pt_dl *dl);

/* The lumped inertias along the driveline, engine first: "engine", "gearbox", "wheels",
 * "vehicle" (those the model has). Value in its own coordinate (kg m^2 at its speed; the
 * vehicle in kg at the body's speed) and the ratio of its speed to the engine's (1 for the
 * engine and gearbox, 1/n at the wheels, r/n for the body). */
PT_API int pt_dl_inertia_count(const pt_dl *dl);
PT_API const char *pt_dl_inertia_name(const pt_dl *dl, int k);
PT_API double pt_dl_inertia_value(const pt_dl *dl, int k);
PT_API double pt_dl_inertia_speed_ratio(const pt_dl *dl, int k);
/* The road load's linearised resistance dF/dv at the operating speed, N s/m. */
PT_API double pt_dl_road_resistance_nspm(const pt_dl *dl);
/* The gears' efficiency the model uses: 1 for lossless gears (the default); with opts.efficiency
 * the slope dT_out/dT_in of the component layer's driveline transfer (pt_driveline_output_nm) at
 * the operating point's steady driving torque. Everything behind the gear (wheels, body, drive
 * shaft, tyre, road) then enters as its equivalent seen from the engine, its impedance / eta:
 * the inertia values above are those; the outputs are physical. Valid while the driveline
 * drives (the steady torque plus its deviation stays >= 0); in overrun the factor would be the
 * overrun efficiency. */
PT_API double pt_dl_efficiency(const pt_dl *dl);

/* The linear model: a (n x n), b (n x 2: the inputs), c (4 x n: the outputs), d (4 x 2),
 * row-major, owned by dl. */
PT_API const double *pt_dl_a(const pt_dl *dl);
PT_API const double *pt_dl_b(const pt_dl *dl);
PT_API const double *pt_dl_c(const pt_dl *dl);
PT_API const double *pt_dl_d(const pt_dl *dl);

/* ---- modes -------------------------------------------------------------------------------- */

typedef struct pt_dl_mode {
    double re, im;          /* the eigenvalue, 1/s */
    double freq_hz;         /* |lambda| / 2 pi (pt_bg_mode) */
    double damping_ratio;   /* -re / |lambda| */
    double time_constant_s; /* -1 / re of a real mode; 0 for a pair or a zero eigenvalue */
} pt_dl_mode;

/* Eigenvalues and right eigenvectors of the n x n row-major a (LAPACK dgeev), in the order of
 * pt_bg_eigenvalues (by modulus, a pair's negative imaginary part first); the eigenvector of
 * eigenvalue k is column k of vr_re + j vr_im (n x n, row-major), of unit 2-norm. Errors:
 * PT_ERR_INVALID_ARG, PT_ERR_SOLVER, PT_ERR_NO_MEMORY. */
PT_API pt_status pt_bg_eigenvectors(int n, const double *a, double *re, double *im, double *vr_re, double *vr_im,
                                    pt_diag *diag);

/* Every mode of the driveline (n = pt_dl_state_count of them, in eigenvalue order) and its
 * shape: shapes[k * n_inertias + i] the speed of inertia i referred to the engine (its speed
 * over its speed ratio) in mode k, divided by the inertia of largest modulus so that one entry
 * is 1; the real part of that complex ratio (a lightly damped mode is nearly real). shapes may
 * be NULL. Errors: as pt_bg_eigenvectors. */
PT_API pt_status pt_dl_modes(const pt_dl *dl, pt_dl_mode *modes, double *shapes, pt_diag *diag);

/* The exact discrete-time step of dx/dt = A x + B u over h_s for an input linear over the step,
 * u(t + tau) = u(t) + tau du/dt: x(t + h) = phi x(t) + gamma0 u(t) + gamma1 du/dt (the matrix
 * exponential of the augmented system; a step or ramp input is linear between its breaks). a
 * n x n, b n x m, phi n x n, gamma0 and gamma1 n x m, row-major. Errors: PT_ERR_INVALID_ARG,
 * PT_ERR_NO_MEMORY. */
PT_API pt_status pt_bg_discretize(int n, int m, const double *a, const double *b, double h_s, double *phi,
                                  double *gamma0, double *gamma1, pt_diag *diag);

/* ---- frequency response ------------------------------------------------------------------- */

/* |H| and phase (degrees) from input to output at the n_points frequencies f_hz (pt_bg_frf). */
PT_API pt_status pt_dl_frf(const pt_dl *dl, pt_dl_input input, pt_dl_output output, const double *f_hz, int n_points,
                           double *magnitude, double *phase_deg, pt_diag *diag);

/* ---- tip-in / tip-out --------------------------------------------------------------------- */

/* How the tip-in is computed: the exact discrete-time solution of the bond graph's linear
 * equations (pt_bg_discretize; exact for a step or ramp of engine torque), the bond graph's own
 * simulation (pt_bg_simulate, DP5), or the mechanics export (pt_dl_mech_net, pt_mech_simulate;
 * the only route with backlash). */
typedef enum pt_dl_sim_method { PT_DL_SIM_EXACT = 0, PT_DL_SIM_BONDGRAPH, PT_DL_SIM_MECHANICS } pt_dl_sim_method;

typedef struct pt_dl_tip_opts {
    double t_end_s;      /* > 0 */
    double dt_out_s;     /* > 0: rows at 0, dt, 2 dt, ... and t_end */
    double backlash_rad; /* >= 0: total backlash of the drive shaft (forces PT_DL_SIM_MECHANICS) */
    pt_dl_sim_method method;
    double rel_tol, abs_tol; /* the integrators' (bond graph, mechanics) */
} pt_dl_tip_opts;

/* 2 s, rows every 1 ms, no backlash, exact, rel_tol 1e-8, abs_tol 1e-10. */
PT_API pt_dl_tip_opts pt_dl_tip_opts_default(void);

/* The tip-in figures. The steady shaft torque a compliant driveline settles to is the one the
 * rigid driveline carries at the same engine torque T and vehicle speed v (the road's slow
 * mode keeps moving long after the shuffle has died): the quasi-static shaft torque
 *   T_qs = n (T - J_up n a_qs / r),  a_qs = (n T / r - R v) / (m gamma)
 * with J_up the engine and gearbox inertias, m gamma the mass times the mass factor and R the
 * road's resistance; final_shaft_torque_nm is T_qs at t_end. */
typedef struct pt_dl_tip_result {
    double peak_shaft_torque_nm;  /* the largest shaft torque in the direction of the final one */
    double final_shaft_torque_nm; /* T_qs at t_end */
    double overshoot_pct;         /* 100 (peak - final) / final */
    double settling_time_s;       /* the first row time after which |T_s - T_qs| stays within
                                   * 2 % of |final| (t_end when it never does: settled 0) */
    int settled;                  /* 1 when the last row is inside the band */
    double peak_jerk_mps3;        /* the largest |d(vehicle_accel)/dt| */
    long rows;
} pt_dl_tip_result;

/* Called for every row with the four outputs (pt_dl_output order) and the jerk; non-zero
 * stops (PT_ERR_INFEASIBLE, field "record"). */
typedef int (*pt_dl_record_fn)(void *user, double t_s, const double *outputs, double jerk_mps3);

/* Simulates the response to the engine torque signal of the options from rest (all deviations
 * 0). Jerk: C_a (A x + B u) + D_a du/dt from the linear model (the jump of a step itself, an
 * infinite jerk of a rigid model, is not counted); the mechanics route's the difference of the
 * acceleration between rows. record may be NULL. Errors: PT_ERR_INVALID_ARG (opts),
 * PT_ERR_UNSUPPORTED (mechanics or backlash without a compliant shaft: field "backlash_rad"),
 * PT_ERR_NO_MEMORY, and the simulators' errors. */
PT_API pt_status pt_dl_tip_in(const pt_dl *dl, const pt_dl_tip_opts *opts, pt_dl_record_fn record, void *user,
                              pt_dl_tip_result *result, pt_diag *diag);

/* The driveline as a mechanics network (a model with a compliant drive shaft): one inertia per
 * lumped inertia (the body as a rotation of 1 rad per metre, its mass as the inertia), the
 * couplings as spring-dampers (the shaft an elasto-backlash of total backlash backlash_rad
 * when > 0), the ratios as ideal gears, the road resistance a damper to ground, the engine
 * torque a torque source with the options' signal. Elements "engine", ..., "vehicle",
 * "clutch", "shaft", "tyre", "engine_torque". Errors: PT_ERR_UNSUPPORTED (no compliant shaft;
 * field "backlash_rad"), PT_ERR_OUT_OF_RANGE (backlash_rad < 0), the mechanics engine's
 * errors. */
PT_API pt_status pt_dl_mech_net(const pt_dl *dl, double backlash_rad, pt_mech_net **out, pt_diag *diag);

/* ---- road bump ---------------------------------------------------------------------------- */

/* A bump: a force at the tyres resisting the motion, a half-sine F sin(pi (t - t0) / D) over
 * D (sampled at PT_DL_BUMP_POINTS points and linear between them, a table the exact route
 * follows exactly; the sampling departs from the sine by at most F (pi / 40)^2 / 8 = 0.08 % of
 * F) or a rectangular pulse of F over D (PT_SIGNAL_PULSE with one period). */
typedef enum pt_dl_bump_shape { PT_DL_BUMP_HALF_SINE = 0, PT_DL_BUMP_PULSE } pt_dl_bump_shape;
#define PT_DL_BUMP_POINTS 41

/* The road-load signal of a bump starting at start_s; table_t_s and table_y (PT_DL_BUMP_POINTS
 * each) hold the half-sine's points until pt_dl_create has copied them. */
PT_API pt_signal_def pt_dl_bump_signal(pt_dl_bump_shape shape, double force_n, double duration_s, double start_s,
                                       double *table_t_s, double *table_y);

typedef struct pt_dl_bump_result {
    double peak_shaft_torque_nm;   /* the shaft torque (a deviation) of the largest modulus, signed */
    double peak_dynamic_torque_nm; /* the largest T_s - T_qs (the quasi-static torque of
                                    * pt_dl_tip_result with the road force in a_qs), signed */
    double settling_time_s;        /* the first row time after which |T_s - T_qs| stays within
                                    * 2 % of |peak_dynamic_torque_nm| */
    int settled;                   /* 1 when the last row is inside that band */
    double peak_accel_mps2;        /* the body's acceleration of the largest modulus, signed */
    double peak_jerk_mps3;
    long rows;
} pt_dl_bump_result;

/* The response to the driveline's input signals (a bump in road_load, usually with a constant
 * engine torque) by the route of opts, as pt_dl_tip_in, with the bump's figures. */
PT_API pt_status pt_dl_bump(const pt_dl *dl, const pt_dl_tip_opts *opts, pt_dl_record_fn record, void *user,
                            pt_dl_bump_result *result, pt_diag *diag);

/* ---- clutch engagement -------------------------------------------------------------------- */

/* An engagement on the mechanics engine: the engine, turning slip_speed_radps faster than the
 * gearbox input (every other speed a deviation 0 from the operating point), is joined to the
 * rest through a friction clutch (stick-slip, mu 1 and cgeo 1: its sliding torque is
 * clutch_torque_nm times the normal-force fraction, which is 1 from t = 0 or rises linearly
 * from 0 over ramp_s) while a constant engine_torque_nm drives it. The clutch sits between the
 * engine and the gearbox; in the clutch and full models the clutch disc
 * (transmission.clutch_inertia_kgm2, taken out of the gearbox side) lies between the friction
 * and the clutch damper. The shaft may have backlash (shaft and full models). */
typedef struct pt_dl_engage_opts {
    double slip_speed_radps; /* > 0: the engine's speed above the gearbox input's at t = 0 */
    double engine_torque_nm; /* the engine torque (a deviation: above the steady drive's) */
    double clutch_torque_nm; /* > 0: the clutch's sliding torque at full normal force */
    double ramp_s;           /* >= 0: the normal force rises over ramp_s (0: at once) */
    double backlash_rad;     /* >= 0: the drive shaft's total backlash */
    double t_end_s, dt_out_s;
    double rel_tol, abs_tol; /* the mechanics integrator's */
} pt_dl_engage_opts;

/* 1500 rpm of slip, 50 N m engine, 150 N m clutch at once, no backlash, 2 s, rows every 1 ms,
 * rel_tol 1e-8, abs_tol 1e-10. */
PT_API pt_dl_engage_opts pt_dl_engage_opts_default(void);

typedef struct pt_dl_engage_result {
    int locked;                  /* the clutch is stuck at the end */
    double lockup_time_s;        /* the last time it stuck (-1: it does not stay stuck) */
    double slip_energy_j;        /* the integral of T_c |w_e - w_disc| (trapezoid over every row,
                                  * an event's two limits included) */
    double peak_shaft_torque_nm; /* of the largest modulus, with its sign */
    double peak_jerk_mps3;       /* the largest |a_i - a_(i-1)| / dt over the grid rows */
    int n_clutch_events;         /* the clutch's mode changes */
    long rows;
} pt_dl_engage_result;

/* The record of pt_dl_engage gets PT_DL_ENGAGE_OUTPUTS values: the four of pt_dl_output, then
 * the clutch slip w_e - w_disc (rad/s) and the torque it passes on (N m). */
#define PT_DL_ENGAGE_OUTPUTS 6

/* The engagement's mechanics network (elements "engine", "clutch", ["disc", "damper"], the
 * sections, "shaft", "road", "engine_torque"; the initial engine speed set). Errors: the
 * options' (PT_ERR_OUT_OF_RANGE, PT_ERR_INVALID_ARG with the field), PT_ERR_MISSING
 * ("transmission.clutch_inertia_kgm2": a clutch damper without a disc), PT_ERR_UNSUPPORTED
 * (backlash without a compliant shaft), the mechanics engine's. */
PT_API pt_status pt_dl_engage_net(const pt_dl *dl, const pt_dl_engage_opts *opts, pt_mech_net **out, pt_diag *diag);

/* Simulates the engagement (pt_dl_engage_net) and its figures; record (may be NULL) gets the
 * grid rows. Errors: as pt_dl_engage_net, the mechanics engine's. */
PT_API pt_status pt_dl_engage(const pt_dl *dl, const pt_dl_engage_opts *opts, pt_dl_record_fn record, void *user,
                              pt_dl_engage_result *result, pt_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
