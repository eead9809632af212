#!/usr/bin/env bash
# End-to-end: merge reads more shards side by side than the soft open-file limit allows
# (it raises the limit within the hard one), and refuses, before any work and with exit 2,
# where even the hard limit is too low.
#   merge_many_shards.sh CABLELASH PARAMS SCRATCH
# The 150 shards are cut from one whole table with awk (150 sweeps would take minutes
# under the sanitizers): each keeps the head, gains the "# shard: I/150" line sweep writes,
# and holds the rows with run % 150 == I.
set -u
cablelash=$1
params=$2
scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
fail() { echo "merge_many_shards: $*" >&2; exit 1; }
shards=150
hard=$(ulimit -Hn)
if [ "$hard" != unlimited ] && [ "$hard" -lt $((shards + 64)) ]; then
  echo "merge_many_shards: SKIP: the hard open-file limit ($hard) is below $((shards + 64))"
  exit 77
fi
"$cablelash" sweep --params "$params" --trajectory 'sine:amp=10,freq=0.1' --duration 0.3 --settle 0.1 \
  --zeta 0.5:2:10 --omega 10:200:20 --zhou-k none --threads 2 -o whole.csv -q 2>whole.err ||
  fail "the whole sweep exited with $?: $(cat whole.err)"
grep -q '^# runs: 202$' whole.csv || fail "whole.csv does not hold 202 runs"
awk -v n=$shards '
  /^# units:/ { for (i = 0; i < n; i++) { print head > ("s-" i ".csv"); print "# shard: " i "/" n > ("s-" i ".csv") } }
  /^#/ && !/^# units:/ { head = head (head == "" ? "" : "\n") $0; next }
  /^run,/ || /^# units:/ { for (i = 0; i < n; i++) print > ("s-" i ".csv"); next }
  { print > ("s-" ($1 % n) ".csv") }' FS=, whole.csv
[ "$(ls s-*.csv | wc -l)" -eq $shards ] || fail "awk did not cut $shards shards"
# A soft limit of 48 open files: three times fewer than the shards.
(ulimit -Sn 48 && exec "$cablelash" merge s-*.csv -o merged.csv --summary merged.json -q) 2>merge.err ||
  fail "merge under a soft limit of 48 exited with $?: $(cat merge.err)"
cmp -s merged.csv whole.csv || fail "the merged table differs from the whole sweep: $(diff merged.csv whole.csv | head -5)"
grep -q '"best"' merged.json || fail "merged.json has no best point"
# A hard limit of 48: refused with exit 2 and the limit named; no table.
(ulimit -n 48 && exec "$cablelash" merge s-*.csv -o refused.csv) 2>refused.err
rc=$?
[ $rc -eq 2 ] || fail "merge under a hard limit of 48 exited with $rc, not 2: $(cat refused.err)"
grep -q "merge: $shards shards read side by side need $((shards + 32)) files open at once, and this process may open 48 (the hard limit, \`ulimit -Hn\`)" refused.err ||
  fail "the refusal does not say why: $(cat refused.err)"
[ -e refused.csv ] && fail "a refused merge wrote a table"
echo "merged $shards shards under a soft limit of 48 open files; refused under a hard limit of 48"
exit 0
