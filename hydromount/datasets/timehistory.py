"""The ``timehistory`` format: measured or predicted signals at one sinusoidal test.

One reader for both sides, so that a prediction and a measurement are read the same way.
Columns: ``t [s]``, ``x [..]``, ``F_T [N]`` (required), ``p1 [..]`` (absolute), ``q_i1``,
``q_i2``, and from the simulator also ``V1``, ``V2``, ``p2``.  Metadata: ``frequency``,
``amplitude`` (required), ``preload``, ``channel``, ``source`` (``measured`` | ``predicted``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError, LeftOutRow
from .atomic import atomic_write
from .table import read_table
from .text import metadata_value
from .units import to_si

__all__ = ["TimeHistory", "read_timehistory", "signal_columns", "write_timehistory"]

#: The base model's optional signals: name -> (quantity for unit conversion, unit written).
_BASE_SIGNALS = {
    "p1": ("pressure", "kPa"),
    "p2": ("pressure", "kPa"),
    "q_i1": ("flow", "lpm"),
    "q_i2": ("flow", "lpm"),
    "V1": ("volume", "cc"),
    "V2": ("volume", "cc"),
}


def signal_columns() -> dict[str, tuple[str, str]]:
    """Every optional signal: name -> (quantity for unit conversion, unit written).

    The base model's, then each component's declared cycle outputs in the components' order
    (the decoupler's ``x_d``, the gas model's ``gas``: docs/formats.md, "timehistory").
    """
    from ..components import components

    out = dict(_BASE_SIGNALS)
    for comp in components():
        for o in comp.outputs:
            if o.kind == "cycle":
                out[o.name] = (o.quantity, o.unit)
    return out


@dataclass
class TimeHistory:
    """Signals of one sinusoidal test, in SI.

    Attributes
    ----------
    t : numpy.ndarray
        Time [s].
    x : numpy.ndarray
        Displacement, positive upward [m].
    F_T : numpy.ndarray
        Transmitted force (Eq. 14) [N].
    signals : dict of str to numpy.ndarray
        Optional signals in SI: ``p1``, ``p2`` absolute [Pa]; ``q_i1``, ``q_i2`` [m^3/s];
        ``V1``, ``V2`` [m^3].
    frequency_hz : float
        Test frequency from the metadata [Hz].
    amplitude_m : float
        Displacement amplitude X from the metadata (peak) [m].
    preload_n : float or None
        Static load F̄ [N].
    channel, source : str or None
        Channel code and ``measured`` | ``predicted``.
    metadata : dict of str to str
        Every other metadata line, as text.
    path : str or None
        The file it was read from.
    rows_left_out : list of LeftOutRow
        Rows the reader left out, with their reasons.
    """

    t: np.ndarray
    x: np.ndarray
    F_T: np.ndarray
    frequency_hz: float
    amplitude_m: float
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    preload_n: float | None = None
    channel: str | None = None
    source: str | None = None
    metadata: dict[str, str] = field(default_factory=dict)
    path: str | None = None
    rows_left_out: list[LeftOutRow] = field(default_factory=list)

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(
            self,
            path=self.path,
            samples=len(self.t),
            frequency_Hz=self.frequency_hz,
            amplitude_mm=self.amplitude_m * 1e3,
            signals=sorted(self.signals),
        )

    def to_pandas(self):
        """The signals as the ``timehistory`` CSV has them: ``t [s]``, ``x [mm]``, ``F_T [N]``,
        ``p1 [kPa]`` (absolute), ``q_i1 [lpm]``, ..."""
        from .._frames import frame

        cols = {"t [s]": self.t, "x [mm]": self.x * 1e3, "F_T [N]": self.F_T}
        for name, (quantity, unit) in signal_columns().items():
            if name in self.signals:
                cols[f"{name} [{unit}]"] = self.signals[name] / to_si(1.0, unit, quantity)
        return frame(cols)

    @property
    def p1(self) -> np.ndarray | None:
        """Upper-chamber pressure, absolute [Pa], or None."""
        return self.signals.get("p1")


def read_timehistory(path: str | Path) -> TimeHistory:
    """Read a ``timehistory`` CSV (any pint unit in the headers) into SI.

    A row with an empty or non-numeric cell in any of its columns is left out and reported in
    ``rows_left_out``; a missing column or metadata line, or a unit of the wrong dimension, is an
    :class:`~hydromount.errors.InputError` naming the file and the column.
    """
    table = read_table(path, "timehistory")
    required = {
        "t": (table.require("t"), "time"),
        "x": (table.require("x"), "length"),
        "F_T": (table.require("F_T"), "force"),
    }
    signals = signal_columns()
    for name, (quantity, _unit) in signals.items():
        col = table.find(name)
        if col is not None:
            required[name] = (col, quantity)
    values, lines, left = table.numeric(required)
    if len(values["t"]) < 2:
        raise InputError(
            f"fewer than two usable rows ({len(left)} left out"
            + (f"; first: line {left[0].row}: {left[0].reason}" if left else "")
            + ")",
            file=table.path,
        )
    t = values["t"]
    order = slice(None) if np.all(t[1:] > t[:-1]) else np.argsort(t, kind="stable")
    same = np.flatnonzero(np.diff(t[order]) <= 0)
    if same.size:  # a repeated time: two readings of one instant (which is meant?)
        i = int(same[0])
        a, b = sorted(int(v) for v in lines[order][i : i + 2])
        raise InputError(
            f"lines {a} and {b} hold the same time t = {t[order][i]:.10g} s "
            f"({same.size} repeated time{'s' if same.size > 1 else ''}): times must be distinct",
            file=table.path,
            row=b,
            column=required["t"][0].text,
        )
    frequency = table.meta_quantity("frequency", "frequency", required=True, default_unit="Hz")
    amplitude = table.meta_quantity("amplitude", "length", required=True, default_unit="mm")
    if not frequency > 0:
        raise table.error(
            "metadata 'frequency' must be positive", row=table.metadata_lines["frequency"]
        )
    if not amplitude > 0:
        raise table.error(
            "metadata 'amplitude' must be positive", row=table.metadata_lines["amplitude"]
        )
    preload = table.meta_quantity("preload", "force")
    source = table.meta_choice("source", ("measured", "predicted"), required=False)
    known = {"frequency", "amplitude", "preload", "channel", "source"}
    return TimeHistory(
        t=values["t"][order],
        x=values["x"][order],
        F_T=values["F_T"][order],
        signals={k: values[k][order] for k in signals if k in values},
        frequency_hz=float(frequency),
        amplitude_m=float(amplitude),
        preload_n=preload,
        channel=table.meta("channel"),
        source=source,
        metadata={k: v for k, v in table.metadata.items() if k not in known},
        path=table.path,
        rows_left_out=left,
    )


def write_timehistory(
    path: str | Path, history: TimeHistory, extra_metadata: Mapping[str, str] | None = None
) -> Path:
    """Write a :class:`TimeHistory` as a ``timehistory`` CSV.

    Units written: ``t [s]``, ``x [mm]``, ``F_T [N]``, pressures ``[kPa]`` (absolute), flows
    ``[lpm]``, volumes ``[cc]``; 10 significant digits.
    """
    p = Path(path)
    meta = {
        "frequency": f"{history.frequency_hz:.10g} Hz",
        "amplitude": f"{history.amplitude_m * 1e3:.10g} mm",
    }
    if history.preload_n is not None:
        meta["preload"] = f"{history.preload_n:.10g} N"
    if history.channel is not None:
        meta["channel"] = history.channel
    if history.source is not None:
        meta["source"] = history.source
    meta.update(history.metadata)
    meta.update(extra_metadata or {})
    cols = [
        ("t", "s", "time", history.t),
        ("x", "mm", "length", history.x),
        ("F_T", "N", "force", history.F_T),
    ]
    for name, (quantity, unit) in signal_columns().items():
        if name in history.signals:
            cols.append((name, unit, quantity, history.signals[name]))
    data = np.column_stack([np.asarray(v, dtype=float) / to_si(1.0, u, q) for _n, u, q, v in cols])
    with atomic_write(p) as fh:
        fh.write("# hydromount: timehistory\n")
        for k, v in meta.items():  # one line each, whatever a name holds (datasets.text)
            fh.write(f"# {metadata_value(k)}: {metadata_value(v)}\n")
        fh.write(",".join(f"{n} [{u}]" for n, u, _q, _v in cols) + "\n")
        np.savetxt(fh, data, delimiter=",", fmt="%.10g")
    return p
