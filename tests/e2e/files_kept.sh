#!/usr/bin/env bash
# End-to-end: no output path, link, FIFO or signal loses a file (docs/reliability.md).
#   files_kept.sh CABLELASH SCRATCH
# Everything happens inside SCRATCH; the only device used is /dev/null.
set -u
cablelash=$1
scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
failures=0
fail() { echo "files_kept: $*" >&2; failures=$((failures + 1)); }
no_temporaries() {
  if ls -a | grep -Eq '\.cablelash\.(tmp|old)-'; then fail "$1: temporaries left: $(ls -a | tr '\n' ' ')"; fi
}
params=(--m 1 --c-r 1 --c-l -1)
"$cablelash" compensate --trajectory sine:amp=5,freq=1 --duration 1 --rate 200 "${params[@]}" -o desired.csv -q ||
  fail "making desired.csv exited with $?"
cp desired.csv desired.orig

# --- an output onto an input, or two outputs onto one file: exit 2 naming both flags ---
expect_refused() {  # expect_refused WHAT REGEX ARGS...
  local what=$1 re=$2; shift 2
  "$cablelash" "$@" >out.txt 2>err.txt
  local rc=$?
  [ "$rc" = 2 ] || fail "$what: exit $rc, expected 2 ($(head -c 300 err.txt))"
  grep -Eq -- "$re" err.txt || fail "$what: stderr does not match /$re/: $(head -c 300 err.txt)"
  cmp -s desired.csv desired.orig || fail "$what: desired.csv changed"
}
ln -s desired.csv link.csv
ln desired.csv hard.csv
mkdir -p sub
expect_refused "compensate -o onto --desired" "-o desired.csv is the input --desired desired.csv" \
  compensate --desired desired.csv "${params[@]}" -o desired.csv
expect_refused "through a symbolic link" "-o link.csv is the input --desired desired.csv" \
  compensate --desired desired.csv "${params[@]}" -o link.csv
expect_refused "through a hard link" "-o hard.csv is the input --desired desired.csv" \
  compensate --desired desired.csv "${params[@]}" -o hard.csv
expect_refused "through ./ and .." "-o sub/../desired.csv is the input" \
  compensate --desired ./desired.csv "${params[@]}" -o sub/../desired.csv
printf '{"m": 1, "c_r": 1, "c_l": -1}\n' >p.json
cp p.json p.orig
expect_refused "compensate -o onto --params" "-o p.json is the input --params p.json" \
  compensate --desired desired.csv --params p.json -o p.json
cmp -s p.json p.orig || fail "p.json changed"
expect_refused "simulate -o onto --command" "-o desired.csv is the input --command desired.csv" \
  simulate --command desired.csv --command-col v --duration 0.05 -o desired.csv
expect_refused "simulate --meta onto --command" "--meta desired.csv is the input --command" \
  simulate --command desired.csv --command-col v --duration 0.05 -o log.csv --meta desired.csv
expect_refused "simulate -o and --meta" "-o a.csv and --meta a.csv are the same file" \
  simulate --duration 0.05 -o a.csv --meta a.csv
expect_refused "identify -o onto the input" "-o desired.csv is the input desired.csv" \
  identify desired.csv --input-col v --output-col u_d -o desired.csv
expect_refused "identify --trace onto the input" "--trace link.csv is the input" \
  identify desired.csv --input-col v --output-col u_d --method rls --trace link.csv -o p2.json
expect_refused "identify --trace and -o" "--trace x.json and -o x.json are the same file" \
  identify desired.csv --input-col v --output-col u_d --method rls --trace x.json -o x.json
[ -e a.csv ] || [ -e log.csv ] || [ -e x.json ] || [ -e p2.json ] && fail "a refused run wrote a file"

# --- a failed second output keeps the first file as it was ---
"$cablelash" simulate --duration 0.05 -o keep.csv -q || fail "simulate keep.csv exited with $?"
cp keep.csv keep.orig
"$cablelash" simulate --duration 0.1 -o keep.csv --meta nodir/m.json -q 2>err.txt
rc=$?
[ "$rc" = 73 ] || fail "unwritable --meta: exit $rc, expected 73"
grep -q "nodir/m.json" err.txt || fail "unwritable --meta: the message does not name it: $(cat err.txt)"
cmp -s keep.csv keep.orig || fail "unwritable --meta: keep.csv changed"

# --- targets that are not regular files ---
"$cablelash" compensate --desired desired.csv "${params[@]}" -o /dev/null -q || fail "-o /dev/null exited with $?"
[ -c /dev/null ] || fail "/dev/null is no longer a character device"
"$cablelash" simulate --duration 0.05 -o /dev/null --meta /dev/null -q || fail "simulate to /dev/null twice: $?"
[ -c /dev/null ] || fail "/dev/null is no longer a character device"
rows=$("$cablelash" compensate --desired desired.csv "${params[@]}" -o /dev/stdout -q | grep -c '^[0-9]')
[ "$rows" = 201 ] || fail "-o /dev/stdout: $rows data rows, expected 201"
"$cablelash" compensate --desired desired.csv "${params[@]}" -o /dev/stdout -q >redirected.csv
[ "$(grep -c '^[0-9]' redirected.csv)" = 201 ] || fail "-o /dev/stdout into a file: wrong row count"
mkfifo out.fifo
(cat out.fifo >from_fifo.csv) &
reader=$!
"$cablelash" compensate --desired desired.csv "${params[@]}" -o out.fifo -q || fail "-o FIFO exited with $?"
wait $reader
[ -p out.fifo ] || fail "-o FIFO replaced the FIFO"
[ "$(grep -c '^[0-9]' from_fifo.csv)" = 201 ] || fail "-o FIFO: the reader got $(wc -l <from_fifo.csv) lines"
# A symbolic link keeps pointing where it did; its target gets the new contents.
mkdir -p real
ln -s real/target.csv out_link.csv
"$cablelash" compensate --desired desired.csv "${params[@]}" -o out_link.csv -q || fail "-o link exited with $?"
[ -L out_link.csv ] || fail "-o link replaced the link"
[ "$(grep -c '^[0-9]' real/target.csv)" = 201 ] || fail "-o link: the target was not written"
chmod 600 real/target.csv
"$cablelash" compensate --desired desired.csv "${params[@]}" -o out_link.csv -q || fail "-o link again: $?"
[ "$(stat -c %a real/target.csv)" = 600 ] || fail "replacing a file changed its permissions"
no_temporaries "non-regular targets"

# --- signals: temporaries removed, replaced files put back, 130 / 143 ---
cp keep.csv keep.orig
mkfifo meta.fifo
# The metadata FIFO blocks the write phase after keep.csv was renamed into place.
"$cablelash" simulate --duration 0.1 -o keep.csv --meta meta.fifo -q 2>err.txt &
pid=$!
for _ in $(seq 1 100); do
  ls -a | grep -q '\.keep\.csv\.cablelash\.old-' && break
  sleep 0.1
done
sleep 0.2
kill -TERM $pid
wait $pid
rc=$?
[ "$rc" = 143 ] || fail "SIGTERM in the write phase: exit $rc, expected 143"
cmp -s keep.csv keep.orig || fail "SIGTERM in the write phase: keep.csv not put back"
no_temporaries "SIGTERM in the write phase"
rm -f new.csv
"$cablelash" simulate --duration 0.1 -o new.csv --meta meta.fifo -q 2>err.txt &
pid=$!
for _ in $(seq 1 100); do [ -e new.csv ] && break; sleep 0.1; done
sleep 0.2
kill -INT $pid
wait $pid
rc=$?
[ "$rc" = 130 ] || fail "SIGINT in the write phase: exit $rc, expected 130"
[ -e new.csv ] && fail "SIGINT in the write phase: new.csv was left"
no_temporaries "SIGINT in the write phase"
# During the work itself (a long simulation): nothing written, 130.
"$cablelash" simulate --duration 200 --rate 100 -o long.csv -q 2>err.txt &
pid=$!
sleep 0.5
kill -INT $pid
wait $pid
rc=$?
[ "$rc" = 130 ] || fail "SIGINT while simulating: exit $rc, expected 130"
[ -e long.csv ] && fail "SIGINT while simulating: long.csv exists"

# --- temporaries of a killed run are removed by the next one; a live writer's are kept ---
sh -c 'exit 0' &
dead=$!
wait $dead
: >".keep.csv.cablelash.tmp-$dead-1f2e"
: >".keep.csv.cablelash.old-$dead-3a4b"
: >".keep.csv.cablelash.tmp-$$-5c6d"   # this script is alive
: >".other.csv.cablelash.tmp-$dead-7e8f"
"$cablelash" simulate --duration 0.05 -o keep.csv -q || fail "simulate over stale temporaries: $?"
[ -e ".keep.csv.cablelash.tmp-$dead-1f2e" ] && fail "a dead run's temporary was not removed"
[ -e ".keep.csv.cablelash.old-$dead-3a4b" ] && fail "a dead run's backup was not removed"
[ -e ".keep.csv.cablelash.tmp-$$-5c6d" ] || fail "a live process's temporary was removed"
[ -e ".other.csv.cablelash.tmp-$dead-7e8f" ] || fail "another output's temporary was removed"
rm -f .*.cablelash.tmp-* .*.cablelash.old-*

[ "$failures" = 0 ] || exit 1
echo "files_kept: all cases passed"
