cmake_minimum_required(VERSION 3.25)
project(ptsim VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

option(PTSIM_WERROR "Treat warnings as errors" OFF)
option(PTSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PTSIM_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(PTSIM_BENCH "Build the benchmarks" ON)
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
# ABI version of the shared libraries: 0.MINOR while the major version is 0, then MAJOR
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(PTSIM_SOVERSION 0.${PROJECT_VERSION_MINOR})
else()
  set(PTSIM_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
endif()
find_package(PkgConfig REQUIRED)

pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
find_library(CSV_LIB csv REQUIRED)
find_path(CSV_INCLUDE csv.h REQUIRED)
find_library(LAPACKE_LIB lapacke REQUIRED)
find_path(LAPACKE_INCLUDE lapacke.h REQUIRED)
# The core binds LAPACKE on first use (src/core/base/lapack_lazy.c) by its soname, so that a
# process that solves no matrix never loads LAPACK and the BLAS behind it.
if(NOT PTSIM_LAPACKE_SONAME)
  file(REAL_PATH ${LAPACKE_LIB} _lapacke_real)
  get_filename_component(_lapacke_name ${_lapacke_real} NAME)
  string(REGEX REPLACE "^(.*\\.so\\.[0-9]+).*$" "\\1" _lapacke_soname ${_lapacke_name})
  set(PTSIM_LAPACKE_SONAME ${_lapacke_soname} CACHE STRING "soname of the LAPACKE library the core loads on first use")
endif()
# pt_io binds PLplot the same way when it draws its first figure (src/io/plplot_lazy.c).
if(NOT PTSIM_PLPLOT_SONAME)
  find_library(_plplot_lib NAMES plplot HINTS ${PLPLOT_LIBRARY_DIRS} REQUIRED)
  file(REAL_PATH ${_plplot_lib} _plplot_real)
  get_filename_component(_plplot_name ${_plplot_real} NAME)
  string(REGEX REPLACE "^(.*\\.so\\.[0-9]+).*$" "\\1" _plplot_soname ${_plplot_name})
  set(PTSIM_PLPLOT_SONAME ${_plplot_soname} CACHE STRING "soname of the PLplot library pt_io loads on first use")
endif()
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_library(MATH_LIB m REQUIRED)
find_package(Threads REQUIRED)  # the DP solver's worker threads (src/core/dp), the lazy bindings' pthread_once

set(PT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wvla -Wdouble-promotion -Wformat=2
    -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wwrite-strings -Wundef
    -Wno-format-truncation)  # truncating messages and paths to fixed buffers is deliberate
if(PTSIM_WERROR)
  list(APPEND PT_WARNINGS -Werror)
endif()
add_compile_options(-ffp-contract=off)
if(PTSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- embedded driving cycles -----------------------------------------------------------
add_executable(pt_embed_files tools/embed_files.c)
file(GLOB PT_CYCLE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/cycles/*.csv)
list(SORT PT_CYCLE_FILES)
set(PT_EMBED_ARGS)
foreach(f IN LISTS PT_CYCLE_FILES)
  get_filename_component(n ${f} NAME_WE)
  list(APPEND PT_EMBED_ARGS "${n}=${f}")
endforeach()
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/generated/embedded_cycles.c
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/generated
  COMMAND pt_embed_files ${PROJECT_BINARY_DIR}/generated/embedded_cycles.c ${PT_EMBED_ARGS}
  DEPENDS pt_embed_files ${PT_CYCLE_FILES}
  COMMENT "Embedding ${PROJECT_SOURCE_DIR}/data/cycles"
  VERBATIM)

# ---- sources, per domain (listed, not globbed: a new file is added here) -----------------
include(cmake/sources.cmake)

# Each library is compiled once into an object library with hidden visibility: only what the
# public headers mark PT_API (include/pt/pt_export.h) is exported from the shared library. The
# same objects also make a static archive, pt_*_internal, through which the tests and
# benchmarks reach internal functions (never installed).
function(pt_library name output objects)
  add_library(${name} $<TARGET_OBJECTS:${objects}>)
  add_library(ptsim::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME ${output} VERSION ${PROJECT_VERSION}
    SOVERSION ${PTSIM_SOVERSION} C_VISIBILITY_PRESET hidden)
  add_library(${name}_internal STATIC EXCLUDE_FROM_ALL $<TARGET_OBJECTS:${objects}>)
  target_include_directories(${name}_internal PUBLIC ${PROJECT_SOURCE_DIR}/include)
  set_target_properties(${name}_internal PROPERTIES OUTPUT_NAME ${output}_internal)
endfunction()

# ---- pt_core: pure numerics ------------------------------------------------------------
add_library(pt_core_objects OBJECT ${PT_CORE_SOURCES})
target_include_directories(pt_core_objects PRIVATE ${PROJECT_SOURCE_DIR}/include ${LAPACKE_INCLUDE})
target_compile_options(pt_core_objects PRIVATE ${PT_WARNINGS})
target_compile_definitions(pt_core_objects PRIVATE PT_BUILDING_LIBRARY
  PTI_LAPACKE_SONAME="${PTSIM_LAPACKE_SONAME}")
set_target_properties(pt_core_objects PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_link_libraries(pt_core_objects PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial
  SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense PkgConfig::NLOPT)
pt_library(pt_core ptsim_core pt_core_objects)
foreach(t pt_core pt_core_internal)
  target_link_libraries(${t} PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
    SUNDIALS::sunlinsoldense PkgConfig::NLOPT Threads::Threads ${CMAKE_DL_LIBS} PUBLIC ${MATH_LIB})
endforeach()

# ---- pt_io: files and formats ----------------------------------------------------------
add_library(pt_io_objects OBJECT ${PT_IO_SOURCES} ${PROJECT_BINARY_DIR}/generated/embedded_cycles.c)
target_include_directories(pt_io_objects PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src/io
  ${CSV_INCLUDE})
target_compile_options(pt_io_objects PRIVATE ${PT_WARNINGS})
target_compile_definitions(pt_io_objects PRIVATE PT_BUILDING_LIBRARY PTI_PLPLOT_SONAME="${PTSIM_PLPLOT_SONAME}")
set_source_files_properties(${PROJECT_BINARY_DIR}/generated/embedded_cycles.c PROPERTIES COMPILE_OPTIONS "-w")
set_target_properties(pt_io_objects PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_link_libraries(pt_io_objects PRIVATE PkgConfig::YAML PkgConfig::CJSON)
target_include_directories(pt_io_objects PRIVATE ${PLPLOT_INCLUDE_DIRS})
pt_library(pt_io ptsim_io pt_io_objects)
target_link_libraries(pt_io PUBLIC pt_core PRIVATE PkgConfig::YAML PkgConfig::CJSON ${CSV_LIB} Threads::Threads
  ${CMAKE_DL_LIBS})
target_link_libraries(pt_io_internal PUBLIC pt_core_internal PRIVATE PkgConfig::YAML PkgConfig::CJSON
  ${CSV_LIB} Threads::Threads ${CMAKE_DL_LIBS})

# ---- pt_app: design studies (sweeps into SQLite over threads, designs from GSL, NLopt) -----
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
find_package(Threads REQUIRED)
add_library(pt_app_objects OBJECT ${PT_APP_SOURCES})
target_include_directories(pt_app_objects PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src/app)
target_compile_options(pt_app_objects PRIVATE ${PT_WARNINGS})
# SQLite and GSL are bound on first use (src/app/app_lazy.c), by soname: an ordinary ptsim start
# loads neither
foreach(_lib SQLITE3 GSL)
  if(NOT PTSIM_${_lib}_SONAME)
    string(TOLOWER ${_lib} _name)
    find_library(_${_lib}_path NAMES ${_name} HINTS ${${_lib}_LIBRARY_DIRS} REQUIRED)
    file(REAL_PATH ${_${_lib}_path} _real)
    get_filename_component(_real_name ${_real} NAME)
    string(REGEX REPLACE "^(.*\\.so\\.[0-9]+).*$" "\\1" _soname ${_real_name})
    set(PTSIM_${_lib}_SONAME ${_soname} CACHE STRING "soname of the ${_lib} library pt_app loads on first use")
  endif()
endforeach()
target_compile_definitions(pt_app_objects PRIVATE PT_BUILDING_LIBRARY PTI_SQLITE_SONAME="${PTSIM_SQLITE3_SONAME}"
  PTI_GSL_SONAME="${PTSIM_GSL_SONAME}")
target_include_directories(pt_app_objects PRIVATE ${SQLITE3_INCLUDE_DIRS} ${GSL_INCLUDE_DIRS})
set_target_properties(pt_app_objects PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_link_libraries(pt_app_objects PRIVATE PkgConfig::NLOPT)
pt_library(pt_app ptsim_app pt_app_objects)
target_link_libraries(pt_app PUBLIC pt_io PRIVATE PkgConfig::NLOPT Threads::Threads ${CMAKE_DL_LIBS})
target_link_libraries(pt_app_internal PUBLIC pt_io_internal PRIVATE PkgConfig::NLOPT Threads::Threads
  ${CMAKE_DL_LIBS})
# the MPI module: a plugin ptsim dlopens only when started by mpirun or srun, so that the
# ordinary start-up does not load Open MPI (src/app/sweep_mpi.c)
find_package(MPI REQUIRED COMPONENTS C)
add_library(ptsim_mpi MODULE ${PT_MPI_MODULE_SOURCES})
target_include_directories(ptsim_mpi PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(ptsim_mpi PRIVATE ${PT_WARNINGS})
set_target_properties(ptsim_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(ptsim_mpi PRIVATE MPI::MPI_C)

# ---- ptsim: the command line -----------------------------------------------------------
add_executable(ptsim ${PT_CLI_SOURCES})
target_include_directories(ptsim PRIVATE ${PROJECT_SOURCE_DIR}/cli)
target_compile_options(ptsim PRIVATE ${PT_WARNINGS})
target_compile_definitions(ptsim PRIVATE PTSIM_VERSION="${PROJECT_VERSION}"
  PTSIM_INSTALL_LIBDIR="${CMAKE_INSTALL_FULL_LIBDIR}")
# The command line takes the libraries' code from the static archives (the same objects as the
# shared libraries): a start then maps no libptsim_*.so and resolves no symbol across them, about
# 1.5 ms of every start on the reference machine (bench/RESULTS.md). Programs of users link the
# shared libraries as before; PTSIM_CLI_SHARED=ON links ptsim against them too.
option(PTSIM_CLI_SHARED "Link the ptsim executable against the shared libptsim_* libraries" OFF)
if(PTSIM_CLI_SHARED)
  target_link_libraries(ptsim PRIVATE pt_app pt_io pt_core PkgConfig::CJSON ${CMAKE_DL_LIBS})
else()
  target_link_libraries(ptsim PRIVATE pt_app_internal pt_io_internal pt_core_internal PkgConfig::CJSON
    ${CMAKE_DL_LIBS})
endif()
add_dependencies(ptsim ptsim_mpi)

# ---- the Python package (python/; docs/python.md) ---------------------------------------
if(PROJECT_IS_TOP_LEVEL)
  add_subdirectory(python)
endif()

# ---- tests, fuzzers, benchmarks, examples (only when ptsim is the top-level project) ------
if(PROJECT_IS_TOP_LEVEL AND BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(PROJECT_IS_TOP_LEVEL AND PTSIM_BENCH)
  add_subdirectory(bench)
endif()

# ---- install: library, headers, pkg-config, CMake package ------------------------------
install(TARGETS pt_core pt_io pt_app EXPORT ptsimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ptsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ptsim_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/pt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ptsim)
install(EXPORT ptsimTargets NAMESPACE ptsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ptsim)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/ptsimConfig.cmake.in ${PROJECT_BINARY_DIR}/ptsimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ptsim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ptsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ptsimConfig.cmake ${PROJECT_BINARY_DIR}/ptsimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ptsim)
configure_file(cmake/ptsim.pc.in ${PROJECT_BINARY_DIR}/ptsim.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/ptsim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
