# A project outside cablelash that consumes the installed package, as a user's would:
# only the components it uses (core for the inverse, identify for the fit).
cmake_minimum_required(VERSION 3.22)
project(cablelash_downstream LANGUAGES CXX)
find_package(cablelash 0.2 REQUIRED COMPONENTS core identify)
add_executable(downstream main.cpp)
# No CMAKE_CXX_STANDARD here: the targets carry cxx_std_20 themselves.
target_link_libraries(downstream PRIVATE cablelash::core cablelash::identify)

# The report (and with it plot and eval, when installed): CommonMark found through the
# package's own dependency lookup.
find_package(cablelash 0.2 QUIET OPTIONAL_COMPONENTS report)
if(cablelash_report_FOUND)
  add_executable(downstream_report report.cpp)
  target_link_libraries(downstream_report PRIVATE cablelash::report)
endif()
