include(GoogleTest)

# Real data from the shared folder beside the repository (never copied into it).
set(CABLELASH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The read-only shared/ folder")

# One unit-test executable: one test file per library header, named after it.
add_executable(cablelash_tests
  test_error.cpp
  test_file_io.cpp
  test_csv_writer.cpp
  test_backlash.cpp
  test_params_io.cpp
  test_second_order_filter.cpp
  test_inverse.cpp
  test_trajectory.cpp
  test_csv_reader.cpp
  test_moving.cpp
  test_identify.cpp
  test_rls.cpp
  test_cvode.cpp
  test_cable_plant.cpp
  test_scenario.cpp
  test_simulate.cpp
  test_closed_loop.cpp
)
target_link_libraries(cablelash_tests PRIVATE cablelash::core GTest::gtest GTest::gtest_main
                      cablelash_warnings)
target_compile_definitions(cablelash_tests PRIVATE
  CABLELASH_SHARED_DIR="${CABLELASH_SHARED_DIR}"
  CABLELASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(cablelash_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)

# End-to-end tests of the executable. cablelash_e2e(NAME EXIT code [STDERR regex]
# [STDOUT regex] [NO_FILE path] [FILE path] COMMAND args...) runs `cablelash args...` in a
# scratch folder and checks the exit code, the messages, and which files exist after.
set(CABLELASH_E2E_SCRATCH ${CMAKE_CURRENT_BINARY_DIR}/e2e)
function(cablelash_e2e name)
  cmake_parse_arguments(E "" "EXIT;STDERR;STDOUT" "NO_FILE;FILE;COMMAND" ${ARGN})
  set(checks)
  if(DEFINED E_STDERR)
    list(APPEND checks --stderr "${E_STDERR}")
  endif()
  if(DEFINED E_STDOUT)
    list(APPEND checks --stdout "${E_STDOUT}")
  endif()
  foreach(f IN LISTS E_NO_FILE)
    list(APPEND checks --no-file "${f}")
  endforeach()
  foreach(f IN LISTS E_FILE)
    list(APPEND checks --file "${f}")
  endforeach()
  add_test(NAME e2e.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/expect.sh
            --scratch ${CABLELASH_E2E_SCRATCH}/${name} --exit ${E_EXIT} ${checks}
            -- $<TARGET_FILE:cablelash> ${E_COMMAND})
  set_tests_properties(e2e.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
    "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR};CABLELASH_SHARED_DIR=${CABLELASH_SHARED_DIR}")
endfunction()

include(e2e/compensate.cmake)
include(e2e/simulate.cmake)
include(e2e/identify.cmake)

# A downstream project that finds the installed package and links cablelash::core.
add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream-test
    -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake)
set_tests_properties(install.find_package PROPERTIES TIMEOUT 600)
