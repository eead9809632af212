#!/usr/bin/env bash
# report_answer.sh CABLELASH SCRATCH PYTHON: a sweep confirmed on the cable plant and the
# none / exact / recommended runs on it; the report opens with the answer (checked in
# report.md against sweep.json, and in headless Chromium: the first section, its table,
# a screenshot of the top of the page). Exit 77 only for the browser part's absence,
# after the Markdown checks passed.
set -euo pipefail
bin=$1 scratch=$2 python=${3:-python3}
src=${CABLELASH_SOURCE_DIR:?}
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch"
common=(--params "$src/data/params/laprotek.json" --scenario laprotek --trajectory 'sine:amp=10,freq=0.1'
        --duration 12 --settle 5)
"$bin" sweep "${common[@]}" --zeta 0.5:2:3 --omega 20:200:3 --spacing log --zhou-k none \
  --max-saturation-fraction 0 --confirm 2 -o sweep.csv --summary sweep.json -q 2>sweep.err
read -r zeta omega < <("$python" -c 'import json; r = json.load(open("sweep.json"))["recommended"]["run"]; print(r["zeta"], r["omega_rad_s"])')
for inv in none exact; do
  "$bin" evaluate "${common[@]}" --plant cable --inverse $inv -o $inv.csv -q
done
"$bin" evaluate "${common[@]}" --plant cable --inverse smooth --zeta "$zeta" --omega "$omega" -o best.csv -q
"$bin" report --params "$src/data/params/laprotek.json" --sweep sweep.json --evaluation none.csv \
  --evaluation exact.csv --evaluation best.csv -o report -q
"$python" - <<'PY'
import json, sys
s = json.load(open("sweep.json"))
md = open("report/report.md", encoding="utf-8").read()
def fail(m): sys.exit("report_answer: " + m)
first = md.split("\n## ")[1] if "\n## " in md else ""
if not first.startswith("The answer"): fail("the first section is not the answer: %r" % first[:80])
rec = s["recommended"]
if rec["from"] != "confirmed" or rec["plant"] != "cable": fail("recommended: %r" % rec)
answer = first.split("\n## ")[0]
def row(name):
    for line in answer.splitlines():
        if line.startswith("| " + name + " |"): return line.split("|")[2].strip()
    fail("no %r row in the answer:\n%s" % (name, answer))
r = rec["run"]
import re
got = row("recommended inverse").strip("*")
m = re.fullmatch(r"smooth, ζ ([0-9.e+-]+), ω ([0-9.e+-]+) rad/s", got)
if not m: fail("recommended inverse %r" % got)
want = (r["zeta"], r["omega_rad_s"])
if any(abs(float(g) - w) > 1e-5 * w for g, w in zip(m.groups(), want)): fail("recommended %r, sweep.json %r" % (got, want))
mx = float(row("max error").split()[0])
if abs(mx - r["metrics"]["max_error_deg"]) > 5e-6 * r["metrics"]["max_error_deg"]: fail("max error %r vs %r" % (mx, r["metrics"]))
none = json.load(open("none.csv.metrics.json"))["metrics"]["max_error_deg"]
ratio = float(row("against no compensation (none)").split("×")[0])
if abs(ratio - none / r["metrics"]["max_error_deg"]) > 1e-4 * ratio: fail("ratio to none %r, expected %r" % (ratio, none / r["metrics"]["max_error_deg"]))
if "no sample at the torque limit" not in row("actuator limits respected"): fail("limits: %r" % row("actuator limits respected"))
if row("plant") != "cable": fail("plant %r" % row("plant"))
if "± " not in row("identified backlash"): fail("no standard errors: %r" % row("identified backlash"))
if "What this report does not know" not in answer or "not identified" not in answer: fail("no unknowns listed")
if "rank on backlash" not in md or "rank on cable" not in md: fail("the report does not show both rankings")
print("report_answer: the answer is first and matches sweep.json (%s, %s deg)" % (want, mx))
PY
set +e
"$python" "$src/tests/report/browser_check.py" report/index.html screenshot.png --min-images 1 --min-tables 4 \
  --first-section "The answer" --first-table-has "recommended inverse" --first-table-has "max error" \
  --first-table-has "identified backlash" --top-screenshot top.png
rc=$?
set -e
echo "screenshots: $scratch/top.png, $scratch/screenshot.png"
exit $rc
