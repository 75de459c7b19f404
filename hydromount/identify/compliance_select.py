"""Automatic choice of the power terms of a chamber law (``--exponents auto``).

Candidates are the exponents k/6, k = 1..42 (1/6 up to 7, which holds the paper's 1, 7/6, 2.5,
6 and 6.5); every law of one, two or three distinct candidate terms is fitted by ordinary least
squares (12 383 laws), and the law with the smallest Bayesian information criterion

    BIC = n ln(RSS/n) + p ln n

is chosen among those whose compliance dV/dp is positive over the data range (dp/dV > 0 at 200
volumes spread from the smallest positive volume read to the largest) and whose terms are not
numerically dependent on the data.

All laws of one size are fitted at once: the candidate columns are scaled to unit norm and each
law's design is factored by a batched Householder QR (:func:`numpy.linalg.qr` on a stack), in
chunks to bound memory.  On 200 readings the whole search takes about 0.2 s
(``benchmarks/fit_compliance.py``).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

__all__ = ["CANDIDATE_EXPONENTS", "Selection", "select_exponents"]

#: k/6 for k = 1..42.
CANDIDATE_EXPONENTS = tuple(k / 6.0 for k in range(1, 43))
#: Laws whose scaled R has a diagonal below this are dependent on the data: not identifiable.
_DEPENDENT_RTOL = 1e-10
_CHUNK = 2048
_GRID = 200


@dataclass
class Selection:
    """The outcome of :func:`select_exponents`.

    Attributes
    ----------
    exponents : tuple of float
        The chosen law's exponents (ascending).
    bic : float
        Its BIC.
    laws_tried : int
        Laws fitted.
    rejected_compliance : int
        Laws left out because dV/dp was not positive over the data range.
    rejected_dependent : int
        Laws left out because their terms were numerically dependent on the data.
    ranking : list of dict
        The best accepted laws, ``{exponents, bic, rss_kPa2}``, best first.
    """

    exponents: tuple[float, ...]
    bic: float
    laws_tried: int
    rejected_compliance: int
    rejected_dependent: int
    ranking: list[dict] = field(default_factory=list)

    def to_dict(self) -> dict:
        return {
            "method": "BIC over laws of 1 to 3 terms V^(k/6), k = 1..42, "
            "requiring dV/dp > 0 over the data range",
            "exponents": list(self.exponents),
            "bic": self.bic,
            "laws_tried": self.laws_tried,
            "rejected_non_positive_compliance": self.rejected_compliance,
            "rejected_dependent_terms": self.rejected_dependent,
            "ranking": self.ranking,
        }


def select_exponents(
    volume_cc: NDArray,
    gauge_kpa: NDArray,
    candidates: tuple[float, ...] = CANDIDATE_EXPONENTS,
    max_terms: int = 3,
    keep: int = 5,
) -> Selection:
    """Choose the power terms of p − p_atm = Σ c_k V^e_k by BIC (see the module notes).

    Parameters
    ----------
    volume_cc : numpy.ndarray
        Volumes V ≥ 0 [cc].
    gauge_kpa : numpy.ndarray
        p − p_atm [kPa].
    candidates : tuple of float
        Candidate exponents (all > 0).
    max_terms : int
        Largest number of terms.
    keep : int
        How many of the best laws to report in ``ranking``.

    Returns
    -------
    Selection

    Raises
    ------
    ValueError
        If no law passes (too few readings, or none with positive compliance).
    """
    v = np.asarray(volume_cc, dtype=float)
    y = np.asarray(gauge_kpa, dtype=float)
    n = len(v)
    e = np.asarray(candidates, dtype=float)
    cols = v[:, None] ** e
    norms = np.linalg.norm(cols, axis=0)
    if np.any(norms == 0):
        raise ValueError("every volume is zero: no power law can be fitted")
    x = cols / norms
    positive = v[v > 0]
    grid = np.linspace(positive.min(), positive.max(), _GRID)
    # d/dV of each scaled column on the grid, (g, c)
    dx = e * grid[:, None] ** (e - 1.0) / norms

    best: list[tuple[float, tuple[int, ...], float]] = []
    tried = rej_c = rej_d = 0
    for k in range(1, max_terms + 1):
        if n <= k + 1:
            break
        combos = np.array(list(itertools.combinations(range(len(e)), k)), dtype=int)
        for start in range(0, len(combos), _CHUNK):
            cb = combos[start : start + _CHUNK]
            a = np.transpose(x[:, cb], (1, 0, 2))  # (m, n, k)
            q, r = np.linalg.qr(a)
            qy = np.einsum("mnk,n->mk", q, y)
            res = y[None, :] - np.einsum("mnk,mk->mn", q, qy)
            rss = np.einsum("mn,mn->m", res, res)
            diag = np.abs(np.diagonal(r, axis1=1, axis2=2))
            dependent = diag.min(axis=1) < _DEPENDENT_RTOL
            safe_r = np.where(dependent[:, None, None], np.eye(k), r)
            b = np.linalg.solve(safe_r, qy[..., None])[..., 0]  # scaled coefficients
            slope = np.einsum("gmk,mk->mg", dx[:, cb], b)
            bad_c = ~np.all(slope > 0, axis=1) & ~dependent
            bic = n * np.log(np.maximum(rss, 1e-300) / n) + k * np.log(n)
            ok = ~dependent & ~bad_c
            tried += len(cb)
            rej_d += int(dependent.sum())
            rej_c += int(bad_c.sum())
            for i in np.flatnonzero(ok):
                best.append((float(bic[i]), tuple(int(j) for j in cb[i]), float(rss[i])))
            best.sort()
            del best[keep:]
    if not best:
        raise ValueError(
            f"no law of 1 to {max_terms} terms V^(k/6) has a positive compliance over the data "
            f"range ({tried} tried on {n} readings)"
        )
    bic0, idx0, _ = best[0]
    return Selection(
        exponents=tuple(float(e[j]) for j in idx0),
        bic=bic0,
        laws_tried=tried,
        rejected_compliance=rej_c,
        rejected_dependent=rej_d,
        ranking=[
            {"exponents": [float(e[j]) for j in idx], "bic": b, "rss_kPa2": rss}
            for b, idx, rss in best
        ],
    )
