"""The governing equations of section 4.2 (Eqs. 14, 19–26) as plain functions.

States: V, the volume moved from the lower chamber (#2) to the upper chamber (#1), and the
flows q_j of the track paths (positive #2 → #1).  The input is the stroke x(t) (up positive)
and its velocity ẋ(t).  Then

    V1 = V̄1 + V − A_p x                               (Eq. 25)
    V2 = V̄2 − V                                       (Eq. 23)
    dV/dt = Σ_j q_j                                   (Eq. 22)
    p1 = p_atm + p1(V1) for V1 > 0, p_atm V̄_air / (V̄_air + |V1|) for V1 ≤ 0   (Eq. 26)
    p2 = p_atm + p2(V2)                               (Eqs. 16, 24)
    I_j dq_j/dt = p2 − p1 − Δp_j(q_j)                 (Eqs. 19–20), I_j = ρ l_j / A_j (Eq. 21)
    F_T = k_r x + b_r ẋ + A_p (p̄ − p1)                (Eq. 14)

:class:`System` holds the numbers of one parameter set at one frequency (k_r, b_r are taken at
the excitation frequency), packed as arrays for the integrators in :mod:`.kernel`.  The
functions here are vectorized: every argument may carry trailing "lane" axes (several
amplitudes or operating points at once).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .. import laws
from ..errors import InputError
from ..params import MountParams
from .equilibrium import Equilibrium, equilibrium

__all__ = [
    "System",
    "chamber_volumes",
    "lower_pressure",
    "rhs",
    "system",
    "track_drops",
    "transmitted_force",
    "upper_pressure",
]


@dataclass(frozen=True)
class System:
    """The model's numbers at one excitation frequency, in SI.

    Chamber laws are kept as p − p_atm = Σ c_k v^e_k with v = V / 1 cc and c_k in [Pa] (the
    file's kPa coefficients × 1000), which keeps the numbers well scaled.
    """

    frequency_hz: float
    piston_area_m2: float
    k_r_N_m: float
    b_r_N_s_m: float
    p_atm_pa: float
    p_bar_pa: float
    V1_bar_m3: float
    V2_bar_m3: float
    air_m3: float
    upper_exponents: np.ndarray
    upper_coefficients_pa: np.ndarray
    lower_exponents: np.ndarray
    lower_coefficients_pa: np.ndarray
    inertance: np.ndarray  # I_j [kg/m^4]
    track_a: np.ndarray  # a_j [Pa s/m^3]
    track_k: np.ndarray  # k_j [Pa (s/m^3)^n]
    track_n: np.ndarray  # n_j [-]
    upper_range_m3: tuple[float, float]
    lower_range_m3: tuple[float, float]
    path_names: tuple[str, ...]

    @property
    def omega(self) -> float:
        """ω = 2π f [rad/s]."""
        return 2.0 * np.pi * self.frequency_hz

    @property
    def n_paths(self) -> int:
        return len(self.inertance)


def system(params: MountParams, frequency_hz: float, eq: Equilibrium | None = None) -> System:
    """Pack a parameter set at one frequency (k_r(f), b_r(f) interpolated) for the integrators.

    Parameters
    ----------
    params : MountParams
    frequency_hz : float
        Excitation frequency [Hz].
    eq : Equilibrium, optional
        The static state; default :func:`~hydromount.simulate.equilibrium` (``paper``).
    """
    if params.upper_chamber.gas is not None:  # never run the gas model as the paper's silently
        raise InputError(
            "the gas model is not simulated by this kernel yet (see docs/gas-release.md)",
            key="upper_chamber.gas",
        )
    eq = equilibrium(params) if eq is None else eq
    rho = params.fluid.density_kg_m3
    laws_si = [p.law_si() for p in params.track]
    up, lo = params.upper_chamber, params.lower_chamber
    return System(
        frequency_hz=float(frequency_hz),
        piston_area_m2=params.rubber.piston_area_m2,
        k_r_N_m=float(params.rubber.stiffness(frequency_hz)),
        b_r_N_s_m=float(params.rubber.damping(frequency_hz)),
        p_atm_pa=params.operating.p_atm_pa,
        p_bar_pa=eq.p_pa,
        V1_bar_m3=eq.V1_m3,
        V2_bar_m3=eq.V2_m3,
        air_m3=up.trapped_air_m3,
        upper_exponents=np.asarray(up.exponents, float),
        upper_coefficients_pa=np.asarray(up.coefficients_kPa, float) * laws.KPA_PA,
        lower_exponents=np.asarray(lo.exponents, float),
        lower_coefficients_pa=np.asarray(lo.coefficients_kPa, float) * laws.KPA_PA,
        inertance=np.array([p.inertance(rho) for p in params.track]),
        track_a=np.array([law[0] for law in laws_si]),
        track_k=np.array([law[1] for law in laws_si]),
        track_n=np.array([law[2] for law in laws_si]),
        upper_range_m3=up.volume_range_m3,
        lower_range_m3=lo.volume_range_m3,
        path_names=tuple(p.name for p in params.track),
    )


def _series(v_cc, exponents, coefficients_pa):
    """Σ c_k v^e_k and its derivative d/dv, for v ≥ 0 (any shape)."""
    v = np.asarray(v_cc, float)[..., None]
    value = (coefficients_pa * np.power(v, exponents)).sum(axis=-1)
    keep = exponents != 0
    e, c = exponents[keep], coefficients_pa[keep]
    slope = (c * e * np.power(v, e - 1.0)).sum(axis=-1) if e.size else np.zeros_like(v[..., 0])
    return value, slope


def upper_pressure(V1_m3: ArrayLike, s: System, slope: bool = False):
    """Absolute p1 (Eqs. 15, 26a–b) [Pa]; with ``slope`` also dp1/dV1 [Pa/m^3]."""
    v1 = np.asarray(V1_m3, float)
    pos = v1 > 0.0
    value, dvalue = _series(
        np.where(pos, v1, 0.0) / laws.CC_M3, s.upper_exponents, s.upper_coefficients_pa
    )
    neg = np.minimum(v1, 0.0)
    air = s.p_atm_pa * s.air_m3 / (s.air_m3 - neg)
    p1 = np.where(pos, s.p_atm_pa + value, air)
    if not slope:
        return p1
    dp1 = np.where(pos, dvalue / laws.CC_M3, s.p_atm_pa * s.air_m3 / (s.air_m3 - neg) ** 2)
    return p1, dp1


def lower_pressure(V2_m3: ArrayLike, s: System, slope: bool = False):
    """Absolute p2 (Eqs. 16, 24) [Pa] for V2 > 0; with ``slope`` also dp2/dV2 [Pa/m^3]."""
    value, dvalue = _series(
        np.asarray(V2_m3, float) / laws.CC_M3, s.lower_exponents, s.lower_coefficients_pa
    )
    if not slope:
        return s.p_atm_pa + value
    return s.p_atm_pa + value, dvalue / laws.CC_M3


def chamber_volumes(V_m3: ArrayLike, x_m: ArrayLike, s: System):
    """(V1, V2) from the transferred volume and the stroke (Eqs. 23, 25) [m^3]."""
    V = np.asarray(V_m3, float)
    return s.V1_bar_m3 + V - s.piston_area_m2 * np.asarray(x_m, float), s.V2_bar_m3 - V


def track_drops(q_m3_s: ArrayLike, s: System):
    """Δp_j(q_j) of each path; ``q`` has the path axis first [Pa] (Eqs. 19–20, Table 1)."""
    q = np.asarray(q_m3_s, float)
    shape = (-1,) + (1,) * (q.ndim - 1)
    a, k, n = (arr.reshape(shape) for arr in (s.track_a, s.track_k, s.track_n))
    return a * q + k * np.sign(q) * np.abs(q) ** n


def transmitted_force(x_m, xdot_m_s, p1_pa, s: System):
    """F_T = k_r x + b_r ẋ + A_p (p̄ − p1) (Eq. 14) [N]."""
    return (
        s.k_r_N_m * np.asarray(x_m)
        + s.b_r_N_s_m * np.asarray(xdot_m_s)
        + s.piston_area_m2 * (s.p_bar_pa - np.asarray(p1_pa))
    )


def rhs(t_s: float, state: ArrayLike, inputs: tuple, s: System) -> np.ndarray:
    """Time derivative of the state (V, q_1, …, q_J) (Eqs. 19–26).

    Parameters
    ----------
    t_s : float
        Time [s] (unused: the input carries the time dependence).
    state : array_like, shape (1 + J, ...)
        V [m^3] and the path flows q_j [m^3/s]; trailing axes are lanes.
    inputs : (x, xdot)
        Stroke [m] and its velocity [m/s], broadcastable to the lanes.
    s : System

    Returns
    -------
    numpy.ndarray, shape (1 + J, ...)
        dV/dt [m^3/s] and dq_j/dt [m^3/s^2].
    """
    y = np.asarray(state, float)
    V, q = y[0], y[1:]
    V1, V2 = chamber_volumes(V, inputs[0], s)
    dp = lower_pressure(V2, s) - upper_pressure(V1, s)
    shape = (-1,) + (1,) * (q.ndim - 1)
    dq = (dp - track_drops(q, s)) / s.inertance.reshape(shape)
    return np.concatenate([q.sum(axis=0)[None], dq])
