"""fit dynamic runs each record at its own preload (issue 28): trapped air recovered from a
record taken at −800 N against the −1200 N parameter set."""

from __future__ import annotations

from hydromount.datasets import builtin_params
from hydromount.datasets.synthetic.timehistory import as_measured
from hydromount.datasets.timehistory import write_timehistory
from hydromount.identify.dynamic import fit_dynamic
from hydromount.simulate import steady_state

AIR = "upper_chamber.trapped_air_cc"


def test_trapped_air_from_a_record_at_another_preload(tmp_path):
    truth = builtin_params("kim-singh-1993-N").with_values(
        {AIR: 0.040, "operating.preload_N": -800.0}
    )
    clean = steady_state(truth, 15.0, 0.5e-3).to_timehistory()
    rec = as_measured(clean, cycles=4.5, sample_rate_hz=2048.0, seed=4)
    path = write_timehistory(tmp_path / "N_15Hz_-800N.csv", rec)
    fit = fit_dynamic("kim-singh-1993-N", [path], [AIR])  # the set: 0.025 cc at -1200 N
    assert fit.success
    (value,), (se,) = fit.values, fit.stderr
    # the sensor noise of as_measured (2 um, 2 N, 200 Pa) leaves a standard error of 1.2e-4 cc
    # (measured 0.04024 cc, 2 sigma); the same record without its preload line, run at the
    # file's -1200 N, gives 0.096 cc: the fit absorbs the other static state into the air
    assert abs(value - 0.040) <= 4 * se
    assert abs(value / 0.040 - 1) < 0.02
    assert "run at the record's preload -800 N (the parameter file's is -1200 N)" in (fit.summary())
