"""The constitutive laws against the paper's printed numbers."""

import numpy as np
import pytest
from kernel_forms import upper_chamber_pressure
from numpy.testing import assert_allclose

from hydromount import laws
from hydromount.components import chambers
from hydromount.components.track import pressure_drop

TABLE_1 = [  # code, k [kPa/lpm^2], C_du as printed (Table 1, A_i = 0.2726 cm^2, rho = 1059)
    ("A2", 2.064, 0.310),
    ("N2", 0.958, 0.455),
    ("N1", 0.529, 0.612),
    ("A1", 0.305, 0.806),
]


@pytest.mark.parametrize(("code", "k", "cdu"), TABLE_1)
def test_discharge_coefficient_reproduces_table_1(code, k, cdu):
    got = laws.discharge_coefficient(laws.k_kpa_lpm_to_si(k), 0.2726e-4, 1059.0)
    # Table 1 prints three decimals: agreement to half a unit in the third decimal.
    assert abs(got - cdu) <= 0.0005, code


def test_discharge_coefficient_inverse():
    k = laws.k_kpa_lpm_to_si(0.529)
    c = laws.discharge_coefficient(k, 0.2726e-4, 1059.0)
    assert_allclose(laws.k_from_discharge_coefficient(c, 0.2726e-4, 1059.0), k, rtol=1e-12)


def test_chamber_law_eq16_at_paper_equilibrium():
    # Eq. (16) written out by hand in kPa and cc, against the SI implementation.
    v = 28.251
    by_hand_kpa = 5.26e-3 * v**2.5 - 8.9e-8 * v**6 + 1.41e-8 * v**6.5
    gauge = chambers.chamber_pressure(v * 1e-6, [2.5, 6, 6.5], [5.26e-3, -8.9e-8, 1.41e-8])
    assert_allclose(gauge, by_hand_kpa * 1e3, rtol=1e-12)  # same sum, rounding only


def test_slope_is_derivative_of_pressure():
    v = np.linspace(1e-6, 40e-6, 50)
    args = ([2.5, 6, 6.5], [5.26e-3, -8.9e-8, 1.41e-8])
    h = 1e-10
    law = chambers.chamber_pressure
    numeric = (law(v + h, *args) - law(v - h, *args)) / (2 * h)
    # central difference, error O(h^2 p''') ~ 1e-7 relative at this h
    assert_allclose(chambers.chamber_slope(v, *args), numeric, rtol=1e-6)


def test_inverse_law_round_trip():
    args = ([1.0, 7 / 6], [-6.4, 29.2])
    v = np.array([0.2e-6, 1e-6, 5e-6])
    p = chambers.chamber_pressure(v, *args)
    assert_allclose(chambers.chamber_volume(p, *args, (1e-9, 7.07e-6)), v, rtol=1e-10)


def test_trapped_air_branch_is_continuous_at_zero():
    args = ([1.0, 7 / 6], [-6.4, 29.2])
    eps = 1e-18  # m^3: |V1|/V_air = 4e-11, below the rtol
    left = upper_chamber_pressure(-eps, *args, laws.P_ATM_PA, 0.025e-6)[0]
    right = upper_chamber_pressure(eps, *args, laws.P_ATM_PA, 0.025e-6)[0]
    assert_allclose(left, laws.P_ATM_PA, rtol=1e-9)
    assert_allclose(right, laws.P_ATM_PA, rtol=1e-9)


def test_track_law_general_form():
    q = np.array([-2e-4, 0.0, 3e-4])
    assert_allclose(pressure_drop(q, 0.0, 5.0, 2.0)[0], 5.0 * q * np.abs(q), rtol=1e-15)
    assert_allclose(pressure_drop(q, 7.0, 0.0, 2.0)[0], 7.0 * q, rtol=1e-15)
