#!/usr/bin/env bash
# End-to-end: the actuator.json `identify-actuator` writes is what `evaluate --actuator` reads.
#   actuator_evaluate.sh CABLELASH SCRATCH SOURCE_DIR
# Fits the bundled laprotek log's motor to its command, runs the smooth inverse on the
# backlash plant driven by that actuator, and checks the metrics record it and the error
# is that of a working inverse (below the uncompensated 1.9 deg).
set -u
cablelash=$1
scratch=$2
src=$3
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
fail() { echo "actuator_evaluate: $*" >&2; for f in fit.err eval.err; do [ -f "$f" ] && { echo "--- $f:" >&2; head -c 2000 "$f" >&2; }; done; exit 1; }
"$cablelash" identify-actuator "$src/data/logs/laprotek.csv" --max-iterations 10 -o actuator.json 2>fit.err ||
  fail "identify-actuator failed"
"$cablelash" evaluate --params "$src/data/params/laprotek.json" --trajectory sine:amp=10,freq=0.1 --duration 12 \
  --settle 2 --actuator actuator.json -o run.csv --metrics metrics.json 2>eval.err || fail "evaluate failed"
grep -q '"omega_n_rad_s"' metrics.json || fail "metrics.json does not record the actuator"
err=$(sed -n 's/.*"max_error_deg": \([0-9.e+-]*\).*/\1/p' metrics.json | head -1)
awk -v e="$err" 'BEGIN { exit !(e > 0 && e < 1.0) }' || fail "max error $err deg, expected a working inverse (< 1 deg)"
