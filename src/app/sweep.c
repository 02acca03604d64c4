/* sweep.c - a design study's base (the vehicle loaded once, the cycles, the designs), the
 * outputs each analysis produces, and the evaluator that turns one design into its rows.
 *
 * A design is the base def copied, each parameter value set by its key path
 * (pt_vehicle_def_set_number: the key table the YAML reader and --set use), then built into a
 * model by pt_model_create, which validates it: a design that does not validate is a failed row
 * with the validation message, not an error of the sweep. The analyses call the same library
 * functions `ptsim run` and `ptsim perf` call, with the same default options, and the outputs
 * carry the JSON key names of those commands (tests/cli/test_sweep.py compares the values).
 *
 * The base is read only once built, so every thread shares it; an evaluator (one per thread)
 * owns its def copy and builds and frees its model and run set-up per design (the run itself
 * does not allocate). Designs: full factorial (the last parameter fastest), Latin hypercube
 * (GSL mt19937, seeded) and Sobol (gsl_qrng_sobol), computed once for all, so every thread and
 * every MPI rank sees the same points.
 */
#include "pt/pt_alloc.h"
#include "pt/pt_consumption.h"
#include "pt/pt_io.h"
#include "pt/pt_perf.h"
#include "pt/pt_sweep.h"
#include "pt/pt_units.h"
#include "app_lazy.h"
#include "sweep_internal.h"

#include <gsl/gsl_qrng.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- outputs ----------------------------------------------------------------------------- */

typedef struct output_info {
    const char *name;
    pt_sweep_analysis_kind kind;
} output_info;

/* X(name, kind): the names are the JSON keys of `ptsim run --json` and `ptsim perf --json` */
#define SWEEP_OUTPUTS(X)                                 \
    X(distance_km, PT_SWEEP_ANALYSIS_RUN)                \
    X(duration_s, PT_SWEEP_ANALYSIS_RUN)                 \
    X(fuel_kg, PT_SWEEP_ANALYSIS_RUN)                    \
    X(fuel_l, PT_SWEEP_ANALYSIS_RUN)                     \
    X(fuel_l_per_100km, PT_SWEEP_ANALYSIS_RUN)           \
    X(co2_g_per_km, PT_SWEEP_ANALYSIS_RUN)               \
    X(mpg_us, PT_SWEEP_ANALYSIS_RUN)                     \
    X(battery_kwh_per_km, PT_SWEEP_ANALYSIS_RUN)         \
    X(wall_kwh_per_100km, PT_SWEEP_ANALYSIS_RUN)         \
    X(soc_end, PT_SWEEP_ANALYSIS_RUN)                    \
    X(trace_miss_max_mps, PT_SWEEP_ANALYSIS_RUN)         \
    X(trace_miss_steps, PT_SWEEP_ANALYSIS_RUN)           \
    X(above_full_load_steps, PT_SWEEP_ANALYSIS_RUN)      \
    X(shifts, PT_SWEEP_ANALYSIS_RUN)                     \
    X(engine_on_s, PT_SWEEP_ANALYSIS_RUN)                \
    X(mean_engine_efficiency, PT_SWEEP_ANALYSIS_RUN)     \
    X(t_0_100_kmh_s, PT_SWEEP_ANALYSIS_PERF)             \
    X(t_0_60_mph_s, PT_SWEEP_ANALYSIS_PERF)              \
    X(t_0_400_m_s, PT_SWEEP_ANALYSIS_PERF)               \
    X(t_0_1000_m_s, PT_SWEEP_ANALYSIS_PERF)              \
    X(v_max_kmh, PT_SWEEP_ANALYSIS_PERF)                 \
    X(gradeability_pct, PT_SWEEP_ANALYSIS_PERF)          \
    X(startability_pct, PT_SWEEP_ANALYSIS_PERF)

enum {
#define SWEEP_OUTPUT_ENUM_(name, kind) OUT_##name,
    SWEEP_OUTPUTS(SWEEP_OUTPUT_ENUM_)
#undef SWEEP_OUTPUT_ENUM_
    OUT_COUNT_
};

static const output_info outputs[] = {
#define SWEEP_OUTPUT_ROW_(name, kind) {#name, kind},
    SWEEP_OUTPUTS(SWEEP_OUTPUT_ROW_)
#undef SWEEP_OUTPUT_ROW_
};

int pt_sweep_output_count(void) { return OUT_COUNT_; }

const char *pt_sweep_output_name(int i, pt_sweep_analysis_kind *kind)
{
    if (i < 0 || i >= OUT_COUNT_) return NULL;
    if (kind) *kind = outputs[i].kind;
    return outputs[i].name;
}

static int output_index(const char *name)
{
    for (int i = 0; i < OUT_COUNT_; i++)
        if (strcmp(outputs[i].name, name) == 0) return i;
    return -1;
}

/* every output of a run, as `ptsim run --json` computes it (cli/cmd_run.c, summary_json) */
static void run_outputs(const pt_run_summary *s, int electric, double *v)
{
    double km = s->distance_m / 1000.0, mi = s->distance_m / PT_M_PER_MILE, none = (double)NAN;
    int moved = s->distance_m > 0.0;
    double fuel_l = s->fuel_m3 * 1000.0, gal = s->fuel_m3 / PT_M3_PER_GALLON_US;
    v[OUT_distance_km] = km;
    v[OUT_duration_s] = s->duration_s;
    v[OUT_fuel_kg] = s->fuel_kg;
    v[OUT_fuel_l] = fuel_l;
    v[OUT_fuel_l_per_100km] = !moved ? none : electric ? 0.0 : 100.0 * fuel_l / km;
    v[OUT_co2_g_per_km] = !moved ? none : electric ? 0.0 : 1000.0 * s->co2_kg / km;
    v[OUT_mpg_us] = moved && gal > 0.0 ? mi / gal : none;
    v[OUT_battery_kwh_per_km] = !moved ? none : electric ? pt_j_to_kwh(s->battery_out_j) / km : 0.0;
    v[OUT_wall_kwh_per_100km] = !moved ? none : electric ? 100.0 * pt_j_to_kwh(s->wall_j) / km : 0.0;
    v[OUT_soc_end] = s->soc_end;
    v[OUT_trace_miss_max_mps] = s->trace_miss_max_mps;
    v[OUT_trace_miss_steps] = s->trace_miss_steps;
    v[OUT_above_full_load_steps] = s->above_full_load_steps;
    v[OUT_shifts] = s->shifts;
    v[OUT_engine_on_s] = s->engine_on_s;
    v[OUT_mean_engine_efficiency] = s->mean_engine_efficiency;
}

/* the figures of `ptsim perf --json` (cli/cmd_perf.c) */
static void perf_outputs(const pt_perf_result *r, const pt_perf_static *st, double *v)
{
    v[OUT_t_0_100_kmh_s] = r->t_0_100_kmh_s;
    v[OUT_t_0_60_mph_s] = r->t_0_60_mph_s;
    v[OUT_t_0_400_m_s] = r->t_0_400_m_s;
    v[OUT_t_0_1000_m_s] = r->t_0_1000_m_s;
    v[OUT_v_max_kmh] = pt_mps_to_kmh(st->v_max_mps);
    v[OUT_gradeability_pct] = 100.0 * st->gradeability_max;
    v[OUT_startability_pct] = 100.0 * st->startability;
}

/* ---- the base ------------------------------------------------------------------------------ */

static pt_status spec_fail(const pt_sweep_spec *s, int line, int column, pt_status st, const char *field,
                           const char *reason, const char *got, const char *expected, pt_diag *diag)
{
    pt_diag_fail(diag, st, field, reason, expected);
    if (diag) {
        snprintf(diag->file, sizeof diag->file, "%s", s->source);
        diag->line = line;
        diag->column = column;
        if (got) pt_diag_set_got_text(diag, got);
    }
    return st;
}

int pt_sweep_resolve_output(const pt_sweep_spec *spec, const char *ref, int *analysis, pt_diag *diag)
{
    const char *dot = strchr(ref, '.');
    const char *name = dot ? dot + 1 : ref;
    int oi = output_index(name);
    if (oi < 0) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "unknown output", "an output of a run or perf analysis (docs/sweeps.md)");
        if (diag) pt_diag_set_got_text(diag, ref);
        return -1;
    }
    int found = -1, count = 0, of_kind = 0;
    for (int a = 0; a < spec->n_analyses; a++) {
        if (spec->analyses[a].kind != outputs[oi].kind) continue;
        of_kind++;
        if (dot && (strlen(spec->analyses[a].name) != (size_t)(dot - ref) || strncmp(spec->analyses[a].name, ref, (size_t)(dot - ref)) != 0))
            continue;
        found = a;
        count++;
    }
    int col = -1;
    for (int k = 0; k < spec->n_outputs; k++)
        if (strcmp(spec->outputs[k], name) == 0) col = k;
    const char *reason = NULL, *expected = NULL;
    if (!of_kind) {
        reason = "no analysis produces this output";
        expected = outputs[oi].kind == PT_SWEEP_ANALYSIS_RUN ? "a cycle run among the analyses" : "a perf analysis";
    } else if (count != 1) {
        reason = count ? "more than one analysis produces this output" : "no analysis of that name produces this output";
        expected = "ANALYSIS.OUTPUT, with the name of one analysis";
    } else if (col < 0) {
        reason = "not among the spec's outputs";
        expected = "a name listed under outputs:";
    }
    if (reason) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", reason, expected);
        if (diag) pt_diag_set_got_text(diag, ref);
        return -1;
    }
    if (analysis) *analysis = found;
    return col;
}

/* "did you mean" for an unknown vehicle key path: the closest key of the format */
static void suggest_key(const char *path, pt_diag *diag)
{
    if (!diag) return;
    char key[PT_SWEEP_NAME_MAX];
    snprintf(key, sizeof key, "%.*s", (int)strcspn(path, "["), path);
    int best = 4;
    const char *pick = NULL;
    pt_vehicle_key_info info;
    char picked[PT_SWEEP_NAME_MAX];
    for (int i = 0; i < pt_io_vehicle_key_count(); i++) {
        if (!pt_io_vehicle_key(i, &info)) continue;
        int d = pt_edit_distance(key, info.path);
        if (d < best) {
            best = d;
            snprintf(picked, sizeof picked, "%s", info.path);
            pick = picked;
        }
    }
    char hint[PT_DIAG_TEXT_MAX];
    if (pick)
        snprintf(hint, sizeof hint, "did you mean '%s'?", pick);
    else
        snprintf(hint, sizeof hint, "a key of the vehicle format (ptsim format)");
    pt_diag_set_hint(diag, hint);
}

static pt_status check_spec(const pt_sweep_base *b, pt_diag *diag)
{
    const pt_sweep_spec *s = b->spec;
    pt_vehicle_def def = *pt_vehicle_doc_def(b->doc);
    for (int i = 0; i < s->n_params; i++) {
        const pt_sweep_param *p = &s->params[i];
        char field[PT_SWEEP_NAME_MAX + 16];
        snprintf(field, sizeof field, "parameters.%s", p->path);
        pt_diag sub;
        pt_diag_clear(&sub);
        pt_status st = pt_vehicle_def_set_number(&def, p->path, p->continuous ? p->from : p->values[0], &sub);
        if (st != PT_OK) {
            spec_fail(s, p->line, p->column, st, field, sub.reason, NULL, sub.expected, diag);
            if (st == PT_ERR_UNKNOWN_KEY) suggest_key(p->path, diag);
            return st;
        }
        if (p->continuous && s->design == PT_SWEEP_FULL_FACTORIAL && !s->has_optimize)
            return spec_fail(s, p->line, p->column, PT_ERR_MISSING, field, "a full factorial design needs steps or step in a range",
                             NULL, "{from: a, to: b, steps: n}", diag);
    }
    for (int k = 0; k < s->n_outputs; k++) {
        pt_diag sub;
        pt_diag_clear(&sub);
        int oi = output_index(s->outputs[k]), produced = 0;
        for (int a = 0; oi >= 0 && a < s->n_analyses; a++) produced |= s->analyses[a].kind == outputs[oi].kind;
        char field[48];
        snprintf(field, sizeof field, "outputs[%d]", k);
        if (oi < 0) {
            spec_fail(s, s->output_line[k], s->output_column[k], PT_ERR_UNKNOWN_KEY, field, "unknown output", s->outputs[k], NULL, diag);
            if (diag) {
                int best = 4;
                const char *pick = NULL;
                for (int j = 0; j < OUT_COUNT_; j++) {
                    int d = pt_edit_distance(s->outputs[k], outputs[j].name);
                    if (d < best) best = d, pick = outputs[j].name;
                }
                char hint[PT_DIAG_TEXT_MAX];
                snprintf(hint, sizeof hint, pick ? "did you mean '%s'?" : "%s", pick ? pick : "see docs/sweeps.md for the outputs");
                pt_diag_set_hint(diag, hint);
            }
            return PT_ERR_UNKNOWN_KEY;
        }
        if (!produced)
            return spec_fail(s, s->output_line[k], s->output_column[k], PT_ERR_INVALID_ARG, field, "no analysis produces this output",
                             s->outputs[k], outputs[oi].kind == PT_SWEEP_ANALYSIS_RUN ? "a cycle run among the analyses" : "a perf analysis",
                             diag);
    }
    if (s->has_optimize) {
        pt_diag sub;
        pt_diag_clear(&sub);
        if (pt_sweep_resolve_output(s, s->objective, NULL, &sub) < 0)
            return spec_fail(s, s->objective_line, s->objective_column, PT_ERR_INVALID_ARG, "optimize.objective", sub.reason,
                             s->objective, sub.expected, diag);
        for (int c = 0; c < s->n_constraints; c++) {
            pt_diag_clear(&sub);
            char field[48];
            snprintf(field, sizeof field, "optimize.constraints[%d].output", c);
            if (pt_sweep_resolve_output(s, s->constraints[c].output, NULL, &sub) < 0)
                return spec_fail(s, s->constraints[c].line, s->constraints[c].column, PT_ERR_INVALID_ARG, field, sub.reason,
                                 s->constraints[c].output, sub.expected, diag);
        }
    }
    return PT_OK;
}

pt_status pt_sweep_base_create(const pt_sweep_spec *spec, pt_sweep_base **out, pt_diag *diag)
{
    *out = NULL;
    pt_sweep_base *b = pt_calloc(1, sizeof *b);
    if (!b) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    b->spec = spec;
    pt_status st = pt_io_vehicle_load(spec->vehicle, NULL, &b->doc, diag);
    if (st == PT_ERR_IO && diag && !diag->line) {
        /* a vehicle file that cannot be read: at the spec's vehicle: key */
        spec_fail(spec, spec->vehicle_line, spec->vehicle_column, PT_ERR_IO, "vehicle", "cannot read the vehicle file", spec->vehicle,
                  "a readable vehicle file (relative to the spec's folder)", diag);
    }
    if (st == PT_OK) st = check_spec(b, diag);
    for (int a = 0; st == PT_OK && a < spec->n_analyses; a++) {
        if (spec->analyses[a].kind != PT_SWEEP_ANALYSIS_RUN) continue;
        pt_diag sub;
        pt_diag_clear(&sub);
        st = pt_io_cycle_load(spec->analyses[a].cycle, &b->cycles[a], &sub);
        if (st != PT_OK) {
            if (st == PT_ERR_NO_MEMORY) {
                if (diag) *diag = sub;
            } else if (sub.line > 0) {
                if (diag) *diag = sub; /* an error inside the cycle file: at its line */
            } else {
                char field[48];
                snprintf(field, sizeof field, "analyses[%d].cycle", a);
                spec_fail(spec, spec->analyses[a].line, spec->analyses[a].column, st, field, sub.reason ? sub.reason : "cannot load the cycle",
                          spec->analyses[a].cycle, sub.expected, diag);
                if (diag) pt_diag_set_hint(diag, sub.hint);
            }
        }
    }
    if (st == PT_OK) st = pt_sweep_designs(spec, &b->designs, &b->n_designs, diag);
    if (st != PT_OK) {
        pt_sweep_base_destroy(b);
        return st;
    }
    *out = b;
    return PT_OK;
}

void pt_sweep_base_destroy(pt_sweep_base *b)
{
    if (!b) return;
    for (int a = 0; a < PT_SWEEP_MAX_ANALYSES; a++) pt_series_destroy(b->cycles[a]);
    pt_free(b->designs);
    pt_vehicle_doc_destroy(b->doc);
    pt_free(b);
}

/* ---- designs ------------------------------------------------------------------------------- */

static double value_at(const pt_sweep_param *p, double u)
{
    if (p->continuous) return p->from + u * (p->to - p->from);
    int i = (int)floor(u * p->n_values);
    if (i >= p->n_values) i = p->n_values - 1;
    if (i < 0) i = 0;
    return p->values[i];
}

pt_status pt_sweep_designs(const pt_sweep_spec *spec, double **values, int *n_designs, pt_diag *diag)
{
    *values = NULL;
    *n_designs = 0;
    const char *gsl_error = spec->design != PT_SWEEP_FULL_FACTORIAL ? pti_app_gsl_load() : NULL;
    if (gsl_error) return pt_diag_fail(diag, PT_ERR_IO, "design", "the GSL library cannot be loaded", gsl_error);
    int np = spec->n_params;
    double count = 1.0;
    if (spec->design == PT_SWEEP_FULL_FACTORIAL) {
        for (int j = 0; j < np; j++) count *= spec->params[j].continuous ? 1 : spec->params[j].n_values;
    } else {
        count = spec->n;
    }
    if (count > PT_SWEEP_MAX_DESIGNS) {
        pt_diag_fail_value(diag, PT_ERR_SIZE, "design", "too many designs", count, "at most 10000000");
        if (diag) {
            snprintf(diag->file, sizeof diag->file, "%s", spec->source);
            diag->line = spec->design_line;
            diag->column = spec->design_column;
        }
        return PT_ERR_SIZE;
    }
    if (spec->design == PT_SWEEP_SOBOL && np > 40)
        return pt_diag_fail(diag, PT_ERR_SIZE, "design", "a Sobol sequence takes at most 40 parameters", NULL);
    int n = (int)count;
    double *v = pt_malloc((size_t)n * (size_t)(np > 0 ? np : 1) * sizeof *v);
    if (!v) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    pt_status st = PT_OK;
    if (spec->design == PT_SWEEP_FULL_FACTORIAL) {
        for (int i = 0; i < n; i++) {
            int rest = i;
            for (int j = np - 1; j >= 0; j--) {
                const pt_sweep_param *p = &spec->params[j];
                int m = p->continuous ? 1 : p->n_values;
                v[(size_t)i * np + j] = p->continuous ? p->from : p->values[rest % m];
                rest /= m;
            }
        }
    } else if (spec->design == PT_SWEEP_LATIN_HYPERCUBE) {
        /* one stratum per point in each parameter: a random permutation of the strata per
         * parameter, a uniform position inside each (McKay, Beckman and Conover 1979) */
        gsl_rng *rng = gsl_rng_alloc(pti_gsl_rng_mt19937());
        size_t *perm = pt_malloc((size_t)n * sizeof *perm);
        if (!rng || !perm) {
            st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        } else {
            gsl_rng_set(rng, spec->seed);
            for (int j = 0; j < np; j++) {
                for (int i = 0; i < n; i++) perm[i] = (size_t)i;
                gsl_ran_shuffle(rng, perm, (size_t)n, sizeof *perm);
                for (int i = 0; i < n; i++) {
                    double u = ((double)perm[i] + gsl_rng_uniform(rng)) / n;
                    v[(size_t)i * np + j] = value_at(&spec->params[j], u);
                }
            }
        }
        pt_free(perm);
        if (rng) gsl_rng_free(rng);
    } else {
        gsl_qrng *q = gsl_qrng_alloc(pti_gsl_qrng_sobol(), (unsigned)np);
        if (!q) {
            st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        } else {
            double u[40];
            for (int i = 0; i < n; i++) {
                gsl_qrng_get(q, u);
                for (int j = 0; j < np; j++) v[(size_t)i * np + j] = value_at(&spec->params[j], u[j]);
            }
            gsl_qrng_free(q);
        }
    }
    if (st != PT_OK) {
        pt_free(v);
        return st;
    }
    *values = v;
    *n_designs = n;
    return PT_OK;
}

/* ---- evaluation ------------------------------------------------------------------------------ */

struct pt_sweep_eval {
    const pt_sweep_base *base;
    pt_vehicle_def def;
};

pt_status pt_sweep_eval_create(const pt_sweep_base *base, pt_sweep_eval **out, pt_diag *diag)
{
    *out = pt_calloc(1, sizeof **out);
    if (!*out) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    (*out)->base = base;
    return PT_OK;
}

void pt_sweep_eval_destroy(pt_sweep_eval *ev) { pt_free(ev); }

static void put_message(char *messages, size_t cap, int a, pt_diag *d)
{
    if (!messages || cap == 0) return;
    pt_io_format_diag(d, messages + (size_t)a * cap, cap);
}

/* runs analysis a on the model; fills every output of its kind in all (OUT_COUNT_ values) */
static pt_status run_analysis(const pt_sweep_base *b, int a, const pt_model *m, double *all, pt_diag *d)
{
    const pt_sweep_analysis *an = &b->spec->analyses[a];
    pt_status st;
    if (an->kind == PT_SWEEP_ANALYSIS_RUN) {
        pt_run_opts o = pt_run_opts_default();
        o.method = (pt_run_method)an->method;
        o.fuel_model = (pt_fuel_model)an->fuel_model;
        o.shift = (pt_shift_strategy)an->shift;
        pt_drive *drive = NULL;
        pt_run_summary s;
        st = pt_drive_create(m, &o, &drive, d);
        if (st == PT_OK) st = pt_drive_run(drive, b->cycles[a], NULL, NULL, &s, d);
        if (st == PT_OK) run_outputs(&s, pt_drive_is_electric(drive), all);
        pt_drive_destroy(drive);
        return st;
    }
    pt_perf_opts po = pt_perf_opts_default();
    pt_perf_sim *sim = NULL;
    pt_perf_result r;
    pt_perf_static ps;
    st = pt_perf_sim_create(m, &po, 0, &sim, d);
    if (st == PT_OK) st = pt_perf_run(sim, &r, d);
    if (st == PT_OK) st = pt_perf_static_analysis(sim, &ps, d);
    if (st == PT_OK) perf_outputs(&r, &ps, all);
    pt_perf_sim_destroy(sim);
    return st;
}

pt_status pt_sweep_eval_design(pt_sweep_eval *ev, const double *values, double *out, pt_status *status, char *messages,
                               size_t message_cap)
{
    const pt_sweep_base *b = ev->base;
    const pt_sweep_spec *s = b->spec;
    int no = s->n_outputs;
    for (int i = 0; i < s->n_analyses * no; i++) out[i] = (double)NAN;
    for (int a = 0; a < s->n_analyses; a++) {
        status[a] = PT_OK;
        if (messages && message_cap) messages[(size_t)a * message_cap] = '\0';
    }
    pt_diag d;
    pt_diag_clear(&d);
    ev->def = *pt_vehicle_doc_def(b->doc);
    pt_status st = PT_OK;
    for (int j = 0; j < s->n_params && st == PT_OK; j++) st = pt_vehicle_def_set_number(&ev->def, s->params[j].path, values[j], &d);
    pt_model *m = NULL;
    if (st == PT_OK) st = pt_model_create(&ev->def, &m, &d);
    if (st != PT_OK) {
        for (int a = 0; a < s->n_analyses; a++) {
            status[a] = st;
            put_message(messages, message_cap, a, &d);
        }
        return st == PT_ERR_NO_MEMORY ? st : PT_OK;
    }
    pt_status result = PT_OK;
    for (int a = 0; a < s->n_analyses; a++) {
        double all[OUT_COUNT_];
        for (int k = 0; k < OUT_COUNT_; k++) all[k] = (double)NAN;
        pt_diag_clear(&d);
        status[a] = run_analysis(b, a, m, all, &d);
        if (status[a] != PT_OK) {
            put_message(messages, message_cap, a, &d);
            if (status[a] == PT_ERR_NO_MEMORY) result = PT_ERR_NO_MEMORY;
            continue;
        }
        for (int k = 0; k < no; k++) {
            int oi = output_index(s->outputs[k]);
            if (outputs[oi].kind == s->analyses[a].kind) out[a * no + k] = all[oi];
        }
    }
    pt_model_destroy(m);
    return result;
}
