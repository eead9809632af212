# End-to-end cases of `cablelash sweep` (see cablelash_e2e in ../CMakeLists.txt).
set(params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json)
set(sine "sine:amp=10,freq=0.1")

cablelash_e2e(sweep.help EXIT 0 STDOUT "--shard" COMMAND sweep --help)
cablelash_e2e(sweep.small EXIT 0 STDERR "cablelash sweep: 13 runs \\(13 now, 0 resumed\\), 0 failed"
  FILE sweep.csv sweep.json NO_FILE sweep.csv.partial
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 12 --settle 4 --zeta 0.5:2:3 --omega 10:160:3
          --spacing log --zhou-k 1,3 --summary sweep.json --refine --refine-evals 10 -o sweep.csv)
# Not a terminal: progress as plain lines ("sweep: 0/7 runs (0%), ..."), no carriage returns.
cablelash_e2e(sweep.progress_lines EXIT 0 STDERR "^sweep: 7/7 runs \\(100%\\), [0-9.]+ runs/s, ETA 0:00$"
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 6 --settle 2 --zeta 0.5:2:2 --omega 10:100:2
          -o s.csv)
cablelash_e2e(sweep.to_stdout EXIT 0 STDOUT "^3,smooth,,0\\.5,10,0,0,ok,"
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 6 --settle 2 --zeta 0.5:2:2 --omega 10:100:2
          -q -o -)
cablelash_e2e(sweep.cable_failures_are_rows EXIT 0 STDOUT ",CV_TOO_MUCH_WORK,.*CVode"
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 --zeta 1:1:1 --omega 50:50:1
          --plant cable --set solver.max_steps=3 -q -o -)
cablelash_e2e(sweep.bad_grid EXIT 2 STDERR "--zeta: expected LO:HI:N"
  COMMAND sweep --params ${params} --trajectory ${sine} --zeta 1:2 -o s.csv)
cablelash_e2e(sweep.bad_shard EXIT 2 STDERR "shard: expected I/N with 0 <= I < N, got \"4/4\""
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 --shard 4/4 -o s.csv)
cablelash_e2e(sweep.refine_needs_summary EXIT 2 STDERR "--summary"
  COMMAND sweep --params ${params} --trajectory ${sine} --refine -o s.csv)
cablelash_e2e(sweep.bad_limit EXIT 2 STDERR "max-saturation-fraction"
  COMMAND sweep --params ${params} --trajectory ${sine} --max-saturation-fraction 2 -o s.csv)
# A device takes the table as docs/cli.md documents (no journal beside it).
cablelash_e2e(sweep.device_output_written EXIT 0 NO_FILE /dev/null.partial
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 -o /dev/null -q)
cablelash_e2e(sweep.resume_to_stdout EXIT 2 STDERR "--resume: needs an output file, not stdout or a device"
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 --resume -o -)

# SIGKILL in the middle of a sweep, --resume, and the table equals an uninterrupted one;
# the thread count changes nothing; Slurm's array variables pick the shard.
add_test(NAME e2e.sweep.kill_and_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/sweep_kill_resume.sh $<TARGET_FILE:cablelash> ${params}
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/sweep_kill_resume)
set_tests_properties(e2e.sweep.kill_and_resume PROPERTIES TIMEOUT 600)
# Rows stream: the peak memory of a 150 x 150 grid is that of a 15 x 15 one.
add_test(NAME e2e.sweep.memory_does_not_grow_with_the_grid
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/sweep_streams_rows.sh $<TARGET_FILE:cablelash> ${params}
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/sweep_streams_rows)
set_tests_properties(e2e.sweep.memory_does_not_grow_with_the_grid PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)

# `sweep --adaptive rls`: λ a third axis; each row is `evaluate --adaptive rls` on its point,
# threads and shards + merge give the same bytes (docs/sweep.md).
set(_adaptive_plot 0)
if(CABLELASH_MODULE_plot AND CABLELASH_MODULE_report)
  set(_adaptive_plot 1)
endif()
add_test(NAME e2e.sweep.adaptive_lambda_axis
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/sweep_adaptive.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/sweep.adaptive ${_adaptive_plot} ${CABLELASH_SYSTEM_PYTHON})
set_tests_properties(e2e.sweep.adaptive_lambda_axis PROPERTIES TIMEOUT 300 ENVIRONMENT
  "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
cablelash_e2e(sweep.adaptive_bad_lambda EXIT 2 STDERR "--forgetting: a forgetting factor must be in .0, 1., got 1.5"
  NO_FILE s.csv
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --forgetting 0.999,1.5 -o s.csv)
cablelash_e2e(sweep.adaptive_bad_lambda_grid EXIT 2 STDERR "--forgetting: expected LO:HI:N"
  NO_FILE s.csv
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --forgetting 0.99:0.999 -o s.csv)
cablelash_e2e(sweep.adaptive_lambda_log_needs_memory EXIT 2 STDERR "--forgetting: log spacing .* needs HI < 1"
  NO_FILE s.csv
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --forgetting 0.99:1:3 --spacing log -o s.csv)
cablelash_e2e(sweep.adaptive_lambda_twice EXIT 2 STDERR "forgetting: 0.999 is given twice"
  NO_FILE s.csv
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --forgetting 0.999,0.999 -o s.csv)
cablelash_e2e(sweep.forgetting_without_adaptive EXIT 2 STDERR "--forgetting, --initial-params, --initial-guess, --update-rate: only with --adaptive rls"
  NO_FILE s.csv
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 --forgetting 0.99 -o s.csv)
cablelash_e2e(sweep.adaptive_no_refine EXIT 2 STDERR "--refine: .*not with --adaptive rls"
  NO_FILE s.csv
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls --refine
          --summary s.json -o s.csv)
cablelash_e2e(sweep.adaptive_bad_guess EXIT 2 STDERR "--initial-guess: expected 3 numbers"
  NO_FILE s.csv
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --initial-guess 1,2 -o s.csv)
# The drifting backlash plant (polymer's relaxing pretension) under an adaptive sweep.
cablelash_e2e(sweep.adaptive_drift EXIT 0 STDOUT "\"drift\":\\{\"alpha\":1\\.0,\"kind\":\"relaxation\".*\n3,smooth,,1,50,0,0,0\\.999,0,ok,"
  COMMAND sweep --params ${params} --scenario polymer --trajectory "sine:amp=45,freq=0.05" --duration 30 --rate 200
          --settle 20 --zeta 1:1:1 --omega 50:50:1 --zhou-k none --adaptive rls --forgetting 0.999
          --drift relaxation -q -o -)
cablelash_e2e(sweep.drift_without_adaptive EXIT 2 STDERR "--drift: in a sweep only with --adaptive rls"
  NO_FILE s.csv
  COMMAND sweep --params ${params} --scenario polymer --trajectory ${sine} --duration 2 --settle 1
          --drift relaxation -o s.csv)
# --confirm-plant cable is checked before the sweep's work, as --plant cable (evaluate.cmake).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/sweep-catheter-deg.params.json
  "{\"schema_version\": 1, \"model\": \"backlash\", \"m\": 1.815, \"c_r\": 1.97, \"c_l\": -1.81}\n")
cablelash_e2e(sweep.confirm_cable_mismatch_refused EXIT 65
  STDERR "--confirm-plant cable: scenario laprotek is not the device of --params .*m off by 81\\.5 %"
  NO_FILE s.csv s.json
  COMMAND sweep --params ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/sweep-catheter-deg.params.json --trajectory ${sine}
          --duration 2 --settle 1 --zeta 1:1:1 --omega 50:50:1 --confirm 1 --confirm-plant cable
          --summary s.json -o s.csv)
# A cable-plant sweep records the check in its summary.
cablelash_e2e(sweep.cable_check_in_the_summary EXIT 0
  STDOUT "\"cable_plant_check\": \\{\n *\"allow_mismatch\": false,.*\"matches\": true,"
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 1 --settle 0.5 --zeta 1:1:1 --omega 50:50:1
          --plant cable --set plant.N=6 --summary - -o s.csv -q)
