# End-to-end cases of `cablelash evaluate --adaptive rls` (docs/adaptive.md).
set(params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json)
set(sine "sine:amp=10,freq=0.1")

# From no knowledge (the inverse is `none` until RLS has seen both ways) to the plant's offsets.
cablelash_e2e(adaptive.rls_backlash EXIT 0
  STDERR "rls: [0-9]+ updates, [0-9]+ of 199 estimates accepted.*final m (1\\.000|0\\.999)[0-9]*, c_r 1\\.9[0-9]* deg"
  FILE run.csv run.csv.metrics.json run.csv.estimates.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 20 --settle 10 --adaptive rls
          --initial-guess 1,0,0 --update-rate 10 --cycle 10 -o run.csv)
cablelash_e2e(adaptive.estimates_columns EXIT 0 STDOUT "^t,m,c_r,c_l,m_2sigma,c_r_2sigma,c_l_2sigma,rls_m,"
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 12 --settle 2 --adaptive rls
          --estimates - -o run.csv -q)
cablelash_e2e(adaptive.metrics_per_cycle EXIT 0 STDOUT "\"max_error_per_cycle_deg\""
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 12 --settle 2 --adaptive rls
          --forgetting 0.999 --cycle 5 -o run.csv --metrics - -q)
cablelash_e2e(adaptive.polymer_relaxation EXIT 0 STDERR "\"?held: [0-9]+ warm-up, 0 covariance, 0 invalid"
  FILE run.csv.estimates.csv
  COMMAND evaluate --params ${params} --scenario polymer --trajectory "sine:amp=45,freq=0.05" --duration 60
          --rate 200 --settle 20 --adaptive rls --drift relaxation -o run.csv)
cablelash_e2e(adaptive.bad_guess EXIT 2 STDERR "--initial-guess: expected 3 numbers" NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --initial-guess 1,2 -o run.csv)
cablelash_e2e(adaptive.guess_not_a_backlash EXIT 2 STDERR "--initial-guess: .*c_l" NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --initial-guess 1,-1,1 -o run.csv)
cablelash_e2e(adaptive.bad_forgetting EXIT 2 STDERR "--forgetting" NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --forgetting 1.5 -o run.csv)
cablelash_e2e(adaptive.drift_on_the_cable_plant EXIT 2 STDERR "--drift" NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 --plant cable
          --drift relaxation -o run.csv)
cablelash_e2e(adaptive.drift_without_relaxation EXIT 65 STDERR "does not relax" NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 --drift relaxation -o run.csv)
cablelash_e2e(adaptive.missing_initial_params EXIT 66 STDERR "nope.json" NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --initial-params nope.json -o run.csv)
cablelash_e2e(adaptive.unwritable_estimates_leaves_nothing EXIT 73 STDERR "/nonexistent-dir/e.csv"
  NO_FILE run.csv run.csv.metrics.json
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --estimates /nonexistent-dir/e.csv -o run.csv)

# A PI inverse: RLS over its weights, gain and offset (its thresholds kept), on a PI plant
# of other weights (--plant params:): the estimates CSV has a column per weight, g and d.
set(_pi_initial ${CMAKE_CURRENT_BINARY_DIR}/e2e/adaptive-pi-initial.json)
set(_pi_plant ${CMAKE_CURRENT_BINARY_DIR}/e2e/adaptive-pi-plant.json)
file(WRITE ${_pi_initial} "{\"schema_version\": 1, \"model\": \"pi\", \"thresholds\": [1, 3, 6], \"weights\": [0.2, 0.5, 0.1], \"linear_gain\": 0.25, \"offset\": 0, \"units\": {\"input\": \"deg\", \"output\": \"deg\"}}\n")
file(WRITE ${_pi_plant} "{\"schema_version\": 1, \"model\": \"pi\", \"thresholds\": [1, 3, 6], \"weights\": [0.4, 0.3, 0.25], \"linear_gain\": 0.1, \"offset\": 0.5, \"units\": {\"input\": \"deg\", \"output\": \"deg\"}}\n")
cablelash_e2e(adaptive.rls_pi EXIT 0
  STDERR "rls: [0-9]+ updates, [0-9]+ of 299 estimates accepted.*final PI weights 0\\.4[0-9]* 0\\.(29|30)[0-9]* 0\\.2[0-9]* deg/deg"
  FILE run.csv run.csv.metrics.json run.csv.estimates.csv
  COMMAND evaluate --params ${_pi_initial} --plant params:${_pi_plant} --load none --trajectory ${sine} --duration 30
          --settle 20 --adaptive rls -o run.csv)
cablelash_e2e(adaptive.rls_pi_estimates_columns EXIT 0
  STDOUT "thresholds r_1..r_3 \\[deg\\] \\(kept\\): 1 3 6.*\nt,w_1,w_2,w_3,g,d,w_1_2sigma,.*,rls_w_1,rls_w_2,rls_w_3,rls_g,rls_d,covariance_trace,accepted\n"
  COMMAND evaluate --params ${_pi_initial} --plant params:${_pi_plant} --load none --trajectory ${sine} --duration 6
          --settle 2 --adaptive rls --estimates - -o run.csv -q)
# `sweep --adaptive rls` of a PI params file: each row's final w_1..w_K, g, d is evaluate's.
add_test(NAME e2e.sweep.adaptive_pi_final_estimates_are_evaluates
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/sweep_adaptive_pi.sh $<TARGET_FILE:cablelash> ${_pi_plant} ${_pi_initial}
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/sweep_adaptive_pi)
set_tests_properties(e2e.sweep.adaptive_pi_final_estimates_are_evaluates PROPERTIES TIMEOUT 300)
cablelash_e2e(sweep.adaptive_pi_guess_refused EXIT 2 STDERR "--initial-guess: m,c_r,c_l is a backlash's" NO_FILE s.csv
  COMMAND sweep --params ${_pi_initial} --load none --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --initial-guess 1,0,0 -o s.csv)
cablelash_e2e(adaptive.rls_pi_guess_refused EXIT 2 STDERR "--initial-guess: m,c_r,c_l is a backlash's" NO_FILE run.csv
  COMMAND evaluate --params ${_pi_initial} --load none --trajectory ${sine} --duration 2 --settle 1 --adaptive rls
          --initial-guess 1,0,0 -o run.csv)

# An identified actuator (identify-actuator's actuator.json) in the adaptive loop and in an
# adaptive sweep (a PID servo: ω_n 60 rad/s, ζ 0.8, a friction load of a quarter of its torque limit, 2 ms dead time).
set(_actuator_json ${CMAKE_CURRENT_BINARY_DIR}/e2e/adaptive-actuator.json)
file(WRITE ${_actuator_json} "{\"schema_version\": 2, \"model\": \"pid_servo\", \"kp\": 3600, \"ki\": 20000, \"kd\": 96, \"accel_limit\": 8000, \"viscous\": 0.5, \"coulomb\": 2000, \"load_width\": 2, \"dead_time\": 0.002}\n")
cablelash_e2e(adaptive.identified_actuator EXIT 0
  STDERR "rls: [0-9]+ updates, [0-9]+ of 199 estimates accepted.*final m (1\\.00|0\\.99)[0-9]*, c_r 1\\.9[0-9]* deg"
  FILE run.csv run.csv.metrics.json run.csv.estimates.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 20 --settle 10 --adaptive rls
          --initial-guess 1,0,0 --actuator ${_actuator_json} -o run.csv)
cablelash_e2e(adaptive.identified_actuator_sweep EXIT 0 STDOUT "^4,smooth,,1,50,0,0,0\\.9999,1,ok,"
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 12 --settle 6 --zeta 1:1:1 --omega 50:50:1
          --adaptive rls --forgetting 0.999,0.9999 --initial-guess 1,0,0 --actuator ${_actuator_json} -q -o -)
# The cable plant in an adaptive sweep: λ, the RLS counts and the CVODE counters in one row.
cablelash_e2e(adaptive.cable_sweep_columns EXIT 0
  STDOUT "lambda,lambda_index,status,.*,final_c_l_deg,cvode_steps,.*\n3,smooth,,1,50,0,0,0\\.999,0,ok,"
  COMMAND sweep --params ${params} --trajectory ${sine} --duration 1 --settle 0.5 --zeta 1:1:1 --omega 50:50:1
          --plant cable --set plant.N=6 --zhou-k none --adaptive rls --forgetting 0.999 -q -o -)
# --adaptive rls behind --servo for the PI, the rate PI and the backlash (tests/e2e/adaptive_servo.sh):
# the catheter's PI behind a 20 Hz servo against its plant shifted by 3 deg (shared data),
# and evaluate and sweep taking and refusing the same pairs.
add_test(NAME e2e.adaptive.servo_catheter_offset
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/adaptive_servo.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/adaptive_servo_catheter ${CABLELASH_SHARED_DIR} ${params} loop)
set_tests_properties(e2e.adaptive.servo_catheter_offset PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS shared-data)
add_test(NAME e2e.adaptive.servo_pairs_evaluate_and_sweep
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/adaptive_servo.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/adaptive_servo_pairs ${CABLELASH_SHARED_DIR} ${params} pairs)
set_tests_properties(e2e.adaptive.servo_pairs_evaluate_and_sweep PROPERTIES TIMEOUT 300)
