/* pt_mechanics.h - lumped 1-D mechanical networks (rotational and translational) with friction
 * that sticks and slips, clutches, freewheels, ideal and lossy gears, planetary sets, backlash
 * and end stops: the engine behind clutch engagement, gear shifts and driveline dynamics.
 *
 * The element laws follow the Modelica Standard Library (Mechanics.Rotational/Translational)
 * semantics; docs/mechanics.md writes each one out. A network is built in three steps:
 *
 *   pt_mech_net *net; pt_mech_net_create(&net, diag);
 *   int u; pt_mech_add_signal(net, &sig, &u, diag);           signals (inputs)
 *   int j1; pt_mech_add_element(net, &def, &j1, diag);         elements
 *   pt_mech_connect(net, j1, PT_MECH_FLANGE_B, c1, PT_MECH_FLANGE_A, diag);
 *   pt_mech_set_initial(net, j1, PT_MECH_Q_W, 10.0, diag);     initial state
 *   pt_mech_model_create(net, &model, diag);                   checks and compiles
 *   pt_mech_simulate(model, &opts, outputs, n, record, user, &result, diag);
 *
 * The model is immutable after create and may be shared between threads; each simulate call
 * owns its scratch. Element indices are the order of pt_mech_add_element from 0, signal indices
 * the order of pt_mech_add_signal from 0. SI units throughout: rad, rad/s, N m, kg m^2 for the
 * rotational domain; m, m/s, N, kg for the translational one.
 */
#ifndef PT_MECHANICS_H
#define PT_MECHANICS_H

#include "pt/pt_export.h"

#include "pt/pt_ode.h"
#include "pt/pt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- signals ---------------------------------------------------------------------------- */

typedef enum pt_signal_kind {
    PT_SIGNAL_CONSTANT = 0, /* offset */
    PT_SIGNAL_STEP,         /* offset + (t >= start ? height : 0) */
    PT_SIGNAL_RAMP,         /* offset + height * clip((t - start) / duration, 0, 1) */
    PT_SIGNAL_SINE,         /* offset + (t >= start ? amplitude sin(2 pi f (t - start) + phase) : 0) */
    PT_SIGNAL_PULSE,        /* offset + amplitude during the first width % of each period from start */
    PT_SIGNAL_TABLE,        /* offset + linear interpolation in (t, y) points, named extrapolation */
    PT_SIGNAL_SUM,          /* offset + sum of the term signals */
    PT_SIGNAL_PRODUCT       /* offset + product of the term signals */
} pt_signal_kind;

typedef enum pt_signal_extrap {
    PT_EXTRAP_HOLD = 0,   /* the end values */
    PT_EXTRAP_LINEAR = 1, /* the end segments continued */
    PT_EXTRAP_PERIODIC = 2 /* the table repeated with period t_last - t_first */
} pt_signal_extrap;

#define PT_SIGNAL_MAX_TERMS 8

typedef struct pt_signal_def {
    pt_signal_kind kind;
    double offset;
    double start_s;
    double height;      /* step, ramp */
    double duration_s;  /* ramp, > 0 */
    double amplitude;   /* sine, pulse */
    double freq_hz;     /* sine */
    double phase_rad;   /* sine */
    double width_pct;   /* pulse, 0 < width <= 100 */
    double period_s;    /* pulse, > 0 */
    const double *table_t_s; /* table: n_points strictly increasing times (copied at add) */
    const double *table_y;   /* table: n_points values (copied at add) */
    int n_points;            /* table: >= 2 */
    pt_signal_extrap extrapolation;
    int n_terms;                     /* sum / product: 1..PT_SIGNAL_MAX_TERMS */
    int terms[PT_SIGNAL_MAX_TERMS];  /* indices of signals added before this one */
    const char *name;                /* optional, for messages (copied); default "signal<i>" */
} pt_signal_def;

/* All zero but kind (constant); ramp duration 1 s, pulse width 50 % and period 1 s. */
PT_API pt_signal_def pt_signal_def_default(pt_signal_kind kind);

/* ---- elements --------------------------------------------------------------------------- */

typedef enum pt_mech_kind {
    PT_MECH_INERTIA = 0,     /* rotational body: flange_a = flange_b */
    PT_MECH_MASS,            /* translational body, optional end stops */
    PT_MECH_SPRING,          /* tau = c phi_rel */
    PT_MECH_DAMPER,          /* tau = d w_rel */
    PT_MECH_SPRING_DAMPER,   /* tau = c phi_rel + d w_rel */
    PT_MECH_ELASTO_BACKLASH, /* spring-damper with a dead zone, contact never pulls */
    PT_MECH_CLUTCH,          /* Coulomb friction between flange_a and flange_b, normal-force input */
    PT_MECH_BRAKE,           /* Coulomb friction of a shaft (flange_a = flange_b) against support */
    PT_MECH_BEARING_FRICTION,/* friction torque table of a shaft against support, never free */
    PT_MECH_ONE_WAY_CLUTCH,  /* freewheel in parallel with a clutch */
    PT_MECH_IDEAL_GEAR,      /* phi_a - phi_s = ratio (phi_b - phi_s), lossless */
    PT_MECH_LOSSY_GEAR,      /* as the ideal gear with efficiencies and bearing losses */
    PT_MECH_PLANETARY,       /* (1 + r) w_carrier = w_sun + r w_ring, r = ring / sun teeth */
    PT_MECH_ROLLING_WHEEL,   /* flange_t.s = radius flange_r.phi */
    PT_MECH_TORQUE_SOURCE,   /* torque (force) input(t) x speed factor(w) on its flange, reaction on
                              * support; the factor is the table (held beyond its ends), 1 by default */
    PT_MECH_SPEED_SOURCE,    /* prescribed speed (velocity) of its flange relative to support */
    PT_MECH_QUADRATIC_LOAD,  /* tau = tau_nominal (w / w_nominal)^2 (or w |w| / w_nominal^2) */
    PT_MECH_FIXED,           /* ground at a fixed angle (position) */
    PT_MECH_TORQUE_CONVERTER,/* hydrodynamic converter, pump flange_a, turbine flange_b, the stator's
                              * reaction on the housing (ground): the component layer's law from the
                              * characteristic table_speed (speed ratio) / table_value (capacity
                              * factor K, rad/s / sqrt(N m)) / table_torque_ratio */
    PT_MECH_KIND_COUNT_
} pt_mech_kind;

typedef enum pt_mech_domain { PT_MECH_ROTATIONAL = 0, PT_MECH_TRANSLATIONAL = 1 } pt_mech_domain;

/* Flange indices. Bodies, two-flange elements, brakes and gears: A, B (and SUPPORT where the
 * element has one; an unconnected support is grounded). Sources, loads and fixed: A only (and
 * SUPPORT). Planetary: SUN, CARRIER, RING. Rolling wheel: ROT (rotational), TRANS. For a brake
 * and bearing friction flange_a and flange_b are the same shaft; for bodies too. */
enum {
    PT_MECH_FLANGE_A = 0,
    PT_MECH_FLANGE_B = 1,
    PT_MECH_SUPPORT = 2,
    PT_MECH_SUN = 0,
    PT_MECH_CARRIER = 1,
    PT_MECH_RING = 2,
    PT_MECH_FLANGE_ROT = 0,
    PT_MECH_FLANGE_TRANS = 1,
    PT_MECH_MAX_FLANGES = 3
};

/* Friction law of clutch, brake, one-way clutch (mu table times cgeo fn_max u) and of bearing
 * friction (torque table): rows (speed >= 0 strictly increasing, value), linear interpolation
 * and linear extrapolation beyond the ends. Translational friction: the same with force. A
 * Stribeck law instead of the table when stribeck is 1:
 *   f(v) = f_coulomb + f_stribeck exp(-fexp |v|) + f_prop |v|   (stuck limit f_coulomb + f_stribeck) */
#define PT_MECH_MAX_TABLE 64

typedef struct pt_mech_element_def {
    pt_mech_kind kind;
    const char *name;          /* required, unique, [A-Za-z_][A-Za-z0-9_]*; copied */
    pt_mech_domain domain;     /* spring, damper, spring_damper, elasto_backlash, brake,
                                * bearing_friction, sources, load, fixed; bodies set their own */
    double inertia_kgm2;       /* inertia (>= 0) */
    double mass_kg;            /* mass (>= 0) */
    double stiffness;          /* N m/rad or N/m (>= 0) */
    double damping;            /* N m s/rad or N s/m (>= 0) */
    double backlash;           /* elasto_backlash: total backlash b, rad or m (>= 0) */
    double ratio;              /* gears: i (!= 0); planetary: ring / sun teeth (> 0) */
    double radius_m;           /* rolling wheel (> 0) */
    /* Coulomb friction */
    double fn_max_n;           /* clutch, brake, one-way clutch (>= 0) */
    double cgeo;               /* geometry constant: torque = cgeo fn mu (m); 1 for translational */
    double peak;               /* break-away factor (>= 1) */
    int n_table;               /* rows of table_speed / table_value (1..PT_MECH_MAX_TABLE) */
    double table_speed[PT_MECH_MAX_TABLE]; /* rad/s or m/s, strictly increasing, first >= 0 */
    double table_value[PT_MECH_MAX_TABLE]; /* mu (clutch, brake, one-way), torque/force (bearing) or the
                                            * torque source's speed factor (>= 0); the torque
                                            * converter's capacity factor (> 0, rad/s / sqrt(N m))
                                            * against its speed ratios in table_speed (0 <= sr <= 1,
                                            * at least 2 rows) */
    double table_torque_ratio[PT_MECH_MAX_TABLE]; /* torque converter: torque ratio (> 0) per row */
    int stribeck;              /* bearing friction: 1 = the Stribeck law below instead of the table */
    double f_coulomb, f_stribeck, fexp, f_prop;
    /* lossy gear (constant over speed) */
    double eta1, eta2;         /* 0 < eta <= 1: flange a drives / flange b drives */
    double tau_bf1_nm, tau_bf2_nm; /* bearing friction (>= 0) */
    /* sources, load, friction inputs */
    int signal;                /* torque/force source, speed source, clutch/brake/one-way normal
                                * force u (fn = fn_max u); -1 = none (constant 1 for friction) */
    double tau_nominal;        /* quadratic load: torque (N m) or force (N) at w_nominal */
    double w_nominal;          /* quadratic load: speed (rad/s or m/s, > 0) */
    int odd_law;               /* quadratic load: 0 = same sign both ways, 1 = w |w| */
    /* mass end stops (translational): active when s_min_m < s_max_m */
    double s_min_m, s_max_m;
    double fixed_position;     /* fixed: angle (rad) or position (m) */
} pt_mech_element_def;

/* Zero parameters, domain from the kind, signal -1, cgeo 1, peak 1, eta1 = eta2 = 1,
 * ratio 1, radius 1 m, w_nominal 1, one table row (0, 1), no end stops (s_min = s_max = 0). */
PT_API pt_mech_element_def pt_mech_element_def_default(pt_mech_kind kind);

/* The kind and domain of a file type name and back. Rotational: "inertia", "spring", "damper",
 * "spring_damper", "elasto_backlash", "clutch", "brake", "bearing_friction", "one_way_clutch",
 * "ideal_gear", "lossy_gear", "planetary", "rolling_wheel", "torque_source", "speed_source",
 * "quadratic_load", "fixed", "torque_converter". Translational: "mass", "translational_spring",
 * "translational_damper", "translational_spring_damper", "translational_elasto_backlash",
 * "translational_brake", "friction" (bearing friction of a slide), "force_source",
 * "velocity_source", "quadratic_force", "translational_fixed". PT_ERR_UNKNOWN_KEY otherwise. */
PT_API pt_status pt_mech_kind_from_name(const char *name, pt_mech_kind *kind, pt_mech_domain *domain);
PT_API const char *pt_mech_kind_name(pt_mech_kind kind, pt_mech_domain domain);

/* The flange index of a flange name of an element kind ("flange_a", "flange_b", "support",
 * "sun", "carrier", "ring", "flange_r", "flange_t"); PT_ERR_UNKNOWN_KEY if the kind has none. */
PT_API pt_status pt_mech_flange_from_name(pt_mech_kind kind, const char *name, int *flange);
/* Number of flanges of a kind (supports included). */
PT_API int pt_mech_flange_count(pt_mech_kind kind);

/* ---- quantities (outputs and initial values) --------------------------------------------- */

typedef enum pt_mech_quantity {
    PT_MECH_Q_PHI = 0,   /* body angle/position: "phi" (rotational) or "s" */
    PT_MECH_Q_W,         /* body speed: "w" or "v" */
    PT_MECH_Q_A,         /* body acceleration: "a" */
    PT_MECH_Q_PHI_REL,   /* phi(flange_b) - phi(flange_a): "phi_rel" or "s_rel" */
    PT_MECH_Q_W_REL,     /* its rate: "w_rel" or "v_rel" */
    PT_MECH_Q_TAU,       /* element torque/force, positive acting +tau on flange_a's body: "tau"/"f" */
    PT_MECH_Q_MODE,      /* friction -1/0/1/2, lossy gear -1/0/1, backlash -1/0/1, stop -1/0/1 */
    PT_MECH_Q_START_FORWARD,  /* 1 at a break-away event row only: "startForward" */
    PT_MECH_Q_START_BACKWARD, /* "startBackward" */
    PT_MECH_Q_STUCK,     /* one-way clutch: 1 while stuck: "stuck" */
    PT_MECH_Q_TAU_LOSS,  /* lossy gear loss torque at flange a: "tau_loss" */
    PT_MECH_Q_COUNT_
} pt_mech_quantity;

/* An output: quantity of element. */
typedef struct pt_mech_output {
    int element;
    pt_mech_quantity quantity;
} pt_mech_output;

/* Resolves "J1.w", "clutch1.mode" against a built net (or model); PT_ERR_UNKNOWN_KEY with the
 * field set when the element or the quantity (for that element's kind and domain) is unknown. */
typedef struct pt_mech_net pt_mech_net;
typedef struct pt_mech_model pt_mech_model;
PT_API pt_status pt_mech_net_output(const pt_mech_net *net, const char *name, pt_mech_output *out,
                                    pt_diag *diag);
PT_API pt_status pt_mech_model_output(const pt_mech_model *model, const char *name, pt_mech_output *out,
                                      pt_diag *diag);
/* The name of an output ("J1.w"), written into buf (size n). */
PT_API void pt_mech_output_name(const pt_mech_model *model, pt_mech_output out, char *buf, int n);

/* ---- the network ------------------------------------------------------------------------- */

PT_API pt_status pt_mech_net_create(pt_mech_net **out, pt_diag *diag);
PT_API void pt_mech_net_destroy(pt_mech_net *net);

/* Adds a signal; *index receives its index. Errors: PT_ERR_INVALID_ARG / OUT_OF_RANGE /
 * NOT_FINITE / NOT_MONOTONIC (field names the parameter), PT_ERR_NO_MEMORY. */
PT_API pt_status pt_mech_add_signal(pt_mech_net *net, const pt_signal_def *def, int *index, pt_diag *diag);

/* Adds an element (its def is checked: signs, tables, names; field names the parameter). */
PT_API pt_status pt_mech_add_element(pt_mech_net *net, const pt_mech_element_def *def, int *index,
                                     pt_diag *diag);

/* Connects flange fa of element a to flange fb of element b (the two become one node).
 * Errors: PT_ERR_INVALID_ARG (unknown element or flange, a flange to itself, the same pair
 * twice, flanges of different domains). */
PT_API pt_status pt_mech_connect(pt_mech_net *net, int a, int fa, int b, int fb, pt_diag *diag);

/* Initial value of a body's PHI or W, or of a relative PHI_REL / W_REL of a two-flange
 * element. Unset values default to 0; the initial state is the one closest to those values
 * that satisfies the kinematic constraints and the given values (PT_ERR_INFEASIBLE at model
 * create when the given values contradict each other or the constraints). */
PT_API pt_status pt_mech_set_initial(pt_mech_net *net, int element, pt_mech_quantity quantity, double value,
                                     pt_diag *diag);

/* Checks the network and compiles it: every flange of a two-flange element connected, no
 * inertia-free node between compliances, the kinematic constraints independent (no over-
 * constrained loop, no gear loop with inconsistent ratios), a consistent initial state.
 * Errors carry the element name in the field. The net may be destroyed afterwards. */
PT_API pt_status pt_mech_model_create(const pt_mech_net *net, pt_mech_model **out, pt_diag *diag);
PT_API void pt_mech_model_destroy(pt_mech_model *model);

PT_API int pt_mech_model_element_count(const pt_mech_model *model);
PT_API const char *pt_mech_model_element_name(const pt_mech_model *model, int element);
PT_API pt_mech_kind pt_mech_model_element_kind(const pt_mech_model *model, int element);

/* ---- simulation -------------------------------------------------------------------------- */

typedef struct pt_mech_sim_opts {
    double t_end_s;      /* > 0 */
    double dt_out_s;     /* > 0: output interval (rows at 0, dt, 2 dt, ... and t_end) */
    double rel_tol;      /* default 1e-8 */
    double abs_tol;      /* default 1e-10 */
    pt_ode_method method;/* default PT_ODE_DP5 (explicit, events on its dense output); PT_ODE_ADAMS_FIXED_POINT
                          * (CVODE Adams with its root finding) the second route, PT_ODE_BDF for
                          * stiff networks (docs/mechanics.md, "Integration") */
    int max_events;      /* default 100000 */
} pt_mech_sim_opts;

PT_API pt_mech_sim_opts pt_mech_sim_opts_default(void);

/* Called for every output row: t_s, the n_outputs values in the order given, and side: 0 an
 * interval row, -1 the left limit and +1 the right limit at an event. Return 0 to go on,
 * non-zero to stop (simulate returns PT_ERR_INFEASIBLE with field "record"). */
typedef int (*pt_mech_record_fn)(void *user, double t_s, const double *values, int side);

/* Called at every discrete change of an element (a clutch locking, a gap closing):
 * from/to are mode names ("stuck", "forward", "backward", "free", "overrunning", "gap",
 * "contact", "rolling_forward", ...). May be NULL. */
typedef int (*pt_mech_event_fn)(void *user, double t_s, int element, const char *from, const char *to);

typedef struct pt_mech_result {
    double t_end_s;
    long steps;
    long rhs_evaluations;
    int n_events;        /* event instants (each may change several elements) */
    int n_mode_changes;  /* element changes reported to the event callback */
} pt_mech_result;

/* Simulates from 0 to opts->t_end_s. outputs may be NULL when n_outputs is 0; final (may be
 * NULL) receives the n_outputs values at t_end. Deterministic: the same model and options give
 * the same bits. Errors: PT_ERR_INVALID_ARG (opts, outputs), PT_ERR_NO_MEMORY, PT_ERR_SOLVER
 * (the integrator failed; field "time" and got = time), PT_ERR_INFEASIBLE (no consistent mode
 * at an event, a loop of locked elements over-constrains the network; field names the element). */
PT_API pt_status pt_mech_simulate(const pt_mech_model *model, const pt_mech_sim_opts *opts,
                                  const pt_mech_output *outputs, int n_outputs, pt_mech_record_fn record,
                                  pt_mech_event_fn on_event, void *user, double *final, pt_mech_result *result,
                                  pt_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
