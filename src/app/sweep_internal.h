/* sweep_internal.h - what the pt_app sources share (not installed). */
#ifndef PT_SWEEP_INTERNAL_H
#define PT_SWEEP_INTERNAL_H

#include "pt/pt_io.h"
#include "pt/pt_series.h"
#include "pt/pt_sweep.h"

/* the base of a study: read only once created, shared by every thread */
struct pt_sweep_base {
    const pt_sweep_spec *spec;             /* not owned */
    pt_vehicle_doc *doc;                   /* the base vehicle, loaded once */
    pt_series *cycles[PT_SWEEP_MAX_ANALYSES]; /* the cycle of each run analysis */
    double *designs;                       /* n_designs x n_params */
    int n_designs;
};

/* app_lazy.c: SQLite and GSL are loaded on first use (once per process); NULL when their
 * functions are bound, else the loader's message (GSL's generator types: app_lazy.h) */
const char *pti_app_sqlite_load(void);
const char *pti_app_gsl_load(void);

#endif
