/* app_lazy.c - SQLite and GSL bound when a sweep first needs them, not at program start.
 *
 * The ptsim command links pt_app for `sweep` and `optimize`; linking SQLite and GSL would make
 * every ptsim process load them (a few milliseconds of each start, for commands that never
 * touch a database). So pt_app does not link them: this file defines the SQLite and GSL
 * functions pt_app calls, with the declarations of <sqlite3.h> and the GSL headers, each
 * forwarding to the real function of the library (sonames PTI_SQLITE_SONAME, PTI_GSL_SONAME,
 * set by the build), loaded by pti_app_sqlite_load / pti_app_gsl_load, which the entry points
 * call first and whose message they report. GSL's generator types are variables in the
 * library; pti_gsl_rng_mt19937 and pti_gsl_qrng_sobol give their values once loaded.
 * Tables are written once under pthread_once and only read afterwards. A new library call in
 * pt_app needs an entry and a forwarder here, or the link fails. */
#include <dlfcn.h>
#include <gsl/gsl_qrng.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <pthread.h>
#include <sqlite3.h>
#include <stdio.h>
#include <string.h>

#include "app_lazy.h"
#include "sweep_internal.h"

#ifndef PTI_SQLITE_SONAME
#define PTI_SQLITE_SONAME "libsqlite3.so.0"
#endif
#ifndef PTI_GSL_SONAME
#define PTI_GSL_SONAME "libgsl.so.27"
#endif

#define PTI_SQLITE_FUNCTIONS(X)                                                                            \
    X(sqlite3_open_v2) X(sqlite3_close) X(sqlite3_exec) X(sqlite3_errmsg) X(sqlite3_prepare_v2)           \
    X(sqlite3_finalize) X(sqlite3_step) X(sqlite3_reset) X(sqlite3_bind_text) X(sqlite3_bind_int)         \
    X(sqlite3_bind_double) X(sqlite3_bind_null) X(sqlite3_column_int) X(sqlite3_column_double)            \
    X(sqlite3_column_bytes) X(sqlite3_column_blob)
#define PTI_GSL_FUNCTIONS(X)                                                                               \
    X(gsl_rng_alloc) X(gsl_rng_free) X(gsl_rng_set) X(gsl_rng_uniform) X(gsl_ran_shuffle) X(gsl_qrng_alloc) \
    X(gsl_qrng_get) X(gsl_qrng_free)

#define PTI_MEMBER(name) __typeof__(&name) name;
typedef struct sqlite_table {
    PTI_SQLITE_FUNCTIONS(PTI_MEMBER)
} sqlite_table;
typedef struct gsl_table {
    PTI_GSL_FUNCTIONS(PTI_MEMBER)
    const gsl_rng_type *rng_mt19937;
    const gsl_qrng_type *qrng_sobol;
} gsl_table;
#undef PTI_MEMBER

static sqlite_table sq; /* written once by bind_sqlite, read-only afterwards */
static gsl_table gs;    /* written once by bind_gsl */
static char sq_error[256], gs_error[256];
static pthread_once_t sq_once = PTHREAD_ONCE_INIT, gs_once = PTHREAD_ONCE_INIT;

/* the address of name in lib into *slot (object to function pointer as POSIX allows); records
 * the first missing symbol */
static void bind_symbol(void *lib, const char *soname, const char *name, void *slot, size_t size, char *error)
{
    void *sym = dlsym(lib, name);
    if (!sym && !error[0]) snprintf(error, 256, "%s: no symbol %s", soname, name);
    memcpy(slot, &sym, size);
}

static void *open_library(const char *soname, char *error)
{
    void *lib = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        const char *e = dlerror();
        snprintf(error, 256, "%s", e ? e : soname);
    }
    return lib; /* stays loaded for the life of the process */
}

static void bind_sqlite(void)
{
    void *lib = open_library(PTI_SQLITE_SONAME, sq_error);
    if (!lib) return;
#define PTI_BIND(name) bind_symbol(lib, PTI_SQLITE_SONAME, #name, &sq.name, sizeof sq.name, sq_error);
    PTI_SQLITE_FUNCTIONS(PTI_BIND)
#undef PTI_BIND
}

static void bind_gsl(void)
{
    void *lib = open_library(PTI_GSL_SONAME, gs_error);
    if (!lib) return;
#define PTI_BIND(name) bind_symbol(lib, PTI_GSL_SONAME, #name, &gs.name, sizeof gs.name, gs_error);
    PTI_GSL_FUNCTIONS(PTI_BIND)
#undef PTI_BIND
    /* the generator types are pointer variables of the library: read their values */
    const gsl_rng_type *const *mt = dlsym(lib, "gsl_rng_mt19937");
    const gsl_qrng_type *const *sobol = dlsym(lib, "gsl_qrng_sobol");
    if ((!mt || !sobol) && !gs_error[0]) snprintf(gs_error, sizeof gs_error, "%s: no generator types", PTI_GSL_SONAME);
    gs.rng_mt19937 = mt ? *mt : NULL;
    gs.qrng_sobol = sobol ? *sobol : NULL;
}

const char *pti_app_sqlite_load(void)
{
    pthread_once(&sq_once, bind_sqlite);
    return sq_error[0] ? sq_error : NULL;
}

const char *pti_app_gsl_load(void)
{
    pthread_once(&gs_once, bind_gsl);
    return gs_error[0] ? gs_error : NULL;
}

const gsl_rng_type *pti_gsl_rng_mt19937(void) { return gs.rng_mt19937; }
const gsl_qrng_type *pti_gsl_qrng_sobol(void) { return gs.qrng_sobol; }

/* the forwarders: the parameter lists of the library headers, then the call; none is called
 * before its load function succeeded */
#define PTI_FORWARD(t, ret, name, params, args)                                                            \
    ret name params                                                                                      \
    {                                                                                                    \
        return t.name args;                                                                              \
    }
#define PTI_FORWARD_VOID(t, name, params, args)                                                           \
    void name params                                                                                     \
    {                                                                                                    \
        t.name args;                                                                                     \
    }

PTI_FORWARD(sq, int, sqlite3_open_v2, (const char *filename, sqlite3 **db, int flags, const char *vfs),
            (filename, db, flags, vfs))
PTI_FORWARD(sq, int, sqlite3_close, (sqlite3 * db), (db))
PTI_FORWARD(sq, int, sqlite3_exec,
            (sqlite3 * db, const char *sql, int (*callback)(void *, int, char **, char **), void *arg, char **errmsg),
            (db, sql, callback, arg, errmsg))
PTI_FORWARD(sq, const char *, sqlite3_errmsg, (sqlite3 * db), (db))
PTI_FORWARD(sq, int, sqlite3_prepare_v2,
            (sqlite3 * db, const char *sql, int n_bytes, sqlite3_stmt **stmt, const char **tail),
            (db, sql, n_bytes, stmt, tail))
PTI_FORWARD(sq, int, sqlite3_finalize, (sqlite3_stmt * stmt), (stmt))
PTI_FORWARD(sq, int, sqlite3_step, (sqlite3_stmt * stmt), (stmt))
PTI_FORWARD(sq, int, sqlite3_reset, (sqlite3_stmt * stmt), (stmt))
PTI_FORWARD(sq, int, sqlite3_bind_text, (sqlite3_stmt * stmt, int i, const char *text, int n, void (*destroy)(void *)),
            (stmt, i, text, n, destroy))
PTI_FORWARD(sq, int, sqlite3_bind_int, (sqlite3_stmt * stmt, int i, int v), (stmt, i, v))
PTI_FORWARD(sq, int, sqlite3_bind_double, (sqlite3_stmt * stmt, int i, double v), (stmt, i, v))
PTI_FORWARD(sq, int, sqlite3_bind_null, (sqlite3_stmt * stmt, int i), (stmt, i))
PTI_FORWARD(sq, int, sqlite3_column_int, (sqlite3_stmt * stmt, int col), (stmt, col))
PTI_FORWARD(sq, double, sqlite3_column_double, (sqlite3_stmt * stmt, int col), (stmt, col))
PTI_FORWARD(sq, int, sqlite3_column_bytes, (sqlite3_stmt * stmt, int col), (stmt, col))
PTI_FORWARD(sq, const void *, sqlite3_column_blob, (sqlite3_stmt * stmt, int col), (stmt, col))

PTI_FORWARD(gs, gsl_rng *, gsl_rng_alloc, (const gsl_rng_type *type), (type))
PTI_FORWARD_VOID(gs, gsl_rng_free, (gsl_rng * r), (r))
PTI_FORWARD_VOID(gs, gsl_rng_set, (const gsl_rng *r, unsigned long int seed), (r, seed))
PTI_FORWARD(gs, double, gsl_rng_uniform, (const gsl_rng *r), (r))
PTI_FORWARD_VOID(gs, gsl_ran_shuffle, (const gsl_rng *r, void *base, size_t n, size_t size), (r, base, n, size))
PTI_FORWARD(gs, gsl_qrng *, gsl_qrng_alloc, (const gsl_qrng_type *type, unsigned int dimension), (type, dimension))
PTI_FORWARD(gs, int, gsl_qrng_get, (const gsl_qrng *q, double x[]), (q, x))
PTI_FORWARD_VOID(gs, gsl_qrng_free, (gsl_qrng * q), (q))
