"""Robustness campaigns (quadfmu.campaign, docs/robustness.md): spec checks, the two runners,
the store, resume, determinism across worker counts, a real multi-process Dask cluster that
loses a worker, the report, the replay and rule N's analysis.

Short cases (1-2 s simulated) keep the file under a minute or so on two cores.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Dict, List

import pytest

from quadfmu.campaign import engine, report, runners, spec, store, tuning
from quadfmu.campaign.spec import SpecError

ROOT = Path(__file__).resolve().parents[2]
QUADFMU = [sys.executable, "-m", "quadfmu"]

TINY = """
name = "tiny"
controllers = ["PPASMC", "ASMC", "APID"]
samples = 3
seed = 7
duration = 1.0
metrics_until = 1.0

[dimensions.mass]
targets = ["plant.m"]
relative = true
uniform = [0.7, 1.3]

[dimensions.U1_max]
targets = ["plant.U1_max", "controller.U1_max"]
uniform = [25.0, 40.0]

[dimensions."case.command_delay"]
grid = [0, 2]
"""


def _strip(rows: List[Dict[str, Any]]) -> List[Dict[str, Any]]:
    """Rows without what depends on the run (wall time)."""
    return [{k: v for k, v in r.items() if k != "wall_time"} for r in rows]


def _write(tmp_path: Path, text: str, name: str = "spec.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.fixture(scope="module")
def tiny(tmp_path_factory) -> Dict[str, Any]:
    """The tiny campaign run once in this process (the reference rows)."""
    d = tmp_path_factory.mktemp("tiny")
    s = spec.loads(TINY, d / "spec.toml")
    res = engine.run(s, d / "seq", workers=0, batch_size=4, progress=False, log=lambda m: None)
    assert res.ran == 18 and not res.interrupted
    return {"spec": s, "dir": d / "seq", "rows": store.rows(d / "seq"), "tmp": d}


# ----------------------------------------------------------------------------------------
# The spec, checked before anything runs


BAD = [
    # (what is wrong, the spec text, the field named, a part of the message)
    ("unknown parameter", '[dimensions."plant.mass"]\nuniform = [1.0, 2.0]',
     'dimensions."plant.mass"', "QuadrotorPlant has no variable named 'mass'"),
    ("unknown parameter of one controller", '[dimensions.eta]\n'
     'targets = ["controller.eta_x"]\ngrid = [1.0, 2.0]',
     "dimensions.eta.targets[0]", "has no variable named 'eta_x'"),
    ("an output, not a parameter", '[dimensions.x]\ntargets = ["plant.x"]\ngrid = [1.0]',
     "dimensions.x.targets[0]", "not a parameter"),
    ("unknown group", '[dimensions.m]\ntargets = ["plnt.m"]\ngrid = [1.0]',
     "dimensions.m.targets[0]", "the group must be one of"),
    ("negative mass", "[plant]\nm = -1.0", "plant.m", "plant.m must be > 0 kg"),
    ("a mass range reaching below 0", '[dimensions."plant.m"]\nuniform = [-1.0, 2.0]',
     'dimensions."plant.m"', "must be > 0 kg; this uniform distribution gives -1"),
    ("a relative mass below 0", '[dimensions.mass]\ntargets = ["plant.m"]\nrelative = true\n'
     'uniform = [-0.5, 1.0]', "dimensions.mass", "must be > 0 kg"),
    ("an empty range", '[dimensions."plant.m"]\nuniform = [2.5, 1.5]',
     'dimensions."plant.m".uniform', "is empty"),
    ("an empty grid", '[dimensions."plant.m"]\ngrid = []',
     'dimensions."plant.m".grid', "non-empty list"),
    ("a normal that can make the mass negative",
     '[dimensions."plant.m"]\nnormal = { mean = 2.0, std = 0.3 }',
     'dimensions."plant.m"', "can produce any value, and plant.m must be > 0 kg"),
    ("a truncation outside the physical range",
     '[dimensions."plant.I_x"]\nnormal = { mean = 0.002, std = 0.001, truncate = [-0.001, '
     '0.004] }', 'dimensions."plant.I_x"', "plant.I_x must be > 0"),
    ("a normal on the disturbance scale", '[dimensions."plant.disturbance_scale"]\n'
     'normal = { mean = 1.0, std = 1.0 }', 'dimensions."plant.disturbance_scale"',
     "must be >= 0"),
    ("a zero step", "step = 0.0", "step", "case.step must be > 0"),
    ("a fractional delay", '[dimensions."case.command_delay"]\nuniform = [0.0, 2.0]',
     'dimensions."case.command_delay"', "whole numbers"),
    ("a negative delay", '[dimensions."case.command_delay"]\ngrid = [0, -1]',
     'dimensions."case.command_delay".grid[1]', "must be >= 0"),
    ("a window longer than the run", "metrics_until = 30.0", "metrics_until",
     "longer than the run"),
    ("an unknown field", "sample = 3", "sample", "unknown field"),
    ("an unknown dimension field", '[dimensions."plant.m"]\nuniform = [1.0, 2.0]\nlog = true',
     'dimensions."plant.m".log', "unknown field"),
    ("two distributions", '[dimensions."plant.m"]\nuniform = [1.0, 2.0]\ngrid = [1.0]',
     'dimensions."plant.m"', "exactly one of grid, uniform, normal"),
    ("a target driven twice", '[dimensions.a]\ntargets = ["plant.m"]\ngrid = [1.5, 2.0]\n'
     '[dimensions.b]\ntargets = ["plant.m"]\ngrid = [2.5]', "dimensions.b",
     "plant.m is already set by dimensions.a"),
    ("an expression reading no dimension", '[derived]\n"plant.x_0" = "offset * 2"',
     'derived."plant.x_0"', "'offset' is not a dimension"),
    ("draws of nothing random", 'samples = 4\n[dimensions."plant.m"]\ngrid = [1.5, 2.0]',
     "samples", "no dimension is random"),
    ("a runner that does not exist", 'runner = "gpu"', "runner", "one of native, fmu"),
    # refused by the model itself at initialization (the filter's omega*h >= 2)
    ("a filter the discretisation cannot take", "[controller]\nfilter_omega = 3000.0",
     "controller.filter_omega", "filter_omega"),
]


BASE = """name = "bad"
controllers = ["PPASMC", "ASMC", "APID"]
samples = 1
seed = 7
duration = 1.0
metrics_until = 1.0
"""
#: The four the issue names, also through the command.
THROUGH_THE_COMMAND = ("unknown parameter", "negative mass", "an empty range",
                       "a normal that can make the mass negative")


def _bad_text(body: str) -> str:
    """BASE with ``body`` appended; a top-level key of ``body`` replaces BASE's."""
    top = set()
    for line in body.splitlines():
        if line.startswith("["):
            break
        top.add(line.split("=")[0].strip())
    head = "\n".join(line for line in BASE.splitlines() if line.split("=")[0].strip() not in top)
    return head + "\n" + body + "\n"


@pytest.mark.parametrize("what,body,field,message", BAD, ids=[b[0] for b in BAD])
def test_a_bad_spec_is_refused_naming_the_field_before_anything_runs(
        tmp_path, what, body, field, message):
    text = _bad_text(body)
    with pytest.raises(SpecError) as err:
        engine.run(spec.loads(text), tmp_path / "out", workers=0, progress=False,
                   log=lambda m: None)
    assert err.value.field == field, str(err.value)
    assert message in str(err.value), str(err.value)
    assert not (tmp_path / "out").exists()  # nothing was written, nothing ran
    if what in THROUGH_THE_COMMAND:  # the command says the same, with exit status 2
        proc = subprocess.run([*QUADFMU, "campaign", str(_write(tmp_path, text)), "--out",
                               str(tmp_path / "out2"), "--workers", "0"],
                              capture_output=True, text=True)
        assert proc.returncode == 2, proc.stderr
        assert f"invalid spec: {field}: " in proc.stderr and message in proc.stderr
        assert not (tmp_path / "out2").exists()


def test_the_command_and_its_help():
    for args in (["campaign", "--help"], ["campaign", "report", "--help"],
                 ["campaign", "replay", "--help"], ["campaign", "tuning", "--help"]):
        proc = subprocess.run([*QUADFMU, *args], capture_output=True, text=True)
        assert proc.returncode == 0 and "usage: quadfmu campaign" in proc.stdout, proc.stderr
    proc = subprocess.run([*QUADFMU, "campaign", str(ROOT / "campaigns" / "tuning.toml"),
                           "--check"], capture_output=True, text=True)
    assert proc.returncode == 0 and "378 cases" in proc.stderr, proc.stderr


def test_the_shipped_specs_expand_as_documented():
    default = spec.load(ROOT / "campaigns" / "default.toml")
    cases = spec.expand(default)
    assert len(cases) == 1998
    assert {c.controller for c in cases} == {"PPASMC", "ASMC", "APID", "PPASMC_paper",
                                             "ASMC_paper", "APID_paper"}
    m = [c.spec["plant"]["m"] for c in cases]
    assert 1.4 <= min(m) < 1.5 and 2.5 < max(m) <= 2.6
    assert all(c.spec["plant"]["U1_max"] == c.spec["controller_parameters"]["U1_max"]
               for c in cases)
    assert all(c.spec["step"] == c.spec["controller_parameters"]["control_step"]
               for c in cases)
    offsets = [sum(c.spec["plant"][k] ** 2 for k in ("x_0", "y_0", "z_0")) ** 0.5
               for c in cases]
    assert max(offsets) <= 1.0 + 1e-12
    # the same draws for every controller (common random numbers)
    by = {}
    for c in cases:
        by.setdefault((c.cell, c.sample), set()).add(c.spec["plant"]["m"])
    assert all(len(v) == 1 for v in by.values())

    tune = spec.expand(spec.load(ROOT / "campaigns" / "tuning.toml"))
    assert len(tune) == 3 * 42 * 3
    for c in ("PPASMC_paper", "ASMC_paper", "APID_paper"):
        mine = [x for x in tune if x.controller == c]
        points = {tuple(v for k, v in x.dims.items() if k != "case.step") for x in mine}
        assert len(points) == 42
        assert {x.spec["step"] for x in mine} == {5e-4, 1e-3, 2e-3}
        assert all(x.spec["order"] == "gauss_seidel" and x.spec["command_delay"] == 0
                   and x.spec["duration"] == 20.0 and x.spec["metrics_until"] == 10.0
                   for x in mine)
    ppasmc = [x.spec["controller_parameters"] for x in tune if x.controller == "PPASMC_paper"]
    assert {round(p["T_s_position"] / p["T_s_attitude"], 12) for p in ppasmc} == {1.5, 3.0}
    asmc = [x.spec["controller_parameters"] for x in tune if x.controller == "ASMC_paper"]
    assert {round(p["omega_attitude"] / p["omega_position"], 12) for p in asmc} == {5.0, 10.0}


def test_presets_name_an_fmu_with_fixed_parameters():
    text = BASE.replace('controllers = ["PPASMC", "ASMC", "APID"]',
                        'controllers = ["PPASMC", "unguarded"]') + """
[presets.unguarded]
fmu = "PPASMC"
parameters = { anti_windup = 0, first_sample = 0 }
[dimensions."plant.m"]
grid = [1.8, 2.2]
"""
    cases = spec.expand(spec.loads(text))
    assert [c.controller for c in cases] == ["PPASMC", "PPASMC", "unguarded", "unguarded"]
    assert all(c.spec["controller"] == "PPASMC" for c in cases)
    assert cases[2].spec["controller_parameters"] == {"anti_windup": 0, "first_sample": 0}
    assert len({c.case_id for c in cases}) == 4
    with pytest.raises(SpecError) as err:  # a preset parameter the FMU does not have
        spec.loads(text.replace("first_sample = 0", "eta = 1.0"))
    assert err.value.field == "presets.unguarded.parameters.eta"
    with pytest.raises(SpecError) as err:  # driven by a dimension too
        spec.loads(text + '[dimensions."controller.anti_windup"]\ngrid = [0, 1]\n')
    assert "fixed by the preset unguarded" in str(err.value)


def test_case_keys_are_content_hashes():
    s = spec.loads(TINY)
    cases = spec.expand(s)
    assert len({c.case_id for c in cases}) == len(cases) == 18
    again = spec.expand(spec.loads(TINY))
    assert [c.case_id for c in again] == [c.case_id for c in cases]
    c = cases[0]
    assert c.case_id == spec.case_id(json.loads(spec.canonical(c.spec)))
    changed = dict(c.spec, duration=2.0)
    assert spec.case_id(changed) != c.case_id


# ----------------------------------------------------------------------------------------
# Runners and store


def test_the_two_runners_agree_to_1e_9(tmp_path):
    """A sample of cases over every controller FMU, both master orders, the connectors and
    delays, through qf_run_case and through the FMUs with fmpy: the same metrics."""
    text = """
name = "agree"
controllers = ["PPASMC", "ASMC", "APID", "PPASMC_paper", "ASMC_paper", "APID_paper"]
samples = 1
seed = 3
duration = 1.5
metrics_until = 1.5
[dimensions."plant.disturbance_scale"]
uniform = [0.0, 3.0]
[dimensions."plant.m"]
uniform = [1.5, 2.5]
[dimensions."case.order"]
grid = ["gauss_seidel", "jacobi"]
"""
    cases = spec.expand(spec.loads(text))
    # delays and connectors on top, one case each
    extra = [dict(cases[0].spec, command_delay=2), dict(cases[3].spec, measurement_delay=1),
             dict(cases[5].spec, connectors="zero", order="jacobi"),
             dict(cases[7].spec, plant=dict(cases[7].spec["plant"], x_0=0.8, z_0=-0.4))]
    checked = 0
    for case in [c.spec for c in cases] + extra:
        a = runners.run_one("native", case)
        b = runners.run_one("fmu", case)
        assert a["outcome"] != "error", a["error"]
        assert b["outcome"] != "error", b["error"]
        assert runners.agree(a, b, 1e-9) == [], (case, a, b)
        checked += 1
    assert checked == 16


def test_a_campaign_through_the_fmus_gives_the_native_rows(tmp_path, tiny):
    s = tiny["spec"]
    cases = spec.expand(s)[::4]
    res = engine.run(s, tmp_path / "fmu", workers=0, runner="fmu", progress=False,
                     log=lambda m: None, cases=cases)
    assert res.ran == len(cases)
    got = store.rows(tmp_path / "fmu")
    want = {r["case_id"]: r for r in tiny["rows"]}
    for r in got:
        assert r["runner"] == "fmu"
        assert runners.agree(r, want[r["case_id"]]) == []


def test_rows_hold_every_parameter_and_the_outcome(tiny):
    r = tiny["rows"][0]
    for col in ("case_id", "controller", "seed", "sample", "plant.m", "plant.U1_max",
                "controller.U1_max", "case.command_delay", "case.step", "dim.mass",
                "case_json", "outcome", "in_control", "loss_of_control_at",
                "time_envelope_violated", "time_saturated_U1", "time_saturated_U_psi",
                "max_tilt", "rmse_x", "rmse_y", "rmse_z", "rmse_psi", "iae_x", "iae_psi",
                "wall_time"):
        assert col in r, col
    assert r["seed"] == 7 and r["wall_time"] > 0
    assert json.loads(r["case_json"])["plant"]["m"] == r["plant.m"]
    assert spec.case_id(json.loads(r["case_json"])) == r["case_id"]


def test_a_row_is_written_once(tmp_path, tiny):
    s = tiny["spec"]
    cases = spec.expand(s)
    st = store.Store(tmp_path / "s", s, cases)
    rows = [dict(r) for r in tiny["rows"][:5]]
    assert st.write(rows) == 5
    assert st.write(rows[2:] + [dict(tiny["rows"][6])]) == 1
    assert len(store.done_ids(tmp_path / "s")) == 6
    # another spec in the same folder is refused
    other = spec.loads(TINY.replace("seed = 7", "seed = 8"))
    with pytest.raises(store.StoreError, match="another campaign"):
        store.Store(tmp_path / "s", other, spec.expand(other))


def test_a_folder_refuses_a_rerun_by_another_build(tmp_path, tiny, monkeypatch):
    """A rerun after a rebuild (another library or FMU files, or the other runner) would
    mix rows of two builds in one folder and report the old rows as current: refused before
    anything runs, naming both builds; the same build resumes; a folder without rows takes
    the new build; one whose rows have no recorded build (older) is refused too."""
    s = tiny["spec"]
    cases = spec.expand(s)
    built = runners.build_id("native")
    assert built.startswith("native ") and built == runners.build_id("native")
    assert runners.build_id("fmu", s.controllers) != built
    st = store.Store(tmp_path / "s", s, cases)
    st.claim(built)
    assert st.write([dict(r) for r in tiny["rows"][:2]]) == 2
    assert json.loads((tmp_path / "s" / "campaign.json").read_text())["build"] == built
    store.Store(tmp_path / "s", s, cases).claim(built)  # the same build: resumes
    with pytest.raises(store.StoreError, match="another build") as err:
        store.Store(tmp_path / "s", s, cases).claim("native 0123456789abcdef")
    assert built in str(err.value) and "native 0123456789abcdef" in str(err.value)
    # through the engine: the rebuilt library is refused before any case runs
    monkeypatch.setattr(runners, "build_id", lambda name, controllers=(): f"{name} rebuilt")
    with pytest.raises(store.StoreError, match="another build"):
        engine.run(s, tmp_path / "s", workers=0, progress=False, log=lambda m: None)
    assert len(store.done_ids(tmp_path / "s")) == 2
    # a folder that holds no rows yet takes the build of its first run
    store.Store(tmp_path / "empty", s, cases).claim("native a")
    store.Store(tmp_path / "empty", s, cases).claim("native b")
    assert json.loads((tmp_path / "empty" / "campaign.json").read_text())["build"] == "native b"
    # rows without a recorded build
    old = store.Store(tmp_path / "old", s, cases)
    old.write([dict(tiny["rows"][0])])
    with pytest.raises(store.StoreError, match="a build it did not record"):
        store.Store(tmp_path / "old", s, cases).claim(built)


def test_the_folder_records_the_build_the_workers_run(tmp_path, tiny, monkeypatch):
    """On a cluster the rows come from the workers, which with --scheduler may run another
    machine's build (and the command needs none): the folder records theirs, all of one
    build, and a folder of another build is refused before any case runs."""
    import threading

    from distributed import LocalCluster

    def build_id(name: str, controllers: Any = ()) -> str:  # the workers: other threads
        main = threading.current_thread() is threading.main_thread()
        return f"{name} {'command' if main else 'worker'}"

    monkeypatch.setattr(runners, "build_id", build_id)
    s = tiny["spec"]
    cases = spec.expand(s)
    st = store.Store(tmp_path / "out", s, cases)
    st.claim("native command")
    st.write([dict(tiny["rows"][0])])
    with LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster:
        with pytest.raises(store.StoreError, match=r"another build \(native command\); "
                                                    r"this run: native worker"):
            engine.run(s, tmp_path / "out", scheduler=cluster.scheduler_address,
                       progress=False, log=lambda m: None)
        assert len(store.done_ids(tmp_path / "out")) == 1
        res = engine.run(s, tmp_path / "fresh", scheduler=cluster.scheduler_address,
                         progress=False, log=lambda m: None)
    assert res.ran == len(cases)
    assert json.loads((tmp_path / "fresh" / "campaign.json").read_text())["build"] == \
        "native worker"
    with pytest.raises(store.StoreError, match="different builds.*tcp://b: native old"):
        engine._common_build({"tcp://a": "native new", "tcp://b": "native old"})


# ----------------------------------------------------------------------------------------
# Dask: determinism, resume, a real cluster that loses a worker


def test_the_same_rows_on_1_and_2_workers(tmp_path, tiny):
    s = tiny["spec"]
    for n in (1, 2):
        res = engine.run(s, tmp_path / f"w{n}", workers=n, batch_size=2, progress=False,
                         log=lambda m: None)
        assert res.ran == 18 and res.workers == n and res.batches == 9
        assert _strip(store.rows(tmp_path / f"w{n}")) == _strip(tiny["rows"])
    # a rerun runs nothing
    res = engine.run(s, tmp_path / "w2", workers=2, progress=False, log=lambda m: None)
    assert res.skipped == 18 and res.ran == 0


def _parts_rows(d: Path) -> int:
    import pyarrow.parquet as pq

    return sum(pq.read_metadata(f).num_rows for f in (d / "cases").glob("part-*.parquet"))


RESUME = TINY.replace("samples = 3", "samples = 20").replace("duration = 1.0",
                                                             "duration = 2.0")


def _as_in_a_terminal() -> None:
    """The child as a terminal's foreground job: SIGINT at its default (a shell's background
    job inherits it ignored), its own process group (which Ctrl-C signals whole)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    os.setsid()


def test_resume_after_ctrl_c(tmp_path):
    """Ctrl-C (SIGINT to the command's whole process group, LocalCluster workers included)
    stops the command cleanly, keeping the finished batches; the same command runs the rest;
    the result equals an uninterrupted run."""
    spec_file = _write(tmp_path, RESUME)
    out = tmp_path / "out"
    cmd = [*QUADFMU, "campaign", str(spec_file), "--out", str(out), "--workers", "2",
           "--batch-size", "3", "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_as_in_a_terminal)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if out.exists() and any((out / "cases").glob("part-*.parquet")):
            break
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted:" in err and "the same command runs the rest" in err
    assert "Traceback" not in err  # neither the command nor its workers
    first = _parts_rows(out)
    assert 0 < first < 120
    again = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    assert f"{first} already stored" in again.stderr
    assert _parts_rows(out) == 120  # no case twice
    whole = engine.run(spec.loads(RESUME), tmp_path / "whole", workers=0, progress=False,
                       log=lambda m: None)
    assert whole.ran == 120
    assert _strip(store.rows(out)) == _strip(store.rows(tmp_path / "whole"))


def _dask(*args: str, env: Dict[str, str]) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "dask", *args], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


CLUSTER = TINY.replace("samples = 3", "samples = 10").replace("duration = 1.0",
                                                              "duration = 2.0")


def test_warming_the_fmu_runner_readies_the_fmus_of_the_campaign(monkeypatch):
    """A worker's warm-up (the cluster's start) extracts and instantiates the FMUs the
    campaign's cases run (a preset names its FMU), so that the first batch does not: a case
    then makes no instance."""
    monkeypatch.setattr(runners, "_STATE", {})  # a fresh process's runners
    text = TINY.replace('controllers = ["PPASMC", "ASMC", "APID"]', 'controllers = ["soft"]')
    s = spec.loads(text + '\n[presets.soft]\nfmu = "ASMC"\nparameters = { gamma = 1.0 }\n')
    assert [(c.label, c.fmu) for c in s.controllers] == [("soft", "ASMC")]
    runners.warm("fmu", s.controllers)
    pool = runners._STATE["fmu_pool"]
    assert pool.created == 3  # HelixReference, ASMC, QuadrotorPlant
    summary = runners.runner("fmu")({"controller": "ASMC", "duration": 0.01})
    assert summary["outcome"] == "Completed"
    assert pool.created == 3


def test_the_embedded_workers_keep_the_malloc_defaults(monkeypatch):
    """The engine's Dask settings drop the nanny's MALLOC_TRIM_THRESHOLD_=65536 (the fmu
    runner's cases ran ~3 % slower in a process started with it, docs/benchmarks.md): a
    worker of the embedded cluster has the environment of the command that starts it."""
    import dask
    from distributed import Client, LocalCluster

    # not set here (distributed writes it into this process's environment when a nanny of
    # its defaults spawns a worker, so an earlier cluster could leave it behind)
    monkeypatch.delenv("MALLOC_TRIM_THRESHOLD_", raising=False)
    with dask.config.set(engine.QUIET), \
            LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                         dashboard_address=None) as cluster, Client(cluster) as client:
        got = set(client.run(lambda: os.environ.get("MALLOC_TRIM_THRESHOLD_")).values())
    assert got == {None}


def test_a_signal_in_the_dask_phase_is_a_request_to_stop_between_batches():
    """In the Dask phase Ctrl-C (and the command's SIGTERM) sets a flag instead of raising
    KeyboardInterrupt wherever the main thread is: raised inside distributed's sync() it
    races that function's cancel callback, and the client's loop printed a NameError
    traceback (test_resume_after_ctrl_c failed on it in CI). A second signal raises."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        before = signal.getsignal(sig)
        with engine._stop_requests() as stop:
            os.kill(os.getpid(), sig)
            time.sleep(0.01)  # (the handler has run: at the next bytecode of this thread)
            assert stop.requested
            with pytest.raises(KeyboardInterrupt):
                os.kill(os.getpid(), sig)
                time.sleep(0.01)
        assert signal.getsignal(sig) is before


def test_a_stop_request_keeps_the_finished_batches_and_cancels_the_rest(tmp_path):
    """The engine looks at the flag between batches: set after the first stored batch, the
    run ends interrupted, with whole batches stored and the rest not run (10-s cases: the
    40 batches take ~1 s on two workers, far more than the loop's 20-ms look)."""
    s = spec.loads(RESUME.replace("duration = 2.0", "duration = 10.0"))
    parts = []
    real = engine._run_on

    def first_batch_then_stop(client, runner, batches, store_rows, result, stop):
        def store_and_stop(pairs):
            store_rows(pairs)
            parts.append(len(pairs))
            if len(parts) == 1:
                os.kill(os.getpid(), signal.SIGINT)  # what Ctrl-C does
        return real(client, runner, batches, store_and_stop, result, stop)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(engine, "_run_on", first_batch_then_stop)
        res = engine.run(s, tmp_path / "out", workers=2, batch_size=3, progress=False,
                         log=lambda m: None)
    assert res.interrupted
    assert 0 < res.ran < 120 and res.ran == sum(parts) == 3 * len(parts)
    assert _parts_rows(tmp_path / "out") == res.ran


def test_a_real_cluster_that_loses_a_worker_gives_every_case_once(tmp_path):
    """`dask scheduler` and two `dask worker` processes on localhost; the campaign runs on
    them; as soon as the first batch is stored, one worker is killed (SIGKILL, in the middle
    of its batch); Dask runs that batch again on the other; every case is stored exactly
    once, equal to the single-process run."""
    sched_file = tmp_path / "scheduler.json"
    env = dict(os.environ)
    procs: List[subprocess.Popen] = []
    try:
        procs.append(_dask("scheduler", "--host", "127.0.0.1", "--port", "0",
                           "--no-dashboard", "--scheduler-file", str(sched_file), env=env))
        deadline = time.time() + 60
        while not sched_file.exists() and time.time() < deadline:
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        worker = ["worker", "--scheduler-file", str(sched_file), "--nworkers", "1",
                  "--nthreads", "1", "--no-nanny", "--no-dashboard", "--host", "127.0.0.1"]
        doomed = _dask(*worker, env=env)
        procs += [doomed, _dask(*worker, env=env)]
        from dask.distributed import Client

        with Client(address, timeout="60s") as client:  # both workers are there
            client.wait_for_workers(2, timeout=120)
        spec_file = _write(tmp_path, CLUSTER)
        out = tmp_path / "cluster"
        run = subprocess.Popen([*QUADFMU, "campaign", str(spec_file), "--out", str(out),
                                "--scheduler", address, "--batch-size", "2",
                                "--no-progress"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 120
        while time.time() < deadline and run.poll() is None:
            if out.exists() and any((out / "cases").glob("part-*.parquet")):
                break
            time.sleep(0.005)
        stored_at_kill = _parts_rows(out)
        doomed.kill()  # SIGKILL: the worker is gone, with the batch it was running
        _, err = run.communicate(timeout=300)
        assert run.returncode == 0, err
        assert doomed.wait(timeout=30) == -signal.SIGKILL
        assert 0 < stored_at_kill < 60  # it died mid-run
        assert _parts_rows(out) == 60  # every case once, none twice
        rows = store.rows(out)
        assert len({r["case_id"] for r in rows}) == 60
        assert all(r["outcome"] != "error" for r in rows)
        single = engine.run(spec.loads(CLUSTER), tmp_path / "single", workers=0,
                            progress=False, log=lambda m: None)
        assert single.ran == 60
        assert _strip(rows) == _strip(store.rows(tmp_path / "single"))
    finally:
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_a_case_that_kills_its_workers_is_stored_as_an_error_and_the_rest_run(
        tmp_path, tiny, monkeypatch):
    """A case that crashes every worker that starts it (SIGKILL): the LocalCluster's nannies
    restart the workers, Dask gives up on its batch (KilledWorker), the engine runs that
    batch's cases one by one; the culprit is stored with outcome error, every other case
    with its result, each once."""
    import dask

    poison = tiny["rows"][7]["case_id"]
    monkeypatch.setenv(runners.KILL_CASE, poison)
    with dask.config.set({"distributed.scheduler.allowed-failures": 1}):
        res = engine.run(tiny["spec"], tmp_path / "p", workers=2, batch_size=4,
                         progress=False, log=lambda m: None)
    assert res.resplit >= 1 and res.ran == 18  # (Dask may blame an innocent batch too)
    rows = store.rows(tmp_path / "p")
    assert _parts_rows(tmp_path / "p") == 18
    bad = [r for r in rows if r["outcome"] == "error"]
    assert [r["case_id"] for r in bad] == [poison]
    assert "killed its workers" in bad[0]["error"]
    want = {r["case_id"]: r for r in _strip(tiny["rows"])}
    assert all(r == want[r["case_id"]] for r in _strip(rows) if r["case_id"] != poison)


# ----------------------------------------------------------------------------------------
# Report, replay, rule N


def test_wilson_interval():
    lo, hi = report.wilson(8, 10)
    assert abs(lo - 0.4902) < 1e-4 and abs(hi - 0.9433) < 1e-4
    assert report.wilson(0, 0) == (0.0, 1.0)
    lo, hi = report.wilson(20, 20)
    assert hi == 1.0 and abs(lo - 0.8389) < 1e-4
    for n in range(1, 400):  # the interval always holds the proportion
        for k in (0, n // 3, n):
            lo, hi = report.wilson(k, n)
            assert 0.0 <= lo <= k / n <= hi <= 1.0


def test_the_report_and_a_replay(tmp_path, tiny):
    md = report.write(tiny["dir"], tmp_path / "r.md", heatmaps=[("mass", "U1_max")])
    text = md.read_text()
    for part in ("## Success rate", "Wilson 95 %", "## Tracking, in control",
                 "## Where control is lost", "## Worst cases",
                 "quadfmu campaign replay"):
        assert part in text, part
    for png in ("success", "distributions", "dimensions", "heatmap-mass-U1_max"):
        assert (tmp_path / "r" / f"{png}.png").stat().st_size > 1000
    case = tiny["rows"][5]["case_id"]
    proc = subprocess.run([*QUADFMU, "campaign", "replay", str(tiny["dir"]), case],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "equal to the stored row" in proc.stderr and "RMSE" in proc.stdout


def _point(c: str, j: float, iae: float, tilt: float, **kw: Any) -> tuning.Point:
    row = {"rmse_xyz": j, "iae_xyz": iae, "max_tilt": tilt, "in_control": True,
           "outcome": "in_control", "convergence_position": kw.get("conv", 1.0),
           **{f"time_saturated_{ch}": kw.get("sat", 0.0) for ch in runners.CHANNELS}}
    p = tuning.Point(c, {"g": j})
    for s in tuning.A4_STEPS:
        p.runs[s] = dict(row, max_tilt=tilt * (kw.get("tilt2", 1.0) if s == 2e-3 else 1.0))
    return p


def test_rule_n_choice_front_and_admissibility():
    a = _point("X", 0.100, 0.30, 0.50)
    b = _point("X", 0.1004, 0.25, 0.40)  # within 0.5 % of J, lower IAE: wins the tie
    c = _point("X", 0.090, 0.20, 0.60)   # better J, but tilt above 0.524
    d = _point("X", 0.080, 0.20, 0.30, sat=0.01)  # saturates: not admissible (A2)
    e = _point("X", 0.095, 0.20, 0.50, tilt2=1.1)  # tilt 0.55 at 2 ms: fails A4
    pts = [a, b, c, d, e]
    adm = [p for p in pts if p.admissible(0.524)]
    assert adm == [a, b]
    assert tuning.choose(adm) is b
    assert tuning.choose([p for p in pts if p.admissible(0.785)]) is c
    assert d.failed() == "A2" and e.failed() == "A4 (2 ms A3)" and c.failed() == "A3"
    assert a.failed() == ""
    front = tuning.pareto([p for p in pts if p.front_ok()])
    assert front == [b, e, c]  # by tilt, each better in J than the last
