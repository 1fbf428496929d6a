#!/usr/bin/env python3
"""The campaign engine's figures, measured side by side in one run (`make bench`;
docs/benchmarks.md, "Campaigns on Dask").

- cases per second of the native runner (qf_run_case) and of the fmu runner (fmpy), in the
  sequential loop of one process (`workers=0`: the same batches, rows and Parquet writes as
  a campaign, without Dask) and on an embedded LocalCluster of 2 workers;
- the parallel efficiency of 2 workers against that sequential loop,
  T_seq / (2 T_2), target >= 85 %, split into the cases' own speed on 2 workers against the
  sequential loop (what other load on the machine takes) and the share of the workers' time
  spent in cases (what the engine's scheduling and the tail of the run lose);
- the Dask overhead per case, T_1 / T_seq - 1 with one LocalCluster worker, target <= 5 %
  (the cluster's start, workers' imports and library load included, is reported apart: it
  is paid once per campaign);
- 1,000 20-s PPASMC cases with the native runner on the embedded cluster of this machine
  (start included), target <= 30 s.

The sequential, 1-worker and 2-worker runs of each runner are interleaved in --rounds
rounds on the same cases (the median of the rounds is reported), so that the load of a
shared machine hits all three alike. Cases: the 20-s PPASMC comparison scenario with the
plant mass and the disturbance scale drawn (so no two cases are the same).

Usage: python3 bench/campaign.py [--rounds R] [--cases N] [--fmu-cases N] [--big N]
       [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, List

from quadfmu.campaign import engine, spec, store

SPEC = """
name = "bench"
controllers = ["PPASMC"]
samples = {n}
seed = {seed}
duration = 20.0
metrics_until = 10.0
[dimensions.mass]
targets = ["plant.m"]
relative = true
uniform = [0.9, 1.1]
[dimensions."plant.disturbance_scale"]
uniform = [0.5, 1.5]
"""


def timed(s: spec.Spec, cases: List[spec.Case], workers: int, runner: str,
          batch_size: int = 0) -> Dict[str, float]:
    with tempfile.TemporaryDirectory(prefix="qf-bench-") as d:
        t0 = time.perf_counter()
        res = engine.run(s, Path(d) / "c", workers=workers, runner=runner, progress=False,
                         log=lambda m: None, cases=cases, batch_size=batch_size or None)
        total = time.perf_counter() - t0
        busy = sum(r["wall_time"] for r in store.rows(Path(d) / "c"))
    assert res.ran == len(cases) and not res.interrupted
    bad = res.counts.get("error", 0)
    assert bad == 0, f"{bad} cases failed"
    return {"wall": res.wall, "startup": res.startup, "total": total, "busy": busy,
            "rate": len(cases) / res.wall, "batch_size": res.batch_size}


def main(argv: List[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    # 200 native cases, ~8 s sequential at ~42 ms a case (was 80, ~3.4 s since the native
    # master got faster): a longer run sees more of the same load in each configuration.
    ap.add_argument("--cases", type=int, default=200, help="native cases per run")
    ap.add_argument("--fmu-cases", type=int, default=8, help="fmu cases per run")
    ap.add_argument("--big", type=int, default=1000, help="the 1000-case native run")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)

    out: Dict[str, Any] = {"cores": engine.available_cores(),
                           "load_before": os.getloadavg()}
    for runner, n in (("native", args.cases), ("fmu", args.fmu_cases)):
        s = spec.loads(SPEC.format(n=n, seed=1))
        cases = spec.expand(s)
        runs: Dict[str, List[Dict[str, float]]] = {"seq": [], "dask1": [], "dask2": []}
        for r in range(args.rounds):
            # the same batches everywhere: the automatic size for 2 workers
            bs = engine.auto_batch_size(n, 2)
            runs["seq"].append(timed(s, cases, 0, runner, bs))
            runs["dask1"].append(timed(s, cases, 1, runner, bs))
            runs["dask2"].append(timed(s, cases, 2, runner, bs))
            print(f"{runner} round {r + 1}: " + ", ".join(
                f"{k} {v[-1]['wall']:.2f} s" for k, v in runs.items()), flush=True)
        med = {k: statistics.median(x["wall"] for x in v) for k, v in runs.items()}
        best = {k: min(x["wall"] for x in v) for k, v in runs.items()}
        start = {k: statistics.median(x["startup"] for x in v) for k, v in runs.items()}
        out[runner] = {
            "cases": n, "rounds": args.rounds, "wall_s": med, "best_wall_s": best,
            "startup_s": start,
            "cases_per_s": {k: n / v for k, v in med.items()},
            "efficiency_2": med["seq"] / (2 * med["dask2"]),
            "efficiency_2_best": best["seq"] / (2 * best["dask2"]),
            "overhead_1": med["dask1"] / med["seq"] - 1,
            "overhead_1_best": best["dask1"] / best["seq"] - 1,
            "overhead_per_case_ms": 1e3 * (med["dask1"] - med["seq"]) / n,
            # efficiency_2 = speed x fed: the cases' own speed on 2 workers against the
            # sequential loop (what a loaded machine takes away), and the share of the 2
            # workers' time spent in cases (what the engine's scheduling and tail lose)
            "speed_2": statistics.median(x["busy"] for x in runs["seq"])
            / statistics.median(x["busy"] for x in runs["dask2"]),
            "fed_2": statistics.median(x["busy"] / (2 * x["wall"]) for x in runs["dask2"]),
        }

    if args.big:
        s = spec.loads(SPEC.format(n=args.big, seed=2))
        cases = spec.expand(s)
        big = timed(s, cases, engine.available_cores(), "native")
        out["big"] = {"cases": args.big, **big}

    out["load_after"] = os.getloadavg()
    nat, fmu = out["native"], out["fmu"]
    lines = [
        "| figure | native | fmu | target |",
        "|---|---:|---:|---|",
        f"| cases/s, sequential loop (1 process) | {nat['cases_per_s']['seq']:.2f} | "
        f"{fmu['cases_per_s']['seq']:.3f} | |",
        f"| cases/s, LocalCluster 1 worker | {nat['cases_per_s']['dask1']:.2f} | "
        f"{fmu['cases_per_s']['dask1']:.3f} | |",
        f"| cases/s, LocalCluster 2 workers | {nat['cases_per_s']['dask2']:.2f} | "
        f"{fmu['cases_per_s']['dask2']:.3f} | |",
        f"| parallel efficiency, 2 workers vs sequential | {100 * nat['efficiency_2']:.0f} % "
        f"| {100 * fmu['efficiency_2']:.0f} % | >= 85 %: "
        f"{'met' if nat['efficiency_2'] >= 0.85 else 'NOT met'} (native), "
        f"{'met' if fmu['efficiency_2'] >= 0.85 else 'NOT met'} (fmu) |",
        f"| Dask overhead per case, 1 worker vs sequential | {100 * nat['overhead_1']:+.1f} % "
        f"({nat['overhead_per_case_ms']:+.1f} ms) | {100 * fmu['overhead_1']:+.1f} % "
        f"({fmu['overhead_per_case_ms']:+.1f} ms) | <= 5 %: "
        f"{'met' if nat['overhead_1'] <= 0.05 else 'NOT met'} (native), "
        f"{'met' if fmu['overhead_1'] <= 0.05 else 'NOT met'} (fmu) |",
        f"| efficiency = speed per case on 2 workers × workers' time in cases | "
        f"{100 * nat['speed_2']:.0f} % × {100 * nat['fed_2']:.0f} % | "
        f"{100 * fmu['speed_2']:.0f} % × {100 * fmu['fed_2']:.0f} % | |",
        f"| the same two, from the best round of each | "
        f"{100 * nat['efficiency_2_best']:.0f} %, {100 * nat['overhead_1_best']:+.1f} % | "
        f"{100 * fmu['efficiency_2_best']:.0f} %, {100 * fmu['overhead_1_best']:+.1f} % | |",
        f"| cluster start (median), 1 / 2 workers | {nat['startup_s']['dask1']:.1f} s / "
        f"{nat['startup_s']['dask2']:.1f} s | {fmu['startup_s']['dask1']:.1f} s / "
        f"{fmu['startup_s']['dask2']:.1f} s | paid once per campaign |",
    ]
    if "big" in out:
        b = out["big"]
        lines.append(f"| {b['cases']} 20-s PPASMC cases, native, {out['cores']} workers "
                     f"(start included) | {b['total']:.1f} s ({b['rate']:.1f} cases/s) | | "
                     f"<= 30 s: {'met' if b['total'] <= 30 else 'NOT met'} |")
    print("\n" + "\n".join(lines))
    print("\nload average (1, 5, 15 min) before: %.2f %.2f %.2f, after: %.2f %.2f %.2f"
          % (*out["load_before"], *out["load_after"]))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(out, indent=1) + "\n")
        print(f"\nwrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
