"""build: fragments from the fits plus the paper's defaults → one validated parameter set.

The chamber fragments here are written by hand in the shape ``fit compliance -o`` writes
(``[upper_chamber]`` / ``[lower_chamber]`` + ``[provenance]``), with the paper's Eqs. (15)–(16);
the track and rubber fragments come from the fits.
"""

import pytest
from numpy.testing import assert_allclose

from hydromount.cli import main
from hydromount.datasets.paramfile import builtin_params, load_params, read_toml, write_toml
from hydromount.datasets.provenance import sha256
from hydromount.datasets.rubber import read_rubber
from hydromount.datasets.synthetic.rubber import write_rubber_csv
from hydromount.datasets.synthetic.track import track_readings, write_track_csv
from hydromount.datasets.track import read_track
from hydromount.errors import InputError
from hydromount.identify.build import build_params
from hydromount.identify.fragments import rubber_fragment, track_fragment
from hydromount.identify.rubber import fit_rubber
from hydromount.identify.track import fit_track
from hydromount.params import MountParams


@pytest.fixture
def fragments(tmp_path):
    paper = builtin_params("kim-singh-1993-N")
    up = tmp_path / "upper.toml"
    low = tmp_path / "lower.toml"
    prov = {"fit": "compliance", "files": [{"file": "upper.csv", "sha256": "0" * 64}]}
    upper = paper.upper_chamber.to_dict()
    upper.pop("trapped_air_cc")  # a compliance test cannot give V̄_air
    write_toml({"schema": "hydromount/1", "upper_chamber": upper, "provenance": prov}, up)
    write_toml(
        {
            "schema": "hydromount/1",
            "lower_chamber": paper.lower_chamber.to_dict(),
            "provenance": {"fit": "compliance"},
        },
        low,
    )
    csvs = [
        write_track_csv(tmp_path / "N1.csv", track_readings(seed=1)),
        write_track_csv(
            tmp_path / "N2.csv",
            track_readings(path=2, length_cm=5.0, truth={"k_kPa_per_lpm2": 0.958}, seed=2),
        ),
    ]
    track = write_toml(
        track_fragment(fit_track([read_track(f) for f in csvs])), tmp_path / "track.toml"
    )
    rcsv = write_rubber_csv(tmp_path / "rubber.csv", noise_rel=0.005)
    rubber = write_toml(rubber_fragment(fit_rubber(read_rubber(rcsv))), tmp_path / "rubber.toml")
    return {
        "upper": up,
        "lower": low,
        "track": track,
        "rubber": rubber,
        "csvs": csvs,
        "rubber_csv": rcsv,
    }


def test_build_validates_round_trips_and_records_hashes_and_defaults(tmp_path, fragments):
    f = fragments
    params = build_params(f["upper"], f["lower"], f["track"], f["rubber"], name="bench-N")
    assert isinstance(params, MountParams)
    assert [p.name for p in params.track] == ["N1", "N2"]
    assert params.rubber.frequency_Hz is not None
    out = tmp_path / "mount.toml"
    from hydromount.datasets.paramfile import save_params

    save_params(params, out)
    again = load_params(out)
    assert again.to_dict() == params.to_dict()
    prov = params.provenance
    for role in ("upper", "lower", "track", "rubber"):
        assert prov["fragments"][role]["sha256"] == sha256(f[role])
        assert prov["fragments"][role]["file"] == str(f[role])
    track_files = prov["fragments"]["track"]["provenance"]["files"]
    assert [x["sha256"] for x in track_files] == [sha256(c) for c in f["csvs"]]
    assert prov["fragments"]["rubber"]["provenance"]["files"][0]["sha256"] == sha256(
        f["rubber_csv"]
    )
    # what the bench cannot give comes from the paper's set, and says so
    assert prov["defaults"] == {
        "upper_chamber.trapped_air_cc": {"value": 0.025, "source": "built-in kim-singh-1993-N"},
        "operating.preload_N": {"value": -1200.0, "source": "built-in kim-singh-1993-N"},
        "operating.p_atm_kPa": {"value": 101.325, "source": "built-in kim-singh-1993-N"},
    }
    assert params.upper_chamber.trapped_air_cc == 0.025
    assert params.rubber.piston_area_m2 == pytest.approx(5.027e-3)  # from the rubber file


def test_without_rubber_the_paper_constants_are_used_and_options_win(fragments):
    f = fragments
    params = build_params(
        f["upper"],
        f["lower"],
        f["track"],
        preload_N=-1000.0,
        p_atm_kPa=99.0,
        trapped_air_cc=0.04,
        piston_area_m2=4.5e-3,
    )
    assert params.rubber.stiffness_N_m == 2.0e5
    assert params.rubber.damping_N_s_m == 0.0
    assert params.rubber.piston_area_m2 == 4.5e-3
    assert (params.operating.preload_N, params.operating.p_atm_kPa) == (-1000.0, 99.0)
    assert params.upper_chamber.trapped_air_cc == 0.04
    assert set(params.provenance["defaults"]) == {"rubber.stiffness_N_m", "rubber.damping_N_s_m"}
    assert params.provenance["options"]["operating.preload_N"] == -1000.0


def test_fragment_tables_as_read_by_read_toml_work_too(fragments):
    f = fragments
    params = build_params(*(read_toml(f[k]) for k in ("upper", "lower", "track")))
    assert_allclose(
        params.track[0].k_kPa_per_lpm2, read_toml(f["track"])["track"]["paths"][0]["k_kPa_per_lpm2"]
    )
    assert "sha256" not in params.provenance["fragments"]["track"]


def test_wrong_fragment_names_the_file_and_the_missing_section(fragments):
    f = fragments
    with pytest.raises(InputError) as exc:
        build_params(f["track"], f["lower"], f["track"])
    msg = str(exc.value)
    assert msg.startswith(
        f"{f['track']}: not an upper-chamber fragment: it has no [upper_chamber] section"
    )
    assert "[track]" in msg
    with pytest.raises(InputError, match=r"not a track fragment: it has no \[track\] section"):
        build_params(f["upper"], f["lower"], f["upper"])
    with pytest.raises(InputError, match=r"not a rubber fragment"):
        build_params(f["upper"], f["lower"], f["track"], f["track"])


def test_bad_entries_and_disagreeing_densities_are_errors(tmp_path, fragments):
    f = fragments
    d = read_toml(f["lower"])
    d["lower_chamber"]["exponents"] = [2.5, "six", 6.5]
    bad = write_toml(d, tmp_path / "bad.toml")
    with pytest.raises(InputError, match=r"bad.toml: key 'lower_chamber.exponents': item 1"):
        build_params(f["upper"], bad, f["track"])
    u = read_toml(f["upper"])
    u["fluid"] = {"density_kg_m3": 1000.0}
    u2 = write_toml(u, tmp_path / "u2.toml")
    with pytest.raises(InputError, match="density 1059 kg/m³ disagrees with 1000 kg/m³"):
        build_params(u2, f["lower"], f["track"])


def _build(f, out, **files):
    roles = {"upper": f["upper"], "lower": f["lower"], "track": f["track"], **files}
    args = [x for role, path in roles.items() for x in (f"--{role}", str(path))]
    return main(["build", *args, "-o", str(out)])


def test_cli_build_prints_a_summary_and_exit_codes(tmp_path, fragments, capsys):
    f = fragments
    out = tmp_path / "mount.toml"
    assert (
        main(
            [
                "build",
                "--preload",
                "-1100",
                "--upper",
                str(f["upper"]),
                "--lower",
                str(f["lower"]),
                "--track",
                str(f["track"]),
                "--rubber",
                str(f["rubber"]),
                "-o",
                str(out),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "N1 (quadratic, C_du 0.61" in text
    assert "upper_chamber.trapped_air_cc = 0.025" in text
    assert load_params(out).operating.preload_N == -1100.0
    assert _build(f, tmp_path / "x.toml", upper=f["track"]) == 2
    assert "not an upper-chamber fragment" in capsys.readouterr().err
    assert _build(f, tmp_path / "x.toml", track=tmp_path / "missing.toml") == 2
    assert "missing.toml: no such file" in capsys.readouterr().err
