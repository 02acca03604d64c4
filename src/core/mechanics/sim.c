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

/* ---- the mode system ---------------------------------------------------------------------- */

/* Builds the rows, the null space and the factorised system of the current mode. Returns 0,
 * or the element index + 1 whose row makes the constraints dependent (negative: singular). */
static int build_mode(sim *S)
{
    const pt_mech_model *m = S->m;
    int n = S->n, nr = 0;
    for (int k = 0; k < n; k++) {
        if (!m->node_fixed[k]) continue;
        pti_mech_row *r = &S->rows[nr++];
        memset(r, 0, sizeof *r);
        r->el = m->node_owner[k] / PT_MECH_MAX_FLANGES, r->role = PTI_ROW_FIXED, r->src = -1, r->nn = 1;
        r->node[0] = k, r->coef[0] = 1.0, r->fcol[0] = 1.0;
    }
    for (int e = 0; e < S->ne; e++) nr += pti_mech_element_rows(m, e, S->mode[e], S->branch[e], &S->rows[nr]);
    S->nr = nr;
    memset(S->a, 0, (size_t)nr * (size_t)n * sizeof *S->a);
    for (int r = 0; r < nr; r++)
        for (int q = 0; q < S->rows[r].nn; q++) S->a[r + (size_t)S->rows[r].node[q] * nr] += S->rows[r].coef[q];
    int rank = pti_mech_constraint_space(n, nr, S->a, S->svd_s, S->svd_scratch, S->svd_work, S->svd_lwork, S->nul,
                                         S->pinv);
    if (rank < 0) return -1;
    if (rank < nr) {
        /* the last lockable row is the one that closed the loop */
        for (int r = nr - 1; r >= 0; r--)
            if (S->rows[r].role == PTI_ROW_STUCK || S->rows[r].role == PTI_ROW_GEAR_STUCK_A ||
                S->rows[r].role == PTI_ROW_GEAR_STUCK_B || S->rows[r].role == PTI_ROW_STOP)
                return S->rows[r].el + 1;
        return S->rows[nr - 1].el + 1;
    }
    S->d = n - nr;
    /* K = [M N | -B] */
    int d = S->d;
    memset(S->k, 0, (size_t)n * (size_t)n * sizeof *S->k);
    for (int j = 0; j < d; j++)
        for (int i = 0; i < n; i++) S->k[i + (size_t)j * n] = m->mass[i] * S->nul[i + (size_t)j * n];
    for (int r = 0; r < nr; r++)
        for (int q = 0; q < S->rows[r].nn; q++) S->k[S->rows[r].node[q] + (size_t)(d + r) * n] -= S->rows[r].fcol[q];
    int rc = pti_mech_lu(n, S->k, S->ipiv);
    if (rc != 0) return -2;
    /* H = N^T M N for the speed projection */
    for (int i = 0; i < d; i++)
        for (int j = 0; j < d; j++) {
            double acc = 0.0;
            for (int k = 0; k < n; k++) acc += S->nul[k + (size_t)i * n] * m->mass[k] * S->nul[k + (size_t)j * n];
            S->hm[i + (size_t)j * d] = acc;
        }
    return 0;
}

/* x, v from the reduced state y at t, with the signals sigv/sigd already evaluated */
static void motion(sim *S, const double *y)
{
    int n = S->n, d = S->d, nr = S->nr;
    const double *q = y, *qd = y + n, *th = y + 2 * n;
    for (int r = 0; r < nr; r++) {
        int e = S->rows[r].src;
        if (e >= 0) {
            int sg = S->m->el[e].def.signal, k = S->src_index[e];
            S->rv[r] = S->sigv[sg];
            S->ra[r] = S->sigd[sg];
            S->rp[r] = th[k] - S->thetae[k];
        } else {
            S->rv[r] = S->ra[r] = S->rp[r] = 0.0;
        }
    }
    for (int i = 0; i < n; i++) {
        double xi = S->xe[i], vi = 0.0;
        for (int j = 0; j < d; j++) {
            double nij = S->nul[i + (size_t)j * n];
            xi += nij * q[j];
            vi += nij * qd[j];
        }
        for (int r = 0; r < nr; r++) {
            double p = S->pinv[i + (size_t)r * n];
            xi += p * S->rp[r];
            vi += p * S->rv[r];
        }
        S->x[i] = xi;
        S->v[i] = vi;
    }
}

static double rel(const double *x, int pos, int neg) { return (pos >= 0 ? x[pos] : 0.0) - (neg >= 0 ? x[neg] : 0.0); }

/* forces, then accelerations and constraint torques; tau[e] each element's torque */
static int solve(sim *S)
{
    const pt_mech_model *m = S->m;
    int n = S->n, d = S->d, nr = S->nr;
    memset(S->f, 0, (size_t)n * sizeof *S->f);
    for (int e = 0; e < S->ne; e++) {
        const pt_mech_element_def *de = &m->el[e].def;
        int pos, neg;
        pti_mech_rel_nodes(m, e, &pos, &neg);
        double t = 0.0;
        int apply = 1; /* +t on neg, -t on pos (two-flange convention) */
        double pr = 0.0, wr = 0.0;
        if (pos >= 0) {
            pr = rel(S->x, pos, neg);
            wr = rel(S->v, pos, neg);
        }
        switch (de->kind) {
        case PT_MECH_SPRING:
        case PT_MECH_DAMPER:
        case PT_MECH_SPRING_DAMPER:
            t = (de->kind != PT_MECH_DAMPER ? de->stiffness * pr : 0.0) + (de->kind != PT_MECH_SPRING ? de->damping * wr : 0.0);
            break;
        case PT_MECH_ELASTO_BACKLASH:
            t = backlash_torque(de, pr, wr);
            break;
        case PT_MECH_CLUTCH:
        case PT_MECH_BRAKE:
        case PT_MECH_BEARING_FRICTION:
            if (S->mode[e] == M_FORWARD || S->mode[e] == M_BACKWARD)
                t = S->mode[e] * sliding_torque(S, de, fabs(wr));
            else apply = 0;
            break;
        case PT_MECH_ONE_WAY_CLUTCH:
            if (S->mode[e] == 1) t = sliding_torque(S, de, fabs(wr));
            else apply = 0;
            break;
        case PT_MECH_TORQUE_SOURCE:
            t = -S->sigv[de->signal]; /* acts +value on the flange (pos) */
            break;
        case PT_MECH_QUADRATIC_LOAD: {
            double u = wr / de->w_nominal;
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
    /* a_p = A+ r', the constant forces, g = f + f0 - M a_p */
    for (int i = 0; i < n; i++) {
        double ap = 0.0;
        for (int r = 0; r < nr; r++) ap += S->pinv[i + (size_t)r * n] * S->ra[r];
        S->acc[i] = ap;
    }
    for (int r = 0; r < nr; r++)
        for (int q = 0; q < S->rows[r].nn; q++) S->f[S->rows[r].node[q]] += S->rows[r].fconst[q];
    for (int i = 0; i < n; i++) S->z[i] = S->f[i] - m->mass[i] * S->acc[i];
    pti_mech_lu_solve(n, S->k, S->ipiv, S->z);
    for (int i = 0; i < n; i++) {
        double acc = 0.0;
        for (int j = 0; j < d; j++) acc += S->nul[i + (size_t)j * n] * S->z[j];
        S->acc[i] += acc;
    }
    for (int r = 0; r < nr; r++) {
        double l = S->z[d + r];
        S->lam[r] = l;
        const pti_mech_row *row = &S->rows[r];
        if (row->role == PTI_ROW_GEAR_STUCK_B) S->lam_b[row->el] = l;
        else if (row->role != PTI_ROW_FIXED) S->tau[row->el] = l;
    }
    for (int i = 0; i < n; i++)
        if (!isfinite(S->acc[i])) return 1;
    return 0;
}

static int eval_at(sim *S, double t, int left, const double *y)
{
    pti_signals_eval(S->m->sig, S->m->n_sig, t, left, S->sigv, S->sigd);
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

static void event_values(sim *S, double *g)
{
    const pt_mech_model *m = S->m;
    for (int e = 0; e < S->ne; e++) {
        const pt_mech_element_def *d = &m->el[e].def;
        double *ge = g + NEV * e;
        ge[0] = ge[1] = ge[2] = 1.0;
        int pos, neg;
        pti_mech_rel_nodes(m, e, &pos, &neg);
        double wr = pos >= 0 ? rel(S->v, pos, neg) : 0.0;
        switch (d->kind) {
        case PT_MECH_CLUTCH:
        case PT_MECH_BRAKE:
        case PT_MECH_BEARING_FRICTION: {
            int bearing = d->kind == PT_MECH_BEARING_FRICTION;
            if (!bearing) ge[2] = normal_force(S, d);
            if (S->mode[e] == M_FORWARD || S->mode[e] == M_BACKWARD) {
                ge[0] = S->mode[e] * wr;
            } else if (S->mode[e] == M_STUCK) {
                double lim = stuck_limit(S, d);
                ge[0] = lim - S->tau[e];
                ge[1] = lim + S->tau[e];
            }
            break;
        }
        case PT_MECH_ONE_WAY_CLUTCH:
            ge[2] = d->signal >= 0 ? S->sigv[d->signal] : 1.0;
            ge[0] = S->mode[e] == 1 ? wr : stuck_limit(S, d) - S->tau[e];
            break;
        case PT_MECH_LOSSY_GEAR: {
            double wa, ta, loss;
            lossy_state(S, e, &wa, &ta, &loss);
            if (S->mode[e] != 0) {
                ge[0] = S->mode[e] * wa;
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
                    ge[0] = S->x[pos] - d->s_min_m;
                    ge[1] = d->s_max_m - S->x[pos];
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
    double vs = 1.0, xs = 1.0;
    for (int i = 0; i < S->n; i++) {
        vs = fmax(vs, fabs(S->v[i]));
        xs = fmax(xs, fabs(S->x[i]));
    }
    double eps_v = 1e-9 * vs, eps_x = 1e-10 * xs;
    for (int e = 0; e < S->ne; e++) {
        const pt_mech_element_def *d = &m->el[e].def;
        int pos, neg;
        pti_mech_rel_nodes(m, e, &pos, &neg);
        double wr = pos >= 0 ? rel(S->v, pos, neg) : 0.0;
        int *md = &S->mode[e];
        int fell0 = fired && fired[NEV * e] < 0;
        switch (d->kind) {
        case PT_MECH_CLUTCH:
        case PT_MECH_BRAKE:
        case PT_MECH_BEARING_FRICTION:
            if (d->kind != PT_MECH_BEARING_FRICTION && !(normal_force(S, d) > 0.0)) *md = M_FREE;
            else if (*md == M_FREE) *md = fabs(wr) > eps_v ? (wr > 0.0 ? M_FORWARD : M_BACKWARD) : M_STUCK;
            else if ((*md == M_FORWARD || *md == M_BACKWARD) && ((fell0 && *md * wr <= eps_v) || *md * wr < -eps_v))
                *md = M_STUCK;
            break;
        case PT_MECH_ONE_WAY_CLUTCH:
            if (*md == 1 && ((fell0 && wr <= eps_v) || wr < -eps_v)) *md = 0;
            break;
        case PT_MECH_LOSSY_GEAR: {
            double wa = S->v[m->node[SLOT(e, PT_MECH_FLANGE_A)]] - S->v[m->node[SLOT(e, PT_MECH_SUPPORT)]];
            if (*md != 0 && ((fell0 && *md * wa <= eps_v) || *md * wa < -eps_v)) *md = 0;
            break;
        }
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
    }
}

/* Projects v onto the current mode's constraints (kinetic-energy metric) and writes the
 * reduced state into y (q = 0, x_e = x, theta_e = theta). */
static void restart_state(sim *S, double *y)
{
    int n = S->n, d = S->d, nr = S->nr;
    /* particular speed v_p = A+ r */
    for (int r = 0; r < nr; r++) S->rv[r] = S->rows[r].src >= 0 ? S->sigv[S->m->el[S->rows[r].src].def.signal] : 0.0;
    double *dv = S->f; /* scratch: v - v_p */
    for (int i = 0; i < n; i++) {
        double vp = 0.0;
        for (int r = 0; r < nr; r++) vp += S->pinv[i + (size_t)r * n] * S->rv[r];
        dv[i] = S->v[i] - vp;
    }
    double *rhs = S->g;
    for (int j = 0; j < d; j++) {
        double acc = 0.0, acc_plain = 0.0;
        for (int i = 0; i < n; i++) {
            acc += S->nul[i + (size_t)j * n] * S->m->mass[i] * dv[i];
            acc_plain += S->nul[i + (size_t)j * n] * dv[i];
        }
        rhs[j] = acc;
        S->z[j] = acc_plain;
    }
    /* H z = N^T M (v - v_p); an H without full rank (a massless motion) keeps the plain projection */
    if (d > 0) {
        memcpy(S->svd_scratch, S->hm, (size_t)d * (size_t)d * sizeof *S->hm);
        if (pti_mech_lu(d, S->svd_scratch, S->ipiv_h) == 0) {
            pti_mech_lu_solve(d, S->svd_scratch, S->ipiv_h, rhs);
            memcpy(S->z, rhs, (size_t)d * sizeof *rhs);
        }
    }
    memcpy(S->xe, S->x, (size_t)n * sizeof *S->x);
    memset(y, 0, (size_t)S->ny * sizeof *y);
    for (int j = 0; j < d; j++) y[n + j] = S->z[j];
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
            int f0 = fe && fe[0] != 0, f1 = fe && fe[1] != 0;
            double ex = -HUGE_VAL;
            int act = 0;
            pti_mech_class c = pti_mech_class_of(d->kind);
            if (c == PTI_CLASS_FRICTION && S->mode[e] == M_STUCK) {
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
        if (worst < 0) return PT_OK;
        if (it >= limit)
            return pt_diag_fail_value(S->diag, PT_ERR_INFEASIBLE, m->el[worst].name,
                                      "no consistent stick-slip state at this time", t, NULL);
        if (fired) fired[NEV * worst] = fired[NEV * worst + 1] = fired[NEV * worst + 2] = 0;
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
            if (d->kind != PT_MECH_BEARING_FRICTION && !(normal_force(S, d) > 0.0)) S->mode[e] = M_FREE;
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

static void sim_free(sim *S)
{
    void *ptrs[] = {S->mode, S->branch, S->startf, S->startb, S->old_mode, S->rows, S->a, S->nul, S->pinv,
                    S->k, S->hm, S->ipiv, S->ipiv_h, S->svd_s, S->svd_scratch, S->svd_work, S->xe, S->thetae,
                    S->src_index, S->x, S->v, S->acc, S->lam, S->f, S->g, S->sigv, S->sigd, S->rv, S->ra, S->rp,
                    S->tau, S->lam_b, S->z, S->y};
    for (size_t i = 0; i < sizeof ptrs / sizeof *ptrs; i++) pt_free(ptrs[i]);
}

static int sim_alloc(sim *S, const pt_mech_model *m)
{
    memset(S, 0, sizeof *S);
    S->m = m;
    int n = m->n_nodes, ne = m->n_el, rm = m->n_rows_max + 1;
    S->n = n, S->ne = ne, S->rows_max = rm;
    S->n_src = m->n_speed_src;
    S->ny = 2 * n + S->n_src + 1;
    size_t nn = (size_t)(n > 0 ? n : 1), r1 = (size_t)rm, e1 = (size_t)(ne > 0 ? ne : 1);
    S->svd_lwork = pti_mech_svd_lwork((int)nn, (int)r1);
    S->mode = pt_calloc(e1, sizeof(int));
    S->branch = pt_calloc(e1, sizeof(int));
    S->startf = pt_calloc(e1, sizeof(int));
    S->startb = pt_calloc(e1, sizeof(int));
    S->old_mode = pt_calloc(e1, sizeof(int));
    S->src_index = pt_calloc(e1, sizeof(int));
    S->rows = pt_calloc(r1, sizeof *S->rows);
    S->a = pt_calloc(r1 * nn, sizeof(double));
    S->nul = pt_calloc(nn * nn, sizeof(double));
    S->pinv = pt_calloc(nn * r1, sizeof(double));
    S->k = pt_calloc(nn * nn, sizeof(double));
    S->hm = pt_calloc(nn * nn, sizeof(double));
    S->ipiv = pt_calloc(nn, sizeof(int));
    S->ipiv_h = pt_calloc(nn, sizeof(int));
    S->svd_s = pt_calloc(nn + r1, sizeof(double));
    S->svd_scratch = pt_calloc(r1 * nn + r1 * r1 + nn * nn, sizeof(double));
    S->svd_work = pt_calloc((size_t)S->svd_lwork, sizeof(double));
    S->xe = pt_calloc(nn, sizeof(double));
    S->thetae = pt_calloc((size_t)S->n_src + 1, sizeof(double));
    S->x = pt_calloc(nn, sizeof(double));
    S->v = pt_calloc(nn, sizeof(double));
    S->acc = pt_calloc(nn, sizeof(double));
    S->lam = pt_calloc(r1, sizeof(double));
    S->f = pt_calloc(nn, sizeof(double));
    S->g = pt_calloc(nn + (size_t)NEV * e1, sizeof(double));
    S->sigv = pt_calloc((size_t)m->n_sig + 1, sizeof(double));
    S->sigd = pt_calloc((size_t)m->n_sig + 1, sizeof(double));
    S->rv = pt_calloc(r1, sizeof(double));
    S->ra = pt_calloc(r1, sizeof(double));
    S->rp = pt_calloc(r1, sizeof(double));
    S->tau = pt_calloc(e1, sizeof(double));
    S->lam_b = pt_calloc(e1, sizeof(double));
    S->z = pt_calloc(nn + r1, sizeof(double));
    S->y = pt_calloc((size_t)S->ny, sizeof(double));
    void *ptrs[] = {S->mode, S->branch, S->startf, S->startb, S->old_mode, S->rows, S->a, S->nul, S->pinv,
                    S->k, S->hm, S->ipiv, S->ipiv_h, S->svd_s, S->svd_scratch, S->svd_work, S->xe, S->thetae,
                    S->src_index, S->x, S->v, S->acc, S->lam, S->f, S->g, S->sigv, S->sigd, S->rv, S->ra, S->rp,
                    S->tau, S->lam_b, S->z, S->y};
    for (size_t i = 0; i < sizeof ptrs / sizeof *ptrs; i++)
        if (!ptrs[i]) {
            sim_free(S);
            return 0;
        }
    int k = 0;
    for (int e = 0; e < ne; e++) S->src_index[e] = m->el[e].def.kind == PT_MECH_SPEED_SOURCE ? k++ : -1;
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
    o.method = PT_ODE_ADAMS;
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
    int *fired = pt_calloc((size_t)NEV * (size_t)S.ne + 1, sizeof *fired);
    pt_ode *ode = NULL;
    pt_status st = PT_OK;
    pt_mech_result res = {0};
    if (!vals || !ycur || !fired) {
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
    int max_events = opts->max_events > 0 ? opts->max_events : 100000;
    double t_break = pti_signals_next_break(m->sig, m->n_sig, 0.0);
    while (t < t_end) {
        double t_grid = k_out <= k_last ? (double)k_out * dt : t_end;
        if (t_grid > t_end) t_grid = t_end;
        double t_stop = t_break < t_end ? t_break : t_end;
        /* an output time within rounding of a break is that break */
        if (fabs(t_grid - t_stop) <= 1e-12 * (1.0 + t_stop)) t_grid = t_stop;
        double target = t_grid < t_stop ? t_grid : t_stop;
        pt_ode_set_stop_time(ode, t_stop, NULL);
        double tr = t;
        int ev = -1, dir = 0;
        st = pt_ode_advance(ode, target, &tr, ycur, &ev, &dir, diag);
        if (st != PT_OK) goto done;
        t = tr;
        memcpy(S.y, ycur, (size_t)S.ny * sizeof *ycur);
        int at_break = ev < 0 && t >= t_stop && t_stop < t_end;
        int at_grid = ev < 0 && t >= t_grid;
        if (ev >= 0 || at_break) {
            /* an event: left limit, transitions, right limit */
            if (++res.n_events > max_events) {
                st = pt_diag_fail_value(diag, PT_ERR_INFEASIBLE, "max_events",
                                        "too many events (chattering friction?)", t, NULL);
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
            if (at_grid || fabs(t - t_grid) <= 1e-12 * (1.0 + t)) k_out++;
            continue;
        }
        if (at_grid) {
            if (eval_at(&S, t, 0, ycur) != 0) {
                st = mode_fail(&S, -2, t);
                goto done;
            }
            if (record_row(&S, t, outs, n_out, vals, 0, record, user) != 0) goto stopped;
            k_out++;
        }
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
    sim_free(&S);
    return st;
}
