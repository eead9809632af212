#!/usr/bin/env bash
# End-to-end: a sweep killed with SIGKILL resumes with no row lost or duplicated.
#   sweep_kill_resume.sh CABLELASH PARAMS SCRATCH
# Runs a sweep of 1685 backlash-plant runs (10 s each) on one thread, kills it (-9) once its journal
# holds 100 rows, tears the journal's last line as a crash mid-write would, resumes on two
# threads, and compares the table with an uninterrupted run byte for byte; then resumes a
# journal whose rows are out of run order (as versions before streamed rows wrote them).
set -u
cablelash=$1
params=$2
scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
fail() { echo "sweep_kill_resume: $*" >&2; for f in *.err; do [ -f "$f" ] && { echo "--- $f:" >&2; head -c 2000 "$f" >&2; }; done; exit 1; }
args=(sweep --params "$params" --trajectory "sine:amp=10,freq=0.1" --duration 10 --settle 3
      --zeta 0.3:3:41 --omega 5:500:41 --spacing log --zhou-k 1,3)
"$cablelash" "${args[@]}" --threads 1 -o killed.csv 2>killed.err &
pid=$!
rows() { [ -f killed.csv.partial ] && grep -c '^[0-9]' killed.csv.partial || echo 0; }
for _ in $(seq 1 600); do
  [ "$(rows)" -ge 100 ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.05
done
kill -9 "$pid" 2>/dev/null || fail "the sweep finished before it could be killed ($(rows) rows)"
wait "$pid" 2>/dev/null
before=$(rows)
[ "$before" -ge 100 ] || fail "only $before rows in the journal when killed"
[ -e killed.csv ] && fail "a killed sweep left a table (it must only appear when complete)"
# Rows go to the journal in run order: it holds runs 0 .. before-1, each once.
[ "$(grep '^[0-9]' killed.csv.partial | cut -d, -f1 | tr '\n' ' ')" = "$(seq 0 $((before - 1)) | tr '\n' ' ')" ] ||
  fail "the journal's rows are not the first $before runs in run order"
# A torn last line, as a crash in the middle of a write leaves it.
printf '1699,smooth,,2.9' >>killed.csv.partial
"$cablelash" "${args[@]}" --threads 2 --resume -o killed.csv 2>resume.err || fail "resume exited with $?"
grep -q "($((1685 - before)) now, $before resumed)" resume.err || fail "resume did not take $before rows: $(cat resume.err)"
[ -e killed.csv.partial ] && fail "the journal is left after the resumed sweep finished"
"$cablelash" "${args[@]}" --threads 2 -q -o whole.csv 2>whole.err || fail "the uninterrupted sweep exited with $?"
cmp -s killed.csv whole.csv || fail "the resumed table differs from an uninterrupted one: $(diff killed.csv whole.csv | head -5)"
rows_total=$(grep -c '^[0-9]' whole.csv)
[ "$rows_total" -eq 1685 ] || fail "$rows_total rows, expected 4 baselines + 41 x 41"
[ "$(cut -d, -f1 whole.csv | grep '^[0-9]' | sort -n | uniq | wc -l)" -eq 1685 ] || fail "duplicate runs"
# A journal of a version that wrote rows in completion order (every third row of the
# table, last first) resumes to the same table: its rows are written again in their place.
{ grep -v '^[0-9]' whole.csv; grep '^[0-9]' whole.csv | awk 'NR % 3 == 1' | tac; } >legacy.csv.partial
legacy_rows=$(grep -c '^[0-9]' legacy.csv.partial)
"$cablelash" "${args[@]}" --threads 2 --resume -o legacy.csv 2>legacy.err || fail "resume of an unordered journal exited with $?"
grep -q "($((1685 - legacy_rows)) now, $legacy_rows resumed)" legacy.err || fail "legacy resume: $(cat legacy.err)"
cmp -s legacy.csv whole.csv || fail "the table resumed from an unordered journal differs: $(diff legacy.csv whole.csv | head -5)"
exit 0
