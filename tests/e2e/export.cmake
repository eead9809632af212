# End-to-end cases of `cablelash export` (docs/export.md): both files written, refusals as
# compensate's (the same flags, the same messages and codes: e2e/export_refusals.sh).
set(src ${PROJECT_SOURCE_DIR})
cablelash_e2e(export.smooth EXIT 0 FILE comp.c FILE comp.h STDERR "backlash, inverse smooth, zeta 1, omega 50"
  COMMAND export --params ${src}/data/params/laprotek.json --inverse smooth --zeta 1 --omega 50 --rate 1000
          -o comp.c)
cablelash_e2e(export.float EXIT 0 FILE comp.c FILE comp.h STDERR "1000 Hz, float"
  COMMAND export --params ${src}/data/params/laprotek.json --inverse exact --rate 1000 --float -o comp.c)
cablelash_e2e(export.not_a_c_file EXIT 2 STDERR "-o: must be a file name ending in .c .*got comp.txt"
  NO_FILE comp.txt
  COMMAND export --params ${src}/data/params/laprotek.json --inverse exact --rate 1000 -o comp.txt)
cablelash_e2e(export.no_rate EXIT 2 STDERR "--rate"
  COMMAND export --params ${src}/data/params/laprotek.json --inverse exact -o comp.c)
cablelash_e2e(export.unwritable EXIT 73 STDERR "/nonexistent-dir/comp.c"
  COMMAND export --params ${src}/data/params/laprotek.json --inverse exact --rate 100 -o /nonexistent-dir/comp.c)
cablelash_e2e(export.missing_params EXIT 66 STDERR "nope.json" NO_FILE comp.c NO_FILE comp.h
  COMMAND export --params nope.json --inverse exact --rate 100 -o comp.c)
add_test(NAME e2e.export_refusals
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/export_refusals.sh $<TARGET_FILE:cablelash>
          ${src}/data/params/laprotek.json ${CABLELASH_E2E_SCRATCH}/export_refusals)
set_tests_properties(e2e.export_refusals PROPERTIES TIMEOUT 600)
