#!/usr/bin/env bash
# report_provenance.sh CABLELASH SCRATCH PYTHON: every file records the command that made
# it (argv, folder) and the hashes of its params and scenario; the report prints those
# commands shell-quoted, and each one pasted into `sh` (from another folder) makes the
# same bytes again; inputs of different params or scenarios are refused (exit 65) unless
# --allow-mixed, which labels each row; the paper's column only for the bundled scenario.
set -euo pipefail
bin=$1 scratch=$2 python=${3:-python3}
src=${CABLELASH_SOURCE_DIR:?}
rm -rf "$scratch" && mkdir -p "$scratch/made" "$scratch/elsewhere" && cd "$scratch/made"
fail() { echo "report_provenance: $*" >&2; exit 1; }
"$bin" simulate --scenario laprotek --duration 12 -o log.csv -q
"$bin" identify log.csv --input-col motor --output-col output -o params.json -q
"$bin" evaluate --params params.json --scenario laprotek --trajectory 'sine:amp=10,freq=0.1' --duration 12 \
  --settle 4 --inverse none -o none.csv -q
"$bin" evaluate --params params.json --scenario laprotek --trajectory 'sine:amp=10,freq=0.1' --duration 12 \
  --settle 4 --inverse smooth --zeta 1 --omega 50 -o smooth.csv -q
"$bin" sweep --params params.json --scenario laprotek --trajectory 'sine:amp=10,freq=0.1' --duration 12 --settle 4 \
  --zeta 0.5:2:2 --omega 20:200:2 --zhou-k none -o sweep.csv --summary sweep.json -q
# A run whose scenario differs (a --set that would run `rm` if it were pasted unquoted).
touch x
"$bin" evaluate --params params.json --scenario laprotek --set 'name=a b;rm -rf x' \
  --trajectory 'sine:amp=10,freq=0.1' --duration 12 --settle 4 --inverse exact -o "odd run.csv" -q

"$bin" report --params params.json --evaluation none.csv --evaluation smooth.csv --sweep sweep.json -o report -q
set +e
"$bin" report --params params.json --evaluation none.csv --evaluation "odd run.csv" -o mixed 2>mixed.err
rc=$?
set -e
[ $rc = 65 ] || fail "a report of runs on two scenarios exited $rc, expected 65: $(cat mixed.err)"
grep -q " and odd run.csv.metrics.json were made from different scenarios (scenario_hash " mixed.err ||
  fail "the refusal does not name the two files: $(cat mixed.err)"
[ ! -e mixed/report.md ] || fail "a refused report wrote mixed/report.md"
"$bin" report --params params.json --evaluation none.csv --evaluation "odd run.csv" --allow-mixed -o mixed -q
"$bin" report --evaluation "odd run.csv" -o odd -q

"$python" - "$bin" <<'PY'
import json, os, re, shutil, subprocess, sys
made = os.getcwd()
elsewhere = os.path.join(os.path.dirname(made), "elsewhere")
def fail(msg): sys.exit("report_provenance: " + msg)
def blocks(path):
    md = open(path, encoding="utf-8").read()
    return md, re.findall(r"```sh\n(.*?)\n```", md, re.S)
md, cmds = blocks("report/report.md")
# Every input's command is the recorded one, in its folder.
recorded = [c for c in cmds if c.startswith("cd ") and " report " not in c]
if not any(c.startswith("cd ") and " report " in c for c in cmds): fail("the report does not print its own command")
# Rerun in the order the files depend on each other (the report lists them by section).
order = ["simulate", "identify", "evaluate", "sweep"]
recorded.sort(key=lambda c: min((i for i, w in enumerate(order) if " %s " % w in c), default=9))
if len(recorded) < 5:
    fail("expected the recorded commands of params, log, 2 runs and the sweep, got %d:\n%s" % (len(recorded), "\n".join(cmds)))
# The provenance each file records.
for f in ("params.json", "log.csv.meta.json", "none.csv.metrics.json", "sweep.json"):
    p = json.load(open(f))["provenance"]
    if p["cwd"] != made or not p["argv"] or not p["argv"][0].endswith("cablelash"):
        fail("%s: provenance %r" % (f, p))
h = {f: json.load(open(f))["provenance"] for f in ("params.json", "none.csv.metrics.json", "sweep.json", "odd run.csv.metrics.json")}
if not (h["params.json"]["params_hash"] == h["none.csv.metrics.json"]["params_hash"] == h["sweep.json"]["params_hash"] != ""):
    fail("params hashes differ: %r" % h)
if h["none.csv.metrics.json"]["scenario_hash"] != h["sweep.json"]["scenario_hash"] or \
   h["none.csv.metrics.json"]["scenario_hash"] == h["odd run.csv.metrics.json"]["scenario_hash"]:
    fail("scenario hashes: %r" % h)
if h["none.csv.metrics.json"]["bundled_scenario"] != "laprotek" or h["odd run.csv.metrics.json"]["bundled_scenario"] != "":
    fail("bundled scenario: %r" % h)
# The paper's column: beside the bundled scenario's runs, not beside the changed one's.
if "paper max error" not in md: fail("no paper column beside runs on the bundled laprotek scenario")
odd = open("odd/report.md", encoding="utf-8").read()
if "paper max error" in odd: fail("a paper column beside a run on a changed scenario")
mixed, mixed_cmds = blocks("mixed/report.md")
if "source (--allow-mixed)" not in mixed or "scenario a b;rm -rf x" not in mixed.replace("\\", ""):
    fail("the mixed report does not label each row with its source")
# The quoted --set: pasted, it must not run rm.
odd_cmd = [c for c in mixed_cmds if "odd run.csv" in c and " evaluate " in c]
if not odd_cmd or "'name=a b;rm -rf x'" not in odd_cmd[0]:
    fail("the odd run's command is not shell-quoted: %r" % odd_cmd)
recorded.append(odd_cmd[0])
# Rerun every command from another folder; the files must come out the same. The JSON
# documents are compared without their wall-clock times (solver.time_s, wall_time_s,
# execution), which no rerun reproduces.
def strip(doc):
    if isinstance(doc, dict):
        return {k: strip(v) for k, v in doc.items() if k not in ("time_s", "wall_time_s", "execution")}
    if isinstance(doc, list):
        return [strip(v) for v in doc]
    return doc
outputs = ["log.csv", "log.csv.meta.json", "params.json", "none.csv", "none.csv.metrics.json", "smooth.csv",
           "smooth.csv.metrics.json", "sweep.csv", "sweep.json", "odd run.csv", "odd run.csv.metrics.json"]
before = {f: open(f, "rb").read() for f in outputs}
for f in outputs: os.remove(f)
for c in recorded:
    r = subprocess.run(["sh", "-c", c], cwd=elsewhere, capture_output=True, text=True)
    if r.returncode != 0: fail("pasted command failed (%d): %s\n%s" % (r.returncode, c, r.stderr))
if not os.path.exists("x"): fail("a pasted command removed x: the --set was not quoted")
for f in outputs:
    if not os.path.exists(f): fail("%s was not made again by the printed commands" % f)
    now = open(f, "rb").read()
    if f.endswith(".json"):
        a, b = strip(json.loads(before[f])), strip(json.loads(now))
        if a != b: fail("%s differs when made again (beyond wall-clock times)" % f)
        # Everything but those times byte for byte: the same keys in the same order.
        if len(before[f].splitlines()) != len(now.splitlines()): fail("%s: line count differs" % f)
    elif now != before[f]:
        fail("%s differs byte for byte when made again" % f)
print("report_provenance: %d printed commands rerun from %s, %d files the same" % (len(recorded), elsewhere, len(outputs)))
PY
