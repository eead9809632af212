#!/usr/bin/env bash
# Every bound on work that a typed value decides (issue 28's done-when: "No command's wall
# time grows with a typed magnitude"): each bound given 10x and 1000x past its limit must
# be refused within 1 s of wall time, with the documented exit code, a message naming the
# flag or field, and no file that existed changed (no output, no temporary). The limits
# are the tool's own (docs/model-checks.md, docs/reliability.md); where 1000x cannot be
# typed (a command-line argument holds at most 128 kB) the case says so.
#   bounds.sh CABLELASH SCRATCH
set -u
cablelash=$1
scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
failures=0 runs=0
fail() { echo "bounds: $*" >&2; failures=$((failures + 1)); }
made() { "$@" -q >/dev/null 2>&1 || { echo "bounds: cannot make inputs: $*" >&2; exit 1; }; }

# Inputs: a 4 s log at 200 Hz, a 2 s desired output at 200 Hz, one params file per kind.
made "$cablelash" simulate --duration 4 --rate 200 --trajectory sine:amp=10,freq=1 -o log.csv
made "$cablelash" compensate --trajectory sine:amp=8,freq=1 --duration 2 --rate 200 --m 1 --c-r 1 --c-l -1 -o desired.csv
for kind in backlash pi pi:rate; do
  made "$cablelash" identify log.csv --input-col motor --output-col output --model "$kind" -o "${kind/:/_}.json"
done
# A copy of a JSON file with one value replaced: with_value SRC DEST KEY VALUE (KEY "weights.0").
with_value() {
  python3 - "$@" <<'EOF'
import json, sys
src, dest, key, value = sys.argv[1:]
doc = json.load(open(src))
node, parts = doc, key.split(".")
for p in parts[:-1]:
    node = node[int(p)] if isinstance(node, list) else node[p]
v = json.loads(value)
if isinstance(node, list): node[int(parts[-1])] = v
else: node[parts[-1]] = v
json.dump(doc, open(dest, "w"))
EOF
}
# The desired output with the time after its 200th sample moved on by GAP seconds.
with_gap() { awk -F, -v OFS=, -v g="$2" '/^[0-9]/ && ++n > 200 { $1 = sprintf("%.17g", $1 + g) } { print }' desired.csv >"$1"; }

state() { ls -A | grep -Ev '^(out|stdout\.txt|stderr\.txt)' | sort; cat ./*.csv ./*.json 2>/dev/null | cksum; }
# check NAME WANT_EXIT MUST_NAME COMMAND...: refused within 1 s, naming MUST_NAME, nothing changed.
check() {
  local name=$1 want=$2 must_name=$3; shift 3
  runs=$((runs + 1))
  rm -rf out out.*
  local before t0 rc ms
  before=$(state)
  t0=$(date +%s%N)
  timeout 30 "$cablelash" "$@" >stdout.txt 2>stderr.txt
  rc=$?
  ms=$((($(date +%s%N) - t0) / 1000000))
  [ "$rc" = "$want" ] || fail "$name: exit $rc, expected $want: $(head -c 300 stderr.txt)"
  grep -qF -- "$must_name" stderr.txt || fail "$name: stderr does not name '$must_name': $(head -c 300 stderr.txt)"
  [ "$ms" -le 1000 ] || fail "$name: took $ms ms, more than 1 s"
  ls -A | grep -Eq '^out(\.|$)' && fail "$name: an output appeared"
  ls -A | grep -Eq 'cablelash\.(tmp|old)-' && fail "$name: a temporary was left"
  [ "$(state)" = "$before" ] || fail "$name: a file that existed changed (or one appeared)"
  printf '%-58s exit %s %5d ms\n' "$name" "$rc" "$ms"
}

D=(--desired desired.csv --time-col t --value-col u_d --settle 0)
# --- the rate PI's window against the samples (log 4 s at 200 Hz; desired 2 s) ---
for f in 10 1000; do
  check "identify rate window ${f}x the log's span" 2 "--model window" \
    identify log.csv --input-col motor --output-col output --model "pi:rate,window=$((4 * f))" -o out.json
  check "identify rate window ${f}x below half the period" 2 "--model window" \
    identify log.csv --input-col motor --output-col output --model "pi:rate,window=$(python3 -c "print(0.0025 / $f)")" -o out.json
  with_value pi_rate.json case.json rate_window_s "$((2 * f))"
  check "compensate rate_window_s ${f}x the desired span" 65 rate_window_s \
    compensate --desired desired.csv --params case.json -o out.csv
  check "evaluate rate_window_s ${f}x the desired span" 65 rate_window_s \
    evaluate --params case.json "${D[@]}" --inverse exact --load none -o out.csv
done
# --- magnitudes of every kind (slopes in [1e-12, 1e12], the rate gain <= 1e12) ---
for x in 1e13 1e15; do
  for field in weights.0 linear_gain; do
    with_value pi.json case.json "$field" "$x"
    check "evaluate pi $field = $x" 65 "${field/.0/[0]}" evaluate --params case.json "${D[@]}" --inverse exact --load none -o out.csv
  done
  with_value pi_rate.json case.json rate_gain "$x"
  check "compensate pi:rate rate_gain = $x" 65 rate_gain compensate --desired desired.csv --params case.json -o out.csv
  with_value backlash.json case.json m "$x"
  check "validate backlash m = $x" 65 "m: must be in" validate log.csv --params case.json -o out.json
  check "compensate --m $x" 2 "--m" compensate --desired desired.csv --m "$x" --c-r 1 --c-l -1 -o out.csv
done
for x in 1e-13 1e-15; do
  check "compensate --m $x" 2 "--m" compensate --desired desired.csv --m "$x" --c-r 1 --c-l -1 -o out.csv
done
rm -f case.json
# --- the servo's work: 1e8 RK4 steps over the commands (bandwidth, time gaps) ---
for bw in 2e6 2e8; do  # 10x and 1000x the bandwidth 1e8 steps allow over 2 s
  check "evaluate --servo bandwidth=$bw" 2 "--servo" \
    evaluate --params pi.json "${D[@]}" --servo "bandwidth=$bw" --inverse exact -o out.csv
done
# bandwidth 20 Hz: 1e8 steps span about 1.6e5 s (the message's own count), so gaps of 1.6e6 and 1.6e8 s.
for gap in 1.6e6 1.6e8; do
  with_gap gap.csv "$gap"
  check "evaluate --servo over a $gap s gap" 2 "--servo" \
    evaluate --params backlash.json --desired gap.csv --time-col t --value-col u_d --settle 0 --servo bandwidth=20 \
    --inverse exact -o out.csv
done
# --- time gaps against the rate PI's period: the mean interval at most 2x the median ---
for gap in 40 4000; do  # the mean interval 10x and 1000x the 2x median (0.005 s)
  with_gap gap.csv "$gap"
  check "compensate pi:rate over a $gap s gap" 65 "not uniform" compensate --desired gap.csv --params pi_rate.json -o out.csv
done
rm -f gap.csv
# --- operators: pi:n=K and --thresholds at most 1000 ---
for n in 10000 1000000; do
  check "identify pi:n=$n" 2 "--model" identify log.csv --input-col motor --output-col output --model "pi:n=$n" -o out.json
done
# 10x only: 10,000 thresholds are 68 kB; 1,000,000 do not fit in one argument (128 kB).
check "identify --thresholds 10x (10000 values)" 2 "--thresholds" \
  identify log.csv --input-col motor --output-col output --model pi \
  --thresholds "$(python3 -c "print(','.join(str(i * 0.001) for i in range(10000)))")" -o out.json
# --- labels in a cross-validation matrix (plot cross: names of at most 256 characters) ---
# (its count of logs, at most 1000, is not a typed magnitude: 10x is a 10,000 x 10,000
# matrix that must be read whole first.)
for f in 10 1000; do
  python3 - "$f" <<'EOF'
import sys
name = "a" * (256 * int(sys.argv[1]))
open("cross.csv", "w").write("fitted_on,%s,b\n%s,0.5,0.6\nb,0.7,0.8\n" % (name, name))
EOF
  check "plot cross a label ${f}x the limit" 65 "characters, at most 256" plot cross cross.csv -o out.png
done
rm -f cross.csv
# --- report's and plot's work: figure size and resolution ---
for f in 10 1000; do
  check "report --dpi ${f}x the limit" 2 "--dpi" report --params pi.json --dpi "$((1200 * f))" -o out
  check "report --size ${f}x the limit" 2 "--size" report --params pi.json --size "$((20000 * f))x$((20000 * f))" -o out
  check "plot --size ${f}x the limit" 2 "size" plot loop log.csv backlash.json --size "$((20000 * f))x$((20000 * f))" -o out.png
done
# --- memory: a request's estimate against --max-memory ---
for d in 42 4200; do  # 10x and 1000x the 1 MB limit (240 B a sample at 1000 Hz)
  check "compensate $d s against --max-memory 1MB" 2 "--max-memory" \
    compensate --trajectory sine:amp=1,freq=1 --duration "$d" --rate 1000 --m 1 --c-r 1 --c-l -1 --max-memory 1MB -o out.csv
done
# --- a sweep's grid: at most 100000 values an axis, and its table against the free space ---
for n in 1000000 100000000; do
  check "sweep --zeta with $n values" 2 "--zeta: N must be in [1, 100000]" \
    sweep --params backlash.json "${D[@]}" --zeta "0.5:2:$n" --omega 1:50:2 --load none -o out.csv
done
free=$(df -Pk . | awk 'NR == 2 { print $4 * 1024 }')
for f in 10 1000; do  # rows of about 212 B: the grid n x n whose table is 10x and 1000x the free space
  n=$(python3 -c "import math; print(math.ceil(math.sqrt($f * $free / 212)))")
  [ "$n" -le 100000 ] || { echo "bounds: sweep grid ${f}x the free space: $n values an axis, past the axis bound (checked above)"; continue; }
  check "sweep grid ${f}x the free space ($n x $n)" 73 "--zeta, --omega" \
    sweep --params backlash.json "${D[@]}" --zeta "0.5:2:$n" --omega "1:50:$n" --load none -o out.csv
done
# --- counts typed as flags: --refine-evals <= 100000, --confirm <= 10000 ---
for f in 10 1000; do
  check "sweep --refine-evals ${f}x the limit" 2 "--refine-evals" \
    sweep --params backlash.json "${D[@]}" --zeta 1:2:2 --omega 10:20:2 --refine --refine-evals "$((100000 * f))" -o out.csv
  check "sweep --confirm ${f}x the limit" 2 "--confirm" \
    sweep --params backlash.json "${D[@]}" --zeta 1:2:2 --omega 10:20:2 --confirm "$((10000 * f))" -o out.csv
done
# --- nesting of a JSON file (64 levels) ---
for f in 10 1000; do
  python3 -c "import sys; n = 64 * $f; sys.stdout.write('[' * n + ']' * n)" >deep.json
  check "compensate a params file nested ${f}x the limit" 65 "deep.json" compensate --desired desired.csv --params deep.json -o out.csv
done
rm -f deep.json

echo "bounds: $runs runs, $failures failures"
[ "$failures" = 0 ]
