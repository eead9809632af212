#!/usr/bin/env bash
# Waits until a Slurm job (all tasks of an array job) has left the queue, polling every
# 0.2 s (sbatch --wait polls every few seconds, which would be most of a test's time).
#   wait_job.sh JOB_ID [LIMIT_S]
# Exit 0 when every task ended COMPLETED, 1 otherwise (its states printed), 124 when
# it is still queued after LIMIT_S seconds (default 60).
set -uo pipefail
id=${1:?usage: wait_job.sh JOB_ID [LIMIT_S]}
limit=${2:-60}   #!< [s]
deadline=$((SECONDS + limit))
while [ -n "$(timeout 10 squeue -h -j "$id" -t PENDING,CONFIGURING,RUNNING,COMPLETING,SUSPENDED,REQUEUED -o %i 2>/dev/null)" ]; do
  if [ $SECONDS -ge "$deadline" ]; then
    echo "wait_job: job $id still queued after $limit s" >&2
    exit 124
  fi
  sleep 0.2
done
states=$(timeout 10 scontrol show job -o "$id" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c)
if [ -z "$states" ] || grep -qv 'JobState=COMPLETED' <<<"$states"; then
  echo "wait_job: job $id ended with: $(tr -s " \n" " " <<<"$states")" >&2
  exit 1
fi
