"""DataFrame views and short reprs of the result classes (``to_pandas()``, ``__repr__``).

Columns are named as in hydromount's CSV files, unit in brackets (``x [mm]``, ``K [N/mm]``):
the units a lab reads, not SI.  pandas is imported only when a frame is asked for.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["bracketed", "frame", "short_repr"]

#: Name suffixes of the JSON keys and their units, longest first.
_SUFFIXES = (
    ("_N_s_m", "N s/m"),
    ("_N_mm", "N/mm"),
    ("_N_m", "N/m"),
    ("_percent", "%"),
    ("_kPa", "kPa"),
    ("_deg", "deg"),
    ("_lpm", "lpm"),
    ("_hz", "Hz"),
    ("_Hz", "Hz"),
    ("_mm", "mm"),
    ("_cc", "cc"),
    ("_N", "N"),
    ("_s", "s"),
)


def bracketed(key: str) -> str:
    """A JSON-style key as a CSV-style header: ``amplitude_mm`` → ``amplitude [mm]``.

    >>> bracketed("K_error_percent"), bracketed("frequency_hz"), bracketed("fit")
    ('K_error [%]', 'frequency [Hz]', 'fit')
    """
    for suffix, unit in _SUFFIXES:
        if key.endswith(suffix) and len(key) > len(suffix):
            return f"{key[: -len(suffix)]} [{unit}]"
    return key


def frame(columns: Mapping[str, Any]):
    """A pandas DataFrame from named columns (arrays or lists of one length)."""
    import pandas as pd

    return pd.DataFrame(
        {k: np.asarray(v) if not isinstance(v, list) else v for k, v in columns.items()}
    )


def _short(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (tuple, list)) and all(isinstance(v, float) for v in value):
        return "(" + ", ".join(f"{v:.6g}" for v in value) + ")"
    if isinstance(value, np.ndarray):
        return f"<{value.shape[0] if value.ndim else 1} values>"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def short_repr(obj: Any, **fields: Any) -> str:
    """``Name(key=value, ...)`` with numbers to 6 digits and no array dumps."""
    inner = ", ".join(f"{k}={_short(v)}" for k, v in fields.items())
    return f"{type(obj).__name__}({inner})"
