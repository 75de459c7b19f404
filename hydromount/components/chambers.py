"""The chambers: the volumes (Eqs. 23, 25) and the p–V laws (Eqs. 15, 16, 26a–b).

    V1 = V̄1 + V − A_p x (+ the other components' volumes)        (Eq. 25)
    V2 = V̄2 − V (+ …)                                             (Eq. 23)
    p1 = p_atm + Σ c_k V1^e_k for V1 > 0,  p_atm V̄_air / (V̄_air − V1) for V1 ≤ 0   (Eq. 26)
    p2 = p_atm + Σ c_k V2^e_k, defined for V2 > 0                  (Eqs. 16, 24)

A chamber law's section of ``c`` (``upper``, ``lower``) is ``[n, e_1..e_n, c_1..c_n (Pa per
cc^e), kind_1..kind_n]`` (kind = 2e for whole and half exponents, computed by products and
one square root so that both backends give the same bits; −1 for a general power, pow(V, e);
−2 for pow(V, e − 1)·V).  The transferred volume V is the track's state (its slot ``V``).

The power series of Eqs. (15)–(16) is written once, in :func:`chamber_series`.  Its numpy
form for the equilibrium, the fits, the plausibility checks and the plots
(:func:`chamber_pressure`, :func:`chamber_slope`, :func:`chamber_compliance` and the inverse
:func:`chamber_volume`) calls that same function on arrays, with a section whose terms name
how V^e is raised (:func:`law_section`, ``powers``): the kernel's products, or ``pow`` for every
term (``"general"``: what the equilibrium has always evaluated, so that its root keeps its
bits), or V^(e−1)·V (``"shifted"``: the gas law's wall and static state,
:mod:`hydromount.components.gas`, as they have always been evaluated).  The three differ by
rounding only.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..laws import CC_M3, KPA_PA
from .kernelfn import kernel_function
from .spec import C_AIR, C_AP, C_PATM, C_V1B, C_V2B, Component, Slot
from .track import V_SLOT

__all__ = [
    "COMPONENT",
    "POWERS",
    "chamber_compliance",
    "chamber_pressure",
    "chamber_series",
    "chamber_slope",
    "chamber_volume",
    "chamber_volumes",
    "law_section",
    "lower_law",
    "lower_pressure",
    "power_series",
    "upper_law",
    "upper_pressure",
]

CC = 1e-6  # one cubic centimetre [m^3]: the laws' coefficients are per cc^e
PER_CC = 1e6  # 1 / CC, exact (multiplied: a division costs ~4× a product)

#: How a section's terms raise v to e (:func:`law_section`): the codes of ``kind`` below 0.
POWERS = ("exact", "general", "shifted")
_GENERAL, _SHIFTED = -1.0, -2.0


@kernel_function
def chamber_series(v_cc, c, o, jac):
    """The chamber law's power series, Eqs. (15)–(16): Σ c_k v^e_k and, with ``jac``, its slope
    d/dv (else 0), for v > 0, from the law's section of ``c`` at ``o``.

    Parameters
    ----------
    v_cc : float or numpy.ndarray
        The volume increment v > 0 [cc] (an array only for a section without ``exact`` half
        powers: the numpy form).
    c : numpy.ndarray
        The floats holding the section ``[n, e_1..e_n, c_1..c_n, kind_1..kind_n]`` [-, -,
        unit of p per cc^e, -].
    o : int
        The section's offset in ``c``.
    jac : bool
        Also the slope.

    Returns
    -------
    (float, float)
        Σ c_k v^e_k [the coefficients' pressure unit: Pa in the kernel] and its slope
        [that unit per cc] (0 without ``jac``).

    Notes
    -----
    kind ≥ 0 is 2 e: v^e by products and one square root (the same bits in both backends,
    unlike pow); −1: pow(v, e); −2: pow(v, e − 1)·v.  The slope is Σ e c_k v^e_k / v.
    """
    n = int(c[o])
    tot = 0.0
    slope = 0.0
    for t in range(n):
        e = c[o + 1 + t]
        kind = int(c[o + 1 + 2 * n + t])
        if kind >= 0:  # whole or half power: products (the same in both backends, unlike pow)
            term = c[o + 1 + n + t]
            for _ in range(kind // 2):
                term *= v_cc
            if kind % 2 == 1:
                term *= math.sqrt(v_cc)
        elif kind == -1:
            term = c[o + 1 + n + t] * v_cc**e
        else:
            term = c[o + 1 + n + t] * v_cc ** (e - 1.0) * v_cc
        tot += term
        slope += term * e
    if not jac:
        return tot, 0.0
    return tot, slope / v_cc


@kernel_function
def upper_pressure(V1, c, ic, jac=True):
    """Absolute p1 [Pa] and dp1/dV1 [Pa/m^3] (Eqs. 15, 26a–b); the slope only with ``jac``."""
    if not V1 > 0.0:  # the trapped-air branch, Eq. (26b)
        d_air = c[C_AIR] - V1
        return c[C_PATM] * c[C_AIR] / d_air, c[C_PATM] * c[C_AIR] / (d_air * d_air)
    tot, slope = chamber_series(V1 * PER_CC, c, ic[UPPER], jac)
    return c[C_PATM] + tot, slope * PER_CC


@kernel_function
def lower_pressure(V2, c, ic, jac=True):
    """Absolute p2 [Pa] and dp2/dV2 [Pa/m^3] for V2 > 0 (Eqs. 16, 24); the slope only with
    ``jac``."""
    tot, slope = chamber_series(V2 * PER_CC, c, ic[LOWER], jac)
    return c[C_PATM] + tot, slope * PER_CC


@kernel_function
def chamber_volumes(V1, V2, x, y, c, ic, J, jac, r_v1, r_v2, col_x):
    """Phase ``volumes``: V1 and V2 of the base model (Eqs. 23, 25) [m^3] (the first
    contribution: ``V1``, ``V2`` are not read); with ``jac`` their gradients into the scratch
    rows ``r_v1``, ``r_v2`` of J (states, then x at ``col_x``)."""
    iv = ic[V_SLOT]
    V = y[iv]
    if jac:
        J[r_v1, iv] = 1.0
        J[r_v1, col_x] = -c[C_AP]
        J[r_v2, iv] = -1.0
    return c[C_V1B] + V - c[C_AP] * x, c[C_V2B] - V


@kernel_function
def upper_law(V1, y, c, ic, J, jac, r_p1, r_v1, ncol):
    """Phase ``upper_law``: p1 [Pa] (Eqs. 15, 26); with ``jac`` its gradient into row
    ``r_p1`` from V1's (row ``r_v1``)."""
    p1, s1 = upper_pressure(V1, c, ic, jac)
    if jac:
        for col in range(ncol):
            J[r_p1, col] = s1 * J[r_v1, col]
    return p1


@kernel_function
def lower_law(V2, y, c, ic, J, jac, r_p2, r_v2, ncol):
    """Phase ``lower_law``: p2 [Pa] (Eqs. 16, 24) for V2 > 0; with ``jac`` its gradient into
    row ``r_p2`` from V2's (row ``r_v2``)."""
    p2, s2 = lower_pressure(V2, c, ic, jac)
    if jac:
        for col in range(ncol):
            J[r_p2, col] = s2 * J[r_v2, col]
    return p2


def _kinds(exponents, powers: str = "exact") -> np.ndarray:
    two_e = 2.0 * np.asarray(exponents, float)
    whole = (np.abs(two_e - np.round(two_e)) < 1e-12) & (two_e >= 0)
    if powers == "exact":
        return np.where(whole, np.round(two_e), _GENERAL)
    if powers not in POWERS:
        raise ValueError(f"powers {powers!r} is not one of {POWERS}")
    # a constant and a linear term are exact in every form: pow(v, 1) = v, pow(v, 0)·v ≠ 1
    plain = (two_e == 0.0) | (two_e == 2.0)
    return np.where(plain, two_e, _GENERAL if powers == "general" else _SHIFTED)


def law_section(exponents, coefficients, powers: str = "exact") -> np.ndarray:
    """A chamber law's section of ``c`` (see the module notes).

    Parameters
    ----------
    exponents : array_like
        e_k [-].
    coefficients : array_like
        c_k [Pa per cc^e in the kernel; any pressure unit per cc^e for the numpy form].
    powers : {"exact", "general", "shifted"}, optional
        How :func:`chamber_series` raises v to e_k: by products and a square root where 2 e_k
        is whole (the kernel's; default), by pow (the numpy form of the equilibrium), or as
        pow(v, e_k − 1)·v (the gas law's wall).  Constant and linear terms are the same in all.

    Raises
    ------
    ValueError
        If the exponents and coefficients are not 1-D of equal length.
    """
    e = np.asarray(exponents, dtype=float)
    cf = np.asarray(coefficients, dtype=float)
    if e.shape != cf.shape or e.ndim != 1:
        raise ValueError(
            f"exponents ({e.shape}) and coefficients ({cf.shape}) must be 1-D of equal length"
        )
    return np.concatenate([[float(e.size)], e, cf, _kinds(e, powers)])


def power_series(
    volume_cc: ArrayLike,
    exponents: Sequence[float],
    coefficients: Sequence[float],
    slope: bool = False,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`chamber_series` on arrays, in the coefficients' units (Eqs. 15–16).

    Parameters
    ----------
    volume_cc : array_like
        v [cc] (v > 0 for the slope).
    exponents : sequence of float
        e_k [-].
    coefficients : sequence of float
        c_k, e.g. the file's kPa per cc^e [kPa/cc^e].
    slope : bool, optional
        Also the slope (else zeros).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Σ c_k v^e_k [kPa for kPa coefficients] and d/dv [kPa/cc], every power by numpy's
        ``**`` (``powers="general"``).
    """
    sec = law_section(exponents, coefficients, powers="general")
    v_cc = np.asarray(volume_cc, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        tot, dtot = chamber_series(v_cc, sec, 0, slope)
    shape = np.shape(v_cc)
    return np.broadcast_to(tot, shape), np.broadcast_to(dtot, shape)


def chamber_pressure(
    volume_m3: ArrayLike, exponents: Sequence[float], coefficients_kpa: Sequence[float]
) -> NDArray[np.float64]:
    """Gauge pressure of a chamber from its volume increment (Eqs. 15–16), on arrays.

    The numpy form of :func:`chamber_series` (every power by pow: the arithmetic the
    equilibrium has always had).

    Parameters
    ----------
    volume_m3 : array_like
        Volume increment V from the state p = p_atm, V ≥ 0 [m^3].
    exponents : sequence of float
        Exponents e_k of the power terms (an exponent 0 is a constant offset) [-].
    coefficients_kpa : sequence of float
        Coefficients c_k in kPa per cc^e_k, as printed in the paper [kPa/cc^e].

    Returns
    -------
    numpy.ndarray
        p − p_atm [Pa].

    Notes
    -----
    Eq. (15): p1 = −6.4 V1 + 29.2 V1^(7/6) + p_atm; Eq. (16):
    p2 = 5.26e-3 V2^2.5 − 8.9e-8 V2^6 + 1.41e-8 V2^6.5 + p_atm (kPa, cc).

    Examples
    --------
    >>> round(float(chamber_pressure(28.251e-6, [2.5, 6, 6.5], [5.26e-3, -8.9e-8, 1.41e-8])))
    15168
    """
    v_cc = np.asarray(volume_m3, dtype=float) / CC_M3
    return KPA_PA * power_series(v_cc, exponents, coefficients_kpa)[0]


def chamber_slope(
    volume_m3: ArrayLike, exponents: Sequence[float], coefficients_kpa: Sequence[float]
) -> NDArray[np.float64]:
    """Pressure slope dp/dV of a chamber law (Eqs. 15–16) for V > 0 [Pa/m^3], on arrays.

    Parameters are those of :func:`chamber_pressure`; the slope of :func:`chamber_series`.
    """
    v_cc = np.asarray(volume_m3, dtype=float) / CC_M3
    return power_series(v_cc, exponents, coefficients_kpa, True)[1] * (KPA_PA / CC_M3)


def chamber_compliance(
    volume_m3: ArrayLike, exponents: Sequence[float], coefficients_kpa: Sequence[float]
) -> NDArray[np.float64]:
    """Chamber compliance C(V) = dV/dp (the C_1, C_2 of Eqs. 12–13) for V > 0 [m^3/Pa]."""
    return 1.0 / chamber_slope(volume_m3, exponents, coefficients_kpa)


def chamber_volume(
    gauge_pa: ArrayLike,
    exponents: Sequence[float],
    coefficients_kpa: Sequence[float],
    volume_range_m3: tuple[float, float],
) -> NDArray[np.float64]:
    """Inverse of :func:`chamber_pressure`: the volume increment at a gauge pressure [m^3].

    Parameters
    ----------
    gauge_pa : array_like
        p − p_atm [Pa].
    exponents, coefficients_kpa
        The law, as in :func:`chamber_pressure`.
    volume_range_m3 : (float, float)
        Bracket [m^3] on which the law is monotonic; the root is searched there.

    Returns
    -------
    numpy.ndarray
        V [m^3] with p(V) − p_atm = ``gauge_pa`` (Eqs. 15–16).

    Raises
    ------
    ValueError
        If a pressure is outside the pressures the law takes on the bracket.
    """
    from scipy.optimize import brentq

    lo, hi = volume_range_m3
    target = np.asarray(gauge_pa, dtype=float).ravel()  # any shape: one root per element
    p_lo = float(chamber_pressure(lo, exponents, coefficients_kpa))
    p_hi = float(chamber_pressure(hi, exponents, coefficients_kpa))
    out = np.empty_like(target)
    for i, p in enumerate(target):
        if not min(p_lo, p_hi) <= p <= max(p_lo, p_hi):
            raise ValueError(
                f"gauge pressure {p / KPA_PA:.4g} kPa is outside the law's range "
                f"{p_lo / KPA_PA:.4g}..{p_hi / KPA_PA:.4g} kPa on "
                f"{lo / CC_M3:.4g}..{hi / CC_M3:.4g} cc"
            )
        out[i] = brentq(
            lambda v, p=p: float(chamber_pressure(v, exponents, coefficients_kpa)) - p,
            lo,
            hi,
            xtol=1e-16,
            rtol=1e-13,
        )
    return out.reshape(np.shape(gauge_pa))


def _pack(params, system):
    return {
        "upper": law_section(system.upper_exponents, system.upper_coefficients_pa),
        "lower": law_section(system.lower_exponents, system.lower_coefficients_pa),
    }


COMPONENT = Component(
    name="chambers",
    order=20,
    slots=(Slot("upper", "section", "upper"), Slot("lower", "section", "lower")),
    pack=_pack,
    phases=(("volumes", chamber_volumes), ("upper_law", upper_law), ("lower_law", lower_law)),
)
UPPER, LOWER = COMPONENT.slot("upper"), COMPONENT.slot("lower")
