# The stepping compensator (issue 27): ns per step beside the batch compensate, a plain
# loop of the same arithmetic and `cablelash export`'s generated C (docs/deploy.md). The
# generated C is written at build time by the built `cablelash export` from the two params
# files in compensator_params/ (the bench's own models) and compiled in as C99.
enable_language(C)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/compensator_generated)
set(params_dir ${CMAKE_CURRENT_SOURCE_DIR}/compensator_params)
add_custom_command(
  OUTPUT ${gen_dir}/bench_bl.c ${gen_dir}/bench_bl.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND $<TARGET_FILE:cablelash> export --params ${params_dir}/backlash.json --inverse smooth
          --zeta 1 --omega 50 --rate 1000 --prefix bench_bl -q -o ${gen_dir}/bench_bl.c
  DEPENDS cablelash ${params_dir}/backlash.json
  COMMENT "cablelash export: the bench's backlash smooth inverse as C"
  VERBATIM)
add_custom_command(
  OUTPUT ${gen_dir}/bench_pi10.c ${gen_dir}/bench_pi10.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND $<TARGET_FILE:cablelash> export --params ${params_dir}/pi10.json --inverse exact
          --rate 1000 --prefix bench_pi10 -q -o ${gen_dir}/bench_pi10.c
  DEPENDS cablelash ${params_dir}/pi10.json
  COMMENT "cablelash export: the bench's ten-play PI exact inverse as C"
  VERBATIM)
add_executable(bench_compensator bench_compensator.cpp ${gen_dir}/bench_bl.c ${gen_dir}/bench_pi10.c)
# As docs/export.md tells a firmware build to compile it: C99, no contraction.
set_source_files_properties(${gen_dir}/bench_bl.c ${gen_dir}/bench_pi10.c PROPERTIES
  COMPILE_OPTIONS "-std=c99;-ffp-contract=off;-Wall;-Wextra;-Werror;-pedantic")
target_include_directories(bench_compensator PRIVATE ${gen_dir})
target_link_libraries(bench_compensator PRIVATE cablelash::core benchmark::benchmark cablelash_warnings)
