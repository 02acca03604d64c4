/* fuzz_maps.c - libFuzzer target for the component map readers of src/io/maps.c: fuel maps,
 * motor efficiency maps, full-load curves, motor envelopes and battery tables.
 *
 * Each input is parsed once as a CSV table (pt_csv_parse) and handed to every reader, the way
 * the vehicle loader hands a map file to the reader its key names. A grid read must hold at
 * least 2 x 2 strictly increasing finite axis values and finite values; a curve 2 to
 * PT_MAX_CURVE points with a strictly increasing axis; a battery table positive open-circuit
 * voltages and non-negative resistances. A failure must leave a diagnostic that formats to one
 * line naming a line of the file.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../../src/io/io_internal.h"
#include "pt/pt_alloc.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_diag(const pt_diag *diag)
{
    char line[1024];
    pt_io_format_diag(diag, line, sizeof line);
    if (!line[0] || strchr(line, '\n')) abort();
    if (diag->status != PT_ERR_NO_MEMORY && diag->line <= 0) abort();
}

static void check_axis(const double *x, int n)
{
    if (n < 2) abort();
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i]) || (i > 0 && !(x[i] > x[i - 1]))) abort();
}

static void check_grid(pt_status st, const pt_grid *g, double *block, const pt_diag *diag)
{
    if (st != PT_OK) {
        check_diag(diag);
        return;
    }
    if (block != g->x) abort();
    check_axis(g->x, g->nx);
    check_axis(g->y, g->ny);
    for (int i = 0; i < g->nx * g->ny; i++)
        if (!isfinite(g->z[i])) abort();
    pt_free(block);
}

static void check_curve(const pt_curve *c)
{
    if (c->n > PT_MAX_CURVE) abort();
    check_axis(c->x, c->n);
    for (int i = 0; i < c->n; i++)
        if (!isfinite(c->y[i])) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pt_csv *csv = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_csv_parse((const char *)data, size, "fuzz.csv", &csv, &diag) != PT_OK) {
        check_diag(&diag);
        return 0;
    }
    pt_grid g;
    double *block = NULL;
    pt_diag_clear(&diag);
    pt_status st = pti_map_fuel_csv(csv, &g, &block, &diag);
    check_grid(st, &g, block, &diag);
    block = NULL;
    pt_diag_clear(&diag);
    st = pti_map_efficiency_csv(csv, &g, &block, &diag);
    check_grid(st, &g, block, &diag);

    pt_curve a, b;
    memset(&b, 0, sizeof b);
    pt_diag_clear(&diag);
    if (pti_map_full_load_csv(csv, &a, &b, &diag) == PT_OK) {
        check_curve(&a);
        if (b.n) check_curve(&b);
    } else {
        check_diag(&diag);
    }
    memset(&b, 0, sizeof b);
    pt_diag_clear(&diag);
    if (pti_map_envelope_csv(csv, &a, &b, &diag) == PT_OK) {
        check_curve(&a);
        if (b.n) check_curve(&b);
        for (int i = 0; i < b.n; i++)
            if (b.y[i] < 0.0) abort(); /* generating torque is a magnitude */
    } else {
        check_diag(&diag);
    }

    pt_battery_def bat;
    memset(&bat, 0, sizeof bat);
    bat.modules_series = 2;
    pt_diag_clear(&diag);
    if (pti_map_battery_csv(csv, 25.0, &bat, &diag) == PT_OK) {
        check_curve(&bat.ocv_v);
        if (bat.r_discharge_ohm.n != bat.ocv_v.n || bat.r_charge_ohm.n != bat.ocv_v.n) abort();
        for (int i = 0; i < bat.ocv_v.n; i++)
            if (!(bat.ocv_v.y[i] > 0.0) || !(bat.r_discharge_ohm.y[i] >= 0.0) || !(bat.r_charge_ohm.y[i] >= 0.0))
                abort();
    } else {
        check_diag(&diag);
    }
    pt_csv_destroy(csv);
    return 0;
}
