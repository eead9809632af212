#!/usr/bin/env bash
# End-to-end messages of issue 17 that need stdin, the environment or files made first.
#   promises_messages.sh CABLELASH PARAMS SCRATCH
set -u
unset SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_COUNT SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_STEP
cablelash=$1
params=$2
scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
failures=0
fail() { echo "promises_messages: $*" >&2; failures=$((failures + 1)); }
expect() {  # expect WHAT WANT_RC REGEX: the last run's exit code and stderr
  [ "$rc" = "$2" ] || fail "$1: exit $rc, expected $2 ($(head -c 300 err.txt))"
  grep -Eq -- "$3" err.txt || fail "$1: stderr does not match /$3/: $(head -c 300 err.txt)"
}
loop=(--params "$params" --trajectory sine:amp=10,freq=0.1 --duration 4 --settle 1)
grid=(--zeta 0.5:1:2 --omega 10:20:2 --zhou-k none --threads 1)

# --desired - reads stdin, as documented.
"$cablelash" compensate --trajectory sine:amp=5,freq=0.5 --duration 3 --rate 200 --params "$params" -o desired.csv -q
"$cablelash" evaluate --params "$params" --desired - --value-col u_d --settle 1 -o r.csv -q <desired.csv 2>err.txt
rc=$?
[ "$rc" = 0 ] || fail "--desired -: exit $rc ($(cat err.txt))"
[ "$(grep -c '^[0-9]' r.csv)" = 601 ] || fail "--desired -: not the 601 samples of stdin"

# SLURM_ARRAY_TASK_ID without SLURM_ARRAY_TASK_COUNT: refused, not the whole sweep.
SLURM_ARRAY_TASK_ID=3 "$cablelash" sweep "${loop[@]}" "${grid[@]}" -o s.csv -q 2>err.txt; rc=$?
expect "Slurm id without count" 2 "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not"
[ -e s.csv ] && fail "Slurm id without count: wrote a table"

# A shard table with CRLF line ends merges like the original.
"$cablelash" sweep "${loop[@]}" "${grid[@]}" --shard 0/2 -o s0.csv -q
"$cablelash" sweep "${loop[@]}" "${grid[@]}" --shard 1/2 -o s1.csv -q
sed 's/$/\r/' s0.csv >s0-crlf.csv
"$cablelash" merge s0.csv s1.csv -o m.csv -q 2>err.txt || fail "merge: exit $? ($(cat err.txt))"
"$cablelash" merge s0-crlf.csv s1.csv -o m-crlf.csv -q 2>err.txt || fail "merge of a CRLF shard: exit $? ($(cat err.txt))"
cmp -s <(grep -v "^# provenance" m.csv) <(grep -v "^# provenance" m-crlf.csv) || fail "a CRLF shard merges to another table"

# A journal that cannot be resumed says to delete it; a params file named like the
# journal is never taken for one.
printf '# cablelash sweep table (docs/sweep.md)\n# settings: {"tool"' >j.csv.partial
"$cablelash" sweep "${loop[@]}" "${grid[@]}" --resume -o j.csv -q 2>err.txt; rc=$?
expect "torn-header journal" 65 "delete j.csv.partial to start the sweep over"
cp "$params" z.csv.partial && cp z.csv.partial z.orig
"$cablelash" sweep --params z.csv.partial --trajectory sine:amp=10,freq=0.1 --duration 4 \
  --settle 1 "${grid[@]}" -o z.csv -q 2>err.txt; rc=$?
expect "params named as the journal" 2 "the journal \(-o \+ \.partial\) z.csv.partial is the input --params z.csv.partial"
cmp -s z.csv.partial z.orig || fail "the params file named z.csv.partial changed"
cp "$params" p.json
"$cablelash" sweep --params p.json --trajectory sine:amp=10,freq=0.1 --duration 4 \
  --settle 1 "${grid[@]}" -o z.csv -q 2>err.txt; rc=$?
expect "a foreign file at the journal's path" 73 "z.csv.partial: exists and is not a journal of this command"
cmp -s z.csv.partial z.orig || fail "a foreign z.csv.partial changed"

# report --params: the recorded log is found beside the params file, and refused (66)
# when its samples are not the ones identified.
mkdir -p run sub
"$cablelash" simulate --duration 12 --rate 100 -o run/log.csv -q
"$cablelash" identify run/log.csv --input-col motor --output-col output -o run/params.json -q
grep -q '"file": "log.csv"' run/params.json || fail "identify did not record the log relative to params.json"
grep -q '"samples_hash": "[0-9a-f]\{16\}"' run/params.json || fail "identify recorded no samples_hash"
(cd sub && "$cablelash" report --params ../run/params.json --no-figures -o rep -q 2>../err.txt) ||
  fail "report from another folder: exit $? ($(cat err.txt))"
grep -q "log.csv" sub/rep/report.md || fail "report did not find the log beside params.json"
"$cablelash" simulate --duration 12 --rate 100 --set plant.mu=0.3 -o run/log.csv -q
"$cablelash" report --params run/params.json --no-figures -o rep2 -q 2>err.txt; rc=$?
expect "another log at the recorded path" 66 "is not the log these parameters were identified from"
[ -e rep2 ] && fail "a refused report made its folder"

# Zero-width params (valid per the README): the backlash plant's cable load is refused
# naming the flags that change it; without the load, and on the cable plant, they run.
printf '{"schema_version": 1, "model": "backlash", "m": 1.0, "c_r": 0, "c_l": 0, "units": {"input": "deg", "output": "deg", "m": "deg/deg", "c_r": "deg", "c_l": "deg"}}\n' >zero.json
short=(--params zero.json --trajectory sine:amp=10,freq=0.1 --duration 4 --settle 1)
"$cablelash" evaluate "${short[@]}" -o zr.csv -q 2>err.txt; rc=$?
expect "zero-width params, cable load" 2 "^cablelash: error: --params zero.json: a backlash of zero width \(c_r = c_l = 0 deg\) .*\(--load cable\): give --load none or --coulomb-torque 0"
[ -e zr.csv ] && fail "zero-width params: a refused evaluate wrote zr.csv"
"$cablelash" sweep "${short[@]}" "${grid[@]}" -o zs.csv -q 2>err.txt; rc=$?
expect "zero-width params, sweep" 2 "^cablelash: error: --params zero.json: a backlash of zero width"
[ -e zs.csv ] && fail "zero-width params: a refused sweep wrote zs.csv"
"$cablelash" evaluate "${short[@]}" --load none -o zr.csv -q 2>err.txt || fail "zero-width params, --load none: exit $? ($(cat err.txt))"
# (Zero width is not laprotek's 3.83 deg cable: --plant cable refuses it, exit 65, unless
# --allow-mismatch, issue 15; with it the cable plant runs them.)
"$cablelash" evaluate --params zero.json --trajectory sine:amp=10,freq=0.1 --duration 2 --settle 1 --plant cable -o zc.csv -q 2>err.txt; rc=$?
expect "zero-width params, --plant cable" 65 "the params' m 1 deg/deg, c_r - c_l 0 deg: m off by 0 % \(limit 10 %\), the width by 100 %"
"$cablelash" evaluate --params zero.json --trajectory sine:amp=10,freq=0.1 --duration 2 --settle 1 --plant cable --allow-mismatch -o zc.csv -q 2>err.txt ||
  fail "zero-width params, --plant cable --allow-mismatch: exit $? ($(cat err.txt))"

# A file name with a newline is printed escaped, on one line.
"$cablelash" evaluate --params $'no\nsuch.json' --trajectory sine:amp=10,freq=0.1 --duration 4 --settle 1 -o r.csv 2>err.txt; rc=$?
expect "a newline in a missing file's name" 66 '^cablelash: error: no\\nsuch.json: cannot open'
[ "$(wc -l <err.txt)" = 1 ] || fail "a newline in a file name: $(wc -l <err.txt) lines of stderr"
printf 't,v,y\n0,1,x\n' >$'bad\nname.csv'
"$cablelash" identify $'bad\nname.csv' --input-col v --output-col y -o p.json 2>err.txt; rc=$?
expect "a newline in a bad log's name" 65 "^cablelash: error: bad\\\\nname.csv:2:3: 'x' is not a number"
[ "$(wc -l <err.txt)" = 1 ] || fail "a newline in a log's name: $(wc -l <err.txt) lines of stderr"
"$cablelash" compensate --params "$params" --trajectory sine:amp=1,freq=1 --duration 2 -o $'out\nput.csv' 2>err.txt ||
  fail "compensate to a name with a newline: exit $?"
grep -q '^cablelash compensate: .* -> out\\nput.csv$' err.txt || fail "compensate's line shows the name raw: $(cat err.txt)"
[ "$(wc -l <err.txt)" = 1 ] || fail "compensate to a name with a newline: $(wc -l <err.txt) lines of stderr"

# Grid errors name the flag, not the field.
"$cablelash" sweep "${loop[@]}" --zeta 1:0.5:2 --omega 10:20:2 -o g.csv -q 2>err.txt; rc=$?
expect "zeta grid HI < LO" 2 "^cablelash: error: --zeta: HI must be >= LO, got 0.5 < 1"
"$cablelash" sweep "${loop[@]}" --zeta 0.5:1:2 --omega 0:20:2 -o g.csv -q 2>err.txt; rc=$?
expect "omega grid LO 0" 2 "^cablelash: error: --omega: LO must be a finite number > 0, got 0"
"$cablelash" sweep "${loop[@]}" --zeta 0.5:1:2 --omega 10:20:1 -o g.csv -q 2>err.txt; rc=$?
expect "omega grid N 1" 2 "^cablelash: error: --omega: N = 1 needs LO = HI"
"$cablelash" sweep "${loop[@]}" --zeta 0.5:1:0 --omega 10:20:2 -o g.csv -q 2>err.txt; rc=$?
expect "zeta grid N 0" 2 "^cablelash: error: --zeta: N must be"
[ -e g.csv ] && fail "a refused grid wrote g.csv"

[ "$failures" = 0 ] || { echo "promises_messages: $failures failures" >&2; exit 1; }
echo "promises_messages: all cases"
