#!/usr/bin/env bash
# sweep_adaptive.sh CABLELASH SCRATCH PLOT [PYTHON]: `sweep --adaptive rls` with λ a third
# axis (2 ζ × 2 ω × 2 λ). Each grid row equals `evaluate --adaptive rls` on its point, each
# baseline `evaluate` of the fixed inverse; the table is the same bytes on 1 and 2 threads
# and as the merge of 3 Slurm-style shards; with PLOT=1 the heatmap and the report render
# it (each cell its best λ, said in the caption).
set -euo pipefail
bin=$1 scratch=$2 plot=${3:-0} python=${4:-python3}
src=${CABLELASH_SOURCE_DIR:?}
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch"
common=(--params "$src/data/params/laprotek.json" --scenario laprotek --trajectory 'sine:amp=10,freq=0.25'
        --duration 8 --settle 4)
adaptive=(--adaptive rls --initial-guess 1,0,0 --update-rate 20)
"$bin" sweep "${common[@]}" "${adaptive[@]}" --forgetting 0.999,0.9999 --zeta 0.7:1.4:2 --omega 30:90:2 \
  --zhou-k 1 --threads 1 -o one.csv --summary one.json -q
"$bin" sweep "${common[@]}" "${adaptive[@]}" --forgetting 0.999,0.9999 --zeta 0.7:1.4:2 --omega 30:90:2 \
  --zhou-k 1 --threads 2 -o two.csv -q
cmp one.csv two.csv
for id in 0 1 2; do
  SLURM_ARRAY_TASK_ID=$id SLURM_ARRAY_TASK_COUNT=3 "$bin" sweep "${common[@]}" "${adaptive[@]}" \
    --forgetting 0.999,0.9999 --zeta 0.7:1.4:2 --omega 30:90:2 --zhou-k 1 -o shard-$id.csv -q
done
"$bin" merge shard-2.csv shard-0.csv shard-1.csv -o merged.csv -q
cmp one.csv merged.csv

# The reference: one `evaluate` per row.
"$python" - "$bin" "${common[@]}" <<'PY'
import csv, json, subprocess, sys
bin, common = sys.argv[1], sys.argv[2:]
rows = list(csv.DictReader(l for l in open("one.csv") if not l.startswith("#")))
assert len(rows) == 3 + 8, len(rows)
for r in rows:
    cmd = [bin, "evaluate", *common, "-o", "run.csv", "--metrics", "-", "-q", "--inverse", r["inverse"]]
    if r["inverse"] == "zhou":
        cmd += ["--k", r["zhou_k_s_per_deg"]]
    if r["inverse"] == "smooth":
        cmd += ["--zeta", r["zeta"], "--omega", r["omega_rad_s"], "--adaptive", "rls", "--initial-guess", "1,0,0",
                "--update-rate", "20", "--forgetting", r["lambda"]]
    m = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    for key in ("max_error_deg", "rms_error_deg", "peak_torque_Nm"):
        if float(r[key]) != m["metrics"][key]:
            sys.exit("run %s %s: sweep %s, evaluate %r" % (r["run"], key, r[key], m["metrics"][key]))
    if r["inverse"] == "smooth":
        st = m["adaptive"]["stats"]
        for col, got in (("accepted", st["accepted"]), ("held_warmup", st["held"]["warmup"]),
                         ("rls_updates", st["rls_updates"]), ("offered", st["offered"])):
            if int(r[col]) != got:
                sys.exit("run %s %s: sweep %s, evaluate %r" % (r["run"], col, r[col], got))
        if float(r["final_c_r_deg"]) != st["final_estimate_deg"]["c_r"]:
            sys.exit("run %s final c_r: sweep %s, evaluate %r" % (r["run"], r["final_c_r_deg"], st["final_estimate_deg"]["c_r"]))
    elif r["accepted"] != "":
        sys.exit("baseline run %s has RLS counts" % r["run"])
s = json.load(open("one.json"))
smooth = [r for r in rows if r["inverse"] == "smooth"]
best = min(smooth, key=lambda r: (float(r["max_error_deg"]), int(r["run"])))
if s["best"]["run"] != int(best["run"]) or s["best"]["lambda"] != float(best["lambda"]):
    sys.exit("best: summary run %s, table run %s" % (s["best"]["run"], best["run"]))
if s["grid"]["lambda"] != [0.999, 0.9999] or len(s["best_per_lambda"]) != 2:
    sys.exit("summary grid / best_per_lambda: %s" % s["grid"])
print("11 rows equal evaluate's; best run", best["run"], "lambda", best["lambda"])
PY

if [ "$plot" = 1 ]; then
  "$bin" plot heatmap one.csv -o heat.png -q
  test -s heat.png
  "$bin" report --sweep one.json -o report -q
  grep -q "online RLS with 2 forgetting factors λ (each ζ/ω cell of the figure: its best λ)" report/report.md
  # The recorded command line as typed: its flags in the order given.
  grep -q -- "--adaptive rls --initial-guess 1,0,0 --update-rate 20 --forgetting 0.999,0.9999" report/report.md
  grep -q "RLS λ" report/report.md
fi
