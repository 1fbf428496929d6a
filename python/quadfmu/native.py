"""The ctypes binding of ``libquadfmu``'s run and post-processing functions (``include/quadfmu.h``,
``docs/c-api.md``).

Every figure of a run, native or through the FMUs, is computed once, in Rust: this module
passes recordings and case specifications in and gives back what the library returns.

- :func:`summarize`: ``qf_summarize``, the Summary of a recorded run (named columns);
- :func:`fit_duration`: ``qf_fit_duration``, the metrics window that best matches Tables 1-2;
- :func:`report`: ``qf_report``, the text of Tables 1-2 beside the paper's, the ranking,
  convergence and outcomes;
- :func:`paper`: ``qf_paper``, the paper's own figures;
- :func:`run_case`: ``qf_run_case``, one closed-loop case run natively;
- :func:`version`: ``qf_version``.

A failed call raises :class:`QuadfmuError` with the library's message (``qf_last_error``); a
library that cannot be found or lacks a function raises :class:`~quadfmu.locate.NotFound`.
"""

from __future__ import annotations

import ctypes
import enum
import hashlib
import json
import math
from ctypes import POINTER, c_char_p, c_double, c_int, c_size_t
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import locate


class Status(enum.IntEnum):
    """``QfStatus`` of ``include/quadfmu.h``."""

    OK = 0
    NULL_ARGUMENT = 1
    NOT_FOUND = 2
    INVALID_ARGUMENT = 3
    NOT_SETTABLE = 4
    ILLEGAL_CALL = 5
    MODEL_ERROR = 6
    PANIC = 7
    STOPPED = 8
    NON_FINITE = 9


class QuadfmuError(RuntimeError):
    """A ``qf_*`` call failed; ``status`` is its :class:`Status`, the message the library's."""

    def __init__(self, status: int, message: str):
        try:
            self.status: int = Status(status)
            name = Status(status).name
        except ValueError:
            self.status, name = status, f"status {status}"
        super().__init__(f"{message} [{name}]")


_OUT = POINTER(c_char_p)
#: Signatures of the functions used: name -> (argument types, result type).
_SIGNATURES: Dict[str, Tuple[list, Any]] = {
    "qf_version": ([], c_char_p),
    "qf_last_error": ([], c_char_p),
    "qf_summarize": ([POINTER(c_char_p), c_size_t, POINTER(c_double), c_size_t, c_double,
                      c_double, c_double, c_double, c_double, c_char_p, _OUT], c_int),
    "qf_fit_duration": ([POINTER(c_char_p), c_size_t, POINTER(c_double), c_size_t, c_double,
                         c_char_p, _OUT], c_int),
    "qf_report": ([c_char_p, _OUT], c_int),
    "qf_paper": ([_OUT], c_int),
    "qf_run_case": ([c_char_p, _OUT], c_int),
}

_LIB: Optional[ctypes.CDLL] = None
_LIB_SHA256: Optional[str] = None


def library() -> ctypes.CDLL:
    """The loaded library (found by :func:`quadfmu.locate.library`, loaded once)."""
    global _LIB, _LIB_SHA256
    if _LIB is None:
        path = locate.library()
        sha = hashlib.sha256(path.read_bytes()).hexdigest()
        _LIB, _LIB_SHA256 = load(path), sha
    return _LIB


def build() -> str:
    """The SHA-256 of the library file as :func:`library` loaded it (loads it if not yet)."""
    library()
    assert _LIB_SHA256 is not None
    return _LIB_SHA256


def load(path: Path) -> ctypes.CDLL:
    """Load the library at ``path`` and declare the signatures of the functions used."""
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as exc:
        raise locate.NotFound(f"cannot load the quadfmu library {path}: {exc}") from exc
    for name, (argtypes, restype) in _SIGNATURES.items():
        try:
            fn = getattr(lib, name)
        except AttributeError:
            raise locate.NotFound(
                f"the quadfmu library {path} has no function {name}: it is older than this "
                "package; rebuild it (`cargo build --release --lib`)") from None
        fn.argtypes, fn.restype = argtypes, restype
    return lib


def _call(name: str, *args: Any) -> str:
    """Call ``name`` with ``args`` and a final ``char **out``; the text it points to."""
    lib = library()
    out = c_char_p()
    status = getattr(lib, name)(*args, ctypes.byref(out))
    if status != Status.OK:
        raise QuadfmuError(status, lib.qf_last_error().decode("utf-8", "replace"))
    # The text is the library's until its next call on this thread: .value copies it.
    return (out.value or b"").decode()


def _columns(names: Sequence[str], data: np.ndarray) -> Tuple[Any, np.ndarray, int]:
    """C arguments of a recording: the names array, the row-major data (kept alive by the
    caller) and the number of rows."""
    data = np.ascontiguousarray(data, dtype=np.float64)
    if data.ndim != 2 or data.shape[1] != len(names):
        raise ValueError(f"data must have one column per name ({len(names)}), "
                         f"got shape {data.shape}")
    c_names = (c_char_p * len(names))(*[n.encode() for n in names])
    return c_names, data, data.shape[0]


def version() -> str:
    """The library version, e.g. ``"0.1.0"``."""
    return library().qf_version().decode()


def summarize(names: Sequence[str], data: np.ndarray, step: float,
              thrust_limits: Tuple[float, float], metrics_until: float,
              stopped: Optional[Tuple[float, str]] = None) -> Dict[str, Any]:
    """The Summary (``src/core/scenario.rs``) of a recorded run, as a JSON dict.

    ``data`` has one row per sample and one column per name of ``names`` (FMU variable
    names, see ``qf_summarize``); ``step`` is the sample interval, ``thrust_limits`` the
    run's (U1_min, U1_max), ``stopped`` the (time, reason) of the step an FMU refused.
    """
    c_names, rows, n = _columns(names, data)
    t_stop, reason = stopped if stopped is not None else (math.nan, None)
    text = _call("qf_summarize", c_names, len(names),
                 rows.ctypes.data_as(POINTER(c_double)), n, step, thrust_limits[0],
                 thrust_limits[1], metrics_until, t_stop,
                 reason.encode() if reason is not None else None)
    summary: Dict[str, Any] = json.loads(text)
    return summary


def fit_duration(names: Sequence[str], data: np.ndarray, step: float,
                 controller: str) -> Tuple[float, float]:
    """(T, mean |ln(ours/paper)|): the metrics window in [3, 20] s that best matches the
    paper's Tables 1-2 (x, y, z) for a recorded run of ``controller``."""
    c_names, rows, n = _columns(names, data)
    t, err = json.loads(_call("qf_fit_duration", c_names, len(names),
                              rows.ctypes.data_as(POINTER(c_double)), n, step,
                              controller.encode()))
    return float(t), float(err)


def report(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """The text of Tables 1-2 beside the paper's, the ranking, the convergence times and the
    outcomes, for the summaries of PPASMC, ASMC and APID (the native ``paper`` binary's)."""
    return _call("qf_report", json.dumps(summaries, allow_nan=False).encode())


def paper() -> Dict[str, Any]:
    """The paper's figures per controller: ``table`` (Tables 1-2), ``convergence_position_s``
    and ``convergence_attitude_s`` (section 4)."""
    doc: Dict[str, Any] = json.loads(_call("qf_paper"))
    return doc


def run_case(spec: Mapping[str, Any]) -> Dict[str, Any]:
    """Run one closed-loop case natively (``qf_run_case``) and return its Summary.

    ``spec`` fields (all optional): ``controller``, ``plant``, ``controller_parameters``,
    ``reference`` (parameters by FMU variable name), ``duration``, ``step``,
    ``metrics_until``, ``order`` (``"gauss_seidel"`` or ``"jacobi"``), ``connectors``
    (``"propagated"``, ``"start_values"`` or ``"zero"``), ``command_delay``,
    ``measurement_delay`` (samples).
    """
    summary: Dict[str, Any] = json.loads(_call("qf_run_case",
                                               json.dumps(spec, allow_nan=False).encode()))
    return summary
