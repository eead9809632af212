# End-to-end cases of `cablelash report`.
set(REPORT_LOG ${PROJECT_SOURCE_DIR}/data/logs/laprotek.csv)
set(REPORT_PARAMS ${PROJECT_SOURCE_DIR}/data/params/laprotek.json)

cablelash_e2e(report.params_and_log EXIT 0 STDOUT "out/index\\.html" FILE out/report.md FILE out/index.html
  COMMAND report --params ${REPORT_PARAMS} --log ${REPORT_LOG} -o out)
# -o DIR/ (a trailing slash, as shells complete a folder) is the folder DIR.
cablelash_e2e(report.output_folder_with_a_slash EXIT 0 FILE out/report.md FILE out/index.html
  COMMAND report --params ${REPORT_PARAMS} --log ${REPORT_LOG} -o out/)
cablelash_e2e(report.no_input EXIT 2 STDERR "inputs \\(--params, --trace, --sweep, --evaluation, --log\\): give at least one" NO_FILE out
  COMMAND report -o out)
cablelash_e2e(report.missing_input EXIT 66 STDERR "nope\\.csv: cannot open" NO_FILE out/report.md
  COMMAND report --params ${REPORT_PARAMS} --trace nope.csv -o out)
cablelash_e2e(report.bad_json EXIT 65 STDERR "identify_nan\\.csv" NO_FILE out/report.md
  COMMAND report --params ${REPORT_PARAMS} --evaluation ${CMAKE_CURRENT_SOURCE_DIR}/data/identify_nan.csv -o out)

# A real browser opens the report (headless Chromium through Selenium): every image
# loaded, the tables there, a screenshot saved. Skipped (exit 77) where Chromium,
# chromedriver or Selenium is missing or cannot start.
find_program(CABLELASH_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CABLELASH_SYSTEM_PYTHON)
  find_program(CABLELASH_SYSTEM_PYTHON NAMES python3)
endif()
set(_report_images 0)  # a build without plots has tables only
if(CABLELASH_MODULE_plot)
  set(_report_images 4)
endif()
add_test(NAME e2e.report.browser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/report_browser.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/report.browser ${CABLELASH_SYSTEM_PYTHON} ${_report_images})
set_tests_properties(e2e.report.browser PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 ENVIRONMENT
  "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# The sweep's files through `plot heatmap` and `report --sweep` (numbers checked against
# sweep.json). Only in builds with the plot module and the sweep.
if(CABLELASH_MODULE_plot)
  add_test(NAME e2e.report.sweep
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/sweep_report.sh $<TARGET_FILE:cablelash>
            ${CABLELASH_E2E_SCRATCH}/report.sweep ${CABLELASH_SYSTEM_PYTHON})
  set_tests_properties(e2e.report.sweep PROPERTIES TIMEOUT 300 ENVIRONMENT "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The main job end to end (simulate, identify, sweep, evaluate x 5, report): e2e.demo.inside below.

# Provenance: recorded commands rerun to the same files; mixed inputs refused or labelled.
if(CABLELASH_MODULE_eval)
  add_test(NAME e2e.report.provenance
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/report_provenance.sh $<TARGET_FILE:cablelash>
            ${CABLELASH_E2E_SCRATCH}/report.provenance ${CABLELASH_SYSTEM_PYTHON})
  set_tests_properties(e2e.report.provenance PROPERTIES TIMEOUT 300 ENVIRONMENT "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The report answers first: Markdown against sweep.json, then headless Chromium.
if(CABLELASH_MODULE_eval)
  add_test(NAME e2e.report.answer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/report_answer.sh $<TARGET_FILE:cablelash>
            ${CABLELASH_E2E_SCRATCH}/report.answer ${CABLELASH_SYSTEM_PYTHON})
  set_tests_properties(e2e.report.answer PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 ENVIRONMENT
    "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The demo runs to its end; its best lies inside its grid, within the torque limit, confirmed
# on the cable plant (one run of the demo for both).
add_test(NAME e2e.demo.inside
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/demo_inside.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/demo.inside ${CABLELASH_SYSTEM_PYTHON})
set_tests_properties(e2e.demo.inside PROPERTIES TIMEOUT 600)
