"""The states are integrated to the tolerance, not only F_T: at the default rtol = 1e-8, the
flows' first harmonics Q and K agree with the rtol = 1e-11 orbit to 1e-6 (measured 4e-8 and
1e-7 at these points; the quadratures of F_T alone under error control, with the states'
absolute tolerance lost, leave Q off by 2e-6 to 3e-6 here)."""

import numpy as np
import pytest

from hydromount.simulate import steady_state


@pytest.mark.parametrize(("f", "X"), [(5.0, 1e-3), (12.0, 0.5e-3)])
def test_flows_and_K_to_the_tolerance(params_n, f, X):
    a = steady_state(params_n, f, X, samples_per_cycle=16)
    b = steady_state(params_n, f, X, samples_per_cycle=16, rtol=1e-11)
    assert np.max(np.abs(a.Q - b.Q) / np.abs(b.Q)) < 1e-6
    assert a.K_N_m == pytest.approx(b.K_N_m, rel=1e-6)
