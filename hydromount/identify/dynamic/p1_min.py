"""One parameter from one measured number: the entry that makes the predicted min p1 match.

The paper reports one pressure figure, the minimum of p1 at 15 Hz and 0.5 mm (56.5 kPa,
section 5.4, Fig. 8), not a time history.  :func:`match_p1_min` finds the value of one free
entry (``upper_chamber.trapped_air_cc``, ``upper_chamber.gas.bunsen_coefficient`` …) for which
the steady state's min p1 equals it, by Brent's method on a bracket, and its standard error from
the measurement's σ and the slope d(min p1)/d(value) at the root (first-order propagation; the
other entries held fixed).  For several records or signals, use :func:`~.fit.fit_dynamic`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

from ...errors import InputError
from ...params import MountParams
from ...simulate import steady_state
from .names import unit_of

__all__ = ["P1MinMatch", "match_p1_min"]


@dataclass(frozen=True)
class P1MinMatch:
    """The matched entry: ``value`` and ``stderr`` in the key's unit; ``slope_kPa`` is
    d(min p1)/d(value) [kPa per unit]; ``evaluations`` steady states were run."""

    name: str
    value: float
    stderr: float
    target_kPa: float
    sigma_kPa: float
    slope_kPa: float
    frequency_Hz: float
    amplitude_mm: float
    evaluations: int
    params: MountParams

    def to_dict(self) -> dict:
        return {
            "name": self.name, "value": self.value, "stderr": self.stderr,
            "unit": unit_of(self.name), "target_kPa": self.target_kPa,
            "sigma_kPa": self.sigma_kPa, "slope_kPa_per_unit": self.slope_kPa,
            "frequency_Hz": self.frequency_Hz, "amplitude_mm": self.amplitude_mm,
            "evaluations": self.evaluations,
        }  # fmt: skip

    def summary(self) -> str:
        return (
            f"{self.name} = {self.value:.5g} ± {self.stderr:.2g} {unit_of(self.name)} gives min "
            f"p1 = {self.target_kPa:g} ± {self.sigma_kPa:g} kPa at {self.frequency_Hz:g} Hz, "
            f"X = {self.amplitude_mm:g} mm (slope {self.slope_kPa:.4g} kPa per "
            f"{unit_of(self.name)}; {self.evaluations} steady states)"
        )


def match_p1_min(
    params: MountParams,
    name: str,
    target_pa: float,
    frequency_hz: float,
    amplitude_m: float,
    bracket: tuple[float, float],
    *,
    sigma_pa: float = 0.5e3,
    rtol: float = 1e-4,
) -> P1MinMatch:
    """The value of entry ``name`` in ``bracket`` for which min p1 = ``target_pa``.

    Parameters
    ----------
    params : MountParams
        The other entries stay as they are.
    name : str
        Dotted name of the entry (its key's unit).
    target_pa : float
        The measured minimum of p1, absolute [Pa].
    frequency_hz, amplitude_m : float
        The test [Hz], [m].
    bracket : (float, float)
        Values of the entry between which min p1 crosses the target.
    sigma_pa : float, optional
        Standard uncertainty of the measured minimum, default 0.5 kPa (read off a figure) [Pa].
    rtol : float, optional
        Relative tolerance on the value [-].

    Raises
    ------
    InputError
        If min p1 does not cross the target on the bracket (both ends are given).
    """
    count = 0

    def p1_min(value: float) -> float:
        nonlocal count
        count += 1
        trial = params.with_values({name: value})
        return steady_state(trial, frequency_hz, amplitude_m).p1_min_pa

    lo, hi = (float(v) for v in bracket)
    f_lo, f_hi = p1_min(lo) - target_pa, p1_min(hi) - target_pa
    if f_lo * f_hi > 0:
        raise InputError(
            f"min p1 is {(f_lo + target_pa) / 1e3:.4g} and {(f_hi + target_pa) / 1e3:.4g} kPa at "
            f"{lo:g} and {hi:g}: the bracket does not contain {target_pa / 1e3:g} kPa",
            key=name,
        )
    root = float(brentq(lambda v: p1_min(v) - target_pa, lo, hi, rtol=rtol, xtol=1e-12))
    h = 1e-3 * abs(root) if root else 1e-6
    slope = (p1_min(root + h) - p1_min(root - h)) / (2 * h)
    stderr = sigma_pa / abs(slope) if slope else math.inf
    return P1MinMatch(
        name, root, stderr, target_pa / 1e3, sigma_pa / 1e3, slope / 1e3, float(frequency_hz),
        amplitude_m * 1e3, count, params.with_values({name: root}),
    )  # fmt: skip
