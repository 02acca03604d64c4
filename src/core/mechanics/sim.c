/* sim.c - simulating a mechanics model: a variable-structure system of rigid bodies, with
 * friction elements that stick and slip, one-way clutches, lossy gears, backlash and end stops.
 *
 * Formulation. Node coordinates x (n), speeds v. In one discrete mode (every friction element
 * stuck, sliding or free, every lossy gear rolling one way or stuck, every stop touched or
 * not) the kinematic constraints are the rows A v = r(t) of the permanent elements plus one
 * row per stuck element (pti_mech_element_rows). The motion is written in reduced coordinates
 * v = N qd + A+ r(t), x = x_e + N q + A+ (theta - theta_e), with N an orthonormal basis of the
 * null space of A and theta the integrated speeds of the speed sources, so every constraint
 * holds exactly (no drift). With the generalised forces f(x, v, t) of the compliant and
 * sliding elements, Newton's law M a = f + B lambda + f0 and a = N qdd + A+ r'(t) give the
 * square system
 *     [M N  -B] [qdd; lambda] = f + f0 - M A+ r'(t)
 * which is factorised once per mode (LU) and solved at each right-hand side. B is A's
 * transpose except for a lossy gear, whose output torque carries its efficiency. A singular
 * system means a motion without inertia (a massless node between compliances in this mode).
 *
 * Events. Each element has up to three event functions (the relative speed reaching zero, the
 * stuck torque leaving its band, the normal force crossing zero, a lossy gear's torque
 * changing branch, a gap closing) located by CVODE's (or DP5's) root finding; the breaks of
 * the input signals are stop times. At an event the left limit is written, the natural
 * transitions are taken (sliding at zero speed sticks, a free clutch with normal force
 * engages, one without disengages), then the mode is made consistent: the stuck element whose
 * needed torque lies furthest outside its band breaks away in that torque's direction (flag
 * startForward / startBackward), the system is solved again, and so on until every element is
 * consistent. Speeds are projected onto the new constraints in the kinetic-energy metric
 * (an inelastic impact at an end stop; a no-op for a clutch locking at equal speeds), the
 * integrator restarts, and the right limit is written.
 *
 * The element laws follow the Modelica Standard Library (Otter, Elmqvist, Mattsson 1999 for
 * the friction elements); docs/mechanics.md writes them out. All memory is allocated before
 * the time loop.
 */
#include "mech_internal.h"
#include "../components/components_inline.h"
#include "pt/pt_alloc.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define SLOT(e, f) ((e) * PT_MECH_MAX_FLANGES + (f))
#define NEV 3 /* event functions per element */

enum { M_BACKWARD = -1, M_STUCK = 0, M_FORWARD = 1, M_FREE = 2 };

typedef struct sim {
    const pt_mech_model *m;
    int n, ne, ny;
    /* discrete state */
    int *mode, *branch, *startf, *startb, *old_mode;
    /* the current mode's system */
    pti_mech_row *rows;
    int nr, d, rows_max;
    double *a, *nul, *pinv, *k, *hm;
    int *ipiv, *ipiv_h;
    double *svd_s, *svd_scratch, *svd_work;
    int svd_lwork;
    /* segment reference */
    double *xe, *thetae;
    int *src_index; /* [ne]: index of a speed source's angle state, -1 */
    int n_src;
    /* evaluation scratch */
    double *x, *v, *acc, *lam, *f, *g, *sigv, *sigd, *rv, *ra, *rp, *tau, *lam_b, *z;
    /* groups, tree, rows between groups */
    int *uf, *gid, *grp, *queue, *seen, *tree_row, *grow, *pos_of, *neg_of;
    int ng, mg, n_tree, identity, last_locked;
    int *par_row, *par_node, *depth, *red_row, *red_partner, n_red;
    int *red_flag; /* [ne]: 1 while the element is a redundant (torque-sharing) lock */
    int *forced;   /* [ne]: its sharing partner broke away in this settle: a tie breaks too */
    double *red_sign;
    double *gmass, *xg, *vg, *ag, *ap, *res;
    double *y;
    long n_solve_fail;
    pt_diag *diag;
} sim;

/* ---- element laws ---------------------------------------------------------------------------- */

/* table interpolation with linear extrapolation at both ends */
static double table_law(const pt_mech_element_def *d, double s)
{
    int n = d->n_table;
    if (n == 1) return d->table_value[0];
    int i = 0;
    while (i < n - 2 && s > d->table_speed[i + 1]) i++;
    double x0 = d->table_speed[i], x1 = d->table_speed[i + 1];
    return d->table_value[i] + (d->table_value[i + 1] - d->table_value[i]) * (s - x0) / (x1 - x0);
}

/* the table held at its end values beyond its speeds (a torque source's speed factor) */
static double held_table(const pt_mech_element_def *d, double s)
{
    int n = d->n_table;
    if (s <= d->table_speed[0]) return d->table_value[0];
    if (s >= d->table_speed[n - 1]) return d->table_value[n - 1];
    return table_law(d, s);
}

/* the friction law at relative speed magnitude s >= 0 without the normal force: mu (clutch,
 * brake, one-way) or the torque (bearing: table or Stribeck) */
static double friction_law(const pt_mech_element_def *d, double s)
{
    if (d->kind == PT_MECH_BEARING_FRICTION && d->stribeck)
        return d->f_coulomb + d->f_stribeck * exp(-d->fexp * s) + d->f_prop * s;
    return table_law(d, s);
}

static double normal_force(const sim *S, const pt_mech_element_def *d)
{
    double u = d->signal >= 0 ? S->sigv[d->signal] : 1.0;
    return d->fn_max_n * u;
}

/* A clutch or brake is engaged with a positive normal force, or with a zero one that is rising
 * (a ramp that starts at this instant: the input just after the event decides) */
static int engaged(const sim *S, const pt_mech_element_def *d)
{
    double fn = normal_force(S, d);
    if (fn > 0.0) return 1;
    if (fn < 0.0 || d->signal < 0) return 0;
    return d->fn_max_n * S->sigd[d->signal] > 0.0;
}

/* sliding torque magnitude at speed magnitude s */
static double sliding_torque(const sim *S, const pt_mech_element_def *d, double s)
{
    if (d->kind == PT_MECH_BEARING_FRICTION) return friction_law(d, s);
    double fn = normal_force(S, d);
    return fn > 0.0 ? d->cgeo * fn * friction_law(d, s) : 0.0;
}

/* the largest torque a stuck element holds */
static double stuck_limit(const sim *S, const pt_mech_element_def *d)
{
    if (d->kind == PT_MECH_BEARING_FRICTION) return d->peak * friction_law(d, 0.0);
    double fn = normal_force(S, d);
    if (d->kind == PT_MECH_ONE_WAY_CLUTCH) {
        if (fn > 0.0) return fmax(d->peak, 1.0001) * d->cgeo * fn * friction_law(d, 0.0);
        return 1e-4 * friction_law(d, 0.0) * d->cgeo * d->fn_max_n;
    }
    return fn > 0.0 ? d->peak * d->cgeo * fn * friction_law(d, 0.0) : 0.0;
}

static double backlash_torque(const pt_mech_element_def *d, double phi, double w)
{
    double hb = d->backlash / 2.0;
    if (phi > hb) {
        double tc = d->stiffness * (phi - hb), td = d->damping * w;
        return tc + td <= 0.0 ? 0.0 : tc + fmin(tc, td);
    }
    if (phi < -hb) {
        double tc = d->stiffness * (phi + hb), td = d->damping * w;
        return tc + td >= 0.0 ? 0.0 : tc + fmax(tc, td);
    }
    return 0.0;
}

static int backlash_region(const pt_mech_element_def *d, double phi, double w, double eps)
{
    double hb = d->backlash / 2.0;
    if (fabs(phi - hb) <= eps) return w > 0.0 ? 1 : 0;
    if (fabs(phi + hb) <= eps) return w < 0.0 ? -1 : 0;
    return phi > hb ? 1 : phi < -hb ? -1 : 0;
}

static void lossy_laws(const pt_mech_element_def *d, double tau_a, double *lf, double *lb);

/* ---- the mode system ---------------------------------------------------------------------- */

/* A row is simple when it ties one node to another (or to ground) with unit coefficients and
 * no prescribed speed: a stuck friction element, a stuck lossy gear, a held node, a stop. The
 * nodes joined by simple rows form a group that moves as one (the held ones form the ground
 * group); the simple rows of a group are a tree (a loop is an over-constrained network), so
 * their torques follow from the node residuals leaf to root. The other rows (gears, planetary
 * sets, wheels, speed sources, rolling lossy gears) act between groups: their null space N_g
 * and pseudo-inverse come from an SVD at group level, which is small (empty for a chain of
 * clutches and springs, where N_g is the identity and every solve is O(n)). */
static int simple_row(const pti_mech_row *r)
{
    return r->role == PTI_ROW_FIXED || r->role == PTI_ROW_STUCK || r->role == PTI_ROW_GEAR_STUCK_A ||
           r->role == PTI_ROW_GEAR_STUCK_B || r->role == PTI_ROW_STOP;
}

static int is_redundant(const sim *S, int r)
{
    for (int i = 0; i < S->n_red; i++)
        if (S->red_row[i] == r) return 1;
    return 0;
}

/* Builds the rows, groups, tree and the factorised group system of the current mode. Returns
 * 0, the element index + 1 whose row over-constrains the network, -2 for a motion without
 * inertia, -1 for a failure of the linear algebra. */
static int build_mode(sim *S)
{
    const pt_mech_model *m = S->m;
    int n = S->n, ground = n;
    int nr = pti_mech_fixed_rows(m, S->rows);
    /* the friction elements' rows last, so that one of them is the redundant row of a loop */
    for (int pass = 0; pass < 2; pass++)
        for (int e = 0; e < S->ne; e++) {
            pti_mech_class c = pti_mech_class_of(m->el[e].def.kind);
            if ((c == PTI_CLASS_FRICTION || c == PTI_CLASS_ONE_WAY) != (pass == 1)) continue;
            nr += pti_mech_element_rows(m, e, S->mode[e], S->branch[e], &S->rows[nr]);
        }
    S->nr = nr;
    S->n_red = 0;
    memset(S->red_flag, 0, (size_t)S->ne * sizeof *S->red_flag);
    /* groups: union-find over the nodes and the ground (index n) */
    int *uf = S->uf;
    for (int k = 0; k <= n; k++) uf[k] = k;
    for (int r = 0; r < nr; r++) {
        const pti_mech_row *row = &S->rows[r];
        if (!simple_row(row)) continue;
        int a = row->node[0], b = row->nn > 1 ? row->node[1] : ground;
        int ra = pti_mech_uf_find(uf, a), rb = pti_mech_uf_find(uf, b);
        if (ra == rb) {
            /* a stuck friction element in parallel with a lock already there: it shares the
             * torque (see solve); anything else closing a loop over-constrains the network */
            if (row->role == PTI_ROW_STUCK && pti_mech_class_of(m->el[row->el].def.kind) == PTI_CLASS_FRICTION &&
                S->n_red < S->ne) {
                S->red_row[S->n_red++] = r;
                S->red_flag[row->el] = 1;
                continue;
            }
            return row->el + 1;
        }
        /* the ground's root stays the ground */
        if (rb == ground || (ra != ground && rb < ra)) uf[ra] = rb;
        else uf[rb] = ra;
    }
    int ng = 0;
    for (int k = 0; k <= n; k++) S->gid[k] = -2;
    S->gid[ground] = -1;
    for (int k = 0; k < n; k++) {
        int rt = pti_mech_uf_find(uf, k);
        if (rt == ground) S->grp[k] = -1;
        else {
            if (S->gid[rt] == -2) S->gid[rt] = ng++;
            S->grp[k] = S->gid[rt];
        }
    }
    S->ng = ng;
    for (int g = 0; g < ng; g++) S->gmass[g] = 0.0;
    for (int k = 0; k < n; k++)
        if (S->grp[k] >= 0) S->gmass[S->grp[k]] += m->mass[k];
    /* the tree: breadth first from each root (the ground, or a group's first node) */
    int nt = 0, head = 0;
    int *queue = S->queue, *seen = S->seen;
    for (int k = 0; k <= n; k++) seen[k] = 0;
    /* adjacency by scanning the simple rows (a mode change is rare next to the steps) */
    for (int pass = 0; pass < 2; pass++) {
        for (int k = pass == 0 ? ground : 0; pass == 0 ? k == ground : k < n; k++) {
            if (seen[k]) continue;
            seen[k] = 1;
            queue[nt] = k, S->tree_row[nt] = -1, nt++;
            S->par_row[k] = -1, S->par_node[k] = -1, S->depth[k] = 0;
            while (head < nt) {
                int u = queue[head++];
                for (int r = 0; r < nr; r++) {
                    const pti_mech_row *row = &S->rows[r];
                    if (!simple_row(row) || is_redundant(S, r)) continue;
                    int a = row->node[0], b = row->nn > 1 ? row->node[1] : ground, w = -1;
                    if (a == u) w = b;
                    else if (b == u) w = a;
                    if (w < 0 || seen[w]) continue;
                    seen[w] = 1;
                    queue[nt] = w, S->tree_row[nt] = r, nt++;
                    S->par_row[w] = r, S->par_node[w] = u, S->depth[w] = S->depth[u] + 1;
                }
            }
        }
    }
    S->n_tree = nt;
    /* each redundant row shares the torque of the one element on its loop that is not a held
     * node (two clutches in parallel, a brake beside a stuck gear on one shaft) */
    for (int i = 0; i < S->n_red; i++) {
        const pti_mech_row *row = &S->rows[S->red_row[i]];
        int a = row->node[0], b = row->nn > 1 ? row->node[1] : ground, partner = -1, count = 0;
        while (a != b) {
            int *u = S->depth[a] >= S->depth[b] ? &a : &b;
            int pr = S->par_row[*u];
            if (pr < 0) break;
            if (S->rows[pr].role != PTI_ROW_FIXED) partner = pr, count++;
            *u = S->par_node[*u];
        }
        if (a != b || count != 1) return row->el + 1;
        /* the sign that maps the partner's torque onto this row: at a shared node */
        const pti_mech_row *pw = &S->rows[partner];
        double sg = 0.0;
        for (int q = 0; q < row->nn && sg == 0.0; q++)
            for (int j = 0; j < pw->nn; j++)
                if (pw->node[j] == row->node[q] && pw->fcol[j] != 0.0) sg = row->fcol[q] / pw->fcol[j];
        if (sg == 0.0) return row->el + 1;
        S->red_partner[i] = partner;
        S->red_sign[i] = sg;
    }
    /* the rows between groups */
    int mg = 0;
    for (int r = 0; r < nr; r++)
        if (!simple_row(&S->rows[r])) S->grow[mg++] = r;
    S->mg = mg;
    if (mg == 0) {
        S->identity = 1;
        S->d = ng;
        for (int g = 0; g < ng; g++)
            if (!(S->gmass[g] > 0.0)) return -2;
        return 0;
    }
    S->identity = 0;
    double *ag = S->a;
    memset(ag, 0, (size_t)mg * (size_t)(ng > 0 ? ng : 1) * sizeof *ag);
    for (int j = 0; j < mg; j++) {
        const pti_mech_row *row = &S->rows[S->grow[j]];
        for (int q = 0; q < row->nn; q++) {
            int g = S->grp[row->node[q]];
            if (g >= 0) ag[j + (size_t)g * mg] += row->coef[q];
        }
    }
    int rank = ng > 0 ? pti_mech_constraint_space(ng, mg, ag, S->svd_s, S->svd_scratch, S->svd_work, S->svd_lwork,
                                                  S->nul, S->pinv)
                      : 0;
    if (rank < 0) return -1;
    if (rank < mg) return S->last_locked >= 0 ? S->last_locked + 1 : S->rows[S->grow[mg - 1]].el + 1;
    int d = ng - mg;
    S->d = d;
    /* K = [M_g N_g | -B_g] (ng x ng) */
    memset(S->k, 0, (size_t)ng * (size_t)ng * sizeof *S->k);
    for (int j = 0; j < d; j++)
        for (int i = 0; i < ng; i++) S->k[i + (size_t)j * ng] = S->gmass[i] * S->nul[i + (size_t)j * ng];
    for (int j = 0; j < mg; j++) {
        const pti_mech_row *row = &S->rows[S->grow[j]];
        for (int q = 0; q < row->nn; q++) {
            int g = S->grp[row->node[q]];
            if (g >= 0) S->k[g + (size_t)(d + j) * ng] -= row->fcol[q];
        }
    }
    if (pti_mech_lu(ng, S->k, S->ipiv) != 0) return -2;
    /* H = N_g^T M_g N_g for the speed projection */
    for (int i = 0; i < d; i++)
        for (int j = 0; j < d; j++) {
            double acc = 0.0;
            for (int g = 0; g < ng; g++) acc += S->nul[g + (size_t)i * ng] * S->gmass[g] * S->nul[g + (size_t)j * ng];
            S->hm[i + (size_t)j * d] = acc;
        }
    return 0;
}

/* x, v from the reduced state y at t, with the signals already evaluated */
static void motion(sim *S, const double *y)
{
    int n = S->n, d = S->d, ng = S->ng, mg = S->mg;
    const double *q = y, *qd = y + n, *th = y + 2 * n;
    double *xg = S->xg, *vg = S->vg;
    if (S->identity) {
        for (int g = 0; g < ng; g++) xg[g] = q[g], vg[g] = qd[g];
    } else {
        for (int j = 0; j < mg; j++) {
            int e = S->rows[S->grow[j]].src;
            if (e >= 0) {
                int sg = S->m->el[e].def.signal, k = S->src_index[e];
                S->rv[j] = S->sigv[sg];
                S->ra[j] = S->sigd[sg];
                S->rp[j] = th[k] - S->thetae[k];
            } else {
                S->rv[j] = S->ra[j] = S->rp[j] = 0.0;
            }
        }
        for (int g = 0; g < ng; g++) {
            double xi = 0.0, vi = 0.0;
            for (int j = 0; j < d; j++) {
                double nij = S->nul[g + (size_t)j * ng];
                xi += nij * q[j];
                vi += nij * qd[j];
            }
            for (int j = 0; j < mg; j++) {
                double p = S->pinv[g + (size_t)j * ng];
                xi += p * S->rp[j];
                vi += p * S->rv[j];
            }
            xg[g] = xi, vg[g] = vi;
        }
    }
    for (int k = 0; k < n; k++) {
        int g = S->grp[k];
        S->x[k] = S->xe[k] + (g >= 0 ? xg[g] : 0.0);
        S->v[k] = g >= 0 ? vg[g] : 0.0;
    }
}

static double rel(const double *x, int pos, int neg) { return (pos >= 0 ? x[pos] : 0.0) - (neg >= 0 ? x[neg] : 0.0); }

/* forces, then accelerations and constraint torques; tau[e] each element's torque */
static int solve(sim *S)
{
    const pt_mech_model *m = S->m;
    int n = S->n, d = S->d, ng = S->ng, mg = S->mg;
    memset(S->f, 0, (size_t)n * sizeof *S->f);
    for (int e = 0; e < S->ne; e++) {
        const pt_mech_element_def *de = &m->el[e].def;
        int pos = S->pos_of[e], neg = S->neg_of[e];
        double t = 0.0;
        int apply = 1; /* +t on neg, -t on pos (two-flange convention) */
        switch (de->kind) {
        case PT_MECH_SPRING:
        case PT_MECH_DAMPER:
        case PT_MECH_SPRING_DAMPER:
            t = (de->kind != PT_MECH_DAMPER ? de->stiffness * rel(S->x, pos, neg) : 0.0) +
                (de->kind != PT_MECH_SPRING ? de->damping * rel(S->v, pos, neg) : 0.0);
            break;
        case PT_MECH_ELASTO_BACKLASH:
            t = backlash_torque(de, rel(S->x, pos, neg), rel(S->v, pos, neg));
            break;
        case PT_MECH_CLUTCH:
        case PT_MECH_BRAKE:
        case PT_MECH_BEARING_FRICTION:
            if (S->mode[e] == M_FORWARD || S->mode[e] == M_BACKWARD)
                t = S->mode[e] * sliding_torque(S, de, fabs(rel(S->v, pos, neg)));
            else apply = 0;
            break;
        case PT_MECH_ONE_WAY_CLUTCH:
            if (S->mode[e] == 1) t = sliding_torque(S, de, fabs(rel(S->v, pos, neg)));
            else apply = 0;
            break;
        case PT_MECH_TORQUE_SOURCE:
            /* acts +value on the flange (pos): input(t) x the speed factor (1 by default) */
            t = -S->sigv[de->signal] * held_table(de, rel(S->v, pos, neg));
            break;
        case PT_MECH_TORQUE_CONVERTER: {
            /* the component layer's law: the pump (flange_a, node neg) absorbs T_p, the turbine
             * (flange_b, node pos) receives T_t, the stator's T_t - T_p goes to the housing */
            double tp, tt;
            pti_converter_torques(de->table_speed, de->table_value, de->table_torque_ratio, de->n_table,
                                  neg >= 0 ? S->v[neg] : 0.0, pos >= 0 ? S->v[pos] : 0.0, &tp, &tt);
            if (neg >= 0) S->f[neg] -= tp;
            if (pos >= 0) S->f[pos] += tt;
            S->tau[e] = -tp;
            continue;
        }
        case PT_MECH_QUADRATIC_LOAD: {
            double u = rel(S->v, pos, neg) / de->w_nominal;
            t = -de->tau_nominal * (de->odd_law ? u * fabs(u) : u * u);
            break;
        }
        default:
            apply = 0;
            break;
        }
        if (apply) {
            if (pos >= 0) S->f[pos] -= t;
            if (neg >= 0) S->f[neg] += t;
            S->tau[e] = de->kind == PT_MECH_TORQUE_SOURCE || de->kind == PT_MECH_QUADRATIC_LOAD ? -t : t;
        } else {
            S->tau[e] = 0.0;
        }
    }
    /* the rows between groups: their constant forces, then the group equations */
    for (int j = 0; j < mg; j++) {
        const pti_mech_row *row = &S->rows[S->grow[j]];
        for (int q = 0; q < row->nn; q++) S->f[row->node[q]] += row->fconst[q];
    }
    double *z = S->z, *ag = S->ag;
    for (int g = 0; g < ng; g++) z[g] = 0.0;
    for (int k = 0; k < n; k++)
        if (S->grp[k] >= 0) z[S->grp[k]] += S->f[k];
    if (S->identity) {
        for (int g = 0; g < ng; g++) z[g] = ag[g] = z[g] / S->gmass[g]; /* qdd = the group accelerations */
    } else {
        for (int g = 0; g < ng; g++) {
            double ap = 0.0;
            for (int j = 0; j < mg; j++) ap += S->pinv[g + (size_t)j * ng] * S->ra[j];
            S->ap[g] = ap;
            z[g] -= S->gmass[g] * ap;
        }
        pti_mech_lu_solve(ng, S->k, S->ipiv, z);
        for (int g = 0; g < ng; g++) {
            double acc = S->ap[g];
            for (int j = 0; j < d; j++) acc += S->nul[g + (size_t)j * ng] * z[j];
            ag[g] = acc;
        }
        for (int j = 0; j < mg; j++) {
            const pti_mech_row *row = &S->rows[S->grow[j]];
            double l = z[d + j];
            S->lam[S->grow[j]] = l;
            S->tau[row->el] = l;
            for (int q = 0; q < row->nn; q++) S->f[row->node[q]] += row->fcol[q] * l;
        }
    }
    /* node accelerations; the residual M a - f of each node is carried by its tree rows */
    double *res = S->res;
    for (int k = 0; k < n; k++) {
        int g = S->grp[k];
        S->acc[k] = g >= 0 ? ag[g] : 0.0;
        res[k] = m->mass[k] * S->acc[k] - S->f[k];
    }
    res[n] = 0.0;
    for (int i = S->n_tree - 1; i >= 0; i--) {
        int r = S->tree_row[i];
        if (r < 0) continue;
        const pti_mech_row *row = &S->rows[r];
        int child = S->queue[i];
        int a = row->node[0], b = row->nn > 1 ? row->node[1] : n;
        double ca = row->fcol[0], cb = row->nn > 1 ? row->fcol[1] : 0.0;
        double l;
        if (child == a) {
            l = res[a] / ca;
            if (b < n) res[b] -= cb * l;
        } else {
            l = res[b] / cb;
            res[a] -= ca * l;
        }
        S->lam[r] = l;
        if (row->role == PTI_ROW_GEAR_STUCK_B) S->lam_b[row->el] = l;
        else if (row->role != PTI_ROW_FIXED) S->tau[row->el] = l;
    }
    /* A redundant friction element shares the lock's torque: of the splits with it at its
     * limit either way, at what the lock needs (clipped to the limit) or at zero, the one that
     * leaves the partner furthest inside its own band (so the pair holds while any split
     * holds, and breaks together when none does). */
    for (int i = 0; i < S->n_red; i++) {
        int r = S->red_row[i], p = S->red_partner[i];
        const pti_mech_row *pw = &S->rows[p];
        int el = S->rows[r].el;
        double sg = S->red_sign[i], lp0 = S->lam[p];
        double need = sg * lp0, lim = stuck_limit(S, &m->el[el].def);
        double cand[4] = {need > lim ? lim : need < -lim ? -lim : need, 0.0, lim, -lim};
        double best = HUGE_VAL, pick = cand[0];
        for (int c = 0; c < 4; c++) {
            double lp = lp0 - cand[c] / sg, viol;
            const pt_mech_element_def *dp = &m->el[pw->el].def;
            if (pw->role == PTI_ROW_GEAR_STUCK_A || pw->role == PTI_ROW_GEAR_STUCK_B) {
                double ta = pw->role == PTI_ROW_GEAR_STUCK_A ? lp : S->tau[pw->el];
                double lb = pw->role == PTI_ROW_GEAR_STUCK_B ? lp : S->lam_b[pw->el];
                double loss = ta - lb / dp->ratio, lf, lbk;
                lossy_laws(dp, ta, &lf, &lbk);
                viol = fmax(fmax(loss - lf, lbk - loss), 0.0);
            } else {
                viol = fmax(fabs(lp) - stuck_limit(S, dp), 0.0);
            }
            if (viol < best - 1e-15 * (1.0 + fabs(viol))) best = viol, pick = cand[c];
        }
        S->lam[r] = pick;
        S->tau[el] = pick;
        S->lam[p] = lp0 - pick / sg;
        if (pw->role == PTI_ROW_GEAR_STUCK_B) S->lam_b[pw->el] = S->lam[p];
        else if (pw->role != PTI_ROW_FIXED) S->tau[pw->el] = S->lam[p];
    }
    for (int k = 0; k < n; k++)
        if (!isfinite(S->acc[k])) return 1;
    return 0;
}

/* the scale of the motion (at least 1): the largest node speed and coordinate magnitude */
static void motion_scale(const sim *S, double *vs, double *xs)
{
    *vs = 1.0, *xs = 1.0;
    for (int k = 0; k < S->n; k++) {
        *vs = fmax(*vs, fabs(S->v[k]));
        *xs = fmax(*xs, fabs(S->x[k]));
    }
}

/* The signals and the motion at t. The signals' time derivatives feed only the speed sources
 * here (an engagement test at an event evaluates them apart), so a network without one skips
 * them. */
static int eval_at(sim *S, double t, int left, const double *y)
{
    pti_signals_eval(S->m->sig, S->m->n_sig, t, left, S->sigv, S->n_src ? S->sigd : NULL);
    motion(S, y);
    return solve(S);
}

static int rhs_fn(double t, const double *y, double *ydot, void *user)
{
    sim *S = user;
    if (eval_at(S, t, 0, y) != 0) return 1;
    int n = S->n, d = S->d;
    memset(ydot, 0, (size_t)S->ny * sizeof *ydot);
    for (int j = 0; j < d; j++) {
        ydot[j] = y[n + j];
        ydot[n + j] = S->z[j];
    }
    for (int e = 0; e < S->ne; e++)
        if (S->src_index[e] >= 0) ydot[2 * n + S->src_index[e]] = S->sigv[S->m->el[e].def.signal];
    return 0;
}

/* lossy gear quantities: relative speed of flange a, torque at a, needed loss (stuck) */
static void lossy_state(const sim *S, int e, double *wa, double *tau_a, double *loss)
{
    const pt_mech_model *m = S->m;
    const pt_mech_element_def *d = &m->el[e].def;
    int a = m->node[SLOT(e, PT_MECH_FLANGE_A)], s = m->node[SLOT(e, PT_MECH_SUPPORT)];
    *wa = S->v[a] - S->v[s];
    *tau_a = S->tau[e];
    if (S->mode[e] == 0) {
        *loss = *tau_a - S->lam_b[e] / d->ratio;
    } else {
        double k1, k0;
        pti_mech_lossy_branch(d, S->mode[e], S->branch[e], &k1, &k0);
        *loss = (1.0 - k1) * *tau_a + k0;
    }
}

/* the forward and backward loss laws at w = 0 for torque tau_a */
static void lossy_laws(const pt_mech_element_def *d, double tau_a, double *lf, double *lb)
{
    double bf = pti_mech_lossy_tau_bf_a(d);
    *lf = tau_a - bf > 0.0 ? (1.0 - d->eta1) * tau_a + d->tau_bf1_nm : (1.0 - 1.0 / d->eta2) * tau_a + d->tau_bf2_nm;
    *lb = tau_a + bf > 0.0 ? (1.0 - 1.0 / d->eta2) * tau_a - d->tau_bf2_nm : (1.0 - d->eta1) * tau_a - d->tau_bf1_nm;
}

/* The event functions, each positive while its element stays in its mode. A speed that
 * must fall to zero (sliding, overrunning, rolling) or a distance to a stop carries a bias of
 * 1e-13 of the motion's scale: just after a break-away the speed starts at zero, and rounding
 * of either sign must not read as a crossing (the stick is then found a hair past zero, well
 * inside the transition tolerance of 1e-9). */
static void event_values(sim *S, double *g)
{
    double vs, xs;
    motion_scale(S, &vs, &xs);
    double bias_v = 1e-13 * vs, bias_x = 1e-13 * xs;
    const pt_mech_model *m = S->m;
    for (int e = 0; e < S->ne; e++) {
        const pt_mech_element_def *d = &m->el[e].def;
        double *ge = g + NEV * e;
        ge[0] = ge[1] = ge[2] = 1.0;
        int pos = S->pos_of[e], neg = S->neg_of[e];
        double wr = pos >= 0 ? rel(S->v, pos, neg) : 0.0;
        switch (d->kind) {
        case PT_MECH_CLUTCH:
        case PT_MECH_BRAKE:
        case PT_MECH_BEARING_FRICTION: {
            int bearing = d->kind == PT_MECH_BEARING_FRICTION;
            if (!bearing) ge[2] = normal_force(S, d);
            if (S->mode[e] == M_FORWARD || S->mode[e] == M_BACKWARD) {
                ge[0] = S->mode[e] * wr + bias_v;
            } else if (S->mode[e] == M_STUCK && !S->red_flag[e]) {
                /* (a redundant lock never breaks first: its partner does) */
                double lim = stuck_limit(S, d);
                ge[0] = lim - S->tau[e];
                ge[1] = lim + S->tau[e];
            }
            break;
        }
        case PT_MECH_ONE_WAY_CLUTCH:
            ge[2] = d->signal >= 0 ? S->sigv[d->signal] : 1.0;
            ge[0] = S->mode[e] == 1 ? wr + bias_v : stuck_limit(S, d) - S->tau[e];
            break;
        case PT_MECH_LOSSY_GEAR: {
            double wa, ta, loss;
            lossy_state(S, e, &wa, &ta, &loss);
            if (S->mode[e] != 0) {
                ge[0] = S->mode[e] * wa + bias_v;
                ge[1] = (S->branch[e] == 0 ? 1.0 : -1.0) * (ta - S->mode[e] * pti_mech_lossy_tau_bf_a(d));
            } else {
                double lf, lb;
                lossy_laws(d, ta, &lf, &lb);
                ge[0] = lf - loss;
                ge[1] = loss - lb;
            }
            break;
        }
        case PT_MECH_ELASTO_BACKLASH: {
            double pr = rel(S->x, pos, neg);
            ge[0] = pr - d->backlash / 2.0;
            ge[1] = pr + d->backlash / 2.0;
            break;
        }
        case PT_MECH_MASS:
            if (d->s_min_m < d->s_max_m) {
                if (S->mode[e] == 0) {
                    ge[0] = S->x[pos] - d->s_min_m + bias_x;
                    ge[1] = d->s_max_m - S->x[pos] + bias_x;
                } else {
                    ge[0] = S->mode[e] > 0 ? -S->tau[e] : S->tau[e];
                }
            }
            break;
        default:
            break;
        }
    }
}

static int event_fn(double t, const double *y, double *g, void *user)
{
    sim *S = user;
    if (eval_at(S, t, 0, y) != 0) return 1;
    event_values(S, g);
    return 0;
}

/* ---- outputs -------------------------------------------------------------------------------- */

static double output_value(const sim *S, pt_mech_output o)
{
    const pt_mech_model *m = S->m;
    int e = o.element, pos, neg;
    const pt_mech_element_def *d = &m->el[e].def;
    pti_mech_rel_nodes(m, e, &pos, &neg);
    int a = m->node[SLOT(e, PT_MECH_FLANGE_A)];
    switch (o.quantity) {
    case PT_MECH_Q_PHI:
        return S->x[a];
    case PT_MECH_Q_W:
        return S->v[a];
    case PT_MECH_Q_A:
        return S->acc[a];
    case PT_MECH_Q_PHI_REL:
        return rel(S->x, pos, neg);
    case PT_MECH_Q_W_REL:
        return rel(S->v, pos, neg);
    case PT_MECH_Q_TAU:
        return S->tau[e];
    case PT_MECH_Q_MODE:
        return (double)S->mode[e];
    case PT_MECH_Q_START_FORWARD:
        return (double)S->startf[e];
    case PT_MECH_Q_START_BACKWARD:
        return (double)S->startb[e];
    case PT_MECH_Q_STUCK:
        return S->mode[e] == 0 ? 1.0 : 0.0;
    case PT_MECH_Q_TAU_LOSS: {
        double wa, ta, loss;
        lossy_state(S, e, &wa, &ta, &loss);
        return loss;
    }
    default:
        (void)d;
        return 0.0;
    }
}

static int record_row(sim *S, double t, const pt_mech_output *outs, int n_out, double *vals, int side,
                      pt_mech_record_fn record, void *user)
{
    for (int i = 0; i < n_out; i++) vals[i] = output_value(S, outs[i]);
    return record ? record(user, t, vals, side) : 0;
}

static const char *mode_name(pt_mech_kind k, int mode)
{
    switch (k) {
    case PT_MECH_CLUTCH:
    case PT_MECH_BRAKE:
    case PT_MECH_BEARING_FRICTION:
        return mode == M_FORWARD ? "forward" : mode == M_BACKWARD ? "backward" : mode == M_FREE ? "free" : "stuck";
    case PT_MECH_ONE_WAY_CLUTCH:
        return mode == 0 ? "stuck" : "overrunning";
    case PT_MECH_LOSSY_GEAR:
        return mode > 0 ? "rolling_forward" : mode < 0 ? "rolling_backward" : "stuck";
    case PT_MECH_ELASTO_BACKLASH:
        return mode > 0 ? "contact_positive" : mode < 0 ? "contact_negative" : "gap";
    case PT_MECH_MASS:
        return mode > 0 ? "at_max" : mode < 0 ? "at_min" : "free";
    default:
        return "";
    }
}

/* ---- discrete transitions -------------------------------------------------------------------- */

static pt_status mode_fail(sim *S, int code, double t)
{
    if (code > 0) {
        pt_diag_fail_value(S->diag, PT_ERR_INFEASIBLE, "", "locking this element over-constrains the network (a "
                           "loop of locked elements)", t, NULL);
        pt_diag_prefix_field(S->diag, S->m->el[code - 1].name);
        return PT_ERR_INFEASIBLE;
    }
    return pt_diag_fail_value(S->diag, PT_ERR_INFEASIBLE, "time",
                              code == -2 ? "a motion without inertia in this mode (a massless node between "
                                           "compliances or sliding friction)"
                                         : "the constraint analysis failed",
                              t, NULL);
}

/* The natural transitions at an event, from the motion x, v (left limit): a sliding element
 * sticks where its relative speed fell to zero (its event function crossed falling; or, with
 * no crossing reported, the speed went past zero), a free clutch engages, one without normal
 * force is free, a gap opens or closes, a mass reaches its stop. A rise of the same function
 * (just after a break-away, from rounding about zero) is no transition. */
static void natural_transitions(sim *S, const int *fired)
{
    const pt_mech_model *m = S->m;
    double vs, xs;
    motion_scale(S, &vs, &xs);
    double eps_v = 1e-9 * vs, eps_x = 1e-10 * xs;
    for (int e = 0; e < S->ne; e++) {
        const pt_mech_element_def *d = &m->el[e].def;
        int pos, neg;
        pti_mech_rel_nodes(m, e, &pos, &neg);
        double wr = pos >= 0 ? rel(S->v, pos, neg) : 0.0;
        int *md = &S->mode[e], before = *md;
        /* the speed event fell, or (a crossing at the same instant as the one located) the
         * speed is zero to rounding and decelerating through it */
        double arel = pos >= 0 ? rel(S->acc, pos, neg) : 0.0;
        if (d->kind == PT_MECH_LOSSY_GEAR) {
            int ga = m->node[SLOT(e, PT_MECH_FLANGE_A)], gs = m->node[SLOT(e, PT_MECH_SUPPORT)];
            wr = S->v[ga] - S->v[gs];
            arel = S->acc[ga] - S->acc[gs];
        }
        int fell0 = (fired && fired[NEV * e] < 0) || (fabs(wr) <= eps_v && (*md == 2 ? 0 : *md) * arel < 0.0);
        switch (d->kind) {
        case PT_MECH_CLUTCH:
        case PT_MECH_BRAKE:
        case PT_MECH_BEARING_FRICTION:
            if (d->kind != PT_MECH_BEARING_FRICTION && !engaged(S, d)) *md = M_FREE;
            else if (*md == M_FREE) *md = fabs(wr) > eps_v ? (wr > 0.0 ? M_FORWARD : M_BACKWARD) : M_STUCK;
            else if ((*md == M_FORWARD || *md == M_BACKWARD) && ((fell0 && *md * wr <= eps_v) || *md * wr < -eps_v))
                *md = M_STUCK;
            break;
        case PT_MECH_ONE_WAY_CLUTCH:
            if (*md == 1 && ((fell0 && wr <= eps_v) || wr < -eps_v)) *md = 0;
            break;
        case PT_MECH_LOSSY_GEAR:
            if (*md != 0 && ((fell0 && *md * wr <= eps_v) || *md * wr < -eps_v)) *md = 0;
            break;
        case PT_MECH_ELASTO_BACKLASH:
            *md = backlash_region(d, rel(S->x, pos, neg), wr, eps_x);
            break;
        case PT_MECH_MASS:
            if (d->s_min_m < d->s_max_m && *md == 0) {
                if (S->x[pos] >= d->s_max_m - eps_x && S->v[pos] >= 0.0) *md = 1;
                else if (S->x[pos] <= d->s_min_m + eps_x && S->v[pos] <= 0.0) *md = -1;
            }
            break;
        default:
            break;
        }
        if (*md != before && (*md == 0 || d->kind == PT_MECH_MASS)) S->last_locked = e;
    }
}

/* Projects v onto the current mode's constraints (kinetic-energy metric: a group that forms
 * moves at its momentum-weighted speed, an inelastic impact) and writes the reduced state into
 * y (q = 0, x_e = x, theta_e = theta). */
static void restart_state(sim *S, double *y)
{
    int n = S->n, d = S->d, ng = S->ng, mg = S->mg;
    double *vg = S->vg;
    for (int g = 0; g < ng; g++) S->ap[g] = vg[g] = 0.0;
    for (int k = 0; k < n; k++) {
        int g = S->grp[k];
        if (g < 0) continue;
        vg[g] += (S->gmass[g] > 0.0 ? S->m->mass[k] : 1.0) * S->v[k];
        S->ap[g] += S->gmass[g] > 0.0 ? S->m->mass[k] : 1.0;
    }
    for (int g = 0; g < ng; g++) vg[g] /= S->ap[g];
    memset(y, 0, (size_t)S->ny * sizeof *y);
    if (S->identity) {
        for (int g = 0; g < ng; g++) y[n + g] = vg[g];
    } else {
        /* particular speed v_p = A_g+ r; z solves H z = N^T M (v - v_p) */
        for (int j = 0; j < mg; j++) {
            int e = S->rows[S->grow[j]].src;
            S->rv[j] = e >= 0 ? S->sigv[S->m->el[e].def.signal] : 0.0;
        }
        double *rhs = S->z;
        for (int g = 0; g < ng; g++) {
            double vp = 0.0;
            for (int j = 0; j < mg; j++) vp += S->pinv[g + (size_t)j * ng] * S->rv[j];
            S->ap[g] = vg[g] - vp;
        }
        for (int j = 0; j < d; j++) {
            double acc = 0.0;
            for (int g = 0; g < ng; g++) acc += S->nul[g + (size_t)j * ng] * S->gmass[g] * S->ap[g];
            rhs[j] = acc;
        }
        memcpy(S->svd_scratch, S->hm, (size_t)d * (size_t)d * sizeof *S->hm);
        if (d > 0 && pti_mech_lu(d, S->svd_scratch, S->ipiv_h) == 0) {
            pti_mech_lu_solve(d, S->svd_scratch, S->ipiv_h, rhs);
        } else {
            /* a motion without inertia: the plain projection */
            for (int j = 0; j < d; j++) {
                double acc = 0.0;
                for (int g = 0; g < ng; g++) acc += S->nul[g + (size_t)j * ng] * S->ap[g];
                rhs[j] = acc;
            }
        }
        for (int j = 0; j < d; j++) y[n + j] = rhs[j];
    }
    memcpy(S->xe, S->x, (size_t)n * sizeof *S->x);
    for (int k = 0; k < S->n_src; k++) {
        y[2 * n + k] = S->y[2 * n + k];
        S->thetae[k] = y[2 * n + k];
    }
}

/* Makes the discrete state consistent at time t (signals evaluated, x and v the motion) and
 * restarts the state y. fired (NEV per element, may be NULL) flags the event functions that
 * crossed zero: such a condition is taken although rounding may leave it a hair inside its
 * band (the integrator stops just past the root); the others must be violated by more than a
 * relative 1e-10. Returns PT_OK or a failure. */
static pt_status settle(sim *S, double t, double *y, int *fired)
{
    int limit = 4 * S->ne + 8;
    memset(S->forced, 0, (size_t)S->ne * sizeof *S->forced);
    const pt_mech_model *m = S->m;
    for (int it = 0;; it++) {
        int code = build_mode(S);
        if (code != 0) return mode_fail(S, code, t);
        restart_state(S, y);
        if (eval_at(S, t, 0, y) != 0) return mode_fail(S, -2, t);
        /* the most inconsistent element */
        int worst = -1, action = 0;
        double worst_ex = -HUGE_VAL;
        for (int e = 0; e < S->ne; e++) {
            const pt_mech_element_def *d = &m->el[e].def;
            const int *fe = fired ? fired + NEV * e : NULL;
            int f0 = (fe && fe[0] != 0) || S->forced[e], f1 = (fe && fe[1] != 0) || S->forced[e];
            double ex = -HUGE_VAL;
            int act = 0;
            pti_mech_class c = pti_mech_class_of(d->kind);
            if (c == PTI_CLASS_FRICTION && S->mode[e] == M_STUCK && !S->red_flag[e]) {
                double lim = stuck_limit(S, d), tau = S->tau[e], sc = 1.0 + lim;
                double up = (tau - lim) / sc, dn = (-tau - lim) / sc;
                if (up > 1e-10 || (f0 && tau > 0.0)) ex = up, act = 1;
                else if (dn > 1e-10 || (f1 && tau < 0.0)) ex = dn, act = -1;
            } else if (c == PTI_CLASS_ONE_WAY && S->mode[e] == 0) {
                double lim = stuck_limit(S, d), ov = (S->tau[e] - lim) / (1.0 + lim);
                if (ov > 1e-10 || (f0 && S->tau[e] > 0.0)) ex = ov, act = 1;
            } else if (c == PTI_CLASS_LOSSY) {
                double wa, ta, loss, lf, lb;
                lossy_state(S, e, &wa, &ta, &loss);
                double sc = 1.0 + fabs(ta) + d->tau_bf1_nm + d->tau_bf2_nm;
                if (S->mode[e] == 0) {
                    lossy_laws(d, ta, &lf, &lb);
                    double ef = (loss - lf) / sc, eb = (lb - loss) / sc;
                    if (ef > 1e-10 || (f0 && ef > eb)) ex = ef, act = 1;
                    else if (eb > 1e-10 || (f1 && eb > ef)) ex = eb, act = -1;
                } else {
                    double sw = (ta - S->mode[e] * pti_mech_lossy_tau_bf_a(d)) / sc;
                    double wrong = S->branch[e] == 0 ? -sw : sw; /* > 0: the other branch holds */
                    if (wrong > 1e-10 || f1) ex = wrong, act = 2;
                }
            } else if (d->kind == PT_MECH_MASS && S->mode[e] != 0) {
                double pull = (S->mode[e] > 0 ? S->tau[e] : -S->tau[e]) / (1.0 + fabs(S->tau[e]));
                if (pull > 1e-10 || f0) ex = pull, act = 3;
            }
            if (act != 0 && (worst < 0 || ex > worst_ex)) worst_ex = ex, worst = e, action = act;
        }
        if (worst < 0) {
            /* a sliding element whose two sides another lock holds together is stuck */
            int held = 0;
            for (int e = 0; e < S->ne; e++) {
                pti_mech_class c = pti_mech_class_of(m->el[e].def.kind);
                if (!((c == PTI_CLASS_FRICTION && (S->mode[e] == M_FORWARD || S->mode[e] == M_BACKWARD)) ||
                      (c == PTI_CLASS_ONE_WAY && S->mode[e] == 1)))
                    continue;
                int gp = S->pos_of[e] >= 0 ? S->grp[S->pos_of[e]] : -1, gn = S->neg_of[e] >= 0 ? S->grp[S->neg_of[e]] : -1;
                if (gp == gn) {
                    S->mode[e] = M_STUCK;
                    S->startf[e] = S->startb[e] = 0;
                    held = 1;
                }
            }
            if (!held || it >= limit) return PT_OK;
            continue;
        }
        if (it >= limit)
            return pt_diag_fail_value(S->diag, PT_ERR_INFEASIBLE, m->el[worst].name,
                                      "no consistent stick-slip state at this time", t, NULL);
        if (fired) fired[NEV * worst] = fired[NEV * worst + 1] = fired[NEV * worst + 2] = 0;
        S->forced[worst] = 0;
        for (int i = 0; i < S->n_red; i++)
            if (S->rows[S->red_partner[i]].el == worst) S->forced[S->rows[S->red_row[i]].el] = 1;
        const pt_mech_element_def *d = &m->el[worst].def;
        pti_mech_class c = pti_mech_class_of(d->kind);
        if (c == PTI_CLASS_FRICTION) {
            S->mode[worst] = action > 0 ? M_FORWARD : M_BACKWARD;
            if (action > 0) S->startf[worst] = 1;
            else S->startb[worst] = 1;
        } else if (c == PTI_CLASS_ONE_WAY) {
            S->mode[worst] = 1;
        } else if (c == PTI_CLASS_LOSSY) {
            if (action == 2) {
                S->branch[worst] ^= 1;
            } else {
                double wa, ta, loss;
                lossy_state(S, worst, &wa, &ta, &loss);
                double sw = ta - action * pti_mech_lossy_tau_bf_a(d);
                S->mode[worst] = action;
                S->branch[worst] = sw >= 0.0 ? 0 : 1;
            }
        } else {
            S->mode[worst] = 0;
        }
    }
}

/* the initial discrete state from the initial motion */
static void initial_modes(sim *S)
{
    const pt_mech_model *m = S->m;
    for (int e = 0; e < S->ne; e++) {
        const pt_mech_element_def *d = &m->el[e].def;
        pti_mech_class c = pti_mech_class_of(d->kind);
        int pos, neg;
        pti_mech_rel_nodes(m, e, &pos, &neg);
        double wr = pos >= 0 ? rel(S->v, pos, neg) : 0.0;
        S->branch[e] = 0;
        if (c == PTI_CLASS_FRICTION) {
            if (d->kind != PT_MECH_BEARING_FRICTION && !engaged(S, d)) S->mode[e] = M_FREE;
            else S->mode[e] = wr > 0.0 ? M_FORWARD : wr < 0.0 ? M_BACKWARD : M_STUCK;
        } else if (c == PTI_CLASS_ONE_WAY) {
            S->mode[e] = wr > 0.0 ? 1 : 0;
        } else if (c == PTI_CLASS_LOSSY) {
            double wa = S->v[m->node[SLOT(e, PT_MECH_FLANGE_A)]] - S->v[m->node[SLOT(e, PT_MECH_SUPPORT)]];
            S->mode[e] = wa > 0.0 ? 1 : wa < 0.0 ? -1 : 0;
        } else if (d->kind == PT_MECH_ELASTO_BACKLASH) {
            S->mode[e] = backlash_region(d, rel(S->x, pos, neg), wr, 0.0);
        } else if (d->kind == PT_MECH_MASS && d->s_min_m < d->s_max_m) {
            S->mode[e] = S->x[pos] >= d->s_max_m ? 1 : S->x[pos] <= d->s_min_m ? -1 : 0;
        } else {
            S->mode[e] = 0;
        }
    }
}

/* ---- memory ---------------------------------------------------------------------------------- */

/* every array of the run, allocated once */
#define SIM_ARRAYS(X)                                                                            \
    X(mode, int, e1) X(branch, int, e1) X(startf, int, e1) X(startb, int, e1) X(old_mode, int, e1)   \
    X(src_index, int, e1) X(pos_of, int, e1) X(neg_of, int, e1) X(rows, pti_mech_row, r1)            \
    X(a, double, r1 * nn) X(nul, double, nn * nn) X(pinv, double, nn * r1) X(k, double, nn * nn)     \
    X(hm, double, nn * nn) X(ipiv, int, nn) X(ipiv_h, int, nn) X(svd_s, double, nn + r1)             \
    X(svd_scratch, double, r1 * nn + r1 * r1 + nn * nn) X(svd_work, double, (size_t)S->svd_lwork)   \
    X(xe, double, nn) X(thetae, double, (size_t)S->n_src + 1) X(x, double, nn) X(v, double, nn)      \
    X(acc, double, nn) X(lam, double, r1) X(f, double, nn) X(g, double, nn + (size_t)NEV * e1)       \
    X(sigv, double, (size_t)m->n_sig + 1) X(sigd, double, (size_t)m->n_sig + 1) X(rv, double, r1)    \
    X(ra, double, r1) X(rp, double, r1) X(tau, double, e1) X(lam_b, double, e1) X(z, double, nn + r1) \
    X(y, double, (size_t)S->ny) X(uf, int, nn + 1) X(gid, int, nn + 1) X(grp, int, nn)               \
    X(queue, int, nn + 1) X(seen, int, nn + 1) X(tree_row, int, nn + 1) X(grow, int, r1)             \
    X(gmass, double, nn) X(xg, double, nn) X(vg, double, nn) X(ag, double, nn) X(ap, double, nn)     \
    X(res, double, nn + 1) X(par_row, int, nn + 1) X(par_node, int, nn + 1) X(depth, int, nn + 1)        \
    X(red_row, int, e1) X(red_partner, int, e1) X(red_sign, double, e1) X(red_flag, int, e1) X(forced, int, e1)

static void sim_free(sim *S)
{
#define SIM_FREE_(name, type, count) pt_free(S->name);
    SIM_ARRAYS(SIM_FREE_)
#undef SIM_FREE_
}

static int sim_alloc(sim *S, const pt_mech_model *m)
{
    memset(S, 0, sizeof *S);
    S->m = m;
    int n = m->n_nodes, ne = m->n_el, rm = m->n_rows_max + 1;
    S->n = n, S->ne = ne, S->rows_max = rm;
    S->n_src = m->n_speed_src;
    S->ny = 2 * n + S->n_src + 1;
    S->last_locked = -1;
    size_t nn = (size_t)(n > 0 ? n : 1), r1 = (size_t)rm, e1 = (size_t)(ne > 0 ? ne : 1);
    S->svd_lwork = pti_mech_svd_lwork((int)nn, (int)r1);
    int ok = 1;
#define SIM_ALLOC_(name, type, count)                                                            \
    S->name = pt_calloc((count), sizeof(type));                                                  \
    ok = ok && S->name;
    SIM_ARRAYS(SIM_ALLOC_)
#undef SIM_ALLOC_
    if (!ok) {
        sim_free(S);
        return 0;
    }
    int k = 0;
    for (int e = 0; e < ne; e++) {
        S->src_index[e] = m->el[e].def.kind == PT_MECH_SPEED_SOURCE ? k++ : -1;
        pti_mech_rel_nodes(m, e, &S->pos_of[e], &S->neg_of[e]);
    }
    return 1;
}

/* ---- the run --------------------------------------------------------------------------------- */

pt_mech_sim_opts pt_mech_sim_opts_default(void)
{
    pt_mech_sim_opts o;
    o.t_end_s = 1.0;
    o.dt_out_s = 0.002;
    o.rel_tol = 1e-8;
    o.abs_tol = 1e-10;
    o.method = PT_ODE_DP5;
    o.max_events = 100000;
    return o;
}

static int report_changes(sim *S, double t, pt_mech_event_fn on_event, void *user, int *n_changes)
{
    for (int e = 0; e < S->ne; e++) {
        if (S->mode[e] == S->old_mode[e]) continue;
        pt_mech_kind k = S->m->el[e].def.kind;
        pti_mech_class c = pti_mech_class_of(k);
        if (!(c == PTI_CLASS_FRICTION || c == PTI_CLASS_ONE_WAY || c == PTI_CLASS_LOSSY ||
              k == PT_MECH_ELASTO_BACKLASH || k == PT_MECH_MASS))
            continue;
        (*n_changes)++;
        if (on_event && on_event(user, t, e, mode_name(k, S->old_mode[e]), mode_name(k, S->mode[e])) != 0) return 1;
    }
    return 0;
}

pt_status pt_mech_simulate(const pt_mech_model *m, const pt_mech_sim_opts *opts, const pt_mech_output *outs,
                           int n_out, pt_mech_record_fn record, pt_mech_event_fn on_event, void *user,
                           double *final, pt_mech_result *result, pt_diag *diag)
{
    if (!m || !opts) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "mechanics", "model and options are required", NULL);
    if (!(opts->t_end_s > 0.0) || !isfinite(opts->t_end_s))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "t_end_s", "must be positive", opts->t_end_s, "> 0");
    if (!(opts->dt_out_s > 0.0) || !isfinite(opts->dt_out_s))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "dt_out_s", "must be positive", opts->dt_out_s, "> 0");
    if (opts->t_end_s / opts->dt_out_s > 1e8)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "dt_out_s", "more than 1e8 output rows",
                                  opts->dt_out_s, ">= t_end_s / 1e8");
    if (n_out < 0 || (n_out > 0 && !outs))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "outputs", "n_outputs values need an outputs array", NULL);
    for (int i = 0; i < n_out; i++)
        if (outs[i].element < 0 || outs[i].element >= m->n_el ||
            !pti_mech_has_quantity(&m->el[outs[i].element].def, outs[i].quantity))
            return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "outputs", "not a quantity of that element", (double)i,
                                      NULL);
    sim S;
    if (!sim_alloc(&S, m)) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    S.diag = diag;
    double *vals = pt_calloc((size_t)n_out + 1, sizeof *vals);
    double *ycur = pt_calloc((size_t)S.ny, sizeof *ycur);
    double *ydense = pt_calloc((size_t)S.ny, sizeof *ydense);
    int *fired = pt_calloc((size_t)NEV * (size_t)S.ne + 1, sizeof *fired);
    pt_ode *ode = NULL;
    pt_status st = PT_OK;
    pt_mech_result res = {0};
    if (!vals || !ycur || !ydense || !fired) {
        st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        goto done;
    }
    /* the initial motion and modes */
    memcpy(S.x, m->x0, (size_t)S.n * sizeof *S.x);
    memcpy(S.v, m->v0, (size_t)S.n * sizeof *S.v);
    pti_signals_eval(m->sig, m->n_sig, 0.0, 0, S.sigv, S.sigd);
    for (int e = 0; e < S.ne; e++)
        if (S.src_index[e] >= 0) {
            int pos, neg;
            pti_mech_rel_nodes(m, e, &pos, &neg);
            S.y[2 * S.n + S.src_index[e]] = rel(S.x, pos, neg);
        }
    initial_modes(&S);
    st = settle(&S, 0.0, ycur, NULL);
    if (st != PT_OK) goto done;
    memcpy(S.y, ycur, (size_t)S.ny * sizeof *ycur);
    pt_ode_opts oo = pt_ode_opts_default();
    oo.method = opts->method;
    oo.rel_tol = opts->rel_tol > 0.0 ? opts->rel_tol : 1e-8;
    oo.abs_tol = opts->abs_tol > 0.0 ? opts->abs_tol : 1e-10;
    oo.max_steps = 1000000;
    oo.max_step_s = fmin(pti_signals_time_scale(m->sig, m->n_sig), opts->t_end_s / 50.0);
    st = pt_ode_create(S.ny, 0.0, ycur, rhs_fn, NEV * S.ne, event_fn, &S, &oo, &ode, diag);
    if (st != PT_OK) goto done;
    if (eval_at(&S, 0.0, 0, ycur) != 0) {
        st = mode_fail(&S, -2, 0.0);
        goto done;
    }
    if (record_row(&S, 0.0, outs, n_out, vals, 0, record, user) != 0) goto stopped;
    memset(S.startf, 0, (size_t)S.ne * sizeof *S.startf);
    memset(S.startb, 0, (size_t)S.ne * sizeof *S.startb);

    double t = 0.0, t_end = opts->t_end_s, dt = opts->dt_out_s;
    long k_out = 1;
    long k_last = (long)floor(t_end / dt + 1e-9);
    /* rows at k dt for k <= k_last, and at t_end when that is off the grid */
    long k_end = t_end - (double)k_last * dt > 1e-12 * (1.0 + t_end) ? k_last + 1 : k_last;
    int max_events = opts->max_events > 0 ? opts->max_events : 100000;
    int stalled = 0;
    double t_last_event = -HUGE_VAL;
    double t_break = pti_signals_next_break(m->sig, m->n_sig, 0.0);
    while (t < t_end) {
        double t_stop = t_break < t_end ? t_break : t_end;
        pt_ode_set_stop_time(ode, t_stop, NULL);
        double tr = t;
        int ev = -1, dir = 0;
        if (t_stop < t_end && t_stop - t <= 1e-11 * (1.0 + t)) {
            /* an event located a hair before a break: the break is here (CVODE refuses a
             * step that short) */
            tr = t_stop;
        } else {
            st = pt_ode_step(ode, t_stop, &tr, ycur, &ev, &dir, diag);
            if (st != PT_OK) goto done;
        }
        int at_break = ev < 0 && tr >= t_stop && t_stop < t_end;
        int special = ev >= 0 || at_break;
        /* the output rows inside the step, from the integrator's interpolation */
        while (k_out <= k_end) {
            double tg = k_out <= k_last ? (double)k_out * dt : t_end;
            if (tg > tr + 1e-12 * (1.0 + tr)) break;
            if (fabs(tg - tr) <= 1e-12 * (1.0 + tr)) {
                k_out++;
                if (special) break; /* the event's two rows stand for it */
                if (eval_at(&S, tr, 0, ycur) != 0) {
                    st = mode_fail(&S, -2, tr);
                    goto done;
                }
                if (record_row(&S, tr, outs, n_out, vals, 0, record, user) != 0) goto stopped;
                break;
            }
            st = pt_ode_dense(ode, tg, ydense, diag);
            if (st != PT_OK) goto done;
            if (eval_at(&S, tg, 0, ydense) != 0) {
                st = mode_fail(&S, -2, tg);
                goto done;
            }
            if (record_row(&S, tg, outs, n_out, vals, 0, record, user) != 0) goto stopped;
            k_out++;
        }
        t = tr;
        memcpy(S.y, ycur, (size_t)S.ny * sizeof *ycur);
        if (!special) continue;
        /* an event: left limit, transitions, right limit */
        stalled = t <= t_last_event + 1e-14 * (1.0 + t) ? stalled + 1 : 0;
        t_last_event = t;
        if (stalled > 50) {
            st = pt_diag_fail_value(diag, PT_ERR_INFEASIBLE, "time", "the events do not advance in time (chattering)",
                                    t, NULL);
            goto done;
        }
        if (++res.n_events > max_events) {
            st = pt_diag_fail_value(diag, PT_ERR_INFEASIBLE, "max_events", "too many events (chattering friction?)",
                                    t, NULL);
            goto done;
        }
        if (eval_at(&S, t, at_break, ycur) != 0) {
            st = mode_fail(&S, -2, t);
            goto done;
        }
        if (record_row(&S, t, outs, n_out, vals, -1, record, user) != 0) goto stopped;
        memcpy(S.old_mode, S.mode, (size_t)S.ne * sizeof *S.mode);
        pti_signals_eval(m->sig, m->n_sig, t, 0, S.sigv, S.sigd);
        if (ev >= 0) pt_ode_event_flags(ode, fired);
        else memset(fired, 0, (size_t)NEV * (size_t)S.ne * sizeof *fired);
        natural_transitions(&S, fired);
        /* a crossing belongs to the mode it was defined in */
        for (int e = 0; e < S.ne; e++)
            if (S.mode[e] != S.old_mode[e]) fired[NEV * e] = fired[NEV * e + 1] = fired[NEV * e + 2] = 0;
        st = settle(&S, t, ycur, fired);
        if (st != PT_OK) goto done;
        memcpy(S.y, ycur, (size_t)S.ny * sizeof *ycur);
        if (report_changes(&S, t, on_event, user, &res.n_mode_changes) != 0) goto stopped;
        st = pt_ode_reset(ode, t, ycur, diag);
        if (st != PT_OK) goto done;
        if (eval_at(&S, t, 0, ycur) != 0) {
            st = mode_fail(&S, -2, t);
            goto done;
        }
        if (record_row(&S, t, outs, n_out, vals, 1, record, user) != 0) goto stopped;
        memset(S.startf, 0, (size_t)S.ne * sizeof *S.startf);
        memset(S.startb, 0, (size_t)S.ne * sizeof *S.startb);
        if (at_break) t_break = pti_signals_next_break(m->sig, m->n_sig, t);
    }
    if (final) {
        eval_at(&S, t, 0, ycur);
        for (int i = 0; i < n_out; i++) final[i] = output_value(&S, outs[i]);
    }
    res.t_end_s = t;
    goto done;
stopped:
    st = pt_diag_fail(diag, PT_ERR_INFEASIBLE, "record", "the caller stopped the simulation", NULL);
done:
    if (ode) pt_ode_counts(ode, &res.steps, &res.rhs_evaluations);
    if (result) *result = res;
    pt_ode_destroy(ode);
    pt_free(vals);
    pt_free(ycur);
    pt_free(fired);
    pt_free(ydense);
    sim_free(&S);
    return st;
}
