# sources.cmake - the sources of each library, listed per domain (included by the top-level
# CMakeLists.txt; tests/check_sources.py checks that every .c file under src/ and cli/ is listed).

set(PT_CORE_BASE_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/base/ode.c
  ${PROJECT_SOURCE_DIR}/src/core/base/series.c
  ${PROJECT_SOURCE_DIR}/src/core/base/status.c
  ${PROJECT_SOURCE_DIR}/src/core/base/table.c)
set(PT_CORE_CONSUMPTION_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/consumption/create.c
  ${PROJECT_SOURCE_DIR}/src/core/consumption/drive.c
  ${PROJECT_SOURCE_DIR}/src/core/consumption/fuel.c
  ${PROJECT_SOURCE_DIR}/src/core/consumption/shift.c)
set(PT_CORE_ELECTRIC_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/electric/electric.c)
set(PT_CORE_ENGINE_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/engine/correct.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/cycle.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/flywheel.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/kinematics.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/layout.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/map.c
  ${PROJECT_SOURCE_DIR}/src/core/engine/pressure.c)
set(PT_CORE_FASTSIM_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/fastsim/fastsim_label.c
  ${PROJECT_SOURCE_DIR}/src/core/fastsim/fastsim_model.c
  ${PROJECT_SOURCE_DIR}/src/core/fastsim/fastsim_run.c)
set(PT_CORE_PERF_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/perf/analysis.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/closed_forms.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/coastdown.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/dp5.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/road.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/sim.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/torque.c
  ${PROJECT_SOURCE_DIR}/src/core/perf/tyre.c)
set(PT_CORE_VEHICLE_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/vehicle/model.c
  ${PROJECT_SOURCE_DIR}/src/core/vehicle/vehicle_def.c)
set(PT_CORE_SOURCES ${PT_CORE_BASE_SOURCES} ${PT_CORE_CONSUMPTION_SOURCES} ${PT_CORE_ELECTRIC_SOURCES} ${PT_CORE_ENGINE_SOURCES} ${PT_CORE_FASTSIM_SOURCES} ${PT_CORE_PERF_SOURCES} ${PT_CORE_VEHICLE_SOURCES})

set(PT_IO_SOURCES
  ${PROJECT_SOURCE_DIR}/src/io/csv.c
  ${PROJECT_SOURCE_DIR}/src/io/cycles.c
  ${PROJECT_SOURCE_DIR}/src/io/fastsim_import.c
  ${PROJECT_SOURCE_DIR}/src/io/fileio.c
  ${PROJECT_SOURCE_DIR}/src/io/maps.c
  ${PROJECT_SOURCE_DIR}/src/io/outset.c
  ${PROJECT_SOURCE_DIR}/src/io/plot.c
  ${PROJECT_SOURCE_DIR}/src/io/vehicle_schema.c
  ${PROJECT_SOURCE_DIR}/src/io/vehicle_yaml.c)

set(PT_CLI_SOURCES
  ${PROJECT_SOURCE_DIR}/cli/cmd_check.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_coastdown.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_cycle.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_engine.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_fastsim.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_format.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_import.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_perf.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_roadload.c
  ${PROJECT_SOURCE_DIR}/cli/cmd_run.c
  ${PROJECT_SOURCE_DIR}/cli/common.c
  ${PROJECT_SOURCE_DIR}/cli/main.c
  ${PROJECT_SOURCE_DIR}/cli/run_fastsim.c)
