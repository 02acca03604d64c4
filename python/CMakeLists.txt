# The Python package (python/ptsim): the C extension _ptsim built against this tree's shared
# libraries, laid out with the package's Python files in ${CMAKE_BINARY_DIR}/python/ptsim, so
# PYTHONPATH=${CMAKE_BINARY_DIR}/python imports it (tests/python, bench/bench_python.py).
# pip builds the same extension through python/setup.py (docs/python.md).
#
# The interpreter must have NumPy: `python3` on PATH may be another installation than the
# system's, so /usr/bin/python3 is preferred when it exists (Python_EXECUTABLE overrides it).
# FindPython (prefix Python_) is independent of the Python3_ interpreter the other tests use.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python_NumPy_FOUND OR NOT Python_Development.Module_FOUND)
  message(STATUS "Python with NumPy and its headers not found: the Python package is not built "
                 "(install python3-dev and python3-numpy)")
  return()
endif()
set(PTSIM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
# the pure-Python layer next to the extension, copied again whenever it changes
add_custom_command(OUTPUT ${PTSIM_PYTHON_DIR}/ptsim/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/ptsim/__init__.py ${PTSIM_PYTHON_DIR}/ptsim/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ptsim/__init__.py VERBATIM)
Python_add_library(ptsim_python MODULE WITH_SOABI ptsim/_ptsim.c ${PTSIM_PYTHON_DIR}/ptsim/__init__.py)
target_include_directories(ptsim_python PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ptsim_python PRIVATE pt_io pt_core Python::NumPy)
target_compile_options(ptsim_python PRIVATE ${PT_WARNINGS})
set_target_properties(ptsim_python PROPERTIES OUTPUT_NAME _ptsim
  LIBRARY_OUTPUT_DIRECTORY ${PTSIM_PYTHON_DIR}/ptsim
  BUILD_RPATH ${PROJECT_BINARY_DIR} C_VISIBILITY_PRESET hidden)
set(PTSIM_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter the Python package is built for")
