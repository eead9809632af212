#!/usr/bin/env bash
# plot_leave_one_out.sh CABLELASH SCRATCH: `validate --leave-one-out` on the two bundled
# logs, then `plot leave-one-out` from its JSON: an SVG whose text holds both log names and
# the mean of the table's rms column to three digits (computed here by awk, not by
# cablelash), and a file that is not a leave-one-out JSON refused with nothing written.
set -euo pipefail
bin=$1 scratch=$2
src=${CABLELASH_SOURCE_DIR:?}
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch"
fail() { echo "plot_leave_one_out: $*" >&2; exit 1; }
"$bin" validate --leave-one-out "$src/data/logs/laprotek.csv" "$src/data/logs/polymer.csv" --input-col motor \
  --output-col output --model pi --offset track -o loo.json --table loo.csv -q
[[ $(grep -vc '^#' loo.csv) == 3 ]] || fail "loo.csv is not a header and two rows"
"$bin" plot leave-one-out loo.json -o loo.svg -q
for name in laprotek polymer; do grep -q ">$name<" loo.svg || fail "loo.svg has no tick label $name"; done
mean=$(awk -F, '!/^#/ && header++ { s += $2; n++ } END { printf "%#.3g", s / n }' loo.csv)
grep -q "mean $mean," loo.svg || fail "loo.svg's caption has not the table's mean rms $mean"
"$bin" plot leave-one-out loo.json -o loo.png -q
[[ $(head -c 8 loo.png | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "loo.png is not a PNG"
"$bin" validate --cross "$src/data/logs/laprotek.csv" "$src/data/logs/polymer.csv" --input-col motor \
  --output-col output -o cross.json -q
rc=0
"$bin" plot leave-one-out cross.json -o x.png 2>err.txt || rc=$?
[[ $rc == 65 ]] || fail "a cross JSON exited $rc, expected 65"
grep -q '"leave_one_out" missing' err.txt || fail "no reason given: $(cat err.txt)"
[[ ! -e x.png ]] || fail "x.png written for a bad input"
echo "plot_leave_one_out: ok (mean rms $mean)"
