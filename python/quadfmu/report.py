"""The paper's comparison run through the FMUs: summaries, Tables 1-2, metrics.json.

Everything the native ``paper`` binary (``src/bin/paper.rs``) computes from its trace is
computed here from the FMU runs, with the same definitions (``src/core/scenario.rs``,
``Run::summary``), so the two ``metrics.json`` files can be compared number by number
(:func:`compare_with_native`).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from .closed_loop import COMMANDS, CONTROLLERS, ClosedLoopResult, default_dist, run_closed_loop
from .metrics import AXES, TableMetrics, table_metrics
from .paper import PAPER_CONVERGENCE, PAPER_TABLES

#: Simulated time of every run, s (as the native run); the tables use the first METRICS_WINDOW.
RUN_LENGTH = 20.0
#: Window of Tables 1-2, s (docs/paper-notes.md, "Duration").
METRICS_WINDOW = 10.0
#: Control (communication) step, s.
STEP = 1e-3
#: Convergence bands: the steady envelope widths rho_inf of section 4 (m, rad).
BAND_POSITION = 0.05
BAND_ATTITUDE = 0.02
#: The six axes of the error vector e1 (eq. (5)).
AXES6 = ("x", "y", "z", "phi", "theta", "psi")
#: Plant outputs recorded in every run.
PLANT_RECORD = ("U1_applied", "U_phi_applied", "U_theta_applied", "U_psi_applied", "disturbance")


@dataclass(frozen=True)
class ScenarioSpec:
    """A closed-loop experiment: a name and the parameters that differ from the defaults.

    ``limits`` are given to the plant *and* to the controller (as in the Rust scenarios).
    """

    name: str
    limits: Mapping[str, float] = field(default_factory=dict)

    def plant_parameters(self) -> Dict[str, float]:
        return dict(self.limits)

    def controller_parameters(self) -> Dict[str, float]:
        return dict(self.limits)


#: Section 4 with the physical thrust limits U1 in [0, 40] N (the FMUs' defaults).
COMPARISON = ScenarioSpec("comparison")
#: Section 4 with the printed limits U1 in [-20, 20] N.
PRINTED_LIMITS = ScenarioSpec("printed_limits", {"U1_min": -20.0, "U1_max": 20.0})
SCENARIOS = (COMPARISON, PRINTED_LIMITS)


def controller_outputs(controller: str, dist: Optional[Path] = None) -> List[str]:
    """Every output of the controller FMU except the four commands (always recorded)."""
    from fmpy import read_model_description

    dist = Path(dist) if dist is not None else default_dist()
    md = read_model_description(str(dist / f"{controller}.fmu"))
    return [v.name for v in md.modelVariables
            if v.causality == "output" and v.name not in COMMANDS]


def run_scenario(
    scenario: ScenarioSpec,
    controller: str,
    duration: float = RUN_LENGTH,
    dist: Optional[Path] = None,
) -> ClosedLoopResult:
    """One run of ``scenario`` with ``controller``, every controller output recorded.

    The four commands are recorded as outputs ``U1`` ... too. An FMU that refuses a step ends
    the run there (``result.stopped``), as the native run does.
    """
    outputs = list(COMMANDS) + controller_outputs(controller, dist)
    return run_closed_loop(
        controller,
        duration=duration,
        step=STEP,
        dist=dist,
        plant_parameters=scenario.plant_parameters(),
        controller_parameters=scenario.controller_parameters(),
        record_outputs=outputs,
        record_plant=PLANT_RECORD,
        stop_on_error=True,
    )


def errors6(res: ClosedLoopResult) -> np.ndarray:
    """Errors of x, y, z, phi, theta, psi against the reference (columns).

    Position against x_d, y_d, z_d; phi, theta against the raw eq. (4) commands phi_d,
    theta_d (controller outputs); psi against psi_d. As ``Trace::error`` in the Rust core.
    """
    o = res.outputs
    return np.column_stack([
        res.state("x") - res.ref("x_d"),
        res.state("y") - res.ref("y_d"),
        res.state("z") - res.ref("z_d"),
        res.state("phi") - o["phi_d"],
        res.state("theta") - o["theta_d"],
        res.state("psi") - res.ref("psi_d"),
    ])


def convergence_time(t: np.ndarray, e: np.ndarray, band: float) -> Optional[float]:
    """The first sample time after which |e| stays within ``band``; None if the last sample
    is outside it (``metrics::convergence_time`` in the Rust core)."""
    out = np.flatnonzero(np.abs(e) > band)
    if len(out) == 0:
        return float(t[0]) if len(t) else None
    k = int(out[-1])
    return float(t[k + 1]) if k + 1 < len(t) else None


def _max_abs(a: np.ndarray) -> float:
    """Largest |a| (0 for an empty array); NaN-propagating like Rust's f64::max is not."""
    return float(np.max(np.abs(a))) if len(a) else 0.0


def _column_or_zero(res: ClosedLoopResult, name: str) -> np.ndarray:
    return res.outputs.get(name, np.zeros(len(res.t)))


def summarize(res: ClosedLoopResult, metrics_until: float = METRICS_WINDOW) -> Dict[str, Any]:
    """The ``Summary`` of ``src/core/scenario.rs`` as a JSON-ready dict."""
    h, t = res.step, res.t
    e = errors6(res)
    complete = res.stopped is None

    def conv(axes: range, band: float) -> Optional[float]:
        if not complete:
            return None
        worst = 0.0
        for i in axes:
            c = convergence_time(t, e[:, i], band)
            if c is None:
                return None
            worst = max(worst, c)
        return worst

    tilt = np.maximum(np.abs(res.state("phi")), np.abs(res.state("theta")))
    lost = np.flatnonzero(tilt > math.pi / 2)
    diag = [f"{p}_{a}" for p in ("e", "s", "d_hat", "xi", "lower", "upper") for a in AXES6]
    non_finite = (not np.all(np.isfinite(res.states))) or any(
        not np.all(np.isfinite(res.outputs[n])) for n in diag if n in res.outputs
    )
    table = table_metrics(t, e[:, [0, 1, 2, 5]], h, metrics_until)
    limits = res.parameters.get("plant", {})
    u1_limits = [float(limits.get("U1_min", _default_start("QuadrotorPlant", "U1_min"))),
                 float(limits.get("U1_max", _default_start("QuadrotorPlant", "U1_max")))]
    return {
        "table": table_dict(table),
        "convergence_position": conv(range(0, 3), BAND_POSITION),
        "convergence_attitude": conv(range(3, 6), BAND_ATTITUDE),
        "band_position": BAND_POSITION,
        "band_attitude": BAND_ATTITUDE,
        "time_saturated": [float(np.count_nonzero(_column_or_zero(res, f"sat_{c}") != 0)) * h
                           for c in COMMANDS],
        "max_abs_error": [_max_abs(e[:, i]) for i in range(6)],
        "time_envelope_violated":
            float(np.count_nonzero(_column_or_zero(res, "envelope_violation") != 0)) * h,
        "max_abs_xi": [_max_abs(_column_or_zero(res, f"xi_{a}")) for a in AXES6],
        "max_tilt": _max_abs(tilt),
        "loss_of_control_at": float(t[lost[0]]) if len(lost) else None,
        "non_finite": bool(non_finite),
        "duration": float(t[-1] + h) if len(t) else 0.0,
        "thrust_limits": u1_limits,
        "outcome": "Completed" if complete else
        {"Stopped": {"t": res.stopped[0], "reason": res.stopped[1]}},  # type: ignore[index]
    }


_DEFAULTS: Dict[Tuple[str, str], float] = {}


def _default_start(model: str, name: str, dist: Optional[Path] = None) -> float:
    """Start value of a parameter as declared in the packaged FMU's model description."""
    key = (model, name)
    if key not in _DEFAULTS:
        from fmpy import read_model_description

        dist = Path(dist) if dist is not None else default_dist()
        md = read_model_description(str(dist / f"{model}.fmu"))
        for v in md.modelVariables:
            _DEFAULTS[(model, v.name)] = float(v.start) if v.start not in (None, "") and \
                v.type == "Real" else float("nan")
    return _DEFAULTS[key]


def default_limits(dist: Optional[Path] = None) -> Dict[str, Tuple[float, float]]:
    """The plant's default saturation limits per command (N, N.m), from its model description."""
    return {c: (_default_start("QuadrotorPlant", f"{c}_min", dist),
                _default_start("QuadrotorPlant", f"{c}_max", dist)) for c in COMMANDS}


def table_dict(m: TableMetrics) -> Dict[str, Any]:
    return {"rmse": list(m.rmse), "iae": list(m.iae), "rmse_avg": m.rmse_avg,
            "iae_avg": m.iae_avg}


def paper_table(controller: str) -> Dict[str, Any]:
    p = PAPER_TABLES[controller]
    return {"rmse": list(p["rmse"]), "iae": list(p["iae"]), "rmse_avg": p["rmse_avg"][0],
            "iae_avg": p["iae_avg"][0]}


def fit_duration(res: ClosedLoopResult, controller: str) -> Tuple[float, float]:
    """The metrics window T in [3, 20] s (0.5 s grid) whose x, y, z RMSE and IAE are closest
    to the paper's (mean |ln(ours/paper)|), as ``fit_duration`` of the native run."""
    theirs = PAPER_TABLES[controller]
    best = (0.0, math.inf)
    e = errors6(res)[:, [0, 1, 2, 5]]
    for k in range(6, 41):
        t_end = k * 0.5
        m = table_metrics(res.t, e, res.step, t_end)
        err = sum(abs(math.log(m.rmse[i] / theirs["rmse"][i]))
                  + abs(math.log(m.iae[i] / theirs["iae"][i])) for i in range(3)) / 6.0
        if err < best[1]:
            best = (t_end, err)
    return best


@dataclass
class PaperRun:
    """Every run of the report: results[scenario][controller]."""

    results: Dict[str, Dict[str, ClosedLoopResult]]
    summaries: Dict[str, Dict[str, Dict[str, Any]]]
    duration_fit: Dict[str, Tuple[float, float]]

    def document(self) -> Dict[str, Any]:
        """The metrics.json document (the native run's format)."""
        return {
            "description": "quadfmu paper scenario run through the FMUs with fmpy "
                           "(python/quadfmu/report.py); see docs/paper-notes.md",
            "metrics_window_s": METRICS_WINDOW,
            "run_length_s": RUN_LENGTH,
            "scenarios": self.summaries,
            "duration_fit": {k: list(v) for k, v in self.duration_fit.items()},
            "paper": {c: {"table": paper_table(c),
                          "convergence_position_s": PAPER_CONVERGENCE[c][0],
                          "convergence_attitude_s": PAPER_CONVERGENCE[c][1]}
                      for c in CONTROLLERS},
        }


def run_all(
    duration: float = RUN_LENGTH,
    dist: Optional[Path] = None,
    scenarios: Sequence[ScenarioSpec] = SCENARIOS,
    log: Callable[[str], None] = print,
) -> PaperRun:
    """Run every scenario with every controller through the FMUs, with a progress line each."""
    results: Dict[str, Dict[str, ClosedLoopResult]] = {}
    summaries: Dict[str, Dict[str, Dict[str, Any]]] = {}
    fits: Dict[str, Tuple[float, float]] = {}
    total = len(scenarios) * len(CONTROLLERS)
    done = 0
    for scn in scenarios:
        results[scn.name], summaries[scn.name] = {}, {}
        for c in CONTROLLERS:
            done += 1
            t0 = time.perf_counter()
            res = run_scenario(scn, c, duration, dist)
            log(f"  [{done}/{total}] {scn.name:<15} {c:<7} {res.t[-1] + res.step if len(res.t) else 0:5.1f} s "
                f"simulated through the FMUs in {time.perf_counter() - t0:4.1f} s")
            results[scn.name][c] = res
            summaries[scn.name][c] = summarize(res)
            if scn.name == COMPARISON.name:
                fits[c] = fit_duration(res, c)
    return PaperRun(results, summaries, fits)


def _pct(ours: float, theirs: float) -> str:
    return f"{100.0 * (ours - theirs) / theirs:+.1f}%"


def format_tables(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """Tables 1-2 side by side with the paper's: ours / paper / difference."""
    lines: List[str] = []
    for title, key in (("Table 1 (RMSE; m, rad)", "rmse"), ("Table 2 (IAE; m s, rad s)", "iae")):
        lines.append(f"\n{title}: ours / paper / difference")
        lines.append(f"{'':<8}" + "".join(f"{a:>28}" for a in (*AXES, "average")))
        for c in CONTROLLERS:
            ours = summaries[c]["table"]
            theirs = paper_table(c)
            cells = [(o, p) for o, p in zip(ours[key], theirs[key])]
            cells.append((ours[f"{key}_avg"], theirs[f"{key}_avg"]))
            lines.append(f"{c:<8}" + "".join(
                f"{f'{o:.4f} / {p:.4f} / {_pct(o, p)}':>28}" for o, p in cells))
    for name, key in (("RMSE", "rmse_avg"), ("IAE", "iae_avg")):
        p = summaries["PPASMC"]["table"][key]
        for base in ("ASMC", "APID"):
            b = summaries[base]["table"][key]
            pb, pp = paper_table(base)[key], paper_table("PPASMC")[key]
            verdict = (f"beats {base} by {100 * (b - p) / b:.1f}%" if p < b else
                       f"does not beat {base} (PPASMC higher by {100 * (p - b) / b:.1f}%)")
            lines.append(f"average {name}: PPASMC {verdict} (paper: PPASMC lower by "
                         f"{100 * (pb - pp) / pb:.1f}%)")
    return "\n".join(lines)


def _show(c: Optional[float]) -> str:
    return "never" if c is None else f"{c:.2f} s"


def format_convergence(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """Convergence times next to the paper's (last exit from the 0.05 m / 0.02 rad band)."""
    lines = [f"\nconvergence (last exit from the band {BAND_POSITION} m position, "
             f"{BAND_ATTITUDE} rad attitude; phi, theta against the raw phi_d, theta_d): ours / paper"]
    for c in CONTROLLERS:
        s = summaries[c]
        pp, pa = PAPER_CONVERGENCE[c]
        lines.append(f"{c:<7} position {_show(s['convergence_position'])} / {pp} s, attitude "
                     f"{_show(s['convergence_attitude'])} / {pa} s; U1 saturated "
                     f"{s['time_saturated'][0]:.2f} s; max tilt {s['max_tilt']:.2f} rad")
    return "\n".join(lines)


def outcome_line(controller: str, s: Mapping[str, Any]) -> str:
    """One line: what happened to the vehicle in a run."""
    z = s["max_abs_error"][2]
    if s["loss_of_control_at"] is not None:
        what = (f"LOSS OF CONTROL at {s['loss_of_control_at']:.2f} s (tilt > 90 deg); "
                f"max |e_z| {z:.1f} m")
    else:
        what = (f"in control (max tilt {s['max_tilt']:.2f} rad), cannot climb: "
                f"max |e_z| {z:.1f} m")
    if s["outcome"] != "Completed":
        st = s["outcome"]["Stopped"]
        what += f"; stopped at {st['t']:.3f} s: {st['reason']}"
    if s["non_finite"]:
        what += "; NON-FINITE values"
    return f"{controller:<7} {what}"


def format_outcomes(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    return "\n".join(outcome_line(c, summaries[c]) for c in CONTROLLERS)


def write_metrics(run: PaperRun, out: Path) -> Path:
    """Write ``out/metrics.json``."""
    out.mkdir(parents=True, exist_ok=True)
    path = out / "metrics.json"
    path.write_text(json.dumps(run.document(), indent=2, allow_nan=True))
    return path


def _leaves(a: Any, b: Any, path: str = "") -> Iterator[Tuple[str, Any, Any]]:
    """Pairs of corresponding leaves of two JSON documents."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            yield from _leaves(a.get(k), b.get(k), f"{path}/{k}")
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            yield from _leaves(x, y, f"{path}/{i}")
    else:
        yield path, a, b


@dataclass
class Agreement:
    """How two metrics.json documents compare."""

    numbers: int
    largest: float
    where: str
    mismatches: List[str]

    def ok(self, tol: float) -> bool:
        return not self.mismatches and self.largest <= tol


def compare_documents(ours: Mapping[str, Any], native: Mapping[str, Any],
                      keys: Sequence[str] = ("scenarios", "duration_fit")) -> Agreement:
    """Largest absolute difference between the numbers of two metrics documents (under
    ``keys``); non-numeric leaves (outcome, None) must be equal, except stop reasons."""
    numbers, largest, where, bad = 0, 0.0, "", []
    for k in keys:
        for path, a, b in _leaves(ours.get(k), native.get(k), "/" + k):
            if path.endswith("/reason"):
                continue
            if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None \
                    or isinstance(a, str) or isinstance(b, str):
                if a != b:
                    bad.append(f"{path}: {a!r} != {b!r}")
                continue
            if isinstance(a, (int, float)) and isinstance(b, (int, float)):
                numbers += 1
                d = abs(float(a) - float(b))
                if not (d <= largest):
                    if math.isnan(d):
                        if not (math.isnan(float(a)) and math.isnan(float(b))):
                            bad.append(f"{path}: {a!r} != {b!r}")
                        continue
                    largest, where = d, path
            else:
                bad.append(f"{path}: {a!r} != {b!r}")
    return Agreement(numbers, largest, where, bad)


def compare_with_native(ours: Mapping[str, Any], native_json: Path) -> Agreement:
    """Compare our document with the native run's ``metrics.json``."""
    return compare_documents(ours, json.loads(Path(native_json).read_text()))


def _difference(a: float, b: float) -> float:
    """Absolute difference for |b| <= 1, relative above (the scale of the number)."""
    return abs(a - b) / max(1.0, abs(b))


def native_agreement(ours: Mapping[str, Any], native: Mapping[str, Any]
                     ) -> Dict[Tuple[str, str], Agreement]:
    """Per (scenario, controller): how our summary compares with the native one (difference
    as in :func:`_difference`; outcome, None and booleans must be equal)."""
    res: Dict[Tuple[str, str], Agreement] = {}
    for scn, per in ours["scenarios"].items():
        for c, s in per.items():
            numbers, largest, where, bad = 0, 0.0, "", []
            for path, a, b in _leaves(s, native["scenarios"].get(scn, {}).get(c)):
                if path.endswith("/reason"):
                    continue
                if isinstance(a, (int, float)) and isinstance(b, (int, float)) \
                        and not isinstance(a, bool) and not isinstance(b, bool):
                    numbers += 1
                    d = _difference(float(a), float(b))
                    if d > largest:
                        largest, where = d, path.lstrip("/")
                elif a != b:
                    bad.append(f"{path.lstrip('/')}: {a!r} != {b!r}")
            res[(scn, c)] = Agreement(numbers, largest, where, bad)
    return res


def format_native_agreement(ours: Mapping[str, Any], native: Mapping[str, Any],
                            tol: float = 1e-9) -> Tuple[str, bool]:
    """Lines comparing the FMU run with the native run, and whether the comparison scenario
    agrees to ``tol``."""
    lines = [f"\nFMU run (fmpy) against the native run (cargo run --release --bin paper): "
             f"largest difference per run (absolute, relative above 1), tolerance {tol:g}"]
    ok = True
    for (scn, c), a in native_agreement(ours, native).items():
        good = a.ok(tol)
        ok &= good
        verdict = "agree" if good else "DIFFER"
        line = f"  {scn:<15} {c:<7} {a.numbers} numbers {verdict}: largest {a.largest:.1e}"
        if not good:
            line += f" ({a.where})"
            ours_s = ours["scenarios"][scn][c]
            if ours_s["loss_of_control_at"] is not None:
                line += (f"; after the loss of control at {ours_s['loss_of_control_at']:.2f} s "
                         "(same in both) the tumbling amplifies rounding differences")
        if a.mismatches:
            line += "; " + "; ".join(a.mismatches)
        lines.append(line)
    return "\n".join(lines), ok


def write_outputs(run: PaperRun, out: Path, dist: Optional[Path] = None) -> Dict[str, Path]:
    """Write ``out/metrics.json`` and Figures 1-5 (PNG) from ``run``; returns the paths."""
    from . import figures

    limits = default_limits(dist)
    printed_lim = dict(limits, U1=(PRINTED_LIMITS.limits["U1_min"],
                                   PRINTED_LIMITS.limits["U1_max"]))
    files = {"metrics": write_metrics(run, Path(out))}
    files.update(figures.all_figures(run.results[COMPARISON.name],
                                     run.results[PRINTED_LIMITS.name], Path(out), limits,
                                     printed_lim))
    return files


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m quadfmu [OUT] [--native OUT/native/metrics.json]``: the FMU paper run."""
    import argparse

    ap = argparse.ArgumentParser(prog="python -m quadfmu", description=main.__doc__)
    ap.add_argument("out", nargs="?", default="out", type=Path, help="output folder")
    ap.add_argument("--dist", type=Path, default=None, help="folder of the FMUs (dist/)")
    ap.add_argument("--native", type=Path, default=None,
                    help="metrics.json of the native run to cross-check against")
    ap.add_argument("--duration", type=float, default=RUN_LENGTH, help="simulated time, s")
    args = ap.parse_args(argv)

    print(f"== the paper's scenarios through the FMUs with fmpy ({args.duration:g} s simulated, "
          f"metrics over the first {METRICS_WINDOW:g} s, communication step {STEP * 1e3:g} ms)")
    run = run_all(args.duration, args.dist)
    comp, printed = run.summaries[COMPARISON.name], run.summaries[PRINTED_LIMITS.name]
    print("\n== comparison scenario (U1 in [0, 40] N)")
    print(format_tables(comp))
    print(format_convergence(comp))
    print("\n== printed-limits scenario (plant and controller U1 in [-20, 20] N): outcome")
    print(format_outcomes(printed))
    print("\n== metrics window that best matches Tables 1-2 (x, y, z; mean |ln(ours/paper)|)")
    for c, (t_fit, err) in run.duration_fit.items():
        print(f"{c:>7}: T = {t_fit:.1f} s ({err:.3f})")

    doc = run.document()
    files = write_outputs(run, args.out, args.dist)
    print(f"\nwrote {', '.join(str(f) for f in files.values())}")

    if args.native is not None:
        text, ok = format_native_agreement(doc, json.loads(args.native.read_text()))
        print(text)
        if not ok:
            print("ERROR: the FMU runs do not agree with the native run")
            return 1
        print("both scenarios: FMU and native runs agree to 1e-9")
    return 0
