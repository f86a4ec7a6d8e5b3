# Configures examples/ on its own against the installed prefix, builds every example, runs
# minimal_track on two frames, and checks that it loaded the installed library.
set(_flags "")
if(CONSUMER_FLAGS)
  set(_flags "-DCMAKE_CXX_FLAGS=${CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_FLAGS}")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -S ${EXAMPLES_SOURCE} -B ${EXAMPLES_BINARY} -DCMAKE_BUILD_TYPE=Release
          -DCMAKE_PREFIX_PATH=${PREFIX} ${_flags}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "examples: configure against ${PREFIX} failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${EXAMPLES_BINARY} -j2 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "examples: build against ${PREFIX} failed (${rc})")
endif()
execute_process(COMMAND ${EXAMPLES_BINARY}/minimal_track 2 RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "examples: minimal_track failed (${rc})")
endif()
execute_process(COMMAND ldd ${EXAMPLES_BINARY}/minimal_track OUTPUT_VARIABLE deps)
string(FIND "${deps}" "${PREFIX}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "examples: minimal_track does not load libhotrack from ${PREFIX}:\n${deps}")
endif()
