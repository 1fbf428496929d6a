"""Wiring HelixReference -> controller <- QuadrotorPlant with fmpy's FMU2Slave.

Each communication step k (t_k = t_(k-1) + h, accumulated as the FMUs do) follows the
sequence of the Rust native run
(``src/core/scenario.rs``): read the plant states and the reference at t_k, set them on the
controller, read its commands, set them on the plant, then step the plant, the controller and
the reference from t_k to t_k + h.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from .metrics import TableMetrics, table_metrics

STATES = ("x", "y", "z", "phi", "theta", "psi", "dx", "dy", "dz", "dphi", "dtheta", "dpsi")
REFERENCE = ("x_d", "y_d", "z_d", "psi_d", "dx_d", "dy_d", "dz_d", "dpsi_d",
             "ddx_d", "ddy_d", "ddz_d", "ddpsi_d")
COMMANDS = ("U1", "U_phi", "U_theta", "U_psi")
CONTROLLERS = ("PPASMC", "ASMC", "APID")


class Fmu:
    """One instantiated co-simulation FMU with name-based access to its variables."""

    def __init__(self, path: Path, instance_name: str, start_time: float = 0.0):
        self.path = Path(path)
        self.md = read_model_description(str(self.path))
        self.unzipdir = extract(str(self.path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=start_time)
        self.start_time = start_time

    def vrs(self, names: Sequence[str]) -> List[int]:
        """Value references of ``names`` (KeyError names the unknown one)."""
        return [self.vars[n].valueReference for n in names]

    def outputs(self) -> List[str]:
        """Names of the FMU's outputs, in the order of the model description."""
        return [v.name for v in self.md.modelVariables if v.causality == "output"]

    def reader(self, names: Sequence[str]) -> "OutputReader":
        """A reader of ``names`` (Real and Boolean variables) as one float row per call."""
        return OutputReader(self, names)

    def set_parameters(self, values: Mapping[str, float]) -> None:
        """Set parameters by name, each with the setter of its declared type."""
        for name, value in values.items():
            var = self.vars[name]
            if var.type == "Real":
                self.slave.setReal([var.valueReference], [float(value)])
            elif var.type == "Integer":
                self.slave.setInteger([var.valueReference], [int(value)])
            elif var.type == "Boolean":
                self.slave.setBoolean([var.valueReference], [bool(value)])
            else:
                raise TypeError(f"{name}: unsupported type {var.type}")

    def initialize(self) -> None:
        """Enter and exit initialization mode (parameters must be set before)."""
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def close(self) -> None:
        """Terminate, free the instance and remove the unzipped FMU."""
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


class OutputReader:
    """Reads a fixed list of Real and Boolean variables of one FMU into a float row.

    Real and Boolean variables have separate value-reference spaces in FMI 2.0, so each type
    is read with its own getter; Booleans come back as 0.0 / 1.0.
    """

    def __init__(self, fmu: Fmu, names: Sequence[str]):
        self.names = list(names)
        self._real: List[Tuple[int, int]] = []
        self._bool: List[Tuple[int, int]] = []
        for i, name in enumerate(self.names):
            var = fmu.vars[name]
            if var.type == "Real":
                self._real.append((i, var.valueReference))
            elif var.type == "Boolean":
                self._bool.append((i, var.valueReference))
            else:
                raise TypeError(f"{name}: cannot record a variable of type {var.type}")
        self._slave = fmu.slave
        self._ri = [i for i, _ in self._real]
        self._rv = [v for _, v in self._real]
        self._bi = [i for i, _ in self._bool]
        self._bv = [v for _, v in self._bool]

    def __bool__(self) -> bool:
        return bool(self.names)

    def read_into(self, row: np.ndarray) -> None:
        """Fill ``row`` (length ``len(names)``) with the current values."""
        if self._rv:
            row[self._ri] = self._slave.getReal(self._rv)
        if self._bv:
            row[self._bi] = self._slave.getBoolean(self._bv)


@dataclass
class ClosedLoopResult:
    """Samples of a closed-loop run: sample k is taken at t_k, before the step from t_k."""

    controller: str
    step: float
    t: np.ndarray
    states: np.ndarray  #: one column per name of STATES
    reference: np.ndarray  #: one column per name of REFERENCE
    outputs: Dict[str, np.ndarray] = field(default_factory=dict)  #: recorded controller outputs
    plant_outputs: Dict[str, np.ndarray] = field(default_factory=dict)  #: recorded plant outputs
    #: None if the run reached its end; else (t, reason) of the step an FMU refused
    #: (only with ``stop_on_error=True``; the samples end before that step).
    stopped: Optional[Tuple[float, str]] = None
    #: The parameters the run was started with, by FMU (``plant``, ``controller``, ``reference``).
    parameters: Dict[str, Dict[str, float]] = field(default_factory=dict)

    def state(self, name: str) -> np.ndarray:
        """The samples of plant state ``name`` (one of STATES)."""
        return self.states[:, STATES.index(name)]

    def ref(self, name: str) -> np.ndarray:
        """The samples of reference output ``name`` (one of REFERENCE)."""
        return self.reference[:, REFERENCE.index(name)]

    def errors(self) -> np.ndarray:
        """Tracking errors of x, y, z (m) and psi (rad) against the reference (columns)."""
        s, r = self.states, self.reference
        return np.column_stack([s[:, 0] - r[:, 0], s[:, 1] - r[:, 1], s[:, 2] - r[:, 2],
                                s[:, 5] - r[:, 3]])

    def metrics(self, until: float = 10.0) -> TableMetrics:
        """Tables 1-2 metrics over t < until."""
        return table_metrics(self.t, self.errors(), self.step, until)


def default_dist() -> Path:
    """The repository's dist/ folder (where ``make fmus`` writes the FMUs)."""
    return Path(__file__).resolve().parents[2] / "dist"


def run_closed_loop(
    controller: str = "PPASMC",
    duration: float = 10.0,
    step: float = 1e-3,
    dist: Optional[Path] = None,
    plant_parameters: Optional[Mapping[str, float]] = None,
    controller_parameters: Optional[Mapping[str, float]] = None,
    reference_parameters: Optional[Mapping[str, float]] = None,
    record_outputs: Sequence[str] = (),
    record_plant: Sequence[str] = (),
    progress: bool = False,
    stop_on_error: bool = False,
) -> ClosedLoopResult:
    """Run the paper's closed loop through the three FMUs.

    ``controller`` is one of PPASMC, ASMC, APID. Parameters are given by FMU variable name.
    When the plant's saturation limits are changed, the same limits should normally be given
    to the controller too (``U1_min`` ...), as in the Rust scenarios.
    ``record_outputs`` names extra controller outputs to record (e.g. ``"lower_x"``, or a
    Boolean such as ``"sat_U1"``, recorded as 0/1); ``record_plant`` the same for the plant
    (e.g. ``"disturbance"``). Raises ``fmpy.fmi1.FMICallException`` if an FMU refuses a call
    (e.g. the vehicle left the sane region), unless ``stop_on_error`` is true: then the run
    ends there, like the native run, and the result's ``stopped`` says when and why.
    """
    if controller not in CONTROLLERS:
        raise ValueError(f"controller must be one of {CONTROLLERS}, got {controller!r}")
    dist = Path(dist) if dist is not None else default_dist()
    ref = Fmu(dist / "HelixReference.fmu", "reference")
    ctl = Fmu(dist / f"{controller}.fmu", "controller")
    plant = Fmu(dist / "QuadrotorPlant.fmu", "plant")
    try:
        ref.set_parameters(reference_parameters or {})
        ctl.set_parameters(controller_parameters or {})
        plant.set_parameters(plant_parameters or {})
        for f in (ref, ctl, plant):
            f.initialize()

        vr_ref, vr_state = ref.vrs(REFERENCE), plant.vrs(STATES)
        vr_ctl_in = ctl.vrs(STATES + REFERENCE)
        vr_ctl_out = ctl.vrs(COMMANDS)
        vr_rec = ctl.reader(record_outputs)
        vr_plant_in = plant.vrs(COMMANDS)
        vr_plant_rec = plant.reader(record_plant)

        n = int(round(duration / step))
        t = np.empty(n)
        states = np.empty((n, len(STATES)))
        reference = np.empty((n, len(REFERENCE)))
        rec = np.empty((n, len(record_outputs)))
        prec = np.empty((n, len(record_plant)))
        report = max(n // 10, 1)
        stopped: Optional[Tuple[float, str]] = None
        tk = 0.0
        for k in range(n):
            if k:
                tk += step  # accumulated, as the FMUs and the native run compute their time
            r = ref.slave.getReal(vr_ref)
            x = plant.slave.getReal(vr_state)
            ctl.slave.setReal(vr_ctl_in, x + r)
            u = ctl.slave.getReal(vr_ctl_out)
            if vr_rec:
                vr_rec.read_into(rec[k])
            plant.slave.setReal(vr_plant_in, u)
            if vr_plant_rec:
                vr_plant_rec.read_into(prec[k])
            t[k], states[k], reference[k] = tk, x, r
            try:
                plant.slave.doStep(currentCommunicationPoint=tk, communicationStepSize=step)
                ctl.slave.doStep(currentCommunicationPoint=tk, communicationStepSize=step)
                ref.slave.doStep(currentCommunicationPoint=tk, communicationStepSize=step)
            except FMICallException as exc:
                if not stop_on_error:
                    raise
                stopped = (tk, str(exc))
                t, states, reference = t[:k], states[:k], reference[:k]
                rec, prec = rec[:k], prec[:k]
                break
            if progress and k % report == 0:
                print(f"  {controller}: t = {tk:5.2f} s of {duration:g} s", flush=True)
        return ClosedLoopResult(
            controller=controller,
            step=step,
            t=t,
            states=states,
            reference=reference,
            outputs={name: rec[:, i] for i, name in enumerate(record_outputs)},
            plant_outputs={name: prec[:, i] for i, name in enumerate(record_plant)},
            stopped=stopped,
            parameters={
                "plant": dict(plant_parameters or {}),
                "controller": dict(controller_parameters or {}),
                "reference": dict(reference_parameters or {}),
            },
        )
    finally:
        for f in (ref, ctl, plant):
            f.close()
