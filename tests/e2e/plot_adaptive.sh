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
echo "plot adaptive: PNG, SVG, named estimates, 4 bad cases, report figure"
