"""Independent numpy references of laws the package writes once, as kernel functions
(hydromount/components/): the tests compare the package against these.

Written from the paper and docs/simulate.md, not from the package's code.
"""

from __future__ import annotations

import numpy as np


def track_drop(q_m3_s, a: float, k: float, n: float = 2.0) -> np.ndarray:
    """Δp = a q + k sign(q)|q|^n of one track path [Pa] (Eqs. 19–20, Table 1 for a = 0, n = 2)."""
    q = np.asarray(q_m3_s, dtype=float)
    return a * q + k * np.sign(q) * np.abs(q) ** n


def track_drop_slope(q_m3_s, a: float, k: float, n: float = 2.0) -> np.ndarray:
    """dΔp/dq of :func:`track_drop` [Pa s/m^3]."""
    q = np.asarray(q_m3_s, dtype=float)
    return a + k * n * np.abs(q) ** (n - 1.0)
