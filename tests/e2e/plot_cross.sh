#!/usr/bin/env bash
# plot_cross.sh CABLELASH SCRATCH: `validate --cross` on the two bundled logs, then `plot
# cross` from its CSV and from its JSON (the same figure), an SVG whose text holds both log
# names and each rms of the CSV to three digits (printed here by awk, not by cablelash),
# and a file that is not a cross matrix refused.
set -euo pipefail
bin=$1 scratch=$2
src=${CABLELASH_SOURCE_DIR:?}
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch"
fail() { echo "plot_cross: $*" >&2; exit 1; }
"$bin" validate --cross "$src/data/logs/laprotek.csv" "$src/data/logs/polymer.csv" --input-col motor \
  --output-col output -o cross.json --table cross.csv -q
[[ $(grep -vc '^#' cross.csv) == 3 ]] || fail "cross.csv is not a header and two rows"
"$bin" plot cross cross.csv -o csv.png 2>err.txt || fail "plot cross cross.csv: $(cat err.txt)"
grep -Eq "plot cross: [0-9]+x[0-9]+ px -> csv\\.png" err.txt || fail "no size message: $(cat err.txt)"
[[ $(head -c 8 csv.png | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "csv.png is not a PNG"
"$bin" plot cross cross.json -o json.png -q
cmp -s csv.png json.png || fail "the CSV and the JSON give different figures"
"$bin" plot cross cross.csv -o cross.svg -q
for name in laprotek polymer; do grep -q ">$name<" cross.svg || fail "cross.svg has no tick label $name"; done
for v in $(awk -F, '!/^#/ && header++ { for (i = 2; i <= NF; ++i) printf "%#.3g\n", $i }' cross.csv); do
  grep -q ">$v<" cross.svg || fail "cross.svg has no cell text $v"
done
rc=0
"$bin" plot cross "$src/data/params/laprotek.json" -o x.png 2>err.txt || rc=$?
[[ $rc == 65 ]] || fail "a params file as the matrix exited $rc, expected 65"
grep -q '"cross" missing' err.txt || fail "no reason given: $(cat err.txt)"
[[ ! -e x.png ]] || fail "x.png written for a bad input"
