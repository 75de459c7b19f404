"""docs/reproduction.md, corrected in issue 9: V̄_air for min p1 = 56.5 kPa, loops against X."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.datasets import load_params
from hydromount.simulate import steady_state


@pytest.mark.parametrize(("air_cc", "p1_min_kpa"), [(1.0, 33.7), (3.63, 56.5)])
def test_trapped_air_for_the_measured_minimum(air_cc, p1_min_kpa):
    """Section 5.4 measured 56.5 kPa at 15 Hz, 0.5 mm: V̄_air = 3.63 cc gives it, 1.0 cc not."""
    p = load_params("kim-singh-1993-N").with_values({"upper_chamber.trapped_air_cc": air_cc})
    ss = steady_state(p, 15.0, 0.5e-3)
    # the page prints three digits: 0.05 kPa is half a unit of the last printed digit
    assert_allclose(ss.p1_min_pa / 1e3, p1_min_kpa, atol=0.05)


@pytest.mark.slow
def test_loop_area_grows_with_amplitude_while_w_over_x2_and_phi_fall():
    p = load_params("kim-singh-1993-N")
    X = np.array([0.6, 0.8, 1.0]) * 1e-3
    runs = [steady_state(p, 15.0, x) for x in X]
    W = np.array([r.loop_area_J for r in runs])
    phi = np.array([r.phi_K_rad for r in runs])
    assert (np.diff(W) > 0).all()
    assert (np.diff(W / X**2) < 0).all()
    assert (np.diff(phi) < 0).all()
    # the page's figures, to its printed digits (half a unit of the last digit)
    assert_allclose(W, [1.119, 1.746, 2.228], atol=5e-4)
