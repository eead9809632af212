# Joint fits over many logs, leave-one-log-out validation and the offset modes (issue 25,
# docs/models.md "Across sessions"); see cablelash_e2e in ../CMakeLists.txt.
set(JOINT_LOGS ${PROJECT_SOURCE_DIR}/data/logs/laprotek.csv ${PROJECT_SOURCE_DIR}/data/logs/polymer.csv)

cablelash_e2e(validate.leave_one_out_bundled EXIT 0
  STDERR "  mean [0-9.e+-]+, worst [0-9.e+-]+"
  FILE loo.json loo.csv
  COMMAND validate --leave-one-out ${JOINT_LOGS} --input-col motor --output-col output --model pi --offset track
          -o loo.json --table loo.csv)
cablelash_e2e(validate.leave_one_out_with_params EXIT 2 STDERR "--leave-one-out and --params exclude each other"
  NO_FILE loo.json
  COMMAND validate --leave-one-out --params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json ${JOINT_LOGS} -o loo.json)
cablelash_e2e(validate.leave_one_out_backlash EXIT 2
  STDERR "--leave-one-out: fits the joint pi or pi:rate \\(one shape, each log its own offset\\): give --model pi or pi:rate, not backlash"
  NO_FILE loo.json
  COMMAND validate --leave-one-out ${JOINT_LOGS} --input-col motor --output-col output -o loo.json)
cablelash_e2e(validate.offset_unknown EXIT 2 STDERR "--offset: must be fixed, first:SECONDS, track or track:SECONDS, got \"mean\""
  NO_FILE v.json
  COMMAND validate --params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json ${PROJECT_SOURCE_DIR}/data/logs/laprotek.csv
          --offset mean -o v.json)
cablelash_e2e(validate.offset_window_over_the_log EXIT 65 STDERR "--offset first:1e\\+06: the window of 1e\\+06 s covers the whole log"
  NO_FILE v.json
  COMMAND validate --params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json ${PROJECT_SOURCE_DIR}/data/logs/laprotek.csv
          --offset first:1e6 -o v.json)
cablelash_e2e(validate.model_with_params EXIT 2 STDERR "--model: the params file is the model scored"
  NO_FILE v.json
  COMMAND validate --params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json ${PROJECT_SOURCE_DIR}/data/logs/laprotek.csv
          --model pi -o v.json)
cablelash_e2e(validate.cross_pi EXIT 0 STDERR "validate --cross: rms" FILE cross.json cross.csv
  COMMAND validate --cross ${JOINT_LOGS} --input-col motor --output-col output --model pi -o cross.json --table cross.csv)
cablelash_e2e(identify.joint_pi_bundled EXIT 0 STDERR "joint \\(pi, one shape, an offset per log\\): rms"
  FILE fits/joint.params.json fits/identify-summary.csv
  COMMAND identify ${JOINT_LOGS} --input-col motor --output-col output --model pi --joint -o fits/)
cablelash_e2e(identify.joint_offset_without_a_pi EXIT 2
  STDERR "--joint-offset: is the offsets of a joint PI fit: give it with --joint and --model pi, pi:rate or auto, got \"shared\""
  NO_FILE fits
  COMMAND identify ${JOINT_LOGS} --input-col motor --output-col output --joint --joint-offset shared -o fits/)

# The numpy/scipy reference of the catheter figures (tests/identify/joint_pi_reference.py):
# the first Python that has numpy and scipy; skipped (77) without them or the shared logs.
set(joint_python "")
foreach(candidate ${Python3_EXECUTABLE} python3 /usr/bin/python3)
  find_program(joint_python_path NAMES ${candidate} NO_CACHE)
  if(joint_python_path AND NOT joint_python)
    execute_process(COMMAND ${joint_python_path} -c "import numpy, scipy" RESULT_VARIABLE joint_rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(joint_rc EQUAL 0)
      set(joint_python ${joint_python_path})
    endif()
  endif()
  unset(joint_python_path)
endforeach()
if(NOT joint_python)
  set(joint_python python3)  # the test then skips, naming what is missing
endif()
add_test(NAME identify.joint_pi_reference
  COMMAND ${joint_python} ${CMAKE_CURRENT_SOURCE_DIR}/identify/joint_pi_reference.py $<TARGET_FILE:cablelash>
          ${CABLELASH_SHARED_DIR} ${CABLELASH_E2E_SCRATCH}/joint_pi_reference)
set_tests_properties(identify.joint_pi_reference PROPERTIES TIMEOUT 600 LABELS shared-data SKIP_RETURN_CODE 77)

# `plot leave-one-out` of validate --leave-one-out's JSON (e2e/plot_leave_one_out.sh).
if(CABLELASH_MODULE_plot AND CABLELASH_MODULE_report)
  add_test(NAME e2e.plot.leave_one_out
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/plot_leave_one_out.sh $<TARGET_FILE:cablelash>
            ${CABLELASH_E2E_SCRATCH}/plot.leave_one_out)
  set_tests_properties(e2e.plot.leave_one_out PROPERTIES TIMEOUT 120 ENVIRONMENT "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
