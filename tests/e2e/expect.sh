#!/usr/bin/env bash
# Runs one end-to-end case of the cablelash executable and checks what a user would see.
#   expect.sh --scratch DIR --exit CODE [--stderr REGEX] [--stdout REGEX]
#             [--file PATH]... [--no-file PATH]... -- PROGRAM ARGS...
# The program runs inside a fresh DIR (relative paths in ARGS and checks are inside it).
# $CABLELASH_SOURCE_DIR and $CABLELASH_SHARED_DIR are set by CTest for data paths.
set -u
scratch="" want_exit="" err_re="" out_re=""
files=() no_files=()
while [ $# -gt 0 ]; do
  case "$1" in
    --scratch) scratch=$2; shift 2 ;;
    --exit) want_exit=$2; shift 2 ;;
    --stderr) err_re=$2; shift 2 ;;
    --stdout) out_re=$2; shift 2 ;;
    --file) files+=("$2"); shift 2 ;;
    --no-file) no_files+=("$2"); shift 2 ;;
    --) shift; break ;;
    *) echo "expect.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
"$@" >stdout.txt 2>stderr.txt
got=$?
fail=0
if [ "$got" != "$want_exit" ]; then echo "exit code $got, expected $want_exit"; fail=1; fi
if [ -n "$err_re" ] && ! grep -Eq -- "$err_re" stderr.txt; then echo "stderr does not match /$err_re/"; fail=1; fi
if [ -n "$out_re" ] && ! grep -Eq -- "$out_re" stdout.txt; then echo "stdout does not match /$out_re/"; fail=1; fi
for f in "${files[@]+"${files[@]}"}"; do [ -s "$f" ] || { echo "expected file $f is missing or empty"; fail=1; }; done
for f in "${no_files[@]+"${no_files[@]}"}"; do [ -e "$f" ] && { echo "file $f exists but must not"; fail=1; }; done
# No temporary file may be left behind by an all-or-nothing writer.
if ls -a | grep -Eq '\.cablelash\.(tmp|old)-|\.tmp-'; then echo "a temporary file was left behind"; fail=1; fi
if [ $fail -ne 0 ]; then
  echo "--- command: $*"; echo "--- stderr:"; head -c 4000 stderr.txt; echo "--- stdout (head):"; head -c 2000 stdout.txt
fi
exit $fail
