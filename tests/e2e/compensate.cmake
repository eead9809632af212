# End-to-end cases of `cablelash compensate` (see cablelash_e2e in ../CMakeLists.txt).
set(src ${PROJECT_SOURCE_DIR})

cablelash_e2e(version EXIT 0 STDOUT "^cablelash [0-9]+\\.[0-9]+\\.[0-9]+" COMMAND --version)
cablelash_e2e(help EXIT 0 STDOUT "compensate" COMMAND --help)
cablelash_e2e(no_subcommand EXIT 2 STDERR "subcommand" COMMAND)
cablelash_e2e(unknown_subcommand EXIT 2 COMMAND frobnicate)
cablelash_e2e(compensate.help EXIT 0 STDOUT "--inverse" COMMAND compensate --help)

cablelash_e2e(compensate.smooth_trajectory EXIT 0 FILE cmd.csv
  COMMAND compensate --trajectory "sine:amp=10,freq=0.1" --duration 20 --rate 100
          --params ${src}/data/params/laprotek.json --inverse smooth --zeta 1 --omega 50 -o cmd.csv)
cablelash_e2e(compensate.to_stdout EXIT 0 STDOUT "^t,u_d,v,u_s,u_s_filtered$"
  COMMAND compensate --trajectory "sine:amp=10,freq=0.1" --duration 1 --rate 10
          --m 1 --c-r 2 --c-l -2 --inverse smooth)
cablelash_e2e(compensate.zhou_columns EXIT 0 STDOUT "^t,u_d,v,chi_r$"
  COMMAND compensate --trajectory "sine:amp=10,freq=0.1" --duration 1 --rate 10
          --m 1 --c-r 2 --c-l -2 --inverse zhou --k 2)
cablelash_e2e(compensate.polymer_trajectory EXIT 0 FILE cmd.csv
  COMMAND compensate --trajectory "sine:amp=45,freq=0.05+trapezoid:amp=135,start=80,end=190,ramp=5"
          --duration 250 --rate 50 --m 0.99 --c-r 9.6 --c-l -9.3 --inverse exact -o cmd.csv)

# A desired-output CSV with spaces in the column names, chosen by name.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/desired.csv
  "# desired output\nTime (s);Angle x\n0;0\n0.1;1\n0.2;2\n0.3;1.5\n0.4;1.5\n")
set(desired ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/desired.csv)
cablelash_e2e(compensate.desired_file EXIT 0 FILE cmd.csv
  COMMAND compensate --desired ${desired} --time-col "Time (s)" --value-col "Angle x"
          --m 2 --c-r 1 --c-l -1 --inverse exact -o cmd.csv)
cablelash_e2e(compensate.missing_column EXIT 65 STDERR "column \"Angle y\" not found.*Time \\(s\\), Angle x"
  NO_FILE cmd.csv
  COMMAND compensate --desired ${desired} --time-col "Time (s)" --value-col "Angle y"
          --m 2 --c-r 1 --c-l -1 --inverse exact -o cmd.csv)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/bad_cell.csv "t,u\n0,0\n0.1,abc\n0.2,2\n")
cablelash_e2e(compensate.bad_cell EXIT 65 STDERR "bad_cell.csv:3:2: 'abc' is not a number" NO_FILE cmd.csv
  COMMAND compensate --desired ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/bad_cell.csv --time-col t --value-col u
          --m 2 --c-r 1 --c-l -1 --inverse exact -o cmd.csv)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/time_back.csv "t,u\n0,0\n0.1,1\n0.1,2\n")
cablelash_e2e(compensate.time_not_increasing EXIT 65 STDERR "time_back.csv:4" NO_FILE cmd.csv
  COMMAND compensate --desired ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/time_back.csv --time-col t --value-col u
          --m 2 --c-r 1 --c-l -1 --inverse exact -o cmd.csv)
cablelash_e2e(compensate.missing_file EXIT 66 STDERR "nope.csv" NO_FILE cmd.csv
  COMMAND compensate --desired nope.csv --m 1 --c-r 1 --c-l 0 --inverse exact -o cmd.csv)

file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/bad_params.json
  "{\"schema_version\": 1, \"model\": \"backlash\", \"m\": 1, \"c_r\": -1, \"c_l\": 1}")
cablelash_e2e(compensate.bad_params EXIT 65 STDERR "bad_params.json: c_l: must be <= c_r" NO_FILE cmd.csv
  COMMAND compensate --trajectory "sine:amp=1,freq=1" --duration 1
          --params ${CMAKE_CURRENT_BINARY_DIR}/e2e-data/bad_params.json --inverse exact -o cmd.csv)
cablelash_e2e(compensate.bad_slope EXIT 2 STDERR "--m: must be > 0, got -1"
  COMMAND compensate --trajectory "sine:amp=1,freq=1" --duration 1 --m -1 --c-r 1 --c-l 0 --inverse exact)
cablelash_e2e(compensate.bad_trajectory EXIT 2 STDERR "unknown key 'fraq'"
  COMMAND compensate --trajectory "sine:amp=1,fraq=1" --duration 1 --m 1 --c-r 1 --c-l 0)
cablelash_e2e(compensate.bad_omega EXIT 2 STDERR "--omega: must be a finite number > 0, got -5"
  COMMAND compensate --trajectory "sine:amp=1,freq=1" --duration 1 --m 1 --c-r 1 --c-l 0 --omega -5)
cablelash_e2e(compensate.unknown_inverse EXIT 2 STDERR "inverse"
  COMMAND compensate --trajectory "sine:amp=1,freq=1" --duration 1 --m 1 --c-r 1 --c-l 0 --inverse fancy)
cablelash_e2e(compensate.no_params EXIT 2 STDERR "--params"
  COMMAND compensate --trajectory "sine:amp=1,freq=1" --duration 1)
cablelash_e2e(compensate.unwritable_output EXIT 73 STDERR "/nonexistent-dir/cmd.csv"
  COMMAND compensate --trajectory "sine:amp=1,freq=1" --duration 1 --m 1 --c-r 1 --c-l 0
          -o /nonexistent-dir/cmd.csv)
# Values, not just shape: at t = 0 the sine rises, so v = u_d / m + c_r = 0 + 2; at t = 0.1 s
# u_d = 10 sin(2 pi 0.01) = 0.6279051952931337 and v = u_d / 0.5 + 2.
cablelash_e2e(compensate.exact_values EXIT 0 STDOUT "^0\\.1,0\\.6279051952931337,3\\.2558103905862676,2$"
  COMMAND compensate --trajectory "sine:amp=10,freq=0.1" --duration 1 --rate 10
          --m 0.5 --c-r 2 --c-l -2 --inverse exact)
cablelash_e2e(compensate.units_of_the_columns_there EXIT 0
  STDOUT "^# units: t \\[s\\], u_d \\[rad\\], v \\[rad\\], chi_r \\[-\\]$"
  COMMAND compensate --trajectory "sine:amp=0.1,freq=0.1" --duration 1 --rate 10
          --m 1 --c-r 0.02 --c-l -0.02 --angle-units rad --inverse zhou)
# One shape for a numeric flag's problem in every command (it was "error: rate: ..." here).
cablelash_e2e(compensate.bad_rate EXIT 2 STDERR "--rate: must be a finite number > 0, got -5"
  COMMAND compensate --trajectory "sine:amp=1,freq=1" --duration 1 --m 1 --c-r 1 --c-l 0 --rate -5)
# A problem inside the spec names the flag it came from.
cablelash_e2e(compensate.bad_trajectory_names_the_flag EXIT 2
  STDERR "--trajectory: term 1 \\(sine\\): unknown key 'fraq'; keys are: amp, freq, offset, phase"
  COMMAND compensate --trajectory "sine:amp=1,fraq=1" --duration 1 --m 1 --c-r 1 --c-l 0)
