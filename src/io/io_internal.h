/* io_internal.h - helpers shared by the pt_io sources (not installed). */
#ifndef PT_IO_INTERNAL_H
#define PT_IO_INTERNAL_H

#include "pt/pt_io.h"

/* Map files (maps.c): each reads a long-form rectangular grid into one allocation holding its
 * axes and values, which it returns in *block (= out->x) and the caller owns. The vehicle loader
 * hands it to its doc (pt_io_load_fuel_map, pt_io_load_motor_map). */
pt_status pti_map_read_fuel(const char *path, pt_grid *out, double **block, pt_diag *diag);
pt_status pti_map_read_efficiency(const char *path, pt_grid *out, double **block, pt_diag *diag);

/* The same readers on a parsed table (the path loaders of maps.c and pt_io.h call these; the
 * fuzz target feeds them one table each). Nothing is owned by c; *block as above. */
pt_status pti_map_fuel_csv(const pt_csv *c, pt_grid *out, double **block, pt_diag *diag);
pt_status pti_map_efficiency_csv(const pt_csv *c, pt_grid *out, double **block, pt_diag *diag);
pt_status pti_map_full_load_csv(const pt_csv *c, pt_curve *full_load, pt_curve *closed_throttle, pt_diag *diag);
pt_status pti_map_envelope_csv(const pt_csv *c, pt_curve *motoring, pt_curve *generating, pt_diag *diag);
pt_status pti_map_battery_csv(const pt_csv *c, double temperature_c, pt_battery_def *battery, pt_diag *diag);

/* Text that is UTF-16, not UTF-8 (fileio.c): a UTF-16 byte-order mark, or the NUL pattern of
 * ASCII in UTF-16 (a NUL in every other byte of the first line). Returns "UTF-16 little-endian",
 * "UTF-16 big-endian" or NULL. The readers (CSV, vehicle YAML, FASTSim database) name it in
 * their error instead of "binary data". */
const char *pti_utf16_kind(const char *data, size_t size);

/* Advises the kernel to back a large block (>= 4 MiB, freshly allocated, not yet written) with
 * transparent huge pages where the system allows them: a 1-million-row cycle otherwise pays a
 * page fault per 4 KiB of its arrays, most of its load time on a virtual machine. Only advice:
 * the contents and the allocator are untouched, and smaller blocks or NULL are ignored. */
void pti_io_advise_huge(void *p, size_t bytes);

/* Index of the first column among the candidate names (NULL-terminated), or -1. */
int pti_csv_find(const pt_csv *csv, const char *const *names);

/* Draws one figure with a PLplot device ("svg", "pngcairo"). file NULL: into memory, *data and
 * *size (free with free()); file given: PLplot writes that file itself (only the tests use this,
 * to make PLplot fail to open a file). *data comes from open_memstream: free it with the C
 * library's free(), not an allocator hook. Errors: PT_ERR_IO with PLplot's message (its fatal
 * errors are caught, the process goes on), PT_ERR_NO_MEMORY. */
struct pt_plot_spec;
/* plplot_lazy.c: loads PLplot (once per process) and binds the functions plot.c calls; NULL
 * when they are bound, else the loader's message */
const char *pti_plplot_load(void);
pt_status pti_plot_render(const struct pt_plot_spec *spec, const char *device, const char *file, char **data,
                         size_t *size, pt_diag *diag);
/* The contour grid of spec (z[i * ny + j] over x[i], y[j], as pt_table2d holds it) with the
 * points outside spec's contour_upper / contour_lower set to NaN; returns the count left finite. */
int pti_plot_contour_grid(const struct pt_plot_spec *spec, double *z);

/* The YAML layer of the vehicle reader (vehicle_yaml.c), shared with the mechanics reader: one
 * loader with one set of bounds and one wording of every message. pti_yaml_load refuses binary
 * text, bounds nesting, anchors, aliases and nodes, loads exactly one document (*loaded = 1 when
 * *ydoc must be deleted) and reports syntax errors at their line and column. pti_yaml_fail fills
 * diag for a node of source (line and column of the node; got copied when given). pti_yaml_number
 * reads a plain decimal number (quoted text, hex, nan, inf refused). is_null: an empty, ~ or null
 * scalar; node_kind: "a mapping", "a list", "nothing" or "text"; has_nul: a scalar holding NUL. */
struct yaml_document_s;
struct yaml_node_s;
/* Reads a YAML file (at most PT_IO_MAX_YAML_BYTES; *data freed with pt_free) and writes its
 * folder into dir ("" for a bare file name): the base of the file names inside it. */
/* file relative to dir (as given when absolute or dir is empty), into out (cap bytes) */
void pti_path_join(char *out, size_t cap, const char *dir, const char *file);
pt_status pti_yaml_read(const char *path, char **data, size_t *size, char *dir, size_t dir_cap, pt_diag *diag);
pt_status pti_yaml_load(const char *data, size_t size, const char *source, struct yaml_document_s *ydoc, int *loaded,
                        pt_diag *diag);
pt_status pti_yaml_fail(const char *source, const struct yaml_node_s *node, pt_status st, const char *field,
                        const char *reason, const char *got, const char *expected, pt_diag *diag);
pt_status pti_yaml_number(const char *source, const struct yaml_node_s *node, const char *field, double *out,
                          pt_diag *diag);
int pti_yaml_is_null(const struct yaml_node_s *node);
const char *pti_yaml_node_kind(const struct yaml_node_s *node);
int pti_yaml_has_nul(const struct yaml_node_s *node);

#endif
