#!/usr/bin/env bash
# demo_inside.sh CABLELASH SCRATCH PYTHON: `cablelash demo` runs to its end (its files, the
# path of index.html), sweeps within the actuator
# limits, its best (and its confirmed recommendation) lie inside the grid, the
# recommendation was confirmed on the cable plant, and the report shows both rankings.
set -euo pipefail
bin=$1 scratch=$2 python=${3:-python3}
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch"
"$bin" demo -o out >demo.out 2>demo.err || { cat demo.err >&2; exit 1; }
if grep -q "warning" demo.err; then echo "demo warned:" >&2; cat demo.err >&2; exit 1; fi
grep -Eq "demo \[5/5, [0-9]+ s\]: done" demo.err || { echo "demo did not say done:" >&2; cat demo.err >&2; exit 1; }
grep -q "out/report/index.html" demo.out || { echo "demo printed no index.html:" >&2; cat demo.out >&2; exit 1; }
for f in out/report/index.html out/report/report.md out/sweep.json out/run-smooth-best.csv; do
  [ -s "$f" ] || { echo "demo wrote no $f" >&2; exit 1; }
done
"$python" - <<'PY'
import json, sys
def fail(m): sys.exit("demo_inside: " + m)
s = json.load(open("out/sweep.json"))
if s["objective"]["constraints"]["max_saturation_fraction"] != 0: fail("no torque limit: %r" % s["objective"])
if s["best_on_edge"] is not None: fail("the best lies on the grid's edge: %s" % s["best_on_edge"]["message"])
rec = s["recommended"]
if rec["from"] != "confirmed" or rec["plant"] != "cable": fail("recommended %r" % rec)
n = {a: s["settings"]["grid"][k]["n"] for a, k in (("zeta", "zeta"), ("omega", "omega_rad_s"))}
for run, what in ((s["best"], "best"), (rec["run"], "recommended")):
    if run["zeta_index"] in (0, n["zeta"] - 1) or run["omega_index"] in (0, n["omega"] - 1):
        fail("%s on the edge: %r" % (what, run))
    if run["metrics"]["saturation_fraction"] != 0: fail("%s saturates: %r" % (what, run["metrics"]))
md = open("out/report/report.md", encoding="utf-8").read()
if not md.split("\n## ")[1].startswith("The answer"): fail("the report does not open with the answer")
if "rank on backlash" not in md or "rank on cable" not in md: fail("the report does not show both rankings")
print("demo_inside: best zeta %g, omega %g rad/s (inside), recommended zeta %g, omega %g rad/s, confirmed on cable: %g deg"
      % (s["best"]["zeta"], s["best"]["omega_rad_s"], rec["run"]["zeta"], rec["run"]["omega_rad_s"],
         rec["run"]["metrics"]["max_error_deg"]))
PY
