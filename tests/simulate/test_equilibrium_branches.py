"""Static equilibrium: the branch no other test reached (p̄ below p_atm, Eq. 26b inverted),
and the summary table's units."""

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


def test_summary_prints_the_state_in_its_units(params_n):
    """The file's override (V̄1 = 0.992 cc, V̄2 = 28.251 cc, p̄ = 116.4 kPa) printed back in cc,
    kPa and mm, with x̄ from Eq. (9): x̄ = (F̄ + A_p (p̄ − p_atm)) / k̄_r."""
    over = EquilibriumOverride(V1_cc=0.992, V2_cc=28.251, p_kPa=116.4)
    eq = equilibrium(replace(params_n, equilibrium=over))
    a_p, k = params_n.rubber.piston_area_m2, params_n.rubber.static_stiffness()
    x_mm = (params_n.operating.preload_N + a_p * (116.4e3 - params_n.operating.p_atm_pa)) / k * 1e3
    assert eq.summary() == "\n".join(
        [
            "static equilibrium (override; set in the file: V1_cc, V2_cc, p_kPa)",
            "  V1 = 0.9920 cc   upper chamber volume increment",
            "  V2 = 28.2510 cc   lower chamber volume increment",
            "  p  = 116.400 kPa  chamber pressure (absolute)",
            f"  x  = {x_mm:.4f} mm  static deflection (Eq. 9)",
        ]
    )
    assert x_mm < -1.0  # downward, about a millimetre: the units are not off by 1e3
    plain = equilibrium(params_n).summary()
    assert plain.splitlines()[0] == "static equilibrium (paper)"
