#!/usr/bin/env bash
# plot_adaptive.sh CABLELASH SCRATCH: `plot adaptive` on evaluate's runs (none and online RLS
# on the laprotek backlash plant), a PNG; the bad cases exit with their codes and say why;
# `report --evaluation` adds fig-adaptive.png for the RLS run.
set -euo pipefail
bin=$1 scratch=$2
src=${CABLELASH_SOURCE_DIR:?}
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch"
common=(--params "$src/data/params/laprotek.json" --trajectory 'sine:amp=10,freq=0.1' --duration 12 --settle 2 -q)
"$bin" evaluate "${common[@]}" --inverse none -o none.csv
"$bin" evaluate "${common[@]}" --adaptive rls --initial-guess 1,0,0 -o rls.csv
test -s rls.csv.estimates.csv

fail() { echo "plot_adaptive: $*" >&2; exit 1; }
# expect CODE PATTERN -- ARGS...: runs the command, checks its exit code and stderr.
expect() {
  local code=$1 pattern=$2
  shift 3
  local rc=0
  "$bin" "$@" 2>err.txt || rc=$?
  [[ $rc == "$code" ]] || fail "$* exited $rc, expected $code: $(cat err.txt)"
  grep -Eq -- "$pattern" err.txt || fail "$*: stderr lacks /$pattern/: $(cat err.txt)"
}

expect 0 "plot adaptive: 1100x1100 px -> fig\\.png" -- plot adaptive none.csv rls.csv -o fig.png
[[ $(head -c 8 fig.png | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "fig.png is not a PNG"
# The metrics JSON names the estimates, found from it too; an SVG.
expect 0 "-> fig\\.svg" -- plot adaptive rls.csv.metrics.json -o fig.svg
grep -q "c_r" fig.svg || fail "fig.svg has no c_r"
# No run with estimates: usage error, nothing written.
expect 2 "none of the runs has estimates beside it" -- plot adaptive none.csv -o no.png
[[ ! -e no.png ]] || fail "no.png written"
# Estimates named explicitly beside a run without them.
cp rls.csv.estimates.csv e.csv
expect 0 "-> named\\.png" -- plot adaptive none.csv --estimates e.csv -o named.png
# Bad estimates: the file and line.
sed '5s/^\([^,]*\),[^,]*,/\1,oops,/' rls.csv.estimates.csv > bad.csv
expect 65 "bad\\.csv:5" -- plot adaptive none.csv --estimates bad.csv -o bad.png
[[ ! -e bad.png ]] || fail "bad.png written"
expect 66 "gone\\.csv" -- plot adaptive none.csv --estimates gone.csv -o gone.png
# Metrics naming estimates that are gone.
mv rls.csv.estimates.csv moved.csv
expect 66 "rls\\.csv\\.metrics\\.json: names estimates" -- plot adaptive rls.csv -o moved.png
mv moved.csv rls.csv.estimates.csv
# The report adds the figure for the RLS run.
"$bin" report --evaluation none.csv rls.csv -o report -q
test -s report/fig-adaptive.png || fail "report has no fig-adaptive.png"
grep -q "(fig-adaptive.png)" report/report.md || fail "report.md does not show fig-adaptive.png"
# A PI inverse's estimates (w_1..w_3, g, d): its weights by threshold, g and d (it was
# exit 65 'no column "m"'). The PI plant of other weights, the inverse from a wrong PI.
cat >pi-plant.json <<'JSON'
{"schema_version": 1, "model": "pi", "thresholds": [1, 3, 6], "weights": [0.4, 0.3, 0.25], "linear_gain": 0.1, "offset": 0.5, "units": {"input": "deg", "output": "deg"}}
JSON
cat >pi-initial.json <<'JSON'
{"schema_version": 1, "model": "pi", "thresholds": [1, 3, 6], "weights": [0.2, 0.5, 0.1], "linear_gain": 0.25, "offset": 0, "units": {"input": "deg", "output": "deg"}}
JSON
"$bin" evaluate --params pi-plant.json --initial-params pi-initial.json --load none --trajectory 'sine:amp=10,freq=0.1' \
  --duration 20 --settle 10 --adaptive rls -o pi.csv -q
expect 0 "plot adaptive: 1100x1100 px -> pi\\.png" -- plot adaptive pi.csv -o pi.png
[[ $(head -c 8 pi.png | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "pi.png is not a PNG"
expect 0 "-> pi\\.svg" -- plot adaptive pi.csv -o pi.svg
for label in "w_1 (r_1 1 deg)" "w_3 (r_3 6 deg)" "weight [deg/deg]" "linear gain g" "offset d"; do
  grep -qF "$label" pi.svg || fail "pi.svg has no \"$label\""
done
# A PI's estimates without their thresholds line: the file and what is missing.
grep -v '^# thresholds' pi.csv.estimates.csv >pi-bare.csv
expect 65 "pi-bare\\.csv: a PI's estimates \\(w_1\\.\\.w_3\\) without their" -- plot adaptive none.csv --estimates pi-bare.csv -o bare.png
echo "plot adaptive: PNG, SVG, named estimates, 4 bad cases, report figure, a PI's estimates"
