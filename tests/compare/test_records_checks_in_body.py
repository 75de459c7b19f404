"""analyse_record's checks, each called in the test's own body: a record of exactly 4 samples
passes the sample count (and is refused for covering too little of a cycle), the metadata's
frequency and amplitude are checked for plausibility, and an offset of x does not hide a
stroke that has not settled."""

import numpy as np
import pytest
from compare_synth import X_M, record
from test_records_checks import _stepped

from hydromount.compare import analyse_record
from hydromount.compare.records import find_gaps
from hydromount.errors import InputError


def _cut(th, n):
    th.t, th.x, th.F_T = th.t[:n], th.x[:n], th.F_T[:n]
    th.signals = {k: v[:n] for k, v in th.signals.items()}
    return th


def test_four_samples_are_enough_to_be_checked_further():
    """4 samples at increasing times pass the count; 0.02 cycles at 10 Hz are then refused
    for what they are (3 samples: for the count)."""
    with pytest.raises(InputError, match=r"covers 0\.02 cycles at the metadata frequency"):
        analyse_record(_cut(record(cycles=3), 4), "measured")
    with pytest.raises(InputError, match=r"^.*needs at least 4 samples at increasing times"):
        analyse_record(_cut(record(cycles=3), 3), "measured")


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [("frequency_hz", 1e6, r"metadata 'frequency' = 1e\+06 Hz is not plausible"),
     ("amplitude_m", 5.0, r"metadata 'amplitude' = 5 m is not plausible")],
)  # fmt: skip
def test_implausible_metadata_is_refused(field, value, message):
    th = record(cycles=3)
    setattr(th, field, value)
    with pytest.raises(InputError, match=message):
        analyse_record(th, "measured")


def test_an_offset_of_x_does_not_hide_an_unsettled_stroke():
    """x = 0.5 mm + X sin ψ with the first of 4 cycles' stroke 5 % larger: that cycle is not
    settled (its x first harmonic differs by 5 %, far above the tolerance), whatever the
    offset, so 3 cycles are used, as without the offset."""
    used = []
    for offset in (0.0, 0.5e-3):
        th = record(cycles=4)
        psi = 2 * np.pi * 10.0 * th.t
        first = th.t < 0.1
        th.x = offset + X_M * np.where(first, 1.05, 1.0) * np.sin(psi)
        used.append(analyse_record(th, "measured").cycles_used)
    assert used == [3, 3]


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
