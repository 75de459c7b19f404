"""fit_dynamic and compare on a synthetic sine-sweep record of known truth (a drive record,
made by the pytest plugin's ``BenchFiles.drive_record``)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hydromount.cli import main
from hydromount.compare import compare
from hydromount.datasets import builtin_params
from hydromount.datasets.timehistory import read_timehistory
from hydromount.identify.dynamic import fit_dynamic
from hydromount.testing import BenchFiles

#: The truth: code N with 0.040 cc of trapped air (the set's 0.025) and a rubber damping of
#: 150 N s/m (the set's 0); the fit starts from code N itself.
TRUTH = {"upper_chamber.trapped_air_cc": 0.040, "rubber.damping_N_s_m": 150.0}
START = "kim-singh-1993-N"


@pytest.fixture(scope="module")
def sweep_record(tmp_path_factory):
    """A 20 s exponential sweep 5-50 Hz of 0.5 mm at 2 kHz (40,001 samples), sensor noise
    2 µm, 2 N, 200 Pa (1 σ)."""
    truth = builtin_params(START).with_values(TRUTH)
    bench = BenchFiles(tmp_path_factory.mktemp("drive"))
    path, _ = bench.drive_record("sweep.csv", params=truth, seed=11, duration_s=20.0)
    return path


def test_the_record_is_a_measured_drive(sweep_record):
    rec = read_timehistory(sweep_record)
    assert rec.excitation == "drive"
    assert rec.source == "measured"
    assert len(rec.t) == 40_001
    assert rec.p1 is not None
    assert rec.F_T is not None


@pytest.mark.slow
def test_fit_dynamic_recovers_air_and_damping_from_a_sweep(sweep_record):
    """The issue's criterion: trapped air and rubber damping within 2 % of truth."""
    fit = fit_dynamic(START, [sweep_record], list(TRUTH))
    assert fit.success
    for name, v, se in zip(fit.names, fit.values, fit.stderr, strict=True):
        true = TRUTH[name]
        # 2 %: the target; the noise is white and the model is the truth's, so
        # the estimate is within a few standard errors too
        assert abs(v / true - 1) < 0.02, (name, v, true)
        assert abs(v - true) <= 4 * se, (name, v, se, true)


def test_compare_scores_the_truth_and_a_wrong_mount(sweep_record, capsys):
    """Against the truth the residual is the sensor noise; against code N (less air, no
    damping) the FRF errors are an order of magnitude larger."""
    truth = builtin_params(START).with_values(TRUTH)
    good = compare(sweep_record, truth).to_dict()
    bad = compare(sweep_record, START).to_dict()
    # the prediction is driven by the measured x: its 2 µm white noise at 2 kHz meets the
    # mount's stiffness above the track's resonance (~7 N/µm), ~14 N rms of predicted F_T
    # against F_T's 400 N rms: fit ≈ 100 (1 − 14/400) = 96.5 % (99.5 % without the x noise)
    assert good["F_T"]["fit_percent"] > 95.0
    # the FRF averages that noise out (38 half-overlapped 1 s segments, γ² ≥ 0.9):
    # 0.026 %, 0.025° measured
    assert good["frf_K_error_percent"] < 0.2
    assert good["frf_phi_error_deg"] < 0.2
    # code N differs by 0.33 % in |K| and 0.75° in φ (measured): ten times the noise floor
    assert bad["frf_K_error_percent"] > 10 * good["frf_K_error_percent"]
    assert bad["frf_phi_error_deg"] > 10 * good["frf_phi_error_deg"]
    assert bad["F_T"]["fit_percent"] < good["F_T"]["fit_percent"] - 1.0
    assert main(["compare", str(sweep_record), START, "--json", "--skip", "0.2"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["skip_s"] == 0.2
    assert out["frf_band_Hz"][0] >= 4.0
    assert out["frf_band_Hz"][1] <= 51.0
    assert np.isfinite(out["frf_K_error_percent"])
