/* fuzz_mechanics_yaml.c - libFuzzer target for the mechanics model file reader
 * (pt_io_mech_parse).
 *
 * Each input is parsed as a whole model file; table files resolve against examples/mechanics/.
 * A failure must leave no document and a diagnostic that formats to one line; a success must
 * give outputs with names, and creating the model from it must succeed or fail cleanly (with
 * one line too). The model is not simulated: a fuzzed network may ask for any amount of time.
 * Crashes, leaks, hangs and sanitizer reports are the findings.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "pt/pt_io.h"
#include "pt/pt_mechanics.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#ifndef PT_SOURCE_DIR
#define PT_SOURCE_DIR "."
#endif

static void check_diag(const pt_diag *diag)
{
    char line[1024];
    pt_io_format_diag(diag, line, sizeof line);
    if (!line[0] || strchr(line, '\n')) abort(); /* a failure always says something, on one line */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > PT_IO_MAX_YAML_BYTES) return 0;
    pt_mech_doc *doc = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_io_mech_parse((const char *)data, size, "fuzz.yaml", PT_SOURCE_DIR "/examples/mechanics", &doc, &diag);
    if (st != PT_OK) {
        if (doc) abort(); /* no document on failure */
        check_diag(&diag);
        return 0;
    }
    for (int i = 0; i < pt_mech_doc_output_count(doc); i++)
        if (!pt_mech_doc_output_name(doc, i)) abort();
    pt_mech_model *model = NULL;
    pt_diag_clear(&diag);
    if (pt_mech_doc_model(doc, &model, &diag) == PT_OK)
        pt_mech_model_destroy(model);
    else
        check_diag(&diag);
    pt_mech_doc_destroy(doc);
    return 0;
}
