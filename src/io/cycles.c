/* cycles.c - driving cycles from CSV text and from the built-in (embedded) set.
 *
 * Accepted columns: time_s (required); exactly one of speed_mps, speed_kmh, speed_mph; at most
 * one of grade (fraction) and grade_pct. Speeds are converted to m/s and grades to fractions
 * here, at the edge. Built-in names are the data/cycles file names without ".csv"; "wltc3b" and
 * "wltc3a" are aliases of the whole class 3 cycles (wltc_class3b, wltc_class3a), "wltc3" of
 * wltc_class3b. Names and aliases match without regard to case; an unknown name near one gets
 * a "did you mean" hint.
 */
#define _POSIX_C_SOURCE 200809L
#include "embedded.h"
#include "io_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_io.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *const accepted_columns = "time_s, speed_mps | speed_kmh | speed_mph, grade | grade_pct";

static const struct {
    const char *alias, *name;
} aliases[] = {{"wltc3b", "wltc_class3b"}, {"wltc3a", "wltc_class3a"}, {"wltc3", "wltc_class3b"}};

static pt_status col_fail(pt_diag *diag, const pt_csv *c, int k, const char *reason)
{
    pt_diag_fail(diag, PT_ERR_PARSE, "header", reason, accepted_columns);
    if (diag) {
        snprintf(diag->file, sizeof diag->file, "%s", c->source);
        diag->line = c->header_line > 0 ? c->header_line : 1;
        diag->column = k >= 0 ? c->header_col[k] : 1;
        if (k >= 0) pt_diag_set_got_text(diag, c->names[k]);
    }
    return PT_ERR_PARSE;
}

pt_status pt_io_cycle_parse(const char *data, size_t size, const char *source, pt_series **out, pt_diag *diag)
{
    *out = NULL;
    pt_csv *c;
    pt_status st = pt_csv_parse(data, size, source, &c, diag);
    if (st != PT_OK) return st;
    int ct = -1, cv = -1, cg = -1;
    double vscale = 1.0, gscale = 1.0;
    for (int k = 0; k < c->ncols; k++) {
        const char *n = c->names[k];
        if (strcmp(n, "time_s") == 0) {
            ct = k;
        } else if (strcmp(n, "speed_mps") == 0 || strcmp(n, "speed_kmh") == 0 || strcmp(n, "speed_mph") == 0) {
            if (cv >= 0) {
                pt_status e = col_fail(diag, c, k, "more than one speed column");
                pt_csv_destroy(c);
                return e;
            }
            cv = k;
            vscale = n[6] == 'm' && n[7] == 'p' && n[8] == 's' ? 1.0 : n[7] == 'm' ? PT_MPS_PER_KMH : PT_MPS_PER_MPH;
        } else if (strcmp(n, "grade") == 0 || strcmp(n, "grade_pct") == 0) {
            if (cg >= 0) {
                pt_status e = col_fail(diag, c, k, "more than one grade column");
                pt_csv_destroy(c);
                return e;
            }
            cg = k;
            gscale = n[5] ? 0.01 : 1.0;
        } else {
            pt_status e = col_fail(diag, c, k, "unknown column");
            pt_csv_destroy(c);
            return e;
        }
    }
    if (ct < 0 || cv < 0) {
        pt_status e = col_fail(diag, c, -1, ct < 0 ? "missing column time_s" : "missing speed column");
        pt_csv_destroy(c);
        return e;
    }
    int n = c->nrows;
    double *t = pt_malloc((size_t)n * sizeof *t), *v = pt_malloc((size_t)n * sizeof *v);
    double *g = cg >= 0 ? pt_malloc((size_t)n * sizeof *g) : NULL;
    pti_io_advise_huge(t, (size_t)n * sizeof *t);
    pti_io_advise_huge(v, (size_t)n * sizeof *v);
    pti_io_advise_huge(g, (size_t)n * sizeof *g);
    if (!t || !v || (cg >= 0 && !g)) {
        pt_free(t);
        pt_free(v);
        pt_free(g);
        pt_csv_destroy(c);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    for (int i = 0; i < n; i++) {
        t[i] = pt_csv_at(c, i, ct);
        v[i] = pt_csv_at(c, i, cv) * vscale;
        if (g) g[i] = pt_csv_at(c, i, cg) * gscale;
        int bad = isnan(t[i]) ? ct : isnan(v[i]) ? cv : (g && isnan(g[i])) ? cg : -1;
        if (bad >= 0) {
            st = pt_diag_fail(diag, PT_ERR_PARSE, c->names[bad], "empty cell", "a number");
            if (diag) {
                snprintf(diag->file, sizeof diag->file, "%s", c->source);
                diag->line = c->row_line[i];
                diag->column = pt_csv_cell_column(c, i, bad);
            }
            break;
        }
    }
    if (st == PT_OK) {
        pt_diag tmp;
        pt_diag_clear(&tmp);
        st = pt_series_adopt(n, t, v, g, out, &tmp); /* owns or frees t, v, g */
        t = v = g = NULL;
        if (st != PT_OK && diag) *diag = tmp;
        if (st != PT_OK && st != PT_ERR_NO_MEMORY && diag) {
            /* the core names the sample index; point at the CSV line and the column name */
            const char *br = strchr(tmp.field, '[');
            int idx = br ? atoi(br + 1) : 0;
            int kc = strncmp(tmp.field, "time_s", 6) == 0 ? ct : strncmp(tmp.field, "speed", 5) == 0 ? cv : cg;
            const char *col = kc >= 0 ? c->names[kc] : "grade";
            snprintf(diag->field, sizeof diag->field, "%s", col);
            if (diag->has_got && cv >= 0 && col == c->names[cv]) diag->got_value /= vscale;
            if (diag->has_got && cg >= 0 && col == c->names[cg]) diag->got_value /= gscale;
            if (tmp.status == PT_ERR_OUT_OF_RANGE && cg >= 0 && col == c->names[cg])
                diag->expected = gscale != 1.0 ? "-100 <= grade_pct <= 100"
                                               : "-1 <= grade <= 1; grade is a fraction, grade_pct a percentage";
            snprintf(diag->file, sizeof diag->file, "%s", c->source);
            diag->line = (idx >= 0 && idx < n) ? c->row_line[idx] : (n > 0 ? c->row_line[n - 1] : 1);
            diag->column = (idx >= 0 && idx < n && kc >= 0) ? pt_csv_cell_column(c, idx, kc) : 1;
        }
    }
    pt_free(t);
    pt_free(v);
    pt_free(g);
    pt_csv_destroy(c);
    return st;
}

/* names compare without regard to ASCII case ("WLTC3b" is wltc3b); no locale involved */
static int same_name(const char *a, const char *b)
{
    for (; *a && *b; a++, b++) {
        unsigned char x = (unsigned char)*a, y = (unsigned char)*b;
        if (x >= 'A' && x <= 'Z') x = (unsigned char)(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = (unsigned char)(y - 'A' + 'a');
        if (x != y) return 0;
    }
    return *a == *b;
}

static const pt_embedded_cycle *find_builtin(const char *name)
{
    for (size_t a = 0; a < sizeof aliases / sizeof aliases[0]; a++)
        if (same_name(name, aliases[a].alias)) name = aliases[a].name;
    for (int i = 0; i < pti_embedded_cycle_count; i++)
        if (same_name(pti_embedded_cycles[i].name, name)) return &pti_embedded_cycles[i];
    return NULL;
}

/* the built-in name or alias nearest to an unknown name, for "did you mean": at most 1 edit
 * for a name of up to 4 letters, 2 for a longer one, or a name the unknown one begins (a
 * prefix of at least 3 letters: "wltc" -> "wltc3b"); NULL when none is near */
static const char *nearest_builtin(const char *name)
{
    char lower[64];
    size_t n = strlen(name);
    if (n >= sizeof lower) return NULL;
    for (size_t i = 0; i <= n; i++) {
        char ch = name[i];
        lower[i] = ch >= 'A' && ch <= 'Z' ? (char)(ch - 'A' + 'a') : ch;
    }
    const char *best = NULL;
    int bd = n <= 4 ? 2 : 3;
    int na = (int)(sizeof aliases / sizeof aliases[0]);
    for (int k = 0; k < na + pti_embedded_cycle_count; k++) {
        const char *cand = k < na ? aliases[k].alias : pti_embedded_cycles[k - na].name;
        int d = pt_edit_distance(lower, cand);
        if (d < bd) {
            bd = d;
            best = cand;
        }
    }
    if (best || n < 3) return best;
    for (int k = 0; k < na + pti_embedded_cycle_count; k++) {
        const char *cand = k < na ? aliases[k].alias : pti_embedded_cycles[k - na].name;
        if (strncmp(cand, lower, n) == 0) return cand;
    }
    return NULL;
}

const char *pt_io_builtin_cycle_alias(int i, const char **name)
{
    if (i < 0 || i >= (int)(sizeof aliases / sizeof aliases[0])) return NULL;
    if (name) *name = aliases[i].name;
    return aliases[i].alias;
}

int pt_io_builtin_cycle_count(void) { return pti_embedded_cycle_count; }
const char *pt_io_builtin_cycle_name(int i)
{
    return i >= 0 && i < pti_embedded_cycle_count ? pti_embedded_cycles[i].name : NULL;
}
int pt_io_builtin_cycle_exists(const char *name) { return find_builtin(name) != NULL; }

pt_status pt_io_cycle_load(const char *arg, pt_series **out, pt_diag *diag)
{
    *out = NULL;
    struct stat sb;
    size_t n = strlen(arg);
    int looks_like_file = strchr(arg, '/') || (n > 4 && strcmp(arg + n - 4, ".csv") == 0);
    if (!looks_like_file) {
        const pt_embedded_cycle *f = find_builtin(arg);
        if (f) return pt_series_create(f->n, f->time_s, f->speed_mps, f->grade, out, diag);
        if (stat(arg, &sb) != 0) {
            pt_diag_fail(diag, PT_ERR_INVALID_ARG, "cycle", "unknown cycle name and no such file", NULL);
            if (diag) {
                pt_diag_set_got_text(diag, arg);
                const char *near = nearest_builtin(arg);
                char hint[PT_DIAG_TEXT_MAX];
                if (near)
                    snprintf(hint, sizeof hint, "did you mean '%s'? ('ptsim cycle list' lists the built-in names)", near);
                else
                    snprintf(hint, sizeof hint, "run 'ptsim cycle list' for the built-in names, or give a CSV file");
                pt_diag_set_hint(diag, hint);
            }
            return PT_ERR_INVALID_ARG;
        }
    }
    char *data;
    size_t size;
    pt_status st = pt_io_read_file(arg, PT_IO_MAX_TEXT_BYTES, &data, &size, diag);
    if (st != PT_OK) return st;
    st = pt_io_cycle_parse(data, size, arg, out, diag);
    pt_free(data);
    return st;
}
