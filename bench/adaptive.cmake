# Adaptive compensation: bench_adaptive (the fixed-inverse and the online-RLS loop on the
# backlash plant, 250 s at 1 kHz) and adaptive_polymer (the paper's polymer experiment,
# per-cycle table for docs/adaptive.md).
add_executable(adaptive_polymer ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_polymer.cpp)
target_link_libraries(adaptive_polymer PRIVATE cablelash::eval)
add_executable(actuator_probe ${CMAKE_CURRENT_SOURCE_DIR}/actuator_probe.cpp)
target_link_libraries(actuator_probe PRIVATE cablelash::eval)
add_executable(bench_adaptive ${CMAKE_CURRENT_SOURCE_DIR}/bench_adaptive.cpp)
target_link_libraries(bench_adaptive PRIVATE cablelash::eval benchmark::benchmark cablelash_warnings)
