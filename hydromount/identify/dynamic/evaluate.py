"""One model evaluation of a dynamic fit: simulate every test, line it up, take the residuals.

A time history is simulated at the measured (fitted) frequency and amplitude, reduced and
aligned exactly as ``hydromount compare`` does it (:func:`~hydromount.compare.analyse_record`,
:func:`~hydromount.compare.align.align_prediction`): F_T without its mean on both sides, p1
absolute, at the measured samples' phase of x.  A spectrum is swept at its measured
frequencies, amplitude by amplitude, and matched point by point by
:func:`~hydromount.compare.compare_spectra`.  So the residuals here and the scores of a later
``compare`` are computed by the same functions.

A drive record is simulated on its own x(t) from the static state
(:func:`~hydromount.simulate.drive.simulate_drive`) and compared sample for sample after its
skip, as ``compare`` scores it (:func:`~hydromount.compare.drive_scores`).

Residual blocks (raw, before weighting): per time history ``F_T`` [N] and, where measured,
``p1`` [Pa]: predicted − measured at each settled sample (a drive record's: at each sample
after the skip, F_T without its mean on both sides); per spectrum ``K`` (relative,
(K_pred − K_meas)/K_meas [-]) and ``phi_K`` (φ_pred − φ_meas [rad]) per point.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ...compare import (
    CompareResult,
    RecordAnalysis,
    SineFit,
    SpectraResult,
    compare_analyses,
    compare_spectra,
)
from ...compare.align import align_prediction, on_phase
from ...compare.drive import drive_scores
from ...conditions import RunConditions, at_record_conditions
from ...datasets.sweepfile import SweepData
from ...errors import ConvergenceWarning, RangeWarning
from ...params import MountParams
from ...simulate import SteadyState, equilibrium, fourier_filter, steady_state, sweep
from ...simulate.steady import DEFAULT_SAMPLES
from .targets import DriveTarget, HistoryTarget, SpectrumTarget

__all__ = [
    "FIT_SAMPLES",
    "Block",
    "Prediction",
    "blocks_of",
    "predict",
    "reduce_prediction",
    "scores_of",
]

#: Samples per predicted cycle in the fit's residuals: the comparator's 512, so that the fit
#: minimizes exactly what ``compare`` scores (see :func:`predict` for what that costs near
#: vacuum; more samples cost time roughly in proportion).
FIT_SAMPLES = DEFAULT_SAMPLES

#: Simulator tolerances in the fit's residuals.  At the defaults (tol 1e-7, rtol 1e-8) the
#: sampled cycle jumps by ~1e-5 of F_T where the adaptive step grid changes on a trapped-air
#: edge: χ² then scatters by ~0.1 between parameter values 1e-7 apart, as much as the χ²
#: rise 0.4 σ from the minimum, and the optimizer stops there.  At these the scatter is
#: ~1e-4, for ~1.3 times the cost.
FIT_SOLVER = {"tol": 1e-9, "rtol": 1e-10}

#: Compact score keys kept per time history (DESIGN's ``compare --json`` keys).
HISTORY_SCORE_KEYS = ("F_T", "p1", "K_error_percent", "phi_error_deg",
                      "loop_area_error_percent", "loop_shape_distance")  # fmt: skip
DRIVE_SCORE_KEYS = ("F_T", "p1", "frf_K_error_percent", "frf_phi_error_deg", "frf_band_Hz")
SPECTRUM_SCORE_KEYS = ("K_error_percent", "phi_error_deg", "K_error_rms_percent",
                       "phi_error_rms_deg", "points_compared")  # fmt: skip


@dataclass
class Prediction:
    """The simulated counterpart of one target."""

    target: HistoryTarget | DriveTarget | SpectrumTarget
    analysis: RecordAnalysis | None = None  # time history: the reduced prediction
    aligned: dict[str, np.ndarray] | None = None  # ... on the measured samples
    spectra: SpectraResult | None = None  # spectrum: the point-by-point comparison
    drive: Any = None  # drive record: the simulated response (simulate.drive.DriveResult)


@dataclass(frozen=True)
class Block:
    """One block of residuals: which test, which signal, its raw values and their unit."""

    label: str
    signal: str  # F_T, p1, K, phi_K
    unit: str  # N, Pa, -, rad
    values: np.ndarray


def reduce_prediction(ss: SteadyState, label: str, harmonics: int = 5) -> RecordAnalysis:
    """The steady cycle of the simulator as :func:`~hydromount.compare.analyse_record` reduces
    ``ss.to_timehistory()``, without its sine fit of x: the simulator's x is X sin ωt exactly.

    The window is the one whole cycle analyse_record keeps (samples 1..n of the n + 1 stored),
    F_T loses its mean; the result agrees with analyse_record to rounding (a test checks it).
    """
    th = ss.to_timehistory()
    sine = SineFit(ss.frequency_hz, ss.amplitude_m, 0.0, 0.0, 0.0)
    t, x, F = th.t[1:], th.x[1:], th.F_T[1:]
    full = fourier_filter(t, F, sine.frequency_hz, harmonics, sine.t0_s)
    mean = full.mean
    Fw = F - mean
    dt = float(t[1] - t[0])
    return RecordAnalysis(
        role="predicted",
        label=label,
        history=th,
        sine=sine,
        t=t,
        x=x,
        F_T=Fw,
        p1=th.p1[1:] if th.p1 is not None else None,
        F_T_mean_n=float(mean),
        window_s=(float(t[0] - dt / 2), float(t[-1] + dt / 2)),
        cycles_in_record=1.0,
        cycles_used=1,
        cycle_changes=np.zeros(1),
        # removing the mean changes only the constant term of the least-squares filter
        harmonics=replace(full, mean=0.0),
        keep_mean=False,
    )


def _predict_history(params: MountParams, eq, t: HistoryTarget, samples: int, kw) -> Prediction:
    ss = steady_state(params, t.frequency_hz, t.amplitude_m, eq=eq, samples_per_cycle=samples,
                      **kw)  # fmt: skip
    pred = reduce_prediction(ss, f"<simulated from {params.name or 'params'}>")
    return Prediction(t, analysis=pred, aligned=align_prediction(pred, t.analysis))


def excitation_derivatives(
    params: MountParams,
    t: HistoryTarget,
    samples: int = FIT_SAMPLES,
    rel_step: float = 1e-3,
    **solver: float,
) -> tuple[dict[str, np.ndarray], dict[str, float]]:
    """How the aligned prediction of a record moves with the record's own sine fit of x.

    Returns ``(columns, variances)``: ``columns[f"{signal}:{q}"]`` the derivative of the
    predicted ``F_T`` / ``p1`` at the measured samples with respect to q in (``X`` [m], ``psi``
    [rad], phase of x at the record's centre, ``omega`` [rad/s]); ``variances[q]`` their
    variances from the sine fit's residual σ_x over N samples of span T (whole cycles, x's
    Cramér–Rao bounds): var X = 2σ²/N, var ψ = 2σ²/(X² N), var ω = 24σ²/(X² N T²).
    """
    params, _ = run_conditions(params, t)
    eq = equilibrium(params)
    meas = t.analysis
    sine = meas.sine
    h = rel_step * t.amplitude_m
    pred = {}
    for sign in (1.0, -1.0):
        ss = steady_state(params, t.frequency_hz, t.amplitude_m + sign * h, eq=eq,
                          samples_per_cycle=samples, **solver)  # fmt: skip
        pred[sign] = align_prediction(reduce_prediction(ss, "dX"), meas)
    base = _predict_history(params, eq, t, samples, solver).analysis
    psi = sine.phase_at(meas.t)
    t_mid = 0.5 * (meas.t[0] + meas.t[-1])
    dpsi = 1e-4
    cols = {}
    for sig in ("F_T", "p1"):
        if sig not in pred[1.0]:
            continue
        y = base.F_T if sig == "F_T" else base.p1
        d_psi = (on_phase(base, y, psi + dpsi) - on_phase(base, y, psi - dpsi)) / (2 * dpsi)
        cols[f"{sig}:X"] = (pred[1.0][sig] - pred[-1.0][sig]) / (2 * h)
        cols[f"{sig}:psi"] = d_psi
        cols[f"{sig}:omega"] = d_psi * (meas.t - t_mid)
    n = len(meas.t)
    span = meas.t[-1] - meas.t[0]
    s2 = sine.residual_rms_m**2
    X = sine.amplitude_m
    var = {"X": 2 * s2 / n, "psi": 2 * s2 / (X**2 * n), "omega": 24 * s2 / (X**2 * n * span**2)}
    return cols, var


def _predict_drive(params: MountParams, t: DriveTarget, kw) -> Prediction:
    from ...simulate.drive import simulate_drive

    rec = t.record
    rtol = kw.get("rtol")
    sim = simulate_drive(params, rec.t, rec.x, **({"rtol": rtol} if rtol else {}))
    return Prediction(t, drive=sim)


def _predict_spectrum(params: MountParams, t: SpectrumTarget, kw) -> Prediction:
    cols: dict[str, list[np.ndarray]] = {"frequency": [], "amplitude": [], "K": [], "phi_K": []}
    for amp, freqs in t.groups:
        v = sweep(params, freqs, [amp], on_failure="raise", **kw).values
        for k in cols:
            cols[k].append(v[k])
    data = SweepData({k: np.concatenate(v) for k, v in cols.items()}, path="<predicted>")
    return Prediction(t, spectra=compare_spectra(t.data, data))


def predict(
    params: MountParams,
    targets: list[HistoryTarget | SpectrumTarget],
    quiet: bool = True,
    samples_per_cycle: int = DEFAULT_SAMPLES,
    **solver: float,
) -> list[Prediction]:
    """Simulate every target with ``params`` (RangeWarnings silenced when ``quiet``).

    ``samples_per_cycle``: of the predicted cycle, default the comparator's 512.  The comparator
    lines a prediction up by linear interpolation in phase (error ~h²/8·|F''|); on the
    trapped-air edges of F_T and p1, where p1 falls to a few kPa absolute, 512 samples leave
    errors of several N and kPa — more than a rig's noise — which bias V̄_air; more samples
    cost time roughly in proportion (the integrator stops at every sample).  ``solver``:
    ``tol``, ``rtol`` of the simulator (default its own, as the comparator uses).  Each record
    runs at its own preload (:func:`run_conditions`).
    """
    with warnings.catch_warnings():
        if quiet:
            warnings.simplefilter("ignore", RangeWarning)
            warnings.simplefilter("ignore", ConvergenceWarning)
        static: dict[float, Any] = {}  # the static state per preload, solved once
        out = []
        for t in targets:
            p, _ = run_conditions(params, t)
            key = p.operating.preload_N
            if isinstance(t, HistoryTarget):
                eq = static[key] if key in static else static.setdefault(key, equilibrium(p))
                out.append(_predict_history(p, eq, t, samples_per_cycle, solver))
            elif isinstance(t, DriveTarget):
                out.append(_predict_drive(p, t, solver))
            else:
                out.append(_predict_spectrum(p, t, solver))
        return out


def run_conditions(params: MountParams, target: Any) -> tuple[MountParams, RunConditions | None]:
    """The parameter set at a target's own conditions, and what they are: a time history's or
    a drive record's ``# preload:`` (:func:`hydromount.conditions.at_record_conditions`); a
    spectrum runs at the file's (None)."""
    if isinstance(target, HistoryTarget):
        return at_record_conditions(params, target.analysis.history)
    if isinstance(target, DriveTarget):
        return at_record_conditions(params, target.record)
    return params, None


def blocks_of(preds: list[Prediction]) -> list[Block]:
    """The raw residual blocks of a list of predictions (module docstring)."""
    out: list[Block] = []
    for p in preds:
        t = p.target
        if isinstance(t, HistoryTarget):
            meas = t.analysis
            out.append(Block(t.label, "F_T", "N", p.aligned["F_T"] - meas.F_T))
            if "p1" in p.aligned:
                out.append(Block(t.label, "p1", "Pa", p.aligned["p1"] - meas.p1))
        elif isinstance(t, DriveTarget):
            F = p.drive.F_T[t.keep]
            out.append(Block(t.label, "F_T", "N", (F - F.mean()) - t.measured("F_T")))
            if t.has_p1:
                out.append(Block(t.label, "p1", "Pa", p.drive.p1[t.keep] - t.measured("p1")))
        else:
            pts = p.spectra.points
            k = np.array([q["K_error_percent"] for q in pts]) / 100.0
            phi = np.radians([q["phi_error_deg"] for q in pts])
            out.append(Block(t.label, "K", "-", k))
            out.append(Block(t.label, "phi_K", "rad", phi))
    return out


def _compact(d: dict[str, Any], keys) -> dict[str, Any]:
    return {k: d[k] for k in keys if k in d}


def scores_of(preds: list[Prediction]) -> dict[str, dict[str, Any]]:
    """The comparator's scores per test (file label → DESIGN's compare keys)."""
    out: dict[str, dict[str, Any]] = {}
    for p in preds:
        if p.analysis is not None:
            res: CompareResult = compare_analyses(p.target.analysis, p.analysis)
            out[p.target.label] = _compact(res.to_dict(), HISTORY_SCORE_KEYS)
        elif p.drive is not None:
            rec = p.target.record
            meas = {"F_T": rec.F_T, **({"p1": rec.p1} if rec.p1 is not None else {})}
            span = float(rec.t[-1] - rec.t[0]) - p.target.skip_s
            pred = {"F_T": p.drive.F_T, "p1": p.drive.p1}
            seg = min(1.0, span / 2)
            got = drive_scores(rec.t, rec.x, meas, pred, p.target.skip_s, seg, label=p.target.label)
            out[p.target.label] = _compact(got.to_dict(), DRIVE_SCORE_KEYS)
        else:
            out[p.target.label] = _compact(p.spectra.to_dict(), SPECTRUM_SCORE_KEYS)
    return out
