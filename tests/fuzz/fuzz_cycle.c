/* fuzz_cycle.c - libFuzzer target for the driving-cycle reader (pt_io_cycle_parse, src/io/cycles.c).
 *
 * A parsed cycle must hold at least two samples with finite, strictly increasing time, finite
 * non-negative speeds (at most 1000 km/h) and finite grades (at most 100 %); its statistics must
 * be finite and its distance non-negative. A failure must leave a diagnostic that formats to
 * one line naming a line of the file.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "pt/pt_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pt_series *s = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_io_cycle_parse((const char *)data, size, "fuzz.csv", &s, &diag) != PT_OK) {
        if (s) abort();
        char line[1024];
        pt_io_format_diag(&diag, line, sizeof line);
        if (!line[0] || strchr(line, '\n')) abort();
        if (diag.status != PT_ERR_NO_MEMORY && diag.line <= 0) abort();
        return 0;
    }
    if (s->n < 2) abort();
    for (int i = 0; i < s->n; i++) {
        if (!isfinite(s->time_s[i]) || (i > 0 && !(s->time_s[i] > s->time_s[i - 1]))) abort();
        if (!isfinite(s->speed_mps[i]) || s->speed_mps[i] < 0.0 || s->speed_mps[i] > 1000.0 / 3.6 + 1e-9) abort();
        if (s->grade && (!isfinite(s->grade[i]) || fabs(s->grade[i]) > 1.0 + 1e-12)) abort();
    }
    pt_cycle_stats st;
    pt_cycle_stats_compute(s, &st);
    if (!isfinite(st.distance_m) || st.distance_m < 0.0 || !isfinite(st.duration_s)) abort();
    pt_series_destroy(s);
    return 0;
}
