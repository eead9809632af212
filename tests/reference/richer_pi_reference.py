#!/usr/bin/env python3
"""Reference check of docs/models.md "What the LSTM captures that the PI misses" (issue 25):
the leave-one-log-out figures of the joint PI, of the joint rate PI and of the PI with input
creep (lags) on the catheter logs, computed in numpy/scipy independently of cablelash, and
the conclusion drawn from them.

Independent of the tool: the plays are built row by row, the joint fit is scipy's BVLS on the
per-log centred design matrix (not Lawson-Hanson on normal equations), the input period and
the causal tracked offset are this folder's own code (catheter_common.py). Conventions taken
over, because they define the numbers: ten thresholds r_i = i R / 20 over the fitted logs'
input range, the plays at rest at each log's first input for the fit, the held-out log
simulated from its first output at the fitted logs' mean offset (PiModel::start), the input
period from its minima, the window [t_k - W, t_k) of past samples, scored from t_0 + W.

Checks (each failure printed, exit 1):
1. this code's joint PI against `validate --leave-one-out --model pi --offset track`, per log;
2. the PI with input creep (u = PI[v] + sum_j c_j LP_tau_j[v], tau 0.3, 1, 3, 10 s) against
   the figures documented, and the conclusion: a mean >= 15 % below the tool's joint PI, no
   log worse than the tool's PI, a mean below the tool's rate PI, an instantaneous slope > 0
   on every log (its exact inverse);
3. the PI with input creep as a recursion (creep_pi.py) equals the study's regression path,
   and its inverse is exact: on the data_1_3 fold it recovers the logged input from the
   model's output, and the model after the inverse of data_1_3's measured angle is that angle;
4. this code's rate PI at the tool's rate gain against the tool's data_1_5 fold, and the
   rate PI with its gain chosen by an inner leave-one-log-out against the documented figures
   and against the tool's `validate --leave-one-out --model pi:rate` (which chooses it so).

Usage: richer_pi_reference.py CABLELASH SHARED_DIR SCRATCH_DIR [--quick]  (--quick: 1 and 2)
Exit 0 pass, 1 fail, 77 (skip) when numpy/scipy or the shared logs are missing.
"""
import json
import os
import subprocess
import sys

try:
    import importlib
    import numpy as np
    importlib.import_module("scipy.optimize")  # catheter_common's lsq_linear
except ImportError as e:
    print(f"skipped: {e} (the reference needs numpy and scipy)")
    sys.exit(77)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from catheter_common import LOGS, read_logs  # noqa: E402
import creep_pi  # noqa: E402
from richer_study import ClassicalPI, CreepPI, Fold, RatePI, model_start, run_loo  # noqa: E402

# [deg] The tool and this code solve the same strictly convex least squares (normal equations
# and Lawson-Hanson there, BVLS on the design here), each with its own period finder, window
# and start: measured within 1e-12 deg on every log; 1e-6 leaves room for the two solvers'
# stopping rules and still fails a threshold, an offset or a window one sample off (each
# moves the rms by > 1e-4 deg).
TOL_TOOL = 1e-6
# [deg] The documented figures (docs/models.md), rounded there to 1e-3.
CREEP = [0.339, 0.267, 0.239, 0.316, 0.425]
RATE_LOO = [0.384, 0.362, 0.360, 0.374, 0.408]
TOL_DOC = 1.5e-3
# [deg] The same with the gain refined between the grid's points (refined_rate_loo), and the
# tool's joint rate PI left out one log at a time (its gain chosen by a leave-one-log-out
# within the other logs, a grid then golden section) against them: the two searches stop at
# slightly different gains of a flat criterion, and the tool's slope is over the log's mean
# period (at the tool's own gains this code is within 0.001 deg of it on every fold).
RATE_REFINED = [0.369, 0.348, 0.345, 0.371, 0.399]
TOL_RATE_LOO = 0.003
# [deg] This code's rate PI at the tool's own rate gain on the data_1_5 fold: the rate's
# slope window is in samples of each log's mean period here too, but this code's slope uses
# the log's own (jittered) times: measured 0.0031 deg apart.
TOL_RATE_TOOL = 0.006


def inner_mean(logs, m, fit_ids, h):
    """The mean inner leave-one-log-out rms of the rate PI at gain h over the logs fit_ids
    (each fitted on the others, scored as the outer fold is)."""
    fold = Fold(logs, {})  # a cache per gain: the refined gains are each used once
    s = []
    for j in fit_ids:
        r, th, d, npl = fold.fit(m, [i for i in fit_ids if i != j], h)
        s.append(fold.score(m, j, h, r, th, d, npl)[0])
    return float(np.mean(s))


def refined_rate_loo(logs, coarse):
    """The rate PI with its gain chosen by the inner leave-one-log-out on a continuum: the
    study's grid choice (coarse, run_loo's) refined by scipy's bounded Brent search between
    the best grid point's neighbours, as the tool refines its grid's (by golden section)."""
    from scipy.optimize import minimize_scalar
    m = RatePI()
    out = []
    for held, c in enumerate(coarse):
        fit_ids = [i for i in range(len(logs)) if i != held]
        k = m.grid.index(c["h"])
        lo, hi = m.grid[max(k - 1, 0)], m.grid[min(k + 1, len(m.grid) - 1)]
        res = minimize_scalar(lambda h: inner_mean(logs, m, fit_ids, h), bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-3})
        h = float(res.x)
        fold = Fold(logs, {})
        r, th, d, npl = fold.fit(m, fit_ids, h)
        out.append(dict(log=LOGS[held], rms=fold.score(m, held, h, r, th, d, npl)[0], h=h, inner=float(res.fun)))
    return out


def tool_loo(tool, paths, model, out):
    cols = ["--input-col", "Tendon Disp.", "--output-col", "Angle x", "--input-units", "mm"]
    subprocess.run([tool, "validate", "--leave-one-out", *paths, *cols, "--model", model, "--offset", "track",
                    "-o", out, "--quiet"], check=True)
    return [e["rms"] for e in json.load(open(out))["leave_one_out"]["logs"]]


def main():
    tool, shared, scratch = sys.argv[1:4]
    quick = "--quick" in sys.argv
    shared = os.environ.get("CABLELASH_SHARED_DIR") or shared  # the run-time setting first (tests/shared_data.hpp)
    logs, missing = read_logs(shared)
    if logs is None:
        print("skipped: not present: " + ", ".join(missing) + " (the shared data folder)")
        sys.exit(77)
    paths = [os.path.join(shared, "data", "tendon-catheter", n + ".csv") for n in LOGS]
    os.makedirs(scratch, exist_ok=True)
    ok = True

    def fail(msg):
        nonlocal ok
        print("FAIL " + msg)
        ok = False

    pi_tool = tool_loo(tool, paths, "pi", os.path.join(scratch, "loo_pi.json"))
    rate_tool = tool_loo(tool, paths, "pi:rate", os.path.join(scratch, "loo_rate.json"))
    cache = {}
    pi = run_loo(logs, ClassicalPI(), cache)
    creep = run_loo(logs, CreepPI((0.3, 1.0, 3.0, 10.0)), cache)
    print("log        pi tool   pi numpy  |diff|    rate pi tool  pi+input creep  min slope [deg/mm]")
    for i, n in enumerate(LOGS):
        a, b, c = pi_tool[i], pi[i]["rms"], creep[i]["rms"]
        print(f"{n}  {a:.6f}  {b:.6f}  {abs(a - b):.1e}   {rate_tool[i]:.6f}      {c:.6f}        "
              f"{creep[i]['slope_min']:.3f}")
        if abs(a - b) > TOL_TOOL:
            fail(f"{n}: the tool's joint PI {a} and this code's {b} differ by more than {TOL_TOOL} deg")
        if abs(c - CREEP[i]) > TOL_DOC:
            fail(f"{n}: the PI with input creep leaves {c:.4f} deg, documented {CREEP[i]}")
        if c >= pi_tool[i]:
            fail(f"{n}: the PI with input creep ({c:.4f}) is not below the PI ({pi_tool[i]:.4f})")
        if creep[i]["slope_min"] <= 0:
            fail(f"{n}: the PI with input creep has a slope {creep[i]['slope_min']} <= 0: no exact inverse")
    m_pi, m_creep = float(np.mean(pi_tool)), float(np.mean([c["rms"] for c in creep]))
    print(f"mean: pi {m_pi:.4f}, rate pi {np.mean(rate_tool):.4f}, pi + input creep {m_creep:.4f} "
          f"({100 * (1 - m_creep / m_pi):.0f} % below the pi)")
    if m_creep > 0.85 * m_pi:
        fail(f"the PI with input creep's mean {m_creep:.4f} is not 15 % below the PI's {m_pi:.4f}")
    # Against the rate PI with its gain by leave-one-log-out: below in the mean (on data_1_5,
    # the fastest log, the rate PI is the better, docs/models.md).
    if m_creep >= float(np.mean(rate_tool)):
        fail(f"the PI with input creep's mean {m_creep:.4f} is not below the rate PI's {np.mean(rate_tool):.4f}")

    # The kept model as a compensator runs it: the recursion and its exact inverse.
    taus = (0.3, 1.0, 3.0, 10.0)
    fold = Fold(logs, cache)
    cm = CreepPI(taus)
    r, th, d, npl = fold.fit(cm, [0, 1, 3, 4], None)
    t, v, u = logs[2]
    w, c = th[:npl], th[npl:]
    y_study = fold.score(cm, 2, None, r, th, d, npl)[2]
    z0 = model_start(v[0], u[0], w, r, d + c.sum() * v[0])  # the study's start: lags at rest at v_0
    x0 = np.full(len(taus), v[0])
    y = creep_pi.forward(t, v, r, w, taus, c, d, z0, x0)
    back = creep_pi.inverse(t, y, r, w, taus, c, d, z0, x0)
    ud = u - u.mean() + y.mean()
    y2 = creep_pi.forward(t, creep_pi.inverse(t, ud, r, w, taus, c, d, z0, x0), r, w, taus, c, d, z0, x0)
    e1, e2, e3 = np.max(np.abs(y - y_study)), np.max(np.abs(back - v)), np.max(np.abs(y2 - ud))
    print(f"PI with input creep, data_1_3 fold: recursion - regression path {e1:.1e} deg, "
          f"inverse of its output - the logged input {e2:.1e} mm, model(inverse(measured)) - measured {e3:.1e} deg")
    # 1e-9: both paths and the inverse are exact arithmetic on the same numbers (rounding
    # ~1e-13 over 11,604 samples); a lag or a play one sample off is > 1e-3.
    if max(e1, e3) > 1e-9 or e2 > 1e-9:
        fail("the PI with input creep's recursion or its inverse is not exact (above, > 1e-9)")

    if not quick:
        # The rate PI: this code's at the tool's own gain reproduces the tool's fold; the
        # gain chosen by leave-one-log-out within the four logs generalises better.
        out = os.path.join(scratch, "fits5") + "/"
        subprocess.run([tool, "identify", *paths[:4], "--input-col", "Tendon Disp.", "--output-col", "Angle x",
                        "--input-units", "mm", "--model", "pi:rate", "--joint", "-o", out, "--quiet"], check=True)
        doc = json.load(open(os.path.join(out, "joint.params.json")))
        h = doc["rate_gain"] / doc["rate_scale"] * RatePI.SCALE
        fold = Fold(logs, cache)
        m = RatePI()
        r, th, d, npl = fold.fit(m, [0, 1, 2, 3], h)
        got = fold.score(m, 4, h, r, th, d, npl)[0]
        print(f"rate pi at the tool's gain ({doc['rate_gain']:.4f} / {doc['rate_scale']:.4f} mm/s), "
              f"data_1_5 held out: {got:.4f}, the tool {rate_tool[4]:.4f}")
        if abs(got - rate_tool[4]) > TOL_RATE_TOOL:
            fail(f"this code's rate PI {got} and the tool's {rate_tool[4]} differ by more than {TOL_RATE_TOOL}")
        rate = run_loo(logs, RatePI(), cache)
        print("rate pi, gain by inner leave-one-log-out: " + " ".join(f"{x['rms']:.4f}" for x in rate) +
              f", beta/s {[x['h'] / RatePI.SCALE for x in rate]} per mm/s")
        for i, n in enumerate(LOGS):
            if abs(rate[i]["rms"] - RATE_LOO[i]) > TOL_DOC:
                fail(f"{n}: the rate PI with its gain by leave-one-log-out leaves {rate[i]['rms']:.4f}, "
                     f"documented {RATE_LOO[i]}")
        fine = refined_rate_loo(logs, rate)
        print("rate pi, gain by inner leave-one-log-out refined: " + " ".join(f"{x['rms']:.4f}" for x in fine) +
              f" (mean {np.mean([x['rms'] for x in fine]):.4f}), beta/s "
              f"{[round(x['h'] / RatePI.SCALE, 4) for x in fine]} per mm/s; the tool: "
              + " ".join(f"{x:.4f}" for x in rate_tool) + f" (mean {np.mean(rate_tool):.4f})")
        for i, n in enumerate(LOGS):
            if abs(fine[i]["rms"] - RATE_REFINED[i]) > TOL_DOC:
                fail(f"{n}: the rate PI with its gain refined leaves {fine[i]['rms']:.4f}, "
                     f"documented {RATE_REFINED[i]}")
            if abs(rate_tool[i] - fine[i]["rms"]) > TOL_RATE_LOO:
                fail(f"{n}: the tool's joint rate PI leaves {rate_tool[i]:.4f}, this code's (gain by "
                     f"leave-one-log-out, refined) {fine[i]['rms']:.4f}: more than {TOL_RATE_LOO} apart")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
