/* net.c - building a mechanics network: element and signal definitions, their checks,
 * connections between flanges, initial values, and the names of kinds, flanges and quantities.
 *
 * The net copies everything it is given (names into fixed buffers, tables into owned arrays),
 * so a caller's buffers may go away after each add. Checks here are those of one element or
 * signal alone (signs, tables, names); those of the whole network (connected flanges, massless
 * nodes, independent constraints, a consistent initial state) are made by pt_mech_model_create.
 * Every failure names "<element>.<file key>" in the diag field.
 */
#include "mech_internal.h"
#include "pt/pt_alloc.h"

#include <math.h>
#include <string.h>

/* ---- kinds ---------------------------------------------------------------------------------- */

typedef struct kind_info {
    const char *rot_name, *trans_name; /* file type names (NULL: the kind has no such domain) */
    pti_mech_class cls;
    unsigned flanges; /* bit f set: flange f exists */
} kind_info;

#define F_A 1u
#define F_B 2u
#define F_S 4u
static const kind_info kinds[PT_MECH_KIND_COUNT_] = {
    [PT_MECH_INERTIA] = {"inertia", NULL, PTI_CLASS_BODY, F_A | F_B},
    [PT_MECH_MASS] = {NULL, "mass", PTI_CLASS_BODY, F_A | F_B},
    [PT_MECH_SPRING] = {"spring", "translational_spring", PTI_CLASS_FORCE, F_A | F_B},
    [PT_MECH_DAMPER] = {"damper", "translational_damper", PTI_CLASS_FORCE, F_A | F_B},
    [PT_MECH_SPRING_DAMPER] = {"spring_damper", "translational_spring_damper", PTI_CLASS_FORCE, F_A | F_B},
    [PT_MECH_ELASTO_BACKLASH] = {"elasto_backlash", "translational_elasto_backlash", PTI_CLASS_FORCE, F_A | F_B},
    [PT_MECH_CLUTCH] = {"clutch", NULL, PTI_CLASS_FRICTION, F_A | F_B},
    [PT_MECH_BRAKE] = {"brake", "translational_brake", PTI_CLASS_FRICTION, F_A | F_B | F_S},
    [PT_MECH_BEARING_FRICTION] = {"bearing_friction", "friction", PTI_CLASS_FRICTION, F_A | F_B | F_S},
    [PT_MECH_ONE_WAY_CLUTCH] = {"one_way_clutch", NULL, PTI_CLASS_ONE_WAY, F_A | F_B},
    [PT_MECH_IDEAL_GEAR] = {"ideal_gear", NULL, PTI_CLASS_CONSTRAINT, F_A | F_B | F_S},
    [PT_MECH_LOSSY_GEAR] = {"lossy_gear", NULL, PTI_CLASS_LOSSY, F_A | F_B | F_S},
    [PT_MECH_PLANETARY] = {"planetary", NULL, PTI_CLASS_CONSTRAINT, F_A | F_B | F_S},
    [PT_MECH_ROLLING_WHEEL] = {"rolling_wheel", NULL, PTI_CLASS_CONSTRAINT, F_A | F_B},
    [PT_MECH_TORQUE_SOURCE] = {"torque_source", "force_source", PTI_CLASS_FORCE, F_A | F_S},
    [PT_MECH_SPEED_SOURCE] = {"speed_source", "velocity_source", PTI_CLASS_CONSTRAINT, F_A | F_S},
    [PT_MECH_QUADRATIC_LOAD] = {"quadratic_load", "quadratic_force", PTI_CLASS_FORCE, F_A | F_S},
    [PT_MECH_FIXED] = {"fixed", "translational_fixed", PTI_CLASS_CONSTRAINT, F_A},
    [PT_MECH_TORQUE_CONVERTER] = {"torque_converter", NULL, PTI_CLASS_FORCE, F_A | F_B},
};

pti_mech_class pti_mech_class_of(pt_mech_kind kind) { return kinds[kind].cls; }

int pti_mech_flange_valid(pt_mech_kind kind, int flange)
{
    return kind >= 0 && kind < PT_MECH_KIND_COUNT_ && flange >= 0 && flange < PT_MECH_MAX_FLANGES &&
           (kinds[kind].flanges >> flange & 1u);
}

int pt_mech_flange_count(pt_mech_kind kind)
{
    if (kind < 0 || kind >= PT_MECH_KIND_COUNT_) return 0;
    int n = 0;
    for (int f = 0; f < PT_MECH_MAX_FLANGES; f++) n += (int)(kinds[kind].flanges >> f & 1u);
    return n;
}

pt_status pt_mech_kind_from_name(const char *name, pt_mech_kind *kind, pt_mech_domain *domain)
{
    if (!name) return PT_ERR_INVALID_ARG;
    for (int k = 0; k < PT_MECH_KIND_COUNT_; k++) {
        if (kinds[k].rot_name && strcmp(kinds[k].rot_name, name) == 0) {
            if (kind) *kind = (pt_mech_kind)k;
            if (domain) *domain = PT_MECH_ROTATIONAL;
            return PT_OK;
        }
        if (kinds[k].trans_name && strcmp(kinds[k].trans_name, name) == 0) {
            if (kind) *kind = (pt_mech_kind)k;
            if (domain) *domain = PT_MECH_TRANSLATIONAL;
            return PT_OK;
        }
    }
    return PT_ERR_UNKNOWN_KEY;
}

const char *pt_mech_kind_name(pt_mech_kind kind, pt_mech_domain domain)
{
    if (kind < 0 || kind >= PT_MECH_KIND_COUNT_) return "unknown";
    const char *n = domain == PT_MECH_TRANSLATIONAL ? kinds[kind].trans_name : kinds[kind].rot_name;
    return n ? n : (kinds[kind].rot_name ? kinds[kind].rot_name : kinds[kind].trans_name);
}

pt_status pt_mech_flange_from_name(pt_mech_kind kind, const char *name, int *flange)
{
    if (!name || kind < 0 || kind >= PT_MECH_KIND_COUNT_) return PT_ERR_INVALID_ARG;
    int f = -1;
    if (kind == PT_MECH_PLANETARY) {
        f = strcmp(name, "sun") == 0 ? PT_MECH_SUN : strcmp(name, "carrier") == 0 ? PT_MECH_CARRIER
            : strcmp(name, "ring") == 0 ? PT_MECH_RING : -1;
    } else if (kind == PT_MECH_ROLLING_WHEEL) {
        f = strcmp(name, "flange_r") == 0 ? PT_MECH_FLANGE_ROT : strcmp(name, "flange_t") == 0 ? PT_MECH_FLANGE_TRANS : -1;
    } else if (strcmp(name, "flange_a") == 0) {
        f = PT_MECH_FLANGE_A;
    } else if (strcmp(name, "flange_b") == 0) {
        f = PT_MECH_FLANGE_B;
    } else if (strcmp(name, "support") == 0) {
        f = PT_MECH_SUPPORT;
    } else if (strcmp(name, "flange") == 0 && !(kinds[kind].flanges & F_B)) {
        f = PT_MECH_FLANGE_A;
    }
    if (f < 0 || !pti_mech_flange_valid(kind, f)) return PT_ERR_UNKNOWN_KEY;
    if (flange) *flange = f;
    return PT_OK;
}

pt_mech_element_def pt_mech_element_def_default(pt_mech_kind kind)
{
    pt_mech_element_def d;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    d.domain = kind == PT_MECH_MASS ? PT_MECH_TRANSLATIONAL : PT_MECH_ROTATIONAL;
    d.signal = -1;
    d.cgeo = 1.0;
    d.peak = 1.0;
    d.eta1 = d.eta2 = 1.0;
    d.ratio = 1.0;
    d.radius_m = 1.0;
    d.w_nominal = 1.0;
    d.n_table = 1;
    d.table_speed[0] = 0.0;
    d.table_value[0] = 1.0;
    d.table_torque_ratio[0] = 1.0;
    return d;
}

/* ---- quantities ----------------------------------------------------------------------------- */

static const char *const q_rot[PT_MECH_Q_COUNT_] = {"phi", "w", "a", "phi_rel", "w_rel", "tau", "mode",
                                                   "startForward", "startBackward", "stuck", "tau_loss"};
static const char *const q_trans[PT_MECH_Q_COUNT_] = {"s", "v", "a", "s_rel", "v_rel", "f", "mode",
                                                     "startForward", "startBackward", "stuck", "f_loss"};

const char *pti_mech_quantity_name(pt_mech_quantity q, pt_mech_domain d)
{
    if (q < 0 || q >= PT_MECH_Q_COUNT_) return "?";
    return d == PT_MECH_TRANSLATIONAL ? q_trans[q] : q_rot[q];
}

const char *pti_mech_key(const pt_mech_element_def *def, const char *rot_key, const char *trans_key)
{
    return def->domain == PT_MECH_TRANSLATIONAL ? trans_key : rot_key;
}

int pti_mech_has_quantity(const pt_mech_element_def *def, pt_mech_quantity q)
{
    pt_mech_kind k = def->kind;
    pti_mech_class c = kinds[k].cls;
    switch (q) {
    case PT_MECH_Q_PHI:
    case PT_MECH_Q_W:
    case PT_MECH_Q_A:
        /* the absolute motion of the element's (first) flange */
        return c == PTI_CLASS_BODY || k == PT_MECH_BRAKE || k == PT_MECH_BEARING_FRICTION ||
               k == PT_MECH_TORQUE_SOURCE || k == PT_MECH_SPEED_SOURCE || k == PT_MECH_QUADRATIC_LOAD;
    case PT_MECH_Q_PHI_REL:
    case PT_MECH_Q_W_REL:
        return c == PTI_CLASS_FORCE || c == PTI_CLASS_FRICTION || c == PTI_CLASS_ONE_WAY ||
               k == PT_MECH_SPEED_SOURCE;
    case PT_MECH_Q_TAU:
        return c != PTI_CLASS_BODY && k != PT_MECH_FIXED;
    case PT_MECH_Q_MODE:
        return c == PTI_CLASS_FRICTION || c == PTI_CLASS_LOSSY || k == PT_MECH_ELASTO_BACKLASH ||
               (k == PT_MECH_MASS && def->s_min_m < def->s_max_m);
    case PT_MECH_Q_START_FORWARD:
    case PT_MECH_Q_START_BACKWARD:
        return c == PTI_CLASS_FRICTION;
    case PT_MECH_Q_STUCK:
        return c == PTI_CLASS_ONE_WAY;
    case PT_MECH_Q_TAU_LOSS:
        return c == PTI_CLASS_LOSSY;
    default:
        return 0;
    }
}

pt_status pti_mech_output_lookup(const pti_mech_el *el, int n_el, const char *name, pt_mech_output *out,
                                 pt_diag *diag)
{
    const char *dot = name ? strrchr(name, '.') : NULL;
    if (!dot || dot == name || !dot[1]) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, name ? name : "", "an output is element.quantity", "J1.w");
        return PT_ERR_INVALID_ARG;
    }
    size_t ne = (size_t)(dot - name);
    for (int e = 0; e < n_el; e++) {
        if (strlen(el[e].name) != ne || strncmp(el[e].name, name, ne) != 0) continue;
        for (int q = 0; q < PT_MECH_Q_COUNT_; q++) {
            if (strcmp(pti_mech_quantity_name((pt_mech_quantity)q, el[e].def.domain), dot + 1) != 0) continue;
            if (!pti_mech_has_quantity(&el[e].def, (pt_mech_quantity)q)) break;
            if (out) {
                out->element = e;
                out->quantity = (pt_mech_quantity)q;
            }
            return PT_OK;
        }
        pt_diag_fail(diag, PT_ERR_UNKNOWN_KEY, name, "the element has no such quantity", NULL);
        pt_diag_set_got_text(diag, dot + 1);
        return PT_ERR_UNKNOWN_KEY;
    }
    pt_diag_fail(diag, PT_ERR_UNKNOWN_KEY, name, "no element of that name", NULL);
    return PT_ERR_UNKNOWN_KEY;
}

pt_status pt_mech_net_output(const pt_mech_net *net, const char *name, pt_mech_output *out, pt_diag *diag)
{
    if (!net) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "net", "must not be NULL", NULL);
    return pti_mech_output_lookup(net->el, net->n_el, name, out, diag);
}

/* ---- the net -------------------------------------------------------------------------------- */

pt_status pt_mech_net_create(pt_mech_net **out, pt_diag *diag)
{
    if (!out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "out", "must not be NULL", NULL);
    *out = pt_calloc(1, sizeof **out);
    return *out ? PT_OK : pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
}

void pt_mech_net_destroy(pt_mech_net *net)
{
    if (!net) return;
    for (int i = 0; i < net->n_sig; i++) {
        pt_free(net->sig[i].t);
        pt_free(net->sig[i].y);
    }
    pt_free(net->sig);
    pt_free(net->el);
    pt_free(net->conn);
    pt_free(net->init);
    pt_free(net);
}

/* grows an array of elements of size sz to hold n + 1 */
static int grow(void **arr, int *cap, int n, size_t sz)
{
    if (n < *cap) return 1;
    int nc = *cap ? 2 * *cap : 8;
    void *p = pt_realloc(*arr, (size_t)nc * sz);
    if (!p) return 0;
    *arr = p;
    *cap = nc;
    return 1;
}

static int valid_name(const char *s)
{
    if (!s || !*s || strlen(s) >= PTI_MECH_NAME_MAX) return 0;
    if (!((s[0] >= 'A' && s[0] <= 'Z') || (s[0] >= 'a' && s[0] <= 'z') || s[0] == '_')) return 0;
    for (const char *p = s; *p; p++)
        if (!((*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') || *p == '_' ||
              *p == '.'))
            return 0;
    return 1;
}

pt_status pt_mech_add_signal(pt_mech_net *net, const pt_signal_def *def, int *index, pt_diag *diag)
{
    if (!net || !def) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "signal", "must not be NULL", NULL);
    char name[PTI_MECH_NAME_MAX] = "signal";
    if (def->name && *def->name) {
        if (!valid_name(def->name)) {
            pt_diag_fail(diag, PT_ERR_INVALID_ARG, "name", "a signal name is a letter or _ then letters, "
                         "digits, _ (at most 63)", "[A-Za-z_][A-Za-z0-9_.]*");
            pt_diag_set_got_text(diag, def->name);
            return PT_ERR_INVALID_ARG;
        }
        memcpy(name, def->name, strlen(def->name) + 1);
    } else {
        /* "signal<k>" */
        char digits[16];
        int nd = 0, v = net->n_sig, p = 6;
        do digits[nd++] = (char)('0' + v % 10), v /= 10;
        while (v && nd < 15);
        while (nd) name[p++] = digits[--nd];
        name[p] = '\0';
    }
    PTI_MECH_CHECK(pti_signal_check(def, net->n_sig, name, diag));
    if (!grow((void **)&net->sig, &net->cap_sig, net->n_sig, sizeof *net->sig))
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    pti_signal *s = &net->sig[net->n_sig];
    memset(s, 0, sizeof *s);
    s->def = *def;
    size_t nl = strlen(name);
    if (nl >= PTI_MECH_NAME_MAX) nl = PTI_MECH_NAME_MAX - 1;
    memcpy(s->name, name, nl);
    s->name[nl] = '\0';
    if (def->kind == PT_SIGNAL_TABLE) {
        s->t = pt_malloc((size_t)def->n_points * sizeof *s->t);
        s->y = pt_malloc((size_t)def->n_points * sizeof *s->y);
        if (!s->t || !s->y) {
            pt_free(s->t);
            pt_free(s->y);
            return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        }
        memcpy(s->t, def->table_t_s, (size_t)def->n_points * sizeof *s->t);
        memcpy(s->y, def->table_y, (size_t)def->n_points * sizeof *s->y);
    }
    s->def.table_t_s = s->t;
    s->def.table_y = s->y;
    if (index) *index = net->n_sig;
    net->n_sig++;
    return PT_OK;
}

/* the element checks: each parameter its sign, with the file key */
static pt_status need(int ok, pt_diag *diag, const char *el, const char *key, pt_status st, const char *reason,
                      const char *expected, double got)
{
    if (ok) return PT_OK;
    pt_diag_fail_value(diag, st, key, reason, got, expected);
    pt_diag_prefix_field(diag, el);
    return st;
}

static pt_status check_table(const pt_mech_element_def *d, const char *key, pt_diag *diag)
{
    if (d->n_table < 1 || d->n_table > PT_MECH_MAX_TABLE)
        return need(0, diag, d->name, key, PT_ERR_SIZE, "needs 1 to 64 rows", "1..64", (double)d->n_table);
    for (int i = 0; i < d->n_table; i++) {
        const char *why = NULL, *exp = NULL;
        pt_status st = PT_OK;
        double got = 0.0;
        if (!isfinite(d->table_speed[i]) || !isfinite(d->table_value[i])) {
            st = PT_ERR_NOT_FINITE, why = "must be finite", exp = "finite";
            got = isfinite(d->table_speed[i]) ? d->table_value[i] : d->table_speed[i];
        } else if (i == 0 && d->table_speed[0] < 0.0) {
            st = PT_ERR_OUT_OF_RANGE, why = "the first speed must be >= 0", exp = ">= 0", got = d->table_speed[0];
        } else if (i > 0 && !(d->table_speed[i] > d->table_speed[i - 1])) {
            st = PT_ERR_NOT_MONOTONIC, why = "speeds must be strictly increasing", exp = "strictly increasing";
            got = d->table_speed[i];
        } else if (d->table_value[i] < 0.0) {
            st = PT_ERR_OUT_OF_RANGE, why = "must not be negative", exp = ">= 0", got = d->table_value[i];
        }
        if (st != PT_OK) {
            pt_diag_fail_value(diag, st, "", why, got, exp);
            pt_diag_set_field_index(diag, key, i, "");
            pt_diag_prefix_field(diag, d->name);
            return st;
        }
    }
    return PT_OK;
}

/* the converter's characteristic: rows "characteristic[i]" (speed ratio, K, TR) */
static pt_status converter_row_fail(const pt_mech_element_def *d, pt_status st, int i, const char *why, double got,
                                    const char *exp, pt_diag *diag)
{
    pt_diag_fail_value(diag, st, "", why, got, exp);
    pt_diag_set_field_index(diag, "characteristic", i, "");
    pt_diag_prefix_field(diag, d->name);
    return st;
}

static pt_status check_converter(const pt_mech_element_def *d, pt_diag *diag)
{
    if (d->n_table < 2 || d->n_table > PT_MECH_MAX_TABLE)
        return need(0, diag, d->name, "characteristic", PT_ERR_SIZE, "needs 2 to 64 rows", "2 to 64 rows",
                    (double)d->n_table);
    for (int i = 0; i < d->n_table; i++) {
        double sr = d->table_speed[i], k = d->table_value[i], tr = d->table_torque_ratio[i];
        if (!isfinite(sr) || !isfinite(k) || !isfinite(tr))
            return converter_row_fail(d, PT_ERR_NOT_FINITE, i, "must be finite", !isfinite(sr) ? sr : !isfinite(k) ? k : tr,
                                      "finite", diag);
        if (i == 0 && sr < 0.0)
            return converter_row_fail(d, PT_ERR_OUT_OF_RANGE, i, "the first speed ratio must be >= 0", sr, ">= 0", diag);
        if (i > 0 && !(sr > d->table_speed[i - 1]))
            return converter_row_fail(d, PT_ERR_NOT_MONOTONIC, i, "speed ratios must be strictly increasing", sr,
                                      "strictly increasing", diag);
        if (sr > 1.0)
            return converter_row_fail(d, PT_ERR_OUT_OF_RANGE, i, "a speed ratio is at most 1", sr, "<= 1", diag);
        if (!(k > 0.0))
            return converter_row_fail(d, PT_ERR_OUT_OF_RANGE, i, "the capacity factor must be positive", k, "> 0", diag);
        if (!(tr > 0.0))
            return converter_row_fail(d, PT_ERR_OUT_OF_RANGE, i, "the torque ratio must be positive", tr, "> 0", diag);
    }
    return PT_OK;
}

static pt_status check_element(const pt_mech_element_def *d, int n_sig, pt_diag *diag)
{
    const char *n = d->name;
    pti_mech_class c = kinds[d->kind].cls;
    int trans = d->domain == PT_MECH_TRANSLATIONAL;
    const double all[] = {d->inertia_kgm2, d->mass_kg, d->stiffness, d->damping, d->backlash, d->ratio,
                          d->radius_m, d->fn_max_n, d->cgeo, d->peak, d->f_coulomb, d->f_stribeck, d->fexp,
                          d->f_prop, d->eta1, d->eta2, d->tau_bf1_nm, d->tau_bf2_nm, d->tau_nominal,
                          d->w_nominal, d->s_min_m, d->s_max_m, d->fixed_position};
    for (size_t i = 0; i < sizeof all / sizeof *all; i++)
        if (!isfinite(all[i])) return need(0, diag, n, "", PT_ERR_NOT_FINITE, "parameters must be finite", "finite", all[i]);
    switch (d->kind) {
    case PT_MECH_INERTIA:
        return need(d->inertia_kgm2 >= 0.0, diag, n, "inertia_kgm2", PT_ERR_OUT_OF_RANGE, "must not be negative",
                    ">= 0", d->inertia_kgm2);
    case PT_MECH_MASS:
        PTI_MECH_CHECK(need(d->mass_kg >= 0.0, diag, n, "mass_kg", PT_ERR_OUT_OF_RANGE, "must not be negative",
                            ">= 0", d->mass_kg));
        return need(d->s_min_m <= d->s_max_m, diag, n, "s_max_m", PT_ERR_OUT_OF_RANGE,
                    "the upper end stop lies below the lower one", ">= s_min_m", d->s_max_m);
    case PT_MECH_SPRING:
    case PT_MECH_DAMPER:
    case PT_MECH_SPRING_DAMPER:
    case PT_MECH_ELASTO_BACKLASH:
        PTI_MECH_CHECK(need(d->stiffness >= 0.0, diag, n, trans ? "stiffness_n_per_m" : "stiffness_nm_per_rad",
                            PT_ERR_OUT_OF_RANGE, "must not be negative", ">= 0", d->stiffness));
        PTI_MECH_CHECK(need(d->damping >= 0.0, diag, n, trans ? "damping_ns_per_m" : "damping_nms_per_rad",
                            PT_ERR_OUT_OF_RANGE, "must not be negative", ">= 0", d->damping));
        return need(d->backlash >= 0.0, diag, n, trans ? "backlash_m" : "backlash_rad", PT_ERR_OUT_OF_RANGE,
                    "must not be negative", ">= 0", d->backlash);
    case PT_MECH_IDEAL_GEAR:
        return need(d->ratio != 0.0, diag, n, "ratio", PT_ERR_OUT_OF_RANGE, "must not be zero", "!= 0", d->ratio);
    case PT_MECH_LOSSY_GEAR:
        PTI_MECH_CHECK(need(d->ratio != 0.0, diag, n, "ratio", PT_ERR_OUT_OF_RANGE, "must not be zero", "!= 0",
                            d->ratio));
        PTI_MECH_CHECK(need(d->eta1 > 0.0 && d->eta1 <= 1.0, diag, n, "eta1", PT_ERR_OUT_OF_RANGE,
                            "out of range", "0 < eta1 <= 1", d->eta1));
        PTI_MECH_CHECK(need(d->eta2 > 0.0 && d->eta2 <= 1.0, diag, n, "eta2", PT_ERR_OUT_OF_RANGE,
                            "out of range", "0 < eta2 <= 1", d->eta2));
        PTI_MECH_CHECK(need(d->tau_bf1_nm >= 0.0, diag, n, "tau_bf1_nm", PT_ERR_OUT_OF_RANGE,
                            "must not be negative", ">= 0", d->tau_bf1_nm));
        return need(d->tau_bf2_nm >= 0.0, diag, n, "tau_bf2_nm", PT_ERR_OUT_OF_RANGE, "must not be negative",
                    ">= 0", d->tau_bf2_nm);
    case PT_MECH_PLANETARY:
        return need(d->ratio > 0.0, diag, n, "ratio", PT_ERR_OUT_OF_RANGE, "must be positive (ring / sun teeth)",
                    "> 0", d->ratio);
    case PT_MECH_ROLLING_WHEEL:
        return need(d->radius_m > 0.0, diag, n, "radius_m", PT_ERR_OUT_OF_RANGE, "must be positive", "> 0",
                    d->radius_m);
    case PT_MECH_TORQUE_SOURCE:
        PTI_MECH_CHECK(need(d->signal >= 0 && d->signal < n_sig, diag, n, "input", PT_ERR_MISSING,
                            "needs an input signal", "a signal", (double)d->signal));
        return check_table(d, "speed_table", diag);
    case PT_MECH_SPEED_SOURCE:
        return need(d->signal >= 0 && d->signal < n_sig, diag, n, "input", PT_ERR_MISSING,
                    "needs an input signal", "a signal", (double)d->signal);
    case PT_MECH_TORQUE_CONVERTER:
        return check_converter(d, diag);
    case PT_MECH_QUADRATIC_LOAD:
        return need(d->w_nominal > 0.0, diag, n, trans ? "v_nominal_mps" : "w_nominal_radps", PT_ERR_OUT_OF_RANGE,
                    "must be positive", "> 0", d->w_nominal);
    default:
        break;
    }
    if (c == PTI_CLASS_FRICTION || c == PTI_CLASS_ONE_WAY) {
        int bearing = d->kind == PT_MECH_BEARING_FRICTION;
        PTI_MECH_CHECK(need(d->peak >= 1.0, diag, n, "peak", PT_ERR_OUT_OF_RANGE, "must be at least 1", ">= 1",
                            d->peak));
        if (!bearing) {
            PTI_MECH_CHECK(need(d->fn_max_n >= 0.0, diag, n, "fn_max_n", PT_ERR_OUT_OF_RANGE,
                                "must not be negative", ">= 0", d->fn_max_n));
            PTI_MECH_CHECK(need(d->cgeo > 0.0, diag, n, trans ? "cgeo" : "cgeo_m", PT_ERR_OUT_OF_RANGE,
                                "must be positive", "> 0", d->cgeo));
            PTI_MECH_CHECK(need(d->signal >= -1 && d->signal < n_sig, diag, n, "input", PT_ERR_INVALID_ARG,
                                "unknown signal", "a signal", (double)d->signal));
        }
        if (bearing && d->stribeck) {
            PTI_MECH_CHECK(need(d->f_coulomb >= 0.0, diag, n, trans ? "f_coulomb_n" : "tau_coulomb_nm",
                                PT_ERR_OUT_OF_RANGE, "must not be negative", ">= 0", d->f_coulomb));
            PTI_MECH_CHECK(need(d->f_stribeck >= 0.0, diag, n, trans ? "f_stribeck_n" : "tau_stribeck_nm",
                                PT_ERR_OUT_OF_RANGE, "must not be negative", ">= 0", d->f_stribeck));
            PTI_MECH_CHECK(need(d->fexp >= 0.0, diag, n, trans ? "fexp_s_per_m" : "fexp_s_per_rad",
                                PT_ERR_OUT_OF_RANGE, "must not be negative", ">= 0", d->fexp));
            return need(d->f_prop >= 0.0, diag, n, trans ? "f_prop_ns_per_m" : "tau_prop_nms_per_rad",
                        PT_ERR_OUT_OF_RANGE, "must not be negative", ">= 0", d->f_prop);
        }
        const char *key = bearing ? (trans ? "f_table_n" : "tau_table_nm") : "mu_table";
        return check_table(d, key, diag);
    }
    return PT_OK;
}

pt_status pt_mech_add_element(pt_mech_net *net, const pt_mech_element_def *def, int *index, pt_diag *diag)
{
    if (!net || !def) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "element", "must not be NULL", NULL);
    if (def->kind < 0 || def->kind >= PT_MECH_KIND_COUNT_)
        return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, def->name ? def->name : "", "unknown element kind",
                                  (double)def->kind, NULL);
    if (!valid_name(def->name) || strchr(def->name, '.')) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, "name", "an element name is a letter or _ then letters, digits, _ "
                     "(at most 63)", "[A-Za-z_][A-Za-z0-9_]*");
        if (def->name) pt_diag_set_got_text(diag, def->name);
        return PT_ERR_INVALID_ARG;
    }
    for (int e = 0; e < net->n_el; e++)
        if (strcmp(net->el[e].name, def->name) == 0)
            return pt_diag_fail(diag, PT_ERR_INVALID_ARG, def->name, "two elements have this name", "unique names");
    const kind_info *ki = &kinds[def->kind];
    if ((def->domain == PT_MECH_TRANSLATIONAL && !ki->trans_name) ||
        (def->domain == PT_MECH_ROTATIONAL && !ki->rot_name) ||
        (def->domain != PT_MECH_ROTATIONAL && def->domain != PT_MECH_TRANSLATIONAL))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, def->name, "the element kind has no such domain", NULL);
    PTI_MECH_CHECK(check_element(def, net->n_sig, diag));
    if (!grow((void **)&net->el, &net->cap_el, net->n_el, sizeof *net->el))
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    pti_mech_el *e = &net->el[net->n_el];
    e->def = *def;
    memcpy(e->name, def->name, strlen(def->name) + 1);
    e->def.name = NULL; /* re-pointed at the copy when the array stops moving (model create) */
    if (index) *index = net->n_el;
    net->n_el++;
    return PT_OK;
}

static pt_mech_domain flange_domain(const pt_mech_element_def *d, int f)
{
    if (d->kind == PT_MECH_ROLLING_WHEEL) return f == PT_MECH_FLANGE_TRANS ? PT_MECH_TRANSLATIONAL : PT_MECH_ROTATIONAL;
    return d->domain;
}

pt_status pt_mech_connect(pt_mech_net *net, int a, int fa, int b, int fb, pt_diag *diag)
{
    if (!net) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "net", "must not be NULL", NULL);
    if (a < 0 || a >= net->n_el || b < 0 || b >= net->n_el)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "connection", "unknown element", NULL);
    const char *na = net->el[a].name, *nb = net->el[b].name;
    if (!pti_mech_flange_valid(net->el[a].def.kind, fa))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, na, "the element has no such flange", NULL);
    if (!pti_mech_flange_valid(net->el[b].def.kind, fb))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, nb, "the element has no such flange", NULL);
    if (a == b && fa == fb)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, na, "a flange is connected to itself", NULL);
    if (flange_domain(&net->el[a].def, fa) != flange_domain(&net->el[b].def, fb))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, nb,
                            "connects a rotational flange to a translational one (use a rolling_wheel)", NULL);
    for (int i = 0; i < net->n_conn; i++) {
        const pti_mech_conn *c = &net->conn[i];
        if ((c->a == a && c->fa == fa && c->b == b && c->fb == fb) ||
            (c->a == b && c->fa == fb && c->b == a && c->fb == fa))
            return pt_diag_fail(diag, PT_ERR_INVALID_ARG, na, "the same two flanges are connected twice", NULL);
    }
    if (!grow((void **)&net->conn, &net->cap_conn, net->n_conn, sizeof *net->conn))
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    net->conn[net->n_conn++] = (pti_mech_conn){a, fa, b, fb};
    return PT_OK;
}

pt_status pt_mech_set_initial(pt_mech_net *net, int element, pt_mech_quantity q, double value, pt_diag *diag)
{
    if (!net || element < 0 || element >= net->n_el)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "initial", "unknown element", NULL);
    const pt_mech_element_def *d = &net->el[element].def;
    const char *n = net->el[element].name;
    int body = kinds[d->kind].cls == PTI_CLASS_BODY;
    int rel = pti_mech_has_quantity(d, PT_MECH_Q_PHI_REL);
    int ok = ((q == PT_MECH_Q_PHI || q == PT_MECH_Q_W) && body) ||
             ((q == PT_MECH_Q_PHI_REL || q == PT_MECH_Q_W_REL) && rel && d->kind != PT_MECH_SPEED_SOURCE);
    if (!ok) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, n, "not an initial state of this element",
                     body ? "phi/w (s/v)" : rel ? "phi_rel/w_rel (s_rel/v_rel)" : "none");
        return PT_ERR_INVALID_ARG;
    }
    if (!isfinite(value)) {
        pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, pti_mech_quantity_name(q, d->domain), "must be finite", value,
                           "finite");
        pt_diag_prefix_field(diag, n);
        return PT_ERR_NOT_FINITE;
    }
    for (int i = 0; i < net->n_init; i++)
        if (net->init[i].element == element && net->init[i].quantity == q) {
            net->init[i].value = value;
            return PT_OK;
        }
    if (!grow((void **)&net->init, &net->cap_init, net->n_init, sizeof *net->init))
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    net->init[net->n_init++] = (pti_mech_init){element, q, value};
    return PT_OK;
}
