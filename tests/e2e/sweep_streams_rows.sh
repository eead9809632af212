#!/usr/bin/env bash
# End-to-end: a sweep's peak memory does not grow with its grid (rows stream to the table).
#   sweep_streams_rows.sh CABLELASH PARAMS SCRATCH
# Peak RSS (GNU time's %M) of a 150 x 150 grid of very short runs against a 15 x 15 one of
# the same runs: when every row was held the big grid took 20 MB more (0.94 kB a row);
# streamed, it may take at most 4 MB more. Both tables are whole and in run order.
set -u
cablelash=$1
params=$2
scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
fail() { echo "sweep_streams_rows: $*" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "sweep_streams_rows: SKIP: /usr/bin/time (GNU time) is not installed"; exit 77; }
# ASan's quarantine keeps freed memory on purpose; here it would be counted as the sweep's.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=0:thread_local_quarantine_size_kb=0"
peak() {  # peak RSS [kB] of a sweep over an n x n grid
  local n=$1
  /usr/bin/time -f '%M' -o "rss-$n.txt" "$cablelash" sweep --params "$params" --trajectory 'sine:amp=10,freq=0.1' \
    --duration 0.3 --settle 0.1 --zeta "0.5:2:$n" --omega "10:200:$n" --zhou-k none --threads 2 \
    -o "s-$n.csv" --summary "s-$n.json" -q 2>"err-$n.txt" || fail "the $n x $n sweep exited with $?: $(cat "err-$n.txt")"
  local rows
  rows=$(grep -c '^[0-9]' "s-$n.csv")
  [ "$rows" -eq $((n * n + 2)) ] || fail "$n x $n: $rows rows, expected $((n * n + 2))"
  [ "$(cut -d, -f1 "s-$n.csv" | grep '^[0-9]' | tr '\n' ' ')" = "$(seq 0 $((n * n + 1)) | tr '\n' ' ')" ] ||
    fail "$n x $n: the rows are not runs 0 .. $((n * n + 1)) in order"
  tail -n 1 "rss-$n.txt"
}
small=$(peak 15)
big=$(peak 150)
echo "peak RSS: 15 x 15 grid $small kB, 150 x 150 grid $big kB"
[ $((big - small)) -le 4096 ] || fail "the 150 x 150 grid took $((big - small)) kB more than the 15 x 15 one (at most 4096)"
exit 0
