# End-to-end cases of `cablelash identify` (see cablelash_e2e in ../CMakeLists.txt).
# Small broken logs live in tests/data/ (identify_*.csv, written by
# tests/data/identify_make_data.py). The runs on the measured catheter log of the shared
# folder (SHARED: label shared-data, skipped where it is absent) check what only real data
# shows; the cases that need only a log of its shape (spaces and dots in the column names,
# jittered time) run on ${CATHETER_SHAPED} (tests/e2e/catheter_shaped_log.cpp: a known
# backlash, m 2.5 deg/mm, c_r 0.4 mm, c_l -0.3 mm), so they are tested on every clone.
set(IDENT_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(CATHETER_FILE data/tendon-catheter/data_1_1.csv)
set(CATHETER {shared}/${CATHETER_FILE})
set(SHAPED FIXTURES catheter_shaped_log)

cablelash_e2e(identify.missing_file EXIT 66 STDERR "nope\\.csv: cannot open"
  NO_FILE p.json
  COMMAND identify nope.csv --input-col v --output-col u -o p.json)

cablelash_e2e(identify.empty_file EXIT 65 STDERR "identify_empty\\.csv: the file is empty"
  NO_FILE p.json
  COMMAND identify ${IDENT_DATA}/identify_empty.csv --input-col v --output-col u --time-col t -o p.json)

cablelash_e2e(identify.header_only EXIT 65 STDERR "has a header but no data rows"
  NO_FILE p.json
  COMMAND identify ${IDENT_DATA}/identify_header_only.csv --input-col v --output-col u -o p.json)

cablelash_e2e(identify.missing_column EXIT 65
  STDERR "column \"Angle\" not found; columns are: Time, Tendon Disp\\., Motor Curr\\., Pos x, Pos y, Pos z, Angle x, Angle y, Angle z"
  NO_FILE p.json ${SHAPED}
  COMMAND identify ${CATHETER_SHAPED} --input-col "Tendon Disp." --output-col Angle -o p.json)

cablelash_e2e(identify.nan_cell EXIT 65
  STDERR "identify_nan\\.csv:5:3: 'NaN' is not a finite number \\(column \"u\"\\)"
  NO_FILE p.json
  COMMAND identify ${IDENT_DATA}/identify_nan.csv --input-col v --output-col u --time-col t -o p.json)

cablelash_e2e(identify.bad_number EXIT 65
  STDERR "identify_text\\.csv:4:2: '1\\.2\\.3' is not a number \\(column \"v\"\\)"
  NO_FILE p.json
  COMMAND identify ${IDENT_DATA}/identify_text.csv --input-col v --output-col u -o p.json)

cablelash_e2e(identify.time_not_increasing EXIT 65
  STDERR "identify_time\\.csv:8:1: \"t\" is not increasing"
  NO_FILE p.json
  COMMAND identify ${IDENT_DATA}/identify_time.csv --input-col v --output-col u -o p.json)

cablelash_e2e(identify.too_few_rows EXIT 65 STDERR "3 data rows, at least 10 needed"
  NO_FILE p.json
  COMMAND identify ${IDENT_DATA}/identify_short.csv --input-col v --output-col u -o p.json)

cablelash_e2e(identify.never_moves EXIT 65
  STDERR "m, c_r and c_l cannot be identified: the output never moves"
  NO_FILE p.json
  COMMAND identify ${IDENT_DATA}/identify_still.csv --input-col v --output-col u -o p.json)

cablelash_e2e(identify.bad_loss EXIT 2 STDERR "--loss: must be none, huber:DELTA or cauchy:DELTA, got \"tukey:1\""
  NO_FILE p.json ${SHAPED}
  COMMAND identify ${CATHETER_SHAPED} --input-col 2 --output-col 7 --loss tukey:1 -o p.json)

cablelash_e2e(identify.catheter_batch EXIT 0
  STDERR "rms simulation 1\\.3[0-4]"
  FILE p.json SHARED ${CATHETER_FILE}
  COMMAND identify ${CATHETER} --input-col "Tendon Disp." --output-col "Angle x" --time-col Time
          --input-units mm -o p.json)

cablelash_e2e(identify.catheter_rls_trace EXIT 0 STDERR "identify \\(rls\\)"
  FILE p.json trace.csv SHARED ${CATHETER_FILE}
  COMMAND identify ${CATHETER} --input-col 2 --output-col 7 --method rls --forgetting 0.9999
          --trace-interval 0.1 --trace trace.csv --input-units mm -o p.json)

cablelash_e2e(identify.catheter_output_error_quiet EXIT 0 FILE p.json SHARED ${CATHETER_FILE}
  COMMAND identify ${CATHETER} --input-col 2 --output-col 7 --method output-error -q -o p.json)

# The same three methods on the log of the catheter's shape, named columns with spaces
# and dots: each finds the known backlash (m 2.5 deg/mm, c_r 0.4 mm, c_l -0.3 mm) within
# 1 % of m and 0.01 mm of the offsets (the log's encoders: 0.001 mm, 0.005 deg).
set(SHAPED_TRUTH "m = 2\\.(4[89]|5[01])[0-9]* [^,]*deg/mm, c_r = 0\\.(39|40|41)[0-9]* [^,]*mm, c_l = -0\\.(29|30|31)[0-9]* [^,]*mm")
cablelash_e2e(identify.catheter_shaped_batch EXIT 0
  STDERR "identify \\(batch\\): ${SHAPED_TRUTH}"
  FILE p.json ${SHAPED}
  COMMAND identify ${CATHETER_SHAPED} --input-col "Tendon Disp." --output-col "Angle x" --time-col Time
          --input-units mm -o p.json)
cablelash_e2e(identify.catheter_shaped_rls_trace EXIT 0 STDERR "identify \\(rls\\): ${SHAPED_TRUTH}"
  FILE p.json trace.csv ${SHAPED}
  COMMAND identify ${CATHETER_SHAPED} --input-col 2 --output-col 7 --method rls --forgetting 0.9999
          --trace-interval 0.1 --trace trace.csv --input-units mm -o p.json)
cablelash_e2e(identify.catheter_shaped_output_error EXIT 0 STDERR "identify \\(output-error\\): ${SHAPED_TRUTH}"
  FILE p.json ${SHAPED}
  COMMAND identify ${CATHETER_SHAPED} --input-col 2 --output-col 7 --method output-error --input-units mm -o p.json)
cablelash_e2e(identify.catheter_shaped_output_error_quiet EXIT 0 FILE p.json ${SHAPED}
  COMMAND identify ${CATHETER_SHAPED} --input-col 2 --output-col 7 --method output-error -q -o p.json)
# The trace and the parameter file are one result: no trace is left when the parameters
# cannot be written.
cablelash_e2e(identify.unwritable_params_leaves_no_trace EXIT 73
  STDERR "/nonexistent-dir/params.json"
  NO_FILE trace.csv ${SHAPED}
  COMMAND identify ${CATHETER_SHAPED}
          --input-col "Tendon Disp." --output-col "Angle x" --method rls --trace trace.csv
          -o /nonexistent-dir/params.json)
cablelash_e2e(identify.forgetting_out_of_range EXIT 2 STDERR "--forgetting: must be a number in \\[1e-12, 1\\], got 2"
  COMMAND identify log.csv --input-col v --output-col u -o p.json --method rls --forgetting 2)
# -o - writes the parameter file to stdout (it wrote a file named "-").
cablelash_e2e(identify.params_to_stdout EXIT 0 STDOUT "\"model\": \"backlash\"" NO_FILE - ${SHAPED}
  COMMAND identify ${CATHETER_SHAPED} --input-col 2 --output-col 7 --input-units mm -q -o -)
# The old unit spellings still work, with a note.
cablelash_e2e(identify.deprecated_unit_flags EXIT 0 STDERR "--input-unit is deprecated, use --input-units" ${SHAPED}
  FILE p.json
  COMMAND identify ${CATHETER_SHAPED} --input-col 2 --output-col 7 --input-unit mm -q -o p.json)
# The library's field problems come back under the flag that set the field.
cablelash_e2e(identify.moving_problem_names_the_flag EXIT 2 STDERR "--trace: is written by the rls and windowed methods only" ${SHAPED}
  NO_FILE p.json t.csv
  COMMAND identify ${CATHETER_SHAPED} --input-col 2 --output-col 7 --trace t.csv -o p.json)
# Two outputs of one set onto one file are refused before anything is written.
cablelash_e2e(identify.trace_onto_params_is_refused EXIT 2 STDERR "are the same file" ${SHAPED}
  NO_FILE p.json
  COMMAND identify ${CATHETER_SHAPED} --input-col 2 --output-col 7 --method rls --trace p.json -o ./p.json)

# A corrupt sample (1e100, from data/logs/laprotek.csv every other row) is a gross
# outlier: exit 65 naming the file, line and value, instead of a fit it decides.
cablelash_e2e(identify.gross_outlier_names_the_line EXIT 65
  STDERR "identify_outlier\\.csv:753:4: 1e\\+100 in column \"output\" is a gross outlier \\(1 sample .*lines 753\\)"
  NO_FILE p.json
  COMMAND identify ${IDENT_DATA}/identify_outlier.csv --input-col motor --output-col output -o p.json)

# Inputs read once ("-", /dev/stdin, FIFOs, <(...)) and silent choices made loud.
add_test(NAME e2e.inputs_once
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/inputs_once.sh $<TARGET_FILE:cablelash>
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/inputs_once)
set_tests_properties(e2e.inputs_once PROPERTIES TIMEOUT 300
  ENVIRONMENT "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# The same log in other units and offsets (1e-6 ... 1e300, offsets to 1e6 of its units) gives the same
# fit for every method (e2e/identify_units.sh).
add_test(NAME e2e.identify_units
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/identify_units.sh $<TARGET_FILE:cablelash>
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/identify_units)
set_tests_properties(e2e.identify_units PROPERTIES TIMEOUT 300)

# The README's "Your own device" commands, run as written on ../shared's catheter logs
# (skipped without them).
add_test(NAME e2e.your_own_device
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/your_own_device.sh $<TARGET_FILE:cablelash>
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/your_own_device ${PROJECT_SOURCE_DIR}/README.md ${CABLELASH_SHARED_DIR})
set_tests_properties(e2e.your_own_device PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS shared-data)
