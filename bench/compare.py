#!/usr/bin/env python3
"""Times the 20-s PPASMC closed loop in Rust, numba and numpy side by side, interleaved, in one run.

Same work everywhere: section-4 comparison scenario, 20 s simulated, 1 ms control step, RK4 at
0.1 ms (10 substeps per step), PPASMC with its defaults, one evaluation per sample.

Each contender is a long-lived worker process that speaks one line protocol on stdin/stdout
(JSON lines), so that all of them are timed the same way, in steady state, one at a time:

- on start the worker prints {"ready": true, "name", "version", "setup_s"} (setup_s: the
  numba compile time; the Rust warm-up run; 0 for numpy);
- `time N` runs the 20-s loop N times and answers {"times_s": [...]} (each run's wall time,
  measured inside the worker); a worker that advances several cases per run (a batched
  runner) says "cases": L in its greeting, and the driver divides by L to report per-case
  figures;
- `metrics` answers the RMSE/IAE of x, y, z, psi over the first 10 s and the state at the last
  sample of one run; `quit` ends it.

Workers:
  rust   `cargo run --release --example loop_timer -- --serve` (examples/loop_timer.rs:
         `scenario::run`, full trace recorded, as the native runner does)
  rust-batched  `... loop_timer -- --serve --batch L` (core::batch::run_batch_summaries of L
         cases in lock-step, case 0 the same scenario, the others with the mass changed by up
         to +-10 %; each case keeps its summary and last state, not its trace: what a
         campaign reads, and what the numba port keeps); reported per case (time / L).
         `loop_timer --batch L --traces` times core::batch::run_batch, every trace recorded
  numba  `PYTHON bench/numba_closed_loop.py --serve` (compiled at start, no disk cache)
  numpy  `PYTHON bench/numpy_closed_loop.py --serve`

Targets (issue 13): single run >= 2x numba (numba/rust >= 2), batched >= 4x numba per case
(numba/rust-batched >= 4); both are reported as met or not, from the medians.

The schedule: --rounds R rounds; in each, Rust --rust-reps runs, then numba --numba-reps runs,
then numpy (--numpy-reps runs in all, spread over the rounds). Reported: median and minimum of
all runs of each contender, the ratios of the medians and of the minima, and the median over
the rounds of the per-round ratio numba/Rust (both timed within seconds of each other).

Exit status 1 if the metrics of numba or numpy differ from Rust's by more than --tolerance
(relative, largest over the eight figures), else 0.

Usage: python3 bench/compare.py [--rounds R] [--rust-reps N] [--numba-reps N]
       [--numpy-reps N] [--batch L] [--python PATH] [--tolerance REL] [--skip-numpy]
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
AXES = ["x", "y", "z", "psi"]


class Worker:
    """A contender's worker process (see the module docstring for the protocol)."""

    def __init__(self, name, argv, env=None):
        self.name = name
        self.proc = subprocess.Popen(
            argv, cwd=ROOT, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env,
            bufsize=1,
        )
        self.hello = self._read()
        if not self.hello.get("ready"):
            raise RuntimeError(f"{name}: unexpected greeting {self.hello}")
        self.cases = self.hello.get("cases", 1)

    def _read(self):
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError(f"{self.name}: worker exited (status {self.proc.wait()})")
        msg = json.loads(line)
        if "error" in msg:
            raise RuntimeError(f"{self.name}: {msg['error']}")
        return msg

    def ask(self, cmd):
        self.proc.stdin.write(cmd + "\n")
        self.proc.stdin.flush()
        return self._read()

    def time(self, n):
        """Per-case wall times of n runs, s."""
        return [t / self.cases for t in self.ask(f"time {n}")["times_s"]]

    def close(self):
        try:
            self.proc.stdin.write("quit\n")
            self.proc.stdin.close()
        except (BrokenPipeError, OSError):
            pass
        self.proc.wait(timeout=60)


def contenders(args):
    """name, argv, env, runs per round (None: spread `total` runs over the rounds), total."""
    py_env = {k: v for k, v in os.environ.items() if k != "QUADFMU_NUMBA_CACHE"}
    rust_env = dict(os.environ)
    out = [
        ("rust", ["cargo", "run", "--quiet", "--release", "--example", "loop_timer", "--",
                  "--serve"], rust_env, args.rust_reps, None),
    ]
    if args.batch > 0:
        out.append(("rust-batched", ["cargo", "run", "--quiet", "--release", "--example",
                                     "loop_timer", "--", "--serve", "--batch", str(args.batch)],
                    rust_env, args.rust_reps, None))
    out.append(("numba", [args.python, "bench/numba_closed_loop.py", "--serve"], py_env,
                args.numba_reps, None))
    if not args.skip_numpy:
        out.append(("numpy", [args.python, "bench/numpy_closed_loop.py", "--serve"], py_env,
                    None, args.numpy_reps))
    return out


def spread(total, rounds):
    """How many of `total` runs go into each of `rounds` rounds, evenly spread."""
    per = [0] * rounds
    for i in range(total):
        per[min(rounds - 1, (i * rounds) // total)] += 1
    return per


def cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def rel(a, b):
    return abs(a - b) / abs(a) if a != 0 else abs(b)


def fmt_t(s):
    return f"{s * 1e3:9.2f} ms" if s < 1.0 else f"{s:9.3f} s "


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--rust-reps", type=int, default=4, help="Rust runs per round")
    ap.add_argument("--numba-reps", type=int, default=4, help="numba runs per round")
    ap.add_argument("--numpy-reps", type=int, default=2, help="numpy runs in all")
    ap.add_argument("--batch", type=int, default=4,
                    help="cases of the batched Rust worker (0: no batched column)")
    ap.add_argument("--skip-numpy", action="store_true")
    ap.add_argument("--python", default=sys.executable, help="Python with numpy and numba")
    ap.add_argument("--tolerance", type=float, default=1e-9, help="relative, on the metrics")
    args = ap.parse_args()

    check = subprocess.run([args.python, "-c", "import numpy, numba"], capture_output=True)
    if check.returncode != 0:
        sys.exit(f"compare.py: {args.python} lacks numpy or numba; install requirements.txt "
                 "and bench/requirements.txt into it, or pass --python")
    blas = {k: os.environ[k] for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE") if k in os.environ}
    print(f"machine: {os.cpu_count()} CPUs, {cpu_model()}" + (f", {blas}" if blas else ""))
    print(f"python {platform.python_version()}; load average at start "
          f"{os.getloadavg()[0]:.2f}")
    print("work: PPASMC closed loop, 20 s simulated, 1 ms control step, RK4 at 0.1 ms\n")

    specs = contenders(args)
    # Build the Rust worker before anything is timed (cargo prints nothing with --quiet).
    subprocess.run(["cargo", "build", "--quiet", "--release", "--example", "loop_timer"],
                   cwd=ROOT, check=True)
    workers = {}
    for name, argv, env, _, _ in specs:
        start = time.perf_counter()
        workers[name] = Worker(name, argv, env)
        h = workers[name].hello
        print(f"{name:<6} {h.get('version', '?'):<8} started in "
              f"{time.perf_counter() - start:6.2f} s; setup (compile or warm-up) "
              f"{h['setup_s']:.3f} s")
    print()

    times = {name: [] for name, *_ in specs}
    per_round = {name: [] for name, *_ in specs}
    plan = {name: ([reps] * args.rounds if reps is not None else spread(total, args.rounds))
            for name, _, _, reps, total in specs}
    try:
        for r in range(args.rounds):
            cells = []
            for name, *_ in specs:
                n = plan[name][r]
                if n == 0:
                    per_round[name].append(None)
                    continue
                ts = workers[name].time(n)
                times[name].extend(ts)
                per_round[name].append(statistics.median(ts))
                cells.append(f"{name} {fmt_t(statistics.median(ts)).strip()} (x{n})")
            print(f"round {r + 1}/{args.rounds}: " + ", ".join(cells), flush=True)
        metrics = {name: w.ask("metrics") for name, w in workers.items()}
    finally:
        for w in workers.values():
            w.close()
    print(f"load average at end {os.getloadavg()[0]:.2f}\n")

    med = {n: statistics.median(ts) for n, ts in times.items()}
    mn = {n: min(ts) for n, ts in times.items()}
    print(f"{'':<24} {'median':>12} {'min':>12} {'runs':>5}")
    for n, ts in times.items():
        label = n + (f" (per case, {workers[n].cases})" if workers[n].cases > 1 else "")
        print(f"{label:<24} {fmt_t(med[n])} {fmt_t(mn[n])} {len(ts):>5}")
    print()
    batched = "rust-batched" in times
    pairs = [("numba", "rust")]
    if batched:
        pairs += [("numba", "rust-batched"), ("rust", "rust-batched")]
    if "numpy" in times:
        pairs += [("numpy", "rust"), ("numpy", "numba")]
    for a, b in pairs:
        print(f"ratio {a}/{b}: medians {med[a] / med[b]:7.2f}x, minima {mn[a] / mn[b]:7.2f}x")
    for other in ["rust"] + (["rust-batched"] if batched else []):
        rr = [a / b for a, b in zip(per_round["numba"], per_round[other])]
        print(f"ratio numba/{other} per round: {', '.join(f'{v:.2f}' for v in rr)}; "
              f"median {statistics.median(rr):.2f}x")
    print(f"(numba compile time {workers['numba'].hello['setup_s']:.2f} s, not included)")
    print(f"RATIOS numba_over_rust={med['numba'] / med['rust']:.3f}"
          + (f" numba_over_rust_batched={med['numba'] / med['rust-batched']:.3f}"
             if batched else "")
          + (f" numpy_over_rust={med['numpy'] / med['rust']:.1f}" if "numpy" in med else ""))
    print("\ntargets (issue 13, from the medians):")
    single = med["numba"] / med["rust"]
    print(f"  single run  >= 2x numba: {single:5.2f}x  {'MET' if single >= 2.0 else 'NOT MET'}")
    if batched:
        per_case = med["numba"] / med["rust-batched"]
        print(f"  batched     >= 4x numba per case: {per_case:5.2f}x  "
              f"{'MET' if per_case >= 4.0 else 'NOT MET'}")

    print("\nmetrics over the first 10 s (relative difference to Rust):")
    ref = metrics["rust"]
    worst = 0.0
    for name, m in metrics.items():
        if name == "rust":
            continue
        w = 0.0
        for key in ("rmse", "iae"):
            cells = []
            for i, axis in enumerate(AXES):
                d = rel(ref[key][i], m[key][i])
                w = max(w, d)
                cells.append(f"{axis} {m[key][i]:.12e} ({d:.1e})")
            print(f"  {name:<6} {key.upper():<4} " + ", ".join(cells))
        sd = max(abs(a - b) / max(abs(a), 1.0) for a, b in zip(ref["last_state"],
                                                                 m["last_state"]))
        print(f"  {name:<6} largest relative difference {w:.2e}; state at the last sample "
              f"{sd:.1e} (relative to max(|x|, 1))")
        worst = max(worst, w)
    print(f"  rust   RMSE " + ", ".join(f"{a} {v:.12e}" for a, v in zip(AXES, ref["rmse"])))
    print(f"  rust   IAE  " + ", ".join(f"{a} {v:.12e}" for a, v in zip(AXES, ref["iae"])))
    print(f"largest relative difference: {worst:.2e} (tolerance {args.tolerance:g})")
    if worst > args.tolerance:
        print("compare.py: a port does not compute the same thing as Rust")
        sys.exit(1)


if __name__ == "__main__":
    main()
