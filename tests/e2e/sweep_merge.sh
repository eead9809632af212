#!/usr/bin/env bash
# End-to-end: sharded sweeps merged give the unsharded table byte for byte.
#   sweep_merge.sh CABLELASH PARAMS SCRATCH
# The shards come from Slurm's array variables (an array 1-3, SLURM_ARRAY_TASK_MIN = 1),
# the whole sweep runs with them unset. Then: a missing shard and a shard of another
# sweep are refused (exit 65) and leave no table.
set -u
cablelash=$1
params=$2
scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
fail() { echo "sweep_merge: $*" >&2; for f in *.err; do [ -f "$f" ] && { echo "--- $f:" >&2; head -c 2000 "$f" >&2; }; done; exit 1; }
args=(sweep --params "$params" --trajectory "sine:amp=10,freq=0.1" --duration 12 --settle 4
      --zeta 0.5:2:4 --omega 10:160:5 --spacing log --zhou-k 1,3 -q)
env -u SLURM_ARRAY_TASK_ID -u SLURM_ARRAY_TASK_COUNT "$cablelash" "${args[@]}" --threads 2 -o whole.csv 2>whole.err ||
  fail "the whole sweep exited with $?"
for id in 1 2 3; do
  SLURM_ARRAY_TASK_ID=$id SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_MIN=1 \
    "$cablelash" "${args[@]}" --threads 1 -o "shard-$id.csv" 2>"shard-$id.err" || fail "shard $id exited with $?"
  grep -q "^# shard: $((id - 1))/3$" "shard-$id.csv" || fail "shard-$id.csv is not shard $((id - 1))/3"
done
"$cablelash" merge shard-3.csv shard-1.csv shard-2.csv -o merged.csv --summary merged.json 2>merge.err ||
  fail "merge exited with $?"
cmp -s merged.csv whole.csv || fail "the merged table differs from the whole sweep: $(diff merged.csv whole.csv | head -5)"
grep -q '"best"' merged.json || fail "merged.json has no best point"
"$cablelash" merge shard-1.csv shard-3.csv -o gap.csv 2>gap.err
[ $? -eq 65 ] || fail "a missing shard was not refused with exit 65"
grep -q "shards not given: 1/3" gap.err || fail "the refusal does not name the missing shard: $(cat gap.err)"
[ -e gap.csv ] && fail "a refused merge wrote a table"
"$cablelash" "${args[@]}" --no-exact --shard 1/3 -o other.csv 2>other.err || fail "the other sweep exited with $?"
"$cablelash" merge shard-1.csv other.csv shard-3.csv -o mixed.csv 2>mixed.err
[ $? -eq 65 ] || fail "a shard of another sweep was not refused with exit 65"
grep -q "a shard of a different sweep" mixed.err || fail "the refusal does not say why: $(cat mixed.err)"
exit 0
