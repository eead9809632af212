# `cablelash export`'s generated C per step against the batch inverse per sample
# (docs/export.md): bench_export [SAMPLES] compiles the generated C with cc -O2 in a
# temporary folder and prints ns per step beside compute_inverse / compute_pi_inverse.
add_executable(bench_export bench_export.cpp)
target_link_libraries(bench_export PRIVATE cablelash::io cablelash_warnings)
