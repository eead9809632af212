#!/usr/bin/env bash
# provenance_files.sh CABLELASH SCRATCH PYTHON: the files of compensate, evaluate (series,
# metrics, RLS estimates), identify (RLS trace, windowed table), identify-actuator and
# merge (table, summary), validate (scores, cycles, --cross matrix) each record their provenance, and its hashes are the right ones:
# params_hash and scenario_hash recomputed here, FNV-1a 64 of the compact sorted JSON of
# the params' values and of the scenario, by a few lines of Python of our own.
set -euo pipefail
bin=$1 scratch=$2 python=${3:-python3}
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch"
"$bin" simulate --scenario laprotek --duration 12 --rate 100 -o log.csv --meta log.csv.meta.json -q
"$bin" identify log.csv --input-col motor --output-col output -o params.json -q
"$bin" identify log.csv --input-col motor --output-col output --method rls --trace rls.csv -o rls.json -q
"$bin" identify log.csv --input-col motor --output-col output --method windowed --window 4 --trace windows.csv \
  -o windowed.json -q 2>/dev/null
"$bin" identify-actuator log.csv -o actuator.json -q
"$bin" compensate --params params.json --trajectory sine:amp=5,freq=0.5 --duration 2 --rate 100 -o command.csv -q
"$bin" evaluate --params params.json --scenario laprotek --trajectory sine:amp=10,freq=0.1 --duration 3 --settle 1 \
  --adaptive rls --estimates estimates.csv -o run.csv --metrics run.json -q
loop=(--params params.json --scenario laprotek --trajectory sine:amp=10,freq=0.1 --duration 3 --settle 1
  --zeta 0.5:1:2 --omega 10:20:2 --zhou-k none --threads 1)
"$bin" sweep "${loop[@]}" --shard 0/2 -o s0.csv -q
"$bin" sweep "${loop[@]}" --shard 1/2 -o s1.csv -q
"$bin" merge s0.csv s1.csv -o merged.csv --summary merged.json -q
"$bin" validate --params params.json log.csv --input-col motor --output-col output -o validation.json \
  --table cycles.csv -q
cp log.csv log2.csv
"$bin" validate --cross log.csv log2.csv --input-col motor --output-col output -o cross.json --table cross.csv -q

"$python" - <<'PY'
import json, sys

def fnv1a64(data: bytes) -> str:
    h = 14695981039346656037
    for b in data:
        h = ((h ^ b) * 1099511628211) % (1 << 64)
    return "%016x" % h

def compact(doc) -> bytes:
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=False).encode()

def params_hash(path):
    p = json.load(open(path))
    return fnv1a64(compact({"model": "backlash", "m": p["m"], "c_r": p["c_r"], "c_l": p["c_l"],
                            "input": p["units"]["input"], "output": p["units"]["output"]}))

def csv_provenance(path):
    for line in open(path):
        if not line.startswith("#"):
            break
        if line.startswith("# provenance: "):
            return json.loads(line[len("# provenance: "):])
    sys.exit(f"provenance_files: {path} records no '# provenance:' line")

def json_provenance(path):
    doc = json.load(open(path))
    if "provenance" not in doc:
        sys.exit(f"provenance_files: {path} records no provenance")
    return doc["provenance"]

scenario = json.load(open("log.csv.meta.json"))["scenario"]
laprotek = fnv1a64(compact(scenario))
made = params_hash("params.json")
failures = []
def expect(path, prov, params, scen, command):
    if prov.get("params_hash") != params:
        failures.append(f"{path}: params_hash {prov.get('params_hash')!r}, expected {params!r}")
    if prov.get("scenario_hash") != scen:
        failures.append(f"{path}: scenario_hash {prov.get('scenario_hash')!r}, expected {scen!r}")
    if command and (prov.get("argv", [None, None])[1:2] != [command] or not prov.get("cwd")):
        failures.append(f"{path}: argv/cwd do not record `{command}`: {prov.get('argv')!r}")

expect("log.csv.meta.json", json_provenance("log.csv.meta.json"), "", laprotek, "simulate")
expect("rls.csv", csv_provenance("rls.csv"), params_hash("rls.json"), laprotek, "identify")
expect("rls.json", json_provenance("rls.json"), params_hash("rls.json"), laprotek, "identify")
expect("windows.csv", csv_provenance("windows.csv"), params_hash("windowed.json"), laprotek, "identify")
expect("actuator.json", json_provenance("actuator.json"), "", laprotek, "identify-actuator")
expect("command.csv", csv_provenance("command.csv"), made, "", "compensate")
for f in ("run.csv", "estimates.csv"):
    expect(f, csv_provenance(f), made, laprotek, "evaluate")
expect("run.json", json_provenance("run.json"), made, laprotek, "evaluate")
# The sweep table's head has the hashes only (shards and merge are the same bytes).
expect("merged.csv", csv_provenance("merged.csv"), made, laprotek, None)
expect("merged.json", json_provenance("merged.json"), made, laprotek, "merge")
# validate scores a params file (its hash); --cross fits its own (none given).
for f, prov in (("validation.json", json_provenance("validation.json")), ("cycles.csv", csv_provenance("cycles.csv"))):
    expect(f, prov, made, "", "validate")
for f, prov in (("cross.json", json_provenance("cross.json")), ("cross.csv", csv_provenance("cross.csv"))):
    expect(f, prov, "", "", "validate")
if failures:
    sys.exit("provenance_files:\n  " + "\n  ".join(failures))
print("provenance_files: every file records its params and scenario")
PY
