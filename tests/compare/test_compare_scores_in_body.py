"""compare_histories' scores, each comparison made in the test's own body (a comparison made
in a module fixture is not traced to the tests that read it, so a mutation of the scoring
would go unseen): the errors between two records in closed form, the amplitude warning's
percentage, the smallest measured harmonic that gives a ratio, and the top harmonic's ratio.

The records are compare_synth's: F_T = Σ F̂_m sin(mψ + φ_m) with chosen F̂_m, φ_m, so every
figure is known exactly; 1e-9 is rounding (the sine fit's xtol 1e-12)."""

import warnings

import numpy as np
import pytest
from compare_synth import assert_errors_300_35_vs_360_40, record
from numpy.testing import assert_allclose

from hydromount.compare import compare_histories
from hydromount.errors import MetadataWarning


def test_errors_between_two_records():
    """Measured 300 N at 35°, predicted 360 N at 40°: K +20 %, φ +5°, the energy loss angle's
    error +5° (pred − meas: a sum would give 75°), the loop area error from the closed forms
    W = π F̂_1 X sin φ_1."""
    m = record(cycles=3)
    ph = ((1, 360.0, np.radians(40.0)), (2, 12.0, 0.7), (3, 12.0, -1.1))
    res = compare_histories(m, record(cycles=3, harmonics=ph, source="predicted"))
    d = res.to_dict()
    assert_errors_300_35_vs_360_40(d)  # (a sum of the energy loss angles would give 75°)
    assert d["loss_angle_flag"] is False


def test_amplitude_warning_gives_the_percentage():
    """Predicted X 0.55 mm against 0.5 mm: +10.0 % in the message (a percentage scaled by
    anything but 100 would print another number)."""
    with pytest.warns(MetadataWarning) as rec:
        compare_histories(record(cycles=3), record(cycles=3, amplitude_m=0.55e-3,
                                                   source="predicted"))  # fmt: skip
    (w,) = [r for r in rec if "nonlinear in X" in str(r.message)]
    assert "X = 0.55 mm (+10.0 %, more than ±2 %)" in str(w.message)


@pytest.mark.parametrize(("fraction", "has_ratio"), [(3e-10, False), (3e-9, True)])
def test_a_measured_harmonic_below_1e9_of_the_first_gives_no_ratio(fraction, has_ratio):
    """The measured second harmonic at 3e-10 (below the 1e-9 threshold) or 3e-9 (above) of
    F̂_1 = 300 N: no ratio, or the ratio 24 N / (3e-9 · 300 N) to 1e-4 (the harmonic is
    resolved to ~1e-14 of F̂_1: the sine filter's rounding)."""
    meas = ((1, 300.0, np.radians(35.0)), (2, fraction * 300.0, 0.7))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MetadataWarning)
        d = compare_histories(record(cycles=3, harmonics=meas),
                              record(cycles=3, source="predicted")).to_dict()  # fmt: skip
    if has_ratio:
        assert d["harmonic_ratio_2"] == pytest.approx(24.0 / (fraction * 300.0), rel=1e-4)
    else:
        assert d["harmonic_ratio_2"] is None


def test_the_top_harmonic_analysed_has_its_ratio():
    """Analysed with 3 harmonics, the third is the last one analysed and still has its ratio
    12/12 = 1."""
    d = compare_histories(record(cycles=3), record(cycles=3, source="predicted"),
                          harmonics=3).to_dict()  # fmt: skip
    assert_allclose(d["harmonic_ratio_3"], 1.0, rtol=1e-9)
