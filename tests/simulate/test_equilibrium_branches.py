"""Static equilibrium: the branch no other test reached (p̄ below p_atm, Eq. 26b inverted),
and the summary table's units."""

from dataclasses import replace

import pytest
from numpy.testing import assert_allclose
from reference_laws import upper_chamber

from hydromount.errors import DomainError, RangeWarning
from hydromount.params import EquilibriumOverride
from hydromount.simulate import equilibrium


def test_equilibrium_below_atmosphere_inverts_the_trapped_air_law(params_n):
    """p̄ below p_atm (a file's override; a tensile preload would give it): V̄1 < 0 comes from
    Eq. (26b) inverted, so the upper law at V̄1 gives back p̄ (rtol 1e-12: closed form)."""
    for p_kpa in (95.0, 60.0):
        p = replace(params_n, equilibrium=EquilibriumOverride(V2_cc=28.251, p_kPa=p_kpa))
        # V̄1 < 0 lies below the wall law's fitted range 0..7.07 cc: said, not refused (issue 10)
        with pytest.warns(RangeWarning, match="outside the range the law was fitted on"):
            eq = equilibrium(p)
        up = params_n.upper_chamber
        assert eq.V1_m3 < 0
        back = upper_chamber(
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


@pytest.mark.parametrize("preload_n", [0.0, 10.0])
def test_no_equilibrium_without_a_compressive_preload(params_n, preload_n):
    p = params_n.with_values({"operating.preload_N": preload_n})
    message = (
        f"no static equilibrium with V2 > 0: the preload F̄ = {preload_n} N does not compress "
        "the mount (Eq. 18 needs −F̄ > 0)"
    )
    with pytest.raises(DomainError) as info:
        equilibrium(p)
    assert str(info.value) == message


def test_a_preload_beyond_the_lower_chambers_range_is_bracketed(params_n):
    """−20 kN needs V̄2 above the 63.6 cc of the lower chamber's range: the root is found by
    widening the bracket, and Eq. (18) holds there (1e-10)."""
    p = params_n.with_values({"operating.preload_N": -20_000.0,
                              "upper_chamber.volume_range_cc.1": 100.0})  # fmt: skip
    # (the upper law's range widened so that V̄1 = 65.6 cc is inside it; V̄2 above the lower
    # law's 63.6 cc is within one range width: a warning naming both numbers, issue 10)
    with pytest.warns(RangeWarning, match="lower_chamber.volume_range_cc"):
        eq = equilibrium(p)
    assert eq.V2_m3 > p.lower_chamber.volume_range_m3[1]
    a_p, k = p.rubber.piston_area_m2, p.rubber.static_stiffness()
    gauge = eq.p_pa - p.operating.p_atm_pa
    assert_allclose(a_p * gauge + k * eq.V2_m3 / a_p, 20_000.0, rtol=1e-10)


def test_no_root_below_one_cubic_metre_is_an_error(params_n):
    """A soft lower law (1e-6 kPa/cc) and −1e9 N: the rubber alone carries k̄ V/A_p = 4e7 N at
    V2 = 1 m^3, short of the preload, so Eq. (18) has no root below it."""
    soft = replace(params_n.lower_chamber, exponents=(1.0,), coefficients_kPa=(1e-6,))
    # (built with replace: the parameter file's plausibility check would refuse −1e9 N first)
    p = replace(params_n, lower_chamber=soft,
                operating=replace(params_n.operating, preload_N=-1e9))  # fmt: skip
    with pytest.raises(DomainError, match="no root") as info:
        equilibrium(p)
    assert str(info.value) == "no static equilibrium: Eq. (18) has no root below V2 = 1 m^3"


def test_equilibrium_just_above_atmosphere_is_on_eq15(params_n):
    """p̄ = p_atm + 0.5 Pa and + 5 Pa: V̄1 > 0 on Eq. (15), which gives p̄ back (1e-6: brentq
    near the law's zero crossing, 3.6e-10 m^3); the trapped-air branch is for p̄ ≤ p_atm only."""
    up = params_n.upper_chamber
    for gauge in (0.5, 5.0):
        p_kpa = (params_n.operating.p_atm_pa + gauge) / 1e3
        eq = equilibrium(
            replace(params_n, equilibrium=EquilibriumOverride(V2_cc=28.251, p_kPa=p_kpa))
        )
        assert eq.V1_m3 > 0
        assert_allclose(float(up.gauge_pa(eq.V1_m3)), gauge, rtol=1e-6)


def test_pressure_alone_in_the_file_sets_both_volumes(params_n):
    """[equilibrium] p_kPa alone: V̄2 inverts Eq. (16) at p̄ (1e-9) and V̄1 Eq. (15); at the
    p̄ that the paper's V̄2 = 28.251 cc gives, V̄2 comes back (1e-9 relative)."""
    lo, up = params_n.lower_chamber, params_n.upper_chamber
    p_atm = params_n.operating.p_atm_pa
    p_bar = p_atm + float(lo.gauge_pa(28.251e-6))
    eq = equilibrium(replace(params_n, equilibrium=EquilibriumOverride(p_kPa=p_bar / 1e3)))
    assert eq.overridden == ("p_kPa",)
    assert_allclose(eq.V2_m3, 28.251e-6, rtol=1e-9)
    assert_allclose(float(lo.gauge_pa(eq.V2_m3)), p_bar - p_atm, rtol=1e-9)
    assert_allclose(float(up.gauge_pa(eq.V1_m3)), p_bar - p_atm, rtol=1e-9)
    assert_allclose(eq.p_pa, p_bar, rtol=1e-15)
