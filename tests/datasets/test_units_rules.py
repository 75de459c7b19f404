"""Units at the file boundary, each against a known truth: hand conversions (1 ft = 0.3048 m,
1 psi = 6894.757 Pa), the documented reading rules (a gauge or absolute mark after a pressure
unit, ``cm3`` for ``cm**3``, a decimal comma) and the exact messages of bad text."""

import pytest

from hydromount.datasets import units

PSI_PA = 4.4482216152605 / 0.0254**2  # lbf / in^2 [Pa], by hand


@pytest.mark.parametrize(
    ("text", "split"),
    [
        ("psig", ("psi", "gauge")),
        ("kPa(a)", ("kPa", "absolute")),
        (" kPa abs ", ("kPa", "absolute")),
        ("bar g", ("bar", "gauge")),
        ("mbar(gauge)", ("mbar", "gauge")),
        ("PSIA", ("PSI", "absolute")),
        ("Pa absolute", ("Pa", "absolute")),
        ("bar", ("bar", None)),
        (" kPa ", ("kPa", None)),
        ("mmHg", ("mmHg", None)),  # no mark: 'g' is part of another unit
    ],
)
def test_pressure_reference_splits_the_mark_off(text, split):
    """docs/formats.md: psig, barg, kPa(g), kPa g are gauge; psia, bar(a), kPa abs absolute;
    the mark only after a pressure unit."""
    assert units.pressure_reference(text) == split


def test_a_marked_pressure_converts_as_its_unit():
    """The mark does not change the scale: 1 psig = 1 psi = 6894.757 Pa, 2 kPa(a) = 2000 Pa."""
    assert units.to_si(1.0, "psig", "pressure") == pytest.approx(PSI_PA, rel=1e-14)
    assert units.to_si(2.0, "kPa(a)", "pressure") == pytest.approx(2e3, rel=1e-15)
    assert units.parse_quantity("3 bar g", "pressure") == pytest.approx(3e5, rel=1e-15)


def test_a_trailing_power_digit_is_a_power():
    """cm3 is cm**3 (1e-6 m^3) and ft3 is ft**3 (0.3048³ m^3; ft is not in the fast table,
    and pint itself does not read 'ft3'); kg/m/s2 is a pascal."""
    assert units.to_si(2.0, "cm3", "volume") == pytest.approx(2e-6, rel=1e-15)
    assert units.to_si(1.0, "ft3", "volume") == pytest.approx(0.3048**3, rel=1e-14)
    assert units.to_si(1.0, "kg/m/s2", "pressure") == pytest.approx(1.0, rel=1e-15)


def test_a_unit_with_written_powers_is_taken_as_written():
    """Once '**' is written, a digit after a letter is not read as a power: 's2' in
    'kg*m**-1/s2' stays an unknown unit (the message quotes the unit as given)."""
    with pytest.raises(units.UnitProblem) as info:
        units.to_si(1.0, "kg*m**-1/s2", "pressure")
    assert str(info.value) == (
        "unknown unit 'kg*m**-1/s2': expected a pressure (kPa, Pa, psi, bar, ...)"
    )
    assert units.to_si(1.0, "kg*m**-1/s**2", "pressure") == pytest.approx(1.0, rel=1e-15)


def test_parse_quantity_numbers_and_their_limits():
    """A decimal comma is a point ('98,7 kPa' = 98 700 Pa); a figure with both a comma and a
    point is no number; 0 and 1e-300 Pa are fine, 1e-310 Pa (subnormal) and 1e308 kPa (inf
    in Pa) are out of range; 0.5 mm is 5e-4 m."""
    assert units.parse_quantity("98,7 kPa", "pressure") == pytest.approx(98.7e3, rel=1e-15)
    assert units.parse_quantity("0 mm", "length") == 0.0
    assert units.parse_quantity("0.5 mm", "length") == pytest.approx(5e-4, rel=1e-15)
    assert units.parse_quantity("1e-300 Pa", "pressure") == 1e-300
    for text, quantity, message in [
        ("1e-310 Pa", "pressure", "'1e-310 Pa' is out of range once converted to SI units"),
        ("1e308 kPa", "pressure", "'1e308 kPa' is out of range once converted to SI units"),
        ("abc mm", "length",
         "expected a number with a unit (a length (mm, cm, m, in, ...)), got 'abc mm'"),
        ("1,000.5 kPa", "pressure",
         "expected a number with a unit (a pressure (kPa, Pa, psi, bar, ...)), got '1,000.5 kPa'"),
        ("nan kPa", "pressure", "expected a finite number, got 'nan kPa'"),
    ]:  # fmt: skip
        with pytest.raises(units.UnitProblem) as info:
            units.parse_quantity(text, quantity)
        assert str(info.value) == message
