/* pt_sweep.h - design studies: the sweep spec file, the designs it names, their evaluation,
 * the results database, the Pareto front and the optimiser (docs/sweeps.md).
 *
 * Layers: the spec reader (pt_sweep_spec_parse, in pt_io: a YAML format like the others) only
 * reads the file; the rest lives in the pt_app library (src/app), which may use threads, files
 * and a database and is therefore kept out of the pure core:
 *   pt_sweep_check      the spec against its base vehicle: parameter keys, outputs, constraints;
 *   pt_sweep_designs    the design points (full factorial, Latin hypercube, Sobol);
 *   pt_sweep_eval       one worker's evaluator: copies the base def, applies a design's values
 *                       (the same key table as --set), builds the model and runs the analyses;
 *   pt_sweep_run        all designs over threads into SQLite, chunk by chunk (resumable);
 *   pt_pareto_front     the non-dominated points of two minimised figures;
 *   pt_sweep_optimize   NLopt over the continuous parameters, a grid over the discrete ones.
 * Parameter values are in the vehicle file's units (what --set takes). */
#ifndef PT_SWEEP_H
#define PT_SWEEP_H

#include "pt/pt_export.h"

#include <stddef.h>

#include "pt/pt_status.h"
#include "pt/pt_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PT_SWEEP_MAX_PARAMS 16
#define PT_SWEEP_MAX_VALUES 64
#define PT_SWEEP_MAX_ANALYSES 8
#define PT_SWEEP_MAX_OUTPUTS 32
#define PT_SWEEP_MAX_CONSTRAINTS 8
#define PT_SWEEP_NAME_MAX 96
#define PT_SWEEP_MAX_DESIGNS 10000000

typedef enum pt_sweep_design_kind {
    PT_SWEEP_FULL_FACTORIAL = 0,
    PT_SWEEP_LATIN_HYPERCUBE = 1,
    PT_SWEEP_SOBOL = 2
} pt_sweep_design_kind;

/* A parameter: a list of values, or a range from..to. A range with steps (or step) is a list
 * of evenly spaced values; without, it is continuous (sampled designs and the optimiser). */
typedef struct pt_sweep_param {
    char path[PT_SWEEP_NAME_MAX]; /* a vehicle key path, as --set takes it */
    int continuous;               /* 1: a range without steps (from, to) */
    double from, to;
    int n_values;                 /* the list (or the stepped range), in the file's unit */
    double values[PT_SWEEP_MAX_VALUES];
    int line, column;             /* of the parameter's key in the spec */
    /* a key of named choices (engine.fuel, transmission.type, ...): values[i] is the choice's
     * index in the key's list of names and names[i] its name, which the database stores */
    int named;
    char names[PT_SWEEP_MAX_VALUES][32];
} pt_sweep_param;

typedef enum pt_sweep_analysis_kind { PT_SWEEP_ANALYSIS_RUN = 0, PT_SWEEP_ANALYSIS_PERF = 1 } pt_sweep_analysis_kind;

typedef struct pt_sweep_analysis {
    char name[PT_SWEEP_NAME_MAX]; /* label in the database; default: the cycle name, or "perf" */
    pt_sweep_analysis_kind kind;
    char cycle[PT_DIAG_FILE_MAX]; /* run: a built-in name or a CSV path (joined to the spec's folder) */
    int method;                   /* run: pt_run_method */
    int fuel_model;               /* run: pt_fuel_model */
    int shift;                    /* run: pt_shift_strategy */
    int line, column;
} pt_sweep_analysis;

typedef struct pt_sweep_constraint {
    char output[PT_SWEEP_NAME_MAX]; /* "OUTPUT" or "ANALYSIS.OUTPUT" */
    double limit;
    int upper;                      /* 1: output <= limit (max:); 0: output >= limit (min:) */
    int line, column;
} pt_sweep_constraint;

typedef struct pt_sweep_spec {
    char source[PT_DIAG_FILE_MAX];
    char vehicle[PT_DIAG_FILE_MAX]; /* the base vehicle file, joined to the spec's folder */
    int vehicle_line, vehicle_column;
    int n_params;
    pt_sweep_param params[PT_SWEEP_MAX_PARAMS];
    pt_sweep_design_kind design;
    int n;                          /* sampled designs: the number of points */
    unsigned long seed;             /* Latin hypercube: the generator's seed */
    int design_line, design_column;
    int n_analyses;
    pt_sweep_analysis analyses[PT_SWEEP_MAX_ANALYSES];
    int n_outputs;
    char outputs[PT_SWEEP_MAX_OUTPUTS][PT_SWEEP_NAME_MAX];
    int output_line[PT_SWEEP_MAX_OUTPUTS], output_column[PT_SWEEP_MAX_OUTPUTS];
    int chunk;                      /* designs per database transaction (default 256) */
    /* optimize: section (ptsim optimize) */
    int has_optimize;
    char objective[PT_SWEEP_NAME_MAX];
    int objective_line, objective_column;
    int n_constraints;
    pt_sweep_constraint constraints[PT_SWEEP_MAX_CONSTRAINTS];
    char algorithm[32];             /* "cobyla" (default) or "bobyqa" (no constraints) */
    int max_evaluations;            /* default 200 per grid point */
    double xtol_rel;                /* default 1e-6 */
    char *text;                     /* the spec file's text (stored beside the results) */
    size_t text_size;
} pt_sweep_spec;

/* ---- the spec file (pt_io, src/io/sweep_spec.c) ---------------------------------------- */

/* Parses a spec from memory; base_dir resolves the vehicle and cycle files (NULL = "."). Errors
 * (diag with the file, line and column): PT_ERR_PARSE, PT_ERR_TYPE, PT_ERR_UNKNOWN_KEY (with a
 * "did you mean"), PT_ERR_MISSING, PT_ERR_SIZE (an empty range or list, too many entries),
 * PT_ERR_OUT_OF_RANGE, PT_ERR_NO_MEMORY. Free with pt_sweep_spec_destroy. */
PT_API pt_status pt_sweep_spec_parse(const char *data, size_t size, const char *source, const char *base_dir,
                                     pt_sweep_spec **out, pt_diag *diag);
/* Reads and parses a spec file (PT_ERR_IO when it cannot be read). */
PT_API pt_status pt_sweep_spec_load(const char *path, pt_sweep_spec **out, pt_diag *diag);
PT_API void pt_sweep_spec_destroy(pt_sweep_spec *spec);

/* Sets the numeric vehicle key path (a number or whole-number key, or one element of a list
 * key: "transmission.gear_ratios[2]"; or a key of named choices, value the index of the choice
 * in its list of names) of def to value in the file's unit, through the same key
 * table the YAML reader and --set use (pt_io, src/io/vehicle_set.c). Errors: PT_ERR_UNKNOWN_KEY,
 * PT_ERR_TYPE (not a numeric key, or not a whole number for an integer key), PT_ERR_SIZE (a list
 * index beyond the list's length), PT_ERR_NOT_FINITE. */
PT_API pt_status pt_vehicle_def_set_number(pt_vehicle_def *def, const char *path, double value, pt_diag *diag);

/* ---- outputs ----------------------------------------------------------------------------- */

/* The outputs an analysis kind produces: the JSON key names of `ptsim run --json` (run) and
 * `ptsim perf --json` (perf). pt_sweep_output_count() names in all; the i-th name and kind. */
PT_API int pt_sweep_output_count(void);
PT_API const char *pt_sweep_output_name(int i, pt_sweep_analysis_kind *kind);

/* ---- checks and designs (pt_app) ---------------------------------------------------------- */

typedef struct pt_sweep_base pt_sweep_base;

/* Loads the spec's base vehicle once and checks the spec against it: every parameter key can be
 * set (and the base model builds with each parameter at its first value), every output is
 * produced by an analysis, every constraint and the objective name one output, the cycles load.
 * Errors at the spec's line and column, or the vehicle file's. */
PT_API pt_status pt_sweep_base_create(const pt_sweep_spec *spec, pt_sweep_base **out, pt_diag *diag);
PT_API void pt_sweep_base_destroy(pt_sweep_base *base);

/* The column of an output reference ("OUTPUT" or "ANALYSIS.OUTPUT") in the spec's outputs and
 * the analysis (index) that produces it; -1 when none or ambiguous (then diag says which). */
PT_API int pt_sweep_resolve_output(const pt_sweep_spec *spec, const char *ref, int *analysis, pt_diag *diag);

/* The number of designs, and the values of all of them (n_designs x n_params, row-major, in
 * the file's units), computed once: full factorial (the last parameter varies fastest), Latin
 * hypercube (GSL's mt19937 seeded with spec.seed, one stratum per point and parameter), Sobol
 * (GSL's gsl_qrng_sobol, points 0 .. n-1). A discrete parameter in a sampled design takes the
 * value at index floor(u n_values). Free *values with pt_free. Errors: PT_ERR_SIZE (more than
 * PT_SWEEP_MAX_DESIGNS; Sobol beyond 40 parameters), PT_ERR_NO_MEMORY. */
PT_API pt_status pt_sweep_designs(const pt_sweep_spec *spec, double **values, int *n_designs, pt_diag *diag);

/* ---- evaluation ---------------------------------------------------------------------------- */

typedef struct pt_sweep_eval pt_sweep_eval;

/* One evaluator per thread: its own copy of the def and its own run state (the base is shared,
 * read only). Errors: PT_ERR_NO_MEMORY. */
PT_API pt_status pt_sweep_eval_create(const pt_sweep_base *base, pt_sweep_eval **out, pt_diag *diag);
PT_API void pt_sweep_eval_destroy(pt_sweep_eval *ev);

/* Evaluates one design (n_params values): for each analysis a, outputs[a * n_outputs + k] gets
 * output k (NaN when the analysis does not produce it or it has no value) and status[a] PT_OK
 * or the failure, with its one-line message in messages + a * message_cap (may be NULL). A
 * design that cannot be built (a validation error) fails every analysis. Returns PT_OK, or
 * PT_ERR_NO_MEMORY. */
PT_API pt_status pt_sweep_eval_design(pt_sweep_eval *ev, const double *values, double *outputs, pt_status *status,
                                      char *messages, size_t message_cap);

/* ---- the results database (pt_app, src/app/sweep_db.c) ------------------------------------ */

typedef void (*pt_sweep_progress_fn)(void *ctx, int designs_done, int n_designs);

/* A communicator between processes (the MPI module of ptsim fills one; the library itself does
 * not link MPI): this process's rank among size, and blocking transfers of n bytes that return 0
 * on success. bcast sends rank 0's buffer to every rank. */
typedef struct pt_sweep_comm {
    int rank, size;
    void *ctx;
    int (*send)(void *ctx, int dest, const void *buf, size_t n);
    int (*recv)(void *ctx, int src, void *buf, size_t n);
    int (*bcast)(void *ctx, void *buf, size_t n);
} pt_sweep_comm;

typedef struct pt_sweep_run_opts {
    int jobs;                 /* threads (>= 1) */
    int stop_after_chunks;    /* test hook: stop (as if killed) after this many new chunks; 0 = off */
    pt_sweep_progress_fn progress; /* called after each chunk, may be NULL */
    void *progress_ctx;
    const pt_sweep_comm *comm;  /* NULL (or size 1): this process alone. Else every rank calls
                                   pt_sweep_run with the same spec: the chunks still to do are
                                   dealt round robin (the j-th to rank j mod size), computed with
                                   jobs threads each, and sent to rank 0, which alone opens and
                                   writes the database, in chunk order: the same rows as one
                                   process. info is complete on rank 0 only. */
} pt_sweep_run_opts;

typedef struct pt_sweep_run_info {
    int n_designs, n_chunks;
    int chunks_before;        /* chunks found complete in the database (a resumed sweep) */
    int chunks_written;
    int rows_failed;          /* rows whose analysis failed (an infeasible design) */
    int stopped;              /* stop_after_chunks ended the run early */
} pt_sweep_run_info;

/* Runs every design of the spec into the SQLite database at path: tables spec (the spec text),
 * results (design, analysis, the parameters, status, message, the outputs; one row per design
 * and analysis). Each chunk of spec.chunk designs is one transaction, so a killed sweep keeps
 * every finished chunk and a second call resumes with the others (the database must hold the
 * same spec text, else PT_ERR_INVALID_ARG). Errors: PT_ERR_IO (the database), PT_ERR_INVALID_ARG,
 * PT_ERR_NO_MEMORY. */
PT_API pt_status pt_sweep_run(const pt_sweep_base *base, const char *path, const pt_sweep_run_opts *opts,
                              pt_sweep_run_info *info, pt_diag *diag);

/* Marks in the database the designs on the Pareto front of two outputs (references as for
 * pt_sweep_resolve_output; a leading '-' maximises that one): table pareto(design, x, y) holds
 * them, sorted by x. x and y (may be NULL) receive every finite point (*n of them, free with
 * pt_free) and on_front their membership. Errors: PT_ERR_IO, PT_ERR_INVALID_ARG (an unknown output). */
PT_API pt_status pt_sweep_pareto(const pt_sweep_spec *spec, const char *path, const char *out1, const char *out2,
                                 double **x, double **y, int **on_front, int *n, pt_diag *diag);

/* The non-dominated points of n points (x, y), both minimised: on_front[i] = 1 when no point j
 * has x_j <= x_i and y_j <= y_i with one strictly smaller. Equal points are all on the front.
 * Returns the number on the front. O(n log n); allocates a permutation (-1 when it cannot). */
PT_API int pt_pareto_front(const double *x, const double *y, int n, int *on_front);

/* ---- optimisation (pt_app, src/app/optimize.c) ------------------------------------------------ */

typedef struct pt_sweep_opt_result {
    double optimum[PT_SWEEP_MAX_PARAMS]; /* the parameters in the file's units */
    double objective;
    double constraint_value[PT_SWEEP_MAX_CONSTRAINTS];
    int constraint_active[PT_SWEEP_MAX_CONSTRAINTS]; /* within the tolerance of its limit */
    int evaluations;
    int feasible;                        /* 0: no grid point met the constraints */
    char algorithm[48];                  /* NLopt's name for it */
} pt_sweep_opt_result;

/* Minimises the spec's objective over its continuous parameters (bounds from..to, NLopt COBYLA
 * with the constraints, or BOBYQA) for each point of the grid of its discrete ones, from the
 * middle of the bounds, and keeps the best feasible result. A constraint is active when its
 * value is within active_tol (relative to max(1, |limit|)) of its limit. A design that fails is
 * infeasible (objective +inf). Errors: PT_ERR_INVALID_ARG (no optimize: section or no
 * objective), PT_ERR_NO_MEMORY. */
PT_API pt_status pt_sweep_optimize(const pt_sweep_base *base, double active_tol, pt_sweep_opt_result *out, pt_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
