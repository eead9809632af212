# Benchmarks of the cable plant (CVODE): laprotek 60 s at N = 20, and cost vs N.
add_executable(bench_plant ${CMAKE_CURRENT_SOURCE_DIR}/bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE cablelash::eval benchmark::benchmark cablelash_warnings)
target_compile_definitions(bench_plant PRIVATE CABLELASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Solver-setting experiments (docs/plant.md, "Performance"): plant_tune N DURATION REPEATS [variants].
add_executable(plant_tune ${CMAKE_CURRENT_SOURCE_DIR}/plant_tune.cpp)
target_link_libraries(plant_tune PRIVATE cablelash::eval cablelash_warnings)
# The laprotek actuator calibration scan (docs/plant.md, "Calibration").
add_executable(plant_calibrate ${CMAKE_CURRENT_SOURCE_DIR}/plant_calibrate.cpp)
target_link_libraries(plant_calibrate PRIVATE cablelash::eval cablelash_warnings)
# The backlash plant's cost per run, at 1 kHz and at coarse command rates.
add_executable(bench_backlash_plant ${CMAKE_CURRENT_SOURCE_DIR}/bench_backlash_plant.cpp)
target_link_libraries(bench_backlash_plant PRIVATE cablelash::eval benchmark::benchmark cablelash_warnings)
target_compile_definitions(bench_backlash_plant PRIVATE CABLELASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
