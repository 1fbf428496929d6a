"""The generated parts of the docs are current: the shipped campaigns are run afresh here
(into a temporary folder, never into the committed files) and their generated sections
compared with what is committed.

- docs/robustness.md, the report of `make campaign` (campaigns/default.toml, 1,998 cases);
- docs/baselines.md, the section "Rule N applied" of `make tuning` (campaigns/tuning.toml).

The campaigns and pages go to a temporary folder laid out as the project is
(`out/campaigns/NAME`, `docs/PAGE.md`), from which the pages name the same paths as the
committed ones. The only figure masked is the report's total case wall time, which no run
repeats. The PNG figures are drawn into the temporary folder and not compared (their bytes
depend on the matplotlib build). About a minute on two cores.
"""

from __future__ import annotations

import difflib
import re
from pathlib import Path

from quadfmu.campaign import engine, report, spec, tuning

ROOT = Path(__file__).resolve().parents[2]

REGENERATE = "regenerate it with `{}` and commit it"


def _campaign(name: str) -> Path:
    out = Path("out") / "campaigns" / name
    res = engine.run(spec.load(ROOT / "campaigns" / f"{name}.toml"), out, workers=2,
                     progress=False, log=lambda m: None)
    assert res.ran == res.total and res.missing == 0 and not res.interrupted
    return out


def _page(name: str) -> tuple:
    """A copy of the committed page, in the temporary docs/; the committed text."""
    committed = (ROOT / "docs" / name).read_text()
    page = Path("docs") / name
    page.parent.mkdir(exist_ok=True)
    page.write_text(committed)
    return page, committed


def _differences(want: str, got: str) -> str:
    return "\n".join(list(difflib.unified_diff(want.splitlines(), got.splitlines(),
                                               "committed", "fresh", lineterm=""))[:40])


def test_the_robustness_report_is_the_shipped_campaigns(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    root = _campaign("default")
    page, committed = _page("robustness.md")
    report.write(root, page)
    wall = re.compile(r"; [0-9]+ s of case wall time in all\)")
    assert len(wall.findall(committed)) == 1, "the report's wall-time line changed"
    masked = "; … s of case wall time in all)"
    want, got = wall.sub(masked, committed), wall.sub(masked, page.read_text())
    assert got == want, (f"docs/robustness.md is stale: {REGENERATE.format('make campaign')}\n"
                         + _differences(want, got))


def test_rule_n_applied_is_the_shipped_tuning_campaign(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    root = _campaign("tuning")
    doc, committed = _page("baselines.md")
    tuning.main(root, doc=doc)
    got = doc.read_text()
    assert got == committed, (f"docs/baselines.md is stale: {REGENERATE.format('make tuning')}\n"
                              + _differences(committed, got))
