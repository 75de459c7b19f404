"""The FMU's time stepper on the model specification: the layout's states, the static state and
the outputs of every built-in set, against the plain laws (not the compiled kernel)."""

import numpy as np
import pytest
from reference_laws import gas_chamber_pressure

from hydromount.datasets import BUILTIN_SETS, load_params
from hydromount.export.stepper import TimeStepper, outputs_of
from hydromount.simulate import equilibrium

STATES = {
    "kim-singh-1993-N": ("V", "q_i1", "q_i2"),
    "kim-singh-1993-A": ("V", "q_i1", "q_i2"),
    "kim-singh-1993-N-decoupler": ("V", "q_i1", "q_i2", "x_d", "v_d"),
    "kim-singh-1993-N-gas": ("V", "q_i1", "q_i2", "dn"),
}
EXTRA = {"kim-singh-1993-N-decoupler": ["x_d"], "kim-singh-1993-N-gas": ["n"]}


def test_every_builtin_set_is_covered():
    assert set(STATES) == set(BUILTIN_SETS)


@pytest.fixture(scope="module", params=sorted(BUILTIN_SETS))
def stepper(request):
    return request.param, TimeStepper(load_params(request.param))


def test_states_and_outputs_come_from_the_layout(stepper):
    name, st = stepper
    assert st.state_names == STATES[name]
    assert st.state.shape == (len(STATES[name]),)
    assert [o.name for o in outputs_of(load_params(name))] == ["F_T", "p1", *EXTRA.get(name, [])]


def test_static_state_is_a_rest_point(stepper):
    # at the static equilibrium (the layout's zero state, x = 0) the mount is at rest: every
    # derivative vanishes, p1 = p2 = p-bar, F_T = 0 about the preload, the plate is centred and
    # the free air is the static V-bar_air (section 4.1; DESIGN.md "Model extensions")
    name, st = stepper
    params = load_params(name)
    eq = equilibrium(params)
    st.reset()
    f = st._eval(st.state, 0.0, 0.0, 0.0)
    w = 2 * np.pi * 10.0
    scale = st.layout.scales(np.array([1e-3]), w, st.system)[0]
    # what is left is the roundoff of p2 - p1 (~1e-11 Pa of p-bar ~ 1e5 Pa) driving the flows
    # and the plate: the change over 1/w is < 1e-12 of each state's size at 1 mm, 10 Hz
    np.testing.assert_allclose(f / w / scale, 0.0, atol=1e-12)
    v = st.values(0.0, 0.0)
    assert v["p1"] == pytest.approx(eq.p_pa, rel=1e-12)
    assert v["F_T"] == pytest.approx(0.0, abs=1e-8)  # A_p * 1e-11 Pa of roundoff
    if "x_d" in v:
        assert v["x_d"] == 0.0
    if "n" in v:
        assert v["n"] == pytest.approx(params.upper_chamber.trapped_air_m3, rel=1e-15)


def test_outputs_are_the_models_laws(stepper):
    # away from rest: p1 from the plain laws at V1 = V1-bar + V - A_p x (+ A_d x_d) (Eq. 25) --
    # Eq. (15) for the base model and the decoupler, the consistent law with the free air n for
    # the gas model (tests/reference_laws.py, its own Newton code) -- and F_T from Eq. (14)
    name, st = stepper
    params = load_params(name)
    eq, s = st.equilibrium, st.system
    x, xdot = -0.1e-3, 0.05
    y = np.zeros(st.layout.n_states)
    y[st.layout.slot("V")] = 0.4e-6
    v1 = eq.V1_m3 + 0.4e-6 - s.piston_area_m2 * x
    if st.layout.has("decoupler"):
        y[st.layout.slot("x_d")] = 0.2e-3
        v1 += params.section("decoupler").area_m2 * 0.2e-3
    up = params.upper_chamber
    if st.layout.has("gas"):
        y[st.layout.slot("dn")] = 0.3e-6  # 0.3 cc of air released: a different p1 from Eq. (15)
        n = up.trapped_air_m3 + 0.3e-6
        p1 = float(gas_chamber_pressure(
            v1, n, up.trapped_air_m3, up.exponents, up.coefficients_kPa, s.p_atm_pa,
            up.gas.vapour_pressure_pa))  # fmt: skip
        assert abs(p1 - (s.p_atm_pa + float(up.gauge_pa(v1)))) > 1e3  # the laws differ here
    else:
        p1 = s.p_atm_pa + float(up.gauge_pa(v1))
    st.state = y
    v = st.values(x, xdot)
    assert v["p1"] == pytest.approx(p1, rel=1e-10)  # the Newton solves' tolerance
    F = s.k_r_N_m * x + s.b_r_N_s_m * xdot + s.piston_area_m2 * (eq.p_pa - p1)
    assert v["F_T"] == pytest.approx(F, rel=1e-9)
    if "x_d" in v:
        assert v["x_d"] == 0.2e-3
    if "n" in v:
        assert v["n"] == pytest.approx(up.trapped_air_m3 + 0.3e-6, rel=1e-15)
