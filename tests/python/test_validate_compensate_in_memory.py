"""validate and compensate in memory: the library's request, run and report, no file made
without output=; every value equals what the command writes (its CSV parsed here with the
csv module, its JSON loaded), exactly."""
import csv
import json
import os

import numpy as np
import pytest

import cablelash
from conftest import DATA
from test_in_memory import assert_owns_library_buffer, without_records
from test_same_as_command import csv_columns

PARAMS = DATA / "params" / "laprotek.json"
POLYMER = DATA / "logs" / "polymer.csv"
LAPROTEK = DATA / "logs" / "laprotek.csv"
SINE = "sine:amp=10,freq=0.1"


def table_rows(path):
    """The command's table: '#' lines skipped, the header, every row as its cells (text)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(ln for ln in f if not ln.startswith("#")))
    return rows[0], rows[1:]


def comment_lines(path):
    return [ln[2:].rstrip("\n") for ln in open(path) if ln.startswith("# ")]


def test_validate_in_memory_equals_the_commands_json_and_table(command, in_tmp):
    doc, table = cablelash.validate([POLYMER, LAPROTEK], PARAMS, from_=1, return_table=True)
    assert os.listdir(in_tmp) == []  # nothing written
    command("validate", "--params", PARAMS, POLYMER, LAPROTEK, "--from", 1, "-o", "v.json", "--table", "v.csv")
    assert without_records(doc) == without_records(json.loads((in_tmp / "v.json").read_text()))
    header, rows = table_rows(in_tmp / "v.csv")
    assert list(table) == header == ["log", "cycle", "t_start", "t_end", "samples", "rms", "max", "whole"]
    assert len(rows) == len(table["log"]) > 4
    assert table["cycle"].dtype == np.int64 and table["whole"].dtype == bool
    for i, row in enumerate(rows):
        assert table["log"][i] == row[0]
        assert table["cycle"][i] == int(row[1]) and table["samples"][i] == int(row[4])
        for k, name in ((2, "t_start"), (3, "t_end"), (5, "rms"), (6, "max")):
            assert table[name][i] == float(row[k]), (name, i)
        assert table["whole"][i] == (row[7] == "1")
    for name in ("t_start", "t_end", "rms", "max"):
        assert_owns_library_buffer(table[name])


def test_validate_of_an_identify_result_scores_as_its_file(command, in_tmp):
    fit = cablelash.identify(str(LAPROTEK), input="motor", output="output")
    fit.save(in_tmp / "p.json")
    from_memory = cablelash.validate(POLYMER, fit)
    assert from_memory["params_file"] == "(an IdentifyResult)"  # no file was written for it
    theirs = json.loads(command("validate", "--params", "p.json", POLYMER, "-o", "-", "-q").stdout)
    assert os.listdir(in_tmp) == ["p.json"]
    assert from_memory["logs"] == theirs["logs"]
    assert from_memory["model"] == theirs["model"]
    assert from_memory["provenance"]["params_hash"] == theirs["provenance"]["params_hash"]


def test_validate_cross_in_memory_equals_the_commands_matrix(command, in_tmp):
    opts = dict(cross=True, input_col="motor", output_col="output", input_units="deg", method="output-error")
    doc, matrix = cablelash.validate([POLYMER, LAPROTEK], return_table=True, **opts)
    assert os.listdir(in_tmp) == []
    command("validate", "--cross", POLYMER, LAPROTEK, "--input-col", "motor", "--output-col", "output",
            "--input-units", "deg", "--method", "output-error", "-o", "c.json", "--table", "c.csv")
    assert without_records(doc) == without_records(json.loads((in_tmp / "c.json").read_text()))
    header, rows = table_rows(in_tmp / "c.csv")
    assert list(matrix) == header == ["fitted_on", "polymer", "laprotek"]
    for i, row in enumerate(rows):
        assert matrix["fitted_on"][i] == row[0]
        for k, name in enumerate(header[1:], start=1):
            assert matrix[name][i] == float(row[k])
    # The diagonal: each fit scored on its own log, the document's per-log rms.
    assert [matrix[n][i] for i, n in enumerate(header[1:])] == [log["rms"] for log in doc["logs"]]


def test_validate_writes_the_commands_files_with_output(command, in_tmp):
    cablelash.validate(POLYMER, PARAMS, output="v.json", table="v.csv")
    assert cablelash.last_command[-1] == "--quiet"
    for f in ("v.json", "v.csv"):
        os.rename(f, "py-" + f)
    command(*cablelash.last_command[1:])
    for f in ("v.json", "v.csv"):
        assert (in_tmp / ("py-" + f)).read_bytes() == (in_tmp / f).read_bytes(), f


def test_validate_warns_what_the_command_prints(command, in_tmp):
    # A sample rate given for a log with a time column replaces its times: the command
    # prints a warning (it dropped it before), Python warns the same text.
    done = command("validate", "--params", PARAMS, LAPROTEK, "--sample-rate", 1000, "-o", "v.json")
    printed = [ln.split("warning: ", 1)[1] for ln in done.stderr.decode().splitlines() if "warning: " in ln]
    assert len(printed) == 1 and "the sample rate given (1000 Hz) replaces the times in column" in printed[0]
    with pytest.warns(cablelash.CablelashWarning) as caught:
        doc = cablelash.validate(LAPROTEK, PARAMS, sample_rate=1000)
    assert [str(w.message) for w in caught] == printed
    assert caught[0].filename == __file__  # at the caller's line
    assert without_records(doc) == without_records(json.loads((in_tmp / "v.json").read_text()))


def test_validate_in_memory_refuses_as_the_command():
    with pytest.raises(cablelash.UsageError, match=r"^--params and --cross exclude each other: give one$"):
        cablelash.validate([POLYMER, LAPROTEK], PARAMS, cross=True)
    with pytest.raises(cablelash.UsageError, match=r"^give --params P.json \(the model to score\) or --cross$"):
        cablelash.validate(POLYMER)
    with pytest.raises(cablelash.UsageError, match=r"^--cross: give at least two logs$"):
        cablelash.validate(POLYMER, cross=True, input_col="motor", output_col="output")
    with pytest.raises(cablelash.UsageError, match=r"^--input-units/--output-units: the params file's units are"):
        cablelash.validate(POLYMER, PARAMS, input_units="mm")
    with pytest.raises(cablelash.UsageError, match=r"^--method: fast not in \{batch,output-error,rls,windowed\}$"):
        cablelash.validate([POLYMER, LAPROTEK], cross=True, input_col="motor", output_col="output", method="fast")
    with pytest.raises(cablelash.UsageError, match=r"^--bogus: not an option of validate \(its keywords: cross, "):
        cablelash.validate(POLYMER, PARAMS, bogus=1)
    with pytest.raises(cablelash.UsageError, match=r"^--sample-rate: must be a finite number > 0, got 0$"):
        cablelash.validate(POLYMER, PARAMS, sample_rate=0)
    with pytest.raises(cablelash.DataError, match=r'column "nope" not found'):
        cablelash.validate(POLYMER, PARAMS, input_col="nope")
    with pytest.raises(cablelash.InputError, match="missing.csv"):
        cablelash.validate("missing.csv", PARAMS)


@pytest.mark.parametrize("options", [
    dict(inverse="smooth", zeta=0.8, omega=60.0),
    dict(inverse="zhou", k=0.5, dead_band=0.01),
    dict(inverse="exact", rate=500.0),
])
def test_compensate_in_memory_equals_the_commands_csv(command, in_tmp, options):
    columns, comments = cablelash.compensate(PARAMS, trajectory=SINE, duration=3, return_comments=True, **options)
    assert os.listdir(in_tmp) == []
    flags = [w for k, v in options.items() for w in (f"--{k.replace('_', '-')}", str(v))]
    command("compensate", "--params", PARAMS, "--trajectory", SINE, "--duration", 3, *flags, "-o", "c.csv")
    ref = csv_columns(in_tmp / "c.csv")
    assert list(columns) == list(ref)
    for name, values in ref.items():
        assert_owns_library_buffer(columns[name])
        np.testing.assert_array_equal(columns[name], values, strict=True)
    # The comment lines but the provenance's (it records the command line run).
    theirs = comment_lines(in_tmp / "c.csv")
    assert comments[:-1] == theirs[:-1]
    assert json.loads(comments[-1].split(": ", 1)[1])["params_hash"] == \
        json.loads(theirs[-1].split(": ", 1)[1])["params_hash"]


def test_compensate_of_values_and_of_a_pi_document_equal_the_command(command, in_tmp):
    t = np.arange(0, 1501) / 1000.0
    u_d = 8 * np.sin(2 * np.pi * 0.7 * t)
    np.savetxt(in_tmp / "d.csv", np.column_stack([t, u_d]), delimiter=",", header="t,u_d", comments="", fmt="%.17g")
    ours = cablelash.compensate(None, t, u_d, m=0.9, c_r=1.5, c_l=-1.0, angle_units="rad", inverse="exact")
    command("compensate", "--desired", "d.csv", "--m", 0.9, "--c-r", 1.5, "--c-l", -1.0, "--angle-units", "rad",
            "--inverse", "exact", "-o", "c.csv")
    ref = csv_columns(in_tmp / "c.csv")
    assert list(ours) == list(ref)
    for name in ref:
        np.testing.assert_array_equal(ours[name], ref[name], strict=True)
    pi = cablelash.identify(str(POLYMER), input="motor", output="output", model="pi")
    pi.save(in_tmp / "pi.json")
    command("compensate", "--desired", "d.csv", "--params", "pi.json", "-o", "cpi.csv")
    ref = csv_columns(in_tmp / "cpi.csv")
    ours = cablelash.compensate(pi.document, t, u_d)
    assert list(ours) == list(ref)
    for name in ref:
        np.testing.assert_array_equal(ours[name], ref[name], strict=True)


def test_compensate_writes_the_commands_file_with_output(command, in_tmp):
    cablelash.compensate(PARAMS, trajectory=SINE, duration=2, output="c.csv")
    os.rename("c.csv", "py-c.csv")
    command(*cablelash.last_command[1:])
    assert (in_tmp / "py-c.csv").read_bytes() == (in_tmp / "c.csv").read_bytes()


def test_compensate_in_memory_refuses_as_the_command():
    with pytest.raises(cablelash.UsageError, match=r"^--trajectory needs --duration \(seconds\)$"):
        cablelash.compensate(PARAMS, trajectory=SINE)
    with pytest.raises(cablelash.UsageError, match=r"^give --desired FILE or --trajectory SPEC$"):
        cablelash.compensate(PARAMS)
    with pytest.raises(cablelash.UsageError, match=r"^give --params FILE or all of --m, --c-r, --c-l$"):
        cablelash.compensate(None, trajectory=SINE, duration=1, m=1.0)
    with pytest.raises(cablelash.UsageError, match=r"^--m: must be > 0, got 0$"):
        cablelash.compensate(None, trajectory=SINE, duration=1, m=0.0, c_r=1.0, c_l=-1.0)
    with pytest.raises(cablelash.UsageError, match=r"^--inverse: foo not in \{none,exact,zhou,smooth\}$"):
        cablelash.compensate(PARAMS, trajectory=SINE, duration=1, inverse="foo")
    with pytest.raises(cablelash.UsageError, match=r"^--trajectory: has a frequency of 900 Hz, above the Nyquist"):
        cablelash.compensate(PARAMS, trajectory="sine:amp=1,freq=900", duration=1)
    with pytest.raises(cablelash.DataError, match=r"^desired: t is not increasing at index 2: 1 after 1$"):
        cablelash.compensate(PARAMS, [0.0, 1.0, 1.0], [0.0, 0.1, 0.2])
    with pytest.raises(cablelash.UsageError, match=r"^--zeta: cannot take 'x' \(str\)$"):
        cablelash.compensate(PARAMS, trajectory=SINE, duration=1, zeta="x")
    with pytest.raises(cablelash.InputError, match="missing.json"):
        cablelash.compensate("missing.json", trajectory=SINE, duration=1)
