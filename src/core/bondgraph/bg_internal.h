/* bg_internal.h - the data of the bond-graph engine shared by its files (internal).
 *
 * graph.c builds a pt_bg_graph (elements and bonds, copied); causality.c assigns causality on a
 * model's bonds (SCAP); model.c compiles the model (states, inputs, the structure equations);
 * analysis.c holds the eigenvalue and frequency-response routines; sim.c simulates a model.
 */
#ifndef PTI_BG_INTERNAL_H
#define PTI_BG_INTERNAL_H

#include "../mechanics/mech_internal.h"
#include "pt/pt_bondgraph.h"

#include <string.h>

typedef struct pti_bg_el {
    pt_bg_element_def def; /* def.name and def.input_name point at the buffers below */
    char name[PT_BG_NAME_MAX];
    char input_name[PT_BG_NAME_MAX];
    /* the tables (law points, an input or modulus table signal) copied into the owner's pool:
     * offsets of their first value, -1 for none (v then e, t then y) */
    int law_off, input_off, mod_off;
} pti_bg_el;

struct pt_bg_graph {
    pti_bg_el *el;
    int n_el, cap_el;
    int *from, *to; /* bonds */
    int n_bonds, cap_bonds;
    double *pool; /* the tables of the elements */
    int n_pool, cap_pool;
};

/* the most nonlinear terms a model solves together (nonlinear R laws, two per MTF or MGY): the
 * Newton iteration of the state function works in fixed arrays of this size, no allocation */
#define PTI_BG_NL_MAX 24

/* a term of the structure equations M z = Nx x + Nu u + sum_j E_j c_j(z[var_j]): row `row`
 * holds c(v) = phi(v) - slope0 v for an R law (v the bond's flow), or (n(t) - n0) v for one
 * port law of an MTF or MGY (v the bond variable the modulus multiplies) */
typedef struct pti_bg_nl {
    int row, var, element;
    int mod;       /* index of the modulus signal (MTF, MGY), -1 for an R law */
    double slope0; /* R: the slope in M; MTF/MGY: n0, the modulus in M */
} pti_bg_nl;

struct pt_bg_model {
    pti_bg_el *el;
    int n_el, n_bonds;
    int *from, *to;
    int *adj_start, *adj; /* bonds of element k: adj[adj_start[k] .. adj_start[k + 1]) */
    int *effort_from;     /* per bond: the element that sets its effort */
    int *deriv;           /* storage elements in derivative causality */
    int n_deriv;
    int *loop_start, *loop_el; /* loop l: loop_el[loop_start[l] .. loop_start[l + 1]) */
    int n_loops;
    int *state_el, *input_el; /* state k -> element, input k -> element */
    int n_states, n_inputs;
    int *el_state; /* element -> state index or -1 */
    char (*state_name)[PT_BG_NAME_MAX + 2];
    pti_signal *signals; /* per input */
    int has_equations;
    /* the structure equations M z = Nx x + Nu u (2 n_bonds rows), M factored (LU) */
    int nz;
    double *lu;  /* nz x nz, column-major */
    int *ipiv;
    double *nx;  /* nz x n_states, row-major */
    double *nu;  /* nz x n_inputs, row-major */
    double *x0;  /* initial states */
    double *pool; /* the elements' tables (el[k].def.law.v, signals[i].t point into it) */
    /* nonlinear terms (pti_bg_nl); h: the nz x n_nl columns M^-1 E_j; g: n_nl x n_nl,
     * g[i + j n_nl] = h_j[var_i] (column-major) */
    pti_bg_nl *nl;
    int n_nl;
    double *nl_h, *nl_g;
    int *nlc_el; /* nonlinear C elements: their law gives the effort from the state q */
    int *nlc_row;
    int n_nlc;
    int n_mod;   /* modulus signals: signals[n_inputs .. n_inputs + n_mod) */
    double *mod0; /* their values at t = 0 (the moduli in M; inside the x0 block) */
    int nonlinear; /* any of the above */
    /* derivative causality folded in (the equivalent-inertia simplification): the dependent
     * inertias' rows are s e = E_d in M; E_d = I_d sum_k K_dk df_k/dt is added after the solve
     * through the columns dep_h (nz x n_dep, M^-1 of the row); the integrally causal inertias'
     * states are generalised momenta p~ = Mm f with Mm = diag(I) - L diag(I_d) K */
    int *el_row;   /* per element: its first row in M */
    int simplified; /* 1 when the derivative causality was folded in */
    double *dep_h, *dep_k; /* dep_k: n_dep x n_states, row-major (K_dk) */
    double *mm, *mm_inv;   /* n_states x n_states, row-major (identity on the C states) */
    char deriv_note[PT_DIAG_TEXT_MAX]; /* why a derivative causality was not folded in */
};

/* the index of name in names[0 .. n), -1 when absent (the kind and law names) */
static inline int pti_bg_name_index(const char *const *names, int n, const char *name)
{
    for (int k = 0; name && k < n; k++)
        if (strcmp(names[k], name) == 0) return k;
    return -1;
}

/* graph.c: points the element's table pointers into pool (its offsets) */
void pti_bg_repoint(pti_bg_el *e, double *pool);
/* law.c: the integral of a law from 0 to q (the energy of a C) */
double pti_bg_law_energy(const pt_bg_law *law, double k, double q);
/* the linear coefficient k of an R or C element's law (R: R, C: 1 / C) */
static inline double pti_bg_law_k(const pt_bg_element_def *d)
{
    return d->kind == PT_BG_C ? 1.0 / d->parameter : d->parameter;
}

/* +1 when bond b points into element k, -1 when out of it */
static inline double pti_bg_sign(const pt_bg_model *m, int b, int k) { return m->to[b] == k ? 1.0 : -1.0; }

/* causality.c: fills effort_from, deriv, loops (arrays allocated by the caller: effort_from
 * n_bonds, deriv n_el, loop_start n_el + 1, loop_el n_el); queue: 3 n_bonds ints of scratch.
 * Errors: PT_ERR_INFEASIBLE. */
pt_status pti_bg_causality(pt_bg_model *m, int *queue, pt_diag *diag);

#endif
