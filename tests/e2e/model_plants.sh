#!/usr/bin/env bash
# End-to-end: the closed loop with models of any kind (issues 15 and 16) on two logs of
# one device, mm in, deg out: the PI inverse on the PI plant of log A with an ideal servo
# tracks log B's output (rms <= 0.05 deg; the backlash inverse's error on the same run
# is printed beside it), a sweep over the plants of both logs, the rate PI in every
# command, the units of every file,
# and the plant file of other units refused (65).
#   model_plants.sh CABLELASH SCRATCH shared SHARED_DIR   the catheter's data_1_1 and data_1_5 (skip 77 without)
#   model_plants.sh CABLELASH SCRATCH generated GENERATOR  two logs of that shape (cablelash_catheter_shaped_log,
#                                                          seeds 42 and 7), everywhere
set -u
bin=$1
scratch=$2
mode=$3
if [ "$mode" = shared ]; then
  shared=${CABLELASH_SHARED_DIR:-$4}
  a="$shared/data/tendon-catheter/data_1_1.csv"
  b="$shared/data/tendon-catheter/data_1_5.csv"
  for f in "$a" "$b"; do [ -f "$f" ] || { echo "skip: $f not present"; exit 77; }; done
fi
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
if [ "$mode" = generated ]; then
  a=$scratch/a.csv
  b=$scratch/b.csv
  "$4" "$a" && "$4" "$b" 7 || exit 2
fi
failures=0
fail() { echo "model_plants: $*" >&2; failures=$((failures + 1)); }
run() { "$bin" "$@" || { echo "model_plants: exit $? from: cablelash $*" >&2; exit 1; }; }
cols=(--input-col "Tendon Disp." --output-col "Angle x" --input-units mm)
run identify "$a" "${cols[@]}" -o bl_a.json 2>/dev/null
run identify "$a" "${cols[@]}" --model pi -o pi_a.json 2>/dev/null
run identify "$b" "${cols[@]}" --model pi -o pi_b.json 2>/dev/null
desired=(--desired "$b" --time-col Time --value-col "Angle x" --settle 4)
run evaluate --params pi_a.json --servo ideal "${desired[@]}" --inverse smooth --zeta 1 --omega 50 -o pi.csv -q
run evaluate --params bl_a.json --plant params:pi_a.json --servo ideal "${desired[@]}" --inverse smooth --zeta 1 \
    --omega 50 -o bl.csv -q
rms() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['metrics']['rms_error_deg'])" "$1"; }
pi=$(rms pi.csv.metrics.json)
bl=$(rms bl.csv.metrics.json)
echo "PI plant of $(basename "$a"), desired $(basename "$b"), servo ideal: PI inverse rms $pi deg, backlash inverse rms $bl deg"
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) <= 0.05 else 1)" "$pi" || fail "the PI inverse's rms $pi deg > 0.05"
python3 -c "import sys; sys.exit(0 if float(sys.argv[2]) > float(sys.argv[1]) else 1)" "$pi" "$bl" ||
  fail "the backlash inverse ($bl deg) is not worse than the PI's ($pi deg) on the PI plant"
grep -q '"plant_params_hash"' bl.csv.metrics.json || fail "no plant_params_hash in the provenance"
grep -q '"tracking": "mm"' bl.csv.metrics.json || fail "the metrics do not say tracking is in mm"
grep -q 'v \[mm\]' bl.csv || fail "bl.csv's units do not say the command is in mm"
grep -q '"max_tracking_deg"' bl.csv.metrics.json && fail "a _deg key labels mm"
# A sweep over both logs' plants with a servo of finite bandwidth, the worst plant's choice.
run sweep --params bl_a.json --servo bandwidth=20 --plant params:pi_a.json,params:pi_b.json,params:bl_a.json \
    "${desired[@]}" --zeta 0.7:1.4:2 --omega 20:80:2 --summary s.json -o s.csv -q
grep -q '^run,inverse,zhou_k_s_per_deg,zeta,omega_rad_s,zeta_index,omega_index,plant,status,max_error_deg,rms_error_deg,max_tracking,peak_rate,' s.csv ||
  fail "the sweep table's header has no plant column or a _deg name on mm"
python3 - s.json <<'PY' || fail "the summary does not list each plant's error at the choice"
import json, sys
d = json.load(open(sys.argv[1]))
over = d["best"]["over_plants"]
assert over["objective"] == "worst" and len(over["plants"]) == 3, over
assert over["value"] == max(p["metrics"]["max_error_deg"] for p in over["plants"])
assert [p["model"] for p in over["plants"]] == ["pi", "pi", "backlash"]
assert d["best"]["metrics"]["units"] == {"error": "deg", "tracking": "mm", "rate": "mm/s"}
assert len(d["provenance"]["plant_params_hashes"]) == 3
PY
# Its two shards merged: the same table and best; the summary over plants holds every row,
# counted against --max-memory (refused before any output).
for i in 0 1; do
  run sweep --params bl_a.json --servo bandwidth=20 --plant params:pi_a.json,params:pi_b.json,params:bl_a.json \
      "${desired[@]}" --zeta 0.7:1.4:2 --omega 20:80:2 --shard $i/2 -o s$i.csv -q
done
run merge s1.csv s0.csv -o sm.csv --summary sm.json -q
cmp -s sm.csv s.csv || fail "the merged shards of the sweep over plants differ from its table"
python3 -c "import json,sys; a,b=(json.load(open(f))['best'] for f in sys.argv[1:]); sys.exit(a != b)" s.json sm.json ||
  fail "the merge's best over plants differs from the sweep's"
"$bin" merge s0.csv s1.csv -o big.csv --summary big.json --max-memory 1k 2> big.err
[ $? -eq 2 ] && grep -q -- "--max-memory" big.err && grep -q "rows x 1200 B" big.err && [ ! -e big.csv ] ||
  fail "merge over plants past --max-memory: $(cat big.err)"
# A PI inverse sweep: no zhou (refused when asked for), the model recorded.
run sweep --params pi_a.json --servo ideal "${desired[@]}" --zeta 1:1:1 --omega 50:50:1 -o p.csv -q
grep -q '"model":"pi"' p.csv || fail "the PI sweep's settings do not record its model"
grep -q ',zhou,' p.csv && fail "a PI sweep ran a zhou baseline"
"$bin" sweep --params pi_a.json --servo ideal "${desired[@]}" --zhou-k 1 -o z.csv -q 2> z.err
[ $? -eq 2 ] && grep -q -- "--zhou-k: zhou is a backlash inverse; --params pi_a.json is a PI model" z.err ||
  fail "zhou of a PI: $(cat z.err)"
# The rate-dependent PI of log A in every command: its exact and smooth inverses on its own
# plant with an ideal servo (the identity: rms <= 1e-9 deg), zhou refused (2), a plant
# of another command (params:), a sweep, validate and the report.
run identify "$a" "${cols[@]}" --model pi:rate -o rate_a.json 2>/dev/null
for inv in exact smooth; do
  run evaluate --params rate_a.json --servo ideal "${desired[@]}" --inverse $inv --zeta 1 --omega 50 -o rate_$inv.csv -q
  r=$(rms rate_$inv.csv.metrics.json)
  python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) <= 1e-9 else 1)" "$r" ||
    fail "the rate PI's $inv inverse on its own plant leaves $r deg"
done
grep -q '"variant": "rate"' rate_exact.csv.metrics.json || fail "the metrics do not record the rate PI's variant"
"$bin" evaluate --params rate_a.json --servo ideal "${desired[@]}" --inverse zhou -o rz.csv -q 2> rz.err
[ $? -eq 2 ] && grep -q -- "--inverse zhou: a backlash inverse; --params rate_a.json is a PI model" rz.err ||
  fail "zhou of a rate PI: $(cat rz.err)"
run evaluate --params pi_a.json --plant params:rate_a.json --servo ideal "${desired[@]}" -o on_rate.csv -q
grep -q '"model": "pi:rate"' on_rate.csv.metrics.json || fail "the plant model is not recorded as pi:rate"
run sweep --params rate_a.json --servo bandwidth=20 "${desired[@]}" --zeta 0.7:1.4:2 --omega 20:80:2 -o rs.csv -q
grep -q '"variant":"rate"' rs.csv || fail "the rate PI sweep's settings do not record its variant"
run validate --params rate_a.json "$b" -o rv.json -q
grep -q '"rate_window"' rv.json || fail "validate does not record the rate window of the log it scored"
if "$bin" report --help >/dev/null 2>&1; then
  # The sweep's settings and the run's metrics name the same params (one params_hash).
  run report --params rate_a.json --log "$a" --sweep rs.csv --evaluation rate_exact.csv -o rate_report -q
  grep -q "rate gain β" rate_report/report.md || fail "the report has no rate gain row"
fi
# A plant file in other units: refused with both named.
sed 's/"mm"/"cm"/g; s/deg\/mm/deg\/cm/g' pi_b.json > pi_cm.json
"$bin" evaluate --params bl_a.json --plant params:pi_cm.json --servo ideal "${desired[@]}" -o x.csv -q 2> x.err
[ $? -eq 65 ] && grep -q "pi_cm.json: units: the plant's model is in cm in, deg out; --params bl_a.json is in mm in, deg out" x.err ||
  fail "a plant in cm: $(cat x.err)"
[ -e x.csv ] && fail "x.csv written though the plant was refused"
exit $((failures > 0))
