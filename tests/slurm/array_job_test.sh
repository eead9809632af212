#!/usr/bin/env bash
# The one-node Slurm harness itself, with a trivial job: a four-task array (0-3) and a job
# that depends on it (afterok), the two mechanisms scripts/slurm-sweep relies on. Checks
# every task ran once under Slurm with the array variables the sweep's --shard defaults read,
# that the dependent job started only after all tasks ended, and that the harness left no
# daemon and no folder behind.
#   array_job_test.sh WORK_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=${1:?usage: array_job_test.sh WORK_DIR}
rm -rf "$work" && mkdir -p "$work" || exit 1
cd "$work" || exit 1

# Runs inside the harness: SLURM_CONF points at the one-node cluster.
cat >inside.sh <<'EOF'
set -u
echo "$ONE_NODE_SLURM_DIR" >harness_dir
cp "$ONE_NODE_SLURM_DIR/pids" harness_pids
cat >task.sh <<'JOB'
#!/bin/bash
echo "$SLURM_ARRAY_TASK_ID $SLURM_ARRAY_TASK_COUNT $SLURM_ARRAY_TASK_MIN $SLURM_ARRAY_TASK_MAX $SLURM_ARRAY_JOB_ID" >"task-$SLURM_ARRAY_TASK_ID.txt"
date +%s.%N >"task-$SLURM_ARRAY_TASK_ID.end"
JOB
cat >after.sh <<'JOB'
#!/bin/bash
date +%s.%N >after.start
cat task-*.txt | sort >after.txt
JOB
array=$(timeout 20 sbatch --parsable --array=0-3 --output=task-%a.log task.sh) || { echo "sbatch of the array failed"; exit 1; }
array=${array%%;*}
echo "$array" >array_id
after=$(timeout 20 sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output=after.log after.sh) || { echo "sbatch of the dependent job failed"; exit 1; }
"$WAIT_JOB" "${after%%;*}" 40 || { echo "the dependent job failed"; cat after.log; exit 1; }
EOF

WAIT_JOB=$here/wait_job.sh "$here/one_node_slurm.sh" run bash inside.sh
rc=$?
[ $rc -eq 77 ] && exit 77
[ $rc -eq 0 ] || { echo "inside the harness: exit $rc"; exit 1; }

fail=0
array=$(cat array_id)
for i in 0 1 2 3; do
  want="$i 4 0 3 $array"
  got=$(cat "task-$i.txt" 2>/dev/null)
  [ "$got" = "$want" ] || { echo "task $i wrote '$got', expected '$want' (ID COUNT MIN MAX JOB)"; fail=1; }
  # The dependent job starts after each task's end.
  if ! awk -v end="$(cat "task-$i.end")" -v start="$(cat after.start)" 'BEGIN { exit !(start >= end) }'; then
    echo "the afterok job started before task $i ended"; fail=1
  fi
done
[ "$(wc -l <after.txt)" -eq 4 ] || { echo "the dependent job saw $(wc -l <after.txt) task files, expected 4"; fail=1; }

# Nothing left behind: the folder is gone, and none of the pids it started is alive with
# that folder on its command line.
harness_dir=$(cat harness_dir)
[ ! -e "$harness_dir" ] || { echo "harness folder $harness_dir still exists"; fail=1; }
while read -r name pid; do
  if [ -r "/proc/$pid/cmdline" ] && tr '\0' ' ' <"/proc/$pid/cmdline" | grep -qF "$harness_dir"; then
    echo "$name (pid $pid) still runs"; fail=1
  fi
done <harness_pids
[ "$(wc -l <harness_pids)" -eq 3 ] || { echo "expected 3 daemons (munged slurmctld slurmd) in the pid list"; fail=1; }
exit $fail
