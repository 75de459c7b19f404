"""The [upper_chamber.gas] section: keys, validation, dotted names, the built-in set."""

import pytest

from hydromount.components.gas import PARAMS as GAS_SECTION
from hydromount.datasets import load_params, save_params
from hydromount.errors import InputError
from hydromount.params import MountParams


def test_builtin_gas_set_is_code_n_plus_the_design_values(tmp_path):
    gas = load_params("kim-singh-1993-N-gas")
    base = load_params("kim-singh-1993-N")
    # DESIGN.md "Model extensions": code N plus these five values
    assert gas.upper_chamber.gas.to_dict() == {
        "liquid_volume_cc": 40.0,
        "bunsen_coefficient": 0.02,
        "release_time_ms": 10.0,
        "absorption_time_s": 0.5,
        "vapour_pressure_kPa": 7.4,
    }
    d_gas, d_base = gas.to_dict(), base.to_dict()
    del d_gas["upper_chamber"]["gas"]
    for d in (d_gas, d_base):
        d.pop("name"), d.pop("provenance")
    assert d_gas == d_base
    assert base.upper_chamber.gas is None
    assert load_params(save_params(gas, tmp_path / "g.toml")) == gas


def test_dotted_names_reach_the_gas_keys():
    p = load_params("kim-singh-1993-N-gas")
    names = p.numeric_paths()
    for key in GAS_SECTION.keys:
        assert f"upper_chamber.gas.{key}" in names
    q = p.with_values({"upper_chamber.gas.release_time_ms": 3.0})
    assert q.upper_chamber.gas.release_time_ms == 3.0
    assert q.upper_chamber.gas.release_time_s == pytest.approx(3e-3)


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (lambda g: g.pop("absorption_time_s"), r"upper_chamber\.gas\.absorption_time_s.*missing"),
        (lambda g: g.update(release_time_ms=0.0), r"release_time_ms.*out of range"),
        (lambda g: g.update(vapour_pressure_kPa=-1.0), r"vapour_pressure_kPa.*out of range"),
        (lambda g: g.update(henry=1.0), r"upper_chamber\.gas\.henry.*unknown key"),
    ],
)
def test_bad_gas_keys_are_named(edit, match):
    d = load_params("kim-singh-1993-N-gas").to_dict()
    edit(d["upper_chamber"]["gas"])
    with pytest.raises(InputError, match=match):
        MountParams.from_dict(d, file="g.toml")


def test_gas_in_the_lower_chamber_is_refused():
    d = load_params("kim-singh-1993-N-gas").to_dict()
    d["lower_chamber"]["gas"] = dict(d["upper_chamber"]["gas"])
    with pytest.raises(InputError, match=r"lower_chamber\.gas"):
        MountParams.from_dict(d)
