# End-to-end cases of `cablelash merge` (see cablelash_e2e in ../CMakeLists.txt).
cablelash_e2e(merge.help EXIT 0 STDOUT "shards" COMMAND merge --help)
cablelash_e2e(merge.no_inputs EXIT 2 STDERR "shards" COMMAND merge -o sweep.csv)
cablelash_e2e(merge.missing_file EXIT 66 STDERR "nope.csv" NO_FILE sweep.csv COMMAND merge nope.csv -o sweep.csv)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/not_a_sweep.csv "t,u\n0,1\n")
cablelash_e2e(merge.not_a_sweep EXIT 65 STDERR "not_a_sweep.csv:1: not a cablelash sweep table" NO_FILE sweep.csv
  COMMAND merge ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/not_a_sweep.csv -o sweep.csv)
# Shards (a Slurm-style array, ids from 1) merged are byte for byte the unsharded table;
# a missing shard and a shard of another sweep are refused.
add_test(NAME e2e.merge.shards_equal_the_whole_sweep
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/sweep_merge.sh $<TARGET_FILE:cablelash>
          ${PROJECT_SOURCE_DIR}/data/params/laprotek.json ${CMAKE_CURRENT_BINARY_DIR}/e2e/sweep_merge)
set_tests_properties(e2e.merge.shards_equal_the_whole_sweep PROPERTIES TIMEOUT 600)
# Rows stream: the peak memory of merging a 150 x 150 grid's shards is that of a 15 x 15 one.
add_test(NAME e2e.merge.memory_does_not_grow_with_the_rows
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/merge_streams_rows.sh $<TARGET_FILE:cablelash>
          ${PROJECT_SOURCE_DIR}/data/params/laprotek.json ${CMAKE_CURRENT_BINARY_DIR}/e2e/merge_streams_rows)
set_tests_properties(e2e.merge.memory_does_not_grow_with_the_rows PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
# More shards than the soft open-file limit: merged (the limit raised within the hard one);
# past the hard limit: refused with exit 2 before any work.
add_test(NAME e2e.merge.more_shards_than_the_soft_open_file_limit
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/merge_many_shards.sh $<TARGET_FILE:cablelash>
          ${PROJECT_SOURCE_DIR}/data/params/laprotek.json ${CMAKE_CURRENT_BINARY_DIR}/e2e/merge_many_shards)
set_tests_properties(e2e.merge.more_shards_than_the_soft_open_file_limit PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
