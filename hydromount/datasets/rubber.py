"""The ``rubber`` format: a top-element (no fluid) dynamic test.

Columns: ``frequency [Hz]`` and either ``k_r [..]`` and ``b_r [..]`` (stiffness, damping), or
``K [..]`` and ``phi [deg]`` (complex stiffness magnitude and loss angle), from which
k_r = K cos φ and b_r = K sin φ / ω, ω = 2π f (the Voigt model of section 2.2).  Optional
metadata ``piston_area`` (A_p, with a unit), ``temperature``, ``specimen``.

Rows left out, each with its line and reason: an empty or non-numeric cell; a frequency that is
not positive (b_r = K sin φ/ω needs ω > 0; a k_r, b_r table starts at f > 0 as well); a negative
k_r or b_r (the simulator's Voigt element takes k_r ≥ 0, b_r ≥ 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import LeftOutRow
from .table import read_table

__all__ = ["RubberData", "read_rubber"]


@dataclass
class RubberData:
    """A rubber test in SI, rows in file order.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Test frequencies f [Hz].
    stiffness_N_m, damping_N_s_m : numpy.ndarray
        k_r [N/m] and b_r [N s/m] at each frequency.
    lines : numpy.ndarray
        Line numbers of the rows kept.
    form : str
        ``"k_r, b_r"`` or ``"K, phi"``: what the file gave.
    piston_area_m2 : float or None
        A_p from the metadata [m^2].
    rows_left_out : list of LeftOutRow
        Rows left out, with their reasons.
    all_metadata : dict of str to str
        Every metadata line of the file as text, for the fit's provenance.
    metadata : dict of str to str
        Other metadata lines.
    source : str
        The file.
    """

    frequency_hz: np.ndarray
    stiffness_N_m: np.ndarray
    damping_N_s_m: np.ndarray
    lines: np.ndarray
    form: str
    source: str
    piston_area_m2: float | None = None
    rows_left_out: list[LeftOutRow] = field(default_factory=list)
    metadata: dict[str, str] = field(default_factory=dict)
    all_metadata: dict[str, str] = field(default_factory=dict)


def read_rubber(path: str | Path) -> RubberData:
    """Read a ``rubber`` CSV (any pint unit in the headers) into SI.

    Raises
    ------
    InputError
        For a missing, empty or other-kind file, a missing ``frequency`` column, neither
        (``k_r``, ``b_r``) nor (``K``, ``phi``) columns, a unit of the wrong dimension, a bad
        ``piston_area``, or no usable row.
    """
    table = read_table(path, "rubber")
    f_col = table.require("frequency")
    both = [table.find(n) for n in ("k_r", "b_r", "K", "phi")]
    if any(both[:2]) and any(both[2:]):  # two descriptions of one rubber: which is meant?
        raise table.error(
            "has both (k_r, b_r) and (K, phi) columns; give one pair", row=table.header_line
        )
    if table.find("k_r") is not None or table.find("b_r") is not None:
        form = "k_r, b_r"
        required = {
            "f": (f_col, "frequency"),
            "k": (table.require("k_r"), "stiffness"),
            "b": (table.require("b_r"), "damping"),
        }
    elif table.find("K") is not None or table.find("phi") is not None:
        form = "K, phi"
        required = {
            "f": (f_col, "frequency"),
            "K": (table.require("K"), "stiffness"),
            "phi": (table.require("phi"), "angle"),
        }
    else:
        have = ", ".join(f"'{c.text}'" for c in table.columns)
        raise table.error(
            "expected columns 'k_r [..]' and 'b_r [..]', or 'K [..]' and 'phi [deg]' "
            f"(the header, line {table.header_line}, has {have})"
        )
    area = table.meta_quantity("piston_area", "area")
    if area is not None and not area > 0:
        raise table.error(
            "metadata 'piston_area' must be positive", row=table.metadata_lines["piston_area"]
        )
    values, lines, left = table.numeric(required)
    f = values["f"]
    if form == "K, phi":
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # plausibility says
            k = values["K"] * np.cos(values["phi"])
            b = values["K"] * np.sin(values["phi"]) / (2.0 * math.pi * f)
    else:
        k, b = values["k"], values["b"]
    keep = np.ones(len(f), dtype=bool)
    for i, line in enumerate(lines):
        why = None
        if not f[i] > 0:
            why = f"column '{f_col.text}': frequency {f[i]:g} Hz is not positive"
        elif k[i] < 0:
            why = f"k_r = {k[i]:.4g} N/m is negative"
        elif b[i] < 0:
            why = f"b_r = {b[i]:.4g} N s/m is negative"
        if why:
            keep[i] = False
            left.append(LeftOutRow(int(line), why))
    left.sort(key=lambda r: r.row)
    if not keep.any():
        first = f"; first: line {left[0].row}: {left[0].reason}" if left else ""
        raise table.error(f"no usable row ({len(left)} left out{first})")
    return RubberData(
        frequency_hz=f[keep],
        stiffness_N_m=k[keep],
        damping_N_s_m=b[keep],
        lines=lines[keep],
        form=form,
        source=table.path,
        piston_area_m2=area,
        rows_left_out=left,
        metadata={k: v for k, v in table.metadata.items() if k != "piston_area"},
        all_metadata=dict(table.metadata),
    )
