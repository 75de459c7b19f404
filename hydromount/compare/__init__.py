"""Scores of predicted against measured F_T, p1 and F_T–x loops; spectra against spectra.

- :func:`compare_histories` (two records) and :func:`compare_timehistory` (files, records or a
  parameter set that is simulated) give a :class:`CompareResult`;
- :func:`compare_spectra` (two sweeps) gives a :class:`SpectraResult`;
- :func:`drive_scores` (a drive record and its prediction, as arrays) gives a
  :class:`DriveScores`, its frequency responses by :func:`h1_frequency_response`;
- :func:`compare` takes two files (or objects) and picks the one that fits.

Each result has ``.to_dict()`` (the ``compare --json`` object), ``.summary()`` (the table) and
``.plot(path)``.  What every score means: ``docs/scores.md``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .._callable import make_callable
from .drive import DriveScores, compare_drive, drive_scores
from .frf import FrequencyResponse, h1_frequency_response
from .histories import CompareResult, compare_analyses, compare_histories, compare_timehistory
from .records import RecordAnalysis, analyse_record
from .sine import SineFit, fit_sine
from .spectra import SpectraResult, compare_spectra

__all__ = [
    "CompareResult",
    "DriveScores",
    "FrequencyResponse",
    "RecordAnalysis",
    "SineFit",
    "SpectraResult",
    "analyse_record",
    "compare",
    "compare_analyses",
    "compare_drive",
    "compare_histories",
    "compare_spectra",
    "compare_timehistory",
    "drive_scores",
    "fit_sine",
    "h1_frequency_response",
    "predict_sweep",
]


def compare(
    measured: Any,
    predicted: Any,
    *,
    keep_mean: bool = False,
    harmonics: int = 5,
    allow_gaps: bool = False,
    allow_partial: bool = False,
    skip_s: float | None = None,
    segment_s: float | None = None,
) -> CompareResult | SpectraResult | DriveScores:
    """Compare a measured file (or record) with a prediction, whichever kind the inputs are.

    Parameters
    ----------
    measured : str, path, TimeHistory or SweepData
        A measured ``timehistory`` or ``sweep`` CSV, or the object read from one.
    predicted : str, path, TimeHistory, SweepData or MountParams
        For a time history: a predicted ``timehistory`` CSV or record, a parameter file or
        built-in name (then simulated, see :func:`compare_timehistory`).  For a sweep: a
        predicted ``sweep`` CSV or SweepData, or a parameter set (then simulated at every
        measured frequency and amplitude, :func:`predict_sweep`).
    keep_mean, harmonics, allow_gaps
        As for :func:`compare_histories` (time histories only).
    allow_partial : bool, optional
        As for :func:`compare_spectra` (two sweeps only): score the measured points the
        predicted grid covers and count the others, instead of refusing.
    skip_s, segment_s : float, optional
        A drive record's (``# excitation: drive``; :func:`compare_drive`): the start left
        out of every score (default 0.1 s) and the FRF's segment (default 1 s) [s].

    Returns
    -------
    CompareResult, SpectraResult or DriveScores
    """
    from ..datasets.sweepfile import SweepData, read_sweep
    from ..datasets.table import read_kind

    if isinstance(measured, (str, Path)):
        kind = read_kind(measured, ("timehistory", "sweep"))  # the data are read once, below
    else:
        kind = "sweep" if isinstance(measured, SweepData) else "timehistory"
    if kind == "timehistory":
        from ..datasets.timehistory import TimeHistory, read_timehistory

        meas = measured if isinstance(measured, TimeHistory) else read_timehistory(measured)
        if meas.excitation == "drive":
            drive = {k: v for k, v in (("skip_s", skip_s), ("segment_s", segment_s))
                     if v is not None}  # fmt: skip
            return compare_drive(meas, predicted, keep_mean=keep_mean, **drive)
        return compare_timehistory(
            meas, predicted, keep_mean=keep_mean, harmonics=harmonics, allow_gaps=allow_gaps
        )
    meas = measured if isinstance(measured, SweepData) else read_sweep(measured)
    if isinstance(predicted, SweepData):
        return compare_spectra(meas, predicted, allow_partial)
    if isinstance(predicted, (str, Path)) and Path(predicted).suffix.lower() == ".csv":
        return compare_spectra(meas, read_sweep(predicted), allow_partial)
    return compare_spectra(meas, predict_sweep(meas, predicted))


make_callable(__name__, "compare")  # hydromount.compare(measured, predicted) is compare()


def predict_sweep(measured: Any, params: Any) -> Any:
    """Simulate a parameter set (file, built-in name or MountParams) on a measured sweep's grid.

    Every (frequency, amplitude) of the measured sweep is simulated; returns ``SweepData``.
    """
    from ..datasets import load_params
    from ..datasets.sweepfile import SweepData
    from ..simulate import sweep

    p = load_params(params)
    freqs = sorted(set(measured.values["frequency"].tolist()))
    amps = sorted(set(measured.values["amplitude"].tolist()))
    name = p.name or str(params)
    values = sweep(p, freqs, amps, on_failure="raise").values  # a failed point: DomainError
    return SweepData(dict(values), {"params": name}, f"{name} (simulated)")
