"""Static equilibrium (section 4.1) against the paper's printed numbers and its own equations."""

from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount import laws
from hydromount.params import EquilibriumOverride, MountParams
from hydromount.simulate import equilibrium


def test_paper_method_reproduces_v2_and_p(params_n):
    eq = equilibrium(params_n)
    # Paper: V2 = 28.251 cc. Eq. (18) with the printed (3-digit) coefficients gives 28.246 cc;
    # 0.02 % apart, within what the rounding of Eq. (16)'s coefficients moves the root.
    np.testing.assert_allclose(eq.V2_m3 / laws.CC_M3, 28.251, rtol=5e-4)
    # Paper: p = 116.4 kPa; Eq. (16) at V2 gives 116.49 kPa (the paper truncates to 116.4).
    assert 116.4 <= eq.p_pa / laws.KPA_PA < 116.5


def test_paper_v1_is_not_what_eq15_gives(params_n):
    """The printed V1 = 0.9920 cc does not satisfy Eq. (15) at p = 116.4 kPa (see
    docs/reproduction.md)."""
    eq = equilibrium(params_n)
    gauge = eq.p_pa - params_n.operating.p_atm_pa
    # our V1 solves Eq. (15) at p to 1e-9 relative
    np.testing.assert_allclose(float(params_n.upper_chamber.gauge_pa(eq.V1_m3)), gauge, rtol=1e-9)
    np.testing.assert_allclose(eq.V1_m3 / laws.CC_M3, 0.7148, atol=1e-4)
    # Eq. (15) at the printed 0.992 cc is 22.6 kPa gauge, not the 15.1 kPa of p - p_atm
    p_at_printed = float(params_n.upper_chamber.gauge_pa(0.992 * laws.CC_M3)) / laws.KPA_PA
    np.testing.assert_allclose(p_at_printed, 22.58, atol=0.01)


def test_balance_of_eq18_holds(params_n):
    for method in ("paper", "exact"):
        eq = equilibrium(params_n, method)
        a_p = params_n.rubber.piston_area_m2
        gauge = eq.p_pa - params_n.operating.p_atm_pa
        moved = eq.V2_m3 + (eq.V1_m3 if method == "exact" else 0.0)
        force = a_p * gauge + params_n.rubber.static_stiffness() * moved / a_p
        np.testing.assert_allclose(force, -params_n.operating.preload_N, rtol=1e-10)
        # Eq. (9): k x + A_p (p_atm - p) = F
        np.testing.assert_allclose(
            params_n.rubber.static_stiffness() * eq.x_m - a_p * gauge,
            params_n.operating.preload_N,
            rtol=1e-10,
        )
    assert equilibrium(params_n, "exact").V2_m3 < equilibrium(params_n, "paper").V2_m3


def test_file_override(params_n):
    p = replace(params_n, equilibrium=EquilibriumOverride(V1_cc=0.992, V2_cc=28.251, p_kPa=116.4))
    eq = equilibrium(p)
    assert eq.method == "override"
    assert eq.to_dict() == pytest.approx({"V1_cc": 0.992, "V2_cc": 28.251, "p_kPa": 116.4})
    partial = equilibrium(replace(params_n, equilibrium=EquilibriumOverride(V2_cc=28.251)))
    # p from Eq. (16) at the given V2, V1 from Eq. (15) at that p
    np.testing.assert_allclose(partial.p_pa / 1e3, 116.4925, atol=1e-3)
    assert partial.overridden == ("V2_cc",)


def test_bad_method(params_n):
    with pytest.raises(ValueError, match="paper"):
        equilibrium(params_n, "approximate")


def test_static_stiffness_key_sets_the_equilibrium_alone(params_n):
    """rubber.static_stiffness_N_m is the k̄_r of Eq. (9): setting it to the dynamic k_r's value
    changes nothing; changing k_r with it set leaves the equilibrium where it was."""
    base = equilibrium(params_n)
    d = params_n.to_dict()
    d["rubber"]["static_stiffness_N_m"] = d["rubber"]["stiffness_N_m"]
    held = MountParams.from_dict(d)
    assert held.rubber.static_stiffness() == params_n.rubber.static_stiffness()
    stiffer = held.with_values({"rubber.stiffness_N_m": 2.3e5})
    eq = equilibrium(stiffer)
    # the same equation with the same k̄_r: equal to the root finder's tolerance
    assert_allclose([eq.V1_m3, eq.V2_m3, eq.p_pa], [base.V1_m3, base.V2_m3, base.p_pa], rtol=1e-12)
    assert "rubber.static_stiffness_N_m" in held.numeric_paths()
