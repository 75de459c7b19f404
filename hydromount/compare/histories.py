"""Compare a predicted time history with a measured one: the scores of ``hydromount compare``.

Both records are reduced to their settled whole cycles (:mod:`.records`), the prediction is
lined up on the measured phase of x (:mod:`.align`), and the scores of ``docs/scores.md`` are
computed.  :func:`compare_timehistory` takes files, parameter sets or built-in names and runs
the simulator where the prediction is a parameter set.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..conditions import RunConditions, at_record_conditions
from ..datasets.timehistory import TimeHistory, read_timehistory
from ..errors import InputError, MetadataWarning
from ..params import MountParams
from .align import align_prediction, loop_polyline
from .loops import loop_shape_distance
from .records import (
    AMPLITUDE_TOLERANCE,
    FREQUENCY_TOLERANCE,
    SETTLE_TOLERANCE,
    RecordAnalysis,
    analyse_record,
)
from .scores import finite_or_none, percent_error, signal_scores

__all__ = [
    "LOSS_ANGLE_FLAG_DEG",
    "CompareResult",
    "compare_analyses",
    "compare_histories",
    "compare_timehistory",
]

#: |asin(W/(π F̂_T1 X)) − φ_K| above which a loop is flagged as not described by its first
#: harmonic (issue 4: "a strongly nonlinear loop") [deg].
LOSS_ANGLE_FLAG_DEG = 2.0
#: Harmonic amplitude ratios reported (pred/meas) for these m.
RATIO_HARMONICS = (2, 3)
_NEGLIGIBLE = 1e-9  # a measured harmonic below this fraction of F̂_T1 gives no ratio


def _deg(rad: float | None) -> float | None:
    return None if rad is None else finite_or_none(np.degrees(rad))


def _side(rec: RecordAnalysis) -> dict[str, Any]:
    """The per-record figures of ``to_dict()`` (units in the keys)."""
    h = rec.harmonics
    f1 = float(h.amplitude[0])
    phi_w = rec.loss_angle_energy_rad
    return {
        "file": rec.label,
        "frequency_hz": finite_or_none(rec.sine.frequency_hz),
        "frequency_metadata_hz": finite_or_none(rec.history.frequency_hz),
        "amplitude_mm": finite_or_none(rec.sine.amplitude_m * 1e3),
        "amplitude_metadata_mm": finite_or_none(rec.history.amplitude_m * 1e3),
        "sine_fit_residual_percent": finite_or_none(100 * rec.sine.relative_residual),
        "cycles_in_record": finite_or_none(rec.cycles_in_record),
        "cycles_used": rec.cycles_used,
        "settled_from_s": finite_or_none(rec.window_s[0]),
        "K_N_per_mm": finite_or_none(rec.K_n_per_m * 1e-3),
        "phi_K_deg": _deg(rec.phi_rad),
        "loss_angle_energy_deg": _deg(phi_w),
        "loss_angle_flag": bool(abs(np.degrees(phi_w - rec.phi_rad)) > LOSS_ANGLE_FLAG_DEG),
        "loop_area_J": finite_or_none(rec.loop_area_j),
        "F_T_mean_N": finite_or_none(rec.F_T_mean_n),
        "F_T_harmonics_percent": {
            str(m): finite_or_none(100 * h.amplitude[m - 1] / f1)
            for m in range(2, len(h.amplitude) + 1)
        },
        "p1_min_kPa": None if rec.p1_min_pa is None else finite_or_none(rec.p1_min_pa * 1e-3),
        "rows_left_out": [r.to_dict() for r in rec.history.rows_left_out],
    }


@dataclass
class CompareResult:
    """Scores of a predicted time history against a measured one.

    Attributes
    ----------
    measured, predicted : RecordAnalysis
        Each record reduced to its settled whole cycles.
    aligned : dict of str to numpy.ndarray
        The predicted ``x``, ``F_T`` (and ``p1``) at the measured samples' phase of x (SI).
    params_name : str or None
        The parameter set the prediction was simulated from, if it was.
    scores : dict
        The top-level scores of ``to_dict()`` (filled by :func:`compare_analyses`).
    conditions : RunConditions or None
        The preload the parameter set was run at, when it was simulated
        (:func:`hydromount.conditions.at_record_conditions`).
    """

    measured: RecordAnalysis
    predicted: RecordAnalysis
    aligned: dict[str, np.ndarray]
    params_name: str | None = None
    scores: dict[str, Any] = field(default_factory=dict)
    conditions: RunConditions | None = None

    def __repr__(self) -> str:
        from pathlib import PurePath

        from .._frames import short_repr

        keys = ("K_error_percent", "phi_error_deg", "loop_area_error_percent")
        fits = {f"{s}_fit_percent": self.scores[s]["fit_percent"] for s in ("F_T", "p1")
                if isinstance(self.scores.get(s), dict)}  # fmt: skip
        return short_repr(
            self,
            measured=PurePath(str(self.measured.label)).name,  # the file, not its folders
            params=self.params_name,
            **{k: self.scores[k] for k in keys if isinstance(self.scores.get(k), float)},
            **{k: v for k, v in fits.items() if isinstance(v, float)},
        )

    def to_pandas(self):
        """The measured window and the prediction at its samples: ``t [s]``, ``x [mm]``,
        ``F_T [N]``, ``F_T_predicted [N]``, ``p1 [kPa]``, ``p1_predicted [kPa]``."""
        from .._frames import frame

        m = self.measured
        cols = {"t [s]": m.t, "x [mm]": m.x * 1e3, "F_T [N]": m.F_T}
        cols["F_T_predicted [N]"] = self.aligned["F_T"]
        if m.p1 is not None and "p1" in self.aligned:
            cols["p1 [kPa]"] = m.p1 / 1e3
            cols["p1_predicted [kPa]"] = self.aligned["p1"] / 1e3
        return frame(cols)

    def to_dict(self) -> dict[str, Any]:
        """The ``compare --json`` object: the keys of docs/cli.md first, then the others.

        ``F_T`` and ``p1`` (``{nrmse, fit_percent}``, p1 None unless both records have it),
        ``K_error_percent``, ``phi_error_deg``, ``loop_area_error_percent``,
        ``loop_shape_distance``; then ``loss_angle_energy_error_deg``, ``loss_angle_flag``,
        ``harmonic_ratio_2``, ``harmonic_ratio_3``, ``p1_min_error_kPa``, ``keep_mean``,
        ``params``, and ``measured`` / ``predicted`` with each record's own figures; with a
        simulated parameter set, ``conditions`` (:meth:`RunConditions.to_dict`).
        """
        out = dict(self.scores)
        if self.conditions is not None:
            out["conditions"] = self.conditions.to_dict()
        gaps = [{"record": r.role, **g} for r in (self.measured, self.predicted) for g in r.gaps]
        if gaps:  # only with allow_gaps: the irregular sample intervals scored across
            out["gaps"] = gaps
        out["measured"] = _side(self.measured)
        out["predicted"] = _side(self.predicted)
        return out

    def summary(self) -> str:
        """A plain-text table with units: each record's figures, the errors, the scores."""
        from .text import compare_table

        text = compare_table(self.to_dict())
        return text if self.conditions is None else f"{text}\n  {self.conditions.note}"

    def plot(self, path: Any = None):
        """Draw F_T(t) with x(t), the F_T–x loops, p1(t) and the p1–x loops (Figs. 6 and 8).

        Parameters
        ----------
        path : str, path-like or file-like, optional
            Where to save the figure (PNG unless the name says otherwise).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from .plot import plot_histories

        return plot_histories(self, path)


def compare_analyses(
    meas: RecordAnalysis, pred: RecordAnalysis, params_name: str | None = None
) -> CompareResult:
    """Score two reduced records (see :func:`compare_histories`).

    Raises
    ------
    InputError
        The records' fitted frequencies differ by more than ``FREQUENCY_TOLERANCE``: they are
        not the same test point, and no score between them means anything.

    Warns
    -----
    MetadataWarning
        Their fitted amplitudes differ by more than ``AMPLITUDE_TOLERANCE`` (K is per unit
        stroke, but the mount is nonlinear in X).
    """
    fm, fp = meas.sine.frequency_hz, pred.sine.frequency_hz
    if abs(fp - fm) > FREQUENCY_TOLERANCE * fm:
        raise InputError(
            f"the measured record ({meas.label}) is at {fm:.6g} Hz but the predicted one "
            f"({pred.label}) at {fp:.6g} Hz ({100 * (fp / fm - 1):+.1f} %, limit "
            f"±{100 * FREQUENCY_TOLERANCE:.0f} %): not the same test point"
        )
    am, ap = meas.sine.amplitude_m, pred.sine.amplitude_m
    if abs(ap - am) > AMPLITUDE_TOLERANCE * am:
        warnings.warn(
            f"the measured record ({meas.label}) has X = {am * 1e3:.4g} mm but the predicted "
            f"one ({pred.label}) X = {ap * 1e3:.4g} mm ({100 * (ap / am - 1):+.1f} %, more than "
            f"±{100 * AMPLITUDE_TOLERANCE:.0f} %); the mount is nonlinear in X",
            MetadataWarning,
            stacklevel=3,
        )
    aligned = align_prediction(pred, meas)
    mh, ph = meas.harmonics, pred.harmonics
    half_range = 0.5 * float(np.max(meas.F_T) - np.min(meas.F_T))
    x_loop, f_loop = loop_polyline(pred, pred.F_T)
    shape = loop_shape_distance(
        meas.x - meas.sine.offset_m,
        meas.F_T,
        x_loop,
        f_loop,
        meas.sine.amplitude_m,
        half_range,
    )
    ratios = {}
    for m in RATIO_HARMONICS:
        ok = m <= len(mh.amplitude) and mh.amplitude[m - 1] > _NEGLIGIBLE * mh.amplitude[0]
        ratios[f"harmonic_ratio_{m}"] = (
            finite_or_none(ph.amplitude[m - 1] / mh.amplitude[m - 1]) if ok else None
        )
    phi_w_err = np.degrees(pred.loss_angle_energy_rad - meas.loss_angle_energy_rad)
    flag = any(
        abs(np.degrees(r.loss_angle_energy_rad - r.phi_rad)) > LOSS_ANGLE_FLAG_DEG
        for r in (meas, pred)
    )
    p1_err = None
    if meas.p1_min_pa is not None and pred.p1_min_pa is not None:
        p1_err = finite_or_none((pred.p1_min_pa - meas.p1_min_pa) * 1e-3)
    scores = {
        "F_T": signal_scores(meas.F_T, aligned["F_T"]),
        "p1": signal_scores(meas.p1, aligned["p1"]) if "p1" in aligned else None,
        "K_error_percent": percent_error(pred.K_n_per_m, meas.K_n_per_m),
        "phi_error_deg": _deg(np.angle(np.exp(1j * (pred.phi_rad - meas.phi_rad)))),
        "loop_area_error_percent": percent_error(pred.loop_area_j, meas.loop_area_j),
        "loop_shape_distance": finite_or_none(shape),
        "loss_angle_energy_error_deg": finite_or_none(phi_w_err),
        "loss_angle_flag": bool(flag),
        **ratios,
        "p1_min_error_kPa": p1_err,
        "keep_mean": meas.keep_mean,
        "params": params_name,
    }
    return CompareResult(meas, pred, aligned, params_name, scores)


def compare_histories(
    measured: TimeHistory,
    predicted: TimeHistory,
    *,
    keep_mean: bool = False,
    harmonics: int = 5,
    settle_tolerance: float = SETTLE_TOLERANCE,
    allow_gaps: bool = False,
) -> CompareResult:
    """Score a predicted time history against a measured one.

    Parameters
    ----------
    measured, predicted : TimeHistory
        The two records; any sample rates, lengths and start phases.
    keep_mean : bool, optional
        Keep the means of F_T (default: remove them on both sides, since a piezoelectric force
        transducer measures no DC; section 5.1).
    harmonics : int, optional
        Highest harmonic M of F_T resolved by the Fourier filter, default 5.
    settle_tolerance : float, optional
        Cycle-to-cycle change of the harmonics counted as settled, default 0.01 [-].
    allow_gaps : bool, optional
        Score records with gaps or uneven sampling (listed in the scores' ``gaps``) instead of
        refusing them (:func:`~hydromount.compare.records.find_gaps`).

    Returns
    -------
    CompareResult

    Raises
    ------
    InputError
        Naming the file: under one cycle, x not sinusoidal, frequency off its metadata, gaps;
        the two records at different frequencies.
    """
    kw = {"keep_mean": keep_mean, "harmonics": harmonics, "settle_tolerance": settle_tolerance,
          "allow_gaps": allow_gaps}  # fmt: skip
    meas = analyse_record(measured, "measured", **kw)
    pred = analyse_record(predicted, "predicted", **kw)
    return compare_analyses(meas, pred)


def _is_params(obj: Any) -> bool:
    """A parameter set, a built-in name, or a file that is not a hydromount CSV."""
    if isinstance(obj, MountParams):
        return True
    if not isinstance(obj, (str, Path)):
        return False
    p = Path(obj)
    if p.suffix.lower() == ".csv":
        return False
    if p.suffix.lower() == ".toml" or not p.is_file():
        return True  # a built-in name, or load_params says the file is missing
    try:  # the first 64 kB only: a huge file with no line break is not read whole here
        with p.open("rb") as fh:
            head = fh.read(1 << 16).decode("utf-8", errors="replace")
    except OSError:
        return True
    first = next((line for line in head.splitlines() if line.strip()), "")
    return not first.lstrip("# \t").startswith("hydromount:")


def compare_timehistory(
    measured: str | Path | TimeHistory,
    predicted: str | Path | TimeHistory | MountParams,
    *,
    keep_mean: bool = False,
    harmonics: int = 5,
    settle_tolerance: float = SETTLE_TOLERANCE,
    allow_gaps: bool = False,
) -> CompareResult:
    """Score a prediction — a time-history file, a record, or a parameter set — against a record.

    Parameters
    ----------
    measured : str, path or TimeHistory
        The measured ``timehistory`` CSV or record.
    predicted : str, path, TimeHistory or MountParams
        A predicted ``timehistory`` CSV or record; or a parameter file (``.toml``), a built-in
        set name or a MountParams, in which case the mount is simulated at the measured (fitted)
        frequency and amplitude with ``hydromount.simulate.steady_state``.
    keep_mean, harmonics, settle_tolerance, allow_gaps
        As for :func:`compare_histories`.

    Returns
    -------
    CompareResult
    """
    kw = {"keep_mean": keep_mean, "harmonics": harmonics, "settle_tolerance": settle_tolerance,
          "allow_gaps": allow_gaps}  # fmt: skip
    meas_th = measured if isinstance(measured, TimeHistory) else read_timehistory(measured)
    meas = analyse_record(meas_th, "measured", **kw)
    params_name, conditions = None, None
    if _is_params(predicted):
        from ..datasets.paramfile import load_params
        from ..simulate import steady_state  # the simulator sits below compare

        params = load_params(predicted)
        params_name = params.name or str(predicted)
        params, conditions = at_record_conditions(params, meas_th)
        sim = steady_state(params, meas.sine.frequency_hz, meas.sine.amplitude_m)
        pred_th = sim.to_timehistory()
        kw["label"] = pred_th.path or f"<simulated from {params_name}>"
    elif isinstance(predicted, TimeHistory):
        pred_th = predicted
    else:
        pred_th = read_timehistory(predicted)
    pred = analyse_record(pred_th, "predicted", **kw)
    out = compare_analyses(meas, pred, params_name)
    out.conditions = conditions
    return out
