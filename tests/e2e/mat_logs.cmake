# MATLAB logs (docs/matlab.md): .mat files written with matio (tests/e2e/mat_logs.cpp) are
# read as their CSV export, and each kind of bad .mat is refused (exit 65) naming the file
# and variable, with nothing written.
add_executable(cablelash_mat_logs e2e/mat_logs.cpp)
target_include_directories(cablelash_mat_logs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cablelash_mat_logs PRIVATE cablelash_warnings PkgConfig::MATIO)
set(MAT_LOGS ${CABLELASH_E2E_SCRATCH}/mat_logs_data)
add_test(NAME e2e.make_mat_logs COMMAND $<TARGET_FILE:cablelash_mat_logs> ${MAT_LOGS})
set_tests_properties(e2e.make_mat_logs PROPERTIES FIXTURES_SETUP mat_logs)

add_test(NAME e2e.mat_logs_read_as_csv
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/mat_logs.sh $<TARGET_FILE:cablelash> ${MAT_LOGS}
          ${CABLELASH_E2E_SCRATCH}/mat_logs_read_as_csv)
set_tests_properties(e2e.mat_logs_read_as_csv PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED mat_logs)

set(_mat_cols --input-col Stroke --output-col tip_marker_distance)
cablelash_e2e(identify.mat_truncated EXIT 65 STDERR "truncated\\.mat: (malformed or truncated MAT file|not a MAT file)"
  NO_FILE p.json FIXTURES mat_logs
  COMMAND identify ${MAT_LOGS}/truncated.mat ${_mat_cols} -o p.json)
cablelash_e2e(identify.mat_missing_variable EXIT 65
  STDERR "log_v5\\.mat: variable \"Angle\" not found; columns are: t, Stroke, tip_marker_distance, markers\\[1\\], markers\\[2\\], markers\\[3\\]; not columns: note \\(1x32 char\\)"
  NO_FILE p.json FIXTURES mat_logs
  COMMAND identify ${MAT_LOGS}/log_v5.mat --input-col Stroke --output-col Angle -o p.json)
cablelash_e2e(identify.mat_char_variable EXIT 65 STDERR "odd\\.mat: variable \"label\" is 1x7 char, not real numbers"
  NO_FILE p.json FIXTURES mat_logs
  COMMAND identify ${MAT_LOGS}/odd.mat --input-col Stroke --output-col label -o p.json)
cablelash_e2e(identify.mat_3d_variable EXIT 65 STDERR "odd\\.mat: variable \"cube\" is 3-D \\(10x3x2 double\\)"
  NO_FILE p.json FIXTURES mat_logs
  COMMAND identify ${MAT_LOGS}/odd.mat --input-col Stroke --output-col cube -o p.json)
cablelash_e2e(identify.mat_lengths_differ EXIT 65
  STDERR "odd\\.mat: variable \"Stroke\" \\([0-9]+x1\\) has [0-9]+ samples and \"short\" \\([0-9]+x1\\) has [0-9]+: the chosen columns must be equally long"
  NO_FILE p.json FIXTURES mat_logs
  COMMAND identify ${MAT_LOGS}/odd.mat --input-col Stroke --output-col short -o p.json)
cablelash_e2e(identify.mat_matrix_without_column EXIT 65
  STDERR "log_v73\\.mat: variable \"markers\" is a [0-9]+x3 matrix: choose one column, \"markers\\[1\\]\" \\.\\. \"markers\\[3\\]\""
  NO_FILE p.json FIXTURES mat_logs
  COMMAND identify ${MAT_LOGS}/log_v73.mat --input-col Stroke --output-col markers -o p.json)
cablelash_e2e(compensate.mat_truncated EXIT 65 STDERR "truncated\\.mat: (malformed or truncated MAT file|not a MAT file)"
  NO_FILE cmd.csv FIXTURES mat_logs
  COMMAND compensate --desired ${MAT_LOGS}/truncated.mat --time-col t --value-col tip_marker_distance
          --m 2.5 --c-r 0.4 --c-l -0.3 -o cmd.csv)
