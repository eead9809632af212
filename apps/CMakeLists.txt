# The `cablelash` command: argument parsing only; every computation is a library call.
add_executable(cablelash
  cablelash/main.cpp
  cablelash/compensate.cpp
  cablelash/simulate.cpp
  cablelash/identify.cpp
  cablelash/evaluate.cpp
  cablelash/sweep.cpp
  cablelash/merge.cpp
)
target_link_libraries(cablelash PRIVATE cablelash::eval CLI11::CLI11 cablelash_warnings)
set_target_properties(cablelash PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
