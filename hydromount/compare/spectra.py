"""Compare measured dynamic-stiffness spectra K(ω, X), φ_K(ω, X) with predicted ones (Figs. 9–10).

Points are matched by amplitude first: a predicted amplitude matches a measured one within
``AMPLITUDE_RTOL`` (0.1 %, far tighter than a rig holds X, so nominal amplitudes written with
different digits still match and different test amplitudes never do).  At a matched amplitude a
measured frequency is taken from the prediction where the predicted grid has it (within 10⁻⁹
relative), and otherwise linearly interpolated in frequency between the two neighbouring
predicted points (K and φ_K separately; φ_K unwrapped first).  A measured point at an amplitude
the prediction lacks, or outside the predicted frequency range, is never extrapolated: it is an
error naming the points, or, with ``allow_partial``, left out, counted and reported with its
reason (so that the worst error is never read off a few common points without saying so).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..datasets.sweepfile import SweepData
from ..errors import InputError
from .scores import finite_or_none

__all__ = ["AMPLITUDE_RTOL", "SpectraResult", "compare_spectra"]

#: Relative tolerance within which two amplitudes are the same test amplitude [-].
AMPLITUDE_RTOL = 1e-3
_FREQ_RTOL = 1e-9


def _predicted_at(pf, pk, pphi, f):
    """(K, φ, interpolated) of the prediction at frequency f, or None outside its range."""
    order = np.argsort(pf, kind="stable")
    pf, pk, pphi = pf[order], pk[order], np.unwrap(pphi[order])
    hit = np.flatnonzero(np.abs(pf - f) <= _FREQ_RTOL * f)
    if hit.size:
        return float(pk[hit[0]]), float(pphi[hit[0]]), False
    if len(pf) < 2 or f < pf[0] or f > pf[-1]:
        return None
    return float(np.interp(f, pf, pk)), float(np.interp(f, pf, pphi)), True


@dataclass
class SpectraResult:
    """Per-point errors of a predicted K, φ_K spectrum against a measured one.

    Attributes
    ----------
    measured, predicted : SweepData
        The two spectra (SI inside).
    points : list of dict
        One per compared measured point (keys as in ``to_dict()["points"]``).
    left_out : list of dict
        Measured points not compared: ``{frequency_hz, amplitude_mm, reason}``.
    """

    measured: SweepData
    predicted: SweepData
    points: list[dict[str, Any]] = field(default_factory=list)
    left_out: list[dict[str, Any]] = field(default_factory=list)

    def __repr__(self) -> str:
        from .._frames import short_repr

        keys = ("K_error_percent", "phi_error_deg")  # the worst points' errors
        d = {k: v for k, v in self.to_dict().items() if k in keys} if self.points else {}
        return short_repr(self, points=len(self.points), left_out=len(self.left_out), **d)

    def to_pandas(self):
        """One row per compared point (``frequency [Hz]``, ``amplitude [mm]``, errors ...)."""
        from .._frames import bracketed, frame

        keys = list(self.points[0]) if self.points else []
        return frame({bracketed(k): [p[k] for p in self.points] for k in keys})

    def _worst(self, key: str) -> dict[str, Any]:
        p = max(self.points, key=lambda q: abs(q[key]))
        return {"frequency_hz": p["frequency_hz"], "amplitude_mm": p["amplitude_mm"]}

    def to_dict(self) -> dict[str, Any]:
        """The ``compare --json`` object of a spectra pair.

        ``K_error_percent`` and ``phi_error_deg`` are the worst (largest in magnitude, with
        sign) over the points, so a report's thresholds read the same keys as for a time
        history; ``*_rms_*`` are the rms over the points; ``points`` lists every point.
        """
        k = np.array([p["K_error_percent"] for p in self.points])
        ph = np.array([p["phi_error_deg"] for p in self.points])
        return {
            "K_error_percent": finite_or_none(k[np.argmax(np.abs(k))]),
            "phi_error_deg": finite_or_none(ph[np.argmax(np.abs(ph))]),
            "K_error_rms_percent": finite_or_none(np.sqrt(np.mean(k**2))),
            "phi_error_rms_deg": finite_or_none(np.sqrt(np.mean(ph**2))),
            "worst_K_error_at": self._worst("K_error_percent"),
            "worst_phi_error_at": self._worst("phi_error_deg"),
            "points_compared": len(self.points),
            "points_interpolated": sum(p["interpolated"] for p in self.points),
            "points": list(self.points),
            "points_left_out": list(self.left_out),
            "measured": {
                "file": self.measured.path,
                "rows_left_out": [r.to_dict() for r in self.measured.rows_left_out],
            },
            "predicted": {
                "file": self.predicted.path,
                "rows_left_out": [r.to_dict() for r in self.predicted.rows_left_out],
            },
        }

    def summary(self) -> str:
        """A plain-text table with units: every point, then the worst and rms errors."""
        from .text import spectra_table

        return spectra_table(self.to_dict())

    def plot(self, path: Any = None):
        """Draw K and φ_K against frequency, measured and predicted, per amplitude (Figs. 9–10).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from .plot import plot_spectra

        return plot_spectra(self, path)


def compare_spectra(
    measured: SweepData, predicted: SweepData, allow_partial: bool = False
) -> SpectraResult:
    """Errors of predicted K and φ_K at each measured (frequency, amplitude) point.

    Parameters
    ----------
    measured : SweepData
        Measured spectrum: ``frequency`` [Hz], ``amplitude`` [m], ``K`` [N/m], ``phi_K`` [rad].
    predicted : SweepData
        Predicted spectrum, on the same or another frequency grid (module docstring).
    allow_partial : bool, optional
        Score the measured points the prediction covers and leave the others out, listed in
        ``points_left_out`` (default False: any measured point the prediction does not cover
        is an error).

    Returns
    -------
    SpectraResult
        Per point: K error 100 (K_pred − K_meas)/K_meas [%] and φ_K error φ_pred − φ_meas [deg].

    Raises
    ------
    InputError
        If no measured point can be compared (naming both files and the amplitudes), or, unless
        ``allow_partial``, if any measured point cannot (naming how many and the first).
    """
    mv, pv = measured.values, predicted.values
    out = SpectraResult(measured, predicted)
    for f, a, k, phi in zip(mv["frequency"], mv["amplitude"], mv["K"], mv["phi_K"], strict=True):
        where = {"frequency_hz": float(f), "amplitude_mm": float(a * 1e3)}
        same = np.abs(pv["amplitude"] - a) <= AMPLITUDE_RTOL * abs(a)
        if not same.any():
            out.left_out.append({**where, "reason": "no predicted point at this amplitude"})
            continue
        got = _predicted_at(pv["frequency"][same], pv["K"][same], pv["phi_K"][same], f)
        if got is None:
            out.left_out.append(
                {**where, "reason": "outside the predicted frequency range at this amplitude"}
            )
            continue
        kp, phip, interp = got
        if k == 0:
            out.left_out.append({**where, "reason": "measured K is 0"})
            continue
        out.points.append(
            {
                **where,
                "K_measured_N_per_mm": float(k * 1e-3),
                "K_predicted_N_per_mm": kp * 1e-3,
                "K_error_percent": 100.0 * (kp - k) / k,
                "phi_K_measured_deg": float(np.degrees(phi)),
                "phi_K_predicted_deg": float(np.degrees(phip)),
                "phi_error_deg": float(np.degrees(np.angle(np.exp(1j * (phip - phi))))),
                "interpolated": interp,
            }
        )
    if not out.points:
        amps_m = sorted({round(float(a) * 1e3, 6) for a in mv["amplitude"]})
        amps_p = sorted({round(float(a) * 1e3, 6) for a in pv["amplitude"]})
        raise InputError(
            f"no measured point can be compared with the prediction {predicted.path}: "
            f"measured amplitudes {amps_m} mm, predicted {amps_p} mm "
            f"({out.left_out[0]['reason'] if out.left_out else 'no points'})",
            file=measured.path,
        )
    if out.left_out and not allow_partial:
        first = out.left_out[0]
        raise InputError(
            f"{len(out.left_out)} of {len(mv['frequency'])} measured points cannot be compared "
            f"with the prediction {predicted.path} (the first: {first['frequency_hz']:g} Hz, "
            f"{first['amplitude_mm']:g} mm, {first['reason']}); predict on the measured grid, "
            "or give --allow-partial to score the others and count these",
            file=measured.path,
        )
    return out
