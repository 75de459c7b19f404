"""The comparator refuses records with gaps or uneven sampling (or, with --allow-gaps, lists
them), warns about amplitude metadata, refuses records of different test points."""

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hydromount.cli import main
from hydromount.compare import compare_histories
from hydromount.compare.records import find_gaps
from hydromount.datasets.timehistory import read_timehistory
from hydromount.errors import InputError, MetadataWarning

MEAS = Path(__file__).parents[2] / "hydromount/datasets/data/samples/measured"
BAD = Path(__file__).parents[1] / "data/bad"


@pytest.fixture(scope="module")
def m10():
    return read_timehistory(MEAS / "N_10Hz_0.5mm.csv")


def _without(th, start, n):
    keep = np.ones(len(th.t), bool)
    keep[start : start + n] = False
    return replace(th, t=th.t[keep], x=th.x[keep], F_T=th.F_T[keep],
                   signals={k: v[keep] for k, v in th.signals.items()})  # fmt: skip


def test_find_gaps_counts_intervals(m10):
    dt = float(np.median(np.diff(m10.t)))
    assert find_gaps(m10.t) == []
    one_missing = _without(m10, 500, 1)  # 2 intervals: still even (a left-out row)
    assert find_gaps(one_missing.t) == []
    g = find_gaps(_without(m10, 500, 27).t)
    assert len(g) == 1
    assert g[0]["intervals"] == pytest.approx(28, rel=1e-6)
    assert g[0]["interval_s"] == pytest.approx(28 * dt, rel=1e-6)


def test_a_dropout_is_refused_then_reported_with_allow_gaps(m10):
    gappy = _without(m10, 600, 27)  # 13 ms at 2048 Hz
    with pytest.raises(InputError, match=r"a gap of 13.67 ms \(28 median intervals\)"):
        compare_histories(gappy, m10)
    r = compare_histories(gappy, m10, allow_gaps=True)
    d = r.to_dict()
    assert d["gaps"][0]["record"] == "measured"
    assert d["gaps"][0]["intervals"] == pytest.approx(28, rel=1e-6)
    assert "gaps" not in compare_histories(m10, m10).to_dict()


def test_cli_allow_gaps(capsys):
    f = BAD / "h-dropout-13ms.csv"
    assert main(["compare", str(f), "kim-singh-1993-N"]) == 2
    assert "--allow-gaps" in capsys.readouterr().err
    assert main(["compare", str(f), "kim-singh-1993-N", "--allow-gaps", "--json"]) == 0
    out = capsys.readouterr()
    assert json.loads(out.out)["gaps"][0]["intervals"] == pytest.approx(28, rel=1e-6)
    assert "gap in the measured record: 13.67 ms" in out.err


def test_amplitude_metadata_off_by_more_than_2_percent_warns(m10):
    wrong = replace(m10, amplitude_m=1e-3)
    with pytest.warns(MetadataWarning, match=r"amplitude 0.5 mm but the metadata says 1 mm"):
        compare_histories(wrong, m10)
    close = replace(m10, amplitude_m=0.505e-3)  # 1 %: within the tolerance, no warning
    compare_histories(close, m10)


def test_amplitude_metadata_warning_on_stderr(tmp_path, capsys):
    text = (
        (MEAS / "N_10Hz_0.5mm.csv").read_text().replace("# amplitude: 0.5 mm", "# amplitude: 1 mm")
    )
    f = tmp_path / "m.csv"
    f.write_text(text)
    assert main(["compare", str(f), "kim-singh-1993-N"]) == 0
    assert "warning: " + str(f) + ": x has amplitude 0.5 mm" in capsys.readouterr().err


def test_a_record_at_another_frequency_is_an_error(capsys):
    m15, m10 = MEAS / "N_15Hz_0.5mm.csv", MEAS / "N_10Hz_0.5mm.csv"
    assert main(["compare", str(m15), str(m10)]) == 2
    err = capsys.readouterr().err
    assert "Hz but the predicted one" in err
    assert "(-33.3 %, limit ±2 %)" in err
    assert "not the same test point" in err


def test_predicted_amplitude_mismatch_warns(m10):
    m15_1 = read_timehistory(MEAS / "N_15Hz_1mm.csv")
    m15 = read_timehistory(MEAS / "N_15Hz_0.5mm.csv")
    with pytest.warns(MetadataWarning, match="the mount is nonlinear in X"):
        compare_histories(m15, m15_1)
