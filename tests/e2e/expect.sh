#!/usr/bin/env bash
# Runs one end-to-end case of the cablelash executable and checks what a user would see.
#   expect.sh --scratch DIR --exit CODE [--stderr REGEX] [--stdout REGEX]
#             [--file PATH]... [--no-file PATH]... [--shared FILE]... -- PROGRAM ARGS...
# The program runs inside a fresh DIR (relative paths in ARGS and checks are inside it).
# $CABLELASH_SOURCE_DIR is set by CTest for data paths. The shared folder (real measured
# logs beside the repository) is $CABLELASH_SHARED_DIR when set, else CTest's
# $CABLELASH_SHARED_DIR_DEFAULT (the CMake value); `{shared}` in ARGS is replaced by it.
# --shared FILE (relative to that folder): skip (exit 77, one line naming the file) where
# it is absent.
set -u
scratch="" want_exit="" err_re="" out_re=""
files=() no_files=() shared_files=()
shared_dir=${CABLELASH_SHARED_DIR:-${CABLELASH_SHARED_DIR_DEFAULT:-}}
while [ $# -gt 0 ]; do
  case "$1" in
    --shared) shared_files+=("$2"); shift 2 ;;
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
for f in "${shared_files[@]+"${shared_files[@]}"}"; do
  if [ -z "$shared_dir" ] || [ ! -e "$shared_dir/$f" ]; then
    echo "SKIP: ${shared_dir:-(CABLELASH_SHARED_DIR unset)}/$f not present (the shared data folder; set CABLELASH_SHARED_DIR)"
    exit 77
  fi
done
args=()
for a in "$@"; do args+=("${a//\{shared\}/$shared_dir}"); done
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
"${args[@]}" >stdout.txt 2>stderr.txt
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
  echo "--- command: ${args[*]}"; echo "--- stderr:"; head -c 4000 stderr.txt; echo "--- stdout (head):"; head -c 2000 stdout.txt
fi
exit $fail
