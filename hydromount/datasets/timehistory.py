"""The ``timehistory`` format: measured or predicted signals at one sinusoidal test or drive.

One reader for both sides, so that a prediction and a measurement are read the same way.
Columns: ``t [s]``, ``x [..]``, ``F_T [N]`` (required), ``p1 [..]`` (absolute), ``q_i1``,
``q_i2``, and from the simulator also ``V1``, ``V2``, ``p2``.  Metadata: ``excitation``
(``sine``, the default, or ``drive``), ``frequency``, ``amplitude`` (required for a sine),
``preload``, ``channel``, ``source`` (``measured`` | ``predicted``).

A drive record (``# excitation: drive``, any x(t): docs/formats.md, "timehistory") needs only
``t`` and ``x``, sampled uniformly with no row left out; ``F_T`` and the signals where measured.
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

__all__ = [
    "EXCITATIONS",
    "UNIFORM_STEP_RTOL",
    "TimeHistory",
    "read_timehistory",
    "signal_columns",
    "write_timehistory",
]

#: The ``# excitation:`` values: one sine (the default) or any x(t) (a rig drive).
EXCITATIONS = ("sine", "drive")
#: How far a drive's time step may deviate from the record's median step, relative: a step
#: off by more is a gap or uneven sampling.  Beyond this, the 10 significant digits a file
#: is written with round each t by up to 5e-10 |t|, so the check also allows 2e-9 max |t|
#: (a step's two ends and the median's; at t = 100 s and 5 kHz that is 0.1 % of a step,
#: still a thousand times below one dropped sample).
UNIFORM_STEP_RTOL = 1e-6
_WRITTEN_T_RTOL = 2e-9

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
    """Signals of one sinusoidal test or one drive, in SI.

    Attributes
    ----------
    t : numpy.ndarray
        Time [s]; for a drive, uniformly sampled (:attr:`sample_rate_hz`).
    x : numpy.ndarray
        Displacement, positive upward [m]; for a drive, about the static position under the
        preload.
    F_T : numpy.ndarray or None
        Transmitted force (Eq. 14) [N]; None only for a drive that does not have it (a drive
        file to be simulated).
    signals : dict of str to numpy.ndarray
        Optional signals in SI: ``p1``, ``p2`` absolute [Pa]; ``q_i1``, ``q_i2`` [m^3/s];
        ``V1``, ``V2`` [m^3].
    frequency_hz : float or None
        Test frequency from the metadata [Hz]; required for a sine, None for a drive whose
        file has no ``frequency`` line.
    amplitude_m : float or None
        Displacement amplitude X from the metadata (peak) [m]; required for a sine, None for a
        drive whose file has no ``amplitude`` line.
    preload_n : float or None
        Static load F̄ [N].
    channel, source : str or None
        Channel code and ``measured`` | ``predicted``.
    metadata : dict of str to str
        Every other metadata line, as text.
    path : str or None
        The file it was read from.
    rows_left_out : list of LeftOutRow
        Rows the reader left out, with their reasons (never any for a drive: a row left out
        would be a gap in it).
    excitation : str
        ``sine`` (one sinusoidal test, the default) or ``drive`` (any x(t)).
    """

    t: np.ndarray
    x: np.ndarray
    F_T: np.ndarray | None
    frequency_hz: float | None
    amplitude_m: float | None
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    preload_n: float | None = None
    channel: str | None = None
    source: str | None = None
    metadata: dict[str, str] = field(default_factory=dict)
    path: str | None = None
    rows_left_out: list[LeftOutRow] = field(default_factory=list)
    excitation: str = "sine"

    def __post_init__(self) -> None:
        if self.excitation not in EXCITATIONS:
            raise ValueError(
                f"excitation {self.excitation!r}: expected one of {', '.join(EXCITATIONS)}"
            )
        needs = (self.F_T, self.frequency_hz, self.amplitude_m)
        if self.excitation == "sine" and any(v is None for v in needs):
            raise ValueError("a sine record needs F_T, frequency_hz and amplitude_m")

    def __repr__(self) -> str:
        from .._frames import short_repr

        if self.excitation == "drive":
            return short_repr(
                self,
                path=self.path,
                excitation="drive",
                samples=len(self.t),
                sample_rate_Hz=self.sample_rate_hz,
                signals=sorted(self.signals),
            )
        return short_repr(
            self,
            path=self.path,
            samples=len(self.t),
            frequency_Hz=self.frequency_hz,
            amplitude_mm=self.amplitude_m * 1e3,
            signals=sorted(self.signals),
        )

    @property
    def sample_rate_hz(self) -> float:
        """Samples per second, (n - 1) / (t[-1] - t[0]) [Hz] (a drive's t is uniform)."""
        return float((len(self.t) - 1) / (self.t[-1] - self.t[0]))

    def to_pandas(self):
        """The signals as the ``timehistory`` CSV has them: ``t [s]``, ``x [mm]``, ``F_T [N]``,
        ``p1 [kPa]`` (absolute), ``q_i1 [lpm]``, ..."""
        from .._frames import frame

        cols = {"t [s]": self.t, "x [mm]": self.x * 1e3}
        if self.F_T is not None:
            cols["F_T [N]"] = self.F_T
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

    A sine record (no ``excitation`` line, or ``# excitation: sine``): a row with an empty or
    non-numeric cell in any of its columns is left out and reported in ``rows_left_out``; a
    missing column or metadata line, or a unit of the wrong dimension, is an
    :class:`~hydromount.errors.InputError` naming the file and the column.

    A drive record (``# excitation: drive``) needs only ``t`` and ``x``; ``F_T``, ``p1`` and
    the other signals are read where present, ``frequency`` and ``amplitude`` where given.  It
    may not leave out a row (that would be a gap in the drive): a bad cell, a time step that
    is not the record's (:data:`UNIFORM_STEP_RTOL`) or a single sample is an
    :class:`~hydromount.errors.InputError` naming the file, the line and the column.
    """
    table = read_table(path, "timehistory")
    excitation = table.meta_choice("excitation", EXCITATIONS, required=False) or "sine"
    drive = excitation == "drive"
    required = {"t": (table.require("t"), "time"), "x": (table.require("x"), "length")}
    if not drive or table.find("F_T") is not None:
        required["F_T"] = (table.require("F_T"), "force")
    signals = signal_columns()
    for name, (quantity, _unit) in signals.items():
        col = table.find(name)
        if col is not None:
            required[name] = (col, quantity)
    values, lines, left = table.numeric(required)
    if drive and left:
        raise _row_refused(table, required, left)
    if drive and len(values["t"]) < 2:
        raise InputError(
            "a drive record needs at least 2 samples, this one has 1",
            file=table.path,
            row=int(lines[0]),
            column=required["t"][0].text,
        )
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
    if drive:
        _check_uniform(table, t[order], lines[order], required["t"][0].text)
    frequency = table.meta_quantity("frequency", "frequency", required=not drive,
                                    default_unit="Hz")  # fmt: skip
    amplitude = table.meta_quantity("amplitude", "length", required=not drive, default_unit="mm")
    if frequency is not None and not frequency > 0:
        raise table.error(
            "metadata 'frequency' must be positive", row=table.metadata_lines["frequency"]
        )
    if amplitude is not None and not amplitude > 0:
        raise table.error(
            "metadata 'amplitude' must be positive", row=table.metadata_lines["amplitude"]
        )
    preload = table.meta_quantity("preload", "force")
    source = table.meta_choice("source", ("measured", "predicted"), required=False)
    known = {"excitation", "frequency", "amplitude", "preload", "channel", "source"}
    return TimeHistory(
        t=values["t"][order],
        x=values["x"][order],
        F_T=values["F_T"][order] if "F_T" in values else None,
        signals={k: values[k][order] for k in signals if k in values},
        frequency_hz=None if frequency is None else float(frequency),
        amplitude_m=None if amplitude is None else float(amplitude),
        preload_n=preload,
        channel=table.meta("channel"),
        source=source,
        metadata={k: v for k, v in table.metadata.items() if k not in known},
        path=table.path,
        rows_left_out=left,
        excitation=excitation,
    )


def _row_refused(table, required: dict, left: list[LeftOutRow]) -> InputError:
    """A drive's first bad row as an error naming its line and column (a sine would leave the
    row out; a drive cannot, its samples would no longer be uniform)."""
    first = left[0]
    reason, column = first.reason, None
    for col, _q in required.values():
        prefix = f"column '{col.text}': "
        if reason.startswith(prefix):
            reason, column = reason[len(prefix) :], col.text
            break
    more = f" ({len(left)} such rows)" if len(left) > 1 else ""
    return InputError(
        f"{reason}{more}: a drive record cannot leave out a row (it would be a gap in the "
        "drive); give every sample",
        file=table.path,
        row=first.row,
        column=column,
    )


def _check_uniform(table, t: np.ndarray, lines: np.ndarray, column: str) -> None:
    """Refuse a drive whose time steps are not all the median step (:data:`UNIFORM_STEP_RTOL`,
    plus the rounding of t to the 10 significant digits the files are written with)."""
    dt = np.diff(t)
    step = float(np.median(dt))
    tol = UNIFORM_STEP_RTOL * step + _WRITTEN_T_RTOL * float(np.max(np.abs(t)))
    bad = np.flatnonzero(np.abs(dt - step) > tol)
    if bad.size:
        i = int(bad[0])
        kind = "a gap" if dt[i] > step else "a short step"
        raise InputError(
            f"the drive is not uniformly sampled: {kind} of {dt[i]:.10g} s from t = "
            f"{t[i]:.10g} s (line {int(lines[i])}) to this line, where the median step is "
            f"{step:.10g} s ({bad.size} step{'s' if bad.size > 1 else ''} off by more than "
            f"{UNIFORM_STEP_RTOL:g} of a step); resample the drive to a uniform rate",
            file=table.path,
            row=int(lines[i + 1]),
            column=column,
        )


def write_timehistory(
    path: str | Path, history: TimeHistory, extra_metadata: Mapping[str, str] | None = None
) -> Path:
    """Write a :class:`TimeHistory` as a ``timehistory`` CSV.

    Units written: ``t [s]``, ``x [mm]``, ``F_T [N]``, pressures ``[kPa]`` (absolute), flows
    ``[lpm]``, volumes ``[cc]``; 10 significant digits.  A drive gets ``# excitation: drive``
    and no ``frequency``, ``amplitude`` or ``F_T`` where those are None.
    """
    p = Path(path)
    meta = {}
    if history.excitation != "sine":  # a sine file is written as it always was
        meta["excitation"] = history.excitation
    if history.frequency_hz is not None:
        meta["frequency"] = f"{history.frequency_hz:.10g} Hz"
    if history.amplitude_m is not None:
        meta["amplitude"] = f"{history.amplitude_m * 1e3:.10g} mm"
    if history.preload_n is not None:
        meta["preload"] = f"{history.preload_n:.10g} N"
    if history.channel is not None:
        meta["channel"] = history.channel
    if history.source is not None:
        meta["source"] = history.source
    meta.update(history.metadata)
    meta.update(extra_metadata or {})
    cols = [("t", "s", "time", history.t), ("x", "mm", "length", history.x)]
    if history.F_T is not None:
        cols.append(("F_T", "N", "force", history.F_T))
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
