#!/usr/bin/env bash
# The model x command matrix (issue 28): every model kind (backlash, PI, rate PI) through
# every command that reads a params file, with the hostile cases in their general form:
# magnitudes past a parameter's bound, rate windows past the samples, time gaps, a renamed
# log, inputs made from another params file, quotes in paths. Each refused run must exit
# with the documented code, name the flag or field on stderr, finish within its bound's
# time (no work that grows with a typed magnitude) and change no file that existed.
# A new model kind added to KINDS that skips one of the checks fails here.
#   models.sh CABLELASH SCRATCH
set -u
cablelash=$1
scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
failures=0 runs=0
fail() { echo "models: $*" >&2; failures=$((failures + 1)); }
KINDS=(backlash pi pi:rate)

# Good inputs: a simulated log, its desired output, one params file of each kind.
"$cablelash" simulate --duration 4 --rate 200 --trajectory sine:amp=10,freq=1 -o log.csv --meta log.csv.meta.json -q ||
  { echo "models: cannot make log.csv" >&2; exit 1; }
"$cablelash" compensate --trajectory sine:amp=8,freq=1 --duration 2 --rate 200 --m 1 --c-r 1 --c-l -1 \
  -o desired.csv -q || { echo "models: cannot make desired.csv" >&2; exit 1; }
file_of() { printf '%s.json' "${1//:/_}"; }
for kind in "${KINDS[@]}"; do
  "$cablelash" identify log.csv --input-col motor --output-col output --model "$kind" -o "$(file_of "$kind")" -q ||
    { echo "models: cannot identify $kind" >&2; exit 1; }
done
# Another log (other samples) and a copy of the params that names it under the log's name.
"$cablelash" simulate --duration 4 --rate 200 --trajectory sine:amp=12,freq=1 -o other.csv -q ||
  { echo "models: cannot make other.csv" >&2; exit 1; }
# A desired output with one long time gap (1e12 s between two samples).
awk -F, -v OFS=, '/^[0-9]/ && ++n > 200 { $1 = sprintf("%.17g", $1 + 1e12) } { print }' desired.csv >gap.csv

state() { ls -A | grep -Ev '^(out\.|stdout\.txt|stderr\.txt|case\.|run\.)' | sort; cat ./*.csv ./*.json 2>/dev/null | cksum; }

# check NAME WANT_EXIT MUST_NAME MAX_SECONDS COMMAND...: one run; every rule above.
check() {
  local name=$1 want=$2 must_name=$3 max_s=$4; shift 4
  runs=$((runs + 1))
  rm -rf out.* out
  local before
  before=$(state)
  local t0 t1
  t0=$(date +%s%N)
  timeout 60 "$cablelash" "$@" >stdout.txt 2>stderr.txt
  local rc=$?
  t1=$(date +%s%N)
  local ms=$(((t1 - t0) / 1000000))
  [ "$rc" = "$want" ] || fail "$name: exit $rc, expected $want: $(head -c 400 stderr.txt)"
  [ -z "$must_name" ] || grep -qF -- "$must_name" stderr.txt || fail "$name: stderr does not name '$must_name': $(head -c 400 stderr.txt)"
  [ "$ms" -le $((max_s * 1000)) ] || fail "$name: took $ms ms, more than $max_s s"
  if [ "$want" != 0 ]; then
    ls -A | grep -Eq '^out(\.|$)' && fail "$name: an output appeared: $(ls -A | grep -E '^out' | tr '\n' ' ')"
    ls -A | grep -Eq 'cablelash\.(tmp|old)-' && fail "$name: a temporary was left"
    [ "$(state)" = "$before" ] || fail "$name: a file that existed changed (or one appeared)"
  fi
}

# edit FILE JQ-LIKE-PYTHON: a copy of FILE with one value replaced (key path, value).
with_value() {  # with_value SRC DEST KEY VALUE  (KEY: "m", "weights.0", "rate_window_s")
  python3 - "$1" "$2" "$3" "$4" <<'EOF'
import json, sys
src, dest, key, value = sys.argv[1:]
doc = json.load(open(src))
node = doc
parts = key.split(".")
for p in parts[:-1]:
    node = node[int(p)] if isinstance(node, list) else node[p]
last = parts[-1]
v = json.loads(value)
if isinstance(node, list): node[int(last)] = v
else: node[last] = v
json.dump(doc, open(dest, "w"))
EOF
}

# The field each kind's magnitude case breaks, and its bound: the backlash's m and the PI's
# weights are slopes (<= 1e12); the rate PI's window is samples of the log (<= its span).
declare -A FIELD=([backlash]=m [pi]=weights.0 [pi:rate]=rate_window_s)
declare -A NAMED=([backlash]="m: must be in" [pi]="weights[0]: must be <= 1e12" [pi:rate]=rate_window_s)
declare -A LIMIT=([backlash]=1e12 [pi]=1e12 [pi:rate]=4)

# Every command that reads a params file, as NAME|EXIT|ARGS with @P@ the params file.
COMMANDS=(
  "compensate|65|compensate --desired desired.csv --params @P@ --inverse exact -o out.csv"
  "evaluate|65|evaluate --params @P@ --desired desired.csv --time-col t --value-col u_d --inverse exact --load none --settle 0 -o out.csv"
  "sweep|65|sweep --params @P@ --desired desired.csv --time-col t --value-col u_d --settle 0 --zeta 1:2:2 --omega 10:20:2 --load none -q -o out.csv"
  "validate|65|validate log.csv --params @P@ -o out.json"
  "report|65|report --params @P@ --log log.csv -o out"
  "plot|65|plot residuals @P@ log.csv -o out.png"
)

for kind in "${KINDS[@]}"; do
  p=$(file_of "$kind")
  field=${FIELD[$kind]}
  # --- magnitudes: 10x and 1000x past the bound, and the largest double: refused in 1 s ---
  for factor in 10 1000 1e296; do
    value=$(python3 -c "print(repr(float('${LIMIT[$kind]}') * float('$factor')))")
    with_value "$p" case.json "$field" "$value"
    for entry in "${COMMANDS[@]}"; do
      IFS='|' read -r command want template <<<"$entry"
      # The rate window beyond the samples is the samples' fault for the commands that run it.
      read -r -a args <<<"${template//@P@/case.json}"
      check "$kind $command $field=$value" "$want" "${NAMED[$kind]}" 1 "${args[@]}"
    done
  done
  rm -f case.json

  # --- a renamed log: other samples under the recorded name are refused ---
  cp log.csv log.keep
  cp other.csv log.csv
  check "$kind report renamed log" 66 "samples hash" 5 report --params "$p" -o out
  cp log.keep log.csv && rm -f log.keep

  # --- mixed inputs: a run made from another params file, given with this one ---
  for other in "${KINDS[@]}"; do
    [ "$other" = "$kind" ] && continue
    q=$(file_of "$other")
    run=run.${other//:/_}.csv
    [ -e "$run" ] || "$cablelash" evaluate --params "$q" --desired desired.csv --time-col t --value-col u_d \
      --inverse exact --load none --settle 0 -o "$run" -q || fail "evaluate $other exited with $?"
    check "$kind report with a $other run" 65 "were made from different parameters" 5 \
      report --params "$p" --evaluation "$run" -o out
  done

  # --- a time gap: the servo's work is bounded, the rate PI's period refused ---
  # (a rate PI refuses the gap first: its window needs one sample period)
  if [ "$kind" = pi:rate ]; then gap_exit=65 gap_name="not uniform"; else gap_exit=2 gap_name=--servo; fi
  check "$kind evaluate --servo over a 1e12 s gap" "$gap_exit" "$gap_name" 1 \
    evaluate --params "$p" --desired gap.csv --time-col t --value-col u_d --servo bandwidth=20 --inverse exact \
    --settle 0 -o out.csv
  for bw in 2e6 2e8; do  # 10x and 1000x the bandwidth 1e8 steps allow over 2 s
    check "$kind evaluate --servo bandwidth=$bw" 2 "--servo" 1 \
      evaluate --params "$p" --desired desired.csv --time-col t --value-col u_d --servo "bandwidth=$bw" \
      --inverse exact --settle 0 -o out.csv
  done
done
check "pi:rate compensate over a gap" 65 "not uniform" 1 compensate --desired gap.csv --params pi_rate.json -o out.csv
# identify --model pi:rate on a log with one long gap: its mean period was 145 s, its window one sample.
awk -F, -v OFS=, '/^[0-9]/ && ++n > 400 { $1 = sprintf("%.17g", $1 + 5000) } { print }' log.csv >gaplog.csv
check "identify pi:rate over a gap" 65 "not uniform" 5 \
  identify gaplog.csv --input-col motor --output-col output --model pi:rate -o out.json
check "validate pi:rate over a gap" 65 "not uniform" 5 validate gaplog.csv --params pi_rate.json -o out.json
rm -f gaplog.csv

# --- a log at 1e300: its errors' squares overflow; refused naming the log and the column
# (the writer's "cannot write a non-finite number (inf)" named neither) ---
awk -F, -v OFS=, '/^[0-9]/ { $4 = $4 * 1e300 } { print }' log.csv >big.csv
for kind in "${KINDS[@]}"; do
  check "$kind validate a log at 1e300" 65 "big.csv: cycle rms is inf" 1 validate big.csv --params "$(file_of "$kind")" -o out.json
done
rm -f big.csv

# --- options given empty, and auto's candidates on a fit part too short for them ---
check "identify --thresholds ''" 2 "--thresholds: is empty" 1 \
  identify log.csv --input-col motor --output-col output --model pi --thresholds '' -o out.json
# --holdout 0.95 leaves 41 samples: the backlash never moves down in them, the rate PI cannot
# choose its gain; both are dropped and said, the PI kept (auto ended the run).
check "identify --model auto --holdout 0.95" 0 "the rate-dependent pi candidate is dropped" 5 \
  identify log.csv --input-col motor --output-col output --model auto --holdout 0.95 -o out.json
grep -q "the backlash candidate is dropped" stderr.txt || fail "auto --holdout 0.95: the backlash candidate not said dropped"
rm -f out.json

# --- quotes in paths: every command reads back what another wrote under a name with '"' ---
for kind in "${KINDS[@]}"; do
  p=$(file_of "$kind")
  q='r"q'
  rm -f "$q".csv
  "$cablelash" compensate --desired desired.csv --params "$p" --inverse exact -o "$q.csv" -q ||
    fail "$kind compensate -o '$q.csv' exited with $?"
  check "$kind evaluate --desired '$q.csv'" 0 "" 30 \
    evaluate --params "$p" --desired "$q.csv" --time-col t --value-col u_d --inverse exact --load none --settle 0 \
    -o out.csv -q
  rm -f "$q".csv out.csv out.csv.metrics.json
done

# --- honest labels: report names the plant, actuator and model that ran, from the metrics ---
# A drive in mm (the catheter's): the tracking column is the metrics' max_tracking, in mm.
awk -F, -v OFS=, '/^t,/ { print "t,motor,output"; next } /^[0-9]/ { print $1, $3 / 10, $4 } /^#/ { print }' log.csv >mm.csv
for kind in "${KINDS[@]}"; do
  mm=mm.$(file_of "$kind")
  "$cablelash" identify mm.csv --input-col motor --output-col output --model "$kind" --input-units mm -o "$mm" -q || fail "identify $kind in mm exited with $?"
  "$cablelash" evaluate --params "$mm" --desired desired.csv --time-col t --value-col u_d --servo bandwidth=20 \
    --inverse exact --settle 0 -o run.mm.csv -q || fail "evaluate $kind in mm exited with $?"
  rm -rf rep && "$cablelash" report --params "$mm" --evaluation run.mm.csv -o rep -q >/dev/null ||
    fail "report $kind in mm exited with $?"
  grep -q 'max \\|v − θm\\| \[mm\]' rep/report.md || fail "$kind: report's tracking column is not in mm"
  grep -E '^\| exact' rep/report.md | grep -q nan && fail "$kind: report's row of the run in mm has nan"
  grep -q "scenario's motor model" rep/report.md && fail "$kind: report after --servo blames the scenario's motor"
  grep -q "an ideal servo (--servo)" rep/report.md || fail "$kind: report after --servo does not name the servo"
  if [ "$kind" != backlash ]; then
    grep -q "the identified B" rep/report.md && fail "$kind: report calls a $kind plant the identified B"
    grep -q "$kind (the params' own model)" rep/report.md || fail "$kind: report does not name the $kind plant"
    grep -q "plant $kind (the params' own model)" run.mm.csv || fail "$kind: evaluate's run does not name its plant"
  fi
  rm -rf rep run.mm.csv run.mm.csv.metrics.json "$mm"
done
rm -f mm.csv

# --- the answer in the output's own unit: a drive whose output is in mm has its errors ---
# (the answer section read only "max_error_deg": a run in mm had no max error, no ratio to
# none, and the paper's Laprotek column in degrees beside it)
for kind in "${KINDS[@]}"; do
  mo=mo.$(file_of "$kind")
  "$cablelash" identify log.csv --input-col motor --output-col output --model "$kind" --output-units mm -o "$mo" -q ||
    fail "identify $kind with the output in mm exited with $?"
  for inv in exact none; do
    "$cablelash" evaluate --params "$mo" --desired desired.csv --time-col t --value-col u_d --servo bandwidth=20 \
      --inverse "$inv" --settle 0 -o "run.$inv.csv" -q || fail "evaluate $kind --inverse $inv in mm exited with $?"
  done
  rm -rf rep && "$cablelash" report --params "$mo" --evaluation run.exact.csv --evaluation run.none.csv -o rep -q >/dev/null ||
    fail "report $kind with the output in mm exited with $?"
  want=$(python3 -c "import json; print(json.load(open('run.exact.csv.metrics.json'))['metrics']['max_error'])")
  grep -qE "^\| max error \| [0-9.e+-]+ mm \|" rep/report.md || fail "$kind: the answer's max error is not in mm"
  python3 - "$want" <<'EOF' || fail "$kind: the answer's max error is not the metrics' max_error"
import re, sys
m = re.search(r"^\| max error \| ([0-9.e+-]+) mm \|", open("rep/report.md").read(), re.M)
sys.exit(0 if m and abs(float(m.group(1)) - float(sys.argv[1])) <= 1e-5 * abs(float(sys.argv[1])) else 1)
EOF
  grep -qE "^\| against no compensation \(none\) \| [0-9.e+-]+× smaller" rep/report.md ||
    fail "$kind: the answer has no ratio to the none run in mm"
  grep -q "paper max error" rep/report.md && fail "$kind: the paper's column (deg, the backlash) beside a $kind run in mm"
  rm -rf rep run.exact.csv* run.none.csv* "$mo"
done

# --- the sweep says what it can choose for each model: where every grid point is the same
# run (a PI with a linear term: g > 0 or a play of threshold 0 with weight > 0, whose exact
# inverse has no jumps), it says so, advises no widening, and the report recommends the
# exact inverse, not the grid's first point; where ζ and ω smooth jumps, none of that.
with_value pi.json pi_nolin.json weights.0 0
for p in backlash.json pi.json pi_rate.json pi_nolin.json; do
  rm -f sw.csv sw.json
  "$cablelash" sweep --params "$p" --desired desired.csv --time-col t --value-col u_d --settle 0 --zeta 0.5:2:3 \
    --omega 1:50:3 --load none -o sw.csv --summary sw.json -q || { fail "sweep --params $p exited with $?"; continue; }
  python3 - "$p" <<'EOF' || fail "sweep --params $p: the summary does not say what the grid can choose"
import csv, json, sys
p = json.load(open(sys.argv[1]))
s = json.load(open("sw.json"))
linear = p.get("model") == "pi" and (p["linear_gain"] > 0 or (p["thresholds"][0] == 0 and p["weights"][0] > 0))
rows = [r for r in csv.DictReader(l for l in open("sw.csv") if not l.startswith("#")) if r["inverse"] == "smooth"]
cols = [c for c in rows[0] if c.startswith("max_error") or c.startswith("rms_error")]
same = len({tuple(r[c] for c in cols) for r in rows}) == 1
bad = []
if linear != same: bad.append("linear term %s, every grid point the same %s" % (linear, same))
if linear != ("grid_without_effect" in s): bad.append("grid_without_effect %s" % ("grid_without_effect" in s))
if linear and s["best_on_edge"] is not None: bad.append("advises widening: %s" % s["best_on_edge"])
for b in bad: print("  " + b, file=sys.stderr)
sys.exit(1 if bad else 0)
EOF
  if grep -q grid_without_effect sw.json; then
    rm -rf rep && "$cablelash" report --sweep sw.json -o rep -q >/dev/null || fail "report --sweep of $p exited with $?"
    grep -q '^| recommended inverse | \*\*exact\*\* |' rep/report.md || fail "report --sweep of $p recommends a grid point"
    grep -q "cannot choose ζ or ω" rep/report.md || fail "report --sweep of $p does not say the sweep cannot choose"
  fi
done
rm -rf rep sw.csv sw.json pi_nolin.json

# --- a later report into the same folder takes the earlier report's figures away ---
if "$cablelash" report --params backlash.json --log log.csv -o rep -q >/dev/null && ls rep/fig-loop.png >/dev/null 2>&1; then
  "$cablelash" report --params pi.json -o rep -q >/dev/null || fail "second report exited with $?"
  for f in rep/fig-*.png; do
    grep -qF "($(basename "$f"))" rep/report.md || fail "report left $(basename "$f") behind, unlinked"
  done
fi
rm -rf rep

echo "models: $runs runs, $failures failures"
[ "$failures" = 0 ]
