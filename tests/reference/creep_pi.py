"""The PI with input creep as a recursion, and its exact inverse (docs/models.md, "What the
LSTM captures that the PI misses"): the model the study keeps, written sample by sample as
a compensator would run it, apart from the study's regression path.

  z_i,k = clamp(z_i,k-1, v_k - r_i, v_k + r_i)                      the plays [mm]
  x_j,k = a_j,k x_j,k-1 + (1 - a_j,k) v_k,  a_j,k = exp(-(t_k - t_k-1) / tau_j)   the lags [mm]
  u_k   = sum_i w_i z_i,k + sum_j c_j x_j,k + d                          [deg]

The inverse at sample k: the lags' past is known, so u_k = f(v_k) + sum_j c_j a_j x_j,k-1 + d
with f(v) = sum_i w_i clamp(z_i, v - r_i, v + r_i) + gamma v, gamma = sum_j c_j (1 - a_j):
piecewise linear between the breakpoints z_i -/+ r_i and increasing while w_0 + gamma > 0
(w_0 the threshold-0 play's weight), so v_k is found on its segment exactly.
"""
import numpy as np


def forward(t, v, r, w, taus, c, d, z0, x0):
    z, x = np.array(z0, float), np.array(x0, float)
    taus = np.asarray(taus, float)
    y = np.empty(len(t))
    for k in range(len(t)):
        if k:
            a = np.exp(-(t[k] - t[k - 1]) / taus)
            x = a * x + (1 - a) * v[k]
        z = np.minimum(np.maximum(z, v[k] - r), v[k] + r)
        y[k] = w @ z + c @ x + d
    return y


def inverse(t, ud, r, w, taus, c, d, z0, x0):
    """The commands v_k that make forward's output ud (exact where ud is reachable: f is
    unbounded both ways while its slope is > 0)."""
    z, x = np.array(z0, float), np.array(x0, float)
    taus = np.asarray(taus, float)
    out = np.empty(len(t))
    for k in range(len(t)):
        a = np.exp(-(t[k] - t[k - 1]) / taus) if k else np.ones(len(taus))
        gamma = c @ (1 - a)
        target = ud[k] - d - c @ (a * x)

        def f(vv):
            return w @ np.minimum(np.maximum(z, vv - r), vv + r) + gamma * vv

        bp = np.sort(np.concatenate([z - r, z + r]))
        fb = np.array([f(b) for b in bp])
        j = int(np.searchsorted(fb, target))
        b0, b1 = (bp[0] - 1.0, bp[0]) if j == 0 else (bp[-1], bp[-1] + 1.0) if j == len(bp) else (bp[j - 1], bp[j])
        f0, f1 = f(b0), f(b1)
        vk = b0 + (target - f0) * (b1 - b0) / (f1 - f0)
        z = np.minimum(np.maximum(z, vk - r), vk + r)
        if k:
            x = a * x + (1 - a) * vk
        out[k] = vk
    return out
