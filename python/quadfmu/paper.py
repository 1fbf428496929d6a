"""Tables 1-2 and the convergence times of the paper (section 4), as data."""

from __future__ import annotations

from typing import Dict, Tuple

#: RMSE and IAE per axis (x, y, z, psi) and their averages, as printed in Tables 1-2.
PAPER_TABLES: Dict[str, Dict[str, Tuple[float, ...]]] = {
    "PPASMC": {"rmse": (0.1507, 0.0957, 0.1284, 0.0729), "rmse_avg": (0.1119,),
               "iae": (0.4772, 0.2874, 0.3977, 0.1707), "iae_avg": (0.3332,)},
    "ASMC": {"rmse": (0.1885, 0.1082, 0.1508, 0.1017), "rmse_avg": (0.1373,),
             "iae": (0.7394, 0.4002, 0.5697, 0.3206), "iae_avg": (0.5075,)},
    "APID": {"rmse": (0.1799, 0.1002, 0.1449, 0.0887), "rmse_avg": (0.1284,),
             "iae": (0.6599, 0.3295, 0.5095, 0.2381), "iae_avg": (0.4343,)},
}

#: Convergence times stated in section 4: (position, attitude), s.
PAPER_CONVERGENCE: Dict[str, Tuple[float, float]] = {
    "PPASMC": (1.5, 1.0),
    "ASMC": (2.5, 3.0),
    "APID": (2.0, 2.5),
}
