/* vehicle_set.c - setting one numeric key of a vehicle def by its path, through the schema table
 * the YAML reader and --set use (vehicle_schema.h): the design studies apply each design's
 * parameter values to a copy of the base def this way instead of re-reading the file.
 *
 * The value is in the file's unit and lands where the reader would store it: value x scale at
 * the key's offset (a number), the whole number (an integer key), or element i of a list key
 * ("transmission.gear_ratios[2]", within the list the def already holds). Text, enumerated and
 * file keys are not numbers and are refused.
 */
#include "pt/pt_sweep.h"
#include "vehicle_schema.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

pt_status pt_vehicle_def_set_number(pt_vehicle_def *def, const char *path, double value, pt_diag *diag)
{
    char key[PT_SWEEP_NAME_MAX];
    int index = -1;
    const char *br = strchr(path, '[');
    size_t kl = br ? (size_t)(br - path) : strlen(path);
    if (kl >= sizeof key) return pt_diag_fail(diag, PT_ERR_UNKNOWN_KEY, path, "unknown key", NULL);
    memcpy(key, path, kl);
    key[kl] = '\0';
    if (br) {
        char *end = NULL;
        long i = strtol(br + 1, &end, 10);
        if (end == br + 1 || strcmp(end, "]") != 0 || i < 0 || i >= PT_SWEEP_MAX_VALUES)
            return pt_diag_fail(diag, PT_ERR_UNKNOWN_KEY, path, "a list element is written KEY[INDEX]", "KEY[0], KEY[1], ...");
        index = (int)i;
    }
    const key_spec *k = NULL;
    for (int i = 0; i < pti_vehicle_key_count && !k; i++)
        if (strcmp(pti_vehicle_keys[i].path, key) == 0) k = &pti_vehicle_keys[i];
    if (!k) return pt_diag_fail(diag, PT_ERR_UNKNOWN_KEY, path, "unknown key", NULL);
    if (!isfinite(value)) return pt_diag_fail(diag, PT_ERR_NOT_FINITE, path, "must be a finite number", "finite");
    char *base = (char *)def;
    int is_list = k->type == KT_NUM_LIST || k->type == KT_INT_LIST;
    if ((index >= 0) != is_list) {
        return pt_diag_fail(diag, PT_ERR_TYPE, path,
                            is_list ? "a list key takes one element at a time" : "not a list: no [INDEX]",
                            is_list ? "KEY[INDEX]" : "the key alone");
    }
    if (is_list) {
        int count;
        memcpy(&count, base + k->count_offset, sizeof count);
        if (index >= count) return pt_diag_fail_value(diag, PT_ERR_SIZE, path, "index beyond the list", index, "an index the list has");
    }
    if (k->type == KT_NUM || k->type == KT_NUM_LIST) {
        double v = value * k->scale;
        memcpy(base + k->offset + (index > 0 ? (size_t)index * sizeof v : 0), &v, sizeof v);
        return PT_OK;
    }
    if (k->type == KT_INT || k->type == KT_INT_LIST) {
        if (value != floor(value) || fabs(value) > 1e6)
            return pt_diag_fail_value(diag, PT_ERR_TYPE, path, "expected a whole number", value, "an integer");
        int v = (int)value;
        memcpy(base + k->offset + (index > 0 ? (size_t)index * sizeof v : 0), &v, sizeof v);
        return PT_OK;
    }
    if (k->type == KT_ENUM) { /* a sweep's named choice: the index into the key's names */
        int count = 1;
        for (const char *c = k->enum_names; *c; c++) count += *c == '|';
        if (value != floor(value) || value < 0 || value >= count)
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, path, "not the index of a choice", value, k->enum_names);
        int v = (int)value;
        memcpy(base + k->offset, &v, sizeof v);
        return PT_OK;
    }
    return pt_diag_fail(diag, PT_ERR_TYPE, path, "not a numeric key", "a number, whole-number, list or choice key");
}
