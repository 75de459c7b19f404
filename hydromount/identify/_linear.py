"""Linear least squares that stays sound on badly scaled columns: scaled columns and QR.

The normal equations square the condition number; here each column of the (weighted) design
matrix is scaled to unit norm and the system is solved through a QR factorization, so the
coefficients and their covariance s² (AᵀA)⁻¹ lose only as many digits as the problem itself
demands.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LinearFit", "linear_lstsq"]


@dataclass(frozen=True)
class LinearFit:
    """The solver result of :func:`linear_lstsq`.

    Attributes
    ----------
    coefficients : numpy.ndarray
        β minimizing ‖w (y − A β)‖².
    covariance : numpy.ndarray
        s² (AᵀWA)⁻¹ with s² = RSS / (n − p), RSS of the weighted residuals.
    residuals : numpy.ndarray
        y − A β (unweighted).
    rss : float
        Weighted residual sum of squares.
    dof : int
        n − p.
    condition_number : float
        Of the column-scaled weighted design matrix (what the solution's accuracy depends on).
    method : str
        ``"scaled columns, QR (numpy.linalg.qr)"``.
    """

    coefficients: np.ndarray
    covariance: np.ndarray
    residuals: np.ndarray
    rss: float
    dof: int
    condition_number: float
    method: str = "scaled columns, QR (numpy.linalg.qr)"

    @property
    def stderr(self) -> np.ndarray:
        """Standard errors sqrt(diag(covariance))."""
        return np.sqrt(np.diag(self.covariance))

    @property
    def success(self) -> bool:
        return True


def linear_lstsq(a: np.ndarray, y: np.ndarray, weights: np.ndarray | None = None) -> LinearFit:
    """Ordinary (or weighted) least squares of ``y`` on the columns of ``a``.

    Parameters
    ----------
    a : numpy.ndarray
        Design matrix, n × p.
    y : numpy.ndarray
        Observations, n.
    weights : numpy.ndarray, optional
        Residual weights w (the residual minimized is w (y − A β)); None for OLS.

    Raises
    ------
    ValueError
        If n ≤ p (no standard errors) or a column is all zero.

    Examples
    --------
    >>> fit = linear_lstsq(np.array([[1.0], [2.0], [3.0]]), np.array([2.0, 4.1, 5.9]))  # Σxy/Σx²
    >>> round(float(fit.coefficients[0]), 4)
    1.9929
    """
    a = np.asarray(a, dtype=float)
    y = np.asarray(y, dtype=float)
    n, p = a.shape
    if n <= p:
        raise ValueError(f"{n} rows for {p} coefficients: need {p + 1} for standard errors")
    w = np.ones(n) if weights is None else np.asarray(weights, dtype=float)
    aw = a * w[:, None]
    yw = y * w
    scale = np.linalg.norm(aw, axis=0)
    if np.any(scale == 0):
        raise ValueError("a column of the design matrix is all zero")
    q, r = np.linalg.qr(aw / scale)
    beta_s = np.linalg.solve(r, q.T @ yw)
    res_w = yw - (aw / scale) @ beta_s
    rss = float(res_w @ res_w)
    dof = n - p
    r_inv = np.linalg.inv(r)
    cov_s = rss / dof * (r_inv @ r_inv.T)
    beta = beta_s / scale
    cov = cov_s / np.outer(scale, scale)
    sv = np.linalg.svd(r, compute_uv=False)
    return LinearFit(
        coefficients=beta,
        covariance=cov,
        residuals=y - a @ beta,
        rss=rss,
        dof=dof,
        condition_number=float(sv[0] / sv[-1]),
    )
