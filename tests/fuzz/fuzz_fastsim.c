/* fuzz_fastsim.c - libFuzzer target for the FASTSim vehicle database importer
 * (pt_io_fastsim_db_parse, pt_io_fastsim_db_vehicle, pt_io_fastsim_vehicle_yaml).
 *
 * Each input is parsed as a database; each of its first rows is converted into a vehicle. The
 * import promises a vehicle file that ptsim accepts, or an error naming the row: so a converted
 * row's YAML must load again (pt_io_vehicle_parse) and build a model. Every failure must leave
 * a diagnostic that formats to one line.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "pt/pt_io.h"
#include "pt/pt_vehicle.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_MAX_ROWS 8 /* rows converted per input: the row code is the same for every row */

static void check_diag(const pt_diag *diag)
{
    char line[1024];
    pt_io_format_diag(diag, line, sizeof line);
    if (!line[0] || strchr(line, '\n')) abort();
}

static void reload(const pt_strbuf *yaml)
{
    pt_vehicle_doc *doc = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_io_vehicle_parse(yaml->data, yaml->len, "imported.yaml", ".", NULL, &doc, &diag) != PT_OK) {
        if (diag.status == PT_ERR_NO_MEMORY) return;
        abort(); /* the importer wrote a file that ptsim refuses */
    }
    pt_model *model = NULL;
    pt_diag_clear(&diag);
    if (pt_vehicle_doc_model(doc, &model, &diag) == PT_OK)
        pt_model_destroy(model);
    else if (diag.status != PT_ERR_NO_MEMORY)
        abort();
    pt_vehicle_doc_destroy(doc);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pt_fastsim_db *db = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    if (pt_io_fastsim_db_parse((const char *)data, size, "fuzz.csv", &db, &diag) != PT_OK) {
        if (db) abort();
        check_diag(&diag);
        return 0;
    }
    int n = pt_fastsim_db_count(db);
    if (n < 1) abort();
    for (int r = 0; r < n && r < FUZZ_MAX_ROWS; r++) {
        if (pt_fastsim_db_find(db, pt_fastsim_db_id(db, r)) > r) abort(); /* the first row of its id */
        if (!pt_fastsim_db_name(db, r)) abort();
        pt_vehicle_def d;
        pt_fastsim_import_info info;
        pt_diag_clear(&diag);
        if (pt_io_fastsim_db_vehicle(db, r, &d, &info, &diag) != PT_OK) {
            check_diag(&diag);
            continue;
        }
        pt_strbuf sb;
        pt_strbuf_init(&sb);
        if (pt_io_fastsim_vehicle_yaml(&d, &info, "fuzz.csv", &sb) == PT_OK && !sb.failed) reload(&sb);
        pt_strbuf_free(&sb);
    }
    pt_fastsim_db_destroy(db);
    return 0;
}
