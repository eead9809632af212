"""Each function of the module gives the command's numbers and files, bit for bit, on the
bundled data (data/logs, data/params): the reference is the executable run beside it."""
import json
import shutil

import numpy as np
import pytest

import cablelash
from conftest import DATA, without_solver_time

LOG = DATA / "logs" / "laprotek.csv"
POLYMER = DATA / "logs" / "polymer.csv"
PARAMS = DATA / "params" / "laprotek.json"
SINE = "sine:amp=10,freq=0.1"


def csv_columns(path):
    """An independent reader: the header after the '#' lines, every cell by float()."""
    lines = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    names = lines[0].split(",")
    cells = [[float(x) for x in ln.split(",")] for ln in lines[1:]]
    return {n: np.array(c) for n, c in zip(names, zip(*cells))}


def test_read_log_equals_an_independent_parse_of_the_csv():
    log = cablelash.read_log(LOG)
    ref = csv_columns(LOG)
    assert list(log) == list(ref)
    for name in ref:
        assert log[name].dtype == np.float64
        np.testing.assert_array_equal(log[name], ref[name])
    frame = cablelash.read_log(LOG, ["motor", 4], as_frame=True)
    assert list(frame.columns) == ["motor", "output"]
    np.testing.assert_array_equal(frame["output"].to_numpy(), ref["output"])


def test_read_log_arrays_own_the_readers_buffers():
    log = cablelash.read_log(LOG, ["t"])
    t = log["t"]
    assert t.flags.c_contiguous and t.base is not None  # the capsule holding the reader's vector
    del log
    assert float(t[-1]) == csv_columns(LOG)["t"][-1]


def replay(command, in_tmp, *files):
    """Moves the Python call's files aside (py-NAME) and runs the command line it recorded
    (cablelash.last_command) in the same folder: the command's files in their place."""
    for f in files:
        shutil.move(in_tmp / f, in_tmp / ("py-" + f))
    return command(*cablelash.last_command[1:])


def same_files(in_tmp, *files):
    for f in files:
        assert (in_tmp / ("py-" + f)).read_bytes() == (in_tmp / f).read_bytes(), f


def test_identify_from_a_file_writes_the_commands_file(command, in_tmp):
    fit = cablelash.identify(str(LOG), input="motor", output="output", out="p.json")
    assert cablelash.last_command[:5] == ["cablelash", "identify", str(LOG), "--input-col", "motor"]
    replay(command, in_tmp, "p.json")
    # The Python call records the command line it is (argv, cwd): the files are one.
    theirs = (in_tmp / "p.json").read_bytes()
    assert without_solver_time((in_tmp / "py-p.json").read_bytes()) == without_solver_time(theirs)
    assert without_solver_time(fit.to_json().encode()) == without_solver_time(theirs)


def test_identify_to_stdout_is_the_commands_stdout(command, in_tmp):
    fit = cablelash.identify(str(LOG), input="motor", output="output", method="output-error", moving_window=0.05,
                             out=None)
    done = command(*cablelash.last_command[1:])
    assert "--moving-window" in cablelash.last_command
    assert without_solver_time(fit.to_json().encode()) == without_solver_time(done.stdout)


@pytest.mark.parametrize("method", ["batch", "output-error", "rls"])
def test_identify_on_arrays_gives_the_commands_numbers(command, method):
    doc = json.loads(command("identify", LOG, "--input-col", "motor", "--output-col", "output", "--method", method,
                             "-o", "-", "-q").stdout)
    log = cablelash.read_log(LOG)
    fit = cablelash.identify(log["t"], log["motor"], log["output"], input="motor", output="output", method=method)
    assert fit.params == {k: doc[k] for k in ("m", "c_r", "c_l")}
    ours = fit.document
    for key in ("standard_errors", "fit", "samples", "moving_detection", "options", "method", "model"):
        assert ours.get(key) == doc.get(key), key
    assert ours["inputs"]["samples_hash"] == doc["inputs"]["samples_hash"]
    assert ours["inputs"]["columns"] == doc["inputs"]["columns"]


def test_identify_from_a_frame_gives_the_arrays_numbers():
    frame = cablelash.read_log(LOG, as_frame=True)
    a = cablelash.identify(frame, input="motor", output="output", time="t")
    b = cablelash.identify(frame["t"].to_numpy(), frame["motor"].to_numpy(), frame["output"].to_numpy())
    assert a.params == b.params and a.standard_errors == b.standard_errors


def test_identify_result_simulates_its_backlash():
    log = cablelash.read_log(LOG)
    fit = cablelash.identify(log["t"], log["motor"], log["output"])
    m, c_r, c_l = fit.params["m"], fit.params["c_r"], fit.params["c_l"]
    # The backlash by its definition (the paper's eq. 1), a few lines independent of the library.
    v = log["motor"]
    u = np.empty_like(v)
    prev = log["output"][0]
    for i, x in enumerate(v):
        prev = min(max(prev, m * (x - c_r)), m * (x - c_l))
        u[i] = prev
    ours = fit.simulate(v, log["output"][0])
    np.testing.assert_allclose(ours, u, rtol=0, atol=1e-12)
    rms = float(np.sqrt(np.mean((ours - log["output"]) ** 2)))
    assert rms == pytest.approx(fit.fit["rms_simulation"], rel=1e-9)


def test_compensate_writes_the_commands_csv(command, in_tmp):
    cols = cablelash.compensate(str(PARAMS), trajectory=SINE, duration=3, zeta=0.8, omega=60, out="c.csv")
    replay(command, in_tmp, "c.csv")
    same_files(in_tmp, "c.csv")
    np.testing.assert_array_equal(cols["v"], csv_columns(in_tmp / "c.csv")["v"])


def test_compensate_of_arrays_equals_the_command_on_their_csv(command, in_tmp):
    t = np.arange(0, 2001) / 1000.0
    u_d = 10 * np.sin(2 * np.pi * 0.5 * t) + 1e-3 * np.cos(37 * t)
    np.savetxt(in_tmp / "d.csv", np.column_stack([t, u_d]), delimiter=",", header="t,u_d", comments="", fmt="%.17g")
    command("compensate", "--params", PARAMS, "--desired", "d.csv", "-o", "-", "-q")
    ref = csv_columns_from_bytes(command("compensate", "--params", PARAMS, "--desired", "d.csv", "-o", "-",
                                         "-q").stdout)
    cols = cablelash.compensate(str(PARAMS), t, u_d)
    for name in ref:
        np.testing.assert_array_equal(cols[name], ref[name])


def csv_columns_from_bytes(text):
    lines = [ln for ln in text.decode().splitlines() if ln and not ln.startswith("#")]
    names = lines[0].split(",")
    return {n: np.array(c) for n, c in zip(names, zip(*[[float(x) for x in ln.split(",")] for ln in lines[1:]]))}


def test_simulate_writes_the_commands_log(command, in_tmp):
    cols = cablelash.simulate("polymer", duration=2, rate=200, out="s.csv")
    replay(command, in_tmp, "s.csv", "s.csv.meta.json")
    same_files(in_tmp, "s.csv")
    ours, theirs = (json.loads((in_tmp / f).read_text()) for f in ("py-s.csv.meta.json", "s.csv.meta.json"))
    for doc in (ours, theirs):
        doc.get("solver", {}).pop("wall_time_s", None)
    assert ours.keys() == theirs.keys()
    np.testing.assert_array_equal(cols["output"], csv_columns(in_tmp / "s.csv")["output"])


def test_evaluate_writes_the_commands_series_and_metrics(command, in_tmp):
    series, metrics = cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=8, settle=2, inverse="zhou", k=0.5,
                                         out="run.csv")
    replay(command, in_tmp, "run.csv", "run.csv.metrics.json")
    same_files(in_tmp, "run.csv", "run.csv.metrics.json")
    assert metrics == json.loads((in_tmp / "run.csv.metrics.json").read_text())
    np.testing.assert_array_equal(series["error"], csv_columns(in_tmp / "run.csv")["error"])


def test_validate_writes_the_commands_json_and_table(command, in_tmp):
    doc = cablelash.validate(str(POLYMER), str(PARAMS), out="v.json", table="v.csv")
    replay(command, in_tmp, "v.json", "v.csv")
    same_files(in_tmp, "v.json", "v.csv")
    assert doc == json.loads((in_tmp / "v.json").read_text())


SWEEP = ["--trajectory", SINE, "--duration", "6", "--settle", "1", "--zeta", "0.5:2:3", "--omega", "10:100:3",
         "--zhou-k", "0.5,1"]


def test_sweep_writes_the_commands_table_and_summary(command, in_tmp):
    result = cablelash.sweep(str(PARAMS), trajectory=SINE, duration=6, settle=1, zeta="0.5:2:3", omega="10:100:3",
                             zhou_k=[0.5, 1], out="s.csv", summary="s.json")
    replay(command, in_tmp, "s.csv", "s.json")
    for f in ("s.csv", "s.json"):
        shutil.move(in_tmp / f, in_tmp / ("cmd-" + f))
        shutil.move(in_tmp / ("py-" + f), in_tmp / f)
    assert (in_tmp / "s.csv").read_bytes() == (in_tmp / "cmd-s.csv").read_bytes()
    assert result.text == (in_tmp / "cmd-s.csv").read_bytes()
    theirs = json.loads((in_tmp / "cmd-s.json").read_text())
    ours = json.loads((in_tmp / "s.json").read_text())
    theirs.pop("execution"), ours.pop("execution")  # wall time, host: metadata of the run
    assert ours == theirs and result.summary["best"] == theirs["best"]
    # The table: one row per run (2 baselines + 2 zhou + 3 x 3), numbers as in the file.
    assert len(result.table) == 13
    ref = [ln.split(",") for ln in (in_tmp / "cmd-s.csv").read_text().splitlines() if not ln.startswith("#")]
    col = ref[0].index("max_error_deg")
    np.testing.assert_array_equal(result.table["max_error_deg"], [float(r[col]) for r in ref[1:]])
    assert list(result.table["inverse"][:4]) == ["none", "exact", "zhou", "zhou"]
    frame = cablelash.sweep(str(PARAMS), trajectory=SINE, duration=6, settle=1, zeta="0.5:2:3", omega="10:100:3",
                            zhou_k=[0.5, 1], as_frame=True).table
    np.testing.assert_array_equal(frame["max_error_deg"].to_numpy(), result.table["max_error_deg"])


def test_plot_writes_the_commands_png(command, in_tmp):
    png = cablelash.plot("loop", LOG, PARAMS, out="loop.png")
    replay(command, in_tmp, "loop.png")
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert png == (in_tmp / "py-loop.png").read_bytes() == (in_tmp / "loop.png").read_bytes()
    assert cablelash.plot("loop", LOG, PARAMS) == png  # bytes only, no file


def test_identify_on_arrays_records_no_command_line():
    log = cablelash.read_log(LOG)
    cablelash.run("identify", str(LOG), "--input-col", "motor", "--output-col", "output", "-q", capture_stdout=True)
    fit = cablelash.identify(log["t"], log["motor"], log["output"])
    # No command made it: the previous command's line must not be recorded.
    assert "argv" not in fit.document["provenance"] and "cwd" not in fit.document["provenance"]


def same_bytes(a, b):
    """Two identify results' parameter files, byte for byte but the solver's wall time."""
    return without_solver_time(a.to_json().encode()) == without_solver_time(b.to_json().encode())


def test_identify_reads_float64_arrays_in_place_and_converts_others_once():
    log = cablelash.read_log(LOG)
    before = {k: log[k].copy() for k in ("t", "motor", "output")}
    lent = cablelash.identify(log["t"], log["motor"], log["output"])
    assert lent.arrays_copied == 0
    for k in before:
        np.testing.assert_array_equal(log[k], before[k])
    # numpy's own contiguous float64 arrays and contiguous slices: read in place too.
    own = cablelash.identify(before["t"], before["motor"], before["output"])
    assert own.arrays_copied == 0 and same_bytes(own, lent)
    part = cablelash.identify(log["t"][:-5], log["motor"][:-5], log["output"][:-5])
    assert part.arrays_copied == 0
    cut = [before[k][:-5].copy() for k in ("t", "motor", "output")]
    assert part.params == cablelash.identify(*cut).params
    # A strided view and another dtype are converted once, the same numbers.
    stack = np.stack([before["t"], before["motor"], before["output"]], axis=1)  # rows: columns strided
    strided = cablelash.identify(stack[:, 0], stack[:, 1], stack[:, 2])
    assert strided.arrays_copied == 3 and same_bytes(strided, lent)
    as32 = cablelash.identify(before["t"], before["motor"], before["output"].astype(np.float32))
    assert as32.arrays_copied == 1
    # pi and auto fit vectors: the library copies the three once.
    pi = cablelash.identify(before["t"], before["motor"], before["output"], model="pi:n=4")
    assert pi.arrays_copied == 3
    for k in before:
        np.testing.assert_array_equal(log[k], before[k])


def test_a_pi_fit_and_a_sweep_over_params_plants_are_the_commands(command, in_tmp):
    # What the command gained (the PI model, --plant params:FILE,...) is bound with no code:
    # the keywords are the flags.
    log = cablelash.read_log(LOG)
    pi = cablelash.identify(log["t"], log["motor"], log["output"], input="motor", output="output", model="pi:n=4")
    doc = json.loads(command("identify", LOG, "--input-col", "motor", "--output-col", "output", "--model", "pi:n=4",
                             "-o", "-", "-q").stdout)
    assert pi.model == "pi" and pi.params == {k: doc[k] for k in pi.params}
    pi.save(in_tmp / "pi.json")
    result = cablelash.sweep(str(PARAMS), plant=f"params:{PARAMS},params:pi.json", objective_over_plants="worst",
                             load="none",  # the command refuses the cable's friction load on a PI plant
                             trajectory=SINE, duration=6, settle=1, zeta="0.5:2:2", omega="10:100:2", zhou_k="none",
                             out="s.csv", summary="s.json")
    replay(command, in_tmp, "s.csv", "s.json")
    same_files(in_tmp, "s.csv")
    theirs = json.loads((in_tmp / "s.json").read_text())
    theirs.pop("execution")
    ours = dict(result.summary)
    ours.pop("execution")
    assert ours == theirs
