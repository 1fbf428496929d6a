"""Fixtures shared by the Python tests."""
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def native_document(tmp_path_factory):
    """metrics.json of the native run, `cargo run --release --bin paper -- <tmpdir>` (run once
    per test session), with the folder of its CSV files under "dir"."""
    out = tmp_path_factory.mktemp("native")
    subprocess.run(
        ["cargo", "run", "--release", "--quiet", "--bin", "paper", "--", str(out)],
        cwd=ROOT, check=True, stdout=subprocess.DEVNULL, env=os.environ.copy(),
    )
    doc = json.loads((out / "metrics.json").read_text())
    doc["dir"] = out
    return doc
