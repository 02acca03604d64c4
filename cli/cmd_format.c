/* cmd_format.c - `ptsim format`: the reference of the vehicle file format, from the schema (which
 * the def tables generate, so the default printed is the default loaded). */
#include "cli.h"
#include "commands.h"

#include <string.h>

int cmd_format(int argc, char **argv)
{
    static const cli_command_info info = {"format", "[--json]",
                                          "List every key of the YAML vehicle format: meaning; unit; default; allowed range.",
                                          "docs/vehicle-format.md explains the format with a complete example.", 0, 0};
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, NULL, 0, CLI_NO_OUT | CLI_NO_SET, &c);
    if (rc) return rc;
    pt_vehicle_key_info ki;
    if (c.json) {
        cJSON *o = cJSON_CreateObject();
        cJSON *keys = cJSON_AddArrayToObject(o, "keys");
        for (int i = 0; pt_io_vehicle_key(i, &ki); i++) {
            cJSON *k = cJSON_CreateObject();
            cJSON_AddStringToObject(k, "key", ki.path);
            cJSON_AddStringToObject(k, "doc", ki.doc);
            cJSON_AddStringToObject(k, "meaning", ki.meaning);
            cJSON_AddStringToObject(k, "unit", ki.unit);
            cJSON_AddStringToObject(k, "default", ki.default_text);
            cJSON_AddStringToObject(k, "range", ki.range);
            if (ki.choices) cJSON_AddStringToObject(k, "choices", ki.choices);
            cJSON_AddBoolToObject(k, "required", ki.required != 0);
            cJSON_AddItemToArray(keys, k);
        }
        return cli_print_json(o);
    }
    for (int i = 0; pt_io_vehicle_key(i, &ki); i++) printf("%-44s %s\n", ki.path, ki.doc);
    return CLI_OK;
}
