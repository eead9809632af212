#!/usr/bin/env bash
# modules.headers_read.<m>: the headers every object of a module read when this build
# compiled it (ninja records them: `ninja -t deps`). check_headers_read.sh BUILD_DIR
# OBJECT_PREFIX (--forbid REGEX | --allow DIR...)
#   --forbid REGEX  no header read matches (grep -E on the path)
#   --allow DIR...  every header read is under one of the DIRs or is the C/C++ standard
#                   library's (the compiler's and libc's folders)
set -euo pipefail
build=$1 prefix=$2 mode=$3; shift 3
[ -f "$build/build.ninja" ] || { echo "check_headers_read: SKIP: $build is not a Ninja build"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# "object: #deps N, ..." then the headers, indented, then a blank line.
ninja -C "$build" -t deps | awk -v p="$prefix" '
  /^[^ \t]/ { keep = index($1, p) == 1; if (keep) objects++; next }
  keep && NF { print $1 }
  END { print objects > "/dev/stderr" }' 2>"$work/objects" | sort -u >"$work/read.raw"
# Paths relative to the build folder (ccache's CCACHE_BASEDIR) made absolute.
(cd "$build" && xargs -r realpath -m -- <"$work/read.raw") | sort -u >"$work/read"
objects=$(cat "$work/objects")
[ "${objects:-0}" -gt 0 ] || { echo "check_headers_read: ninja has no recorded object under $prefix (build it first)" >&2; exit 1; }
case "$mode" in
  --forbid)
    if grep -E -- "$1" "$work/read" >"$work/bad"; then
      echo "check_headers_read: objects under $prefix read $(wc -l <"$work/bad") forbidden headers ('$1'):" >&2
      head -20 "$work/bad" >&2
      exit 1
    fi ;;
  --allow)
    system='^/usr/(include/c\+\+/|lib/gcc/|include/x86_64-linux-gnu/|include/aarch64-linux-gnu/|lib/llvm-[0-9]+/lib/clang/|include/[^/]+\.h$|include/(linux|asm-generic)/)'
    cp "$work/read" "$work/rest"
    for dir in "$@"; do
      d=$(cd "$dir" && pwd)
      grep -v -F -- "$d/" "$work/rest" >"$work/next" || true
      mv "$work/next" "$work/rest"
    done
    grep -v -E "$system" "$work/rest" >"$work/bad" || true
    if [ -s "$work/bad" ]; then
      echo "check_headers_read: objects under $prefix read $(wc -l <"$work/bad") headers outside $* and the standard library's:" >&2
      head -20 "$work/bad" >&2
      exit 1
    fi ;;
  *) echo "check_headers_read: unknown mode '$mode'" >&2; exit 2 ;;
esac
echo "check_headers_read: $objects objects under $prefix, $(wc -l <"$work/read") files read, none forbidden"
