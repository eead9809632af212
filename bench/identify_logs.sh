#!/usr/bin/env bash
# Ten 30k-row logs identified in one call (`identify LOG... -o DIR/`) against its peer in
# the same run: a shell loop of ten single-log calls. The logs are the catheter's data_1_1
# (34,061 rows, mm in, deg out) cut to its first 30,000 rows ten times, or, without
# ../shared, a 30 s simulated log at 1 kHz. Prints the wall times, best of 3 each.
#   bench/identify_logs.sh [BUILD_DIR] [SHARED_DIR]
set -eu
build=${1:-build}
shared=${2:-../shared}
bin=$(cd "$build" && pwd)/bin/cablelash
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
src=$shared/data/tendon-catheter/data_1_1.csv
if [ -f "$src" ]; then
  cols=(--input-col 'Tendon Disp.' --output-col 'Angle x' --input-units mm --output-units deg)
  for i in $(seq 0 9); do head -n 30001 "$src" > "$work/log$i.csv"; done
  what="catheter data_1_1, first 30,000 rows"
else
  "$bin" simulate --duration 30 --rate 1000 -o "$work/sim.csv" -q
  cols=(--input-col motor --output-col output)
  for i in $(seq 0 9); do cp "$work/sim.csv" "$work/log$i.csv"; done
  what="simulated laprotek log, 30 s at 1 kHz"
fi
now() { date +%s.%N; }
best() { awk 'NR == 1 || $1 < b { b = $1 } END { printf "%.3f", b }'; }
one_call=$(for r in 1 2 3; do
  rm -rf "$work/out"; t0=$(now)
  "$bin" identify "$work"/log?.csv "${cols[@]}" -o "$work/out/" -q
  t1=$(now); echo "$t1 - $t0" | bc -l
done | best)
loop=$(for r in 1 2 3; do
  t0=$(now)
  for i in $(seq 0 9); do "$bin" identify "$work/log$i.csv" "${cols[@]}" -o "$work/loop$i.json" -q; done
  t1=$(now); echo "$t1 - $t0" | bc -l
done | best)
echo "ten logs ($what): one call ${one_call} s wall, a loop of ten calls ${loop} s wall, $(nproc) cores"
