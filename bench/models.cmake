# Prandtl–Ishlinskii: applying the model (the register-block loop against a naive peer
# with a virtual call per sample and operator) and fitting K = 20 plays to 10^6 samples
# by NNLS (docs/models.md).
add_executable(bench_pi bench_pi.cpp)
target_link_libraries(bench_pi PRIVATE cablelash::identify benchmark::benchmark cablelash_warnings)
# Issue 16's variants (asymmetric, rate-dependent PI) against the classical PI on the
# catheter logs' held-out halves: a measurement for docs/models.md (pi_variants DIR).
add_executable(pi_variants pi_variants.cpp)
target_link_libraries(pi_variants PRIVATE cablelash::identify cablelash_warnings)
