"""Error bars of a dynamic fit: the Jacobian, the noise per block, the covariance, warnings.

See :mod:`.fit` for the covariance used (a sandwich with the noise given or estimated per block).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ...errors import IdentifiabilityWarning
from .evaluate import Block
from .names import lmfit_name

__all__ = ["CORRELATION_LIMIT", "confidence_intervals", "covariance", "excitation_term",
           "jacobian", "noise_estimates",
           "warn_identifiability"]  # fmt: skip

#: |correlation| above which two parameters are reported as not separately identifiable.
CORRELATION_LIMIT = 0.95
#: Relative finite-difference step of the Jacobian (and of the optimizer, on scaled values).
DIFF_STEP = 1e-3
#: A value within this fraction of its scale from a finite bound is "at the bound".
AT_BOUND = 1e-4

ADVICE = (
    "add tests at other frequencies or amplitudes (e.g. below and above the track resonance, "
    "small and large X), or fix one of them"
)


def jacobian(problem, x: np.ndarray, e0: np.ndarray) -> np.ndarray:
    """Central differences of the raw residuals (one-sided next to a bound) [unit/param].

    ``problem`` is the fit's residual function (``.names``, ``.scales``, ``.bounds``, ``.raw``).
    """
    cols = []
    for j, n in enumerate(problem.names):
        h = DIFF_STEP * max(abs(x[j]), problem.scales[j])
        lo, hi = problem.bounds[n]
        up, down = (
            dict(zip(problem.names, x, strict=True)),
            dict(zip(problem.names, x, strict=True)),
        )
        up[n], down[n] = x[j] + h, x[j] - h
        e_up = problem.raw(up) if x[j] + h <= hi else None
        e_dn = problem.raw(down) if x[j] - h >= lo else None
        if e_up is not None and e_dn is not None and len(e_up) == len(e_dn) == len(e0):
            cols.append((e_up - e_dn) / (2 * h))
        elif e_up is not None and len(e_up) == len(e0):
            cols.append((e_up - e0) / h)
        elif e_dn is not None and len(e_dn) == len(e0):
            cols.append((e0 - e_dn) / h)
        else:
            cols.append(np.full(len(e0), np.nan))
    return np.column_stack(cols)


def noise_estimates(blocks: list[Block], p: int) -> np.ndarray:
    """σ̂_b per block: rms residual with the p degrees of freedom shared out by block size."""
    n = sum(len(b.values) for b in blocks)
    out = []
    for b in blocks:
        dof = max(len(b.values) * (1.0 - p / n), 1.0)
        out.append(math.sqrt(float(b.values @ b.values) / dof))
    return np.array(out)


def excitation_term(params, targets, blocks: list[Block], samples: int, solver) -> list:
    """The errors-in-variables term of each time history: its rows, the derivatives G of the
    predictions with respect to the sine fit's X, ψ, ω, and their variances (see
    :func:`.evaluate.excitation_derivatives`); an error there moves a whole record coherently."""
    from .evaluate import excitation_derivatives
    from .targets import HistoryTarget

    offsets, k = {}, 0
    for b in blocks:
        offsets[(b.label, b.signal)] = (k, k + len(b.values))
        k += len(b.values)
    out = []
    for t in targets:
        if not isinstance(t, HistoryTarget) or t.analysis.sine.residual_rms_m <= 0:
            continue
        cols, var = excitation_derivatives(params, t, samples, **solver)
        for q, v in var.items():
            g = np.zeros(k)
            for sig in ("F_T", "p1"):
                if f"{sig}:{q}" in cols and (t.label, sig) in offsets:
                    lo, hi = offsets[(t.label, sig)]
                    g[lo:hi] = cols[f"{sig}:{q}"]
            out.append((g, v))
    return out


def covariance(J, w_elem, s_elem, extra=()):
    """Sandwich covariance (module docstring); None where J is singular or not finite.

    ``extra``: (g, v) pairs of coherent error terms (residual change g per unit of a nuisance
    quantity of variance v, uncorrelated with the sample noise): M += Jᵀ A g v gᵀ A J."""
    if not np.all(np.isfinite(J)):
        return None
    a = 1.0 / w_elem**2
    H = J.T @ (J * a[:, None])
    M = J.T @ (J * (a**2 * s_elem**2)[:, None])
    for g, v in extra:
        u = J.T @ (a * g)
        M = M + v * np.outer(u, u)
    d = np.sqrt(np.diag(H))
    if not np.all(d > 0):
        return None
    Hn = H / np.outer(d, d)
    if np.linalg.cond(Hn) > 1e14:
        return None
    Hi = np.linalg.inv(Hn) / np.outer(d, d)
    return Hi @ M @ Hi


def warn_identifiability(names, values, stderr, corr, bounds, scales) -> list[str]:
    msgs = []
    for j, n in enumerate(names):
        lo, hi = bounds[n]
        tol = AT_BOUND * scales[j]
        if (math.isfinite(lo) and values[j] - lo <= tol) or (
            math.isfinite(hi) and hi - values[j] <= tol
        ):
            msgs.append(
                f"{n} = {values[j]:.6g} ended at its bound [{lo:g}, {hi:g}]: the data pull it "
                f"beyond, or cannot determine it; {ADVICE}"
            )
        if stderr[j] is None:
            msgs.append(f"{n}: no error bar (the data do not determine it); {ADVICE}")
        elif values[j] != 0 and stderr[j] > abs(values[j]):
            msgs.append(
                f"{n} = {values[j]:.6g} ± {stderr[j]:.3g}: the error bar exceeds the value "
                f"(the data hardly determine it); {ADVICE}"
            )
    if corr is not None:
        for i in range(len(names)):
            for j in range(i + 1, len(names)):
                if abs(corr[i, j]) > CORRELATION_LIMIT:
                    msgs.append(
                        f"{names[i]} and {names[j]} are correlated {corr[i, j]:+.3f} "
                        f"(|r| > {CORRELATION_LIMIT}): the data determine a combination, not "
                        f"each; {ADVICE}"
                    )
    for m in msgs:
        warnings.warn(m, IdentifiabilityWarning, stacklevel=3)
    return msgs


def _one_parameter(problem, name: str, x: float, se: float) -> dict[str, list[float]] | None:
    """1σ, 2σ intervals of a single free parameter by the same F-test as lmfit.conf_interval
    (which needs two or more): the χ² profile is χ² itself; roots by brentq.  An interval
    that reaches a bound of the parameter ends at the bound."""
    from scipy.optimize import brentq
    from scipy.special import erf
    from scipy.stats import f as f_dist

    def chi2(v):
        e = problem.raw({name: v})
        return math.inf if e is None else float(np.sum((e / problem.weights) ** 2))

    best = chi2(x)
    n = len(problem.weights)
    lo_b, hi_b = problem.bounds[name]
    out = {}
    for s in (1, 2):
        prob = float(erf(s / math.sqrt(2.0)))

        def g(v, prob=prob):
            c = chi2(v)
            return (f_dist.cdf((c / best - 1.0) * (n - 1), 1, n - 1) if math.isfinite(c)
                    else 1.0) - prob  # fmt: skip

        ends = []
        for sign in (-1.0, 1.0):
            step, end = se, None
            for _ in range(8):
                v = x + sign * 2 * s * step
                v = min(max(v, lo_b), hi_b)
                if g(v) > 0:
                    end = brentq(g, min(x, v), max(x, v), xtol=1e-4 * se)
                    break
                if v in (lo_b, hi_b):  # the interval reaches the bound: it ends there
                    end = v
                    break
                step *= 2
            if end is None:
                return None
            ends.append(float(end))
        out[f"{s}sigma"] = ends
    return out


def confidence_intervals(
    mini, res, names, scales, stderr, problem=None
) -> dict[str, dict[str, list[float]]] | None:
    """1σ and 2σ intervals by lmfit.conf_interval (by the same F-test on χ² itself for a
    single free parameter), in the parameters' units."""
    import lmfit

    if len(names) == 1 and problem is not None:
        x = res.params[lmfit_name(names[0])].value * scales[0]
        one = _one_parameter(problem, names[0], x, stderr[0])
        if one is None:
            warnings.warn(
                f"confidence interval of {names[0]} not found within 2^8 standard errors",
                IdentifiabilityWarning,
                stacklevel=3,
            )
            return None
        return {names[0]: one}

    for n, s, se in zip(names, scales, stderr, strict=True):
        res.params[lmfit_name(n)].stderr = se / s
    try:
        ci = lmfit.conf_interval(mini, res, sigmas=[1, 2])
    except (ValueError, RuntimeError, lmfit.minimizer.MinimizerException) as exc:
        warnings.warn(
            f"confidence intervals failed ({exc}); the standard errors stand",
            IdentifiabilityWarning,
            stacklevel=3,
        )
        return None
    out = {}
    for n, s in zip(names, scales, strict=True):
        vals = [float(v) * s for _p, v in ci[lmfit_name(n)]]  # lower 2σ, 1σ, best, upper 1σ, 2σ
        out[n] = {
            "1sigma": [vals[1], vals[3]],
            "2sigma": [vals[0], vals[4]],
        }
    return out
