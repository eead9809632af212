#!/usr/bin/env bash
# examples/catheter.py on the measured catheter logs: it runs, writes what it says, and its
# fit from pandas equals `cablelash identify` on the file (m, c_r, c_l bit for bit).
# Skips (exit 77) where ../shared is absent, naming the file.
#   example_catheter.sh PYTHON CABLELASH SCRATCH SHARED_DIR   (CABLELASH_SHARED_DIR wins)
set -u
python=$1 bin=$2 scratch=$3
shared=${CABLELASH_SHARED_DIR:-$4}
repo=$(cd "$(dirname "$0")/../.." && pwd)
for i in 1 5; do
  [ -f "$shared/data/tendon-catheter/data_1_$i.csv" ] || { echo "skip: $shared/data/tendon-catheter/data_1_$i.csv not present"; exit 77; }
done
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
CABLELASH_SHARED_DIR=$shared "$python" "$repo/examples/catheter.py" > out.txt || { cat out.txt; exit 1; }
cat out.txt
for f in data_1_1.params.json sweep.csv sweep.json loop.png; do
  [ -s "catheter-out/$f" ] || { echo "example_catheter: catheter-out/$f missing" >&2; exit 1; }
done
grep -q "^validate on data_1_5.csv: rms" out.txt || { echo "example_catheter: no validate line" >&2; exit 1; }
# The best point run in memory gives the sweep's own max error, to the bit.
grep -q "^evaluate at the best point: max error .* (the sweep's)" out.txt ||
  { echo "example_catheter: evaluate in memory is not the sweep's best run" >&2; exit 1; }
"$bin" identify "$shared/data/tendon-catheter/data_1_1.csv" --input-col "Tendon Disp." --output-col "Angle x" \
  --time-col Time --input-units mm -o by_command.json -q || exit 1
"$python" - catheter-out/data_1_1.params.json by_command.json <<'PY' || exit 1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for k in ("m", "c_r", "c_l"):
    assert a[k] == b[k], (k, a[k], b[k])
assert a["standard_errors"] == b["standard_errors"] and a["fit"] == b["fit"]
print("example_catheter: the pandas fit equals the command's:", {k: a[k] for k in ("m", "c_r", "c_l")})
PY
