#!/usr/bin/env bash
# `cablelash export` refuses a bad setting exactly as `compensate` does: for each bad
# setting both commands run with it, and their exit codes and messages must be the same,
# with no file written. Then the header onto the input (-o p.c beside --params p.h).
#   export_refusals.sh CABLELASH PARAMS.json SCRATCH
set -u
exe=$1 params=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
printf '{"schema_version": 1, "model": "backlash", "m": 1, "c_r": -1, "c_l": 1}\n' >bad_params.json
fail=0
# A ten-play PI and its rate-dependent twin (window 0.05 s), and bad files of each kind.
plays='"thresholds": [0.3, 0.7, 1.1, 1.5, 1.9, 2.3, 2.7, 3.1, 3.5, 3.9], "weights": [0.05, 0.07, 0.09, 0.11, 0.13, 0.15, 0.17, 0.19, 0.21, 0.23], "linear_gain": 0, "offset": -0.7'
printf '{"schema_version": 1, "model": "pi", %s}\n' "$plays" >pi.json
printf '{"schema_version": 1, "model": "pi", "variant": "rate", %s, "rate_gain": 0.8, "rate_scale": 20, "rate_window_s": 0.05}\n' "$plays" >rate_pi.json
printf '{"schema_version": 1, "model": "pi", "variant": "rate", %s, "rate_gain": 0.8, "rate_scale": 20, "rate_window_s": 0.001}\n' "$plays" >rate_pi_short.json
printf '{"schema_version": 1, "model": "pi", %s, "weights": [1]}\n' "$plays" >pi_duplicate.json
printf '{"schema_version": 1, "model": "pi", "thresholds": [0.3, 0.7], "weights": [0.05, -0.2], "linear_gain": 0, "offset": 0}\n' >pi_negative.json
printf '{"schema_version": 1, "model": "backlash", "m": 1, "c_r": 1,\n' >truncated.json
printf '{"schema_version": 1, "model": "spring", "m": 1}\n' >unknown_model.json
printf '{"schema_version": 1, "model": "backlash", "m": -2, "c_r": 1, "c_l": -1}\n' >m_negative.json
rate=100
check() {  # check PARAMS ARGS...: both commands with the same bad flags (at $rate Hz)
  local p=$1; shift
  "$exe" compensate --trajectory 'sine:amp=1,freq=1' --duration 1 --rate "$rate" --params "$p" "$@" -o cmd.csv \
    >/dev/null 2>c.err
  local c=$?
  "$exe" export --rate "$rate" --params "$p" "$@" -o comp.c >/dev/null 2>e.err
  local e=$?
  if [ "$c" = 0 ] || [ "$c" != "$e" ] || ! cmp -s c.err e.err; then
    echo "FAIL: $*: compensate exit $c: $(cat c.err)"; echo "      export     exit $e: $(cat e.err)"; fail=1
  else
    echo "ok: $* -> $c: $(cat e.err)"
  fi
  for f in cmd.csv comp.c comp.h; do [ -e "$f" ] && { echo "FAIL: $*: $f written"; fail=1; rm -f "$f"; }; done
}
check "$params" --inverse smooth --omega -5
check "$params" --inverse smooth --zeta 0
check "$params" --inverse smooth --zeta nan
check "$params" --inverse smooth --omega 1e9
check "$params" --inverse smooth --zeta 40 --omega 1000
check "$params" --inverse zhou --k -1
check "$params" --inverse exact --dead-band -0.1
check "$params" --inverse exact --rate-from command
check "$params" --inverse fancy
check bad_params.json --inverse exact
# The PIs: zhou and a rate source where there is none, bad files of each model.
check pi.json --inverse zhou
check pi.json --inverse exact --rate-from command
check pi.json --inverse smooth --omega 0
check rate_pi.json --inverse zhou
check rate_pi.json --inverse exact --rate-from sideways
check rate_pi_short.json --inverse exact
check pi_duplicate.json --inverse exact
check pi_negative.json --inverse exact
check truncated.json --inverse exact
check unknown_model.json --inverse exact
check m_negative.json --inverse exact
check nope.json --inverse exact
# The rate: not a number, not > 0; a smooth pole beyond 100 x the Nyquist rate of it.
for rate in 0 -100 nan abc; do check "$params" --inverse exact; done
rate=10
check "$params" --inverse smooth --omega 4000
check rate_pi.json --inverse smooth --omega 4000
rate=100
# The header is the input: refused before anything is read or written.
cp "$params" p.h
"$exe" export --params p.h --inverse exact --rate 100 -o p.c 2>err.txt
code=$?
if [ "$code" != 2 ] || ! grep -q "is the input --params p.h" err.txt || [ -e p.c ] || ! cmp -s "$params" p.h; then
  echo "FAIL: header onto the input: exit $code: $(cat err.txt)"; fail=1
fi
exit $fail
