"""Errors are the command's (class from its exit code, its message); long calls release
the GIL; Ctrl-C stops a sweep."""
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import cablelash
from conftest import DATA, REPO

LOG = DATA / "logs" / "laprotek.csv"
PARAMS = DATA / "params" / "laprotek.json"
CLASSES = {2: cablelash.UsageError, 65: cablelash.DataError, 66: cablelash.InputError, 73: cablelash.OutputError}


@pytest.mark.parametrize("args", [
    ["identify", "missing.csv", "--input-col", "motor", "--output-col", "output"],           # 66
    ["identify", str(LOG), "--input-col", "motor", "--output-col", "angle"],                  # 65
    ["identify", str(LOG), "--input-col", "motor", "--output-col", "output", "--holdout", "2"],  # 2
    ["evaluate", "--params", str(PARAMS), "--trajectory", "sine:amp=10,freq=0.1", "--duration", "5",
     "--settle", "20", "-o", "r.csv"],                                                         # 2
    ["compensate", "--params", str(PARAMS), "--trajectory", "sine:amp=1,freq=1", "--duration", "1",
     "-o", "no/such/folder/c.csv"],                                                            # 73
])
def test_errors_have_the_commands_class_and_message(command, in_tmp, args):
    done = command(*args, check=False)
    assert done.returncode in CLASSES, done.stderr
    with pytest.raises(cablelash.Error) as caught:
        cablelash.run(*args)
    assert type(caught.value) is CLASSES[done.returncode]
    assert caught.value.exit_code == done.returncode
    line = done.stderr.decode().strip().splitlines()[-1]
    message = str(caught.value)
    assert line in (f"cablelash: error: {message}", f"cablelash: {message}")


def test_keyword_errors_name_the_flag():
    with pytest.raises(cablelash.UsageError, match="--zeta"):
        cablelash.sweep(str(PARAMS), trajectory="sine:amp=10,freq=0.1", duration=5, settle=1, zeta="2:1")
    with pytest.raises(cablelash.UsageError, match="--no-such-flag"):
        cablelash.evaluate(str(PARAMS), trajectory="sine:amp=10,freq=0.1", no_such_flag=3)


def test_identify_on_arrays_refuses_bad_arrays():
    t = np.arange(20.0)
    with pytest.raises(cablelash.UsageError, match="one length"):
        cablelash.identify(t, t, t[:5])
    with pytest.raises(cablelash.DataError, match="not increasing at index 3"):
        cablelash.identify(np.r_[0, 1, 2, 2, np.arange(4, 20)].astype(float), t, t)
    with pytest.raises(cablelash.UsageError, match="holdout"):
        cablelash.identify(t, t, t, holdout=2.0)
    with pytest.raises(cablelash.DataError, match=r"^identify\(t, v, u\): m, c_r and c_l cannot be identified"):
        cablelash.identify(t, t, np.zeros(20))  # the output never moves


def long_sweep_kwargs(zeta_n):
    return dict(trajectory="sine:amp=10,freq=0.1", duration=20, settle=1, zeta=f"0.5:2:{zeta_n}",
                omega="10:200:10", threads=1)


def test_a_sweep_releases_the_gil_for_other_threads():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    worker = threading.Thread(target=count)
    start = time.perf_counter()
    worker.start()
    result = cablelash.sweep(str(PARAMS), **long_sweep_kwargs(120))  # ~1 s (0.29 s for 40 on an idle machine)
    end = time.perf_counter()
    stop.set()
    worker.join()
    during = [t for t in ticks if start + 0.05 < t < end - 0.05]
    # With the GIL held the thread could not tick until the sweep returned.
    assert end - start > 0.3, "the sweep is too short to show anything"
    # The thread sleeps 1 ms a tick: at least a tenth of the ticks it could make.
    assert len(during) > 0.1 * (end - start - 0.1) / 0.0011
    assert len(result.table) == 1203


def test_ctrl_c_stops_a_sweep_with_keyboard_interrupt(tmp_path):
    script = (
        "import sys, cablelash\n"
        "print('started', flush=True)\n"
        f"cablelash.sweep({str(PARAMS)!r}, out='s.csv', **{long_sweep_kwargs(200)!r})\n"
        "print('finished', flush=True)\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.Popen([sys.executable, "-c", script], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=env)
    assert proc.stdout.readline() == b"started\n"
    time.sleep(1.0)
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    stopped = time.perf_counter() - sent
    assert b"KeyboardInterrupt" in err, err.decode()
    assert b"finished" not in out
    assert proc.returncode != 0
    assert stopped < 5.0  # 2003 runs of 20 s take ~30 s; one run ends in milliseconds
    assert (tmp_path / "s.csv.partial").exists() and not (tmp_path / "s.csv").exists()  # resumable


def test_version_is_the_projects():
    cmake = (REPO / "CMakeLists.txt").read_text()
    assert f"project(cablelash VERSION {cablelash.__version__}" in cmake


def test_the_committed_stubs_are_stubgens_of_this_build():
    built = pathlib.Path(cablelash.__file__).parent / "_cablelash.pyi"
    committed = REPO / "python" / "cablelash" / "_cablelash.pyi"
    assert built.read_text() == committed.read_text(), (
        f"{committed} is not nanobind's stubgen of the module: copy {built} over it")
    assert "def identify_arrays(" in committed.read_text()
