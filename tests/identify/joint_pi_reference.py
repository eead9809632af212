#!/usr/bin/env python3
"""Independent reference for `cablelash validate --leave-one-out --model pi --offset track`
and `identify --joint --model pi` on the catheter logs (issue 25, item 4's done-when test).

Computed another way than the tool: the play regressors are built row by row in numpy, the
weights are scipy's NNLS on the (per-log centred) design matrix itself, not Lawson-Hanson on
normal equations (the tool's nnls.hpp); each log's offset is its mean residual; the track
offset is a cumulative-sum window. The tool's only conventions taken over are the ones that
define the numbers: ten thresholds r_i = i * range / 20 over the fitted logs' input range,
the plays at rest at each log's first input for the fit, the simulation of a scored log from
its first output (PiModel::start: z_i = v0 + s r_i, s in [-1, 1]), the input period from its
minima (validate's input_cycles), the window [t_k - W, t_k) of past samples.

Usage: joint_pi_reference.py CABLELASH SHARED_DIR SCRATCH_DIR
Exit 0 when the tool agrees and the bounds hold, 1 when not, 77 (skip) when numpy/scipy or
the shared logs are missing.
"""
import json
import os
import subprocess
import sys

try:
    import numpy as np
    from scipy.optimize import nnls
except ImportError as e:  # the test skips: no reference without them
    print(f"skipped: {e} (the reference needs numpy and scipy)")
    sys.exit(77)

LOGS = [f"data_1_{i}" for i in range(1, 6)]
# The issue's independent figures [deg] (ten plays, NNLS, per-log offsets, track scored
# from the second cycle): not the same scoring start as ours (after the first window), so
# they are shown beside ours, and only the issue's bounds are asserted on them.
ISSUE = [0.51, 0.49, 0.52, 0.57, 0.64]
BOUND_EACH, BOUND_MEAN = 0.65, 0.57
# Agreement with the tool [deg]: both solve the same strictly convex least squares (the
# plays' design has full column rank here), so the weights agree to the solvers' rounding:
# the tool forms normal equations, which square the design's condition number (about 1e3
# here, so 1e6 * 1e-16 relative, ~1e-10 deg in the rms); 1e-6 deg leaves four orders of
# magnitude for the stopping rules of the two NNLS and still fails any real difference
# (a threshold, an offset or a window one sample off moves the rms by > 1e-4 deg).
TOL = 1e-6
K = 10


def read(path):
    d = np.genfromtxt(path, delimiter=",", skip_header=1, usecols=(0, 1, 6))
    return d[:, 0], d[:, 1], d[:, 2]


def plays(v, r, z0):
    """Each play's output over v from the state z0 (one row per sample)."""
    z = np.array(z0, dtype=float)
    out = np.empty((len(v), len(r)))
    for k, x in enumerate(v):
        z = np.minimum(np.maximum(z, x - r), x + r)
        out[k] = z
    return out


def fit(logs):
    """Ten plays' weights (>= 0) shared, an offset per log; returns r, w, offsets."""
    vall = np.concatenate([v for _, v, _ in logs])
    r = np.arange(K) * (vall.max() - vall.min()) / (2 * K)
    As, us = [], []
    for _, v, u in logs:
        A = plays(v, r, np.full(K, v[0]))
        As.append(A - A.mean(axis=0))
        us.append(u - u.mean())
    w, _ = nnls(np.vstack(As), np.concatenate(us), maxiter=10000)
    offsets = [float(u.mean() - plays(v, r, np.full(K, v[0])).mean(axis=0) @ w) for _, v, u in logs]
    return r, w, offsets


def simulate(r, w, d, v, u0):
    """PiModel::start then the plays: the output from the log's first output."""
    swr = float(w @ r)
    s = 0.0 if swr <= 0 else float(np.clip((u0 - d - w.sum() * v[0]) / swr, -1.0, 1.0))
    return plays(v, r, v[0] + s * r) @ w + d


def period(t, v):
    """The input's dominant period from its minima (a reversal of a tenth of the amplitude)."""
    def q(p):
        x = np.sort(v)
        return x[int(np.floor(p * (len(x) - 1) + 0.5))]
    lo, hi = q(0.01), q(0.99)
    h = 0.1 * 0.5 * (hi - lo)
    minima, seeking_max, ext, at = [], True, v[0], t[0]
    for k in range(1, len(v)):
        if seeking_max:
            if v[k] > ext:
                ext, at = v[k], t[k]
            elif v[k] < ext - h:
                seeking_max, ext, at = False, v[k], t[k]
        else:
            if v[k] < ext:
                ext, at = v[k], t[k]
            elif v[k] > ext + h:
                minima.append(at)
                seeking_max, ext, at = True, v[k], t[k]
    return (minima[-1] - minima[0]) / (len(minima) - 1)


def track_rms(t, y, u, W):
    res = u - y
    c = np.concatenate([[0.0], np.cumsum(res)])
    lo = np.searchsorted(t, t - W, side="left")  # first j with t_j >= t_k - W
    hi = np.arange(len(t))                       # j < k
    lo = np.minimum(lo, hi - 1)
    start = max(1, int(np.searchsorted(t, t[0] + W, side="left")))
    k = np.arange(start, len(t))
    o = (c[hi[k]] - c[lo[k]]) / (hi[k] - lo[k])
    e = y[k] + o - u[k]
    return float(np.sqrt(np.mean(e * e))), float(e.mean())


def main():
    tool, shared, scratch = sys.argv[1:4]
    shared = os.environ.get("CABLELASH_SHARED_DIR") or shared  # the run-time setting first (tests/shared_data.hpp)
    folder = os.path.join(shared, "data", "tendon-catheter")
    paths = [os.path.join(folder, n + ".csv") for n in LOGS]
    for p in paths:
        if not os.path.exists(p):
            print(f"skipped: {p} not present (the shared data folder)")
            sys.exit(77)
    logs = [read(p) for p in paths]
    ok = True

    # Leave one log out, the offset tracked.
    ref = []
    for i in range(len(logs)):
        others = [l for j, l in enumerate(logs) if j != i]
        r, w, offs = fit(others)
        t, v, u = logs[i]
        y = simulate(r, w, float(np.mean(offs)), v, u[0])
        ref.append(track_rms(t, y, u, period(t, v))[0])
    os.makedirs(scratch, exist_ok=True)
    out = os.path.join(scratch, "loo.json")
    cols = ["--input-col", "Tendon Disp.", "--output-col", "Angle x", "--input-units", "mm"]
    subprocess.run([tool, "validate", "--leave-one-out", *paths, *cols, "--model", "pi", "--offset", "track", "-o", out,
                    "--quiet"], check=True)
    got = [e["rms"] for e in json.load(open(out))["leave_one_out"]["logs"]]
    print("log        tool      reference  issue")
    for n, g, e, s in zip(LOGS, got, ref, ISSUE):
        print(f"{n}  {g:.6f}  {e:.6f}   {s:.2f}   |diff| {abs(g - e):.2e}")
        if abs(g - e) > TOL:
            print(f"FAIL {n}: the tool's {g} and the reference's {e} differ by more than {TOL} deg")
            ok = False
        if g > BOUND_EACH:
            print(f"FAIL {n}: {g} deg is above the issue's {BOUND_EACH} deg")
            ok = False
    mean = float(np.mean(got))
    print(f"mean {mean:.4f} (reference {np.mean(ref):.4f}, issue {np.mean(ISSUE):.4f}), bound {BOUND_MEAN}")
    if mean > BOUND_MEAN:
        print(f"FAIL: the mean {mean} deg is above the issue's {BOUND_MEAN} deg")
        ok = False

    # The joint fit of all five: one file, its offsets the reference's.
    fits = os.path.join(scratch, "fits") + "/"
    subprocess.run([tool, "identify", *paths, *cols, "--model", "pi", "--joint", "-o", fits, "--quiet"], check=True)
    doc = json.load(open(os.path.join(fits, "joint.params.json")))
    offs_tool = [e["offset"] for e in doc["offsets"]["per_log"]]
    _, _, offs_ref = fit(logs)
    for n, a, b in zip(LOGS, offs_tool, offs_ref):
        print(f"offset {n}: tool {a:.6f} reference {b:.6f} deg")
        if abs(a - b) > 1e-5:  # an intercept: the weights' rounding times the mean regressor (~6 mm)
            print(f"FAIL {n}: offsets differ by more than 1e-5 deg")
            ok = False
    # The rest-angle drift measured in the logs themselves: the output at the input's
    # minimum of each cycle after the first (the five runs share one input, so the k-th
    # minima lie within 0.06 mm of each other, where the loop's slope is the linear
    # term's ~0.4 deg/mm: < 0.03 deg), averaged over the cycles every log has.
    bottoms = []
    for t, v, u in logs:
        P = period(t, v)
        b = []
        for c in np.arange(t[0] + 1.5 * P, t[-1] - 0.5 * P, P):
            a, e = np.searchsorted(t, [c, c + P])
            b.append(u[a + int(np.argmin(v[a:e]))])
        bottoms.append(b)
        cycles = min(len(b) for b in bottoms)
    drift = np.array([np.mean(b[:cycles]) for b in bottoms])
    drift -= drift.mean()
    offs = np.array(offs_tool) - np.mean(offs_tool)
    print(f"rest-angle drift measured at the input's minima ({cycles} cycles): " +
          ", ".join(f"{x:+.3f}" for x in drift) + f" deg (span {np.ptp(drift):.3f})")
    print("the joint file's offsets about their mean:     " + ", ".join(f"{x:+.3f}" for x in offs) +
          f" deg (span {np.ptp(offs):.3f})")
    # 0.25 deg: the measured bottoms carry the loop's shape at slightly different inputs and
    # minor-loop history (their cycle-to-cycle scatter is ~0.1 deg); the offsets are fitted
    # over whole logs. The drift itself is 1.7 deg, so this still fails an offset per log
    # that is shared, missing or a different log's.
    for n, a, b in zip(LOGS, offs, drift):
        if abs(a - b) > 0.25:
            print(f"FAIL {n}: its offset {a:+.3f} deg does not follow its rest angle {b:+.3f} deg")
            ok = False
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
