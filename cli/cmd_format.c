/* cmd_format.c - `ptsim format`: the reference of the vehicle file format, from the schema (which
 * the def tables generate, so the default printed is the default loaded). */
#include "cli.h"
#include "commands.h"

#include <string.h>

#include "vehicle_schema.h"

int cmd_format(int argc, char **argv)
{
    static const cli_command_info info = {"format", "[--json]",
                                          "List every key of the YAML vehicle format: meaning; unit; default; allowed range.",
                                          "docs/vehicle-format.md explains the format with a complete example.", 0, 0};
    cli_common c;
    int rc = cli_parse(argc, argv, &info, NULL, 0, &c);
    if (rc) return rc;
    char doc[1024], dflt[160], range[160];
    if (c.json) {
        cJSON *o = cJSON_CreateObject();
        cJSON *keys = cJSON_AddArrayToObject(o, "keys");
        for (int i = 0; i < pt_vehicle_key_count; i++) {
            const key_spec *ks = &pt_vehicle_keys[i];
            cJSON *k = cJSON_CreateObject();
            pt_vehicle_key_doc(ks, doc, sizeof doc);
            pt_vehicle_key_default_text(ks, dflt, sizeof dflt);
            pt_vehicle_key_range_text(ks, range, sizeof range);
            cJSON_AddStringToObject(k, "key", ks->path);
            cJSON_AddStringToObject(k, "doc", doc);
            cJSON_AddStringToObject(k, "meaning", ks->meaning);
            cJSON_AddStringToObject(k, "unit", ks->unit);
            cJSON_AddStringToObject(k, "default", dflt);
            cJSON_AddStringToObject(k, "range", range);
            if (ks->enum_names) cJSON_AddStringToObject(k, "choices", ks->enum_names);
            cJSON_AddBoolToObject(k, "required", ks->required != 0);
            cJSON_AddItemToArray(keys, k);
        }
        return cli_print_json(o);
    }
    for (int i = 0; i < pt_vehicle_key_count; i++) {
        pt_vehicle_key_doc(&pt_vehicle_keys[i], doc, sizeof doc);
        printf("%-44s %s\n", pt_vehicle_keys[i].path, doc);
    }
    return CLI_OK;
}
