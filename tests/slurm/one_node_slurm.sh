#!/usr/bin/env bash
# A real one-node Slurm (Debian's slurm-wlm + munge) in a temporary folder, for tests.
# Runs as root without systemd: its own munge key and socket, its own slurm.conf (this host,
# up to 2 CPUs, free non-default ports, state/spool/log/pid files in the folder).
#
#   one_node_slurm.sh run CMD ARGS...   start, run CMD with SLURM_CONF set, stop; CMD's exit code
#   one_node_slurm.sh start             start and leave running; prints `export SLURM_CONF=...`
#   one_node_slurm.sh stop DIR          stop the daemons started in DIR (by their pids), remove DIR
#
# CMD sees SLURM_CONF, ONE_NODE_SLURM_DIR (the folder) and ONE_NODE_SLURM_PARTITION, and no other
# SLURM_* variable (a test run inside a real Slurm job must not talk to that cluster), and
# /dev/null as stdin.
# When the daemons cannot start (no slurm-wlm or munge, not root, a daemon dies, the node never
# becomes idle), it prints why and exits 77 (CTest's SKIP_RETURN_CODE), or 1 when
# CABLELASH_REQUIRE_SLURM=1. Every wait is bounded: ONE_NODE_SLURM_TIMEOUT seconds (default 30).
# Only the daemons it started are stopped: by pid, checked against their command line.
set -uo pipefail

readonly marker=one-node-slurm.folder   # in DIR: `stop` removes only folders this script made
readonly partition=debug
wait_limit=${ONE_NODE_SLURM_TIMEOUT:-30}   #!< [s] bound of each wait
case "$wait_limit" in '' | *[!0-9]*) echo "one_node_slurm: ONE_NODE_SLURM_TIMEOUT must be whole seconds, got '$wait_limit'" >&2; exit 2 ;; esac

dir=""
say() { echo "one_node_slurm: $*" >&2; }

# Whether pid $1 is a live (not zombie) process whose command line names our folder.
ours_alive() {
  local pid=$1 stat
  [ -r "/proc/$pid/stat" ] || return 1
  stat=$(sed 's/.*) //' "/proc/$pid/stat" 2>/dev/null) || return 1
  [ "${stat%% *}" != Z ] || return 1
  tr '\0' ' ' 2>/dev/null <"/proc/$pid/cmdline" | grep -qF -- "$dir"
}

# Polls `$@` every 0.2 s until it succeeds or $wait_limit s pass.
wait_for() {
  local deadline=$((SECONDS + wait_limit))
  until "$@"; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.2
  done
}

show_logs() {
  local f
  for f in "$dir"/log/*; do
    [ -s "$f" ] || continue
    echo "--- ${f##*/} (last lines)" >&2
    tail -n 15 "$f" >&2
  done
}

# Stops the daemons listed in $dir/pids, last started first, then removes $dir.
stop_all() {
  [ -n "$dir" ] && [ -e "$dir/$marker" ] || return 0
  local name pid
  if [ -s "$dir/slurm.conf" ] && [ -s "$dir/pids" ] && grep -q '^slurmctld ' "$dir/pids"; then
    # Jobs still queued or running (a test that failed half-way) go first, so no
    # slurmstepd outlives its slurmd.
    local jobs
    jobs=$(SLURM_CONF=$dir/slurm.conf timeout 10 squeue -h -o %A 2>/dev/null | sort -u)
    if [ -n "$jobs" ]; then
      # shellcheck disable=SC2086
      SLURM_CONF=$dir/slurm.conf timeout 10 scancel $jobs 2>/dev/null
      no_jobs() { [ -z "$(SLURM_CONF=$dir/slurm.conf timeout 5 squeue -h -o %A 2>/dev/null)" ]; }
      wait_for no_jobs || say "jobs $jobs still listed after scancel"
    fi
  fi
  if [ -s "$dir/pids" ]; then
    while read -r name pid; do
      ours_alive "$pid" || continue
      kill -TERM "$pid" 2>/dev/null
      gone() { ! ours_alive "$pid"; }
      if ! wait_for gone; then
        say "$name (pid $pid) ignored SIGTERM for ${wait_limit} s; SIGKILL"
        kill -KILL "$pid" 2>/dev/null
      fi
      wait "$pid" 2>/dev/null   # reaps it when it is our child (run mode)
    done < <(tac "$dir/pids")
  fi
  rm -rf -- "$dir"
  dir=""
}

cannot_start() {
  say "SKIP: $*"
  [ -n "$dir" ] && show_logs
  stop_all
  if [ "${CABLELASH_REQUIRE_SLURM:-0}" = 1 ]; then
    say "CABLELASH_REQUIRE_SLURM=1: failing instead of skipping"
    exit 1
  fi
  exit 77
}

# Two free TCP ports outside Slurm's defaults (6817-6819), chosen now so that parallel runs
# and a real Slurm on this host cannot collide.
free_ports() {
  local used p ports=()
  used=$(ss -Htan 2>/dev/null | awk '{n = split($4, a, ":"); print a[n]}')
  while [ ${#ports[@]} -lt 2 ]; do
    p=$((20000 + (RANDOM * 32768 + RANDOM) % 40000))
    grep -qx "$p" <<<"$used" && continue
    [ ${#ports[@]} -eq 1 ] && [ "${ports[0]}" = "$p" ] && continue
    ports+=("$p")
  done
  echo "${ports[@]}"
}

# Starts a daemon (kept in the foreground by its flags), records its pid in $dir/pids and
# $launched. detach=1 (start mode): in its own session, so it outlives this script.
launch() {
  local name=$1; shift
  if [ "$detach" = 1 ]; then
    setsid "$@" </dev/null >"$dir/log/$name.out" 2>&1 &
  else
    "$@" </dev/null >"$dir/log/$name.out" 2>&1 &
  fi
  launched=$!
  echo "$name $launched" >>"$dir/pids"
}

node_state() { SLURM_CONF=$dir/slurm.conf timeout 10 sinfo -h -N -n "$host" -o %T 2>/dev/null; }
node_idle() { [ "$(node_state)" = idle ]; }
ctld_up() { SLURM_CONF=$dir/slurm.conf timeout 10 scontrol ping 2>/dev/null | grep -q 'is UP'; }
munge_works() { munge -S "$dir/munge/socket" -n 2>/dev/null | unmunge -S "$dir/munge/socket" >/dev/null 2>&1; }

start_all() {
  detach=$1
  [ "$(id -u)" = 0 ] || cannot_start "needs root (munged and slurmd run as root here), running as $(id -un)"
  local c missing=()
  for c in munged munge unmunge slurmctld slurmd sinfo squeue scontrol scancel sbatch; do
    command -v "$c" >/dev/null 2>&1 || missing+=("$c")
  done
  [ ${#missing[@]} -eq 0 ] || cannot_start "missing ${missing[*]} (Debian packages slurm-wlm and munge; scripts/setup --test)"

  dir=$(mktemp -d "${TMPDIR:-/tmp}/one-node-slurm.XXXXXX") || cannot_start "cannot make a temp folder"
  touch "$dir/$marker"
  chmod 0700 "$dir"
  mkdir -p "$dir"/{munge,state,spool,log}
  : >"$dir/pids"

  # munge: a fresh key, its own socket, pid, seed and log.
  if command -v mungekey >/dev/null 2>&1; then
    mungekey --create --keyfile="$dir/munge/key" >/dev/null 2>&1
  fi
  [ -s "$dir/munge/key" ] || head -c 1024 /dev/urandom >"$dir/munge/key"
  chmod 0600 "$dir/munge/key"
  launch munged munged --foreground --force --socket="$dir/munge/socket" \
    --key-file="$dir/munge/key" --pid-file="$dir/munge/pid" --seed-file="$dir/munge/seed" \
    --log-file="$dir/log/munged.log"
  wait_for munge_works || {
    ours_alive "$launched" || cannot_start "munged exited at start"
    cannot_start "munged runs but no credential round-trip in ${wait_limit} s"
  }

  host=$(hostname -s)
  local cpus ports
  cpus=$(nproc); [ "$cpus" -gt 2 ] && cpus=2
  read -r -a ports <<<"$(free_ports)"
  cat >"$dir/slurm.conf" <<EOF
# One-node test cluster written by tests/slurm/one_node_slurm.sh; everything in $dir.
ClusterName=cablelash-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/socket
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/backfill
# Tasks start as soon as CPUs free up (the default delays batch scheduling by 3 s).
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=30
MessageTimeout=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=$partition Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

  launch slurmctld slurmctld -D -f "$dir/slurm.conf"
  wait_for ctld_up || {
    ours_alive "$launched" || cannot_start "slurmctld exited at start"
    cannot_start "slurmctld does not answer a ping in ${wait_limit} s"
  }
  launch slurmd slurmd -D -f "$dir/slurm.conf"
  wait_for node_idle || {
    ours_alive "$launched" || cannot_start "slurmd exited at start"
    cannot_start "node $host is '$(node_state)', not idle, after ${wait_limit} s"
  }
}

clean_slurm_env() {
  local v
  for v in $(compgen -e | grep '^SLURM_'); do unset "$v"; done
  export SLURM_CONF=$dir/slurm.conf ONE_NODE_SLURM_DIR=$dir ONE_NODE_SLURM_PARTITION=$partition
}

case "${1:-}" in
  run)
    shift
    [ $# -gt 0 ] || { say "usage: $0 run CMD ARGS..."; exit 2; }
    cmd_pid=""
    # On a signal: stop CMD's processes, then (EXIT) the daemons. CMD runs in the background so that
    # `wait` returns at once on a signal instead of deferring the trap until CMD ends.
    # shellcheck disable=SC2329  # called by the traps below
    on_signal() { [ -z "$cmd_pid" ] || kill -TERM -- "-$cmd_pid" 2>/dev/null; exit "$1"; }
    trap 'stop_all' EXIT
    trap 'on_signal 130' INT
    trap 'on_signal 143' TERM
    start_all 0
    say "up: node $host idle (ports $(sed -n 's/^SlurmctldPort=//p' "$dir/slurm.conf")/$(sed -n 's/^SlurmdPort=//p' "$dir/slurm.conf")), $dir"
    # In its own process group (setsid), so that a signal stops all of CMD's processes.
    (clean_slurm_env; exec setsid "$@") &   # stdin: /dev/null (a background job)
    cmd_pid=$!
    wait "$cmd_pid"
    rc=$?
    cmd_pid=""
    exit $rc
    ;;
  start)
    trap 'stop_all' EXIT   # only until the node is up: a failed start leaves nothing behind
    start_all 1
    trap - EXIT
    echo "export SLURM_CONF=$dir/slurm.conf  # stop: $0 stop $dir"
    ;;
  stop)
    dir=${2:-}
    [ -n "$dir" ] && [ -e "$dir/$marker" ] || { say "stop: '$dir' is not a folder this script started"; exit 2; }
    stop_all
    ;;
  *)
    say "usage: $0 run CMD ARGS... | start | stop DIR"
    exit 2
    ;;
esac
