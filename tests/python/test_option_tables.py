"""Each option declared once (issue 26): compensate's keywords are its option table's rows,
spelled as its flags, checked in the command line's words, and its recorded command line
remakes the request. The CLI, docs/cli.md and the messages' flag names against the same
table: tests/apps/test_option_tables.cpp."""
import inspect
import math
import re

import pytest

import cablelash
from cablelash import _cablelash
from cablelash._flags import flag_name

from conftest import DATA

PARAMS = str(DATA / "params" / "laprotek.json")
SINE = "sine:amp=10,freq=0.1"


def rows(command):
    return _cablelash.option_table(command)


def test_every_keyword_is_a_row_spelled_as_its_flag():
    table = rows("compensate")
    assert [r["keyword"] for r in table if r["keyword"]] == [r["keyword"] for r in table]
    for row in table:
        assert flag_name(row["keyword"]) in row["flags"].split(","), row
    # The wrapper's own arguments that are options (params, output) and **options for the rest.
    signature = inspect.signature(cablelash.compensate)
    assert any(p.kind is inspect.Parameter.VAR_KEYWORD for p in signature.parameters.values())
    named = {name for name in signature.parameters if name in {r["keyword"] for r in table}}
    assert named == {r["keyword"] for r in table if r["python_argument"]} == {"params", "output"}
    with pytest.raises(cablelash.UsageError) as refused:
        cablelash.compensate(PARAMS, trajectory=SINE, duration=1, bogus=1)
    listed = re.search(r"its keywords: (.*)\)$", str(refused.value)).group(1).split(", ")
    assert listed == [r["keyword"] for r in table if not r["python_argument"]]


def bad_value(row):
    if row["choices"]:
        return "fancy"
    return math.nan if row["check"] == "a finite number" else -5.0


@pytest.mark.parametrize("row", [r for r in rows("compensate") if r["check"] or
                                 (r["choices"] and r["flags"] != "--angle-units")], ids=lambda r: r["flags"])
def test_a_bad_value_is_refused_in_the_command_lines_words(command, row):
    value = bad_value(row)
    keyword = {row["keyword"]: value}
    base = dict(trajectory=SINE, duration=1, m=1.0, c_r=1.0, c_l=-1.0)
    base.update(keyword)
    with pytest.raises(cablelash.UsageError) as refused:
        cablelash.compensate(None, **base)
    word = "nan" if isinstance(value, float) and math.isnan(value) else (
        "-5" if isinstance(value, float) else value)
    flags = [w for k, v in base.items() for w in (flag_name(k), word if k == row["keyword"] else v)]
    done = command("compensate", *flags, check=False)
    assert done.returncode == 2
    assert str(refused.value) in done.stderr.decode(), (str(refused.value), done.stderr.decode())


def test_the_recorded_command_line_is_rebuilt_from_the_request(command, in_tmp):
    cablelash.compensate(PARAMS, trajectory=SINE, duration=2.5, inverse="zhou", k=0.5, rate=200, quiet=True,
                         output="c.csv")
    # In the table's order, defaults left out, whatever the keywords' order.
    assert cablelash.last_command == ["cablelash", "compensate", "--trajectory", SINE, "--rate", "200",
                                      "--duration", "2.5", "--params", PARAMS, "--inverse", "zhou", "--k", "0.5",
                                      "-o", "c.csv", "--quiet"]
    (in_tmp / "c.csv").rename(in_tmp / "py.csv")
    command(*cablelash.last_command[1:])
    assert (in_tmp / "py.csv").read_bytes() == (in_tmp / "c.csv").read_bytes()


def test_exclusions_are_the_tables():
    with pytest.raises(cablelash.UsageError, match=r"^--desired excludes --trajectory$"):
        cablelash.compensate(PARAMS, desired="d.csv", trajectory=SINE, duration=1)
    with pytest.raises(cablelash.UsageError, match=r"^--params excludes --m$"):
        cablelash.compensate(PARAMS, trajectory=SINE, duration=1, m=1.0)


def test_simulates_keywords_are_its_rows():
    table = rows("simulate")
    for row in table:
        assert flag_name(row["keyword"]) in row["flags"].split(","), row
    signature = inspect.signature(cablelash.simulate)
    assert {name for name in signature.parameters if name in {r["keyword"] for r in table}} == \
        {r["keyword"] for r in table if r["python_argument"]} == {"scenario", "output"}
    with pytest.raises(cablelash.UsageError) as refused:
        cablelash.simulate("polymer", bogus=1)
    listed = re.search(r"its keywords: (.*)\)$", str(refused.value)).group(1).split(", ")
    assert listed == [r["keyword"] for r in table if not r["python_argument"]]


@pytest.mark.parametrize("keyword", [r["keyword"] for r in rows("simulate") if r["check"]])
def test_simulate_refuses_a_bad_value_in_the_command_lines_words(command, keyword):
    with pytest.raises(cablelash.UsageError) as refused:
        cablelash.simulate("polymer", **{keyword: -5.0})
    done = command("simulate", "--scenario", "polymer", flag_name(keyword), "-5", check=False)
    assert done.returncode == 2
    assert str(refused.value) in done.stderr.decode(), (str(refused.value), done.stderr.decode())


def test_simulates_recorded_command_line_remakes_its_files(command, in_tmp):
    cablelash.simulate("polymer", set={"plant.mu": 0.2, "sensors.seed": 3}, rate=100, duration=1.5, truth=True,
                       output="s.csv")
    assert cablelash.last_command == ["cablelash", "simulate", "--scenario", "polymer", "--duration", "1.5",
                                      "--rate", "100", "--set", "plant.mu=0.2", "--set", "sensors.seed=3", "--truth",
                                      "-o", "s.csv", "--quiet"]
    (in_tmp / "s.csv").rename(in_tmp / "py.csv")
    command(*cablelash.last_command[1:])
    assert (in_tmp / "py.csv").read_bytes() == (in_tmp / "s.csv").read_bytes()


def test_validates_keywords_are_its_rows(in_tmp):
    table = rows("validate")
    for row in table:
        if row["flags"] != "logs":  # the positional: the wrapper's first argument
            assert flag_name(row["keyword"]) in row["flags"].split(","), row
    signature = inspect.signature(cablelash.validate)
    assert {name for name in signature.parameters if name in {r["keyword"] for r in table}} == \
        {r["keyword"] for r in table if r["python_argument"]} == {"logs", "params", "output", "table"}
    with pytest.raises(cablelash.UsageError) as refused:
        cablelash.validate("x.csv", PARAMS, bogus=1)
    listed = re.search(r"its keywords: (.*)\)$", str(refused.value)).group(1).split(", ")
    assert listed == [r["keyword"] for r in table if not r["python_argument"]]
    with pytest.raises(cablelash.UsageError, match=r"^--sample-rate: must be a finite number > 0, got -5$"):
        cablelash.validate("x.csv", PARAMS, sample_rate=-5)
    with pytest.raises(cablelash.UsageError, match=r"^--method: lsq not in \{batch,output-error,rls,windowed\}$"):
        cablelash.validate("x.csv", PARAMS, method="lsq")
