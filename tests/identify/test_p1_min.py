"""match_p1_min: one entry from the measured min p1 (section 5.4's 56.5 kPa)."""

import pytest
from numpy.testing import assert_allclose

from hydromount.datasets import load_params
from hydromount.errors import InputError
from hydromount.identify.dynamic.p1_min import match_p1_min
from hydromount.simulate import steady_state


@pytest.mark.slow
def test_trapped_air_for_56_5_kpa():
    p = load_params("kim-singh-1993-N")
    m = match_p1_min(p, "upper_chamber.trapped_air_cc", 56.5e3, 15.0, 0.5e-3, (3.0, 4.0))
    # docs/reproduction.md: 3.63 cc (an earlier brentq on the same model, to 1e-4 cc)
    assert_allclose(m.value, 3.633, atol=2e-3)
    # the matched set reproduces the target (brentq's rtol 1e-4 on the value × the slope)
    assert_allclose(steady_state(m.params, 15.0, 0.5e-3).p1_min_pa, 56.5e3, rtol=1e-4)
    assert_allclose(m.stderr, 0.5 / abs(m.slope_kPa))
    assert m.slope_kPa > 0  # more air, higher minimum


def test_bracket_without_the_target_is_an_error():
    p = load_params("kim-singh-1993-N")
    with pytest.raises(InputError, match=r"does not contain 56\.5 kPa"):
        match_p1_min(p, "upper_chamber.trapped_air_cc", 56.5e3, 15.0, 0.5e-3, (0.02, 0.03))
