"""cablelash in Python: backlash identification and compensation for cable-conduit drives.

Each function is the ``cablelash`` command of the same name: the same library request and
run (evaluate, simulate, validate, compensate and identify on arrays build the request and
keep the results in memory, writing files only with ``output=``; identify of a file,
sweep and plot run the command in-process), so the same numbers and the same files, bit
for bit, with numpy in and out::

    import cablelash
    log = cablelash.read_log("data/logs/laprotek.csv")          # {"t": array, ...}
    fit = cablelash.identify(log["t"], log["motor"], log["output"])
    fit.params, fit.standard_errors, fit.fit["rms_simulation"]
    fit.to_json()                                                # the file `identify` writes
    series, metrics = cablelash.evaluate(fit, trajectory="sine:amp=10,freq=0.1", duration=20)
    doc, table = cablelash.validate("data/logs/polymer.csv", fit, return_table=True)
    command = cablelash.compensate(fit, trajectory="sine:amp=10,freq=0.1", duration=20)
    sw = cablelash.sweep(fit, trajectory="sine:amp=10,freq=0.1", duration=5, zeta="0.5:2:4")

Keywords are the command's flags (``moving_window=0.05`` is ``--moving-window 0.05``,
``from_`` is ``--from``, ``out`` is ``-o``; True gives a flag alone); every quantity is in
the unit the command's ``--help`` and the README give it. Errors are ``cablelash.Error``
subclasses named after the command's exit codes: UsageError (2), DataError (65),
InputError (66), SolverError (70), OutputError (73), with the command's message; what the
command prints as a warning is a CablelashWarning (the ``warnings`` module's). Long
calls release the GIL; Ctrl-C stops any of them between its steps (KeyboardInterrupt, no
file left; a sweep keeps its journal <out>.partial to resume).
"""
from __future__ import annotations

import json
import os
import tempfile
import warnings
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _cablelash
from ._cablelash import Compensator, DataError, Error, InputError, OutputError, SolverError, UsageError
from ._flags import to_flags

__version__: str = _cablelash.__version__
__all__ = ["read_log", "identify", "IdentifyResult", "compensate", "simulate", "evaluate", "validate", "sweep",
           "SweepResult", "plot", "run", "Compensator", "Error", "UsageError", "DataError", "InputError", "SolverError",
           "OutputError", "CablelashWarning", "__version__"]

for _cls, _code in ((Error, 1), (UsageError, 2), (DataError, 65), (InputError, 66), (SolverError, 70),
                    (OutputError, 73)):
    _cls.exit_code = _code  # the command's exit status for this error
    _cls.__module__ = "cablelash"

PathLike = Union[str, "os.PathLike[str]"]


class CablelashWarning(UserWarning):
    """What the command prints as "cablelash CMD: warning: ..." (a sample rate that replaces
    a log's times, a fit that explains the log no better than a line, a solver's message)."""


def _warn(messages: Iterable[str]) -> None:
    for message in messages:
        warnings.warn(message, CablelashWarning, stacklevel=3)  # at the caller's line


def run(*args: Any, capture_stdout: bool = False) -> bytes:
    """Runs ``cablelash ARGS...`` in-process, e.g. ``run("merge", "a.csv", "b.csv", "-o", "m.csv")``.

    Returns what it wrote to stdout when ``capture_stdout``. Raises the cablelash error of
    the command's exit code."""
    global last_command
    words = [os.fspath(a) if isinstance(a, os.PathLike) else str(a) for a in args]
    last_command = ["cablelash", *words]
    return _cablelash.run_command(words, capture_stdout)


#: The command line of the last call (argv, as its files record it): run in the same folder,
#: `cablelash` gives the same files.
last_command: List[str] = []


def _command(name: str, positional: Sequence[Any], options: Dict[str, Any], capture: bool = False) -> bytes:
    return run(name, *positional, *to_flags(options), capture_stdout=capture)


def _frame_or_columns(names: Sequence[str], arrays: Sequence[np.ndarray], as_frame: bool):
    columns = dict(zip(names, arrays))
    if not as_frame:
        return columns
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise ImportError("as_frame=True needs pandas (pip install pandas)") from e
    return pd.DataFrame(columns, copy=False)


# ---------------------------------------------------------------- read_log

def read_log(path: PathLike, columns: Optional[Sequence[Union[str, int]]] = None, *, delimiter: str = "",
             as_frame: bool = False):
    """Reads a logged CSV as the commands do (header row; ',', ';' or tab detected; '#'
    comment lines; quotes) into float64 numpy arrays that own the reader's buffers.

    path: the CSV file. columns: names or 1-based indices to read (default: every column;
        each must hold finite numbers). delimiter: one character or "tab" (default: detected).
    as_frame: a pandas DataFrame instead of a dict name -> array.
    Raises InputError (cannot open) or DataError (file:line:column and what is wrong)."""
    names, arrays, _header = _cablelash.read_csv(os.fspath(path),
                                                 None if columns is None else [str(c) for c in columns], delimiter)
    return _frame_or_columns(names, arrays, as_frame)


# ---------------------------------------------------------------- identify

class IdentifyResult:
    """An identified model: the parameter document ``identify`` writes, and its numbers.

    params: the model's numbers (backlash: m [output unit/input unit], c_r, c_l [input
    unit]; PI: its document's numbers). standard_errors: the same keys where the fit gives
    them. fit: rms_simulation, rms_regression, rms_linear [output unit] and the line's gain
    and offset. units: {"input": ..., "output": ...}. document: the whole file as a dict."""

    def __init__(self, text: bytes, warnings: Sequence[str] = (), summary: str = ""):
        self.arrays_copied: int = 0  #: identify on arrays: how many of t, v, u it copied
        self._text = bytes(text)
        self.document: Dict[str, Any] = json.loads(self._text)
        self.warnings: List[str] = list(warnings)
        self.summary: str = summary

    @property
    def model(self) -> str:
        """The model kind written: "backlash" or "pi"."""
        return self.document.get("model", "backlash")

    @property
    def params(self) -> Dict[str, Any]:
        d = self.document
        if self.model == "backlash":
            return {k: d[k] for k in ("m", "c_r", "c_l")}
        skip = {"schema_version", "model", "fit", "inputs", "options", "provenance", "samples", "solver", "method",
                "moving_detection", "standard_errors", "units", "tool", "version", "selection", "created_by"}
        return {k: v for k, v in d.items() if k not in skip}

    @property
    def standard_errors(self) -> Dict[str, float]:
        return dict(self.document.get("standard_errors", {}))

    @property
    def fit(self) -> Dict[str, Any]:
        return dict(self.document.get("fit", {}))

    @property
    def units(self) -> Dict[str, str]:
        return dict(self.document.get("inputs", {}).get("units", self.document.get("units", {})))

    def to_json(self) -> str:
        """The parameter file's text, as the command writes it."""
        return self._text.decode("utf-8")

    def save(self, path: PathLike) -> None:
        """Writes the parameter file (what ``compensate``, ``evaluate`` and ``sweep`` read)."""
        with open(path, "wb") as f:
            f.write(self._text)

    def simulate(self, v: Any, u0: float = 0.0, *, dt: Optional[float] = None, t: Any = None) -> np.ndarray:
        """The model's output u [output unit] for the input series v [input unit], from the
        output u0 (the state nearest it). A rate-dependent PI needs its sample period: dt
        [s], or t, the sample times [s] (their mean period)."""
        times = None if t is None else np.ascontiguousarray(t, dtype=np.float64)
        return _cablelash.model_apply(self._text.decode("utf-8"), np.ascontiguousarray(v, dtype=np.float64),
                                      float(u0), dt=None if dt is None else float(dt), t=times)

    def __repr__(self) -> str:
        p = ", ".join(f"{k}={v!r}" for k, v in self.params.items() if not isinstance(v, (list, dict)))
        return f"IdentifyResult({self.model}: {p})"


def _float64_vector(x: Any) -> np.ndarray:
    """x as a one-dimensional C-contiguous float64 array: x itself (its memory) where it is
    one already, else converted once."""
    return np.ascontiguousarray(x, dtype=np.float64)


def identify(data: Any, v: Any = None, u: Any = None, *, input: Optional[Union[str, int]] = None,
             output: Optional[Union[str, int]] = None, time: Optional[Union[str, int]] = None,
             out: Optional[PathLike] = None, method: str = "batch", model: str = "backlash",
             **options: Any) -> IdentifyResult:
    """Identifies the backlash (or Prandtl-Ishlinskii) model of a log: ``cablelash identify``.

    Three ways to give the log:
      identify(t, v, u): arrays of time [s] (increasing), input [input unit] and output
          [output unit], no CSV, no file. One-dimensional, C-contiguous float64 arrays
          (numpy's, read_log's, a DataFrame's float64 columns) are read in place, not
          copied; anything else (another dtype, a strided view, a list) is converted
          once; model="pi..." or "auto" copy the three once (their fits take vectors).
          result.arrays_copied says how many of t, v, u were copied. The arrays are read
          while the GIL is released: do not change them from another thread meanwhile.
      identify(frame, input="Tendon Disp.", output="Angle x", time="t"): columns of a
          pandas DataFrame or a dict of arrays (time default: "t").
      identify("log.csv", input=..., output=..., time=None): the file, read by the command
          (time: a column named time/t unless given; ``sample_rate`` for none); with ``out``
          the parameter file is also written there.
    method: batch | output-error | rls | windowed (default batch). model: backlash |
    pi[:n=K] | auto (default backlash). Other keywords are identify's flags: loss ("none",
    "huber:DELTA", "cauchy:DELTA" [output unit]), input_units / output_units (recorded,
    default deg), moving_window [s] (0: 25 median sample intervals), moving_threshold
    [output unit/s] (0: from the data), threshold_factor (1.5), moving_relative (0.05),
    max_iterations, holdout [-], from_ / to [s], thresholds [input unit], window /
    window_step [s] (windowed), forgetting, initial_covariance, reset_trace_floor,
    reset_period [s], trace_interval [s] (rls).
    Returns an IdentifyResult. Ctrl-C stops the fit between solver iterations
    (KeyboardInterrupt, no file written)."""
    if isinstance(data, (str, os.PathLike)):
        if v is not None or u is not None:
            raise UsageError("identify(path, ...): give the columns as input=, output= (and time=)")
        if input is None or output is None:
            raise UsageError("identify(path): input= and output= name the log's columns (--input-col, --output-col)")
        flags = {"input_col": input, "output_col": output, "time_col": time, "method": method, "model": model,
                 **options}
        flags.setdefault("quiet", True)
        if out is None:
            text = _command("identify", [data], {**flags, "out": "-"}, capture=True)
        else:
            _command("identify", [data], {**flags, "out": out})
            with open(out, "rb") as f:
                text = f.read()
        return IdentifyResult(text)
    if v is None and u is None:
        frame = data
        if input is None or output is None:
            raise UsageError("identify(frame): input= and output= name the frame's columns")
        time_name = "t" if time is None else time
        given = [frame[c] for c in (time_name, input, output)]
        names = (str(time_name), str(input), str(output))
    elif v is not None and u is not None:
        given = [data, v, u]
        names = (str(time) if time is not None else "t", str(input) if input is not None else "v",
                 str(output) if output is not None else "u")
    else:
        raise UsageError("identify: give t, v and u, or a frame with input= and output=")
    if out is not None or "sample_rate" in options:
        raise UsageError("identify on arrays: out= and sample_rate= are for a log file (save() writes the file)")
    arrays = [_float64_vector(x) for x in given]
    converted = sum(not np.shares_memory(a, np.asarray(x)) for a, x in zip(arrays, given))
    text, messages, summary, copies = _cablelash.identify_arrays(
        arrays[0], arrays[1], arrays[2], {"method": method, "model": model, **options}, names[1], names[2], names[0])
    result = IdentifyResult(text, messages, summary)
    _warn(messages)
    result.arrays_copied = max(converted, copies)
    return result


# ---------------------------------------------------------------- the file commands

def _params_path(params: Any, folder: str) -> str:
    """A params argument as a file: a path as given, an IdentifyResult or dict written."""
    if isinstance(params, (str, os.PathLike)):
        return os.fspath(params)
    path = os.path.join(folder, "params.json")
    if isinstance(params, IdentifyResult):
        params.save(path)
    elif isinstance(params, Mapping):
        with open(path, "w") as f:
            json.dump(params, f)
    else:
        raise UsageError(f"params: a parameter file path, an IdentifyResult or a dict, got {type(params).__name__}")
    return path


def _output(out: Optional[PathLike], folder: str, name: str) -> str:
    return os.fspath(out) if out is not None else os.path.join(folder, name)


def _params_argument(params: Any) -> Tuple[str, Optional[str]]:
    """A params argument as (the name the command's messages give it, its document's text
    in memory or None): a path is read by the library, an IdentifyResult or dict is not
    written anywhere."""
    if isinstance(params, (str, os.PathLike)):
        return os.fspath(params), None
    if isinstance(params, IdentifyResult):
        return "(an IdentifyResult)", params.to_json()
    if isinstance(params, Mapping):
        return "(a dict)", json.dumps(params)
    raise UsageError(f"params: a parameter file path, an IdentifyResult or a dict, got {type(params).__name__}")


def _desired_arrays(t: Any, u_d: Any, command: str):
    if (t is None) != (u_d is None):
        raise UsageError(f"{command}: give both t and u_d (or neither)")
    if t is None:
        return None, None
    t_arr, u_arr = np.ascontiguousarray(t, dtype=np.float64), np.ascontiguousarray(u_d, dtype=np.float64)
    if t_arr.ndim != 1 or t_arr.shape != u_arr.shape:
        raise UsageError(f"{command}: t and u_d must be 1-D of one length, got {t_arr.shape} and {u_arr.shape}")
    return t_arr, u_arr


def compensate(params: Any = None, t: Any = None, u_d: Any = None, *, output: Optional[PathLike] = None,
               out: Optional[PathLike] = None, as_frame: bool = False, return_comments: bool = False,
               **options: Any):
    """The motor command that makes the identified drive follow u_d: ``cablelash compensate``, in memory.

    params: a parameter file, an IdentifyResult or its document (dict) of any model kind
    (backlash, pi, rate-dependent pi); or None with m [output unit/input unit], c_r, c_l
    [input unit] (and angle_units "deg" | "rad", default deg, recorded).
    The desired output [output unit]: arrays t [s] (strictly increasing) and u_d (copied
    once into the request, 16 bytes a sample; recorded by their hash), or
    trajectory="sine:amp=10,freq=0.1" with duration [s] and rate [Hz] (default 1000), or
    desired= a CSV (time_col "t", value_col "u_d").
    inverse: smooth | exact | zhou | none (default smooth); zeta [-] (default 1), omega
    [rad/s] (default 50) for smooth; k [s/output unit] (default 1) for zhou; dead_band
    [output unit] (default 0); rate_from "desired" | "command" (a rate-dependent PI's
    inverse); max_memory (bytes or "4G", default half of RAM). The keywords are the
    command's option table (``_cablelash.option_table("compensate")``, docs/cli.md), checked
    in the command's words; angle_units only with m, c_r, c_l, as the command.
    output (or out): also write the command's CSV there; without it no file is made.
    Returns the CSV's columns t [s], u_d [output unit], v [input unit] and the inverse's
    parts (u_s, u_s_filtered [input unit], chi_r [-], where the inverse has them) as
    float64 arrays that own the library's buffers (no copy), or a DataFrame with
    as_frame=True; with return_comments=True, (columns, the CSV's '#' comment lines)."""
    global last_command
    target = output if output is not None else out
    opts = {k: v for k, v in options.items() if v is not None and v is not False}
    params_file, document = ("", None) if params is None else _params_argument(params)
    t_arr, u_arr = _desired_arrays(t, u_d, "compensate")
    # The command line that makes the same file here (rebuilt from the request and the
    # option table): none where the params or the desired output are in memory only.
    record = document is None and t_arr is None
    names, columns, comments, argv = _cablelash.compensate_arrays(
        params_file, document, t_arr, u_arr, opts, "" if target is None else os.fspath(target), record)
    if record:
        last_command = list(argv)
    result = _frame_or_columns(names, columns, as_frame)
    return (result, list(comments)) if return_comments else result


def _set_words(options: Dict[str, Any]) -> Dict[str, Any]:
    """``set={"plant.mu": 0.2}`` as the command's ``--set plant.mu=0.2`` words, once for both
    the request and the equivalent command line."""
    value = options.get("set")
    if isinstance(value, Mapping):
        options = {**options, "set": [f"{k}={_word(v)}" for k, v in value.items()]}
    elif isinstance(value, str):
        options = {**options, "set": [value]}
    return {k: v for k, v in options.items() if v is not None and v is not False}


def _word(value: Any) -> str:
    from ._flags import word
    return word(value)


def simulate(scenario: str = "laprotek", *, output: Optional[PathLike] = None, out: Optional[PathLike] = None,
             as_frame: bool = False, return_metadata: bool = False, **options: Any):
    """A simulated log of the cable-conduit plant (CVODE): ``cablelash simulate``, in memory.

    scenario: bundled name (laprotek, polymer) or a scenario JSON (default laprotek).
    trajectory: the motor command spec [deg] (default the scenario's), duration [s]
    (default the scenario's), rate [Hz] (default the scenario's log rate), set={"plant.mu":
    0.2} (scenario keys), truth=False (also the true states, rates [deg/s], tensions [N],
    motor torque [N m]), angle_units "deg" (or "rad"), command= a CSV of the motor command
    (time_col "t", command_col "command"), max_memory (bytes or "4G").
    output (or out): also write the log CSV there and its metadata <output>.meta.json (or
    meta=PATH), the command's files; without it no file is made.
    Returns the log's columns (t [s], command, motor, output [angle unit], ...) as float64
    arrays that own the library's buffers (no copy), or a DataFrame with as_frame=True;
    with return_metadata=True, (columns, the metadata document as a dict).
    Ctrl-C stops it between solver steps (KeyboardInterrupt, no file written)."""
    global last_command
    target = output if output is not None else out
    opts = _set_words({"scenario": scenario, **options})
    # The command line that makes the same files here: rebuilt from the request and the
    # option table (its order, defaults left out).
    names, arrays, meta, argv = _cablelash.simulate_arrays(opts, "" if target is None else os.fspath(target))
    last_command = list(argv)
    columns = _frame_or_columns(names, arrays, as_frame)
    return (columns, json.loads(meta)) if return_metadata else columns


def evaluate(params: Any, t: Any = None, u_d: Any = None, *, output: Optional[PathLike] = None,
             out: Optional[PathLike] = None, as_frame: bool = False, return_estimates: bool = False,
             **options: Any) -> Tuple[Any, ...]:
    """One closed-loop run of an inverse on a simulated plant: ``cablelash evaluate``, in memory.

    params: a parameter file, an IdentifyResult or its document (dict).
    The desired output [the params' output unit]: arrays t [s] (strictly increasing) and
    u_d (copied once into the request, 16 bytes a sample; recorded by their hash), or
    trajectory="sine:amp=10,freq=0.1" with duration [s] (default the scenario's) and rate
    [Hz] (default 1000), or desired= a CSV (time_col "t", value_col "u_d").
    settle [s] (default 10: metrics count from then on); inverse none | exact | zhou |
    smooth (default smooth), zeta [-] (default 1), omega [rad/s] (default 50), k [s/output
    unit] (zhou); plant backlash (default) | cable | params:FILE; scenario (default
    laprotek), servo "ideal" | "bandwidth=HZ[,zeta=Z,rate=R,accel=A]", actuator=FILE,
    load cable | none, load_inertia [kg m^2], coulomb_torque [N m], integrator exponential |
    rk4, switch_steps, set={...}, allow_mismatch; adaptive none | rls with forgetting,
    update_rate [Hz], initial_params, initial_guess "m,c_r,c_l", estimates; drift none |
    relaxation, drift_reference [s]; cycle [s]; max_memory.
    output (or out): also write the series CSV there and its <output>.metrics.json (or
    metrics=PATH), the command's files; without it no file is made.
    Returns (series, metrics): the columns t [s], u_d, v [input unit], theta_m [input
    unit], u, error [output unit], motor_rate [input unit/s], torque [N m] as float64
    arrays that own the run's buffers (no copy), or a DataFrame with as_frame=True; the
    metrics document (the command's .metrics.json) as a dict.
    With adaptive="rls" and return_estimates=True, (series, metrics, estimates): the
    estimates file's columns (one row per update tick) as arrays owning the library's
    buffers (or a DataFrame): t [s]; a backlash inverse's m [output unit/input unit], c_r,
    c_l [input unit] (the estimate in use after the tick), m_2sigma, c_r_2sigma,
    c_l_2sigma (two standard deviations of the RLS estimate, 0: unknown), rls_m, rls_c_r,
    rls_c_l (the estimate offered), covariance_trace [-], accepted (1: it became the
    inverse's, else 0); a PI inverse's w_1..w_K, g [output unit/input unit], d [output
    unit], their _2sigma and rls_ columns instead of m, c_r, c_l. No file is needed for
    them (estimates=PATH still writes the CSV).
    Ctrl-C stops it between steps (KeyboardInterrupt, no file written)."""
    global last_command
    target = output if output is not None else out
    opts = _set_words(options)
    opts.pop("quiet", None)
    params_file, document = _params_argument(params)
    if (t is None) != (u_d is None):
        raise UsageError("evaluate: give both t and u_d (or neither)")
    if t is None and not opts.get("trajectory") and not opts.get("desired"):
        raise UsageError("evaluate: give the desired output: arrays t, u_d, trajectory=\"sine:amp=10,freq=0.1\" "
                         "(with duration=) or desired=\"file.csv\"")
    arrays = (None, None) if t is None else (np.ascontiguousarray(t, dtype=np.float64),
                                              np.ascontiguousarray(u_d, dtype=np.float64))
    # The command line that makes the same files here: none where params or the desired
    # output are in memory only.
    argv: List[str] = []
    if document is None and t is None:
        argv = ["cablelash", "evaluate", "--params", params_file, *to_flags(opts)]
        if target is not None:
            argv += ["-o", os.fspath(target)]
        argv.append("--quiet")
        last_command = argv
    if return_estimates and opts.get("adaptive") != "rls":
        raise UsageError("return_estimates: only with adaptive=\"rls\" (the online estimator's history)")
    names, columns, metrics, _notes, est_names, est_columns = _cablelash.evaluate_arrays(
        params_file, document, arrays[0], arrays[1], opts, "" if target is None else os.fspath(target), argv)
    result = (_frame_or_columns(names, columns, as_frame), json.loads(metrics))
    if return_estimates:
        result += (_frame_or_columns(est_names, est_columns, as_frame),)
    return result


def validate(logs: Union[PathLike, Iterable[PathLike]], params: Any = None, *, output: Optional[PathLike] = None,
             out: Optional[PathLike] = None, table: Optional[PathLike] = None, return_table: bool = False,
             as_frame: bool = False, **options: Any):
    """Scores parameters on logs they were not fitted on: ``cablelash validate``, in memory.

    logs: one CSV or several. params: a parameter file, an IdentifyResult or its document
    (dict), of any model kind; or cross=True: fit each log (method batch | output-error |
    rls | windowed, default batch; loss) and score each fit on every log, with input_col and
    output_col given and input_units / output_units recorded (default deg).
    input_col, output_col, time_col (default: the params file's), sample_rate [Hz] (a log
    without time), from_ / to [s] (the rows scored), threads (0: all cores; the numbers do
    not depend on it).
    output (or out) / table: also write the command's JSON / CSV there; without them no
    file is made.
    Returns the validation document (the command's JSON) as a dict: per log rms, max and
    rms_linear [output unit] and its cycles; with cross, the matrix. With
    return_table=True, (document, table): the table CSV's columns as numpy arrays (or a
    DataFrame with as_frame=True): per cycle log (str), cycle, t_start [s], t_end [s],
    samples (int64), rms, max [output unit], whole (bool); with cross, fitted_on (str) and
    one rms column [output unit] per log scored on (its file name's stem).
    Ctrl-C stops it between logs and fits (KeyboardInterrupt, no file written)."""
    global last_command
    log_list = [os.fspath(logs)] if isinstance(logs, (str, os.PathLike)) else [os.fspath(x) for x in logs]
    target = output if output is not None else out
    opts = {k: v for k, v in options.items() if v is not None and v is not False}
    params_file, document = ("", None) if params is None else _params_argument(params)
    # The command line that makes the same files here (rebuilt from the request and the
    # option table): none where the params are in memory only.
    record = document is None
    text, names, text_column, numbers, messages, argv = _cablelash.validate_arrays(
        log_list, params_file, document, opts, "" if target is None else os.fspath(target),
        "" if table is None else os.fspath(table), record)
    if record:
        last_command = list(argv)
    _warn(messages)
    doc = json.loads(text)
    if not return_table:
        return doc
    columns: Dict[str, np.ndarray] = {names[0]: np.array(text_column, dtype=str)}
    for name, values in zip(names[1:], numbers):
        if name in ("cycle", "samples"):
            values = values.astype(np.int64)
        elif name == "whole":
            values = values.astype(bool)
        columns[name] = values
    return doc, _frame_or_columns(list(columns), list(columns.values()), as_frame)


class SweepResult:
    """A sweep: ``table`` (one row per run, the table's columns; a structured numpy array,
    or a DataFrame with as_frame=True), ``summary`` (the summary JSON as a dict: the best
    feasible (zeta, omega) and the baselines) and ``text`` (the table file's bytes)."""

    def __init__(self, table: Any, summary: Dict[str, Any], text: bytes):
        self.table = table
        self.summary = summary
        self.text = text

    @property
    def best(self) -> Optional[Dict[str, Any]]:
        return self.summary.get("best")

    def __repr__(self) -> str:
        b = self.best
        return f"SweepResult({len(self.table)} runs, best {b and {k: b.get(k) for k in ('zeta', 'omega_rad_s')}})"


def _sweep_table(path: str, as_frame: bool):
    """The table's rows: `#` lines skipped, numbers as float64, status and message as text."""
    import io
    with open(path, "rb") as f:
        text = f.read()
    lines = [ln for ln in text.decode("utf-8").splitlines() if not ln.startswith("#")]
    if as_frame:
        import pandas as pd
        return pd.read_csv(io.StringIO("\n".join(lines)), float_precision="round_trip"), text
    import csv
    rows = list(csv.reader(lines))
    header, body = rows[0], rows[1:]
    columns = list(zip(*body)) if body else [()] * len(header)
    dtypes = []
    values = []
    for name, col in zip(header, columns):
        try:  # numbers (empty: not applicable, NaN) unless a cell is text or the column is all empty
            if all(x == "" for x in col):
                raise ValueError
            arr = np.array([float(x) if x != "" else np.nan for x in col], dtype=np.float64)
        except ValueError:
            arr = np.array(col, dtype=str)
        values.append(arr)
        dtypes.append((name, arr.dtype))
    table = np.empty(len(body), dtype=dtypes)
    for (name, _), arr in zip(dtypes, values):
        table[name] = arr
    return table, text


def sweep(params: Any, *, out: Optional[PathLike] = None, summary: Optional[PathLike] = None,
          as_frame: bool = False, **options: Any) -> SweepResult:
    """The zeta/omega sweep of the smooth inverse beside the baselines: ``cablelash sweep``.

    params: a parameter file, an IdentifyResult or its document. trajectory / desired,
    duration [s], rate [Hz], settle [s], zeta "LO:HI:N" [-] (default "0.5:2:4"), omega
    "LO:HI:N" [rad/s] (default "10:200:4"), spacing (lin | log), zhou_k [s/deg] (a list),
    threads (0: all cores; the table does not depend on it), plant, scenario, max_rate,
    max_torque, rms=True, refine=True, confirm=K, and the command's other flags.
    out / summary: also write the table CSV / the summary JSON there.
    Returns a SweepResult. Ctrl-C stops it between runs (KeyboardInterrupt; with out= the
    journal <out>.partial is kept, and resume=True continues it)."""
    with tempfile.TemporaryDirectory(prefix="cablelash-") as folder:
        flags = {"params": _params_path(params, folder), **options, "out": _output(out, folder, "sweep.csv"),
                 "summary": _output(summary, folder, "sweep.json")}
        flags.setdefault("quiet", True)
        _command("sweep", [], flags)
        table, text = _sweep_table(flags["out"], as_frame)
        with open(flags["summary"]) as f:
            doc = json.load(f)
        return SweepResult(table, doc, text)


def plot(kind: str, *files: Any, out: Optional[PathLike] = None, **options: Any) -> bytes:
    """A figure of the command's: ``cablelash plot KIND FILES...`` (kinds: loop, residuals,
    rls, tracking, motor, trajectory, adaptive, inverses, heatmap; see ``cablelash plot
    --help``). files: paths, or an IdentifyResult for a params file. size "WxH" [px], dpi,
    title, and the command's other flags. out: also write the image there (.png or .svg).
    Returns the image's bytes (PNG unless out ends in .svg)."""
    with tempfile.TemporaryDirectory(prefix="cablelash-") as folder:
        paths = [_params_path(f, folder) if isinstance(f, (IdentifyResult, Mapping)) else os.fspath(f) for f in files]
        target = _output(out, folder, "figure.png")
        _command("plot", [kind, *paths], {**options, "out": target, "quiet": options.get("quiet", True)})
        with open(target, "rb") as f:
            return f.read()
