#!/usr/bin/env bash
# End-to-end: `evaluate`/`sweep --adaptive rls` behind --servo (issue 25 item 4, docs/adaptive.md).
#   adaptive_servo.sh CABLELASH SCRATCH SHARED_DIR PARAMS PART  (PARAMS: a backlash params file)
# PART loop: the catheter's data_1_1 PI (identified here, mm -> deg) behind a 20 Hz servo,
#   tracking data_1_5's output, the plant that PI with its offset + 3 deg: the fixed inverse
#   keeps the whole offset (mean error about -3 deg from 6 s on, against the unshifted
#   plant's own), the online PI (RLS on w, g, d) removes it: its mean error from 6 s on is
#   within 0.15 deg of the unshifted plant's, its rms within 0.05 deg. (Its d alone is not
#   d + 3: the plays of r 2.0-2.6 mm barely move on this stroke and trade with the offset.)
#   Exit 77 (a skip) without the data: ctest label shared-data.
# PART pairs: evaluate and sweep accept and refuse the same drive x model pairs (one rule,
#   require_adaptive_loop): PI, rate PI and backlash behind --servo ideal and 20 Hz run in
#   both (exit 0), --drift with a PI is refused by both with one message (exit 2).
set -u
bin=$1
scratch=$2
shared=${CABLELASH_SHARED_DIR:-$3}
backlash=$4
part=$5
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
failures=0
fail() { echo "adaptive_servo: $*" >&2; failures=$((failures + 1)); }
run() { "$bin" "$@" || { echo "adaptive_servo: exit $? from: cablelash $*" >&2; exit 1; }; }
if [ "$part" = loop ]; then
  a="$shared/data/tendon-catheter/data_1_1.csv"
  b="$shared/data/tendon-catheter/data_1_5.csv"
  if ! [ -f "$a" ] || ! [ -f "$b" ]; then
    echo "adaptive_servo: skip: $a or $b not present"
    exit 77
  fi
  run identify "$a" --input-col "Tendon Disp." --output-col "Angle x" --input-units mm --model pi -o pi.json 2>/dev/null
  python3 -c "import json; d = json.load(open('pi.json')); d['offset'] += 3.0; json.dump(d, open('pi_shift3.json', 'w'))"
  loop=(--params pi.json --servo bandwidth=20 --desired "$b" --time-col Time --value-col "Angle x" --settle 6
        --inverse smooth --zeta 1 --omega 50 -q)
  run evaluate "${loop[@]}" -o own.csv
  run evaluate "${loop[@]}" --plant params:pi_shift3.json -o fixed.csv
  run evaluate "${loop[@]}" --plant params:pi_shift3.json --adaptive rls -o rls.csv
  python3 - <<'PY' || fail "the online PI did not remove the 3 deg offset (numbers above)"
import csv, json
def mean_after(f, t0):
    rows = list(csv.reader(l for l in open(f) if not l.startswith("#")))
    h = rows[0]; ti, ei = h.index("t"), h.index("error")
    w = [float(r[ei]) for r in rows[1:] if float(r[ti]) >= t0]
    return sum(w) / len(w)
own, fixed, rls = (mean_after(f, 6.0) for f in ("own.csv", "fixed.csv", "rls.csv"))
m = json.load(open("rls.csv.metrics.json"))
d0 = json.load(open("pi.json"))["offset"]
d = m["adaptive"]["stats"]["final_pi"]["offset"]
rms = lambda f: json.load(open(f))["metrics"]["rms_error_deg"]
print(f"mean error from 6 s: own plant {own:.4f}, shifted fixed {fixed:.4f}, shifted online PI {rls:.4f} deg; "
      f"rms own {rms('own.csv.metrics.json'):.4f}, fixed {rms('fixed.csv.metrics.json'):.4f}, online PI "
      f"{rms('rls.csv.metrics.json'):.4f} deg; final d {d:.4f} (the plant's {d0 + 3.0:.4f}); "
      f"accepted {m['adaptive']['stats']['accepted']} of {m['adaptive']['stats']['offered']}")
assert abs(fixed - own + 3.0) < 0.05, "the fixed inverse should keep the whole offset"
assert abs(rls - own) < 0.15, "the online PI's mean error is not the unshifted plant's"
assert abs(rms("rls.csv.metrics.json") - rms("own.csv.metrics.json")) < 0.05, "the online PI's rms is not the own plant's"
assert m["servo"]["spec"].startswith("bandwidth=20")
PY
  [ $failures -eq 0 ] || { echo "adaptive_servo: $failures failure(s)" >&2; exit 1; }
  echo "adaptive_servo: the loop ok"
  exit 0
fi
cat >pi.json <<'JSON'
{"schema_version": 1, "model": "pi", "thresholds": [1, 3, 6], "weights": [0.4, 0.3, 0.25], "linear_gain": 0.1, "offset": 0.5, "units": {"input": "deg", "output": "deg"}}
JSON
cat >rate.json <<'JSON'
{"schema_version": 1, "model": "pi", "variant": "rate", "thresholds": [1, 3, 6], "weights": [0.4, 0.3, 0.25], "linear_gain": 0.1, "offset": 0.5, "rate_gain": 0.3, "rate_scale": 20, "rate_window_s": 0.02, "units": {"input": "deg", "output": "deg"}}
JSON
quick=(--trajectory sine:amp=10,freq=0.5 --duration 3 --settle 1 --load none --adaptive rls -q)
for params in pi.json rate.json "$backlash"; do
  for servo in ideal bandwidth=20; do
    "$bin" evaluate --params "$params" --servo "$servo" "${quick[@]}" -o e.csv 2>err.txt ||
      fail "evaluate $params --servo $servo: exit $?: $(cat err.txt)"
    "$bin" sweep --params "$params" --servo "$servo" "${quick[@]}" --zeta 1:1:1 --omega 50:50:1 -o s.csv 2>err.txt ||
      fail "sweep $params --servo $servo: exit $?: $(cat err.txt)"
    grep -q '^[0-9]*,smooth,,1,50,0,0,0.9999,0,ok,' s.csv || fail "sweep $params --servo $servo: the RLS row is not ok"
  done
  rm -f e.csv s.csv
done
for params in pi.json rate.json; do
  "$bin" evaluate --params "$params" --servo ideal "${quick[@]}" --drift relaxation --scenario polymer -o e.csv 2>e.err
  re=$?
  "$bin" sweep --params "$params" --servo ideal "${quick[@]}" --drift relaxation --scenario polymer --zeta 1:1:1 \
    --omega 50:50:1 -o s.csv 2>s.err
  rs=$?
  [ $re -eq 2 ] && [ $rs -eq 2 ] || fail "$params --drift: evaluate exit $re, sweep exit $rs (both 2)"
  cmp -s e.err s.err || fail "$params --drift: evaluate and sweep say different things: $(cat e.err) / $(cat s.err)"
done
[ $failures -eq 0 ] || { echo "adaptive_servo: $failures failure(s)" >&2; exit 1; }
echo "adaptive_servo: ok"
