# The `cablelash` command: argument parsing only; every computation is a library call.
# The subcommands are one object library: the executable is main.cpp over it, and the
# Python module (python/, CABLELASH_PYTHON) runs the same subcommands in-process.
add_library(cablelash_cli OBJECT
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
target_include_directories(cablelash_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/cablelash)
target_link_libraries(cablelash_cli PUBLIC cablelash::eval CLI11::CLI11 PRIVATE cablelash_warnings)
# report and plot: only in builds that have those modules.
if(CABLELASH_MODULE_report)
  target_sources(cablelash_cli PRIVATE cablelash/report.cpp cablelash/demo.cpp)
  target_link_libraries(cablelash_cli PUBLIC cablelash::report)
  target_compile_definitions(cablelash_cli PUBLIC CABLELASH_APP_REPORT=1)
endif()
if(CABLELASH_MODULE_plot AND CABLELASH_MODULE_report)
  target_sources(cablelash_cli PRIVATE cablelash/plot.cpp)
  target_link_libraries(cablelash_cli PUBLIC cablelash::plot)
  target_compile_definitions(cablelash_cli PUBLIC CABLELASH_APP_PLOT=1)
endif()
add_executable(cablelash cablelash/main.cpp)
target_link_libraries(cablelash PRIVATE cablelash_cli cablelash_warnings)
set_target_properties(cablelash PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# docs/scenario-keys.md from the field tables: `cmake --build build --target
# update-scenario-keys` rewrites it; the test ScenarioKeys.DocsMatchTheFieldTables fails
# when the committed file and the tables differ.
add_executable(cablelash_scenario_keys tools/scenario_keys.cpp)
target_link_libraries(cablelash_scenario_keys PRIVATE cablelash::plant cablelash_warnings)
add_custom_target(update-scenario-keys
  COMMAND cablelash_scenario_keys ${PROJECT_SOURCE_DIR}/docs/scenario-keys.md
  COMMENT "Writing docs/scenario-keys.md from the field tables")
