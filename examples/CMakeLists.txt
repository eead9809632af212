# examples/realtime_loop: the compensator in a 1 kHz loop against the backlash plant
# (docs/deploy.md); run by ctest as examples.realtime_loop (smooth must beat none).
add_executable(cablelash_realtime_loop realtime_loop.cpp)
target_link_libraries(cablelash_realtime_loop PRIVATE cablelash::eval cablelash::io cablelash_warnings)
target_compile_definitions(cablelash_realtime_loop PRIVATE CABLELASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(cablelash_realtime_loop PROPERTIES OUTPUT_NAME realtime_loop
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
if(CABLELASH_BUILD_TESTS)
  enable_testing()  # this folder is added before the top level's tests/
  add_test(NAME examples.realtime_loop COMMAND cablelash_realtime_loop --seconds 12)
  set_tests_properties(examples.realtime_loop PROPERTIES LABELS examples TIMEOUT 120)
endif()
