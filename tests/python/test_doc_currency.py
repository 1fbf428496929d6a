"""The generated parts of the docs are current: the shipped campaigns are run afresh here
(into a temporary folder, never into the committed files) and their generated sections
compared with what is committed.

- docs/robustness.md, the report of `make campaign` (campaigns/default.toml, 1,998 cases);
- docs/baselines.md, the section "Rule N applied" of `make tuning` (campaigns/tuning.toml).

The only figure masked is the report's total case wall time, which no run repeats. The PNG
figures are drawn into the temporary folder and not compared (their bytes depend on the
matplotlib build). About a minute on two cores.
"""

from __future__ import annotations

import re
from pathlib import Path

from quadfmu.campaign import engine, report, spec, tuning

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"

REGENERATE = "regenerate it with `{}` and commit it"


def _campaign(name: str, out: Path) -> Path:
    res = engine.run(spec.load(ROOT / "campaigns" / f"{name}.toml"), out, workers=2,
                     progress=False, log=lambda m: None)
    assert res.ran == res.total and res.missing == 0 and not res.interrupted
    return out


def _differences(want: str, got: str) -> str:
    import difflib

    return "\n".join(list(difflib.unified_diff(want.splitlines(), got.splitlines(),
                                               "committed", "fresh", lineterm=""))[:40])


def test_the_robustness_report_is_the_shipped_campaigns(tmp_path):
    root = _campaign("default", tmp_path / "default")
    page = tmp_path / "docs" / "robustness.md"
    page.parent.mkdir()
    committed = (DOCS / "robustness.md").read_text()
    page.write_text(committed)
    report.write(root, page)
    # the report names the folder it was made from: make campaign's, out/campaigns/default
    fresh = page.read_text().replace(str(root), "out/campaigns/default")
    wall = re.compile(r"; [0-9]+ s of case wall time in all\)")
    assert len(wall.findall(committed)) == 1, "the report's wall-time line changed"
    want, got = wall.sub("; … s of case wall time in all)", committed), \
        wall.sub("; … s of case wall time in all)", fresh)
    assert got == want, (f"docs/robustness.md is stale: {REGENERATE.format('make campaign')}\n"
                         + _differences(want, got))


def test_rule_n_applied_is_the_shipped_tuning_campaign(tmp_path):
    root = _campaign("tuning", tmp_path / "tuning")
    doc = tmp_path / "docs" / "baselines.md"
    doc.parent.mkdir()
    committed = (DOCS / "baselines.md").read_text()
    doc.write_text(committed)
    tuning.main(root, doc=doc)
    # the section names the command that wrote it, with make tuning's paths
    command = re.compile(r"`quadfmu campaign tuning \S+ --doc \S+`")
    canonical = "`quadfmu campaign tuning out/campaigns/tuning --doc docs/baselines.md`"
    assert canonical in committed
    got = command.sub(canonical, doc.read_text())
    assert got == committed, (f"docs/baselines.md is stale: {REGENERATE.format('make tuning')}\n"
                              + _differences(committed, got))
