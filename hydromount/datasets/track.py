"""The ``track`` format: one inertia-track path's steady-flow test (section 3.2, Table 1).

Metadata: ``channel`` (code, e.g. ``N``), ``path`` (``1`` | ``2``), ``length``, ``area`` (with
units), optional ``density`` (default 1059 kg/m³), ``temperature``, ``fluid``, and flowmeter
ranges ``flowmeter.NAME: LOW..HIGH UNIT`` (``# flowmeter.turbine1: 0.19..1.9 lpm``).  Columns:
``q [..]``, ``dp [..]`` and optional ``flowmeter`` (text: the meter that read the row).

Rows the reader leaves out, each reported with its line and reason:

- an empty or non-numeric ``q`` or ``dp`` cell;
- a reading whose |q| is outside the declared range of the meter that read it (with a
  ``flowmeter`` column), or outside every declared range (without one);
- an empty ``flowmeter`` cell when meters are declared.

A row naming a meter that no ``# flowmeter.NAME`` line declares is an error, not a left-out row:
a misspelled meter name would otherwise silently cost every reading of that meter.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import laws
from ..errors import LeftOutRow
from .table import RawTable, read_table
from .units import UnitProblem, to_si

__all__ = ["Flowmeter", "TrackData", "read_track"]

_RANGE = re.compile(r"^\s*([-+0-9.,eE]+?)\s*\.\.\s*([-+0-9.,eE]+)\s*(.+?)\s*$")
_PREFIX = "flowmeter."


@dataclass(frozen=True)
class Flowmeter:
    """A flowmeter's declared operating range, ``low_m3_s`` ≤ |q| ≤ ``high_m3_s`` [m^3/s]."""

    name: str
    low_m3_s: float
    high_m3_s: float
    text: str
    unit: str = "lpm"

    def in_unit(self, q_m3_s: float) -> str:
        """A flow in this meter's own unit: ``0.1514 lpm`` for a meter declared in lpm."""
        return _in_unit(q_m3_s, self.unit)

    def holds(self, q_m3_s: np.ndarray) -> np.ndarray:
        """True where |q| is inside the range (ends included)."""
        a = np.abs(q_m3_s)
        # a reading written at the range's end in another unit may differ in the last digits
        tol = 1e-9 * self.high_m3_s
        return (a >= self.low_m3_s - tol) & (a <= self.high_m3_s + tol)


def _in_unit(q_m3_s: float, unit: str) -> str:
    return f"{q_m3_s / to_si(1.0, unit, 'flow'):.4g} {unit}"


@dataclass
class TrackData:
    """One path's steady-flow readings, in SI.

    Attributes
    ----------
    channel : str
        Channel code (``N``, ``A``).
    path : int
        Flow path, 1 or 2 (Fig. 5).
    length_m, area_m2 : float
        Path length l_i [m] and cross-section A_i [m^2].
    density_kg_m3 : float
        Fluid density ρ [kg/m^3] (default 1059, the paper's glycol).
    q_m3_s, dp_pa : numpy.ndarray
        The readings kept: flow [m^3/s] and pressure drop [Pa].
    lines : numpy.ndarray
        Their line numbers in the file.
    meters : list of str or None
        The meter that read each kept row (None without a ``flowmeter`` column).
    flowmeters : dict of str to Flowmeter
        The declared meters.
    out_of_range_q_m3_s, out_of_range_dp_pa : numpy.ndarray
        Readings left out because outside their meter's range (kept for plots) [m^3/s], [Pa].
    rows_left_out : list of LeftOutRow
        Every row left out, with its reason.
    temperature_K : float or None
        Fluid temperature [K].
    fluid : str or None
        Fluid name.
    all_metadata : dict of str to str
        Every metadata line of the file as text, for the fit's provenance.
    metadata : dict of str to str
        Every other metadata line as text (e.g. ``synthetic``, ``true_law``).
    source : str
        The file.
    """

    channel: str
    path: int
    length_m: float
    area_m2: float
    density_kg_m3: float
    q_m3_s: np.ndarray
    dp_pa: np.ndarray
    lines: np.ndarray
    source: str
    meters: list[str] | None = None
    flowmeters: dict[str, Flowmeter] = field(default_factory=dict)
    out_of_range_q_m3_s: np.ndarray = field(default_factory=lambda: np.empty(0))
    out_of_range_dp_pa: np.ndarray = field(default_factory=lambda: np.empty(0))
    rows_left_out: list[LeftOutRow] = field(default_factory=list)
    temperature_K: float | None = None
    fluid: str | None = None
    metadata: dict[str, str] = field(default_factory=dict)
    all_metadata: dict[str, str] = field(default_factory=dict)

    @property
    def name(self) -> str:
        """The path's name, channel and path number: ``N1``."""
        return f"{self.channel}{self.path}"


def _flowmeters(table: RawTable) -> dict[str, Flowmeter]:
    out = {}
    for key, text in table.metadata.items():
        if not key.startswith(_PREFIX):
            continue
        name = key[len(_PREFIX) :].strip()
        line = table.metadata_lines[key]
        m = _RANGE.match(text)
        if not name or m is None:
            raise table.error(
                f"metadata '{key}' is '{text}': expected '# flowmeter.NAME: LOW..HIGH UNIT' "
                "(e.g. '# flowmeter.turbine1: 0.19..1.9 lpm')",
                row=line,
            )
        try:
            low, high = (float(_figure(m.group(k))) for k in (1, 2))
            low_si, high_si = (float(to_si(v, m.group(3), "flow")) for v in (low, high))
        except ValueError as exc:  # UnitProblem is a ValueError, and so is float('1.2.3')
            why = str(exc) if isinstance(exc, UnitProblem) else f"'{text}' is not LOW..HIGH UNIT"
            raise table.error(f"metadata '{key}': {why}", row=line) from None
        if not 0 <= low_si < high_si:
            raise table.error(f"metadata '{key}': expected 0 ≤ LOW < HIGH, got '{text}'", row=line)
        out[name] = Flowmeter(name, low_si, high_si, text.strip(), m.group(3))
    return out


def _figure(text: str) -> str:
    return text.replace(",", ".") if "." not in text else text  # a decimal comma: '0,05'


def _positive(table: RawTable, key: str, quantity: str, default=None) -> float:
    value = table.meta_quantity(key, quantity, default=default, required=default is None)
    if not value > 0:
        raise table.error(f"metadata '{key}' must be positive", row=table.metadata_lines[key])
    return float(value)


def read_track(path: str | Path) -> TrackData:
    """Read a ``track`` CSV (any pint unit in the headers) into SI.

    Parameters
    ----------
    path : str or path-like
        The file.

    Returns
    -------
    TrackData
        The readings kept and every row left out with its reason.

    Raises
    ------
    InputError
        For a missing file, an empty file, a file of another kind, a missing ``channel``,
        ``path``, ``length`` or ``area`` line, a path other than 1 or 2, a missing ``q`` or
        ``dp`` column, a unit of the wrong dimension, a malformed flowmeter range, a row naming
        an undeclared flowmeter, or no usable row.
    """
    table = read_table(path, "track")
    channel = table.meta("channel", required=True)
    if not channel:
        raise table.error("metadata 'channel' is empty", row=table.metadata_lines["channel"])
    path_no = int(table.meta_choice("path", ("1", "2")))
    length = _positive(table, "length", "length")
    area = _positive(table, "area", "area")
    density = _positive(table, "density", "density", default=laws.GLYCOL_DENSITY_KG_M3)
    temperature = table.meta_quantity("temperature", "temperature", default_unit="degC")
    meters = _flowmeters(table)

    values, lines, left = table.numeric(
        {"q": (table.require("q"), "flow"), "dp": (table.require("dp"), "pressure")}
    )
    q, dp = values["q"], values["dp"]
    meter_col = table.find("flowmeter")
    keep = np.ones(len(q), dtype=bool)
    names: list[str] | None = None
    if meter_col is not None:
        if not meters:
            raise table.error(
                "there is a 'flowmeter' column but no '# flowmeter.NAME: LOW..HIGH UNIT' line "
                "declares a meter's range",
                column=meter_col.text,
            )
        cells = table.text_column(meter_col)
        names = []
        for i, line in enumerate(lines):
            name = cells[int(line)]
            names.append(name)
            if name == "":
                keep[i] = False
                left.append(LeftOutRow(int(line), f"column '{meter_col.text}': empty"))
            elif name not in meters:
                raise table.error(
                    f"flowmeter '{name}' is not declared; declared: {', '.join(meters)} "
                    f"(add '# flowmeter.{name}: LOW..HIGH UNIT')",
                    row=int(line),
                    column=meter_col.text,
                )
            elif not meters[name].holds(q[i : i + 1])[0]:
                keep[i] = False
                left.append(
                    LeftOutRow(
                        int(line),
                        f"q = {meters[name].in_unit(q[i])} is outside flowmeter '{name}' "
                        f"range {meters[name].text}",
                    )
                )
    elif meters:
        q_unit = table.require("q").unit  # the readings' own unit (numeric() required one)
        inside = np.zeros(len(q), dtype=bool)
        for m in meters.values():
            inside |= m.holds(q)
        for i in np.flatnonzero(~inside):
            keep[i] = False
            left.append(
                LeftOutRow(
                    int(lines[i]),
                    f"q = {_in_unit(q[i], q_unit)} is outside every declared flowmeter "
                    "range (" + ", ".join(f"{m.name} {m.text}" for m in meters.values()) + ")",
                )
            )
    blank = np.array([n == "" for n in names], dtype=bool) if names else np.zeros(len(q), bool)
    out_mask = ~keep & ~blank
    left.sort(key=lambda r: r.row)
    if not keep.any():
        first = f"; first: line {left[0].row}: {left[0].reason}" if left else ""
        raise table.error(f"no usable row ({len(left)} left out{first})")
    known = {"channel", "path", "length", "area", "density", "temperature", "fluid"}
    return TrackData(
        channel=channel,
        path=path_no,
        length_m=length,
        area_m2=area,
        density_kg_m3=density,
        q_m3_s=q[keep],
        dp_pa=dp[keep],
        lines=lines[keep],
        source=table.path,
        meters=None if names is None else [n for n, k in zip(names, keep, strict=True) if k],
        flowmeters=meters,
        out_of_range_q_m3_s=q[out_mask],
        out_of_range_dp_pa=dp[out_mask],
        rows_left_out=left,
        temperature_K=temperature,
        fluid=table.meta("fluid"),
        metadata={
            k: v for k, v in table.metadata.items() if k not in known and not k.startswith(_PREFIX)
        },
        all_metadata=dict(table.metadata),
    )
