# Benchmarks of the CSV reader, batch identification and RLS (not timed tests; none run
# in CI). bench/identify_compare.py runs them beside their Python and C peers on the same
# file and prints the ratios (see docs/identify.md).
add_executable(cablelash_log_make log_make.cpp)
target_link_libraries(cablelash_log_make PRIVATE cablelash::eval cablelash_warnings)

foreach(b IN ITEMS bench_csv_reader bench_rls)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE cablelash::eval benchmark::benchmark cablelash_warnings)
endforeach()
