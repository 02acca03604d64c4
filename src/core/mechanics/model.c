/* model.c - compiling a mechanics network into an immutable model.
 *
 * Flanges that are connected, and the two flanges of one body (or of one brake shaft), form a
 * node: one coordinate (angle or position) and one speed. A support left unconnected is a
 * node of its own held at 0; a fixed element holds its node at its position. Each node carries
 * the inertia (mass) of the bodies on it. The kinematic elements (gears, planetary sets,
 * rolling wheels, speed sources, held nodes) are linear constraint rows on the node speeds,
 * and on the coordinates with the same coefficients (a speed source's angle is integrated).
 *
 * Checks of the whole network, each naming an element: a flange that must be connected and is
 * not; a node without inertia whose motion no constraint or friction element can fix (an
 * inertia-free node between compliances: its speed would follow from a force balance, which
 * this engine does not solve); permanent constraints that are dependent (an over-constrained
 * loop) or that lock a body by themselves (a gear loop whose ratios do not multiply to one);
 * an initial state that contradicts the constraints. The initial state is the least-norm
 * solution of the constraints and the given values (so unset values are 0 where free).
 */
#include "mech_internal.h"
#include "pt/pt_alloc.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define SLOT(e, f) ((e) * PT_MECH_MAX_FLANGES + (f))

static void uf_union(int *p, int a, int b)
{
    a = pti_mech_uf_find(p, a), b = pti_mech_uf_find(p, b);
    if (a != b) p[a < b ? b : a] = a < b ? a : b;
}

void pti_mech_rel_nodes(const pt_mech_model *m, int e, int *pos, int *neg)
{
    const int *nd = &m->node[SLOT(e, 0)];
    switch (m->el[e].def.kind) {
    case PT_MECH_BRAKE:
    case PT_MECH_BEARING_FRICTION:
    case PT_MECH_TORQUE_SOURCE:
    case PT_MECH_SPEED_SOURCE:
    case PT_MECH_QUADRATIC_LOAD:
    case PT_MECH_LOSSY_GEAR:
    case PT_MECH_IDEAL_GEAR:
        *pos = nd[PT_MECH_FLANGE_A], *neg = nd[PT_MECH_SUPPORT];
        break;
    case PT_MECH_INERTIA:
    case PT_MECH_MASS:
    case PT_MECH_FIXED:
        *pos = nd[PT_MECH_FLANGE_A], *neg = -1;
        break;
    default:
        *pos = nd[PT_MECH_FLANGE_B], *neg = nd[PT_MECH_FLANGE_A];
        break;
    }
}

double pti_mech_lossy_tau_bf_a(const pt_mech_element_def *d)
{
    if (d->eta1 == 1.0 && d->eta2 == 1.0) return d->tau_bf1_nm / 2.0;
    return (d->tau_bf1_nm - d->tau_bf2_nm) / (d->eta1 - 1.0 / d->eta2);
}

/* branch 0 is the first case of the law for the direction, branch 1 the second */
void pti_mech_lossy_branch(const pt_mech_element_def *d, int dir, int branch, double *k1, double *k0)
{
    if (dir >= 0) {
        if (branch == 0) *k1 = d->eta1, *k0 = d->tau_bf1_nm;    /* tau_loss = (1-eta1) tau_a + bf1 */
        else *k1 = 1.0 / d->eta2, *k0 = d->tau_bf2_nm;          /* (1 - 1/eta2) tau_a + bf2 */
    } else {
        if (branch == 0) *k1 = 1.0 / d->eta2, *k0 = -d->tau_bf2_nm; /* (1 - 1/eta2) tau_a - bf2 */
        else *k1 = d->eta1, *k0 = -d->tau_bf1_nm;                   /* (1 - eta1) tau_a - bf1 */
    }
}

static void row2(pti_mech_row *r, int el, int role, int pos, int neg)
{
    memset(r, 0, sizeof *r);
    r->el = el, r->role = role, r->src = -1, r->nn = 2;
    r->node[0] = pos, r->coef[0] = 1.0, r->fcol[0] = -1.0;
    r->node[1] = neg, r->coef[1] = -1.0, r->fcol[1] = 1.0;
}

int pti_mech_element_rows(const pt_mech_model *m, int e, int mode, int branch, pti_mech_row *out)
{
    const pt_mech_element_def *d = &m->el[e].def;
    const int *nd = &m->node[SLOT(e, 0)];
    pti_mech_class c = pti_mech_class_of(d->kind);
    int pos, neg;
    pti_mech_rel_nodes(m, e, &pos, &neg);
    switch (d->kind) {
    case PT_MECH_IDEAL_GEAR:
    case PT_MECH_LOSSY_GEAR: {
        int a = nd[PT_MECH_FLANGE_A], b = nd[PT_MECH_FLANGE_B], s = nd[PT_MECH_SUPPORT];
        double i = d->ratio;
        if (d->kind == PT_MECH_LOSSY_GEAR && mode == 0) {
            /* stuck: both flanges held to the support; lambda_a = tau_a, lambda_b = the torque on b */
            row2(&out[0], e, PTI_ROW_GEAR_STUCK_A, a, s);
            row2(&out[1], e, PTI_ROW_GEAR_STUCK_B, b, s);
            out[1].fcol[0] = 1.0, out[1].fcol[1] = -1.0;
            return 2;
        }
        double k1 = 1.0, k0 = 0.0;
        if (d->kind == PT_MECH_LOSSY_GEAR) pti_mech_lossy_branch(d, mode, branch, &k1, &k0);
        pti_mech_row *r = &out[0];
        memset(r, 0, sizeof *r);
        r->el = e, r->role = PTI_ROW_GEAR, r->src = -1, r->nn = 3;
        /* v_a - v_s = i (v_b - v_s); lambda = tau_a, the torque entering at a: the gear acts on
         * a with -tau_a, on b with i (k1 tau_a - k0), and the support takes the rest */
        r->node[0] = a, r->coef[0] = 1.0, r->fcol[0] = -1.0;
        r->node[1] = b, r->coef[1] = -i, r->fcol[1] = i * k1, r->fconst[1] = -i * k0;
        r->node[2] = s, r->coef[2] = i - 1.0, r->fcol[2] = 1.0 - i * k1, r->fconst[2] = i * k0;
        return 1;
    }
    case PT_MECH_PLANETARY: {
        pti_mech_row *r = &out[0];
        double rr = d->ratio;
        memset(r, 0, sizeof *r);
        r->el = e, r->role = PTI_ROW_PLANETARY, r->src = -1, r->nn = 3;
        /* (1 + r) w_c - w_s - r w_r = 0; lambda = the cut torque at the sun */
        r->node[0] = nd[PT_MECH_SUN], r->coef[0] = -1.0, r->fcol[0] = -1.0;
        r->node[1] = nd[PT_MECH_RING], r->coef[1] = -rr, r->fcol[1] = -rr;
        r->node[2] = nd[PT_MECH_CARRIER], r->coef[2] = 1.0 + rr, r->fcol[2] = 1.0 + rr;
        return 1;
    }
    case PT_MECH_ROLLING_WHEEL: {
        pti_mech_row *r = &out[0];
        memset(r, 0, sizeof *r);
        r->el = e, r->role = PTI_ROW_WHEEL, r->src = -1, r->nn = 2;
        /* v_t = radius w_r; lambda = the force on the translational flange's body */
        r->node[0] = nd[PT_MECH_FLANGE_TRANS], r->coef[0] = 1.0, r->fcol[0] = 1.0;
        r->node[1] = nd[PT_MECH_FLANGE_ROT], r->coef[1] = -d->radius_m, r->fcol[1] = -d->radius_m;
        return 1;
    }
    case PT_MECH_SPEED_SOURCE:
        row2(&out[0], e, PTI_ROW_SPEED, pos, neg);
        out[0].src = e;
        out[0].fcol[0] = 1.0, out[0].fcol[1] = -1.0; /* lambda: the torque on the driven flange */
        return 1;
    case PT_MECH_MASS:
        if (mode == 0) return 0;
        memset(&out[0], 0, sizeof out[0]);
        out[0].el = e, out[0].role = PTI_ROW_STOP, out[0].src = -1, out[0].nn = 1;
        out[0].node[0] = pos, out[0].coef[0] = 1.0, out[0].fcol[0] = 1.0; /* lambda: force on the mass */
        out[0].pos = mode > 0 ? d->s_max_m : d->s_min_m;
        return 1;
    default:
        break;
    }
    if ((c == PTI_CLASS_FRICTION || c == PTI_CLASS_ONE_WAY) && mode == 0) {
        row2(&out[0], e, PTI_ROW_STUCK, pos, neg); /* lambda = tau: -tau on pos, +tau on neg */
        return 1;
    }
    return 0;
}

static const char *flange_name(pt_mech_kind k, int f)
{
    if (k == PT_MECH_PLANETARY) return f == PT_MECH_SUN ? "sun" : f == PT_MECH_CARRIER ? "carrier" : "ring";
    if (k == PT_MECH_ROLLING_WHEEL) return f == PT_MECH_FLANGE_ROT ? "flange_r" : "flange_t";
    if (f == PT_MECH_SUPPORT) return "support";
    if (!pti_mech_flange_valid(k, PT_MECH_FLANGE_B)) return "flange";
    return f == PT_MECH_FLANGE_A ? "flange_a" : "flange_b";
}

static pt_status fail_el(pt_diag *diag, pt_status st, const pti_mech_el *el, const char *sub, const char *reason)
{
    pt_diag_fail(diag, st, sub ? sub : "", reason, NULL);
    pt_diag_prefix_field(diag, el->name);
    return st;
}

/* which flanges must be connected (bit mask) */
static unsigned required_flanges(pt_mech_kind k)
{
    switch (k) {
    case PT_MECH_INERTIA:
    case PT_MECH_MASS:
    case PT_MECH_BRAKE:            /* either of its two (checked apart) */
    case PT_MECH_BEARING_FRICTION:
        return 0u;
    case PT_MECH_TORQUE_SOURCE:
    case PT_MECH_SPEED_SOURCE:
    case PT_MECH_QUADRATIC_LOAD:
    case PT_MECH_FIXED:
        return 1u;
    case PT_MECH_PLANETARY:
        return 7u;
    default:
        return 3u; /* flange_a and flange_b (rolling wheel: flange_r and flange_t) */
    }
}

void pt_mech_model_destroy(pt_mech_model *m)
{
    if (!m) return;
    if (m->sig)
        for (int i = 0; i < m->n_sig; i++) {
            pt_free(m->sig[i].t);
            pt_free(m->sig[i].y);
        }
    pt_free(m->sig);
    pt_free(m->el);
    pt_free(m->node);
    pt_free(m->mass);
    pt_free(m->node_fixed);
    pt_free(m->node_fixed_pos);
    pt_free(m->node_owner);
    pt_free(m->x0);
    pt_free(m->v0);
    pt_free(m);
}

int pti_mech_fixed_rows(const pt_mech_model *m, pti_mech_row *rows)
{
    int nr = 0;
    for (int k = 0; k < m->n_nodes; k++) {
        if (!m->node_fixed[k]) continue;
        pti_mech_row *r = &rows[nr++];
        memset(r, 0, sizeof *r);
        r->el = m->node_owner[k] / PT_MECH_MAX_FLANGES, r->role = PTI_ROW_FIXED, r->src = -1, r->nn = 1;
        r->node[0] = k, r->coef[0] = 1.0, r->fcol[0] = 1.0, r->pos = m->node_fixed_pos[k];
    }
    return nr;
}

/* all rows of the permanent constraints (held nodes first); returns the count */
static int permanent_rows(const pt_mech_model *m, pti_mech_row *rows, int with_speed)
{
    int nr = pti_mech_fixed_rows(m, rows);
    for (int e = 0; e < m->n_el; e++) {
        pt_mech_kind k = m->el[e].def.kind;
        if (k == PT_MECH_SPEED_SOURCE && !with_speed) continue;
        if (k == PT_MECH_IDEAL_GEAR || k == PT_MECH_LOSSY_GEAR || k == PT_MECH_PLANETARY ||
            k == PT_MECH_ROLLING_WHEEL || k == PT_MECH_SPEED_SOURCE)
            nr += pti_mech_element_rows(m, e, 1, 0, &rows[nr]);
    }
    return nr;
}

/* dense column-major m x n matrix of rows */
static void rows_matrix(const pti_mech_row *rows, int nr, int n, double *a)
{
    memset(a, 0, (size_t)nr * (size_t)n * sizeof *a);
    for (int r = 0; r < nr; r++)
        for (int k = 0; k < rows[r].nn; k++) a[r + (size_t)rows[r].node[k] * nr] += rows[r].coef[k];
}

typedef struct solve_ws {
    double *a, *s, *scratch, *work, *nul, *pinv, *d, *x;
    int lwork;
} solve_ws;

static void ws_free(solve_ws *w)
{
    pt_free(w->a);
    pt_free(w->s);
    pt_free(w->scratch);
    pt_free(w->work);
    pt_free(w->nul);
    pt_free(w->pinv);
    pt_free(w->d);
    pt_free(w->x);
}

static int ws_alloc(solve_ws *w, int n, int m)
{
    memset(w, 0, sizeof *w);
    int mm = m > 0 ? m : 1, nn = n > 0 ? n : 1;
    w->lwork = pti_mech_svd_lwork(nn, mm);
    w->a = pt_malloc((size_t)mm * nn * sizeof *w->a);
    w->s = pt_malloc((size_t)(mm + nn) * sizeof *w->s);
    w->scratch = pt_malloc(((size_t)mm * nn + (size_t)mm * mm + (size_t)nn * nn) * sizeof *w->scratch);
    w->work = pt_malloc((size_t)w->lwork * sizeof *w->work);
    w->nul = pt_malloc((size_t)nn * nn * sizeof *w->nul);
    w->pinv = pt_malloc((size_t)nn * mm * sizeof *w->pinv);
    w->d = pt_malloc((size_t)mm * sizeof *w->d);
    w->x = pt_malloc((size_t)nn * sizeof *w->x);
    if (!w->a || !w->s || !w->scratch || !w->work || !w->nul || !w->pinv || !w->d || !w->x) {
        ws_free(w);
        return 0;
    }
    return 1;
}

/* Least-norm x with C x = d (rows of C: constraint rows then given values); returns 0, or 1
 * when C x = d has no solution (the residual exceeds 1e-9 of the data), -1 on failure. */
static int least_norm(solve_ws *w, int n, int m, double *x)
{
    int rank = pti_mech_constraint_space(n, m, w->a, w->s, w->scratch, w->work, w->lwork, w->nul, w->pinv);
    if (rank < 0) return -1;
    double scale = 1.0;
    for (int j = 0; j < m; j++) scale = fmax(scale, fabs(w->d[j]));
    for (int i = 0; i < n; i++) {
        double acc = 0.0;
        for (int j = 0; j < m; j++) acc += w->pinv[i + (size_t)j * n] * w->d[j];
        x[i] = acc;
    }
    for (int j = 0; j < m; j++) {
        double acc = 0.0;
        for (int i = 0; i < n; i++) acc += w->a[j + (size_t)i * m] * x[i];
        if (fabs(acc - w->d[j]) > 1e-9 * scale) return 1;
    }
    return 0;
}

/* The checks of the permanent constraints: independent, and no body locked by ratios alone. */
static pt_status check_constraints(const pt_mech_model *m, pti_mech_row *rows, solve_ws *w, pt_diag *diag)
{
    int n = m->n_nodes;
    int nr = permanent_rows(m, rows, 1);
    /* add rows one at a time: the first that does not raise the rank closes a loop */
    for (int k = 1; k <= nr; k++) {
        rows_matrix(rows, k, n, w->a);
        int rank = pti_mech_constraint_space(n, k, w->a, w->s, w->scratch, w->work, w->lwork, w->nul, w->pinv);
        if (rank < 0) return pt_diag_fail(diag, PT_ERR_SOLVER, "mechanics", "the constraint analysis failed", NULL);
        if (rank < k)
            return fail_el(diag, PT_ERR_INFEASIBLE, &m->el[rows[k - 1].el], NULL,
                           rows[k - 1].role == PTI_ROW_FIXED
                               ? "holds a node that other constraints already fix (an over-constrained loop)"
                               : "closes an over-constrained loop of kinematic constraints (remove one, or "
                                 "join the parts with a compliance)");
    }
    /* A body that no motion of the permanent constraints can move is an error when a loop of
     * ratio elements holds it (gears in a ring whose ratios do not multiply to one); a body
     * held through a tree of gears to a fixed node is the user's choice. */
    rows_matrix(rows, nr, n, w->a);
    int rank = pti_mech_constraint_space(n, nr, w->a, w->s, w->scratch, w->work, w->lwork, w->nul, w->pinv);
    int d = n - rank;
    int *comp = (int *)w->x; /* n doubles hold n ints */
    int *loop = NULL, n_loop = 0;
    for (int k = 0; k < n; k++) comp[k] = k;
    for (int r = 0; r < nr; r++) {
        if (rows[r].role == PTI_ROW_FIXED || rows[r].role == PTI_ROW_SPEED) continue;
        int roots[3], nroot = 0, nfree = 0, first = -1;
        for (int q = 0; q < rows[r].nn; q++) {
            int k = rows[r].node[q];
            if (m->node_fixed[k]) continue;
            if (first < 0) first = k;
            nfree++;
            int rt = pti_mech_uf_find(comp, k), seen = 0;
            for (int j = 0; j < nroot; j++) seen |= roots[j] == rt;
            if (!seen) roots[nroot++] = rt;
        }
        if (nfree > 0 && nroot < nfree && !loop) loop = &rows[r].el, n_loop = first;
        for (int j = 1; j < nroot; j++) uf_union(comp, roots[0], roots[j]);
    }
    for (int k = 0; k < n && loop; k++) {
        if (!(m->mass[k] > 0.0) || m->node_fixed[k]) continue;
        double acc = 0.0;
        for (int j = 0; j < d; j++) acc += w->nul[k + (size_t)j * n] * w->nul[k + (size_t)j * n];
        if (acc < 1e-16 && pti_mech_uf_find(comp, k) == pti_mech_uf_find(comp, n_loop))
            return fail_el(diag, PT_ERR_INFEASIBLE, &m->el[*loop], NULL,
                           "a loop of gears whose ratios do not multiply to one locks the network");
    }
    return PT_OK;
}

static pt_status initial_state(pt_mech_model *m, const pt_mech_net *net, pti_mech_row *rows, pt_diag *diag)
{
    int n = m->n_nodes;
    int nr_max = m->n_rows_max + net->n_init + 1;
    solve_ws w;
    if (!ws_alloc(&w, n, nr_max)) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    pt_status st = check_constraints(m, rows, &w, diag);
    double *sig_v = pt_malloc((size_t)(m->n_sig + 1) * sizeof *sig_v);
    if (st == PT_OK && !sig_v) st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    if (st == PT_OK) pti_signals_eval(m->sig, m->n_sig, 0.0, 0, sig_v, NULL);
    for (int level = 0; level < 2 && st == PT_OK; level++) {
        /* level 0: positions (speed sources free), level 1: speeds */
        int nr = permanent_rows(m, rows, level == 1);
        int m_rows = nr;
        for (int i = 0; i < net->n_init; i++) {
            pt_mech_quantity q = net->init[i].quantity;
            int is_pos = q == PT_MECH_Q_PHI || q == PT_MECH_Q_PHI_REL;
            if (is_pos != (level == 0)) continue;
            int pos, neg;
            pti_mech_rel_nodes(m, net->init[i].element, &pos, &neg);
            pti_mech_row *r = &rows[m_rows++];
            memset(r, 0, sizeof *r);
            r->el = net->init[i].element, r->src = -1, r->role = -1;
            if (q == PT_MECH_Q_PHI || q == PT_MECH_Q_W) {
                r->nn = 1, r->node[0] = pos, r->coef[0] = 1.0;
            } else {
                r->nn = 2, r->node[0] = pos, r->coef[0] = 1.0, r->node[1] = neg, r->coef[1] = -1.0;
            }
            r->pos = net->init[i].value;
        }
        rows_matrix(rows, m_rows, n, w.a);
        for (int r = 0; r < m_rows; r++) {
            double dv = 0.0;
            if (rows[r].role == -1) dv = rows[r].pos;
            else if (level == 0) dv = rows[r].role == PTI_ROW_FIXED ? rows[r].pos : 0.0;
            else if (rows[r].role == PTI_ROW_SPEED) dv = sig_v[m->el[rows[r].src].def.signal];
            w.d[r] = dv;
        }
        double *x = level == 0 ? m->x0 : m->v0;
        int rc = least_norm(&w, n, m_rows, x);
        if (rc < 0) {
            st = pt_diag_fail(diag, PT_ERR_SOLVER, "initial", "the initial state could not be solved", NULL);
        } else if (rc > 0) {
            /* name the first given value (or constraint) that the others contradict */
            int bad = m_rows - 1;
            for (int r = nr; r < m_rows; r++) {
                double acc = 0.0;
                for (int k = 0; k < rows[r].nn; k++) acc += rows[r].coef[k] * x[rows[r].node[k]];
                if (fabs(acc - w.d[r]) > 1e-9 * fmax(1.0, fabs(w.d[r]))) {
                    bad = r;
                    break;
                }
            }
            st = fail_el(diag, PT_ERR_INFEASIBLE, &m->el[rows[bad].el], level == 0 ? "initial position" : "initial speed",
                         "the initial values contradict each other or the kinematic constraints");
        }
    }
    pt_free(sig_v);
    ws_free(&w);
    return st;
}

pt_status pt_mech_model_create(const pt_mech_net *net, pt_mech_model **out, pt_diag *diag)
{
    if (!net || !out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "mechanics", "must not be NULL", NULL);
    *out = NULL;
    if (net->n_el < 1) return pt_diag_fail(diag, PT_ERR_MISSING, "elements", "the network has no element", NULL);
    pt_mech_model *m = pt_calloc(1, sizeof *m);
    if (!m) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    int ne = net->n_el, ns = ne * PT_MECH_MAX_FLANGES;
    pt_status st = PT_OK;
    int *parent = pt_malloc((size_t)ns * sizeof *parent);
    int *nconn = pt_calloc((size_t)ns, sizeof *nconn);
    int *gid = pt_malloc((size_t)ns * sizeof *gid);
    pti_mech_row *rows = NULL;
    m->el = pt_malloc((size_t)ne * sizeof *m->el);
    m->sig = pt_calloc((size_t)(net->n_sig > 0 ? net->n_sig : 1), sizeof *m->sig);
    m->node = pt_malloc((size_t)ns * sizeof *m->node);
    if (!parent || !nconn || !gid || !m->el || !m->sig || !m->node) goto nomem;
    /* copies */
    m->n_el = ne;
    memcpy(m->el, net->el, (size_t)ne * sizeof *m->el);
    for (int e = 0; e < ne; e++) m->el[e].def.name = m->el[e].name;
    for (int i = 0; i < net->n_sig; i++) {
        m->sig[i] = net->sig[i];
        m->sig[i].t = m->sig[i].y = NULL;
        m->n_sig = i + 1;
        if (net->sig[i].def.kind == PT_SIGNAL_TABLE) {
            size_t np = (size_t)net->sig[i].def.n_points;
            m->sig[i].t = pt_malloc(np * sizeof(double));
            m->sig[i].y = pt_malloc(np * sizeof(double));
            if (!m->sig[i].t || !m->sig[i].y) goto nomem;
            memcpy(m->sig[i].t, net->sig[i].t, np * sizeof(double));
            memcpy(m->sig[i].y, net->sig[i].y, np * sizeof(double));
        }
        m->sig[i].def.table_t_s = m->sig[i].t;
        m->sig[i].def.table_y = m->sig[i].y;
        m->sig[i].def.name = m->sig[i].name;
    }
    /* nodes */
    for (int i = 0; i < ns; i++) parent[i] = i;
    for (int e = 0; e < ne; e++) {
        pt_mech_kind k = m->el[e].def.kind;
        if (k == PT_MECH_INERTIA || k == PT_MECH_MASS || k == PT_MECH_BRAKE || k == PT_MECH_BEARING_FRICTION)
            uf_union(parent, SLOT(e, PT_MECH_FLANGE_A), SLOT(e, PT_MECH_FLANGE_B));
    }
    for (int c = 0; c < net->n_conn; c++) {
        const pti_mech_conn *cn = &net->conn[c];
        uf_union(parent, SLOT(cn->a, cn->fa), SLOT(cn->b, cn->fb));
        nconn[SLOT(cn->a, cn->fa)]++;
        nconn[SLOT(cn->b, cn->fb)]++;
    }
    /* required flanges */
    for (int e = 0; e < ne && st == PT_OK; e++) {
        pt_mech_kind k = m->el[e].def.kind;
        unsigned req = required_flanges(k);
        for (int f = 0; f < PT_MECH_MAX_FLANGES; f++)
            if ((req >> f & 1u) && nconn[SLOT(e, f)] == 0) {
                st = fail_el(diag, PT_ERR_MISSING, &m->el[e], flange_name(k, f),
                             "disconnected flange: connect it to another element");
                break;
            }
        if (st == PT_OK && (k == PT_MECH_BRAKE || k == PT_MECH_BEARING_FRICTION) &&
            nconn[SLOT(e, PT_MECH_FLANGE_A)] + nconn[SLOT(e, PT_MECH_FLANGE_B)] == 0)
            st = fail_el(diag, PT_ERR_MISSING, &m->el[e], "flange_a",
                         "disconnected flange: connect the shaft to another element");
    }
    if (st != PT_OK) goto fail;
    /* group ids over the flanges that exist */
    int nn = 0;
    for (int i = 0; i < ns; i++) gid[i] = -1;
    for (int e = 0; e < ne; e++)
        for (int f = 0; f < PT_MECH_MAX_FLANGES; f++) {
            m->node[SLOT(e, f)] = -1;
            if (!pti_mech_flange_valid(m->el[e].def.kind, f)) continue;
            int r = pti_mech_uf_find(parent, SLOT(e, f));
            if (gid[r] < 0) gid[r] = nn++;
            m->node[SLOT(e, f)] = gid[r];
        }
    m->n_nodes = nn;
    m->mass = pt_calloc((size_t)nn, sizeof *m->mass);
    m->node_fixed = pt_calloc((size_t)nn, sizeof *m->node_fixed);
    m->node_fixed_pos = pt_calloc((size_t)nn, sizeof *m->node_fixed_pos);
    m->node_owner = pt_malloc((size_t)nn * sizeof *m->node_owner);
    m->x0 = pt_calloc((size_t)nn, sizeof *m->x0);
    m->v0 = pt_calloc((size_t)nn, sizeof *m->v0);
    if (!m->mass || !m->node_fixed || !m->node_fixed_pos || !m->node_owner || !m->x0 || !m->v0) goto nomem;
    for (int i = ns - 1; i >= 0; i--)
        if (m->node[i] >= 0) m->node_owner[m->node[i]] = i;
    /* masses, held nodes, and the rows an instant can have */
    int lockable = 0;
    for (int e = 0; e < ne; e++) {
        const pt_mech_element_def *d = &m->el[e].def;
        int a = m->node[SLOT(e, PT_MECH_FLANGE_A)];
        if (d->kind == PT_MECH_INERTIA) m->mass[a] += d->inertia_kgm2;
        if (d->kind == PT_MECH_MASS) m->mass[a] += d->mass_kg;
        if (d->kind == PT_MECH_SPEED_SOURCE) m->n_speed_src++;
        pti_mech_class c = pti_mech_class_of(d->kind);
        if (c == PTI_CLASS_FRICTION || c == PTI_CLASS_ONE_WAY || d->kind == PT_MECH_MASS) lockable += 1;
        if (c == PTI_CLASS_LOSSY) lockable += 2;
        if (c == PTI_CLASS_CONSTRAINT) lockable += 1;
        int sup = pti_mech_flange_valid(d->kind, PT_MECH_SUPPORT) && d->kind != PT_MECH_PLANETARY
                      ? m->node[SLOT(e, PT_MECH_SUPPORT)]
                      : -1;
        if (sup >= 0 && nconn[SLOT(e, PT_MECH_SUPPORT)] == 0) {
            m->node_fixed[sup] = 1;
            m->node_owner[sup] = SLOT(e, PT_MECH_SUPPORT);
        }
        if (d->kind == PT_MECH_FIXED) {
            if (m->node_fixed[a] && m->node_fixed_pos[a] != d->fixed_position) {
                st = fail_el(diag, PT_ERR_INFEASIBLE, &m->el[e], pti_mech_key(d, "phi_rad", "s_m"),
                             "two fixed elements hold one node at different positions");
                goto fail;
            }
            m->node_fixed[a] = 1;
            m->node_fixed_pos[a] = d->fixed_position;
            m->node_owner[a] = SLOT(e, PT_MECH_FLANGE_A);
        }
    }
    for (int k = 0; k < nn; k++) lockable += m->node_fixed[k];
    m->n_rows_max = lockable;
    /* a node without inertia needs something that fixes its motion */
    for (int k = 0; k < nn && st == PT_OK; k++) {
        if (m->mass[k] > 0.0 || m->node_fixed[k]) continue;
        int fixer = 0, first = -1;
        for (int e = 0; e < ne && !fixer; e++)
            for (int f = 0; f < PT_MECH_MAX_FLANGES; f++) {
                if (m->node[SLOT(e, f)] != k) continue;
                if (first < 0) first = e;
                pti_mech_class c = pti_mech_class_of(m->el[e].def.kind);
                if (c == PTI_CLASS_CONSTRAINT || c == PTI_CLASS_LOSSY || c == PTI_CLASS_FRICTION ||
                    c == PTI_CLASS_ONE_WAY)
                    fixer = 1;
            }
        if (!fixer && first >= 0) {
            int slot = m->node_owner[k];
            st = fail_el(diag, PT_ERR_INFEASIBLE, &m->el[slot / PT_MECH_MAX_FLANGES],
                         flange_name(m->el[slot / PT_MECH_MAX_FLANGES].def.kind, slot % PT_MECH_MAX_FLANGES),
                         "a node without inertia between compliances (or a free end): give it an inertia");
        }
    }
    if (st != PT_OK) goto fail;
    rows = pt_malloc((size_t)(m->n_rows_max + net->n_init + 1) * sizeof *rows);
    if (!rows) goto nomem;
    st = initial_state(m, net, rows, diag);
    if (st != PT_OK) goto fail;
    pt_free(parent);
    pt_free(nconn);
    pt_free(gid);
    pt_free(rows);
    *out = m;
    return PT_OK;
nomem:
    st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
fail:
    pt_free(parent);
    pt_free(nconn);
    pt_free(gid);
    pt_free(rows);
    pt_mech_model_destroy(m);
    return st;
}

int pt_mech_model_element_count(const pt_mech_model *m) { return m ? m->n_el : 0; }

const char *pt_mech_model_element_name(const pt_mech_model *m, int e)
{
    return m && e >= 0 && e < m->n_el ? m->el[e].name : "";
}

pt_mech_kind pt_mech_model_element_kind(const pt_mech_model *m, int e)
{
    return m && e >= 0 && e < m->n_el ? m->el[e].def.kind : PT_MECH_KIND_COUNT_;
}

pt_status pt_mech_model_output(const pt_mech_model *m, const char *name, pt_mech_output *out, pt_diag *diag)
{
    if (!m) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "model", "must not be NULL", NULL);
    return pti_mech_output_lookup(m->el, m->n_el, name, out, diag);
}

void pt_mech_output_name(const pt_mech_model *m, pt_mech_output o, char *buf, int n)
{
    if (!buf || n < 1) return;
    buf[0] = '\0';
    if (!m || o.element < 0 || o.element >= m->n_el) return;
    const char *en = m->el[o.element].name, *qn = pti_mech_quantity_name(o.quantity, m->el[o.element].def.domain);
    size_t le = strlen(en), lq = strlen(qn), cap = (size_t)n - 1, k = 0;
    for (size_t i = 0; i < le && k < cap; i++) buf[k++] = en[i];
    if (k < cap) buf[k++] = '.';
    for (size_t i = 0; i < lq && k < cap; i++) buf[k++] = qn[i];
    buf[k] = '\0';
}
