#!/usr/bin/env python3
"""The Python module against the C++ it wraps, in the same run (python/, issue 19).

  PYTHONPATH=build/python build/python-venv/bin/python bench/python_compare.py --build build [--rows 10000000]

1. identify of an n-row log already in numpy (t, v, u float64): cablelash.identify(t, v, u)
   in one process vs the library call identify_series on the same arrays in another
   (bench/identify_in_memory.cpp), twice: arrays from cablelash.read_log vs read_csv in C++,
   on cablelash_log_make's log; and numpy's own arrays (np.fromfile) vs the raw file read
   into vectors. Both kinds are read in place (identify_series on a LogView of the arrays,
   no copy: `copied` says 0). Wall time of
   the call (median of --repeat) and each
   process's peak RSS (VmHWM: getrusage's ru_maxrss keeps the forked parent's across exec) (the arrays themselves are 24 n bytes in both).
   Beside them, on the numpy arrays in a process of its own: the same batch regression
   written with numpy and scipy (savgol_filter's slope, lstsq; bench/identify_compare.py's
   pipeline without its CSV read). python-control has no backlash identification: no peer.
2. one closed-loop evaluate, 60 s at 1 kHz on the backlash plant: cablelash.evaluate(...)
   in memory (numpy arrays out, no file) and with output= (the command's files) vs the
   `cablelash evaluate` process per run (start-up and its CSV included) and the library's
   own per-run time: run_evaluate in C++ on the same request (bench/evaluate_in_memory.cpp)
   and a one-thread `sweep` of 9 such runs (metrics only); medians of --repeat.
3. the same closed loop (--peer-duration s, default 10) against python-control
   (control.nlsys + input_output_response) and a plain numpy RK4 loop, bench/sweep_python.py's,
   each with the smooth inverse computed in numpy: one run each, the outputs compared.
   Without python-control (`pip install control`) its row says so.
Prints a JSON document and Markdown rows for the README (bench/readme_table.py takes the
JSON: python_rows).
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
PARAMS = REPO / "data" / "params" / "laprotek.json"
EVALUATE = dict(trajectory="sine:amp=10,freq=0.1", duration=60, settle=10, inverse="smooth", zeta=1, omega=50)


def make_log(path, rows):
    """t at 1 kHz, v two sines [deg], u = the backlash (m 1, c_r 0.5, c_l -0.5) + seeded noise."""
    import numpy as np
    import cablelash
    t = np.arange(rows, dtype=np.float64) * 1e-3
    v = 3.0 * np.sin(2 * np.pi * 0.05 * t) + 1.5 * np.sin(2 * np.pi * 0.31 * t)
    doc = json.dumps({"schema_version": 1, "m": 1.0, "c_r": 0.5, "c_l": -0.5})
    u = cablelash._cablelash.model_apply(doc, v, 0.0) + np.random.default_rng(7).normal(0.0, 0.01, rows)
    np.stack([t, v, u]).tofile(path)


PYTHON_SIDE = r"""
import json, sys, time
import numpy as np
import cablelash
rows = int(sys.argv[2])
if sys.argv[1].endswith(".csv"):
    log = cablelash.read_log(sys.argv[1], ["t", "v", "u"])   # the library's buffers
    t, v, u = log["t"], log["v"], log["u"]
else:
    data = np.fromfile(sys.argv[1], dtype=np.float64).reshape(3, rows)
    t, v, u = data[0], data[1], data[2]     # numpy's own memory
start = time.perf_counter()
fit = cablelash.identify(t, v, u)
seconds = time.perf_counter() - start
hwm = next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM:"))
print(json.dumps({"seconds": seconds, "peak_rss_kib": hwm, "copied": fit.arrays_copied,
                  **{k: fit.params[k] for k in ("m", "c_r", "c_l")}}))
"""


NUMPY_SIDE = r"""
import json, sys, time
import numpy as np
from scipy.signal import savgol_filter
rows = int(sys.argv[2])
data = np.fromfile(sys.argv[1], dtype=np.float64).reshape(3, rows)
t, v, u = data[0], data[1], data[2]
start = time.perf_counter()
# bench/identify_compare.py's pipeline: the local-line slope over 25 samples, moving when
# faster than 1 unit/s, runs trimmed by half a window, then u = m v - m c_r (up), - m c_l (down).
window, dt, threshold = 25, t[1] - t[0], 1.0
rate = savgol_filter(u, window, 1, deriv=1, delta=dt)
m = np.where(rate > threshold, 1, np.where(rate < -threshold, -1, 0)).astype(np.int8)
trim = 0.5 * window * dt
change = np.flatnonzero(np.diff(m)) + 1
starts, ends = np.r_[0, change], np.r_[change, len(m)]
run = np.repeat(np.arange(len(starts)), ends - starts)
keep = (t >= t[starts][run] + trim) & (t <= t[ends - 1][run] - trim)
m[~keep] = 0
sel = m != 0
A = np.column_stack([v[sel], (m[sel] > 0).astype(float), (m[sel] < 0).astype(float)])
theta, *_ = np.linalg.lstsq(A, u[sel], rcond=None)
seconds = time.perf_counter() - start
hwm = next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM:"))
print(json.dumps({"seconds": seconds, "peak_rss_kib": hwm, "m": theta[0], "c_r": -theta[1] / theta[0],
                  "c_l": -theta[2] / theta[0]}))
"""


def closed_loop_peers(cablelash, duration):
    """One run of the closed loop by cablelash.evaluate (in memory), the numpy RK4 loop and
    python-control (bench/sweep_python.py's), each with its inverse: seconds and max |u - u_cablelash|."""
    import math
    import numpy as np
    sys.path.insert(0, str(REPO / "bench"))
    try:
        import control  # noqa: F401
        import sweep_python as peers
        have_control = True
    except ImportError:
        import types
        source = (REPO / "bench" / "sweep_python.py").read_text().replace("import control\n", "")
        peers = types.ModuleType("sweep_python")
        exec(compile(source, "sweep_python.py", "exec"), peers.__dict__)
        have_control = False
    p = json.loads(PARAMS.read_text())
    zeta, omega = 1.0, 50.0
    start = time.perf_counter()
    series, _ = cablelash.evaluate(str(PARAMS), trajectory="sine:amp=10,freq=0.1", duration=duration, settle=0,
                                   inverse="smooth", zeta=zeta, omega=omega)
    out = {"duration_s": duration, "cablelash_s": time.perf_counter() - start}
    t = np.arange(int(round(duration * 1000)) + 1) / 1000.0
    u_d = 10.0 * np.sin(2 * math.pi * 0.1 * t)
    m, c_r, c_l = p["m"], p["c_r"] / peers.DEG, p["c_l"] / peers.DEG
    runs = [("numpy_loop", peers.numpy_loop)] + ([("python_control", peers.python_control)] if have_control else [])
    for name, run in runs:
        start = time.perf_counter()
        v = peers.smooth_inverse(t, u_d, m, p["c_r"], p["c_l"], zeta, omega) / peers.DEG
        u = run(t, v, m, c_r, c_l) * peers.DEG
        out[name] = {"seconds": time.perf_counter() - start,
                     "max_deviation_deg": float(np.max(np.abs(u - series["u"])))}
    if not have_control:
        out["python_control"] = None  # not installed: `pip install control`
    return out


def run_json(args, env=None):
    out = subprocess.run(args, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--rows", type=int, default=10_000_000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--peer-duration", type=float, default=10.0,
                    help="closed loop against python-control and numpy [s]; 0: leave out")
    ap.add_argument("--json", help="also write the JSON document here")
    a = ap.parse_args()
    build = pathlib.Path(a.build).resolve()
    peer = build / "bench" / "cablelash_identify_in_memory"
    cli = build / "bin" / "cablelash"
    env = dict(os.environ, PYTHONPATH=str(build / "python"))
    sys.path.insert(0, str(build / "python"))
    import cablelash

    result = {"rows": a.rows, "load_start": os.getloadavg()}
    with tempfile.TemporaryDirectory() as tmp:
        raw = os.path.join(tmp, "log.f64")
        csv = os.path.join(tmp, "log.csv")
        make_log(raw, a.rows)
        subprocess.run([str(build / "bench" / "cablelash_log_make"), csv, str(a.rows)], check=True)
        baseline = run_json([sys.executable, "-c", "import json, numpy, cablelash; print(json.dumps({'peak_rss_kib': "
                             "next(int(l.split()[1]) for l in open('/proc/self/status') if l.startswith('VmHWM:'))}))"],
                            env)
        result["python_import_peak_mib"] = baseline["peak_rss_kib"] / 1024
        result["arrays_mib"] = 24 * a.rows / 2**20
        for name, path in (("read_log", csv), ("numpy", raw)):
            py, cc = [], []
            for _ in range(a.repeat):  # alternating, so both sides see the same load
                py.append(run_json([sys.executable, "-c", PYTHON_SIDE, path, str(a.rows)], env))
                cc.append(run_json([str(peer), path, str(a.rows)]))
            assert all(p[k] == c[k] for p, c in zip(py, cc) for k in ("m", "c_r", "c_l")), (py, cc)
            entry_numpy = None
            if name == "numpy":
                peer_runs = [run_json([sys.executable, "-c", NUMPY_SIDE, path, str(a.rows)], env)
                             for _ in range(a.repeat)]
                entry_numpy = {"seconds": statistics.median(q["seconds"] for q in peer_runs),
                               "peak_mib": max(q["peak_rss_kib"] for q in peer_runs) / 1024,
                               **{k: peer_runs[0][k] for k in ("m", "c_r", "c_l")}}
            result["identify_" + name] = {
                "numpy_scipy": entry_numpy,
                "python_s": statistics.median(p["seconds"] for p in py),
                "cpp_s": statistics.median(c["seconds"] for c in cc),
                "python_peak_mib": max(p["peak_rss_kib"] for p in py) / 1024,
                "cpp_peak_mib": max(c["peak_rss_kib"] for c in cc) / 1024,
                "arrays_copied": py[0]["copied"],
                "params_equal": True}

        os.chdir(tmp)
        py_mem, py_files, cli_eval = [], [], []
        args = [str(cli), "evaluate", "--params", str(PARAMS), "-o", "run.csv", "-q"]
        for k, val in EVALUATE.items():
            args += ["--" + k, str(val)]
        for _ in range(a.repeat + 2):  # alternating, so each sees the same load
            start = time.perf_counter()
            series, metrics = cablelash.evaluate(str(PARAMS), **EVALUATE)
            py_mem.append(time.perf_counter() - start)
            start = time.perf_counter()
            cablelash.evaluate(str(PARAMS), output="py.csv", **EVALUATE)
            py_files.append(time.perf_counter() - start)
            start = time.perf_counter()
            subprocess.run(args, check=True)
            cli_eval.append(time.perf_counter() - start)
        with open("run.csv.metrics.json") as f:
            assert json.load(f)["metrics"] == metrics["metrics"]
        # The library's own time per run: a one-thread sweep of 9 such runs (no baselines).
        sweep = [str(cli), "sweep", "--params", str(PARAMS), "--zeta", "0.5:2:3", "--omega", "10:200:3",
                 "--no-none", "--no-exact", "--zhou-k", "none", "--threads", "1", "-q", "-o", "sweep.csv"]
        for k in ("trajectory", "duration", "settle"):
            sweep += ["--" + k, str(EVALUATE[k])]
        per_run = []
        for _ in range(a.repeat):
            start = time.perf_counter()
            subprocess.run(sweep, check=True)
            per_run.append((time.perf_counter() - start) / 9)
        # The C++ library call on the same request in one process (bench/evaluate_in_memory.cpp),
        # in rounds alternating with Python's calls.
        cpp_eval, py_round = [], []
        peer_eval = build / "bench" / "cablelash_evaluate_in_memory"
        for _ in range(a.repeat):
            for _ in range(5):
                start = time.perf_counter()
                cablelash.evaluate(str(PARAMS), **EVALUATE)
                py_round.append(time.perf_counter() - start)
            cpp_eval.append(run_json([str(peer_eval), str(PARAMS), str(EVALUATE["duration"]), "5"])["median_s"])
        result["evaluate_60s"] = {"python_s": statistics.median(py_mem + py_round),
                                  "cpp_library_s": statistics.median(cpp_eval), "python_files_s": statistics.median(py_files),
                                  "command_s": statistics.median(cli_eval), "library_per_run_s": statistics.median(per_run),
                                  "samples": len(series["t"])}
        if a.peer_duration > 0:
            result["closed_loop_peers"] = closed_loop_peers(cablelash, a.peer_duration)
        os.chdir(REPO)
    result["load_end"] = os.getloadavg()
    print(json.dumps(result, indent=2))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=2)
    for line in markdown_rows(result):
        print(line)


def markdown_rows(result):
    """The README's rows of this benchmark (bench/readme_table.py's python_rows)."""
    rows = []
    n = f"{result['rows']:.0e}".replace("e+0", "e")
    for name, what in (("read_log", "from `read_log`, read in place"), ("numpy", "numpy's own, read in place")):
        i = result["identify_" + name]
        peer = (f"identify_series in C++ {i['cpp_s']:.3f} s, {i['cpp_peak_mib']:.0f} MiB (arrays "
                f"{result['arrays_mib']:.0f} MiB; Python's import {result['python_import_peak_mib']:.0f} MiB)")
        ratio = f"{i['python_s'] / i['cpp_s']:.2f}× time, +{i['python_peak_mib'] - i['cpp_peak_mib']:.0f} MiB"
        if i.get("numpy_scipy"):
            q = i["numpy_scipy"]
            peer += (f"; numpy + scipy regression {q['seconds']:.3f} s, {q['peak_mib']:.0f} MiB (m {q['m']:.4g}, "
                     f"c_r {q['c_r']:.4g}, c_l {q['c_l']:.4g}); python-control: no identification")
            ratio += f"; {q['seconds'] / i['python_s']:.1f}× numpy's time"
        rows.append(f"| Python: identify of a {n}-row log in numpy, arrays {what} (`bench/python_compare.py`) "
                    f"| cablelash.identify {i['python_s']:.3f} s, peak RSS {i['python_peak_mib']:.0f} MiB | {peer} | {ratio} |")
    e = result["evaluate_60s"]
    rows.append(f"| Python: one 60 s closed-loop evaluate at 1 kHz, backlash plant (`bench/python_compare.py`) "
                f"| cablelash.evaluate in memory {e['python_s'] * 1e3:.1f} ms; with output= {e['python_files_s'] * 1e3:.1f} ms "
                f"| run_evaluate in C++ on the same request {e['cpp_library_s'] * 1e3:.1f} ms; the `cablelash evaluate` "
                f"process (start-up, its CSV) {e['command_s'] * 1e3:.1f} ms; a one-thread sweep's run (metrics only) "
                f"{e['library_per_run_s'] * 1e3:.1f} ms "
                f"| {e['python_s'] / e['cpp_library_s']:.2f}× the C++ call, {e['python_s'] / e['command_s']:.2f}× the "
                f"command; with files {e['python_files_s'] / e['command_s']:.2f}× |")
    c = result.get("closed_loop_peers")
    if c:
        nl = c["numpy_loop"]
        peer = f"numpy RK4 loop {nl['seconds']:.2f} s"
        fastest = nl["seconds"]
        if c.get("python_control"):
            pc = c["python_control"]
            peer += f", python-control `input_output_response` {pc['seconds']:.1f} s"
            worst = max(nl["max_deviation_deg"], pc["max_deviation_deg"])
        else:
            peer += ", python-control not installed (`pip install control`)"
            worst = nl["max_deviation_deg"]
        rows.append(f"| Python: the same closed loop, {c['duration_s']:g} s, against Python peers (`bench/python_compare.py`) "
                    f"| cablelash.evaluate {c['cablelash_s'] * 1e3:.1f} ms | {peer}; outputs within {worst:.1e}° "
                    f"| {fastest / c['cablelash_s']:.0f}× the faster |")
    return rows

if __name__ == "__main__":
    main()
