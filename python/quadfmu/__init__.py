"""quadfmu's Python side: run the paper's closed loop through the FMUs with fmpy.

The wiring (:mod:`quadfmu.closed_loop`), the error indices of eqs. (37)-(38)
(:mod:`quadfmu.metrics`) and the paper's Tables 1-2 (:mod:`quadfmu.paper`) live here so that
examples and tests share them.
"""

from .closed_loop import ClosedLoopResult, run_closed_loop
from .metrics import TableMetrics, table_metrics
from .paper import PAPER_TABLES, PAPER_CONVERGENCE

__all__ = [
    "ClosedLoopResult",
    "run_closed_loop",
    "TableMetrics",
    "table_metrics",
    "PAPER_TABLES",
    "PAPER_CONVERGENCE",
]
