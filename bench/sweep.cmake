# Benchmarks of the sweep: the 50 x 50 backlash-plant grid on 1 and 2 threads, the 20 x 20
# cable-plant grid; and bench/sweep_python.py, the same closed loop in Python.
add_executable(bench_sweep ${CMAKE_CURRENT_SOURCE_DIR}/bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE cablelash::eval benchmark::benchmark cablelash_warnings)
target_compile_definitions(bench_sweep PRIVATE CABLELASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
