"""The laws against analytic values and properties (derivatives, inverses, symmetries, branches).

``test_laws.py`` checks the paper's printed numbers; these pin what those leave open: the
slope functions are the derivatives of the laws on both signs of the flow and with constant
terms, each inverse undoes its law (also for integer input and at its bracket's ends), the
upper chamber's two branches meet where Eq. (26) says, and unit conversions invert.
"""

import numpy as np
import pytest
from kernel_forms import upper_chamber_pressure
from numpy.testing import assert_allclose
from reference_laws import chamber_gauge, trapped_air, upper_chamber
from reference_laws import chamber_slope as slope_ref

from hydromount import laws
from hydromount.components import chambers
from hydromount.components.track import pressure_drop

UPPER = ([1.0, 7 / 6], [-6.4, 29.2])  # Eq. (15), kPa and cc
LOWER = ([2.5, 6, 6.5], [5.26e-3, -8.9e-8, 1.41e-8])  # Eq. (16)
AIR_M3 = 0.025e-6
RNG = np.random.default_rng(15)


def test_slope_with_a_constant_term_and_compliance():
    """A constant term (exponent 0) has no slope; compliance is the slope's reciprocal.
    Central difference at h = 1e-11 m^3: error ~1e-7 relative; 1e-6 allowed."""
    e, c = [0.0, 1.0, 2.5], [3.0, 1.7, 0.02]
    v = RNG.uniform(1e-6, 30e-6, 20)
    h = 1e-11
    law = chambers.chamber_pressure
    numeric = (law(v + h, e, c) - law(v - h, e, c)) / (2 * h)
    assert_allclose(chambers.chamber_slope(v, e, c), numeric, rtol=1e-6)
    # analytic: 1.7 kPa/cc + 2.5·0.02 v^1.5 kPa/cc, in Pa/m^3
    v_cc = v / laws.CC_M3
    assert_allclose(chambers.chamber_slope(v, e, c), (1.7 + 0.05 * v_cc**1.5) * 1e9, rtol=1e-12)
    assert_allclose(chambers.chamber_compliance(v, e, c), 1.0 / numeric, rtol=1e-6)
    assert_allclose(chambers.chamber_pressure(0.0, e, c), 3.0e3, rtol=1e-15)  # the offset, in Pa


def test_bad_law_shapes_are_refused():
    with pytest.raises(ValueError, match=r"exponents \(\(2,\)\) and coefficients \(\(3,\)\)"):
        chambers.chamber_pressure(1e-6, [1.0, 2.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="1-D"):
        chambers.chamber_slope(1e-6, [[1.0]], [[1.0]])


def test_chamber_volume_inverts_on_the_whole_bracket():
    """Round trip at random pressures, at the bracket's two ends exactly (inclusive), and for
    integer input (Pa as int: the result must still be a volume, not truncated to 0)."""
    lo, hi = 1e-6, 40e-6
    p_lo, p_hi = (float(chambers.chamber_pressure(v, *LOWER)) for v in (lo, hi))
    v = RNG.uniform(lo, hi, 7)
    back = chambers.chamber_volume(chambers.chamber_pressure(v, *LOWER), *LOWER, (lo, hi))
    assert_allclose(back, v, rtol=1e-11)  # brentq at rtol 1e-13 on a monotonic law
    ends = chambers.chamber_volume(np.array([p_lo, p_hi]), *LOWER, (lo, hi))
    assert_allclose(ends, [lo, hi], rtol=1e-11)
    one = chambers.chamber_volume(20_000, *LOWER, (lo, hi))  # an int, 20 kPa gauge
    assert one.shape == ()
    assert_allclose(chambers.chamber_pressure(float(one), *LOWER), 20_000.0, rtol=1e-11)
    grid = chambers.chamber_volume([[5_000, 10_000], [15_000, 20_000]], *LOWER, (lo, hi))
    assert grid.shape == (2, 2)
    assert grid.dtype == float
    assert_allclose(chambers.chamber_pressure(grid, *LOWER), [[5e3, 1e4], [1.5e4, 2e4]], rtol=1e-11)


def test_chamber_volume_names_the_range_it_missed():
    lo, hi = 1e-6, 40e-6
    p_hi = float(chambers.chamber_pressure(hi, *LOWER))
    p_lo = float(chambers.chamber_pressure(lo, *LOWER))
    expected = (
        f"gauge pressure {(p_hi + 1e3) / 1e3:.4g} kPa is outside the law's range "
        f"{p_lo / 1e3:.4g}..{p_hi / 1e3:.4g} kPa on 1..40 cc"
    )
    with pytest.raises(ValueError, match="outside the law's range") as info:
        chambers.chamber_volume(p_hi + 1e3, *LOWER, (lo, hi))
    assert str(info.value) == expected


def test_trapped_air_law_analytic():
    """Isothermal air (Eq. 26b): doubling the volume halves the pressure; at V1 = 0, p_atm;
    the slope p_atm V̄_air / (V̄_air + |V1|)²; as the independent reference."""
    v = np.array([0.0, -AIR_M3, -3 * AIR_M3])
    p, dp = upper_chamber_pressure(v, *UPPER, laws.P_ATM_PA, AIR_M3)
    assert_allclose(p, laws.P_ATM_PA * np.array([1.0, 0.5, 0.25]), rtol=1e-15)
    assert_allclose(p, trapped_air(v, laws.P_ATM_PA, AIR_M3), rtol=1e-15)
    assert_allclose(dp, laws.P_ATM_PA * AIR_M3 / (AIR_M3 - v) ** 2, rtol=1e-15)


def test_upper_chamber_branches():
    """V1 > 0: Eq. (15) above p_atm; V1 ≤ 0 (V1 = 0 included): the trapped-air law, even
    where Eq. (15) has a constant term that would not give p_atm at V1 = 0."""
    v = np.concatenate([-RNG.uniform(0, 5 * AIR_M3, 5), [0.0], RNG.uniform(1e-7, 7e-6, 5)])
    p = upper_chamber_pressure(v, *UPPER, laws.P_ATM_PA, AIR_M3)[0]
    assert_allclose(p, upper_chamber(v, *UPPER, laws.P_ATM_PA, AIR_M3), rtol=1e-15)
    neg = v <= 0
    assert_allclose(p[neg], laws.P_ATM_PA * AIR_M3 / (AIR_M3 - v[neg]), rtol=1e-15)
    assert_allclose(p[~neg], laws.P_ATM_PA + chambers.chamber_pressure(v[~neg], *UPPER), rtol=1e-15)
    assert np.all(p[~neg] > laws.P_ATM_PA)
    assert np.all(p[neg] <= laws.P_ATM_PA)
    offset = upper_chamber_pressure(0.0, [0.0, 1.0], [5.0, 2.0], laws.P_ATM_PA, AIR_M3)[0]
    assert float(offset) == laws.P_ATM_PA


@pytest.mark.parametrize(("a", "k", "n"), [(0.0, 3e11, 2.0), (2e7, 1e10, 1.7), (5e6, 0.0, 2.0)])
def test_track_law_is_odd_and_its_slope_is_its_derivative(a, k, n):
    """Δp(−q) = −Δp(q) (reverse flows), the analytic value, and d(Δp)/dq by central
    differences on both signs of q (h = 1e-9 m^3/s: error ~1e-8 relative; 1e-6 allowed)."""
    q = RNG.uniform(1e-5, 4e-4, 9)
    dp = _drop(q, a, k, n)
    assert_allclose(dp, a * q + k * q**n, rtol=1e-14)
    assert_allclose(_drop(-q, a, k, n), -dp, rtol=1e-15)
    h = 1e-9
    for s in (q, -q):
        numeric = (_drop(s + h, a, k, n) - _drop(s - h, a, k, n)) / (2 * h)
        assert_allclose(_slope(s, a, k, n), numeric, rtol=1e-6)
    assert_allclose(_slope(0.0, a, k, n), a, rtol=0, atol=1e-9 * (a + 1))


def test_orifice_coefficient_units():
    """k in kPa/lpm^n ↔ Pa/(m^3/s)^n: 1 lpm = 1/60000 m^3/s, so k_SI = 1000 k (60000)^n."""
    for n in (2.0, 1.6):
        assert_allclose(laws.k_kpa_lpm_to_si(0.529, n), 0.529e3 * 60_000.0**n, rtol=1e-13)
        assert_allclose(laws.k_si_to_kpa_lpm(0.529e3 * 60_000.0**n, n), 0.529, rtol=1e-13)
    assert_allclose(laws.k_si_to_kpa_lpm(laws.k_kpa_lpm_to_si(0.958)), 0.958, rtol=1e-14)


def test_inertance_eq21():
    """I = ρ l / A: 1059 kg/m^3 × 0.161 m / 0.2726e-4 m^2 (path N1 of Table 1)."""
    assert_allclose(laws.inertance(1059.0, 0.161, 0.2726e-4), 1059.0 * 0.161 / 0.2726e-4)
    assert_allclose(laws.inertance(1059.0, 0.161, 0.2726e-4), 6.2546e6, rtol=1e-4)


def test_default_exponent_is_the_papers_orifice_law():
    """n defaults to 2 (Table 1's Δp = k q|q|) in the law and in its slope, 2 k |q|."""
    q = np.array([-3e-4, 1e-4, 2e-4])
    assert_allclose(_drop(q, 0.0, 4e11), 4e11 * q * np.abs(q), rtol=1e-15)
    assert_allclose(_slope(q, 0.0, 4e11), 8e11 * np.abs(q), rtol=1e-15)


def _drop(q, a, k, n=2.0):
    """The track component's law on arrays: Δp (the kernel's path_drop, the same source)."""
    return pressure_drop(q, a, k, n)[0]


def _slope(q, a, k, n=2.0):
    """Its slope dΔp/dq."""
    return pressure_drop(q, a, k, n)[1]


@pytest.mark.parametrize("law", [UPPER, LOWER, ([0.0, 1.0, 2.5], [3.0, 1.7, 0.02])])
def test_chamber_law_on_arrays_is_the_kernels_series_and_the_reference(law):
    """The numpy form (chambers.chamber_pressure, chamber_slope) against the independent
    reference to rounding, and the kernel function chamber_series on scalars with every way of
    raising V to e (products, pow, pow(V, e − 1)·V) to rounding: one law."""
    v = RNG.uniform(1e-7, 40e-6, 25)
    p = chambers.chamber_pressure(v, *law)
    assert_allclose(p, chamber_gauge(v, *law), rtol=1e-14, atol=1e-9)
    assert_allclose(chambers.chamber_slope(v, *law), slope_ref(v, *law), rtol=1e-12)
    for powers in chambers.POWERS:
        sec = chambers.law_section(law[0], np.asarray(law[1]) * 1e3, powers=powers)
        for vi, pi in zip(v, p, strict=True):
            g, _ = chambers.chamber_series(vi * 1e6, sec, 0, False)
            assert_allclose(g, pi, rtol=1e-13, atol=1e-9)


def test_the_equilibriums_form_is_the_old_arithmetic():
    """chamber_pressure keeps the arithmetic the equilibrium always had (Σ c_k pow(V, e_k) in
    kPa, times 1000): bit for bit on the paper's two laws, so that V̄1, V̄2, p̄ keep theirs."""
    v = RNG.uniform(0.0, 60e-6, 200)
    for law in (UPPER, LOWER):
        assert np.array_equal(chambers.chamber_pressure(v, *law), chamber_gauge(v, *law))
