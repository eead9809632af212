# Installs the build into a scratch prefix, then configures, builds and runs the
# downstream project against it. Arguments: BUILD_DIR, SOURCE_DIR, WORK_DIR, LAUNCHER.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()
step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
# Through the build's compiler launcher (ccache: a rerun compiles nothing anew), both
# programs at once.
step(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
     "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
step(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)
step(${WORK_DIR}/build/downstream)
if(EXISTS ${WORK_DIR}/build/downstream_report)
  step(${WORK_DIR}/build/downstream_report)
endif()
message(STATUS "downstream project built and ran against ${prefix}")
