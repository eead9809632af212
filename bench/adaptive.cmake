# Adaptive compensation: bench_adaptive (the fixed-inverse and the online-RLS loop on the
# backlash plant, 250 s at 1 kHz), bench_adaptive_cable (the same on the cable plant against
# evaluate(), with per-cycle agreement), adaptive_polymer (the paper's polymer experiment,
# per-cycle table for docs/adaptive.md) and polymer_pulse (the cable tensions during the
# 135° pulse).
add_executable(adaptive_polymer ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_polymer.cpp)
target_link_libraries(adaptive_polymer PRIVATE cablelash::eval)
add_executable(bench_identify_actuator ${CMAKE_CURRENT_SOURCE_DIR}/bench_identify_actuator.cpp)
target_link_libraries(bench_identify_actuator PRIVATE cablelash::eval cablelash_warnings)
add_executable(bench_adaptive ${CMAKE_CURRENT_SOURCE_DIR}/bench_adaptive.cpp)
target_link_libraries(bench_adaptive PRIVATE cablelash::eval benchmark::benchmark cablelash_warnings)
add_executable(bench_adaptive_cable ${CMAKE_CURRENT_SOURCE_DIR}/bench_adaptive_cable.cpp)
target_link_libraries(bench_adaptive_cable PRIVATE cablelash::eval cablelash_warnings)
add_executable(polymer_pulse ${CMAKE_CURRENT_SOURCE_DIR}/polymer_pulse.cpp)
target_link_libraries(polymer_pulse PRIVATE cablelash::eval cablelash_warnings)
