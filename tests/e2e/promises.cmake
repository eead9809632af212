# Issue 17: one bound on the smooth filter for every command, bounds before work, and the
# one-line flag-naming messages of the exit-code table (docs/cli.md, "Exit codes") (docs/output-set.md for the files).
set(_pp ${PROJECT_SOURCE_DIR}/data/params/laprotek.json)
set(_loop --params ${_pp} --trajectory sine:amp=10,freq=0.1 --duration 4 --settle 1)
# The filter's fastest pole against the samples' Nyquist rate (compensate's bound).
cablelash_e2e(promises.evaluate_omega_2e12 EXIT 2
  STDERR "--omega: with --zeta, puts the filter's fastest pole .* at 2e\\+12 rad/s, above 100 x the Nyquist rate pi x 1000 Hz of the desired samples"
  NO_FILE r.csv r.csv.metrics.json COMMAND evaluate ${_loop} --omega 2e12 -o r.csv)
cablelash_e2e(promises.evaluate_omega_1e10_names_omega EXIT 2 STDERR "^cablelash: error: --omega: with --zeta"
  NO_FILE r.csv COMMAND evaluate ${_loop} --omega 1e10 -o r.csv)
cablelash_e2e(promises.evaluate_zeta_1e300 EXIT 2 STDERR "--zeta: with --omega, puts the filter's fastest pole"
  NO_FILE r.csv COMMAND evaluate ${_loop} --zeta 1e300 -o r.csv)
cablelash_e2e(promises.sweep_omega_past_the_bound_is_no_best EXIT 0 STDOUT "\"best\": null"
  FILE s.csv NO_FILE s.csv.partial
  COMMAND sweep ${_loop} --zeta 1:1:1 --omega 1e12:2e12:2 --zhou-k none --no-none --no-exact -o s.csv --summary - -q)
# Bounds before work, with the estimate.
# A sweep's rows stream to its table (docs/sweep.md): memory holds the runs in flight and
# a reorder window, the grid's size is bounded by the disk the table needs.
cablelash_e2e(promises.sweep_grid_bounded_by_disk EXIT 73
  STDERR "-o s.csv: the table in .* needs about [0-9.]+ TB \\(10000000003 rows of up to [0-9]+ B, the journal and its copy at the end\\), and .* are free there: a smaller grid \\(--zeta, --omega\\) or --shard I/N"
  NO_FILE s.csv s.csv.partial
  COMMAND sweep ${_loop} --zeta 0.5:2:100000 --omega 10:200:100000 --threads 2 --max-memory 4G -o s.csv)
# 22,502 rows that held 21 MB (and were refused at --max-memory 20M) now stream: accepted,
# the estimate names the window, not the grid.
cablelash_e2e(promises.sweep_rows_stream_within_max_memory EXIT 0
  FILE s.csv s.json NO_FILE s.csv.partial
  COMMAND sweep --params ${_pp} --trajectory sine:amp=10,freq=0.1 --duration 0.3 --settle 0.1
          --zeta 0.5:2:150 --omega 10:200:150 --zhou-k none --threads 2 --max-memory 20M -o s.csv --summary s.json -q)
cablelash_e2e(promises.sweep_estimate_names_the_reorder_window EXIT 2
  STDERR "--max-memory: --duration and --rate ask for about .* \\(4001 samples x 100 B x 2 runs at once \\+ 16 rows x 1200 B \\(the reorder window\\)\\)"
  NO_FILE s.csv s.csv.partial
  COMMAND sweep ${_loop} --zeta 0.5:2:150 --omega 10:200:150 --threads 2 --max-memory 100k -o s.csv)
cablelash_e2e(promises.evaluate_duration_100000 EXIT 2
  STDERR "--max-memory: --duration and --rate ask for about 70 GB of memory \\(100000001 samples x 700 B\\)"
  NO_FILE r.csv COMMAND evaluate --params ${_pp} --trajectory sine:amp=10,freq=0.1 --duration 100000 --max-memory 4G -o r.csv)
cablelash_e2e(promises.evaluate_cycle_1e-9 EXIT 2
  STDERR "--cycle: must be at least the sampling interval 0.001 s .*, got 1e-09"
  NO_FILE r.csv COMMAND evaluate ${_loop} --cycle 1e-9 -o r.csv)
if(CABLELASH_MODULE_plot AND CABLELASH_MODULE_report)
  cablelash_e2e(promises.plot_inverses_period_1e9 EXIT 2
    STDERR "--max-memory: --period ask for about 192 TB of memory \\([0-9.e+]+ samples x 128 B\\)"
    NO_FILE i.png COMMAND plot inverses ${_pp} --period 1e9 -o i.png)
  cablelash_e2e(promises.plot_jpg_refused EXIT 2 STDERR "-o x.jpg: cablelash draws PNG \\(.png\\) and SVG \\(.svg\\), not"
    NO_FILE x.jpg COMMAND plot inverses ${_pp} -o x.jpg)
endif()
# Messages: the flag, one line, the documented code (docs/cli.md).
cablelash_e2e(promises.evaluate_set_names_the_flag EXIT 2 STDERR "^cablelash: error: --set: must be KEY=VALUE"
  NO_FILE r.csv COMMAND evaluate ${_loop} --set nokey -o r.csv)
cablelash_e2e(promises.sweep_set_names_the_flag EXIT 2 STDERR "^cablelash: error: --set: must be KEY=VALUE"
  NO_FILE s.csv COMMAND sweep ${_loop} --set nokey -o s.csv)
cablelash_e2e(promises.evaluate_forgetting_without_rls EXIT 2 STDERR "--forgetting: only with --adaptive rls"
  NO_FILE r.csv COMMAND evaluate ${_loop} --forgetting 0.9 -o r.csv)
cablelash_e2e(promises.evaluate_estimates_without_rls EXIT 2 STDERR "--estimates: only with --adaptive rls"
  NO_FILE r.csv e.csv COMMAND evaluate ${_loop} --estimates e.csv -o r.csv)
cablelash_e2e(promises.evaluate_two_stdouts EXIT 2 STDERR "-o - \\(stdout\\) and --metrics - \\(stdout\\) both go to stdout"
  COMMAND evaluate ${_loop} -o - --metrics -)
cablelash_e2e(promises.sweep_two_stdouts EXIT 2 STDERR "-o - \\(stdout\\) and --summary - \\(stdout\\) both go to stdout"
  COMMAND sweep ${_loop} -o - --summary -)
cablelash_e2e(promises.evaluate_actuator_given_a_params_file EXIT 65
  STDERR "laprotek.json: is a parameter file of identify \\(its backlash or hysteresis model\\), not an actuator file"
  NO_FILE r.csv COMMAND evaluate ${_loop} --actuator ${_pp} -o r.csv)
cablelash_e2e(promises.identify_actuator_one_column_twice EXIT 2
  STDERR "--command-col and --motor-col are the same column \"motor\""
  NO_FILE a.json COMMAND identify-actuator ${PROJECT_SOURCE_DIR}/data/logs/laprotek.csv --command-col motor --motor-col motor -o a.json)
add_test(NAME e2e.promises.messages
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/promises_messages.sh $<TARGET_FILE:cablelash> ${_pp}
          ${CABLELASH_E2E_SCRATCH}/promises_messages)
set_tests_properties(e2e.promises.messages PROPERTIES TIMEOUT 300)
# Issue 18: every file a command writes records its provenance, with hashes recomputed apart.
find_program(CABLELASH_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CABLELASH_SYSTEM_PYTHON)
  find_program(CABLELASH_SYSTEM_PYTHON NAMES python3)
endif()
add_test(NAME e2e.promises.provenance_files
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/provenance_files.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/promises_provenance_files ${CABLELASH_SYSTEM_PYTHON})
set_tests_properties(e2e.promises.provenance_files PROPERTIES TIMEOUT 300)
# Start-up: no figures' libraries (and at most 40 in all) in any command but plot, report, demo.
if(TARGET cablelash-figures)
  add_test(NAME e2e.promises.startup_libraries
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/startup_libraries.sh $<TARGET_FILE:cablelash>)
endif()
# --allow-mismatch overrides the cable plant's check; without a cable plant it did nothing.
cablelash_e2e(promises.evaluate_allow_mismatch_needs_the_cable_plant EXIT 2
  STDERR "^cablelash: error: --allow-mismatch: only with the cable plant \\(--plant cable"
  NO_FILE r.csv COMMAND evaluate ${_loop} --allow-mismatch -o r.csv)
cablelash_e2e(promises.sweep_allow_mismatch_needs_the_cable_plant EXIT 2
  STDERR "^cablelash: error: --allow-mismatch: only with the cable plant"
  NO_FILE s.csv COMMAND sweep ${_loop} --plant params:${_pp} --allow-mismatch -o s.csv)
# Bundled data carries no machine's path (scripts/make-data: CABLELASH_PROVENANCE_CWD=.).
add_test(NAME e2e.promises.bundled_data_records_no_machine_path
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/bundled_data_provenance.sh $<TARGET_FILE:cablelash> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/bundled_data_provenance)
