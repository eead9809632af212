# The stepping compensator (issue 27): ns per step beside the batch compensate and a
# plain loop of the same arithmetic (docs/deploy.md).
add_executable(bench_compensator bench_compensator.cpp)
target_link_libraries(bench_compensator PRIVATE cablelash::core benchmark::benchmark cablelash_warnings)
