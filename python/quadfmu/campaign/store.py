"""The results of a campaign: a folder holding a Parquet dataset with one row per case.

Layout of a campaign folder::

    DIR/campaign.json     name, number of cases, the campaign key, the build, the columns
    DIR/spec.toml         the spec it was run with
    DIR/cases/part-*.parquet   one file per finished batch (written whole, then renamed)

A row holds every parameter of its case (columns ``plant.m``, ``controller.U1_max``,
``case.step``, ... and the full case as JSON in ``case_json``), the value of every dimension
(``dim.NAME``), where it comes from (controller, fmu, cell, sample, seed), the runner, the
outcome and the metrics (:data:`quadfmu.campaign.runners.METRIC_COLUMNS`) and its wall time.
Rows are keyed by ``case_id``, the SHA-256 of the case's parameter set: a rerun skips the
cases already stored, and a row is written once even if its batch ran twice. The folder
records the build that ran its cases (:func:`quadfmu.campaign.runners.build_id`): a rerun
with another build (a rebuilt library or FMUs, or the other runner) is refused, so that one
folder never mixes rows of two builds.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Sequence, Set, Tuple

import pyarrow as pa
import pyarrow.parquet as pq

from . import runners
from .spec import Case, Spec, canonical

_ARROW = {"float": pa.float64(), "int": pa.int64(), "bool": pa.bool_(), "string": pa.string()}
#: Columns before the parameters: (name, type).
HEAD_COLUMNS = (("case_id", "string"), ("index", "int"), ("campaign", "string"),
                ("controller", "string"), ("fmu", "string"), ("cell", "int"),
                ("sample", "int"), ("seed", "int"), ("runner", "string"))


class StoreError(RuntimeError):
    """A campaign folder that cannot be used for this campaign."""


def campaign_key(cases: Sequence[Case]) -> str:
    """The key of a campaign: the SHA-256 of its case keys, in order."""
    h = hashlib.sha256()
    for c in cases:
        h.update(c.case_id.encode())
    return h.hexdigest()[:16]


def _kind(value: Any) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "int"
    if isinstance(value, float):
        return "float"
    return "string"


def columns_of(spec: Spec, cases: Sequence[Case]) -> List[Tuple[str, str]]:
    """The columns of a campaign's rows: (name, type), in order."""
    dims: Dict[str, str] = {}
    params: Dict[str, str] = {}
    for case in cases:
        for k, v in case.dims.items():
            kind = _kind(v)
            old = dims.get(k)
            dims[k] = "float" if {old, kind} == {"int", "float"} else kind
        for group, key in (("plant", "plant"), ("controller", "controller_parameters"),
                           ("reference", "reference")):
            for k, v in case.spec[key].items():
                params.setdefault(f"{group}.{k}", _kind(v))
        for k in ("duration", "step", "metrics_until", "order", "connectors",
                  "command_delay", "measurement_delay"):
            params.setdefault(f"case.{k}", _kind(case.spec[k]))
    cols = list(HEAD_COLUMNS)
    cols += [(f"dim.{d.name}", dims[d.name]) for d in spec.dimensions if d.name in dims]
    cols += sorted(params.items())
    cols.append(("case_json", "string"))
    cols += list(runners.METRIC_COLUMNS)
    return cols


def schema_of(columns: Sequence[Tuple[str, str]]) -> pa.Schema:
    return pa.schema([(n, _ARROW[k]) for n, k in columns])


def row_of(spec: Spec, case: Case, runner: str, metrics: Mapping[str, Any]) -> Dict[str, Any]:
    """The full row of a finished case."""
    row: Dict[str, Any] = {
        "case_id": case.case_id, "index": case.index, "campaign": spec.name,
        "controller": case.controller, "fmu": case.spec["controller"], "cell": case.cell,
        "sample": case.sample, "seed": spec.seed, "runner": runner}
    for k, v in case.dims.items():
        row[f"dim.{k}"] = v
    for group, key in (("plant", "plant"), ("controller", "controller_parameters"),
                       ("reference", "reference")):
        for k, v in case.spec[key].items():
            row[f"{group}.{k}"] = v
    for k in ("duration", "step", "metrics_until", "order", "connectors", "command_delay",
              "measurement_delay"):
        row[f"case.{k}"] = case.spec[k]
    row["case_json"] = canonical(case.spec)
    row.update(metrics)
    return row


class Store:
    """A campaign folder, opened for one campaign (its cases)."""

    def __init__(self, root: Path, spec: Spec, cases: Sequence[Case]):
        self.root = Path(root)
        self.parts = self.root / "cases"
        self.spec = spec
        self.columns = columns_of(spec, cases)
        self.schema = schema_of(self.columns)
        self.key = campaign_key(cases)
        self.meta_path = meta_path = self.root / "campaign.json"
        self.done: Set[str] = set(done_ids(self.root))
        if meta_path.is_file():
            meta = json.loads(meta_path.read_text())
            if meta.get("key") != self.key:
                raise StoreError(
                    f"{self.root} holds the results of another campaign ({meta.get('name')!r}, "
                    f"{meta.get('cases')} cases, key {meta.get('key')}; this spec gives "
                    f"{len(cases)} cases, key {self.key}): give another output folder, or "
                    "remove that one")
        self.parts.mkdir(parents=True, exist_ok=True)
        if not meta_path.is_file():
            _write_text(meta_path, json.dumps({
                "name": spec.name, "cases": len(cases), "key": self.key, "build": None,
                "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                "columns": [list(c) for c in self.columns]}, indent=1) + "\n")
        if spec.text:
            _write_text(self.root / "spec.toml", spec.text)
        self._seq = 1 + max((int(p.name.split("-")[1]) for p in self._files()), default=0)

    def claim(self, build: str) -> None:
        """Record ``build`` (:func:`quadfmu.campaign.runners.build_id`) as the one that runs
        this folder's cases. Refused if the folder holds rows of another build, or of one it
        did not record: rows of two builds are never mixed."""
        meta = json.loads(self.meta_path.read_text())
        old = meta.get("build")
        if old != build:
            if self.done:
                what = f"another build ({old})" if old else "a build it did not record"
                raise StoreError(
                    f"{self.root} holds {len(self.done)} cases run by {what}; this run: "
                    f"{build}. Rows of two builds would be mixed: give another output folder, "
                    "or remove that one to run every case with this build")
            meta["build"] = build
            _write_text(self.meta_path, json.dumps(meta, indent=1) + "\n")

    def _files(self) -> List[Path]:
        return sorted(self.parts.glob("part-*.parquet"))

    def write(self, rows: Iterable[Mapping[str, Any]]) -> int:
        """Write the rows not stored yet as one part file; the number written."""
        fresh = [r for r in rows if r["case_id"] not in self.done]
        if not fresh:
            return 0
        table = pa.Table.from_pylist(
            [{n: r.get(n) for n in self.schema.names} for r in fresh], schema=self.schema)
        name = f"part-{self._seq:06d}-{fresh[0]['index']:07d}.parquet"
        tmp = self.parts / f".{name}.tmp"
        pq.write_table(table, tmp)
        os.replace(tmp, self.parts / name)
        self._seq += 1
        self.done.update(r["case_id"] for r in fresh)
        return len(fresh)


def _write_text(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _part_files(root: Path) -> List[Path]:
    return sorted((Path(root) / "cases").glob("part-*.parquet"))


def done_ids(root: Path) -> List[str]:
    """The case keys stored in a campaign folder."""
    out: List[str] = []
    for f in _part_files(root):
        out += pq.read_table(f, columns=["case_id"]).column("case_id").to_pylist()
    return out


def read(root: Path) -> pa.Table:
    """Every row of a campaign folder, once per case, in the campaign's order."""
    files = _part_files(root)
    if not files:
        raise StoreError(f"{root} holds no results (no cases/part-*.parquet)")
    tables = [pq.read_table(f) for f in files]
    table = pa.concat_tables(tables, promote_options="default")
    table = table.sort_by([("index", "ascending")])
    ids = table.column("case_id").to_pylist()
    seen: Set[str] = set()
    keep = []
    for i, cid in enumerate(ids):
        if cid not in seen:
            seen.add(cid)
            keep.append(i)
    if len(keep) != len(ids):
        table = table.take(keep)
    return table


def meta(root: Path) -> Dict[str, Any]:
    path = Path(root) / "campaign.json"
    if not path.is_file():
        raise StoreError(f"{root} is not a campaign folder (no campaign.json)")
    doc: Dict[str, Any] = json.loads(path.read_text())
    return doc


def rows(root: Path) -> List[Dict[str, Any]]:
    return read(root).to_pylist()


def find(root: Path, case: str) -> Dict[str, Any]:
    """The row of case ``case`` (its case_id, a unique prefix of it, or its index)."""
    table = read(root)
    ids = table.column("case_id").to_pylist()
    if case.isdigit() and len(case) < 8:
        idx = table.column("index").to_pylist()
        if int(case) in idx:
            return table.slice(idx.index(int(case)), 1).to_pylist()[0]
    hits = [i for i, cid in enumerate(ids) if cid.startswith(case)]
    if len(hits) != 1:
        raise StoreError(f"{'no' if not hits else 'more than one'} case of {root} matches "
                         f"{case!r}")
    return table.slice(hits[0], 1).to_pylist()[0]


__all__ = ["Store", "StoreError", "read", "rows", "find", "meta", "done_ids", "row_of",
           "campaign_key", "columns_of"]
