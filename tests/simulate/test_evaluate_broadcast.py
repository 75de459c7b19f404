"""evaluate() broadcasts the state, x and ẋ against each other: one state at several strokes,
or at several velocities, gives the single points' values column by column."""

import numpy as np

from hydromount.datasets import load_params
from hydromount.simulate import equilibrium
from hydromount.simulate.model import evaluate, system


def test_one_state_at_several_strokes_and_velocities():
    # b_r = 150 N s/m (the paper's code N has none), so that ẋ moves F_T
    p = load_params("kim-singh-1993-N").with_values({"rubber.damping_N_s_m": 150.0})
    s = system(p, 10.0, equilibrium(p))
    y = np.array([-2e-7, 3e-6, -1e-6])  # V [m³], q_i1, q_i2 [m³/s]: off the static state
    xs = np.array([-1e-3, -2e-4, 0.0, 5e-4])
    vs = np.array([-0.05, 0.0, 0.03])
    by_x = evaluate(s, y, xs, 0.01)
    by_v = evaluate(s, y, 2e-4, vs)
    assert by_x.f.shape == (3, 4)
    assert by_v.f.shape == (3, 3)
    for k, x in enumerate(xs):
        one = evaluate(s, y, x, 0.01)
        np.testing.assert_array_equal(by_x.f[:, k], one.f)
        assert by_x.F_T[k] == one.F_T
    for k, v in enumerate(vs):
        one = evaluate(s, y, 2e-4, v)
        np.testing.assert_array_equal(by_v.f[:, k], one.f)
        assert by_v.F_T[k] == one.F_T
    # the strokes move p1 (through V1), the velocities F_T (the rubber's damping): not constant
    assert np.ptp(by_x.p1) > 0
    assert np.ptp(by_v.F_T) > 0
