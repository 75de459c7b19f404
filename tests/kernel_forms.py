"""The chamber component's kernel laws on arrays for any law (not only a parameter set's), for
the tests of their properties: the package's own code, unlike tests/reference_laws.py."""

from __future__ import annotations

import numpy as np

from hydromount.components.chambers import UPPER, law_section, upper_pressure
from hydromount.components.kernelfn import numpy_form
from hydromount.components.spec import C_AIR, C_HEAD, C_PATM, slot_count

_UPPER = numpy_form(upper_pressure, outputs=2, excluded=(1, 2))


def upper_chamber_pressure(volume_m3, exponents, coefficients_kpa, p_atm_pa, air_m3):
    """p1 [Pa] and dp1/dV1 [Pa/m^3] of ``chambers.upper_pressure`` (Eqs. 15, 26a–b)."""
    head = np.zeros(C_HEAD)
    head[C_PATM], head[C_AIR] = p_atm_pa, air_m3
    c = np.concatenate([head, law_section(exponents, np.asarray(coefficients_kpa) * 1e3)])
    ic = np.zeros(slot_count(), dtype=np.int64)
    ic[UPPER] = C_HEAD
    return _UPPER(volume_m3, c, ic)
