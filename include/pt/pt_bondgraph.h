/* pt_bondgraph.h - bond graphs (Karnopp, Margolis & Rosenberg, "System Dynamics"): elements Se,
 * Sf, I, C, R, TF, GY and 0- and 1-junctions joined by bonds, sequential causality assignment
 * (SCAP), the state equations, the linear matrices A, B, C, D, eigenvalues and frequency
 * responses. docs/bondgraph.md writes out every law and sign convention.
 *
 *   pt_bg_graph *g; pt_bg_graph_create(&g, diag);
 *   int m; pt_bg_add_element(g, &def, &m, diag);       elements (def from pt_bg_element_def_default)
 *   pt_bg_add_bond(g, source, junction, NULL, diag);    bonds: power from -> to (the half arrow)
 *   pt_bg_model_create(g, &model, diag);                causality, states, equations
 *
 * Signs: every bond carries an effort e and a flow f with power e f flowing from its first to
 * its second end. A one-port element of sign s (+1 when the bond points into it, -1 when out of
 * it) has the effort s e and the flow f in its own power-in sense: I: d p/dt = s e, f = p / I;
 * C: d q/dt = f, s e = q / C; R: s e = R f; Se: e = -s u; Sf: f = -s u (the source delivers u).
 * 0-junction: equal efforts, sum of s_i f_i = 0; 1-junction: equal flows, sum of s_i e_i = 0
 * (s_i = +1 for bonds pointing into the junction). TF and GY have one bond in (port 1) and one
 * out (port 2): TF e1 = n e2, f2 = n f1; GY e1 = r f2, e2 = r f1.
 *
 * The model is immutable after create and may be shared between threads. Indices are the order
 * of the add calls from 0. Units: the graph's own (any consistent set; SI in the examples).
 */
#ifndef PT_BONDGRAPH_H
#define PT_BONDGRAPH_H

#include "pt/pt_export.h"

#include "pt/pt_mechanics.h"
#include "pt/pt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pt_bg_kind {
    PT_BG_SE = 0, /* effort source: e = input(t) */
    PT_BG_SF,     /* flow source: f = input(t) */
    PT_BG_I,      /* inertia: p = I f */
    PT_BG_C,      /* compliance: q = C e */
    PT_BG_R,      /* resistance: e = R f */
    PT_BG_TF,     /* transformer, modulus n */
    PT_BG_GY,     /* gyrator, modulus r */
    PT_BG_J0,     /* 0-junction (common effort) */
    PT_BG_J1,     /* 1-junction (common flow) */
    PT_BG_KIND_COUNT_
} pt_bg_kind;

#define PT_BG_NAME_MAX 64

/* The constitutive law of an R (effort from flow, e = phi(f)) or a C (effort from displacement,
 * e = phi(q)), in the element's own power-in sense; k is the linear coefficient (R: the
 * parameter, C: 1 / the parameter). The nonlinear laws are for simulation; the linear analyses
 * linearise them at an operating point (pt_bg_model_linear_at). */
typedef enum pt_bg_law_kind {
    PT_BG_LAW_LINEAR = 0, /* e = k v */
    PT_BG_LAW_COULOMB,    /* R: e = a tanh(f / b) + k f (a friction effort >= 0, b the regularising flow > 0) */
    PT_BG_LAW_QUADRATIC,  /* R: e = a f |f| + k f (a >= 0) */
    PT_BG_LAW_CUBIC,      /* C: e = k q + a q^3 (a >= 0 hardens, a < 0 softens) */
    PT_BG_LAW_TABLE,      /* R or C: e by linear interpolation of n_points (v, e), end segments continued */
    PT_BG_LAW_COUNT_
} pt_bg_law_kind;

#define PT_BG_LAW_POINTS_MAX 4096

typedef struct pt_bg_law {
    pt_bg_law_kind kind;
    double a, b;       /* the coefficients named above */
    const double *v;   /* table: n_points strictly increasing flows (R) or displacements (C); copied */
    const double *e;   /* table: n_points efforts; copied */
    int n_points;      /* table: 2 .. PT_BG_LAW_POINTS_MAX */
} pt_bg_law;

/* The name of a law ("linear", "coulomb", "quadratic", "cubic", "table") and back;
 * PT_ERR_UNKNOWN_KEY for any other name. */
PT_API pt_status pt_bg_law_from_name(const char *name, pt_bg_law_kind *kind);
PT_API const char *pt_bg_law_name(pt_bg_law_kind kind);

/* The law's effort at v (a flow for an R, a displacement for a C) and its slope de/dv (may be
 * NULL); k is the linear coefficient. The one evaluation every analysis uses. */
PT_API double pt_bg_law_effort(const pt_bg_law *law, double k, double v, double *slope);

typedef struct pt_bg_element_def {
    pt_bg_kind kind;
    const char *name;       /* required, unique, [A-Za-z_][A-Za-z0-9_]*, < 64 characters; copied */
    double parameter;       /* I: inertia (> 0), C: compliance (> 0), R: resistance (>= 0), TF/GY:
                             * modulus (!= 0); unused otherwise */
    double initial;         /* I: initial momentum p, C: initial displacement q */
    pt_signal_def input;    /* Se, Sf: the input over time for simulation (constant, step, ramp,
                             * sine or pulse; pt_signal_def_default) */
    const char *input_name; /* Se, Sf: the input's name (copied); NULL: the element's name */
    pt_bg_law law;          /* R, C: the constitutive law (default linear) */
    int modulated;          /* TF, GY: 1 when the modulus is the signal below (MTF, MGY), 0 the parameter */
    pt_signal_def modulus;  /* MTF, MGY: the modulus over time (any signal kind but sum and product) */
} pt_bg_element_def;

/* parameter 1, initial 0, a constant input 0, no input name, a linear law, not modulated. */
PT_API pt_bg_element_def pt_bg_element_def_default(pt_bg_kind kind);

/* The kind of a file type name ("Se", "Sf", "I", "C", "R", "TF", "GY", "0", "1") and back;
 * PT_ERR_UNKNOWN_KEY for any other name. */
PT_API pt_status pt_bg_kind_from_name(const char *name, pt_bg_kind *kind);
PT_API const char *pt_bg_kind_name(pt_bg_kind kind);

/* ---- the graph (builder) ---------------------------------------------------------------- */

typedef struct pt_bg_graph pt_bg_graph;

PT_API pt_status pt_bg_graph_create(pt_bg_graph **out, pt_diag *diag);
PT_API void pt_bg_graph_destroy(pt_bg_graph *g);

/* Adds an element (checked: name, parameter signs, input signal; field "NAME.key").
 * index may be NULL. Errors: PT_ERR_INVALID_ARG, PT_ERR_OUT_OF_RANGE, PT_ERR_NOT_FINITE,
 * PT_ERR_NO_MEMORY. */
PT_API pt_status pt_bg_add_element(pt_bg_graph *g, const pt_bg_element_def *def, int *index, pt_diag *diag);

/* Adds a bond from element `from` to element `to` (power direction from -> to). index may be
 * NULL. Errors: PT_ERR_INVALID_ARG (unknown element, a bond to itself; field "bonds[i]"). */
PT_API pt_status pt_bg_add_bond(pt_bg_graph *g, int from, int to, int *index, pt_diag *diag);

PT_API int pt_bg_graph_element_count(const pt_bg_graph *g);
/* The name and kind of element k (0 <= k < count). */
PT_API const char *pt_bg_graph_element_name(const pt_bg_graph *g, int k);
PT_API pt_bg_kind pt_bg_graph_element_kind(const pt_bg_graph *g, int k);
/* The index of an element by name, -1 when there is none. */
PT_API int pt_bg_graph_find(const pt_bg_graph *g, const char *name);

/* ---- the model: causality and equations ------------------------------------------------- */

typedef struct pt_bg_model pt_bg_model;

/* Checks the graph (one bond on each one-port, at least two on a junction, one in and one out
 * of a TF or GY), assigns causality (SCAP: sources, then storage in integral causality, then
 * resistances, propagating through junctions, TF and GY after each choice), picks the states
 * (p of each integrally causal I, q of each integrally causal C) and builds the equations: the
 * 2 n_bonds junction-structure and element equations, linear in the bond variables, solved once
 * (an algebraic loop among R elements is solved with the rest). Storage forced into derivative
 * causality is reported by pt_bg_model_derivative_*; such a model has no state equations
 * (pt_bg_model_has_equations returns 0). Errors: PT_ERR_INVALID_ARG (a bad structure, field the
 * element or "bonds[i]"), PT_ERR_INFEASIBLE (a causality conflict: two sources imposing on one
 * junction; field the bond "bonds[i]", got_text the element), PT_ERR_SOLVER (the structure
 * equations are singular), PT_ERR_NO_MEMORY. */
PT_API pt_status pt_bg_model_create(const pt_bg_graph *g, pt_bg_model **out, pt_diag *diag);
PT_API void pt_bg_model_destroy(pt_bg_model *model);

PT_API int pt_bg_model_element_count(const pt_bg_model *model);
PT_API const char *pt_bg_model_element_name(const pt_bg_model *model, int element);
PT_API pt_bg_kind pt_bg_model_element_kind(const pt_bg_model *model, int element);
PT_API double pt_bg_model_element_parameter(const pt_bg_model *model, int element);
PT_API int pt_bg_model_bond_count(const pt_bg_model *model);
/* The two ends of a bond (power from -> to). */
PT_API void pt_bg_model_bond_ends(const pt_bg_model *model, int bond, int *from, int *to);
/* The element that sets the bond's effort (the other end carries the causal stroke). */
PT_API int pt_bg_model_bond_effort_from(const pt_bg_model *model, int bond);

/* Storage elements in derivative causality, in element order. An I whose flow is a constant
 * combination of the integrally causal inertias' flows (rigidly tied through junctions and
 * constant TF/GY, no nonlinear law seeing its effort) is folded into them (the equivalent-inertia
 * simplification): the model then has equations (pt_bg_model_simplified returns 1), the states
 * of the inertias are the generalised momenta p~ = Mm f (Mm the mass matrix, the folded inertias
 * included; an I's `initial` is still its own momentum, p~0 = Mm p0 / I) and every bond variable
 * is the physical one (the dependent inertia's effort I_d df_d/dt included). Otherwise
 * pt_bg_model_derivative_note says why there are no equations. */
PT_API int pt_bg_model_derivative_count(const pt_bg_model *model);
PT_API int pt_bg_model_derivative_element(const pt_bg_model *model, int k);
PT_API int pt_bg_model_simplified(const pt_bg_model *model);
/* "" when there is nothing to say; else one line naming the elements */
PT_API const char *pt_bg_model_derivative_note(const pt_bg_model *model);
/* Entry (i, j) of the mass matrix over the states (Mm on the inertias' states, the identity on
 * the others; diagonal I without derivative causality). */
PT_API double pt_bg_model_mass_matrix(const pt_bg_model *model, int i, int j);
/* Algebraic loops: each the R elements whose causality one arbitrary choice fixed. */
PT_API int pt_bg_model_loop_count(const pt_bg_model *model);
PT_API int pt_bg_model_loop_size(const pt_bg_model *model, int loop);
PT_API int pt_bg_model_loop_element(const pt_bg_model *model, int loop, int k);

/* States: p of an I, q of a C, in element order; inputs: the Se and Sf, in element order. */
PT_API int pt_bg_model_state_count(const pt_bg_model *model);
PT_API int pt_bg_model_state_element(const pt_bg_model *model, int state);
/* "p_m" or "q_k" */
PT_API const char *pt_bg_model_state_name(const pt_bg_model *model, int state);
PT_API int pt_bg_model_input_count(const pt_bg_model *model);
PT_API int pt_bg_model_input_element(const pt_bg_model *model, int input);
PT_API const char *pt_bg_model_input_name(const pt_bg_model *model, int input);
/* The input index of a name, -1 when there is none. */
PT_API int pt_bg_model_find_input(const pt_bg_model *model, const char *name);
PT_API int pt_bg_model_has_equations(const pt_bg_model *model);

/* ---- outputs ---------------------------------------------------------------------------- */

typedef enum pt_bg_quantity {
    PT_BG_Q_E = 0, /* "e": the effort of the element's bond (a junction's common effort or flow) */
    PT_BG_Q_F,     /* "f": the flow of its bond */
    PT_BG_Q_P,     /* "p": the momentum of an integrally causal I */
    PT_BG_Q_Q      /* "q": the displacement of an integrally causal C */
} pt_bg_quantity;

typedef struct pt_bg_output {
    int element;
    pt_bg_quantity quantity;
} pt_bg_output;

/* Resolves "m.f", "k.q". One-ports have e and f, I p, C q, a 0-junction e, a 1-junction f.
 * Errors: PT_ERR_UNKNOWN_KEY (field the name). */
PT_API pt_status pt_bg_model_output(const pt_bg_model *model, const char *name, pt_bg_output *out, pt_diag *diag);

/* ---- equations -------------------------------------------------------------------------- */

/* The state function at (x, u): xdot (n_states values) and z (2 n_bonds values: the efforts of
 * bonds 0.. then their flows; the solve vector, so required). u holds n_inputs values. No
 * allocation. Requires pt_bg_model_has_equations. */
PT_API void pt_bg_model_eval(const pt_bg_model *model, const double *x, const double *u, double *xdot, double *z);

/* The state function at time t_s: as pt_bg_model_eval (which is this at t = 0), with the moduli
 * of the MTF and MGY at t_s and the nonlinear R laws solved (Newton on their flows, together with
 * the structure equations; no allocation). When the laws have no solution (a Coulomb R in
 * conductance causality driven beyond its friction effort) xdot and z are NaN. */
PT_API void pt_bg_model_eval_at(const pt_bg_model *model, double t_s, const double *x, const double *u, double *xdot,
                                double *z);

/* 1 when every law is linear and no TF or GY is modulated: the matrices are then exact at any
 * point; 0 when pt_bg_model_linear linearises. */
PT_API int pt_bg_model_is_linear(const pt_bg_model *model);
/* The energy stored at the states x: p^2 / 2I for each I, the integral of the law from 0 to q
 * for each C (q^2 / 2C when linear). */
PT_API double pt_bg_model_stored_energy(const pt_bg_model *model, const double *x);
/* The law of element k (linear for all but R and C). */
PT_API const pt_bg_law *pt_bg_model_element_law(const pt_bg_model *model, int element);
/* 1 when element k is a TF or GY whose modulus is a signal. */
PT_API int pt_bg_model_element_modulated(const pt_bg_model *model, int element);
/* The initial states (n_states values: the elements' `initial`). */
PT_API const double *pt_bg_model_initial_states(const pt_bg_model *model);

/* The value of an output from (x, z) of pt_bg_model_eval. */
PT_API double pt_bg_output_value(const pt_bg_model *model, pt_bg_output out, const double *x, const double *z);

/* The linear model dx/dt = A x + B u, y = C x + D u, row-major: a (n x n), b (n x m), c
 * (n_outputs x n), d (n_outputs x m); c and d may be NULL when n_outputs is 0. Exact: from the
 * structure equations; for a nonlinear graph the linearisation at t = 0, the initial states and
 * the inputs at 0 (pt_bg_model_linear_at). Errors: PT_ERR_UNSUPPORTED (no equations: derivative causality). */
PT_API pt_status pt_bg_model_linear(const pt_bg_model *model, const pt_bg_output *outputs, int n_outputs, double *a,
                                    double *b, double *c, double *d, pt_diag *diag);

/* The matrices of the equations linearised at the operating point (t_s, x_op, u_op): the exact
 * Jacobians of the state function and the outputs there (the laws' slopes at the point, the
 * moduli at t_s). x_op and u_op may be NULL for a linear graph (pt_bg_model_is_linear), whose
 * matrices do not depend on the point. pt_bg_model_linear is this at t = 0, the initial states
 * and the inputs at 0. Errors: PT_ERR_UNSUPPORTED (no equations), PT_ERR_SOLVER (the laws have
 * no solution at the point, field "linearised_at"), PT_ERR_NO_MEMORY. */
PT_API pt_status pt_bg_model_linear_at(const pt_bg_model *model, double t_s, const double *x_op, const double *u_op,
                                       const pt_bg_output *outputs, int n_outputs, double *a, double *b, double *c,
                                       double *d, pt_diag *diag);

/* ---- analyses (on a linear model's matrices) -------------------------------------------- */

/* Eigenvalues of the n x n row-major matrix a (LAPACK dgeev), sorted by modulus |lambda|, a
 * conjugate pair negative imaginary part first. Errors: PT_ERR_SOLVER, PT_ERR_NO_MEMORY. */
PT_API pt_status pt_bg_eigenvalues(int n, const double *a, double *re, double *im, pt_diag *diag);

/* Natural frequency (Hz) and damping ratio of an eigenvalue: |lambda| / 2 pi and -re / |lambda|. */
PT_API void pt_bg_mode(double re, double im, double *freq_hz, double *damping_ratio);

/* H(j w) = c (j w I - A)^-1 b + d of one input column and one output row, at n_points
 * frequencies f_hz: magnitude and phase (degrees, in (-180, 180]). a n x n, b n x m (column
 * `input`), c n_out x n (row `output`), d n_out x m. Errors: PT_ERR_INVALID_ARG, PT_ERR_SOLVER
 * (j w I - A singular at a frequency: a pole on the axis; field "f_hz", got the frequency),
 * PT_ERR_NO_MEMORY. */
PT_API pt_status pt_bg_frf(int n, int m, const double *a, const double *b, const double *c, const double *d,
                           int input, int output, const double *f_hz, int n_points, double *magnitude,
                           double *phase_deg, pt_diag *diag);

/* ---- simulation ------------------------------------------------------------------------- */

typedef struct pt_bg_sim_opts {
    double t_end_s;  /* > 0 */
    double dt_out_s; /* > 0: rows at 0, dt, 2 dt, ... and t_end */
    double rel_tol;  /* default 1e-8 */
    double abs_tol;  /* default 1e-10 */
} pt_bg_sim_opts;

PT_API pt_bg_sim_opts pt_bg_sim_opts_default(void);

/* Called for every output row with the n_outputs values; non-zero stops the run
 * (PT_ERR_INFEASIBLE, field "record"). */
typedef int (*pt_bg_record_fn)(void *user, double t_s, const double *values);

/* Simulates from the initial states (the elements' `initial`) with the inputs' signals (DP5).
 * final (may be NULL) receives the outputs at t_end. Errors: PT_ERR_INVALID_ARG (opts),
 * PT_ERR_UNSUPPORTED (no equations), PT_ERR_SOLVER, PT_ERR_NO_MEMORY. */
PT_API pt_status pt_bg_simulate(const pt_bg_model *model, const pt_bg_sim_opts *opts, const pt_bg_output *outputs,
                                int n_outputs, pt_bg_record_fn record, void *user, double *final, pt_diag *diag);

/* The inputs (n_inputs values) at t_s from the elements' signals. */
PT_API void pt_bg_model_inputs(const pt_bg_model *model, double t_s, double *u);

#ifdef __cplusplus
}
#endif
#endif
