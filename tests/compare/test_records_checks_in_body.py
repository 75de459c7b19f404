"""analyse_record's checks, each called in the test's own body: a record of exactly 4 samples
passes the sample count (and is refused for covering too little of a cycle), the metadata's
frequency and amplitude are checked for plausibility, and an offset of x does not hide a
stroke that has not settled."""

import numpy as np
import pytest
from compare_synth import X_M, record

from hydromount.compare import analyse_record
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
