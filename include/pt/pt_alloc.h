/* pt_alloc.h - the allocator that every ptsim allocation goes through.
 *
 * By default ptsim allocates with the C library's malloc, calloc, realloc and free. A program
 * (or a test that injects allocation failures) may install its own functions once, before any
 * other ptsim call, with pt_set_allocator; NULL restores the C library's. The allocator is the
 * one process-wide setting of the library (like SQLite's sqlite3_config): it is not
 * thread-safe to change while any ptsim object exists or any ptsim call runs, and memory must be
 * freed by the allocator that allocated it.
 *
 * Every allocation of pt_core and pt_io goes through it (libcsv's buffers too), and buffers the
 * library hands to the caller (pt_io_read_file) are freed with pt_free. The other third-party
 * libraries that ptsim calls (libyaml, SUNDIALS, NLopt, PLplot) allocate with the C library;
 * their allocation failures still come back as PT_ERR_NO_MEMORY (or the library's error status).
 *
 * When an allocation fails, the function that needed it frees what it had allocated and returns
 * PT_ERR_NO_MEMORY; no object is left half-built.
 */
#ifndef PT_ALLOC_H
#define PT_ALLOC_H

#include <stddef.h>

#include "pt/pt_export.h"
#include "pt/pt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The allocation functions, each given ctx as its last argument. malloc_fn, realloc_fn and
 * free_fn are required; calloc_fn may be NULL (then malloc_fn and a zero fill are used). They
 * follow the C library's contract: NULL on failure, free_fn(NULL) does nothing, and
 * realloc_fn(NULL, n) allocates. ptsim never asks for 0 bytes. */
typedef struct pt_allocator {
    void *(*malloc_fn)(size_t size, void *ctx);
    void *(*calloc_fn)(size_t count, size_t size, void *ctx);
    void *(*realloc_fn)(void *ptr, size_t size, void *ctx);
    void (*free_fn)(void *ptr, void *ctx);
    void *ctx;
} pt_allocator;

/* Installs a copy of *allocator as the process-wide allocator; NULL restores the C library's.
 * Call it before any other ptsim call (see the top of this header). Returns PT_ERR_INVALID_ARG
 * (and changes nothing) when malloc_fn, realloc_fn or free_fn is NULL. */
PT_API pt_status pt_set_allocator(const pt_allocator *allocator);

/* Allocation through the installed allocator, with the C library's semantics (a request for 0
 * bytes allocates 1; pt_calloc returns NULL when count * size overflows). */
PT_API void *pt_malloc(size_t size);
PT_API void *pt_calloc(size_t count, size_t size);
PT_API void *pt_realloc(void *ptr, size_t size);
PT_API void pt_free(void *ptr);

#ifdef __cplusplus
}
#endif
#endif
