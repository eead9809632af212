# cablelash::report — report.md and index.html (CommonMark via libcmark) from the files the
# commands write; figures through cablelash::plot when that is built.
set(_report_sources src/inputs.cpp src/html.cpp src/report.cpp src/report_markdown.cpp src/report_sources.cpp
  src/model_sections.cpp src/evaluation_section.cpp src/sweep_section.cpp src/answer_section.cpp)
set(_report_deps cablelash::identify)
set(_report_figures 0)
if(CABLELASH_MODULE_plot)
  list(APPEND _report_sources src/figures.cpp src/leave_one_out_figure.cpp)
  list(APPEND _report_deps cablelash::plot)
  set(_report_figures 1)
endif()
set(_report_sweep 0)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/sweep_input.cpp AND CABLELASH_MODULE_eval
   AND EXISTS ${PROJECT_SOURCE_DIR}/lib/eval/include/cablelash/eval/sweep.hpp)
  list(APPEND _report_sources src/sweep_input.cpp)
  list(APPEND _report_deps cablelash::eval)
  set(_report_sweep 1)
endif()
cablelash_module(report
  SOURCES ${_report_sources}
  DEPENDS ${_report_deps}
  PRIVATE_DEPENDS PkgConfig::CMARK)
# Public: the command knows which inputs this build reads.
target_compile_definitions(cablelash_report PUBLIC
  CABLELASH_REPORT_FIGURES=${_report_figures} CABLELASH_REPORT_SWEEP=${_report_sweep})
