#!/usr/bin/env bash
# End-to-end: the log `cablelash simulate` writes is what `cablelash identify` reads.
#   simulate_identify.sh CABLELASH SCRATCH
# Simulates the bundled laprotek scenario for 20 s (its own 10 deg, 0.1 Hz motor command,
# 0.18 / 0.025 deg encoders), identifies the backlash from its motor and output columns,
# and checks the parameter file: r_m = r_o gives m = 1 (within 1 %), and the cable
# friction a backlash wider than a degree on each side (c_r > 1 deg, c_l < -1 deg).
set -u
cablelash=$1
scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
fail() { echo "simulate_identify: $*" >&2; for f in simulate.err identify.err; do [ -f "$f" ] && { echo "--- $f:" >&2; head -c 2000 "$f" >&2; }; done; exit 1; }
"$cablelash" simulate --scenario laprotek --duration 20 -o log.csv 2>simulate.err || fail "simulate exited with $?"
[ -s log.csv ] || fail "simulate wrote no log.csv"
"$cablelash" identify log.csv --input-col motor --output-col output -o params.json 2>identify.err ||
  fail "identify exited with $?"
[ -s params.json ] || fail "identify wrote no params.json"
# Top-level "m", "c_r", "c_l" of the parameter file (one key per line, as identify writes it).
value() { awk -v key="\"$1\":" '$1 == key { v = $2; sub(/,$/, "", v); print v; exit }' params.json; }
m=$(value m)
c_r=$(value c_r)
c_l=$(value c_l)
[ -n "$m" ] && [ -n "$c_r" ] && [ -n "$c_l" ] || fail "params.json lacks m, c_r or c_l: $(head -c 400 params.json)"
awk -v m="$m" -v cr="$c_r" -v cl="$c_l" 'BEGIN {
  bad = 0
  if (m < 0.99 || m > 1.01) { print "m = " m ", expected 1 within 1 %"; bad = 1 }
  if (!(cr > 1.0)) { print "c_r = " cr " deg, expected > 1 deg"; bad = 1 }
  if (!(cl < -1.0)) { print "c_l = " cl " deg, expected < -1 deg"; bad = 1 }
  exit bad
}' >&2 || fail "identified m = $m, c_r = $c_r, c_l = $c_l"
echo "simulate_identify: m = $m, c_r = $c_r deg, c_l = $c_l deg"
