"""The table of common units that spares pint's import equals pint's own conversion."""

import sys

import numpy as np
import pytest

from hydromount.datasets import units


@pytest.mark.parametrize(("quantity", "unit"), sorted(units._COMMON))
def test_common_unit_equals_pint(quantity, unit):
    ureg = units.registry()
    target = units.SI_UNITS[quantity][0]
    zero = ureg.Quantity(0.0, ureg.Unit(unit)).to(target).magnitude
    one = ureg.Quantity(1.0, ureg.Unit(unit)).to(target).magnitude
    scale, offset = units._COMMON[(quantity, unit)]
    # exact up to the last bit or two of a double (pint chains its definitions)
    assert scale == pytest.approx(one - zero, rel=1e-14)
    assert offset == pytest.approx(zero, rel=1e-14, abs=1e-12)


def test_a_common_unit_of_the_wrong_dimension_still_gets_pints_message():
    with pytest.raises(units.UnitProblem, match="unit 'lpm' is not a pressure"):
        units.to_si(1.0, "lpm", "pressure")


@pytest.mark.parametrize(
    ("unit", "quantity", "si"),
    [
        ("cm^2", "area", 1e-4),
        ("cm²", "area", 1e-4),
        ("in³", "volume", 0.0254**3),
        ("m^3/s", "flow", 1.0),
        ("°", "angle", np.pi / 180),
        ("°C", "temperature", 274.15),
    ],
)
def test_written_forms_of_common_units_spare_pint(monkeypatch, unit, quantity, si):
    """^, ², ³ and ° are read as **, **2, **3 and deg, so these units come from the table
    without importing pint (made unimportable here); the value is the unit's, to rounding."""
    monkeypatch.setitem(sys.modules, "pint", None)  # any `import pint` now raises ImportError
    units._factor.cache_clear()  # earlier tests may have cached the unit through pint
    try:
        assert units.to_si(1.0, unit, quantity) == pytest.approx(si, rel=1e-15)
    finally:
        units._factor.cache_clear()


def test_scalars_stay_floats_and_sequences_become_arrays():
    """parse_quantity is annotated float (metadata values end up in dataclasses and JSON);
    to_si keeps the shape of what it is given, with the offset of °C added after scaling."""
    v = units.parse_quantity("40 degC", "temperature")
    assert type(v) is float
    assert v == pytest.approx(313.15, rel=1e-15)
    a = units.to_si([1.0, 2.5], "kPa", "pressure")
    assert isinstance(a, np.ndarray)
    np.testing.assert_allclose(a, [1e3, 2.5e3], rtol=1e-15)
    np.testing.assert_allclose(units.to_si([0.0, 100.0], "degC", "temperature"), [273.15, 373.15])


def test_parse_quantity_units_with_spaces_defaults_and_messages():
    assert units.parse_quantity("150 N s/m", "damping") == pytest.approx(150.0)  # unit of 2 words
    assert units.parse_quantity(" 12 ", "length", default_unit="mm") == pytest.approx(0.012)
    cases = [
        ("", "expected a number with a unit (a length (mm, cm, m, in, ...)), got nothing"),
        ("inf mm", "expected a finite number, got 'inf mm'"),
        ("12", "'12' has no unit: expected a length (mm, cm, m, in, ...)"),
    ]
    for text, message in cases:
        with pytest.raises(units.UnitProblem) as info:
            units.parse_quantity(text, "length")
        assert str(info.value) == message
