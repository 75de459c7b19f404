"""The ``compliance`` format: one chamber's p–V bench test (section 3.1, Fig. 3).

The regulator raises the chamber pressure in steps; the chamber swells and the coloured liquid
in a sight glass drops.  A file holds, per reading, the pressure (``p_gauge [..]`` or
``p_abs [..]``) and the volume (``volume [..]`` directly, or ``level_drop [..]`` with the
metadata ``tube_diameter``: V = π d²/4 · drop), optionally a ``run`` label (loading, unloading,
repeats).  Metadata: ``chamber`` (``upper`` | ``lower``, required), ``tube_diameter``, ``p_atm``
(the lab's barometer, default 101.325 kPa, used with ``p_abs``), ``temperature``, ``specimen``.

Example
-------
::

    # hydromount: compliance
    # chamber: upper
    # tube_diameter: 1.0 cm
    p_gauge [kPa],level_drop [mm],run
    0,0.0,loading
    10,6.5,loading
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError, LeftOutRow
from ..laws import P_ATM_PA
from ..plausibility import RANGES
from .table import read_table

__all__ = ["CHAMBERS", "ComplianceData", "read_compliance"]

#: The two chambers of the mount (#1 under the top element, #2 above the bellow).
CHAMBERS = ("upper", "lower")
_MAX_TUBE_M = 10.0  # a sight glass wider than this is a typo (and 1e308 m would overflow)
_KNOWN_META = ("chamber", "tube_diameter", "p_atm", "temperature", "specimen")


@dataclass
class ComplianceData:
    """One chamber's compliance test as read, in SI.

    Attributes
    ----------
    path : str
        The file.
    chamber : str
        ``upper`` or ``lower``.
    volume_m3 : numpy.ndarray
        Volume increment V of each reading (from the state p = p_atm) [m^3].
    gauge_pa : numpy.ndarray
        p − p_atm of each reading [Pa].
    lines : numpy.ndarray
        1-based line number of each reading in the file.
    run : list of str
        Run label of each reading (``""`` for every reading when the file has no run column).
    rows_left_out : list of LeftOutRow
        Readings left out, with their reasons.
    p_atm_pa : float
        Atmospheric pressure used to make ``p_abs`` gauge [Pa] (the default when not given).
    pressure_column, volume_column : str
        The header cells the values came from (e.g. ``p_abs [psi]``, ``level_drop [mm]``).
    tube_diameter_m : float or None
        Sight-glass diameter d [m].
    temperature_k : float or None
        Test temperature [K].
    specimen : str or None
        Specimen label.
    all_metadata : dict of str to str
        Every metadata line of the file as text, for the fit's provenance.
    metadata : dict of str to str
        Every other metadata line (e.g. ``synthetic``), as text.
    """

    path: str
    chamber: str
    volume_m3: np.ndarray
    gauge_pa: np.ndarray
    lines: np.ndarray
    run: list[str]
    rows_left_out: list[LeftOutRow] = field(default_factory=list)
    p_atm_pa: float = P_ATM_PA
    pressure_column: str = ""
    volume_column: str = ""
    tube_diameter_m: float | None = None
    temperature_k: float | None = None
    specimen: str | None = None
    metadata: dict[str, str] = field(default_factory=dict)
    all_metadata: dict[str, str] = field(default_factory=dict)

    @property
    def has_runs(self) -> bool:
        """True when the file has a ``run`` column."""
        return any(self.run)

    def __len__(self) -> int:
        return len(self.volume_m3)


def _one_of(table, names: tuple[str, str], what: str):
    cols = [table.find(n) for n in names]
    present = [c for c in cols if c is not None]
    if len(present) == 2:
        raise table.error(
            f"both '{present[0].text}' and '{present[1].text}' are given: expected one "
            f"{what} column, '{names[0]} [unit]' or '{names[1]} [unit]'",
            row=table.header_line,
        )
    if not present:
        table.require(*names)  # raises, naming the expected columns and the header
    return present[0]


def read_compliance(path: str | Path) -> ComplianceData:
    """Read a ``compliance`` CSV into SI.

    Parameters
    ----------
    path : str or path-like
        The file.

    Returns
    -------
    ComplianceData

    Raises
    ------
    InputError
        If the file is missing, empty or of another kind; the chamber is missing or unknown; a
        pressure or volume column is missing, doubled or in a unit of the wrong dimension;
        ``level_drop`` is given without ``tube_diameter``; or no reading is usable.  The
        message names the file and the line or column.

    Notes
    -----
    A reading with an empty or non-numeric pressure or volume, or an empty run label, is left
    out and reported in ``rows_left_out`` with its line number and reason.  With ``p_abs`` the
    gauge pressure is p_abs − p_atm (metadata ``p_atm``, default 101.325 kPa); with ``p_gauge``
    the ``p_atm`` line is not used.  With ``level_drop`` the volume is π d²/4 · drop with
    d = ``tube_diameter`` (section 3.1: 1.0 cm for C_1, 3.0 cm for C_2).
    """
    table = read_table(path, "compliance")
    chamber = table.meta_choice("chamber", CHAMBERS, required=True)
    p_col = _one_of(table, ("p_gauge", "p_abs"), "pressure")
    v_col = _one_of(table, ("volume", "level_drop"), "volume")

    tube = table.meta_quantity("tube_diameter", "length", default_unit="mm")
    if tube is not None and not 0 < tube < _MAX_TUBE_M:
        raise table.error(
            f"metadata 'tube_diameter' must be positive and below {_MAX_TUBE_M:g} m (a "
            f"sight glass), got '{table.meta('tube_diameter')}'",
            row=table.metadata_lines["tube_diameter"],
        )
    if v_col.name == "level_drop" and tube is None:
        raise table.error(
            "a level drop needs the sight-glass diameter: add a metadata line "
            "'# tube_diameter: 10 mm' (volume = π d²/4 · level drop)",
            row=table.header_line,
            column=v_col.text,
        )
    p_atm = table.meta_quantity("p_atm", "pressure", default=P_ATM_PA, default_unit="kPa")
    if not p_atm > 0:
        raise table.error(
            f"metadata 'p_atm' must be a positive absolute pressure, got '{table.meta('p_atm')}'",
            row=table.metadata_lines["p_atm"],
        )
    if not RANGES["p_atm"].holds(p_atm * 1e-3):
        r = RANGES["p_atm"]
        hint = " (a barometer in Pa? write '101325 Pa')" if p_atm * 1e-3 > 1e4 else ""
        raise table.error(
            f"metadata 'p_atm' is {p_atm * 1e-3:.6g} kPa, outside the plausible {r.text()} "
            f"({r.why}){hint}",
            row=table.metadata_lines["p_atm"],
        )
    temperature = table.meta_quantity("temperature", "temperature", default_unit="degC")

    v_quantity = "length" if v_col.name == "level_drop" else "volume"
    values, lines, left = table.numeric({"p": (p_col, "pressure"), "v": (v_col, v_quantity)})
    gauge = values["p"] - p_atm if p_col.name == "p_abs" else values["p"]
    volume = values["v"] * (math.pi * tube**2 / 4.0) if v_quantity == "length" else values["v"]

    run_col = table.find("run")
    runs = [""] * len(lines)
    if run_col is not None:
        labels = table.text_cells(run_col)[
            np.searchsorted(table.lines, lines)
        ]  # the kept rows' labels
        keep = labels != ""
        for line in lines[~keep]:
            left.append(LeftOutRow(int(line), f"column '{run_col.text}': empty"))
        gauge, volume, lines = gauge[keep], volume[keep], lines[keep]
        runs = labels[keep].tolist()
        left.sort(key=lambda r: r.row)

    if len(lines) == 0:
        first = f"; first: line {left[0].row}: {left[0].reason}" if left else ""
        raise InputError(
            f"no usable readings: all {len(left)} data rows were left out{first}", file=table.path
        )
    return ComplianceData(
        path=table.path,
        chamber=chamber,
        volume_m3=np.asarray(volume, dtype=float),
        gauge_pa=np.asarray(gauge, dtype=float),
        lines=np.asarray(lines, dtype=int),
        run=runs,
        rows_left_out=left,
        p_atm_pa=float(p_atm),
        pressure_column=p_col.text,
        volume_column=v_col.text,
        tube_diameter_m=tube,
        temperature_k=temperature,
        specimen=table.meta("specimen"),
        metadata={k: v for k, v in table.metadata.items() if k not in _KNOWN_META},
        all_metadata=dict(table.metadata),
    )
