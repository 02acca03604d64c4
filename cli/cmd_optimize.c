/* cmd_optimize.c - `ptsim optimize SPEC.yaml`: the design of a sweep spec that minimises its
 * objective subject to its constraints (NLopt over the continuous parameters, a grid over the
 * discrete ones; src/app/optimize.c). This file prints the optimum, the constraints and which
 * are active, and the evaluation count. */
#include "cli.h"
#include "commands.h"
#include "pt/pt_sweep.h"

#include <string.h>

/* a constraint within this fraction of max(1, |limit|) of its limit is active: COBYLA stops
 * within xtol_rel (1e-6 by default) of the optimum, so a binding constraint ends closer than
 * this to its limit, and a slack one is normally farther */
#define ACTIVE_TOL 1e-3

int cmd_optimize(int argc, char **argv)
{
    static const cli_command_info info = {
        "optimize", "SPEC.yaml [--json] [--out DIR]",
        "Minimise an output of a sweep spec over its parameters, subject to limits on other outputs.",
        "The spec's optimize: section names the objective and the constraints ({output, max | min}).\n"
        "Ranges without steps are the continuous variables (NLopt COBYLA, or BOBYQA without constraints);\n"
        "lists and stepped ranges form a grid, each point one local optimisation. See docs/sweeps.md.",
        1, 1};
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, NULL, 0, CLI_NO_SET, &c);
    if (rc) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    pt_sweep_spec *spec;
    pt_sweep_base *base;
    rc = cli_sweep_load(c.positional[0], &spec, &base);
    if (rc) return rc;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_sweep_opt_result r;
    if (!spec->has_optimize) {
        rc = cli_usage_error("%s: optimize: missing (the objective and constraints to optimise; see docs/sweeps.md)",
                             c.positional[0]);
    } else if (pt_sweep_optimize(base, ACTIVE_TOL, &r, &diag) != PT_OK) {
        rc = cli_fail(&diag, CLI_RUN_FAILED);
    }
    if (rc == CLI_OK && (c.json || c.out_dir)) {
        cJSON *o = cJSON_CreateObject();
        cJSON *opt = cJSON_AddObjectToObject(o, "optimum");
        for (int j = 0; j < spec->n_params; j++) cli_json_number(opt, spec->params[j].path, r.feasible ? r.optimum[j] : (double)NAN);
        cJSON_AddStringToObject(o, "objective_output", spec->objective);
        cli_json_number(o, "objective", r.feasible ? r.objective : (double)NAN);
        cJSON_AddBoolToObject(o, "feasible", r.feasible);
        cJSON *cons = cJSON_AddArrayToObject(o, "constraints");
        for (int i = 0; i < spec->n_constraints; i++) {
            cJSON *k = cJSON_CreateObject();
            cJSON_AddStringToObject(k, "name", spec->constraints[i].output);
            cJSON_AddStringToObject(k, "kind", spec->constraints[i].upper ? "max" : "min");
            cli_json_number(k, "value", r.feasible ? r.constraint_value[i] : (double)NAN);
            cli_json_number(k, "limit", spec->constraints[i].limit);
            cJSON_AddBoolToObject(k, "active", r.feasible && r.constraint_active[i]);
            cJSON_AddItemToArray(cons, k);
        }
        cli_json_number(o, "evaluations", r.evaluations);
        cJSON_AddStringToObject(o, "algorithm", r.algorithm);
        rc = c.json ? cli_print_json(o) : cli_emit_json(o, &c);
    }
    if (rc == CLI_OK && !c.json) {
        printf("optimize                 %s (%s, %d evaluations)\n", cli_esc(c.positional[0]), r.algorithm, r.evaluations);
        if (!r.feasible) {
            printf("no design met the constraints\n");
        } else {
            for (int j = 0; j < spec->n_params; j++) printf("  %-36s %.10g\n", cli_esc(spec->params[j].path), r.optimum[j]);
            printf("objective                %s = %.10g\n", cli_esc(spec->objective), r.objective);
            for (int i = 0; i < spec->n_constraints; i++)
                printf("  %-36s %.10g (%s %.10g)%s\n", cli_esc(spec->constraints[i].output), r.constraint_value[i],
                       spec->constraints[i].upper ? "max" : "min", spec->constraints[i].limit, r.constraint_active[i] ? " active" : "");
        }
    }
    if (rc == CLI_OK && !r.feasible) rc = CLI_RUN_FAILED;
    pt_sweep_base_destroy(base);
    pt_sweep_spec_destroy(spec);
    return rc;
}
