/* csv.c - numeric CSV tables over libcsv.
 *
 * libcsv does the RFC 4180 field splitting and quoting. Around it this file adds: comment and
 * metadata lines ("# key: value"), a header row, number parsing with the line and column of a
 * bad cell, ragged-row detection, and a refusal of binary data. The text is fed to libcsv one
 * line at a time so every row knows the line it started on.
 */
#define _POSIX_C_SOURCE 200809L
#include "io_internal.h"
#include "pt/pt_io.h"
#include "pt/pt_alloc.h"

#include <csv.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define MAX_COLS 256
#define MAX_FIELD 256

typedef struct parse_state {
    pt_csv *csv;
    pt_diag *diag;
    pt_status status;
    int line;           /* line being fed */
    int row_line;       /* line where the current row started */
    const char *line_text; /* start of the row's first line */
    size_t line_len;
    int nfields;
    char fields[MAX_COLS][MAX_FIELD];
    int too_many, too_long;
    int cols_known;     /* the fast path filled cols[] while splitting the line */
    int cols[MAX_COLS];
    size_t cap_rows;
    size_t est_rows;    /* lines in the text: the first allocation of rows holds them all */
} parse_state;

static char *dup_text(const char *s, size_t n)
{
    char *p = pt_malloc(n + 1);
    if (p) {
        memcpy(p, s, n);
        p[n] = '\0';
    }
    return p;
}

static pt_status fail_at(parse_state *ps, int line, int col, const char *field, const char *reason,
                         const char *got, const char *expected)
{
    if (ps->status != PT_OK) return ps->status;
    pt_diag *d = ps->diag;
    pt_diag_fail(d, PT_ERR_PARSE, field, reason, expected);
    if (d) {
        size_t n = strlen(ps->csv->source);
        memcpy(d->file, ps->csv->source, n + 1);
        d->line = line;
        d->column = col;
        if (got) pt_diag_set_got_text(d, got);
    }
    ps->status = PT_ERR_PARSE;
    return PT_ERR_PARSE;
}

/* 1-based columns where the fields of the row's first line start (quotes respected), in one
 * pass; fields past a line break inside quotes keep the last column found. */
static void field_columns(const parse_state *ps, int *cols, int nf)
{
    int f = 0, quoted = 0;
    if (nf > 0) cols[0] = 1;
    for (size_t i = 0; i < ps->line_len && f + 1 < nf; i++) {
        char c = ps->line_text[i];
        if (c == '"') quoted = !quoted;
        if (c == ',' && !quoted) cols[++f] = i + 2 > (size_t)INT32_MAX ? INT32_MAX : (int)i + 2;
    }
    for (int k = f + 1; k < nf; k++) cols[k] = cols[f];
}

static int field_column(const parse_state *ps, int k)
{
    int cols[MAX_COLS];
    field_columns(ps, cols, k + 1);
    return cols[k];
}

static void on_field(void *data, size_t len, void *user)
{
    parse_state *ps = user;
    if (ps->nfields >= MAX_COLS) {
        ps->too_many = 1;
        return;
    }
    if (len >= MAX_FIELD) {
        ps->too_long = 1;
        len = MAX_FIELD - 1;
    }
    memcpy(ps->fields[ps->nfields], data, len);
    ps->fields[ps->nfields][len] = '\0';
    ps->nfields++;
}

/* Powers of ten that a double holds exactly (10^22 < 2^53 * 2^22 is the last). */
static const double exact_pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                       1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* A decimal number as strtod reads it. The common case of a cycle or map cell - an optional
 * sign, at most 19 digits with an optional point and exponent, a significand w <= 2^53 and a
 * decimal exponent e with |e| <= 22 - is w * 10^e or w / 10^-e: both operands are exact
 * doubles, so the one IEEE operation rounds correctly and gives strtod's own result (Clinger,
 * "How to read floating point numbers accurately", PLDI 1990, the fast path). Everything
 * else (more digits, large exponents, hexadecimal, inf, nan, stray characters) goes to strtod,
 * with errno as strtod sets it. *end is left where strtod would leave it for an accepted number. */
static double parse_number(char *s, char **end)
{
    char *p = s;
    int neg = 0;
    if (*p == '-' || *p == '+') neg = *p++ == '-';
    uint64_t w = 0;
    int digits = 0, frac = 0, any = 0;
    while (*p >= '0' && *p <= '9') {
        if (w || *p != '0') digits++;
        w = w * 10u + (uint64_t)(*p++ - '0');
        any = 1;
        if (digits > 19) goto slow;
    }
    if (*p == '.') {
        p++;
        while (*p >= '0' && *p <= '9') {
            if (w || *p != '0') digits++;
            w = w * 10u + (uint64_t)(*p++ - '0');
            frac++;
            any = 1;
            if (digits > 19) goto slow;
        }
    }
    if (!any) goto slow;
    int e = -frac;
    if (*p == 'e' || *p == 'E') {
        char *q = p + 1;
        int eneg = 0, ev = 0;
        if (*q == '-' || *q == '+') eneg = *q++ == '-';
        if (!(*q >= '0' && *q <= '9')) goto slow;
        while (*q >= '0' && *q <= '9') {
            ev = ev * 10 + (*q++ - '0');
            if (ev > 400) goto slow;
        }
        e += eneg ? -ev : ev;
        p = q;
    }
    if (*p != '\0' || w > (UINT64_C(1) << 53) || e < -22 || e > 22) goto slow;
    double v = (double)w;
    v = e < 0 ? v / exact_pow10[-e] : v * exact_pow10[e];
    *end = p;
    return neg ? -v : v;
slow:
    return strtod(s, end);
}

static void trim(char *s)
{
    size_t n = strlen(s), i = 0;
    while (n && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
    while (s[i] && isspace((unsigned char)s[i])) i++;
    if (i) memmove(s, s + i, n - i + 1);
}

/* A column name of a table header: letters, digits, space, tab and _-.,;()/%[]^+#, or UTF-8. A first line
 * with anything else (':' '$' '*' '=' '<' ...) is not a CSV table, and is refused without quoting
 * it: naming a password or configuration file as a map must not print its lines. */
static int name_like(const char *s)
{
    for (; *s; s++) {
        unsigned char ch = (unsigned char)*s;
        if (!(isalnum(ch) || ch >= 0x80 || strchr(" \t_-.,;()/%[]^+#", ch))) return 0;
    }
    return 1;
}

static void on_row(int term, void *user)
{
    (void)term;
    parse_state *ps = user;
    pt_csv *c = ps->csv;
    int nf = ps->nfields;
    ps->nfields = 0;
    if (ps->status != PT_OK) return;
    if (ps->too_many) {
        fail_at(ps, ps->row_line, 1, "", "too many columns", NULL, "at most 256");
        return;
    }
    if (ps->too_long) {
        fail_at(ps, ps->row_line, 1, "", "a cell is longer than 255 characters", NULL, NULL);
        return;
    }
    if (!c->names) {
        c->names = pt_calloc((size_t)nf, sizeof *c->names);
        if (!c->names) {
            ps->status = pt_diag_fail(ps->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
            return;
        }
        c->ncols = nf;
        c->header_line = ps->row_line;
        c->header_col = pt_calloc((size_t)nf, sizeof *c->header_col);
        if (!c->header_col) {
            ps->status = pt_diag_fail(ps->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
            return;
        }
        field_columns(ps, c->header_col, nf);
        for (int k = 0; k < nf; k++) {
            trim(ps->fields[k]);
            if (!ps->fields[k][0]) {
                fail_at(ps, ps->row_line, c->header_col[k], "header", "empty column name", NULL, "a name for every column");
                return;
            }
            if (!name_like(ps->fields[k])) {
                fail_at(ps, ps->row_line, 1, "", "not a CSV table: the first line is not a header of column names", NULL,
                        "names of letters, digits and _-.()/%[] such as time_s,speed_mps");
                return;
            }
            for (int j = 0; j < k; j++) {
                if (strcmp(c->names[j], ps->fields[k]) == 0) {
                    fail_at(ps, ps->row_line, c->header_col[k], "header", "duplicate column name",
                            ps->fields[k], "unique names");
                    return;
                }
            }
            c->names[k] = dup_text(ps->fields[k], strlen(ps->fields[k]));
            if (!c->names[k]) {
                ps->status = pt_diag_fail(ps->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
                return;
            }
        }
        /* one column whose name holds a ';' or a tab: another separator (every table ptsim
         * reads has two columns or more) */
        const char *sep = nf != 1                        ? NULL
                          : strchr(c->names[0], ';')      ? "one column only: the header looks separated by ';'"
                          : strchr(c->names[0], '\t')     ? "one column only: the header looks separated by tabs"
                                                          : NULL;
        if (sep) {
            fail_at(ps, ps->row_line, 1, "header", sep, c->names[0], "columns separated by ','");
            if (ps->diag) pt_diag_set_hint(ps->diag, "ptsim reads comma-separated values: save the file with ',' between columns");
        }
        return;
    }
    if (nf != c->ncols) {
        char got[96];
        snprintf(got, sizeof got, "%d field%s where the header has %d", nf, nf == 1 ? "" : "s", c->ncols);
        /* point at the first extra field, or at the end of a short row */
        int col = nf > c->ncols ? field_column(ps, c->ncols) : (int)(ps->line_len > INT32_MAX - 2 ? INT32_MAX - 2 : ps->line_len) + 1;
        while (nf < c->ncols && col > 1 && (ps->line_text[col - 2] == '\r')) col--;
        fail_at(ps, ps->row_line, col, "", "ragged row: wrong number of fields", got, NULL);
        return;
    }
    if ((size_t)c->nrows == ps->cap_rows) {
        size_t cap = ps->cap_rows ? ps->cap_rows * 2 : ps->est_rows > 1024 ? ps->est_rows : 1024;
        double *v = pt_realloc(c->values, cap * (size_t)c->ncols * sizeof *v);
        if (!v) {
            ps->status = pt_diag_fail(ps->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
            return;
        }
        c->values = v;
        int *l = pt_realloc(c->row_line, cap * sizeof *l);
        if (!l) {
            ps->status = pt_diag_fail(ps->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
            return;
        }
        c->row_line = l;
        int *cc = pt_realloc(c->cell_col, cap * (size_t)c->ncols * sizeof *cc);
        if (!cc) {
            ps->status = pt_diag_fail(ps->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
            return;
        }
        c->cell_col = cc;
        if (!ps->cap_rows) { /* the first, text-sized block: nothing written into it yet */
            pti_io_advise_huge(v, cap * (size_t)c->ncols * sizeof *v);
            pti_io_advise_huge(l, cap * sizeof *l);
            pti_io_advise_huge(cc, cap * (size_t)c->ncols * sizeof *cc);
        }
        ps->cap_rows = cap;
    }
    double *row = c->values + (size_t)c->nrows * (size_t)c->ncols;
    int *cols = c->cell_col + (size_t)c->nrows * (size_t)c->ncols;
    if (ps->cols_known) memcpy(cols, ps->cols, (size_t)nf * sizeof *cols);
    else field_columns(ps, cols, nf);
    for (int k = 0; k < nf; k++) {
        char *s = ps->fields[k];
        trim(s);
        if (!*s) {
            row[k] = NAN;
            continue;
        }
        char *end = NULL;
        errno = 0;
        double v = parse_number(s, &end);
        if (end == s || *end != '\0') {
            fail_at(ps, ps->row_line, cols[k], c->names[k], "not a number", s, "a decimal number");
            return;
        }
        if (errno == ERANGE && fabs(v) == HUGE_VAL) { /* 1e400: a number, too large for a double */
            fail_at(ps, ps->row_line, cols[k], c->names[k], "number out of range", s, "a magnitude below 1.8e308");
            return;
        }
        if (!isfinite(v)) {
            fail_at(ps, ps->row_line, cols[k], c->names[k], "not a finite number", s, "finite");
            return;
        }
        row[k] = v;
    }
    c->row_line[c->nrows] = ps->row_line;
    c->nrows++;
}

/* A data line without quotes needs no RFC 4180 state machine: it is split at its commas here
 * and handed to on_row as libcsv would hand it (the spaces and tabs libcsv strips from the ends
 * of an unquoted field, on_row trims anyway), with the columns found on the way. s is the line
 * without its terminator. Returns 0 to leave the line to libcsv: a line with a quote, a blank
 * line (libcsv skips those), or a line past the column or cell-length limits (whose errors the
 * libcsv path reports). */
static int split_plain_line(parse_state *ps, const char *s, size_t n)
{
    if (n && s[n - 1] == '\r') n--;
    if (memchr(s, '"', n)) return 0;
    size_t i = 0;
    while (i < n && (s[i] == ' ' || s[i] == '\t')) i++;
    if (i == n) return 0;
    int nf = 0;
    size_t start = 0;
    for (;;) {
        const char *comma = memchr(s + start, ',', n - start);
        size_t j = comma ? (size_t)(comma - s) : n;
        if (nf >= MAX_COLS || j - start >= MAX_FIELD) {
            ps->nfields = 0;
            return 0;
        }
        memcpy(ps->fields[nf], s + start, j - start);
        ps->fields[nf][j - start] = '\0';
        ps->cols[nf] = start + 1 > (size_t)INT32_MAX ? INT32_MAX : (int)start + 1;
        nf++;
        if (j == n) break;
        start = j + 1;
    }
    ps->nfields = nf;
    ps->cols_known = 1;
    on_row(0, ps);
    ps->cols_known = 0;
    return 1;
}

static int add_meta(pt_csv *c, const char *line, size_t len)
{
    /* "# key: value" */
    size_t i = 1;
    while (i < len && line[i] == ' ') i++;
    size_t k0 = i;
    while (i < len && line[i] != ':' && !isspace((unsigned char)line[i])) i++;
    if (i >= len || line[i] != ':' || i == k0) return 1;
    size_t k1 = i++;
    while (i < len && line[i] == ' ') i++;
    size_t v1 = len;
    while (v1 > i && isspace((unsigned char)line[v1 - 1])) v1--;
    char **keys = pt_realloc(c->meta_keys, (size_t)(c->n_meta + 1) * sizeof *keys);
    if (!keys) return 0;
    c->meta_keys = keys;
    char **vals = pt_realloc(c->meta_values, (size_t)(c->n_meta + 1) * sizeof *vals);
    if (!vals) return 0;
    c->meta_values = vals;
    keys[c->n_meta] = dup_text(line + k0, k1 - k0);
    vals[c->n_meta] = dup_text(line + i, v1 - i);
    if (!keys[c->n_meta] || !vals[c->n_meta]) {
        pt_free(keys[c->n_meta]);
        pt_free(vals[c->n_meta]);
        return 0;
    }
    c->n_meta++;
    return 1;
}

pt_status pt_csv_parse(const char *data, size_t size, const char *source, pt_csv **out, pt_diag *diag)
{
    *out = NULL;
    pt_csv *c = pt_calloc(1, sizeof *c);
    parse_state *ps = pt_calloc(1, sizeof *ps);
    if (!c || !ps) {
        pt_free(c);
        pt_free(ps);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    size_t sn = strlen(source ? source : "");
    if (sn >= sizeof c->source) sn = sizeof c->source - 1;
    memcpy(c->source, source ? source : "", sn);
    c->source[sn] = '\0';
    ps->csv = c;
    ps->diag = diag;
    ps->status = PT_OK;

    size_t pos = 0;
    if (size >= 3 && (unsigned char)data[0] == 0xEF && (unsigned char)data[1] == 0xBB && (unsigned char)data[2] == 0xBF)
        pos = 3;
    const char *utf16 = pti_utf16_kind(data, size);
    if (utf16) {
        fail_at(ps, 1, 1, "", "the file is UTF-16 text, not UTF-8", utf16, "CSV text in UTF-8 (save it as UTF-8)");
        goto done;
    }
    /* binary data: NUL or control bytes other than tab, CR, LF; the same pass counts the lines,
     * which size the first allocation of rows */
    for (size_t i = pos; i < size; i++) {
        unsigned char ch = (unsigned char)data[i];
        ps->est_rows += ch == '\n';
        if (ch == 0 || (ch < 0x20 && ch != '\t' && ch != '\r' && ch != '\n')) {
            int line = 1, col = 1;
            for (size_t j = 0; j < i; j++) {
                if (data[j] == '\n') {
                    line++;
                    col = 1;
                } else {
                    col++;
                }
            }
            ps->line = line;
            fail_at(ps, line, col, "", "binary data in a text file", NULL, "CSV text");
            goto done;
        }
    }
    struct csv_parser p;
    if (csv_init(&p, CSV_APPEND_NULL) != 0) {
        ps->status = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        goto done;
    }
    /* libcsv's field buffer comes from the library's allocator too */
    csv_set_realloc_func(&p, pt_realloc);
    csv_set_free_func(&p, pt_free);
    int line = 0;
    while (pos < size && ps->status == PT_OK) {
        size_t end = pos;
        /* a line ends at LF, CR LF, or a lone CR (old Mac files: libcsv ends rows there too) */
        while (end < size && data[end] != '\n' && !(data[end] == '\r' && (end + 1 >= size || data[end + 1] != '\n')))
            end++;
        size_t len = end - pos + (end < size ? 1 : 0);
        line++;
        ps->line = line;
        int at_row_start = p.pstate == 0;
        if (at_row_start) {
            size_t k = pos;
            while (k < pos + len && (data[k] == ' ' || data[k] == '\t')) k++;
            if (k < pos + len && data[k] == '#') {
                if (!c->names && !add_meta(c, data + k, end - k)) {
                    ps->status = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
                    break;
                }
                pos += len;
                continue;
            }
            ps->row_line = line;
            ps->line_text = data + pos;
            ps->line_len = end - pos;
            if (c->names && split_plain_line(ps, data + pos, end - pos)) {
                pos += len;
                continue;
            }
        }
        if (csv_parse(&p, data + pos, len, on_field, on_row, ps) != len) {
            if (csv_error(&p) == CSV_ENOMEM) ps->status = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
            else fail_at(ps, line, 1, "", csv_strerror(csv_error(&p)), NULL, NULL);
            break;
        }
        pos += len;
    }
    if (ps->status == PT_OK) {
        if (p.pstate != 0 && p.quoted) {
            fail_at(ps, ps->row_line, field_column(ps, ps->nfields < MAX_COLS ? ps->nfields : MAX_COLS - 1), "",
                    "unterminated quoted field", NULL, "a closing \" before the end of the file");
        } else {
            csv_fini(&p, on_field, on_row, ps);
        }
    }
    csv_free(&p);
    if (ps->status == PT_OK && !c->names) fail_at(ps, 1, 1, "", "empty file: no header row", NULL, "a header row and data");
    if (ps->status == PT_OK && c->nrows == 0) fail_at(ps, line > 0 ? line : 1, 1, "", "no data rows after the header", NULL, NULL);
done:;
    pt_status st = ps->status;
    pt_free(ps);
    if (st != PT_OK) {
        if (diag && !diag->file[0]) {
            size_t n = strlen(c->source);
            memcpy(diag->file, c->source, n + 1);
        }
        pt_csv_destroy(c);
        return st;
    }
    *out = c;
    return PT_OK;
}

pt_status pt_csv_load(const char *path, pt_csv **out, pt_diag *diag)
{
    char *data;
    size_t size;
    *out = NULL;
    pt_status st = pt_io_read_file(path, PT_IO_MAX_TEXT_BYTES, &data, &size, diag);
    if (st != PT_OK) return st;
    st = pt_csv_parse(data, size, path, out, diag);
    pt_free(data);
    return st;
}

void pt_csv_destroy(pt_csv *c)
{
    if (!c) return;
    for (int k = 0; c->names && k < c->ncols; k++) pt_free(c->names[k]);
    pt_free(c->names);
    for (int k = 0; k < c->n_meta; k++) {
        pt_free(c->meta_keys[k]);
        pt_free(c->meta_values[k]);
    }
    pt_free(c->meta_keys);
    pt_free(c->meta_values);
    pt_free(c->values);
    pt_free(c->row_line);
    pt_free(c->cell_col);
    pt_free(c->header_col);
    pt_free(c);
}

int pt_csv_column(const pt_csv *c, const char *name)
{
    for (int k = 0; k < c->ncols; k++)
        if (strcmp(c->names[k], name) == 0) return k;
    return -1;
}

const char *pt_csv_meta(const pt_csv *c, const char *key)
{
    for (int k = 0; k < c->n_meta; k++)
        if (strcmp(c->meta_keys[k], key) == 0) return c->meta_values[k];
    return NULL;
}
