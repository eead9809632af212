cmake_policy(VERSION 3.22)
# modules.links.<m>: the link closure of cablelash_<m> as this build's CMake computed it
# (tests/modules/boundaries.cmake wrote it at configure time) names nothing FORBIDDEN.
# Arguments: LINKS_FILE, MODULE, FORBIDDEN (a regex on target and library names).
include(${LINKS_FILE})
if(NOT DEFINED CLOSURE_${MODULE})
  message(FATAL_ERROR "${LINKS_FILE} has no closure for ${MODULE}")
endif()
set(bad)
foreach(item IN LISTS CLOSURE_${MODULE})
  if(item MATCHES "${FORBIDDEN}")
    list(APPEND bad "${item}")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "cablelash_${MODULE} links what it must not (${FORBIDDEN}): ${bad}\n"
                      "its whole link closure: ${CLOSURE_${MODULE}}")
endif()
list(LENGTH CLOSURE_${MODULE} n)
message(STATUS "cablelash_${MODULE}: ${n} targets/libraries in its link closure, none forbidden: ${CLOSURE_${MODULE}}")
