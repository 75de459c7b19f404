"""The cavitation check's rules on made-up numbers: which threshold applies, the floor's margin,
and the message's numbers and units (kPa, absolute)."""

from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from hydromount.datasets import load_params
from hydromount.simulate.cavitation import cavitates, cavitation_message, vapour_pressure


def test_threshold_is_the_override_else_the_gas_sections_else_water_at_40c():
    """override_pa wins (as a float, also over a gas section); a gas section's p_v next (made
    5.1 kPa here, so it cannot be the default); else 7.4 kPa, water at 40 °C."""
    base = load_params("kim-singh-1993-N")
    gas = load_params("kim-singh-1993-N-gas")
    g = replace(gas.upper_chamber.gas, vapour_pressure_kPa=5.1)
    gas = replace(gas, upper_chamber=replace(gas.upper_chamber, gas=g))
    assert vapour_pressure() == 7.4e3
    assert vapour_pressure(base) == 7.4e3
    assert vapour_pressure(gas) == pytest.approx(5.1e3, rel=1e-15)
    assert vapour_pressure(gas, override_pa=2000) == 2000.0
    assert type(vapour_pressure(gas, override_pa=2000)) is float
    assert vapour_pressure(None, override_pa=0.0) == 0.0  # an override of 0 is an override


def test_flag_at_below_and_just_above_the_vapour_pressure():
    """p1_min ≤ p_v cavitates; within 1e-9 above p_v counts as on the floor (the gas model
    holds p1 = p_v to rounding); 2e-9 above does not."""
    pv = 7.4e3
    edge = pv * (1.0 + 1e-9)  # the floor's top itself counts
    got = cavitates([3.03e3, pv, pv * (1 + 0.9e-9), edge, pv * (1 + 2e-9), 56.5e3], pv)
    assert_array_equal(got, [True, True, True, True, False, False])
    assert got.dtype == np.bool_
    assert cavitates(7.4e3, 7.4e3).shape == ()
    assert_array_equal(cavitates(np.array([[1, 8000]]), 7400), [[True, False]])  # ints too


def test_message_gives_both_pressures_in_kpa():
    """Three significant digits of p1_min and p_v in kPa, absolute, and what happens there."""
    msg = cavitation_message(3031.7, 7400.0)
    assert msg == (
        "cavitation: p1 falls to 3.03 kPa, at or below the vapour pressure 7.4 kPa (absolute); "
        "the real fluid cavitates and releases gas there"
    )
    assert "falls to -12.3 kPa" in cavitation_message(-12_345.0, 2339.0)
    assert "vapour pressure 2.34 kPa" in cavitation_message(-12_345.0, 2339.0)
