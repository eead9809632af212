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
check() {  # check PARAMS ARGS...: both commands with the same bad flags
  local p=$1; shift
  "$exe" compensate --trajectory 'sine:amp=1,freq=1' --duration 1 --rate 100 --params "$p" "$@" -o cmd.csv \
    >/dev/null 2>c.err
  local c=$?
  "$exe" export --rate 100 --params "$p" "$@" -o comp.c >/dev/null 2>e.err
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
# The header is the input: refused before anything is read or written.
cp "$params" p.h
"$exe" export --params p.h --inverse exact --rate 100 -o p.c 2>err.txt
code=$?
if [ "$code" != 2 ] || ! grep -q "is the input --params p.h" err.txt || [ -e p.c ] || ! cmp -s "$params" p.h; then
  echo "FAIL: header onto the input: exit $code: $(cat err.txt)"; fail=1
fi
exit $fail
