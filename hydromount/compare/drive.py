"""Scores of a predicted drive record against a measured one: time domain and K(f).

A drive record (``# excitation: drive``) has any x(t); the prediction is simulated on the
measured x at the measured sample times, so the two are compared sample by sample:

- the time-domain scores of ``docs/scores.md`` (``F_T.nrmse``, ``F_T.fit_percent`` and, where
  both records have p1, ``p1.*``) over the samples after the first ``skip_s`` seconds, F_T's
  mean removed on both sides as for a sine record (unless ``keep_mean``);
- the frequency responses K(f) = S_xF / S_xx (H1, :mod:`.frf`) of both over the same samples,
  and at the frequencies of the drive's band where the *measured* coherence γ² ≥ 0.9:
  ``frf_K_error_percent`` = median of 100 |K_pred/K_meas − 1|, ``frf_phi_error_deg`` = median
  of |φ_pred − φ_meas| (wrapped to (−180, 180]), ``frf_band_Hz`` = [lowest, highest] of those
  frequencies.  K is the modulus |S_xF / S_xx| there, as K and φ_K are everywhere in
  hydromount (docs/nomenclature.md): the K error is that of the modulus and the phase is
  scored apart, so a pure delay shows in ``frf_phi_error_deg`` only, not twice.

The skip applies to the frequency responses too: the prediction starts from its static state at
the first sample, and that transient, which the rig's record does not have, would otherwise
enter the first segments.

The drive's band, when not given, is estimated from x: from the lowest to the highest frequency
where S_xx is at least ``BAND_FRACTION`` (10⁻³, −30 dB) of its peak.  A drive file's content
is flat or nearly so over its band (a multisine's equal lines, a sweep's 1/f or flat density),
so its band edges sit well above −30 dB, while a Hann segment's leakage is down to −31.5 dB at
its first sidelobe and falls 18 dB per octave beyond: the rule takes the whole band, and not the
leakage skirts or the rig's noise floor (typically −40 dB and below for a servo rig's x).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..conditions import RunConditions, at_record_conditions
from ..errors import InputError
from .frf import SEGMENT_S, FrequencyResponse, h1_frequency_response
from .scores import finite_or_none, signal_scores

__all__ = [
    "BAND_FRACTION",
    "COHERENCE_MIN",
    "SKIP_S",
    "DriveScores",
    "compare_drive",
    "drive_band",
    "drive_scores",
]

#: Default start of a record left out of every score [s] (the DESIGN's ``--skip``).
SKIP_S = 0.1
#: Measured γ² at and above which a frequency's K is scored [-]: F is then at least 90 % linear
#: in x there, and H1's random error of |K| is under ~4 % with 30 segments (Bendat & Piersol).
COHERENCE_MIN = 0.9
#: S_xx above this fraction of its peak is the drive's band when none is given [-] (module text).
BAND_FRACTION = 1e-3


def drive_band(frf: FrequencyResponse, fraction: float = BAND_FRACTION) -> tuple[float, float]:
    """The drive's band: lowest and highest frequency where S_xx ≥ ``fraction`` × its peak [Hz].

    >>> f = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    >>> r = FrequencyResponse(f, f + 0j, f, np.array([1e-6, 0.1, 1.0, 0.5, 1e-4]), 1.0, 9)
    >>> drive_band(r)
    (2.0, 4.0)
    """
    s = frf.S_xx
    peak = float(np.nanmax(s))
    if not peak > 0:
        raise InputError("x has no power above 0 Hz: a drive needs a moving x", column="x")
    f = frf.f[s >= fraction * peak]
    return float(f[0]), float(f[-1])


@dataclass
class DriveScores:
    """Scores of a predicted drive record against a measured one.

    Attributes
    ----------
    t : numpy.ndarray
        The record's sample times [s].
    x : numpy.ndarray
        The drive [m].
    F_T_measured, F_T_predicted : numpy.ndarray
        F_T of both at those samples (means not removed) [N].
    skip_s : float
        Length of the start left out of every score [s].
    measured_frf, predicted_frf : FrequencyResponse
        H1 estimates of both after the skip, same windows.
    band_hz : tuple of float
        The drive's band searched, given or estimated (:func:`drive_band`) [Hz].
    band_given : bool
        Whether ``band_hz`` was given rather than estimated.
    used : numpy.ndarray of bool
        Per frequency of the FRFs: inside the band with measured γ² ≥ ``COHERENCE_MIN``.
    scores : dict
        The contract's scores (:meth:`to_dict`).
    reason : str or None
        Why the FRF scores are None (no frequency qualified), else None.
    p1_min_predicted_pa : float or None
        The lowest predicted p1 after the skip, absolute (the report's cavitation warning),
        None without a predicted p1 [Pa].
    conditions : RunConditions or None
        The preload the parameter set was run at, when it was simulated
        (:func:`hydromount.conditions.at_record_conditions`).
    """

    t: np.ndarray
    x: np.ndarray
    F_T_measured: np.ndarray
    F_T_predicted: np.ndarray
    skip_s: float
    measured_frf: FrequencyResponse
    predicted_frf: FrequencyResponse
    band_hz: tuple[float, float]
    band_given: bool
    used: np.ndarray
    scores: dict[str, Any] = field(default_factory=dict)
    reason: str | None = None
    p1_min_predicted_pa: float | None = None
    conditions: RunConditions | None = None

    @property
    def K_ratio(self) -> np.ndarray:
        """K_pred / K_meas per frequency of the FRFs [-]."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.predicted_frf.K / self.measured_frf.K

    @property
    def phi_error_deg(self) -> np.ndarray:
        """φ_pred − φ_meas per frequency, wrapped to (−180, 180] [deg]."""
        return np.degrees(np.angle(self.K_ratio))

    def __repr__(self) -> str:
        from .._frames import short_repr

        s = self.scores
        return short_repr(
            self,
            F_T_fit_percent=s["F_T"]["fit_percent"],
            frf_K_error_percent=s["frf_K_error_percent"],
            frf_phi_error_deg=s["frf_phi_error_deg"],
            frf_band_Hz=s["frf_band_Hz"] and tuple(s["frf_band_Hz"]),
        )

    def to_pandas(self):
        """One row per FRF frequency: ``frequency [Hz]``, both K [N/mm] and φ_K [deg], the
        measured ``coherence [-]`` and ``used`` (scored)."""
        from .._frames import frame

        m, p = self.measured_frf, self.predicted_frf
        return frame(
            {
                "frequency [Hz]": m.f,
                "K [N/mm]": m.magnitude * 1e-3,
                "K_predicted [N/mm]": p.magnitude * 1e-3,
                "phi_K [deg]": m.phase_deg,
                "phi_K_predicted [deg]": p.phase_deg,
                "coherence [-]": m.coherence,
                "used": self.used,
            }
        )

    def to_dict(self) -> dict[str, Any]:
        """The ``compare --json`` object of a drive record.

        ``F_T`` and ``p1`` (``{nrmse, fit_percent}``, p1 None unless both records have it),
        ``frf_K_error_percent``, ``frf_phi_error_deg``, ``frf_band_Hz`` ([lo, hi], or None with
        the other two when no frequency qualified, ``frf_reason`` then says why); then
        ``frf_frequencies_used``, ``frf_drive_band_Hz`` (the band searched),
        ``frf_drive_band_given``, ``frf_coherence_min``, ``frf_segment_s``, ``frf_segments``,
        ``skip_s``, ``keep_mean``; with a simulated parameter set, ``conditions``
        (:meth:`RunConditions.to_dict`).
        """
        out = dict(self.scores)
        if self.conditions is not None:
            out["conditions"] = self.conditions.to_dict()
        return out

    def summary(self) -> str:
        """A plain-text table with units: the time-domain scores, then the FRF's."""
        s = self.scores
        n = len(self.t)
        lines = [
            f"drive record: {n} samples over {self.t[-1] - self.t[0]:.6g} s; scores after the "
            f"first {self.skip_s:g} s",
        ]
        for name in ("F_T", "p1"):
            if s.get(name):
                lines.append(f"  {name:<5} nrmse {s[name]['nrmse']:.4g}   fit "
                             f"{s[name]['fit_percent']:.2f} %")  # fmt: skip
        lo, hi = s["frf_drive_band_Hz"]
        lines.append(f"  FRF   H1, Hann windows of {s['frf_segment_s']:g} s, 50 % overlap, "
                     f"{s['frf_segments']} segments; band {lo:.4g}-{hi:.4g} Hz")  # fmt: skip
        if s["frf_band_Hz"] is None:
            lines.append(f"  FRF   not scored: {s['frf_reason']}")
        else:
            a, b = s["frf_band_Hz"]
            lines.append(f"  FRF   K error {s['frf_K_error_percent']:.3g} % (median), phi_K error "
                         f"{s['frf_phi_error_deg']:.3g} deg (median) over {a:.4g}-{b:.4g} Hz, "
                         f"{s['frf_frequencies_used']} frequencies with coherence >= "
                         f"{s['frf_coherence_min']:g}")  # fmt: skip
        if self.conditions is not None:
            lines.append(f"  {self.conditions.note}")
        return "\n".join(lines)

    def plot(self, path: Any = None):
        """Draw F_T(t) overlaid, |K(f)|, φ_K(f) and γ²(f) (:func:`.drive_plot.plot_drive`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from .drive_plot import plot_drive

        return plot_drive(self, path)


def _signal(d: dict[str, Any], name: str, n: int, side: str) -> np.ndarray:
    v = np.asarray(d[name], dtype=float)
    if v.shape != (n,):
        raise InputError(f"the {side} {name} has shape {v.shape}, the record's t ({n},)",
                         column=name)  # fmt: skip
    if not np.all(np.isfinite(v)):
        raise InputError(f"the {side} {name} has non-finite values", column=name)
    return v


def _frf_scores(meas: FrequencyResponse, pred: FrequencyResponse, used: np.ndarray) -> dict:
    if not used.any():
        return {"frf_K_error_percent": None, "frf_phi_error_deg": None, "frf_band_Hz": None}
    ratio = pred.K[used] / meas.K[used]
    return {
        "frf_K_error_percent": finite_or_none(np.median(100.0 * np.abs(np.abs(ratio) - 1.0))),
        "frf_phi_error_deg": finite_or_none(np.median(np.abs(np.degrees(np.angle(ratio))))),
        "frf_band_Hz": [float(meas.f[used][0]), float(meas.f[used][-1])],
    }


def _no_frequency_reason(meas: FrequencyResponse, band, inside) -> str:
    lo, hi = band
    if not inside.any():
        return f"no FRF frequency lies in the band {lo:.6g}–{hi:.6g} Hz"
    coh = np.where(inside, np.nan_to_num(meas.coherence, nan=-1.0), -1.0)
    i = int(np.argmax(coh))
    return (
        f"no frequency in the band {lo:.6g}–{hi:.6g} Hz has a measured coherence "
        f"γ² ≥ {COHERENCE_MIN:g} (the highest: {coh[i]:.3g} at {meas.f[i]:.6g} Hz)"
    )


def drive_scores(
    t: Any,
    x: Any,
    measured: dict[str, Any],
    predicted: dict[str, Any],
    skip_s: float = SKIP_S,
    segment_s: float = SEGMENT_S,
    band_hz: tuple[float, float] | None = None,
    *,
    keep_mean: bool = False,
    label: str | None = None,
) -> DriveScores:
    """Score a predicted drive record against the measured one, sample by sample.

    Parameters
    ----------
    t : array_like
        The record's sample times, evenly spaced [s].
    x : array_like
        The drive, measured, that the prediction was simulated on [m].
    measured, predicted : dict of str to array_like
        ``"F_T"`` [N] (required) and ``"p1"`` [Pa] (optional) at the samples t.
    skip_s : float, optional
        Start of the record left out of every score, default 0.1 s [s].
    segment_s : float, optional
        Welch segment length, default 1 s [s].
    band_hz : (float, float), optional
        The drive's band [lo, hi]; default: estimated from x (:func:`drive_band`) [Hz].
    keep_mean : bool, optional
        Keep F_T's means in the time-domain scores (default: remove them over the scored
        samples on both sides, as ``compare`` does for a sine record).
    label : str, optional
        The measured file, for error messages.

    Returns
    -------
    DriveScores
        With the FRF scores None and ``reason`` set when no frequency of the band has a
        measured γ² ≥ 0.9 (a noisy or nonlinear record is not an error: its time-domain
        scores stand).

    Raises
    ------
    InputError
        F_T missing, arrays of other lengths or non-finite, ``skip_s`` negative or not leaving
        a segment (naming the lengths), a band that is not 0 ≤ lo < hi, t uneven.
    """
    t = np.asarray(t, dtype=float)
    n = t.shape[0] if t.ndim == 1 else -1
    x = _signal({"x": x}, "x", n, "measured")
    for side, d in (("measured", measured), ("predicted", predicted)):
        if "F_T" not in d:
            raise InputError(f"the {side} record has no F_T (it has {sorted(d)})",
                             file=label, column="F_T")  # fmt: skip
    if not (np.isfinite(skip_s) and skip_s >= 0):
        raise InputError(f"the skip must be a time ≥ 0 s, not {skip_s!r}", file=label)
    if band_hz is not None and not (0 <= band_hz[0] < band_hz[1]):
        raise InputError(f"the band must be [lo, hi] Hz with 0 ≤ lo < hi, not {band_hz!r}")
    keep = t >= t[0] + skip_s - 1e-9 * abs(t[-1] - t[0])  # t rounded in a file: its own sample
    if keep.sum() < 2:
        raise InputError(
            f"a skip of {skip_s:g} s leaves {int(keep.sum())} of {n} samples "
            f"(the record is {t[-1] - t[0]:.6g} s)",
            file=label,
        )
    names = ["F_T"] + (["p1"] if "p1" in measured and "p1" in predicted else [])
    sides = (("measured", measured), ("predicted", predicted))
    sig = {(s, k): _signal(d, k, n, s) for s, d in sides for k in names}
    scores: dict[str, Any] = {"F_T": None, "p1": None}
    for k in names:
        m, p = sig["measured", k][keep], sig["predicted", k][keep]
        if k == "F_T" and not keep_mean:  # a piezo load cell measures no DC (docs/scores.md)
            m, p = m - np.mean(m), p - np.mean(p)
        scores[k] = signal_scores(m, p)
    try:
        meas = h1_frequency_response(t[keep], x[keep], sig["measured", "F_T"][keep], segment_s,
                                     label=label)  # fmt: skip
    except InputError as e:
        if skip_s > 0:
            e.message += f" (after the first {skip_s:g} s skipped)"
        raise InputError(e.message, file=label) from None
    pred = h1_frequency_response(t[keep], x[keep], sig["predicted", "F_T"][keep], segment_s)
    band = (float(band_hz[0]), float(band_hz[1])) if band_hz is not None else drive_band(meas)
    slack = 1e-6 / meas.segment_s  # a bin on the band's edge stays in despite fs's roundoff
    inside = (meas.f >= band[0] - slack) & (meas.f <= band[1] + slack)
    used = inside & (np.nan_to_num(meas.coherence, nan=0.0) >= COHERENCE_MIN)
    used &= np.isfinite(pred.K) & np.isfinite(meas.K) & (meas.K != 0)
    reason = None if used.any() else _no_frequency_reason(meas, band, inside)
    scores.update(_frf_scores(meas, pred, used))
    scores.update(
        {
            "frf_reason": reason,
            "frf_frequencies_used": int(used.sum()),
            "frf_drive_band_Hz": list(band),
            "frf_drive_band_given": band_hz is not None,
            "frf_coherence_min": COHERENCE_MIN,
            "frf_segment_s": meas.segment_s,
            "frf_segments": meas.segments,
            "skip_s": float(skip_s),
            "keep_mean": bool(keep_mean),
        }
    )
    p1_pred = predicted.get("p1")
    p1_min = (
        float(np.min(_signal(predicted, "p1", n, "predicted")[keep]))
        if p1_pred is not None
        else None
    )
    return DriveScores(
        t, x, sig["measured", "F_T"], sig["predicted", "F_T"], float(skip_s), meas, pred,
        band, band_hz is not None, used, scores, reason, p1_min,
    )  # fmt: skip


def compare_drive(
    measured: Any,
    predicted: Any,
    *,
    skip_s: float = SKIP_S,
    segment_s: float = SEGMENT_S,
    keep_mean: bool = False,
) -> DriveScores:
    """Score a prediction — a drive record, its file, or a parameter set simulated on the
    measured x(t) (:func:`hydromount.simulate.drive.simulate_drive`) — against a measured
    drive record (:func:`drive_scores`).

    Raises
    ------
    InputError
        The measured record has no F_T; a predicted record on other sample times.
    """
    from ..datasets.timehistory import TimeHistory, read_timehistory

    meas = measured if isinstance(measured, TimeHistory) else read_timehistory(measured)
    label = meas.path
    if meas.F_T is None:
        raise InputError("a drive record to compare needs its measured F_T [N]", file=label,
                         column="F_T")  # fmt: skip
    conditions = None
    if isinstance(predicted, TimeHistory) or (
        isinstance(predicted, (str, Path)) and Path(predicted).suffix.lower() == ".csv"
    ):
        pred = predicted if isinstance(predicted, TimeHistory) else read_timehistory(predicted)
        if pred.F_T is None:
            raise InputError("the predicted record has no F_T", file=pred.path, column="F_T")
        dt = float(np.median(np.diff(meas.t)))
        if len(pred.t) != len(meas.t) or np.max(np.abs(pred.t - meas.t)) > 1e-6 * dt:
            raise InputError(
                f"the predicted record ({len(pred.t)} samples, {pred.t[0]:.6g}-{pred.t[-1]:.6g} "
                f"s) is not on the measured record's sample times ({len(meas.t)} samples, "
                f"{meas.t[0]:.6g}-{meas.t[-1]:.6g} s): simulate the measured drive "
                "(hydromount simulate PARAMS --drive MEASURED.csv)",
                file=pred.path,
            )
        got = {"F_T": pred.F_T, **({"p1": pred.p1} if pred.p1 is not None else {})}
    else:
        from ..datasets.paramfile import load_params
        from ..simulate.drive import simulate_drive  # the simulator sits below compare

        params, conditions = at_record_conditions(load_params(predicted), meas)
        sim = simulate_drive(params, meas.t, meas.x)
        got = {"F_T": sim.F_T, "p1": sim.p1}
    want = {"F_T": meas.F_T, **({"p1": meas.p1} if meas.p1 is not None else {})}
    out = drive_scores(meas.t, meas.x, want, got, skip_s, segment_s, keep_mean=keep_mean,
                       label=label)  # fmt: skip
    out.conditions = conditions
    return out
