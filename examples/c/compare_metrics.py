#!/usr/bin/env python3
"""Compare a C run's metrics with the native run's metrics.json.

    compare_metrics.py NATIVE_METRICS_JSON RUN_JSON [--rtol 1e-9] [--label NAME]

RUN_JSON is what examples/c/closed_loop.c or examples/wine/master.c print:
{"PPASMC": {"rmse": [x, y, z, psi], "iae": [...]}, ...}; the native figures are
scenarios.comparison.<controller>.table.{rmse,iae}. Exits 1 if any figure differs by more
than rtol (relative). Standard library only.
"""
import argparse
import json
import sys

AXES = ("x", "y", "z", "psi")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("native")
    ap.add_argument("run")
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--label", default="run")
    a = ap.parse_args()
    native = json.load(open(a.native))["scenarios"]["comparison"]
    run = json.load(open(a.run))
    worst, bad = 0.0, []
    for ctl in ("PPASMC", "ASMC", "APID"):
        if ctl not in run:
            bad.append(f"{ctl}: missing from {a.run}")
            continue
        for metric in ("rmse", "iae"):
            for i, axis in enumerate(AXES):
                want = native[ctl]["table"][metric][i]
                got = run[ctl][metric][i]
                rel = abs(got - want) / max(abs(want), 1e-300)
                worst = max(worst, rel)
                if not rel <= a.rtol:
                    bad.append(f"{ctl} {metric} {axis}: {got!r} vs native {want!r} (rel {rel:.3g})")
    print(f"{a.label}: 24 figures (RMSE, IAE of x, y, z, psi for PPASMC, ASMC, APID); "
          f"largest relative difference to the native run {worst:.3g} (tolerance {a.rtol:g})")
    for b in bad:
        print("  MISMATCH " + b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
