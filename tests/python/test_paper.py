"""The paper's scenarios through the packaged FMUs (dist/*.fmu) with fmpy: Tables 1-2 band,
PPASMC's envelope, no NaN, the printed-limits outcome, metrics.json, the figures and
docs/fmus.md. One report run (6 runs of 20 s, ~6 s) is shared by every test."""
import copy
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))

from quadfmu import PAPER_TABLES, figures, fmudocs, report  # noqa: E402

pytestmark = pytest.mark.skipif(not (ROOT / "dist" / "PPASMC.fmu").exists(),
                                reason="no dist/*.fmu: run `make fmus` first")
AXES6 = ("x", "y", "z", "phi", "theta", "psi")


@pytest.fixture(scope="session")
def paper_run():
    return report.run_all(log=lambda _msg: None)


@pytest.fixture(scope="session")
def outputs(paper_run, tmp_path_factory):
    out = tmp_path_factory.mktemp("paper_out")
    return out, report.write_outputs(paper_run, out)


def test_ppasmc_xyz_within_35_percent_of_tables_1_2(paper_run):
    table = paper_run.summaries["comparison"]["PPASMC"]["table"]
    paper = PAPER_TABLES["PPASMC"]
    for key in ("rmse", "iae"):
        for i, axis in enumerate("xyz"):
            ratio = table[key][i] / paper[key][i]
            assert 0.65 <= ratio <= 1.35, f"{key} {axis}: {table[key][i]:.4f} vs {paper[key][i]}"


def test_ppasmc_errors_stay_inside_the_envelope(paper_run):
    res = paper_run.results["comparison"]["PPASMC"]
    for a in AXES6:
        e, lo, hi = (res.outputs[f"{p}_{a}"] for p in ("e", "lower", "upper"))
        assert np.all(lo < e) and np.all(e < hi), a
    assert not np.any(res.outputs["envelope_violation"])


def test_no_nan_anywhere(paper_run):
    for scn, per in paper_run.results.items():
        for c, res in per.items():
            assert res.stopped is None, (scn, c, res.stopped)
            assert np.all(np.isfinite(res.states)) and np.all(np.isfinite(res.reference))
            for name, v in {**res.outputs, **res.plant_outputs}.items():
                assert np.all(np.isfinite(v)), (scn, c, name)
            assert not paper_run.summaries[scn][c]["non_finite"]


def test_printed_limits_outcome(paper_run):
    res = paper_run.results["printed_limits"]
    s = paper_run.summaries["printed_limits"]
    pp = res["PPASMC"]
    tilt = np.maximum(np.abs(pp.state("phi")), np.abs(pp.state("theta")))
    assert np.any(tilt > math.pi / 2)
    assert 1.5 <= s["PPASMC"]["loss_of_control_at"] <= 2.5
    for c in ("ASMC", "APID"):
        assert s[c]["loss_of_control_at"] is None, c
        assert s[c]["max_tilt"] < math.pi / 2
        assert np.max(np.abs(res[c].state("z") - res[c].ref("z_d"))) > 10.0, c


def test_convergence_time_is_the_last_exit_from_the_band():
    t = np.arange(5.0)
    assert report.convergence_time(t, np.array([1, 0, 1, 0, 0.0]), 0.5) == 3.0
    assert report.convergence_time(t, np.zeros(5), 0.5) == 0.0
    assert report.convergence_time(t, np.array([0, 0, 0, 0, 1.0]), 0.5) is None


def test_metrics_json_has_the_native_format(outputs, paper_run):
    out, files = outputs
    doc = json.loads((out / "metrics.json").read_text())
    assert set(doc) >= {"metrics_window_s", "run_length_s", "scenarios", "duration_fit", "paper"}
    keys = {"table", "convergence_position", "convergence_attitude", "band_position",
            "band_attitude", "time_saturated", "max_abs_error", "time_envelope_violated",
            "max_abs_xi", "max_tilt", "loss_of_control_at", "non_finite", "duration",
            "thrust_limits", "outcome"}
    for scn in ("comparison", "printed_limits"):
        for c in ("PPASMC", "ASMC", "APID"):
            s = doc["scenarios"][scn][c]
            assert set(s) == keys
            assert set(s["table"]) == {"rmse", "iae", "rmse_avg", "iae_avg"}
            assert s["duration"] == pytest.approx(20.0)
    assert doc["scenarios"]["printed_limits"]["PPASMC"]["thrust_limits"] == [-20.0, 20.0]
    # the file holds the run's numbers, not constants
    assert doc["scenarios"]["comparison"]["PPASMC"]["table"]["rmse"][0] == \
        paper_run.results["comparison"]["PPASMC"].metrics().rmse[0]


def test_native_comparison_detects_differences(paper_run):
    doc = paper_run.document()
    assert report.native_agreement(doc, doc)[("comparison", "PPASMC")].largest == 0.0
    other = copy.deepcopy(doc)
    other["scenarios"]["comparison"]["ASMC"]["table"]["rmse"][1] += 1e-6
    _, ok = report.format_native_agreement(doc, other)
    assert not ok


def test_every_summary_number_agrees_with_the_native_run(paper_run, native_document):
    """Both scenarios, every controller, every number of the summary (1e-9)."""
    native = {k: v for k, v in native_document.items() if k != "dir"}
    text, ok = report.format_native_agreement(paper_run.document(), native)
    assert ok, text


FIGS = ("fig1", "fig2", "fig3", "fig3_printed", "fig4", "fig5")


def test_figures_exist(outputs):
    _, files = outputs
    for f in FIGS:
        assert files[f].exists() and files[f].stat().st_size > 10_000, f
        assert files[f].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _perturbed(res, scale=1.3):
    """A copy of a result with every recorded array changed."""
    r = copy.deepcopy(res)
    r.states = r.states * scale
    r.reference = r.reference * scale
    r.outputs = {k: v * scale + 0.01 for k, v in r.outputs.items()}
    r.plant_outputs = {k: v * scale + 0.01 for k, v in r.plant_outputs.items()}
    return r


def test_figures_are_drawn_from_the_run_data(paper_run, tmp_path):
    comp, printed = paper_run.results["comparison"], paper_run.results["printed_limits"]
    limits = report.default_limits()
    a = figures.all_figures(comp, printed, tmp_path / "a", limits, limits)
    b = figures.all_figures(comp, printed, tmp_path / "b", limits, limits)
    pert = {k: _perturbed(v) for k, v in comp.items()}
    pprt = {k: _perturbed(v) for k, v in printed.items()}
    c = figures.all_figures(pert, pprt, tmp_path / "c", limits, limits)
    for f in FIGS:
        assert a[f].read_bytes() == b[f].read_bytes(), f"{f} is not deterministic"
        assert a[f].read_bytes() != c[f].read_bytes(), f"{f} ignores the run's data"


def test_docs_fmus_md_is_current():
    doc = ROOT / "docs" / "fmus.md"
    current = doc.read_text()
    assert fmudocs.BEGIN in current, "run `make docs`"
    assert fmudocs.render(ROOT / "modelDescription", current) == current, "run `make docs`"
    for name in ("QuadrotorPlant", "PPASMC", "HelixReference"):
        assert f"### {name}" in current
    assert "`d_hat_x`" in current and "`U1_min`" in current
