#!/usr/bin/env bash
# A sharded sweep gives the same table as the unsharded one, byte for byte.
#   sharded_sweep_test.sh MODE CABLELASH SOURCE_DIR WORK_DIR
# MODE slurm:    scripts/slurm-sweep --wait, 4 shards, on the real one-node Slurm
#                (tests/slurm/one_node_slurm.sh); then the same sweep by hand as a plain
#                array job (ids 5-11:2) that leaves the shard to the sweep's SLURM_ARRAY_*
#                default.
#      slurm-failing: a partition that does not exist: exit 69, nothing queued; a sweep
#                whose shards fail: --wait exits 1, the merge job is cancelled, no
#                sweep.csv appears.
#      parallel | xargs: scripts/parallel-sweep --runner MODE, 4 shards, 2 at a time.
# The reference is one `cablelash sweep` of the same flags, run here without Slurm. A few
# grid points on the backlash plant with a short trajectory: seconds.
set -uo pipefail
mode=${1:?usage: sharded_sweep_test.sh MODE CABLELASH SOURCE_DIR WORK_DIR}
cablelash=${2:?} source_dir=${3:?} work=${4:?}
limit=90   #!< [s] bound of the whole sharded run; CTest's TIMEOUT is above it
shards=4

rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
for v in $(compgen -e | grep '^SLURM_'); do unset "$v"; done

# A 3 x 3 grid and the baselines (none, exact, zhou): 12 runs, 3 per shard. The params
# file by a relative path: the jobs run in the folder they were submitted from.
ln -s "$source_dir/data/params/laprotek.json" params.json || exit 1
sweep_flags=(--params params.json --scenario laprotek
  --trajectory "sine:amp=10,freq=0.5" --duration 2 --settle 0.5 --rate 1000
  --zeta 0.5:1.5:3 --omega 20:80:3 --plant backlash)

fail=0
check() { "$@" || { echo "FAILED: $*"; fail=1; }; }
data_rows() { grep -cv '^#' "$1"; }   # the header row and one row per run

case "$mode" in
  slurm-failing)
    # A partition the cluster does not have: sbatch refuses, exit 69, nothing queued.
    # Then --zeta's N = 0, which makes every shard exit 2 at once.
    bad_flags=("${sweep_flags[@]}")
    for i in "${!bad_flags[@]}"; do [ "${bad_flags[$i]}" = 0.5:1.5:3 ] && bad_flags[i]=0.5:1.5:0; done
    {
      printf '%q ' "$source_dir/scripts/slurm-sweep" --shards $shards --partition no-such-partition \
        --out-dir refused --cablelash "$cablelash" -- "${sweep_flags[@]}"
      echo ' >refused.out 2>refused.err'
      echo 'echo $? >refused.rc'
      echo 'squeue -h -o %A >queue-after-refusal'
      printf 'exec '
      printf '%q ' "$source_dir/scripts/slurm-sweep" --shards $shards --wait --time 2 --out-dir out \
        --cablelash "$cablelash" -- "${bad_flags[@]}"
      echo
    } >inside.sh
    timeout -k 5 $limit "$source_dir/tests/slurm/one_node_slurm.sh" run bash inside.sh >stdout.txt 2>stderr.txt
    rc=$?
    cat refused.out refused.err stdout.txt stderr.txt
    [ $rc -eq 77 ] && exit 77
    check [ "$(cat refused.rc)" -eq 69 ]
    check grep -q "^slurm-sweep: sbatch refused the array job" refused.err
    check [ ! -s queue-after-refusal ]
    check [ $rc -eq 1 ]
    check grep -q "the sweep did not complete (merge job [0-9]* CANCELLED" stderr.txt
    check [ ! -e out/sweep.csv ]
    check [ ! -e out/logs/merge.log ]   # the merge job never ran: cancelled on the failed dependency
    check grep -q "zeta: N must be in \\[1, 100000\\], got 0" out/logs/shard-0.log   # its log says why
    exit $fail
    ;;
  slurm | xargs) ;;
  parallel)
    if ! parallel --version 2>/dev/null | grep -q 'GNU parallel'; then
      echo "SKIP: GNU parallel is not installed (Debian package parallel; scripts/setup --test)"
      exit 77
    fi ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac

"$cablelash" sweep "${sweep_flags[@]}" --threads 2 -q -o reference.csv --summary reference.json \
  || { echo "the unsharded reference sweep failed"; exit 1; }
runs=$(($(data_rows reference.csv) - 1))
check [ "$runs" -eq 12 ]

start=$SECONDS
if [ "$mode" = slurm ]; then
  # Inside the harness: slurm-sweep, then the same sweep as a plain array job (by hand).
  cat >inside.sh <<EOF
set -u
$(printf '%q ' "$source_dir/scripts/slurm-sweep" --shards $shards --wait --time 2 --out-dir out \
    --cablelash "$cablelash" -- "${sweep_flags[@]}") || exit 1
mkdir -p by-hand
# Task ids 5, 7, 9, 11: the sweep counts its shard from SLURM_ARRAY_TASK_MIN in steps of
# SLURM_ARRAY_TASK_STEP, so task 5 + 2 I sweeps shard I.
id=\$(timeout 20 sbatch --parsable --array=5-$((5 + 2 * (shards - 1))):2 --output=by-hand/%a.log --wrap \
  $(printf %q "$(printf '%q ' "$cablelash" sweep "${sweep_flags[@]}" --threads 1 -q) -o by-hand/shard-\$(((SLURM_ARRAY_TASK_ID - 5) / 2)).csv")) \
  || { echo "sbatch of the by-hand array job failed"; exit 1; }
$(printf %q "$source_dir/tests/slurm/wait_job.sh") "\${id%%;*}" 60 || { echo "the by-hand array job failed"; cat by-hand/*.log; exit 1; }
EOF
  timeout -k 5 $limit "$source_dir/tests/slurm/one_node_slurm.sh" run bash inside.sh >stdout.txt 2>stderr.txt
  rc=$?
  cat stdout.txt stderr.txt
  [ $rc -eq 77 ] && exit 77
  [ $rc -eq 0 ] || { echo "the sharded sweep on Slurm failed (exit $rc)"; cat out/logs/*.log 2>/dev/null; exit 1; }
  check grep -Eq '^array job [0-9]+: 4 shard' stdout.txt
  check grep -Eq "^merge job [0-9]+: after all shards succeed -> $work/out/sweep.csv and sweep.json$" stdout.txt
  check grep -q "^merged: $work/out/sweep.csv" stdout.txt
  for ((i = 0; i < shards; i++)); do
    # Each shard ran as its own array task (the job script's first line on stderr).
    check grep -q "slurm-sweep: shard $i of $shards (array task of $shards) on " "out/logs/shard-$i.log"
    # The sweep's SLURM_ARRAY_* default picks the same shard as the explicit --shard.
    check cmp "out/shards/shard-$i.csv" "by-hand/shard-$i.csv"
  done
else
  timeout -k 5 $limit "$source_dir/scripts/parallel-sweep" --runner "$mode" --shards $shards --jobs 2 \
    --out-dir out --cablelash "$cablelash" -- "${sweep_flags[@]}" >stdout.txt 2>stderr.txt
  rc=$?
  cat stdout.txt stderr.txt
  [ $rc -eq 0 ] || { echo "parallel-sweep failed (exit $rc)"; cat out/logs/*.log 2>/dev/null; exit 1; }
  check [ "$(cat stdout.txt)" = "$work/out/sweep.csv" ]
fi
echo "sharded run ($mode): $((SECONDS - start)) s"

# The shards partition the runs: each holds 3 (run % 4), together all 12.
for ((i = 0; i < shards; i++)); do
  check [ "$(($(data_rows "out/shards/shard-$i.csv") - 1))" -eq $((runs / shards)) ]
done
check cmp reference.csv out/sweep.csv
# The summary's findings are the unsharded sweep's (its execution block and file names differ).
command -v jq >/dev/null 2>&1 || { echo "jq is missing (scripts/setup --test)"; exit 1; }
findings='{best, baselines, counts, objective, settings, settings_hash}'
check cmp <(jq -S "$findings" reference.json) <(jq -S "$findings" out/sweep.json)
check [ "$(jq -r .best.inverse out/sweep.json)" = smooth ]

if [ "$mode" != slurm ]; then
  # The folder holds the sweep now: refused without --resume; with it, nothing is redone.
  again=("$source_dir/scripts/parallel-sweep" --runner "$mode" --shards "$shards" --jobs 2 --out-dir out
    --cablelash "$cablelash" -- "${sweep_flags[@]}")
  timeout $limit "${again[@]}" >/dev/null 2>refused.txt
  check [ $? -eq 2 ]
  check grep -q "already holds a sweep" refused.txt
  # A lost shard (as if it had failed) is redone alone on --resume.
  rm out/shards/shard-2.csv
  timeout $limit "${again[0]}" --resume "${again[@]:1}" >/dev/null 2>resumed.txt || { cat resumed.txt; fail=1; }
  for i in 0 1 3; do check grep -q "3 runs (0 now, 3 resumed)" "out/logs/shard-$i.log"; done
  check grep -q "3 runs (3 now, 0 resumed)" out/logs/shard-2.log
  check cmp reference.csv out/sweep.csv
fi
exit $fail
