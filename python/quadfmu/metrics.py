"""The error indices of eqs. (37)-(38), computed exactly as the Rust core does."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence, Tuple

import numpy as np

AXES = ("x", "y", "z", "psi")


@dataclass(frozen=True)
class TableMetrics:
    """RMSE (m, rad) and IAE (m s, rad s) per axis x, y, z, psi, and their averages."""

    rmse: Tuple[float, float, float, float]
    iae: Tuple[float, float, float, float]

    @property
    def rmse_avg(self) -> float:
        return sum(self.rmse) / 4.0

    @property
    def iae_avg(self) -> float:
        return sum(self.iae) / 4.0


def rmse(e: Sequence[float]) -> float:
    """Eq. (37): root mean square of the samples."""
    e = np.asarray(e, dtype=float)
    return math.sqrt(float(np.sum(e * e)) / len(e)) if len(e) else 0.0


def iae(e: Sequence[float], dt: float) -> float:
    """Eq. (38): integral of |e|, as the rectangle sum over samples spaced dt apart."""
    return float(np.sum(np.abs(np.asarray(e, dtype=float)))) * dt


def table_metrics(t: np.ndarray, errors: np.ndarray, dt: float, until: float) -> TableMetrics:
    """Tables 1-2 metrics over the samples with t < until.

    ``errors`` has one column per axis x, y, z, psi.
    """
    keep = t < until - 1e-12
    e = errors[keep]
    return TableMetrics(
        rmse=tuple(rmse(e[:, i]) for i in range(4)),  # type: ignore[arg-type]
        iae=tuple(iae(e[:, i], dt) for i in range(4)),  # type: ignore[arg-type]
    )
