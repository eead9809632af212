#!/usr/bin/env bash
# The output set is the only writer (docs/output-set.md): no other way to write a file in
# lib/ or apps/ outside lib/io/src.
#   one_writer.sh SOURCE_DIR
cd "$1" || exit 2
found=$(grep -rnE 'std::ofstream|O_WRONLY|[^_a-z]rename\(|fwrite\(|create_directories\(|write_file_atomically' \
  lib apps --include=*.cpp --include=*.hpp | grep -v '^lib/io/src/')
if [ -n "$found" ]; then
  echo "one_writer: files written outside OutputSet (lib/io/src):" >&2
  echo "$found" >&2
  exit 1
fi
echo "one_writer: every file goes through OutputSet"
