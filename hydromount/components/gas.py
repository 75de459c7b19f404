"""The gas in the upper chamber: released and absorbed air, the vapour floor (docs/gas-release.md).

State dn = n − V̄_air, the free air (as its volume at p_atm) above its static amount, so that the
static state is dn = 0 like every other state.  The chamber law of the base model is replaced by
the consistent relation of :mod:`hydromount.laws_gas`, solved for p1 by Newton's method
(:func:`gas_core`, written once: :func:`gas_chamber_pressure` is its numpy form, and the wall
V_wall(p1) of the static state, :func:`static_upper_volume`, is the same chamber series):

    V1 = V_wall(p1) + V̄_air − p_atm n / p1,   p1 ← max(p1, p_v)
    dn/dt = D / τ,  D = N − n − V_l Ba p1 / p_atm,  τ = τ_r (D > 0), τ_a (D ≤ 0); 0 at n = 0, D ≤ 0

Loss rate −p_atm ln(p1 / p_atm) dn/dt: with it the energy balance closes (∮ p1 dV1 =
p_atm ∮ n d ln p1 over a cycle; the wall and the vapour volume store no energy).  A mean,
``free_air``, is n itself (not a loss): ∫ n dt gives the cycle's mean free air.  Section
``air`` of ``c``: ``[V_l Ba / p_atm (m^3/Pa), N (m^3), 1/τ_r, 1/τ_a (1/s), p_v (Pa), V0
(cc)]``, V0 the volume where Eq. (15)'s rising branch crosses p_atm.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import laws, laws_gas
from .chambers import CC, UPPER, chamber_series, law_section
from .kernelfn import kernel_function, numpy_form
from .section import Field, ParamSection
from .spec import C_AIR, C_PATM, SIG_HEAD, Component, Output, Slot, State

__all__ = [
    "COMPONENT",
    "PARAMS",
    "GasParams",
    "gas_chamber_pressure",
    "gas_core",
    "gas_law",
    "gas_pressure",
    "gas_rows",
    "static_upper_volume",
    "wall_onset",
    "wall_volume",
]

#: The ``[upper_chamber.gas]`` section of a parameter file (docs/gas-release.md);
#: ``upper_chamber.trapped_air_cc`` (V̄_air) is the free air of the static state.
PARAMS = ParamSection(
    path="upper_chamber.gas",
    class_name="GasParams",
    module=__name__,
    title="Gas release, absorption and vapour cavitation in the upper chamber.",
    fields=(
        Field(
            "liquid_volume_cc",
            "V_l",
            "cc",
            "liquid_volume_m3",
            laws.CC_M3,
            0.0,
            (0.1, 1e4),
            "the liquid that exchanges air with the chamber: 1-500 cc (section "
            "3.1: 40 cc); 10 litres is no mount",
            "positive",
            "liquid that exchanges air with the upper chamber",
            lo_open=True,
        ),
        Field(
            "bunsen_coefficient",
            "Ba",
            "",
            "bunsen_coefficient",
            1.0,
            0.0,
            (0.0, 1.0),
            "air dissolves 0.015-0.03 of a liquid's volume at 1 atm (water at 20 °C: "
            "0.0187); no gas-liquid pair of a mount reaches 1",
            "non-negative",
            "normal volume of dissolved air per liquid volume at 1 atm (Henry's law)",
        ),
        Field(
            "release_time_ms",
            "τ_r",
            "ms",
            "release_time_s",
            1e-3,
            0.0,
            (1e-3, math.inf),
            "release takes 1-100 ms; faster than 1 µs no cycle resolves it; any longer time "
            "may be given (a very long one freezes the free air)",
            "positive",
            "time constant of release (supersaturated liquid)",
            lo_open=True,
        ),
        Field(
            "absorption_time_s",
            "τ_a",
            "s",
            "absorption_time_s",
            1.0,
            0.0,
            (1e-6, math.inf),
            "absorption takes 0.1-10 s; faster than 1 µs no cycle resolves it; any longer "
            "time may be given",
            "positive",
            "time constant of absorption",
            lo_open=True,
        ),
        Field(
            "vapour_pressure_kPa",
            "p_v",
            "kPa",
            "vapour_pressure_pa",
            laws.KPA_PA,
            0.0,
            (0.0, 500.0),
            "the coolant's vapour pressure, absolute: 2 kPa at 20 °C to 476 kPa "
            "(water at 150 °C, the hottest a mount runs); 0 turns the floor off",
            "non-negative",
            "the floor of p1 (absolute)",
        ),
    ),
)
GasParams = PARAMS.values

G_VLBA, G_TOTAL, G_RELEASE, G_ABSORB, G_PV, G_V0 = range(6)
#: Most Newton iterations of the chamber law (it converges in 3–6 from the upper bracket).
_NEWTON = 60


@kernel_function
def gas_core(t, n, p_atm, v0, c, u):
    """The consistent chamber law solved for p1, before the vapour floor (docs/gas-release.md).

    Solves T = V_wall(p1) − p_atm n / p1 (Eq. 15's rising branch inverted above p_atm, a
    rigid wall below; Eq. 26b for n = V̄_air and V1 < 0) by Newton's method on w = V_wall(p1),
    kept inside its bracket [V0, T + n].

    Parameters
    ----------
    t : float
        T = V1 − V̄_air [cc].
    n : float
        The free air as its volume at p_atm, n ≥ 0 [cc].
    p_atm : float
        Atmospheric pressure [Pa].
    v0 : float
        V0, where Eq. (15)'s rising branch crosses p_atm (:func:`wall_onset`) [cc].
    c : numpy.ndarray
        The floats holding the upper chamber's law section (Pa per cc^e).
    u : int
        That section's offset in ``c``.

    Returns
    -------
    (float, float, float)
        p1 [Pa] and its partial derivatives dp1/dT, dp1/dn [Pa/cc].
    """
    if t <= -n:  # below p_atm: the wall is rigid, the free air alone (Eq. 26b for n = V̄_air)
        if t < 0.0:
            return -p_atm * n / t, p_atm * n / (t * t), -p_atm / t
        return 0.0, 0.0, 0.0
    if t <= v0 - n:  # the jump of V_wall at p_atm (1e-4 cc for Eq. 15)
        return p_atm, 0.0, 0.0
    # above p_atm: w = V_wall(p1) in [V0, T + n], h(w) = w − p_atm n / p(w) − T = 0
    lo = max(v0, 1e-300)
    hi = t + n
    w = hi
    for _ in range(_NEWTON):
        g, dg = chamber_series(w, c, u, True)
        p = p_atm + g
        h = w - p_atm * n / p - t
        dh = 1.0 + p_atm * n * dg / (p * p)
        if h > 0.0:
            hi = w
        else:
            lo = w
        w_new = w - h / dh if dh > 0.0 else 0.5 * (lo + hi)
        if not lo < w_new < hi:
            w_new = 0.5 * (lo + hi)
        done = abs(w_new - w) <= 1e-14 * (1.0 + w)
        w = w_new
        if done:
            break
    g, dg = chamber_series(w, c, u, True)
    p = p_atm + g
    dh = 1.0 + p_atm * n * dg / (p * p)
    return p, dg / dh, dg * (p_atm / p) / dh


@kernel_function
def gas_pressure(V1, y, c, ic):
    """p1 [Pa] from V1 and n (:func:`gas_core`, then the floor p_v), dp1/dV1 and dp1/dn
    [Pa/m^3] (zero on the floor)."""
    o = ic[SECTION]
    n = (c[C_AIR] + y[ic[DN]]) / CC
    n = max(n, 0.0)
    t = (V1 - c[C_AIR]) / CC
    p, dpt, dpn = gas_core(t, n, c[C_PATM], c[o + G_V0], c, ic[UPPER])
    if p < c[o + G_PV]:  # the vapour floor: a vapour cavity takes up the rest of V1
        return c[o + G_PV], 0.0, 0.0
    return p, dpt / CC, dpn / CC


@kernel_function
def gas_law(V1, y, c, ic, J, jac, r_p1, r_v1, ncol):
    """Phase ``upper_law`` (in place of the chambers'): p1 [Pa] from V1 and n, floored at
    p_v; with ``jac`` its gradient into row ``r_p1`` (from V1's, row ``r_v1``, and n's)."""
    p1, s1, s_n = gas_pressure(V1, y, c, ic)
    if jac:
        for col in range(ncol):
            J[r_p1, col] = s1 * J[r_v1, col]
        J[r_p1, ic[DN]] += s_n
    return p1


@kernel_function
def gas_rows(dp, p1, p2, x, xd, y, c, ic, f, J, jac, sig, r_p1, r_p2, ncol):
    """Phase ``rows``: dn/dt = D/τ and its row of J (from the row of p1, row ``r_p1``); the
    loss rate −p_atm ln(p1/p_atm) dn/dt and n (for its mean) into ``sig``."""
    i = ic[DN]
    o = ic[SECTION]
    n = c[C_AIR] + y[i]
    d = c[o + G_TOTAL] - n - c[o + G_VLBA] * p1
    if d > 0.0:
        inv = c[o + G_RELEASE]
    elif n <= 0.0:  # nothing left to absorb
        inv = 0.0
    else:
        inv = c[o + G_ABSORB]
    rate = d * inv
    f[i] = rate
    loss = 0.0
    if rate != 0.0:
        loss = -c[C_PATM] * math.log(max(p1, 1e-300) / c[C_PATM]) * rate
    sig[SIG_HEAD + ic[LOSS]] = loss
    sig[SIG_HEAD + ic[FREE_AIR]] = n  # not a loss: ∫ n dt, for the cycle's mean free air
    if jac:
        for col in range(ncol):
            J[i, col] = -inv * c[o + G_VLBA] * J[r_p1, col]
        J[i, i] -= inv


def _wall_section(exponents, coefficients_kpa) -> np.ndarray:
    """The wall law's section (Eq. 15) in Pa per cc^e, powers as pow(v, e − 1)·v."""
    return law_section(
        exponents, np.asarray(coefficients_kpa, dtype=float) * laws.KPA_PA, powers="shifted"
    )


def wall_onset(exponents: Sequence[float], coefficients_kpa: Sequence[float]) -> float:
    """V0, the volume where the rising branch of the wall law crosses p_atm [m^3].

    Eq. (15) (−6.4 V + 29.2 V^(7/6), kPa and cc) dips below zero gauge for V < (6.4/29.2)^6 =
    1.1e-4 cc; V_wall jumps from 0 to V0 at p_atm (negligible, docs/gas-release.md).  A law that
    is positive from V = 0 on has V0 = 0.

    Examples
    --------
    >>> round(wall_onset([1.0, 7 / 6], [-6.4, 29.2]) / 1e-6 * 1e4, 3)  # 1e-4 cc
    1.109
    """
    return _wall_onset(tuple(map(float, exponents)), tuple(map(float, coefficients_kpa)))


@functools.lru_cache(maxsize=64)
def _wall_onset(exponents: tuple, coefficients_kpa: tuple) -> float:
    sec = _wall_section(exponents, coefficients_kpa)
    lo, hi = 0.0, 1e-12
    while chamber_series(hi, sec, 0, False)[0] <= 0.0:
        lo, hi = hi, hi * 2.0
        if hi > 1e3:
            raise ValueError("the wall law is not positive anywhere below 1000 cc")
    if lo == 0.0:
        return 0.0
    for _ in range(200):  # bisection on the sign change (the dip's far end)
        mid = 0.5 * (lo + hi)
        if chamber_series(mid, sec, 0, False)[0] <= 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-15 * hi:
            break
    return hi * laws.CC_M3


def wall_volume(
    p1_pa: ArrayLike, exponents: Sequence[float], coefficients_kpa: Sequence[float], p_atm_pa: float
) -> NDArray[np.float64]:
    """V_wall(p1): the rising branch of Eq. (15) inverted above p_atm, 0 below [m^3].

    Parameters
    ----------
    p1_pa : array_like
        Absolute upper-chamber pressure [Pa].
    exponents, coefficients_kpa : sequence of float
        The wall law, Eq. (15) [-, kPa/cc^e].
    p_atm_pa : float
        Atmospheric pressure [Pa].

    Examples
    --------
    >>> round(float(wall_volume(116487.0, [1.0, 7 / 6], [-6.4, 29.2], 101325.0)) / 1e-6, 4)
    0.7148
    """
    sec = _wall_section(exponents, coefficients_kpa)
    v0_cc = wall_onset(exponents, coefficients_kpa) / laws.CC_M3
    p1 = np.asarray(p1_pa, float)
    out = np.zeros(p1.shape)
    for i in np.ndindex(p1.shape):
        if p1[i] > p_atm_pa:  # the gas-free law (n = 0) gives T = V_wall(p1)
            lo, hi = v0_cc, max(2.0 * v0_cc, 1e-6)
            while p_atm_pa + chamber_series(hi, sec, 0, False)[0] < p1[i]:
                lo, hi = hi, 2.0 * hi
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                if p_atm_pa + chamber_series(mid, sec, 0, False)[0] < p1[i]:
                    lo = mid
                else:
                    hi = mid
                if hi - lo <= 1e-15 * hi:
                    break
            out[i] = 0.5 * (lo + hi) * laws.CC_M3
    return out


def static_upper_volume(
    p_bar_pa: float,
    air_m3: float,
    exponents: Sequence[float],
    coefficients_kpa: Sequence[float],
    p_atm_pa: float,
) -> float:
    """V̄1 of the static state: V_wall(p̄) + V̄_air (1 − p_atm / p̄) [m^3] (docs/gas-release.md).

    Parameters
    ----------
    p_bar_pa : float
        p̄, the static pressure (absolute) [Pa].
    air_m3 : float
        V̄_air, the free air at rest (``trapped_air_cc``) [m^3].
    exponents, coefficients_kpa : sequence of float
        The wall law, Eq. (15) [-, kPa/cc^e].
    p_atm_pa : float
        Atmospheric pressure [Pa].
    """
    wall = float(wall_volume(p_bar_pa, exponents, coefficients_kpa, p_atm_pa))
    return wall + air_m3 * (1.0 - p_atm_pa / p_bar_pa)


#: :func:`gas_core` on arrays (t, n broadcast; the section and its offset passed whole).
_gas_core = numpy_form(gas_core, outputs=3, excluded=(4, 5))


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
    """Absolute p1 of the upper chamber with free air n and the vapour floor [Pa], on arrays.

    The numpy form of the kernel's law (:func:`gas_core`, then the floor as in
    :func:`gas_pressure`), for the tests and the plots.

    Parameters
    ----------
    V1_m3 : array_like
        Upper-chamber volume increment V1 (Eq. 25) [m^3].
    n_m3 : array_like
        Free air as its volume at p_atm [m^3].
    air_m3 : float
        V̄_air, the free air of the static state (``trapped_air_cc``) [m^3].
    exponents, coefficients_kpa : sequence of float
        The wall law, Eq. (15) [-, kPa/cc^e].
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
    sec = law_section(exponents, np.asarray(coefficients_kpa, dtype=float) * laws.KPA_PA)
    v0_cc = wall_onset(exponents, coefficients_kpa) / CC
    t = (np.asarray(V1_m3, dtype=float) - air_m3) / CC
    n = np.maximum(np.asarray(n_m3, dtype=float), 0.0) / CC
    p, dv, dn = _gas_core(t, n, p_atm_pa, v0_cc, sec, 0)
    floored = p < vapour_pressure_pa
    p = np.where(floored, vapour_pressure_pa, p)
    if not derivatives:
        return p
    return p, np.where(floored, 0.0, dv / CC), np.where(floored, 0.0, dn / CC)


def _states(params):
    def volume(X, omega, s):
        return s.piston_area_m2 * X

    return (State("dn", "m^3", volume),)


def _pack(params, system):
    up = params.upper_chamber
    gas = up.gas
    p_atm = system.p_atm_pa
    sec = np.empty(6)
    sec[G_VLBA] = gas.liquid_volume_m3 * gas.bunsen_coefficient / p_atm
    sec[G_TOTAL] = laws_gas.total_air(
        system.air_m3, gas.liquid_volume_m3, gas.bunsen_coefficient, system.p_bar_pa, p_atm
    )
    sec[G_RELEASE] = 1.0 / gas.release_time_s
    sec[G_ABSORB] = 1.0 / gas.absorption_time_s
    sec[G_PV] = gas.vapour_pressure_pa
    sec[G_V0] = wall_onset(up.exponents, up.coefficients_kPa) / CC
    return {"air": sec}


COMPONENT = Component(
    name="gas",
    order=50,
    states=_states,
    losses=("gas",),
    means=("free_air",),
    slots=(
        Slot("dn", "state", "dn"),
        Slot("air", "section", "air"),
        Slot("loss", "rate", "gas"),
        Slot("free_air", "rate", "free_air"),
    ),
    pack=_pack,
    phases=(("upper_law", gas_law), ("rows", gas_rows)),
    optional=True,
    describes="with gas release (docs/gas-release.md)",
    active=lambda params: params.upper_chamber.gas is not None,
    outputs=(
        Output(
            "gas",
            "cycle",
            lambda states, system: system.air_m3 + states["dn"],
            "volume",
            "cc",
            "m^3",
            "free air in the upper chamber, as its volume at p_atm (V-bar_air at rest)",
            fmu_name="n",
        ),
        Output(
            "gas_mean",
            "mean",
            "free_air",
            "volume",
            "cc",
            "m^3",
            "the cycle's mean free air n (normal volume)",
        ),
    ),
)
DN, SECTION, LOSS, FREE_AIR = (COMPONENT.slot(n) for n in ("dn", "air", "loss", "free_air"))
