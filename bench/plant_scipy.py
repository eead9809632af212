#!/usr/bin/env python3
"""The cable plant of docs/plant.md in scipy's BDF, for comparison with `cablelash simulate`.

Same equations, parameters (read from the scenario JSON) and tolerances (rtol, and atol
times the same state scales). Prints wall time, steps and the output angle; with --log,
compares against a `cablelash simulate --truth` log (its output_true column).

  python3 bench/plant_scipy.py data/scenarios/laprotek.json --duration 1 --log log.csv
Smooth-Coulomb friction, elastic cables (no LuGre, no Maxwell arms) only.
"""
import argparse, json, time
import numpy as np
from scipy.integrate import solve_ivp

ap = argparse.ArgumentParser()
ap.add_argument("scenario")
ap.add_argument("--duration", type=float, default=1.0)
ap.add_argument("--amp", type=float, default=10.0, help="sine command amplitude [deg]")
ap.add_argument("--freq", type=float, default=0.1, help="sine command frequency [Hz]")
ap.add_argument("--N", type=int, default=None)
ap.add_argument("--log", help="cablelash --truth log to compare with")
a = ap.parse_args()
sc = json.load(open(a.scenario))
p = dict(sc["plant"]); s = sc.get("solver", {})
if a.N: p["N"] = a.N
N = p["N"]; n_int = N - 1
ke = p["EA"] * N / p["L"]; mn = p["rho"] * p["L"] / (N - 1)
ce = 2 * p["zeta_c"] * np.sqrt(ke * mn); dphi = p["Phi"] / (N - 1)
amp = np.radians(a.amp); w = 2 * np.pi * a.freq
sign = np.array([1.0, -1.0])

def softplus(x, e):
    return np.where(x > 0, x + e * np.log1p(np.exp(-np.abs(x) / e)), e * np.log1p(np.exp(-np.abs(x) / e)))

def rhs(t, y):
    thm, om, I = y[0], y[1], y[2]
    nodes = y[3:3 + 4 * n_int].reshape(n_int, 4)  # xA, vA, xB, vB per node
    tho, oo = y[-2], y[-1]
    x = np.empty((N + 1, 2)); v = np.empty((N + 1, 2))
    x[0] = sign * p["r_m"] * thm; v[0] = sign * p["r_m"] * om
    x[N] = sign * p["r_o"] * tho; v[N] = sign * p["r_o"] * oo
    x[1:N, 0], v[1:N, 0], x[1:N, 1], v[1:N, 1] = nodes[:, 0], nodes[:, 1], nodes[:, 2], nodes[:, 3]
    T = softplus(p["T0"] + ke * (x[:-1] - x[1:]) + ce * (v[:-1] - v[1:]), p["eps_T"])  # (N, 2)
    cmd, rate = amp * np.sin(w * t), amp * w * np.cos(w * t)
    u = p["Kp"] * (cmd - thm) + p["Ki"] * I + p["Kd"] * (rate - om)
    tau = np.clip(u, -p["tau_max"], p["tau_max"])
    dy = np.empty_like(y)
    dy[0] = om; dy[2] = cmd - thm
    dy[1] = (tau - p["b_m"] * om - p["r_m"] * (T[0, 0] - T[0, 1])) / p["J_m"]
    normal = 0.5 * (T[:-1] + T[1:]) * dphi
    vi = v[1:N]
    acc = (T[:-1] - T[1:] - p["mu"] * normal * np.tanh(vi / p["v_s"])) / mn
    d = dy[3:3 + 4 * n_int].reshape(n_int, 4)
    d[:, 0], d[:, 1], d[:, 2], d[:, 3] = vi[:, 0], acc[:, 0], vi[:, 1], acc[:, 1]
    dy[-2] = oo
    dy[-1] = (p["r_o"] * (T[-1, 0] - T[-1, 1]) - p["b_o"] * oo - p["k_L"] * tho) / p["J_o"]
    return dy

n = 5 + 4 * n_int
scale = np.ones(n)
scale[3:3 + 4 * n_int].reshape(n_int, 4)[:, [0, 2]] = p["r_m"]  # positions on r_m, the rest on 1
atol = s.get("atol", 1e-7) * scale
t_eval = np.linspace(0, a.duration, int(round(a.duration * 100)) + 1)
t0 = time.perf_counter()
sol = solve_ivp(rhs, (0, a.duration), np.zeros(n), method="BDF", rtol=s.get("rtol", 1e-6),
                atol=atol, t_eval=t_eval)
wall = time.perf_counter() - t0
out_deg = np.degrees(sol.y[-2])
print(json.dumps({"status": sol.status, "N": N, "duration_s": a.duration, "wall_s": wall,
                  "wall_per_simulated_s": wall / a.duration, "rhs_evals": int(sol.nfev),
                  "jac_evals": int(sol.njev), "lu": int(sol.nlu),
                  "output_deg_end": float(out_deg[-1])}))
if a.log:
    import pandas as pd
    d = pd.read_csv(a.log, comment="#")
    ref = np.interp(t_eval, d.t.values, d.output_true.values)
    print(json.dumps({"max_abs_diff_deg": float(np.abs(ref - out_deg).max())}))
