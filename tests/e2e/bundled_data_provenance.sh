#!/usr/bin/env bash
# End-to-end: the bundled data records no machine's folder. scripts/make-data runs the
# tools with CABLELASH_PROVENANCE_CWD=. (the repository's root), which the provenance
# records in place of the working folder; without it the folder is recorded as always.
#   bundled_data_provenance.sh CABLELASH SOURCE_DIR SCRATCH
set -u
cablelash=$1
src=$2
scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
fail() { echo "bundled_data_provenance: $*" >&2; exit 1; }
found=$(grep -rlE '"cwd": *"/' "$src/data" "$src/examples" 2>/dev/null)
[ -z "$found" ] || fail "bundled files record a machine's folder as their cwd: $found"
grep -q 'CABLELASH_PROVENANCE_CWD=\.' "$src/scripts/make-data" || fail "scripts/make-data does not set CABLELASH_PROVENANCE_CWD"
CABLELASH_PROVENANCE_CWD=. "$cablelash" simulate --scenario laprotek --duration 1 --rate 100 -o log.csv --meta log.meta.json \
  2>err.txt || fail "simulate exited with $?: $(cat err.txt)"
grep -q '"cwd": "\."' log.meta.json || fail "CABLELASH_PROVENANCE_CWD=. is not the recorded cwd: $(grep cwd log.meta.json)"
"$cablelash" simulate --scenario laprotek --duration 1 --rate 100 -o log2.csv --meta log2.meta.json 2>err.txt ||
  fail "simulate exited with $?"
grep -qF "\"cwd\": \"$(pwd -P)\"" log2.meta.json || grep -qF "\"cwd\": \"$(pwd)\"" log2.meta.json ||
  fail "without it the working folder is not recorded: $(grep cwd log2.meta.json)"
exit 0
