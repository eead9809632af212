#!/usr/bin/env python3
"""An independent ten-operator Prandtl-Ishlinskii fit of the catheter logs (issue 16's reference).

Written apart from cablelash (numpy only; its own Lawson-Hanson NNLS, checked against
scipy.optimize.nnls where scipy is there): on each log, fitted on the first half of the
time and scored on the second half, the model simulated over the whole log, so its state
at the split follows from the input before it:

    u_k = g v_k + sum_i w_i z_i,k + d,   z_i,k = clamp(z_i,k-1, v_k - r_i, v_k + r_i),
    w_i >= 0, g >= 0, d free (eliminated by centring),
    r_i = i R / (2 K), i = 0 .. K-1 (K = 10): evenly over half the input range R.

Where a threshold is 0 its play is the input itself, the same regressor as the linear
term. Variants (--variant) change one choice at a time, to find what the issue's figures
and cablelash's default depend on:

    base        R from the fit half, r_0 = 0 (g folded into it), plays relaxed at v_0
    whole-range R from the whole log
    no-zero     r_i = i R / (2 K), i = 1 .. K, and g a regressor of its own
    sample-split  the half by samples, not by time
    start-u0    the simulation starts where cablelash's PiModel::start puts it (every
                play at v_0 + s r_i, s in [-1, 1] so the output is the log's first)

Usage: /usr/bin/python3 bench/pi_reference_fit.py ../shared/data/tendon-catheter [--variant all]
Prints one row per log: rms [deg] on the second half, the fit half, and the weights.
Measured numbers are in docs/models.md.
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

K = 10


def read_log(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["Time"]) for r in rows])
    v = np.array([float(r["Tendon Disp."]) for r in rows])
    u = np.array([float(r["Angle x"]) for r in rows])
    return t, v, u


def plays(v, thresholds, z0):
    """The play outputs of v for each threshold, from states z0 (one per threshold)."""
    z = np.array(z0, dtype=float)
    out = np.empty((len(v), len(thresholds)))
    r = np.asarray(thresholds)
    for k, x in enumerate(v):
        z = np.minimum(np.maximum(z, x - r), x + r)
        out[k] = z
    return out


def nnls(A, b, tol=1e-12, max_iter=500):
    """Lawson-Hanson active set: min |A x - b| subject to x >= 0."""
    m, n = A.shape
    x = np.zeros(n)
    passive = np.zeros(n, dtype=bool)
    w = A.T @ (b - A @ x)
    it = 0
    while (~passive).any() and w[~passive].max() > tol * max(1.0, np.abs(w).max()) and it < max_iter:
        it += 1
        j = np.argmax(np.where(passive, -np.inf, w))
        passive[j] = True
        while True:
            s = np.zeros(n)
            s[passive] = np.linalg.lstsq(A[:, passive], b, rcond=None)[0]
            if (s[passive] > 0).all():
                break
            neg = passive & (s <= 0)
            alpha = np.min(x[neg] / (x[neg] - s[neg]))
            x = x + alpha * (s - x)
            passive &= x > 1e-15
            x[~passive] = 0.0
        x = s
        w = A.T @ (b - A @ x)
    return x


def fit(v, u, thresholds, separate_linear):
    """g (if separate), w, d by NNLS on centred columns; plays relaxed at v_0."""
    P = plays(v, thresholds, [v[0]] * len(thresholds))
    A = np.column_stack([v, P]) if separate_linear else P
    Am, um = A.mean(axis=0), u.mean()
    x = nnls(A - Am, u - um)
    try:  # a second, independent NNLS where scipy is there
        from scipy.optimize import nnls as scipy_nnls
        y = scipy_nnls(A - Am, u - um, maxiter=2000)[0]
        r1 = np.linalg.norm((A - Am) @ x - (u - um))
        r2 = np.linalg.norm((A - Am) @ y - (u - um))
        if abs(r1 - r2) > 1e-9 * max(1.0, r2):
            print(f"  note: this NNLS {r1:.9g} vs scipy's {r2:.9g}", file=sys.stderr)
    except ImportError:
        pass
    d = um - Am @ x
    g, w = (x[0], x[1:]) if separate_linear else (0.0, x)
    return g, w, d


def start_for_output(v0, u0, thresholds, g, w, d):
    """cablelash's PiModel::start: z_i = v0 + s r_i, one s in [-1, 1], output u0 where it can."""
    r = np.asarray(thresholds)
    slope_s = float(np.dot(w, r))  # d output / d s
    base = g * v0 + float(np.sum(w)) * v0 + d
    s = 0.0 if slope_s == 0 else min(1.0, max(-1.0, (u0 - base) / slope_s))
    return v0 + s * r


def simulate(v, thresholds, g, w, d, z0):
    return g * v + plays(v, thresholds, z0) @ w + d


def rms(x):
    return math.sqrt(float(np.mean(np.square(x))))


def run(path, variant):
    t, v, u = read_log(path)
    if variant == "sample-split":
        nf = len(t) // 2
    else:
        split = t[0] + 0.5 * (t[-1] - t[0])
        nf = int(np.searchsorted(t, split, side="left"))
    vf, uf = v[:nf], u[:nf]
    R = (v.max() - v.min()) if variant == "whole-range" else (vf.max() - vf.min())
    if variant == "no-zero":
        thresholds = [i * R / (2 * K) for i in range(1, K + 1)]
        g, w, d = fit(vf, uf, thresholds, True)
    else:
        thresholds = [i * R / (2 * K) for i in range(K)]
        g, w, d = fit(vf, uf, thresholds, False)
    if variant == "start-u0":
        z0 = start_for_output(v[0], u[0], thresholds, g, w, d)
    else:
        z0 = [v[0]] * len(thresholds)
    y = simulate(v, thresholds, g, w, d, z0)
    return rms(y[nf:] - u[nf:]), rms(y[:nf] - u[:nf]), g, w, d


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", help="the folder of data_1_1.csv ... data_1_5.csv")
    ap.add_argument("--variant", default="base",
                    choices=["base", "whole-range", "no-zero", "sample-split", "start-u0", "all"])
    a = ap.parse_args()
    variants = ["base", "whole-range", "no-zero", "sample-split", "start-u0"] if a.variant == "all" else [a.variant]
    for variant in variants:
        print(f"# variant {variant}: rms [deg] of the second half (held out), of the first half (fit)")
        for i in range(1, 6):
            path = os.path.join(a.folder, f"data_1_{i}.csv")
            held, fitted, g, w, d = run(path, variant)
            print(f"data_1_{i}  held out {held:.4f}  fit {fitted:.4f}  g {g:.4f}  d {d:.4f}  "
                  f"w {' '.join(f'{x:.4f}' for x in w)}")


if __name__ == "__main__":
    main()
