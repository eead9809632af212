"""evaluate and simulate in memory: the series come back as numpy arrays that own the
library's buffers, the metrics as a dict, no file is made; every value equals what the
command writes (its CSV parsed here, its JSON loaded), exactly."""
import json
import os

import numpy as np
import pytest

import cablelash
from conftest import DATA
from test_same_as_command import csv_columns

PARAMS = DATA / "params" / "laprotek.json"
SINE = "sine:amp=10,freq=0.1"


def without_records(doc, *keys):
    """The document less what names files or the command line (they differ by design:
    the in-memory call writes no file and has no -o)."""
    doc = json.loads(json.dumps(doc))
    for k in keys:
        doc.pop(k, None)
    for holder in (doc, doc.get("provenance", {})):
        for k in ("argv", "cwd"):
            holder.pop(k, None)
    if "provenance" in doc:
        doc["provenance"].pop("argv", None)
        doc["provenance"].pop("cwd", None)
    return doc


def assert_owns_library_buffer(a):
    # Memory numpy did not allocate: the very vector the library filled (its address is in
    # the module's registry of the buffers it handed over whole).
    assert a.dtype == np.float64 and a.flags.c_contiguous and not a.flags.owndata
    assert cablelash._cablelash.is_library_buffer(a)
    assert not cablelash._cablelash.is_library_buffer(a.copy())


@pytest.mark.parametrize("options", [
    dict(inverse="smooth", zeta=1.0, omega=50.0),
    dict(inverse="zhou", k=0.5, plant="cable", scenario="laprotek"),
    dict(inverse="exact", servo="bandwidth=20", cycle=2.0),
    dict(inverse="smooth", adaptive="rls", forgetting=0.999),
])
def test_evaluate_in_memory_equals_the_commands_csv_and_json(command, in_tmp, options):
    series, metrics = cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=6, settle=1, **options)
    assert os.listdir(in_tmp) == []  # nothing written
    flags = [w for k, v in options.items() for w in (f"--{k}", str(v))]
    command("evaluate", "--params", PARAMS, "--trajectory", SINE, "--duration", 6, "--settle", 1, *flags,
            "-o", "run.csv")
    ref = csv_columns(in_tmp / "run.csv")
    assert list(series) == list(ref)
    for name, values in ref.items():
        assert_owns_library_buffer(series[name])
        np.testing.assert_array_equal(series[name], values, strict=True)
    theirs = json.loads((in_tmp / "run.csv.metrics.json").read_text())
    assert without_records(metrics, "series", "estimates") == without_records(theirs, "series", "estimates")
    assert metrics["metrics"]["max_error_deg"] == theirs["metrics"]["max_error_deg"]


def test_evaluate_of_arrays_and_of_a_result_are_the_trajectorys_run():
    series, metrics = cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=4, settle=1)
    # The desired output as arrays (the run's own t, u_d) and the params as a document.
    fit = cablelash.IdentifyResult(PARAMS.read_bytes())
    again, m2 = cablelash.evaluate(fit, series["t"], series["u_d"], settle=1)
    for name in series:
        np.testing.assert_array_equal(again[name], series[name], strict=True)
    assert m2["metrics"] == metrics["metrics"]
    assert m2["desired"]["rows"] == len(series["t"])
    assert m2["params_file"] == "(an IdentifyResult)"  # no file of that name


def test_evaluate_as_frame_holds_the_same_columns():
    pd = pytest.importorskip("pandas")
    frame, _ = cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=3, settle=1, as_frame=True)
    series, _ = cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=3, settle=1)
    assert isinstance(frame, pd.DataFrame) and list(frame.columns) == list(series)
    for name in series:
        np.testing.assert_array_equal(frame[name].to_numpy(), series[name])


def test_evaluate_in_memory_refuses_as_the_command():
    with pytest.raises(cablelash.UsageError, match=r"^--settle: must be below the run's end 5 s, got 20$"):
        cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=5, settle=20)
    with pytest.raises(cablelash.UsageError, match=r"^--rate: must be a finite number > 0, got -5$"):
        cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=5, rate=-5)
    with pytest.raises(cablelash.UsageError, match=r"^--inverse: foo not in \{none,exact,zhou,smooth\}$"):
        cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=5, inverse="foo")
    with pytest.raises(cablelash.UsageError, match=r"^--forgetting: only with --adaptive rls$"):
        cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=5, forgetting=0.99)
    with pytest.raises(cablelash.UsageError, match=r"^evaluate: give the desired output: arrays t, u_d, trajectory="):
        cablelash.evaluate(str(PARAMS))
    with pytest.raises(cablelash.UsageError, match=r"^--bogus: not an option of evaluate \(its keywords: scenario, "):
        cablelash.evaluate(str(PARAMS), trajectory=SINE, bogus=1)
    with pytest.raises(cablelash.DataError, match=r"^desired: t is not increasing at index 2: 1 after 1$"):
        cablelash.evaluate(str(PARAMS), [0.0, 1.0, 1.0, 2.0], [0.0, 0.1, 0.2, 0.3], settle=0)
    with pytest.raises(cablelash.UsageError, match=r"^--switch-steps: cannot take 4.5 \(float\)$"):
        cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=5, switch_steps=4.5)
    with pytest.raises(cablelash.UsageError, match=r"^--duration: cannot take 'ten' \(str\)$"):
        cablelash.simulate("polymer", duration="ten")
    with pytest.raises(cablelash.InputError, match="missing.json"):
        cablelash.evaluate("missing.json", trajectory=SINE, duration=5)


def test_simulate_in_memory_equals_the_commands_log(command, in_tmp):
    log, meta = cablelash.simulate("polymer", duration=2, rate=200, truth=True, set={"plant.mu": 0.2},
                                   return_metadata=True)
    assert os.listdir(in_tmp) == []
    command("simulate", "--scenario", "polymer", "--duration", 2, "--rate", 200, "--truth", "--set", "plant.mu=0.2",
            "-o", "s.csv")
    ref = csv_columns(in_tmp / "s.csv")
    assert list(log) == list(ref)
    for name, values in ref.items():
        assert_owns_library_buffer(log[name])
        np.testing.assert_array_equal(log[name], values, strict=True)
    theirs = json.loads((in_tmp / "s.csv.meta.json").read_text())
    for doc in (meta, theirs):
        doc.pop("wall_time_s")
        doc["log"].pop("path")
    assert without_records(meta) == without_records(theirs)


def test_evaluate_of_a_rate_pi_result_is_its_files_run(in_tmp):
    # A rate-dependent PI in memory is read as --params reads its file (the rate variant taken).
    fit = cablelash.identify(str(DATA / "logs" / "polymer.csv"), input="motor", output="output", model="pi:rate")
    assert "rate" in json.dumps(fit.document)
    fit.save(in_tmp / "rate.json")
    loop = dict(trajectory=SINE, duration=4, settle=1, servo="ideal", inverse="exact")
    from_file, m_file = cablelash.evaluate(in_tmp / "rate.json", **loop)
    in_memory, m_memory = cablelash.evaluate(fit, **loop)
    for name in from_file:
        np.testing.assert_array_equal(in_memory[name], from_file[name], strict=True)
    assert m_memory["metrics"] == m_file["metrics"]


@pytest.mark.parametrize("model", ["backlash", "pi"])
def test_evaluate_rls_estimates_in_memory_equal_the_commands_estimates_csv(command, in_tmp, model):
    params = PARAMS
    if model == "pi":  # a PI inverse: its weights, gain and offset are estimated
        fit = cablelash.identify(str(DATA / "logs" / "polymer.csv"), input="motor", output="output", model="pi")
        fit.save(in_tmp / "pi.json")
        params = in_tmp / "pi.json"
    load = ["--load", "none"] if model == "pi" else []  # the cable's friction load needs a backlash's band
    series, metrics, estimates = cablelash.evaluate(str(params), trajectory=SINE, duration=6, settle=1,
                                                    adaptive="rls", forgetting=0.999, return_estimates=True,
                                                    **({"load": "none"} if load else {}))
    assert sorted(os.listdir(in_tmp)) == (["pi.json"] if model == "pi" else [])  # nothing written
    command("evaluate", "--params", params, "--trajectory", SINE, "--duration", 6, "--settle", 1, "--adaptive", "rls",
            "--forgetting", 0.999, *load, "-o", "run.csv")
    ref = csv_columns(in_tmp / "run.csv.estimates.csv")
    assert list(estimates) == list(ref)
    assert len(ref["t"]) > 10
    assert ("w_1" in ref) == (model == "pi")
    for name, values in ref.items():
        assert_owns_library_buffer(estimates[name])
        np.testing.assert_array_equal(estimates[name], values, strict=True)
    # One row per estimate offered; the accepted ones counted as the metrics count them.
    stats = metrics["adaptive"]["stats"]
    assert len(estimates["t"]) == stats["offered"]
    assert int(estimates["accepted"].sum()) == stats["accepted"]


def test_evaluate_return_estimates_needs_the_online_estimator():
    with pytest.raises(cablelash.UsageError, match=r'^return_estimates: only with adaptive="rls"'):
        cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=3, return_estimates=True)


def test_the_offset_observer_is_a_keyword_of_evaluate_recorded_in_its_metrics():
    """offset_observer='tau=S' as --offset-observer (docs/adaptive.md): recorded, its spec's
    errors and the adaptive loop refused naming the flag."""
    _, metrics = cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=4, settle=1, offset_observer="tau=1")
    assert metrics["offset_observer"]["tau_s"] == 1.0
    assert metrics["offset_observer"]["update_interval_s"] == 0.1
    _, plain = cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=4, settle=1)
    assert "offset_observer" not in plain
    with pytest.raises(cablelash.UsageError, match=r"^--offset-observer tau=0: tau: must be a finite number"):
        cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=4, offset_observer="tau=0")
    with pytest.raises(cablelash.UsageError, match=r"^--offset-observer: not with the adaptive loop"):
        cablelash.evaluate(str(PARAMS), trajectory=SINE, duration=4, offset_observer="tau=1", adaptive="rls")
