"""Shared fixtures: the repository, the command built beside the module, and a runner
that calls the command as `cablelash ...` (argv[0] as the module records it) in a folder."""
import os
import pathlib
import re
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = REPO / "data"


@pytest.fixture(scope="session")
def cli() -> str:
    path = os.environ.get("CABLELASH_CLI", str(REPO / "build" / "bin" / "cablelash"))
    if not os.access(path, os.X_OK):
        pytest.fail(f"the command {path} is not built (CABLELASH_CLI names it)")
    return path


@pytest.fixture
def command(cli, tmp_path):
    """command(*args) runs `cablelash ARGS` in tmp_path; returns the CompletedProcess."""
    def run(*args, check=True):
        done = subprocess.run(["cablelash", *map(str, args)], executable=cli, cwd=tmp_path, capture_output=True)
        if check and done.returncode != 0:
            raise AssertionError(f"cablelash {' '.join(map(str, args))}: exit {done.returncode}: {done.stderr.decode()}")
        return done
    return run


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    """The test's calls run in tmp_path (the command's cwd too: the files record it)."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def without_solver_time(text: bytes) -> bytes:
    """A params file without the solver's wall time, the one field two runs of the command
    itself write differently."""
    return re.sub(rb'"time_s": [0-9.e+-]+', b'"time_s": T', text)
