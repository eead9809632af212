#!/usr/bin/env python3
"""What the joint PI misses on the catheter logs, and which invertible extensions close it
(issue 25, "a richer invertible model"). Research reference, numpy/scipy only.

Protocol (cablelash's `validate --leave-one-out --model pi --offset track`): for each log,
one shape fitted jointly on the other four (an offset per log, eliminated by centring), the
held-out log simulated from its first output at the four offsets' mean, the offset then
tracked causally (mean of measured - model over the last input period, past samples only),
scored from t_0 + one period. Every hyper-parameter (a time constant, a rate gain, a ridge
weight) is chosen by an inner leave-one-log-out over the four fit logs only: the held-out
log is never seen before it is scored.

Usage: richer_study.py SHARED_DIR [--json OUT] [--only "diag;NAME;NAME"]
  every model and the diagnostics: about 13 min single-threaded; --only runs the named ones
  (the names as printed, e.g. "pi;pi + input creep (tau 0.3,1,3,10 s)"). The numbers are
  docs/models.md's "What the LSTM captures that the PI misses"; richer_pi_reference.py
  checks the ones the conclusion rests on.
"""
import json
import sys
import time

import numpy as np

from catheter_common import (LOGS, input_period, joint_lsq, lowpass, play_bank, read_logs,
                             rms, thresholds, tracked)

RATE_WINDOW_S = 0.05  # the rate PI's causal slope window [s] (cablelash's default)


# ---- building blocks: each a function of the input only, starting at the log's first sample


def causal_rate(t, v):
    """rho_k = (v_{k-1} - v_{k-1-W}) / (t_{k-1} - t_{k-1-W}) [mm/s], W = 0.05 s in samples,
    the inputs before the series held at v_0 (the rate PI's slope, signed)."""
    dt = float(np.mean(np.diff(t)))
    W = max(1, int(round(RATE_WINDOW_S / dt)))
    vp = np.concatenate([np.full(W + 1, v[0]), v])
    tp = np.concatenate([t[0] - dt * np.arange(W + 1, 0, -1), t])
    n = len(v)
    a = vp[W:W + n]          # v_{k-1}
    b = vp[0:n]              # v_{k-1-W}
    ta, tb = tp[W:W + n], tp[0:n]
    return (a - b) / (ta - tb)


class Model:
    """A model linear in its parameters given its hyper-parameter h: output
    u = [plays | extras] th + d_log. `plays(log, h, fitlogs, z0)` and `extras(log, h)` build
    the regressors; plays are constrained >= 0, extras are free (their invertibility is
    checked after the fit)."""
    name = ""
    grid = [None]
    exact_inverse = "yes"
    cost = ""

    def K(self, h):
        return 10

    def play_limits(self, log, h, r):
        return r, r

    extra = None  # another model whose extras (free-signed regressors) are added

    def extras(self, log, h):
        return self.extra.extras(log, None) if self.extra else np.zeros((len(log[0]), 0))

    def bank(self, log, h, r, z0):
        lo, hi = self.play_limits(log, h, r)
        return play_bank(log[1], lo, hi, z0)

    def nplays(self, h, r):
        return len(r)


def model_start(v0, u0, w, r, d_plus_extras):
    """PiModel::start: z_i = v0 + s r_i, one s in [-1, 1], the output u0 where it can be."""
    swr = float(w @ r)
    s = 0.0 if swr <= 0 else float(np.clip((u0 - d_plus_extras - w.sum() * v0) / swr, -1, 1))
    return v0 + s * r


class Fold:
    """Fit on `fit` logs, score on `held` log: the shared machinery."""

    def __init__(self, logs, cache):
        self.logs = logs
        self.cache = cache

    def design(self, m, i, h, r, z0key, z0):
        key = (m.name, i, repr(h), tuple(np.round(r, 12)), z0key)
        if key not in self.cache:
            P = m.bank(self.logs[i], h, r, z0)
            E = m.extras(self.logs[i], h)
            self.cache[key] = (P, E)
        return self.cache[key]

    def fit(self, m, fit_ids, h, ridge=0.0):
        if hasattr(m, "fit_floor"):
            return m.fit_floor(self, fit_ids)
        r = thresholds([self.logs[i] for i in fit_ids], m.K(h))
        blocks, us = [], []
        for i in fit_ids:
            v0 = self.logs[i][1][0]
            P, E = self.design(m, i, h, r, "rest", np.full(m.nplays(h, r), v0))
            blocks.append(np.hstack([P, E]))
            us.append(self.logs[i][2])
        npl = blocks[0].shape[1] - self.design(m, fit_ids[0], h, r, "rest", None)[1].shape[1]
        nonneg = np.arange(blocks[0].shape[1]) < npl
        th, offs = joint_lsq(blocks, us, nonneg, ridge)
        return r, th, float(np.mean(offs)), npl

    def score(self, m, held, h, r, th, d, npl):
        t, v, u = self.logs[held]
        E = m.extras(self.logs[held], h)
        e0 = float(E[0] @ th[npl:]) if E.shape[1] else 0.0
        w = th[:npl]
        rr = m.start_radius(h, r) if hasattr(m, "start_radius") else r
        z0 = model_start(v[0], u[0], w, rr, d + e0)
        key = "sim" + repr(np.round(z0, 9).tolist())
        P, E = self.design(m, held, h, r, key, z0)
        y = np.hstack([P, E]) @ th + d
        W = input_period(t, v)
        k, e = tracked(t, y, u, W)
        # the LSTM's protocol (issue 25): one constant offset (the oracle's: the mean over the
        # scored part), scored from the second cycle (t >= t_0 + one period)
        res = (u - y)[t >= t[0] + W]
        self.oracle = rms(res - res.mean())
        return rms(e), float(np.mean(e)), y, k, e


def nested_choice(fold, m, fit_ids, ridge_of=lambda h: 0.0):
    """The hyper-parameter of m with the lowest mean inner leave-one-log-out rms."""
    if len(m.grid) == 1:
        return m.grid[0], None
    scores = []
    for h in m.grid:
        s = []
        for j in fit_ids:
            inner = [i for i in fit_ids if i != j]
            r, th, d, npl = fold.fit(m, inner, h, ridge_of(h))
            s.append(fold.score(m, j, h, r, th, d, npl)[0])
        scores.append(float(np.mean(s)))
    return m.grid[int(np.argmin(scores))], scores


# ---- the models


class ClassicalPI(Model):
    name = "pi"
    cost = "10 plays"


class DensePI(Model):
    """K plays (the same half-range grid, denser) with a ridge weight chosen nested."""
    exact_inverse = "yes"

    def __init__(self, K):
        self.Kn = K
        self.name = f"pi K={K} ridge"
        self.cost = f"{K} plays"
        self.grid = [0.0, 1e1, 1e2, 1e3]

    def K(self, h):
        return self.Kn


class AsymmetricPI(Model):
    """Plays with separate thresholds below/above the input: z = clamp(z, v - b, v + a),
    (a, b) every pair of the 5 thresholds i R / 10, i = 0..4 (25 operators)."""
    name = "asymmetric pi (5x5)"
    cost = "25 plays"

    def K(self, h):
        return 5

    def nplays(self, h, r):
        return len(r) ** 2

    def play_limits(self, log, h, r):
        a, b = np.meshgrid(r, r, indexing="ij")
        return a.ravel(), b.ravel()

    def start_radius(self, h, r):
        a, b = np.meshgrid(r, r, indexing="ij")
        return 0.5 * (a + b).ravel()


class RatePI(Model):
    """cablelash's rate PI: r_i,k = r_i (1 + beta |rho_k| / s), s = 1 mm/s fixed here (the
    scale only rescales beta), beta chosen nested."""
    exact_inverse = "yes (the rate is the past commands')"
    SCALE = 4.0  # [mm/s] a fixed scale s: only beta / s matters
    cost = "10 plays + a 0.05 s slope"

    def __init__(self, betas=(0.0, 0.1, 0.2, 0.4, 0.6, 0.8, 1.1), extra=None, name="rate pi"):
        self.grid = list(betas)
        self.extra = extra
        self.name = name

    def play_limits(self, log, h, r):
        rho = np.abs(causal_rate(log[0], log[1]))
        R = r[None, :] * (1 + h * rho[:, None] / self.SCALE)
        return R, R

    def extras(self, log, h):
        return self.extra.extras(log, None) if self.extra else np.zeros((len(log[0]), 0))

    def inst_slope(self, log, h):
        return self.extra.inst_slope(log, None) if self.extra else np.zeros((1, 0))


class CreepPI(Model):
    """PI + Kelvin-Voigt creep: first-order lags of the input, LP_tau[v], tau from a fixed
    set (free signed weights). u_k depends on v_k through g_pi + sum c_j (1 - a_j): exact
    inverse as the PI's while that is > 0."""
    exact_inverse = "yes (checked: instantaneous slope > 0)"

    def __init__(self, taus):
        self.taus = taus
        self.name = "pi + input creep (tau " + ",".join(f"{x:g}" for x in taus) + " s)"
        self.cost = f"10 plays + {len(taus)} lags"

    def extras(self, log, h):
        t, v, _ = log
        return np.hstack([lowpass(t, v, tau) for tau in self.taus])

    def inst_slope(self, log, h):
        dt = np.diff(log[0]).min()
        return np.array([[1 - np.exp(-dt / tau) for tau in self.taus]])


class UniformCreepPI(CreepPI):
    """The same lags at each log's mean period instead of each step's own (jittered) time
    step: what a model built at one uniform dt, as cablelash's rate PI is, would compute."""

    def __init__(self, taus):
        super().__init__(taus)
        self.name += " at the mean period"

    def extras(self, log, h):
        t, v, _ = log
        tu = t[0] + np.arange(len(t)) * float(np.mean(np.diff(t)))
        return np.hstack([lowpass(tu, v, tau) for tau in self.taus])

    def inst_slope(self, log, h):
        dt = float(np.mean(np.diff(log[0])))
        return np.array([[1 - np.exp(-dt / tau) for tau in self.taus]])


class CreepSetPI(CreepPI):
    """PI + input creep with the set of time constants chosen by the inner leave-one-log-out
    among sets a factor 1.5-3 apart (the fixed set's sensitivity)."""

    def __init__(self, sets=((0.2, 0.6, 2.0, 6.0), (0.3, 1.0, 3.0, 10.0), (0.5, 1.5, 5.0, 15.0))):
        self.grid = list(sets)
        self.name = "pi + input creep (tau set chosen inside)"
        self.cost = "10 plays + 4 lags"

    def extras(self, log, h):
        t, v, _ = log
        return np.hstack([lowpass(t, v, tau) for tau in h])

    def inst_slope(self, log, h):
        dt = np.diff(log[0]).min()
        return np.array([[1 - np.exp(-dt / tau) for tau in h]])


class FloorCreepPI(CreepPI):
    """PI + input creep fitted with a floor on the instantaneous slope,
    q = w_0 + sum_j c_j (1 - a_j) >= floor at a 2 ms step (the fast lags otherwise take the
    threshold-0 play's weight and the inverse jumps at every reversal). One bounded least
    squares still: q replaces w_0 as the threshold-0 play's coefficient (the lags' columns
    become L_j - (1 - a_j) F_0), and q - floor >= 0. w_0 itself may then be < 0: it is the
    linear term, the slope stays >= the floor."""
    DT = 0.002  # [s] the logs' mean step

    def __init__(self, taus, floor):
        super().__init__(taus)
        self.floor = floor
        self.name = f"pi + input creep (tau {','.join(f'{x:g}' for x in taus)} s, slope >= {floor:g})"

    def fit_floor(self, fold, fit_ids):
        r = thresholds([fold.logs[i] for i in fit_ids], 10)
        b = np.array([1 - np.exp(-self.DT / tau) for tau in self.taus])
        blocks, us, raw = [], [], []
        for i in fit_ids:
            t, v, u = fold.logs[i]
            P = play_bank(v, r, r, np.full(len(r), v[0]))
            L = self.extras(fold.logs[i], None)
            raw.append(np.hstack([P, L]))
            blocks.append(np.hstack([P, L - P[:, :1] * b[None, :]]))
            us.append(u - self.floor * P[:, 0])
        th, _ = joint_lsq(blocks, us, np.arange(blocks[0].shape[1]) < len(r))
        c = th[len(r):]
        w = th[:len(r)].copy()
        w[0] = th[0] + self.floor - c @ b
        full = np.concatenate([w, c])
        # each log's offset of the model in its own coefficients (the shifted fit's offsets
        # carry floor * mean F_0)
        offs = [float(fold.logs[i][2].mean() - A.mean(axis=0) @ full) for i, A in zip(fit_ids, raw)]
        return r, full, float(np.mean(offs)), len(r)


class PlayCreepPI(Model):
    """Each play followed by Kelvin-Voigt elements: u = sum w_i F_i[v] + sum_j sum c_ij
    LP_tau_j[F_i[v]], w, c >= 0 (part of each play's output arrives through a first-order lag,
    one tau chosen nested, or a fixed set): a creep after every reversal whose size grows with
    the play's threshold."""
    exact_inverse = "yes (slope w_0 + sum c_0j (1 - a_j) >= 0; the lags' states are known)"

    def __init__(self, fixed=None, extra=None):
        self.fixed = fixed
        self.extra = extra
        self.grid = [None] if fixed else [0.1, 0.3, 1.0, 3.0]
        self.name = "pi + creep on each play" + (" (tau " + " ".join(f"{x:g}" for x in fixed) + " s)"
                                                  if fixed else "") + (" + " + extra.name[5:] if extra else "")
        n = len(fixed) if fixed else 1
        self.cost = f"10 plays + {10 * n} lags"

    def taus(self, h):
        return self.fixed if self.fixed else [h]

    def nplays(self, h, r):
        return (len(self.taus(h)) + 1) * len(r)

    def start_radius(self, h, r):
        return np.tile(r, len(self.taus(h)) + 1)

    def bank(self, log, h, r, z0):
        P = play_bank(log[1], r, r, np.asarray(z0)[:len(r)])
        return np.hstack([P] + [lowpass(log[0], P, tau) for tau in self.taus(h)])


class StaticPI(Model):
    """PI + a static function of the input (an asymmetric envelope / end saturation):
    ramps max(v - b, 0) and max(b - v, 0) at b = 0.25 and 0.75 of the range, and v^2."""
    exact_inverse = "yes (checked: slope > 0 over the input range)"
    cost = "10 plays + 5 static terms"
    name = "pi + static envelope"

    def extras(self, log, h):
        v = log[1]
        R = 5.77
        cols = [v * v / R, np.maximum(v - 0.75 * R, 0), np.maximum(v - 0.9 * R, 0),
                np.maximum(0.25 * R - v, 0), np.maximum(0.1 * R - v, 0)]
        return np.column_stack(cols)

    def inst_slope(self, log, h):
        v = np.linspace(log[1].min(), log[1].max(), 400)
        R = 5.77
        return np.column_stack([2 * v / R, (v > 0.75 * R) * 1.0, (v > 0.9 * R) * 1.0,
                                -1.0 * (v < 0.25 * R), -1.0 * (v < 0.1 * R)])


class MonotoneStaticPI(Model):
    """PI + a non-decreasing static function of the input: ramps max(v - b, 0) (convex) and
    min(v - b, 0) (concave) at b = 0.1, 0.25, 0.5, 0.75, 0.9 of the range, every weight >= 0,
    so the model's slope in v_k is >= the plays' and the exact inverse stays a monotone
    piecewise-linear search."""
    exact_inverse = "yes (every term non-decreasing in v_k)"
    cost = "10 plays + 10 ramps"

    def __init__(self, extra=None):
        self.extra = extra
        self.name = "pi + monotone static ramps" + (" + " + extra.name[5:] if extra else "")

    def nplays(self, h, r):
        return len(r) + 10

    def start_radius(self, h, r):
        return np.concatenate([r, np.zeros(10)])

    def bank(self, log, h, r, z0):
        v = log[1]
        P = play_bank(v, r, r, np.asarray(z0)[:len(r)])
        R = 5.77
        ramps = [np.maximum(v - f * R, 0) for f in (0.1, 0.25, 0.5, 0.75, 0.9)]
        ramps += [np.minimum(v - f * R, 0) for f in (0.1, 0.25, 0.5, 0.75, 0.9)]
        return np.hstack([P, np.column_stack(ramps)])


class Combined(Model):
    def __init__(self, parts, name, grid=None, limits=None):
        self.parts = parts
        self.name = name
        self.grid = grid or [None]
        self.limits = limits
        self.cost = " + ".join(p.cost for p in parts)
        self.exact_inverse = "yes (checked)"

    def play_limits(self, log, h, r):
        return self.limits.play_limits(log, h, r) if self.limits else (r, r)

    def extras(self, log, h):
        return np.hstack([p.extras(log, h) for p in self.parts])

    def inst_slope(self, log, h):
        # every part's least slope at once is a bound (the parts' minima need not coincide)
        cols = [p.inst_slope(log, h) for p in self.parts]
        n = max(c.shape[0] for c in cols)
        return np.hstack([np.broadcast_to(c, (n, c.shape[1])) if c.shape[0] == 1 else c for c in cols])


def run_loo(logs, m, cache, ridge=False):
    fold = Fold(logs, cache)
    out = []
    for held in range(len(logs)):
        fit_ids = [i for i in range(len(logs)) if i != held]
        rid = (lambda h: h) if ridge else (lambda h: 0.0)
        h, inner = nested_choice(fold, m, fit_ids, rid)
        r, th, d, npl = fold.fit(m, fit_ids, h, rid(h))
        s, mean, y, k, e = fold.score(m, held, h, r, th, d, npl)
        out.append(dict(log=LOGS[held], rms=s, mean=mean, oracle_rms=fold.oracle, h=h, inner=inner, theta=th.tolist(), npl=npl,
                        r=r.tolist(), d=d, slope_min=inst_slope_min(m, logs[held], h, th, npl)))
    return out


def inst_slope_min(m, log, h, th, npl):
    """The least instantaneous slope du_k/dv_k over the log [deg/mm]: the plays give at least
    the threshold-0 play's weight (that play is the input itself), each extra its own
    `inst_slope`. The exact inverse (a monotone piecewise search at each sample) needs > 0."""
    w0 = float(th[0])
    if isinstance(m, PlayCreepPI):  # the threshold-0 play and its lags
        dt = float(np.diff(log[0]).min())
        K = len(m.taus(h)) + 1
        n = npl // K
        w0 += sum(float(th[j * n]) * (1 - np.exp(-dt / tau)) for j, tau in enumerate(m.taus(h), 1))
        return w0 + (float(np.min(m.extra.inst_slope(log, None) @ th[npl:])) if m.extra else 0.0)
    if not hasattr(m, "inst_slope") and not m.extra:
        return w0
    if not hasattr(m, "inst_slope"):
        return float(w0 + np.min(m.extra.inst_slope(log, h) @ th[npl:]))
    return float(w0 + np.min(m.inst_slope(log, h) @ th[npl:]))


def branch_of(t, v):
    """+1 rising, -1 falling: the sign of the causal rate, held through its zeros."""
    rho = causal_rate(t, v)
    b = np.sign(rho)
    for k in range(1, len(b)):
        if b[k] == 0:
            b[k] = b[k - 1]
    b[b == 0] = 1
    return b


def explained(e, X):
    """rms of e left after its least-squares projection on X (in sample)."""
    c, *_ = np.linalg.lstsq(X, e, rcond=None)
    return rms(e - X @ c), c


def diagnostics(logs, cache, m=None):
    """The joint PI's held-out residual e (the leave-one-out folds, offset tracked), taken
    apart: what each feature family leaves of e when e is projected on it on the held-out log
    itself (in sample: an upper bound of what the feature can explain there; the models'
    leave-one-out table is the real test)."""
    fold = Fold(logs, cache)
    m = m or ClassicalPI()
    rows = []
    for held in range(len(logs)):
        fit_ids = [i for i in range(len(logs)) if i != held]
        r, th, d, npl = fold.fit(m, fit_ids, None)
        s, mean, y, k, e = fold.score(m, held, None, r, th, d, npl)
        t, v, u = logs[held]
        vk = v[k]
        bb = branch_of(t, v)
        b = bb[k]
        rho = causal_rate(t, v)[k]
        one = np.ones_like(vk)
        # rate: the signed causal slope [mm/s], odd powers and |rho| rho
        rate = np.column_stack([rho, rho * np.abs(rho), rho ** 3, one])
        # creep / relaxation: decays after the last reversal, signed by the branch
        rev = np.zeros(len(t))
        last = t[0]
        for j in range(1, len(t)):
            if bb[j] != bb[j - 1]:
                last = t[j]
            rev[j] = t[j] - last
        creep = np.column_stack([b * np.exp(-rev[k] / tau) for tau in (0.1, 0.3, 1.0, 3.0)] + [one])
        # a static envelope: a polynomial of the input level, and one per branch
        x = 2 * (vk - vk.min()) / np.ptp(vk) - 1
        level = np.polynomial.legendre.legvander(x, 6)
        L3 = np.polynomial.legendre.legvander(x, 3)
        branch = np.hstack([L3 * (b > 0)[:, None], L3 * (b < 0)[:, None]])
        ends = (vk < vk.min() + 0.1 * np.ptp(vk)) | (vk > vk.max() - 0.1 * np.ptp(vk))
        # the input's cycles: every cycle after the first is nested in the one before (the
        # amplitude decays), so the loops shrink; the residual per cycle shows how the PI's
        # nested loops fare
        P = input_period(t, v)
        cyc = np.floor((t[k] - t[0]) / P).astype(int)
        rows.append(dict(log=LOGS[held], rms=s, mean=mean,
                         left_after_rate=explained(e, rate)[0], left_after_creep=explained(e, creep)[0],
                         left_after_level=explained(e, level)[0], left_after_branch_level=explained(e, branch)[0],
                         left_after_rate_and_creep=explained(e, np.hstack([rate, creep]))[0],
                         rms_at_ends=rms(e[ends]), rms_in_middle=rms(e[~ends]),
                         per_cycle_rms=[rms(e[cyc == c]) for c in np.unique(cyc)],
                         max_abs=float(np.max(np.abs(e)))))
    return rows


def models():
    creep = CreepPI((0.3, 1.0, 3.0, 10.0))
    static = StaticPI()
    return [
        ClassicalPI(),
        DensePI(20),
        DensePI(40),
        AsymmetricPI(),
        static,
        creep,
        PlayCreepPI(),
        PlayCreepPI((0.1, 1.0)),
        MonotoneStaticPI(),
        MonotoneStaticPI(extra=creep),
        PlayCreepPI(extra=creep),
        Combined([static, creep], "pi + static envelope + input creep"),
        UniformCreepPI((0.3, 1.0, 3.0, 10.0)),
        CreepSetPI(),
        FloorCreepPI((0.2, 0.6, 2.0, 6.0), 0.3),
        CreepPI((0.2, 0.6, 2.0, 6.0)),
        CreepPI((0.5, 1.5, 5.0, 15.0)),
        CreepPI((0.3, 1.0)),
        CreepPI((3.0, 10.0)),
        CreepPI((10.0,)),
        CreepPI((0.3, 1.0, 3.0, 10.0, 30.0)),
        RatePI(),
        RatePI(extra=creep, name="rate pi + input creep"),
        RatePI(extra=Combined([static, creep], "x"), name="rate pi + static + input creep"),
    ]


def main():
    shared = sys.argv[1]
    out_json = sys.argv[sys.argv.index("--json") + 1] if "--json" in sys.argv else None
    only = sys.argv[sys.argv.index("--only") + 1].split(";") if "--only" in sys.argv else None
    logs, missing = read_logs(shared)
    if logs is None:
        print("skipped: not present: " + ", ".join(missing))
        sys.exit(77)
    cache = {}
    doc = {}
    if not only or "diag" in only:
        keys = ["rms", "left_after_rate", "left_after_creep", "left_after_rate_and_creep", "left_after_level",
                "left_after_branch_level", "rms_at_ends", "rms_in_middle", "max_abs"]
        for dm in (ClassicalPI(), CreepPI((0.3, 1.0, 3.0, 10.0))):
            t0 = time.time()
            diag = diagnostics(logs, cache, dm)
            doc["diagnostics " + dm.name] = diag
            print("diagnostics of %s's held-out residual [deg] (%.1f s)" % (dm.name, time.time() - t0))
            print("log       " + " ".join(k[-14:].rjust(14) for k in keys))
            for r_ in diag:
                print(r_["log"] + "  " + " ".join(f"{r_[k]:14.3f}" for k in keys) + "  per cycle " +
                      " ".join(f"{x:.2f}" for x in r_["per_cycle_rms"]))
        cache.clear()
    res = {}
    for m in models():
        if only and not any(o == m.name for o in only):
            continue
        t0 = time.time()
        out = run_loo(logs, m, cache, ridge=isinstance(m, DensePI))
        x = [o_["rms"] for o_ in out]
        orc = " ".join(f"{o_['oracle_rms']:.3f}" for o_ in out)
        res[m.name] = dict(per_log=x, mean=float(np.mean(x)), worst=float(np.max(x)), folds=out,
                           exact_inverse=m.exact_inverse, cost=m.cost)
        print(f"{m.name:40s} " + " ".join(f"{a:.3f}" for a in x) + f"  mean {np.mean(x):.3f} worst {np.max(x):.3f}"
              f"  oracle {orc}"
              f"  h {[o_['h'] for o_ in out]}  min slope {min(o_['slope_min'] for o_ in out):.3f}"
              f"  ({time.time() - t0:.0f} s)", flush=True)
        cache.clear()
    doc["models"] = res
    if out_json:
        json.dump(doc, open(out_json, "w"), indent=1)


if __name__ == "__main__":
    main()
