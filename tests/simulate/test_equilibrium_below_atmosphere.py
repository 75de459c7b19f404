"""Static equilibrium on the branch no other test reaches: p̄ below p_atm (Eq. 26b inverted)."""

from dataclasses import replace

from numpy.testing import assert_allclose

from hydromount import laws
from hydromount.params import EquilibriumOverride
from hydromount.simulate import equilibrium


def test_equilibrium_below_atmosphere_inverts_the_trapped_air_law(params_n):
    """p̄ below p_atm (a file's override; a tensile preload would give it): V̄1 < 0 comes from
    Eq. (26b) inverted, so the upper law at V̄1 gives back p̄ (rtol 1e-12: closed form)."""
    for p_kpa in (95.0, 60.0):
        p = replace(params_n, equilibrium=EquilibriumOverride(V2_cc=28.251, p_kPa=p_kpa))
        eq = equilibrium(p)
        up = params_n.upper_chamber
        assert eq.V1_m3 < 0
        back = laws.upper_chamber_pressure(
            eq.V1_m3, up.exponents, up.coefficients_kPa, params_n.operating.p_atm_pa,
            up.trapped_air_m3,
        )  # fmt: skip
        assert_allclose(back, p_kpa * 1e3, rtol=1e-12)
    # exactly p_atm: V̄1 = 0 on both branches
    atm = EquilibriumOverride(V2_cc=28.251, p_kPa=101.325)
    at = equilibrium(replace(params_n, equilibrium=atm))
    assert at.V1_m3 == 0.0
