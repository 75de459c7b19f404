"""The linearized mount against its closed form (module notes of simulate/linear.py, from the
paper's equations 14–25 linearized by hand), built with ``laws.py`` only.

With C1 = 1/(dp1/dV1), C2 = 1/(dp2/dV2) at V̄1, V̄2, R_j = dΔp_j/dq at q = 0 and
Z(s) = 1 / Σ_j 1/(I_j s + R_j):

    V = A_p x / C1 / (s Z + 1/C1 + 1/C2),   P = A_p x / C1 − (1/C1 + 1/C2) V,
    q_j = P / (I_j s + R_j),   K* = k_r + s b_r + A_p²/C1 − A_p/C1 · V / x .
"""

from dataclasses import replace

import numpy as np
from numpy.testing import assert_allclose
from reference_laws import chamber_slope, track_drop_slope

from hydromount import laws
from hydromount.params import Rubber
from hydromount.simulate.equilibrium import equilibrium
from hydromount.simulate.linear import (
    linear_flows,
    linear_response,
    linear_stiffness,
    track_resonance_hz,
)

# The Jacobian is exact (no differencing) and the solve a 3×3 system: rounding only
RT = 1e-10


def _closed_form(p, eq, f):
    """K* [N/m] and Q_j* = q_j / (s x) [m^2] of the hand-linearized model at f [Hz] (array)."""
    up, lo = p.upper_chamber, p.lower_chamber
    s1 = chamber_slope(eq.V1_m3, up.exponents, up.coefficients_kPa)  # 1/C1
    s2 = chamber_slope(eq.V2_m3, lo.exponents, lo.coefficients_kPa)  # 1/C2
    a_p = p.rubber.piston_area_m2
    s = 2j * np.pi * np.asarray(f, float)
    imp = [laws.inertance(p.fluid.density_kg_m3, t.length_cm * 1e-2, t.area_cm2 * 1e-4) * s
           + track_drop_slope(0.0, *t.law_si()) for t in p.track]  # fmt: skip
    Z = 1.0 / sum(1.0 / z for z in imp)
    V = a_p * s1 / (s * Z + s1 + s2)  # per unit x
    P = a_p * s1 - (s1 + s2) * V
    k_r = np.interp(f, p.rubber.frequency_Hz, p.rubber.stiffness_N_m)
    b_r = np.interp(f, p.rubber.frequency_Hz, p.rubber.damping_N_s_m)
    K = k_r + s * b_r + a_p**2 * s1 - a_p * s1 * V
    Q = np.stack([P / z / s for z in imp], axis=-1)
    return K, Q


def _damped(params_n):
    """Different linear terms a_j on the two paths (R_1 ≠ R_2), a rubber table."""
    t1, t2 = params_n.track
    t1 = replace(t1, law="linear-quadratic", linear_kPa_per_lpm=2.0)
    t2 = replace(t2, law="linear-quadratic", linear_kPa_per_lpm=0.7)
    rubber = Rubber(5.027e-3, (1.8e5, 2.2e5, 2.6e5), (50.0, 120.0, 200.0), (1.0, 20.0, 50.0))
    return replace(params_n, track=(t1, t2), rubber=rubber)


def test_stiffness_and_flows_are_the_closed_form_for_an_array_of_frequencies(params_n):
    """K* and Q_j* on a 2-D array of frequencies with a repeat (each computed once, put back in
    place): the closed form at each, to rounding."""
    p = _damped(params_n)
    eq = equilibrium(p)
    f = np.array([[3.0, 21.0, 45.0], [21.0, 8.5, 3.0]])
    K_ref, Q_ref = _closed_form(p, eq, f)
    K = linear_stiffness(p, f)
    assert K.shape == (2, 3)
    assert_allclose(K, K_ref, rtol=RT)
    Q = linear_flows(p, f)
    assert Q.shape == (2, 3, 2)
    assert_allclose(Q, Q_ref, rtol=RT)
    Kr, Y, lay = linear_response(p, f)
    assert_allclose(Kr, K_ref, rtol=RT)
    assert Y.shape == (2, 3, 3)
    assert lay.state_names == ("V", "q_i1", "q_i2")
    # y/x: V and the flows per unit stroke
    assert_allclose(Y[..., 1:] / (2j * np.pi * f[..., None]), Q_ref, rtol=RT)
    k = linear_stiffness(p, 8.5)
    assert type(k) is complex
    assert_allclose(k, _closed_form(p, eq, 8.5)[0], rtol=RT)


def test_the_given_static_state_is_the_one_linearized_about(params_n):
    """eq = the exact equilibrium (V̄1 in the balance) gives the closed form at its volumes, not
    at the paper's: C1 and C2 differ between the two."""
    p = _damped(params_n)
    exact = equilibrium(p, "exact")
    paper = equilibrium(p)
    assert abs(exact.V2_m3 / paper.V2_m3 - 1) > 1e-3
    f = np.array([5.0, 30.0])
    K_ref, Q_ref = _closed_form(p, exact, f)
    assert_allclose(linear_stiffness(p, f, eq=exact), K_ref, rtol=RT)
    assert_allclose(linear_flows(p, f, eq=exact), Q_ref, rtol=RT)
    assert np.all(np.abs(linear_stiffness(p, f) / K_ref - 1) > 1e-6)


def test_track_resonance_is_sqrt_of_the_chamber_stiffnesses_over_the_inertance(params_n):
    """f_t = √((1/C1 + 1/C2) Σ 1/I_j) / 2π with the laws' slopes and I = ρ l / A, and at a
    given static state; 21.5 Hz for code N (linear.py's test of the quadratic law)."""
    for eq in (equilibrium(params_n), equilibrium(params_n, "exact")):
        up, lo = params_n.upper_chamber, params_n.lower_chamber
        s1 = chamber_slope(eq.V1_m3, up.exponents, up.coefficients_kPa)
        s2 = chamber_slope(eq.V2_m3, lo.exponents, lo.coefficients_kPa)
        inv_i = sum(1 / laws.inertance(1059.0, t.length_cm * 1e-2, t.area_cm2 * 1e-4)
                    for t in params_n.track)  # fmt: skip
        ft = np.sqrt((s1 + s2) * inv_i) / (2 * np.pi)
        got = track_resonance_hz(params_n, eq=eq)
        assert type(got) is float
        assert_allclose(got, ft, rtol=1e-12)
    assert abs(track_resonance_hz(params_n) - 21.5) < 0.1
