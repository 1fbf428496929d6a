"""``quadfmu campaign``: robustness campaigns (docs/robustness.md).

- ``quadfmu campaign SPEC.toml [--out DIR] [--scheduler ADDRESS] [--workers N]
  [--batch-size N] [--runner native|fmu] [--check]``: check the spec, then run its cases
  (an embedded Dask LocalCluster by default; ``--scheduler`` for an existing cluster;
  ``--workers 0`` in this process), writing the Parquet dataset under DIR (default
  ``out/campaigns/NAME``). A rerun skips the cases already stored; Ctrl-C keeps them.
- ``quadfmu campaign report DIR [--out FILE.md] [--figures DIR] [--heatmap A B]``: the
  report (Markdown, PNG figures).
- ``quadfmu campaign replay DIR CASE [--runner native|fmu] [--json]``: one stored case run
  again alone (CASE: its case_id, a unique prefix, or its index), compared with its row.
- ``quadfmu campaign tuning DIR [--doc docs/baselines.md] [--figure FILE.png]``: rule N of
  docs/baselines.md applied to a tuning campaign (campaigns/tuning.toml).
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import time
from pathlib import Path
from typing import Any, List, Optional

SUBCOMMANDS = ("report", "replay", "tuning")


def require_extra(command: str = "quadfmu campaign") -> None:
    """Exits naming what is missing if the campaign extra (dask, distributed, pyarrow) is not
    installed; ``command`` is the command that needs it, for the message."""
    missing = []
    for mod in ("dask", "distributed", "pyarrow"):
        try:
            __import__(mod)
        except ImportError:
            missing.append(mod)
    if missing:
        raise SystemExit(f"{command}: needs {', '.join(missing)}: "
                         "pip install 'quadfmu[campaign]' (or the pinned requirements.txt)")


def _sigterm(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def cmd_run(args: argparse.Namespace) -> int:
    from . import engine
    from .spec import expand, load

    spec = load(args.spec)
    t0 = time.perf_counter()
    cases = expand(spec)
    print(f"{args.spec}: {len(cases)} cases ({len(spec.controllers)} controllers, "
          f"{len(spec.dimensions)} dimensions), checked in {time.perf_counter() - t0:.2f} s",
          file=sys.stderr)
    if args.check:
        return 0
    out = args.out or Path("out") / "campaigns" / spec.name
    if threading_main():
        signal.signal(signal.SIGTERM, _sigterm)
    t1 = time.perf_counter()
    res = engine.run(spec, out, scheduler=args.scheduler, workers=args.workers,
                     batch_size=args.batch_size, runner=args.runner,
                     progress=not args.no_progress, cases=cases)
    total = time.perf_counter() - t1
    counts = ", ".join(f"{k} {v}" for k, v in sorted(res.counts.items()))
    rate = res.ran / res.wall if res.wall > 0 else 0.0
    print(f"{spec.name}: {res.ran} cases run in {res.wall:.1f} s ({rate:.1f} cases/s on "
          f"{res.workers} workers; cluster start {res.startup:.1f} s; {total:.1f} s in all), "
          f"{res.skipped} already stored" + (f"; {counts}" if counts else ""), file=sys.stderr)
    if res.interrupted:
        print(f"interrupted: {res.skipped + res.ran} of {res.total} cases are stored in {out}; "
              "the same command runs the rest", file=sys.stderr)
        return 130
    print(f"wrote {out}/cases (the report: quadfmu campaign report {out})", file=sys.stderr)
    return 0


def threading_main() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def cmd_report(args: argparse.Namespace) -> int:
    from . import report

    heatmaps = [tuple(h) for h in args.heatmap] if args.heatmap else None
    md = report.write(args.dir, args.out, figures=args.figures, heatmaps=heatmaps)
    print(f"wrote {md}", file=sys.stderr)
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    from .. import cli as top
    from . import runners, store

    row = store.find(args.dir, args.case)
    case = json.loads(row["case_json"])
    runner = args.runner or row["runner"]
    print(f"case {row['case_id']} (index {row['index']}, {row['controller']}) of {args.dir}, "
          f"{runner} runner", file=sys.stderr)
    print(json.dumps(case), file=sys.stderr)
    summary = runners.runner(runner)(case)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(top.format_metrics(summary))
    bad = runners.agree(runners.metrics_of(summary), row)
    if bad:
        print(f"differs from the stored row on: {', '.join(bad)}", file=sys.stderr)
        return 1
    print("equal to the stored row (1e-9)", file=sys.stderr)
    return 0


def cmd_tuning(args: argparse.Namespace) -> int:
    from . import tuning

    text = tuning.main(args.dir, doc=args.doc, figure=args.figure)
    print(text)
    return 0


def parser(sub: Optional[str]) -> argparse.ArgumentParser:
    if sub == "report":
        p = argparse.ArgumentParser(prog="quadfmu campaign report",
                                    description="the report of a campaign folder")
        p.add_argument("dir", type=Path)
        p.add_argument("--out", type=Path, default=None,
                       help="the Markdown file (default DIR/report.md)")
        p.add_argument("--figures", type=Path, default=None,
                       help="folder of the PNG figures (default: FILE's stem beside it)")
        p.add_argument("--heatmap", nargs=2, action="append", metavar=("DIM_A", "DIM_B"),
                       help="a success-rate heatmap over two dimensions (repeatable; "
                       "default: the spec's [report] heatmaps, or the first two)")
        p.set_defaults(func=cmd_report)
    elif sub == "replay":
        p = argparse.ArgumentParser(prog="quadfmu campaign replay",
                                    description="run one stored case again, alone")
        p.add_argument("dir", type=Path)
        p.add_argument("case", help="case_id, a unique prefix of it, or the case index")
        p.add_argument("--runner", choices=("native", "fmu"), default=None,
                       help="default: the runner that stored it")
        p.add_argument("--json", action="store_true", help="print the whole Summary")
        p.set_defaults(func=cmd_replay)
    elif sub == "tuning":
        p = argparse.ArgumentParser(prog="quadfmu campaign tuning",
                                    description="rule N (docs/baselines.md) on a tuning "
                                    "campaign")
        p.add_argument("dir", type=Path)
        p.add_argument("--doc", type=Path, default=None,
                       help="write the section 'Rule N applied' into this file")
        p.add_argument("--figure", type=Path, default=None,
                       help="the Pareto fronts (PNG; default beside --doc, or in DIR)")
        p.set_defaults(func=cmd_tuning)
    else:
        p = argparse.ArgumentParser(prog="quadfmu campaign", description=(
            "run a robustness campaign (docs/robustness.md); also: quadfmu campaign "
            "report|replay|tuning ... (each with --help)"))
        p.add_argument("spec", type=Path, help="the campaign spec (TOML)")
        p.add_argument("--out", type=Path, default=None,
                       help="the campaign folder (default out/campaigns/NAME)")
        p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="a running Dask scheduler (tcp://host:8786); default: an "
                       "embedded LocalCluster")
        p.add_argument("--workers", type=int, default=None,
                       help="LocalCluster workers (default: the cores available); 0: run in "
                       "this process, without Dask")
        p.add_argument("--batch-size", type=int, default=None,
                       help="cases per task (default: the spec's, or automatic)")
        p.add_argument("--runner", choices=("native", "fmu"), default=None,
                       help="default: the spec's")
        p.add_argument("--no-progress", action="store_true", help="no progress bar")
        p.add_argument("--check", action="store_true",
                       help="check the spec and count its cases; run nothing")
        p.set_defaults(func=cmd_run)
    return p


def main(argv: Optional[List[str]] = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    sub = argv[0] if argv and argv[0] in SUBCOMMANDS else None
    args = parser(sub).parse_args(argv[1:] if sub else argv)
    require_extra()
    from .. import locate, native
    from .spec import SpecError
    from .store import StoreError

    try:
        status: int = args.func(args)
    except SpecError as exc:
        print(f"quadfmu campaign: invalid spec: {exc}", file=sys.stderr)
        return 2
    except (StoreError, locate.NotFound, native.QuadfmuError) as exc:
        print(f"quadfmu campaign: {exc}", file=sys.stderr)
        return 1
    return status
