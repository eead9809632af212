"""Shared pieces of the richer-model study on the catheter logs (issue 25): reading the logs,
the play operators, the joint fit with an offset per log, the simulation of a held-out log
from its first output, and the causal tracked offset. Written independently of cablelash
(lib/identify joint_fit.cpp, offset_score.cpp): only the conventions that define the numbers
are taken over (see richer_pi_reference.py's docstring).

Units: input v [mm] (`Tendon Disp.`), output u [deg] (`Angle x`), time t [s].
"""
import os

import numpy as np
from scipy.optimize import lsq_linear

LOGS = [f"data_1_{i}" for i in range(1, 6)]


def read_logs(shared):
    folder = os.path.join(shared, "data", "tendon-catheter")
    paths = [os.path.join(folder, n + ".csv") for n in LOGS]
    missing = [p for p in paths if not os.path.exists(p)]
    if missing:
        return None, missing
    logs = []
    for p in paths:
        d = np.genfromtxt(p, delimiter=",", skip_header=1, usecols=(0, 1, 6))
        logs.append((d[:, 0], d[:, 1], d[:, 2]))
    return logs, []


def play_bank(v, lo, hi, z0):
    """Generalised plays z_k = clamp(z_{k-1}, v_k - hi_i, v_k + lo_i) for every column i
    (lo = hi: the classical play of threshold r; lo, hi may be arrays over time, shape
    (n, K), for rate-dependent thresholds). Returns (n, K)."""
    n = len(v)
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    z = np.array(z0, dtype=float)
    out = np.empty((n, z.size))
    timevarying = lo.ndim == 2
    for k in range(n):
        a = lo[k] if timevarying else lo
        b = hi[k] if timevarying else hi
        z = np.minimum(np.maximum(z, v[k] - b), v[k] + a)
        out[k] = z
    return out


def thresholds(fit_logs, K=10):
    """r_i = i R / (2K), i = 0..K-1, R the fitted logs' common input range [mm]."""
    vall = np.concatenate([l[1] for l in fit_logs])
    return np.arange(K) * (vall.max() - vall.min()) / (2 * K)


def lowpass(t, x, tau):
    """First-order lag of x (columns) with time constant tau [s], exact for a held input
    over each (jittered) step, starting at x_0."""
    x = np.atleast_2d(x.T).T
    y = np.empty_like(x, dtype=float)
    y[0] = x[0]
    a = np.exp(-np.diff(t) / tau)
    for k in range(1, len(t)):
        y[k] = a[k - 1] * y[k - 1] + (1 - a[k - 1]) * x[k]
    return y


def input_period(t, v):
    """The input's period [s] from its minima: a minimum counts once the input has risen a
    tenth of the half amplitude (1 % .. 99 % quantiles) above it."""
    x = np.sort(v)
    q = lambda p: x[int(np.floor(p * (len(x) - 1) + 0.5))]
    h = 0.1 * 0.5 * (q(0.99) - q(0.01))
    minima, up, ext, at = [], True, v[0], t[0]
    for k in range(1, len(v)):
        if up:
            if v[k] > ext:
                ext, at = v[k], t[k]
            elif v[k] < ext - h:
                up, ext, at = False, v[k], t[k]
        else:
            if v[k] < ext:
                ext, at = v[k], t[k]
            elif v[k] > ext + h:
                minima.append(at)
                up, ext, at = True, v[k], t[k]
    return (minima[-1] - minima[0]) / (len(minima) - 1)


def tracked(t, y, u, W):
    """The causal tracked offset: o_k = mean(u - y) over [t_k - W, t_k), scored from t_0 + W.
    Returns (k indices scored, error y + o - u on them)."""
    res = u - y
    c = np.concatenate([[0.0], np.cumsum(res)])
    lo = np.searchsorted(t, t - W, side="left")
    hi = np.arange(len(t))
    lo = np.minimum(lo, hi - 1)
    start = max(1, int(np.searchsorted(t, t[0] + W, side="left")))
    k = np.arange(start, len(t))
    o = (c[hi[k]] - c[lo[k]]) / (hi[k] - lo[k])
    return k, y[k] + o - u[k]


def rms(e):
    return float(np.sqrt(np.mean(np.square(e))))


def joint_lsq(blocks, us, nonneg, ridge=0.0):
    """One shape shared by the logs, an offset per log (eliminated by centring within each
    log): min sum_j |(A_j - mean A_j) th - (u_j - mean u_j)|^2 + ridge |th|^2 with th_i >= 0
    where nonneg[i]. Returns th and the per-log offsets."""
    A = np.vstack([B - B.mean(axis=0) for B in blocks])
    b = np.concatenate([u - u.mean() for u in us])
    if ridge > 0:
        A = np.vstack([A, np.sqrt(ridge) * np.eye(A.shape[1])])
        b = np.concatenate([b, np.zeros(A.shape[1])])
    lb = np.where(nonneg, 0.0, -np.inf)
    res = lsq_linear(A, b, bounds=(lb, np.full(A.shape[1], np.inf)), method="bvls", tol=1e-12,
                     lsmr_tol="auto", max_iter=5000)
    th = res.x
    offs = [float(u.mean() - B.mean(axis=0) @ th) for B, u in zip(blocks, us)]
    return th, offs
