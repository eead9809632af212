#!/usr/bin/env bash
# sweep_report.sh CABLELASH SCRATCH PYTHON: a small sweep (backlash plant, 3 x 3), its
# heatmap, and a report of it whose sweep table holds the summary's numbers.
set -euo pipefail
bin=$1 scratch=$2 python=${3:-python3}
src=${CABLELASH_SOURCE_DIR:?}
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch"
"$bin" sweep --params "$src/data/params/laprotek.json" --scenario laprotek --trajectory 'sine:amp=10,freq=0.1' \
  --duration 12 --settle 5 --zeta 0.5:2:3 --omega 20:200:3 --spacing log -o sweep.csv --summary sweep.json -q
"$bin" plot heatmap sweep.csv -o heat.png -q
test -s heat.png
"$bin" report --sweep sweep.json -o report -q
"$python" - <<'PY'
import json, re, sys
s = json.load(open("sweep.json"))
md = open("report/report.md", encoding="utf-8").read()
def cells(first):
    for line in md.splitlines():
        if line.startswith("| " + first + " |"):
            return [c.strip() for c in line.strip("|").split("|")]
    sys.exit("no row %r in report.md" % first)
best = cells("best on the grid")
want = s["best"]["metrics"]
for col, key in ((4, "max_error_deg"), (5, "rms_error_deg")):
    got = float(best[col])
    if abs(got - want[key]) > 5e-6 * abs(want[key]):
        sys.exit("best %s: report %s, sweep.json %r" % (key, best[col], want[key]))
if abs(float(best[2]) - s["best"]["zeta"]) > 1e-5 * s["best"]["zeta"]:
    sys.exit("best zeta: report %s, sweep.json %r" % (best[2], s["best"]["zeta"]))
names = [b["inverse"] for b in s["baselines"]]
if "none" not in names or "exact" not in names:
    sys.exit("baselines in sweep.json: %s" % names)
if "![Maximum and RMS tracking error over ζ and ω](fig-sweep.png)" not in md:
    sys.exit("no heatmap in report.md")
if "cablelash sweep --params" not in md:
    sys.exit("no sweep command in report.md")
print("report matches sweep.json: best max error", best[4])
PY
