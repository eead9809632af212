# End-to-end cases of `cablelash plot` (built with CABLELASH_WITH_PLOTS).
set(PLOT_LOG ${PROJECT_SOURCE_DIR}/data/logs/laprotek.csv)
set(PLOT_PARAMS ${PROJECT_SOURCE_DIR}/data/params/laprotek.json)

cablelash_e2e(plot.loop EXIT 0 STDERR "plot loop: 900x700 px -> loop\\.png" FILE loop.png
  COMMAND plot loop ${PLOT_LOG} ${PLOT_PARAMS} -o loop.png)
cablelash_e2e(plot.residuals_svg EXIT 0 FILE res.svg
  COMMAND plot residuals ${PLOT_PARAMS} ${PLOT_LOG} -o res.svg)
cablelash_e2e(plot.inverses_size_dpi EXIT 0 STDERR "1600x1200 px" FILE inv.png
  COMMAND plot inverses ${PLOT_PARAMS} --size 1600x1200 --dpi 200 --zeta 0.7 --omega 30 -o inv.png)
cablelash_e2e(plot.unknown_kind EXIT 2 STDERR "unknown kind 'pie'; kinds are: loop, residuals" NO_FILE x.png
  COMMAND plot pie ${PLOT_PARAMS} -o x.png)
cablelash_e2e(plot.missing_file EXIT 66 STDERR "nope\\.csv: cannot open" NO_FILE x.png
  COMMAND plot loop nope.csv -o x.png)
cablelash_e2e(plot.bad_size EXIT 2 STDERR "--size: expected WIDTHxHEIGHT" NO_FILE x.png
  COMMAND plot inverses ${PLOT_PARAMS} --size 12 -o x.png)
cablelash_e2e(plot.too_small EXIT 2 STDERR "figure size must be 64\\.\\.20000 px" NO_FILE x.png
  COMMAND plot inverses ${PLOT_PARAMS} --size 20x20 -o x.png)
cablelash_e2e(plot.wrong_file_kind EXIT 65 STDERR "a simulate log without its \\.meta\\.json naming the command file" NO_FILE x.png
  COMMAND plot tracking ${PLOT_LOG} -o x.png)
cablelash_e2e(plot.unwritable EXIT 73 STDERR "nodir/x\\.png"
  COMMAND plot inverses ${PLOT_PARAMS} -o nodir/x.png)
cablelash_e2e(plot.adaptive_missing_run EXIT 66 STDERR "nope\\.csv" NO_FILE x.png
  COMMAND plot adaptive nope.csv -o x.png)
# evaluate --inverse none and --adaptive rls, then `plot adaptive` (good and bad cases) and
# `report --evaluation` with its fig-adaptive.png (e2e/plot_adaptive.sh).
add_test(NAME e2e.plot.adaptive_runs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/plot_adaptive.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/plot.adaptive_runs)
set_tests_properties(e2e.plot.adaptive_runs PROPERTIES TIMEOUT 300 ENVIRONMENT "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# validate --cross on the bundled logs, then `plot cross` from its CSV and its JSON (e2e/plot_cross.sh).
add_test(NAME e2e.plot.cross_from_validate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/plot_cross.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/plot.cross_from_validate)
set_tests_properties(e2e.plot.cross_from_validate PROPERTIES TIMEOUT 120 ENVIRONMENT "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# Hand-edited cross matrices (issue 28): an rms below 0 or a string, a label past 256
# characters (100,000 failed an OpenCV assertion, exit 70): refused naming the entry.
set(_cross_dir ${CMAKE_CURRENT_BINARY_DIR}/e2e-data)
file(WRITE ${_cross_dir}/cross-negative.json "{\"cross\": {\"fitted_on\": [\"a\", \"b\"], \"scored_on\": [\"a\", \"b\"], \"rms\": [[0.5, -1], [0.7, 0.4]], \"unit\": \"deg\"}}\n")
file(WRITE ${_cross_dir}/cross-string.json "{\"cross\": {\"fitted_on\": [\"a\"], \"scored_on\": [\"a\"], \"rms\": [[\"x\"]], \"unit\": \"deg\"}}\n")
string(REPEAT "a" 100000 _long_label)
file(WRITE ${_cross_dir}/cross-long-label.json "{\"cross\": {\"fitted_on\": [\"${_long_label}\"], \"scored_on\": [\"a\"], \"rms\": [[0.5]], \"unit\": \"deg\"}}\n")
cablelash_e2e(plot.cross_negative_rms_refused EXIT 65 STDERR "cross-negative.json: cross.rms\\[0\\]\\[1\\]: must be a finite number >= 0, got -1"
  NO_FILE c.png COMMAND plot cross ${_cross_dir}/cross-negative.json -o c.png)
cablelash_e2e(plot.cross_string_rms_refused EXIT 65 STDERR "cross-string.json: cross.rms\\[0\\]\\[0\\]: must be a number >= 0 or null"
  NO_FILE c.png COMMAND plot cross ${_cross_dir}/cross-string.json -o c.png)
cablelash_e2e(plot.cross_long_label_refused EXIT 65 STDERR "cross.fitted_on\\[0\\]: 100000 characters, at most 256"
  NO_FILE c.png COMMAND plot cross ${_cross_dir}/cross-long-label.json -o c.png)
