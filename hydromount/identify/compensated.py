"""Residuals of a linear system to twice the working precision, on any platform.

Iterative refinement of a least-squares solution (:mod:`.regression`) converges to the exact
solution only as far as its residuals are exact.  ``numpy.longdouble`` is no help there: it is
80-bit on x86-64 (11 bits more than double, not enough for a large-residual problem such as
NIST's Wampler5), quadruple on aarch64 and plain double on Windows and macOS/arm64.  This module
evaluates the residuals with error-free transformations in plain double arithmetic instead, so
every platform gets the same, doubled, precision:

- :func:`two_sum` (Knuth): ``s + e == a + b`` exactly, ``s = fl(a + b)``;
- :func:`two_prod` (Dekker, with Veltkamp's split): ``p + e == a · b`` exactly;
- :func:`residual` and :func:`transposed_product` sum those exact pieces with compensation
  (Ogita, Rump & Oishi's Sum2 along a row; a pairwise cascade down a column), so the result is
  as accurate as if it had been computed in twice the working precision and then rounded:
  error ≤ u |result| + γ² Σ|terms| with u = 2⁻⁵³ and γ = n u for n terms.

The split needs |a| < 2⁹⁹⁶ (no overflow of 2²⁷ a); the design matrices here are scaled to unit
columns and their solutions are far below that.

References
----------
T. J. Dekker, "A floating-point technique for extending the available precision",
Numer. Math. 18 (1971) 224–242.
T. Ogita, S. M. Rump and S. Oishi, "Accurate sum and dot product", SIAM J. Sci. Comput. 26
(2005) 1955–1988.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["residual", "transposed_product", "two_prod", "two_sum"]

_SPLIT = 134_217_729.0  # 2^27 + 1: Veltkamp's splitter for 53-bit doubles


def two_sum(a: NDArray, b: NDArray) -> tuple[NDArray, NDArray]:
    """s = fl(a + b) and its rounding error e: s + e = a + b exactly (Knuth's TwoSum).

    Examples
    --------
    >>> s, e = two_sum(np.array([1.0]), np.array([2.0**-60]))
    >>> float(s[0]), float(e[0]) == 2.0**-60
    (1.0, True)
    """
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _split(a: NDArray) -> tuple[NDArray, NDArray]:
    """a = hi + lo with hi and lo of at most 26 significant bits each (Veltkamp)."""
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def two_prod(a: NDArray, b: NDArray) -> tuple[NDArray, NDArray]:
    """p = fl(a · b) and its rounding error e: p + e = a · b exactly (Dekker's TwoProduct).

    Examples
    --------
    >>> x = np.array([1.0 + 2.0**-30])
    >>> p, e = two_prod(x, x)
    >>> float(e[0]) == 2.0**-60
    True
    """
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def residual(y: NDArray, r: NDArray, a: NDArray, b: NDArray) -> NDArray:
    """y − r − A b, each row as accurate as in twice the working precision.

    Parameters
    ----------
    y, r : ndarray, shape (n,)
        Observations and residuals.
    a : ndarray, shape (n, p)
    b : ndarray, shape (p,)

    Returns
    -------
    ndarray, shape (n,)
        The rounded compensated sum of the 2 + 2p exact terms of each row (Sum2).
    """
    s, c = two_sum(y, -r)
    for j in range(a.shape[1]):
        p, e = two_prod(a[:, j], -b[j])
        s, e1 = two_sum(s, p)
        c = c + (e1 + e)
    return s + c


def transposed_product(a: NDArray, r: NDArray) -> NDArray:
    """Aᵀ r, each entry as accurate as in twice the working precision.

    The n exact products of a column (value and error, :func:`two_prod`) are added pairwise
    with :func:`two_sum`, every level's rounding errors collected apart and added at the end:
    about 2 log₂ n passes over the column.

    Parameters
    ----------
    a : ndarray, shape (n, p)
    r : ndarray, shape (n,)

    Returns
    -------
    ndarray, shape (p,)
    """
    s, err = two_prod(np.ascontiguousarray(a.T), r)  # columns as rows: pairs are adjacent
    carry = err.sum(axis=1)
    while s.shape[1] > 1:
        if s.shape[1] % 2:  # an odd count: a zero pairs with the last term, exactly
            s = np.concatenate([s, np.zeros((s.shape[0], 1))], axis=1)
        s, e = two_sum(s[:, 0::2], s[:, 1::2])
        carry = carry + e.sum(axis=1)
    return s[:, 0] + carry
