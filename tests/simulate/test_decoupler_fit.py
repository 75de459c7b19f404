"""`fit dynamic` recovers a decoupler's gap and area from synthetic rig records of known truth."""

from __future__ import annotations

import pytest

from hydromount.datasets import builtin_params
from hydromount.datasets.synthetic.timehistory import as_measured
from hydromount.identify.dynamic import fit_dynamic
from hydromount.simulate import steady_state

START = "kim-singh-1993-N-decoupler"  # gap 0.5 mm, area 12 cm^2
TRUTH = {"decoupler.gap_mm": 0.42, "decoupler.area_cm2": 10.5}
#: Strokes about the switching amplitude A_d δ / A_p = 0.088 mm of the truth: the plate inside
#: its gap (the area sets how much volume it passes), and reaching its stops (the gap sets when).
TESTS = [(12.0, 0.06), (10.0, 0.15), (20.0, 0.25)]


@pytest.fixture(scope="module")
def records():
    true_mount = builtin_params(START).with_values(TRUTH)
    out = []
    for i, (f, x_mm) in enumerate(TESTS):
        clean = steady_state(true_mount, f, x_mm * 1e-3)
        # the rig's sensor noise of the shipped records: x 2 µm, F_T 2 N, p1 200 Pa (1 σ)
        out.append(as_measured(clean.to_timehistory(), cycles=3.3, sample_rate_hz=2048.0,
                               start_phase_rad=0.3 + 1.3 * i, seed=810 + i))  # fmt: skip
    return out


@pytest.mark.slow
def test_fit_recovers_gap_and_area(records):
    fit = fit_dynamic(START, records, list(TRUTH))
    assert fit.success
    for name, v, se in zip(fit.names, fit.values, fit.stderr, strict=True):
        true = TRUTH[name]
        # 3 standard errors: white noise and the truth's model, so the estimate is unbiased
        # with the error bars reported
        assert abs(v - true) <= 3 * se, (name, v, se, true)
        assert abs(v / true - 1) < 0.05, (name, v, true)  # the 5 %
