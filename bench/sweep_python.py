#!/usr/bin/env python3
"""The backlash-plant closed loop in Python, as a user would write it, against cablelash.

    bench/sweep_python.py CABLELASH PARAMS_JSON [--duration S] [--points N]

Same loop as `cablelash evaluate --plant backlash` (laprotek's actuator and cable load,
the identified backlash, the desired 10 deg / 0.1 Hz sine at 1 kHz, smooth inverse):
  * python-control: control.nlsys + control.input_output_response (scipy RK45, rtol 1e-8),
    the play as a state that moves with the motor on a band edge;
  * a plain numpy loop: RK4, 4 steps per sample, the play clamped at each stage.
For each (zeta, omega) it checks that the outputs u agree with cablelash's within 0.01 deg
and times one run of each. cablelash's time per run comes from a one-thread `sweep` of
the same runs (many runs, so process start-up does not count)."""
import argparse
import csv
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy.linalg
import control

DEG = 180.0 / math.pi

# laprotek's actuator (data/scenarios/laprotek.json) and its cable load estimate
# (cable_load_estimate: J_o (r_m/r_o)^2 + 2 rho L r_m^2, 2 r_m T0 mu Phi).
J_M, B_M, TAU_MAX, KP, KI, KD = 3e-4, 1e-4, 0.3, 30.0, 1000.0, 0.05
J_LOAD = 5e-5 + 2 * 2.1e-3 * 1.25 * 0.01 ** 2
TAU_C = 2 * 0.01 * 20.0 * 0.077 * 3 * math.pi


def smooth_inverse(t, u_d, m, c_r, c_l, zeta, omega):
    """v = u_d/m + F(s) u_s, u_s = c_r up, c_l down, held when still; exact ZOH filter."""
    d = np.diff(u_d, prepend=u_d[0])
    d[0] = u_d[1] - u_d[0]
    first = np.flatnonzero(d != 0)
    held = 0.5 * (c_r + c_l) if first.size == 0 else (c_r if d[first[0]] > 0 else c_l)
    u_s = np.empty_like(u_d)
    for k, dk in enumerate(d):
        held = c_r if dk > 0 else (c_l if dk < 0 else held)
        u_s[k] = held
    a = np.array([[0.0, 1.0], [-omega ** 2, -2 * zeta * omega]])
    phi = scipy.linalg.expm(a * (t[1] - t[0]))
    y = np.empty_like(u_s)
    x = np.array([u_s[0], 0.0])
    y[0] = x[0]
    for k in range(1, len(t)):
        eq = np.array([u_s[k - 1], 0.0])
        x = eq + phi @ (x - eq)
        y[k] = x[0]
    return u_d / m + y


def numpy_loop(t, v, m, c_r, c_l, steps=4):
    """RK4 with the play clamped at each stage, the command linear between samples."""
    k_load = TAU_C / (0.5 * (c_r - c_l))
    mid = 0.5 * (c_r + c_l)
    inv_j = 1.0 / (J_M + J_LOAD)
    th = om = integ = 0.0
    s = min(max(0.0, -c_r), -c_l)
    u = np.empty_like(v)

    def f(c, r, th, om, integ, s):
        tau = min(max(KP * (c - th) + KI * integ + KD * (r - om), -TAU_MAX), TAU_MAX)
        sp = min(max(s, th - c_r), th - c_l)
        return om, (tau - B_M * om - k_load * (th - sp - mid)) * inv_j, c - th

    for k in range(len(t)):
        u[k] = m * s
        if k + 1 == len(t):
            break
        span = t[k + 1] - t[k]
        r = (v[k + 1] - v[k]) / span
        h = span / steps
        for i in range(steps):
            c0 = v[k] + r * i * h
            a1 = f(c0, r, th, om, integ, s)
            a2 = f(c0 + r * h / 2, r, th + h / 2 * a1[0], om + h / 2 * a1[1], integ + h / 2 * a1[2], s)
            a3 = f(c0 + r * h / 2, r, th + h / 2 * a2[0], om + h / 2 * a2[1], integ + h / 2 * a2[2], s)
            a4 = f(c0 + r * h, r, th + h * a3[0], om + h * a3[1], integ + h * a3[2], s)
            th += h / 6 * (a1[0] + 2 * a2[0] + 2 * a3[0] + a4[0])
            om += h / 6 * (a1[1] + 2 * a2[1] + 2 * a3[1] + a4[1])
            integ += h / 6 * (a1[2] + 2 * a2[2] + 2 * a3[2] + a4[2])
            s = min(max(s, th - c_r), th - c_l)
    return u


def python_control(t, v, m, c_r, c_l):
    """control.nlsys with states [theta, omega, I, s]; input v (interpolated linearly)."""
    k_load = TAU_C / (0.5 * (c_r - c_l))
    mid = 0.5 * (c_r + c_l)
    inv_j = 1.0 / (J_M + J_LOAD)
    dt = t[1] - t[0]
    slopes = np.append(np.diff(v) / dt, 0.0)

    def update(tt, x, u, params):
        th, om, integ, s = x
        r = slopes[min(int(tt / dt), len(slopes) - 1)]
        tau = min(max(KP * (u[0] - th) + KI * integ + KD * (r - om), -TAU_MAX), TAU_MAX)
        ds = om if ((th - s - c_r >= 0 and om > 0) or (th - s - c_l <= 0 and om < 0)) else 0.0
        return [om, (tau - B_M * om - k_load * (th - s - mid)) * inv_j, u[0] - th, ds]

    sys_ = control.nlsys(update, lambda tt, x, u, p: [m * x[3]], inputs=1, outputs=1, states=4)
    s0 = min(max(0.0, -c_r), -c_l)
    res = control.input_output_response(sys_, t, v, X0=[0, 0, 0, s0], t_eval=t,
                                        solve_ivp_kwargs={"rtol": 1e-8, "atol": 1e-10, "max_step": dt})
    return np.asarray(res.outputs).ravel()


def cablelash_series(exe, params, duration, zeta, omega, folder):
    out = Path(folder) / f"cl-{zeta}-{omega}.csv"
    subprocess.run([exe, "evaluate", "--params", params, "--trajectory", "sine:amp=10,freq=0.1",
                    "--duration", str(duration), "--settle", "0", "--inverse", "smooth", "--zeta", str(zeta),
                    "--omega", str(omega), "-q", "-o", str(out)], check=True)
    rows = [line for line in out.read_text().splitlines() if not line.startswith("#")]
    return np.array([float(r["u"]) for r in csv.DictReader(rows)])


def cablelash_per_run(exe, params, duration, folder):
    n = 10  # 10 x 10 grid + 3 baselines, one thread
    out = Path(folder) / "timing.csv"
    start = time.perf_counter()
    subprocess.run([exe, "sweep", "--params", params, "--trajectory", "sine:amp=10,freq=0.1", "--duration",
                    str(duration), "--settle", "0", "--zeta", f"0.3:3:{n}", "--omega", f"5:500:{n}", "--spacing",
                    "log", "--threads", "1", "-q", "-o", str(out)], check=True)
    return (time.perf_counter() - start) / (n * n + 3)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cablelash")
    ap.add_argument("params")
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--points", type=int, default=3)
    a = ap.parse_args()
    p = json.loads(Path(a.params).read_text())
    m, c_r, c_l = p["m"], p["c_r"] / DEG, p["c_l"] / DEG
    t = np.arange(int(round(a.duration * 1000)) + 1) / 1000.0
    u_d = 10.0 * np.sin(2 * math.pi * 0.1 * t)
    points = [(1.0, 50.0), (0.7, 30.0), (2.0, 150.0), (0.5, 80.0)][: a.points]
    worst = {"python-control": 0.0, "numpy loop": 0.0}
    times = {"python-control": [], "numpy loop": []}
    with tempfile.TemporaryDirectory() as folder:
        per_run = cablelash_per_run(a.cablelash, a.params, a.duration, folder)
        print(f"{a.duration:g} s at 1 kHz per run; cablelash {per_run * 1e3:.2f} ms per run (1-thread sweep)")
        for zeta, omega in points:
            ref = cablelash_series(a.cablelash, a.params, a.duration, zeta, omega, folder)
            v = smooth_inverse(t, u_d, m, p["c_r"], p["c_l"], zeta, omega) / DEG
            for name, run in (("numpy loop", numpy_loop), ("python-control", python_control)):
                start = time.perf_counter()
                u = run(t, v, m, c_r, c_l) * DEG
                times[name].append(time.perf_counter() - start)
                dev = float(np.max(np.abs(u - ref)))
                worst[name] = max(worst[name], dev)
                print(f"  zeta {zeta:g}, omega {omega:g}: {name:15s} {times[name][-1]:8.2f} s, "
                      f"max |u - u_cablelash| = {dev:.2e} deg")
    ok = True
    for name in times:
        mean = sum(times[name]) / len(times[name])
        print(f"{name:15s}: {mean:.2f} s per run, cablelash {mean / per_run:.0f}x faster; "
              f"worst deviation {worst[name]:.2e} deg")
        ok &= worst[name] <= 0.01
    fastest = min(sum(v) / len(v) for v in times.values())
    print(f"cablelash vs the faster Python: {fastest / per_run:.0f}x (target >= 200x); agreement "
          f"{'within' if ok else 'NOT within'} 0.01 deg")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
