"""The ``quadfmu`` command.

- ``quadfmu paper OUT [--native FILE]``: the paper's scenarios through the FMUs (what
  ``make paper`` runs): Tables 1-2 beside the paper's, convergence, outcomes, the duration fit,
  ``OUT/metrics.json`` and Figures 1-5; with ``--native``, the number-by-number cross-check
  against the native run's ``metrics.json`` (exit status 1 if they differ); with
  ``--tuning DIR``, Tables 1-2 under rule N at the points the tuning campaign in DIR chose
  (:mod:`quadfmu.rule_n`, ``OUT/rule-n.txt``); then the masters
  table (``quadfmu masters``, ``OUT/masters.md``; ``--no-masters`` skips it).
- ``quadfmu run PPASMC|ASMC|APID|PPASMC_paper|... [--duration S] [--plant NAME=VALUE ...]``:
  one closed-loop run through the FMUs (or natively, ``--native``); prints its metrics.
- ``quadfmu masters [--doc docs/fmus.md]``: every controller FMU under the co-simulation
  masters of issue 8 (direct, simulate_ssp, Jacobi from propagated / start / zero connectors,
  a command delay, the printed limits): in control or the loss of control reported, and the
  x/y/z RMSE and IAE against the direct run (exit status 1 if a requirement fails); with
  ``--doc``, the table is written into docs/fmus.md. ``quadfmu paper`` prints it too.
- ``quadfmu where``: the library and FMUs this package uses.
- ``quadfmu docs [MODEL_DESCRIPTION_DIR] [FMUS_MD]``: regenerate the tables of docs/fmus.md.
- ``quadfmu campaign SPEC.toml ...``, ``quadfmu campaign report|replay|tuning ...``:
  robustness campaigns on Dask (:mod:`quadfmu.campaign.cli`, docs/robustness.md).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

from . import locate, native
from .result import CONTROLLER_FMUS


def _parameters(items: Sequence[str]) -> Dict[str, Any]:
    """``NAME=VALUE`` items as a dict; VALUE is a number, ``true`` or ``false``."""
    out: Dict[str, Any] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name:
            raise SystemExit(f"quadfmu: expected NAME=VALUE, got {item!r}")
        low = value.strip().lower()
        if low in ("true", "false"):
            out[name] = low == "true"
            continue
        try:
            out[name] = float(value)
        except ValueError:
            raise SystemExit(f"quadfmu: {name}: {value!r} is not a number, true or false") \
                from None
    return out


def _show(c: Optional[float]) -> str:
    return "never" if c is None else f"{c:.2f} s"


def format_metrics(s: Dict[str, Any]) -> str:
    """A Summary's table and its main figures, as lines of text."""
    table = s["table"]
    lines = [f"{'':<5}" + "".join(f"{a:>10}" for a in ("x", "y", "z", "psi", "average"))]
    for key in ("rmse", "iae"):
        cells = [*table[key], table[f"{key}_avg"]]
        lines.append(f"{key.upper():<5}" + "".join(
            f"{'nan' if v is None else format(v, '.4f'):>10}" for v in cells))
    outcome = s["outcome"]
    if outcome != "Completed":
        st = outcome["Stopped"]
        outcome = f"stopped at {st['t']:.3f} s: {st['reason']}"
    lost = s["loss_of_control_at"]
    lines.append(f"convergence: position {_show(s['convergence_position'])}, attitude "
                 f"{_show(s['convergence_attitude'])}; U1 saturated "
                 f"{s['time_saturated'][0]:.2f} s; max tilt {s['max_tilt']:.2f} rad"
                 + (f"; LOSS OF CONTROL at {lost:.2f} s" if lost is not None else ""))
    lines.append(f"simulated {s['duration']:g} s; outcome: {outcome}")
    return "\n".join(lines)


def cmd_paper(args: argparse.Namespace) -> int:
    from . import crosscheck, paper

    # What the end of the run needs, checked before minutes of FMU runs.
    if args.native is not None and not args.native.is_file():
        print(f"quadfmu paper: --native {args.native}: no such file (the native run writes "
              "it: cargo run --release --bin paper -- OUT)", file=sys.stderr)
        return 2
    if args.tuning is not None:
        from .campaign.cli import require_extra

        require_extra("quadfmu paper --tuning")  # pyarrow reads the tuning campaign

    print(f"== the paper's scenarios through the FMUs with fmpy ({args.duration:g} s "
          f"simulated, metrics over the first {paper.METRICS_WINDOW:g} s, communication step "
          f"{paper.STEP * 1e3:g} ms)", flush=True)
    run = paper.run_all(args.duration, args.dist, log=lambda m: print(m, flush=True))
    for scn in paper.SCENARIOS:
        lo, hi = run.results[scn.name]["PPASMC"].thrust_limits
        print(f"\n== scenario {scn.name} (plant and controller U1 in [{lo:g}, {hi:g}] N)")
        print(run.report(scn.name), end="")
    print("\n== metrics window that best matches Tables 1-2 (x, y, z; mean |ln(ours/paper)|)")
    for c, (t_fit, err) in run.duration_fit.items():
        print(f"{c:>7}: T = {t_fit:.1f} s ({err:.3f})")
    status = 0
    if args.tuning is not None:
        status |= _rule_n(args, run)
    files = paper.write_outputs(run, args.out, args.dist)
    print(f"\nwrote {', '.join(str(f) for f in files.values())}")
    if args.native is not None:
        text, ok = crosscheck.format_agreement(run.document(),
                                               json.loads(args.native.read_text()))
        print(text)
        if not ok:
            print("ERROR: the FMU runs do not agree with the native run")
            status = 1
        else:
            print(f"both scenarios: FMU and native runs agree to {crosscheck.TOLERANCE:g}")
    if args.masters:
        if not _masters_table(args.dist, out=args.out / "masters.md"):
            status = 1
    return status


def _rule_n(args: argparse.Namespace, run: Any) -> int:
    """Tables 1-2 under rule N (quadfmu.rule_n), into the output and OUT/rule-n.txt; 1 if the
    tuning campaign is missing, incomplete, or does not agree with today's FMUs."""
    from . import paper, rule_n
    from .campaign.store import StoreError
    from .crosscheck import TOLERANCE
    from .summary import summarize

    def scenario_run(c: str, params: Dict[str, Any]) -> Dict[str, Any]:
        res = paper.run_scenario(paper.COMPARISON, c, args.duration, args.dist, params)
        return summarize(res, paper.METRICS_WINDOW)

    print("\n== Tables 1-2 under rule N (docs/baselines.md): each controller at the point "
          "the tuning sweep chose, comparison scenario, through the *_paper FMUs", flush=True)
    try:
        rn = rule_n.run(args.tuning, scenario_run, run.summaries[paper.COMPARISON.name])
    except (OSError, StoreError, ValueError) as exc:
        print(f"ERROR: rule N needs the tuning campaign in {args.tuning} (`make tuning`, or "
              f"`quadfmu campaign campaigns/tuning.toml --out {args.tuning}`): {exc}")
        return 1
    text = rn.text()
    ok, lines = rn.agreement()
    text += ("the chosen points through the FMUs agree with the campaign's native rows to "
             f"{TOLERANCE:g}:\n" if ok else
             "ERROR: the chosen points through the FMUs do not agree with the campaign's rows "
             f"(a campaign stored by another build? remove {args.tuning} and rerun):\n")
    text += "\n".join(lines) + "\n"
    print(text, end="")
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "rule-n.txt").write_text(text)
    return 0 if ok else 1


def _masters_table(dist: Optional[Path], duration: float = 10.0, step: float = 1e-3,
                   controllers: Sequence[str] = CONTROLLER_FMUS,
                   plant: Optional[Dict[str, Any]] = None, out: Optional[Path] = None,
                   doc: Optional[Path] = None) -> bool:
    """Run, print (and write) the masters table; False if a requirement fails."""
    from . import masters

    print(f"\n== the controller FMUs under the co-simulation masters of issue 8 "
          f"({duration:g} s, step {step * 1e3:g} ms)", flush=True)
    table = masters.masters_table(controllers, duration, step, plant=plant, dist=dist,
                                  log=lambda m: print(m, flush=True))
    print()
    print(table.markdown(), end="")
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(table.markdown())
        print(f"\nwrote {out}")
    if doc is not None:
        changed = masters.write_doc(table, doc)
        print(f"wrote {doc}" if changed else f"{doc} is current")
    failures = table.failures()
    if failures:
        print("\nERROR: requirements of issue 8 not met:")
        for f in failures:
            print(f"  {f}")
        return False
    print("\nissue 8: the sampled controllers stay in control within 10 % of their direct "
          "run's x/y/z RMSE in every required master; no loss of control is silent")
    return True


def cmd_masters(args: argparse.Namespace) -> int:
    controllers = args.controller or list(CONTROLLER_FMUS)
    plant = _parameters(args.plant)
    if args.doc is not None and (plant or args.duration != 10.0 or args.step != 1e-3
                                 or list(controllers) != list(CONTROLLER_FMUS)):
        raise SystemExit("quadfmu: --doc writes the table of every controller FMU at the "
                         "defaults (10 s, 1 ms, no --plant) only")
    ok = _masters_table(args.dist, args.duration, args.step, controllers, plant, args.out,
                        args.doc)
    return 0 if ok else 1


def cmd_run(args: argparse.Namespace) -> int:
    plant = _parameters(args.plant)
    ctl = _parameters(args.controller_param)
    ref = _parameters(args.reference)
    if args.native:
        how = "natively (qf_run_case)"
        summary = native.run_case({
            "controller": args.controller, "plant": plant, "controller_parameters": ctl,
            "reference": ref, "duration": args.duration, "step": args.step,
            "metrics_until": args.metrics_until})
    else:
        from .closed_loop import run_closed_loop
        from .paper import controller_outputs

        how = "through the FMUs (fmpy)"
        res = run_closed_loop(args.controller, duration=args.duration, step=args.step,
                              dist=args.dist, plant_parameters=plant,
                              controller_parameters=ctl, reference_parameters=ref,
                              record_outputs=controller_outputs(args.controller, args.dist),
                              stop_on_error=True)
        summary = res.summary(args.metrics_until)
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(f"{args.controller} {how}: {args.duration:g} s, step {args.step * 1e3:g} ms; "
          f"Tables 1-2 (RMSE m, rad; IAE m s, rad s) over t < {args.metrics_until:g} s")
    print(format_metrics(summary))
    return 0


def cmd_where(args: argparse.Namespace) -> int:
    ok = True
    for what, find, needed in (("library", locate.library, True),
                               ("FMUs", locate.fmu_dir, True),
                               ("test FMUs", lambda: locate.fmu_dir(test_models=True), False)):
        try:
            print(f"{what:<10} {find()}")
        except locate.NotFound as exc:
            ok = ok and not needed  # the test FMU only matters in the repository
            print(f"{what:<10} NOT FOUND: {exc}")
    try:
        print(f"{'version':<10} library {native.version()}")
    except locate.NotFound:
        pass
    return 0 if ok else 1


def cmd_docs(args: argparse.Namespace) -> int:
    from . import fmudocs

    return fmudocs.main([str(a) for a in (args.model_descriptions, args.doc) if a is not None])


def cmd_campaign(args: argparse.Namespace) -> int:
    from .campaign.cli import main as campaign_main

    return campaign_main(args.args)


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="quadfmu", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("paper", help="the paper's scenarios through the FMUs (make paper)")
    p.add_argument("out", nargs="?", default=Path("out"), type=Path, help="output folder")
    p.add_argument("--native", type=Path, default=None,
                   help="metrics.json of the native run to cross-check against")
    p.add_argument("--dist", type=Path, default=None, help="folder of the FMUs")
    p.add_argument("--duration", type=float, default=20.0, help="simulated time, s")
    p.add_argument("--tuning", type=Path, default=None, metavar="DIR",
                   help="the tuning campaign's results (campaigns/tuning.toml): also print "
                   "Tables 1-2 under rule N at the points it chose (make paper does)")
    p.add_argument("--no-masters", dest="masters", action="store_false",
                   help="skip the masters table (quadfmu masters)")
    p.set_defaults(func=cmd_paper)

    m = sub.add_parser("masters", help="every controller FMU under the co-simulation masters "
                       "of issue 8 (in control or not, RMSE/IAE against the direct run)")
    m.add_argument("--controller", action="append", choices=CONTROLLER_FMUS, default=None,
                   help="a controller FMU (repeatable; default: all six)")
    m.add_argument("--duration", type=float, default=10.0, help="simulated time, s (10)")
    m.add_argument("--step", type=float, default=1e-3, help="communication step, s (0.001)")
    m.add_argument("--plant", action="append", default=[], metavar="NAME=VALUE",
                   help="a plant parameter for every run (repeatable), e.g. "
                   "on_loss_of_control=1")
    m.add_argument("--out", type=Path, default=None, help="write the table (Markdown) here")
    m.add_argument("--doc", type=Path, default=None,
                   help="rewrite the masters table of this docs/fmus.md")
    m.add_argument("--dist", type=Path, default=None, help="folder of the FMUs")
    m.set_defaults(func=cmd_masters)

    r = sub.add_parser("run", help="one closed-loop run; prints its metrics")
    r.add_argument("controller", choices=CONTROLLER_FMUS,
                   help="a controller FMU: sampled, or *_paper (the paper's reading)")
    r.add_argument("--duration", type=float, default=10.0, help="simulated time, s (10)")
    r.add_argument("--step", type=float, default=1e-3, help="communication step, s (0.001)")
    r.add_argument("--metrics-until", type=float, default=10.0,
                   help="Tables 1-2 over t < this, s (10)")
    r.add_argument("--plant", action="append", default=[], metavar="NAME=VALUE",
                   help="a plant parameter (repeatable)")
    r.add_argument("--controller-param", action="append", default=[], metavar="NAME=VALUE",
                   help="a controller parameter (repeatable)")
    r.add_argument("--reference", action="append", default=[], metavar="NAME=VALUE",
                   help="a HelixReference parameter (repeatable)")
    r.add_argument("--native", action="store_true",
                   help="run natively through the library (qf_run_case), not the FMUs")
    r.add_argument("--json", action="store_true", help="print the whole Summary as JSON")
    r.add_argument("--dist", type=Path, default=None, help="folder of the FMUs")
    r.set_defaults(func=cmd_run)

    w = sub.add_parser("where", help="the library and FMUs in use")
    w.set_defaults(func=cmd_where)

    d = sub.add_parser("docs", help="regenerate the variable tables of docs/fmus.md")
    d.add_argument("model_descriptions", nargs="?", type=Path, default=None)
    d.add_argument("doc", nargs="?", type=Path, default=None)
    d.set_defaults(func=cmd_docs)

    # everything after "campaign" is quadfmu.campaign.cli's (prefix "+": "--help" too)
    c = sub.add_parser("campaign", add_help=False, prefix_chars="+",
                       help="robustness campaigns on Dask: SPEC.toml | report | replay | "
                       "tuning (quadfmu campaign --help)")
    c.add_argument("args", nargs=argparse.REMAINDER)
    c.set_defaults(func=cmd_campaign)
    return ap


def main(argv: Optional[List[str]] = None) -> int:
    args = parser().parse_args(argv)
    try:
        status: int = args.func(args)
    except (locate.NotFound, native.QuadfmuError) as exc:
        print(f"quadfmu: {exc}", file=sys.stderr)
        return 1
    return status
