/* mech_internal.h - the data of the mechanics engine shared by its files (internal).
 *
 * net.c builds a pt_mech_net (elements, signals, connections, initial values, all copied);
 * model.c turns it into an immutable pt_mech_model: flanges grouped into nodes (one coordinate
 * each), the node masses, and for every element the nodes of its flanges; sim.c simulates a
 * model. signal.c evaluates the input signals.
 */
#ifndef PTI_MECH_INTERNAL_H
#define PTI_MECH_INTERNAL_H

#include "pt/pt_mechanics.h"

#define PTI_MECH_NAME_MAX 64

typedef struct pti_signal {
    pt_signal_def def;
    char name[PTI_MECH_NAME_MAX]; /* for messages; "signal<i>" when not given */
    double *t;                    /* table: owned copies */
    double *y;
} pti_signal;

typedef struct pti_mech_el {
    pt_mech_element_def def; /* def.name points at name below */
    char name[PTI_MECH_NAME_MAX];
} pti_mech_el;

typedef struct pti_mech_conn {
    int a, fa, b, fb;
} pti_mech_conn;

typedef struct pti_mech_init {
    int element;
    pt_mech_quantity quantity;
    double value;
} pti_mech_init;

struct pt_mech_net {
    pti_mech_el *el;
    int n_el, cap_el;
    pti_signal *sig;
    int n_sig, cap_sig;
    pti_mech_conn *conn;
    int n_conn, cap_conn;
    pti_mech_init *init;
    int n_init, cap_init;
};

/* element classes */
typedef enum pti_mech_class {
    PTI_CLASS_BODY,       /* inertia, mass */
    PTI_CLASS_FORCE,      /* spring, damper, spring_damper, backlash, torque source, quadratic load */
    PTI_CLASS_FRICTION,   /* clutch, brake, bearing friction (Coulomb, four modes) */
    PTI_CLASS_ONE_WAY,    /* one-way clutch */
    PTI_CLASS_CONSTRAINT, /* ideal gear, planetary, rolling wheel, speed source, fixed */
    PTI_CLASS_LOSSY       /* lossy gear */
} pti_mech_class;

struct pt_mech_model {
    pti_mech_el *el;
    int n_el;
    pti_signal *sig;
    int n_sig;
    int n_nodes;
    int *node;           /* [n_el * PT_MECH_MAX_FLANGES]: node of each flange, -1 none */
    double *mass;        /* [n_nodes]: inertia or mass on each node */
    int *node_fixed;     /* [n_nodes]: 1 when held by an unconnected support or a fixed element */
    double *node_fixed_pos; /* [n_nodes] */
    int *node_owner;     /* [n_nodes]: an element flange slot (el * 3 + f) naming the node */
    double *x0, *v0;     /* [n_nodes]: consistent initial positions and speeds */
    int n_rows_max;      /* constraint rows an instant can have (permanent + every lockable) */
    int n_speed_src;     /* speed sources (their angles are integrated states) */
};

#define PTI_MECH_CHECK(expr)                                                                     \
    do {                                                                                         \
        pt_status st_ = (expr);                                                                  \
        if (st_ != PT_OK) return st_;                                                            \
    } while (0)

/* One kinematic constraint row: sum coef[k] v[node[k]] = r (r = the speed of source src, or
 * 0), acting on the nodes with the generalised force fcol[k] lambda + fconst[k]. For a
 * lossless constraint fcol = -coef (or +coef: the sign only names lambda); a lossy gear's
 * column differs (its efficiency), so the equations are solved as a square system, not by
 * symmetry. lambda is the element's torque in the element's own convention. */
enum { PTI_ROW_FIXED, PTI_ROW_GEAR, PTI_ROW_PLANETARY, PTI_ROW_WHEEL, PTI_ROW_SPEED, PTI_ROW_STUCK,
       PTI_ROW_GEAR_STUCK_A, PTI_ROW_GEAR_STUCK_B, PTI_ROW_STOP };
typedef struct pti_mech_row {
    int el;      /* owner element (a fixed node: the element whose flange it is) */
    int role;    /* PTI_ROW_* */
    int nn;
    int node[3];
    double coef[3];
    double fcol[3];
    double fconst[3];
    int src;     /* speed source: element index; -1 otherwise */
    double pos;  /* PTI_ROW_FIXED and PTI_ROW_STOP: the held position */
} pti_mech_row;

/* model.c: the rows that hold the fixed nodes (an unconnected support, a fixed element), one per
 * node, appended at rows; returns how many */
int pti_mech_fixed_rows(const pt_mech_model *m, pti_mech_row *rows);
/* the root of i in a union-find forest p (with path halving) */
static inline int pti_mech_uf_find(int *p, int i)
{
    while (p[i] != i) {
        p[i] = p[p[i]];
        i = p[i];
    }
    return i;
}
/* model.c: the rows of element e in discrete state (mode, branch), appended at out; returns how
 * many (0..2). Permanent elements ignore mode. */
int pti_mech_element_rows(const pt_mech_model *m, int e, int mode, int branch, pti_mech_row *out);
/* the nodes an element's relative quantities refer to: pos - neg (-1: none) */
void pti_mech_rel_nodes(const pt_mech_model *m, int e, int *pos, int *neg);
/* lossy gear: loss law coefficients of a branch: tau_b = ratio (k1 tau_a - k0) */
void pti_mech_lossy_branch(const pt_mech_element_def *d, int dir, int branch, double *k1, double *k0);
double pti_mech_lossy_tau_bf_a(const pt_mech_element_def *d);

/* linalg.c */
int pti_mech_svd_lwork(int n_max, int m_max);
/* null space (n x (n - rank)) and pseudo-inverse (n x m) of a (m x n, column-major); returns the
 * rank or -1. s: min(m,n) doubles; scratch: m n + m m + n n doubles. */
int pti_mech_constraint_space(int n, int m, const double *a, double *s, double *scratch, double *work, int lwork,
                              double *null_space, double *pinv);
/* LU in place; 0 ok, 1 singular, -1 error. ipiv: n ints */
int pti_mech_lu(int n, double *a, int *ipiv);
/* solves with the factors of pti_mech_lu in place of b (by hand: small systems, hot loop) */
void pti_mech_lu_solve(int n, const double *lu, const int *ipiv, double *b);

/* ---- signal.c ---- */
pt_status pti_signal_check(const pt_signal_def *def, int n_before, const char *name, pt_diag *diag);
/* Evaluates signals 0..n-1 at t into val (and der, may be NULL: the time derivatives); left = 1
 * gives the left limits at a discontinuity. Terms refer to earlier signals, so one pass. */
void pti_signals_eval(const pti_signal *sig, int n, double t_s, int left, double *val, double *der);
/* The first time > t_s (by more than a relative 1e-12) at which a signal or its derivative jumps;
 * HUGE_VAL when none. */
double pti_signals_next_break(const pti_signal *sig, int n, double t_s);
/* The largest integration step that resolves the signals' variation (a sixteenth of a sine's
 * period, a quarter of a ramp or pulse phase, half a table interval); HUGE_VAL for none. The
 * event functions of a locked network depend on time through the signals alone, and a step
 * longer than that could step over a pair of crossings. */
double pti_signals_time_scale(const pti_signal *sig, int n);

/* ---- net.c ---- */
pti_mech_class pti_mech_class_of(pt_mech_kind kind);
int pti_mech_flange_valid(pt_mech_kind kind, int flange);
/* Resolves "name.quantity" against an element array. */
pt_status pti_mech_output_lookup(const pti_mech_el *el, int n_el, const char *name, pt_mech_output *out,
                                 pt_diag *diag);
/* the quantity name of q for an element of domain d ("w" / "v") */
const char *pti_mech_quantity_name(pt_mech_quantity q, pt_mech_domain d);
/* 1 when the element has the quantity */
int pti_mech_has_quantity(const pt_mech_element_def *def, pt_mech_quantity q);
/* the file key of a parameter in the element's domain */
const char *pti_mech_key(const pt_mech_element_def *def, const char *rot_key, const char *trans_key);

#endif
