/* app_lazy.h - GSL's generator types, read from the library that app_lazy.c loads (the
 * variables gsl_rng_mt19937 and gsl_qrng_sobol of the library; NULL before pti_app_gsl_load). */
#ifndef PT_APP_LAZY_H
#define PT_APP_LAZY_H

#include <gsl/gsl_qrng.h>
#include <gsl/gsl_rng.h>

const gsl_rng_type *pti_gsl_rng_mt19937(void);
const gsl_qrng_type *pti_gsl_qrng_sobol(void);

#endif
