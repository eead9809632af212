#!/usr/bin/env python3
"""Runs the identification benchmarks beside their peers, on the same file, in the same run,
and prints each result as a ratio.

  python3 bench/identify_compare.py --build build-ident [--rows 10000000] [--log /tmp/cablelash_bench_log.csv]

1. reading:   read_csv (bench_csv_reader) vs pandas.read_csv and a C fread+strtod reader, MB/s
2. pipeline:  `cablelash identify` (read, moving detection, Ceres fit, JSON) vs the same pipeline
              in Python: pandas + scipy.signal.savgol_filter + numpy.linalg.lstsq; wall time,
              peak RSS of each (separate processes), and the parameters compared
3. RLS:       Rls3 updates/s (bench_rls, 1e8 updates) vs a plain numpy RLS loop

Timings are medians of --repeat runs (default 3); the pipeline's two sides alternate. The
reading figures are wall time (read_csv is parallel).

The moving detection is pinned on both sides (window 25 samples, threshold 1.0 deg/s, runs
trimmed by half a window) so the two pipelines classify the same samples.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time

WINDOW_SAMPLES = 25
DT = 1e-3
THRESHOLD = 1.0


def python_pipeline(path):
    import numpy as np
    import pandas as pd
    from scipy.signal import savgol_filter

    df = pd.read_csv(path)
    t = df["t"].to_numpy()
    v = df["v"].to_numpy()
    u = df["u"].to_numpy()
    # Uniform sampling: the local-line slope over 25 samples is the Savitzky-Golay derivative.
    rate = savgol_filter(u, WINDOW_SAMPLES, 1, deriv=1, delta=DT)
    m = np.where(rate > THRESHOLD, 1, np.where(rate < -THRESHOLD, -1, 0)).astype(np.int8)
    # Trim each run of equal motion by half a window at both ends.
    trim = 0.5 * WINDOW_SAMPLES * DT
    change = np.flatnonzero(np.diff(m)) + 1
    starts = np.r_[0, change]
    ends = np.r_[change, len(m)]
    run = np.repeat(np.arange(len(starts)), ends - starts)
    keep = (t >= t[starts][run] + trim) & (t <= t[ends - 1][run] - trim)
    m[~keep] = 0
    sel = m != 0
    A = np.column_stack([v[sel], (m[sel] > 0).astype(float), (m[sel] < 0).astype(float)])
    theta, *_ = np.linalg.lstsq(A, u[sel], rcond=None)
    return {"m": theta[0], "c_r": -theta[1] / theta[0], "c_l": -theta[2] / theta[0]}


def numpy_rls(n):
    import numpy as np

    rng = np.random.default_rng(1)
    v = rng.uniform(-20, 20, n)
    theta = np.array([1.0, 0.0, 0.0])
    P = 1e4 * np.eye(3)
    lam = 0.9999
    t0 = time.perf_counter()
    for k in range(n):
        up = (k // 4096) % 2 == 0
        phi = np.array([v[k], 1.0 if up else 0.0, 0.0 if up else 1.0])
        y = 0.8 * v[k] + (-1.2 if up else 0.8)
        g = P @ phi
        den = lam + phi @ g
        theta = theta + g * ((y - phi @ theta) / den)
        P = (P - np.outer(g, g) / den) / lam
        P = 0.5 * (P + P.T)
    return n / (time.perf_counter() - t0)


def peak_rss_of(cmd):
    """Runs cmd, returns (wall seconds, peak RSS MiB, stdout)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    t0 = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    # ru_maxrss of children is the max over all children so far: run the big ones first.
    return wall, max(after, before) / 1024.0, out


def run_bench(binary, extra=(), repetitions=1):
    args = [binary, "--benchmark_format=json", *extra]
    if repetitions > 1:
        args += [f"--benchmark_repetitions={repetitions}", "--benchmark_report_aggregates_only=true"]
    out = subprocess.run(args, check=True, capture_output=True, text=True, env=dict(os.environ))
    # Names carry suffixes such as "/min_time:2.000": key by the part before the first '/';
    # with repetitions, keep the medians.
    res = {}
    for b in json.loads(out.stdout)["benchmarks"]:
        if repetitions > 1 and b.get("aggregate_name") != "median":
            continue
        res[b["name"].split("/")[0]] = b
    return res


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build-ident")
    ap.add_argument("--rows", type=int, default=10_000_000)
    ap.add_argument("--log", default="/tmp/cablelash_bench_log.csv")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each side; medians are reported")
    ap.add_argument("--json", help="also write the figures to this JSON file (scripts/bench)")
    ap.add_argument("--peer-pipeline", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.peer_pipeline:
        t0 = time.perf_counter()
        p = python_pipeline(a.peer_pipeline)
        p["time_s"] = time.perf_counter() - t0
        print(json.dumps(p))
        return
    bindir = os.path.join(a.build, "bench")
    if not os.path.exists(a.log):
        subprocess.run([os.path.join(bindir, "cablelash_log_make"), a.log, str(a.rows)], check=True)
    mb = os.path.getsize(a.log) / 1e6
    os.environ["BENCH_LOG"] = a.log
    print(f"log: {a.log}, {mb:.0f} MB")

    # 2. pipeline (first: peak RSS of children is a running maximum)
    cli = os.path.join(a.build, "bin", "cablelash")
    cmd = [cli, "identify", a.log, "--input-col", "v", "--output-col", "u", "--time-col", "t",
           "--moving-window", str(WINDOW_SAMPLES * DT), "--moving-threshold", str(THRESHOLD), "-q",
           "-o", "/tmp/cablelash_bench_params.json"]
    # The two sides alternate, so load from other work falls on both alike.
    cpp_walls, py_walls, py_insides = [], [], []
    for i in range(a.repeat):
        w, rss, _ = peak_rss_of(cmd)
        cpp_walls.append(w)
        if i == 0:
            cpp_rss = rss  # (later ones would read the Python peak: the maximum is running)
        w, py_rss, out = peak_rss_of([sys.executable, __file__, "--peer-pipeline", a.log])
        py_walls.append(w)
        py = json.loads(out.stdout)
        py_insides.append(py["time_s"])
    with open("/tmp/cablelash_bench_params.json") as f:
        cpp = json.load(f)
    cpp_wall, py_wall = median(cpp_walls), median(py_walls)
    py["time_s"] = median(py_insides)
    worst = max(abs(cpp[k] - py[k]) / abs(py[k]) for k in ("m", "c_r", "c_l"))
    print(f"pipeline ({a.rows} rows, median of {a.repeat}): cablelash {cpp_wall:.2f} s, peak {cpp_rss:.0f} MiB; "
          f"python {py_wall:.2f} s (inside: {py['time_s']:.2f} s), peak {py_rss:.0f} MiB; "
          f"speed-up {py_wall / cpp_wall:.1f}x; parameters differ by {worst:.1e} relative")
    print(f"  cablelash m={cpp['m']:.9g} c_r={cpp['c_r']:.9g} c_l={cpp['c_l']:.9g}")
    print(f"  python    m={py['m']:.9g} c_r={py['c_r']:.9g} c_l={py['c_l']:.9g}")

    # 1. reading
    import pandas as pd
    times = []
    for _ in range(max(3, a.repeat)):
        t0 = time.perf_counter()
        pd.read_csv(a.log)
        times.append(time.perf_counter() - t0)
    pandas_mbs = mb / median(times)
    b = run_bench(os.path.join(bindir, "bench_csv_reader"), repetitions=a.repeat)
    ours = b["BM_read_csv"]["bytes_per_second"] / 1e6
    strtod = b["BM_strtod"]["bytes_per_second"] / 1e6
    print(f"reading: read_csv {ours:.0f} MB/s, pandas {pandas_mbs:.0f} MB/s, C strtod {strtod:.0f} MB/s; "
          f"{ours / pandas_mbs:.2f}x pandas, {ours / strtod:.2f}x strtod")

    # 3. RLS
    r = run_bench(os.path.join(bindir, "bench_rls"))["BM_rls_updates"]
    np_rate = numpy_rls(200_000)
    print(f"rls: {r['updates_per_s'] / 1e6:.0f} M updates/s (P SPD and finite after 1e8: "
          f"{bool(r['spd_and_finite'])}), numpy loop {np_rate / 1e3:.0f} k updates/s; "
          f"{r['updates_per_s'] / np_rate:.0f}x")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"rows": a.rows, "log_mb": mb, "repeat": a.repeat,
                       "pipeline": {"cablelash_s": cpp_wall, "cablelash_rss_mib": cpp_rss, "python_s": py_wall,
                                    "python_rss_mib": py_rss, "speedup": py_wall / cpp_wall,
                                    "parameters_differ": worst},
                       "reading": {"cablelash_mbs": ours, "pandas_mbs": pandas_mbs, "strtod_mbs": strtod},
                       "rls": {"updates_per_s": r["updates_per_s"], "numpy_per_s": np_rate,
                               "spd_and_finite": bool(r["spd_and_finite"])}}, f, indent=1)


if __name__ == "__main__":
    main()
