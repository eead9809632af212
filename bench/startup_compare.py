#!/usr/bin/env python3
"""Start-up of the executable against peers, in one run (issue 17, "Start-up").

  python3 bench/startup_compare.py --build build [--runs 50]

Runs `cablelash --version`, a C++ hello world (bench/startup_hello.cpp, the C++ runtime
only), the same linking OpenCV's imgcodecs (what cablelash linked before libpng) and
/bin/true, interleaved so that load from other work falls on each alike, and
prints the median wall time of each, the CPU time (user + system, less sensitive to a
busy machine), the ratios, and the shared libraries each loads (ldd). JSON on the last line.
"""
import argparse
import json
import os
import subprocess
import time


def run_once(cmd):
    """Wall seconds and CPU seconds (user + system) of one run."""
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{cmd[0]} exited with {os.waitstatus_to_exitcode(status)}")
    return wall, usage.ru_utime + usage.ru_stime


def libraries(path):
    out = subprocess.run(["ldd", path], capture_output=True, text=True, check=True).stdout
    return len([l for l in out.splitlines() if l.strip()])


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--runs", type=int, default=50)
    a = ap.parse_args()
    progs = {
        "cablelash": [os.path.join(a.build, "bin", "cablelash"), "--version"],
        "hello": [os.path.join(a.build, "bench", "startup_hello")],
        "true": ["/bin/true"],
    }
    imgcodecs = os.path.join(a.build, "bench", "startup_hello_imgcodecs")
    if os.path.exists(imgcodecs):
        progs["hello_imgcodecs"] = [imgcodecs]
    for cmd in progs.values():  # warm the page cache
        run_once(cmd)
    walls = {k: [] for k in progs}
    cpus = {k: [] for k in progs}
    for _ in range(a.runs):
        for k, cmd in progs.items():
            w, c = run_once(cmd)
            walls[k].append(w)
            cpus[k].append(c)
    res = {k: {"wall_ms": 1e3 * median(walls[k]), "cpu_ms": 1e3 * median(cpus[k]),
               "libraries": libraries(progs[k][0])} for k in progs}
    for k, r in res.items():
        print(f"{k:10s} median wall {r['wall_ms']:6.1f} ms, cpu {r['cpu_ms']:6.1f} ms, {r['libraries']} shared libraries")
    c, h = res["cablelash"], res["hello"]
    print(f"cablelash --version: {c['wall_ms'] / h['wall_ms']:.1f}x the C++ hello world's wall time "
          f"({c['wall_ms'] - h['wall_ms']:.1f} ms more), median of {a.runs}")
    print(json.dumps({"runs": a.runs, **res}))


if __name__ == "__main__":
    main()
