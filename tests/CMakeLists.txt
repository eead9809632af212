include(GoogleTest)

# Real data from the shared folder beside the repository (never copied into it).
set(CABLELASH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The read-only shared/ folder")

# One unit-test executable per module, one test file per public header, named after it:
# tests/<module>/test_<header>.cpp. cablelash_unit_tests(MODULE LINKS... SOURCES...)
function(cablelash_unit_tests module)
  cmake_parse_arguments(T "" "" "LINKS;SOURCES" ${ARGN})
  set(exe cablelash_${module}_tests)
  add_executable(${exe} ${T_SOURCES})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${T_LINKS} GTest::gtest GTest::gtest_main cablelash_warnings)
  target_compile_definitions(${exe} PRIVATE
    CABLELASH_SHARED_DIR="${CABLELASH_SHARED_DIR}"
    CABLELASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 LABELS ${module})
endfunction()

cablelash_unit_tests(core LINKS cablelash::core SOURCES
  core/test_error.cpp core/test_format.cpp core/test_backlash.cpp core/test_backlash_model.cpp core/test_pi_model.cpp core/test_second_order_filter.cpp
  core/test_inverse.cpp core/test_trajectory.cpp core/test_series.cpp core/test_fields.cpp)
if(CABLELASH_MODULE_io)
  cablelash_unit_tests(io LINKS cablelash::io SOURCES
    io/test_file_io.cpp io/test_csv_writer.cpp io/test_json_reader.cpp io/test_params_io.cpp io/test_csv_reader.cpp
    io/test_output_set.cpp io/test_compensate.cpp io/test_csv_messages.cpp)
endif()
if(CABLELASH_MODULE_identify)
  cablelash_unit_tests(identify LINKS cablelash::identify SOURCES
    identify/test_moving.cpp identify/test_pi_fit.cpp identify/test_model_choice.cpp identify/test_identify.cpp identify/test_rls.cpp
    identify/test_output_error_cost.cpp identify/test_solver_messages.cpp identify/test_identify_log.cpp
    identify/test_actuator.cpp identify/test_outliers.cpp)
  # test_output_error_cost checks an internal header's Jacobian with Ceres' GradientChecker.
  target_include_directories(cablelash_identify_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/identify/src)
  target_link_libraries(cablelash_identify_tests PRIVATE Ceres::ceres)
endif()
if(CABLELASH_MODULE_plant)
  # test_simulate also identifies its simulated logs, so it links identify too.
  cablelash_unit_tests(plant LINKS cablelash::plant cablelash::identify SOURCES
    plant/test_cvode.cpp plant/test_cable_plant.cpp plant/test_scenario.cpp plant/test_simulate.cpp)
endif()
if(CABLELASH_MODULE_eval)
  cablelash_unit_tests(eval LINKS cablelash::eval SOURCES eval/test_closed_loop.cpp
    eval/test_backlash_plant.cpp eval/test_evaluation.cpp eval/test_sweep.cpp eval/test_refine.cpp eval/test_adaptive.cpp eval/test_identified_actuator.cpp)
endif()
if(CABLELASH_MODULE_plot)
  cablelash_unit_tests(plot LINKS cablelash::plot SOURCES
    plot/test_ticks.cpp plot/test_render.cpp plot/test_figures.cpp)
endif()
if(CABLELASH_MODULE_report)
  cablelash_unit_tests(report LINKS cablelash::report SOURCES
    report/test_html.cpp report/test_inputs.cpp report/test_report.cpp)
  if(CABLELASH_MODULE_plot)
    target_sources(cablelash_report_tests PRIVATE report/test_figures.cpp)
  endif()
endif()
if(NOT CABLELASH_APP)
  return()  # a partial build (tests/modules): unit tests of the modules it has, no e2e
endif()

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
include(e2e/evaluate.cmake)
include(e2e/sweep.cmake)
include(e2e/merge.cmake)
if(CABLELASH_MODULE_report)
  include(e2e/report.cmake)
endif()
if(CABLELASH_MODULE_plot AND CABLELASH_MODULE_report)
  include(e2e/plot.cmake)
endif()
include(e2e/adaptive.cmake)
include(e2e/identify_actuator.cmake)
include(slurm/slurm.cmake)
include(e2e/bounds.cmake)

# A downstream project that finds the installed package and links cablelash::core.
add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream-test
    -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake)
set_tests_properties(install.find_package PROPERTIES TIMEOUT 600)

# Parts of the library built alone: core with Eigen only, and identify without SUNDIALS,
# OpenCV or CLI11 (README, "Architecture"). Each configures and builds a fresh tree.
function(cablelash_module_build name)
  cmake_parse_arguments(B "" "" "MODULES;HIDE;FORBIDDEN" ${ARGN})
  string(REPLACE ";" "\\;" modules "${B_MODULES}")
  string(REPLACE ";" "\\;" hide "${B_HIDE}")
  string(REPLACE ";" "\\;" forbidden "${B_FORBIDDEN}")
  add_test(NAME modules.${name}
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/modules-${name}
      -DMODULES=${modules} -DHIDE=${hide} -DFORBIDDEN=${forbidden} -DGENERATOR=Ninja
      "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/modules/run.cmake)
  set_tests_properties(modules.${name} PROPERTIES TIMEOUT 900 LABELS modules RUN_SERIAL TRUE)
endfunction()
cablelash_module_build(core_alone MODULES core
  HIDE nlohmann_json TBB Ceres SUNDIALS OpenCV CLI11
  FORBIDDEN /usr/include/nlohmann /usr/include/tbb /usr/include/oneapi /usr/include/ceres /usr/include/glog
            /usr/include/sundials /usr/include/cvode /usr/include/opencv4 /usr/include/CLI)
cablelash_module_build(identify_without_sundials MODULES core io identify report
  HIDE SUNDIALS OpenCV CLI11
  FORBIDDEN /usr/include/sundials /usr/include/cvode /usr/include/nvector /usr/include/opencv4 /usr/include/CLI)

# libFuzzer targets, built with clang in their own tree and run for a fixed number of
# executions each (README, "Reliability"); any crash found becomes a corpus case.
add_test(NAME fuzz.run
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz
    "-DRUNS=csv_reader=200000\\;trajectory=200000\\;params=4000\\;scenario=2000"
    "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.cmake)
set_tests_properties(fuzz.run PROPERTIES TIMEOUT 1200 LABELS fuzz RUN_SERIAL TRUE SKIP_REGULAR_EXPRESSION "SKIP: ")

# The bad-input corpus (tests/corpus: bad CSVs, bad JSONs, bad flag values, big ones
# generated) through every command that reads each kind of input; the command table is
# at the top of tests/corpus/run.sh.
add_test(NAME corpus.run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/corpus/run.sh $<TARGET_FILE:cablelash> ${CMAKE_CURRENT_BINARY_DIR}/corpus)
set_tests_properties(corpus.run PROPERTIES TIMEOUT 600 LABELS corpus)
