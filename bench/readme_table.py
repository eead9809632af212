#!/usr/bin/env python3
"""Runs the benchmarks and their peers and rewrites the README's performance table
(between `<!-- bench-table:begin -->` and `<!-- bench-table:end -->`), so that the table
is always what the benchmarks measure here (scripts/bench calls this).

  python3 bench/readme_table.py --build build [--long] [--readme README.md] [--dry-run]

Every row is measured in this run, its peer in the same run (the Python module's rows
where the build has it: CABLELASH_PYTHON=ON), but two: the 20 x 20
cable-plant sweep (~12 min on 2 cores) is measured with --long only, and the closed loop
against python-control (minutes a run; `pip install control`) by bench/sweep_python.py
alone. Rows not measured are kept from the README as they were, and the note under the
table names them and says when and how loaded the machine was for the rest.
"""
import argparse
import datetime
import json
import os
import re
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
BEGIN, END = "<!-- bench-table:begin -->", "<!-- bench-table:end -->"
HEADER = "| what | cablelash | peer, same run | ratio |\n|---|---|---|---|\n"


def gbench(build, name, filt, extra=()):
    """Google Benchmark results of build/bench/NAME (benchmarks matching FILT) by name."""
    out = subprocess.run([os.path.join(build, "bench", name), f"--benchmark_filter={filt}",
                          "--benchmark_format=json", *extra], check=True, capture_output=True, text=True)
    def key(name):  # "PerN/20/iterations:1/real_time" -> "PerN/20"
        return "/".join(p for p in name.split("/") if ":" not in p and p not in ("real_time", "process_time"))
    return {key(b["name"]): b for b in json.loads(out.stdout)["benchmarks"]}


def seconds(b):
    """A benchmark's real time in seconds whatever its unit."""
    scale = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}[b["time_unit"]]
    return b["real_time"] * scale, b["cpu_time"] * scale


def py(script, *args):
    out = subprocess.run([sys.executable, os.path.join(here, script), *args], check=True, capture_output=True,
                         text=True)
    return out.stdout


def row(what, ours, peer, ratio):
    return f"| {what} | {ours} | {peer} | {ratio} |"


def startup_rows(build):
    r = json.loads(py("startup_compare.py", "--build", build).strip().splitlines()[-1])
    c, h, t = r["cablelash"], r["hello"], r["true"]
    peer = f"C++ hello world {h['wall_ms']:.1f} ms wall, {h['cpu_ms']:.1f} ms CPU, {h['libraries']} libraries"
    if "hello_imgcodecs" in r:
        i = r["hello_imgcodecs"]
        peer += (f"; the same linking OpenCV imgcodecs (as cablelash did) {i['wall_ms']:.1f} ms, "
                 f"{i['cpu_ms']:.1f} ms CPU, {i['libraries']} libraries")
    peer += f"; `/bin/true` {t['wall_ms']:.1f} ms"
    return [row("start-up: `cablelash --version` (`bench/startup_compare.py`, medians of 50)",
                f"{c['wall_ms']:.1f} ms wall, {c['cpu_ms']:.1f} ms CPU; {c['libraries']} shared libraries", peer,
                f"{c['cpu_ms'] / h['cpu_ms']:.1f}× hello's CPU (target ≤ 20 ms, ≤ 40 libraries)")]


def plant_rows(build):
    b = gbench(build, "bench_plant", "^(Laprotek60s|PerN/20|PerN/200)/")
    lap = b["Laprotek60s"]
    wall, _ = seconds(lap)
    n20, n200 = b["PerN/20"]["wall_per_sim_s"], b["PerN/200"]["wall_per_sim_s"]
    rows = [row("`laprotek`, 60 s simulated, N = 20 (`bench_plant`)",
                f"{wall:.2f} s, {lap['steps'] / 1e3:.0f}k steps, {lap['rhs_evals'] / 1e3:.0f}k RHS, "
                f"{lap['jac_evals'] / 1e3:.1f}k Jacobians", "target 2 s", ""),
            row("cost per simulated second, N = 200 vs N = 20", f"{n200:.3f} s vs {n20:.3f} s", "",
                f"{n200 / n20:.1f}× (target ≤ 15×)")]
    runs = {}
    for d in ("2", "1"):
        runs[d] = json.loads(py("plant_compare.py", "--build", build, "--duration", d, "--N", "10"))
    two, one = runs["2"], runs["1"]
    rows.append(row("plant vs `scipy.integrate.solve_ivp(BDF)`, same equations, tolerances (`bench/plant_compare.py`, N = 10)",
                    f"2 s simulated: {two['cablelash_wall_s']:.3f} s (integration {two['cablelash_integration_s']:.3f} s); "
                    f"1 s: {one['cablelash_wall_s']:.3f} s",
                    f"{two['scipy_wall_s']:.2f} s; 1 s: {one['scipy_wall_s']:.2f} s; outputs agree within "
                    f"{two['max_output_difference_deg']:.1e}°",
                    f"{two['speedup_process']:.0f}× as a process, {two['speedup_integration']:.0f}× in integration"))
    return rows


def identify_rows(build):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "identify.json")
        py("identify_compare.py", "--build", build, "--json", out)
        r = json.load(open(out))
    p, rd, rls = r["pipeline"], r["reading"], r["rls"]
    return [row(f"reading a 10⁷-row, 3-column, {r['log_mb']:.0f} MB log (`bench/identify_compare.py`)",
                f"{rd['cablelash_mbs']:.0f} MB/s", f"pandas.read_csv {rd['pandas_mbs']:.0f} MB/s; C strtod {rd['strtod_mbs']:.0f} MB/s",
                f"{rd['cablelash_mbs'] / rd['pandas_mbs']:.2f}× pandas"),
            row("whole batch identification of that log (read, gross-outlier check, moving detection, fit; median of 3)",
                f"{p['cablelash_s']:.2f} s, peak RSS {p['cablelash_rss_mib']:.0f} MiB",
                f"pandas + savgol_filter + lstsq {p['python_s']:.2f} s, {p['python_rss_mib']:.0f} MiB; parameters equal to "
                f"{p['parameters_differ']:.1e}", f"{p['speedup']:.1f}× faster (target ≥ 6×, ≤ 350 MiB)"),
            row("RLS updates (10⁸, λ = 0.9999)", f"{rls['updates_per_s'] / 1e6:.0f} M/s",
                f"numpy loop {rls['numpy_per_s'] / 1e3:.0f} k/s", f"{rls['updates_per_s'] / rls['numpy_per_s']:.0f}×")]


def identify_logs_rows(build):
    out = subprocess.run(["bash", os.path.join(here, "identify_logs.sh"), build, os.path.join(root, "..", "shared")],
                         check=True, capture_output=True, text=True).stdout
    m = re.search(r"ten logs \((.*)\): one call ([0-9.]+) s wall, a loop of ten calls ([0-9.]+) s wall", out)
    if not m:
        sys.exit(f"readme_table: bench/identify_logs.sh printed no timing: {out!r}")
    what, one, loop = m.group(1), float(m.group(2)), float(m.group(3))
    return [row(f"ten 30k-row logs ({what}) in one `identify LOG... -o DIR/` (`bench/identify_logs.sh`)",
                f"{one:.2f} s wall, best of 3 (target ≤ 0.5 s)", f"a loop of ten single-log calls: {loop:.2f} s",
                f"{loop / one:.1f}×")]


def sweep_rows(build, long):
    b = gbench(build, "bench_sweep", "^Backlash50x50/")
    one, two = b["Backlash50x50/1"], b["Backlash50x50/2"]
    w1, c1 = seconds(one)
    w2, _ = seconds(two)
    same = "same table" if two.get("same_table_as_1_thread") == 1 else "TABLES DIFFER"
    rows = [row("50 × 50 sweep, backlash plant, 60 s at 1 kHz per run (`bench_sweep`)",
                f"{c1:.1f} s CPU in all ({1e3 * c1 / one['runs']:.1f} ms a run); {w1:.2f} s wall on 1 thread, "
                f"{w2:.2f} s on 2 ({w1 / w2:.2f}×), {same}", "target 5 s wall", "")]
    if long:
        c = gbench(build, "bench_sweep", "^Cable20x20/")["Cable20x20/2"]
        wall, cpu = seconds(c)
        rows.append(row("20 × 20 sweep, cable plant, 60 s per run",
                        f"{cpu:.0f} s CPU ({cpu / c['runs']:.1f} s a run); {wall / 60:.1f} min wall on 2 threads", "", ""))
    return rows


def adaptive_rows(build):
    b = gbench(build, "bench_adaptive", "^(Evaluate|Fixed|Rls|ActuatorFixed/250|ActuatorRls/250)/")
    ms = {k: 1e3 * seconds(v)[1] for k, v in b.items()}
    return [row("adaptive evaluation, polymer, backlash plant, 250 s at 1 kHz (`bench_adaptive`)",
                f"online RLS {ms['Rls']:.1f} ms CPU",
                f"the fixed inverse through the same loop {ms['Fixed']:.1f} ms; `evaluate()` {ms['Evaluate']:.1f} ms",
                f"{ms['Rls'] / ms['Fixed']:.2f}× fixed (target ≤ 2×)"),
            row("the same with an identified actuator (`--actuator`, `bench_adaptive` `ActuatorRls/250`)",
                f"online RLS {ms['ActuatorRls/250']:.1f} ms CPU",
                f"the fixed inverse through the same loop {ms['ActuatorFixed/250']:.1f} ms",
                f"{ms['ActuatorRls/250'] / ms['ActuatorFixed/250']:.2f}× fixed")]


def python_rows(build):
    """The Python module against the C++ and the Python peers (bench/python_compare.py), run
    by the build's own interpreter (the module's ABI); none where the module is not built
    (CABLELASH_PYTHON=OFF): its rows are then kept from the README."""
    package = os.path.join(build, "python", "cablelash")
    interpreter = os.path.join(build, "python-venv", "bin", "python")
    if not os.path.isdir(package) or not any(f.startswith("_cablelash") for f in os.listdir(package)):
        return None
    if not os.access(interpreter, os.X_OK):
        interpreter = sys.executable
    env = dict(os.environ, PYTHONPATH=os.path.join(build, "python"))
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "python.json")
        subprocess.run([interpreter, os.path.join(here, "python_compare.py"), "--build", build, "--json", out],
                       check=True, capture_output=True, text=True, env=env)
        r = json.load(open(out))
    sys.path.insert(0, here)
    import python_compare
    return python_compare.markdown_rows(r)


PYTHON_ROWS = "Python: "  # the rows python_rows makes start so (kept as they were where it makes none)


def write_table(a, text, table, n_rows):
    """The table in place of the README's old one (printed with --dry-run), the README
    replaced whole: a failed write leaves the old one."""
    if a.dry_run:
        print(table)
        return
    before, rest = text.split(BEGIN, 1)
    after = rest.split(END, 1)[1]
    tmp = a.readme + ".partial"
    with open(tmp, "w") as f:
        f.write(before + table + after)
    os.replace(tmp, a.readme)
    print(f"readme_table: {n_rows} rows written to {a.readme}", file=sys.stderr)


def only_steps(a, text, old_rows, steps, load_at_start):
    """--only: the chosen steps measured, each new row in place of the old row of the same
    first cell (a new one after the step's last replaced row, else at the end); the rest
    and the note as they were, the note told which rows are new and how loaded the machine was."""
    wanted = [w.strip() for w in a.only.split(",") if w.strip()]
    names = [n for n, _ in steps]
    for w in wanted:
        if w not in names:
            sys.exit(f"readme_table: --only {w}: not a step ({', '.join(names)})")
    rows = list(old_rows)
    for name, step in steps:
        if name not in wanted:
            continue
        print(f"readme_table: {name} ...", file=sys.stderr, flush=True)
        got = step() or []
        at = None
        for r in got:
            print(r, file=sys.stderr)
            cells = [first_cell(l) for l in rows]
            if first_cell(r) in cells:
                at = cells.index(first_cell(r))
                rows[at] = r
            else:
                at = len(rows) if at is None else at + 1
                rows.insert(at, r)
    block = text.split(BEGIN, 1)[1].split(END, 1)[0]
    note = "\n".join(l for l in block.splitlines() if l.strip() and not l.startswith("|")).strip()
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    load = open("/proc/loadavg").read().split()[:3]
    note += (f" The rows of {', '.join(wanted)} re-measured on {when} (`bench/readme_table.py --only`; load "
             f"average {load_at_start:.2f} at the start, {' / '.join(load)} at the end).")
    table = BEGIN + "\n" + HEADER + "\n".join(rows) + "\n\n" + note + "\n" + END
    write_table(a, text, table, len(rows))


def first_cell(line):
    return line.split("|")[1].strip() if line.startswith("|") else ""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(root, "build"))
    ap.add_argument("--readme", default=os.path.join(root, "README.md"))
    ap.add_argument("--long", action="store_true", help="also the 20 x 20 cable-plant sweep (~12 min)")
    ap.add_argument("--dry-run", action="store_true", help="print the table; leave the README alone")
    ap.add_argument("--only", help="measure only these steps (comma-separated: start-up, plant, identify, "
                                   "identify many logs, sweep, adaptive, python); the other rows and the note "
                                   "are kept, and a sentence for the steps measured is added to the note")
    a = ap.parse_args()
    text = open(a.readme).read()
    if BEGIN not in text or END not in text:
        sys.exit(f"readme_table: {a.readme} has no {BEGIN} ... {END} markers")
    old_rows = [l for l in text.split(BEGIN, 1)[1].split(END, 1)[0].splitlines() if l.startswith("| ")][1:]
    old = {first_cell(l): l for l in old_rows}

    rows, kept = [], []
    load_at_start = float(open("/proc/loadavg").read().split()[0])
    steps = [("start-up", lambda: startup_rows(a.build)), ("plant", lambda: plant_rows(a.build)),
             ("identify", lambda: identify_rows(a.build)),
             ("identify many logs", lambda: identify_logs_rows(a.build)), ("sweep", lambda: sweep_rows(a.build, a.long)),
             ("adaptive", lambda: adaptive_rows(a.build)), ("python", lambda: python_rows(a.build))]
    if a.only:
        return only_steps(a, text, old_rows, steps, load_at_start)
    for name, step in steps:
        print(f"readme_table: {name} ...", file=sys.stderr, flush=True)
        got = step()
        if got is None:  # the Python module is not built here: its rows as they were
            got = [l for w, l in old.items() if w.startswith(PYTHON_ROWS)]
            if got:
                kept.append("the Python rows (the module is not built in this build: scripts/setup --python)")
        rows += got
        for r in got:
            print(r, file=sys.stderr)
        if name == "sweep":  # the long rows, measured or kept, in their place
            for what in ("one closed-loop run, 10 s (`bench/sweep_python.py`)", "20 × 20 sweep, cable plant, 60 s per run"):
                if a.long and what.startswith("20 × 20"):
                    continue
                if what in old:
                    rows.append(old[what])
                    kept.append(what.split(" (")[0] + (" (`bench/sweep_python.py` alone measures it; needs "
                                                       "`pip install control`)" if "closed-loop" in what
                                                       else " (`scripts/bench --long`)"))
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    load = open("/proc/loadavg").read().split()[:3]
    busiest = max(load_at_start, float(load[0]))
    state = ("the machine was shared, so read the ratios, not the seconds" if busiest > 0.75 * os.cpu_count()
             else "nothing else ran")
    note = (f"\nMeasured by `scripts/bench` on {when} on {os.cpu_count()} cores (load average "
            f"{load_at_start:.2f} at the start, {' / '.join(load)} at the end: {state}).")
    if kept:
        note += (" Kept from an earlier run: " + "; ".join(kept) + ".")
    table = BEGIN + "\n" + HEADER + "\n".join(rows) + "\n" + note + "\n" + END
    write_table(a, text, table, len(rows))


if __name__ == "__main__":
    main()
