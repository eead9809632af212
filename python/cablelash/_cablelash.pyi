"""
cablelash's native part: the commands in-process and the array calls (see the package cablelash)
"""

from collections.abc import Sequence
from typing import Annotated

import numpy
from numpy.typing import NDArray

from cablelash import (
    DataError as DataError,
    Error as Error,
    InputError as InputError,
    OutputError as OutputError,
    SolverError as SolverError,
    UsageError as UsageError
)


def run_command(args: Sequence[str], capture_stdout: bool = False) -> bytes:
    """
    Runs `cablelash ARGS...` in-process (the GIL released); returns its stdout when capture_stdout.
    Raises the cablelash error of the command's exit code; KeyboardInterrupt on Ctrl-C.
    """

def read_csv(path: str, columns: Sequence[str] | None = None, delimiter: str = '') -> tuple:
    """
    The chosen columns (default: all) of a CSV as float64 arrays: (names, arrays, header).
    """

def identify_arrays(t: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], v: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], u: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], options: dict, input_column: str = 'v', output_column: str = 'u', time_column: str = 't') -> tuple:
    """
    identify on arrays: (parameter document JSON bytes, warnings, summary, arrays copied).
    """

def evaluate_arrays(params_file: str, params_document: str | None, t: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)] | None, u_d: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)] | None, options: dict, output: str = '', argv: Sequence[str] = []) -> tuple:
    """
    evaluate in memory: (column names, arrays owning the run's buffers, metrics JSON bytes, notes, estimate column names, arrays owning the estimates' buffers (rls; else empty)).
    """

def simulate_arrays(options: dict, output: str = '') -> tuple:
    """
    simulate in memory: (column names, arrays owning the log's buffers, metadata JSON bytes, the command line recorded: rebuilt from the request and simulate's option table).
    """

def validate_arrays(logs: Sequence[str], params_file: str, params_document: str | None, options: dict, output: str = '', table: str = '', record: bool = False) -> tuple:
    """
    validate in memory: (validation JSON bytes, table column names, the text column, the numeric columns, warnings, the command line recorded (record: rebuilt from the request and validate's option table; else [])).
    """

def compensate_arrays(params_file: str, params_document: str | None, t: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)] | None, u_d: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)] | None, options: dict, output: str = '', record: bool = False) -> tuple:
    """
    compensate in memory: (column names, arrays owning the command's buffers, the CSV's comment lines, the command line recorded (record: rebuilt from the request and compensate's option table; else [])).
    """

def option_table(command: str) -> list:
    """
    A command's options as its table declares them (the command line, these keywords and docs/cli.md are made from it): a list of dicts with flags, keyword, type, unit, default, help, recorded, check, choices, excludes.
    """

def is_library_buffer(a: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)]) -> bool:
    """
    True where the array's memory is a library vector handed to numpy whole (read_log's, evaluate's, simulate's arrays: no copy was made).
    """

def model_apply(document: str, v: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], u0: float = 0.0, dt: float | None = None, t: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)] | None = None) -> Annotated[NDArray[numpy.float64], dict(shape=(None,))]:
    """
    The model of a parameter document (JSON text) over the input v [input unit] from output u0; a rate PI needs its sample period: dt [s], or t, the sample times [s] (their mean period, as the commands).
    """

class Compensator:
    """
    The compensator a controller steps: one desired output in, one motor command out (docs/deploy.md).

    params: a params file's path or its JSON text (backlash, PI, rate PI); inverse none, exact, zhou or
    smooth with zeta, omega [rad/s], zhou's k, dead_band; a fixed rate_hz [Hz] or sample_period [s]
    (0: each step gives its dt); a rate PI's rate_from (desired, command) and model_period [s] (with
    per-step dt). Its steps equal `compensate` bit for bit (reset at the series' start). Raises DataError
    with compensate's messages.
    """

    def __init__(self, params: str, inverse: str = 'smooth', zeta: float = 1.0, omega: float = 50.0, k: float = 1.0, dead_band: float = 0.0, rate_hz: float | None = None, sample_period: float | None = None, rate_from: str = '', model_period: float = 0.0) -> None: ...

    def step(self, u_d: float, dt: float | None = None) -> float:
        """
        The motor command for the desired output u_d, one sample (the fixed period, or dt [s] after the last). A sample it cannot use keeps the last command and counts in rejected_samples.
        """

    def run(self, u_d: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], dt: float | None = None) -> Annotated[NDArray[numpy.float64], dict(shape=(None,))]:
        """step() over every sample of u_d (a float64 array)."""

    def reset(self, u_d0: float, direction: int = 0) -> None:
        """
        At rest at the desired output u_d0; direction: the backlash's side (+1 last moved up, -1 down, 0 unknown).
        """

    @property
    def command(self) -> float:
        """The last command [input unit]."""

    @property
    def offset(self) -> float:
        """The last step's u_s [input unit]."""

    @property
    def offset_filtered(self) -> float:
        """The last step's F(s) u_s [input unit] (smooth)."""

    @property
    def sample_period(self) -> float:
        """[s] the fixed period, 0: per-step dt."""

    @property
    def rejected_samples(self) -> int:
        """Samples step() could not use (not finite, or no period)."""
