"""analyse_record's limits at their exact boundaries, called in the test's own body: an
interval of exactly half the median is even sampling, and the settledness test's noise limits
hold to 3 %."""

import numpy as np
from test_records_checks import _stepped

from hydromount.compare import analyse_record
from hydromount.compare.records import find_gaps


def test_an_interval_of_exactly_half_the_median_is_even():
    """Intervals of 1 ms but one of exactly 0.5 ms (then 1.5 ms; all exact in binary at these
    magnitudes: t in units of 1/1024 s): 'shorter than half of one' is strict."""
    t = np.arange(100.0) / 1024
    t[30] -= 0.5 / 1024  # intervals 29→30 of 0.5, 30→31 of 1.5 median intervals
    assert np.diff(t)[29] == 0.5 * np.median(np.diff(t))
    assert find_gaps(t) == []
    t[30] -= 2.0**-20  # now just under half
    assert [g["index"] for g in find_gaps(t)] == [30]


def test_noise_limits_of_the_settledness_test_within_3_percent():
    """test_records_checks' exact 3σ limits (σ made exact by a 20th harmonic; the step
    recovered to 1e-6 there), with steps of 0.97 and 1.03 of them: settled and not, so the
    limit's factor √(8M/N) is pinned to better than 3 % (√(9/8) would be 6 % higher)."""
    lim_f = 3 * (30 / np.sqrt(2)) * np.sqrt(8 * 5 / 200) / np.sqrt(300**2 + 24**2 + 12**2)
    for k, used in ((0.97, 6), (1.03, 1)):
        th = _stepped(6, f_scale=1 + k * lim_f, f_ripple=30.0)
        assert analyse_record(th, "measured", settle_tolerance=1e-4).cycles_used == used
    lim_x = 3 * (0.02 / np.sqrt(2)) * np.sqrt(8 / 200)
    for k, used in ((0.97, 6), (1.03, 1)):
        th = _stepped(6.5, x_scale=1 + k * lim_x, x_ripple=0.02)
        assert analyse_record(th, "measured", settle_tolerance=2e-3).cycles_used == used
