/* io_internal.h - helpers shared by the pt_io sources (not installed). */
#ifndef PT_IO_INTERNAL_H
#define PT_IO_INTERNAL_H

#include "pt/pt_io.h"

/* Map files (maps.c): each reads a long-form rectangular grid into one allocation holding its
 * axes and values, which it returns in *block (= out->x) and the caller owns. The vehicle loader
 * hands it to its doc (pt_io_load_fuel_map, pt_io_load_motor_map). */
pt_status pt_map_read_fuel(const char *path, pt_grid *out, double **block, pt_diag *diag);
pt_status pt_map_read_efficiency(const char *path, pt_grid *out, double **block, pt_diag *diag);

/* Index of the first column among the candidate names (NULL-terminated), or -1. */
int pt_csv_find(const pt_csv *csv, const char *const *names);


#endif
