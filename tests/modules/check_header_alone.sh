#!/usr/bin/env bash
# modules.core_header.<h>: one public core header compiled alone (a TU that includes only
# it) with only the core and Eigen include paths, and the files that compile read are only
# those folders' and the C/C++ standard library's: the installed header stands alone on
# Eigen. check_header_alone.sh CXX HEADER WORK_DIR INCLUDE_DIR...
set -euo pipefail
cxx=$1 header=$2 work=$3; shift 3
rm -rf "$work" && mkdir -p "$work"
printf '#include <%s>\n#include <%s>  // twice: the include guard\n' "$header" "$header" >"$work/alone.cpp"
includes=()
for dir in "$@"; do includes+=(-I "$dir"); done
if ! "$cxx" -std=c++20 -fsyntax-only -Wall -Wextra -Werror "${includes[@]}" -MD -MF "$work/alone.d" "$work/alone.cpp" 2>"$work/err"; then
  echo "check_header_alone: $header does not compile alone with only $*:" >&2
  head -30 "$work/err" >&2
  exit 1
fi
# The dependency file: "alone.o: alone.cpp h1 h2 \" lines.
tr ' \\' '\n\n' <"$work/alone.d" | grep -v -e '^$' -e ':$' -e '/alone\.cpp$' | sort -u >"$work/read"
[ -s "$work/read" ] || { echo "check_header_alone: the compiler wrote no dependency list" >&2; exit 1; }
system='^/usr/(include/c\+\+/|lib/gcc/|include/x86_64-linux-gnu/|include/aarch64-linux-gnu/|lib/llvm-[0-9]+/lib/clang/|include/[^/]+\.h$|include/(linux|asm-generic)/)'
cp "$work/read" "$work/rest"
for dir in "$@"; do
  d=$(cd "$dir" && pwd)
  grep -v -F -- "$d/" "$work/rest" >"$work/next" || true
  mv "$work/next" "$work/rest"
done
grep -v -E "$system" "$work/rest" >"$work/bad" || true
if [ -s "$work/bad" ]; then
  echo "check_header_alone: $header read $(wc -l <"$work/bad") files outside $* and the standard library's:" >&2
  head -20 "$work/bad" >&2
  exit 1
fi
echo "check_header_alone: $header compiles alone ($(wc -l <"$work/read") files read, all core, Eigen or standard)"
