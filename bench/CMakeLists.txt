# Benchmarks: one executable per bench/bench_*.c, built by the `benchmarks` target and run by
# `make bench` (bench/run.sh). Never part of `make test`.
add_custom_target(benchmarks)
file(GLOB PT_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src IN LISTS PT_BENCHES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src} ${CMAKE_CURRENT_SOURCE_DIR}/benchutil.c)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src/core ${PROJECT_SOURCE_DIR}/src/io)
  target_compile_options(${name} PRIVATE ${PT_WARNINGS})
  target_compile_definitions(${name} PRIVATE PT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE pt_app pt_io pt_core)
  add_dependencies(benchmarks ${name})
endforeach()
# the start-up benchmark times the ptsim built beside it
target_compile_definitions(bench_startup PRIVATE PTSIM_EXE="$<TARGET_FILE:ptsim>")
add_dependencies(bench_startup ptsim)
