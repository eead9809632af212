#!/usr/bin/env bash
# The harness's interactive form: `start` leaves a working cluster behind (its daemons
# outlive the script), `stop DIR` ends exactly those daemons and removes DIR; `stop` of
# a folder it did not make is refused.
#   start_stop_test.sh WORK_DIR
set -uo pipefail
harness=$(cd "$(dirname "$0")" && pwd)/one_node_slurm.sh
work=${1:?usage: start_stop_test.sh WORK_DIR}
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
line=$("$harness" start)
rc=$?
[ $rc -eq 77 ] && exit 77
[ $rc -eq 0 ] || { echo "start: exit $rc"; exit 1; }
fail=0
[[ $line =~ ^export\ SLURM_CONF=([^ ]+)/slurm\.conf\ \ #\ stop:\ .*\ stop\ ([^ ]+)$ ]] \
  || { echo "start printed '$line'"; exit 1; }
dir=${BASH_REMATCH[1]}
[ "${BASH_REMATCH[2]}" = "$dir" ] || { echo "start names two folders: '$line'"; fail=1; }
eval "$line"
state=$(timeout 10 sinfo -h -o %T)
[ "$state" = idle ] || { echo "after start the node is '$state', not idle"; fail=1; }
pids=$(awk '{print $2}' "$dir/pids")

"$harness" stop /tmp 2>refused.txt
rc=$?
if [ $rc -ne 2 ] || ! grep -q "is not a folder this script started" refused.txt; then
  echo "stop /tmp was not refused (exit $rc)"; fail=1
fi
"$harness" stop "$dir" || { echo "stop: exit $?"; fail=1; }
[ ! -e "$dir" ] || { echo "$dir still exists"; fail=1; }
for pid in $pids; do
  if [ -r "/proc/$pid/cmdline" ] && tr '\0' ' ' 2>/dev/null <"/proc/$pid/cmdline" | grep -qF "$dir"; then
    echo "pid $pid still runs: $(tr '\0' ' ' <"/proc/$pid/cmdline")"; fail=1
  fi
done
exit $fail
