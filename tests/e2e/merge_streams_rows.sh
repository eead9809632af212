#!/usr/bin/env bash
# End-to-end: merge's peak memory does not grow with the number of rows (rows stream from
# the shards to the table and the summary).
#   merge_streams_rows.sh CABLELASH PARAMS SCRATCH
# Peak RSS (GNU time's %M) of merging the 4 shards (Slurm-style strides) of a 150 x 150
# grid of very short runs against those of a 15 x 15 one, with the summary: when every
# row was held the big merge took 40 MB more (1.8 kB a row); streamed, it may take at most 4 MB more.
# Both merged tables are whole and in run order.
set -u
cablelash=$1
params=$2
scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
fail() { echo "merge_streams_rows: $*" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "merge_streams_rows: SKIP: /usr/bin/time (GNU time) is not installed"; exit 77; }
# ASan's quarantine keeps freed memory on purpose; here it would be counted as the merge's.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=0:thread_local_quarantine_size_kb=0"
peak() {  # peak RSS [kB] of merging the 4 shards of an n x n grid
  local n=$1 i
  for i in 0 1 2 3; do
    "$cablelash" sweep --params "$params" --trajectory 'sine:amp=10,freq=0.1' --duration 0.3 --settle 0.1 \
      --zeta "0.5:2:$n" --omega "10:200:$n" --zhou-k none --threads 2 --shard "$i/4" -o "s-$n-$i.csv" -q \
      2>"err-$n.txt" || fail "shard $i/4 of the $n x $n sweep exited with $?: $(cat "err-$n.txt")"
  done
  /usr/bin/time -f '%M' -o "rss-$n.txt" "$cablelash" merge s-$n-3.csv s-$n-1.csv s-$n-0.csv s-$n-2.csv \
    -o "m-$n.csv" --summary "m-$n.json" -q 2>"err-$n.txt" || fail "the $n x $n merge exited with $?: $(cat "err-$n.txt")"
  local rows
  rows=$(grep -c '^[0-9]' "m-$n.csv")
  [ "$rows" -eq $((n * n + 2)) ] || fail "$n x $n: $rows rows, expected $((n * n + 2))"
  [ "$(cut -d, -f1 "m-$n.csv" | grep '^[0-9]' | tr '\n' ' ')" = "$(seq 0 $((n * n + 1)) | tr '\n' ' ')" ] ||
    fail "$n x $n: the rows are not runs 0 .. $((n * n + 1)) in order"
  grep -q '"best"' "m-$n.json" || fail "m-$n.json has no best point"
  tail -n 1 "rss-$n.txt"
}
small=$(peak 15) || exit 1
big=$(peak 150) || exit 1
echo "peak RSS of merge: 15 x 15 grid $small kB, 150 x 150 grid $big kB"
[ $((big - small)) -le 4096 ] || fail "the 150 x 150 merge took $((big - small)) kB more than the 15 x 15 one (at most 4096)"
exit 0
