"""Design tuning: the design values (bounded) that make the mount meet its targets.

``tune(params, free, targets)`` solves the bounded least-squares problem

    min Σ_i ((t_i(p) − t_i*) / |t_i*|)²   over the free dotted names p, lo ≤ p ≤ hi

with lmfit (``least_squares``, trust-region reflective), where t_i are the targets of
:mod:`.targets` (relative residuals, so a frequency in Hz and an angle in degrees weigh alike).
Then it reports how well each target is met and the sensitivity matrix ∂t_i/∂p_j at the
solution (central differences), with the elasticities (∂t_i/∂p_j)(p_j/t_i): the % change of
a target per % change of a design value.  Kim & Singh's closing remark (section 5.5, Fig. 10:
"as l_i becomes shorter ... f̂_φ is increased and φ̂_K becomes smaller ... l_i may be varied to
tune the engine mounting system") is the first example in docs/study.md.
"""

from __future__ import annotations

import dataclasses
import time
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from datetime import datetime, timezone
from typing import Any

import numpy as np

from ..errors import InputError, RangeWarning
from ..params import MountParams
from .targets import Target, evaluate_targets

__all__ = ["TuneResult", "default_tune_bounds", "tune"]

#: Default bounds of a free value: this factor below and above its start.
DEFAULT_SPAN = 5.0
#: Relative finite-difference step of the fit's Jacobian (the targets are smooth to ~1e-6).
DIFF_STEP = 1e-3
#: Relative step of the reported sensitivity matrix (central differences).
SENS_STEP = 1e-2
#: Above this condition number of the elasticity matrix, the summary says the targets are
#: not independent in the free names.
ILL_CONDITIONED = 100.0


def default_tune_bounds(start: float) -> tuple[float, float]:
    """[start/5, 5·start] for a positive start (mirrored for a negative one)."""
    if start == 0:
        raise InputError("starts at 0: give its range with --bounds NAME=LO:HI")
    lo, hi = sorted((start / DEFAULT_SPAN, start * DEFAULT_SPAN))
    return lo, hi


@dataclass
class TuneResult:
    """The tuned design: values, targets met, sensitivities."""

    params: MountParams
    free: list[str]
    start: np.ndarray
    values: np.ndarray
    bounds: list[tuple[float, float]]
    targets: list[Target]
    achieved: np.ndarray
    sensitivity: np.ndarray  # (n_targets, n_free), target unit per design unit
    amplitude_m: float
    evaluations: int
    seconds: float
    success: bool
    message: str
    tolerance_percent: float

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(self, free=list(self.free), values=tuple(map(float, self.values)),
                          met=list(self.met), evaluations=self.evaluations)  # fmt: skip

    def to_pandas(self):
        """One row per target: ``target``, ``wanted``, ``achieved``, ``unit``,
        ``error [%]``, ``met``."""
        from .._frames import frame

        return frame({
            "target": [t.name for t in self.targets],
            "wanted": [t.value for t in self.targets],
            "achieved": list(map(float, self.achieved)),
            "unit": [t.unit for t in self.targets],
            "error [%]": list(map(float, self.errors_percent)),
            "met": list(self.met),
        })  # fmt: skip

    @property
    def errors(self) -> np.ndarray:
        return self.achieved - np.array([t.value for t in self.targets])

    @property
    def errors_percent(self) -> np.ndarray:
        want = np.array([t.value for t in self.targets])
        return np.where(want != 0, 100 * self.errors / np.abs(np.where(want == 0, 1, want)),
                        np.nan)  # fmt: skip

    @property
    def met(self) -> list[bool]:
        return [bool(abs(e) <= self.tolerance_percent) for e in self.errors_percent]

    @property
    def elasticity(self) -> np.ndarray:
        return self.sensitivity * self.values[None, :] / self.achieved[:, None]

    @property
    def condition(self) -> float | None:
        """Condition number of the elasticity matrix (None when it is not finite): large means
        the targets cannot be set independently with these free names."""
        c = float(np.linalg.cond(self.elasticity))
        return c if np.isfinite(c) else None

    def to_dict(self) -> dict[str, Any]:
        """The ``tune --json`` object."""
        return {
            "parameters": {
                n: {"start": float(s), "value": float(v), "low": lo, "high": hi,
                    "at_bound": _at_bound(v, lo, hi)}
                for n, s, v, (lo, hi) in zip(self.free, self.start, self.values, self.bounds,
                                              strict=True)
            },
            "targets": {
                t.name: {"target": t.value, "achieved": float(a), "unit": t.unit,
                         "error": float(e), "error_percent": float(p), "met": m}
                for t, a, e, p, m in zip(self.targets, self.achieved, self.errors,
                                         self.errors_percent, self.met, strict=True)
            },
            "sensitivity": {t.name: dict(zip(self.free, map(float, row), strict=True))
                            for t, row in zip(self.targets, self.sensitivity, strict=True)},
            "elasticity": {t.name: dict(zip(self.free, map(float, row), strict=True))
                           for t, row in zip(self.targets, self.elasticity, strict=True)},
            "elasticity_condition": self.condition,
            "amplitude_mm": self.amplitude_m * 1e3,
            "tolerance_percent": self.tolerance_percent,
            "evaluations": self.evaluations,
            "seconds": self.seconds,
            "success": self.success,
            "message": self.message,
        }  # fmt: skip

    def summary(self) -> str:
        w = max(len(n) for n in self.free)
        lines = [f"tune of {self.params.name or 'mount'} at X = {self.amplitude_m * 1e3:g} mm: "
                 f"{self.evaluations} evaluations in {self.seconds:.1f} s ({self.message})",
                 "design values:"]  # fmt: skip
        for n, s, v, (lo, hi) in zip(self.free, self.start, self.values, self.bounds, strict=True):
            edge = "  AT A BOUND (widen it with --bounds)" if _at_bound(v, lo, hi) else ""
            lines.append(f"  {n:<{w}}  {s:>10.5g} -> {v:<10.5g} [{lo:.4g}, {hi:.4g}]{edge}")
        tw = max(len(t.name) for t in self.targets)
        lines.append("targets:")
        for t, a, e, p, m in zip(self.targets, self.achieved, self.errors, self.errors_percent,
                                 self.met, strict=True):  # fmt: skip
            lines.append(
                f"  {t.name:<{tw}}  wanted {t.value:>9.5g} {t.unit:<4}  got "
                f"{a:>9.5g}  error {e:+.3g} ({p:+.3f} %)  "
                f"{'met' if m else 'NOT MET'} (±{self.tolerance_percent:g} %)"
            )
        lines.append("sensitivity ∂target/∂value (elasticity, % per %):")
        lines.append("  " + " " * tw + "".join(f"  {n.split('.')[-1]:>22}" for n in self.free))
        for t, srow, erow in zip(self.targets, self.sensitivity, self.elasticity, strict=True):
            cells = "".join(f"  {s:>12.4g} ({e:+6.3f})" for s, e in zip(srow, erow, strict=True))
            lines.append(f"  {t.name:<{tw}}{cells}")
        c = self.condition
        if len(self.free) > 1 and len(self.targets) > 1 and (c is None or c > ILL_CONDITIONED):
            lines.append(f"  the elasticities are nearly dependent (condition number "
                         f"{'inf' if c is None else f'{c:.3g}'}): these free names cannot set "
                         "these targets independently")  # fmt: skip
        return "\n".join(lines)

    def tuned_params(self) -> MountParams:
        """The tuned parameter set with a ``[provenance.tune]`` record."""
        prov = dict(self.params.provenance)
        prov["tune"] = {
            "free": list(self.free),
            "start": [float(v) for v in self.start],
            "targets": {t.name: t.value for t in self.targets},
            "achieved": {t.name: float(a) for t, a in zip(self.targets, self.achieved,
                                                           strict=True)},
            "amplitude_mm": self.amplitude_m * 1e3,
            "when": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        }  # fmt: skip
        return dataclasses.replace(self.params, provenance=prov)


def _at_bound(v: float, lo: float, hi: float) -> bool:
    """Within 1e-4 of the range's width of an end (the fit's bound transform never quite
    reaches it)."""
    return bool(min(v - lo, hi - v) <= 1e-4 * (hi - lo))


def _ident(dotted: str) -> str:
    return "p_" + dotted.replace(".", "__")


def tune(
    params: MountParams,
    free: Sequence[str],
    targets: Sequence[Target],
    *,
    amplitude_m: float = 1e-3,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    search_hz: tuple[float, float] = (1.0, 50.0),
    tolerance_percent: float = 1.0,
    max_evaluations: int = 200,
) -> TuneResult:
    """Find the free design values (within bounds) that meet the targets.

    Parameters
    ----------
    params : MountParams
        The design to start from.
    free : sequence of str
        Dotted names to change (``track.paths.0.length_cm``).
    targets : sequence of Target
        From :func:`~hydromount.study.targets.parse_target`.
    amplitude_m : float, optional
        Stroke amplitude X of the targets [m], default 1 mm (the paper's Fig. 10).
    bounds : mapping, optional
        ``{name: (low, high)}``; default [start/5, 5·start].
    search_hz : (float, float), optional
        Frequency range of the peak search [Hz], default the paper's 1–50 Hz.
    tolerance_percent : float, optional
        A target is met when within this percentage of its value (default 1 %).
    max_evaluations : int, optional
        Most target evaluations of the fit.

    Returns
    -------
    TuneResult
    """
    import lmfit

    t0 = time.perf_counter()
    free = [n.strip() for n in free if n.strip()]
    if not free:
        raise InputError("no free design value given (--free NAME[,NAME...])")
    if len(set(free)) != len(free):
        raise InputError("a free name is given twice: " + ", ".join(free))
    if not targets:
        raise InputError("no target given (--target NAME=VALUE)")
    bounds = dict(bounds or {})
    unknown = set(bounds) - set(free)
    if unknown:
        raise InputError(f"--bounds names {', '.join(sorted(unknown))}, which is not free")
    start = np.array([params.get(n) for n in free])
    box = []
    for n, s in zip(free, start, strict=True):
        try:
            lo, hi = bounds.get(n) or default_tune_bounds(s)
        except InputError as exc:
            raise InputError(exc.message, key=n) from None
        if not lo <= s <= hi:
            raise InputError(f"start value {s:g} is outside its bounds [{lo:g}, {hi:g}]", key=n)
        box.append((float(lo), float(hi)))
    want = np.array([t.value for t in targets])
    scale = np.where(want != 0, np.abs(want), 1.0)
    count = [0]

    def at(values: np.ndarray) -> np.ndarray:
        count[0] += 1
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RangeWarning)  # trial designs may leave the ranges
            p = params.with_values(dict(zip(free, map(float, values), strict=True)))
            return evaluate_targets(p, list(targets), amplitude_m, search_hz)

    pars = lmfit.Parameters()
    for n, s, (lo, hi) in zip(free, start, box, strict=True):
        pars.add(_ident(n), value=float(s), min=lo, max=hi)

    def residual(p: lmfit.Parameters) -> np.ndarray:
        x = np.array([p[_ident(n)].value for n in free])
        return (at(x) - want) / scale

    fit = lmfit.minimize(residual, pars, method="least_squares", diff_step=DIFF_STEP,
                         max_nfev=max_evaluations, x_scale="jac")  # fmt: skip
    values = np.array([fit.params[_ident(n)].value for n in free])
    achieved = at(values)
    sens = np.empty((len(targets), len(free)))
    for j in range(len(free)):
        lo, hi = box[j]
        h = SENS_STEP * (abs(values[j]) or (hi - lo))
        up, dn = values.copy(), values.copy()
        up[j], dn[j] = min(values[j] + h, hi), max(values[j] - h, lo)
        sens[:, j] = (at(up) - at(dn)) / (up[j] - dn[j])
    tuned = params.with_values(dict(zip(free, map(float, values), strict=True)))
    message = str(fit.message) if fit.message else ("converged" if fit.success else "stopped")
    return TuneResult(tuned, free, start, values, box, list(targets), achieved, sens,
                      amplitude_m, count[0], time.perf_counter() - t0, bool(fit.success),
                      message.strip().rstrip("."), tolerance_percent)  # fmt: skip
