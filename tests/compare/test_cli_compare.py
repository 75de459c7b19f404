"""``hydromount compare``: table, --json keys, --plot, spectra pairs, bad input → exit 2."""

import json

import numpy as np
import pytest
from compare_synth import F_HZ, X_M, record
from numpy.testing import assert_allclose

from hydromount.cli import main
from hydromount.datasets.sweepfile import write_sweep
from hydromount.datasets.timehistory import write_timehistory

DESIGN_KEYS = {
    "F_T",
    "p1",
    "K_error_percent",
    "phi_error_deg",
    "loop_area_error_percent",
    "loop_shape_distance",
}
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def pair(tmp_path):
    m = write_timehistory(tmp_path / "measured.csv", record(cycles=3.4))
    scaled = ((1, 330.0, np.radians(35.0)), (2, 26.4, 0.7), (3, 13.2, -1.1))
    p = write_timehistory(
        tmp_path / "predicted.csv", record(cycles=5, harmonics=scaled, source="predicted")
    )
    return m, p


def test_table(pair, capsys):
    assert main(["compare", str(pair[0]), str(pair[1])]) == 0
    out = capsys.readouterr().out
    for text in ("K [N/mm]", "phi_K [deg]", "loop area W [J]", "nrmse [-]", "fit [%]", "+10 %"):
        assert text in out
    assert "measured.csv" in out
    assert "predicted.csv" in out


def test_json_keys_and_values(pair, capsys):
    assert main(["compare", str(pair[0]), str(pair[1]), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert DESIGN_KEYS <= set(d)
    assert set(d["F_T"]) == {"nrmse", "fit_percent"}
    assert set(d["p1"]) == {"nrmse", "fit_percent"}
    # every harmonic ×1.1 (test_histories: scaled by 1.1); the CSV keeps 10 digits
    assert_allclose(d["K_error_percent"], 10.0, rtol=1e-7)
    assert_allclose(d["F_T"]["fit_percent"], 90.0, rtol=1e-7)
    assert_allclose(d["measured"]["cycles_in_record"], 3.4, rtol=1e-9)


def test_keep_mean_option(tmp_path, capsys):
    m = write_timehistory(tmp_path / "m.csv", record(cycles=3))
    p = write_timehistory(tmp_path / "p.csv", record(cycles=3, mean_n=-40.0))
    assert main(["compare", str(m), str(p), "--json"]) == 0
    assert_allclose(json.loads(capsys.readouterr().out)["F_T"]["fit_percent"], 100.0, rtol=1e-7)
    assert main(["compare", str(m), str(p), "--json", "--keep-mean"]) == 0
    assert json.loads(capsys.readouterr().out)["F_T"]["fit_percent"] < 90.0


def test_plot(pair, tmp_path, capsys):
    png = tmp_path / "figs" / "cmp.png"
    assert main(["compare", str(pair[0]), str(pair[1]), "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == PNG
    assert "figure written to" in capsys.readouterr().err


def test_spectra_pair(tmp_path, capsys):
    f = np.array([5.0, 10.0, 20.0])
    vals = {"frequency": f, "amplitude": np.full(3, 1e-3), "K": 3e5 + 1e4 * f, "phi_K": 0.02 * f}
    m = write_sweep(tmp_path / "m.csv", vals)
    p = write_sweep(tmp_path / "p.csv", {**vals, "K": 0.9 * vals["K"]})
    assert main(["compare", str(m), str(p), "--json", "--plot", str(tmp_path / "s.png")]) == 0
    d = json.loads(capsys.readouterr().out)
    assert_allclose(d["K_error_percent"], -10.0, rtol=1e-7)
    assert_allclose(d["phi_error_deg"], 0.0, atol=1e-6)
    assert d["points_compared"] == 3
    assert (tmp_path / "s.png").read_bytes()[:8] == PNG
    assert main(["compare", str(m), str(p)]) == 0
    assert "worst K error   -10 %" in capsys.readouterr().out


def _bad(tmp_path, name, th):
    return str(write_timehistory(tmp_path / name, th))


def _expect_exit_2(argv, capsys, *fragments):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("hydromount: error: ")
    assert "Traceback" not in err
    for frag in fragments:
        assert frag in err
    return err


def test_bad_inputs_exit_2(tmp_path, capsys):
    good = _bad(tmp_path, "good.csv", record(cycles=3))
    short = _bad(tmp_path, "short.csv", record(cycles=0.8))
    _expect_exit_2(["compare", short, good], capsys, "short.csv", "0.80 cycles")
    tri = record(cycles=4)
    tri.x = X_M * 2 / np.pi * np.arcsin(np.sin(2 * np.pi * F_HZ * tri.t))
    tri_f = _bad(tmp_path, "triangle.csv", tri)
    _expect_exit_2(["compare", tri_f, good], capsys, "triangle.csv", "x is not sinusoidal")
    off = _bad(tmp_path, "off.csv", record(cycles=6, frequency_hz=10.5, metadata_hz=10.0))
    _expect_exit_2(["compare", off, good], capsys, "off.csv", "metadata says 10 Hz")
    # the prediction is checked the same way, and named
    _expect_exit_2(["compare", good, short], capsys, "short.csv", "0.80 cycles")


def test_missing_column_and_file_exit_2(tmp_path, capsys):
    good = _bad(tmp_path, "good.csv", record(cycles=3))
    nof = tmp_path / "no_force.csv"
    nof.write_text(
        "# hydromount: timehistory\n# frequency: 10 Hz\n# amplitude: 0.5 mm\n"
        "t [s],x [mm]\n0,0\n0.01,0.3\n"
    )
    _expect_exit_2(["compare", str(nof), good], capsys, "no_force.csv", "F_T")
    _expect_exit_2(["compare", str(tmp_path / "none.csv"), good], capsys, "none.csv")
    sweep = write_sweep(
        tmp_path / "sweep.csv",
        {"frequency": [5.0], "amplitude": [1e-3], "K": [3e5], "phi_K": [0.2]},
    )
    # a measured sweep wants a predicted sweep: the time history is named as the wrong kind
    _expect_exit_2(["compare", str(sweep), good], capsys, "good.csv", "expected 'sweep'")
    _expect_exit_2(["compare", good, str(sweep)], capsys, "sweep.csv", "'sweep' file")


def test_predicted_time_history_without_csv_suffix(tmp_path, capsys):
    # a file that starts '# hydromount:' is read as a CSV whatever its name; anything else that
    # is not .csv goes to the parameter-file reader
    m = write_timehistory(tmp_path / "m.csv", record(cycles=3))
    p = write_timehistory(tmp_path / "prediction.txt", record(cycles=4, source="predicted"))
    assert main(["compare", str(m), str(p), "--json"]) == 0
    assert_allclose(json.loads(capsys.readouterr().out)["K_error_percent"], 0.0, atol=1e-6)
    junk = tmp_path / "mount.params"
    junk.write_text("this is not toml [")
    _expect_exit_2(["compare", str(m), str(junk)], capsys, "mount.params", "TOML")
