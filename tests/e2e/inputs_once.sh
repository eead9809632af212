#!/usr/bin/env bash
# End-to-end: inputs as users give them (docs/reliability.md): "-", /dev/stdin, a FIFO
# and <(...) are read once, for CSV and JSON inputs of every command; silent choices
# (a duplicate column name, --sample-rate over a time column, RLS options with batch)
# are an error or a warning.
#   inputs_once.sh CABLELASH SCRATCH
set -u
cablelash=$1
scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
failures=0
fail() { echo "inputs_once: $*" >&2; failures=$((failures + 1)); }
"$cablelash" simulate --duration 12 --rate 200 -o log.csv -q || { echo "cannot make log.csv" >&2; exit 1; }
"$cablelash" identify log.csv --input-col motor --output-col output -o want.json -q || fail "identify a file: $?"
m_of() { grep -m1 '"m"' "$1"; }
cat log.csv | "$cablelash" identify - --input-col motor --output-col output -o a.json -q || fail "identify -: $?"
"$cablelash" identify /dev/stdin --input-col motor --output-col output -o b.json -q <log.csv || fail "/dev/stdin: $?"
"$cablelash" identify <(cat log.csv) --input-col motor --output-col output -o c.json -q || fail "<(...): $?"
mkfifo in.fifo
(cat log.csv >in.fifo) &
timeout 60 "$cablelash" identify in.fifo --input-col motor --output-col output -o d.json -q || fail "FIFO: $?"
wait
for f in a b c d; do [ "$(m_of $f.json)" = "$(m_of want.json)" ] || fail "$f.json: $(m_of $f.json) vs $(m_of want.json)"; done
"$cablelash" identify-actuator log.csv -o act_want.json -q || fail "identify-actuator a file: $?"
cat log.csv | "$cablelash" identify-actuator - -o act_a.json -q || fail "identify-actuator -: $?"
[ "$(grep -m1 '"omega_n"' act_a.json)" = "$(grep -m1 '"omega_n"' act_want.json)" ] || fail "identify-actuator -: another fit"
printf '{"m": 1, "c_r": 1, "c_l": -1}\n' >p.json
"$cablelash" compensate --trajectory sine:amp=1,freq=1 --duration 1 --params p.json -o want.csv -q || fail "compensate: $?"
cat p.json | "$cablelash" compensate --trajectory sine:amp=1,freq=1 --duration 1 --params - -o e.csv -q || fail "--params -"
"$cablelash" compensate --trajectory sine:amp=1,freq=1 --duration 1 --params /dev/stdin -o f.csv -q <p.json || fail "--params /dev/stdin"
# The same command; only the recorded command line (its provenance) names another input.
same_command() { cmp -s <(grep -v '^# provenance: ' "$1") <(grep -v '^# provenance: ' "$2"); }
same_command want.csv e.csv && same_command want.csv f.csv || fail "--params from stdin gave another command"
cat want.csv | "$cablelash" compensate --desired - --m 1 --c-r 1 --c-l -1 -o g.csv -q || fail "--desired -: $?"
"$cablelash" simulate --command <(cat want.csv) --command-col v --duration 0.1 -o s.csv -q || fail "--command <(...): $?"
"$cablelash" simulate --scenario /dev/stdin --duration 0.05 -o s2.csv -q <"$CABLELASH_SOURCE_DIR/data/scenarios/polymer.json" ||
  fail "--scenario /dev/stdin: $?"
# Silent choices.
printf 't,v,v\n0,1,2\n1,2,3\n' >dup.csv
"$cablelash" compensate --desired dup.csv --value-col v --m 1 --c-r 1 --c-l -1 -o h.csv 2>err.txt
[ $? = 65 ] && grep -q 'column "v" appears twice (columns 2 and 3)' err.txt || fail "duplicate column: $(cat err.txt)"
"$cablelash" compensate --desired dup.csv --value-col 3 --m 1 --c-r 1 --c-l -1 -o h.csv -q || fail "by position: $?"
"$cablelash" identify log.csv --input-col motor --output-col output --sample-rate 200 -o i.json 2>err.txt ||
  fail "--sample-rate: $?"
grep -q 'warning: the sample rate given (200 Hz) replaces the times in column "t"' err.txt || fail "no warning: $(cat err.txt)"
"$cablelash" identify log.csv --input-col motor --output-col output --sample-rate 200 --time-col t -o j.json 2>err.txt
[ $? = 2 ] && grep -q -- '--sample-rate: and --time-col exclude each other' err.txt || fail "both: $(cat err.txt)"
"$cablelash" identify log.csv --input-col motor --output-col output --forgetting 0.99 -o k.json 2>err.txt
[ $? = 2 ] && grep -q -- '--forgetting: is used by --method rls only, not batch' err.txt || fail "forgetting: $(cat err.txt)"
"$cablelash" identify log.csv --input-col motor --output-col output --method rls --window 3 -o k.json 2>err.txt
[ $? = 2 ] && grep -q -- '--window: is used by --method windowed only, not rls' err.txt || fail "window: $(cat err.txt)"
[ -e j.json ] || [ -e k.json ] && fail "a refused run wrote a file"
# A log the backlash fits worse than a straight line (the output jumps by 6 every 2.5 s,
# the input does not): said so, and nothing with -q.
awk 'BEGIN { print "t,v,u"; for (i = 0; i < 4000; ++i) { t = i * 0.005; v = 10 * sin(6.283185307179586 * 0.2 * t)
             printf "%.6f,%.17g,%.17g\n", t, v, v + (int(i / 500) % 2 ? 6 : 0) } }' >drift.csv
"$cablelash" identify drift.csv --input-col v --output-col u -o l.json 2>err.txt || fail "drift.csv: $?"
grep -Eq 'warning: the identified backlash reproduces drift.csv worse than a straight line \(rms simulation [0-9.]+ vs [0-9.]+' err.txt ||
  fail "no rms warning: $(cat err.txt)"
"$cablelash" identify drift.csv --input-col v --output-col u -o l.json -q 2>err.txt || fail "drift.csv -q: $?"
[ -s err.txt ] && fail "-q printed: $(cat err.txt)"
[ "$failures" = 0 ] || exit 1
echo "inputs_once: all cases passed"
