"""Ctrl-C stops every long call, not only sweep: identify, evaluate, validate, simulate
raise KeyboardInterrupt within seconds of SIGINT (the library's loops ask between
their steps, the solver between its iterations) and leave no file behind."""
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import DATA

PARAMS = DATA / "params" / "laprotek.json"
POLYMER = DATA / "logs" / "polymer.csv"

# Each call takes 5-20 s here uninterrupted (2 cores shared); the setup before 'started'
# is not timed.
CALLS = {
    "evaluate": ("", f"cablelash.evaluate({str(PARAMS)!r}, trajectory='sine:amp=10,freq=0.1', duration=300, "
                     "plant='cable', scenario='laprotek', output='out.csv')"),
    "simulate": ("", "cablelash.simulate('laprotek', duration=1500, output='out.csv')"),
    "identify": ("import numpy as np\n"
                 "t = np.arange(8_000_000) * 1e-3\n"
                 "v = 10 * np.sin(2 * np.pi * 0.1 * t)\n"
                 "u = 0.9 * np.clip(v, -9, 9) + 0.01 * np.sin(7 * t)\n",
                 "cablelash.identify(t, v, u, method='output-error')"),
    "validate": ("", "cablelash.validate([f'logs/p{i}.csv' for i in range(200)], cross=True, input_col='motor', "
                     "output_col='output', out='out.json', threads=1)"),
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_ctrl_c_stops_the_call_with_keyboard_interrupt_and_no_file(tmp_path, name):
    setup, call = CALLS[name]
    if "logs/p" in call:  # validate: many links to one bundled log (200 cross fits, 40000 scores)
        (tmp_path / "logs").mkdir()
        for i in range(200):
            os.link(POLYMER, tmp_path / "logs" / f"p{i}.csv")
    script = ("import sys, cablelash\n" + setup + "print('started', flush=True)\n" + call + "\n"
              "print('finished', flush=True)\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.Popen([sys.executable, "-c", script], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=env)
    assert proc.stdout.readline() == b"started\n", proc.stderr.read().decode()
    time.sleep(1.0)
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    stopped = time.perf_counter() - sent
    print(f"{name}: stopped {stopped:.2f} s after SIGINT")
    assert b"KeyboardInterrupt" in err, err.decode()
    assert b"finished" not in out, f"the call ended before the signal ({stopped:.1f} s): make it longer"
    assert proc.returncode != 0
    assert stopped < 5.0  # a step is milliseconds; the rest is a loaded machine (CI runs -j2)
    left = sorted(p.name for p in tmp_path.iterdir() if p.name != "logs")
    assert left == [], left  # no output, no temporary
