/* pt_gears.h - gear-ratio design, tooth numbers and epicyclic gear sets (book chapter 4,
 * sections 4.1 to 4.3 of the implementation notes; docs/transmissions.md).
 *
 *   - ratio design: the first gear from gradeability (checked against adhesion), the top gear
 *     from the top speed at the engine's peak-power speed (or a given speed, or an overdrive),
 *     the gears between by a geometric, progressive (Jante) or equal-dv progression;
 *   - tooth numbers of layshaft constant-mesh pairs on one centre distance;
 *   - the simple planetary set (Willis equation, torques, powers, a basic mesh efficiency);
 *   - compound sets (Simpson, Ravigneaux, any set of simple and double-pinion stages on shafts
 *     with clutches and brakes) solved as one linear system per gear.
 * Everything is SI; ratios are input speed / output speed. Nothing here does I/O; only
 * pt_gear_design_compute allocates (a performance sim for the top speed, freed before it
 * returns).
 */
#ifndef PT_GEARS_H
#define PT_GEARS_H

#include "pt/pt_export.h"

#include "pt/pt_status.h"
#include "pt/pt_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the progressions ------------------------------------------------------------------ */

typedef enum pt_gear_progression {
    PT_PROGRESSION_GEOMETRIC = 0,   /* constant step k = (n_1/n_z)^(1/(z-1)), n_i = n_1 / k^(i-1) */
    PT_PROGRESSION_PROGRESSIVE = 1, /* Jante: n_j = n_z phi1^(z-j) phi2^((z-j)(z-j-1)/2) */
    PT_PROGRESSION_EQUAL_DV = 2     /* equal road-speed steps: 1/n_i linear in i */
} pt_gear_progression;

/* Name ("geometric", "progressive", "equal-dv") of a progression; pt_gear_progression_parse
 * returns -1 for an unknown name. */
PT_API const char *pt_gear_progression_name(pt_gear_progression p);
PT_API int pt_gear_progression_parse(const char *name);

/* The z ratios from first_ratio (n_1) down to top_ratio (n_z) by the progression, written to
 * ratios[0..z-1] (first gear first). phi2 is the progressive factor (> 0; 1 makes it
 * geometric), unused by the others. Errors: PT_ERR_OUT_OF_RANGE (z outside 2..PT_MAX_GEARS,
 * a ratio <= 0 or not finite, first_ratio <= top_ratio: field "first_ratio"; phi2 <= 0 or so
 * large that phi1 < 1, the steps no longer falling: field "phi2"). */
PT_API pt_status pt_gear_progression_ratios(pt_gear_progression p, int z, double first_ratio, double top_ratio,
                                            double phi2, double *ratios, pt_diag *diag);

/* ---- ratio design from a vehicle ------------------------------------------------------- */

typedef enum pt_top_gear_rule {
    PT_TOP_AT_VMAX = 0,      /* engine at its peak-power speed at the power-balance top speed */
    PT_TOP_AT_SPEED = 1,     /* engine at its peak-power speed at top_speed_mps */
    PT_TOP_OVERDRIVE = 2,    /* engine at overdrive_factor x peak-power speed at the top speed */
    PT_TOP_GIVEN = 3         /* top_ratio as given */
} pt_top_gear_rule;

typedef struct pt_gear_design_opts {
    int n_gears;                 /* 0: the vehicle's gear count, else 5 */
    pt_gear_progression progression; /* default geometric */
    double phi2;                 /* progressive factor, default 1.1 */
    double first_ratio;          /* > 0: the first gearbox ratio as given (no gradeability design) */
    double grade;                /* design grade (rise/run) of the first gear, default 0.30 */
    pt_top_gear_rule top_rule;   /* default PT_TOP_AT_VMAX */
    double top_ratio;            /* PT_TOP_GIVEN: the top gearbox ratio */
    double top_speed_mps;        /* PT_TOP_AT_SPEED: the speed */
    double overdrive_factor;     /* PT_TOP_OVERDRIVE: engine speed at v_max / peak-power speed, default 0.85 */
} pt_gear_design_opts;

PT_API pt_gear_design_opts pt_gear_design_opts_default(void);

typedef struct pt_gear_design {
    int n_gears;
    double ratios[PT_MAX_GEARS];      /* gearbox ratios, first gear first */
    double final_drive_ratio;         /* the vehicle's, kept */
    double first_ratio, top_ratio;    /* gearbox ratios of the first and top gears */
    double spread;                    /* first_ratio / top_ratio */
    double steps[PT_MAX_GEARS];       /* n_i / n_(i+1), n_gears - 1 of them */
    /* first gear */
    double first_ratio_grade;         /* gearbox ratio that climbs the design grade at peak torque */
    double first_ratio_adhesion;      /* gearbox ratio whose peak-torque force equals the adhesion limit */
    int first_adhesion_limited;       /* 1: the grade asks more than adhesion gives; first = adhesion */
    double peak_torque_nm;            /* T_max of the full-load curve */
    double driveline_efficiency;      /* eta used for both ends (the vehicle's first-gear drive value) */
    /* top gear */
    double v_max_mps;                 /* power-balance top speed P_max eta = F_RL(v) v */
    double design_speed_mps;          /* the speed the top gear is designed for */
    double top_engine_speed_radps;    /* engine speed in top gear at design_speed_mps */
    double peak_power_w, peak_power_speed_radps;
    /* shifts: road speed at each upshift at the engine's maximum speed */
    double shift_engine_speed_radps;
    double shift_speed_mps[PT_MAX_GEARS]; /* n_gears - 1 upshifts */
} pt_gear_design;

/* Designs the ratios for the model's engine, tyres, road load and final drive (MODELS.md 4.1):
 *   first (overall) n_1 = W r (f_r cos th + sin th) / (T_max eta), the rolling and grade force
 *     from the model's road load at rest on the design grade; capped at the adhesion ratio
 *     F_adh r / (T_max eta), F_adh = pt_traction_limit_n at that grade with the first-gear mass
 *     factor of the vehicle's own gearing;
 *   top (overall) n_z = w_P r / v, v the power-balance top speed (the CPP analysis of pt_perf.h
 *     at the engine's peak power and the transmission efficiency), or the given speed; the
 *     overdrive rule multiplies by overdrive_factor;
 *   the gears between by the progression. Gearbox ratios = overall / final drive.
 * Errors: PT_ERR_MISSING (field "engine": no full-load curve), PT_ERR_OUT_OF_RANGE (an option,
 * field "gears.NAME"), PT_ERR_INFEASIBLE (first gear not below top gear, field "first_ratio";
 * no top speed found), PT_ERR_NO_MEMORY, and the errors of pt_perf_sim_create. */
PT_API pt_status pt_gear_design_compute(const pt_model *model, const pt_gear_design_opts *opts, pt_gear_design *out,
                                        pt_diag *diag);

/* The same from a def: builds a model, designs, frees it. Errors: those of pt_model_create too. */
PT_API pt_status pt_gear_design_from_def(const pt_vehicle_def *def, const pt_gear_design_opts *opts, pt_gear_design *out,
                                         pt_diag *diag);

/* ---- tooth numbers --------------------------------------------------------------------- */

typedef struct pt_teeth_opts {
    double module_m;             /* normal module m_n, > 0 */
    double center_distance_m;    /* a, > 0 */
    double helix_rad;            /* beta, 0 (spur) to < 45 degrees */
    int min_teeth;               /* smallest pinion, default 13 */
    int hunting;                 /* 1: only pairs without a common factor */
} pt_teeth_opts;

PT_API pt_teeth_opts pt_teeth_opts_default(void);

typedef struct pt_teeth_pair {
    int driver_teeth, driven_teeth;
    double ratio;                /* driven / driver */
    double error_pct;            /* 100 (ratio - wanted) / wanted */
} pt_teeth_pair;

typedef struct pt_teeth_result {
    double tooth_sum_exact;      /* 2 a cos(beta) / m_n */
    int tooth_sum;               /* the integer sum used: the exact one rounded down */
    int sum_integral;            /* 1 when the exact sum is an integer (within 1e-9) */
    double helix_for_sum_rad;    /* helix angle that makes tooth_sum exact on a (NaN when none) */
    double center_distance_for_sum_m; /* centre distance of tooth_sum at the given helix */
} pt_teeth_result;

/* For each ratio (driven / driver, > 0) the pair (Z1, Z2), Z1 + Z2 = tooth_sum, both >= min
 * teeth (with hunting: gcd 1) whose ratio Z2/Z1 is nearest the wanted one (least |error|; a
 * tie goes to the smaller driver). MODELS.md 4.2. pairs: n entries. Errors:
 * PT_ERR_OUT_OF_RANGE (field "ratios[i]" for a ratio <= 0, "module_m", "center_distance_m",
 * "helix_rad", "min_teeth": below 5, or 2 min_teeth above the tooth sum), PT_ERR_INFEASIBLE
 * (field "ratios[i]": no pair without a common factor). */
PT_API pt_status pt_teeth_design(const double *ratios, int n, const pt_teeth_opts *opts, pt_teeth_pair *pairs,
                                 pt_teeth_result *out, pt_diag *diag);

/* Greatest common divisor of two positive integers. */
PT_API int pt_gcd(int a, int b);

/* ---- the simple planetary set ---------------------------------------------------------- */

typedef enum pt_planet_member { PT_SUN = 0, PT_RING = 1, PT_CARRIER = 2 } pt_planet_member;

/* "sun", "ring", "carrier"; pt_planet_member_parse returns -1 for another name. */
PT_API const char *pt_planet_member_name(int member);
PT_API int pt_planet_member_parse(const char *name);

typedef struct pt_epicyclic_opts {
    int sun_teeth, ring_teeth;   /* k = ring / sun */
    double speed_radps[3];       /* by pt_planet_member */
    int speed_given[3];          /* exactly two given (a fixed member is given 0) */
    int fixed;                   /* member held (its speed 0), or -1 */
    int input;                   /* member the input torque acts on, or -1 (then no torques) */
    double input_torque_nm;
    double efficiency;           /* basic efficiency eta0 of the set with the carrier held, (0, 1]; 1 lossless */
    int planets;                 /* 0, or the number of planets for the equal-spacing check */
} pt_epicyclic_opts;

PT_API pt_epicyclic_opts pt_epicyclic_opts_default(void);

typedef struct pt_epicyclic_result {
    double k;                    /* ring / sun */
    double speed_radps[3];
    double ratio;                /* with a member fixed: input / output speed of the other two; NaN otherwise */
    int ratio_input, ratio_output; /* members of the ratio (the input: opts.input, else the member given) */
    double torque_nm[3];         /* torques on the members from outside; 0 without an input torque */
    double power_w[3];           /* torque x speed, > 0 into the set */
    double efficiency;           /* power out / power in; NaN without power */
    int mesh_loss_sun_driving;   /* 1: in the carrier frame the sun drives the ring (losses on the ring side) */
    double planet_teeth;         /* (Z_r - Z_s) / 2 */
    int planet_teeth_integral;   /* 1 when that is an integer */
    int spacing_ok;              /* with planets: 1 when (Z_s + Z_r) / planets is an integer; -1 not checked */
} pt_epicyclic_result;

/* Willis: w_s + k w_r = (1 + k) w_c, k = Z_r / Z_s; lossless torques 1 : k : -(1 + k) on sun,
 * ring and carrier. With eta0 < 1 the mesh loss is applied in the direction of power flow in
 * the carrier-fixed frame (the basic-efficiency method, Mueller, Epicyclic Drive Trains): when
 * the sun drives there (T_s (w_s - w_c) > 0), T_r = eta0 k T_s; when the ring drives,
 * T_r = k T_s / eta0; T_c = -(T_s + T_r) in both. MODELS.md 4.3. Errors: PT_ERR_OUT_OF_RANGE
 * (teeth <= 0, ring <= sun, efficiency outside (0, 1], a speed not finite), PT_ERR_INVALID_ARG
 * (not exactly two speeds, a fixed member with a speed other than 0, input out of range). */
PT_API pt_status pt_epicyclic_solve(const pt_epicyclic_opts *opts, pt_epicyclic_result *out, pt_diag *diag);

/* ---- compound sets --------------------------------------------------------------------- */

#define PT_GEARSET_MAX_SHAFTS 16
#define PT_GEARSET_MAX_STAGES 8
#define PT_GEARSET_MAX_ELEMENTS 16
#define PT_GEARSET_MAX_GEARS 16

typedef enum pt_stage_kind {
    PT_STAGE_SIMPLE = 0,        /* sun - planet - ring: w_s + k w_r - (1 + k) w_c = 0 */
    PT_STAGE_DOUBLE_PINION = 1  /* sun - planet - planet - ring: w_s - k w_r + (k - 1) w_c = 0 */
} pt_stage_kind;

typedef struct pt_gearset_stage {
    pt_stage_kind kind;
    int sun_teeth, ring_teeth;
    int shaft[3];               /* shaft of the sun, ring and carrier (pt_planet_member order) */
    double efficiency;          /* basic efficiency eta0 with the carrier held, (0, 1]; 0 is read as 1
                                 * (lossless) */
} pt_gearset_stage;

/* A clutch joins two shafts; a brake (shaft_b = -1) holds a shaft to the case. */
typedef struct pt_gearset_element {
    int shaft_a, shaft_b;
} pt_gearset_element;

typedef struct pt_gearset_def {
    int n_shafts, input_shaft, output_shaft;
    int n_stages;
    pt_gearset_stage stages[PT_GEARSET_MAX_STAGES];
    int n_elements;
    pt_gearset_element elements[PT_GEARSET_MAX_ELEMENTS];
    int n_gears;
    unsigned engaged[PT_GEARSET_MAX_GEARS]; /* bit e set: element e applied in that gear */
} pt_gearset_def;

typedef struct pt_gearset_gear {
    double ratio;                                 /* input / output speed */
    double shaft_speed[PT_GEARSET_MAX_SHAFTS];    /* per unit input speed */
    double element_torque_nm[PT_GEARSET_MAX_ELEMENTS]; /* on shaft_a from the element (brake: reaction
                                                     of the case); 0 for elements not applied */
    double member_torque_nm[PT_GEARSET_MAX_STAGES][3]; /* on each stage's sun, ring, carrier from outside */
    double output_torque_nm;                      /* delivered to the load (input torque x ratio x
                                                     efficiency) */
    double efficiency;                            /* output power / input power; NaN without input
                                                     torque */
    int sun_driving[PT_GEARSET_MAX_STAGES];       /* 1 when the stage's sun drives in its carrier
                                                     frame, 0 when driven, -1 no mesh power */
} pt_gearset_gear;

/* Checks the shafts, teeth and elements of a set. Errors: PT_ERR_OUT_OF_RANGE / PT_ERR_INVALID_ARG
 * with fields "stages[i].sun_teeth", "stages[i].shafts" (a member on a shaft outside the set, two
 * members of a stage on one shaft), "elements[i]", "input", "output", "gears[g]". */
PT_API pt_status pt_gearset_validate(const pt_gearset_def *def, pt_diag *diag);

/* Solves gear g (0-based) of a validated set: one kinematic row per stage (its Willis equation)
 * and per applied element (w_a - w_b = 0, or w_a = 0), A w = 0, with the input speed 1; the
 * torques from the equilibrium of every shaft, A^T lambda + T_in e_in + T_out e_out = 0 (the
 * torques of the rows are their Lagrange multipliers). With a stage's basic efficiency eta0 < 1
 * its torque column carries the mesh loss in the direction the power flows in its carrier frame
 * (the basic-efficiency method, Mueller, Epicyclic Drive Trains, 1982; Pennestri and
 * Freudenstein, ASME J. Mech. Des. 115, 1993): ring torque = eta0^x x the lossless ring torque
 * for the sun's torque, x = +1 when the sun drives (T_s (w_s - w_c) > 0), -1 when it is driven;
 * the directions come from the lossless solution and are iterated until they agree with the
 * torques they give. Does not allocate.
 * Errors (field "gears[g]"): PT_ERR_INFEASIBLE with the reason "under-determined" (more than one
 * free motion: a shaft is left free), "over-determined" (dependent rows: elements that
 * fight each other or lock the set), "the input is held" or "the output is held", "the power
 * flow directions do not settle". */
PT_API pt_status pt_gearset_solve(const pt_gearset_def *def, int gear, double input_torque_nm, pt_gearset_gear *out,
                                  pt_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
