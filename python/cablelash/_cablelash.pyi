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

def simulate_arrays(options: dict, output: str = '', argv: Sequence[str] = []) -> tuple:
    """
    simulate in memory: (column names, arrays owning the log's buffers, metadata JSON bytes).
    """

def validate_arrays(logs: Sequence[str], params_file: str, params_document: str | None, options: dict, output: str = '', table: str = '', argv: Sequence[str] = []) -> tuple:
    """
    validate in memory: (validation JSON bytes, table column names, the text column, the numeric columns, warnings).
    """

def compensate_arrays(params_file: str, params_document: str | None, t: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)] | None, u_d: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)] | None, options: dict, output: str = '', argv: Sequence[str] = []) -> tuple:
    """
    compensate in memory: (column names, arrays owning the command's buffers, the CSV's comment lines).
    """

def is_library_buffer(a: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)]) -> bool:
    """
    True where the array's memory is a library vector handed to numpy whole (read_log's, evaluate's, simulate's arrays: no copy was made).
    """

def model_apply(document: str, v: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], u0: float = 0.0) -> Annotated[NDArray[numpy.float64], dict(shape=(None,))]:
    """
    The model of a parameter document (JSON text) over the input v [input unit] from output u0.
    """
