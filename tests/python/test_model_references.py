"""IdentifyResult.simulate, against the models' recursions written out here in numpy (a
reference computed another way, docs/models.md): the classical Prandtl-Ishlinskii operator
and the rate-dependent one, whose thresholds widen with the input's rate over a window."""
import json

import numpy as np
import pytest

import cablelash
from conftest import DATA

POLYMER = DATA / "logs" / "polymer.csv"


def pi_document(rate_gain):
    """A rate-PI document of the polymer log's fit, with weights on every play, a linear
    term and the rate gain given (the polymer fit's own is 0: a backlash-like loop)."""
    fit = cablelash.identify(str(POLYMER), input="motor", output="output", model="pi:rate")
    doc = fit.document
    doc["weights"] = [0.05 + 0.1 * i for i in range(len(doc["thresholds"]))]
    doc["linear_gain"] = 0.2
    doc["offset"] = -0.3
    doc["rate_gain"] = rate_gain
    return doc


def rate_pi_reference(doc, v, dt):
    """u_k = g v_k + sum_i w_i z_i,k + d, z_i,k = clamp(z_i,k-1, v_k - r_i,k, v_k + r_i,k),
    r_i,k = r_i (1 + beta rho_k / s), rho_k = |v_k-1 - v_k-1-W| / (W dt), inputs before the
    series at v_0, W = max(1, round(window / dt)); the plays start at v_0."""
    r = np.array(doc["thresholds"], dtype=float)
    w = np.array(doc["weights"], dtype=float)
    g, d = doc["linear_gain"], doc["offset"]
    beta, s = doc["rate_gain"], doc["rate_scale"]
    W = max(1, int(round(doc["rate_window_s"] / dt)))
    z = np.full(r.shape, v[0])
    u = np.empty_like(v)
    before = lambda j: v[j] if j >= 0 else v[0]  # noqa: E731
    for k in range(len(v)):
        rho = abs(before(k - 1) - before(k - 1 - W)) / (W * dt)
        rk = r * (1.0 + beta * rho / s)
        z = np.clip(z, v[k] - rk, v[k] + rk)
        u[k] = g * v[k] + w @ z + d
    return u


@pytest.mark.parametrize("beta", [0.0, 0.8])
def test_simulate_is_the_rate_pi_recursion(beta):
    doc = pi_document(beta)
    result = cablelash.IdentifyResult(json.dumps(doc).encode())
    dt = 1e-3
    t = np.arange(6000) * dt
    v = 40.0 * np.sin(2 * np.pi * 0.7 * t) * np.sin(2 * np.pi * 0.11 * t) + 15.0 * np.sin(2 * np.pi * 3.1 * t)
    # u0 the output with every play at v_0 (the state simulate starts from where it can).
    u0 = doc["linear_gain"] * v[0] + sum(doc["weights"]) * v[0] + doc["offset"]
    got = result.simulate(v, u0, dt=dt)
    want = rate_pi_reference(doc, v, dt)
    scale = np.max(np.abs(want))
    assert np.max(np.abs(got - want)) <= 1e-12 * scale
    if beta > 0:  # the rate term matters on this input: the classical PI differs by much more
        classical = rate_pi_reference({**doc, "rate_gain": 0.0}, v, dt)
        assert np.max(np.abs(classical - want)) > 1e-2 * scale
