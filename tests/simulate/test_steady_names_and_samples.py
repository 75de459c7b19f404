"""steady_state's result, made in the test body: it names its parameter set, and
to_timehistory repeats the stored samples cycle after cycle (the shared end point once), the
same whether the stored number of samples per cycle is asked for or left to the default."""

import numpy as np

from hydromount.simulate import steady_state


def test_the_result_names_its_parameter_set(params_n):
    ss = steady_state(params_n, 10.0, 0.5e-3, samples_per_cycle=16)
    assert ss.params_name == params_n.name == "kim-singh-1993-N"


def test_the_stored_sampling_is_returned_as_stored(params_n):
    ss = steady_state(params_n, 10.0, 0.5e-3, samples_per_cycle=16)
    stored = len(ss.t) - 1
    assert stored == 16
    a, b = ss.to_timehistory(cycles=2), ss.to_timehistory(cycles=2, samples_per_cycle=stored)
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.F_T, np.concatenate([ss.F_T[:-1]] * 2 + [ss.F_T[-1:]]))
    np.testing.assert_array_equal(b.F_T, a.F_T)
    for name in a.signals:
        np.testing.assert_array_equal(b.signals[name], a.signals[name])
