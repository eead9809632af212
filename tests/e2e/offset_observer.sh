#!/usr/bin/env bash
# End-to-end: evaluate/sweep --offset-observer tau=S (issue 25 item 4, docs/adaptive.md).
# On the catheter's data_1_1 PI behind a 20 Hz servo, tracking data_1_5's output, with the
# plant that PI shifted by 3 deg (a params file built here, offset + 3): the fixed inverse
# leaves a mean error of about -3 deg; with the observer (tau 1 s) the mean error from 6 s on
# (4 tau after the first 2 s, the plays' start wiped) is the unshifted plant's own, within
# 3 exp(-3.9) = 0.06 deg (the filter's step response, update interval tau/10). Then the
# spec's errors and the adaptive loop refused in both commands by one rule (exit 2).
#   offset_observer.sh CABLELASH SCRATCH SHARED_DIR PARAMS PART
# PART: loop (the catheter loop; exit 77, a skip, without the data: ctest label shared-data)
# or checks (the refusals and the sweep's settings: no data needed).
set -u
bin=$1
scratch=$2
shared=${CABLELASH_SHARED_DIR:-$3}
params=$4
part=$5
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
failures=0
fail() { echo "offset_observer: $*" >&2; failures=$((failures + 1)); }
run() { "$bin" "$@" || { echo "offset_observer: exit $? from: cablelash $*" >&2; exit 1; }; }
a="$shared/data/tendon-catheter/data_1_1.csv"
b="$shared/data/tendon-catheter/data_1_5.csv"
if [ "$part" = loop ]; then
  if ! [ -f "$a" ] || ! [ -f "$b" ]; then
    echo "offset_observer: skip: $a or $b not present"
    exit 77
  fi
  run identify "$a" --input-col "Tendon Disp." --output-col "Angle x" --input-units mm --model pi -o pi.json 2>/dev/null
  python3 -c "import json; d = json.load(open('pi.json')); d['offset'] += 3.0; json.dump(d, open('pi_shift3.json', 'w'))"
  loop=(--params pi.json --servo bandwidth=20 --desired "$b" --time-col Time --value-col "Angle x" --settle 6
        --inverse smooth --zeta 1 --omega 50 -q)
  run evaluate "${loop[@]}" -o own.csv
  run evaluate "${loop[@]}" --plant params:pi_shift3.json -o fixed.csv
  run evaluate "${loop[@]}" --plant params:pi_shift3.json --offset-observer tau=1 -o obs.csv
  python3 - <<'PY' || fail "the observer did not remove the 3 deg offset (numbers above)"
import csv, json, math
def mean_after(f, t0):
    rows = list(csv.reader(l for l in open(f) if not l.startswith("#")))
    h = rows[0]; ti, ei = h.index("t"), h.index("error")
    w = [float(r[ei]) for r in rows[1:] if float(r[ti]) >= t0]
    return sum(w) / len(w)
own, fixed, obs = (mean_after(f, 6.0) for f in ("own.csv", "fixed.csv", "obs.csv"))
m = json.load(open("obs.csv.metrics.json"))
print(f"mean error from 6 s: own plant {own:.4f}, shifted fixed {fixed:.4f}, shifted observer {obs:.4f} deg; "
      f"rms {json.load(open('fixed.csv.metrics.json'))['metrics']['rms_error_deg']:.4f} -> {m['metrics']['rms_error_deg']:.4f}")
assert abs(fixed - own + 3.0) < 0.05, "the fixed inverse should keep the whole offset"
assert abs(obs - own) <= 3.0 * math.exp(-3.9), "the observer's mean error is not the unshifted plant's"
assert m["offset_observer"]["tau_s"] == 1.0 and abs(m["offset_observer"]["final_estimate"] - 3.0) < 0.06
assert "offset_observer" not in json.load(open("fixed.csv.metrics.json"))
PY
  [ $failures -eq 0 ] || { echo "offset_observer: $failures failure(s)" >&2; exit 1; }
  echo "offset_observer: the loop ok"
  exit 0
fi
# The spec's errors, both commands, exit 2 naming the flag.
quick=(--params "$params" --trajectory sine:amp=10,freq=0.5 --duration 3 --settle 1 -q)
for spec in "" tau tau= tau=0 tau=-1 tau=nan tau=inf tau=1,tau=2 tau=1,rate=2 rate=2; do
  for cmd in evaluate sweep; do
    rm -f "bad_$cmd.csv"
    "$bin" "$cmd" "${quick[@]}" --offset-observer "$spec" -o "bad_$cmd.csv" 2>err.txt
    rc=$?
    [ $rc -eq 2 ] || fail "$cmd --offset-observer '$spec': exit $rc, not 2"
    grep -q -- "--offset-observer" err.txt || fail "$cmd --offset-observer '$spec': the message does not name the flag"
    [ -e "bad_$cmd.csv" ] && fail "$cmd --offset-observer '$spec': wrote its output"
  done
done
for cmd in evaluate sweep; do
  "$bin" "$cmd" "${quick[@]}" --adaptive rls --offset-observer tau=1 -o "rls_$cmd.csv" 2>err.txt
  rc=$?
  [ $rc -eq 2 ] || fail "$cmd --adaptive rls --offset-observer: exit $rc, not 2"
  grep -q -- "--offset-observer: not with the adaptive loop (--adaptive rls" err.txt || fail "$cmd: $(cat err.txt)"
done
# A sweep records its observer in the settings (and so in their hash): shards of others do not merge.
run sweep "${quick[@]}" --zeta 1:1:1 --omega 50:50:1 -o plain.csv
run sweep "${quick[@]}" --zeta 1:1:1 --omega 50:50:1 --offset-observer tau=1 -o obs1.csv
grep -q '"offset_observer":{"tau_s":1.0}' obs1.csv || fail "the sweep's settings do not record the observer"
grep -q '"offset_observer"' plain.csv && fail "a sweep without the observer records one"
"$bin" merge plain.csv obs1.csv -o merged.csv -q 2>err.txt && fail "shards with and without the observer merged"
grep -q "a shard of a different sweep (settings hash" err.txt || fail "merge: $(cat err.txt)"
[ $failures -eq 0 ] || { echo "offset_observer: $failures failure(s)" >&2; exit 1; }
echo "offset_observer: ok"
