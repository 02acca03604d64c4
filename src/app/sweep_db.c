/* sweep_db.c - a sweep's designs over threads into an SQLite database, chunk by chunk, and the
 * Pareto front of two of its outputs.
 *
 * The database (docs/sweeps.md, "The database"): table spec (the spec's text, the number of
 * designs and the chunk size), table results (one row per design and analysis: design, analysis,
 * the parameter values, status 'ok' or 'failed', the one-line message of a failure, the outputs;
 * NULL for an output the analysis does not produce or that has no value), and after --pareto
 * table pareto. Designs are computed in chunks of spec.chunk; each chunk's rows are written in
 * one transaction, so the database only ever holds whole chunks: a sweep that is killed keeps
 * every chunk it finished, and the next run with the same spec finds them and computes the rest.
 * Until the last chunk is in, the database is PATH.partial; the finished file is renamed to PATH,
 * so PATH is never a half-finished sweep. The rows do not depend on the number of threads or on
 * the order chunks finished in: each design is computed from its own values alone.
 *
 * Threads: for each chunk, jobs threads take designs from a shared counter (one mutex), each with
 * its own evaluator; the calling thread writes the chunk once they are joined.
 */
#define _POSIX_C_SOURCE 200809L
#include "pt/pt_alloc.h"
#include "pt/pt_io.h"
#include "pt/pt_sweep.h"
#include "sweep_internal.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MSG_CAP 256

static pt_status db_fail(sqlite3 *db, const char *path, const char *reason, pt_diag *diag)
{
    pt_diag_fail(diag, PT_ERR_IO, "", reason, NULL);
    if (diag) {
        snprintf(diag->file, sizeof diag->file, "%s", path);
        pt_diag_set_got_text(diag, db ? sqlite3_errmsg(db) : "cannot open");
    }
    return PT_ERR_IO;
}

static int exec(sqlite3 *db, const char *sql) { return sqlite3_exec(db, sql, NULL, NULL, NULL) == SQLITE_OK ? 0 : -1; }

/* ---- the results table ------------------------------------------------------------------- */

static pt_status create_tables(sqlite3 *db, const pt_sweep_base *b, const char *path, pt_diag *diag)
{
    const pt_sweep_spec *s = b->spec;
    pt_strbuf sql;
    pt_strbuf_init(&sql);
    pt_strbuf_append(&sql, "BEGIN; CREATE TABLE spec(id INTEGER PRIMARY KEY CHECK (id = 1), text TEXT NOT NULL, "
                           "n_designs INTEGER NOT NULL, chunk INTEGER NOT NULL); "
                           "CREATE TABLE results(design INTEGER NOT NULL, analysis TEXT NOT NULL");
    for (int j = 0; j < s->n_params; j++)
        pt_strbuf_printf(&sql, ", \"%s\" %s", s->params[j].path, s->params[j].named ? "TEXT" : "REAL");
    pt_strbuf_append(&sql, ", status TEXT NOT NULL, message TEXT");
    for (int k = 0; k < s->n_outputs; k++) pt_strbuf_printf(&sql, ", \"%s\" REAL", s->outputs[k]);
    pt_strbuf_append(&sql, ", PRIMARY KEY (design, analysis)) WITHOUT ROWID;");
    if (sql.failed) {
        pt_strbuf_free(&sql);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    int bad = exec(db, sql.data);
    pt_strbuf_free(&sql);
    if (bad) return db_fail(db, path, "cannot create the results tables", diag);
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(db, "INSERT INTO spec VALUES (1, ?, ?, ?)", -1, &st, NULL) != SQLITE_OK)
        return db_fail(db, path, "cannot store the spec", diag);
    sqlite3_bind_text(st, 1, s->text, (int)s->text_size, SQLITE_STATIC);
    sqlite3_bind_int(st, 2, b->n_designs);
    sqlite3_bind_int(st, 3, s->chunk);
    int rc = sqlite3_step(st);
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE || exec(db, "COMMIT")) return db_fail(db, path, "cannot store the spec", diag);
    return PT_OK;
}

/* an existing database: the same spec? Then which chunks it has (done[chunk] = 1). */
static pt_status read_done(sqlite3 *db, const pt_sweep_base *b, const char *path, unsigned char *done, int *n_done,
                           pt_diag *diag)
{
    const pt_sweep_spec *s = b->spec;
    sqlite3_stmt *st = NULL;
    *n_done = 0;
    if (sqlite3_prepare_v2(db, "SELECT text FROM spec WHERE id = 1", -1, &st, NULL) != SQLITE_OK)
        return db_fail(db, path, "not a sweep database (no spec table)", diag);
    int same = 0;
    if (sqlite3_step(st) == SQLITE_ROW) {
        const void *t = sqlite3_column_blob(st, 0);
        int n = sqlite3_column_bytes(st, 0);
        same = (size_t)n == s->text_size && (n == 0 || memcmp(t, s->text, (size_t)n) == 0);
    }
    sqlite3_finalize(st);
    if (!same) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "the database holds the results of another spec",
                     "a new --out, or the spec it was made with");
        if (diag) snprintf(diag->file, sizeof diag->file, "%s", path);
        return PT_ERR_INVALID_ARG;
    }
    if (sqlite3_prepare_v2(db, "SELECT DISTINCT design FROM results", -1, &st, NULL) != SQLITE_OK)
        return db_fail(db, path, "cannot read the results", diag);
    int nch = (b->n_designs + s->chunk - 1) / s->chunk;
    while (sqlite3_step(st) == SQLITE_ROW) {
        int d = sqlite3_column_int(st, 0);
        if (d >= 0 && d < b->n_designs && !done[d / s->chunk]) {
            done[d / s->chunk] = 1;
            (*n_done)++;
        }
    }
    sqlite3_finalize(st);
    (void)nch;
    return PT_OK;
}

/* ---- one chunk over threads ---------------------------------------------------------------- */

typedef struct chunk_work {
    const pt_sweep_base *base;
    int first, count;       /* designs first .. first + count - 1 */
    int next;               /* the next design to take, under lock */
    pthread_mutex_t lock;
    double *outputs;        /* count x n_analyses x n_outputs */
    pt_status *status;      /* count x n_analyses */
    char *messages;         /* count x n_analyses x MSG_CAP */
    int failed;             /* out of memory in a worker */
} chunk_work;

typedef struct worker {
    chunk_work *work;
    pt_sweep_eval *ev;
} worker;

static void *work_loop(void *arg)
{
    worker *w = arg;
    chunk_work *c = w->work;
    const pt_sweep_spec *s = c->base->spec;
    int na = s->n_analyses, no = s->n_outputs;
    for (;;) {
        pthread_mutex_lock(&c->lock);
        int i = c->next < c->count ? c->next++ : -1;
        pthread_mutex_unlock(&c->lock);
        if (i < 0) break;
        const double *values = c->base->designs + (size_t)(c->first + i) * (size_t)s->n_params;
        if (pt_sweep_eval_design(w->ev, values, c->outputs + (size_t)i * na * no, c->status + (size_t)i * na,
                                 c->messages + (size_t)i * na * MSG_CAP, MSG_CAP) != PT_OK) {
            pthread_mutex_lock(&c->lock);
            c->failed = 1;
            pthread_mutex_unlock(&c->lock);
        }
    }
    return NULL;
}

static int run_chunk(chunk_work *c, worker *workers, int jobs)
{
    c->next = 0;
    c->failed = 0;
    pthread_t tid[64];
    int started = 0;
    for (int t = 1; t < jobs; t++) {
        if (pthread_create(&tid[started], NULL, work_loop, &workers[t]) != 0) break;
        started++;
    }
    work_loop(&workers[0]); /* the calling thread works too */
    for (int t = 0; t < started; t++) pthread_join(tid[t], NULL);
    return c->failed ? -1 : 0;
}

static pt_status write_chunk(sqlite3 *db, sqlite3_stmt *ins, const chunk_work *c, const char *path, int *rows_failed,
                             pt_diag *diag)
{
    const pt_sweep_spec *s = c->base->spec;
    int na = s->n_analyses, no = s->n_outputs, np = s->n_params;
    if (exec(db, "BEGIN")) return db_fail(db, path, "cannot write the results", diag);
    for (int i = 0; i < c->count; i++) {
        const double *values = c->base->designs + (size_t)(c->first + i) * (size_t)np;
        for (int a = 0; a < na; a++) {
            int col = 1;
            sqlite3_reset(ins);
            sqlite3_bind_int(ins, col++, c->first + i);
            sqlite3_bind_text(ins, col++, s->analyses[a].name, -1, SQLITE_STATIC);
            for (int j = 0; j < np; j++) {
                const pt_sweep_param *p = &s->params[j];
                int k = 0; /* a named choice is stored by its name in the spec */
                while (p->named && k + 1 < p->n_values && p->values[k] != values[j]) k++;
                if (p->named) sqlite3_bind_text(ins, col++, p->names[k], -1, SQLITE_STATIC);
                else sqlite3_bind_double(ins, col++, values[j]);
            }
            pt_status st = c->status[(size_t)i * na + a];
            sqlite3_bind_text(ins, col++, st == PT_OK ? "ok" : "failed", -1, SQLITE_STATIC);
            if (st == PT_OK)
                sqlite3_bind_null(ins, col++);
            else
                sqlite3_bind_text(ins, col++, c->messages + ((size_t)i * na + a) * MSG_CAP, -1, SQLITE_STATIC);
            if (st != PT_OK) (*rows_failed)++;
            for (int k = 0; k < no; k++) {
                double v = c->outputs[((size_t)i * na + a) * no + k];
                if (isfinite(v))
                    sqlite3_bind_double(ins, col++, v);
                else
                    sqlite3_bind_null(ins, col++);
            }
            if (sqlite3_step(ins) != SQLITE_DONE) {
                exec(db, "ROLLBACK");
                return db_fail(db, path, "cannot write the results", diag);
            }
        }
    }
    if (exec(db, "COMMIT")) return db_fail(db, path, "cannot write the results", diag);
    return PT_OK;
}

static pt_status mpi_fail(pt_diag *diag)
{
    return pt_diag_fail(diag, PT_ERR_IO, "", "an MPI transfer between ranks failed", NULL);
}

static int file_exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

pt_status pt_sweep_run(const pt_sweep_base *b, const char *path, const pt_sweep_run_opts *opts, pt_sweep_run_info *info,
                       pt_diag *diag)
{
    const pt_sweep_spec *s = b->spec;
    memset(info, 0, sizeof *info);
    const char *sqlite_error = pti_app_sqlite_load();
    if (sqlite_error) return pt_diag_fail(diag, PT_ERR_IO, "database", "the SQLite library cannot be loaded", sqlite_error);
    int jobs = opts && opts->jobs > 0 ? opts->jobs : 1;
    if (jobs > 64) jobs = 64;
    int nch = (b->n_designs + s->chunk - 1) / s->chunk;
    info->n_designs = b->n_designs;
    info->n_chunks = nch;
    char work_path[PT_DIAG_FILE_MAX + 16];
    snprintf(work_path, sizeof work_path, "%s.partial", path);
    int finished = file_exists(path);
    const char *open_path = finished ? path : work_path;
    int fresh = !finished && !file_exists(work_path);

    const pt_sweep_comm *comm = opts && opts->comm && opts->comm->size > 1 ? opts->comm : NULL;
    int root = !comm || comm->rank == 0;
    unsigned char *done = pt_calloc((size_t)(nch > 0 ? nch : 1), 1);
    if (!done) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    sqlite3 *db = NULL;
    pt_status st = PT_OK;
    if (root) {
        if (sqlite3_open_v2(open_path, &db, SQLITE_OPEN_READWRITE | (fresh ? SQLITE_OPEN_CREATE : 0), NULL) != SQLITE_OK)
            st = db_fail(db, open_path, "cannot open the database", diag);
        if (st == PT_OK && fresh) st = create_tables(db, b, open_path, diag);
        if (st == PT_OK && !fresh) st = read_done(db, b, open_path, done, &info->chunks_before, diag);
    }
    if (comm) {
        /* every rank learns whether the database opened, and which chunks it holds */
        int code = (int)st;
        if (comm->bcast(comm->ctx, &code, sizeof code) || comm->bcast(comm->ctx, done, (size_t)(nch > 0 ? nch : 1)))
            st = mpi_fail(diag);
        else if (!root && code != PT_OK)
            st = pt_diag_fail(diag, (pt_status)code, "", "rank 0 could not open the database", NULL);
    }

    chunk_work c;
    memset(&c, 0, sizeof c);
    c.base = b;
    worker workers[64];
    memset(workers, 0, sizeof workers);
    sqlite3_stmt *ins = NULL;
    size_t per = (size_t)s->chunk * (size_t)s->n_analyses;
    if (st == PT_OK) {
        c.outputs = pt_malloc(per * (size_t)s->n_outputs * sizeof *c.outputs);
        c.status = pt_malloc(per * sizeof *c.status);
        c.messages = pt_malloc(per * MSG_CAP);
        if (!c.outputs || !c.status || !c.messages) st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        for (int t = 0; st == PT_OK && t < jobs; t++) {
            workers[t].work = &c;
            st = pt_sweep_eval_create(b, &workers[t].ev, diag);
        }
    }
    if (st == PT_OK && root) {
        char sql[1024] = "INSERT INTO results VALUES (?, ?";
        for (int i = 0; i < s->n_params + 2 + s->n_outputs; i++) strcat(sql, ", ?"); /* at most 50 columns */
        strcat(sql, ")");
        if (sqlite3_prepare_v2(db, sql, -1, &ins, NULL) != SQLITE_OK) st = db_fail(db, open_path, "cannot write the results", diag);
    }
    if (st == PT_OK && pthread_mutex_init(&c.lock, NULL) != 0) st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    int locked = st == PT_OK;
    int designs_done = 0;
    for (int k = 0; k < nch; k++)
        if (done[k]) designs_done += (k == nch - 1) ? b->n_designs - k * s->chunk : s->chunk;
    /* the j-th chunk still to do belongs to rank j mod size; rank 0 writes them in order */
    int pending = 0;
    for (int k = 0; st == PT_OK && k < nch; k++) {
        if (done[k]) continue;
        int j = pending++;
        if (opts && opts->stop_after_chunks > 0 && j == opts->stop_after_chunks) {
            info->stopped = 1;
            break;
        }
        int owner = comm ? j % comm->size : 0, mine = !comm || owner == comm->rank;
        if (!mine && !root) continue;
        c.first = k * s->chunk;
        c.count = c.first + s->chunk <= b->n_designs ? s->chunk : b->n_designs - c.first;
        size_t rows = (size_t)c.count * (size_t)s->n_analyses;
        size_t sizes[3] = {rows * (size_t)s->n_outputs * sizeof *c.outputs, rows * sizeof *c.status, rows * MSG_CAP};
        void *bufs[3] = {c.outputs, c.status, c.messages};
        if (mine && run_chunk(&c, workers, jobs) != 0) {
            st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
            break;
        }
        if (!root) { /* a worker rank: the rows go to rank 0 */
            for (int i = 0; i < 3 && st == PT_OK; i++)
                if (comm->send(comm->ctx, 0, bufs[i], sizes[i])) st = mpi_fail(diag);
            continue;
        }
        for (int i = 0; !mine && i < 3 && st == PT_OK; i++)
            if (comm->recv(comm->ctx, owner, bufs[i], sizes[i])) st = mpi_fail(diag);
        if (st == PT_OK) st = write_chunk(db, ins, &c, open_path, &info->rows_failed, diag);
        if (st != PT_OK) break;
        info->chunks_written++;
        designs_done += c.count;
        if (opts && opts->progress) opts->progress(opts->progress_ctx, designs_done, b->n_designs);
    }
    if (locked) pthread_mutex_destroy(&c.lock);
    sqlite3_finalize(ins);
    for (int t = 0; t < jobs; t++) pt_sweep_eval_destroy(workers[t].ev);
    pt_free(c.outputs);
    pt_free(c.status);
    pt_free(c.messages);
    pt_free(done);
    if (db && sqlite3_close(db) != SQLITE_OK && st == PT_OK) st = db_fail(NULL, open_path, "cannot close the database", diag);
    /* the whole sweep is in: the database gets its name */
    if (st == PT_OK && root && !finished && !info->stopped && rename(work_path, path) != 0) {
        pt_diag_fail(diag, PT_ERR_IO, "", "cannot rename the finished database", NULL);
        if (diag) {
            snprintf(diag->file, sizeof diag->file, "%s", path);
            pt_diag_set_got_text(diag, strerror(errno));
        }
        st = PT_ERR_IO;
    }
    if (st != PT_OK && root && fresh && info->chunks_written == 0) unlink(work_path); /* nothing of value: no file left */
    return st;
}

/* ---- the Pareto front ------------------------------------------------------------------------ */

typedef struct pt_xy {
    double x, y;
    int i;
} pt_xy;

static int by_x_then_y(const void *pa, const void *pb)
{
    const pt_xy *a = pa, *b = pb;
    if (a->x != b->x) return a->x < b->x ? -1 : 1;
    if (a->y != b->y) return a->y < b->y ? -1 : 1;
    return a->i - b->i;
}

int pt_pareto_front(const double *x, const double *y, int n, int *on_front)
{
    if (n <= 0) return 0;
    pt_xy *p = pt_malloc((size_t)n * sizeof *p);
    if (!p) return -1;
    for (int i = 0; i < n; i++) p[i] = (pt_xy){x[i], y[i], i};
    qsort(p, (size_t)n, sizeof *p, by_x_then_y);
    /* sorted by x, then y: a point is dominated unless its y is below every y of a smaller x;
     * within equal x only the smallest y (and its copies) survive */
    double best = INFINITY;
    int count = 0;
    for (int g = 0; g < n;) {
        int h = g;
        while (h < n && p[h].x == p[g].x) h++;
        double gmin = p[g].y;
        for (int k = g; k < h; k++) {
            int on = p[k].y == gmin && gmin < best;
            on_front[p[k].i] = on;
            count += on;
        }
        if (gmin < best) best = gmin;
        g = h;
    }
    pt_free(p);
    return count;
}

pt_status pt_sweep_pareto(const pt_sweep_spec *spec, const char *path, const char *out1, const char *out2, double **px,
                          double **py, int **pfront, int *pn, pt_diag *diag)
{
    const char *sqlite_error = pti_app_sqlite_load();
    if (sqlite_error) return pt_diag_fail(diag, PT_ERR_IO, "database", "the SQLite library cannot be loaded", sqlite_error);
    const char *refs[2] = {out1, out2};
    int col[2], an[2], sign[2];
    for (int i = 0; i < 2; i++) {
        sign[i] = refs[i][0] == '-' ? -1 : 1;
        col[i] = pt_sweep_resolve_output(spec, refs[i] + (sign[i] < 0), &an[i], diag);
        if (col[i] < 0) {
            if (diag) snprintf(diag->field, sizeof diag->field, "--pareto");
            return PT_ERR_INVALID_ARG;
        }
    }
    sqlite3 *db = NULL;
    if (sqlite3_open_v2(path, &db, SQLITE_OPEN_READWRITE, NULL) != SQLITE_OK) {
        pt_status st = db_fail(db, path, "cannot open the database", diag);
        sqlite3_close(db);
        return st;
    }
    char sql[1024];
    snprintf(sql, sizeof sql,
             "SELECT a.design, a.\"%s\", b.\"%s\" FROM results a JOIN results b ON a.design = b.design "
             "WHERE a.analysis = ?1 AND b.analysis = ?2 AND a.status = 'ok' AND b.status = 'ok' "
             "AND a.\"%s\" IS NOT NULL AND b.\"%s\" IS NOT NULL ORDER BY a.design",
             spec->outputs[col[0]], spec->outputs[col[1]], spec->outputs[col[0]], spec->outputs[col[1]]);
    sqlite3_stmt *q = NULL;
    pt_status st = PT_OK;
    int n = 0, cap = 0;
    double *x = NULL, *y = NULL;
    int *design = NULL, *front = NULL;
    if (sqlite3_prepare_v2(db, sql, -1, &q, NULL) != SQLITE_OK) st = db_fail(db, path, "cannot read the results", diag);
    if (st == PT_OK) {
        sqlite3_bind_text(q, 1, spec->analyses[an[0]].name, -1, SQLITE_STATIC);
        sqlite3_bind_text(q, 2, spec->analyses[an[1]].name, -1, SQLITE_STATIC);
    }
    while (st == PT_OK && sqlite3_step(q) == SQLITE_ROW) {
        if (n == cap) {
            cap = cap ? cap * 2 : 1024;
            double *nx = pt_realloc(x, (size_t)cap * sizeof *x);
            if (nx) x = nx;
            double *ny = nx ? pt_realloc(y, (size_t)cap * sizeof *y) : NULL;
            if (ny) y = ny;
            int *nd = ny ? pt_realloc(design, (size_t)cap * sizeof *design) : NULL;
            if (nd) design = nd;
            if (!nd) {
                st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
                break;
            }
        }
        design[n] = sqlite3_column_int(q, 0);
        x[n] = sqlite3_column_double(q, 1);
        y[n] = sqlite3_column_double(q, 2);
        n++;
    }
    sqlite3_finalize(q);
    if (st == PT_OK) {
        front = pt_malloc((size_t)(n > 0 ? n : 1) * sizeof *front);
        double *mx = pt_malloc((size_t)(n > 0 ? n : 1) * 2 * sizeof *mx);
        if (!front || !mx) {
            st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        } else {
            for (int i = 0; i < n; i++) {
                mx[i] = sign[0] * x[i];
                mx[n + i] = sign[1] * y[i];
            }
            if (pt_pareto_front(mx, mx + n, n, front) < 0) st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        }
        pt_free(mx);
    }
    if (st == PT_OK) {
        sqlite3_stmt *ins = NULL;
        if (exec(db, "BEGIN; DROP TABLE IF EXISTS pareto; CREATE TABLE pareto(design INTEGER PRIMARY KEY, x_output TEXT NOT NULL, "
                     "x REAL NOT NULL, y_output TEXT NOT NULL, y REAL NOT NULL)") ||
            sqlite3_prepare_v2(db, "INSERT INTO pareto VALUES (?, ?, ?, ?, ?)", -1, &ins, NULL) != SQLITE_OK) {
            st = db_fail(db, path, "cannot write the pareto table", diag);
        }
        for (int i = 0; st == PT_OK && i < n; i++) {
            if (!front[i]) continue;
            sqlite3_reset(ins);
            sqlite3_bind_int(ins, 1, design[i]);
            sqlite3_bind_text(ins, 2, out1, -1, SQLITE_STATIC);
            sqlite3_bind_double(ins, 3, x[i]);
            sqlite3_bind_text(ins, 4, out2, -1, SQLITE_STATIC);
            sqlite3_bind_double(ins, 5, y[i]);
            if (sqlite3_step(ins) != SQLITE_DONE) st = db_fail(db, path, "cannot write the pareto table", diag);
        }
        sqlite3_finalize(ins);
        if (st == PT_OK && exec(db, "COMMIT")) st = db_fail(db, path, "cannot write the pareto table", diag);
        if (st != PT_OK) exec(db, "ROLLBACK");
    }
    sqlite3_close(db);
    pt_free(design);
    if (st == PT_OK && px && py && pfront) {
        *px = x;
        *py = y;
        *pfront = front;
        *pn = n;
        return PT_OK;
    }
    pt_free(x);
    pt_free(y);
    pt_free(front);
    if (pn) *pn = st == PT_OK ? n : 0;
    return st;
}
