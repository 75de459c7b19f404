"""compare runs the mount at the record's own preload (issue 28): a record taken at −800 N
scored against the −1200 N parameter set, and the same record without its preload line."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from hydromount.cli import main
from hydromount.compare import compare
from hydromount.datasets import builtin_params
from hydromount.datasets.synthetic.timehistory import as_measured
from hydromount.datasets.timehistory import write_timehistory
from hydromount.simulate import steady_state
from hydromount.testing import BenchFiles

SET = "kim-singh-1993-N"  # at -1200 N
RECORD_PRELOAD_N = -800.0


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    """A 15 Hz, 0.5 mm record of code N at -800 N (no sensor noise), with and without its
    ``# preload:`` line."""
    d = tmp_path_factory.mktemp("conditions")
    at_800 = builtin_params(SET).with_values({"operating.preload_N": RECORD_PRELOAD_N})
    clean = steady_state(at_800, 15.0, 0.5e-3).to_timehistory()
    rec = as_measured(clean, cycles=4.5, sample_rate_hz=3000.0, x_noise_m=0.0,
                      force_noise_N=0.0, p1_noise_pa=0.0)  # fmt: skip
    assert rec.preload_n == RECORD_PRELOAD_N
    with_line = write_timehistory(d / "at-800.csv", rec)
    without = write_timehistory(d / "no-preload.csv", replace(rec, preload_n=None))
    return with_line, without


def test_the_record_is_run_at_its_preload(records, capsys):
    with_line, _ = records
    res = compare(with_line, SET).to_dict()
    assert res["conditions"]["preload_N"] == RECORD_PRELOAD_N
    assert res["conditions"]["preload_from"] == "record"
    assert res["conditions"]["params_preload_N"] == -1200.0
    # the same model at the same preload: what is left is the record's resampling (3 kHz,
    # linear interpolation of the 512-sample cycle) and the harmonic filter (measured 0.03 %,
    # 0.06 deg, F_T fit 99.996 %)
    assert abs(res["K_error_percent"]) < 0.1
    assert abs(res["phi_error_deg"]) < 0.1
    assert res["F_T"]["fit_percent"] > 99.9
    assert main(["compare", str(with_line), SET]) == 0
    assert "run at the record's preload -800 N (the parameter file's is -1200 N)" in (
        capsys.readouterr().out
    )


def test_a_record_without_a_preload_says_which_it_assumed(records, capsys):
    _, without = records
    res = compare(without, SET).to_dict()
    assert res["conditions"]["preload_from"] == "params"
    assert res["conditions"]["preload_N"] == -1200.0
    # -1200 N against -800 N moves the static chamber volumes (and with them the chambers'
    # slopes and the trapped-air regime): measured K -1.24 %, phi_K -0.50 deg, F_T fit 78.6 %
    assert abs(res["K_error_percent"]) > 0.5
    assert res["F_T"]["fit_percent"] < 90.0
    assert main(["compare", str(without), SET, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["conditions"]["note"] == (
        "the record gives no preload: run at the parameter file's -1200 N"
    )


def test_a_drive_record_is_run_at_its_preload(tmp_path):
    at_800 = builtin_params(SET).with_values({"operating.preload_N": RECORD_PRELOAD_N})
    path, _ = BenchFiles(tmp_path).drive_record("sweep.csv", params=at_800, seed=2)
    res = compare(path, SET).to_dict()
    assert res["conditions"]["preload_N"] == RECORD_PRELOAD_N
    # the truth's model at the truth's preload: the FRF error is the sensor noise's on a 4 s
    # sweep (measured 0.11 %; 0.03 % on the 20 s sweep of tests/identify/test_dynamic_drive.py)
    assert res["frf_K_error_percent"] < 0.2
