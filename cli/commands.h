/* commands.h - the subcommands: a prototype each, and one line each in the list (name, function,
 * summary). A new command adds its prototype, its list line, and its file cli/cmd_NAME.c. */
#ifndef PT_CLI_COMMANDS_H
#define PT_CLI_COMMANDS_H

int cmd_check(int argc, char **argv);
int cmd_cycle(int argc, char **argv);
int cmd_format(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_perf(int argc, char **argv);
int cmd_roadload(int argc, char **argv);
int cmd_coastdown(int argc, char **argv);
int cmd_import(int argc, char **argv);
int cmd_fastsim(int argc, char **argv);
int cmd_engine(int argc, char **argv);
int cmd_tyre(int argc, char **argv);
int cmd_battery(int argc, char **argv);
int cmd_mechanics(int argc, char **argv);
int cmd_gears(int argc, char **argv);
int cmd_clutch(int argc, char **argv);
int cmd_shift(int argc, char **argv);
int cmd_bondgraph(int argc, char **argv);
int cmd_hybrid(int argc, char **argv);
int cmd_driveline(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_optimize(int argc, char **argv);
int cmd_report(int argc, char **argv);
/* loads a sweep spec and its base (cli/cmd_sweep.c); reports and returns CLI_BAD_INPUT */
struct pt_sweep_spec;
struct pt_sweep_base;
int cli_sweep_load(const char *spec_path, struct pt_sweep_spec **spec, struct pt_sweep_base **base);
/* `ptsim hybrid size` (cli/cmd_hybrid_size.c), a row of cmd_hybrid.c's subcommand table */
int hybrid_size(int argc, char **argv);

#define PT_CLI_COMMANDS                                                                         \
    PT_CLI_COMMAND("check", cmd_check, "validate a vehicle file and describe the vehicle")      \
    PT_CLI_COMMAND("cycle", cmd_cycle, "driving cycles: list, stats")                           \
    PT_CLI_COMMAND("format", cmd_format, "list every key of the vehicle file format") \
    PT_CLI_COMMAND("run", cmd_run, "fuel and energy use over a driving cycle") \
    PT_CLI_COMMAND("perf", cmd_perf, "acceleration, top speed, gradeability, energy audit") \
    PT_CLI_COMMAND("roadload", cmd_roadload, "resistive forces and power, traction diagram") \
    PT_CLI_COMMAND("coastdown", cmd_coastdown, "coast-down simulation and A, B, C fit") \
    PT_CLI_COMMAND("import", cmd_import, "import vehicles from other tools (FASTSim database rows)") \
    PT_CLI_COMMAND("fastsim", cmd_fastsim, "FASTSim 1-s model: run one vehicle, batch a database") \
    PT_CLI_COMMAND("engine", cmd_engine, "engine chapter: cycles, kinematics, torque, flywheel, balance, maps, corrections") \
    PT_CLI_COMMAND("tyre", cmd_tyre, "tyre model: Magic Formula force and peak, wheel slip") \
    PT_CLI_COMMAND("battery", cmd_battery, "Rint battery: current, voltage, efficiency at a power; SOC change") \
    PT_CLI_COMMAND("mechanics", cmd_mechanics, "lumped mechanics: clutches, gears, backlash from a model file") \
    PT_CLI_COMMAND("gears", cmd_gears, "gear-ratio design, tooth numbers, planetary and compound gear sets") \
    PT_CLI_COMMAND("clutch", cmd_clutch, "dry clutch: torque capacity, diaphragm spring, engagement at a launch") \
    PT_CLI_COMMAND("shift", cmd_shift, "one gear shift of an AT, AMT or DCT: duration, torque hole, clutch energy, jerk") \
    PT_CLI_COMMAND("bondgraph", cmd_bondgraph, "bond graphs: causality, state equations, eigenvalues, frequency response") \
    PT_CLI_COMMAND("hybrid", cmd_hybrid, "hybrids: DP optimum of reference problems, power-split device") \
    PT_CLI_COMMAND("driveline", cmd_driveline, "driveline dynamics of a vehicle: torsional modes, frequency response, tip-in") \
    PT_CLI_COMMAND("sweep", cmd_sweep, "design sweeps into SQLite: full factorial, Latin hypercube, Sobol; threads, MPI; Pareto") \
    PT_CLI_COMMAND("optimize", cmd_optimize, "minimise an output over parameters (NLopt) subject to constraints on others") \
    PT_CLI_COMMAND("report", cmd_report, "one self-contained HTML page: vehicle, performance, cycles, maps, traces")

#endif
