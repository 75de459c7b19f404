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

All functions take and return SI ([Pa] absolute, [m^3], [s]).  The chamber law itself, solved
for p1, is written once, as the gas component's kernel function
(:func:`hydromount.components.gas.gas_core`; on arrays
:func:`hydromount.components.gas.gas_chamber_pressure`), with the wall V_wall(p1) and the
static state (:func:`hydromount.components.gas.wall_volume`,
:func:`hydromount.components.gas.static_upper_volume`); here are the air balance's laws.

References
----------
Kim, G. and Singh, R. (1993), sections 3.1 (V_l = 40 cc), 5.3–5.4; Henry's law with a Bunsen
coefficient; first-order release/absorption kinetics as in hydraulic-system cavitation models.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "VAPOUR_PRESSURE_40C_PA",
    "absorption_stops",
    "gas_rate",
    "supersaturation",
    "total_air",
]

#: Vapour pressure of water at 40 °C [Pa] (the default floor and cavitation threshold).
VAPOUR_PRESSURE_40C_PA = 7.4e3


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
