/* embedded.h - the built-in driving cycles, compiled into the library as numbers
 * (tools/embed_files.c writes them from data/cycles at build time). */
#ifndef PT_EMBEDDED_H
#define PT_EMBEDDED_H

typedef struct pt_embedded_cycle {
    const char *name;           /* file name without extension */
    int n;                      /* samples */
    const double *time_s;       /* n values */
    const double *speed_mps;    /* n values */
    const double *grade;        /* n values (fraction), or NULL: level */
} pt_embedded_cycle;

extern const pt_embedded_cycle pti_embedded_cycles[];
extern const int pti_embedded_cycle_count;

#endif
