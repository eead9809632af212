#!/usr/bin/env bash
# startup_libraries.sh CABLELASH: `cablelash --version` loads at most 40 shared libraries
# and none of the figures' (OpenCV, FreeType, X11, cmark): plot, report and demo run in
# cablelash-figures (issue 17, "Start-up"). The loader's own list (LD_DEBUG), not ldd's.
set -u
bin=$1
loaded=$(LD_DEBUG=files "$bin" --version 2>&1 >/dev/null | grep -o 'file=[^ ]*\.so[^ ]*' | sort -u)
count=$(printf '%s\n' "$loaded" | grep -c .)
[ "$count" -le 40 ] || { echo "startup_libraries: --version loads $count shared libraries (at most 40)" >&2; exit 1; }
if printf '%s\n' "$loaded" | grep -E 'opencv|freetype|X11|cmark'; then
  echo "startup_libraries: --version loads the figures' libraries above" >&2
  exit 1
fi
echo "startup_libraries: $count shared libraries"
