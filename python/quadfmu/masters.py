"""Co-simulation masters through the FMUs with fmpy, and the masters table.

:func:`run_case_fmu` runs one closed-loop case, described by the dict of
:func:`quadfmu.native.run_case` (the Rust ``CaseSpec`` of ``src/model/master.rs``), through
the three FMUs, with the semantics of the Rust reference master call for call:

- the parameters are set by FMU variable name (in sorted order, as the Rust ``BTreeMap``),
  each with the setter of its declared type; then reference, controller and plant are
  initialized, in that order;
- the connectors before the first exchange: ``propagated`` sets the plant's initial states
  and the reference on the controller and reads its commands; ``start_values`` and ``zero``
  set the controller's inputs and the plant's commands to the declared start values or to 0;
- the measurement and command delay lines (``measurement_delay``, ``command_delay`` samples)
  are primed with those connector values;
- each step k from t_k (accumulated t + h, as the FMUs compute their time): read the
  reference, the plant states and the disturbance; ``gauss_seidel``: set the (delayed) states
  and the reference on the controller, then read its commands and every output; ``jacobi``:
  read the commands and every output first (still from the previous inputs), then set the
  inputs; a non-finite command ends the run before sample k; set the (delayed) command on
  the plant and step it (a refused plant step ends the run before sample k); read what it
  applied; record sample k; step the controller, then the reference (a refused step ends
  the run after sample k);
- the summary is the library's (``qf_summarize``) of the recording, thrust limits included.

So a case gives the summary of ``native.run_case`` to the bit (``tests/python/test_masters.py``).
The FMU instances are reused across cases: :class:`FmuPool` extracts each FMU once and keeps
one instance per identifier, reset (``fmi2Reset``) between cases; :func:`run_case_fmu`
without a pool uses one pool per thread.

The masters table (:func:`masters_table`, ``quadfmu masters``) drives every controller FMU
under the masters of issue 8 (:data:`MASTERS`): the direct Gauss-Seidel order
(:func:`quadfmu.closed_loop.run_closed_loop`), fmpy's ``simulate_ssp`` on the SSP of
:mod:`quadfmu.cosim`, Jacobi masters whose connectors start propagated, at the start values
and at zero, a one-sample command delay, and the printed thrust limits; for each it reports
whether the vehicle stayed in control (the plant's ``loss_of_control`` outputs and its one
``fmi2Warning``, or a refused step) and the x/y/z RMSE and IAE against the direct run.
"""

from __future__ import annotations

import atexit
import hashlib
import io
import math
import re
import shutil
import tempfile
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import (Any, Callable, Deque, Dict, List, Mapping, Optional, Sequence, Set,
                    Tuple, Union)

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Discard, fmi2Error, fmi2OK, fmi2Terminated, fmi2Warning

from . import locate
from .fmu import Fmu, LogRecord, recording
from .result import (APPLIED, COMMANDS, CONTROLLER_FMUS, REFERENCE, STATES,
                     ClosedLoopResult)
from .paper import METRICS_WINDOW
from .paper import PRINTED_LIMITS as PRINTED_LIMITS_SCENARIO
from .summary import summarize

PLANT = "QuadrotorPlant"
HELIX = "HelixReference"
#: Master orders and connector starts of ``CaseSpec``.
ORDERS = ("gauss_seidel", "jacobi")
CONNECTORS = ("propagated", "start_values", "zero")
#: Largest delay accepted, samples; most steps of one case (``src/model/master.rs``).
MAX_DELAY = 10_000
MAX_STEPS = 100_000_000
#: Names of the FMI statuses, by value.
STATUS_NAMES = {0: "fmi2OK", 1: "fmi2Warning", 2: "fmi2Discard", 3: "fmi2Error",
                4: "fmi2Fatal", 5: "fmi2Pending"}

ParamValue = Union[bool, int, float]


class CaseError(ValueError):
    """A case the master refuses (as ``qf_run_case`` refuses it), or an FMU call outside a
    step that failed; the message names what."""


# ------------------------------------------------------------------ the case


def _number(what: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise CaseError(f"spec: {what}: a number is needed, got {v!r}")
    return float(v)


def _count(what: str, v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v < 0:
        raise CaseError(f"spec: {what}: a non-negative integer is needed, got {v!r}")
    return v


def _params(what: str, v: Any) -> Dict[str, ParamValue]:
    if not isinstance(v, Mapping):
        raise CaseError(f"spec: {what}: a map of parameters by name is needed, got {v!r}")
    out: Dict[str, ParamValue] = {}
    for name, value in v.items():
        if not isinstance(name, str) or not isinstance(value, (bool, int, float)):
            raise CaseError(f"spec: {what}.{name}: a number or a Boolean is needed, "
                            f"got {value!r}")
        out[name] = value
    return out


def _rust_round(x: float) -> float:
    """``f64::round``: half away from zero (x >= 0 here)."""
    f = math.floor(x)
    return f + 1.0 if x - f >= 0.5 else f


@dataclass(frozen=True)
class Case:
    """One closed-loop case: the fields of the Rust ``CaseSpec``, with its defaults."""

    controller: str = "PPASMC"
    plant: Mapping[str, ParamValue] = field(default_factory=dict)
    controller_parameters: Mapping[str, ParamValue] = field(default_factory=dict)
    reference: Mapping[str, ParamValue] = field(default_factory=dict)
    duration: float = 20.0
    step: float = 1e-3
    metrics_until: float = 10.0
    order: str = "gauss_seidel"
    connectors: str = "propagated"
    command_delay: int = 0
    measurement_delay: int = 0

    FIELDS = ("controller", "plant", "controller_parameters", "reference", "duration", "step",
              "metrics_until", "order", "connectors", "command_delay", "measurement_delay")

    @classmethod
    def of(cls, spec: Union["Case", Mapping[str, Any]]) -> "Case":
        """The case of a ``native.run_case`` dict (every field optional, none unknown),
        checked as ``qf_run_case`` checks it before running."""
        if isinstance(spec, Case):
            return spec
        if not isinstance(spec, Mapping):
            raise CaseError(f"spec: a map is needed, got {type(spec).__name__}")
        unknown = [k for k in spec if k not in cls.FIELDS]
        if unknown:
            raise CaseError(f"spec: unknown field `{unknown[0]}`, expected one of "
                            + ", ".join(f"`{f}`" for f in cls.FIELDS))
        d = cls()
        controller = spec.get("controller", d.controller)
        if not isinstance(controller, str):
            raise CaseError(f"spec: controller: a string is needed, got {controller!r}")
        order = spec.get("order", d.order)
        if order not in ORDERS:
            raise CaseError(f"spec: order: unknown variant {order!r}, expected one of {ORDERS}")
        connectors = spec.get("connectors", d.connectors)
        if connectors not in CONNECTORS:
            raise CaseError(f"spec: connectors: unknown variant {connectors!r}, expected one "
                            f"of {CONNECTORS}")
        case = cls(
            controller=controller,
            plant=_params("plant", spec.get("plant", {})),
            controller_parameters=_params("controller_parameters",
                                          spec.get("controller_parameters", {})),
            reference=_params("reference", spec.get("reference", {})),
            duration=_number("duration", spec.get("duration", d.duration)),
            step=_number("step", spec.get("step", d.step)),
            metrics_until=_number("metrics_until", spec.get("metrics_until", d.metrics_until)),
            order=order,
            connectors=connectors,
            command_delay=_count("command_delay", spec.get("command_delay", 0)),
            measurement_delay=_count("measurement_delay", spec.get("measurement_delay", 0)),
        )
        case.steps()  # the checks of run_case
        return case

    def steps(self) -> int:
        """The number of communication steps; raises :class:`CaseError` where ``run_case``
        refuses the case."""
        if self.controller not in CONTROLLER_FMUS:
            raise CaseError(f"unknown controller '{self.controller}'")
        if not (self.step > 0.0 and math.isfinite(self.step)):
            raise CaseError(f"step must be finite and > 0, got {self.step}")
        if not (self.duration >= 0.0 and math.isfinite(self.duration)):
            raise CaseError(f"duration must be finite and >= 0, got {self.duration}")
        steps = _rust_round(self.duration / self.step)
        if steps > MAX_STEPS:
            raise CaseError(f"{steps} steps exceed the limit of {MAX_STEPS}")
        if self.command_delay > MAX_DELAY or self.measurement_delay > MAX_DELAY:
            raise CaseError(f"a delay above {MAX_DELAY} samples")
        return int(steps)

    def spec(self) -> Dict[str, Any]:
        """The case as a ``native.run_case`` dict (every field)."""
        return {f: (dict(v) if isinstance(v, Mapping) else v)
                for f in self.FIELDS for v in (getattr(self, f),)}


# ------------------------------------------------------------------ the pool


@dataclass
class _Extracted:
    path: Path
    md: Any
    unzipdir: str
    sha256: str  # of the .fmu file as it was extracted


class FmuPool:
    """The FMUs of one folder (default :func:`quadfmu.locate.fmu_dir`), each extracted once,
    and one instance per identifier, reused across cases.

    :meth:`instance` gives an instance as after ``fmi2Instantiate`` and
    ``fmi2SetupExperiment``: a fresh one, or the previous one after ``fmi2Reset`` (a new one
    if the reset fails or the instance is broken). A case uses three different identifiers,
    so one instance per identifier is enough. Not thread-safe: use one pool per thread (the
    default pool of :func:`run_case_fmu` is per thread). :meth:`close` frees the instances
    and removes the extractions.
    """

    def __init__(self, dist: Optional[Path] = None):
        self.dist = Path(dist) if dist is not None else None
        self._extracted: Dict[str, _Extracted] = {}
        self._instances: Dict[str, Fmu] = {}
        #: Instances made and resets done (for tests and diagnostics).
        self.created = 0
        self.resets = 0

    def __enter__(self) -> "FmuPool":
        return self

    def __reduce__(self) -> Tuple[Any, Tuple[Optional[Path]]]:
        """A pool pickles as its folder (e.g. sent to a Dask worker): the copy extracts and
        instantiates its own FMUs there."""
        return (FmuPool, (self.dist,))

    def __exit__(self, *exc: object) -> None:
        self.close()

    def extracted(self, identifier: str) -> _Extracted:
        """The FMU ``identifier``: its path, model description and extraction folder."""
        e = self._extracted.get(identifier)
        if e is None:
            folder = self.dist if self.dist is not None else locate.fmu_dir()
            path = locate.fmu(identifier, folder)
            # One read: the hash is of the bytes extracted, even if the file is rebuilt
            # meanwhile.
            data = Path(path).read_bytes()
            unzipdir = extract(io.BytesIO(data))
            e = _Extracted(path, read_model_description(unzipdir), unzipdir,
                           hashlib.sha256(data).hexdigest())
            self._extracted[identifier] = e
        return e

    def instance(self, identifier: str) -> Fmu:
        """An instance of ``identifier`` in the instantiated state (start values, time 0)."""
        f = self._instances.get(identifier)
        if f is not None:
            try:
                if f.phase == "fatal":
                    raise RuntimeError("a fatal instance cannot be reset")
                f.reset()
                self.resets += 1
            except Exception:
                f.close()
                f = None
        if f is None:
            e = self.extracted(identifier)
            f = Fmu(e.path, identifier, unzipdir=e.unzipdir, model_description=e.md)
            self.created += 1
            self._instances[identifier] = f
        return f

    def close(self) -> None:
        """Free every instance and remove the extractions; the pool can be used again."""
        for f in self._instances.values():
            try:
                f.close()
            except Exception:
                pass
        self._instances.clear()
        for e in self._extracted.values():
            shutil.rmtree(e.unzipdir, ignore_errors=True)
        self._extracted.clear()


_LOCAL = threading.local()
_POOLS: List[FmuPool] = []
_POOLS_LOCK = threading.Lock()


def default_pool() -> FmuPool:
    """This thread's pool (closed at exit)."""
    pool: Optional[FmuPool] = getattr(_LOCAL, "pool", None)
    if pool is None:
        pool = FmuPool()
        _LOCAL.pool = pool
        with _POOLS_LOCK:
            _POOLS.append(pool)
    return pool


@atexit.register
def _close_pools() -> None:
    with _POOLS_LOCK:
        for pool in _POOLS:
            pool.close()
        _POOLS.clear()


# ------------------------------------------------------------------ one case


@dataclass
class CaseRun:
    """A case run through the FMUs: its summary (that of ``native.run_case``) and what the
    FMUs reported."""

    case: Case
    summary: Dict[str, Any]
    result: ClosedLoopResult
    #: The worst status fmi2DoStep returned (or was refused with), per FMU identifier.
    statuses: Dict[str, int]
    #: The identifier of the FMU whose step was refused (or ``"master"`` for a non-finite
    #: command), None if the run reached its end.
    refused_by: Optional[str]
    #: The plant's ``loss_of_control`` and ``loss_of_control_time`` at the end of the run.
    loss_of_control: bool
    loss_of_control_time: Optional[float]
    #: The plant's ``fmi2Terminated`` status at the end (it asked the master to stop).
    terminated: bool
    #: Every message the FMUs logged during the run.
    messages: List[LogRecord]

    @property
    def stopped(self) -> Optional[Tuple[float, str]]:
        return self.result.stopped

    def warnings(self, instance: str = PLANT) -> List[LogRecord]:
        """The messages ``instance`` logged with status fmi2Warning."""
        return [m for m in self.messages if m.instance == instance and m.status == fmi2Warning]


def _set_parameters(fmu: Fmu, params: Mapping[str, ParamValue]) -> None:
    """Set parameters by name, as ``set_params`` of the Rust master (same checks)."""
    ident = fmu.md.coSimulation.modelIdentifier
    for name in sorted(params):  # the Rust master's BTreeMap order
        v = params[name]
        var = fmu.vars.get(name)
        if var is None:
            raise CaseError(f"{ident}: {ident} has no variable named '{name}'")
        if var.causality != "parameter":
            raise CaseError(f"{ident}.{name} is not a parameter")
        vr = [var.valueReference]
        try:
            if var.type == "Real" and not isinstance(v, bool):
                fmu.slave.setReal(vr, [float(v)])
            elif (var.type == "Integer" and not isinstance(v, bool) and float(v).is_integer()
                  and abs(v) < 2e9):
                fmu.slave.setInteger(vr, [int(v)])
            elif var.type == "Boolean" and isinstance(v, bool):
                fmu.slave.setBoolean(vr, [v])
            else:
                raise CaseError(f"{ident}.{name}: a {var.type} value is needed, got {v!r}")
        except FMICallException as exc:
            fmu.failed(exc)
            raise CaseError(f"{ident}.{name}: {fmu.error}") from None


def _start_values(fmu: Fmu, names: Sequence[str]) -> List[float]:
    """The declared start values of ``names`` (0 for a variable without a Real start)."""
    out = []
    for n in names:
        var = fmu.vars[n]
        out.append(float(var.start) if var.type == "Real" and var.start not in (None, "")
                   else 0.0)
    return out


_PREFIX = re.compile(r"^fmi2\w+: ")


def _reason(fmu: Fmu) -> str:
    """Why ``fmu`` refused its step, as the Rust master words it (the FMU's message without
    the FMI function's name)."""
    return _PREFIX.sub("", fmu.error or "", count=1)


def run_case_detailed(case: Union[Case, Mapping[str, Any]],
                      pool: Optional[FmuPool] = None) -> CaseRun:
    """Run ``case`` through the FMUs of ``pool`` (default: this thread's); the summary and
    what the FMUs reported (statuses, messages, the plant's loss-of-control outputs)."""
    spec = Case.of(case)
    n = spec.steps()
    pool = pool if pool is not None else default_pool()
    with recording() as messages:
        ref = pool.instance(HELIX)
        ctl = pool.instance(spec.controller)
        plant = pool.instance(PLANT)
        keys = {ref.key, ctl.key, plant.key}
        try:
            return _run(spec, n, ref, ctl, plant, messages, keys)
        except FMICallException as exc:
            # a get or set outside the steps (e.g. an output that is not finite): the FMU
            # logged why
            failed = [m for m in messages if m.status >= fmi2Error and m.key in keys]
            why = f"{failed[-1].instance}: {failed[-1].message}" if failed else str(exc)
            raise CaseError(why) from None


def run_case_fmu(case: Union[Case, Mapping[str, Any]],
                 pool: Optional[FmuPool] = None) -> Dict[str, Any]:
    """The Summary of ``case`` (a ``native.run_case`` dict) run through the FMUs with fmpy:
    the same dict as ``native.run_case(case)``, to the bit."""
    return run_case_detailed(case, pool).summary


def _run(spec: Case, n: int, ref: Fmu, ctl: Fmu, plant: Fmu, messages: List[LogRecord],
         keys: Set[int]) -> CaseRun:
    _set_parameters(plant, spec.plant)
    _set_parameters(ctl, spec.controller_parameters)
    _set_parameters(ref, spec.reference)
    for f in (ref, ctl, plant):
        try:
            f.initialize()
        except FMICallException:
            raise CaseError(f"{f.md.coSimulation.modelIdentifier}: {f.error}") from None
    rs, ps, cs = ref.slave, plant.slave, ctl.slave
    vr_ref, vr_state = ref.vrs(REFERENCE), plant.vrs(STATES)
    vr_ctl_in, vr_ctl_cmd = ctl.vrs(STATES + REFERENCE), ctl.vrs(COMMANDS)
    vr_plant_in = plant.vrs(COMMANDS)
    vr_applied, vr_dist = plant.vrs(APPLIED), plant.vrs(["disturbance"])
    out_names = ctl.outputs()
    rd_out = ctl.reader(out_names)
    limits = tuple(ps.getReal(plant.vrs(["U1_min", "U1_max"])))

    # The connectors before the first exchange.
    x0, r0 = ps.getReal(vr_state), rs.getReal(vr_ref)
    if spec.connectors == "propagated":
        cs.setReal(vr_ctl_in, x0 + r0)
        x_conn, u_conn = x0, cs.getReal(vr_ctl_cmd)
    else:
        if spec.connectors == "start_values":
            cin = _start_values(ctl, STATES + REFERENCE)
            x_conn, r_conn = cin[:len(STATES)], cin[len(STATES):]
            u_conn = _start_values(plant, COMMANDS)
        else:
            x_conn, r_conn, u_conn = ([0.0] * len(STATES), [0.0] * len(REFERENCE),
                                      [0.0] * len(COMMANDS))
        cs.setReal(vr_ctl_in, x_conn + r_conn)
        ps.setReal(vr_plant_in, u_conn)
    measured: Deque[List[float]] = deque([x_conn] * spec.measurement_delay)
    commanded: Deque[List[float]] = deque([u_conn] * spec.command_delay)

    h = spec.step
    t = np.empty(n)
    states = np.empty((n, len(STATES)))
    reference = np.empty((n, len(REFERENCE)))
    outs = np.empty((n, len(out_names)))
    applied = np.empty((n, len(APPLIED)))
    dist = np.empty(n)
    statuses = {f.md.coSimulation.modelIdentifier: fmi2OK for f in (ref, ctl, plant)}
    stopped: Optional[Tuple[float, str]] = None
    refused_by: Optional[str] = None
    recorded = n
    jacobi = spec.order == "jacobi"
    tk = 0.0
    for k in range(n):
        r = rs.getReal(vr_ref)
        x = ps.getReal(vr_state)
        d = ps.getReal(vr_dist)[0]
        if jacobi:
            u = cs.getReal(vr_ctl_cmd)
            rd_out.read_into(outs[k])
            measured.append(x)
            cs.setReal(vr_ctl_in, measured.popleft() + r)
        else:
            measured.append(x)
            cs.setReal(vr_ctl_in, measured.popleft() + r)
            u = cs.getReal(vr_ctl_cmd)
            rd_out.read_into(outs[k])
        commanded.append(u)
        u_applied = commanded.popleft()
        bad = next((v for v in u if not math.isfinite(v)), None)
        if bad is not None:
            stopped, refused_by, recorded = (
                (tk, f"controller command not finite ({bad}): {dict(zip(COMMANDS, u))}"),
                "master", k)
            break
        ps.setReal(vr_plant_in, u_applied)
        why = _step((plant,), tk, h, statuses)
        if why is not None:
            stopped, refused_by, recorded = (tk, why[1]), why[0], k
            break
        applied[k] = ps.getReal(vr_applied)
        t[k], states[k], reference[k], dist[k] = tk, x, r, d
        why = _step((ctl, ref), tk, h, statuses)
        if why is not None:
            stopped, refused_by, recorded = (tk, why[1]), why[0], k + 1
            break
        tk += h

    k = recorded
    res = ClosedLoopResult(
        controller=spec.controller, step=h, t=t[:k], states=states[:k],
        reference=reference[:k],
        outputs={name: outs[:k, i] for i, name in enumerate(out_names)},
        plant_outputs={**{name: applied[:k, i] for i, name in enumerate(APPLIED)},
                       "disturbance": dist[:k]},
        stopped=stopped,
        parameters={"plant": dict(spec.plant), "controller": dict(spec.controller_parameters),
                    "reference": dict(spec.reference)},
        thrust_limits=(float(limits[0]), float(limits[1])),
    )
    loss = bool(ps.getBoolean(plant.vrs(["loss_of_control"]))[0])
    loss_t = ps.getReal(plant.vrs(["loss_of_control_time"]))[0]
    terminated = False
    if plant.phase in ("initialized", "step_failed"):
        try:
            terminated = bool(ps.getBooleanStatus(fmi2Terminated))
        except FMICallException:
            pass
    return CaseRun(case=spec, summary=summarize(res, spec.metrics_until), result=res,
                   statuses=statuses, refused_by=refused_by, loss_of_control=loss,
                   loss_of_control_time=loss_t if loss else None, terminated=terminated,
                   messages=[m for m in messages if m.key in keys])


def _step(fmus: Sequence[Fmu], t: float, h: float,
          statuses: Dict[str, int]) -> Optional[Tuple[str, str]]:
    """Step ``fmus`` in turn; None, or (identifier, reason) of the first that refused."""
    for f in fmus:
        ident = f.md.coSimulation.modelIdentifier
        try:
            status = f.do_step(t, h)
        except FMICallException as exc:
            statuses[ident] = max(statuses[ident], int(getattr(exc, "status", fmi2Error)))
            return ident, _reason(f)
        if status > statuses[ident]:
            statuses[ident] = status
    return None


# ------------------------------------------------------------------ the masters table

#: The printed thrust limits (section 4), given to plant and controller: the paper scenario's.
PRINTED_LIMITS: Dict[str, float] = dict(PRINTED_LIMITS_SCENARIO.limits)
#: ``on_loss_of_control`` of the plant: one warning and go on, stop (fmi2Discard,
#: fmi2Terminated) or fail (fmi2Error).
ON_LOSS = {"warn": 0, "stop": 1, "error": 2}
#: The plant's message at a loss of control, and the time it gives.
_LOSS_MESSAGE = re.compile(r"loss of control at t = ([-+0-9.eE]+) s")
#: The model and time a refused step names ("<model> at t = <t>: ...").
_REFUSER = re.compile(r"^\S+ at t = [-+0-9.eE]+: ")
_AT_TIME = re.compile(r" at t = ([-+0-9.eE]+)")
#: The plant's instance names in the masters (pool, direct master, SSP component).
_PLANT_INSTANCES = (PLANT, "plant")


@dataclass
class MasterRun:
    """One controller FMU under one master: what it reported and its Tables 1-2 figures."""

    master: str
    controller: str
    #: The Summary of the run's recording (None if the master returned none: simulate_ssp
    #: raises when a step is refused).
    summary: Optional[Dict[str, Any]]
    #: (t, reason) of the refused step, or None.
    stopped: Optional[Tuple[float, str]]
    #: Status of the refused step (fmi2Discard, fmi2Error ...) and the FMU that refused it.
    stop_status: Optional[int]
    stopped_by: Optional[str]
    #: When the plant reported a loss of control (its output, or its message), s.
    loss_reported_at: Optional[float]
    #: How it was reported: "output loss_of_control", "fmi2Warning", "fmi2Discard" ...
    loss_reported_by: List[str]
    #: The worst status of any call (returned, or logged with a message).
    worst_status: int
    messages: List[LogRecord]
    seconds: float

    @property
    def trace_loss_at(self) -> Optional[float]:
        """The first recorded sample with the tilt beyond pi/2 (the summary's), s."""
        return None if self.summary is None else self.summary["loss_of_control_at"]

    @property
    def in_control(self) -> bool:
        """Completed, and no loss of control reported or recorded."""
        return (self.stopped is None and self.loss_reported_at is None
                and self.trace_loss_at is None)

    @property
    def silent(self) -> bool:
        """The vehicle was lost (tilt beyond pi/2 in the recording) and nothing said so: no
        status worse than fmi2OK and no message. Must never be true."""
        lost = self.trace_loss_at is not None or self.loss_reported_at is not None
        return lost and self.worst_status == fmi2OK and not self.messages

    def metrics(self) -> Optional[Tuple[List[float], List[float]]]:
        """(x, y, z RMSE, x, y, z IAE), or None without a summary."""
        if self.summary is None:
            return None
        t = self.summary["table"]
        num = [math.nan if v is None else float(v) for v in (*t["rmse"][:3], *t["iae"][:3])]
        return num[:3], num[3:]

    def relative(self, direct: "MasterRun") -> Optional[Tuple[List[float], List[float]]]:
        """(x, y, z RMSE, x, y, z IAE) relative to ``direct``'s: ours / direct - 1."""
        a, b = self.metrics(), direct.metrics()
        if a is None or b is None:
            return None
        return ([x / y - 1.0 for x, y in zip(a[0], b[0])],
                [x / y - 1.0 for x, y in zip(a[1], b[1])])

    def outcome(self) -> str:
        """In control, or the loss of control and the stop, with times and how reported."""
        parts = []
        if self.loss_reported_at is not None:
            parts.append(f"loss of control at {self.loss_reported_at:.3f} s "
                         f"({', '.join(self.loss_reported_by)})")
        elif self.trace_loss_at is not None:
            parts.append(f"SILENT loss of control at {self.trace_loss_at:.3f} s"
                         if self.silent else
                         f"loss of control at {self.trace_loss_at:.3f} s (not reported by "
                         "the plant)")
        if self.stopped is not None:
            status = STATUS_NAMES.get(self.stop_status or fmi2Error, str(self.stop_status))
            why = _REFUSER.sub("", _PREFIX.sub("", self.stopped[1], count=1), count=1)
            why = re.sub(r"^controller stopped: invalid internal state ", "", why)
            why = re.sub(r"^(\w+): \S+ is beyond its sane bound .*", r"\1 beyond its sane bound",
                         why)
            why = why if len(why) <= 60 else why[:57] + "..."
            parts.append(f"stopped at {self.stopped[0]:.3f} s: {self.stopped_by} {status} "
                         f"({why})")
        return "; ".join(parts) if parts else "in control"


def _plant_loss(messages: Sequence[LogRecord]) -> Tuple[Optional[float], List[str]]:
    """The loss of control the plant logged: (time, [status name]), or (None, [])."""
    for m in messages:
        if m.instance in _PLANT_INSTANCES:
            hit = _LOSS_MESSAGE.search(m.message)
            if hit:
                return float(hit.group(1)), [STATUS_NAMES.get(m.status, str(m.status))]
    return None, []


def _worst(messages: Sequence[LogRecord], *statuses: int) -> int:
    return int(max([fmi2OK, *statuses, *(m.status for m in messages)]))


def _limits_params(plant: Mapping[str, ParamValue], limits: bool) -> Tuple[Dict[str, ParamValue],
                                                                           Dict[str, ParamValue]]:
    lim = dict(PRINTED_LIMITS) if limits else {}
    return {**lim, **plant}, lim


def _fmpy_master(order: str, connectors: str, command_delay: int = 0,
                 limits: bool = False) -> Callable[..., MasterRun]:
    """A master of :func:`run_case_detailed`."""

    def run(key: str, controller: str, duration: float, step: float,
            plant: Mapping[str, ParamValue], pool: FmuPool, work: Path) -> MasterRun:
        p, c = _limits_params(plant, limits)
        t0 = time.perf_counter()
        r = run_case_detailed({"controller": controller, "plant": p, "controller_parameters": c,
                               "duration": duration, "step": step, "order": order,
                               "connectors": connectors, "command_delay": command_delay,
                               "metrics_until": min(duration, METRICS_WINDOW)}, pool)
        loss_at, how = _plant_loss(r.messages)
        if r.loss_of_control:
            loss_at = r.loss_of_control_time
            how = ["output loss_of_control", *how]
        stop_status = r.statuses.get(r.refused_by or "") if r.refused_by else None
        return MasterRun(key, controller, r.summary, r.stopped, stop_status, r.refused_by,
                         loss_at, how, _worst(r.messages, *r.statuses.values()), r.messages,
                         time.perf_counter() - t0)

    return run


def _direct_master(key: str, controller: str, duration: float, step: float,
                   plant: Mapping[str, ParamValue], pool: FmuPool, work: Path) -> MasterRun:
    """The direct Gauss-Seidel master of :mod:`quadfmu.closed_loop`."""
    from .closed_loop import run_closed_loop
    from .paper import controller_outputs

    t0 = time.perf_counter()
    with recording() as log:
        folder = pool.dist if pool.dist is not None else locate.fmu_dir()
        res = run_closed_loop(controller, duration=duration, step=step, dist=folder,
                              plant_parameters=dict(plant),
                              record_outputs=controller_outputs(controller, folder),
                              record_plant=(*APPLIED, "disturbance"), stop_on_error=True)
    messages = list(log)
    loss_at, how = _plant_loss(messages)
    stop_status = by = None
    if res.stopped is not None:
        failed = [m for m in messages if m.status >= fmi2Discard]
        stop_status = failed[-1].status if failed else fmi2Error
        by = _model_of(failed[-1].instance, controller) if failed else None
    summary = summarize(res, min(duration, METRICS_WINDOW))
    return MasterRun(key, controller, summary, res.stopped, stop_status, by, loss_at, how,
                     _worst(messages), messages, time.perf_counter() - t0)


def _model_of(instance: str, controller: str) -> str:
    """The FMU of an instance name of the direct master or the SSP."""
    return {"plant": PLANT, "reference": HELIX, "controller": controller}.get(instance, instance)


def _ssp_master(key: str, controller: str, duration: float, step: float,
                plant: Mapping[str, ParamValue], pool: FmuPool, work: Path) -> MasterRun:
    """fmpy's ``simulate_ssp`` on the SSP of :func:`quadfmu.cosim.build_ssp` (connectors at
    0, Jacobi stepping)."""
    from . import cosim

    t0 = time.perf_counter()
    ssp = work / f"{controller}.ssp"
    if not ssp.exists():
        cosim.build_ssp(ssp, controller, pool.dist)
    summary = None
    stopped: Optional[Tuple[float, str]] = None
    stop_status = by = None
    with recording() as log:
        try:
            res = cosim.run_ssp(ssp, duration, step,
                                parameters={"plant": dict(plant)} if plant else None)
        except FMICallException as exc:
            res = None
            stop_status = int(getattr(exc, "status", fmi2Error))
    messages = list(log)
    if res is not None:
        summary = summarize(res, min(duration, METRICS_WINDOW))
    else:
        failed = [m for m in messages if m.status >= fmi2Discard]
        why = failed[-1].message if failed else "simulate_ssp raised"
        by = _model_of(failed[-1].instance, controller) if failed else None
        hit = _AT_TIME.search(why)
        # the model names the step's start when it fails (fmi2Error), its end when it asks
        # to stop (fmi2Discard)
        at = float(hit.group(1)) if hit else math.nan
        stopped = (at - step if stop_status == fmi2Discard else at, _PREFIX.sub("", why))
    loss_at, how = _plant_loss(messages)
    return MasterRun(key, controller, summary, stopped, stop_status, by, loss_at, how,
                     _worst(messages, stop_status or fmi2OK), messages,
                     time.perf_counter() - t0)


@dataclass(frozen=True)
class Master:
    """One master of the table: a key, what it is, and how it runs a controller FMU."""

    key: str
    label: str
    run: Callable[..., MasterRun]
    #: The default (sampled) configuration must stay in control here, x/y/z RMSE within
    #: 10 % of its direct run (issue 8).
    required: bool


#: The masters of issue 8, in its order.
MASTERS: Tuple[Master, ...] = (
    Master("direct", "direct Gauss-Seidel (closed_loop.py)", _direct_master, True),
    Master("ssp", "fmpy simulate_ssp (cosim.py SSP)", _ssp_master, True),
    Master("jacobi_propagated", "Jacobi, initial values propagated",
           _fmpy_master("jacobi", "propagated"), True),
    Master("jacobi_start_values", "Jacobi, connectors at start values",
           _fmpy_master("jacobi", "start_values"), True),
    Master("jacobi_zero", "Jacobi, connectors at 0", _fmpy_master("jacobi", "zero"), True),
    Master("command_delay_1", "Gauss-Seidel, command delay 1 sample",
           _fmpy_master("gauss_seidel", "propagated", command_delay=1), True),
    Master("printed_limits", "Gauss-Seidel, printed limits U1 in [-20, 20] N",
           _fmpy_master("gauss_seidel", "propagated", limits=True), False),
)


@dataclass
class MastersTable:
    """Every controller FMU under every master: runs[(master key, controller)]."""

    duration: float
    step: float
    plant: Dict[str, ParamValue]
    runs: Dict[Tuple[str, str], MasterRun]
    masters: Tuple[Master, ...] = MASTERS
    controllers: Tuple[str, ...] = CONTROLLER_FMUS

    def direct(self, controller: str) -> MasterRun:
        return self.runs[("direct", controller)]

    def relative(self, master: str, controller: str) -> Optional[Tuple[List[float], List[float]]]:
        return self.runs[(master, controller)].relative(self.direct(controller))

    def failures(self) -> List[str]:
        """What fails issue 8's requirements: a sampled controller out of control or beyond
        10 % of its direct run's x/y/z RMSE in a required master, or a silent loss."""
        bad = []
        for m in self.masters:
            for c in self.controllers:
                run = self.runs.get((m.key, c))
                if run is None:
                    continue
                if run.silent:
                    bad.append(f"{m.key}/{c}: silent loss of control at {run.trace_loss_at}")
                if not (m.required and "_paper" not in c):
                    continue
                if not run.in_control:
                    bad.append(f"{m.key}/{c}: {run.outcome()}")
                    continue
                rel = run.relative(self.direct(c))
                if rel is None or not all(abs(v) <= 0.10 for v in rel[0]):
                    bad.append(f"{m.key}/{c}: x/y/z RMSE {_pct(rel[0] if rel else None)} "
                               "of the direct run (limit 10 %)")
        return bad

    def markdown(self) -> str:
        """The table, one row per master and controller FMU (Markdown)."""
        lines = [
            f"{self.duration:g} s at a {self.step * 1e3:g} ms communication step; Tables 1-2 "
            f"over the first {min(self.duration, METRICS_WINDOW):g} s; relative figures: ours / direct "
            "run of the same FMU - 1.",
            "",
            "| master | controller FMU | outcome | RMSE x / y / z (m) | vs direct | "
            "IAE x / y / z (m s) | vs direct |",
            "|---|---|---|---|---|---|---|",
        ]
        for m in self.masters:
            for c in self.controllers:
                run = self.runs.get((m.key, c))
                if run is None:
                    continue
                met = run.metrics()
                rel = run.relative(self.direct(c)) if m.key != "direct" else None
                rmse = " / ".join(_num(v) for v in met[0]) if met else "–"
                iae = " / ".join(_num(v) for v in met[1]) if met else "–"
                if m.key == "direct":
                    rr = ri = "(reference)"
                else:
                    rr, ri = (_pct(rel[0]), _pct(rel[1])) if rel else ("–", "–")
                lines.append(f"| {m.label} | `{c}` | {run.outcome()} | {rmse} | {rr} | {iae} "
                             f"| {ri} |")
        return "\n".join(lines) + "\n"


def _num(v: float) -> str:
    if not math.isfinite(v):
        return "nan"
    return f"{v:.4f}" if abs(v) < 100 else f"{v:.3g}"


def _pct(values: Optional[Sequence[float]]) -> str:
    if values is None:
        return "–"

    def one(v: float) -> str:
        if not math.isfinite(v):
            return "nan"
        p = 100.0 * v
        return f"{p:+.2f} %" if abs(p) < 1000 else f"{p:+.2g} %"

    return " / ".join(one(v) for v in values)


def masters_table(controllers: Sequence[str] = CONTROLLER_FMUS, duration: float = 10.0,
                  step: float = 1e-3, masters: Sequence[Master] = MASTERS,
                  plant: Optional[Mapping[str, ParamValue]] = None,
                  dist: Optional[Path] = None, pool: Optional[FmuPool] = None,
                  log: Optional[Callable[[str], None]] = None) -> MastersTable:
    """Run every controller FMU under every master (each once); ``plant`` adds plant
    parameters to every run (e.g. ``{"on_loss_of_control": 1}``)."""
    own = pool is None
    pool = pool if pool is not None else FmuPool(dist)
    work = Path(tempfile.mkdtemp(prefix="quadfmu_masters_"))
    runs: Dict[Tuple[str, str], MasterRun] = {}
    try:
        total, done = len(masters) * len(controllers), 0
        for m in masters:
            for c in controllers:
                done += 1
                run = m.run(m.key, c, duration, step, dict(plant or {}), pool, work)
                runs[(m.key, c)] = run
                if log is not None:
                    log(f"  [{done}/{total}] {m.key:<20} {c:<13} {run.seconds:5.1f} s: "
                        f"{run.outcome()}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
        if own:
            pool.close()
    return MastersTable(duration, step, dict(plant or {}), runs, tuple(masters),
                        tuple(controllers))


# ------------------------------------------------------------------ docs/fmus.md

DOC_BEGIN = ("<!-- BEGIN MASTERS TABLE generated by `quadfmu masters --doc docs/fmus.md`; "
             "do not edit by hand -->")
DOC_END = "<!-- END MASTERS TABLE -->"


def doc_block(table: MastersTable) -> str:
    """The generated block of docs/fmus.md (markers included)."""
    return f"{DOC_BEGIN}\n\n{table.markdown()}\n{DOC_END}"


def current_doc_block(text: str) -> Optional[str]:
    """The masters block of a docs/fmus.md text (markers included), or None."""
    if DOC_BEGIN not in text or DOC_END not in text:
        return None
    head, rest = text.split(DOC_BEGIN, 1)
    body, _ = rest.split(DOC_END, 1)
    return DOC_BEGIN + body + DOC_END


def render_doc(text: str, table: MastersTable) -> str:
    """``text`` (docs/fmus.md) with its masters block replaced; without one, the block is
    put before the section ``## Variables`` (or at the end)."""
    block = doc_block(table)
    old = current_doc_block(text)
    if old is not None:
        return text.replace(old, block, 1)
    anchor = "\n## Variables"
    if anchor in text:
        head, tail = text.split(anchor, 1)
        return f"{head.rstrip()}\n\n{block}\n{anchor}{tail}"
    return text.rstrip("\n") + "\n\n" + block + "\n"


def write_doc(table: MastersTable, path: Path) -> bool:
    """Rewrite the masters block of ``path``; True if the file changed."""
    path = Path(path)
    current = path.read_text()
    new = render_doc(current, table)
    if new != current:
        path.write_text(new)
        return True
    return False
