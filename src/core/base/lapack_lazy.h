/* lapack_lazy.h - the core's LAPACKE functions are bound on first use (lapack_lazy.c). */
#ifndef PT_LAPACK_LAZY_H
#define PT_LAPACK_LAZY_H

/* the info value every LAPACKE function of the core returns when the LAPACKE library cannot be
 * loaded (below LAPACKE's own codes, -1010 and -1011) */
#define PTI_LAPACK_UNAVAILABLE (-1100)

/* 1 when the LAPACKE library is loaded (loading it on the first call), 0 when it cannot be */
int pti_lapack_available(void);

#endif
