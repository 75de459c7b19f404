"""The compensated residuals against exact rational arithmetic (the oracle, here only)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hydromount.identify.compensated import residual, transposed_product, two_prod, two_sum

U = 2.0**-53


def _exact(v) -> Fraction:
    return Fraction(float(v))


def _close(got: float, exact: Fraction, terms: list[Fraction]) -> bool:
    """Within the bound of a sum computed in twice the working precision and rounded once:
    u |exact| + (2 n u)² Σ|terms| (Ogita, Rump & Oishi 2005, Prop. 4.5 with γ_n ≤ 2 n u)."""
    n = len(terms)
    bound = U * abs(exact) + (2 * n * U) ** 2 * sum(abs(t) for t in terms)
    return abs(Fraction(got) - exact) <= bound


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 40), st.integers(1, 6))
def test_residual_and_transposed_product_are_twice_as_precise(seed, n, p):
    """y − r − A b and Aᵀ r on random data with terms that nearly cancel: each entry within
    u of the exact value (plus the second-order term), where plain double is off by
    u Σ|terms| — about 1e8 times more on these data."""
    rng = np.random.default_rng(seed)
    a = rng.standard_normal((n, p)) * 10.0 ** rng.integers(-3, 4, p)
    b = rng.standard_normal(p) * 1e4
    r = rng.standard_normal(n) * 1e-6
    y = a @ b + r + rng.standard_normal(n) * 1e-12  # y − A b ≈ r: cancellation by ~1e16
    got = residual(y, r, a, b)
    for i in range(n):
        terms = [_exact(y[i]), -_exact(r[i])] + [-_exact(a[i, j]) * _exact(b[j]) for j in range(p)]
        assert _close(float(got[i]), sum(terms), terms)
    got_t = transposed_product(a, r)
    for j in range(p):
        terms = [_exact(a[i, j]) * _exact(r[i]) for i in range(n)]
        assert _close(float(got_t[j]), sum(terms), terms)


@pytest.mark.parametrize("n", [1, 2, 3, 7, 64, 1001])
def test_transposed_product_of_every_length_pairs_all_terms(n):
    """Odd and even lengths at every level of the pairwise cascade: integers whose sum is exact
    in double, so the result must be exact (no term dropped or counted twice)."""
    a = np.arange(1.0, n + 1.0)[:, None] * np.array([1.0, -3.0])
    r = np.ones(n)
    np.testing.assert_array_equal(transposed_product(a, r), [n * (n + 1) / 2, -3 * n * (n + 1) / 2])


def test_error_free_transformations_are_exact():
    """TwoSum and TwoProduct: value + error equals the exact sum or product, to the bit."""
    rng = np.random.default_rng(3)
    a, b = rng.standard_normal(200) * 1e5, rng.standard_normal(200) * 1e-7
    s, e = two_sum(a, b)
    p, f = two_prod(a, b)
    for i in range(200):
        assert _exact(s[i]) + _exact(e[i]) == _exact(a[i]) + _exact(b[i])
        assert _exact(p[i]) + _exact(f[i]) == _exact(a[i]) * _exact(b[i])
