"""The benchmark's ports of the closed loop (bench/numpy_closed_loop.py, bench/numba_closed_loop.py)
compute what the Rust core computes: the PPASMC closed loop of the comparison scenario over a
short horizon (2 s simulated, through the end of both beta transients), against
`scenario::run` (examples/loop_timer.rs --metrics). Checked: the number of steps, RMSE/IAE of
x, y, z, psi (relative, <= 1e-9) and the state at the last sample. The batched worker of
bench/compare.py (loop_timer --batch 4, with and without --traces) reports its case 0 as the
single run, bit for bit.

numba is a benchmark dependency (bench/requirements.txt); without it the numba test fails, it
is not skipped. Its compiled code is cached on disk (QUADFMU_NUMBA_CACHE=1), so only the first
run pays the compile (~5-10 s); afterwards the module takes a few seconds.
"""
import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DURATION = 2.0
TOLERANCE = 1e-9  # relative, on the metrics (issue 13)
AXES = ("x", "y", "z", "psi")


def load_port(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "bench" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod  # numba's disk cache finds its functions' module by name
    spec.loader.exec_module(mod)
    return mod


def loop_timer(*args):
    out = subprocess.run(
        ["cargo", "run", "--release", "--quiet", "--example", "loop_timer", "--",
         "--duration", str(DURATION), *args, "--metrics"],
        cwd=ROOT, check=True, capture_output=True, text=True, env=os.environ.copy(),
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def rust():
    doc = loop_timer()
    assert doc["outcome"] == "Completed", doc["outcome"]
    assert doc["steps"] == round(DURATION / 1e-3)
    return doc


@pytest.mark.parametrize("traces", [False, True])
def test_batched_worker_reports_its_single_run(rust, traces):
    """What bench/compare.py's batched worker reports for case 0 (the comparison scenario,
    beside three cases of other masses) is the single run's, bit for bit, with and without
    traces."""
    doc = loop_timer("--batch", "4", *(["--traces"] if traces else []))
    assert doc["name"] == "rust-batched"
    for key in ("steps", "until", "rmse", "iae", "last_state", "outcome"):
        assert doc[key] == rust[key], key


def check_agrees(port, rust):
    assert port["steps"] == rust["steps"]
    assert port["until"] == rust["until"] == DURATION
    worst = {}
    for key in ("rmse", "iae"):
        for i, axis in enumerate(AXES):
            a, b = rust[key][i], port[key][i]
            assert a > 0.0
            worst[f"{key} {axis}"] = abs(a - b) / abs(a)
    bad = {k: v for k, v in worst.items() if v > TOLERANCE}
    assert not bad, f"relative differences above {TOLERANCE:g}: {bad}"
    for i, (a, b) in enumerate(zip(rust["last_state"], port["last_state"])):
        assert abs(a - b) <= TOLERANCE * max(abs(a), 1.0), f"state[{i}]: {a!r} vs {b!r}"


def test_numpy_port_agrees_with_rust(rust):
    numpy_port = load_port("numpy_closed_loop")
    check_agrees(numpy_port.run_metrics(DURATION), rust)


def test_numba_port_agrees_with_rust(rust, monkeypatch):
    try:
        import numba  # noqa: F401
    except ImportError:
        pytest.fail("numba is not installed: pip install -r bench/requirements.txt "
                    "(make venv does it)")
    monkeypatch.setenv("QUADFMU_NUMBA_CACHE", "1")
    numba_port = load_port("numba_closed_loop")
    res = numba_port.run(DURATION)
    check_agrees(res, rust)
    # Same operations in the same order on the same libm: the numba port is expected to be
    # bit-identical to the Rust core; report (not require) it.
    same = res["rmse"] == rust["rmse"] and res["iae"] == rust["iae"]
    print(f"numba port bit-identical to Rust on the metrics: {same}")
