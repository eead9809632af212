# End-to-end cases of `cablelash simulate` (see cablelash_e2e in ../CMakeLists.txt).
# Short runs (a few tenths of a second simulated) so the suite stays fast.
cablelash_e2e(simulate.laprotek_log EXIT 0
  STDERR "samples to log.csv"
  FILE log.csv log.csv.meta.json
  COMMAND simulate --scenario laprotek --duration 0.5 --set plant.N=6 -o log.csv)
cablelash_e2e(simulate.truth_radians EXIT 0
  FILE log.csv log.csv.meta.json
  COMMAND simulate --scenario laprotek --trajectory sine:amp=0.2,freq=1 --angle-units rad
          --duration 0.3 --rate 100 --truth --set plant.N=4 -o log.csv)
cablelash_e2e(simulate.polymer_to_stdout EXIT 0
  STDOUT "^t,command,motor,output$"
  NO_FILE -.meta.json
  COMMAND simulate --scenario polymer --duration 0.2 --rate 50 -q)
cablelash_e2e(simulate.step_limit_names_cvode_flag EXIT 70
  STDERR "CV_TOO_MUCH_WORK at t = [0-9.e-]+ s \\(last step size"
  NO_FILE log.csv log.csv.meta.json
  COMMAND simulate --scenario laprotek --duration 1 --set solver.max_steps=10 -o log.csv)
cablelash_e2e(simulate.unknown_scenario_key EXIT 65
  STDERR "plant\\.muu: unknown key"
  NO_FILE log.csv
  COMMAND simulate --scenario laprotek --set plant.muu=0.1 -o log.csv)
cablelash_e2e(simulate.out_of_range_value EXIT 65
  STDERR "plant\\.mu: must be >= 0, got -0\\.1"
  COMMAND simulate --scenario laprotek --set plant.mu=-0.1 -o log.csv)
cablelash_e2e(simulate.missing_scenario_file EXIT 66
  STDERR "scenario \"no-such-scenario\\.json\" is neither a bundled scenario \\(laprotek, polymer\\) nor a file"
  COMMAND simulate --scenario no-such-scenario.json -o log.csv)
cablelash_e2e(simulate.bad_trajectory EXIT 2
  COMMAND simulate --scenario laprotek --trajectory sine:amp=1,frq=2 -o log.csv)
cablelash_e2e(simulate.command_and_trajectory_exclude EXIT 2
  COMMAND simulate --command c.csv --trajectory sine:amp=1,freq=1)
# simulate -> identify: the log simulate writes is what identify reads (laprotek, 20 s).
add_test(NAME e2e.simulate_then_identify
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/simulate_identify.sh $<TARGET_FILE:cablelash>
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/simulate_identify)
set_tests_properties(e2e.simulate_then_identify PROPERTIES TIMEOUT 600)
# A scenario file that is not bundled: the LuGre variant of laprotek.
cablelash_e2e(simulate.lugre_scenario_file EXIT 0
  STDERR "samples to log.csv"
  FILE log.csv log.csv.meta.json
  COMMAND simulate --scenario ${PROJECT_SOURCE_DIR}/data/scenarios/laprotek-lugre.json --duration 0.5 -o log.csv)
# The log and its metadata are one result: no log is left when the metadata cannot be written.
cablelash_e2e(simulate.unwritable_metadata_leaves_no_log EXIT 73
  STDERR "/nonexistent-dir/meta.json"
  NO_FILE log.csv
  COMMAND simulate --scenario laprotek --duration 0.05 --set plant.N=4 -o log.csv
          --meta /nonexistent-dir/meta.json)
cablelash_e2e(simulate.negative_duration EXIT 2 STDERR "--duration: must be a finite number > 0, got -1"
  COMMAND simulate --scenario laprotek --duration -1)
# --set reaches every key of docs/scenario-keys.md, the sensors included.
cablelash_e2e(simulate.set_sensor_key EXIT 65 STDERR "scenario laprotek: sensors\\.noise_std_deg: must be >= 0, got -1"
  NO_FILE log.csv
  COMMAND simulate --scenario laprotek --duration 0.05 --set sensors.noise_std_deg=-1 -o log.csv)
cablelash_e2e(simulate.log_onto_metadata_is_refused EXIT 2 STDERR "are the same file"
  NO_FILE log.csv
  COMMAND simulate --scenario laprotek --duration 0.05 --set plant.N=4 -o log.csv --meta log.csv)

# Files are never lost: outputs onto inputs, two outputs onto one file, /dev/null, FIFOs,
# symbolic links, SIGINT/SIGTERM in the write phase, stale temporaries (e2e/files_kept.sh).
add_test(NAME e2e.files_kept
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/files_kept.sh $<TARGET_FILE:cablelash>
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/files_kept)
set_tests_properties(e2e.files_kept PROPERTIES TIMEOUT 300)
