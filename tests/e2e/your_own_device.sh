#!/usr/bin/env bash
# End-to-end: the README's "Your own device" walk-through, exactly its commands (the sh
# block between the your-own-device markers), on the measured catheter logs in
# ../shared/data/tendon-catheter/. Skips (exit 77) where that folder is absent.
#   your_own_device.sh CABLELASH SCRATCH README SHARED_DIR
# The shared folder is $CABLELASH_SHARED_DIR when set (a run-time setting: scripts/test
# hides it so), else SHARED_DIR (the CMake value).
set -u
bin=$1
scratch=$2
readme=$3
shared=${CABLELASH_SHARED_DIR:-$4}
for i in 1 2 3 4 5; do
  [ -f "$shared/data/tendon-catheter/data_1_$i.csv" ] || { echo "skip: $shared/data/tendon-catheter/data_1_$i.csv not present"; exit 77; }
done
rm -rf "$scratch" && mkdir -p "$scratch/work" && ln -s "$(cd "$shared" && pwd)" "$scratch/shared" || exit 2
cd "$scratch/work" || exit 2
commands=$(awk '/<!-- your-own-device:begin -->/ { on = 1; next } /<!-- your-own-device:end -->/ { on = 0 }
  on && !/^```/' "$readme")
[ -n "$commands" ] || { echo "your_own_device: no commands between the markers in $readme" >&2; exit 1; }
cablelash() { "$bin" "$@"; }
set -e
eval "$commands"
set +e
failures=0
fail() { echo "your_own_device: $*" >&2; failures=$((failures + 1)); }
for f in fits/data_1_{1,2,3,4,5}.params.json fits/joint.params.json fits/identify-summary.csv \
         fits/identify-summary.json fits/data_1_1.holdout.json fits/validate.json fits/validate-cycles.csv \
         fits/cross.json fits/cross.csv fits/cross.png run.csv run.csv.metrics.json report/report.md; do
  [ -s "$f" ] || fail "$f missing"
done
grep -q '"m": "deg/mm"' fits/identify-summary.json || fail "the summary's m is not in deg/mm"
grep -q '"holdout"' fits/data_1_1.holdout.json || fail "no held-out rms in the holdout fit"
grep -q 'v \[mm\]' run.csv || fail "run.csv's units do not say the command is in mm"
grep -q '"tracking": "mm"' run.csv.metrics.json || fail "the metrics do not say tracking is in mm"
grep -q '"plant_params_hash"' run-other.csv.metrics.json || fail "run-other's metrics do not record the plant file's hash"
python3 -c "import json; d = json.load(open('fits/robust.json')); assert len(d['best']['over_plants']['plants']) == 3" ||
  fail "fits/robust.json does not list the three plants' errors at the choice"
[ "$(grep -vc '^#' fits/cross.csv)" -eq 6 ] || fail "cross.csv is not a header and 5 rows (after its comments)"
exit $((failures > 0))
