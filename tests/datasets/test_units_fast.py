"""The table of common units that spares pint's import equals pint's own conversion."""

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
