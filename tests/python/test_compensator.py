"""cablelash.Compensator: the stepping compensator from Python, against compensate's
columns (bit for bit), a backlash's exact recursion written in numpy, and its errors."""
import json

import numpy as np
import pytest

import cablelash

BACKLASH = {"model": "backlash", "m": 0.8, "c_r": 2.5, "c_l": -1.5, "units": {"input": "deg", "output": "deg"}}


def first_motion(u):
    d = np.diff(u)
    moving = np.nonzero(d != 0)[0]
    return 0 if moving.size == 0 else int(np.sign(d[moving[0]]))


@pytest.mark.parametrize("inverse", ["none", "exact", "smooth"])
@pytest.mark.parametrize("rate", [100.0, 1000.0])
def test_steps_equal_compensate_bit_for_bit(tmp_path, inverse, rate):
    params = tmp_path / "p.json"
    params.write_text(json.dumps(BACKLASH))
    cols = cablelash.compensate(str(params), trajectory="sine:amp=10,freq=0.2", duration=6, rate=rate,
                                inverse=inverse, zeta=0.8, omega=40)
    u = cols["u_d"]
    c = cablelash.Compensator(str(params), inverse=inverse, zeta=0.8, omega=40, rate_hz=rate)
    c.reset(u[0], first_motion(u))  # compensate looks ahead to the first motion's side
    stepped = np.array([c.step(x) for x in u])
    assert np.array_equal(stepped.view(np.uint64), cols["v"].view(np.uint64))
    c.reset(u[0], first_motion(u))
    assert np.array_equal(c.run(u).view(np.uint64), cols["v"].view(np.uint64))


def test_exact_is_the_numpy_recursion():
    c = cablelash.Compensator(json.dumps(BACKLASH), inverse="exact", sample_period=0.0)
    c.reset(0.0)
    t = np.arange(3000) * 1e-3
    u = 10 * np.sin(2 * np.pi * 0.7 * t)
    held, before, want = 0.5, 0.0, []
    for x in u:
        held = 2.5 if x > before else (-1.5 if x < before else held)
        before = x
        want.append(x / 0.8 + held)
    got = c.run(u, dt=1e-3)
    assert np.array_equal(got, np.array(want))
    assert c.rejected_samples == 0
    assert c.step(float("nan"), 1e-3) == got[-1]
    assert c.rejected_samples == 1


def test_errors_are_compensates():
    with pytest.raises(cablelash.DataError, match="omega"):
        cablelash.Compensator(json.dumps(BACKLASH), omega=-1, rate_hz=1000)
    with pytest.raises(cablelash.DataError, match="only a rate-dependent PI's inverse has a rate to take"):
        cablelash.Compensator(json.dumps(BACKLASH), rate_from="command", rate_hz=1000)
    with pytest.raises(cablelash.DataError, match="must be none, exact, zhou or smooth"):
        cablelash.Compensator(json.dumps(BACKLASH), inverse="fast")
    with pytest.raises(cablelash.InputError):
        cablelash.Compensator("/nonexistent/p.json")
