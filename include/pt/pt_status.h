/* pt_status.h - status codes of every fallible ptsim function, and the caller-owned diagnostic.
 *
 * One list (PT_STATUS_LIST) generates the enum and the message table, so a code can never lack
 * its message. Functions return a pt_status and write results through out-parameters; when a
 * pt_diag pointer is given (it may always be NULL) it receives the where and why of a failure.
 *
 * The core never formats numbers into text: a diagnostic holds the field path, a fixed reason,
 * and optionally the offending value and what was expected. pt_io turns it into the one-line
 * message "FILE:LINE:COL: field.path: reason (got X, expected Y)".
 */
#ifndef PT_STATUS_H
#define PT_STATUS_H

#include "pt/pt_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* X(name, message) */
#define PT_STATUS_LIST(X)                                                        \
    X(PT_OK, "success")                                                          \
    X(PT_ERR_INVALID_ARG, "invalid argument")                                    \
    X(PT_ERR_OUT_OF_RANGE, "value out of range")                                 \
    X(PT_ERR_NOT_FINITE, "value is not finite")                                  \
    X(PT_ERR_NOT_MONOTONIC, "axis is not strictly increasing")                   \
    X(PT_ERR_SIZE, "wrong size")                                                 \
    X(PT_ERR_NO_MEMORY, "out of memory")                                         \
    X(PT_ERR_PARSE, "syntax error")                                              \
    X(PT_ERR_TYPE, "wrong type")                                                 \
    X(PT_ERR_MISSING, "required value missing")                                  \
    X(PT_ERR_UNKNOWN_KEY, "unknown key")                                         \
    X(PT_ERR_IO, "cannot read or write file")                                    \
    X(PT_ERR_UNSUPPORTED, "not supported for this configuration")                \
    X(PT_ERR_SOLVER, "numerical solver failed")                                  \
    X(PT_ERR_INFEASIBLE, "demand cannot be met")

typedef enum pt_status {
#define PT_STATUS_ENUM_(name, msg) name,
    PT_STATUS_LIST(PT_STATUS_ENUM_)
#undef PT_STATUS_ENUM_
    PT_STATUS_COUNT_
} pt_status;

/* Returns the fixed English message of a status; never NULL (unknown codes give "unknown status"). */
PT_API const char *pt_status_message(pt_status status);

/* Returns the enumerator's name ("PT_ERR_RANGE"), for logs and tests; never NULL. */
PT_API const char *pt_status_name(pt_status status);

#define PT_DIAG_FIELD_MAX 160
#define PT_DIAG_FILE_MAX 512
#define PT_DIAG_TEXT_MAX 160

/* A caller-owned diagnostic. Zero-initialise it (or call pt_diag_clear) before use.
 * reason and expected are fixed strings with static storage (never freed); got_text holds a
 * copied text value (a wrong key, a bad token) when the offending value is not a number. */
typedef struct pt_diag {
    pt_status status;
    char field[PT_DIAG_FIELD_MAX];  /* field path, "transmission.gear_ratios[2]"; may be empty */
    const char *reason;             /* "must be positive"; NULL means the status message */
    int has_got;                    /* 1 when got_value holds the offending number */
    double got_value;
    char got_text[PT_DIAG_TEXT_MAX]; /* offending text, if any (empty otherwise) */
    const char *expected;           /* "> 0", "strictly increasing"; may be NULL */
    char hint[PT_DIAG_TEXT_MAX];    /* extra help, "did you mean 'mass_kg'?"; may be empty */
    char file[PT_DIAG_FILE_MAX];    /* filled by pt_io; empty in the core */
    int line;                       /* 1-based; 0 when unknown */
    int column;                     /* 1-based; 0 when unknown */
} pt_diag;

/* Resets every member. diag may be NULL. */
PT_API void pt_diag_clear(pt_diag *diag);

/* Records a failure and returns status, so that "return pt_diag_fail(...)" reads naturally.
 * diag may be NULL (then only status is returned). field, reason and expected may be NULL;
 * reason and expected must have static storage. Existing file/line/column are kept. */
PT_API pt_status pt_diag_fail(pt_diag *diag, pt_status status, const char *field, const char *reason,
                              const char *expected);

/* As pt_diag_fail, and records the offending number. */
PT_API pt_status pt_diag_fail_value(pt_diag *diag, pt_status status, const char *field,
                                    const char *reason, double got, const char *expected);

/* Sets the field path to prefix + "[" index "]" + suffix (any of prefix/suffix may be NULL). */
PT_API void pt_diag_set_field_index(pt_diag *diag, const char *prefix, int index, const char *suffix);

/* Prepends "prefix." to the field path (used when a sub-model is validated inside a larger one). */
PT_API void pt_diag_prefix_field(pt_diag *diag, const char *prefix);

/* Copies text (truncated) into got_text. */
PT_API void pt_diag_set_got_text(pt_diag *diag, const char *text);

/* Copies text (truncated) into hint. */
PT_API void pt_diag_set_hint(pt_diag *diag, const char *text);

#ifdef __cplusplus
}
#endif
#endif
