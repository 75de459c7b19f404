"""The gas laws (the gas component's law on arrays, hydromount.laws_gas's kinetics) against
analytic cases and independent computations (tests/reference_laws.py)."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from reference_laws import gas_chamber_pressure, trapped_air, upper_chamber

from hydromount import laws
from hydromount import laws_gas as lg
from hydromount.components import gas as gc
from hydromount.components.chambers import chamber_volume

E15 = (1.0, 7.0 / 6.0)  # Eq. (15), kPa and cc
C15 = (-6.4, 29.2)
P_ATM = laws.P_ATM_PA
CC = laws.CC_M3


def test_wall_onset_is_where_eq15_crosses_zero():
    # -6.4 V + 29.2 V^(7/6) = 0 at V = (6.4/29.2)^6 cc (analytic)
    assert_allclose(gc.wall_onset(E15, C15), (6.4 / 29.2) ** 6 * CC, rtol=1e-12)
    # a law positive from V = 0 on starts at 0
    assert gc.wall_onset((2.5,), (5.26e-3,)) == 0.0


def test_wall_volume_inverts_eq15_and_is_zero_below_p_atm():
    gauges = np.array([0.5, 5.0, 15.162, 40.0, 120.0]) * laws.KPA_PA
    w = gc.wall_volume(P_ATM + gauges, E15, C15, P_ATM)
    # independent inverse: chambers.chamber_volume (brentq) on the rising branch
    onset = gc.wall_onset(E15, C15)
    ref = chamber_volume(gauges, E15, C15, (onset, 20 * CC))
    assert_allclose(w, ref, rtol=1e-10, atol=1e-16)  # chamber_volume's brentq xtol is 1e-16 m^3
    assert_allclose(gc.wall_volume([50e3, P_ATM], E15, C15, P_ATM), 0.0)


@pytest.mark.parametrize("air_cc", [0.025, 1.0, 3.6])
def test_fixed_air_below_zero_is_eq26b(air_cc):
    """With n = V̄_air fixed (τ → ∞) and p_v = 0, V1 < 0 gives Eq. (26b) exactly."""
    v1 = -np.geomspace(1e-4, 3.0, 25) * CC
    p = gc.gas_chamber_pressure(v1, air_cc * CC, air_cc * CC, E15, C15, P_ATM)
    assert_allclose(p, trapped_air(v1, P_ATM, air_cc * CC), rtol=1e-13)


@pytest.mark.parametrize("air_cc", [0.025, 1.0])
def test_fixed_air_is_the_constant_air_consistent_law(air_cc):
    """τ → ∞, p_v = 0: the solved p1 satisfies V1 = V_wall(p1) + V̄_air (1 − p_atm/p1)."""
    p_true = np.concatenate([np.linspace(20e3, P_ATM, 7), P_ATM + np.geomspace(10, 3e5, 15)])
    onset = gc.wall_onset(E15, C15)
    gauge = np.maximum(p_true - P_ATM, 0.0)
    wall = np.where(
        p_true > P_ATM, chamber_volume(gauge, E15, C15, (onset, 50 * CC)), 0.0
    )  # the independent inverse of Eq. (15)
    air = air_cc * CC
    v1 = wall + air * (1.0 - P_ATM / p_true)
    p = gc.gas_chamber_pressure(v1, air, air, E15, C15, P_ATM)
    assert_allclose(p, p_true, rtol=1e-9)  # the inverse's own tolerance (brentq rtol 1e-13)
    # and the kinetics are switched off: dn/dt = 0 for any state
    total = lg.total_air(air, 40 * CC, 0.02, 116e3, P_ATM)
    rate = lg.gas_rate(air * 1.3, p, total, 40 * CC, 0.02, P_ATM, math.inf, math.inf)
    assert_allclose(rate, 0.0)


def test_no_free_air_above_p_atm_is_eq15():
    v1 = np.array([0.01, 0.3, 0.715, 2.0, 6.0]) * CC
    p = gc.gas_chamber_pressure(v1 + 0.5 * CC, 0.0, 0.5 * CC, E15, C15, P_ATM)
    assert_allclose(p, upper_chamber(v1, E15, C15, P_ATM, 0.5 * CC), rtol=1e-12)


def test_vapour_floor_and_cavity_without_air():
    # no free air and a volume deficit: a vapour cavity at p_v
    p = gc.gas_chamber_pressure(-0.2 * CC, 0.0, 1.0 * CC, E15, C15, P_ATM, 7.4e3)
    assert_allclose(p, 7.4e3)
    # the floor holds where Eq. (26b) would fall below p_v, and its slopes vanish there
    p, dv, dn = gc.gas_chamber_pressure(
        -5.0 * CC, 0.1 * CC, 0.1 * CC, E15, C15, P_ATM, 7.4e3, derivatives=True
    )
    assert_allclose([p, dv, dn], [7.4e3, 0.0, 0.0])


def test_derivatives_against_central_differences():
    air = 1.0 * CC
    v1 = np.array([-1.5, -0.3, 0.2, 0.8, 3.0]) * CC
    n = np.array([0.4, 1.0, 1.7, 0.9, 2.5]) * CC
    _, dv, dn = gc.gas_chamber_pressure(v1, n, air, E15, C15, P_ATM, derivatives=True)
    h = 1e-6 * CC

    def p(a, b):
        return gc.gas_chamber_pressure(a, b, air, E15, C15, P_ATM)

    # central differences with h = 1e-6 cc: truncation ~ h^2 p''' ≪ 1e-6 relative
    assert_allclose(dv, (p(v1 + h, n) - p(v1 - h, n)) / (2 * h), rtol=1e-6)
    assert_allclose(dn, (p(v1, n + h) - p(v1, n - h)) / (2 * h), rtol=1e-6)


def test_static_state_is_at_rest():
    """n = V̄_air, V̄1 = V_wall(p̄) + V̄_air (1 − p_atm/p̄): p1 = p̄ and D = 0 (saturated)."""
    air, liquid, ba, p_bar = 1.0 * CC, 40 * CC, 0.02, 116_487.0
    v1 = gc.static_upper_volume(p_bar, air, E15, C15, P_ATM)
    assert_allclose(gc.gas_chamber_pressure(v1, air, air, E15, C15, P_ATM), p_bar, rtol=1e-12)
    total = lg.total_air(air, liquid, ba, p_bar, P_ATM)
    assert_allclose(total, air + liquid * ba * p_bar / P_ATM)
    rate = lg.gas_rate(air, p_bar, total, liquid, ba, P_ATM, 0.01, 0.5)
    # round-off of N − n − V_l Ba p̄/p_atm: 1e-20 m^3/s is 1e-16 of the scale N/τ_r ≈ 2e-4 m^3/s
    assert_allclose(rate, 0.0, atol=1e-20)


def test_kinetics_branches():
    liquid, ba, tau_r, tau_a = 40 * CC, 0.02, 0.01, 0.5
    total = lg.total_air(1.0 * CC, liquid, ba, 116e3, P_ATM)
    n = np.array([1.0, 1.0, 0.0, 0.0]) * CC
    p1 = np.array([20e3, 400e3, 400e3, 20e3])
    rate, dn, dp = lg.gas_rate(n, p1, total, liquid, ba, P_ATM, tau_r, tau_a, derivatives=True)
    d = total - n - liquid * ba * p1 / P_ATM
    # release at low p (τ_r), absorption at high p (τ_a), none left to absorb at n = 0
    assert_allclose(rate, [d[0] / tau_r, d[1] / tau_a, 0.0, d[3] / tau_r])
    assert_allclose(dn, [-1 / tau_r, -1 / tau_a, 0.0, -1 / tau_r])
    assert_allclose(dp, dn * liquid * ba / P_ATM)


@pytest.mark.parametrize("air_cc", [0.0, 0.025, 1.0])
def test_the_kernels_law_on_arrays_is_the_independent_newton_code(air_cc):
    """components.gas.gas_chamber_pressure (the kernel's gas_core on arrays) against the
    reference's own Newton code on both sides of p_atm, with and without the floor and free
    air: to 1e-12 (the Newton tolerance 1e-14 of w, and Eq. 15's powers rounded differently)."""
    v1 = np.concatenate([-np.geomspace(1e-3, 2.0, 9), np.geomspace(1e-5, 7.0, 15)]) * CC
    n = np.linspace(0.0, 2.0, v1.size) * CC
    for pv in (0.0, 7.4e3):
        got = gc.gas_chamber_pressure(v1, n, air_cc * CC, E15, C15, P_ATM, pv, derivatives=True)
        ref = gas_chamber_pressure(v1, n, air_cc * CC, E15, C15, P_ATM, pv, derivatives=True)
        for a, b in zip(got, ref, strict=True):
            assert_allclose(a, b, rtol=1e-12, atol=1e-12 * np.max(np.abs(b)))
