"""The static equilibrium's representations and refusals: its repr and table in their units, the
zero crossing of a chamber law against a search written with ``laws.py``, and each refusal's
message naming the key, the file and the numbers."""

from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose
from reference_laws import chamber_gauge

from hydromount.components.chambers import chamber_volume
from hydromount.errors import DomainError, InputError, RangeWarning
from hydromount.params import EquilibriumOverride
from hydromount.simulate.equilibrium import Equilibrium, _zero_crossing, equilibrium


def _refused(params):
    """The InputError that equilibrium() raises for ``params``."""
    with pytest.raises(InputError) as info:
        equilibrium(params)
    return info.value


def test_repr_and_table_are_in_cc_kpa_and_mm():
    """Made-up numbers, each in its display unit: 1.5 cc, 20 cc, 110 kPa, −3.25 mm."""
    eq = Equilibrium(1.5e-6, 20e-6, 110e3, -3.25e-3, "exact", ("V2_cc",))
    assert repr(eq) == "Equilibrium(V1_cc=1.5, V2_cc=20, p_kPa=110, x_mm=-3.25, method='exact')"
    df = eq.to_pandas()
    assert list(df.columns) == ["V1 [cc]", "V2 [cc]", "p [kPa]", "x [mm]"]
    assert_allclose(df.iloc[0].to_numpy(), [1.5, 20.0, 110.0, -3.25], rtol=1e-12)
    assert len(df) == 1
    assert eq.to_dict() == pytest.approx({"V1_cc": 1.5, "V2_cc": 20.0, "p_kPa": 110.0})
    # six digits of each, in its unit: 1.2345649 cc rounds down, 1 ppm more would round up
    near = Equilibrium(1.2345649e-6, 28.765449e-6, 116.4872e3, -5.61894e-3, "paper")
    assert repr(near) == ("Equilibrium(V1_cc=1.23456, V2_cc=28.7654, p_kPa=116.487, "
                          "x_mm=-5.61894, method='paper')")  # fmt: skip


def _first_positive(exponents, coefficients):
    """The first 1e-15 · 2^k m^3 where the law is positive (stopping at 1e-3 m^3)."""
    v = 1e-15
    while chamber_gauge(v, exponents, coefficients) <= 0 and v < 1e-3:
        v *= 2
    return v


def test_zero_crossing_is_the_first_doubling_step_above_zero(params_n):
    """Eq. (15) dips below zero up to (6.4/29.2)^6 cc = 1.1e-4 cc: the search stops at the
    first doubling step past it; Eq. (16) is positive from the start (1e-15 m^3); a law that is
    negative up to 10 cc stops at the 1e-3 m^3 guard."""
    up, lo = params_n.upper_chamber, params_n.lower_chamber
    v = _zero_crossing(up)
    assert v == _first_positive(up.exponents, up.coefficients_kPa)
    assert 1.1e-10 < v < 2 * 1.12e-10
    assert _zero_crossing(lo) == 1e-15
    neg = replace(lo, exponents=(1.0, 2.0), coefficients_kPa=(-10.0, 1.0))  # positive above 10 cc
    v = _zero_crossing(neg)
    assert v == _first_positive((1.0, 2.0), (-10.0, 1.0))
    assert 10e-6 < v < 20e-6
    never = replace(lo, exponents=(1.0,), coefficients_kPa=(-1.0,))
    assert 1e-3 <= _zero_crossing(never) < 2e-3


def test_a_pressure_the_lower_law_cannot_reach(params_n):
    """p̄ twice what Eq. (16) gives at four times its 63.6 cc, and p̄ = p_atm (the law is
    positive above V = 0): refused, naming the key, the file and p̄ − p_atm."""
    g_top = float(params_n.lower_chamber.gauge_pa(4 * 63.6e-6))
    high = 2 * (101_325.0 + g_top)
    for p_kpa, gauge in ((high / 1e3, high - 101_325.0), (101.325, 0.0)):
        p = replace(params_n, equilibrium=EquilibriumOverride(p_kPa=p_kpa))
        err = _refused(p)
        assert err.key == "equilibrium.p_kPa"
        assert err.file == "<built-in kim-singh-1993-N>"
        assert err.message == (
            f"the lower chamber law (Eq. 16) does not reach p̄ − p_atm = {gauge / 1e3:.4g} kPa "
            "for V2 up to four times its fitted range"
        )


def test_an_upper_law_that_never_reaches_the_static_pressure(params_n):
    """Eq. (15) replaced by 1e-9 kPa/cc · V1 (1 Pa at 1 m^3): no V̄1 gives p̄ = 116.5 kPa; the
    message gives p̄ − p_atm, the law's value at the top of its fitted range and the key."""
    up = replace(params_n.upper_chamber, exponents=(1.0,), coefficients_kPa=(1e-9,))
    p = replace(params_n, upper_chamber=up)
    gauge = equilibrium(params_n).p_pa - 101_325.0
    err = _refused(p)
    assert err.key == "upper_chamber.coefficients_kPa"
    assert err.file == "<built-in kim-singh-1993-N>"
    assert err.message == (
        "no static V̄1: the upper chamber law (Eq. 15) never reaches the static pressure "
        f"p̄ − p_atm = {gauge / 1e3:.4g} kPa for V1 up to 1 m^3 (it gives "
        f"{7.07e-9:.4g} kPa at V1 = 7.07 cc, the top of its fitted range); a chamber's pressure "
        "must rise as it fills"
    )


def test_a_lower_law_below_atmosphere_where_the_rubber_alone_carries_the_load(params_n):
    """Eq. (16) replaced by −1 kPa/cc · V2 + 5.26e-3 V2^2.5 (positive above 36 cc): the rubber
    alone carries k̄_r V2 / A_p > 1200 N there, so no root; the message names the negative
    coefficient, the crossing and the force (written with laws.py's search)."""
    lo = replace(params_n.lower_chamber, exponents=(1.0, 2.5), coefficients_kPa=(-1.0, 5.26e-3))
    p = replace(params_n, lower_chamber=lo)
    v = _first_positive((1.0, 2.5), (-1.0, 5.26e-3))
    assert 2e5 * v / 5.027e-3 > 1200.0
    err = _refused(p)
    assert err.key == "lower_chamber.coefficients_kPa"
    assert err.file == "<built-in kim-singh-1993-N>"
    assert err.message == (
        "no static equilibrium: the lower chamber law (Eq. 16) gives p2 < p_atm for V2 "
        f"below {v / 1e-6:.4g} cc (negative coefficients: lower_chamber.coefficients_kPa.0 = -1), "
        f"and there the rubber alone, k̄_r V2 / A_p = {2e5 * v / 5.027e-3:.4g} N, already "
        "exceeds the load −F̄ = 1200 N; a lower chamber's pressure rises from p_atm as it fills"
    )


def test_exact_and_paper_roots_against_brentq_on_the_laws(params_n):
    """Eq. (18) as printed (V̄2 alone) and with V̄1 kept, solved by scipy's brentq on the laws
    (V̄1 from Eq. 15 by chambers.chamber_volume): the same V̄1, V̄2, p̄ to 1e-9."""
    from scipy.optimize import brentq

    up, lo = params_n.upper_chamber, params_n.lower_chamber
    a_p, k, load = 5.027e-3, 2e5, 1200.0

    def v1_of(g):
        return chamber_volume(g, up.exponents, up.coefficients_kPa, (2e-10, 7.07e-6))

    for method in ("paper", "exact"):

        def balance(v2, method=method):
            g = chamber_gauge(v2, lo.exponents, lo.coefficients_kPa)
            extra = float(v1_of(g)) if method == "exact" else 0.0
            return a_p * g + k * (v2 + extra) / a_p - load

        v2 = brentq(balance, 20e-6, 40e-6, xtol=1e-18, rtol=1e-14)
        g = float(chamber_gauge(v2, lo.exponents, lo.coefficients_kPa))
        eq = equilibrium(params_n, method)
        assert eq.method == method
        assert_allclose([eq.V2_m3, eq.p_pa, eq.V1_m3], [v2, 101_325.0 + g, float(v1_of(g))],
                        rtol=1e-9)  # fmt: skip
        assert_allclose(eq.x_m, (-load + a_p * g) / k, rtol=1e-9)  # Eq. (9)
    with pytest.raises(
        ValueError, match=r"^method 'approximate' is not one of \('paper', 'exact'\)$"
    ):
        equilibrium(params_n, "approximate")
    assert np.isfinite(equilibrium(params_n).x_m)


def test_the_upper_bracket_widens_to_about_one_cubic_metre_and_no_further(params_n):
    """A linear upper law 1.5 kPa/cc reaches p̄ − p_atm = 15.16 kPa at 10.1 cc, beyond its
    fitted 7.07 cc: the bracket widens and V̄1 = gauge / c (a RangeWarning names it, the range
    and the preload that set it).  The bracket doubles from 7.07 cc while below 1 m^3, so it
    ends at 7.07 cc · 2^18 = 1.85 m^3: a law that needs 2.5 m^3 is refused by the search."""
    gauge = equilibrium(params_n).p_pa - 101_325.0
    up = replace(params_n.upper_chamber, exponents=(1.0,), coefficients_kPa=(1.5,))
    with pytest.warns(
        RangeWarning, match=r"V̄1 = 10\.11 cc .*set by operating\.preload_N = -1200\)$"
    ):
        eq = equilibrium(replace(params_n, upper_chamber=up))
    assert_allclose(eq.V1_m3, gauge / 1.5e3 * 1e-6, rtol=1e-9)
    c = gauge / 1e3 / 2.5e6  # kPa per cc: p̄ reached at 2.5 m^3
    far = replace(params_n.upper_chamber, exponents=(1.0,), coefficients_kPa=(c,))
    err = _refused(replace(params_n, upper_chamber=far))
    assert err.message.startswith("no static V̄1: the upper chamber law (Eq. 15) never")


def _neg_law(params_n):
    """Eq. (16) replaced by −1 kPa/cc · V2 + 5.26e-3 V2^2.5 + 0 · V2^3: negative up to 36 cc."""
    lo = replace(params_n.lower_chamber, exponents=(1.0, 2.5, 3.0),
                 coefficients_kPa=(-1.0, 5.26e-3, 0.0))  # fmt: skip
    v = _first_positive((1.0, 2.5, 3.0), (-1.0, 5.26e-3, 0.0))
    g = float(chamber_gauge(v, (1.0, 2.5, 3.0), (-1.0, 5.26e-3, 0.0)))
    rubber = 5.027e-3 * g + 2e5 * v / 5.027e-3  # the balance at the crossing, without the load
    return replace(params_n, lower_chamber=lo), v, rubber


def test_a_zero_coefficient_is_not_named_negative(params_n):
    """Only c < 0 is listed (the 0 · V2^3 term is not)."""
    p, _v, _ = _neg_law(params_n)
    err = _refused(p)
    assert "(negative coefficients: lower_chamber.coefficients_kPa.0 = -1)," in err.message


@pytest.mark.parametrize("margin", [0.5, 1e-3])
def test_the_law_below_atmosphere_is_blamed_whenever_the_balance_is_positive(params_n, margin):
    """The balance at the crossing 0.5 N and 1 mN above zero (the load set just below what the
    crossing carries): still the lower law's fault, an InputError, not the preload's."""
    p, _v, rubber = _neg_law(params_n)
    p = replace(p, operating=replace(p.operating, preload_N=-(rubber - margin)))
    err = _refused(p)
    assert err.key == "lower_chamber.coefficients_kPa"


def test_a_tiny_compressive_preload_on_a_law_below_atmosphere(params_n):
    """−F̄ = 0.5 N > 0 with the negative law: the law is blamed (InputError); −F̄ = 0: the
    preload is (DomainError, Eq. 18 needs −F̄ > 0)."""
    p, _v, _ = _neg_law(params_n)
    with pytest.raises(InputError):
        equilibrium(replace(p, operating=replace(p.operating, preload_N=-0.5)))
    with pytest.raises(DomainError, match="does not compress the mount"):
        equilibrium(replace(p, operating=replace(p.operating, preload_N=0.0)))


def test_no_lower_root_between_one_and_two_cubic_metres(params_n):
    """A soft lower law (1e-6 kPa/cc) whose root lies at 1.5 m^3 (−F̄ = 1.5 m^3 · (k̄/A_p + A_p ·
    1 kPa/m^3)): beyond the 1 m^3 the search stops at, so refused."""
    soft = replace(params_n.lower_chamber, exponents=(1.0,), coefficients_kPa=(1e-6,))
    load = 1.5 * (2e5 / 5.027e-3 + 5.027e-3 * 1e-6 * 1e3 * 1e6)
    p = replace(params_n, lower_chamber=soft,
                operating=replace(params_n.operating, preload_N=-load))  # fmt: skip
    with pytest.raises(DomainError) as info:
        equilibrium(p)
    assert str(info.value) == "no static equilibrium: Eq. (18) has no root below V2 = 1 m^3"


def test_a_pressure_between_four_and_five_times_the_range_is_refused(params_n):
    """p̄ − p_atm between Eq. (16) at 4 × 63.6 cc and at 5 ×: refused (the search is up to four
    times the fitted range)."""
    lo = params_n.lower_chamber
    g4, g5 = float(lo.gauge_pa(4 * 63.6e-6)), float(lo.gauge_pa(5 * 63.6e-6))
    assert g5 > g4
    p_kpa = (101_325.0 + (g4 + g5) / 2) / 1e3
    err = _refused(replace(params_n, equilibrium=EquilibriumOverride(p_kPa=p_kpa)))
    assert err.key == "equilibrium.p_kPa"


def test_every_negative_coefficient_is_named(params_n):
    """Two negative terms (−1 kPa/cc · V2, −0.1 kPa/cc^1.5 · V2^1.5) are both listed, comma
    separated, in the order of the file."""
    lo = replace(params_n.lower_chamber, exponents=(1.0, 1.5, 2.5),
                 coefficients_kPa=(-1.0, -0.1, 5.26e-3))  # fmt: skip
    err = _refused(replace(params_n, lower_chamber=lo))
    listed = ("(negative coefficients: lower_chamber.coefficients_kPa.0 = -1, "
              "lower_chamber.coefficients_kPa.1 = -0.1), and there")  # fmt: skip
    assert listed in err.message
