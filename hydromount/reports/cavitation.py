"""The report's cavitation flag: a case whose prediction takes p1 to the vapour pressure."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..simulate.cavitation import cavitates, cavitation_message, vapour_pressure

__all__ = ["cavitation_warnings"]


def cavitation_warnings(result: Any, params: Any) -> list[str]:
    """Warnings for a compared case (time history, drive or spectra) whose predicted p1 reaches the
    vapour pressure (the set's ``upper_chamber.gas.vapour_pressure_kPa``, else 7.4 kPa)."""
    p_v = vapour_pressure(params)
    if hasattr(result, "p1_min_predicted_pa"):  # a drive record's scores
        p1_min = result.p1_min_predicted_pa
        hit = p1_min is not None and cavitates(p1_min, p_v)
        return ["predicted " + cavitation_message(p1_min, p_v)] if hit else []
    predicted = result.predicted
    p1_min = getattr(predicted, "p1_min_pa", None)  # a time history's analysis
    if p1_min is not None:
        return ["predicted " + cavitation_message(p1_min, p_v)] if cavitates(p1_min, p_v) else []
    values = getattr(predicted, "values", {})  # a spectrum: one flag per point
    if "p1_min" not in values:
        return []
    flags = cavitates(values["p1_min"], p_v)
    if not flags.any():
        return []
    low = float(np.min(values["p1_min"]))
    return [
        f"predicted cavitation at {int(flags.sum())} of {flags.size} points: p1 falls to "
        f"{low / 1e3:.3g} kPa, at or below the vapour pressure {p_v / 1e3:.3g} kPa"
    ]
