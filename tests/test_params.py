"""Parameter sets: built-ins, validation, dotted paths."""

import pytest

from hydromount.datasets import BUILTIN_SETS, load_params, read_toml, save_params
from hydromount.errors import InputError
from hydromount.params import MountParams


@pytest.mark.parametrize("name", list(BUILTIN_SETS))
def test_builtin_round_trip(name, tmp_path):
    p = load_params(name)
    out = save_params(p, tmp_path / "p.toml")
    assert load_params(out) == p


def test_unknown_builtin_lists_names():
    with pytest.raises(InputError, match="kim-singh-1993-N"):
        load_params("kim-singh-1993-X")


def test_dotted_paths():
    p = load_params("kim-singh-1993-N")
    assert p.get("track.paths.0.length_cm") == 16.1
    q = p.with_values({"upper_chamber.trapped_air_cc": 0.05, "rubber.damping_N_s_m": 120.0})
    assert q.upper_chamber.trapped_air_cc == 0.05
    assert q.rubber.damping_N_s_m == 120.0
    with pytest.raises(InputError, match=r"valid names are: .*upper_chamber\.trapped_air_cc"):
        p.get("upper_chamber.trapped_air")


def test_missing_key_is_named(tmp_path):
    d = load_params("kim-singh-1993-N").to_dict()
    del d["track"]["paths"][1]["length_cm"]
    with pytest.raises(InputError, match=r"track\.paths\.1\.length_cm.*missing"):
        MountParams.from_dict(d, file="x.toml")


def test_misspelled_key_is_an_error():
    d = load_params("kim-singh-1993-N").to_dict()
    d["rubber"]["stifness_N_m"] = 1.0
    with pytest.raises(InputError, match=r"rubber\.stifness_N_m.*unknown key"):
        MountParams.from_dict(d)


def test_out_of_range_key_is_named():
    d = load_params("kim-singh-1993-N").to_dict()
    d["upper_chamber"]["trapped_air_cc"] = -1.0
    with pytest.raises(InputError, match=r"upper_chamber\.trapped_air_cc.*out of range"):
        MountParams.from_dict(d)


def test_bad_toml_names_file(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("schema = \n")
    with pytest.raises(InputError, match=r"bad\.toml.*not valid TOML"):
        read_toml(f)
