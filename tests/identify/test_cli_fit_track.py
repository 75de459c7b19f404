"""The command line of the track side: fit track, fit rubber (build is in test_build.py)."""

import json

import pytest

from hydromount.cli import main
from hydromount.datasets.paramfile import read_toml
from hydromount.datasets.synthetic.rubber import write_rubber_csv
from hydromount.datasets.synthetic.track import track_readings, write_track_csv
from hydromount.params import TrackPath

JSON_KEYS = {  # docs/cli.md, `fit track --json`
    "channel",
    "path",
    "length_cm",
    "area_cm2",
    "k_kPa_per_lpm2",
    "k_stderr_kPa_per_lpm2",
    "discharge_coefficient",
    "rows_used",
    "rows_left_out",
}


@pytest.fixture
def csvs(tmp_path):
    n1 = write_track_csv(tmp_path / "N1.csv", track_readings(seed=1))
    n2 = write_track_csv(
        tmp_path / "N2.csv",
        track_readings(path=2, length_cm=5.0, truth={"k_kPa_per_lpm2": 0.958}, seed=2),
        q_unit="gpm",
        dp_unit="psi",
    )
    return [str(n1), str(n2)]


def test_fit_track_prints_the_table(csvs, capsys):
    assert main(["fit", "track", *csvs]) == 0
    out = capsys.readouterr().out
    assert "N1  (channel N, path 1; l = 16.1 cm, A = 0.2726 cm²; 1 file)" in out
    assert "kPa/lpm²" in out
    assert "C_du" in out
    assert "left out   N1.csv:52: q = " in out


def test_fit_track_json_has_the_design_keys(csvs, capsys):
    assert main(["fit", "track", *csvs, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert isinstance(data, list)
    assert len(data) == 2
    for entry in data:
        assert JSON_KEYS <= set(entry)
        assert entry["rows_used"] == 36
        assert len(entry["rows_left_out"]) == 3
        assert all(set(r) == {"row", "reason"} for r in entry["rows_left_out"])
    assert (data[0]["channel"], data[0]["path"], data[1]["path"]) == ("N", 1, 2)
    assert abs(data[1]["k_kPa_per_lpm2"] - 0.958) < 0.02


def test_fit_track_json_reports_non_numeric_rows_with_line_numbers(tmp_path, capsys):
    f = tmp_path / "x.csv"
    f.write_text(
        "# hydromount: track\n# channel: N\n# path: 1\n# length: 16.1 cm\n"
        "# area: 0.2726 cm^2\nq [lpm],dp [kPa]\n1,0.53\n2,two\n3,4.7\n4,8.5\n"
    )
    assert main(["fit", "track", str(f), "--json"]) == 0
    entry = json.loads(capsys.readouterr().out)[0]
    assert entry["rows_left_out"] == [
        {"row": 8, "reason": "x.csv: column 'dp [kPa]': 'two' is not a number"}
    ]
    assert entry["rows_used"] == 3


@pytest.mark.parametrize("law", ["quadratic", "power", "linear-quadratic"])
def test_fit_track_writes_the_fragment_and_the_plot(tmp_path, csvs, capsys, law):
    out, png = tmp_path / "track.toml", tmp_path / "track.png"
    if law == "linear-quadratic":  # data with a laminar term (a fitted a < 0 is refused)
        truth = {"linear_kPa_per_lpm": 0.1, "k_kPa_per_lpm2": 0.5}
        r = track_readings(law=law, truth=truth, seed=4)
        csvs = [str(write_track_csv(tmp_path / "N1.csv", r)), csvs[1]]
    code = main(
        [
            "fit",
            "track",
            *csvs,
            "--law",
            law,
            "--weights",
            "relative",
            "-o",
            str(out),
            "--plot",
            str(png),
        ]
    )
    assert code == 0
    frag = read_toml(out)
    assert frag["schema"] == "hydromount/1"
    assert [TrackPath.from_dict(p).law for p in frag["track"]["paths"]] == [law, law]
    assert frag["provenance"]["weights"] == "relative"
    assert len(frag["provenance"]["files"]) == 2
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000
    assert f"wrote {png}" in capsys.readouterr().err


def test_fit_track_bad_option_is_usage_error(csvs, capsys):
    assert main(["fit", "track", *csvs, "--law", "cubic"]) == 2
    assert "invalid choice: 'cubic'" in capsys.readouterr().err


def test_fit_rubber_table_json_fragment_plot(tmp_path, capsys):
    f = write_rubber_csv(tmp_path / "r.csv")
    assert main(["fit", "rubber", str(f)]) == 0
    assert "k_r [N/mm]" in capsys.readouterr().out
    out, png = tmp_path / "r.toml", tmp_path / "r.png"
    assert main(["fit", "rubber", str(f), "--json", "-o", str(out), "--plot", str(png)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["frequency_Hz"] == [1.0, 2.0, 5.0, 10.0, 20.0, 50.0]
    assert len(data["stiffness_N_m"]) == 6
    assert data["rows_left_out"] == []
    assert read_toml(out)["rubber"]["piston_area_m2"] == pytest.approx(5.027e-3)
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_negative_linear_term_is_refused_for_the_fragment_but_printed(tmp_path, csvs, capsys):
    out = tmp_path / "t.toml"
    args = ["fit", "track", csvs[0], "--law", "linear-quadratic", "--weights", "relative"]
    assert main([*args, "-o", str(out)]) == 2
    captured = capsys.readouterr()
    assert "a          -0.0" in captured.out
    assert "path N1: the linear-quadratic fit gives a = -0.0" in captured.err
    assert "fit the quadratic law" in captured.err
    assert not out.exists()
