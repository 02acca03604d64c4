# run.cmake - configures, builds and runs tests/build/subproject against this source tree
# (cmake -DSRC=... -DPTSIM_DIR=... -DOUT=... -DGENERATOR=... -P run.cmake).
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC} -B ${OUT} -G ${GENERATOR} -DPTSIM_DIR=${PTSIM_DIR}
  -DCMAKE_BUILD_TYPE=Release RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configure as a subproject failed")
endif()
include(ProcessorCount)
ProcessorCount(n)
execute_process(COMMAND ${CMAKE_COMMAND} --build ${OUT} --target use_ptsim -j ${n} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "build as a subproject failed")
endif()
execute_process(COMMAND ${OUT}/use_ptsim RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the program linked to the subproject failed")
endif()
