#!/usr/bin/env bash
# The README's Python block (between the python-example markers), run as written from a
# folder beside ../shared; its fit must be `cablelash identify`'s on the same log (m, c_r,
# c_l, standard errors and fit bit for bit) and its closed loop `cablelash evaluate`'s with
# the same flags (the metrics equal). Skips (exit 77) where ../shared is absent, naming the file.
#   readme_example.sh PYTHON CABLELASH SCRATCH SHARED_DIR   (CABLELASH_SHARED_DIR wins)
set -u
python=$1 bin=$2 scratch=$3
shared=${CABLELASH_SHARED_DIR:-$4}
repo=$(cd "$(dirname "$0")/../.." && pwd)
for i in 1 5; do
  [ -f "$shared/data/tendon-catheter/data_1_$i.csv" ] || { echo "skip: $shared/data/tendon-catheter/data_1_$i.csv not present"; exit 77; }
done
rm -rf "$scratch" && mkdir -p "$scratch/work" && ln -s "$(cd "$shared" && pwd)" "$scratch/shared" || exit 2
cd "$scratch/work" || exit 2
awk '/<!-- python-example:begin -->/ { on = 1; next } /<!-- python-example:end -->/ { on = 0 }
  on && !/^```/' "$repo/README.md" > block.py
[ -s block.py ] || { echo "readme_example: no block between the python-example markers in $repo/README.md" >&2; exit 1; }
D=../shared/data/tendon-catheter
"$bin" identify $D/data_1_1.csv --input-col "Tendon Disp." --output-col "Angle x" --time-col Time \
  --input-units mm --output-units deg -o by_command.json -q || exit 1
"$bin" evaluate --params by_command.json --servo bandwidth=5,zeta=0.7,rate=20 \
  --trajectory 'sine:amp=20,freq=0.1,offset=60' --duration 30 --settle 10 \
  --inverse smooth --zeta 1 --omega 20 -o run.csv -q || exit 1
"$python" - <<'PY' || exit 1
import json
exec(open("block.py").read())
mine, theirs = json.load(open("data_1_1.params.json")), json.load(open("by_command.json"))
for k in ("m", "c_r", "c_l", "standard_errors", "fit"):
    assert mine[k] == theirs[k], (k, mine[k], theirs[k])
assert scores["logs"] and all(entry["rms"] > 0 for entry in scores["logs"]), scores
command_metrics = json.load(open("run.csv.metrics.json"))["metrics"]
assert metrics["metrics"] == command_metrics, (metrics["metrics"], command_metrics)
assert len(series["t"]) > 0
print("readme_example: the block's fit and closed loop equal the command's:",
      {k: mine[k] for k in ("m", "c_r", "c_l")}, "max error", command_metrics["max_error_deg"], "deg")
PY
