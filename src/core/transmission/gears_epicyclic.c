/* gears_epicyclic.c - planetary gear sets: the simple set and compound sets (MODELS.md 4.3).
 *
 * Simple set (sun s, ring r, carrier c, k = Z_r / Z_s), Willis: w_s - w_c = -k (w_r - w_c), i.e.
 *   w_s + k w_r - (1 + k) w_c = 0.
 * Steady and massless, the torques on the members from outside are T_s : T_r : T_c =
 * 1 : k : -(1 + k), so T_s w_s + T_r w_r + T_c w_c = 0 (no power is lost). With a mesh loss the
 * basic efficiency eta0 (the set with the carrier held, an ordinary train) is applied in the
 * direction the power flows in the carrier-fixed frame (H. W. Mueller, Epicyclic Drive Trains,
 * 1982; Pennestri and Freudenstein, ASME J. Mech. Des. 1993): the sun drives there when
 * T_s (w_s - w_c) > 0, then T_r = eta0 k T_s, else T_r = k T_s / eta0; the carrier balances,
 * T_c = -(T_s + T_r). The sign of T_s is the same under both laws for a given input torque, so
 * the direction is found by one test.
 * A double-pinion stage (sun - inner planet - outer planet - ring) turns the ring the other
 * way: w_s - k w_r + (k - 1) w_c = 0.
 *
 * Compound sets: shafts are the unknowns, each stage gives its Willis row and each applied
 * clutch (w_a - w_b = 0) or brake (w_a = 0) one row: A w = 0 (m rows, n shafts). A gear is a
 * proper one when the rows are independent (rank m) and leave exactly one free motion (n - m =
 * 1) in which the input turns; its null vector scaled to a unit input speed is the speed of
 * every shaft. The torques are the rows' Lagrange multipliers: every shaft is in equilibrium,
 *   A^T lambda + T_in e_in + T_out e_out = 0,
 * a square system in (lambda, T_out) for a proper gear. The null space and the rank come from
 * the mechanics engine's SVD (pti_mech_constraint_space), the torques from its LU.
 */
#include "../mechanics/mech_internal.h"
#include "pt/pt_gears.h"

#include <math.h>
#include <string.h>

static const char *const member_names[] = {"sun", "ring", "carrier"};

const char *pt_planet_member_name(int member) { return (unsigned)member < 3u ? member_names[member] : "none"; }

int pt_planet_member_parse(const char *name)
{
    for (int i = 0; name && i < 3; i++)
        if (strcmp(name, member_names[i]) == 0) return i;
    return -1;
}

pt_epicyclic_opts pt_epicyclic_opts_default(void)
{
    pt_epicyclic_opts o;
    memset(&o, 0, sizeof o);
    o.fixed = -1;
    o.input = -1;
    o.efficiency = 1.0;
    return o;
}

/* the Willis row of a stage: coefficients of w_s, w_r, w_c */
static void willis_row(pt_stage_kind kind, double k, double c[3])
{
    if (kind == PT_STAGE_DOUBLE_PINION) {
        c[0] = 1.0, c[1] = -k, c[2] = k - 1.0;
    } else {
        c[0] = 1.0, c[1] = k, c[2] = -(1.0 + k);
    }
}

/* a stage's torque column: the Willis row (dir 0, lossless) or with the mesh loss in direction dir
 * (+1 the sun drives in the carrier frame: ring coefficient x eta0; -1: / eta0); the carrier
 * balances the other two, so the column sums to 0 */
static void stage_torque_column(const pt_gearset_stage *sg, int dir, double c[3])
{
    willis_row(sg->kind, (double)sg->ring_teeth / sg->sun_teeth, c);
    if (dir == 0) return;
    c[1] = dir > 0 ? c[1] * sg->efficiency : c[1] / sg->efficiency;
    c[2] = -(1.0 + c[1]);
}

pt_status pt_epicyclic_solve(const pt_epicyclic_opts *o, pt_epicyclic_result *out, pt_diag *diag)
{
    memset(out, 0, sizeof *out);
    out->ratio = out->efficiency = NAN;
    out->ratio_input = out->ratio_output = -1;
    out->spacing_ok = -1;
    if (o->sun_teeth <= 0)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "sun_teeth", "must be positive", o->sun_teeth, "> 0");
    if (o->ring_teeth <= o->sun_teeth)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "ring_teeth", "the ring must have more teeth than the sun",
                                  o->ring_teeth, "> sun teeth");
    if (!(o->efficiency > 0.0 && o->efficiency <= 1.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "efficiency", "out of range", o->efficiency, "> 0 and <= 1");
    if (o->fixed < -1 || o->fixed > 2 || o->input < -1 || o->input > 2)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "member", "unknown member", "sun, ring or carrier");
    if (o->planets < 0)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "planets", "must be positive", o->planets, ">= 1");
    double k = (double)o->ring_teeth / o->sun_teeth;
    out->k = k;
    double w[3];
    int given[3], n_given = 0;
    for (int i = 0; i < 3; i++) {
        given[i] = o->speed_given[i] || i == o->fixed;
        w[i] = i == o->fixed ? 0.0 : o->speed_radps[i];
        if (o->speed_given[i] && i == o->fixed && o->speed_radps[i] != 0.0)
            return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, member_names[i], "a fixed member has speed 0",
                                      o->speed_radps[i], "0 or no speed");
        if (given[i] && !isfinite(w[i]))
            return pt_diag_fail(diag, PT_ERR_OUT_OF_RANGE, member_names[i], "speed not finite", "a number");
        n_given += given[i];
    }
    if (n_given != 2)
        return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "speeds", "the set has two degrees of freedom: give two speeds",
                                  n_given, "two of sun, ring, carrier (a fixed member counts)");
    if (!given[PT_SUN]) w[PT_SUN] = (1.0 + k) * w[PT_CARRIER] - k * w[PT_RING];
    if (!given[PT_RING]) w[PT_RING] = ((1.0 + k) * w[PT_CARRIER] - w[PT_SUN]) / k;
    if (!given[PT_CARRIER]) w[PT_CARRIER] = (w[PT_SUN] + k * w[PT_RING]) / (1.0 + k);
    memcpy(out->speed_radps, w, sizeof w);
    if (o->fixed >= 0) {
        int a = (o->fixed + 1) % 3, b = (o->fixed + 2) % 3;
        int in = o->input >= 0 && o->input != o->fixed ? o->input : o->speed_given[a] ? a : b;
        int ou = in == a ? b : a;
        out->ratio_input = in;
        out->ratio_output = ou;
        out->ratio = w[ou] != 0.0 ? w[in] / w[ou] : (double)NAN;
    }
    if (o->input >= 0) {
        double c[3];
        willis_row(PT_STAGE_SIMPLE, k, c);
        double rel_sun = w[PT_SUN] - w[PT_CARRIER];
        if (o->efficiency < 1.0 && rel_sun != 0.0) {
            /* sun driving in the carrier frame first; the sign of T_s decides */
            double kk = o->efficiency * k;
            double ca[3] = {1.0, kk, -(1.0 + kk)};
            double ts = o->input_torque_nm / ca[o->input];
            out->mesh_loss_sun_driving = ts * rel_sun > 0.0;
            if (!out->mesh_loss_sun_driving) kk = k / o->efficiency;
            c[1] = kk;
            c[2] = -(1.0 + kk);
        }
        double ts = o->input_torque_nm / c[o->input];
        double pin = 0.0, pout = 0.0;
        for (int i = 0; i < 3; i++) {
            out->torque_nm[i] = ts * c[i];
            out->power_w[i] = out->torque_nm[i] * w[i];
            if (out->power_w[i] > 0.0) pin += out->power_w[i];
            else pout -= out->power_w[i];
        }
        out->efficiency = pin > 0.0 ? pout / pin : (double)NAN;
    }
    out->planet_teeth = 0.5 * (o->ring_teeth - o->sun_teeth);
    out->planet_teeth_integral = (o->ring_teeth - o->sun_teeth) % 2 == 0;
    if (o->planets > 0) out->spacing_ok = (o->sun_teeth + o->ring_teeth) % o->planets == 0;
    return PT_OK;
}

/* ---- compound sets ------------------------------------------------------------------------ */

static pt_status fail_at(pt_diag *diag, pt_status st, const char *prefix, int i, const char *suffix, const char *reason,
                         const char *expected)
{
    pt_diag_fail(diag, st, NULL, reason, expected);
    pt_diag_set_field_index(diag, prefix, i, suffix);
    return st;
}

pt_status pt_gearset_validate(const pt_gearset_def *d, pt_diag *diag)
{
    int n = d->n_shafts;
    if (n < 2 || n > PT_GEARSET_MAX_SHAFTS)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "shafts", "shaft count out of range", n, "2 to 16");
    if (d->input_shaft < 0 || d->input_shaft >= n)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "input", "no such shaft", "a shaft of the set");
    if (d->output_shaft < 0 || d->output_shaft >= n || d->output_shaft == d->input_shaft)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "output", "no such shaft, or the input shaft",
                            "a shaft of the set other than the input");
    if (d->n_stages < 1 || d->n_stages > PT_GEARSET_MAX_STAGES)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "stages", "stage count out of range", d->n_stages, "1 to 8");
    for (int i = 0; i < d->n_stages; i++) {
        const pt_gearset_stage *s = &d->stages[i];
        if (s->sun_teeth <= 0) return fail_at(diag, PT_ERR_OUT_OF_RANGE, "stages", i, ".sun_teeth", "must be positive", "> 0");
        if (s->ring_teeth <= s->sun_teeth)
            return fail_at(diag, PT_ERR_OUT_OF_RANGE, "stages", i, ".ring_teeth", "the ring must have more teeth than the sun",
                           "> sun teeth");
        if (!(s->efficiency == 0.0 || (s->efficiency > 0.0 && s->efficiency <= 1.0)))
            return fail_at(diag, PT_ERR_OUT_OF_RANGE, "stages", i, ".efficiency", "the basic efficiency is out of range",
                           "> 0 and <= 1");
        if (s->kind != PT_STAGE_SIMPLE && s->kind != PT_STAGE_DOUBLE_PINION)
            return fail_at(diag, PT_ERR_INVALID_ARG, "stages", i, ".type", "unknown stage type", "simple or double_pinion");
        for (int j = 0; j < 3; j++) {
            if (s->shaft[j] < 0 || s->shaft[j] >= n)
                return fail_at(diag, PT_ERR_INVALID_ARG, "stages", i, ".shafts", "a member on no shaft of the set", NULL);
            for (int q = 0; q < j; q++)
                if (s->shaft[q] == s->shaft[j])
                    return fail_at(diag, PT_ERR_INVALID_ARG, "stages", i, ".shafts", "two members of a stage on one shaft",
                                   "three different shafts");
        }
    }
    if (d->n_elements < 0 || d->n_elements > PT_GEARSET_MAX_ELEMENTS)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "elements", "element count out of range", d->n_elements,
                                  "0 to 16");
    for (int i = 0; i < d->n_elements; i++) {
        const pt_gearset_element *e = &d->elements[i];
        if (e->shaft_a < 0 || e->shaft_a >= n || e->shaft_b < -1 || e->shaft_b >= n || e->shaft_b == e->shaft_a)
            return fail_at(diag, PT_ERR_INVALID_ARG, "elements", i, NULL, "must join two different shafts or a shaft to the case",
                           NULL);
    }
    if (d->n_gears < 1 || d->n_gears > PT_GEARSET_MAX_GEARS)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "gears", "gear count out of range", d->n_gears, "1 to 16");
    for (int g = 0; g < d->n_gears; g++)
        if (d->n_elements < 32 && (d->engaged[g] >> d->n_elements) != 0u)
            return fail_at(diag, PT_ERR_INVALID_ARG, "gears", g, NULL, "applies an element the set does not have", NULL);
    return PT_OK;
}

enum { GS_M_MAX = PT_GEARSET_MAX_STAGES + PT_GEARSET_MAX_ELEMENTS, GS_N_MAX = PT_GEARSET_MAX_SHAFTS, GS_WORK = 8192 };

pt_status pt_gearset_solve(const pt_gearset_def *d, int gear, double input_torque_nm, pt_gearset_gear *out, pt_diag *diag)
{
    memset(out, 0, sizeof *out);
    out->ratio = NAN;
    if (gear < 0 || gear >= d->n_gears)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "gear", "no such gear", gear, "0 to n_gears - 1");
    int n = d->n_shafts, m = 0;
    int row_element[GS_M_MAX]; /* element of each row, -1 - stage for a stage row */
    double a[GS_M_MAX * GS_N_MAX];
    memset(a, 0, sizeof a);
    for (int i = 0; i < d->n_stages; i++) {
        double c[3];
        willis_row(d->stages[i].kind, (double)d->stages[i].ring_teeth / d->stages[i].sun_teeth, c);
        row_element[m++] = -1 - i;
        for (int j = 0; j < 3; j++) a[(m - 1) + (size_t)d->stages[i].shaft[j] * GS_M_MAX] += c[j];
    }
    for (int e = 0; e < d->n_elements; e++) {
        if (!(d->engaged[gear] & (1u << e))) continue;
        row_element[m++] = e;
        a[(m - 1) + (size_t)d->elements[e].shaft_a * GS_M_MAX] = 1.0;
        if (d->elements[e].shaft_b >= 0) a[(m - 1) + (size_t)d->elements[e].shaft_b * GS_M_MAX] = -1.0;
    }
    /* A as an m x n column-major block for the SVD */
    double am[GS_M_MAX * GS_N_MAX];
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++) am[i + (size_t)j * m] = a[i + (size_t)j * GS_M_MAX];
    double s[GS_N_MAX], scratch[GS_M_MAX * GS_N_MAX + GS_M_MAX * GS_M_MAX + GS_N_MAX * GS_N_MAX], work[GS_WORK];
    double null_space[GS_N_MAX * GS_N_MAX], pinv[GS_N_MAX * GS_M_MAX];
    int lwork = pti_mech_svd_lwork(n, m);
    if (lwork > GS_WORK) lwork = GS_WORK;
    int rank = pti_mech_constraint_space(n, m, am, s, scratch, work, lwork, null_space, pinv);
    if (rank < 0) return pt_diag_fail(diag, PT_ERR_SOLVER, NULL, "singular value decomposition failed", NULL);
    if (rank < m || rank == n)
        return fail_at(diag, PT_ERR_INFEASIBLE, "gears", gear, NULL,
                       rank == n ? "over-determined: the applied elements lock the set"
                                 : "over-determined: dependent constraints (elements that fight each other)",
                       "one free motion");
    if (n - rank > 1)
        return fail_at(diag, PT_ERR_INFEASIBLE, "gears", gear, NULL,
                       "under-determined: the applied elements leave a shaft free", "one free motion");
    double vmax = 0.0;
    for (int i = 0; i < n; i++) vmax = fmax(vmax, fabs(null_space[i]));
    double vin = null_space[d->input_shaft];
    if (!(fabs(vin) > 1e-9 * vmax))
        return fail_at(diag, PT_ERR_INFEASIBLE, "gears", gear, NULL, "the input is held", "an input that can turn");
    for (int i = 0; i < n; i++) {
        double wv = null_space[i] / vin;
        out->shaft_speed[i] = fabs(wv) < 1e-12 ? 0.0 : wv;
    }
    double wout = out->shaft_speed[d->output_shaft];
    if (wout == 0.0) return fail_at(diag, PT_ERR_INFEASIBLE, "gears", gear, NULL, "the output is held", "an output that turns");
    out->ratio = 1.0 / wout;
    /* torques: [B^T | e_out] (n x n) [lambda; T_out] = -T_in e_in, B = A for a lossless set; a
     * lossy stage's row of B is its torque column c' = (1, c_r eta0^x, -(1 + c_r eta0^x)) (c_r the
     * Willis row's ring coefficient), the member torques -lambda c'. The directions x start from
     * the lossless solution and are iterated until they agree with the torques (a stage without
     * mesh power, w_s = w_c, or an input torque of 0, loses nothing). */
    int dir[PT_GEARSET_MAX_STAGES];
    for (int i = 0; i < d->n_stages; i++) dir[i] = 0; /* 0: lossless column */
    double rhs[GS_N_MAX];
    int settled = 0;
    for (int it = 0; it < 2 * PT_GEARSET_MAX_STAGES + 2 && !settled; it++) {
        double b[GS_N_MAX * GS_N_MAX];
        int ipiv[GS_N_MAX];
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < m; j++) b[i + (size_t)j * n] = a[j + (size_t)i * GS_M_MAX];
            b[i + (size_t)m * n] = i == d->output_shaft ? 1.0 : 0.0;
            rhs[i] = i == d->input_shaft ? -input_torque_nm : 0.0;
        }
        for (int j = 0; j < m; j++) {
            if (row_element[j] >= 0) continue;
            int st = -1 - row_element[j];
            double c[3];
            stage_torque_column(&d->stages[st], dir[st], c);
            for (int q = 0; q < 3; q++) b[d->stages[st].shaft[q] + (size_t)j * n] = c[q];
        }
        if (pti_mech_lu(n, b, ipiv) != 0)
            return fail_at(diag, PT_ERR_INFEASIBLE, "gears", gear, NULL, "the torques are not determined", NULL);
        pti_mech_lu_solve(n, b, ipiv, rhs);
        settled = 1;
        for (int j = 0; j < m; j++) {
            if (row_element[j] >= 0) continue;
            int st = -1 - row_element[j];
            const pt_gearset_stage *sg = &d->stages[st];
            double w_rel = out->shaft_speed[sg->shaft[PT_SUN]] - out->shaft_speed[sg->shaft[PT_CARRIER]];
            double p_sun = -rhs[j] * w_rel; /* the sun's torque -lambda times its carrier-frame speed */
            /* below 1e-12 of the input power (w_in = 1): no mesh power, rounding of a stage that
             * carries nothing (its sign would flip from one pass to the next) */
            double p_min = 1e-12 * fabs(input_torque_nm);
            int want = p_sun > p_min ? 1 : p_sun < -p_min ? -1 : 0;
            out->sun_driving[st] = want > 0 ? 1 : want < 0 ? 0 : -1;
            if (!(sg->efficiency > 0.0 && sg->efficiency < 1.0)) want = 0;
            if (want != dir[st]) {
                dir[st] = want;
                settled = 0;
            }
        }
    }
    if (!settled)
        return fail_at(diag, PT_ERR_INFEASIBLE, "gears", gear, NULL, "the power flow directions do not settle", NULL);
    for (int j = 0; j < m; j++) {
        if (row_element[j] >= 0) {
            out->element_torque_nm[row_element[j]] = rhs[j];
        } else {
            int st = -1 - row_element[j];
            double c[3];
            stage_torque_column(&d->stages[st], dir[st], c);
            for (int q = 0; q < 3; q++) out->member_torque_nm[st][q] = -rhs[j] * c[q];
        }
    }
    out->output_torque_nm = -rhs[m];
    /* input power T_in (w_in = 1), output power T_out w_out */
    out->efficiency = input_torque_nm != 0.0 ? out->output_torque_nm * wout / input_torque_nm : (double)NAN;
    return PT_OK;
}
