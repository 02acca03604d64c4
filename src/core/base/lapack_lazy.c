/* lapack_lazy.c - LAPACKE bound on first use instead of at program start.
 *
 * The core's dense linear algebra is LAPACK's, through LAPACKE (least squares for the Willans
 * and coast-down fits, SVD and LU for the mechanics networks, eigenvalues and the Hessenberg
 * form for bond graphs). Linking LAPACKE makes every process load it and, behind it, the BLAS
 * the system selects (OpenBLAS on Debian), whose start-up (CPU detection, thread pool, buffers)
 * costs 10-20 ms: more than most ptsim commands take in all. Most commands never solve a
 * matrix, so the core does not link LAPACKE: this file defines the LAPACKE functions the core
 * calls, with the declarations of <lapacke.h>, and each forwards to the real function, which is
 * looked up in the LAPACKE library (its soname PTI_LAPACKE_SONAME, set by the build) the first
 * time any of them is called.
 *
 * This is the core's one piece of process-wide state: the table of function addresses, written
 * once under pthread_once and only read afterwards, the same thing the dynamic linker's own lazy
 * binding does. It holds no model data and is safe from any number of threads.
 *
 * When the library cannot be loaded, each function returns PTI_LAPACK_UNAVAILABLE (a negative
 * LAPACKE info value), which every caller already treats as a failed factorisation.
 *
 * A new LAPACKE call in the core needs one line in PTI_LAPACKE_FUNCTIONS and a forwarder below:
 * without them the link of the library fails (undefined symbol), it cannot go unnoticed. */
#include <dlfcn.h>
#include <lapacke.h>
#include <pthread.h>
#include <string.h>

/* the info value every forwarder returns when the LAPACKE library cannot be loaded (below
 * LAPACKE's own codes, -1010 and -1011) */
#define PTI_LAPACK_UNAVAILABLE (-1100)

#ifndef PTI_LAPACKE_SONAME
#define PTI_LAPACKE_SONAME "liblapacke.so.3"
#endif

#define PTI_LAPACKE_FUNCTIONS(X)                                                                         \
    X(LAPACKE_dgeev_work) X(LAPACKE_dgehrd_work) X(LAPACKE_dgels) X(LAPACKE_dgels_work)                   \
    X(LAPACKE_dgeqrf_work) X(LAPACKE_dgesvd) X(LAPACKE_dgesvd_work) X(LAPACKE_dgetrf_work)                \
    X(LAPACKE_dorghr_work) X(LAPACKE_dormqr_work) X(LAPACKE_dpotri)

typedef struct lapacke_table {
#define PTI_MEMBER(name) __typeof__(&name) name;
    PTI_LAPACKE_FUNCTIONS(PTI_MEMBER)
#undef PTI_MEMBER
} lapacke_table;

static lapacke_table table; /* written once by bind_table, read-only afterwards */
static pthread_once_t table_once = PTHREAD_ONCE_INIT;

static void bind_table(void)
{
    void *lib = dlopen(PTI_LAPACKE_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!lib) return; /* every entry stays NULL: each call returns PTI_LAPACK_UNAVAILABLE */
    /* the library stays loaded for the life of the process (never dlclose'd) */
#define PTI_BIND(name)                                                                                    \
    {                                                                                                   \
        void *sym = dlsym(lib, #name);                                                                   \
        memcpy(&table.name, &sym, sizeof table.name); /* object to function pointer, as POSIX allows */ \
    }
    PTI_LAPACKE_FUNCTIONS(PTI_BIND)
#undef PTI_BIND
}

static const lapacke_table *bound(void)
{
    pthread_once(&table_once, bind_table);
    return &table;
}

/* one forwarder per function: the parameter list of <lapacke.h>, then the call */
#define PTI_FORWARD(name, params, args)                                                                 \
    lapack_int name params                                                                              \
    {                                                                                                   \
        const lapacke_table *t = bound();                                                               \
        return t->name ? t->name args : PTI_LAPACK_UNAVAILABLE;                                         \
    }

PTI_FORWARD(LAPACKE_dgeev_work,
            (int layout, char jobvl, char jobvr, lapack_int n, double *a, lapack_int lda, double *wr, double *wi,
             double *vl, lapack_int ldvl, double *vr, lapack_int ldvr, double *work, lapack_int lwork),
            (layout, jobvl, jobvr, n, a, lda, wr, wi, vl, ldvl, vr, ldvr, work, lwork))
PTI_FORWARD(LAPACKE_dgehrd_work,
            (int layout, lapack_int n, lapack_int ilo, lapack_int ihi, double *a, lapack_int lda, double *tau,
             double *work, lapack_int lwork),
            (layout, n, ilo, ihi, a, lda, tau, work, lwork))
PTI_FORWARD(LAPACKE_dgels,
            (int layout, char trans, lapack_int m, lapack_int n, lapack_int nrhs, double *a, lapack_int lda,
             double *b, lapack_int ldb),
            (layout, trans, m, n, nrhs, a, lda, b, ldb))
PTI_FORWARD(LAPACKE_dgels_work,
            (int layout, char trans, lapack_int m, lapack_int n, lapack_int nrhs, double *a, lapack_int lda,
             double *b, lapack_int ldb, double *work, lapack_int lwork),
            (layout, trans, m, n, nrhs, a, lda, b, ldb, work, lwork))
PTI_FORWARD(LAPACKE_dgeqrf_work,
            (int layout, lapack_int m, lapack_int n, double *a, lapack_int lda, double *tau, double *work,
             lapack_int lwork),
            (layout, m, n, a, lda, tau, work, lwork))
PTI_FORWARD(LAPACKE_dgesvd,
            (int layout, char jobu, char jobvt, lapack_int m, lapack_int n, double *a, lapack_int lda, double *s,
             double *u, lapack_int ldu, double *vt, lapack_int ldvt, double *superb),
            (layout, jobu, jobvt, m, n, a, lda, s, u, ldu, vt, ldvt, superb))
PTI_FORWARD(LAPACKE_dgesvd_work,
            (int layout, char jobu, char jobvt, lapack_int m, lapack_int n, double *a, lapack_int lda, double *s,
             double *u, lapack_int ldu, double *vt, lapack_int ldvt, double *work, lapack_int lwork),
            (layout, jobu, jobvt, m, n, a, lda, s, u, ldu, vt, ldvt, work, lwork))
PTI_FORWARD(LAPACKE_dgetrf_work, (int layout, lapack_int m, lapack_int n, double *a, lapack_int lda, lapack_int *ipiv),
            (layout, m, n, a, lda, ipiv))
PTI_FORWARD(LAPACKE_dorghr_work,
            (int layout, lapack_int n, lapack_int ilo, lapack_int ihi, double *a, lapack_int lda, const double *tau,
             double *work, lapack_int lwork),
            (layout, n, ilo, ihi, a, lda, tau, work, lwork))
PTI_FORWARD(LAPACKE_dormqr_work,
            (int layout, char side, char trans, lapack_int m, lapack_int n, lapack_int k, const double *a,
             lapack_int lda, const double *tau, double *c, lapack_int ldc, double *work, lapack_int lwork),
            (layout, side, trans, m, n, k, a, lda, tau, c, ldc, work, lwork))
PTI_FORWARD(LAPACKE_dpotri, (int layout, char uplo, lapack_int n, double *a, lapack_int lda),
            (layout, uplo, n, a, lda))
