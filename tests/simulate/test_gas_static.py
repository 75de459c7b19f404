"""The gas model's static state (DESIGN.md): V̄1 = V_wall(p̄) + V̄_air (1 − p_atm/p̄)."""

from numpy.testing import assert_allclose

from hydromount.datasets import load_params
from hydromount.simulate import equilibrium


def test_static_state_of_the_gas_set():
    base = equilibrium(load_params("kim-singh-1993-N"))
    gas_params = load_params("kim-singh-1993-N-gas")
    gas = equilibrium(gas_params)
    # Eq. (18) does not involve V̄1 (paper method): p̄ and V̄2 are unchanged
    assert_allclose([gas.p_pa, gas.V2_m3], [base.p_pa, base.V2_m3], rtol=1e-15)
    # the base V̄1 is V_wall(p̄) (Eq. 15 at p̄); the free air adds its compression at p̄
    air = gas_params.upper_chamber.trapped_air_m3
    p_atm = gas_params.operating.p_atm_pa
    assert_allclose(gas.V1_m3, base.V1_m3 + air * (1 - p_atm / gas.p_pa), rtol=1e-12)
