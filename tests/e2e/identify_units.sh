#!/usr/bin/env bash
# End-to-end: `identify` does not depend on the units or offsets of the log (docs/reliability.md,
# "Numbers"; issue 10, item 8). The same simulated log scaled by 1e-6, 1e6 and 1e300
# or offset by 3600 and -1e6 gives, for every method, the slope m of the unscaled log
# within 1e-9 relative and offsets c = k c_1 + d - d / m within 1e-9 of the size of those
# terms (|k c_1| + |d| + |d / m|: c is a small difference of large terms when d is large);
# at 1e300 the costs, beyond a double, are left out with a warning instead of exit 65
# blaming the parameter file. (Scaled and offset at once, the rounding of the offset data
# can move a sample of this exactly quantized log across the moving threshold, a tie:
# one sample of 3068 changes m by 1e-5, a tenth of its standard error; docs/reliability.md.)
#   identify_units.sh CABLELASH SCRATCH
set -u
cablelash=$1
scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
failures=0
fail() { echo "identify_units: $*" >&2; failures=$((failures + 1)); }
"$cablelash" simulate --duration 10 --rate 500 -o log.csv -q || { echo "cannot make log.csv" >&2; exit 1; }
# The value of "KEY" at the top level of a parameter file (full precision).
value_of() { grep -m1 "^  \"$2\":" "$1" | sed 's/.*: *//; s/,$//'; }
# scaled K D: log.csv with both angle columns mapped to K x + D (17 digits).
scaled() {
  awk -F, -v OFS=, -v k="$1" -v d="$2" '/^#/ || !h { if (!/^#/) h = 1; print; next }
    { for (i = 2; i <= NF; ++i) $i = sprintf("%.17g", k * $i + d); print }' log.csv
}
# close GOT WANT SCALE: |got - want| <= 1e-9 scale.
close() { awk -v g="$1" -v w="$2" -v s="$3" 'BEGIN { d = g - w; if (d < 0) d = -d; if (s < 0) s = -s; exit !(d <= 1e-9 * s) }'; }
for method in batch output-error rls windowed; do
  extra=()
  [ "$method" = windowed ] && extra=(--window 4)
  "$cablelash" identify log.csv --input-col motor --output-col output --method "$method" "${extra[@]}" -o ref.json -q ||
    { fail "$method: unscaled log: exit $?"; continue; }
  m=$(value_of ref.json m) cr=$(value_of ref.json c_r) cl=$(value_of ref.json c_l)
  for case in "1e-6 0" "1e6 0" "1 3600" "1 -1e6" "1e300 0"; do
    read -r k d <<<"$case"
    scaled "$k" "$d" >s.csv
    "$cablelash" identify s.csv --input-col motor --output-col output --method "$method" "${extra[@]}" -o s.json \
      2>err.txt || { fail "$method k=$k d=$d: exit $?: $(head -c 300 err.txt)"; continue; }
    got_m=$(value_of s.json m)
    close "$got_m" "$m" "$m" || fail "$method k=$k d=$d: m $got_m vs $m"
    for c in c_r c_l; do
      c1=$cr; [ $c = c_l ] && c1=$cl
      want=$(awk -v k="$k" -v d="$d" -v c="$c1" -v m="$m" 'BEGIN { printf "%.17g", k * c + d - d / m }')
      scale=$(awk -v k="$k" -v d="$d" -v c="$c1" -v m="$m" 'BEGIN { a = k * c; b = d; e = d / m
        printf "%.17g", (a < 0 ? -a : a) + (b < 0 ? -b : b) + (e < 0 ? -e : e) }')
      got=$(value_of s.json $c)
      close "$got" "$want" "$scale" || fail "$method k=$k d=$d: $c $got vs $want"
    done
    if [ "$k" = 1e300 ] && [ "$method" != rls ]; then
      grep -q "costs .* exceed the range of a double" err.txt || fail "$method at 1e300: no warning about the costs"
      grep -q '"final_cost"' s.json && fail "$method at 1e300: an infinite final_cost was written"
    fi
    grep -qi "worse than a straight line\|gross outlier" err.txt && fail "$method k=$k d=$d: $(head -c 300 err.txt)"
  done
done
echo "identify_units: $failures failures"
[ "$failures" = 0 ]
