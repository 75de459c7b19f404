"""``hydromount drive sweep|multisine|twotone``: the file, the summary, --json, --plot, and bad
options → exit 2 naming the option."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.cli import main
from hydromount.datasets.timehistory import read_timehistory

PNG = b"\x89PNG\r\n\x1a\n"


def test_sweep_file_and_summary(tmp_path, capsys):
    out = tmp_path / "sweep.csv"
    argv = ["drive", "sweep", "--from", "5", "--to", "50", "--amplitude", "1", "--duration", "2",
            "-o", str(out), "--plot", str(tmp_path / "s.png")]  # fmt: skip
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "10,001 samples at 5000 Hz, 2 s" in text
    assert "band 5-50 Hz" in text
    d = read_timehistory(out)
    assert d.excitation == "drive"
    assert len(d.t) == 10001
    assert d.metadata["drive"].startswith("sweep 5-50 Hz exponential")
    assert (tmp_path / "s.png").read_bytes().startswith(PNG)


def test_multisine_json(tmp_path, capsys):
    out = tmp_path / "ms.csv"
    argv = ["drive", "multisine", "--band", "5:50", "--lines", "10", "--rms", "0.5", "--period",
            "1", "--periods", "2", "--sample-rate", "2000", "-o", str(out), "--json"]  # fmt: skip
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["samples"] == 4000
    assert data["duration_s"] == 2.0
    assert data["lines_Hz"] == [5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0]
    assert data["band_Hz"] == [5.0, 50.0]
    assert data["output"] == str(out)
    assert_allclose(data["rms_mm"], 0.5, rtol=1e-12)  # rounding only (see test_drive.py)
    x = read_timehistory(out).x
    # the file's rms, of values written to 10 digits (5e-10 each)
    assert_allclose(np.sqrt(np.mean(x**2)), 0.5e-3, rtol=1e-9)


def test_twotone(tmp_path, capsys):
    out = tmp_path / "tt.csv"
    argv = ["drive", "twotone", "--frequency", "2,40", "--amplitude", "3,0.1", "--duration", "1",
            "-o", str(out), "--json"]  # fmt: skip
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["band_Hz"] == [2.0, 40.0]
    assert data["samples"] == 5001


SWEEP = ["drive", "sweep", "--from", "5", "--to", "50", "--amplitude", "1", "--duration", "2"]
MULTI = ["drive", "multisine", "--band", "5:50", "--lines", "10", "--rms", "0.5", "--period", "1"]
TWO = ["drive", "twotone", "--frequency", "2,40", "--amplitude", "3,0.1", "--duration", "1"]


def _with(argv, option, value):
    i = argv.index(option)
    return [*argv[: i + 1], value, *argv[i + 2 :]]


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        (_with(SWEEP, "--from", "-5"), "--from: expected a positive number"),
        (_with(SWEEP, "--to", "5"), "--from and --to are both 5 Hz"),
        (_with(SWEEP, "--amplitude", "0"), "--amplitude: expected a positive number"),
        (_with(SWEEP, "--amplitude", "1000"), "--amplitude: amplitude 1000 mm is outside"),
        (_with(SWEEP, "--duration", "0"), "--duration: expected a positive number"),
        (_with(SWEEP, "--duration", "1e-5"), "--duration 1e-05 s is shorter than one sample"),
        (_with(SWEEP, "--duration", "1e5"), "--duration: 500,000,000 samples"),
        ([*SWEEP, "--sample-rate", "100"], "--sample-rate 100 Hz is below 2.5 × the highest"),
        ([*SWEEP, "--sample-rate", "abc"], "--sample-rate: expected a number"),
        (_with(MULTI, "--band", "50:5"), "--band 50:5: expected LO < HI"),
        (_with(MULTI, "--band", "5"), "--band: expected LO:HI"),
        (_with(MULTI, "--lines", "47"), "--band 5:50 --lines 47: the band 5-50 Hz holds 46"),
        (_with(MULTI, "--lines", "0"), "--lines and --periods must be ≥ 1"),
        (_with(MULTI, "--rms", "-1"), "--rms: expected a positive number"),
        ([*_with(MULTI, "--period", "0.1"), "--sample-rate", "4096"],
         "--period 0.1 s × --sample-rate 4096 Hz = 409.6 samples"),
        ([*MULTI, "--sample-rate", "120"], "--sample-rate 120 Hz is below 2.5 × the highest"),
        (_with(TWO, "--frequency", "2"), "--frequency: expected F1,F2"),
        (_with(TWO, "--frequency", "40,40"), "two tones need two frequencies"),
        (_with(TWO, "--amplitude", "3,0"), "--amplitude: expected a positive number"),
    ],
)  # fmt: skip
def test_bad_options_exit_2_naming_the_option(tmp_path, capsys, argv, says):
    out = tmp_path / "d.csv"
    assert main([*argv, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert says in err, err
    assert not out.exists()


def test_help_explains_each(capsys):
    for kind, words in [("sweep", "ln(f2/f1)"), ("multisine", "Schroeder"),
                        ("twotone", "Colgate")]:  # fmt: skip
        assert main(["drive", kind, "--help"]) == 0
        assert words in capsys.readouterr().out
