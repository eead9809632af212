# Benchmarks of the cable plant (CVODE): laprotek 60 s at N = 20, and cost vs N.
add_executable(bench_plant ${CMAKE_CURRENT_SOURCE_DIR}/bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE cablelash::core benchmark::benchmark cablelash_warnings)
