/* cmd_bondgraph.c - `ptsim bondgraph GRAPH.yaml`: a bond graph from a file (docs/bondgraph.md):
 * its causality (SCAP), states, derivative causality and algebraic loops, the state equations
 * (text or LaTeX), the linear matrices A, B, C, D with eigenvalues, natural frequencies and
 * damping ratios, a frequency response between a named input and output, and a simulation.
 * --out writes graph.dot and graph.svg (the graph with its causal strokes, drawn by Graphviz),
 * frf.csv and simulation.csv with their plots, and summary.json. Nonlinear laws and modulated
 * TF/GY are linearised at an operating point (--at; default the initial states at t = 0).
 */
#include "cli.h"
#include "commands.h"
#include "pt/pt_bondgraph.h"
#include "pt/pt_bondgraph_io.h"
#include "pt/pt_plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct bg_run {
    const pt_bg_doc *doc;
    const pt_bg_model *model;
    int ns, ni, no;
    pt_bg_output *outs; /* no: the file's outputs, then the FRF output */
    double *a, *b, *c, *d;
    double *re, *im;
    int linear;
    /* FRF */
    int frf_in, frf_out, n_f;
    double *f_hz, *mag, *phase;
    int svg;          /* graph.svg written */
    const double *x_op, *u_op; /* the operating point of the linear analyses */
    double *op;                /* their storage */
    /* simulation rows: time then the no outputs */
    double *rows;
    long n_rows, cap_rows;
} bg_run;

static const char *el_name(const bg_run *r, int k) { return pt_bg_model_element_name(r->model, k); }

/* ---- equations as text ------------------------------------------------------------------ */

/* one term "c name" with its sign; first: no leading plus */
static void term(pt_strbuf *sb, double c, const char *name, int latex, int *first)
{
    if (c == 0.0) return;
    double m = fabs(c);
    pt_strbuf_append(sb, c < 0.0 ? (*first ? "-" : " - ") : (*first ? "" : " + "));
    if (m != 1.0) pt_strbuf_printf(sb, latex ? "%.6g\\," : "%.6g ", m);
    pt_strbuf_append(sb, name);
    *first = 0;
}

static void latex_name(char *buf, size_t cap, const char *name)
{
    /* p_m -> p_{m}; underscores in the element name escaped */
    size_t n = 0;
    n += (size_t)snprintf(buf, cap, "%c_{", name[0]);
    for (const char *p = name + 2; *p && n + 3 < cap; p++) {
        if (*p == '_') buf[n++] = '\\';
        buf[n++] = *p;
    }
    snprintf(buf + n, cap - n, "}");
}

static void input_label(char *buf, size_t cap, const char *name, int latex)
{
    if (!latex) {
        snprintf(buf, cap, "%s", name);
        return;
    }
    size_t n = (size_t)snprintf(buf, cap, "\\mathrm{");
    for (const char *p = name; *p && n + 3 < cap; p++) {
        if (*p == '_') buf[n++] = '\\';
        buf[n++] = *p;
    }
    snprintf(buf + n, cap - n, "}");
}

/* the right-hand side of one equation: the states' coefficients x (n_states), the inputs' u */
static void equation_rhs(const bg_run *r, const double *x, const double *u, int latex, pt_strbuf *sb)
{
    char name[160];
    int first = 1;
    for (int j = 0; j < r->ns; j++) {
        const char *sj = pt_bg_model_state_name(r->model, j);
        if (latex) latex_name(name, sizeof name, sj);
        term(sb, x[j], latex ? name : sj, latex, &first);
    }
    for (int j = 0; j < r->ni; j++) {
        input_label(name, sizeof name, pt_bg_model_input_name(r->model, j), latex);
        term(sb, u[j], name, latex, &first);
    }
    if (first) pt_strbuf_append(sb, "0");
}

/* a variable of element k ('e', 'f' or 'q') as text (e_k) or LaTeX (e_{k}) */
static void var_name(char *buf, size_t cap, char v, const char *element, int latex)
{
    char tmp[PT_BG_NAME_MAX + 4];
    snprintf(tmp, sizeof tmp, "%c_%s", v, element);
    if (latex)
        latex_name(buf, cap, tmp);
    else
        snprintf(buf, cap, "%s", tmp);
}

/* the nonlinear laws and modulated elements, one line each ("e_b = 3 tanh(f_b / 0.05) + 0.5 f_b") */
static void laws_text(const bg_run *r, int latex, pt_strbuf *sb)
{
    const pt_bg_model *m = r->model;
    for (int k = 0; k < pt_bg_model_element_count(m); k++) {
        const pt_bg_law *l = pt_bg_model_element_law(m, k);
        const char *name = el_name(r, k);
        pt_bg_kind kind = pt_bg_model_element_kind(m, k);
        char e[160], v[160];
        var_name(e, sizeof e, 'e', name, latex);
        var_name(v, sizeof v, kind == PT_BG_C ? 'q' : 'f', name, latex);
        const char *eq = latex ? " &= " : " = ", *mul = latex ? "\\," : " ";
        double k_lin = kind == PT_BG_C ? 1.0 / pt_bg_model_element_parameter(m, k) : pt_bg_model_element_parameter(m, k);
        switch (l->kind) {
        case PT_BG_LAW_COULOMB:
            pt_strbuf_printf(sb, latex ? "%s%s%.6g\\tanh(%s / %.6g)" : "%s%s%.6g tanh(%s / %.6g)", e, eq, l->a, v, l->b);
            if (k_lin != 0.0) pt_strbuf_printf(sb, " + %.6g%s%s", k_lin, mul, v);
            break;
        case PT_BG_LAW_QUADRATIC:
            pt_strbuf_printf(sb, latex ? "%s%s%.6g\\,%s \\lvert %s \\rvert" : "%s%s%.6g %s |%s|", e, eq, l->a, v, v);
            if (k_lin != 0.0) pt_strbuf_printf(sb, " + %.6g%s%s", k_lin, mul, v);
            break;
        case PT_BG_LAW_CUBIC:
            pt_strbuf_printf(sb, latex ? "%s%s%.6g\\,%s + %.6g\\,%s^{3}" : "%s%s%.6g %s + %.6g %s^3", e, eq, k_lin, v, l->a, v);
            break;
        case PT_BG_LAW_TABLE:
            pt_strbuf_printf(sb, latex ? "%s%s\\mathrm{table}(%s)" : "%s%stable(%s)", e, eq, v);
            pt_strbuf_printf(sb, latex ? "\\quad\\text{%d points from (%.6g, %.6g) to (%.6g, %.6g)}" : "  [%d points from (%.6g, %.6g) to (%.6g, %.6g)]",
                             l->n_points, l->v[0], l->e[0], l->v[l->n_points - 1], l->e[l->n_points - 1]);
            break;
        default:
            if (!pt_bg_model_element_modulated(m, k)) continue;
            pt_strbuf_printf(sb, latex ? "%s_{%s}(t) &= \\text{its modulus signal}" : "%s %s: modulus %s(t) from its signal",
                             latex ? "n" : (kind == PT_BG_TF ? "MTF" : "MGY"), name, latex ? "" : name);
            break;
        }
        pt_strbuf_append(sb, latex ? " \\\\\n" : "\n");
    }
}

/* "dp_m/dt = -2.5 p_m - 1000 q_k + force" per state, then "m.f = 0.5 p_m" per output; for a
 * nonlinear graph the laws, then the equations linearised at the operating point */
static void equations_text(const bg_run *r, int latex, pt_strbuf *sb)
{
    char name[160];
    if (!pt_bg_model_is_linear(r->model)) {
        pt_strbuf_append(sb, latex ? "% the nonlinear laws\n" : "laws:\n");
        laws_text(r, latex, sb);
        pt_strbuf_append(sb, latex ? "% linearised at the operating point (linearised_at), deviations from it\n"
                                   : "linearised at the operating point (deviations from it):\n");
    }
    for (int i = 0; i < r->ns + r->no; i++) {
        int state = i < r->ns, o = i - r->ns;
        const char *lhs = state ? pt_bg_model_state_name(r->model, i) : pt_bg_doc_output_name(r->doc, o);
        if (latex && state) {
            latex_name(name, sizeof name, lhs);
            pt_strbuf_printf(sb, "\\frac{d%s}{dt} &= ", name);
        } else if (latex) {
            input_label(name, sizeof name, lhs, 1);
            pt_strbuf_printf(sb, "%s &= ", name);
        } else {
            pt_strbuf_printf(sb, state ? "d%s/dt = " : "%s = ", lhs);
        }
        if (state)
            equation_rhs(r, r->a + (size_t)i * (size_t)r->ns, r->b + (size_t)i * (size_t)r->ni, latex, sb);
        else
            equation_rhs(r, r->c + (size_t)o * (size_t)r->ns, r->d + (size_t)o * (size_t)r->ni, latex, sb);
        pt_strbuf_append(sb, latex && i + 1 < r->ns + r->no ? " \\\\\n" : "\n");
    }
}

/* ---- outputs ---------------------------------------------------------------------------- */

static int on_row(void *user, double t_s, const double *values)
{
    bg_run *r = user;
    if (r->n_rows == r->cap_rows) return 1; /* sized for every row up front: cannot happen */
    double *row = r->rows + (size_t)r->n_rows * (1 + (size_t)r->no);
    row[0] = t_s;
    memcpy(row + 1, values, (size_t)r->no * sizeof *values);
    r->n_rows++;
    return 0;
}

static int write_files(bg_run *r, const char *dir, int simulate)
{
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    pt_io_bg_dot(r->model, pt_bg_doc_name(r->doc), &sb);
    int rc = cli_write_output(dir, "graph.dot", &sb);
    if (rc == CLI_OK && !sb.failed) {
        /* graph.svg by Graphviz; without the program a warning, not an error */
        pt_strbuf svg;
        pt_strbuf_init(&svg);
        pt_diag diag;
        pt_diag_clear(&diag);
        pt_status st = pt_io_dot_render_svg(sb.data, sb.len, &svg, &diag);
        if (st == PT_OK)
            rc = cli_write_output(dir, "graph.svg", &svg);
        else if (st == PT_ERR_NO_MEMORY)
            rc = cli_out_of_memory();
        else
            fprintf(stderr, "ptsim: warning: graph.svg not written (%s); graph.dot was\n",
                    diag.reason ? diag.reason : "dot failed");
        r->svg = st == PT_OK;
        pt_strbuf_free(&svg);
    }
    pt_strbuf_free(&sb);
    if (rc == CLI_OK && r->n_f > 0) {
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "f_hz,magnitude,phase_deg\n");
        for (int p = 0; p < r->n_f; p++) pt_strbuf_printf(&sb, "%.17g,%.17g,%.17g\n", r->f_hz[p], r->mag[p], r->phase[p]);
        rc = cli_write_output(dir, "frf.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc == CLI_OK) {
            pt_plot_series s[2] = {{r->f_hz, r->mag, r->n_f, "magnitude", PT_PLOT_LINE, 0},
                                   {r->f_hz, r->phase, r->n_f, "phase [deg]", PT_PLOT_LINE, 0}};
            const int panel[2] = {0, 1};
            const char *const labels[2] = {"magnitude", "phase [deg]"};
            pt_plot_spec sp = {0};
            sp.title = "Frequency response";
            sp.x_label = "frequency [Hz]";
            sp.series = s;
            sp.n_series = 2;
            sp.n_panels = 2;
            sp.series_panel = panel;
            sp.panel_labels = labels;
            rc = cli_write_plot(dir, "frf", &sp);
        }
    }
    if (rc == CLI_OK && simulate) {
        pt_strbuf_init(&sb);
        pt_strbuf_append(&sb, "time_s");
        for (int o = 0; o < r->no; o++) pt_strbuf_printf(&sb, ",%s", pt_bg_doc_output_name(r->doc, o));
        pt_strbuf_append(&sb, "\n");
        size_t width = 1 + (size_t)r->no;
        for (long i = 0; i < r->n_rows; i++) {
            const double *row = r->rows + (size_t)i * width;
            pt_strbuf_printf(&sb, "%.17g", row[0]);
            for (int o = 0; o < r->no; o++) pt_strbuf_printf(&sb, ",%.17g", row[1 + o]);
            pt_strbuf_append(&sb, "\n");
        }
        rc = cli_write_output(dir, "simulation.csv", &sb);
        pt_strbuf_free(&sb);
        if (rc == CLI_OK && r->no > 0 && r->n_rows > 1) {
            int n = (int)r->n_rows;
            double *cols = pt_malloc((size_t)n * width * sizeof *cols);
            pt_plot_series *s = pt_malloc((size_t)r->no * sizeof *s);
            if (!cols || !s) {
                pt_free(cols);
                pt_free(s);
                return cli_out_of_memory();
            }
            for (size_t k = 0; k < width; k++)
                for (int i = 0; i < n; i++) cols[k * (size_t)n + (size_t)i] = r->rows[(size_t)i * width + k];
            for (int o = 0; o < r->no; o++)
                s[o] = (pt_plot_series){cols, cols + (size_t)(o + 1) * (size_t)n, n, pt_bg_doc_output_name(r->doc, o),
                                        PT_PLOT_LINE, 0};
            pt_plot_spec sp = {0};
            sp.title = "Simulation";
            sp.x_label = "time [s]";
            sp.y_label = "output";
            sp.series = s;
            sp.n_series = r->no;
            rc = cli_write_plot(dir, "simulation", &sp);
            pt_free(cols);
            pt_free(s);
        }
    }
    return rc;
}

static cJSON *matrix_json(const double *m, int rows, int cols)
{
    return cli_json_array(m, rows * cols);
}

static int print_json(const bg_run *r, const cli_common *c, int simulate, const char *eq_text)
{
    const pt_bg_model *m = r->model;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", pt_bg_doc_name(r->doc));
    cJSON *st = cJSON_AddArrayToObject(o, "states");
    for (int i = 0; i < r->ns && st; i++) cJSON_AddItemToArray(st, cJSON_CreateString(pt_bg_model_state_name(m, i)));
    cJSON *in = cJSON_AddArrayToObject(o, "inputs");
    for (int i = 0; i < r->ni && in; i++) cJSON_AddItemToArray(in, cJSON_CreateString(pt_bg_model_input_name(m, i)));
    cJSON *cau = cJSON_AddArrayToObject(o, "causality");
    for (int b = 0; b < pt_bg_model_bond_count(m) && cau; b++) {
        int from, to;
        pt_bg_model_bond_ends(m, b, &from, &to);
        int setter = pt_bg_model_bond_effort_from(m, b);
        cJSON *e = cJSON_CreateObject();
        cJSON_AddNumberToObject(e, "bond", b);
        cJSON_AddStringToObject(e, "from", el_name(r, from));
        cJSON_AddStringToObject(e, "to", el_name(r, to));
        cJSON_AddStringToObject(e, "effort_from", el_name(r, setter));
        cJSON_AddStringToObject(e, "stroke", el_name(r, setter == from ? to : from));
        cJSON_AddItemToArray(cau, e);
    }
    cJSON *der = cJSON_AddArrayToObject(o, "derivative_causality");
    for (int k = 0; k < pt_bg_model_derivative_count(m) && der; k++)
        cJSON_AddItemToArray(der, cJSON_CreateString(el_name(r, pt_bg_model_derivative_element(m, k))));
    cJSON_AddBoolToObject(o, "simplified", pt_bg_model_simplified(m));
    if (pt_bg_model_derivative_note(m)[0]) cJSON_AddStringToObject(o, "derivative_note", pt_bg_model_derivative_note(m));
    if (pt_bg_model_simplified(m)) {
        cJSON *mm = cJSON_AddArrayToObject(o, "mass_matrix");
        for (int i = 0; i < r->ns && mm; i++)
            for (int k = 0; k < r->ns; k++) cJSON_AddItemToArray(mm, cli_json_value(pt_bg_model_mass_matrix(m, i, k)));
    }
    cJSON_AddBoolToObject(o, "linear_graph", pt_bg_model_is_linear(m));
    if (r->linear && !pt_bg_model_is_linear(m)) {
        cJSON *at = cJSON_AddObjectToObject(o, "linearised_at");
        cli_json_number(at, "t_s", 0.0);
        cJSON *xs = cJSON_AddObjectToObject(at, "states");
        for (int i = 0; i < r->ns && xs; i++) cli_json_number(xs, pt_bg_model_state_name(m, i), r->x_op[i]);
        cJSON *us = cJSON_AddObjectToObject(at, "inputs");
        for (int i = 0; i < r->ni && us; i++) cli_json_number(us, pt_bg_model_input_name(m, i), r->u_op[i]);
        cJSON_AddStringToObject(at, "note", "nonlinear laws at their slopes there; MTF/MGY moduli at t = 0");
    }
    cJSON *loops = cJSON_AddArrayToObject(o, "algebraic_loops");
    for (int l = 0; l < pt_bg_model_loop_count(m) && loops; l++) {
        cJSON *lp = cJSON_CreateArray();
        for (int k = 0; k < pt_bg_model_loop_size(m, l); k++)
            cJSON_AddItemToArray(lp, cJSON_CreateString(el_name(r, pt_bg_model_loop_element(m, l, k))));
        cJSON_AddItemToArray(loops, lp);
    }
    cJSON *outs = cJSON_AddArrayToObject(o, "outputs");
    for (int i = 0; i < r->no && outs; i++) cJSON_AddItemToArray(outs, cJSON_CreateString(pt_bg_doc_output_name(r->doc, i)));
    if (r->linear) {
        cJSON_AddItemToObject(o, "a", matrix_json(r->a, r->ns, r->ns));
        cJSON_AddItemToObject(o, "b", matrix_json(r->b, r->ns, r->ni));
        cJSON_AddItemToObject(o, "c", matrix_json(r->c, r->no, r->ns));
        cJSON_AddItemToObject(o, "d", matrix_json(r->d, r->no, r->ni));
        cJSON *ev = cJSON_AddArrayToObject(o, "eigenvalues");
        cJSON *fn = cJSON_AddArrayToObject(o, "natural_frequencies_hz");
        cJSON *zr = cJSON_AddArrayToObject(o, "damping_ratios");
        for (int i = 0; i < r->ns && ev && fn && zr; i++) {
            cJSON *e = cJSON_CreateObject();
            cli_json_number(e, "re", r->re[i]);
            cli_json_number(e, "im", r->im[i]);
            cJSON_AddItemToArray(ev, e);
            if (!(r->im[i] > 0.0)) continue; /* one entry per oscillating pair */
            double f, z;
            pt_bg_mode(r->re[i], r->im[i], &f, &z);
            cJSON_AddItemToArray(fn, cli_json_value(f));
            cJSON_AddItemToArray(zr, cli_json_value(z));
        }
    }
    if (eq_text) cJSON_AddStringToObject(o, "equations", eq_text);
    if (r->n_f > 0) {
        cJSON *f = cJSON_AddObjectToObject(o, "frf");
        cJSON_AddStringToObject(f, "input", pt_bg_model_input_name(m, r->frf_in));
        cJSON_AddItemToObject(f, "f_hz", cli_json_array(r->f_hz, r->n_f));
        cJSON_AddItemToObject(f, "magnitude", cli_json_array(r->mag, r->n_f));
        cJSON_AddItemToObject(f, "phase_deg", cli_json_array(r->phase, r->n_f));
    }
    if (simulate && r->n_rows > 0) {
        cJSON *f = cJSON_AddObjectToObject(o, "final");
        const double *last = r->rows + (size_t)(r->n_rows - 1) * (size_t)(1 + r->no);
        cli_json_number(f, "t_s", last[0]);
        for (int i = 0; i < r->no && f; i++) cli_json_number(f, pt_bg_doc_output_name(r->doc, i), last[1 + i]);
    }
    return cli_emit_json(o, c);
}

static void print_text(const bg_run *r, const char *path, int causality, int matrices, int simulate, const char *eq_text)
{
    const pt_bg_model *m = r->model;
    printf("%s: %s, %d elements, %d bonds\n", cli_esc(path), cli_esc(pt_bg_doc_name(r->doc)), pt_bg_model_element_count(m),
           pt_bg_model_bond_count(m));
    printf("states (%d):", r->ns);
    for (int i = 0; i < r->ns; i++) printf(" %s", cli_esc(pt_bg_model_state_name(m, i)));
    printf("\ninputs (%d):", r->ni);
    for (int i = 0; i < r->ni; i++) printf(" %s", cli_esc(pt_bg_model_input_name(m, i)));
    printf("\n");
    if (causality) {
        printf("causality (effort set by -> causal stroke at):\n");
        for (int b = 0; b < pt_bg_model_bond_count(m); b++) {
            int from, to;
            pt_bg_model_bond_ends(m, b, &from, &to);
            int setter = pt_bg_model_bond_effort_from(m, b);
            printf("  bond %d [%s, %s]: effort from %s, stroke at %s\n", b, cli_esc(el_name(r, from)),
                   cli_esc(el_name(r, to)), cli_esc(el_name(r, setter)), cli_esc(el_name(r, setter == from ? to : from)));
        }
    }
    for (int k = 0; k < pt_bg_model_derivative_count(m); k++)
        printf("derivative causality: %s (no state%s)\n", cli_esc(el_name(r, pt_bg_model_derivative_element(m, k))),
               pt_bg_model_simplified(m) ? "; folded into the inertia it is tied to" : "");
    for (int l = 0; l < pt_bg_model_loop_count(m); l++) {
        printf("algebraic loop:");
        for (int k = 0; k < pt_bg_model_loop_size(m, l); k++) printf(" %s", cli_esc(el_name(r, pt_bg_model_loop_element(m, l, k))));
        printf(" (solved with the junction equations)\n");
    }
    if (pt_bg_model_simplified(m))
        printf("derivative causality folded in (equivalent inertia): the inertias' states are generalised momenta\n");
    if (pt_bg_model_derivative_note(m)[0]) printf("%s\n", cli_esc(pt_bg_model_derivative_note(m)));
    if (!pt_bg_model_has_equations(m)) printf("no state equations: storage in derivative causality\n");
    if (r->linear && !pt_bg_model_is_linear(m))
        printf("nonlinear graph: the matrices and eigenvalues are linearised at the operating point (--at)\n");
    if (eq_text) printf("equations:\n%s", eq_text);
    if (r->linear && matrices) {
        const char *names[4] = {"A", "B", "C", "D"};
        const double *mats[4] = {r->a, r->b, r->c, r->d};
        int rows[4] = {r->ns, r->ns, r->no, r->no}, cols[4] = {r->ns, r->ni, r->ns, r->ni};
        for (int q = 0; q < 4; q++) {
            if (!rows[q] || !cols[q]) continue;
            printf("%s =\n", names[q]);
            for (int i = 0; i < rows[q]; i++) {
                for (int j = 0; j < cols[q]; j++) printf(" %14.7g", mats[q][(size_t)i * (size_t)cols[q] + (size_t)j]);
                printf("\n");
            }
        }
    }
    if (pt_bg_model_has_equations(m) && r->ns > 0) {
        printf("eigenvalues:\n");
        for (int i = 0; i < r->ns; i++) {
            printf("  %.10g %c %.10gj", r->re[i], r->im[i] < 0.0 ? '-' : '+', fabs(r->im[i]));
            if (r->im[i] > 0.0) {
                double f, z;
                pt_bg_mode(r->re[i], r->im[i], &f, &z);
                printf("   f_n %.6g Hz, zeta %.6g", f, z);
            }
            printf("\n");
        }
    }
    if (r->n_f > 0) {
        printf("frf %s -> %s:\n  %14s %14s %12s\n", cli_esc(pt_bg_model_input_name(m, r->frf_in)),
               "output", "f_hz", "magnitude", "phase_deg");
        for (int p = 0; p < r->n_f; p++) printf("  %14.6g %14.6g %12.4f\n", r->f_hz[p], r->mag[p], r->phase[p]);
    }
    if (simulate && r->n_rows > 0) {
        const double *last = r->rows + (size_t)(r->n_rows - 1) * (size_t)(1 + r->no);
        printf("simulation to %.6g s, final values:\n", last[0]);
        for (int i = 0; i < r->no; i++) printf("  %s %.10g\n", cli_esc(pt_bg_doc_output_name(r->doc, i)), last[1 + i]);
    }
}

static void run_free(bg_run *r)
{
    void *blocks[] = {r->outs, r->a, r->re, r->f_hz, r->rows, r->op};
    for (size_t i = 0; i < sizeof blocks / sizeof blocks[0]; i++) pt_free(blocks[i]);
}

/* --at NAME=V,...: a state (p_m, q_k) or an input by name */
static int parse_at(const bg_run *r, const char *spec, double *op)
{
    const char *p = spec;
    while (*p) {
        const char *end = strchr(p, ','), *eq = strchr(p, '=');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        if (!eq || eq >= p + len) return cli_usage_error("--at: expected NAME=VALUE[,...] (got '%s')", spec);
        char name[96], num[64];
        snprintf(name, sizeof name, "%.*s", (int)((size_t)(eq - p) < sizeof name ? eq - p : 95), p);
        snprintf(num, sizeof num, "%.*s", (int)(p + len - eq - 1 < 63 ? p + len - eq - 1 : 63), eq + 1);
        char *stop = NULL;
        double v = strtod(num, &stop);
        if (!num[0] || *stop || !isfinite(v)) return cli_usage_error("--at: %s: not a finite number (got '%s')", name, num);
        int k = -1;
        for (int i = 0; i < r->ns; i++)
            if (strcmp(pt_bg_model_state_name(r->model, i), name) == 0) k = i;
        int in = pt_bg_model_find_input(r->model, name);
        if (k < 0 && in < 0) return cli_usage_error("--at: '%s' is neither a state (p_NAME, q_NAME) nor an input", name);
        op[k >= 0 ? k : r->ns + in] = v;
        p += len + (end ? 1 : 0);
    }
    return CLI_OK;
}

/* the parts of --frf IN:OUT resolved: the input and the output (appended to outs) */
static int resolve_frf(bg_run *r, const char *spec, pt_diag *diag)
{
    const char *colon = strchr(spec, ':');
    if (!colon) return cli_usage_error("--frf: expected INPUT:OUTPUT (got '%s')", spec);
    char in[96];
    snprintf(in, sizeof in, "%.*s", (int)((size_t)(colon - spec) < sizeof in ? colon - spec : 95), spec);
    if (r->ni == 0)
        return cli_usage_error("--frf: the graph has no source (Se or Sf) to drive: a frequency response needs an input");
    r->frf_in = pt_bg_model_find_input(r->model, in);
    if (r->frf_in < 0) {
        char list[256];
        size_t n = 0;
        list[0] = '\0';
        for (int i = 0; i < r->ni && n < sizeof list; i++)
            n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", i ? ", " : "", pt_bg_model_input_name(r->model, i));
        return cli_usage_error("--frf: '%s' is not an input (the inputs are %s)", in, list);
    }
    if (pt_bg_model_output(r->model, colon + 1, &r->outs[r->no], diag) != PT_OK)
        return cli_usage_error("--frf: '%s' is not an output (ELEMENT.e|f|p|q)", colon + 1);
    r->frf_out = r->no;
    return CLI_OK;
}

int cmd_bondgraph(int argc, char **argv)
{
    int causality = 0, linear = 0, simulate = 0, points = 200;
    double f_min = 0.01, f_max = 100.0, t_end = 0.0;
    int t_end_given = 0;
    const char *equations = NULL, *frf = NULL, *at = NULL;
    cli_option opts[] = {
        {"--causality", OPT_FLAG, &causality, NULL, "list every bond's causality (who sets the effort, where the stroke is)", NULL},
        {"--equations", OPT_STRING, &equations, "text|latex", "print the state and output equations", NULL},
        {"--linear", OPT_FLAG, &linear, NULL, "print the matrices A, B, C, D", NULL},
        {"--frf", OPT_STRING, &frf, "IN:OUT", "frequency response from input IN to output OUT (ELEMENT.e|f|p|q)", NULL},
        {"--f-min-hz", OPT_DOUBLE, &f_min, "F", "lowest frequency of the response (default 0.01)", NULL},
        {"--f-max-hz", OPT_DOUBLE, &f_max, "F", "highest frequency of the response (default 100)", NULL},
        {"--points", OPT_INT, &points, "N", "frequencies, logarithmically spaced (default 200)", NULL},
        {"--at", OPT_STRING, &at, "NAME=V,...", "operating point of the linear analyses: states (p_m) and inputs (default: initial states, inputs at 0)", NULL},
        {"--simulate", OPT_FLAG, &simulate, NULL, "simulate from the initial states with the sources' signals", NULL},
        {"--t-end-s", OPT_DOUBLE, &t_end, "T", "simulate to T seconds (default: the file's simulation.t_end_s, or 1)", &t_end_given},
    };
    static const cli_command_info info = {
        "bondgraph",
        "GRAPH.yaml [--causality] [--equations text|latex] [--linear] [--frf IN:OUT --f-min-hz F --f-max-hz F --points N] "
        "[--simulate --t-end-s T] [--json] [--out DIR]",
        "Bond graph: causality (SCAP), state equations, linear matrices, eigenvalues, frequency response, simulation.",
        "The file lists elements (Se, Sf, I, C, R, TF, GY, 0, 1) and bonds [from, to]\n"
        "(docs/bondgraph.md). The text output gives the states, the storage elements in derivative\n"
        "causality, the algebraic loops and the eigenvalues with their natural frequencies and\n"
        "damping ratios; nonlinear laws are linearised at --at (default the initial states).\n"
        "--out writes graph.dot and graph.svg (drawn by Graphviz `dot`; without it a warning),\n"
        "frf.csv and frf (.svg, .png) with --frf, simulation.csv and simulation (.svg, .png) with\n"
        "--simulate, and summary.json. A causality conflict or a bad file exits 2.",
        1, 1};
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, opts, (int)(sizeof opts / sizeof opts[0]), CLI_NO_SET, &c);
    if (rc) return rc;
    int latex = 0;
    if (equations) {
        if (strcmp(equations, "latex") == 0)
            latex = 1;
        else if (strcmp(equations, "text") != 0)
            return cli_usage_error("--equations: unknown format '%s' (expected text or latex)", equations);
    }
    if (frf) {
        if (!(f_min > 0.0) || !isfinite(f_min)) return cli_usage_error("--f-min-hz: must be positive (got %g, expected > 0)", f_min);
        if (!(f_max > f_min) || !isfinite(f_max))
            return cli_usage_error("--f-max-hz: must exceed --f-min-hz (got %g, expected > %g)", f_max, f_min);
        if (points < 2 || points > 100000) return cli_usage_error("--points: out of range (got %d, expected 2..100000)", points);
    }
    if (t_end_given && !(t_end > 0.0)) return cli_usage_error("--t-end-s: must be positive (got %g, expected > 0)", t_end);

    const char *path = c.positional[0];
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_bg_doc *doc = NULL;
    if (pt_io_bg_load(path, &doc, &diag) != PT_OK) return cli_fail(&diag, CLI_BAD_INPUT);
    pt_bg_model *model = NULL;
    if (pt_bg_doc_model(doc, &model, &diag) != PT_OK) {
        rc = cli_fail(&diag, CLI_BAD_INPUT);
        pt_bg_doc_destroy(doc);
        return rc;
    }
    bg_run r;
    memset(&r, 0, sizeof r);
    r.doc = doc;
    r.model = model;
    r.ns = pt_bg_model_state_count(model);
    r.ni = pt_bg_model_input_count(model);
    r.no = pt_bg_doc_output_count(doc);
    r.outs = pt_malloc((size_t)(r.no + 1) * sizeof *r.outs);
    if (!r.outs) rc = cli_out_of_memory();
    if (rc == CLI_OK && pt_bg_doc_outputs(doc, model, r.outs, &diag) != PT_OK) rc = cli_fail(&diag, CLI_BAD_INPUT);
    if (rc == CLI_OK && frf) rc = resolve_frf(&r, frf, &diag);
    int has_eq = pt_bg_model_has_equations(model);
    if (rc == CLI_OK && (frf || simulate) && !has_eq) {
        diag.status = PT_ERR_UNSUPPORTED;
        snprintf(diag.field, sizeof diag.field, "%s", el_name(&r, pt_bg_model_derivative_element(model, 0)));
        static char why[PT_DIAG_TEXT_MAX + 64];
        snprintf(why, sizeof why, "storage in derivative causality: no state equations to simulate or to analyse (%s)",
                 pt_bg_model_derivative_note(model));
        diag.reason = why;
        pt_bg_doc_locate(doc, &diag);
        rc = cli_fail(&diag, CLI_BAD_INPUT);
    }
    if (rc == CLI_OK && has_eq) {
        /* the linear model over the outputs and the FRF output, eigenvalues */
        size_t ns = (size_t)r.ns, ni = (size_t)r.ni, no = (size_t)r.no + 1;
        r.a = pt_calloc(ns * ns + ns * ni + no * ns + no * ni + 1, sizeof *r.a);
        r.re = pt_calloc(2 * ns + 1, sizeof *r.re);
        if (!r.a || !r.re) {
            rc = cli_out_of_memory();
        } else {
            r.b = r.a + ns * ns, r.c = r.b + ns * ni, r.d = r.c + no * ns, r.im = r.re + ns;
            int n_lin = r.no + (frf ? 1 : 0);
            double *op = pt_calloc(ns + ni + 1, sizeof *op);
            if (!op) {
                run_free(&r);
                pt_bg_model_destroy(model);
                pt_bg_doc_destroy(doc);
                return cli_out_of_memory();
            }
            r.op = op, r.x_op = op, r.u_op = op + ns;
            if (ns) memcpy(op, pt_bg_model_initial_states(model), ns * sizeof *op);
            pt_bg_model_inputs(model, 0.0, op + ns);
            if (at) rc = parse_at(&r, at, op);
            if (rc != CLI_OK) {
                /* reported */
            } else if (pt_bg_model_linear_at(model, 0.0, r.x_op, r.u_op, r.outs, n_lin, r.a, r.b, r.c, r.d, &diag) != PT_OK ||
                pt_bg_eigenvalues(r.ns, r.a, r.re, r.im, &diag) != PT_OK)
                rc = cli_fail(&diag, CLI_RUN_FAILED);
            r.linear = 1;
        }
    }
    if (rc == CLI_OK && frf) {
        if (r.ns == 0) {
            rc = cli_usage_error("--frf: the graph has no states (no I or C in integral causality)");
        } else {
            r.n_f = points;
            r.f_hz = pt_malloc(3 * (size_t)points * sizeof *r.f_hz);
            if (!r.f_hz) {
                rc = cli_out_of_memory();
            } else {
                r.mag = r.f_hz + points, r.phase = r.mag + points;
                for (int p = 0; p < points; p++)
                    r.f_hz[p] = f_min * pow(f_max / f_min, (double)p / (double)(points - 1));
                if (pt_bg_frf(r.ns, r.ni, r.a, r.b, r.c, r.d, r.frf_in, r.frf_out, r.f_hz, points, r.mag, r.phase,
                              &diag) != PT_OK)
                    rc = cli_fail(&diag, CLI_RUN_FAILED);
            }
        }
    }
    if (rc == CLI_OK && simulate) {
        pt_bg_sim_opts so = pt_bg_doc_sim_opts(doc);
        if (t_end_given) {
            so.t_end_s = t_end;
            if (!pt_bg_doc_has_dt_out(doc)) so.dt_out_s = t_end / 500.0;
        }
        /* the rows at 0, dt, 2 dt, ... and t_end */
        r.cap_rows = (long)floor(so.t_end_s / so.dt_out_s + 1e-9) + 2;
        r.rows = pt_malloc((size_t)r.cap_rows * (1 + (size_t)r.no) * sizeof *r.rows);
        if (!r.rows)
            rc = cli_out_of_memory();
        else if (pt_bg_simulate(model, &so, r.outs, r.no, on_row, &r, NULL, &diag) != PT_OK)
            rc = cli_fail(&diag, CLI_RUN_FAILED);
    }
    pt_strbuf eq;
    pt_strbuf_init(&eq);
    if (rc == CLI_OK && equations && has_eq) equations_text(&r, latex, &eq);
    const char *eq_text = equations && has_eq ? (eq.data ? eq.data : "") : NULL;
    if (rc == CLI_OK && equations && has_eq && !eq.failed && !pt_bg_model_is_linear(model)) {
        /* the operating point the printed linearisation is at */
        pt_strbuf_append(&eq, latex ? "% at:" : "at:");
        for (int i = 0; i < r.ns; i++) pt_strbuf_printf(&eq, " %s=%.6g", pt_bg_model_state_name(model, i), r.x_op[i]);
        for (int i = 0; i < r.ni; i++) pt_strbuf_printf(&eq, " %s=%.6g", pt_bg_model_input_name(model, i), r.u_op[i]);
        pt_strbuf_append(&eq, ", t=0\n");
    }
    if (rc == CLI_OK && c.out_dir) rc = write_files(&r, c.out_dir, simulate);
    if (rc == CLI_OK) {
        if (c.json || c.out_dir) rc = print_json(&r, &c, simulate, eq_text);
        if (rc == CLI_OK && !c.json && c.out_dir) rc = cli_outputs_commit();
        if (rc == CLI_OK && !c.json) {
            print_text(&r, path, causality, linear, simulate, eq_text);
            if (c.out_dir)
                printf("wrote %s/graph.dot%s%s%s, summary.json\n", cli_esc(c.out_dir), r.svg ? ", graph.svg" : "",
                       r.n_f ? ", frf.csv, frf (.svg, .png)" : "",
                       simulate ? ", simulation.csv, simulation (.svg, .png)" : "");
        }
    }
    pt_strbuf_free(&eq);
    run_free(&r);
    pt_bg_model_destroy(model);
    pt_bg_doc_destroy(doc);
    return rc;
}
