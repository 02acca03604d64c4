# sources.cmake - the sources of each library, listed per domain (included by the top-level
# CMakeLists.txt; tests/check_sources.py checks that every .c file under src/ and cli/ is listed).

set(PT_CORE_BASE_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/base/alloc.c
  ${PROJECT_SOURCE_DIR}/src/core/base/def_check.c
  ${PROJECT_SOURCE_DIR}/src/core/base/lapack_lazy.c
  ${PROJECT_SOURCE_DIR}/src/core/base/ode.c
  ${PROJECT_SOURCE_DIR}/src/core/base/ode_dp5.c
  ${PROJECT_SOURCE_DIR}/src/core/base/optimize.c
  ${PROJECT_SOURCE_DIR}/src/core/base/series.c
  ${PROJECT_SOURCE_DIR}/src/core/base/status.c
  ${PROJECT_SOURCE_DIR}/src/core/base/table.c)
set(PT_CORE_CONSUMPTION_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/consumption/create.c
  ${PROJECT_SOURCE_DIR}/src/core/consumption/drive.c
  ${PROJECT_SOURCE_DIR}/src/core/consumption/fuel.c
  ${PROJECT_SOURCE_DIR}/src/core/consumption/shift.c)
set(PT_CORE_BONDGRAPH_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/bondgraph/analysis.c
  ${PROJECT_SOURCE_DIR}/src/core/bondgraph/causality.c
  ${PROJECT_SOURCE_DIR}/src/core/bondgraph/graph.c
  ${PROJECT_SOURCE_DIR}/src/core/bondgraph/law.c
  ${PROJECT_SOURCE_DIR}/src/core/bondgraph/model.c
  ${PROJECT_SOURCE_DIR}/src/core/bondgraph/sim.c)
set(PT_CORE_COMPONENTS_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/components/battery.c
  ${PROJECT_SOURCE_DIR}/src/core/components/clutch.c
  ${PROJECT_SOURCE_DIR}/src/core/components/converter.c
  ${PROJECT_SOURCE_DIR}/src/core/components/driveline.c
  ${PROJECT_SOURCE_DIR}/src/core/components/engine.c
  ${PROJECT_SOURCE_DIR}/src/core/components/inertia.c
  ${PROJECT_SOURCE_DIR}/src/core/components/machine.c
  ${PROJECT_SOURCE_DIR}/src/core/components/schedule.c)
set(PT_CORE_DP_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/dp/dp_hev.c
  ${PROJECT_SOURCE_DIR}/src/core/dp/dp_solve.c)
set(PT_CORE_ENGINE_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/engine/correct.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/cycle.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/engine_def.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/flywheel.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/kinematics.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/layout.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/map.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/pressure.c)
set(PT_CORE_FASTSIM_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/fastsim/fastsim_label.c
  ${PROJECT_SOURCE_DIR}/src/core/fastsim/fastsim_model.c
  ${PROJECT_SOURCE_DIR}/src/core/fastsim/fastsim_run.c)
# chapter 7: hybrids (the step, the controllers, the planetary)
set(PT_CORE_HYBRID_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/hybrid/hybrid_control.c
  ${PROJECT_SOURCE_DIR}/src/core/hybrid/hybrid_dp.c
  ${PROJECT_SOURCE_DIR}/src/core/hybrid/hybrid_step.c
  ${PROJECT_SOURCE_DIR}/src/core/hybrid/planetary.c)
set(PT_CORE_MECHANICS_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/mechanics/linalg.c
  ${PROJECT_SOURCE_DIR}/src/core/mechanics/model.c
  ${PROJECT_SOURCE_DIR}/src/core/mechanics/net.c
  ${PROJECT_SOURCE_DIR}/src/core/mechanics/signal.c
  ${PROJECT_SOURCE_DIR}/src/core/mechanics/sim.c)
set(PT_CORE_PERF_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/perf/analysis.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/closed_forms.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/coastdown.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/road.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/sim.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/tyre.c)
# chapter 4: ratio design, gear sets, clutches, shifts
set(PT_CORE_TRANSMISSION_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/transmission/gears_design.c
  ${PROJECT_SOURCE_DIR}/src/core/transmission/gears_epicyclic.c
  ${PROJECT_SOURCE_DIR}/src/core/transmission/gears_teeth.c
  ${PROJECT_SOURCE_DIR}/src/core/transmission/clutch_capacity.c
  ${PROJECT_SOURCE_DIR}/src/core/transmission/clutch_engage.c
  ${PROJECT_SOURCE_DIR}/src/core/transmission/clutch_spring.c
  ${PROJECT_SOURCE_DIR}/src/core/transmission/shift_net.c
  ${PROJECT_SOURCE_DIR}/src/core/transmission/shift_run.c)
set(PT_CORE_VEHICLE_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/vehicle/model.c
  ${PROJECT_SOURCE_DIR}/src/core/vehicle/vehicle_def.c)
set(PT_CORE_SOURCES ${PT_CORE_BASE_SOURCES} ${PT_CORE_BONDGRAPH_SOURCES} ${PT_CORE_COMPONENTS_SOURCES} ${PT_CORE_CONSUMPTION_SOURCES} ${PT_CORE_DP_SOURCES} ${PT_CORE_ENGINE_SOURCES} ${PT_CORE_FASTSIM_SOURCES} ${PT_CORE_HYBRID_SOURCES} ${PT_CORE_MECHANICS_SOURCES} ${PT_CORE_PERF_SOURCES} ${PT_CORE_TRANSMISSION_SOURCES} ${PT_CORE_VEHICLE_SOURCES})
# chapter 6: driveline dynamics from the vehicle file (bond graphs), mode shapes
list(APPEND PT_CORE_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/bondgraph/driveline.c
  ${PROJECT_SOURCE_DIR}/src/core/bondgraph/lsim.c
  ${PROJECT_SOURCE_DIR}/src/core/bondgraph/modes.c)

set(PT_IO_SOURCES
  ${PROJECT_SOURCE_DIR}/src/io/bondgraph_dot.c
  ${PROJECT_SOURCE_DIR}/src/io/bondgraph_yaml.c
  ${PROJECT_SOURCE_DIR}/src/io/csv.c
  ${PROJECT_SOURCE_DIR}/src/io/cycles.c
  ${PROJECT_SOURCE_DIR}/src/io/dp_hev_io.c
  ${PROJECT_SOURCE_DIR}/src/io/fastsim_import.c
  ${PROJECT_SOURCE_DIR}/src/io/fileio.c
  ${PROJECT_SOURCE_DIR}/src/io/gearset_yaml.c
  ${PROJECT_SOURCE_DIR}/src/io/mechanics_yaml.c
  ${PROJECT_SOURCE_DIR}/src/io/mechanics_write.c
  ${PROJECT_SOURCE_DIR}/src/io/maps.c
  ${PROJECT_SOURCE_DIR}/src/io/outset.c
  ${PROJECT_SOURCE_DIR}/src/io/plot.c
  ${PROJECT_SOURCE_DIR}/src/io/plplot_lazy.c
  ${PROJECT_SOURCE_DIR}/src/io/sweep_spec.c
  ${PROJECT_SOURCE_DIR}/src/io/vehicle_schema.c
  ${PROJECT_SOURCE_DIR}/src/io/vehicle_set.c
  ${PROJECT_SOURCE_DIR}/src/io/vehicle_yaml.c)

set(PT_CLI_SOURCES
  ${PROJECT_SOURCE_DIR}/cli/cmd_battery.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_bondgraph.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_check.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_clutch.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_coastdown.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_cycle.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_engine.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_fastsim.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_format.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_gears.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_hybrid.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_hybrid_own.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_import.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_mechanics.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_optimize.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_perf.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_roadload.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_shift.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_sweep.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_run.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_tyre.c
  ${PROJECT_SOURCE_DIR}/cli/common.c
  ${PROJECT_SOURCE_DIR}/cli/main.c
  ${PROJECT_SOURCE_DIR}/cli/run_fastsim.c)
# ptsim driveline (chapter 6)
list(APPEND PT_CLI_SOURCES ${PROJECT_SOURCE_DIR}/cli/cmd_driveline.c)

# design studies (src/app): threads, SQLite, GSL designs, NLopt - kept out of the pure core
set(PT_APP_SOURCES
  ${PROJECT_SOURCE_DIR}/src/app/app_lazy.c
  ${PROJECT_SOURCE_DIR}/src/app/optimize.c
  ${PROJECT_SOURCE_DIR}/src/app/sweep.c
  ${PROJECT_SOURCE_DIR}/src/app/sweep_db.c)
# the MPI module ptsim loads only under mpirun / srun (docs/sweeps.md, "Clusters")
set(PT_MPI_MODULE_SOURCES ${PROJECT_SOURCE_DIR}/src/app/sweep_mpi.c)
# chapter 7: performance and sizing of electrified vehicles (ptsim perf on hybrids, ptsim hybrid size)
list(APPEND PT_CORE_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/perf/perf_hybrid.c
  ${PROJECT_SOURCE_DIR}/src/core/hybrid/sizing.c)
list(APPEND PT_APP_SOURCES ${PROJECT_SOURCE_DIR}/src/app/hybrid_size_opt.c)
list(APPEND PT_CLI_SOURCES ${PROJECT_SOURCE_DIR}/cli/cmd_hybrid_size.c)
# ptsim report: one HTML page of the analyses
list(APPEND PT_IO_SOURCES ${PROJECT_SOURCE_DIR}/src/io/report_html.c)
list(APPEND PT_CLI_SOURCES ${PROJECT_SOURCE_DIR}/cli/cmd_report.c)
