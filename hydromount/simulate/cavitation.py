"""The cavitation check: where the predicted p1 falls to the fluid's vapour pressure.

The paper's model (Eq. 26b) lets p1 fall far below the vapour pressure of the fluid (85 Pa
absolute at the worst point of a 1–500 Hz × 0.01–4 mm map for code N), where the real fluid
cavitates and releases gas (section 5.4).  ``simulate``, ``sweep`` and the report flag every
such point; the gas model (``[upper_chamber.gas]``, :mod:`hydromount.laws_gas`) keeps p1 at or
above its vapour pressure and is flagged where it reaches that floor (a vapour cavity forms).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import laws
from ..laws_gas import VAPOUR_PRESSURE_40C_PA
from ..params import MountParams

__all__ = ["cavitates", "cavitation_message", "vapour_pressure"]

#: p1 within this fraction above p_v counts as at the floor (the gas model's p1 = p_v) [-].
_AT_FLOOR = 1e-9


def vapour_pressure(params: MountParams | None = None, override_pa: float | None = None) -> float:
    """The threshold [Pa]: ``override_pa`` if given, else the gas section's p_v, else 7.4 kPa
    (water at 40 °C)."""
    if override_pa is not None:
        return float(override_pa)
    gas = None if params is None else params.upper_chamber.gas
    return VAPOUR_PRESSURE_40C_PA if gas is None else gas.vapour_pressure_pa


def cavitates(p1_min_pa: ArrayLike, vapour_pressure_pa: float) -> NDArray[np.bool_]:
    """True where the cycle's lowest p1 reaches the vapour pressure (p1_min ≤ p_v).

    Examples
    --------
    >>> cavitates([3.03e3, 56.5e3], 7.4e3).tolist()
    [True, False]
    """
    return np.asarray(p1_min_pa, float) <= vapour_pressure_pa * (1.0 + _AT_FLOOR)


def cavitation_message(p1_min_pa: float, vapour_pressure_pa: float) -> str:
    """One line saying that (and how far) p1 falls to or below the vapour pressure."""
    kpa = laws.KPA_PA
    return (
        f"cavitation: p1 falls to {p1_min_pa / kpa:.3g} kPa, at or below the vapour pressure "
        f"{vapour_pressure_pa / kpa:.3g} kPa (absolute); the real fluid cavitates and releases "
        "gas there"
    )
