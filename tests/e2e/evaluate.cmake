# End-to-end cases of `cablelash evaluate` (see cablelash_e2e in ../CMakeLists.txt).
set(params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json)
set(sine "sine:amp=10,freq=0.1")

cablelash_e2e(evaluate.help EXIT 0 STDOUT "--plant" COMMAND evaluate --help)
cablelash_e2e(evaluate.backlash_smooth EXIT 0 STDERR "backlash plant, scenario laprotek.s motor, inverse smooth.*max error 0\\.0[0-9]* deg"
  FILE run.csv run.csv.metrics.json
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 15 --settle 5 --inverse smooth
          --zeta 1 --omega 50 -o run.csv)
cablelash_e2e(evaluate.cable_exact EXIT 0 STDERR "cable plant, scenario laprotek.s motor, inverse exact" FILE run.csv run.csv.metrics.json
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 3 --settle 1 --inverse exact
          --plant cable --set plant.N=6 -o run.csv)
cablelash_e2e(evaluate.to_stdout EXIT 0 STDOUT "^t,u_d,v,theta_m,u,error,motor_rate,torque$"
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 --inverse none -o -)
# No load: the uncompensated error of the strong actuator is half the band, m (c_r − c_l) / 2 = 1.92 deg.
cablelash_e2e(evaluate.metrics_json EXIT 0 STDOUT "\"max_error_deg\": 1\\.9[0-9]*,"
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 12 --settle 3 --inverse none --load none
          --set plant.tau_max=100 --set plant.Kp=3000 --set plant.Kd=5 -o run.csv --metrics - -q)
# A 1 Hz command (issue 17: 18187 deg): the backlash plant sub-steps by the actuator's time
# scale, so the uncompensated error is half the band plus the lag, 1.917 deg (cable plant: 1.917).
cablelash_e2e(evaluate.one_hertz_command EXIT 0 STDERR "inverse none: max error 1\\.91[0-9]* deg"
  FILE run.csv run.csv.metrics.json
  COMMAND evaluate --params ${params} --trajectory sine:amp=10,freq=0.02 --duration 60 --rate 1 --inverse none
          -o run.csv)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/wanted.csv
  "# a desired output\ntime s,angle\n0,0\n0.25,1\n0.5,2\n0.75,3\n1,2\n1.25,1\n1.5,0\n1.75,-1\n2,-2\n")
cablelash_e2e(evaluate.desired_file EXIT 0 FILE run.csv
  COMMAND evaluate --params ${params} --desired ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/wanted.csv
          --time-col "time s" --value-col angle --settle 0.5 --inverse exact -o run.csv)
cablelash_e2e(evaluate.missing_params EXIT 66 STDERR "nope.json" NO_FILE run.csv
  COMMAND evaluate --params nope.json --trajectory ${sine} --duration 2 --settle 1 -o run.csv)
cablelash_e2e(evaluate.settle_after_the_end EXIT 2 STDERR "--settle: must be below the run's end 2 s" NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 -o run.csv)
cablelash_e2e(evaluate.no_desired EXIT 2 STDERR "--trajectory SPEC or --desired FILE"
  COMMAND evaluate --params ${params} -o run.csv)
cablelash_e2e(evaluate.unknown_plant EXIT 2 STDERR "--plant" COMMAND evaluate --params ${params} --plant rope -o x)
cablelash_e2e(evaluate.bad_zeta EXIT 2 STDERR "zeta: must be a finite number > 0, got -1" NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 --zeta -1 -o run.csv)
# The series and its metrics are one output set: no series is left when the metrics cannot be written.
cablelash_e2e(evaluate.unwritable_metrics_leaves_no_series EXIT 73 STDERR "/nonexistent-dir/m.json" NO_FILE run.csv
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 -o run.csv
          --metrics /nonexistent-dir/m.json)

# The closed loop with models of any kind (issues 15, 16): the PI inverse on the PI plant
# of one log tracks another log's output (<= 0.05 deg rms), the backlash inverse beside
# it, a sweep over both logs' plants, units, refusals (tests/e2e/model_plants.sh): on the
# catheter's data_1_1 and data_1_5, and on two generated logs of that shape.
add_test(NAME e2e.model_plants.catheter
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/model_plants.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/model_plants_catheter shared ${CABLELASH_SHARED_DIR})
set_tests_properties(e2e.model_plants.catheter PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS shared-data)
add_test(NAME e2e.model_plants.generated
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/model_plants.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/model_plants_generated generated $<TARGET_FILE:cablelash_catheter_shaped_log>)
set_tests_properties(e2e.model_plants.generated PROPERTIES TIMEOUT 300)
# --offset-observer (issue 25 item 4, tests/e2e/offset_observer.sh): on the catheter's
# data_1_1 PI shifted by 3 deg, the observer removes the fixed inverse's -3 deg mean error;
# bad specs and the adaptive combination refused in evaluate and sweep (exit 2).
add_test(NAME e2e.offset_observer.catheter
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/offset_observer.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/offset_observer_catheter ${CABLELASH_SHARED_DIR} ${params} loop)
set_tests_properties(e2e.offset_observer.catheter PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS shared-data)
add_test(NAME e2e.offset_observer.refusals
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/offset_observer.sh $<TARGET_FILE:cablelash>
          ${CABLELASH_E2E_SCRATCH}/offset_observer_refusals ${CABLELASH_SHARED_DIR} ${params} checks)
set_tests_properties(e2e.offset_observer.refusals PROPERTIES TIMEOUT 300)
# --plant params: one plant for evaluate, and the spelling of the list.
cablelash_e2e(evaluate.one_params_plant EXIT 2 STDERR "--plant: evaluate runs one plant; a list of params: plants is for sweep"
  NO_FILE run.csv
  COMMAND evaluate --params ${params} --plant params:${params},params:${params} --trajectory ${sine} --duration 2
          --settle 1 -o run.csv)
cablelash_e2e(evaluate.params_plant_spelling EXIT 2 STDERR "--plant: expected backlash, cable or params:FILE"
  NO_FILE run.csv
  COMMAND evaluate --params ${params} --plant params: --trajectory ${sine} --duration 2 --settle 1 -o run.csv)
cablelash_e2e(evaluate.missing_params_plant EXIT 66 STDERR "nope.json" NO_FILE run.csv
  COMMAND evaluate --params ${params} --plant params:nope.json --trajectory ${sine} --duration 2 --settle 1 -o run.csv)
# The params' own model as the plant, by another file: the same run as --plant backlash.
cablelash_e2e(evaluate.params_plant_of_the_same_file EXIT 0
  STDERR "params:.*laprotek.json \\(backlash\\) plant, scenario laprotek.s motor, inverse none: max error 1\\.9"
  FILE run.csv run.csv.metrics.json
  COMMAND evaluate --params ${params} --plant params:${params} --trajectory ${sine} --duration 12 --settle 3
          --inverse none -o run.csv)
# --plant cable checks that the scenario's cable is the params' device (issue 15): laprotek's
# cable, m = r_m / r_o = 1 and width 2 T0 L tanh(μΦ/2) / (EA r_m) = 3.831 deg, under a
# catheter's backlash. The catheter's own units (data_1_1's fit: m 10.4 deg/mm, width 0.73 mm):
set(_catheter ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/catheter-mm.params.json)
file(WRITE ${_catheter} "{\"schema_version\": 1, \"model\": \"backlash\", \"m\": 10.4, \"c_r\": 0.38, \"c_l\": -0.35, \"units\": {\"input\": \"mm\", \"output\": \"deg\", \"m\": \"deg/mm\", \"c_r\": \"mm\", \"c_l\": \"mm\"}}\n")
cablelash_e2e(evaluate.cable_under_catheter_params EXIT 65
  STDERR "--plant cable: scenario laprotek is not the device of --params .*catheter-mm.params.json: the cable's m 1 deg/deg, c_r - c_l 3\\.831 deg; the params' m 10\\.4 deg/mm, c_r - c_l 0\\.73 mm \\(not the cable's degrees\\); use --plant backlash with --servo or --actuator"
  NO_FILE run.csv run.csv.metrics.json
  COMMAND evaluate --params ${_catheter} --trajectory ${sine} --duration 3 --settle 1 --plant cable -o run.csv)
# The same converted to "motor degrees" by a guessed 10 mm pulley (1 mm = 5.73 deg): the
# width fits (3.78 deg), the slope does not (1.815 deg/deg, 81.5 % off).
set(_converted ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/catheter-deg.params.json)
file(WRITE ${_converted} "{\"schema_version\": 1, \"model\": \"backlash\", \"m\": 1.815, \"c_r\": 1.97, \"c_l\": -1.81}\n")
cablelash_e2e(evaluate.cable_mismatch_refused EXIT 65
  STDERR "the cable's m 1 deg/deg, c_r - c_l 3\\.831 deg; the params' m 1\\.815 deg/deg, c_r - c_l 3\\.78 deg: m off by 81\\.5 % \\(limit 10 %\\), the width by 1\\.34 % \\(limit 25 %\\); --plant backlash runs the params' own B, --allow-mismatch runs anyway \\(recorded\\)$"
  NO_FILE run.csv run.csv.metrics.json
  COMMAND evaluate --params ${_converted} --trajectory ${sine} --duration 3 --settle 1 --plant cable -o run.csv)
cablelash_e2e(evaluate.cable_mismatch_allowed_is_recorded EXIT 0
  STDOUT "\"cable_plant_check\": \\{\n *\"allow_mismatch\": true,.*\"matches\": false,.*\"slope_difference\": 0\\.81"
  COMMAND evaluate --params ${_converted} --trajectory ${sine} --duration 2 --settle 1 --plant cable
          --set plant.N=6 --allow-mismatch -o run.csv --metrics - -q)
# The bundled params are laprotek's cable (3.833 deg identified): checked, and recorded as a match.
cablelash_e2e(evaluate.cable_match_is_recorded EXIT 0 STDOUT "\"matches\": true,"
  COMMAND evaluate --params ${params} --trajectory ${sine} --duration 2 --settle 1 --plant cable
          --set plant.N=6 -o run.csv --metrics - -q)
# The metrics name the backlash in its own units (one key, "backlash", whatever the units).
cablelash_e2e(evaluate.metrics_backlash_in_its_units EXIT 0
  STDOUT "\"backlash\": \\{\n *\"c_l\": -0\\.35,\n *\"c_r\": 0\\.38,\n *\"m\": 10\\.4,\n *\"units\": \\{\n *\"c_l\": \"mm\",\n *\"c_r\": \"mm\",\n *\"m\": \"deg/mm\""
  COMMAND evaluate --params ${_catheter} --servo ideal --trajectory sine:amp=5,freq=0.5,offset=40 --duration 2
          --settle 1 -o run.csv --metrics - -q)
# A PI's loop is checked at the run's amplitude (2 s of the 10 deg, 0.1 Hz sine: +-4.76 deg):
# plays 0 and 1.9 deg weighted 0.4, 0.6 are 2 x 0.6 x 1.9 = 2.28 deg wide there, 40.5 % off.
set(_pi_deg ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/pi-deg.params.json)
file(WRITE ${_pi_deg} "{\"schema_version\": 1, \"model\": \"pi\", \"thresholds\": [0, 1.9], \"weights\": [0.4, 0.6], \"linear_gain\": 0, \"offset\": 0, \"units\": {\"input\": \"deg\", \"output\": \"deg\"}}\n")
cablelash_e2e(evaluate.cable_pi_mismatch_refused EXIT 65
  STDERR "the params' slope 1 deg/deg, loop width 2\\.28 deg at \\+-4\\.76 deg: m off by 0 % \\(limit 10 %\\), the width by 40\\.5 %"
  NO_FILE run.csv
  COMMAND evaluate --params ${_pi_deg} --trajectory ${sine} --duration 2 --settle 1 --plant cable -o run.csv)
# The polymer cable relaxes (issue 28): its band is 39.02 deg at the start and 19.51 deg
# with the pretension relaxed (8 to 4 N); the bundled log's 240 s identify to 23.76 deg,
# between (docs/plant.md). Params at that width match; a width past the start's is refused
# naming both ends.
set(_polymer_fit ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/polymer-fit.params.json)
file(WRITE ${_polymer_fit} "{\"schema_version\": 1, \"model\": \"backlash\", \"m\": 0.9807, \"c_r\": 12.4478, \"c_l\": -11.3124}\n")
cablelash_e2e(evaluate.cable_polymer_bundled_log_matches EXIT 0
  STDOUT "\"width_difference\": 0\\.0$"
  COMMAND evaluate --params ${_polymer_fit} --scenario polymer --trajectory sine:amp=20,freq=0.5 --duration 0.2
          --settle 0 --plant cable --set plant.N=4 -o run.csv --metrics - -q)
set(_polymer_wide ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/polymer-wide.params.json)
file(WRITE ${_polymer_wide} "{\"schema_version\": 1, \"model\": \"backlash\", \"m\": 1, \"c_r\": 26, \"c_l\": -26}\n")
cablelash_e2e(evaluate.cable_polymer_wider_than_its_start_refused EXIT 65
  STDERR "the cable's m 1 deg/deg, c_r - c_l 39\\.02 deg at the start, 19\\.51 relaxed; the params' m 1 deg/deg, c_r - c_l 52 deg: m off by 0 % \\(limit 10 %\\), the width by 33\\.3 %"
  NO_FILE run.csv
  COMMAND evaluate --params ${_polymer_wide} --scenario polymer --trajectory sine:amp=20,freq=0.5 --duration 1
          --settle 0 --plant cable -o run.csv)
