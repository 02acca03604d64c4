/* embedded.h - files compiled into the library (the built-in driving cycles). */
#ifndef PT_EMBEDDED_H
#define PT_EMBEDDED_H
#include <stddef.h>

typedef struct pt_embedded_file {
    const char *name; /* file name without extension */
    const char *data; /* NUL-terminated contents */
    size_t size;
} pt_embedded_file;

extern const pt_embedded_file pti_embedded_files[];
extern const int pti_embedded_file_count;

#endif
