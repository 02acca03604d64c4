# The Python package's tests (pytest, tests/python/test_*.py): run with the interpreter the
# extension was built for (python/CMakeLists.txt), the build's package first on PYTHONPATH.
if(NOT TARGET ptsim_python)
  message(STATUS "python tests left out: the Python package is not built")
  return()
endif()
execute_process(COMMAND ${PTSIM_PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
if(_no_pytest)
  message(STATUS "python tests left out: ${PTSIM_PYTHON_EXECUTABLE} has no pytest (install python3-pytest)")
  return()
endif()
set(_py_env "PYTHONPATH=${PTSIM_PYTHON_DIR}" "PTSIM_BIN=$<TARGET_FILE:ptsim>" "PTSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "PYTHONDONTWRITEBYTECODE=1")
if(PTSIM_SANITIZE)
  # the sanitized libraries inside an interpreter that is not: the ASan runtime must be loaded
  # first, and the interpreter's own allocations (never freed at exit) are not leaks of ours
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _asan
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND _py_env "LD_PRELOAD=${_asan}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
add_test(NAME python.pytest COMMAND ${PTSIM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
  ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT "${_py_env}")
