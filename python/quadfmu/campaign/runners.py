"""The two runners of a campaign, and what a worker does with a batch of cases.

- ``native``: :func:`quadfmu.native.run_case` (``qf_run_case``), the whole closed loop in
  Rust through the model layer, one call per case;
- ``fmu``: :func:`quadfmu.masters.run_case_fmu` over the FMUs through fmpy, with one pool per
  process that extracts the FMUs once and resets the instances between cases (fmi2Reset).

Both take the same case (the ``qf_run_case`` spec: controller, plant, controller_parameters,
reference, duration, step, metrics_until, order, connectors, command_delay,
measurement_delay) and give the same Summary (docs/c-api.md), so a row does not depend on
the runner (``tests/python/test_campaign.py`` checks 1e-9 on a sample of cases).

:func:`run_batch` is the task a Dask worker runs: it never raises for a case (a failed case
is a row with outcome ``error``), so that a batch is retried only when its worker dies.
"""

from __future__ import annotations

import math
import os
import signal
import time
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

#: The channels of ``time_saturated``, the axes of the tables.
CHANNELS = ("U1", "U_phi", "U_theta", "U_psi")
AXES = ("x", "y", "z", "psi")
#: Outcomes of a case.
OUTCOMES = ("in_control", "loss_of_control", "stopped", "non_finite", "error")

#: Test hook, for the multi-process tests only: a worker process whose environment sets it
#: to a case_id kills itself (SIGKILL) each time it starts that case (a case that crashes
#: its worker).
KILL_CASE = "QUADFMU_CAMPAIGN_KILL_CASE"

_STATE: Dict[str, Any] = {}


def _native_run() -> Callable[[Mapping[str, Any]], Dict[str, Any]]:
    from .. import native

    return native.run_case


def _fmu_run() -> Callable[[Mapping[str, Any]], Dict[str, Any]]:
    from .. import masters

    pool = masters.FmuPool()  # one per process: the FMUs extracted once, instances reset
    _STATE["fmu_pool"] = pool
    return lambda case: masters.run_case_fmu(case, pool)


_FACTORIES = {"native": _native_run, "fmu": _fmu_run}


def runner(name: str) -> Callable[[Mapping[str, Any]], Dict[str, Any]]:
    """The run function of runner ``name`` in this process (made once, then reused)."""
    fn = _STATE.get(name)
    if fn is None:
        if name not in _FACTORIES:
            raise ValueError(f"unknown runner {name!r} (native, fmu)")
        fn = _STATE[name] = _FACTORIES[name]()
    return fn


def warm(name: str, controllers: Sequence[Any] = ()) -> int:
    """Make runner ``name`` ready in this process (imports, the library; for the fmu runner
    the FMUs that cases of ``controllers``, a spec's, run, extracted and instantiated in its
    pool): run on every worker when a campaign starts, so that this cost is the cluster's
    start, not the first batch's. The process id."""
    runner(name)
    if name == "native":
        from .. import native

        native.library()
    else:
        for identifier in _fmus_of(controllers):
            _STATE["fmu_pool"].instance(identifier)
    return os.getpid()


def build_id(name: str, controllers: Sequence[Any] = ()) -> str:
    """What runner ``name`` runs in this process: the SHA-256 of the library file as it was
    loaded (native), or of the FMU files the cases of ``controllers`` (a spec's) use, as they
    were extracted (fmu); loads or extracts them if not done yet. A campaign folder records
    it, so that a rerun after a rebuild does not mix rows of two builds; a long-lived worker
    that loaded an older file reports the older build."""
    import hashlib

    if name == "native":
        from .. import native

        return f"native {native.build()[:16]}"
    runner(name)
    pool = _STATE["fmu_pool"]
    h = hashlib.sha256()
    for identifier in _fmus_of(controllers):
        h.update(pool.extracted(identifier).sha256.encode())
    return f"fmu {h.hexdigest()[:16]}"


def _fmus_of(controllers: Sequence[Any]) -> List[str]:
    """The FMUs that cases of ``controllers`` (a spec's) instantiate."""
    from ..masters import HELIX, PLANT

    return [HELIX, *dict.fromkeys(c.fmu for c in controllers), PLANT]


def _num(v: Any) -> Optional[float]:
    return None if v is None else float(v)


def metrics_of(summary: Mapping[str, Any]) -> Dict[str, Any]:
    """The outcome and metrics columns of a row, from a case's Summary."""
    table = summary["table"]
    outcome = summary["outcome"]
    lost = summary["loss_of_control_at"]
    stop_reason = None
    if outcome != "Completed":
        stopped = outcome["Stopped"]
        stop_reason = stopped["reason"]
        if lost is None:
            lost = stopped["t"]
    if summary["loss_of_control_at"] is not None:
        kind = "loss_of_control"
    elif stop_reason is not None:
        kind = "stopped"
    elif summary["non_finite"]:
        kind = "non_finite"
    else:
        kind = "in_control"
    row: Dict[str, Any] = {
        "outcome": kind,
        "in_control": kind == "in_control",
        "loss_of_control_at": _num(lost),
        "stop_reason": stop_reason,
        "error": None,
        "time_envelope_violated": _num(summary["time_envelope_violated"]),
        **{f"time_saturated_{c}": _num(v) for c, v in zip(CHANNELS, summary["time_saturated"])},
        "max_tilt": _num(summary["max_tilt"]),
        **{f"rmse_{a}": _num(v) for a, v in zip(AXES, table["rmse"])},
        **{f"iae_{a}": _num(v) for a, v in zip(AXES, table["iae"])},
        "rmse_avg": _num(table["rmse_avg"]),
        "iae_avg": _num(table["iae_avg"]),
        "rmse_xyz": mean_xyz(table["rmse"]),
        "iae_xyz": mean_xyz(table["iae"]),
        "convergence_position": _num(summary["convergence_position"]),
        "convergence_attitude": _num(summary["convergence_attitude"]),
        "non_finite": bool(summary["non_finite"]),
        "simulated": _num(summary["duration"]),
    }
    return row


def mean_xyz(v: Sequence[Optional[float]]) -> Optional[float]:
    """Rule N's J (for RMSE) and the mean IAE: the mean of the x, y, z entries of a table row
    (None if one is missing)."""
    x, y, z = v[0], v[1], v[2]
    if x is None or y is None or z is None:
        return None
    return (float(x) + float(y) + float(z)) / 3.0


#: The metric columns (in order) and their Arrow types: "float", "bool" or "string".
METRIC_COLUMNS: Tuple[Tuple[str, str], ...] = (
    ("outcome", "string"), ("in_control", "bool"), ("loss_of_control_at", "float"),
    ("stop_reason", "string"), ("error", "string"), ("time_envelope_violated", "float"),
    *((f"time_saturated_{c}", "float") for c in CHANNELS), ("max_tilt", "float"),
    *((f"rmse_{a}", "float") for a in AXES), *((f"iae_{a}", "float") for a in AXES),
    ("rmse_avg", "float"), ("iae_avg", "float"), ("rmse_xyz", "float"), ("iae_xyz", "float"),
    ("convergence_position", "float"), ("convergence_attitude", "float"),
    ("non_finite", "bool"), ("simulated", "float"), ("wall_time", "float"))


def error_metrics(message: str) -> Dict[str, Any]:
    row: Dict[str, Any] = {name: None for name, _ in METRIC_COLUMNS}
    row.update(outcome="error", in_control=False, error=message)
    return row


def run_one(name: str, case: Mapping[str, Any], case_id: str = "") -> Dict[str, Any]:
    """The metrics of one case with runner ``name`` (never raises for the case itself)."""
    t0 = time.perf_counter()
    try:
        fn = runner(name)
        _maybe_die(case_id)
        m = metrics_of(fn(case))
    except Exception as exc:  # the case failed: a row that says why
        m = error_metrics(f"{type(exc).__name__}: {exc}")
    m["wall_time"] = time.perf_counter() - t0
    return m


def _maybe_die(case_id: str) -> None:
    if case_id and os.environ.get(KILL_CASE) == case_id:
        os.kill(os.getpid(), signal.SIGKILL)


def run_batch(name: str, items: Sequence[Tuple[str, Mapping[str, Any]]]
              ) -> List[Tuple[str, Dict[str, Any]]]:
    """The task of a worker: (case_id, metrics) for each (case_id, case) of ``items``."""
    return [(cid, run_one(name, case, cid)) for cid, case in items]


def agree(a: Mapping[str, Any], b: Mapping[str, Any], rel: float = 1e-9) -> List[str]:
    """The metric columns on which two rows differ by more than ``rel`` (relative; exact
    zeros compare with an absolute 1e-300)."""
    bad = []
    for name, kind in METRIC_COLUMNS:
        if name in ("wall_time", "error"):
            continue
        x, y = a.get(name), b.get(name)
        if kind != "float" or x is None or y is None:
            if x != y:
                bad.append(name)
            continue
        if math.isnan(x) and math.isnan(y):
            continue
        if abs(x - y) > rel * max(abs(x), abs(y)) + 1e-300:
            bad.append(name)
    return bad
