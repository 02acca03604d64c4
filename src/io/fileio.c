/* fileio.c - whole-file reads, directories, text buffers and the error line. Files are written
 * by output sets (outset.c). */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* madvise advice values */
#include "io_internal.h"
#include "pt/pt_io.h"
#include "pt/pt_alloc.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

static void set_file(pt_diag *diag, const char *path)
{
    if (!diag || !path) return;
    size_t n = strlen(path);
    if (n >= sizeof diag->file) n = sizeof diag->file - 1;
    memcpy(diag->file, path, n);
    diag->file[n] = '\0';
    diag->line = 0;
    diag->column = 0;
}

static pt_status io_fail(pt_diag *diag, const char *path, const char *reason, const char *detail)
{
    pt_diag_fail(diag, PT_ERR_IO, "", reason, NULL);
    set_file(diag, path);
    if (detail) pt_diag_set_got_text(diag, detail);
    return PT_ERR_IO;
}

void pti_io_advise_huge(void *p, size_t bytes)
{
#ifdef MADV_HUGEPAGE
    const uintptr_t huge = (uintptr_t)2 << 20;
    if (!p || bytes < 2 * huge) return;
    uintptr_t a = ((uintptr_t)p + huge - 1) & ~(huge - 1), e = ((uintptr_t)p + bytes) & ~(huge - 1);
    if (e > a) (void)madvise((void *)a, e - a, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

pt_status pt_io_read_file(const char *path, size_t max_bytes, char **data, size_t *size, pt_diag *diag)
{
    *data = NULL;
    *size = 0;
    struct stat sb;
    if (stat(path, &sb) != 0) return io_fail(diag, path, "cannot open file", strerror(errno));
    if (S_ISDIR(sb.st_mode)) return io_fail(diag, path, "is a directory, expected a file", NULL);
    if (!S_ISREG(sb.st_mode)) return io_fail(diag, path, "is not a regular file", NULL);
    if ((unsigned long long)sb.st_size > (unsigned long long)max_bytes) {
        pt_diag_fail_value(diag, PT_ERR_IO, "", "file too large (bytes)", (double)sb.st_size,
                           max_bytes == PT_IO_MAX_YAML_BYTES ? "at most 4 MiB" : "at most 256 MiB");
        set_file(diag, path);
        return PT_ERR_IO;
    }
    FILE *f = fopen(path, "rb");
    if (!f) return io_fail(diag, path, "cannot open file", strerror(errno));
    size_t cap = (size_t)sb.st_size + 1;
    char *buf = pt_malloc(cap);
    pti_io_advise_huge(buf, cap);
    if (!buf) {
        fclose(f);
        pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        set_file(diag, path);
        return PT_ERR_NO_MEMORY;
    }
    size_t n = fread(buf, 1, cap - 1, f);
    int err = ferror(f);
    fclose(f);
    if (err) {
        pt_free(buf);
        return io_fail(diag, path, "cannot read file", NULL);
    }
    buf[n] = '\0';
    *data = buf;
    *size = n;
    return PT_OK;
}

pt_status pt_io_mkdirs(const char *dir, pt_diag *diag)
{
    char buf[4096];
    size_t n = strlen(dir);
    if (n == 0) return PT_OK;
    if (n >= sizeof buf) return io_fail(diag, dir, "path too long", NULL);
    memcpy(buf, dir, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] == '/' || buf[i] == '\0') {
            char c = buf[i];
            buf[i] = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return io_fail(diag, dir, "cannot create directory", strerror(errno));
            buf[i] = c;
        }
    }
    struct stat sb;
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) return io_fail(diag, dir, "is not a directory", NULL);
    return PT_OK;
}

/* shortest %g form that reads back to the same double */
static void format_number(double v, char *buf, size_t cap)
{
    if (isnan(v)) {
        snprintf(buf, cap, "NaN");
        return;
    }
    if (isinf(v)) {
        snprintf(buf, cap, v > 0 ? "inf" : "-inf");
        return;
    }
    if (v == floor(v) && fabs(v) < 1e15) { /* whole numbers in full: 4720010, not 4.72001e+06 */
        snprintf(buf, cap, "%.0f", v);
        return;
    }
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, cap, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) return;
    }
}

void pt_io_format_diag(const pt_diag *d, char *buf, size_t cap)
{
    pt_strbuf sb;
    pt_strbuf_init(&sb);
    if (d->file[0]) {
        pt_strbuf_append(&sb, d->file);
        if (d->line > 0) {
            pt_strbuf_printf(&sb, ":%d", d->line);
            if (d->column > 0) pt_strbuf_printf(&sb, ":%d", d->column);
        }
        pt_strbuf_append(&sb, ": ");
    }
    if (d->field[0]) {
        pt_strbuf_append(&sb, d->field);
        pt_strbuf_append(&sb, ": ");
    }
    pt_strbuf_append(&sb, d->reason ? d->reason : pt_status_message(d->status));
    int has_got = d->has_got || d->got_text[0];
    if (has_got || d->expected) {
        pt_strbuf_append(&sb, " (");
        if (has_got) {
            pt_strbuf_append(&sb, "got ");
            if (d->got_text[0]) {
                pt_strbuf_append(&sb, d->got_text);
            } else {
                char num[40];
                format_number(d->got_value, num, sizeof num);
                pt_strbuf_append(&sb, num);
            }
        }
        if (d->expected) {
            pt_strbuf_append(&sb, has_got ? ", expected " : "expected ");
            pt_strbuf_append(&sb, d->expected);
        }
        pt_strbuf_append(&sb, ")");
    }
    if (d->hint[0]) {
        pt_strbuf_append(&sb, "; ");
        pt_strbuf_append(&sb, d->hint);
    }
    /* one harmless line: controls, CR/LF, terminal escapes and bidi overrides from user text
     * (file names, keys, quoted cells) become escapes */
    if (cap > 0) pt_text_escape(sb.data && !sb.failed ? sb.data : "out of memory", buf, cap);
    pt_strbuf_free(&sb);
}

/* ---- text ---------------------------------------------------------------------------- */

const char *pti_utf16_kind(const char *data, size_t size)
{
    const unsigned char *u = (const unsigned char *)data;
    if (size >= 2 && u[0] == 0xFF && u[1] == 0xFE) return "UTF-16 little-endian";
    if (size >= 2 && u[0] == 0xFE && u[1] == 0xFF) return "UTF-16 big-endian";
    /* no mark: ASCII characters as (c, 0) or (0, c) pairs over the first 64 bytes (at least 2) */
    size_t n = size < 64 ? size & ~(size_t)1 : 64;
    if (n < 4) return NULL;
    int le = 1, be = 1;
    for (size_t i = 0; i < n; i += 2) {
        le &= u[i] != 0 && u[i] < 0x80 && u[i + 1] == 0;
        be &= u[i] == 0 && u[i + 1] != 0 && u[i + 1] < 0x80;
    }
    return le ? "UTF-16 little-endian" : be ? "UTF-16 big-endian" : NULL;
}

int pt_utf8_decode(const char *s, size_t n, unsigned *cp)
{
    const unsigned char *u = (const unsigned char *)s;
    if (n == 0) return 0;
    if (u[0] < 0x80) {
        *cp = u[0];
        return 1;
    }
    int len = u[0] >= 0xC2 && u[0] <= 0xDF ? 2 : u[0] >= 0xE0 && u[0] <= 0xEF ? 3 : u[0] >= 0xF0 && u[0] <= 0xF4 ? 4 : 0;
    if (len == 0 || (size_t)len > n) return 0;
    unsigned c = u[0] & (0x7Fu >> len);
    for (int i = 1; i < len; i++) {
        if ((u[i] & 0xC0) != 0x80) return 0;
        c = (c << 6) | (u[i] & 0x3Fu);
    }
    /* overlong 3- and 4-byte forms, surrogates, beyond the last code point */
    if ((len == 3 && c < 0x800) || (len == 4 && (c < 0x10000 || c > 0x10FFFF)) || (c >= 0xD800 && c <= 0xDFFF))
        return 0;
    *cp = c;
    return len;
}

int pt_text_unsafe(unsigned cp)
{
    return cp < 0x20 || (cp >= 0x7F && cp <= 0x9F) || cp == 0x061C || cp == 0x200E || cp == 0x200F ||
           (cp >= 0x2028 && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069);
}

char *pt_text_escape(const char *s, char *out, size_t cap)
{
    size_t n = strlen(s), k = 0;
    if (cap == 0) return out;
    for (size_t i = 0; i < n;) {
        unsigned cp = 0;
        int len = pt_utf8_decode(s + i, n - i, &cp);
        char esc[16];
        const char *piece = esc;
        size_t plen;
        if (len == 0) {
            snprintf(esc, sizeof esc, "\\x%02x", (unsigned char)s[i]);
            len = 1;
        } else if (!pt_text_unsafe(cp)) {
            piece = s + i;
        } else if (cp == '\n' || cp == '\r' || cp == '\t') {
            snprintf(esc, sizeof esc, "\\%c", cp == '\n' ? 'n' : cp == '\r' ? 'r' : 't');
        } else if (cp < 0x80) {
            snprintf(esc, sizeof esc, "\\x%02x", cp);
        } else {
            snprintf(esc, sizeof esc, "\\u%04x", cp);
        }
        plen = piece == esc ? strlen(esc) : (size_t)len;
        if (k + plen >= cap) break; /* cut before a character or an escape, never inside one */
        memcpy(out + k, piece, plen);
        k += plen;
        i += (size_t)len;
    }
    out[k] = '\0';
    return out;
}

void pt_strbuf_init(pt_strbuf *sb)
{
    sb->data = NULL;
    sb->len = sb->cap = 0;
    sb->failed = 0;
}

void pt_strbuf_free(pt_strbuf *sb)
{
    pt_free(sb->data);
    pt_strbuf_init(sb);
}

static int reserve(pt_strbuf *sb, size_t extra)
{
    if (sb->failed) return 0;
    if (sb->len + extra + 1 <= sb->cap) return 1;
    size_t cap = sb->cap ? sb->cap : 256;
    while (cap < sb->len + extra + 1) cap *= 2;
    char *p = pt_realloc(sb->data, cap);
    if (!p) {
        sb->failed = 1;
        return 0;
    }
    sb->data = p;
    sb->cap = cap;
    return 1;
}

void pt_strbuf_append(pt_strbuf *sb, const char *text)
{
    size_t n = strlen(text);
    if (!reserve(sb, n)) return;
    memcpy(sb->data + sb->len, text, n + 1);
    sb->len += n;
}

void pt_strbuf_printf(pt_strbuf *sb, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char small[256];
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        sb->failed = 1;
        return;
    }
    if ((size_t)n < sizeof small) {
        pt_strbuf_append(sb, small);
        return;
    }
    if (!reserve(sb, (size_t)n)) return;
    va_start(ap, fmt);
    vsnprintf(sb->data + sb->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    sb->len += (size_t)n;
}
