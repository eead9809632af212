cmake_policy(VERSION 3.22)
# Builds a part of cablelash on its own, as a user who has only some dependencies would,
# and proves it: the project is configured with the other packages hidden
# (CMAKE_DISABLE_FIND_PACKAGE_*), only the expected modules are built, their unit tests
# pass, and no object file of the build read a header of a hidden package.
# Arguments: SOURCE_DIR, WORK_DIR, MODULES (built, ';'-separated), HIDE (packages),
# FORBIDDEN (header path fragments, e.g. /usr/include/ceres), GENERATOR, LAUNCHER, and
# CONFIGURE_ONLY (ON: stop after checking the configure step's module summary; the quick
# lane's modules.configure.* run this, the deep lane's modules.identify_without_sundials
# the whole build).
file(REMOVE_RECURSE ${WORK_DIR})
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

set(hide_args)
foreach(p IN LISTS HIDE)
  list(APPEND hide_args -DCMAKE_DISABLE_FIND_PACKAGE_${p}=ON)
endforeach()
step(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
     -DCABLELASH_REQUIRE_ALL=OFF -DCABLELASH_BUILD_BENCH=OFF "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}" ${hide_args})
string(REGEX MATCH "cablelash modules: [^\n]*" summary "${step_output}")
message(STATUS "${summary}")
# The configure step turned on exactly the expected modules, and not the command.
foreach(m io identify plant eval plot report)
  set(want "OFF|0|FALSE")
  set(word off)
  if(m IN_LIST MODULES)
    set(want "ON|1|TRUE")
    set(word on)
  endif()
  if(NOT summary MATCHES " ${m}=(${want})( |$)")
    message(FATAL_ERROR "with ${HIDE} hidden, module ${m} should be ${word}: ${summary}")
  endif()
endforeach()
if(NOT summary MATCHES " app=(OFF|0|FALSE)")
  message(FATAL_ERROR "with ${HIDE} hidden, the cablelash command should not be configured: ${summary}")
endif()
if(CONFIGURE_ONLY)
  file(REMOVE_RECURSE ${WORK_DIR})
  return()
endif()
step(${CMAKE_COMMAND} --build ${WORK_DIR} -j2)

# Exactly the expected module libraries exist.
foreach(m core io identify plant eval plot report)
  file(GLOB lib "${WORK_DIR}/lib/${m}/libcablelash_${m}.*")
  if(m IN_LIST MODULES AND NOT lib)
    message(FATAL_ERROR "module ${m} was expected but not built")
  elseif(NOT m IN_LIST MODULES AND lib)
    message(FATAL_ERROR "module ${m} was built although its dependencies were hidden: ${lib}")
  endif()
endforeach()
if(EXISTS ${WORK_DIR}/bin/cablelash)
  message(FATAL_ERROR "the cablelash command was built without all its modules")
endif()

# No object read a header of a hidden package (ninja records every header it read).
step(ninja -C ${WORK_DIR} -t deps)
foreach(f IN LISTS FORBIDDEN)
  string(FIND "${step_output}" "${f}" at)
  if(NOT at EQUAL -1)
    string(SUBSTRING "${step_output}" ${at} 120 around)
    message(FATAL_ERROR "a header of a hidden package was read: ${around}")
  endif()
endforeach()

step(ctest --test-dir ${WORK_DIR} -j2 --output-on-failure)
string(REGEX MATCH "[0-9]+% tests passed[^\n]*" passed "${step_output}")
message(STATUS "${MODULES} built alone: ${passed}")
# A passing tree is not kept (it is a sibling of the build folder, not inside it).
file(REMOVE_RECURSE ${WORK_DIR})
