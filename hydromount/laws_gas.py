"""Gas in the upper chamber: released and absorbed air, and vapour cavitation (plain functions).

The paper's model (Eq. 26) gives the upper chamber a fixed amount of trapped air V̄_air that only
acts below p_atm (Eq. 26b), and lets p1 fall to nearly zero absolute.  Section 5.4 of the paper
names what is missing: gas released from the liquid at low pressure, absorbed again at high
pressure, and the vapour pressure as a floor.  docs/gas-release.md
fixes the model implemented here.  With n the free air as its volume at p_atm (normal volume):

    V1 = V_wall(p1) + V̄_air − p_atm n / p1           the consistent chamber law, solved for p1
    p1 ← max(p1, p_v)                                 the vapour-pressure floor
    N  = V̄_air + V_l Ba p̄ / p_atm                     total air (dissolved at saturation at rest)
    dn/dt = D / τ,  D = N − n − V_l Ba p1 / p_atm     τ = τ_r for D > 0 (release), τ_a otherwise

V_wall(p1) is the inverse of the rising branch of Eq. (15) for p1 > p_atm and 0 below (the wall
is rigid below p_atm, as in the paper).  The static state has n = V̄_air and
V̄1 = V_wall(p̄) + V̄_air (1 − p_atm / p̄).  With n = V̄_air fixed and V1 < 0 the law is Eq. (26b).

All functions take and return SI ([Pa] absolute, [m^3], [s]); the chamber law's coefficients are
the file's ``coefficients_kPa`` (kPa per cc^e).  :func:`solve_core` is written in plain scalar
arithmetic so that the compiled kernel can use the very same function (numba ``njit``).

References
----------
Kim, G. and Singh, R. (1993), sections 3.1 (V_l = 40 cc), 5.3–5.4; Henry's law with a Bunsen
coefficient; first-order release/absorption kinetics as in hydraulic-system cavitation models.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .laws import CC_M3, KPA_PA

__all__ = [
    "VAPOUR_PRESSURE_40C_PA",
    "absorption_stops",
    "gas_chamber_pressure",
    "gas_rate",
    "solve_core",
    "static_upper_volume",
    "supersaturation",
    "total_air",
    "wall_onset",
    "wall_volume",
]

#: Vapour pressure of water at 40 °C [Pa] (the default floor and cavitation threshold).
VAPOUR_PRESSURE_40C_PA = 7.4e3

_NEWTON_ITERATIONS = 60


def _coefficients_pa(exponents: Sequence[float], coefficients_kpa: Sequence[float]):
    e = np.ascontiguousarray(exponents, dtype=float)
    c = np.ascontiguousarray(coefficients_kpa, dtype=float) * KPA_PA
    if e.shape != c.shape or e.ndim != 1:
        raise ValueError(f"exponents {e.shape} and coefficients {c.shape} must be 1-D, equal")
    return e, c


def _series(v_cc, e, c_pa):
    """Σ c_k v^e_k [Pa] and its slope d/dv [Pa/cc] at v ≥ 0 [cc] (scalar)."""
    g = 0.0
    dg = 0.0
    for k in range(e.shape[0]):
        if e[k] == 0.0:
            g += c_pa[k]
        else:
            pw = v_cc ** (e[k] - 1.0)
            g += c_pa[k] * pw * v_cc
            dg += c_pa[k] * e[k] * pw
    return g, dg


def wall_onset(exponents: Sequence[float], coefficients_kpa: Sequence[float]) -> float:
    """V0, the volume where the rising branch of the wall law crosses p_atm [m^3].

    Eq. (15) (−6.4 V + 29.2 V^(7/6), kPa and cc) dips below zero gauge for V < (6.4/29.2)^6 =
    1.1e-4 cc; V_wall jumps from 0 to V0 at p_atm (negligible, docs/gas-release.md).  A law that is
    positive from V = 0 on has V0 = 0.

    Examples
    --------
    >>> round(wall_onset([1.0, 7 / 6], [-6.4, 29.2]) / 1e-6 * 1e4, 3)  # 1e-4 cc
    1.109
    """
    return _wall_onset(tuple(map(float, exponents)), tuple(map(float, coefficients_kpa)))


@functools.lru_cache(maxsize=64)
def _wall_onset(exponents: tuple, coefficients_kpa: tuple) -> float:
    e, c = _coefficients_pa(exponents, coefficients_kpa)
    lo, hi = 0.0, 1e-12
    while _series(hi, e, c)[0] <= 0.0:
        lo, hi = hi, hi * 2.0
        if hi > 1e3:
            raise ValueError("the wall law is not positive anywhere below 1000 cc")
    if lo == 0.0:
        return 0.0
    for _ in range(200):  # bisection on the sign change (the dip's far end)
        mid = 0.5 * (lo + hi)
        if _series(mid, e, c)[0] <= 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-15 * hi:
            break
    return hi * CC_M3


def solve_core(t_cc, n_cc, p_atm, v0_cc, e, c_pa):
    """The consistent chamber law solved for p1 (scalar core, numba-compilable).

    Solves T = V_wall(p1) − p_atm n / p1 with T = V1 − V̄_air (no floor applied here).

    Parameters
    ----------
    t_cc : float
        T = V1 − V̄_air [cc].
    n_cc : float
        Free air n as normal volume, ≥ 0 [cc].
    p_atm : float
        Atmospheric pressure [Pa].
    v0_cc : float
        :func:`wall_onset` [cc].
    e, c_pa : numpy.ndarray
        Exponents [-] and coefficients [Pa/cc^e] of the wall law (Eq. 15).

    Returns
    -------
    (p1, dp1/dT, dp1/dn) : tuple of float
        Absolute pressure [Pa] and its partial derivatives [Pa/cc].
    """
    if t_cc <= -n_cc:  # below p_atm: the wall is rigid, the free air alone (Eq. 26b)
        if t_cc >= 0.0:  # no free air and no volume change (n = T = 0)
            return 0.0, 0.0, 0.0
        p = -p_atm * n_cc / t_cc
        return p, p_atm * n_cc / (t_cc * t_cc), -p_atm / t_cc
    if t_cc <= v0_cc - n_cc:  # the jump of V_wall at p_atm (1e-4 cc for Eq. 15)
        return p_atm, 0.0, 0.0
    # above p_atm: unknown w = V_wall(p1) in [V0, T + n]; h(w) = w − p_atm n / p(w) − T
    lo = v0_cc
    hi = t_cc + n_cc
    w = hi
    g = 0.0
    dg = 0.0
    for _ in range(_NEWTON_ITERATIONS):
        g, dg = _series(w, e, c_pa)
        p = p_atm + g
        h = w - p_atm * n_cc / p - t_cc
        dh = 1.0 + p_atm * n_cc * dg / (p * p)
        if h > 0.0:
            hi = w
        else:
            lo = w
        step = h / dh if dh > 0.0 else 2.0 * (hi - lo)
        w_new = w - step
        if not lo < w_new < hi:
            w_new = 0.5 * (lo + hi)
        if abs(w_new - w) <= 1e-14 * (1.0 + abs(w)):
            w = w_new
            break
        w = w_new
    g, dg = _series(w, e, c_pa)
    p = p_atm + g
    dh = 1.0 + p_atm * n_cc * dg / (p * p)
    return p, dg / dh, dg * (p_atm / p) / dh


def gas_chamber_pressure(
    V1_m3: ArrayLike,
    n_m3: ArrayLike,
    air_m3: float,
    exponents: Sequence[float],
    coefficients_kpa: Sequence[float],
    p_atm_pa: float,
    vapour_pressure_pa: float = 0.0,
    derivatives: bool = False,
):
    """Absolute p1 of the upper chamber with free air n and the vapour floor [Pa].

    Parameters
    ----------
    V1_m3 : array_like
        Upper-chamber volume increment V1 (Eq. 25) [m^3].
    n_m3 : array_like
        Free air as its volume at p_atm [m^3].
    air_m3 : float
        V̄_air, the free air of the static state (``trapped_air_cc``) [m^3].
    exponents, coefficients_kpa
        The wall law, Eq. (15), as in :func:`hydromount.laws.chamber_pressure`.
    p_atm_pa : float
        Atmospheric pressure [Pa].
    vapour_pressure_pa : float, optional
        p_v, the floor (absolute), default 0 (no floor) [Pa].
    derivatives : bool, optional
        Also return dp1/dV1 and dp1/dn [Pa/m^3] (zero where the floor holds).

    Returns
    -------
    numpy.ndarray or tuple of numpy.ndarray
        p1 [Pa]; with ``derivatives``, (p1, dp1/dV1, dp1/dn).

    Notes
    -----
    V1 = V_wall(p1) + V̄_air − p_atm n / p1 (docs/gas-release.md); for n = V̄_air and
    V1 < 0 this is Eq. (26b), p1 = p_atm V̄_air / (V̄_air + |V1|).

    Examples
    --------
    >>> p = gas_chamber_pressure(-0.5e-6, 1e-6, 1e-6, [1.0, 7 / 6], [-6.4, 29.2], 101325.0)
    >>> round(float(p))  # Eq. (26b): 101325 * 1 / 1.5
    67550
    """
    e, c = _coefficients_pa(exponents, coefficients_kpa)
    v0_cc = wall_onset(exponents, coefficients_kpa) / CC_M3
    V1, n = np.broadcast_arrays(np.asarray(V1_m3, float), np.asarray(n_m3, float))
    p = np.empty(V1.shape)
    dv = np.empty(V1.shape)
    dn = np.empty(V1.shape)
    for i in np.ndindex(V1.shape):
        t_cc = (V1[i] - air_m3) / CC_M3
        p[i], dv[i], dn[i] = solve_core(t_cc, max(n[i], 0.0) / CC_M3, p_atm_pa, v0_cc, e, c)
    floored = p < vapour_pressure_pa
    p = np.where(floored, vapour_pressure_pa, p)
    if not derivatives:
        return p
    return p, np.where(floored, 0.0, dv / CC_M3), np.where(floored, 0.0, dn / CC_M3)


def wall_volume(
    p1_pa: ArrayLike, exponents: Sequence[float], coefficients_kpa: Sequence[float], p_atm_pa: float
) -> NDArray[np.float64]:
    """V_wall(p1): the rising branch of Eq. (15) inverted above p_atm, 0 below [m^3].

    Examples
    --------
    >>> round(float(wall_volume(116487.0, [1.0, 7 / 6], [-6.4, 29.2], 101325.0)) / 1e-6, 4)
    0.7148
    """
    e, c = _coefficients_pa(exponents, coefficients_kpa)
    v0_cc = wall_onset(exponents, coefficients_kpa) / CC_M3
    p1 = np.asarray(p1_pa, float)
    out = np.zeros(p1.shape)
    for i in np.ndindex(p1.shape):
        if p1[i] > p_atm_pa:  # the gas-free law (n = 0) gives T = V_wall(p1)
            lo, hi = v0_cc, max(2.0 * v0_cc, 1e-6)
            while p_atm_pa + _series(hi, e, c)[0] < p1[i]:
                lo, hi = hi, 2.0 * hi
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                if p_atm_pa + _series(mid, e, c)[0] < p1[i]:
                    lo = mid
                else:
                    hi = mid
                if hi - lo <= 1e-15 * hi:
                    break
            out[i] = 0.5 * (lo + hi) * CC_M3
    return out


def static_upper_volume(
    p_bar_pa: float,
    air_m3: float,
    exponents: Sequence[float],
    coefficients_kpa: Sequence[float],
    p_atm_pa: float,
) -> float:
    """V̄1 of the static state: V_wall(p̄) + V̄_air (1 − p_atm / p̄) [m^3] (docs/gas-release.md)."""
    wall = float(wall_volume(p_bar_pa, exponents, coefficients_kpa, p_atm_pa))
    return wall + air_m3 * (1.0 - p_atm_pa / p_bar_pa)


def total_air(
    air_m3: float, liquid_m3: float, bunsen: float, p_bar_pa: float, p_atm_pa: float
) -> float:
    """N = V̄_air + V_l Ba p̄ / p_atm: free plus dissolved air, as normal volume [m^3].

    At rest the liquid is saturated at p̄ (Henry's law with the Bunsen coefficient Ba: normal
    volume of dissolved air per liquid volume at 1 atm, proportional to the absolute pressure).
    """
    return air_m3 + liquid_m3 * bunsen * p_bar_pa / p_atm_pa


def supersaturation(
    n_m3: ArrayLike, p1_pa: ArrayLike, total_m3: float, liquid_m3: float, bunsen: float,
    p_atm_pa: float,
) -> NDArray[np.float64]:  # fmt: skip
    """D = N − n − V_l Ba p1 / p_atm: dissolved air above saturation at p1 [m^3].

    D > 0 (supersaturated liquid) releases air, D < 0 absorbs it.
    """
    return total_m3 - np.asarray(n_m3, float) - liquid_m3 * bunsen * np.asarray(p1_pa) / p_atm_pa


def absorption_stops(n_m3: ArrayLike, d_m3: ArrayLike) -> NDArray[np.bool_]:
    """Where absorption has nothing left to absorb (n ≤ 0 and D ≤ 0): dn/dt = 0 there."""
    return (np.asarray(n_m3) <= 0.0) & (np.asarray(d_m3) <= 0.0)


def gas_rate(
    n_m3: ArrayLike,
    p1_pa: ArrayLike,
    total_m3: float,
    liquid_m3: float,
    bunsen: float,
    p_atm_pa: float,
    release_time_s: float,
    absorption_time_s: float,
    derivatives: bool = False,
):
    """dn/dt = D / τ, τ = τ_r for release (D > 0), τ_a for absorption [m^3/s].

    Parameters
    ----------
    n_m3 : array_like
        Free air n [m^3] (normal volume).
    p1_pa : array_like
        The (floored) upper-chamber pressure [Pa].
    total_m3 : float
        N of :func:`total_air` [m^3].
    liquid_m3 : float
        V_l, the liquid volume that exchanges air with the chamber [m^3].
    bunsen : float
        Ba, the Bunsen coefficient [-].
    p_atm_pa : float
        Atmospheric pressure [Pa].
    release_time_s, absorption_time_s : float
        τ_r and τ_a [s]; ``math.inf`` switches the process off.
    derivatives : bool, optional
        Also return ∂(dn/dt)/∂n [1/s] and ∂(dn/dt)/∂p1 [m^3/(s Pa)].

    Returns
    -------
    numpy.ndarray or tuple of numpy.ndarray
        dn/dt; with ``derivatives`` also the two partials.

    Notes
    -----
    The rate is continuous at D = 0 (both branches give zero).  Absorption stops at n = 0.

    Examples
    --------
    >>> round(float(gas_rate(0.0, 0.0, 1e-6, 40e-6, 0.02, 101325.0, 0.01, 0.5)) * 1e6, 9)  # cc/s
    100.0
    """
    d = supersaturation(n_m3, p1_pa, total_m3, liquid_m3, bunsen, p_atm_pa)
    inv_tau = np.where(d > 0.0, 1.0 / release_time_s, 1.0 / absorption_time_s)
    inv_tau = np.where(absorption_stops(n_m3, d), 0.0, inv_tau)
    rate = d * inv_tau
    if not derivatives:
        return rate
    return rate, -inv_tau, -inv_tau * liquid_m3 * bunsen / p_atm_pa
