# A project that builds ptsim as a subproject (add_subdirectory) and links its library through
# the same target names as an installed package gives (ptsim::pt_io, ptsim::pt_core).
cmake_minimum_required(VERSION 3.25)
project(ptsim_subproject_check C)
set(PTSIM_BENCH OFF CACHE BOOL "" FORCE)
add_subdirectory(${PTSIM_DIR} ptsim)
add_executable(use_ptsim use_ptsim.c)
target_link_libraries(use_ptsim PRIVATE ptsim::pt_io)
