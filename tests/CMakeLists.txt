include(GoogleTest)

# Real data from the shared folder beside the repository (never copied into it). This is
# the default only: the tests read the environment variable CABLELASH_SHARED_DIR at run
# time first (tests/shared_data.hpp, e2e/expect.sh), so one build runs with the folder
# present or hidden. Every test that reads it has the label `shared-data` and skips with
# one line naming the missing file where it is absent; scripts/test runs
# `ctest -L shared-data` once more with the folder hidden.
set(CABLELASH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The read-only shared/ folder")

# One unit-test executable per module, one test file per public header, named after it:
# tests/<module>/test_<header>.cpp. cablelash_unit_tests(MODULE [SHARED_DATA gtest-filter]
# LINKS... SOURCES...): SHARED_DATA names the tests that read the shared folder (a GTest
# filter, "Suite.*:Suite.Test"); they get the label shared-data too.
function(cablelash_unit_tests module)
  cmake_parse_arguments(T "" "SHARED_DATA" "LINKS;SOURCES" ${ARGN})
  set(exe cablelash_${module}_tests)
  add_executable(${exe} ${T_SOURCES})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${T_LINKS} GTest::gtest GTest::gtest_main cablelash_warnings)
  target_compile_definitions(${exe} PRIVATE
    CABLELASH_SHARED_DIR="${CABLELASH_SHARED_DIR}"
    CABLELASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_SHARED_DATA)
    gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 120 TEST_FILTER "-${T_SHARED_DATA}"
      PROPERTIES TIMEOUT 600 LABELS ${module})
    gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 120 TEST_FILTER "${T_SHARED_DATA}"
      TEST_LIST ${exe}_shared_data PROPERTIES TIMEOUT 600)
    # Two labels: a list does not survive gtest_discover_tests' PROPERTIES, so they are set
    # by a file CTest includes after the discovered tests.
    set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${exe}_shared_data_labels.cmake)
    file(WRITE ${labels_file}
      "if(${exe}_shared_data)\n"
      "  set_tests_properties(\${${exe}_shared_data} PROPERTIES LABELS \"${module};shared-data\")\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
  else()
    gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 LABELS ${module})
  endif()
endfunction()

cablelash_unit_tests(core LINKS cablelash::core SOURCES
  core/test_error.cpp core/test_format.cpp core/test_backlash.cpp core/test_backlash_model.cpp core/test_pi_model.cpp core/test_pi_inverse.cpp core/test_rate_pi_model.cpp core/test_second_order_filter.cpp
  core/test_inverse.cpp core/test_trajectory.cpp core/test_series.cpp core/test_fields.cpp
  core/test_provenance.cpp core/test_compensator.cpp)
# Compensator::step allocates nothing: its own executable, since it replaces operator new
# and malloc for the whole process. Not in the sanitizer build: ASan brings its own
# allocator, which a replaced malloc bypasses (its free would then see foreign memory).
if(NOT CABLELASH_SANITIZE)
  cablelash_unit_tests(core_alloc LINKS cablelash::core SOURCES core/test_compensator_alloc.cpp)
endif()
if(CABLELASH_MODULE_io)
  cablelash_unit_tests(io SHARED_DATA "CsvReader.ReadsTheMeasuredCatheterLog:LoadCompensator.StepsEqualCompensateBitForBitOnTheMeasuredLogsAngle" LINKS cablelash::io SOURCES
    io/test_file_io.cpp io/test_csv_writer.cpp io/test_json_reader.cpp io/test_params_io.cpp io/test_csv_reader.cpp
    io/test_output_set.cpp io/test_compensate.cpp io/test_csv_messages.cpp io/test_load_compensator.cpp)
endif()
# MATLAB logs (docs/matlab.md): .mat files written with matio's own API in the test.
if(CABLELASH_MODULE_io AND MATIO_FOUND)
  target_sources(cablelash_io_tests PRIVATE io/test_mat_reader.cpp)
  target_link_libraries(cablelash_io_tests PRIVATE PkgConfig::MATIO)
endif()
if(CABLELASH_MODULE_io)
  # `cablelash export`'s C, compiled by the system's C compiler, against compensate (issue 27 item 4).
  cablelash_unit_tests(export SHARED_DATA "ExportC.MeasuredLogAngleBitForBit" LINKS cablelash::io SOURCES
    io/test_export_c.cpp io/test_export_c_float.cpp)
endif()
if(CABLELASH_MODULE_identify)
  cablelash_unit_tests(identify SHARED_DATA "Catheter.*:GrossOutliers.NoColumnOfTheMeasuredCatheterLogsIsFlagged:Validate.ScoreOnAnotherLogIsThePlayRecursions:Validate.HoldoutIsTheFitOfTheFirstHalfScoredOnTheSecond:IdentifyLogs.EachFileIsTheSingleLogRunOnAnyThreadCount:IdentifyLogs.TimeWindowEqualsTheCsvCutByHand:IdentifyLog.WindowedOnTheMeasuredCatheterLogWritesEveryWindow:FitPi.CatheterLogsSecondHalvesWithinTheIssuesBounds:FitPi.PiInverseTracksAnotherLogOnThePiPlant:ModelChoice.AutoPicksThePiOnTheCatheterLog:RatePiFit.CatheterLogsSecondHalvesWithinTheBenchsFigures:JointCatheter.*"
    LINKS cablelash::identify SOURCES
    identify/test_moving.cpp identify/test_pi_fit.cpp identify/test_rate_pi_fit.cpp identify/test_model_choice.cpp identify/test_identify.cpp identify/test_rls.cpp
    identify/test_output_error_cost.cpp identify/test_solver_messages.cpp identify/test_identify_log.cpp
    identify/test_actuator.cpp identify/test_outliers.cpp identify/test_identify_logs.cpp identify/test_validate.cpp identify/test_fit_quality.cpp
    identify/test_offset_score.cpp identify/test_joint_fit.cpp)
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
    eval/test_backlash_plant.cpp eval/test_evaluation.cpp eval/test_sweep.cpp eval/test_refine.cpp eval/test_adaptive.cpp eval/test_identified_actuator.cpp eval/test_servo.cpp
    eval/test_evaluate_run.cpp eval/test_offset_observer.cpp eval/test_adaptive_drives.cpp)
endif()
if(CABLELASH_MODULE_plot)
  # test_render decodes the PNG bytes with libpng's reader.
  cablelash_unit_tests(plot LINKS cablelash::plot PNG::PNG SOURCES
    plot/test_ticks.cpp plot/test_render.cpp plot/test_figures.cpp)
endif()
if(CABLELASH_MODULE_report)
  cablelash_unit_tests(report LINKS cablelash::report SOURCES
    report/test_html.cpp report/test_inputs.cpp report/test_report.cpp)
  if(CABLELASH_MODULE_eval)  # the report reads sweeps only where eval is built
    target_sources(cablelash_report_tests PRIVATE report/test_sweep_input.cpp)
  endif()
  if(CABLELASH_MODULE_plot)
    target_sources(cablelash_report_tests PRIVATE report/test_figures.cpp)
  endif()
endif()
if(NOT CABLELASH_APP)
  return()  # a partial build (tests/modules): unit tests of the modules it has, no e2e
endif()

# End-to-end tests of the executable. cablelash_e2e(NAME EXIT code [STDERR regex]
# [STDOUT regex] [NO_FILE path] [FILE path] [SHARED file...] [FIXTURES name...]
# COMMAND args...) runs `cablelash args...` in a scratch folder and checks the exit code,
# the messages, and which files exist after. SHARED lists the files of the shared folder
# the test reads (relative to it; `{shared}` in COMMAND is the folder, resolved at run
# time): the test is labelled shared-data and skips (77) naming the first one missing.
set(CABLELASH_E2E_SCRATCH ${CMAKE_CURRENT_BINARY_DIR}/e2e)
function(cablelash_e2e name)
  cmake_parse_arguments(E "" "EXIT;STDERR;STDOUT" "NO_FILE;FILE;SHARED;FIXTURES;COMMAND" ${ARGN})
  set(checks)
  foreach(f IN LISTS E_SHARED)
    list(APPEND checks --shared "${f}")
  endforeach()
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
    "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR};CABLELASH_SHARED_DIR_DEFAULT=${CABLELASH_SHARED_DIR}")
  if(E_SHARED)
    set_tests_properties(e2e.${name} PROPERTIES LABELS shared-data SKIP_RETURN_CODE 77)
  endif()
  if(E_FIXTURES)
    set_tests_properties(e2e.${name} PROPERTIES FIXTURES_REQUIRED "${E_FIXTURES}")
  endif()
endfunction()

# A log shaped like the shared folder's catheter logs (e2e/catheter_shaped_log.cpp), for
# the cases that need only its shape: fixture catheter_shaped_log, file CATHETER_SHAPED.
add_executable(cablelash_catheter_shaped_log e2e/catheter_shaped_log.cpp)
target_include_directories(cablelash_catheter_shaped_log PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cablelash_catheter_shaped_log PRIVATE cablelash_warnings)
set(CATHETER_SHAPED ${CABLELASH_E2E_SCRATCH}/catheter_shaped.csv)
add_test(NAME e2e.make_catheter_shaped_log
  COMMAND $<TARGET_FILE:cablelash_catheter_shaped_log> ${CATHETER_SHAPED})
set_tests_properties(e2e.make_catheter_shaped_log PROPERTIES FIXTURES_SETUP catheter_shaped_log)

include(e2e/compensate.cmake)
include(e2e/simulate.cmake)
include(e2e/identify.cmake)
include(e2e/joint.cmake)
include(reference/reference.cmake)  # richer: the richer-model study (issue 25)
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
if(MATIO_FOUND)
  include(e2e/mat_logs.cmake)
endif()
include(slurm/slurm.cmake)
include(e2e/bounds.cmake)
include(e2e/model_checks.cmake)
include(e2e/promises.cmake)
include(e2e/export.cmake)
add_test(NAME lint.one_writer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/one_writer.sh ${PROJECT_SOURCE_DIR})
# Every relative link of README.md, CHANGELOG.md and docs/*.md resolves (file and #heading).
find_program(CABLELASH_LINT_PYTHON NAMES python3)
add_test(NAME lint.doc_links COMMAND ${CABLELASH_LINT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lint/doc_links.py ${PROJECT_SOURCE_DIR})
# Every command through one table of output cases (docs/output-set.md).
if(CABLELASH_MODULE_plot AND CABLELASH_MODULE_report)
  add_test(NAME e2e.output_set_table
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/output_set_table.sh $<TARGET_FILE:cablelash>
            ${CABLELASH_E2E_SCRATCH}/output_set_table)
  set_tests_properties(e2e.output_set_table PROPERTIES TIMEOUT 600)
endif()

# A downstream project that finds the installed package and links cablelash::core.
add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream-test "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake)
set_tests_properties(install.find_package PROPERTIES TIMEOUT 600)

# The module boundaries, checked on this build (links, symbols, headers read, each core
# header alone, the configure step with packages hidden), and the one from-scratch build
# kept, in the deep lane: tests/modules/boundaries.cmake.
include(modules/boundaries.cmake)

# The fuzz targets replaying their seed corpus in this build: fuzz.replay.* (seconds).
include(fuzz/replay.cmake)
# libFuzzer targets, built with clang in their own tree and run for a fixed number of
# executions each (README, "Reliability"); any crash found becomes a corpus case. The long
# budget: deep lane (.ci/run). Two cores for its build (PROCESSORS), not the whole run serial.
add_test(NAME fuzz.run
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz
    "-DRUNS=csv_reader=200000\\;trajectory=200000\\;params=4000\\;scenario=2000"
    "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.cmake)
set_tests_properties(fuzz.run PROPERTIES TIMEOUT 1200 LABELS "fuzz;deep;slow" PROCESSORS 2
  SKIP_REGULAR_EXPRESSION "SKIP: ")

# The bad-input corpus (tests/corpus: bad CSVs, bad JSONs, bad flag values, big ones
# generated) through every command that reads each kind of input; the command table is
# at the top of tests/corpus/run.sh.
# Eight shards (run.sh's I/N: every 8th table entry and flag line), run at once by ctest -j
# (one run of the whole corpus was 81 s; four shards 65-110 s each on the loaded machine).
foreach(_shard 0 1 2 3 4 5 6 7)
  add_test(NAME corpus.run.${_shard}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/corpus/run.sh $<TARGET_FILE:cablelash>
            ${CMAKE_CURRENT_BINARY_DIR}/corpus-${_shard} ${_shard}/8)
  set_tests_properties(corpus.run.${_shard} PROPERTIES TIMEOUT 600 LABELS corpus)
endforeach()

# The model x command matrix (issue 28, tests/corpus/models.sh): every model kind through
# every command that reads params, with the hostile cases in general form.
add_test(NAME corpus.models
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/corpus/models.sh $<TARGET_FILE:cablelash> ${CMAKE_CURRENT_BINARY_DIR}/corpus-models)
set_tests_properties(corpus.models PROPERTIES TIMEOUT 300 LABELS corpus)
# Every bound on work a typed value decides, 10x and 1000x past its limit: refused within
# 1 s each, naming the flag or field, nothing changed (issue 28's done-when; ~15 s in all).
add_test(NAME corpus.bounds
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/corpus/bounds.sh $<TARGET_FILE:cablelash> ${CMAKE_CURRENT_BINARY_DIR}/corpus-bounds)
set_tests_properties(corpus.bounds PROPERTIES TIMEOUT 120 LABELS corpus)

# The compensator's C ABI from a C program (C99, pedantic): only its header and
# libcablelash_compensator, no C++ runtime of ours (issue 27).
if(TARGET cablelash_compensator)
  enable_language(C)
  add_executable(cablelash_capi_test capi/test_compensator.c)
  set_target_properties(cablelash_capi_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(cablelash_capi_test PRIVATE -Wall -Wextra -pedantic -Werror)
  # cablelash_sanitizers: empty but in the sanitizer build, where the library needs the ASan
  # runtime loaded first (it is linked into the program then).
  target_link_libraries(cablelash_capi_test PRIVATE cablelash_compensator cablelash_sanitizers m)
  add_test(NAME capi.compensator COMMAND cablelash_capi_test)
  set_tests_properties(capi.compensator PROPERTIES LABELS capi TIMEOUT 60)
endif()

# --- Lanes (docs/testing.md) ---------------------------------------------------------------
# main lane: everything not labelled `deep` (scripts/test: ctest -LE deep);
# deep lane: label `deep` (.ci/run: fuzz.run, python.fresh_clone, modules.identify_without_sundials,
#   reference.richer_pi);
# quick loop: ctest -LE slow (the deep lane is labelled slow too).
# `slow`: the main lane's tests over 15 s in the measured run on the loaded 2-core machine
# (build/Testing/Temporary/CTestCostData.txt). A new slow test: add its name here.
set(CABLELASH_SLOW_TESTS
  e2e.demo.inside install.find_package e2e.report.answer e2e.model_plants.generated e2e.output_set_table
  e2e.identify_units e2e.sweep.kill_and_resume e2e.report.browser corpus.models corpus.bounds)
foreach(_shard 0 1 2 3 4 5 6 7)
  list(APPEND CABLELASH_SLOW_TESTS corpus.run.${_shard})
endforeach()
foreach(_t IN LISTS CABLELASH_SLOW_TESTS)
  if(TEST ${_t})
    set_property(TEST ${_t} APPEND PROPERTY LABELS slow)
  endif()
endforeach()
# The unit tests over 15 s (discovered at build time: labelled by a file CTest includes).
set(CABLELASH_SLOW_UNIT_TESTS
  eval:Adaptive.MeetsThePapersFig7OnThePolymerCablePlantThroughThePulsesRise
  eval:Adaptive.OnTheCablePlantWithRlsTheRunIsTheCablePlantUnderItsOwnCommand
  eval:Sweep.ReproducesThePapersFirstExperiment
  eval:Sweep.ConfirmReEvaluatesTheBestPointsOnTheCablePlantAndRanksThem
  eval:IdentifyActuator.ASweepWithTheIdentifiedActuatorPicksAPointAsGoodOnTheCablePlant
  eval:Evaluation.TheBacklashPlantsMaximumErrorIsTheCablePlantsOnLaprotek
  eval:BacklashPlant.IsRightAtEveryCommandRateAgainstAFixedStepIntegrationAndTheCablePlant)
set(_slow_file ${CMAKE_CURRENT_BINARY_DIR}/slow_unit_test_labels.cmake)
set(_slow_text "")
foreach(_entry IN LISTS CABLELASH_SLOW_UNIT_TESTS)
  string(REPLACE ":" ";" _parts ${_entry})
  list(GET _parts 0 _module)
  list(GET _parts 1 _name)
  string(APPEND _slow_text "set_tests_properties(${_name} PROPERTIES LABELS \"${_module};slow\")\n")
endforeach()
file(WRITE ${_slow_file} "${_slow_text}")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_slow_file})

# Each option declared once (issue 26 item 1): the option tables against the command line,
# docs/cli.md and the messages' flag names (opts).
cablelash_unit_tests(apps LINKS cablelash_cli SOURCES apps/test_option_tables.cpp)
