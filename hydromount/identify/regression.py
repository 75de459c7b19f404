"""Ordinary linear least squares that holds up on ill-conditioned power bases.

The chamber laws of Eqs. (15)–(16) are linear in their coefficients, so their fit is the
paper's "multiple regression": ordinary least squares of y on the columns of a design matrix
A.  Power bases (V, V^(7/6); V^2.5, V^6, V^6.5) make A badly conditioned, so this module never
forms the normal equations AᵀA:

1. every column is scaled to unit 2-norm (A_s = A D⁻¹);
2. A_s = QR by Householder reflections (LAPACK through :func:`numpy.linalg.qr`);
3. b_s = R⁻¹ Qᵀ y, refined by a few steps of iterative refinement of the augmented system
   [I A_s; A_sᵀ 0] [r; b] = [y; 0] (Björck 1967), with the residuals of each step computed in
   twice the working precision by error-free transformations (:mod:`.compensated`; the same
   on every platform, unlike ``numpy.longdouble``), so that the refined b_s is the exact
   least-squares solution of the scaled problem, correctly rounded, whenever c u κ < 1;
4. the covariance is s² (A_sᵀA_s)⁻¹ = s² R⁻¹R⁻ᵀ with s² = RSS/(n − p), unscaled to D⁻¹ · D⁻¹.

With ``solver="lmfit"`` (the default) the fit is also run by lmfit (MINPACK ``leastsq`` with the
analytic Jacobian A_s) in the scaled coordinates, started at the QR solution: lmfit's own
result is kept, and its covariance (the same s² (JᵀJ)⁻¹, lmfit's default ``scale_covar``) gives
the standard errors.  The coefficients are the refined QR solution either way, so any OLS on the
same data reproduces them.

On the NIST StRD polynomial problems (Filip, degree 10; Pontius; Wampler1–5) the coefficients
and standard errors agree with the certified values to 7 or more significant digits
(``tests/identify/test_regression_nist.py``).

References
----------
Å. Björck, "Iterative refinement of linear least squares solutions I", BIT 7 (1967) 257–278.
NIST Statistical Reference Datasets, Linear Least Squares Regression,
https://www.itl.nist.gov/div898/strd/lls/lls.shtml
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .compensated import residual, transposed_product

__all__ = ["SOLVERS", "LinearFit", "RankDeficient", "linear_least_squares"]

#: ``lmfit``: standard errors from lmfit's covariance; ``qr``: from R alone (no lmfit import).
SOLVERS = ("lmfit", "qr")

#: A scaled design whose smallest singular value is below this fraction of the largest is
#: treated as rank deficient (the columns are linearly dependent on these data).
_RANK_RTOL = 1e-13


class RankDeficient(ValueError):
    """The design matrix has (numerically) dependent columns; the message says which."""


@dataclass
class LinearFit:
    """Result of :func:`linear_least_squares`.

    Attributes
    ----------
    coefficients : numpy.ndarray
        b of y ≈ A b.
    stderr : numpy.ndarray
        Standard errors sqrt(diag(cov)).
    covariance : numpy.ndarray
        s² (AᵀA)⁻¹, s² = RSS/(n − p).
    residuals : numpy.ndarray
        y − A b.
    rss : float
        Residual sum of squares.
    dof : int
        n − p.
    condition_scaled : float
        2-norm condition number of the column-scaled design.
    solver : str
        ``lmfit`` or ``qr``.
    solver_result : lmfit.minimizer.MinimizerResult or None
        lmfit's own result (scaled coordinates ``b0``, ``b1``, … = coefficient × column norm).
    column_norms : numpy.ndarray
        The column scales D.
    """

    coefficients: NDArray[np.float64]
    stderr: NDArray[np.float64]
    covariance: NDArray[np.float64]
    residuals: NDArray[np.float64]
    rss: float
    dof: int
    condition_scaled: float
    solver: str
    solver_result: Any
    column_norms: NDArray[np.float64]

    @property
    def rms_residual(self) -> float:
        """sqrt(RSS / n), in the units of y."""
        return float(np.sqrt(self.rss / len(self.residuals)))

    @property
    def residual_std(self) -> float:
        """s = sqrt(RSS / (n − p)), in the units of y."""
        return float(np.sqrt(self.rss / self.dof)) if self.dof > 0 else float("nan")

    def confidence_intervals(self, level: float) -> NDArray[np.float64]:
        """Two-sided t-based intervals b ± t_{(1+level)/2, n−p} · stderr, shape (p, 2).

        Exact for the linear model with independent normal errors of equal variance.
        """
        from scipy.stats import t as student_t

        if not 0.0 < level < 1.0:
            raise ValueError(f"confidence level {level!r} must be between 0 and 1")
        q = float(student_t.ppf(0.5 + level / 2.0, self.dof))
        return np.column_stack(
            [self.coefficients - q * self.stderr, self.coefficients + q * self.stderr]
        )


_REFINED = 2.0**-53  # a refinement step below half an ulp of every coefficient: stop


def _solve_upper(r: NDArray, b: NDArray) -> NDArray:
    """Back substitution R x = b for upper-triangular R (b may be a matrix)."""
    n = r.shape[0]
    x = np.array(b, dtype=float, copy=True)
    for i in range(n - 1, -1, -1):
        x[i] = (x[i] - r[i, i + 1 :] @ x[i + 1 :]) / r[i, i]
    return x


def _solve_lower_t(r: NDArray, b: NDArray) -> NDArray:
    """Forward substitution Rᵀ x = b for upper-triangular R."""
    n = r.shape[0]
    x = np.array(b, dtype=float, copy=True)
    for i in range(n):
        x[i] = (x[i] - r[:i, i] @ x[:i]) / r[i, i]
    return x


def linear_least_squares(
    design: ArrayLike,
    y: ArrayLike,
    names: Sequence[str] | None = None,
    solver: str = "lmfit",
    refine_steps: int = 3,
    weights: ArrayLike | None = None,
) -> LinearFit:
    """Ordinary least squares y ≈ A b by scaled Householder QR with iterative refinement.

    Parameters
    ----------
    design : array_like, shape (n, p)
        The design matrix A.
    y : array_like, shape (n,)
        The observations.
    names : sequence of str, optional
        Column names, used in the error for dependent columns.
    solver : {"lmfit", "qr"}
        Where the standard errors come from (see the module notes); the coefficients are the
        same.
    refine_steps : int
        Steps of iterative refinement of the augmented system.
    weights : array_like, shape (n,), optional
        Residual weights w: minimizes ‖w (y − A b)‖² (rows of A and y scaled by w).  ``rss``
        and the covariance are then those of the weighted problem; ``residuals`` stay y − A b.

    Returns
    -------
    LinearFit

    Raises
    ------
    ValueError
        If n ≤ p, the arrays do not fit together or hold non-finite values.
    RankDeficient
        If the columns are linearly dependent on these data.
    """
    a = np.asarray(design, dtype=float)
    yv = np.asarray(y, dtype=float)
    if a.ndim != 2 or yv.shape != (a.shape[0],):
        raise ValueError(f"design {a.shape} and y {yv.shape} do not fit together")
    if weights is not None:
        w = np.asarray(weights, dtype=float)
        if w.shape != yv.shape or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError("weights must be positive and finite, one per observation")
        fit = linear_least_squares(a * w[:, None], yv * w, names, solver, refine_steps)
        fit.residuals = yv - a @ fit.coefficients
        return fit
    n, p = a.shape
    if n <= p:
        raise ValueError(f"{n} observations for {p} coefficients: need more than {p}")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(yv))):
        raise ValueError("design and observations must be finite")
    if solver not in SOLVERS:
        raise ValueError(f"solver {solver!r}: expected one of {', '.join(SOLVERS)}")
    names = list(names) if names is not None else [f"column {j}" for j in range(p)]

    norms = np.linalg.norm(a, axis=0)
    zero = np.flatnonzero(norms == 0.0)
    if zero.size:
        raise RankDeficient(f"{names[zero[0]]} is zero on every row")
    a_s = a / norms
    sv = np.linalg.svd(a_s, compute_uv=False)
    if sv[-1] <= _RANK_RTOL * sv[0]:
        raise RankDeficient(
            f"the columns {', '.join(names)} are linearly dependent on these data "
            f"(condition number of the scaled design {sv[0] / max(sv[-1], 1e-300):.3g})"
        )
    q, r = np.linalg.qr(a_s)  # Householder (LAPACK geqrf/orgqr), thin Q
    b = _solve_upper(r, q.T @ yv)
    res = yv - a_s @ b
    # Iterative refinement of the augmented system, residuals in twice the working precision.
    for _ in range(refine_steps):
        f = residual(yv, res, a_s, b)
        g = -transposed_product(a_s, res)
        u = _solve_lower_t(r, g)
        qf = q.T @ f
        step = _solve_upper(r, qf - u)
        b = b + step
        res = res + q @ u + f - q @ qf
        # Stop when the next step could not change b: refinement contracts the error by
        # about c u κ per step (u = 2^-53; Björck, Numerical Methods for Least Squares
        # Problems, sec. 2.9), so the next correction is below an ulp once |step| · c u κ is.
        # On a tall, thin, well-conditioned design (a 1M-row compliance test: κ ≈ 40) that is
        # after the first step, each step costing 2 n p compensated products.
        rate = min(1.0, p * np.sqrt(n) * _REFINED * float(sv[0] / sv[-1]))
        if np.all(np.abs(step) * max(rate, _REFINED) <= _REFINED * np.abs(b)):
            break
    res = residual(yv, np.zeros_like(yv), a_s, b)
    rss = float(res @ res)
    dof = n - p
    r_inv = _solve_upper(r, np.eye(p))
    cov_s = (rss / dof) * (r_inv @ r_inv.T)

    result = None
    if solver == "lmfit":
        cov_s, result = _lmfit_covariance(a_s, yv, b, cov_s)
    scale = np.outer(norms, norms)
    cov = cov_s / scale
    return LinearFit(
        coefficients=b / norms,
        stderr=np.sqrt(np.diag(cov)),
        covariance=cov,
        residuals=res,
        rss=rss,
        dof=dof,
        condition_scaled=float(sv[0] / sv[-1]),
        solver=solver,
        solver_result=result,
        column_norms=norms,
    )


def _lmfit_covariance(a_s: NDArray, y: NDArray, b: NDArray, cov_qr: NDArray):
    """Run lmfit on the scaled problem from the QR solution; its covariance and result.

    lmfit (MINPACK ``leastsq``) returns s² (JᵀJ)⁻¹ with J = A_s; when it gives none (it could
    not invert JᵀJ) the QR covariance is kept and the result says so in ``message``.
    """
    import lmfit

    p = len(b)
    params = lmfit.Parameters()
    for j in range(p):
        params.add(f"b{j}", value=float(b[j]))

    def residual(pars):
        v = np.fromiter((pars[f"b{j}"].value for j in range(p)), float, p)
        return a_s @ v - y

    def jacobian(_pars):
        return a_s

    out = lmfit.minimize(residual, params, method="leastsq", Dfun=jacobian)
    if out.covar is None:
        out.message = f"{out.message}; lmfit gave no covariance, s²(R^T R)^-1 from QR used"
        return cov_qr, out
    return np.asarray(out.covar, dtype=float), out
