#!/usr/bin/env python3
"""The Python module against the C++ it wraps, in the same run (python/, issue 19).

  PYTHONPATH=build/python build/python-venv/bin/python bench/python_compare.py --build build [--rows 10000000]

1. identify of an n-row log already in numpy (t, v, u float64): cablelash.identify(t, v, u)
   in one process vs the library call identify_series on the same arrays in another
   (bench/identify_in_memory.cpp), twice: arrays from cablelash.read_log (the library's
   buffers, lent to the call) vs read_csv in C++, on cablelash_log_make's log; and numpy's
   own arrays (np.fromfile, copied once) vs the raw file read into vectors. Wall time of
   the call (median of --repeat) and each
   process's peak RSS (VmHWM: getrusage's ru_maxrss keeps the forked parent's across exec) (the arrays themselves are 24 n bytes in both).
2. one closed-loop evaluate, 60 s at 1 kHz on the backlash plant: cablelash.evaluate(...)
   (in-process; series CSV written and read back into numpy) vs the `cablelash evaluate`
   process per run (start-up included); medians of --repeat.
Prints a JSON document and Markdown rows for the README.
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


def run_json(args, env=None):
    out = subprocess.run(args, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--rows", type=int, default=10_000_000)
    ap.add_argument("--repeat", type=int, default=3)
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
            result["identify_" + name] = {
                "python_s": statistics.median(p["seconds"] for p in py),
                "cpp_s": statistics.median(c["seconds"] for c in cc),
                "python_peak_mib": max(p["peak_rss_kib"] for p in py) / 1024,
                "cpp_peak_mib": max(c["peak_rss_kib"] for c in cc) / 1024,
                "arrays_copied": py[0]["copied"],
                "params_equal": True}

        os.chdir(tmp)
        py_eval, cli_eval = [], []
        args = [str(cli), "evaluate", "--params", str(PARAMS), "-o", "run.csv", "-q"]
        for k, val in EVALUATE.items():
            args += ["--" + k, str(val)]
        for _ in range(a.repeat + 2):
            start = time.perf_counter()
            series, metrics = cablelash.evaluate(str(PARAMS), **EVALUATE)
            py_eval.append(time.perf_counter() - start)
            start = time.perf_counter()
            subprocess.run(args, check=True)
            cli_eval.append(time.perf_counter() - start)
        with open("run.csv.metrics.json") as f:
            assert json.load(f)["metrics"] == metrics["metrics"]
        result["evaluate_60s"] = {"python_s": statistics.median(py_eval), "command_s": statistics.median(cli_eval),
                                  "samples": len(series["t"])}
    result["load_end"] = os.getloadavg()
    print(json.dumps(result, indent=2))
    e = result["evaluate_60s"]
    for name, what in (("read_log", "from `read_log`, lent"), ("numpy", "numpy's own, copied once")):
        i = result["identify_" + name]
        print(f"| identify of a {a.rows:.0e}-row log in numpy, arrays {what} (`bench/python_compare.py`) "
              f"| cablelash.identify {i['python_s']:.3f} s, peak RSS {i['python_peak_mib']:.0f} MiB "
              f"| identify_series in C++ {i['cpp_s']:.3f} s, {i['cpp_peak_mib']:.0f} MiB "
              f"(arrays {result['arrays_mib']:.0f} MiB; Python's import {result['python_import_peak_mib']:.0f} MiB) "
              f"| {i['python_s'] / i['cpp_s']:.2f}× time, +{i['python_peak_mib'] - i['cpp_peak_mib']:.0f} MiB |")
    print(f"| one 60 s closed-loop evaluate, backlash plant | cablelash.evaluate {e['python_s'] * 1e3:.1f} ms "
          f"| `cablelash evaluate` process {e['command_s'] * 1e3:.1f} ms | {e['python_s'] / e['command_s']:.2f}× |")


if __name__ == "__main__":
    main()
