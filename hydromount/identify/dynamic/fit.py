"""``fit_dynamic``: fit free entries of a parameter set to measured time histories and spectra.

The fit
-------
1. Each measured record is analysed once (:mod:`.targets`); an evaluation only simulates
   (:mod:`.evaluate`).
2. Weighted least squares by lmfit (``method="least_squares"``, scipy's trust-region
   reflective solver with native bounds) over the free parameters, each scaled by its start
   value (or 1 where it starts at 0) so that the finite-difference steps (``diff_step``
   1e-3, relative) suit a 0.025 cc volume and a 2e5 N/m stiffness alike.
3. Weights: each block of residuals (one signal of one test, :class:`~.evaluate.Block`) is
   divided by its given noise level σ (``noise``), else by the measured range of the signal
   (F_T, p1) or by 1 % (K, relative) and 0.5° (φ_K).  Blocks without a given σ are then
   re-weighted by the rms residual they show at that optimum, σ̂_b, and the fit is polished
   from there (a second, short least-squares run): so F_T and p1, time histories and spectra
   count by how well they are measured, not by how many samples they have.
4. Covariance: the sandwich H⁻¹ (Jᵀ W Σ W J) H⁻¹ with H = Jᵀ W J, J the central-difference
   Jacobian of the raw residuals at the optimum, W the final weights (1/w²) and Σ the noise:
   the given σ², else σ̂_b² from the residuals (degrees of freedom shared out over the blocks).
   With weights equal to the noise this is H⁻¹.  lmfit's own covariance, scaled by the
   reduced χ², is not used: it is right only when every block has one common unknown σ.
   The residuals are assumed independent from sample to sample (white sensor noise); a
   systematic model error (correlated residuals) makes the error bars too small — compare
   the after-fit scores with the noise floor (``docs/scores.md``).  The x sensor's noise adds
   a coherent term per record (:func:`.errorbars.excitation_term`): the sine fit's X, phase and
   frequency, at their Cramér–Rao variances, move that record's whole prediction.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from ...datasets.paramfile import load_params
from ...errors import DomainError, InputError
from ...params import MountParams
from .errorbars import (
    CORRELATION_LIMIT,
    DIFF_STEP,
    confidence_intervals,
    covariance,
    excitation_term,
    jacobian,
    noise_estimates,
    warn_identifiability,
)
from .evaluate import FIT_SAMPLES, FIT_SOLVER, Block, blocks_of, predict, scores_of
from .names import (
    check_noise,
    default_bounds,
    lmfit_name,
    scale_of,
    start_value,
    validate_free,
    with_free,
)
from .result import DynamicFit
from .targets import HistoryTarget, SpectrumTarget, load_targets

__all__ = ["CORRELATION_LIMIT", "DEFAULT_SPECTRUM_NOISE", "fit_dynamic"]

#: Default weights of spectrum residuals: K relative [-], φ_K [rad].
DEFAULT_SPECTRUM_NOISE = {"K": 0.01, "phi_K": math.radians(0.5)}
_WALL = 1e3  # residual returned where the parameters leave the model's domain


def _weight(block: Block, target, noise: dict[str, float]) -> tuple[float, bool]:
    """(weight, given): the σ given for this signal, else the default scale of the block."""
    if block.signal in noise:
        return noise[block.signal], True
    if block.signal in DEFAULT_SPECTRUM_NOISE:
        return DEFAULT_SPECTRUM_NOISE[block.signal], False
    meas = target.measured(block.signal)
    rng = float(np.max(meas) - np.min(meas))
    return (rng if rng > 0 else 1.0), False


class _Problem:
    """The residual function of the fit, with its bookkeeping."""

    def __init__(self, params, names, scales, targets, progress):
        self.params, self.names, self.scales = params, names, scales
        self.targets, self.progress = targets, progress
        self.evaluations = 0
        self.samples = FIT_SAMPLES
        self.weights: np.ndarray | None = None
        self.n: int | None = None
        self.best = math.inf
        self.bounds: dict[str, tuple[float, float]] = {}

    def physical(self, u: Sequence[float]) -> dict[str, float]:
        return {n: float(v) * s for n, v, s in zip(self.names, u, self.scales, strict=True)}

    def blocks(self, values: Mapping[str, float]) -> list[Block] | None:
        self.evaluations += 1
        try:
            p = with_free(self.params, values)
            return blocks_of(predict(p, self.targets, samples_per_cycle=self.samples, **FIT_SOLVER))
        except (DomainError, InputError):
            return None

    def raw(self, values: Mapping[str, float]) -> np.ndarray | None:
        b = self.blocks(values)
        return None if b is None else np.concatenate([x.values for x in b])

    def __call__(self, pars) -> np.ndarray:
        u = [pars[lmfit_name(n)].value for n in self.names]
        e = self.raw(self.physical(u))
        if e is None or (self.n is not None and len(e) != self.n):
            return np.full(self.n or 1, _WALL)
        r = e / self.weights
        cost = float(r @ r)
        self.best = min(self.best, cost)
        if self.progress is not None:
            self.progress(self.evaluations, self.best)
        return r


def _lmfit_params(names, starts, scales, bounds):
    import lmfit

    pars = lmfit.Parameters()
    for n, x0, s in zip(names, starts, scales, strict=True):
        lo, hi = bounds[n]
        pars.add(lmfit_name(n), value=x0 / s, min=lo / s, max=hi / s)
    return pars


#: A start on a finite bound is moved this fraction of its scale inside: scipy's trust-region
#: reflective steps scale with the distance to the bound and barely leave it otherwise.
OFF_BOUND = 0.1


def _off_bounds(names, starts, scales, bounds) -> np.ndarray:
    """The optimizer's start: the given one, moved inside where it sits on a bound."""
    out = np.array(starts, float)
    for j, n in enumerate(names):
        lo, hi = bounds[n]
        step = min(OFF_BOUND * scales[j], 0.5 * (hi - lo))
        if out[j] - lo < step:
            out[j] = lo + step
        elif hi - out[j] < step:
            out[j] = hi - step
    return out


def _minimize(problem, pars, max_evaluations):
    import lmfit

    mini = lmfit.Minimizer(problem, pars)
    res = mini.minimize(
        method="least_squares", diff_step=DIFF_STEP, x_scale="jac", max_nfev=max_evaluations
    )
    return mini, res


def fit_dynamic(
    params: MountParams | str,
    measured: Sequence[Any],
    free: Sequence[str],
    bounds: Mapping[str, tuple[float, float]] | None = None,
    noise: Mapping[str, float] | None = None,
    confidence: bool = False,
    progress: Callable[[int, float], None] | None = None,
    *,
    max_evaluations: int = 200,
) -> DynamicFit:
    """Fit free entries of a parameter set to measured time histories and/or spectra.

    Parameters
    ----------
    params : MountParams or str
        The starting parameter set (a file or built-in name is loaded).
    measured : sequence of str, path, TimeHistory or SweepData
        ``timehistory`` CSVs (F_T and, where present, p1) and ``sweep`` CSVs (K, φ_K against
        frequency and amplitude), mixed freely.
    free : sequence of str
        Dotted names of the entries to fit (``upper_chamber.trapped_air_cc`` ...); an unknown
        name is an InputError listing the valid ones.
    bounds : dict of str to (float, float), optional
        (low, high) per free name, in the key's unit; default: see
        :func:`~.names.default_bounds` (volumes positive, damping ≥ 0, ...).
    noise : dict, optional
        Sensor noise σ per signal, SI: ``F_T`` [N], ``p1`` [Pa], ``K`` (relative) [-],
        ``phi_K`` [rad].  Default: estimated from the residuals (module docstring).
    confidence : bool, optional
        Also compute 1σ and 2σ confidence intervals by ``lmfit.conf_interval`` (profile of
        χ² with the other parameters re-fitted, F-test); costs many evaluations.  The profile
        counts the sample noise only, not the x-noise term of the standard errors.
    progress : callable, optional
        Called after each model evaluation with (evaluations, best weighted cost).
    max_evaluations : int, optional
        Model evaluations allowed per least-squares run (default 200).

    Returns
    -------
    DynamicFit

    Warns
    -----
    IdentifiabilityWarning
        By name: a parameter at a bound, without an error bar, or |correlation| > 0.95.
    """
    t_start = time.perf_counter()
    base = load_params(params)
    names = validate_free(base, free)
    noise = check_noise(noise)
    starts = np.array([start_value(base, n) for n in names])
    bnds = {}
    for n, x0 in zip(names, starts, strict=True):
        lo, hi = (bounds or {}).get(n, default_bounds(n, x0))
        if not lo <= x0 <= hi:
            raise InputError(f"start value {x0:g} is outside the bounds [{lo:g}, {hi:g}]", key=n)
        bnds[n] = (float(lo), float(hi))
    unknown = set(bounds or {}) - set(names)
    if unknown:
        raise InputError("bounds given for a parameter that is not free", key=sorted(unknown)[0])
    scales = [scale_of(n, x0, bnds[n]) for n, x0 in zip(names, starts, strict=True)]
    targets = load_targets(measured)

    problem = _Problem(base, names, scales, targets, progress)
    problem.bounds = bnds
    preds0 = predict(base, targets)  # the comparator's prediction, for the scores and the plot
    blocks0 = problem.blocks({})
    problem.n = sum(len(b.values) for b in blocks0)
    wg = [_weight(b, t, noise) for b, t in zip(blocks0, _block_targets(blocks0, targets),
                                                strict=True)]  # fmt: skip
    w_block = np.array([w for w, _g in wg])
    given = np.array([g for _w, g in wg])
    sizes = [len(b.values) for b in blocks0]
    problem.weights = np.repeat(w_block, sizes)

    inner = _off_bounds(names, starts, scales, bnds)
    pars = _lmfit_params(names, inner, scales, bnds)
    mini, res = _minimize(problem, pars, max_evaluations)
    stages = 1
    if not given.all():  # re-weight the blocks by the noise their residuals show, and polish
        x1 = _values(res, names, scales)
        b1 = problem.blocks(dict(zip(names, x1, strict=True)))
        if b1 is not None:
            sig = noise_estimates(b1, len(names))
            w_block = np.where(given, w_block, np.where(sig > 0, sig, w_block))
            problem.weights = np.repeat(w_block, sizes)
            problem.best = math.inf
            mini, res = _minimize(problem, res.params, max_evaluations)
            stages = 2
    x = _values(res, names, scales)
    final = with_free(base, dict(zip(names, x, strict=True)))
    preds1 = predict(final, targets, quiet=False)
    blocks1 = problem.blocks(dict(zip(names, x, strict=True)))
    e0 = np.concatenate([b.values for b in blocks1])
    J = jacobian(problem, x, e0)
    sig1 = noise_estimates(blocks1, len(names))
    s_block = np.where(given, w_block, sig1)
    extra = excitation_term(final, targets, blocks1, problem.samples, FIT_SOLVER)
    cov = covariance(J, problem.weights, np.repeat(s_block, sizes), extra)
    stderr: list[float | None] = [None] * len(names)
    corr = None
    if cov is not None and np.all(np.diag(cov) > 0):
        sd = np.sqrt(np.diag(cov))
        stderr = [float(v) for v in sd]
        corr = cov / np.outer(sd, sd)
    else:
        cov = None
    ci = None
    if confidence and cov is not None:
        ci = confidence_intervals(mini, res, names, scales, stderr, problem)
    msgs = warn_identifiability(names, x, stderr, corr, bnds, scales)
    return DynamicFit(
        start=base,
        fitted=final,
        names=names,
        start_values=starts.tolist(),
        values=x.tolist(),
        stderr=stderr,
        covariance=cov,
        correlation=corr,
        bounds=bnds,
        confidence_intervals=ci,
        targets=targets,
        predictions_before=preds0,
        predictions_after=preds1,
        scores_before=scores_of(preds0),
        scores_after=scores_of(preds1),
        noise=[
            {
                "file": b.label,
                "signal": b.signal,
                "unit": b.unit,
                "points": len(b.values),
                "sigma": float(s),
                "given": bool(g),
                "rms_residual": float(r),
            }
            for b, s, g, r in zip(blocks1, s_block, given, sig1, strict=True)
        ],
        evaluations=problem.evaluations,
        seconds=time.perf_counter() - t_start,
        method=(
            "lmfit least_squares (scipy trust-region reflective, 2-point Jacobian, "
            f"diff_step {DIFF_STEP:g}), {stages} stage(s): range/noise weights"
            + (", then re-weighted by each block's residual rms" if stages == 2 else "")
            + "; covariance: sandwich with central-difference Jacobian"
        ),
        success=bool(res.success),
        message=str(res.message),
        warnings=msgs,
    )


def _values(res, names, scales) -> np.ndarray:
    """The fitted values in the keys' units."""
    return np.array(
        [res.params[lmfit_name(n)].value * s for n, s in zip(names, scales, strict=True)]
    )


def _block_targets(blocks: list[Block], targets) -> list[HistoryTarget | SpectrumTarget]:
    by_label = {t.label: t for t in targets}
    return [by_label[b.label] for b in blocks]
