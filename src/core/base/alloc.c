/* alloc.c - the process-wide allocator hook (pt_alloc.h).
 *
 * The one mutable static of the library: the installed allocator, set before any other call
 * (the documented exception to "no globals", as SQLite's sqlite3_config). Every allocation of
 * pt_core and pt_io goes through pt_malloc / pt_calloc / pt_realloc / pt_free, so a test can
 * fail the k-th allocation of any call sequence.
 */
#include "pt/pt_alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static void *libc_malloc(size_t size, void *ctx)
{
    (void)ctx;
    return malloc(size);
}

static void *libc_calloc(size_t count, size_t size, void *ctx)
{
    (void)ctx;
    return calloc(count, size);
}

static void *libc_realloc(void *ptr, size_t size, void *ctx)
{
    (void)ctx;
    return realloc(ptr, size);
}

static void libc_free(void *ptr, void *ctx)
{
    (void)ctx;
    free(ptr);
}

static const pt_allocator libc_allocator = {libc_malloc, libc_calloc, libc_realloc, libc_free, NULL};

static pt_allocator current = {libc_malloc, libc_calloc, libc_realloc, libc_free, NULL};

pt_status pt_set_allocator(const pt_allocator *allocator)
{
    if (!allocator) {
        current = libc_allocator;
        return PT_OK;
    }
    if (!allocator->malloc_fn || !allocator->realloc_fn || !allocator->free_fn) return PT_ERR_INVALID_ARG;
    current = *allocator;
    return PT_OK;
}

/* a request for 0 bytes asks for 1, so that NULL always means failure */
void *pt_malloc(size_t size) { return current.malloc_fn(size ? size : 1, current.ctx); }

void *pt_calloc(size_t count, size_t size)
{
    if (count == 0 || size == 0) count = size = 1;
    if (count > SIZE_MAX / size) return NULL;
    if (current.calloc_fn) return current.calloc_fn(count, size, current.ctx);
    void *p = current.malloc_fn(count * size, current.ctx);
    if (p) memset(p, 0, count * size);
    return p;
}

void *pt_realloc(void *ptr, size_t size) { return current.realloc_fn(ptr, size ? size : 1, current.ctx); }

void pt_free(void *ptr)
{
    if (ptr) current.free_fn(ptr, current.ctx);
}
