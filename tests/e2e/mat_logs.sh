#!/usr/bin/env bash
# End-to-end: a MATLAB log is read as its CSV export is (docs/matlab.md). The logs come
# from cablelash_mat_logs (tests/e2e/mat_logs.cpp: matio's write API, and the CSV with the
# same numbers in %.17g).
#   mat_logs.sh CABLELASH LOGS_DIR SCRATCH
# - identify on log.csv and on log_v5.mat, log_v5z.mat, log_v73.mat: the params files
#   equal byte for byte once the one field that names the input file (inputs.file) is
#   set to the CSV's; the samples hash is over the samples, so it is equal as it stands;
# - the output as markers[2] (column 2 of an N x 3 matrix): the same, but the recorded
#   output column says markers[2];
# - --sample-rate instead of the time variable: the same as the CSV with --sample-rate,
#   and the same warning naming the .mat file's variable t;
# - validate --params and compensate --desired on a .mat: the same outputs as on the CSV.
# "The same" is byte for byte, line by line, but for the names of the files (and the
# solver's wall time).
set -u
bin=$1
logs=$(cd "$2" && pwd)
scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
failures=0
fail() { echo "mat_logs: $*" >&2; failures=$((failures + 1)); }
run() { "$bin" "$@" 2>>stderr.txt || fail "exit $? from: cablelash $*"; }
# same_but_names A B FROM=TO...: B is A's bytes, line by line, once each FROM in A is
# replaced by its TO (the file names: inputs.file, the log and -o in provenance.argv),
# except the solver's wall time (time_s, different on every run of the same CSV).
same_but_names() {
  python3 - "$@" <<'PY'
import re, sys
a, b = (open(p, "rb").read().decode().split("\n") for p in sys.argv[1:3])
subs = [x.split("=", 1) for x in sys.argv[3:]]
if len(a) != len(b): sys.exit(f"{sys.argv[2]}: {len(b)} lines, {sys.argv[1]} has {len(a)}")
timing = re.compile(r'^\s*"time_s": [-+0-9.e]+,?$')
for k, (x, y) in enumerate(zip(a, b)):
    for f, t in subs: x = x.replace(f, t)
    if x != y and not (timing.match(x) and timing.match(y)):
        sys.exit(f"{sys.argv[2]}:{k + 1}: {y!r}, the CSV's gives {x!r}")
PY
}
cols=(--input-col Stroke --output-col tip_marker_distance --input-units mm)
run identify "$logs/log.csv" "${cols[@]}" -o csv.params.json -q
[ -s csv.params.json ] || { echo "mat_logs: no csv.params.json" >&2; cat stderr.txt >&2; exit 1; }
grep -q '"file": "../[^"]*/log.csv"' csv.params.json || fail "csv.params.json does not record log.csv"
for f in v5 v5z v73; do
  run identify "$logs/log_$f.mat" "${cols[@]}" -o $f.params.json -q
  grep -q "\"file\": \"../[^\"]*/log_$f.mat\"" $f.params.json || fail "$f.params.json does not record log_$f.mat"
  grep -q '"samples_hash"' $f.params.json || fail "$f.params.json has no samples hash"
  same_but_names csv.params.json $f.params.json log.csv=log_$f.mat csv.params.json=$f.params.json ||
    fail "$f.params.json is not the CSV's params file but for the names"
done
run identify "$logs/log_v73.mat" --input-col Stroke --output-col 'markers[2]' --input-units mm -o markers.params.json -q
grep -q '"output": "markers\[2\]"' markers.params.json || fail "markers.params.json does not record markers[2]"
same_but_names csv.params.json markers.params.json log.csv=log_v73.mat csv.params.json=markers.params.json \
  '"tip_marker_distance"="markers[2]"' || fail "the fit of markers[2] is not the CSV's fit"
# --sample-rate replaces the time variable, as it replaces a CSV's time column.
"$bin" identify "$logs/log.csv" "${cols[@]}" --sample-rate 500 -o rate_csv.params.json 2>rate_csv.txt >/dev/null ||
  fail "identify --sample-rate on the CSV failed"
"$bin" identify "$logs/log_v5.mat" "${cols[@]}" --sample-rate 500 -o rate_mat.params.json 2>rate_mat.txt >/dev/null ||
  fail "identify --sample-rate on the .mat failed"
grep -q 'replaces the times in column "t" of .*log_v5.mat' rate_mat.txt || fail "no warning that the rate replaces log_v5.mat's t"
same_but_names rate_csv.params.json rate_mat.params.json log.csv=log_v5.mat rate_csv=rate_mat ||
  fail "--sample-rate: the .mat's fit is not the CSV's"
# validate, compensate and report read the .mat as the CSV.
run validate --params csv.params.json "$logs/log.csv" -o val_csv.json -q
run validate --params csv.params.json "$logs/log_v73.mat" -o val_mat.json -q
same_but_names val_csv.json val_mat.json log.csv=log_v73.mat val_csv=val_mat ||
  fail "validate on the .mat is not the CSV's validation"
run compensate --desired "$logs/log.csv" --time-col t --value-col tip_marker_distance --params csv.params.json -o cmd_csv.csv -q
run compensate --desired "$logs/log_v5z.mat" --time-col t --value-col tip_marker_distance --params csv.params.json -o cmd_mat.csv -q
# report reads the log back from the params file: the residuals figure is the CSV's bytes.
run report --params csv.params.json -o report_csv -q
run report --params v73.params.json -o report_mat -q
cmp -s report_csv/fig-residuals.png report_mat/fig-residuals.png || fail "report's residuals of the .mat are not the CSV's"
grep -q 'log: `../[^`]*/log_v73.mat`' report_mat/report.md || fail "report.md does not name log_v73.mat"
same_but_names cmd_csv.csv cmd_mat.csv log.csv=log_v5z.mat cmd_csv=cmd_mat || fail "compensate --desired on the .mat gives another command"
[ $failures -eq 0 ] || { echo "--- stderr:" >&2; head -c 3000 stderr.txt >&2; }
exit $((failures > 0))
