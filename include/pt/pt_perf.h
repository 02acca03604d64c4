/* pt_perf.h - longitudinal vehicle dynamics and performance (book chapter 3).
 *
 * Builds on pt_model (pt_vehicle.h): road load, overall ratios, driveline efficiency and mass
 * factor live there; this header adds
 *   - rolling-resistance correlations (Wong, Gillespie, SAE J2452 power law),
 *   - static and dynamic axle loads and the adhesion (traction) limit,
 *   - tyre longitudinal slip: linear and Magic Formula models and their inverse,
 *   - torque generators: engine at full load / part throttle (pluggable), electric motor,
 *   - performance runs (WOT/FTP with gear shifts, CPP, CTP, pedal-cycle PCP) integrated with
 *     an explicit Dormand-Prince 5(4) method (default) or CVODE through pt_ode.h, both with
 *     events for shifts, clutch lock-up, target speeds and distances,
 *   - static analyses: maximum speed per gear, gradeability per gear and speed, start-ability,
 *   - closed forms (CPP, CTP, coast-down), coast-down simulation and least-squares fit,
 *   - the energy audit of a run.
 * Everything is SI. Grades are rise/run (tan theta), not per cent. Gear indices are 0-based in
 * the API (first gear = 0); the CLI prints them 1-based.
 *
 * Threading: a pt_perf_sim owns its integrator and trace; one sim per thread, the pt_model may
 * be shared.
 */
#ifndef PT_PERF_H
#define PT_PERF_H

#include "pt/pt_export.h"

#include "pt/pt_status.h"
#include "pt/pt_table.h"
#include "pt/pt_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- resistive forces ----------------------------------------------------------------- */

/* Wong's passenger-car correlation f_r = 0.01 (1 + V/160), V in km/h (Wong eq. 1.xx). */
PT_API double pt_rolling_coefficient_wong(double speed_mps);

/* Gillespie's form f_r = f0 + 3.24 fs (V/100)^2.5, V in mph (Gillespie eq. 4-xx). */
PT_API double pt_rolling_coefficient_gillespie(double f0, double fs, double speed_mps);

/* SAE J2452 power-law rolling force of one tyre: F = p^alpha Z^beta (a + b V + c V^2) with the
 * standard's units p [kPa], Z [N], V [km/h]; the arguments are SI and converted inside. */
PT_API double pt_rolling_force_sae_j2452(double pressure_pa, double load_n, double alpha, double beta,
                                         double a, double b, double c, double speed_mps);

/* Road-load forces at one speed and grade (wind from environment.wind_speed_mps). */
typedef struct pt_road_forces {
    double rolling_n, aero_n, grade_n, total_n;
    double power_w; /* total_n x speed */
} pt_road_forces;
PT_API void pt_road_forces_eval(const pt_model *model, double speed_mps, double grade, pt_road_forces *out);

/* ---- axle loads and traction ---------------------------------------------------------- */

/* Axle loads with static and dynamic weight transfer (Gillespie eq. 2-xx, aero lift neglected,
 * aero drag acting at the CG height):
 *   W_f = (W c cos(th) - (m a + W sin(th) + F_a) h) / L,  W_r = W cos(th) - W_f,
 * c = L - cg_to_front_axle (CG to rear axle). a is the translational acceleration (m/s^2). */
PT_API void pt_axle_loads(const pt_model *model, double accel_mps2, double grade, double aero_n, double *front_n,
                          double *rear_n);

/* Normal load on the driven axle(s) (both axles for all-wheel drive). */
PT_API double pt_driven_axle_load(const pt_model *model, double accel_mps2, double grade, double aero_n);

/* Adhesion-limited tractive force: the F that satisfies F = mu W_driven(a(F)) with
 * a = (F - resist_n) / mass_eff_kg (closed form, the load transfer being linear in F).
 * resist_n: rolling + aero + grade; aero_n: its aero part; mu: tyre_road_friction. */
PT_API double pt_traction_limit_n(const pt_model *model, double grade, double resist_n, double aero_n,
                                  double mass_eff_kg);

/* ---- tyres ---------------------------------------------------------------------------- */

/* SAE longitudinal slip, traction positive: (w r - v)/max(|v|, |w r|), blended to a linear
 * (w r - v)/v_blend below v_blend = 0.5 m/s so it stays finite at standstill. */
PT_API double pt_tyre_slip(double wheel_speed_radps, double rolling_radius_m, double speed_mps);

/* Longitudinal force for a slip and normal load: linear F = k Fz s (capped at mu Fz) or the
 * Magic Formula F = D sin(C atan(B s - E (B s - atan(B s)))), D = mu Fz (Pacejka). Slip model
 * NONE gives mu Fz sign(s) (a rigid tyre saturates at once). */
PT_API double pt_tyre_force_n(const pt_tyre_def *tyre, double mu, double slip, double normal_n);

/* Peak force and the slip where it occurs (Magic Formula: searched numerically). */
PT_API void pt_tyre_peak(const pt_tyre_def *tyre, double mu, double normal_n, double *force_n, double *slip);

/* The slip that carries force_n (>= 0) on the rising branch. PT_ERR_INFEASIBLE (and the peak
 * slip in *slip) when force_n exceeds the peak force. */
PT_API pt_status pt_tyre_slip_for_force(const pt_tyre_def *tyre, double mu, double force_n, double normal_n,
                                        double *slip);

/* ---- torque generators ---------------------------------------------------------------- */

/* Part-throttle torque callback: engine torque_nm at speed_radps and throttle in [0, 1]. */
typedef double (*pt_part_throttle_fn)(const pt_model *model, double speed_radps, double throttle,
                                      void *user);

/* Full-load torque with a governor: the curve (clamped below its first speed) up to the
 * engine's max speed, then falling linearly to 0 over the next 2 %. 0 without an engine. */
PT_API double pt_engine_full_load_nm(const pt_model *model, double speed_radps);

/* Linear part-throttle model (engine.part_throttle_model: linear): T = T_ct + u (T_fl - T_ct),
 * between the closed-throttle (motoring, 0 when the table is absent) and the full-load torque;
 * user is unused. */
PT_API double pt_part_throttle_linear(const pt_model *model, double speed_radps, double throttle, void *user);

/* Values of engine.part_throttle_model (pt_engine_def.part_throttle_model). */
enum { PT_PART_THROTTLE_MT = 0, PT_PART_THROTTLE_LINEAR = 1 };

/* MT part-throttle model (engine.part_throttle_model: mt, the default): the engine chapter's MT
 * formula (pt_mt_fraction in pt_engine.h, constants engine.mt_*) normalised so full throttle
 * gives the full-load curve: T = T_ct + (T_fl - T_ct) F(w, 100 u) / F(w, 100). Rises with u
 * (B > 0, C > 0); u = 1 returns pt_engine_full_load_nm exactly; user is unused. */
PT_API double pt_part_throttle_mt(const pt_model *model, double speed_radps, double throttle, void *user);

/* The part-throttle function the vehicle's engine.part_throttle_model names. */
PT_API pt_part_throttle_fn pt_part_throttle_default(const pt_model *model);

/* Motor maximum motoring torque at the motor shaft: the envelope when given, else constant
 * max_torque up to the base speed P/T, then P/w, and 0 above the maximum speed (motor.max_speed_rpm,
 * else the envelope's last speed). The machine component's envelope, the same function as
 * pt_motor_envelope_torque_nm (pt_electric.h) without a hint. */
PT_API double pt_motor_max_torque_nm(const pt_model *model, double speed_radps);

/* ---- performance runs ----------------------------------------------------------------- */

typedef enum pt_perf_mode {
    PT_PERF_WOT = 0, /* fixed throttle (FTP), discrete gears, shifts; CVT / motor when no gears */
    PT_PERF_CPP = 1, /* constant power at the engine, continuous ratio: F = P eta / v */
    PT_PERF_CTP = 2, /* constant engine torque in first gear: F = T N_1 eta / r */
    PT_PERF_PCP = 3  /* throttle pedal time history, gears by rule or from the history */
} pt_perf_mode;

typedef enum pt_shift_rule {
    PT_SHIFT_MAX_SPEED = 0, /* upshift at the shift speed (engine max speed by default) */
    PT_SHIFT_BEST = 1       /* upshift where the next gear gives more acceleration */
} pt_shift_rule;

typedef enum pt_perf_integrator {
    PT_PERF_INTEGRATOR_DP5 = 0,  /* explicit Dormand-Prince 5(4), dense output, event location */
    PT_PERF_INTEGRATOR_CVODE = 1 /* SUNDIALS CVODE through pt_ode.h */
} pt_perf_integrator;

typedef struct pt_perf_opts {
    pt_perf_mode mode;
    pt_perf_integrator integrator; /* default DP5 (faster; agrees with CVODE, see tests) */
    pt_shift_rule shift;
    double throttle;             /* WOT/FTP fixed throttle, default 1 */
    double power_w;              /* CPP power at the engine; 0 = engine peak (or motor max) power */
    double torque_nm;            /* CTP engine torque; 0 = engine peak (or motor max) torque */
    int rotating_masses;         /* 1 (default): mass factor per gear; 0: m only */
    int traction_limit;          /* 1 (default): adhesion limit with load transfer */
    int tyre_slip;               /* 1 (default): use tyres.slip_model; 0: no slip */
    double grade;                /* constant grade (rise/run), default 0 */
    const pt_table1d *grade_by_distance;   /* grade(distance_m); overrides grade; not owned */
    const pt_table1d *throttle_by_time;    /* PCP throttle(time_s), required for PCP; not owned */
    const pt_table1d *gear_by_time;        /* PCP gear number (1-based, 0 neutral); optional */
    double shift_speed_radps;    /* max-speed rule engine speed; 0 = engine max speed */
    double downshift_speed_radps; /* PCP automatic downshift below this; 0 = 1.2 idle */
    double shift_time_s;         /* torque interruption; < 0 (default) = transmission.shift_time_s */
    double launch_speed_radps;   /* clutch-slip launch engine speed; 0 = peak-torque speed */
    double v0_mps;               /* initial speed, default 0 */
    int start_gear;              /* initial gear (0-based); -1 (default) = lowest usable */
    double t_max_s;              /* run length cap, default 120 (PCP: the history's length) */
    double stop_speed_mps;       /* stop when reached; 0 = run through all targets */
    double sample_dt_s;          /* trace interval, default 0.05; <= 0 records no trace */
    double rel_tol;              /* integrator tolerance, default 1e-8 */
    /* ratio overrides for design studies: n_gears > 0 replaces the transmission's gears,
     * final_drive_ratio > 0 replaces the final drive */
    int n_gears;
    double gear_ratios[PT_MAX_GEARS];
    double final_drive_ratio;
    /* optional driveline loss model (MODELS.md 3.9) replacing the efficiencies when any is > 0:
     * T_loss = loss_torque_nm + loss_nms_per_rad w_in + loss_fraction |T| at the gearbox input,
     * always opposing the motion, F = (T - T_loss) N / r in drive and overrun alike.
     * Each term < 0 (the default, -1) takes the vehicle's transmission.loss_* value (0 when
     * the file gives none); >= 0 overrides it. */
    double loss_torque_nm, loss_nms_per_rad, loss_fraction;
    pt_part_throttle_fn part_throttle; /* NULL = pt_part_throttle_default(model) (engine.part_throttle_model) */
    void *part_throttle_user;
    /* hybrids (series, parallel, power split; docs/hybrids.md "Performance"): which sources drive
     * (pt_hybrid_perf_mode) and the battery SOC whose discharge limit caps the electric share,
     * held over the run (0 = battery.soc_initial) */
    int hybrid_mode;
    double hybrid_soc;
} pt_perf_opts;

/* The sources of a hybrid's performance run (pt_perf_opts.hybrid_mode):
 *   BOOST      engine (full load) and the machines, the battery at its discharge limit at the SOC
 *              (the short-term figures: 0-100, top speed with the battery's help);
 *   EV         engine off, the traction motor from the battery alone (electric-only figures);
 *   SUSTAINED  engine and machines with no battery power for traction (the long-run top speed
 *              and gradeability; series: the engine-generator set's electrical output feeds the
 *              motor; the accessories are left to the pack). */
typedef enum pt_hybrid_perf_mode {
    PT_HYBRID_PERF_BOOST = 0, PT_HYBRID_PERF_EV = 1, PT_HYBRID_PERF_SUSTAINED = 2
} pt_hybrid_perf_mode;

PT_API pt_perf_opts pt_perf_opts_default(void);

typedef struct pt_perf_sample {
    double time_s, speed_mps, accel_mps2, distance_m;
    int gear;                 /* 0-based; -1 neutral / shifting / continuous ratio */
    double engine_speed_radps, engine_torque_nm, tractive_force_n, resist_n;
    double throttle, slip, ratio;
} pt_perf_sample;

/* Energy audit of a run (J). Closes: engine = driveline + clutch + slip + shift + aero + rolling
 * + grade + delta kinetic + residual; residual is rounding and integration error. Rotating
 * energy is counted at the no-slip speeds the mass factor uses (slip is quasi-static). */
typedef struct pt_perf_audit {
    double engine_j;          /* brake work of the torque source */
    double driveline_loss_j;  /* gear and final-drive losses, drive and overrun */
    double clutch_loss_j;     /* clutch slip during launch; an automatic's converter loss
                                 (T_p w_p - T_t w_t) and lock-up clutch work */
    double slip_loss_j;       /* tyre slip and wheel spin at the adhesion limit */
    double shift_loss_j;      /* rotational energy given up at shifts (synchroniser); a
                                 clutch-to-clutch shift's slip work (docs/performance.md) */
    double aero_j, rolling_j, grade_j;
    double kinetic_translational_j, kinetic_rotational_j; /* change over the run */
    double residual_j;
} pt_perf_audit;

typedef struct pt_perf_result {
    /* times; NaN when not reached */
    double t_0_100_kmh_s, t_0_60_mph_s, t_0_400_m_s, t_0_1000_m_s, t_80_120_kmh_s;
    double speed_at_400_m_mps;
    double t_end_s, v_end_mps, x_end_m;
    int n_shifts;
    double shift_speeds_mps[PT_MAX_GEARS];  /* vehicle speed at each upshift (PCP: each change) */
    double shift_times_s[PT_MAX_GEARS];
    int shift_from_gear[PT_MAX_GEARS];
    double launch_lockup_time_s;            /* clutch locked; 0 when no slip phase */
    int trace_truncated;                    /* the trace filled up */
    /* transmissions: the time the torque was interrupted by shifts (manual, amt: the shift
     * time per shift; 0 for clutch-to-clutch shifts); an automatic's engine speed at t = 0
     * (the converter's stall speed at the run's throttle when starting at rest) and the time the
     * lock-up clutch closed (NaN: no converter, or it did not close) */
    double shift_interruption_s;
    double converter_stall_speed_radps, converter_lockup_time_s;
    pt_perf_audit audit;
    long steps, rhs_evals;
} pt_perf_result;

typedef struct pt_perf_sim pt_perf_sim;

/* Validates the options against the model and allocates the integrator and a trace of
 * max_samples (0 = none). Errors: PT_ERR_INVALID_ARG / PT_ERR_OUT_OF_RANGE (field "perf.x"),
 * PT_ERR_UNSUPPORTED (no torque source for the mode: no engine and no motor, or gears needed),
 * PT_ERR_MISSING (PCP without a throttle history), PT_ERR_NO_MEMORY, PT_ERR_SOLVER. */
PT_API pt_status pt_perf_sim_create(const pt_model *model, const pt_perf_opts *opts, int max_samples,
                                    pt_perf_sim **out, pt_diag *diag);
PT_API void pt_perf_sim_destroy(pt_perf_sim *sim);

/* Replaces the ratio overrides (design sweeps) without reallocating. */
PT_API pt_status pt_perf_sim_set_ratios(pt_perf_sim *sim, int n_gears, const double *gear_ratios,
                                        double final_drive_ratio, pt_diag *diag);

/* Runs the simulation from the options' initial state. Does not allocate.
 * Errors: PT_ERR_SOLVER, PT_ERR_INFEASIBLE (the vehicle cannot move off). */
PT_API pt_status pt_perf_run(pt_perf_sim *sim, pt_perf_result *out, pt_diag *diag);

/* The trace of the last run (owned by the sim). */
PT_API const pt_perf_sample *pt_perf_trace(const pt_perf_sim *sim, int *n);

/* Number of discrete gears the sim uses (0: continuous ratio or single reduction). */
PT_API int pt_perf_gear_count(const pt_perf_sim *sim);

/* Steady tractive force at the wheels in gear g (0-based; -1 continuous ratio / single
 * ratio) at speed v, at the options' throttle, without the adhesion limit; also the engine
 * speed. Negative beyond the governor is not produced: 0 there. */
PT_API double pt_perf_tractive_force_n(const pt_perf_sim *sim, int gear, double speed_mps, double *engine_speed_radps);

/* What sets a top speed: the power balance with the road load, the prime mover's maximum speed
 * (the engine's, or an electric drive's motor's), or the end of the speed range searched (the
 * vehicle could go faster than the analysis looks: the figure is a bound, not an answer). */
typedef enum pt_vmax_limit { PT_VMAX_POWER = 0, PT_VMAX_ENGINE_SPEED = 1, PT_VMAX_SEARCH_LIMIT = 2 } pt_vmax_limit;

/* What sets a gradeability: the power (tractive force), the adhesion of the driven axle, or the
 * 100 % (45 degree) end of the grades searched. */
typedef enum pt_grade_limit { PT_GRADE_POWER = 0, PT_GRADE_TRACTION = 1, PT_GRADE_SEARCH_LIMIT = 2 } pt_grade_limit;

/* Why a best-acceleration shift speed exists or not: the acceleration curves of gears g and g+1
 * cross (the speed is given); gear g accelerates harder up to its maximum speed (shift there);
 * gear g+1 accelerates harder from the lowest speed it runs at (shift as soon as it can run). */
typedef enum pt_best_shift_kind {
    PT_BEST_SHIFT_CROSSING = 0, PT_BEST_SHIFT_AT_LIMIT = 1, PT_BEST_SHIFT_AT_ONCE = 2
} pt_best_shift_kind;

/* Static analyses on the options' grade (flat when a grade table is given). */
typedef struct pt_perf_static {
    int n_gears;                         /* entries below; 1 for continuous / single ratio */
    double v_max_gear_mps[PT_MAX_GEARS]; /* top speed in each gear (0 if it cannot move) */
    int v_max_engine_limited[PT_MAX_GEARS]; /* 1: limited by engine max speed, 0: by resistance */
    pt_vmax_limit v_max_limited_by[PT_MAX_GEARS]; /* what sets v_max_gear_mps */
    pt_grade_limit gradeability_limited_by[PT_MAX_GEARS]; /* what sets gradeability_gear */
    pt_best_shift_kind best_shift_kind[PT_MAX_GEARS]; /* for best_shift_speed_mps (g < n_gears - 1) */
    double v_max_mps;
    int v_max_gear;                      /* 0-based gear of the overall top speed */
    double gradeability_gear[PT_MAX_GEARS];       /* max steady grade (rise/run) in each gear */
    double gradeability_speed_mps[PT_MAX_GEARS];  /* speed where that maximum occurs */
    int gradeability_traction_limited[PT_MAX_GEARS];
    double gradeability_max;
    double startability;                 /* steepest grade to move off in first gear */
    double best_shift_speed_mps[PT_MAX_GEARS]; /* acceleration curves of g and g+1 cross; 0 none (see kind) */
} pt_perf_static;

PT_API pt_status pt_perf_static_analysis(const pt_perf_sim *sim, pt_perf_static *out, pt_diag *diag);

/* The figures of a design sweep, cheaper than the full analysis: the top speed over the two
 * highest gears (where it lies for a geared car; the single ratio otherwise) and the
 * gradeability in first gear at its best speed. Errors: none beyond the sim's. */
PT_API pt_status pt_perf_design_figures(const pt_perf_sim *sim, double *v_max_mps, double *gradeability, pt_diag *diag);

/* Steepest steady grade in gear g at speed v (power-limited and, with traction_limit,
 * adhesion-limited); *traction_limited says which bound was active. */
PT_API double pt_perf_gradeability_at(const pt_perf_sim *sim, int gear, double speed_mps, int *traction_limited);

/* ---- closed forms ---------------------------------------------------------------------- */

/* CPP without resistance from rest: t = m v^2 / (2 P), x = m v^3 / (3 P). */
PT_API double pt_cpp_time_no_resistance_s(double mass_kg, double power_w, double speed_mps);
PT_API double pt_cpp_distance_no_resistance_m(double mass_kg, double power_w, double speed_mps);

/* CPP with F0 + C v^2 from rest (MODELS.md 3.4, partial fractions); INFINITY at or beyond the
 * maximum speed; the maximum speed (real root of P - F0 v - C v^3) in *v_max_mps (may be NULL). */
PT_API double pt_cpp_time_s(double mass_kg, double power_w, double f0_n, double c_n_per_mps2, double speed_mps,
                            double *v_max_mps);

/* CTP with K = F - F0 > 0: t = m / sqrt(K C) atanh(v sqrt(C/K)); x = -(m / (2C)) ln(1 - C v^2/K). */
PT_API double pt_ctp_time_s(double mass_kg, double force_n, double f0_n, double c_n_per_mps2, double speed_mps);
PT_API double pt_ctp_distance_m(double mass_kg, double force_n, double f0_n, double c_n_per_mps2, double speed_mps);

/* Coast-down with F0 + C v^2: v(t) = sqrt(F0/C) tan(atan(v0 sqrt(C/F0)) - t sqrt(F0 C)/m), 0 after
 * the stop; stop time and distance. */
PT_API double pt_coastdown_speed_mps(double mass_kg, double f0_n, double c_n_per_mps2, double v0_mps, double time_s);
PT_API double pt_coastdown_stop_time_s(double mass_kg, double f0_n, double c_n_per_mps2, double v0_mps);
PT_API double pt_coastdown_stop_distance_m(double mass_kg, double f0_n, double c_n_per_mps2, double v0_mps);

/* Constant engine power that gives a 0-to-speed time of target_s in CPP mode with the sim's
 * resistances, traction limit and mass options (bisection on P, 1e-6 relative). */
PT_API pt_status pt_cpp_power_for_time(const pt_model *model, const pt_perf_opts *opts, double speed_mps,
                                       double target_s, double *power_w, pt_diag *diag);

/* ---- coast-down ---------------------------------------------------------------------- */

typedef struct pt_coastdown_opts {
    double v0_mps;           /* default 120 km/h */
    double v_end_mps;        /* stop when reached, default 5 km/h */
    int rotating_masses;     /* 1 (default): wheels and axle inertia (neutral mass factor) */
    double grade;            /* default 0 */
    double sample_dt_s;      /* default 0.5 */
} pt_coastdown_opts;
PT_API pt_coastdown_opts pt_coastdown_opts_default(void);

/* Simulates a coast-down in neutral with the model's road load (any rolling model, wind).
 * time_s/speed_mps/distance_m arrays of max_samples; *n_samples written. Errors:
 * PT_ERR_SIZE (max_samples < 2 or too small for the run), PT_ERR_SOLVER. */
PT_API pt_status pt_coastdown_simulate(const pt_model *model, const pt_coastdown_opts *opts, int max_samples,
                                       double *time_s, double *speed_mps, double *distance_m, int *n_samples,
                                       pt_diag *diag);

typedef struct pt_coastdown_fit {
    double a_n, b_n_per_mps, c_n_per_mps2;
    double sd_a_n, sd_b_n_per_mps, sd_c_n_per_mps2; /* standard errors (parameter spread) */
    double rms_residual_mps;                         /* speed residual of the fitted curve */
    double f0, f2_s2_per_m2, cda_m2;                  /* the same as rolling f0, f2 and Cd A
                                                       (B ignored), given mass_kg, g and rho */
    int iterations;
    double rcond; /* reciprocal condition number of the column-scaled Jacobian at the solution:
                     how well the data identify the free coefficients (1: independent, 0: not) */
} pt_coastdown_fit;

/* Fits F = A + B v + C v^2 to a measured coast-down (times increasing, speeds > 0) with
 * m_eff dv/dt = -F(v): a linear least-squares start on differentiated data (LAPACKE dgels),
 * refined by minimising the speed residual of the integrated model (NLopt, bobyqa). The
 * spread is sqrt(diag(s^2 (J^T J)^-1)). fit_b = 0 fixes B = 0 (then A, C only).
 * Errors: PT_ERR_SIZE (fewer than 5 points), PT_ERR_INVALID_ARG (not increasing, non-positive
 * speed or mass), PT_ERR_SOLVER, PT_ERR_INFEASIBLE with the reason: the data cannot identify
 * the coefficients (rcond below PT_COASTDOWN_MIN_RCOND: a constant speed, a speed range too
 * narrow to separate A, B and C), or the fitted road load is not a drag over the measured
 * speeds (F(v) <= 0 somewhere: a trace that accelerates is not a coast-down). */
/* 1e-9: about 5 x the round-off floor of the forward-difference Jacobian (eps / h, h = 1e-6
 * relative, 2.2e-10); a direction weaker than that is one the data say nothing about. Fits of
 * real and simulated coast-downs have 1e-3 to 1e-1, a constant speed 1e-16. */
#define PT_COASTDOWN_MIN_RCOND 1e-9
PT_API pt_status pt_coastdown_fit_data(const double *time_s, const double *speed_mps, int n, double mass_eff_kg,
                                       int fit_b, double gravity_mps2, double air_density_kg_m3,
                                       pt_coastdown_fit *out, pt_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
