#!/usr/bin/env bash
# modules.symbols.<m>: the library's symbols as built (nm, demangled) name no forbidden
# package. check_symbols.sh [--forbid REGEX] [--closed PREFIX] LIBRARY
#   --forbid REGEX   no symbol, defined or undefined, matches (grep -E on the demangled
#                    name, template arguments included: header-only code shows as defined)
#   --closed PREFIX  every undefined symbol starting with PREFIX is defined in the library
#                    itself (core calls no other cablelash module)
set -euo pipefail
forbid="" closed=""
while [ $# -gt 1 ]; do
  case "$1" in
    --forbid) forbid=$2; shift 2 ;;
    --closed) closed=$2; shift 2 ;;
    *) echo "check_symbols: unknown option '$1'" >&2; exit 2 ;;
  esac
done
lib=$1
[ -f "$lib" ] || { echo "check_symbols: no library $lib" >&2; exit 1; }
dyn=()
case "$lib" in *.so|*.so.*) dyn=(-D) ;; esac
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Names only ("U name" / "T name"), without the archive's member headers.
nm -C "${dyn[@]}" --undefined-only "$lib" 2>/dev/null | sed -n 's/^ *U //p' | sort -u >"$work/undefined"
nm -C "${dyn[@]}" --defined-only "$lib" 2>/dev/null | sed -n 's/^[0-9a-fA-F]* [A-Za-z] //p' | sort -u >"$work/defined"
[ -s "$work/defined" ] || { echo "check_symbols: nm found no symbols in $lib" >&2; exit 1; }
status=0
if [ -n "$forbid" ]; then
  if grep -h -E -- "$forbid" "$work/undefined" "$work/defined" >"$work/bad"; then
    echo "check_symbols: $lib has $(wc -l <"$work/bad") symbols matching the forbidden '$forbid':" >&2
    head -20 "$work/bad" >&2
    status=1
  fi
fi
if [ -n "$closed" ]; then
  # The symbol itself or its vtable, typeinfo, guard variable, ...
  grep -F -- "$closed" "$work/undefined" | grep -v -x -F -f "$work/defined" |
    grep -E "^(((construction )?vtable|typeinfo|typeinfo name|VTT|guard variable|reference temporary #?[0-9]*) for )?$closed" \
    >"$work/foreign" || true
  if [ -s "$work/foreign" ]; then
    echo "check_symbols: $lib uses $(wc -l <"$work/foreign") $closed symbols it does not define (another module's):" >&2
    head -20 "$work/foreign" >&2
    status=1
  fi
fi
[ $status -eq 0 ] && echo "check_symbols: $(basename "$lib"): $(wc -l <"$work/undefined") undefined and $(wc -l <"$work/defined") defined symbols, none forbidden"
exit $status
