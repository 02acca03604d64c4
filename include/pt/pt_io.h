/* pt_io.h - files and formats: reading text, CSV, driving cycles, component maps, the YAML
 * vehicle format, output files written atomically, and the one-line error message.
 *
 * Parsers take memory buffers (so they can be fuzzed) and a source name used in messages; the
 * *_load functions read a file and call the parser. Every failure fills the pt_diag with the
 * file, line and column, and pt_io_format_diag renders it as
 *     FILE:LINE:COL: field.path: what is wrong (got X, expected Y)
 */
#ifndef PT_IO_H
#define PT_IO_H

#include "pt/pt_export.h"

#include <stddef.h>

#include "pt/pt_alloc.h"
#include "pt/pt_mechanics.h"
#include "pt/pt_series.h"
#include "pt/pt_status.h"
#include "pt/pt_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- text and files ------------------------------------------------------------------- */

#define PT_IO_MAX_TEXT_BYTES (256u * 1024u * 1024u) /* CSV and cycle files */
#define PT_IO_MAX_YAML_BYTES (4u * 1024u * 1024u)   /* vehicle files */

/* Reads a whole regular file into a NUL-terminated buffer (*data, *size, free with pt_free()).
 * Errors (PT_ERR_IO): missing, a directory, unreadable, larger than max_bytes. */
PT_API pt_status pt_io_read_file(const char *path, size_t max_bytes, char **data, size_t *size, pt_diag *diag);

/* Writes data to dir/name as an output set of one file (below): the target is either the old
 * file or the complete new one. Creates dir (and its parents) when missing. */
PT_API pt_status pt_io_write_file(const char *dir, const char *name, const char *data, size_t size, pt_diag *diag);

/* ---- output sets: the files of one command, complete or absent ---------------------------
 *
 * A set collects the files a command writes into one directory. pt_io_outset_add writes each to
 * an exclusive temporary in that directory ("DIR/.NAME.tmp.XXXXXX", created with
 * O_CREAT|O_EXCL|O_NOFOLLOW and mode 0600, a random suffix; then fchmod to 0666 less the umask),
 * checking every write, the fsync and the close. Nothing gets its final name until
 * pt_io_outset_commit, which renames every temporary into place and fsyncs the directory; if
 * any step fails it puts the directory back as it was (files already renamed are removed, or
 * their previous version restored from a hard link taken before the rename) and removes every
 * temporary. pt_io_outset_destroy on a set not committed removes its temporaries, so a failed
 * command leaves no file of its set. Reading the umask sets it for an instant: create sets from
 * one thread, or while no other thread creates files. */
typedef struct pt_io_outset pt_io_outset;

#define PT_IO_OUTSET_MAX_INPUTS 64

/* Creates an empty set writing into dir (created with its parents when missing).
 * Errors: PT_ERR_IO (cannot create dir), PT_ERR_NO_MEMORY, PT_ERR_INVALID_ARG (empty dir). */
PT_API pt_status pt_io_outset_create(const char *dir, pt_io_outset **set, pt_diag *diag);

/* Registers an input file of the command: adding a file whose final name is the same file (same
 * device and inode, whatever the spelling of the path) is refused with PT_ERR_INVALID_ARG.
 * A path that is not an existing regular file is ignored. Returns PT_OK, or PT_ERR_SIZE beyond
 * PT_IO_OUTSET_MAX_INPUTS inputs. */
PT_API pt_status pt_io_outset_protect(pt_io_outset *set, const char *path);

/* Writes data as the set's file name (a plain file name, no '/') to its temporary; a name added
 * again replaces its pending version. Errors: PT_ERR_IO (diag names the final path and the
 * system's reason), PT_ERR_INVALID_ARG (the name is an input of the command, or not a plain
 * file name, or the set is committed),
 * PT_ERR_NO_MEMORY. A failed add leaves no temporary; the set's other files stay pending. */
PT_API pt_status pt_io_outset_add(pt_io_outset *set, const char *name, const char *data, size_t size, pt_diag *diag);

/* Renames every file of the set into place, all or nothing (see above). Errors: PT_ERR_IO. A
 * second commit does nothing. */
PT_API pt_status pt_io_outset_commit(pt_io_outset *set, pt_diag *diag);

/* Frees the set; when it was not committed, its temporaries are removed first. NULL is fine. */
PT_API void pt_io_outset_destroy(pt_io_outset *set);

/* The set's directory as given to create. */
PT_API const char *pt_io_outset_dir(const pt_io_outset *set);

/* Test hook (fault injection): the k-th checked operation of the set (each write(2), fsync or
 * close of a temporary, each rename, the directory fsync; counted from 1) fails with ENOSPC.
 * k <= 0 turns it off. */
PT_API void pt_io_outset_fail_at(pt_io_outset *set, int k);

/* Writes data to an existing file that is not a regular file or a directory (a FIFO, a
 * character device) by opening it for writing: such a file is never replaced by a rename.
 * Errors (PT_ERR_IO): missing, a directory or a regular file, cannot open, a write fails. */
PT_API pt_status pt_io_write_device(const char *path, const char *data, size_t size, pt_diag *diag);

/* Creates a directory and its parents (mode 0777 before umask); exists already is success. */
PT_API pt_status pt_io_mkdirs(const char *dir, pt_diag *diag);

/* Edit distance between two short strings (for "did you mean" hints): insertions, deletions,
 * substitutions and swaps of adjacent characters count one each; 99 for strings over 63
 * characters. */
PT_API int pt_edit_distance(const char *a, const char *b);

/* Renders the diagnostic as one line (no newline) into buf of cap bytes, the text from inputs
 * (file names, keys, quoted cells) escaped by pt_text_escape. */
PT_API void pt_io_format_diag(const pt_diag *diag, char *buf, size_t cap);

/* ---- text ------------------------------------------------------------------------------ */

/* The UTF-8 sequence at s (at most n bytes): its length (1 to 4) with the code point in *cp, or
 * 0 when the bytes there are not UTF-8 (a stray continuation, an overlong form, a surrogate,
 * beyond U+10FFFF, cut short by n). */
PT_API int pt_utf8_decode(const char *s, size_t n, unsigned *cp);

/* 1 when the code point must not reach a terminal as it is: C0 controls (tab, CR, LF and ESC
 * among them), DEL, C1 controls (U+0080-009F), the bidirectional marks, embeddings, overrides
 * and isolates (U+061C, U+200E-200F, U+202A-202E, U+2066-2069) and the line and paragraph
 * separators (U+2028-2029). */
PT_API int pt_text_unsafe(unsigned cp);

/* Copies s into out (cap bytes, always terminated, cut at a character) with every unsafe code
 * point written as an escape (\n, \r, \t, \xNN for the other C0 controls and DEL, \uNNNN
 * above) and every byte that is not UTF-8 as \xNN: text from an input (a name, a file name, a
 * key) printed as one harmless line. Returns out. */
PT_API char *pt_text_escape(const char *s, char *out, size_t cap);

/* A growable text buffer for building output in memory. */
typedef struct pt_strbuf {
    char *data;
    size_t len, cap;
    int failed; /* an allocation failed; the content is incomplete */
} pt_strbuf;
PT_API void pt_strbuf_init(pt_strbuf *sb);
PT_API void pt_strbuf_free(pt_strbuf *sb);
PT_API void pt_strbuf_append(pt_strbuf *sb, const char *text);
PT_API void pt_strbuf_printf(pt_strbuf *sb, const char *fmt, ...)
#if defined(__GNUC__)
           __attribute__((format(printf, 2, 3)))
#endif
           ;

/* ---- CSV ------------------------------------------------------------------------------ */

/* A numeric CSV table: a header row of names, then rows of numbers. Lines starting with '#'
 * (outside a quoted field) are comments; "# key: value" lines before the header are kept as
 * metadata. Empty cells read as NaN. */
typedef struct pt_csv {
    int ncols, nrows;
    char **names;      /* ncols column names */
    double *values;    /* nrows * ncols, row-major */
    int *row_line;     /* 1-based source line of each row */
    int *cell_col;     /* nrows * ncols: 1-based source column where each cell starts */
    int header_line;   /* 1-based line of the header row */
    int *header_col;   /* ncols: 1-based column of each name in the header row */
    int n_meta;
    char **meta_keys;  /* metadata from "# key: value" lines */
    char **meta_values;
    char source[PT_DIAG_FILE_MAX];
} pt_csv;

/* Parses CSV text. Errors: PT_ERR_PARSE (quoting, binary data, empty file, ragged rows,
 * a cell that is not a number), PT_ERR_NO_MEMORY. */
PT_API pt_status pt_csv_parse(const char *data, size_t size, const char *source, pt_csv **out, pt_diag *diag);
PT_API pt_status pt_csv_load(const char *path, pt_csv **out, pt_diag *diag);
PT_API void pt_csv_destroy(pt_csv *csv);
/* Index of a column by exact name, or -1. */
PT_API int pt_csv_column(const pt_csv *csv, const char *name);
/* Value of a metadata key, or NULL. */
PT_API const char *pt_csv_meta(const pt_csv *csv, const char *key);
/* 1-based source column of cell (row, col), for messages. */
static inline int pt_csv_cell_column(const pt_csv *csv, int row, int col) { return csv->cell_col[row * csv->ncols + col]; }
/* Value at (row, col). */
static inline double pt_csv_at(const pt_csv *csv, int row, int col) { return csv->values[row * csv->ncols + col]; }

/* ---- driving cycles ------------------------------------------------------------------- */

/* Parses a cycle CSV: a time_s column, exactly one of speed_mps / speed_kmh / speed_mph, and
 * optionally grade (fraction) or grade_pct. Other columns are errors listing those accepted. */
PT_API pt_status pt_io_cycle_parse(const char *data, size_t size, const char *source, pt_series **out, pt_diag *diag);

/* Loads a built-in cycle by name (see pt_io_builtin_cycle_name) or, when the argument names an
 * existing file or ends in .csv, a cycle file. An unknown name lists the built-in ones. */
PT_API pt_status pt_io_cycle_load(const char *name_or_path, pt_series **out, pt_diag *diag);

/* The built-in (embedded) cycles, in alphabetical order. Aliases are not listed. */
PT_API int pt_io_builtin_cycle_count(void);
PT_API const char *pt_io_builtin_cycle_name(int index);
/* The aliases of built-in cycles: alias i ("wltc3b") and, in *name (may be NULL), the cycle it
 * names; NULL past the last. */
PT_API const char *pt_io_builtin_cycle_alias(int index, const char **name);
/* Returns 1 when name is a built-in cycle or an alias (wltc3b, wltc3a), in any case. */
PT_API int pt_io_builtin_cycle_exists(const char *name);

/* ---- vehicle files -------------------------------------------------------------------- */

typedef struct pt_vehicle_doc pt_vehicle_doc;

/* Loading options. */
/* What a vehicle file must describe: the whole vehicle; only an engine section (the engine
 * commands); or the road alone - body, tyres, driveline - with no engine, motor or transmission
 * needed (a glider's coast-down; pt_vehicle_doc_model then builds it with pt_model_create_road). */
typedef enum pt_load_scope { PT_LOAD_VEHICLE = 0, PT_LOAD_ENGINE = 1, PT_LOAD_ROAD = 2 } pt_load_scope;

typedef struct pt_vehicle_load_opts {
    const char *const *overrides; /* "key.path=value" strings (the CLI's --set), may be NULL */
    int n_overrides;
    int scope; /* a pt_load_scope: what the file must describe (0, the whole vehicle) */
} pt_vehicle_load_opts;

/* Parses a YAML vehicle file from memory; base_dir resolves map file paths (NULL = "."). */
PT_API pt_status pt_io_vehicle_parse(const char *data, size_t size, const char *source, const char *base_dir,
                                     const pt_vehicle_load_opts *opts, pt_vehicle_doc **out, pt_diag *diag);
/* Reads and parses a vehicle file. */
PT_API pt_status pt_io_vehicle_load(const char *path, const pt_vehicle_load_opts *opts, pt_vehicle_doc **out,
                                    pt_diag *diag);
PT_API void pt_vehicle_doc_destroy(pt_vehicle_doc *doc);

/* The description; valid while the doc lives (it owns the map arrays). */
PT_API const pt_vehicle_def *pt_vehicle_doc_def(const pt_vehicle_doc *doc);
/* Mutable access, for programs that adjust a loaded description before building a model. */
PT_API pt_vehicle_def *pt_vehicle_doc_def_mut(pt_vehicle_doc *doc);

/* Builds the model; a validation error gets the file, line and column of the offending key. */
PT_API pt_status pt_vehicle_doc_model(const pt_vehicle_doc *doc, pt_model **out, pt_diag *diag);

/* Fills diag's file, line and column from its field path (the key's place in the file). */
PT_API void pt_vehicle_doc_locate(const pt_vehicle_doc *doc, pt_diag *diag);

/* 1 when the key path was given in the file or by an override. */
PT_API int pt_vehicle_doc_has(const pt_vehicle_doc *doc, const char *path);

/* The map files the doc read (fuel map, full-load curve, motor map and envelope, battery
 * table): their number, and the i-th path as it was opened (relative ones joined to the vehicle
 * file's folder) into buf. Returns 0, or -1 when i is out of range or the path does not fit. */
PT_API int pt_vehicle_doc_file_count(const pt_vehicle_doc *doc);
PT_API int pt_vehicle_doc_file_path(const pt_vehicle_doc *doc, int i, char *buf, size_t cap);

/* The keys of the vehicle format, in the order `ptsim format` lists them, from the def tables
 * (pt_def.h): the YAML path, its meaning, the file's unit, the default as the reference prints it
 * (the number in the file's unit, or what is used without the key), the allowed values, the one
 * line "meaning; unit; default; allowed range", the allowed words of an enumerated key (NULL
 * otherwise) and whether the key is required. pt_io_vehicle_key returns 0 for an index outside
 * 0 .. pt_io_vehicle_key_count() - 1. */
typedef struct pt_vehicle_key_info {
    const char *path;
    const char *meaning;
    const char *unit;
    char default_text[160];
    char range[160];
    char doc[640];
    const char *choices; /* "a|b|c", or NULL */
    int required;        /* 1 when a vehicle file must give it */
    int has_default;     /* 1: a file without the key loads default_value (in the file's unit) */
    double default_value;
} pt_vehicle_key_info;

PT_API int pt_io_vehicle_key_count(void);
PT_API int pt_io_vehicle_key(int index, pt_vehicle_key_info *out);

/* ---- component maps (data/components format, or the same columns in SI names) ---------- */

/* Each loader reads a long-form rectangular grid and fills the def member. The arrays are
 * owned by the pt_vehicle_doc given (they live as long as it); with doc NULL they are one block
 * that the caller frees with pt_free(out->x). */
PT_API pt_status pt_io_load_fuel_map(pt_vehicle_doc *doc, const char *path, pt_grid *out, pt_diag *diag);
PT_API pt_status pt_io_load_full_load(const char *path, pt_curve *full_load, pt_curve *closed_throttle, pt_diag *diag);
PT_API pt_status pt_io_load_motor_map(pt_vehicle_doc *doc, const char *path, pt_grid *out, pt_diag *diag);
PT_API pt_status pt_io_load_motor_envelope(const char *path, pt_curve *motoring, pt_curve *generating, pt_diag *diag);
/* Battery module table at the temperature nearest temperature_c; scaled to the pack. */
PT_API pt_status pt_io_load_battery(const char *path, double temperature_c, pt_battery_def *battery, pt_diag *diag);

/* ---- FASTSim vehicle database (src/io/fastsim_import.c) ------------------------------- */

/* FASTSim_py_veh_db.csv, fastsim-1 (camelCase) or fastsim-2 (snake_case) header, all cells as
 * text. Errors: PT_ERR_IO, PT_ERR_PARSE (quoting, ragged rows, no rows), PT_ERR_MISSING (a
 * FASTSim column is absent), PT_ERR_SIZE, PT_ERR_NO_MEMORY. */
typedef struct pt_fastsim_db pt_fastsim_db;
PT_API pt_status pt_io_fastsim_db_parse(const char *data, size_t size, const char *source, pt_fastsim_db **out, pt_diag *diag);
PT_API pt_status pt_io_fastsim_db_load(const char *path, pt_fastsim_db **out, pt_diag *diag);
PT_API void pt_fastsim_db_destroy(pt_fastsim_db *db);
PT_API int pt_fastsim_db_count(const pt_fastsim_db *db);
PT_API int pt_fastsim_db_id(const pt_fastsim_db *db, int row);            /* the Selection column */
PT_API const char *pt_fastsim_db_name(const pt_fastsim_db *db, int row);  /* Scenario name */
PT_API int pt_fastsim_db_find(const pt_fastsim_db *db, int id);           /* row of a Selection id, or -1 */

/* What the import computed besides the def. */
typedef struct pt_fastsim_import_info {
    int id;                    /* Selection */
    double mass_kg;            /* FASTSim's test mass (written to vehicle.mass_kg) */
    int mass_from_override;    /* 1: vehOverrideKg; 0: the component roll-up */
    double cargo_kg, glider_kg, trans_mass_kg, ess_mass_kg, mc_mass_kg, fc_mass_kg, fs_mass_kg;
    double comp_mass_multiplier;
    int simulated;             /* 1: the fastsim model simulates the row (every FASTSim powertrain now) */
    char note[160];            /* why not simulated (empty when simulated) */
} pt_fastsim_import_info;

/* Converts one row into a vehicle def: the native keys where they map, synthesized native parts
 * (engine curve, gears, motor torque, battery voltage) so the file passes `ptsim check`, and the
 * fastsim section. Errors (PT_ERR_PARSE) name the FASTSim column, the line and the column. */
PT_API pt_status pt_io_fastsim_db_vehicle(const pt_fastsim_db *db, int row, pt_vehicle_def *out, pt_fastsim_import_info *info,
                                          pt_diag *diag);
/* Appends the vehicle file (YAML) for a def made by pt_io_fastsim_db_vehicle. */
PT_API pt_status pt_io_fastsim_vehicle_yaml(const pt_vehicle_def *def, const pt_fastsim_import_info *info, const char *db_source,
                                            pt_strbuf *out);

/* ---- mechanics model files (src/io/mechanics_yaml.c; docs/mechanics.md "The model file") ---
 *
 * A model file describes a lumped mechanical network: signals, elements, connections, initial
 * values, outputs and simulation options. The parser builds the pt_mech_net as it reads (signals,
 * elements, connections, initial values in that order, whatever their order in the file), so
 * every error of the core's builder is reported at the node that caused it. */
typedef struct pt_mech_doc pt_mech_doc;

/* Parses a model file from memory; base_dir resolves the CSV files of table signals (NULL or ""
 * = the working directory). Errors: PT_ERR_PARSE, PT_ERR_TYPE, PT_ERR_MISSING, PT_ERR_UNKNOWN_KEY,
 * PT_ERR_INVALID_ARG, PT_ERR_OUT_OF_RANGE, PT_ERR_NOT_FINITE, PT_ERR_NOT_MONOTONIC, PT_ERR_SIZE,
 * PT_ERR_IO (a table file), PT_ERR_NO_MEMORY; diag holds the file, line and column. */
PT_API pt_status pt_io_mech_parse(const char *data, size_t size, const char *source, const char *base_dir,
                                  pt_mech_doc **out, pt_diag *diag);
/* Reads and parses a model file (tables relative to its folder). */
PT_API pt_status pt_io_mech_load(const char *path, pt_mech_doc **out, pt_diag *diag);
PT_API void pt_mech_doc_destroy(pt_mech_doc *doc);

/* The network as built (owned by the doc). */
PT_API const pt_mech_net *pt_mech_doc_net(const pt_mech_doc *doc);
/* The name key, or the file name without its folder when the file has none. */
PT_API const char *pt_mech_doc_name(const pt_mech_doc *doc);
/* The simulation options of the file (defaults for what it does not give; dt_out_s defaults to
 * t_end_s / 500). */
PT_API pt_mech_sim_opts pt_mech_doc_sim_opts(const pt_mech_doc *doc);
/* 1 when the file gave simulation.KEY ("t_end_s", "dt_out_s", ...). */
PT_API int pt_mech_doc_has_sim(const pt_mech_doc *doc, const char *key);
/* The outputs: the file's list, or the default one (phi and w, or s and v, of every body, then
 * the mode of every friction element, lossy gear, backlash and end stop). */
PT_API int pt_mech_doc_output_count(const pt_mech_doc *doc);
PT_API const pt_mech_output *pt_mech_doc_outputs(const pt_mech_doc *doc);
PT_API const char *pt_mech_doc_output_name(const pt_mech_doc *doc, int index);
/* The name of element index (the order of the elements section), or NULL outside the range. */
PT_API const char *pt_mech_doc_element_name(const pt_mech_doc *doc, int element);

/* The table files the model read, as opened (joined to the model file's folder): inputs that an
 * output must not replace. */
PT_API int pt_mech_doc_file_count(const pt_mech_doc *doc);
PT_API const char *pt_mech_doc_file(const pt_mech_doc *doc, int index);

/* Creates the model (pt_mech_model_create); an error naming an element gets the file, line and
 * column of that element. */
PT_API pt_status pt_mech_doc_model(const pt_mech_doc *doc, pt_mech_model **out, pt_diag *diag);
/* Fills diag's file, line and column from an element name at the start of its field (the
 * errors of pt_mech_model_create and pt_mech_simulate; the field becomes "elements.FIELD"), or
 * with the place of the elements section when it names none. Nothing for a diag that has a file
 * already, for PT_ERR_NO_MEMORY and for PT_ERR_SOLVER (the integrator's failure is no place in
 * the file). */
PT_API void pt_mech_doc_locate(const pt_mech_doc *doc, pt_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
