#!/usr/bin/env bash
# A fresh clone of this repository, `pip install .` into a new virtual environment, then
# `python -c "import cablelash; print(cablelash.__version__)"`: the issue's "done when".
# Fast: scikit-build-core builds only the module's targets (pyproject.toml build.targets),
# through ccache when installed, in the clone's build/: with CCACHE_BASEDIR at the clone,
# its compile lines are those of the repository's own build/ (scripts/setup --python
# builds it through ccache with CCACHE_BASEDIR at the repository), so the objects that
# build made are cache hits. Prints its time. Exit 77 (skipped) when PyPI cannot be
# reached (pip needs scikit-build-core and nanobind), with a line saying so.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
python=${CABLELASH_TEST_PYTHON:-/usr/bin/python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
start=$(date +%s)
git clone -q "$repo" "$work/clone"
# The working tree's uncommitted state is not the clone's: test what is committed.
"$python" -m venv --system-site-packages "$work/venv"
# CXX: the compiler by the name CMake gives it in build/ (Debian's Python would name it
# x86_64-linux-gnu-g++, another compiler to ccache).
export CCACHE_BASEDIR="$work/clone" PIP_DISABLE_PIP_VERSION_CHECK=1 CXX=${CXX:-c++}
cd "$work/clone"
if ! "$work/venv/bin/pip" install -q --config-settings=build-dir=build . >"$work/pip.log" 2>&1; then
  if grep -qiE "Could not find a version|Failed to establish a new connection|Temporary failure in name resolution|No matching distribution" "$work/pip.log"; then
    echo "fresh clone: skipped: pip could not reach PyPI for the build's scikit-build-core and nanobind:" >&2
    grep -iE "connection|resolution|no matching" "$work/pip.log" | head -2 >&2
    exit 77
  fi
  tail -40 "$work/pip.log" >&2
  echo "fresh clone: pip install . failed (above)" >&2
  exit 1
fi
cd "$work"
version=$("$work/venv/bin/python" -c "import cablelash; print(cablelash.__version__)")
expected=$(sed -n 's/^project(cablelash VERSION \([0-9.]*\).*/\1/p' "$repo/CMakeLists.txt")
[ "$version" = "$expected" ] || { echo "fresh clone: cablelash.__version__ is '$version', CMakeLists.txt says '$expected'" >&2; exit 1; }
# One call through the installed module: the bundled log identified.
"$work/venv/bin/python" - "$work/clone/data/logs/laprotek.csv" <<'PY'
import sys, cablelash
log = cablelash.read_log(sys.argv[1])
fit = cablelash.identify(log["t"], log["motor"], log["output"])
assert abs(fit.params["m"] - 1.0) < 0.01, fit
PY
echo "fresh clone: pip install . and import cablelash $version in $(( $(date +%s) - start )) s" >&2
