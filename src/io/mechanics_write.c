/* mechanics_write.c - a mechanics network written as a model file (pt_mechanics_write.h; the
 * format of docs/mechanics.md, which mechanics_yaml.c reads). Every key is written with the
 * unit-carrying name of the element's domain; numbers with 17 significant digits, so the file
 * reads back into the same bits. Only the struct fields of the net are read (mech_internal.h);
 * names of kinds and flanges come from the engine's public look-ups.
 */
#include "pt/pt_mechanics_write.h"

#include "../core/mechanics/mech_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_io.h"

#include <stdio.h>
#include <string.h>

pt_mech_write_opts pt_mech_write_opts_default(void)
{
    pt_mech_write_opts o;
    memset(&o, 0, sizeof o);
    return o;
}

static int is_identifier(const char *s)
{
    if (!s || !*s || (*s >= '0' && *s <= '9')) return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') || *s == '_')) return 0;
    return 1;
}

/* the file name of signal i: its own when an identifier no element or earlier signal uses */
static void signal_name(const pt_mech_net *net, int i, char *buf, size_t cap)
{
    const char *n = net->sig[i].name;
    int ok = is_identifier(n) && strncmp(n, "signal_", 7) != 0;
    for (int j = 0; ok && j < i; j++) ok = strcmp(net->sig[j].name, n) != 0;
    if (ok)
        snprintf(buf, cap, "%s", n);
    else
        snprintf(buf, cap, "signal_%d", i);
}

/* "key: value" with the separator before it */
static void num(pt_strbuf *sb, int *first, const char *key, double v)
{
    pt_strbuf_printf(sb, "%s%s: %.17g", *first ? "" : ", ", key, v);
    *first = 0;
}

static void rows(pt_strbuf *sb, int *first, const char *key, const double *x, const double *y, int n)
{
    pt_strbuf_printf(sb, "%s%s: [", *first ? "" : ", ", key);
    for (int i = 0; i < n; i++) pt_strbuf_printf(sb, "%s[%.17g, %.17g]", i ? ", " : "", x[i], y[i]);
    pt_strbuf_append(sb, "]");
    *first = 0;
}

static void write_signal(const pt_mech_net *net, int i, pt_strbuf *sb)
{
    static const char *const kinds[] = {"constant", "step", "ramp", "sine", "pulse", "table", "sum", "product"};
    static const char *const extrap[] = {"hold", "linear", "periodic"};
    const pti_signal *s = &net->sig[i];
    const pt_signal_def *d = &s->def;
    char name[PTI_MECH_NAME_MAX + 16];
    signal_name(net, i, name, sizeof name);
    pt_strbuf_printf(sb, "  %s: {type: %s", name, kinds[d->kind]);
    int first = 0;
    if (d->kind == PT_SIGNAL_CONSTANT) {
        num(sb, &first, "value", d->offset);
    } else if (d->offset != 0.0) {
        num(sb, &first, "offset", d->offset);
    }
    if (d->start_s != 0.0 && d->kind != PT_SIGNAL_CONSTANT) num(sb, &first, "start_s", d->start_s);
    switch (d->kind) {
    case PT_SIGNAL_STEP: num(sb, &first, "height", d->height); break;
    case PT_SIGNAL_RAMP:
        num(sb, &first, "height", d->height);
        num(sb, &first, "duration_s", d->duration_s);
        break;
    case PT_SIGNAL_SINE:
        num(sb, &first, "amplitude", d->amplitude);
        num(sb, &first, "freq_hz", d->freq_hz);
        num(sb, &first, "phase_rad", d->phase_rad);
        break;
    case PT_SIGNAL_PULSE:
        num(sb, &first, "amplitude", d->amplitude);
        num(sb, &first, "width_pct", d->width_pct);
        num(sb, &first, "period_s", d->period_s);
        break;
    case PT_SIGNAL_TABLE:
        rows(sb, &first, "points", s->t, s->y, d->n_points);
        pt_strbuf_printf(sb, ", extrapolation: %s", extrap[d->extrapolation]);
        break;
    case PT_SIGNAL_SUM:
    case PT_SIGNAL_PRODUCT:
        pt_strbuf_append(sb, ", terms: [");
        for (int k = 0; k < d->n_terms; k++) {
            char tn[PTI_MECH_NAME_MAX + 16];
            signal_name(net, d->terms[k], tn, sizeof tn);
            pt_strbuf_printf(sb, "%s%s", k ? ", " : "", tn);
        }
        pt_strbuf_append(sb, "]");
        break;
    default: break;
    }
    pt_strbuf_append(sb, "}\n");
}

static void write_element(const pt_mech_net *net, const pti_mech_el *e, pt_strbuf *sb)
{
    const pt_mech_element_def *d = &e->def;
    int rot = d->domain == PT_MECH_ROTATIONAL, first = 0;
    pt_strbuf_printf(sb, "  %s: {type: %s", e->name, pt_mech_kind_name(d->kind, d->domain));
    char sig[PTI_MECH_NAME_MAX + 16] = "";
    if (d->signal >= 0 && d->signal < net->n_sig) signal_name(net, d->signal, sig, sizeof sig);
    switch (d->kind) {
    case PT_MECH_INERTIA: num(sb, &first, "inertia_kgm2", d->inertia_kgm2); break;
    case PT_MECH_MASS:
        num(sb, &first, "mass_kg", d->mass_kg);
        if (d->s_min_m < d->s_max_m) {
            num(sb, &first, "s_min_m", d->s_min_m);
            num(sb, &first, "s_max_m", d->s_max_m);
        }
        break;
    case PT_MECH_SPRING:
    case PT_MECH_DAMPER:
    case PT_MECH_SPRING_DAMPER:
    case PT_MECH_ELASTO_BACKLASH:
        if (d->kind != PT_MECH_DAMPER) num(sb, &first, rot ? "stiffness_nm_per_rad" : "stiffness_n_per_m", d->stiffness);
        if (d->kind != PT_MECH_SPRING) num(sb, &first, rot ? "damping_nms_per_rad" : "damping_ns_per_m", d->damping);
        if (d->kind == PT_MECH_ELASTO_BACKLASH) num(sb, &first, rot ? "backlash_rad" : "backlash_m", d->backlash);
        break;
    case PT_MECH_CLUTCH:
    case PT_MECH_BRAKE:
    case PT_MECH_ONE_WAY_CLUTCH:
        num(sb, &first, "fn_max_n", d->fn_max_n);
        num(sb, &first, rot ? "cgeo_m" : "cgeo", d->cgeo);
        num(sb, &first, "peak", d->peak);
        rows(sb, &first, "mu_table", d->table_speed, d->table_value, d->n_table);
        if (*sig) pt_strbuf_printf(sb, ", input: %s", sig);
        break;
    case PT_MECH_BEARING_FRICTION:
        num(sb, &first, "peak", d->peak);
        if (d->stribeck) {
            num(sb, &first, "f_coulomb_n", d->f_coulomb);
            num(sb, &first, "f_stribeck_n", d->f_stribeck);
            num(sb, &first, "fexp_s_per_m", d->fexp);
            num(sb, &first, "f_prop_ns_per_m", d->f_prop);
        } else {
            rows(sb, &first, rot ? "tau_table_nm" : "f_table_n", d->table_speed, d->table_value, d->n_table);
        }
        break;
    case PT_MECH_LOSSY_GEAR:
        num(sb, &first, "eta1", d->eta1);
        num(sb, &first, "eta2", d->eta2);
        num(sb, &first, "tau_bf1_nm", d->tau_bf1_nm);
        num(sb, &first, "tau_bf2_nm", d->tau_bf2_nm);
        num(sb, &first, "ratio", d->ratio);
        break;
    case PT_MECH_IDEAL_GEAR:
    case PT_MECH_PLANETARY: num(sb, &first, "ratio", d->ratio); break;
    case PT_MECH_ROLLING_WHEEL: num(sb, &first, "radius_m", d->radius_m); break;
    case PT_MECH_TORQUE_SOURCE:
    case PT_MECH_SPEED_SOURCE:
        if (*sig) pt_strbuf_printf(sb, ", input: %s", sig);
        if (d->kind == PT_MECH_TORQUE_SOURCE && !(d->n_table == 1 && d->table_speed[0] == 0.0 && d->table_value[0] == 1.0))
            rows(sb, &first, "speed_table", d->table_speed, d->table_value, d->n_table);
        break;
    case PT_MECH_QUADRATIC_LOAD:
        num(sb, &first, rot ? "tau_nominal_nm" : "f_nominal_n", d->tau_nominal);
        num(sb, &first, rot ? "w_nominal_radps" : "v_nominal_mps", d->w_nominal);
        pt_strbuf_printf(sb, ", odd: %s", d->odd_law ? "true" : "false");
        break;
    case PT_MECH_FIXED: num(sb, &first, rot ? "phi_rad" : "s_m", d->fixed_position); break;
    default: break;
    }
    pt_strbuf_append(sb, "}\n");
}

/* the file name of flange f of kind (the one the parser maps back to f) */
static const char *flange_name(pt_mech_kind kind, int f)
{
    static const char *const names[] = {"sun",    "carrier",  "ring",     "flange_r", "flange_t",
                                        "flange", "flange_a", "flange_b", "support"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        int g = -1;
        if (pt_mech_flange_from_name(kind, names[i], &g) == PT_OK && g == f) return names[i];
    }
    return "?";
}

static const char *quantity_name(pt_mech_quantity q, int rot)
{
    switch (q) {
    case PT_MECH_Q_PHI: return rot ? "phi" : "s";
    case PT_MECH_Q_W: return rot ? "w" : "v";
    case PT_MECH_Q_PHI_REL: return rot ? "phi_rel" : "s_rel";
    case PT_MECH_Q_W_REL: return rot ? "w_rel" : "v_rel";
    default: return "?";
    }
}

pt_status pt_mech_write(const pt_mech_net *net, const pt_mech_write_opts *o, char **text, size_t *size, pt_diag *diag)
{
    if (!net || !text) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "needs a network and text", NULL);
    *text = NULL;
    pt_mech_write_opts def = pt_mech_write_opts_default();
    if (!o) o = &def;
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    char esc[512];
    if (o->name) pt_strbuf_printf(&sb, "name: \"%s\"\n", pt_text_escape(o->name, esc, sizeof esc));
    if (o->description) pt_strbuf_printf(&sb, "description: \"%s\"\n", pt_text_escape(o->description, esc, sizeof esc));
    if (o->t_end_s > 0.0) {
        pt_strbuf_printf(&sb, "simulation: {t_end_s: %.17g", o->t_end_s);
        if (o->dt_out_s > 0.0) pt_strbuf_printf(&sb, ", dt_out_s: %.17g", o->dt_out_s);
        if (o->rel_tol > 0.0) pt_strbuf_printf(&sb, ", rel_tol: %.17g", o->rel_tol);
        if (o->abs_tol > 0.0) pt_strbuf_printf(&sb, ", abs_tol: %.17g", o->abs_tol);
        pt_strbuf_append(&sb, "}\n");
    }
    if (net->n_sig > 0) {
        pt_strbuf_append(&sb, "signals:\n");
        for (int i = 0; i < net->n_sig; i++) write_signal(net, i, &sb);
    }
    pt_strbuf_append(&sb, "elements:\n");
    for (int i = 0; i < net->n_el; i++) write_element(net, &net->el[i], &sb);
    pt_strbuf_append(&sb, "connections:\n");
    for (int i = 0; i < net->n_conn; i++) {
        const pti_mech_conn *c = &net->conn[i];
        pt_strbuf_printf(&sb, "  - [%s.%s, %s.%s]\n", net->el[c->a].name, flange_name(net->el[c->a].def.kind, c->fa),
                         net->el[c->b].name, flange_name(net->el[c->b].def.kind, c->fb));
    }
    if (net->n_init > 0) {
        pt_strbuf_append(&sb, "initial:\n");
        for (int i = 0; i < net->n_init; i++) {
            const pti_mech_init *in = &net->init[i];
            const pti_mech_el *e = &net->el[in->element];
            pt_strbuf_printf(&sb, "  %s.%s: %.17g\n", e->name,
                             quantity_name(in->quantity, e->def.domain == PT_MECH_ROTATIONAL), in->value);
        }
    }
    if (o->n_outputs > 0 && o->outputs) {
        pt_strbuf_append(&sb, "outputs: [");
        for (int i = 0; i < o->n_outputs; i++) pt_strbuf_printf(&sb, "%s%s", i ? ", " : "", o->outputs[i]);
        pt_strbuf_append(&sb, "]\n");
    }
    if (sb.failed) {
        pt_strbuf_free(&sb);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    if (size) *size = sb.len;
    *text = sb.data; /* pt_strbuf allocates through pt_malloc */
    return PT_OK;
}
