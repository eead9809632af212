# End-to-end cases of `cablelash identify-actuator` and `--actuator` (docs/adaptive.md).
set(params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json)
# A log of command and motor: the bundled laprotek log (its motor follows a 10 deg sine).
set(log ${PROJECT_SOURCE_DIR}/data/logs/laprotek.csv)
cablelash_e2e(identify_actuator.laprotek_log EXIT 0 STDERR "omega_n [0-9.e+]+ rad/s, zeta .* % of the motor's range"
  FILE actuator.json
  COMMAND identify-actuator ${log} --command-col command --motor-col motor --time-col t --max-iterations 20
          -o actuator.json)
cablelash_e2e(identify_actuator.to_stdout EXIT 0 STDOUT "\"model\": \"pid_servo\""
  COMMAND identify-actuator ${log} --command-col command --motor-col motor --max-iterations 5 -o - -q)
# A term held at 0 is written as 0.
cablelash_e2e(identify_actuator.held_terms EXIT 0 STDOUT "\"coulomb\": 0\\.0,"
  COMMAND identify-actuator ${log} --no-load --no-integral --max-iterations 5 -o - -q)
cablelash_e2e(identify_actuator.missing_column EXIT 65 STDERR "column \"nope\" not found" NO_FILE a.json
  COMMAND identify-actuator ${log} --command-col nope --motor-col motor -o a.json)
cablelash_e2e(identify_actuator.missing_log EXIT 66 STDERR "nope.csv" NO_FILE a.json
  COMMAND identify-actuator nope.csv -o a.json)
add_test(NAME e2e.identify_actuator.then_evaluate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/actuator_evaluate.sh $<TARGET_FILE:cablelash>
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/actuator_evaluate ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.identify_actuator.then_evaluate PROPERTIES TIMEOUT 600)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/bad-actuator.json
  "{\"schema_version\": 2, \"model\": \"pid_servo\", \"kp\": -3, \"ki\": 0, \"kd\": 1, \"accel_limit\": 1, \"viscous\": 0, \"coulomb\": 0, \"load_width\": 1, \"dead_time\": 0}\n")
cablelash_e2e(identify_actuator.bad_actuator_file EXIT 65 STDERR "bad-actuator.json: kp: must be > 0, got -3"
  NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory sine:amp=10,freq=0.1 --duration 2 --settle 1
          --actuator ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/bad-actuator.json -o run.csv)
# An actuator.json of the first, kinematic model: refused with what to do.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/v1-actuator.json
  "{\"schema_version\": 1, \"model\": \"second_order_limited\", \"omega_n\": 300, \"zeta\": 1, \"gain\": 1, \"rate_limit\": 1, \"accel_limit\": 1, \"dead_time\": 0}\n")
cablelash_e2e(identify_actuator.schema_1_actuator_file EXIT 65 STDERR "v1-actuator.json: schema_version 1 .* is no longer read: fit the log again"
  NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory sine:amp=10,freq=0.1 --duration 2 --settle 1
          --actuator ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/v1-actuator.json -o run.csv)
cablelash_e2e(identify_actuator.actuator_on_the_cable_plant EXIT 2 STDERR "--actuator: for --plant backlash"
  NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory sine:amp=10,freq=0.1 --duration 2 --settle 1 --plant cable
          --actuator ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/bad-actuator.json -o run.csv)
