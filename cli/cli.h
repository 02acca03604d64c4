/* cli.h - shared pieces of the ptsim command line: option parsing, errors, output helpers.
 *
 * Every command takes --json (one JSON object on stdout), --out DIR (CSV and plots), --set
 * key.path=value (repeatable vehicle overrides) and --help. Exit codes: 0 success, 1 the run
 * failed, 2 bad input or usage.
 */
#ifndef PT_CLI_H
#define PT_CLI_H

#include <cjson/cJSON.h>
#include <stdio.h>

#include "pt/pt_alloc.h"
#include "pt/pt_io.h"
#include "pt/pt_plot.h"

#define CLI_OK 0
#define CLI_RUN_FAILED 1
#define CLI_BAD_INPUT 2
#define CLI_HELP_SHOWN (-1)
#define CLI_MAX_SETS 64
#define CLI_MAX_POSITIONAL 8

typedef enum cli_opt_kind { OPT_FLAG, OPT_STRING, OPT_DOUBLE, OPT_INT } cli_opt_kind;

typedef struct cli_option {
    const char *name;    /* "--speed-rpm" */
    cli_opt_kind kind;
    void *target;        /* int* for flags and ints, const char** for strings, double* */
    const char *metavar; /* "N" */
    const char *help;
    int *given;          /* optional: set to 1 when the option appears */
} cli_option;

typedef struct cli_common {
    int json;
    const char *out_dir;
    const char *sets[CLI_MAX_SETS];
    int n_sets;
    const char *positional[CLI_MAX_POSITIONAL];
    int n_positional;
} cli_common;

typedef struct cli_command_info {
    const char *name;     /* "cycle stats" */
    const char *synopsis; /* "NAME|FILE.csv [--json] [--out DIR]" */
    const char *summary;  /* one line */
    const char *details;  /* paragraphs after the options, may be NULL */
    int min_positional, max_positional;
} cli_command_info;

/* Parses argv (after the command words). Returns 0, CLI_HELP_SHOWN (help printed on stdout), or
 * CLI_BAD_INPUT (message on stderr). */
int cli_parse(int argc, char **argv, const cli_command_info *info, const cli_option *opts, int n_opts,
              cli_common *common);

/* Prints the diagnostic as one line on stderr, prefixed "ptsim: " when it names no file. */
void cli_report(const pt_diag *diag);

/* Reports the diagnostic and returns code, or CLI_RUN_FAILED when the failure is
 * PT_ERR_NO_MEMORY (running out of memory is not bad input). */
int cli_fail(const pt_diag *diag, int code);

/* Prints "ptsim: out of memory" on stderr and returns CLI_RUN_FAILED. */
int cli_out_of_memory(void);

/* Prints "ptsim: message" on stderr and returns CLI_BAD_INPUT. */
int cli_usage_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* Loads a vehicle (with the --set overrides), builds the model; on failure reports and returns
 * CLI_BAD_INPUT. */
int cli_load_model(const char *path, const cli_common *c, pt_vehicle_doc **doc, pt_model **model);

/* Makes cJSON allocate through pt_malloc / pt_free (called once by main). */
void cli_json_init(void);

/* Prints a JSON object on stdout and frees it. Returns CLI_OK, or CLI_RUN_FAILED when the object
 * could not be printed. */
int cli_print_json(cJSON *obj);

/* Adds a number, writing null for non-finite values. */
void cli_json_number(cJSON *obj, const char *key, double v);
cJSON *cli_json_array(const double *v, int n);

/* Writes the plot dir/name.svg and dir/name.png (pt_plot_write), reporting errors. Returns 0 or
 * CLI_RUN_FAILED. */
int cli_write_plot(const char *dir, const char *name, const pt_plot_spec *spec);

/* Writes text to out_dir/name atomically, reporting errors. Returns 0 or CLI_RUN_FAILED. */
int cli_write_output(const char *dir, const char *name, const pt_strbuf *text);

/* 1 when stderr is a terminal (progress output is shown only then). */
int cli_stderr_is_tty(void);

#endif
