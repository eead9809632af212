# The `cablelash` command: argument parsing only; every computation is a library call.
add_executable(cablelash
  cablelash/main.cpp
  cablelash/cli_common.cpp
  cablelash/compensate.cpp
  cablelash/simulate.cpp
  cablelash/identify.cpp
  cablelash/evaluate.cpp
  cablelash/sweep.cpp
  cablelash/merge.cpp
  cablelash/identify_actuator.cpp
  cablelash/validate.cpp
)
target_link_libraries(cablelash PRIVATE cablelash::eval CLI11::CLI11 cablelash_warnings)
set_target_properties(cablelash PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# report and plot: only in builds that have those modules.
if(CABLELASH_MODULE_report)
  target_sources(cablelash PRIVATE cablelash/report.cpp cablelash/demo.cpp)
  target_link_libraries(cablelash PRIVATE cablelash::report)
  target_compile_definitions(cablelash PRIVATE CABLELASH_APP_REPORT=1)
endif()
if(CABLELASH_MODULE_plot AND CABLELASH_MODULE_report)
  target_sources(cablelash PRIVATE cablelash/plot.cpp)
  target_link_libraries(cablelash PRIVATE cablelash::plot)
  target_compile_definitions(cablelash PRIVATE CABLELASH_APP_PLOT=1)
endif()

# docs/scenario-keys.md from the field tables: `cmake --build build --target
# update-scenario-keys` rewrites it; the test ScenarioKeys.DocsMatchTheFieldTables fails
# when the committed file and the tables differ.
add_executable(cablelash_scenario_keys tools/scenario_keys.cpp)
target_link_libraries(cablelash_scenario_keys PRIVATE cablelash::plant cablelash_warnings)
add_custom_target(update-scenario-keys
  COMMAND cablelash_scenario_keys ${PROJECT_SOURCE_DIR}/docs/scenario-keys.md
  COMMENT "Writing docs/scenario-keys.md from the field tables")
