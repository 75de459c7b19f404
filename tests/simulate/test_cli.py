"""The simulate section of the command line: equilibrium, simulate, sweep."""

import json

import numpy as np

from hydromount.cli import main
from hydromount.datasets.sweepfile import read_sweep
from hydromount.datasets.timehistory import read_timehistory


def test_equilibrium_json(capsys):
    assert main(["equilibrium", "kim-singh-1993-N", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert set(d) == {"V1_cc", "V2_cc", "p_kPa"}
    np.testing.assert_allclose(d["V2_cc"], 28.2462, atol=1e-4)


def test_simulate_writes_timehistory_and_plot(tmp_path, capsys):
    out, png = tmp_path / "th.csv", tmp_path / "f8.png"
    args = ["simulate", "kim-singh-1993-N", "--frequency", "15", "--amplitude", "0.5"]
    assert main([*args, "-o", str(out), "--plot", str(png), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["convergence"]["converged"]
    assert d["p1_min_kPa"] < 101.325
    th = read_timehistory(out)
    assert th.source == "predicted"
    assert th.frequency_hz == 15.0
    np.testing.assert_allclose(th.amplitude_m, 0.5e-3)
    assert png.stat().st_size > 10_000
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "phi_K" in text
    assert "Q_i2" in text
    assert "converged after" in text


def test_sweep_compare_codes(tmp_path, capsys):
    out = tmp_path / "s.csv"
    png = tmp_path / "k.png"
    args = ["sweep", "kim-singh-1993-N", "--frequency", "5:15:3", "--amplitude", "0.5:1:2"]
    code = main([*args, "--compare-codes", "-o", str(out), "--plot", str(png), "--json"])
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    assert [s["params"] for s in d["sweeps"]] == ["kim-singh-1993-N", "kim-singh-1993-A"]
    assert len(read_sweep(tmp_path / "s-kim-singh-1993-A.csv")) == 6
    assert png.exists()


def test_bad_input_exits_2(tmp_path, capsys):
    assert main(["simulate", "kim-singh-1993-N", "--frequency", "-3", "--amplitude", "1"]) == 2
    assert "--frequency" in capsys.readouterr().err
    assert main(["sweep", "kim-singh-1993-N", "--frequency", "5:1:3", "--amplitude", "1"]) == 2
    assert "LO < HI" in capsys.readouterr().err
    assert main(["equilibrium", str(tmp_path / "missing.toml")]) == 2
    assert "no such parameter file" in capsys.readouterr().err
    bad = tmp_path / "small.toml"
    from dataclasses import replace

    from hydromount.datasets import load_params, save_params
    from hydromount.params import EquilibriumOverride

    save_params(
        replace(load_params("kim-singh-1993-N"), equilibrium=EquilibriumOverride(V2_cc=2.0)), bad
    )
    assert main(["simulate", str(bad), "--frequency", "5", "--amplitude", "1"]) == 2
    assert "lower chamber law" in capsys.readouterr().err
