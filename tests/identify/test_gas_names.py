"""The gas model's keys as free parameters of a dynamic fit (units, default bounds)."""

import math

from hydromount.datasets import load_params
from hydromount.identify.dynamic.names import default_bounds, unit_of, validate_free

GAS = "upper_chamber.gas."


def test_gas_keys_are_valid_free_names_with_units_and_bounds():
    p = load_params("kim-singh-1993-N-gas")
    free = [GAS + k for k in ("release_time_ms", "absorption_time_s", "bunsen_coefficient")]
    assert validate_free(p, free) == free
    assert [unit_of(n) for n in free] == ["ms", "s", "-"]
    assert unit_of(GAS + "vapour_pressure_kPa") == "kPa"
    # time constants positive (down to 1e-3 of the start), Ba and p_v non-negative
    assert default_bounds(GAS + "release_time_ms", 10.0) == (0.01, math.inf)
    assert default_bounds(GAS + "absorption_time_s", 0.5) == (0.0005, math.inf)
    assert default_bounds(GAS + "bunsen_coefficient", 0.02) == (0.0, math.inf)
    assert default_bounds(GAS + "vapour_pressure_kPa", 7.4) == (0.0, math.inf)
