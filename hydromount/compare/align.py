"""Line a prediction up on the measured record's phase of x.

Both records carry their own sine fit of x, x = x0 + X sin ψ(t) with ψ = ωt + θ.  A predicted
signal is a periodic function of its own ψ; it is evaluated at the measured record's ψ(t) by
periodic linear interpolation over the prediction's settled samples folded into one cycle.  So
the prediction may start at any phase, run at a slightly other frequency or sample rate, and
still be compared at the same position of x.
"""

from __future__ import annotations

import numpy as np

from .records import RecordAnalysis

__all__ = ["align_prediction", "loop_polyline", "on_phase"]

_TWO_PI = 2.0 * np.pi


def on_phase(source: RecordAnalysis, y: np.ndarray, psi_rad: np.ndarray) -> np.ndarray:
    """Evaluate a signal of ``source`` (samples over its window) at the x-phases ``psi_rad``.

    Parameters
    ----------
    source : RecordAnalysis
        The record the samples ``y`` belong to.
    y : numpy.ndarray
        A signal sampled at ``source.t``.
    psi_rad : numpy.ndarray
        Phases of x at which to evaluate it (any range; taken modulo 2π) [rad].

    Notes
    -----
    Linear interpolation errs by about h²/8 · |y''| with h the phase step: 8·10⁻⁵ of the
    amplitude for a sine sampled 256 times per cycle.
    """
    ps = np.mod(source.sine.phase_at(source.t), _TWO_PI)
    order = np.argsort(ps, kind="stable")
    return np.interp(np.mod(psi_rad, _TWO_PI), ps[order], y[order], period=_TWO_PI)


def align_prediction(pred: RecordAnalysis, meas: RecordAnalysis) -> dict[str, np.ndarray]:
    """The predicted x, F_T (and p1 where both have it) on the measured samples' x-phase.

    Returns
    -------
    dict
        ``x`` [m], ``F_T`` [N], and ``p1`` [Pa] if both records have p1, each at ``meas.t``.
    """
    psi = meas.sine.phase_at(meas.t)
    out = {"x": on_phase(pred, pred.x, psi), "F_T": on_phase(pred, pred.F_T, psi)}
    if pred.p1 is not None and meas.p1 is not None:
        out["p1"] = on_phase(pred, pred.p1, psi)
    return out


def loop_polyline(rec: RecordAnalysis, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A record's loop (x about its centre, y) over its last settled cycle, as one closed path.

    The samples are put in order of the phase of x, so the path closes on itself wherever the
    cycle started.  One cycle, not all: folded cycles would lay near-coincident vertices side
    by side, a zigzag where the prediction is noisy.
    """
    last = rec.t >= rec.window_s[1] - 1.0 / rec.sine.frequency_hz
    t, x, y = rec.t[last], rec.x[last], y[last]
    order = np.argsort(np.mod(rec.sine.phase_at(t), _TWO_PI), kind="stable")
    return x[order] - rec.sine.offset_m, y[order]
