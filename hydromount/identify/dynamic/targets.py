"""The measured records of a dynamic fit, each analysed once, before the optimizer runs.

A sine ``timehistory`` is reduced by the comparator (:func:`hydromount.compare.analyse_record`:
sine fit of x, settled whole cycles, mean of F_T removed); a drive record (``# excitation:
drive``) is kept as read, its samples after the skip scored (:class:`DriveTarget`); a ``sweep``
is kept as read, its points grouped by amplitude.  The optimizer then only simulates.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...compare import RecordAnalysis, analyse_record
from ...compare.drive import SKIP_S
from ...compare.spectra import AMPLITUDE_RTOL
from ...datasets.provenance import sha256
from ...datasets.sweepfile import SweepData, read_sweep
from ...datasets.table import read_kind
from ...datasets.timehistory import TimeHistory, read_timehistory
from ...errors import InputError

__all__ = ["DriveTarget", "HistoryTarget", "SpectrumTarget", "load_targets"]


@dataclass
class HistoryTarget:
    """A measured time history, reduced to its settled cycles (see :mod:`hydromount.compare`)."""

    analysis: RecordAnalysis
    label: str
    file: str | None = None
    sha256: str | None = None

    @property
    def frequency_hz(self) -> float:
        """Fitted frequency of x [Hz] (the comparator simulates at it)."""
        return self.analysis.sine.frequency_hz

    @property
    def amplitude_m(self) -> float:
        """Fitted amplitude X of x [m]."""
        return self.analysis.sine.amplitude_m

    @property
    def has_p1(self) -> bool:
        return self.analysis.p1 is not None

    def measured(self, signal: str) -> np.ndarray:
        """The residual's measured side: ``F_T`` (mean removed) [N] or ``p1`` [Pa]."""
        return self.analysis.F_T if signal == "F_T" else self.analysis.p1


@dataclass
class DriveTarget:
    """A measured drive record x(t), F_T(t) (and p1): scored after its first ``skip_s``
    seconds (the prediction starts from the static state), F_T without its mean as for a
    sine record (:func:`hydromount.compare.drive_scores`)."""

    record: TimeHistory
    label: str
    file: str | None = None
    sha256: str | None = None
    skip_s: float = SKIP_S

    @property
    def keep(self) -> np.ndarray:
        """The samples scored: from ``skip_s`` after the first on."""
        t = self.record.t
        return t >= t[0] + self.skip_s - 1e-9 * abs(t[-1] - t[0])

    @property
    def has_p1(self) -> bool:
        return self.record.p1 is not None

    def measured(self, signal: str) -> np.ndarray:
        """The residual's measured side after the skip: ``F_T`` (mean removed) [N] or ``p1``
        [Pa]."""
        if signal == "F_T":
            F = self.record.F_T[self.keep]
            return F - F.mean()
        return self.record.p1[self.keep]


@dataclass
class SpectrumTarget:
    """A measured K, φ_K spectrum; ``groups`` lists (amplitude [m], frequencies [Hz])."""

    data: SweepData
    label: str
    file: str | None = None
    sha256: str | None = None
    groups: list[tuple[float, np.ndarray]] = field(default_factory=list)


def _groups(data: SweepData) -> list[tuple[float, np.ndarray]]:
    amps = np.asarray(data.values["amplitude"], float)
    freqs = np.asarray(data.values["frequency"], float)
    out: list[tuple[float, np.ndarray]] = []
    left = np.ones(len(amps), bool)
    while left.any():
        a = float(amps[left][0])
        same = left & (np.abs(amps - a) <= AMPLITUDE_RTOL * abs(a))
        out.append((a, np.unique(freqs[same])))
        left &= ~same
    return out


def _spectrum(data: SweepData, label: str, file: str | None) -> SpectrumTarget:
    v = data.values
    if not (np.all(v["frequency"] > 0) and np.all(v["amplitude"] > 0)):
        raise InputError("frequencies and amplitudes must be positive", file=label)
    return SpectrumTarget(data, label, file, sha256(file) if file else None, _groups(data))


def _history(th: TimeHistory, label: str, file: str | None) -> HistoryTarget | DriveTarget:
    digest = sha256(file) if file else None
    if th.excitation == "drive":
        if th.F_T is None:
            raise InputError("a drive record to fit needs its measured F_T [N]", file=label,
                             column="F_T")  # fmt: skip
        if th.t[-1] - th.t[0] <= 2 * SKIP_S:
            raise InputError(f"a drive record to fit must be longer than {2 * SKIP_S:g} s "
                             f"(its first {SKIP_S:g} s are skipped)", file=label)  # fmt: skip
        return DriveTarget(th, label, file, digest)
    rec = analyse_record(th, "measured", label=label)
    return HistoryTarget(rec, label, file, digest)


def load_targets(measured: Sequence[Any]) -> list[HistoryTarget | DriveTarget | SpectrumTarget]:
    """Read and analyse each measured record once.

    Parameters
    ----------
    measured : sequence of str, path, TimeHistory or SweepData
        ``timehistory`` and ``sweep`` CSVs (or objects read from them), mixed freely.

    Returns
    -------
    list of HistoryTarget, DriveTarget and SpectrumTarget, in the order given.

    Raises
    ------
    InputError
        Naming the file: not a timehistory or sweep, unreadable, x not sinusoidal, ...
    """
    if isinstance(measured, (str, Path, TimeHistory, SweepData)):
        measured = [measured]
    if not measured:
        raise InputError("no measured record given")
    out: list[HistoryTarget | DriveTarget | SpectrumTarget] = []
    for i, m in enumerate(measured):
        if isinstance(m, TimeHistory):
            out.append(_history(m, m.path or f"<measured record {i + 1}>", m.path))
        elif isinstance(m, SweepData):
            out.append(_spectrum(m, m.path or f"<measured spectrum {i + 1}>", m.path))
        else:
            path = str(m)
            kind = read_kind(path, ("timehistory", "sweep"))
            if kind == "timehistory":
                out.append(_history(read_timehistory(path), path, path))
            else:
                out.append(_spectrum(read_sweep(path), path, path))
    labels = [t.label for t in out]
    for lab in labels:
        if labels.count(lab) > 1:
            raise InputError("given twice", file=lab)
    return out
