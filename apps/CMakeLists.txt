# The `cablelash` command: argument parsing only; every computation is a library call.
# Two programs from one set of command files, compiled once:
#   cablelash          every command but plot, report and demo, which it hands on (exec)
#                      to cablelash-figures beside it: start-up loads no OpenCV, FreeType,
#                      X11 or cmark (30 shared libraries, not 50; issue 17, "Start-up");
#   cablelash-figures  every command (the figures' modules linked in).
# The Python module (python/, CABLELASH_PYTHON) runs the same subcommands in-process: it
# links both libraries. A build without the report module has cablelash alone.
add_library(cablelash_cli STATIC
  cablelash/cli_common.cpp
  cablelash/compensate.cpp
  cablelash/simulate.cpp
  cablelash/identify.cpp
  cablelash/evaluate.cpp
  cablelash/sweep.cpp
  cablelash/merge.cpp
  cablelash/identify_actuator.cpp
  cablelash/validate.cpp
  cablelash/export.cpp
)
target_include_directories(cablelash_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/cablelash)
target_link_libraries(cablelash_cli PUBLIC cablelash::eval CLI11::CLI11 PRIVATE cablelash_warnings)

add_executable(cablelash cablelash/main.cpp)
target_link_libraries(cablelash PRIVATE cablelash_cli cablelash_warnings)
set_target_properties(cablelash PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(CABLELASH_MODULE_report)
  # The figure commands: report and demo, and plot where the plot module is built.
  add_library(cablelash_figures_cli STATIC cablelash/report.cpp cablelash/demo.cpp)
  target_link_libraries(cablelash_figures_cli PUBLIC cablelash_cli cablelash::report PRIVATE cablelash_warnings)
  target_compile_definitions(cablelash_figures_cli PUBLIC CABLELASH_APP_REPORT=1)
  if(CABLELASH_MODULE_plot)
    target_sources(cablelash_figures_cli PRIVATE cablelash/plot.cpp)
    target_link_libraries(cablelash_figures_cli PUBLIC cablelash::plot)
    target_compile_definitions(cablelash_figures_cli PUBLIC CABLELASH_APP_PLOT=1)
  endif()
  add_executable(cablelash-figures cablelash/main.cpp)
  target_link_libraries(cablelash-figures PRIVATE cablelash_figures_cli cablelash_warnings)
  set_target_properties(cablelash-figures PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  # cablelash hands plot, report and demo on: building it builds both (the e2e tests run
  # those commands through it).
  target_compile_definitions(cablelash PRIVATE CABLELASH_FIGURES_PROGRAM="cablelash-figures"
                             CABLELASH_FIGURES_PLOT=$<BOOL:${CABLELASH_MODULE_plot}>)
  add_dependencies(cablelash cablelash-figures)
endif()

# docs/scenario-keys.md from the field tables: `cmake --build build --target
# update-scenario-keys` rewrites it; the test ScenarioKeys.DocsMatchTheFieldTables fails
# when the committed file and the tables differ.
add_executable(cablelash_scenario_keys tools/scenario_keys.cpp)
target_link_libraries(cablelash_scenario_keys PRIVATE cablelash::plant cablelash_warnings)
add_custom_target(update-scenario-keys
  COMMAND cablelash_scenario_keys ${PROJECT_SOURCE_DIR}/docs/scenario-keys.md
  COMMENT "Writing docs/scenario-keys.md from the field tables")

# docs/cli.md's options sections from the option tables: `cmake --build build --target
# update-cli-options` rewrites them; OptionTables.DocsMatchTheTables fails when they differ.
add_executable(cablelash_option_docs tools/option_docs.cpp)
target_include_directories(cablelash_option_docs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cablelash)
target_link_libraries(cablelash_option_docs PRIVATE cablelash::plant cablelash::identify cablelash_warnings)
add_custom_target(update-cli-options
  COMMAND cablelash_option_docs --write ${PROJECT_SOURCE_DIR}/docs/cli.md
  COMMENT "Writing docs/cli.md's options sections from the option tables")
