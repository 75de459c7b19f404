"""An independent integration of the gas model for the tests: scipy's LSODA on the plain laws.

It uses only ``reference_laws.gas_chamber_pressure`` (the consistent chamber law solved by its
own Newton code, tests/reference_laws.py), :mod:`hydromount.laws_gas` (the kinetics), the
parameter objects and the static state, never the compiled kernel,
and reaches the periodic state by plain time stepping (many cycles): slow, but a different
road to the same orbit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from reference_laws import gas_chamber_pressure
from scipy.integrate import solve_ivp

from hydromount import laws_gas
from hydromount.simulate import equilibrium


@dataclass
class ReferenceCycle:
    t: np.ndarray
    x: np.ndarray
    F_T: np.ndarray
    p1: np.ndarray
    n: np.ndarray
    cycles: int
    drift: float  # relative change of the state over the last cycle
    drifts: list  # ... over each cycle

    @property
    def loop_area_J(self) -> float:
        xd = np.gradient(self.x, self.t)
        return float(np.trapezoid(self.F_T * xd, self.t))


def reference_cycle(params, frequency_hz, amplitude_m, cycles=40, samples=2001):
    gas = params.upper_chamber.gas
    up, lo = params.upper_chamber, params.lower_chamber
    eq = equilibrium(params)
    p_atm = params.operating.p_atm_pa
    air = up.trapped_air_m3
    total = laws_gas.total_air(air, gas.liquid_volume_m3, gas.bunsen_coefficient, eq.p_pa, p_atm)
    a_p = params.rubber.piston_area_m2
    k_r = float(params.rubber.stiffness(frequency_hz))
    b_r = float(params.rubber.damping(frequency_hz))
    inert = np.array([t.inertance(params.fluid.density_kg_m3) for t in params.track])
    coef = [t.law_si() for t in params.track]
    w = 2 * np.pi * frequency_hz
    X = amplitude_m

    def p1_of(V1, n):
        return float(
            gas_chamber_pressure(
                V1, max(n, 0.0), air, up.exponents, up.coefficients_kPa, p_atm,
                gas.vapour_pressure_pa,
            )
        )  # fmt: skip

    def rhs(t, y):
        V, n, q = y[0], y[1], y[2:]
        x = X * np.sin(w * t)
        p1 = p1_of(eq.V1_m3 + V - a_p * x, n)
        p2 = p_atm + float(lo.gauge_pa(eq.V2_m3 - V))
        drops = [
            a * qj + k * np.sign(qj) * abs(qj) ** m for qj, (a, k, m) in zip(q, coef, strict=True)
        ]
        rate = laws_gas.gas_rate(
            n, p1, total, gas.liquid_volume_m3, gas.bunsen_coefficient, p_atm,
            gas.release_time_s, gas.absorption_time_s,
        )  # fmt: skip
        return [q.sum(), float(rate), *((p2 - p1 - np.array(drops)) / inert)]

    period = 1.0 / frequency_hz
    y = np.array([0.0, air, *np.zeros(len(inert))])
    atol = [1e-13, 1e-14, *[1e-11] * len(inert)]
    drifts = []
    for _ in range(cycles):
        sol = solve_ivp(rhs, (0, period), y, method="LSODA", rtol=1e-9, atol=atol,
                        max_step=period / 400, dense_output=True)  # fmt: skip
        drift = float(np.max(np.abs(sol.y[:2, -1] - y[:2]) / np.array([a_p * X, air + 1e-9])))
        drifts.append(drift)
        y = sol.y[:, -1]
    t = np.linspace(0, period, samples)
    Y = sol.sol(t)
    x = X * np.sin(w * t)
    p1 = np.array(
        [p1_of(eq.V1_m3 + V - a_p * xi, n) for V, n, xi in zip(Y[0], Y[1], x, strict=True)]
    )
    F = k_r * x + b_r * X * w * np.cos(w * t) + a_p * (eq.p_pa - p1)
    return ReferenceCycle(t, x, F, p1, Y[1], cycles, drift, drifts)
