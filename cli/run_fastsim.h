/* run_fastsim.h - the `--model fastsim` run: FASTSim's 1-s model on a vehicle file.
 *
 * Used by `ptsim run VEHICLE.yaml --cycle C --model fastsim [--label]` (cli/cmd_run.c) and by
 * `ptsim fastsim run` (cli/cmd_fastsim.c).
 */
#ifndef PT_CLI_RUN_FASTSIM_H
#define PT_CLI_RUN_FASTSIM_H

#include "cli.h"
#include "pt/pt_fastsim.h"

/* Loads the vehicle (with c->sets), builds the fastsim model from its fastsim: section, runs the
 * cycle (a built-in name or a CSV file) and prints the result: one JSON object with c->json,
 * a summary otherwise; with c->out_dir a time-series CSV and plots. label = 1 adds the label
 * procedure (udds + hwfet, EPA adjustment, 55/45 combining).
 * Returns CLI_OK, CLI_BAD_INPUT (bad vehicle or cycle, a hybrid, no fastsim section; one message
 * on stderr) or CLI_RUN_FAILED (output could not be written). */
/* Builds the fastsim model from doc's fastsim: section with the model's own checks; on failure
 * reports one line at the offending key (vehicle_path when it has no place) and returns
 * CLI_BAD_INPUT (CLI_RUN_FAILED when out of memory). Used by the run and by `ptsim check`. */
int cli_fastsim_model(const pt_vehicle_doc *doc, const char *vehicle_path, pt_fastsim **out);

int cli_run_fastsim(const char *vehicle_path, const char *cycle_arg, const cli_common *c, int label);

#endif
