/* outset.c - output sets: the files of one command, complete or absent.
 *
 * A set belongs to one directory. Each file added is written at once to its own temporary in
 * that directory, "DIR/.NAME.tmp.XXXXXX" with a random suffix, created exclusively
 * (O_CREAT|O_EXCL|O_NOFOLLOW, mode 0600, so a planted symlink or file is never followed or
 * reused: another name is drawn), written with every write(2) checked, fchmod'ed to 0666 less
 * the umask, fsync'ed and closed (both checked). Nothing has a final name yet.
 *
 * Commit renames the temporaries into place one by one and then fsyncs the directory. A rename
 * can fail halfway through the set, so before it the entry already at the final name (an
 * earlier run's output) is kept as a hard link "DIR/.NAME.bak.XXXXXX"; when a rename or the
 * directory fsync fails, every file already renamed is put back (its old version restored from
 * the link, or removed when there was none), every remaining temporary is removed, and the
 * directory is as it was before the command. Destroying a set that was not committed removes
 * its temporaries.
 *
 * Test hook: pt_io_outset_fail_at(set, k) makes the k-th checked operation of the set (write,
 * fsync, close, rename, directory fsync) fail with ENOSPC, as a full disk would.
 */
#define _POSIX_C_SOURCE 200809L
#include "io_internal.h"
#include "pt/pt_alloc.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct outset_file {
    char *path; /* DIR/NAME */
    char *tmp;  /* the complete temporary, NULL once renamed or removed */
    char *bak;  /* link to the entry that was at path before commit, or NULL */
    int renamed;
} outset_file;

struct pt_io_outset {
    char *dir;
    mode_t mode; /* 0666 less the umask */
    outset_file *files;
    int n, cap;
    int ops, fail_at; /* the fault hook: ops counts checked operations */
    int committed;
    struct stat inputs[PT_IO_OUTSET_MAX_INPUTS];
    int n_inputs;
    uint64_t rng;
};

/* the fault hook: 1 when this operation is the one that must fail */
static int inject(pt_io_outset *s)
{
    if (!s) return 0;
    s->ops++;
    if (s->fail_at > 0 && s->ops == s->fail_at) {
        errno = ENOSPC;
        return 1;
    }
    return 0;
}

static pt_status fail(pt_diag *diag, const char *path, const char *reason, int err)
{
    pt_diag_fail(diag, PT_ERR_IO, "", reason, NULL);
    if (diag) {
        snprintf(diag->file, sizeof diag->file, "%s", path);
        diag->line = diag->column = 0;
        if (err) pt_diag_set_got_text(diag, strerror(err));
    }
    return PT_ERR_IO;
}

static char *join(const char *dir, const char *a, const char *b, const char *c)
{
    size_t n = strlen(dir) + strlen(a) + strlen(b) + strlen(c) + 2;
    char *p = pt_malloc(n);
    if (p) snprintf(p, n, "%s/%s%s%s", dir, a, b, c);
    return p;
}

/* xorshift64*: only to spread the names; exclusive creation is what makes them safe */
static void random_suffix(pt_io_outset *s, char out[7])
{
    static const char alphabet[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    s->rng ^= s->rng >> 12;
    s->rng ^= s->rng << 25;
    s->rng ^= s->rng >> 27;
    uint64_t r = s->rng * 2685821657736338717ull;
    for (int i = 0; i < 6; i++, r >>= 6) out[i] = alphabet[r % 62];
    out[6] = '\0';
}

/* Creates DIR/.NAME.KIND.XXXXXX exclusively; returns the path (fd in *fd when fd is not NULL,
 * else the name is reserved by link(2) from link_from). NULL with errno set on failure. */
static char *make_unique(pt_io_outset *s, const char *name, const char *kind, int *fd, const char *link_from)
{
    for (int attempt = 0; attempt < 100; attempt++) {
        char suffix[7], mid[32];
        random_suffix(s, suffix);
        snprintf(mid, sizeof mid, ".%s.%s", kind, suffix);
        char *p = join(s->dir, ".", name, mid);
        if (!p) {
            errno = ENOMEM;
            return NULL;
        }
        int ok;
        if (fd) {
            *fd = open(p, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
            ok = *fd >= 0;
        } else {
            ok = link(link_from, p) == 0; /* fails on an existing name, never follows it */
        }
        if (ok) return p;
        int err = errno;
        pt_free(p);
        if (err != EEXIST) {
            errno = err;
            return NULL;
        }
    }
    errno = EEXIST;
    return NULL;
}

pt_status pt_io_outset_create(const char *dir, pt_io_outset **out, pt_diag *diag)
{
    *out = NULL;
    if (!dir || !*dir) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "output directory missing", NULL);
    if (pt_io_mkdirs(dir, diag) != PT_OK) return PT_ERR_IO;
    pt_io_outset *s = pt_calloc(1, sizeof *s);
    if (!s || !(s->dir = pt_malloc(strlen(dir) + 1))) {
        pt_free(s);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    strcpy(s->dir, dir);
    /* the umask can only be read by setting it; the pair is not thread-safe (see pt_io.h) */
    mode_t mask = umask(022);
    umask(mask);
    s->mode = 0666 & ~mask;
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    s->rng = ((uint64_t)ts.tv_nsec << 20) ^ (uint64_t)ts.tv_sec ^ ((uint64_t)getpid() << 40) ^ (uint64_t)(uintptr_t)s;
    if (!s->rng) s->rng = 88172645463325252ull;
    *out = s;
    return PT_OK;
}

void pt_io_outset_fail_at(pt_io_outset *set, int k)
{
    if (set) set->fail_at = k;
}

const char *pt_io_outset_dir(const pt_io_outset *set) { return set ? set->dir : NULL; }

pt_status pt_io_outset_protect(pt_io_outset *set, const char *path)
{
    struct stat sb;
    if (!path || stat(path, &sb) != 0 || !S_ISREG(sb.st_mode)) return PT_OK; /* not a file: nothing to protect */
    if (set->n_inputs == PT_IO_OUTSET_MAX_INPUTS) return PT_ERR_SIZE;
    set->inputs[set->n_inputs++] = sb;
    return PT_OK;
}

/* writes all of data to fd, each write(2) checked and counted (s may be NULL: no hook) */
static int write_all(pt_io_outset *s, int fd, const char *data, size_t size)
{
    const size_t chunk = 64 * 1024;
    while (size > 0) {
        if (inject(s)) return -1;
        ssize_t w = write(fd, data, size < chunk ? size : chunk);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            if (w == 0) errno = EIO;
            return -1;
        }
        data += w;
        size -= (size_t)w;
    }
    return 0;
}

pt_status pt_io_outset_add(pt_io_outset *s, const char *name, const char *data, size_t size, pt_diag *diag)
{
    if (s->committed) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "output set already committed", NULL);
    if (!*name || strchr(name, '/')) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "not a file name", NULL);
    char *path = join(s->dir, name, "", "");
    if (!path) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    /* a name added again replaces its pending version (the last one wins, as a rewrite would) */
    for (int i = 0; i < s->n; i++) {
        if (strcmp(s->files[i].path, path) == 0) {
            unlink(s->files[i].tmp);
            pt_free(s->files[i].tmp);
            pt_free(s->files[i].path);
            s->files[i] = s->files[--s->n];
            break;
        }
    }
    struct stat sb;
    if (stat(path, &sb) == 0) {
        for (int i = 0; i < s->n_inputs; i++) {
            if (sb.st_dev == s->inputs[i].st_dev && sb.st_ino == s->inputs[i].st_ino) {
                fail(diag, path, "is an input of this command; the output would replace it", 0);
                if (diag) diag->status = PT_ERR_INVALID_ARG;
                pt_diag_set_hint(diag, "choose another output directory");
                pt_free(path);
                return PT_ERR_INVALID_ARG;
            }
        }
    }
    if (s->n == s->cap) {
        int cap = s->cap ? 2 * s->cap : 8;
        outset_file *f = pt_realloc(s->files, (size_t)cap * sizeof *f);
        if (!f) {
            pt_free(path);
            return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        }
        s->files = f;
        s->cap = cap;
    }
    int fd = -1;
    char *tmp = make_unique(s, name, "tmp", &fd, NULL);
    if (!tmp && errno == ENOMEM) {
        pt_free(path);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    if (!tmp) {
        pt_status st = fail(diag, path, "cannot create a temporary file", errno);
        pt_free(path);
        return st;
    }
    int ok = fchmod(fd, s->mode) == 0 && write_all(s, fd, data, size) == 0 && !inject(s) && fsync(fd) == 0;
    int err = ok ? 0 : errno;
    int hook = inject(s); /* the close is checked (and counted) too; fd is closed either way */
    if (close(fd) != 0 && !err) err = errno;
    if (hook && !err) err = ENOSPC;
    if (err) {
        unlink(tmp);
        pt_free(tmp);
        pt_status st = fail(diag, path, "cannot write file", err);
        pt_free(path);
        return st;
    }
    s->files[s->n++] = (outset_file){path, tmp, NULL, 0};
    return PT_OK;
}

/* puts the directory back as it was: renamed files restored or removed, temporaries removed */
static void roll_back(pt_io_outset *s)
{
    for (int i = 0; i < s->n; i++) {
        outset_file *f = &s->files[i];
        if (f->renamed) {
            if (!(f->bak && rename(f->bak, f->path) == 0)) unlink(f->path);
            f->renamed = 0;
        }
        if (f->bak) unlink(f->bak); /* still there when not restored */
        if (f->tmp) unlink(f->tmp);
        pt_free(f->bak);
        pt_free(f->tmp);
        f->bak = f->tmp = NULL;
    }
}

pt_status pt_io_outset_commit(pt_io_outset *s, pt_diag *diag)
{
    if (s->committed) return PT_OK;
    s->committed = 1;
    for (int i = 0; i < s->n; i++) {
        outset_file *f = &s->files[i];
        struct stat sb;
        if (lstat(f->path, &sb) == 0 && !S_ISDIR(sb.st_mode)) {
            f->bak = make_unique(s, strrchr(f->path, '/') + 1, "bak", NULL, f->path);
            /* without hard links (some file systems) the old version cannot be kept: the set is
             * still all or nothing, but a failed commit then removes that file. Out of memory
             * is a failure like any other. */
            if (!f->bak && errno == ENOMEM) {
                roll_back(s);
                return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
            }
        }
        int err = 0;
        if (inject(s) || rename(f->tmp, f->path) != 0) err = errno;
        if (err) {
            char path[PT_DIAG_FILE_MAX];
            snprintf(path, sizeof path, "%s", f->path);
            roll_back(s);
            return fail(diag, path, "cannot write file", err);
        }
        f->renamed = 1;
        pt_free(f->tmp);
        f->tmp = NULL;
    }
    /* the renames are durable only once the directory is */
    int dfd = open(s->dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    int err = 0;
    if (inject(s) || dfd < 0 || fsync(dfd) != 0) err = errno;
    if (dfd >= 0) close(dfd);
    if (err && err != EINVAL) { /* EINVAL: the file system cannot sync a directory */
        roll_back(s);
        return fail(diag, s->dir, "cannot write directory", err);
    }
    for (int i = 0; i < s->n; i++) {
        if (s->files[i].bak) unlink(s->files[i].bak);
        pt_free(s->files[i].bak);
        s->files[i].bak = NULL;
    }
    return PT_OK;
}

void pt_io_outset_destroy(pt_io_outset *s)
{
    if (!s) return;
    if (!s->committed) roll_back(s);
    for (int i = 0; i < s->n; i++) {
        pt_free(s->files[i].path);
        pt_free(s->files[i].tmp);
        pt_free(s->files[i].bak);
    }
    pt_free(s->files);
    pt_free(s->dir);
    pt_free(s);
}

pt_status pt_io_write_file(const char *dir, const char *name, const char *data, size_t size, pt_diag *diag)
{
    pt_io_outset *set;
    pt_status st = pt_io_outset_create(dir, &set, diag);
    if (st == PT_OK) st = pt_io_outset_add(set, name, data, size, diag);
    if (st == PT_OK) st = pt_io_outset_commit(set, diag);
    pt_io_outset_destroy(set);
    return st;
}

pt_status pt_io_write_device(const char *path, const char *data, size_t size, pt_diag *diag)
{
    struct stat sb;
    if (stat(path, &sb) != 0) return fail(diag, path, "cannot open file", errno);
    if (S_ISDIR(sb.st_mode)) return fail(diag, path, "is a directory, expected a file", 0);
    if (S_ISREG(sb.st_mode)) return fail(diag, path, "is a regular file, not a device or pipe", 0);
    int fd = open(path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) return fail(diag, path, "cannot open file", errno);
    /* the file opened is the one checked: a regular file put there meanwhile is not overwritten */
    if (fstat(fd, &sb) != 0 || S_ISREG(sb.st_mode) || S_ISDIR(sb.st_mode)) {
        close(fd);
        return fail(diag, path, "changed while being opened", 0);
    }
    int err = write_all(NULL, fd, data, size) == 0 ? 0 : errno;
    if (close(fd) != 0 && !err) err = errno;
    return err ? fail(diag, path, "cannot write file", err) : PT_OK;
}
