/* model.c - a bond graph compiled into its equations.
 *
 * The unknowns are the 2 n_bonds bond variables z = (e_0 .. e_{nb-1}, f_0 .. f_{nb-1}). Every
 * bond end contributes one equation, so there are as many equations as unknowns (the laws in
 * pt_bondgraph.h): a one-port its constitutive law (with the state or the input on the right),
 * a junction of n bonds n - 1 equalities and one balance, a TF or GY its two port laws. The
 * system M z = Nx x + Nu u is linear in z, x and u and is factored once here (LU): the state
 * function is one solve, and an algebraic loop among R elements is part of that solve rather than
 * an iteration. Storage in derivative causality takes no state, so its law has no place in this
 * system: such a model keeps its causality report but has no equations.
 */
#include "bg_internal.h"
#include "pt/pt_alloc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void pt_bg_model_destroy(pt_bg_model *m)
{
    if (!m) return;
    void *blocks[] = {m->el,    m->from,     m->to,      m->adj_start, m->adj,        m->effort_from,
                      m->deriv, m->loop_start, m->loop_el, m->state_el,  m->input_el,   m->el_state,
                      m->state_name, m->signals, m->lu,   m->ipiv,      m->nx,         m->nu,
                      m->x0,    m->pool,     m->nl,      m->nl_h,      m->nl_g,       m->nlc_el,
                      m->nlc_row, m->el_row,   m->dep_h,   m->dep_k,     m->mm,         m->mm_inv};
    for (size_t i = 0; i < sizeof blocks / sizeof blocks[0]; i++) pt_free(blocks[i]);
    pt_free(m);
}

static pt_status structure_fail(pt_diag *diag, const pti_bg_el *e, const char *reason, const char *expected, int got)
{
    pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, e->name, reason, (double)got, expected);
    return PT_ERR_INVALID_ARG;
}

/* bonds per element, TF and GY ports ordered (port 1 the bond in, port 2 the bond out) */
static pt_status build_adjacency(pt_bg_model *m, pt_diag *diag)
{
    for (int k = 0; k <= m->n_el; k++) m->adj_start[k] = 0;
    for (int b = 0; b < m->n_bonds; b++) m->adj_start[m->from[b] + 1]++, m->adj_start[m->to[b] + 1]++;
    for (int k = 0; k < m->n_el; k++) m->adj_start[k + 1] += m->adj_start[k];
    for (int k = 0; k < m->n_el; k++) {
        const pti_bg_el *e = &m->el[k];
        int n = m->adj_start[k + 1] - m->adj_start[k];
        switch (e->def.kind) {
        case PT_BG_J0:
        case PT_BG_J1:
            if (n < 2) return structure_fail(diag, e, "a junction needs at least two bonds", ">= 2", n);
            break;
        case PT_BG_TF:
        case PT_BG_GY:
            if (n != 2) return structure_fail(diag, e, "a TF or GY needs exactly two bonds", "2", n);
            break;
        default:
            if (n != 1) return structure_fail(diag, e, "a one-port element needs exactly one bond", "1", n);
        }
    }
    /* fill: TF/GY put the bond that points in first */
    int *fill = m->loop_start; /* n_el + 1 ints of scratch, set again by the causality */
    for (int k = 0; k < m->n_el; k++) fill[k] = m->adj_start[k];
    for (int pass = 0; pass < 2; pass++)
        for (int b = 0; b < m->n_bonds; b++) {
            int k = pass ? m->from[b] : m->to[b];
            m->adj[fill[k]++] = b;
        }
    for (int k = 0; k < m->n_el; k++) {
        pt_bg_kind kind = m->el[k].def.kind;
        if (kind != PT_BG_TF && kind != PT_BG_GY) continue;
        int b1 = m->adj[m->adj_start[k]], b2 = m->adj[m->adj_start[k] + 1];
        if (m->to[b1] != k || m->from[b2] != k)
            return structure_fail(diag, &m->el[k], "a TF or GY needs one bond in and one bond out", "1 in, 1 out",
                                  m->to[b1] == k ? 2 : 0);
    }
    return PT_OK;
}

/* the equations, row by row: M (column-major), Nx and Nu (row-major) */
typedef struct rows {
    pt_bg_model *m;
    int r;
} rows;

static void put_z(rows *w, int col, double v) { w->m->lu[w->r + (size_t)col * (size_t)w->m->nz] += v; }
static void put_x(rows *w, int state, double v) { w->m->nx[(size_t)w->r * (size_t)w->m->n_states + (size_t)state] += v; }
static void put_u(rows *w, int input, double v) { w->m->nu[(size_t)w->r * (size_t)w->m->n_inputs + (size_t)input] += v; }

/* records a nonlinear term at the current row */
static void add_nl(rows *w, int var, int element, int mod, double slope0)
{
    pti_bg_nl *t = &w->m->nl[w->m->n_nl++];
    t->row = w->r, t->var = var, t->element = element, t->mod = mod, t->slope0 = slope0;
}

/* the slope a nonlinear R law takes in M: its slope at zero flow when positive, else 1 (any
 * positive value keeps M regular; the term c = phi - slope0 f carries the rest) */
static double r_slope0(const pt_bg_element_def *d)
{
    double slope;
    pt_bg_law_effort(&d->law, d->parameter, 0.0, &slope);
    return slope > 0.0 && isfinite(slope) ? slope : 1.0;
}

static void build_equations(pt_bg_model *m, const int *el_input)
{
    rows w = {m, 0};
    int nb = m->n_bonds, mod = 0;
    const double *n0 = m->mod0;
    m->n_nl = m->n_nlc = 0;
    for (int k = 0; k < m->n_el; k++) {
        const pt_bg_element_def *d = &m->el[k].def;
        int a0 = m->adj_start[k], a1 = m->adj_start[k + 1];
        int b = m->adj[a0];
        double s = pti_bg_sign(m, b, k), p = d->parameter;
        m->el_row[k] = w.r;
        if (d->kind == PT_BG_I && m->el_state[k] < 0) { /* derivative causality: s e = E_d, set after the solve */
            put_z(&w, b, s), w.r++;
            continue;
        }
        int nonlinear = (d->kind == PT_BG_R || d->kind == PT_BG_C) && d->law.kind != PT_BG_LAW_LINEAR;
        int modulated = (d->kind == PT_BG_TF || d->kind == PT_BG_GY) && d->modulated;
        if (nonlinear && d->kind == PT_BG_R) { /* s e - slope0 f = phi(f) - slope0 f */
            double r0 = r_slope0(d);
            put_z(&w, b, s), put_z(&w, nb + b, -r0), add_nl(&w, nb + b, k, -1, r0), w.r++;
            continue;
        }
        if (nonlinear) { /* C: s e = phi(q), added to the row by the state function */
            put_z(&w, b, s), m->nlc_el[m->n_nlc] = k, m->nlc_row[m->n_nlc++] = w.r, w.r++;
            continue;
        }
        if (modulated) {
            /* the rows with the modulus n0 at t = 0; (n(t) - n0) times the variable it multiplies */
            p = n0[mod] != 0.0 ? n0[mod] : 1.0;
            int b2 = m->adj[a0 + 1];
            if (d->kind == PT_BG_TF) {
                put_z(&w, b, 1.0), put_z(&w, b2, -p), add_nl(&w, b2, k, mod, p), w.r++;
                put_z(&w, nb + b2, 1.0), put_z(&w, nb + b, -p), add_nl(&w, nb + b, k, mod, p), w.r++;
            } else {
                put_z(&w, b, 1.0), put_z(&w, nb + b2, -p), add_nl(&w, nb + b2, k, mod, p), w.r++;
                put_z(&w, b2, 1.0), put_z(&w, nb + b, -p), add_nl(&w, nb + b, k, mod, p), w.r++;
            }
            mod++;
            continue;
        }
        switch (d->kind) {
        case PT_BG_SE: /* e = -s u */
            put_z(&w, b, 1.0), put_u(&w, el_input[k], -s), w.r++;
            break;
        case PT_BG_SF: /* f = -s u */
            put_z(&w, nb + b, 1.0), put_u(&w, el_input[k], -s), w.r++;
            break;
        case PT_BG_R: /* s e - R f = 0 */
            put_z(&w, b, s), put_z(&w, nb + b, -p), w.r++;
            break;
        case PT_BG_I: /* f = p / I */
            put_z(&w, nb + b, 1.0), put_x(&w, m->el_state[k], 1.0 / p), w.r++;
            break;
        case PT_BG_C: /* s e = q / C */
            put_z(&w, b, s), put_x(&w, m->el_state[k], 1.0 / p), w.r++;
            break;
        case PT_BG_TF: { /* e1 - n e2 = 0, f2 - n f1 = 0 */
            int b2 = m->adj[a0 + 1];
            put_z(&w, b, 1.0), put_z(&w, b2, -p), w.r++;
            put_z(&w, nb + b2, 1.0), put_z(&w, nb + b, -p), w.r++;
            break;
        }
        case PT_BG_GY: { /* e1 - r f2 = 0, e2 - r f1 = 0 */
            int b2 = m->adj[a0 + 1];
            put_z(&w, b, 1.0), put_z(&w, nb + b2, -p), w.r++;
            put_z(&w, b2, 1.0), put_z(&w, nb + b, -p), w.r++;
            break;
        }
        case PT_BG_J0:
        case PT_BG_J1: {
            /* equal efforts (0) or flows (1) on every bond; the balance of the other variable */
            int same = d->kind == PT_BG_J0 ? 0 : nb, sum = d->kind == PT_BG_J0 ? nb : 0;
            for (int i = a0 + 1; i < a1; i++) put_z(&w, same + b, 1.0), put_z(&w, same + m->adj[i], -1.0), w.r++;
            for (int i = a0; i < a1; i++) put_z(&w, sum + m->adj[i], pti_bg_sign(m, m->adj[i], k));
            w.r++;
            break;
        }
        default:
            break;
        }
    }
}

/* the element that owns row r of M */
static int row_owner(const pt_bg_model *m, int r)
{
    int k = 0;
    while (k + 1 < m->n_el && m->el_row[k + 1] <= r) k++;
    return k;
}

/* 1 when row r of M can carry a right-hand side (a source, a storage element, a nonlinear term) */
static int row_has_rhs(const pt_bg_model *m, int r)
{
    const pt_bg_element_def *d = &m->el[row_owner(m, r)].def;
    switch (d->kind) {
    case PT_BG_SE:
    case PT_BG_SF:
    case PT_BG_I:
    case PT_BG_C: return 1;
    case PT_BG_R: return d->law.kind != PT_BG_LAW_LINEAR;
    case PT_BG_TF:
    case PT_BG_GY: return d->modulated;
    default: return 0;
    }
}

/* Folds the inertias in derivative causality into the integrally causal ones they are rigidly
 * tied to (the equivalent-inertia simplification, docs/bondgraph.md): each dependent flow f_d
 * must be a constant combination K_d f of the integral inertias' flows only (through junctions
 * and constant TF/GY), and no nonlinear law may see its effort. Then Mm df/dt = E0 (the efforts
 * on the integral inertias with E_d = 0), Mm = diag(I) - L diag(I_d) K with L the response of
 * those efforts to E_d; the states become p~ = Mm f. Returns PT_OK, PT_ERR_UNSUPPORTED (not
 * rigid: m->deriv_note says why) or PT_ERR_NO_MEMORY. */
static pt_status fold_derivative(pt_bg_model *m)
{
    int nz = m->nz, ns = m->n_states, nd = m->n_deriv, nb = m->n_bonds;
    size_t nzz = (size_t)nz;
    double *minv = pt_calloc(nzz * nzz, sizeof *minv); /* column r: M^-1 e_r */
    m->dep_h = pt_calloc(nzz * (size_t)nd, sizeof *m->dep_h);
    m->dep_k = pt_calloc((size_t)nd * (size_t)(ns > 0 ? ns : 1), sizeof *m->dep_k);
    m->mm = pt_calloc((size_t)(ns > 0 ? ns * ns : 1), sizeof *m->mm);
    m->mm_inv = pt_calloc((size_t)(ns > 0 ? ns * ns : 1), sizeof *m->mm_inv);
    int *piv = pt_calloc((size_t)(ns > 0 ? ns : 1), sizeof *piv);
    double *lu = pt_calloc((size_t)(ns > 0 ? ns * ns + ns : 1), sizeof *lu), *f0 = lu ? lu + ns * ns : NULL;
    pt_status st = PT_OK;
    if (!minv || !m->dep_h || !m->dep_k || !m->mm || !m->mm_inv || !piv || !lu) st = PT_ERR_NO_MEMORY;
    for (int r = 0; st == PT_OK && r < nz; r++) {
        minv[(size_t)r * nzz + (size_t)r] = 1.0;
        pti_mech_lu_solve(nz, m->lu, m->ipiv, minv + (size_t)r * nzz);
    }
#define MINV(i, r) minv[(size_t)(r) * nzz + (size_t)(i)]
    for (int d = 0; st == PT_OK && d < nd; d++) {
        int ed = m->deriv[d], fd = nb + m->adj[m->adj_start[ed]];
        double scale = 0.0;
        for (int r = 0; r < nz; r++) scale = fmax(scale, fabs(MINV(fd, r)));
        double tol = 1e-10 * scale;
        for (int r = 0; r < nz && st == PT_OK; r++) {
            int k = row_owner(m, r);
            double c = MINV(fd, r);
            if (m->el[k].def.kind == PT_BG_I && m->el_state[k] >= 0) {
                m->dep_k[(size_t)d * (size_t)ns + (size_t)m->el_state[k]] = c; /* rhs f_k = p_k / I_k */
            } else if (row_has_rhs(m, r) && fabs(c) > tol) {
                snprintf(m->deriv_note, sizeof m->deriv_note,
                         "%s: in derivative causality, its flow depends on %s (not only on inertias in integral "
                         "causality through junctions and constant transformers): not simplified",
                         m->el[ed].name, m->el[k].name);
                st = PT_ERR_UNSUPPORTED;
            }
        }
        for (int i = 0; i < m->n_nl && st == PT_OK; i++) {
            int row_d = m->el_row[ed];
            double hs = 0.0;
            for (int r = 0; r < nz; r++) hs = fmax(hs, fabs(MINV(r, row_d)));
            if (fabs(MINV(m->nl[i].var, row_d)) > 1e-10 * hs) {
                snprintf(m->deriv_note, sizeof m->deriv_note,
                         "%s: in derivative causality, its effort reaches the nonlinear law of %s: not simplified",
                         m->el[ed].name, m->el[m->nl[i].element].name);
                st = PT_ERR_UNSUPPORTED;
            }
        }
        if (st == PT_OK) memcpy(m->dep_h + (size_t)d * nzz, minv + (size_t)m->el_row[ed] * nzz, nzz * sizeof *minv);
    }
    if (st == PT_OK) {
        /* Mm = diag(I) - L diag(I_d) K on the inertia states, identity on the others */
        for (int j = 0; j < ns; j++) {
            int ej = m->state_el[j];
            int is_i = m->el[ej].def.kind == PT_BG_I, bj = m->adj[m->adj_start[ej]];
            m->mm[(size_t)j * (size_t)ns + (size_t)j] = is_i ? m->el[ej].def.parameter : 1.0;
            if (!is_i) continue;
            for (int d = 0; d < nd; d++) {
                int ed = m->deriv[d];
                double l = pti_bg_sign(m, bj, ej) * MINV(bj, m->el_row[ed]), id = m->el[ed].def.parameter;
                for (int k = 0; k < ns; k++)
                    m->mm[(size_t)j * (size_t)ns + (size_t)k] -= l * id * m->dep_k[(size_t)d * (size_t)ns + (size_t)k];
            }
        }
        /* its inverse (column-major LU of the row-major matrix: solves with the transpose, so
         * column k of the result is row k of the inverse) */
        memcpy(lu, m->mm, (size_t)ns * (size_t)ns * sizeof *lu);
        if (ns > 0 && pti_mech_lu(ns, lu, piv) != 0) {
            snprintf(m->deriv_note, sizeof m->deriv_note, "the equivalent inertia matrix is singular: not simplified");
            st = PT_ERR_UNSUPPORTED;
        }
        for (int k = 0; st == PT_OK && k < ns; k++) {
            double *col = m->mm_inv + (size_t)k * (size_t)ns;
            col[k] = 1.0;
            pti_mech_lu_solve(ns, lu, piv, col);
        }
    }
    if (st == PT_OK) {
        /* the integral inertias' rows f_j = (Mm^-1 p~)_j; the initial states p~0 = Mm p0 / I */
        for (int j = 0; j < ns; j++) {
            int ej = m->state_el[j];
            if (m->el[ej].def.kind != PT_BG_I) continue;
            double *row = m->nx + (size_t)m->el_row[ej] * (size_t)ns;
            for (int k = 0; k < ns; k++)
                row[k] = m->el[m->state_el[k]].def.kind == PT_BG_I ? m->mm_inv[(size_t)j * (size_t)ns + (size_t)k] : 0.0;
        }
        for (int j = 0; j < ns; j++) {
            int ej = m->state_el[j];
            f0[j] = m->el[ej].def.kind == PT_BG_I ? m->x0[j] / m->el[ej].def.parameter : m->x0[j];
        }
        for (int j = 0; j < ns; j++) {
            if (m->el[m->state_el[j]].def.kind != PT_BG_I) continue;
            double acc = 0.0;
            for (int k = 0; k < ns; k++) acc += m->mm[(size_t)j * (size_t)ns + (size_t)k] * f0[k];
            m->x0[j] = acc;
        }
    }
#undef MINV
    pt_free(minv);
    pt_free(piv);
    pt_free(lu);
    return st;
}

pt_status pt_bg_model_create(const pt_bg_graph *g, pt_bg_model **out, pt_diag *diag)
{
    if (!g || !out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "graph", "must not be NULL", NULL);
    *out = NULL;
    if (g->n_el == 0) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "elements", "a graph needs elements", NULL);
    pt_bg_model *m = pt_calloc(1, sizeof *m);
    if (!m) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    int ne = g->n_el, nb = g->n_bonds > 0 ? g->n_bonds : 1;
    m->n_el = ne;
    m->n_bonds = g->n_bonds;
    m->el = pt_malloc((size_t)ne * sizeof *m->el);
    m->from = pt_malloc((size_t)nb * sizeof *m->from);
    m->to = pt_malloc((size_t)nb * sizeof *m->to);
    m->adj_start = pt_malloc((size_t)(ne + 1) * sizeof *m->adj_start);
    m->adj = pt_malloc(2 * (size_t)nb * sizeof *m->adj);
    m->effort_from = pt_malloc((size_t)nb * sizeof *m->effort_from);
    m->deriv = pt_malloc((size_t)ne * sizeof *m->deriv);
    m->loop_start = pt_malloc((size_t)(ne + 1) * sizeof *m->loop_start);
    m->loop_el = pt_malloc((size_t)ne * sizeof *m->loop_el);
    m->state_el = pt_malloc((size_t)ne * sizeof *m->state_el);
    m->input_el = pt_malloc((size_t)ne * sizeof *m->input_el);
    m->el_state = pt_malloc((size_t)ne * sizeof *m->el_state);
    m->state_name = pt_malloc((size_t)ne * sizeof *m->state_name);
    m->el_row = pt_malloc((size_t)(ne + 1) * sizeof *m->el_row);
    int *scratch = pt_malloc((3 * (size_t)nb + (size_t)ne) * sizeof *scratch);
    if (!m->el || !m->from || !m->to || !m->adj_start || !m->adj || !m->effort_from || !m->deriv || !m->loop_start ||
        !m->loop_el || !m->state_el || !m->input_el || !m->el_state || !m->state_name || !m->el_row || !scratch) {
        pt_free(scratch);
        pt_bg_model_destroy(m);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    memcpy(m->el, g->el, (size_t)ne * sizeof *m->el);
    m->pool = pt_malloc((size_t)(g->n_pool > 0 ? g->n_pool : 1) * sizeof *m->pool);
    if (!m->pool) {
        pt_free(scratch);
        pt_bg_model_destroy(m);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    if (g->n_pool) memcpy(m->pool, g->pool, (size_t)g->n_pool * sizeof *m->pool);
    int n_nl = 0, n_nlc = 0;
    for (int k = 0; k < ne; k++) {
        pti_bg_el *e = &m->el[k];
        e->def.name = e->name, e->def.input_name = e->input_name;
        pti_bg_repoint(e, m->pool);
        int nonlinear = (e->def.kind == PT_BG_R || e->def.kind == PT_BG_C) && e->def.law.kind != PT_BG_LAW_LINEAR;
        if (nonlinear && e->def.kind == PT_BG_C) n_nlc++;
        if (nonlinear && e->def.kind == PT_BG_R) n_nl++;
        if ((e->def.kind == PT_BG_TF || e->def.kind == PT_BG_GY) && e->def.modulated) n_nl += 2, m->n_mod++;
    }
    if (n_nl > PTI_BG_NL_MAX) {
        pt_free(scratch);
        pt_bg_model_destroy(m);
        return pt_diag_fail_value(diag, PT_ERR_UNSUPPORTED, "elements",
                                  "too many nonlinear terms (nonlinear R laws and two per MTF or MGY)", (double)n_nl,
                                  "<= 24");
    }
    m->nonlinear = n_nl > 0 || n_nlc > 0;
    if (g->n_bonds) {
        memcpy(m->from, g->from, (size_t)g->n_bonds * sizeof *m->from);
        memcpy(m->to, g->to, (size_t)g->n_bonds * sizeof *m->to);
    }
    pt_status st = build_adjacency(m, diag);
    if (st == PT_OK) st = pti_bg_causality(m, scratch, diag);
    if (st != PT_OK) {
        pt_free(scratch);
        pt_bg_model_destroy(m);
        return st;
    }
    /* states and inputs */
    int *el_input = scratch; /* the queue is done with */
    for (int k = 0; k < ne; k++) {
        const pti_bg_el *e = &m->el[k];
        m->el_state[k] = -1;
        el_input[k] = -1;
        int deriv = 0;
        for (int j = 0; j < m->n_deriv; j++) deriv |= m->deriv[j] == k;
        if ((e->def.kind == PT_BG_I || e->def.kind == PT_BG_C) && !deriv) {
            m->el_state[k] = m->n_states;
            snprintf(m->state_name[m->n_states], sizeof m->state_name[0], "%c_%s", e->def.kind == PT_BG_I ? 'p' : 'q',
                     e->name);
            m->state_el[m->n_states++] = k;
        }
        if (e->def.kind == PT_BG_SE || e->def.kind == PT_BG_SF) el_input[k] = m->n_inputs, m->input_el[m->n_inputs++] = k;
    }
    for (int i = 0; i < m->n_inputs; i++)
        for (int j = 0; j < i; j++)
            if (strcmp(m->el[m->input_el[i]].input_name, m->el[m->input_el[j]].input_name) == 0) {
                pt_diag_fail(diag, PT_ERR_INVALID_ARG, "input", "two sources have the same input name", "unique names");
                pt_diag_prefix_field(diag, m->el[m->input_el[i]].name);
                pt_diag_set_got_text(diag, m->el[m->input_el[i]].input_name);
                pt_free(scratch);
                pt_bg_model_destroy(m);
                return PT_ERR_INVALID_ARG;
            }
    size_t ns = (size_t)(m->n_states > 0 ? m->n_states : 1), ni = (size_t)(m->n_inputs > 0 ? m->n_inputs : 1);
    m->nz = 2 * m->n_bonds;
    size_t nz = (size_t)(m->nz > 0 ? m->nz : 1);
    size_t nsig = ni + (size_t)m->n_mod, nnl = (size_t)(n_nl > 0 ? n_nl : 1);
    m->signals = pt_calloc(nsig, sizeof *m->signals);
    m->x0 = pt_calloc(ns + nsig, sizeof *m->x0); /* then the moduli at 0, scratch for the equations */
    m->nl = pt_calloc(nnl, sizeof *m->nl);
    m->nl_h = pt_calloc(nz * nnl, sizeof *m->nl_h);
    m->nl_g = pt_calloc(nnl * nnl, sizeof *m->nl_g);
    m->nlc_el = pt_calloc((size_t)(n_nlc > 0 ? n_nlc : 1), sizeof *m->nlc_el);
    m->nlc_row = pt_calloc((size_t)(n_nlc > 0 ? n_nlc : 1), sizeof *m->nlc_row);
    m->lu = pt_calloc(nz * nz, sizeof *m->lu);
    m->ipiv = pt_calloc(nz, sizeof *m->ipiv);
    m->nx = pt_calloc(nz * ns, sizeof *m->nx);
    m->nu = pt_calloc(nz * ni, sizeof *m->nu);
    if (!m->signals || !m->x0 || !m->lu || !m->ipiv || !m->nx || !m->nu || !m->nl || !m->nl_h || !m->nl_g ||
        !m->nlc_el || !m->nlc_row) {
        pt_free(scratch);
        pt_bg_model_destroy(m);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    for (int i = 0; i < m->n_inputs; i++) {
        const pti_bg_el *e = &m->el[m->input_el[i]];
        m->signals[i].def = e->def.input;
        if (e->input_off >= 0)
            m->signals[i].t = m->pool + e->input_off, m->signals[i].y = m->signals[i].t + e->def.input.n_points;
        snprintf(m->signals[i].name, sizeof m->signals[i].name, "%s", e->name);
    }
    for (int k = 0, j = m->n_inputs; k < ne; k++) {
        const pti_bg_el *e = &m->el[k];
        if (!((e->def.kind == PT_BG_TF || e->def.kind == PT_BG_GY) && e->def.modulated)) continue;
        m->signals[j].def = e->def.modulus;
        if (e->mod_off >= 0)
            m->signals[j].t = m->pool + e->mod_off, m->signals[j].y = m->signals[j].t + e->def.modulus.n_points;
        snprintf(m->signals[j].name, sizeof m->signals[j].name, "%s", e->name);
        j++;
    }
    m->mod0 = m->x0 + ns;
    pti_signals_eval(m->signals + m->n_inputs, m->n_mod, 0.0, 0, m->mod0, NULL);
    for (int k = 0; k < m->n_states; k++) m->x0[k] = m->el[m->state_el[k]].def.initial;
    int deriv_c = -1;
    for (int j = 0; j < m->n_deriv; j++)
        if (m->el[m->deriv[j]].def.kind == PT_BG_C && deriv_c < 0) deriv_c = m->deriv[j];
    if (deriv_c >= 0)
        snprintf(m->deriv_note, sizeof m->deriv_note,
                 "%s: a C in derivative causality (its displacement is fixed by the other storage): not simplified",
                 m->el[deriv_c].name);
    if (deriv_c < 0) {
        build_equations(m, el_input);
        m->el_row[ne] = m->nz;
        int rc = pti_mech_lu(m->nz, m->lu, m->ipiv);
        if (rc != 0) {
            pt_free(scratch);
            pt_bg_model_destroy(m);
            return pt_diag_fail(diag, PT_ERR_SOLVER, "bonds", "the junction structure equations are singular", NULL);
        }
        if (m->n_deriv > 0) {
            pt_status fs = fold_derivative(m);
            if (fs == PT_ERR_NO_MEMORY) {
                pt_free(scratch);
                pt_bg_model_destroy(m);
                return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
            }
            m->simplified = fs == PT_OK;
        }
        m->has_equations = m->n_deriv == 0 || m->simplified;
        /* the columns M^-1 E_j of the nonlinear terms and their coupling g */
        for (int j = 0; j < m->n_nl; j++) {
            double *h = m->nl_h + (size_t)j * nz;
            h[m->nl[j].row] = 1.0;
            pti_mech_lu_solve(m->nz, m->lu, m->ipiv, h);
            for (int i = 0; i < m->n_nl; i++) m->nl_g[(size_t)i + (size_t)j * (size_t)m->n_nl] = h[m->nl[i].var];
        }
    }
    pt_free(scratch);
    *out = m;
    return PT_OK;
}

/* ---- queries ---------------------------------------------------------------------------- */

int pt_bg_model_element_count(const pt_bg_model *m) { return m->n_el; }
const char *pt_bg_model_element_name(const pt_bg_model *m, int k) { return k >= 0 && k < m->n_el ? m->el[k].name : NULL; }
pt_bg_kind pt_bg_model_element_kind(const pt_bg_model *m, int k) { return m->el[k].def.kind; }
double pt_bg_model_element_parameter(const pt_bg_model *m, int k) { return m->el[k].def.parameter; }
int pt_bg_model_bond_count(const pt_bg_model *m) { return m->n_bonds; }

void pt_bg_model_bond_ends(const pt_bg_model *m, int b, int *from, int *to)
{
    if (from) *from = m->from[b];
    if (to) *to = m->to[b];
}

int pt_bg_model_bond_effort_from(const pt_bg_model *m, int b) { return m->effort_from[b]; }
int pt_bg_model_derivative_count(const pt_bg_model *m) { return m->n_deriv; }
int pt_bg_model_derivative_element(const pt_bg_model *m, int k) { return m->deriv[k]; }
int pt_bg_model_loop_count(const pt_bg_model *m) { return m->n_loops; }
int pt_bg_model_loop_size(const pt_bg_model *m, int l) { return m->loop_start[l + 1] - m->loop_start[l]; }
int pt_bg_model_loop_element(const pt_bg_model *m, int l, int k) { return m->loop_el[m->loop_start[l] + k]; }
int pt_bg_model_state_count(const pt_bg_model *m) { return m->n_states; }
int pt_bg_model_state_element(const pt_bg_model *m, int k) { return m->state_el[k]; }
const char *pt_bg_model_state_name(const pt_bg_model *m, int k) { return m->state_name[k]; }
int pt_bg_model_input_count(const pt_bg_model *m) { return m->n_inputs; }
int pt_bg_model_input_element(const pt_bg_model *m, int i) { return m->input_el[i]; }
const char *pt_bg_model_input_name(const pt_bg_model *m, int i) { return m->el[m->input_el[i]].input_name; }
int pt_bg_model_has_equations(const pt_bg_model *m) { return m->has_equations; }
int pt_bg_model_simplified(const pt_bg_model *m) { return m->simplified; }
const char *pt_bg_model_derivative_note(const pt_bg_model *m) { return m->deriv_note; }

double pt_bg_model_mass_matrix(const pt_bg_model *m, int i, int j)
{
    if (m->simplified) return m->mm[(size_t)i * (size_t)m->n_states + (size_t)j];
    const pt_bg_element_def *d = &m->el[m->state_el[i]].def;
    return i != j ? 0.0 : d->kind == PT_BG_I ? d->parameter : 1.0;
}

int pt_bg_model_find_input(const pt_bg_model *m, const char *name)
{
    for (int i = 0; name && i < m->n_inputs; i++)
        if (strcmp(m->el[m->input_el[i]].input_name, name) == 0) return i;
    return -1;
}

pt_status pt_bg_model_output(const pt_bg_model *m, const char *name, pt_bg_output *out, pt_diag *diag)
{
    const char *dot = name ? strrchr(name, '.') : NULL;
    int k = -1;
    for (int j = 0; dot && j < m->n_el; j++)
        if (strlen(m->el[j].name) == (size_t)(dot - name) && strncmp(m->el[j].name, name, (size_t)(dot - name)) == 0)
            k = j;
    if (k < 0) {
        pt_diag_fail(diag, PT_ERR_UNKNOWN_KEY, name ? name : "", "names no element (ELEMENT.e|f|p|q)", NULL);
        return PT_ERR_UNKNOWN_KEY;
    }
    const char *q = dot + 1;
    pt_bg_kind kind = m->el[k].def.kind;
    int one_port = kind <= PT_BG_R;
    pt_bg_quantity quantity;
    int ok = 1;
    if (strcmp(q, "e") == 0)
        quantity = PT_BG_Q_E, ok = one_port || kind == PT_BG_J0;
    else if (strcmp(q, "f") == 0)
        quantity = PT_BG_Q_F, ok = one_port || kind == PT_BG_J1;
    else if (strcmp(q, "p") == 0)
        quantity = PT_BG_Q_P, ok = kind == PT_BG_I && m->el_state[k] >= 0;
    else if (strcmp(q, "q") == 0)
        quantity = PT_BG_Q_Q, ok = kind == PT_BG_C && m->el_state[k] >= 0;
    else
        quantity = PT_BG_Q_E, ok = 0;
    if (!ok) {
        pt_diag_fail(diag, PT_ERR_UNKNOWN_KEY, name,
                     "not a quantity of this element (one-ports e, f; I p and C q in integral causality; 0 e; 1 f)",
                     NULL);
        return PT_ERR_UNKNOWN_KEY;
    }
    out->element = k;
    out->quantity = quantity;
    return PT_OK;
}

/* ---- the equations ---------------------------------------------------------------------- */

/* z = M^-1 (Nx x + Nu u + the nonlinear C laws' efforts) */
static void solve_structure(const pt_bg_model *m, const double *x, const double *u, double *z)
{
    int nz = m->nz, ns = m->n_states, ni = m->n_inputs;
    for (int r = 0; r < nz; r++) {
        double acc = 0.0;
        const double *rx = m->nx + (size_t)r * (size_t)ns, *ru = m->nu + (size_t)r * (size_t)ni;
        for (int k = 0; k < ns; k++) acc += rx[k] * x[k];
        for (int i = 0; i < ni; i++) acc += ru[i] * u[i];
        z[r] = acc;
    }
    for (int c = 0; c < m->n_nlc; c++) {
        const pt_bg_element_def *d = &m->el[m->nlc_el[c]].def;
        z[m->nlc_row[c]] += pt_bg_law_effort(&d->law, pti_bg_law_k(d), x[m->el_state[m->nlc_el[c]]], NULL);
    }
    pti_mech_lu_solve(nz, m->lu, m->ipiv, z);
}

/* the state derivatives from the bond variables: I dp/dt = s e; C dq/dt = f */
static void state_rates(const pt_bg_model *m, const double *z, double *xdot)
{
    for (int k = 0; k < m->n_states; k++) {
        int el = m->state_el[k], b = m->adj[m->adj_start[el]];
        xdot[k] = m->el[el].def.kind == PT_BG_I ? pti_bg_sign(m, b, el) * z[b] : z[m->n_bonds + b];
    }
}

/* term i's value c(v) and slope at v; mod: the moduli at t */
static double nl_term(const pt_bg_model *m, int i, double v, const double *mod, double *slope)
{
    const pti_bg_nl *t = &m->nl[i];
    if (t->mod >= 0) {
        *slope = mod[t->mod] - t->slope0;
        return *slope * v;
    }
    const pt_bg_element_def *d = &m->el[t->element].def;
    double e = pt_bg_law_effort(&d->law, d->parameter, v, slope);
    *slope -= t->slope0;
    return e - t->slope0 * v;
}

/* the largest |F_i| of F(v) = v - v0 - G c(v); c and slopes dc at v */
static double nl_residual(const pt_bg_model *m, const double *v, const double *v0, const double *mod, double *c,
                          double *dc, double *f)
{
    int n = m->n_nl;
    double worst = 0.0;
    for (int j = 0; j < n; j++) c[j] = nl_term(m, j, v[j], mod, &dc[j]);
    for (int i = 0; i < n; i++) {
        double acc = v[i] - v0[i];
        for (int j = 0; j < n; j++) acc -= m->nl_g[(size_t)i + (size_t)j * (size_t)n] * c[j];
        f[i] = acc;
        worst = fmax(worst, fabs(acc));
    }
    return worst;
}

/* Solves the nonlinear terms on top of z = the linear solution (Newton on their variables v,
 * halving the step while the residual does not fall), then z += sum_j h_j c_j(v_j). dc (may be
 * NULL) receives the terms' slopes at the solution. Returns 0, or -1 when it did not converge
 * (z then NaN). Fixed arrays: no allocation. */
static int solve_nonlinear(const pt_bg_model *m, double t_s, double *z, double *dc_out)
{
    int n = m->n_nl, nz = m->nz;
    if (n == 0) return 0;
    double mod[PTI_BG_NL_MAX], v0[PTI_BG_NL_MAX], v[PTI_BG_NL_MAX], c[PTI_BG_NL_MAX], dc[PTI_BG_NL_MAX];
    double f[PTI_BG_NL_MAX], step[PTI_BG_NL_MAX], trial[PTI_BG_NL_MAX], ct[PTI_BG_NL_MAX], dct[PTI_BG_NL_MAX];
    double ft[PTI_BG_NL_MAX], jac[PTI_BG_NL_MAX * PTI_BG_NL_MAX];
    int piv[PTI_BG_NL_MAX];
    pti_signals_eval(m->signals + m->n_inputs, m->n_mod, t_s, 0, mod, NULL);
    double scale = 0.0;
    for (int i = 0; i < n; i++) v0[i] = v[i] = z[m->nl[i].var], scale = fmax(scale, fabs(v0[i]));
    double res = nl_residual(m, v, v0, mod, c, dc, f);
    int ok = 0;
    for (int it = 0; it < 100; it++) {
        for (int i = 0; i < n; i++) scale = fmax(scale, fabs(v[i]));
        /* converged: the residual at the rounding level of the variables */
        if (res <= 1e-13 * scale || res == 0.0) {
            ok = 1;
            break;
        }
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                jac[(size_t)i + (size_t)j * (size_t)n] =
                    (i == j ? 1.0 : 0.0) - m->nl_g[(size_t)i + (size_t)j * (size_t)n] * dc[j];
        if (pti_mech_lu(n, jac, piv) != 0) break;
        for (int i = 0; i < n; i++) step[i] = -f[i];
        pti_mech_lu_solve(n, jac, piv, step);
        double lambda = 1.0, res_t = res;
        for (int half = 0; half < 40; half++, lambda *= 0.5) {
            for (int i = 0; i < n; i++) trial[i] = v[i] + lambda * step[i];
            res_t = nl_residual(m, trial, v0, mod, ct, dct, ft);
            if (res_t < res) break;
        }
        if (!(res_t < res)) {
            /* no decrease: accept when already at the rounding level of the iteration */
            ok = res <= 1e-9 * (1.0 + scale);
            break;
        }
        memcpy(v, trial, (size_t)n * sizeof *v);
        memcpy(c, ct, (size_t)n * sizeof *c);
        memcpy(dc, dct, (size_t)n * sizeof *dc);
        memcpy(f, ft, (size_t)n * sizeof *f);
        res = res_t;
    }
    if (!ok) {
        for (int r = 0; r < nz; r++) z[r] = NAN;
        return -1;
    }
    for (int j = 0; j < n; j++) {
        const double *h = m->nl_h + (size_t)j * (size_t)nz;
        for (int r = 0; r < nz; r++) z[r] += h[r] * c[j];
    }
    if (dc_out) memcpy(dc_out, dc, (size_t)n * sizeof *dc);
    return 0;
}

/* the dependent inertias' efforts E_d = I_d K_d Mm^-1 xdot added to z (linear in xdot: the same
 * for a deviation in the linearisation) */
static void dependent_efforts(const pt_bg_model *m, const double *xdot, double *z)
{
    int ns = m->n_states, nz = m->nz;
    for (int d = 0; m->simplified && d < m->n_deriv; d++) {
        const double *kd = m->dep_k + (size_t)d * (size_t)ns;
        double acc = 0.0;
        for (int k = 0; k < ns; k++) {
            if (kd[k] == 0.0) continue;
            const double *row = m->mm_inv + (size_t)k * (size_t)ns;
            double dfk = 0.0;
            for (int j = 0; j < ns; j++) dfk += row[j] * xdot[j];
            acc += kd[k] * dfk;
        }
        double e_d = m->el[m->deriv[d]].def.parameter * acc;
        const double *h = m->dep_h + (size_t)d * (size_t)nz;
        for (int r = 0; r < nz; r++) z[r] += h[r] * e_d;
    }
}

void pt_bg_model_eval_at(const pt_bg_model *m, double t_s, const double *x, const double *u, double *xdot, double *z)
{
    solve_structure(m, x, u, z);
    if (m->n_nl > 0 && solve_nonlinear(m, t_s, z, NULL) != 0) {
        for (int k = 0; k < m->n_states; k++) xdot[k] = NAN;
        return;
    }
    state_rates(m, z, xdot);
    if (m->simplified) dependent_efforts(m, xdot, z);
}

void pt_bg_model_eval(const pt_bg_model *m, const double *x, const double *u, double *xdot, double *z)
{
    pt_bg_model_eval_at(m, 0.0, x, u, xdot, z);
}

double pt_bg_output_value(const pt_bg_model *m, pt_bg_output out, const double *x, const double *z)
{
    int b = m->adj[m->adj_start[out.element]];
    switch (out.quantity) {
    case PT_BG_Q_E: return z[b];
    case PT_BG_Q_F: return z[m->n_bonds + b];
    default: return x[m->el_state[out.element]];
    }
}

pt_status pt_bg_model_linear_at(const pt_bg_model *m, double t_s, const double *x_op, const double *u_op,
                                const pt_bg_output *outputs, int n_outputs, double *a, double *b, double *c, double *d,
                                pt_diag *diag)
{
    if (!m->has_equations)
        return pt_diag_fail(diag, PT_ERR_UNSUPPORTED, m->n_deriv ? m->el[m->deriv[0]].name : "graph",
                            "storage in derivative causality: no state equations", NULL);
    int ns = m->n_states, ni = m->n_inputs, n = m->n_nl;
    size_t scratch_n = (size_t)m->nz + 2 * (size_t)(ns + ni) + 2;
    double *z = pt_malloc(scratch_n * sizeof *z);
    if (!z) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    double *x = z + m->nz, *u = x + ns + 1, *xdot = u + ni + 1;
    /* the slopes of the nonlinear terms at the operating point, and K = I - G diag(dc) factored */
    double dc[PTI_BG_NL_MAX], kmat[PTI_BG_NL_MAX * PTI_BG_NL_MAX], dv[PTI_BG_NL_MAX];
    int piv[PTI_BG_NL_MAX];
    if (m->nonlinear) {
        solve_structure(m, x_op, u_op, z);
        if (solve_nonlinear(m, t_s, z, dc) != 0) {
            pt_free(z);
            return pt_diag_fail(diag, PT_ERR_SOLVER, "linearised_at",
                                "the nonlinear laws have no solution at the operating point", NULL);
        }
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                kmat[(size_t)i + (size_t)j * (size_t)n] =
                    (i == j ? 1.0 : 0.0) - m->nl_g[(size_t)i + (size_t)j * (size_t)n] * dc[j];
        if (n > 0 && pti_mech_lu(n, kmat, piv) != 0) {
            pt_free(z);
            return pt_diag_fail(diag, PT_ERR_SOLVER, "linearised_at",
                                "the nonlinear laws are singular at the operating point", NULL);
        }
    }
    /* column j of [A B] and [C D]: the response to the unit vector j of the equations linear in
     * the deviations (the C laws' slopes at the point, dv = K^-1 dz[var], dz += sum h_j dc_j dv_j) */
    for (int j = 0; j < ns + ni; j++) {
        memset(x, 0, (size_t)(ns + ni + 2) * sizeof *x);
        if (j < ns)
            x[j] = 1.0;
        else
            u[j - ns] = 1.0;
        if (!m->nonlinear) {
            pt_bg_model_eval(m, x, u, xdot, z);
        } else {
            int nz = m->nz;
            for (int r = 0; r < nz; r++) {
                const double *rx = m->nx + (size_t)r * (size_t)ns, *ru = m->nu + (size_t)r * (size_t)ni;
                z[r] = j < ns ? rx[j] : ru[j - ns];
            }
            for (int q = 0; q < m->n_nlc; q++) {
                const pt_bg_element_def *e = &m->el[m->nlc_el[q]].def;
                int st = m->el_state[m->nlc_el[q]];
                double slope = 0.0;
                pt_bg_law_effort(&e->law, pti_bg_law_k(e), x_op[st], &slope);
                if (j == st) z[m->nlc_row[q]] += slope;
            }
            pti_mech_lu_solve(nz, m->lu, m->ipiv, z);
            if (n > 0) {
                for (int i = 0; i < n; i++) dv[i] = z[m->nl[i].var];
                pti_mech_lu_solve(n, kmat, piv, dv);
                for (int q = 0; q < n; q++) {
                    const double *h = m->nl_h + (size_t)q * (size_t)nz;
                    for (int r = 0; r < nz; r++) z[r] += h[r] * dc[q] * dv[q];
                }
            }
            state_rates(m, z, xdot);
            if (m->simplified) dependent_efforts(m, xdot, z);
        }
        for (int i = 0; i < ns; i++) {
            if (j < ns)
                a[(size_t)i * (size_t)ns + (size_t)j] = xdot[i];
            else
                b[(size_t)i * (size_t)ni + (size_t)(j - ns)] = xdot[i];
        }
        for (int o = 0; o < n_outputs; o++) {
            double y = pt_bg_output_value(m, outputs[o], x, z);
            if (j < ns)
                c[(size_t)o * (size_t)ns + (size_t)j] = y;
            else
                d[(size_t)o * (size_t)ni + (size_t)(j - ns)] = y;
        }
    }
    pt_free(z);
    return PT_OK;
}

pt_status pt_bg_model_linear(const pt_bg_model *m, const pt_bg_output *outputs, int n_outputs, double *a, double *b,
                             double *c, double *d, pt_diag *diag)
{
    if (!m->nonlinear) return pt_bg_model_linear_at(m, 0.0, NULL, NULL, outputs, n_outputs, a, b, c, d, diag);
    double u0[PTI_BG_NL_MAX];
    double *u = m->n_inputs <= PTI_BG_NL_MAX ? u0 : pt_malloc((size_t)m->n_inputs * sizeof *u);
    if (!u) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    pt_bg_model_inputs(m, 0.0, u);
    pt_status st = pt_bg_model_linear_at(m, 0.0, m->x0, u, outputs, n_outputs, a, b, c, d, diag);
    if (u != u0) pt_free(u);
    return st;
}

int pt_bg_model_is_linear(const pt_bg_model *m) { return !m->nonlinear; }
const pt_bg_law *pt_bg_model_element_law(const pt_bg_model *m, int k) { return &m->el[k].def.law; }
int pt_bg_model_element_modulated(const pt_bg_model *m, int k) { return m->el[k].def.modulated; }

double pt_bg_model_stored_energy(const pt_bg_model *m, const double *x)
{
    double e = 0.0;
    int ns = m->n_states;
    for (int i = 0; i < ns; i++) {
        const pt_bg_element_def *d = &m->el[m->state_el[i]].def;
        if (d->kind != PT_BG_I) {
            e += pti_bg_law_energy(&d->law, pti_bg_law_k(d), x[i]);
        } else if (!m->simplified) {
            e += x[i] * x[i] / (2.0 * d->parameter);
        } else { /* p~ Mm^-1 p~ / 2: the folded inertias included */
            for (int k = 0; k < ns; k++)
                if (m->el[m->state_el[k]].def.kind == PT_BG_I) e += 0.5 * x[i] * m->mm_inv[(size_t)i * (size_t)ns + (size_t)k] * x[k];
        }
    }
    return e;
}
const double *pt_bg_model_initial_states(const pt_bg_model *m) { return m->x0; }

void pt_bg_model_inputs(const pt_bg_model *m, double t_s, double *u)
{
    pti_signals_eval(m->signals, m->n_inputs, t_s, 0, u, NULL);
}
