#!/usr/bin/env python3
"""cablelash's plant against scipy's BDF on the same equations, in one run.

Runs `cablelash simulate --truth` and bench/plant_scipy.py on the same scenario, command,
N and tolerances, then prints both wall times per simulated second, their ratio and the
largest difference of the output angle (cablelash's output_true against scipy's).

  python3 bench/plant_compare.py --build build --duration 2 --N 10
"""
import argparse, json, os, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--scenario", default=os.path.join(root, "data", "scenarios", "laprotek.json"))
ap.add_argument("--duration", type=float, default=2.0, help="simulated time [s]")
ap.add_argument("--N", type=int, default=10, help="elements per cable")
a = ap.parse_args()

with tempfile.TemporaryDirectory() as tmp:
    log = os.path.join(tmp, "log.csv")
    cmd = [os.path.join(a.build, "bin", "cablelash"), "simulate", "--scenario", a.scenario,
           "--trajectory", "sine:amp=10,freq=0.1", "--duration", str(a.duration), "--rate", "100",
           "--set", f"plant.N={a.N}", "--truth", "-q", "-o", log]
    start = time.perf_counter()
    subprocess.run(cmd, check=True)
    ours_wall = time.perf_counter() - start
    meta = json.load(open(log + ".meta.json"))
    peer = subprocess.run([sys.executable, os.path.join(here, "plant_scipy.py"), a.scenario,
                           "--duration", str(a.duration), "--amp", "10", "--freq", "0.1",
                           "--N", str(a.N), "--log", log], check=True, capture_output=True, text=True)
    lines = [json.loads(l) for l in peer.stdout.splitlines() if l.startswith("{")]
    scipy_run = lines[0]
    diff = lines[-1].get("max_abs_diff_deg")
    print(json.dumps({
        "N": a.N, "duration_s": a.duration,
        "cablelash_wall_s": ours_wall, "cablelash_integration_s": meta["wall_time_s"],
        "cablelash_statistics": meta["solver"]["statistics"],
        "scipy_wall_s": scipy_run["wall_s"], "scipy_status": scipy_run["status"],
        "speedup_process": scipy_run["wall_s"] / ours_wall,
        "speedup_integration": scipy_run["wall_s"] / meta["wall_time_s"],
        "max_output_difference_deg": diff}, indent=1, default=str))
