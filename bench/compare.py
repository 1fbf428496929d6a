#!/usr/bin/env python3
"""Times the 20-s PPASMC closed loop in Rust and in numpy side by side and prints the ratio.

Same work on both sides: section-4 comparison scenario, 20 s simulated, 1 ms control step,
RK4 at 0.1 ms (10 substeps per step). The Rust side is `scenario::run` timed by
`cargo bench --bench closed_loop -- --loop-only REPS` (median of REPS after one warm-up), run
once before and once after the numpy side; the ratio uses the slower of the two Rust medians.
The numpy side is bench/numpy_closed_loop.py, run with the Python given by --python (default:
this interpreter), which must have numpy.

Also checks that both compute the same thing: the RMSE/IAE of x, y, z, psi over the first
10 s, compared component by component.

Usage: python3 bench/compare.py [--rust-reps N] [--numpy-reps N] [--python PATH]
Exit status 1 if the metrics differ by more than --tolerance (relative), else 0.
"""

import argparse
import json
import os
import platform
import re
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
AXES = ["x", "y", "z", "psi"]


def rust(reps):
    out = subprocess.run(
        ["cargo", "bench", "--quiet", "--bench", "closed_loop", "--", "--loop-only", str(reps)],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    timing = re.search(r"^RUST_PPASMC_20S (.*)$", out, re.M)
    metrics = re.search(r"^RUST_PPASMC_METRICS (.*)$", out, re.M)
    if not (timing and metrics):
        sys.exit(f"compare.py: unexpected output of the Rust bench:\n{out}")
    t = dict(kv.split("=") for kv in timing.group(1).split())
    m = dict(kv.split("=") for kv in metrics.group(1).split())
    return {
        "median_s": float(t["median_s"]),
        "min_s": float(t["min_s"]),
        "reps": int(t["reps"]),
        "rmse": [float(v) for v in m["rmse"].split(",")],
        "iae": [float(v) for v in m["iae"].split(",")],
    }


def numpy_run(python):
    out = subprocess.run(
        [python, str(ROOT / "bench" / "numpy_closed_loop.py"), "--json"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rust-reps", type=int, default=20)
    ap.add_argument("--numpy-reps", type=int, default=1)
    ap.add_argument("--python", default=sys.executable, help="Python with numpy")
    ap.add_argument("--tolerance", type=float, default=1e-6, help="relative, on the metrics")
    args = ap.parse_args()

    check = subprocess.run([args.python, "-c", "import numpy"], capture_output=True)
    if check.returncode != 0:
        sys.exit(
            f"compare.py: {args.python} has no numpy; e.g. python3 -m venv /tmp/benchvenv && "
            "/tmp/benchvenv/bin/pip install numpy, then --python /tmp/benchvenv/bin/python"
        )
    blas = {k: os.environ[k] for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE") if k in os.environ}
    print(f"machine: {os.cpu_count()} CPUs, {cpu_model()}" + (f", {blas}" if blas else ""))
    print("work: PPASMC closed loop, 20 s simulated, 1 ms control step, RK4 at 0.1 ms\n")

    r1 = rust(args.rust_reps)
    nps = [numpy_run(args.python) for _ in range(args.numpy_reps)]
    r2 = rust(args.rust_reps)

    np_wall = statistics.median(n["wall_s"] for n in nps)
    rust_s = max(r1["median_s"], r2["median_s"])
    rust_min = min(r1["min_s"], r2["min_s"])
    print(f"Rust  scenario::run  median {r1['median_s'] * 1e3:8.2f} ms (before), "
          f"{r2['median_s'] * 1e3:8.2f} ms (after); min {rust_min * 1e3:.2f} ms; "
          f"{args.rust_reps} reps each")
    print(f"numpy {nps[0]['numpy']:<6} closed loop {np_wall:8.2f} s"
          f" ({'median of ' + str(len(nps)) + ' runs' if len(nps) > 1 else '1 run'})")
    ratio = np_wall / rust_s
    print(f"ratio numpy / Rust: {ratio:.0f}x (target >= 300x)")
    print(f"RATIO numpy_s={np_wall:.4f} rust_s={rust_s:.6f} ratio={ratio:.1f}")

    print("\nmetrics over the first 10 s, Rust vs numpy (relative difference):")
    worst = 0.0
    for name in ("rmse", "iae"):
        cells = []
        for i, axis in enumerate(AXES):
            a, b = r1[name][i], nps[0][name][i]
            rel = abs(a - b) / abs(a) if a != 0 else abs(b)
            worst = max(worst, rel)
            cells.append(f"{axis} {a:.10e} / {b:.10e} ({rel:.1e})")
        print(f"  {name.upper():<4} " + "\n       ".join(cells))
    print(f"largest relative difference: {worst:.2e} (tolerance {args.tolerance:g})")
    if worst > args.tolerance:
        print("compare.py: the numpy port does not compute the same thing as Rust")
        sys.exit(1)


if __name__ == "__main__":
    main()
