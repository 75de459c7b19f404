"""Identification of the gas parameters τ_r, τ_a, Ba from records at several amplitudes (issue 9):
synthetic rig records of known truth (sensor noise, F_T without its mean) fitted back."""

import pytest

from hydromount.datasets import load_params
from hydromount.datasets.synthetic.timehistory import as_measured
from hydromount.errors import IdentifiabilityWarning
from hydromount.identify.dynamic import fit_dynamic
from hydromount.simulate import steady_state

GAS = "upper_chamber.gas."
FREE = [GAS + "release_time_ms", GAS + "absorption_time_s", GAS + "bunsen_coefficient"]
#: 15 Hz (just above the track resonance: p1 falls to 29 kPa at 0.5 mm) at two amplitudes, and
#: 30 Hz, where the release time shows against the shorter period.
TESTS = ((15.0, 0.5e-3), (15.0, 1.0e-3), (30.0, 0.5e-3))


@pytest.mark.slow
def test_recovers_tau_r_tau_a_and_ba():
    truth = load_params("kim-singh-1993-N-gas")  # τ_r 10 ms, τ_a 0.5 s, Ba 0.02
    records = []
    for i, (f, X) in enumerate(TESTS):
        clean = steady_state(truth, f, X).to_timehistory()
        records.append(
            as_measured(clean, cycles=4.5, sample_rate_hz=200 * f, seed=20 + i,
                        start_phase_rad=0.7)  # 2 N, 200 Pa, 2 µm noise; no DC in F_T
        )  # fmt: skip
    start = truth.with_values(dict(zip(FREE, (15.0, 0.7, 0.025), strict=True)))  # all +40 %..
    # τ_r and Ba act together on how much air the vacuum phase releases: the fit says so
    with pytest.warns(IdentifiabilityWarning, match="release_time_ms and .*bunsen.*correlated"):
        fit = fit_dynamic(start, records, FREE)
    assert fit.success
    for name, v, se in zip(fit.names, fit.values, fit.stderr, strict=True):
        true = truth.get(name)
        # 3 standard errors: white noise and the truth's own model, so the estimate is
        # unbiased with the reported error bars; 5 %: the accuracy target
        assert abs(v - true) <= 3 * se, (name, v, se, true)
        assert abs(v / true - 1) < 0.05, (name, v, true)
