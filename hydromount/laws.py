"""Constitutive laws of the mount as plain functions (SI in, SI out).

The chamber laws are the power series of Eqs. (15)–(16) of Kim & Singh,

    p − p_atm = Σ_k c_k V^e_k ,

whose coefficients are stored, as in the paper and in the parameter file, in kPa per cc^e_k
(``coefficients_kPa``).  The functions here take the volume increment in [m^3] and return gauge
pressure in [Pa]; the reference scales 1 cc and 1 kPa only make the stored numbers readable.

The inertia-track laws are written in one general form,

    Δp = a q + k sign(q) |q|^n ,

which holds the three laws the identification can fit: the paper's orifice law Δp = k q|q|
(Table 1; a = 0, n = 2), the power law Δp = k |q|^n sign(q) (a = 0) and the linear-quadratic law
Δp = a q + k q|q| (n = 2).  Coefficients in SI: a [Pa s/m^3], k [Pa (s/m^3)^n].  The law itself
is written once, in the track component (:func:`hydromount.components.track.path_drop`, on
arrays :data:`hydromount.components.track.pressure_drop`); here are its unit conversions and
discharge coefficient (Eq. 17).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "CC_M3",
    "CM2_M2",
    "CM_M",
    "GLYCOL_DENSITY_KG_M3",
    "KPA_PA",
    "LPM_M3_S",
    "P_ATM_PA",
    "TRACK_LAWS",
    "chamber_compliance",
    "chamber_pressure",
    "chamber_slope",
    "chamber_volume",
    "discharge_coefficient",
    "inertance",
    "k_from_discharge_coefficient",
    "k_kpa_lpm_to_si",
    "k_si_to_kpa_lpm",
    "trapped_air_pressure",
    "upper_chamber_pressure",
]

#: Standard atmosphere [Pa].
P_ATM_PA = 101_325.0
#: Density of the paper's glycol mixture [kg/m^3] (section 2).
GLYCOL_DENSITY_KG_M3 = 1059.0
#: One cubic centimetre [m^3].
CC_M3 = 1e-6
#: One kilopascal [Pa].
KPA_PA = 1e3
#: One litre per minute [m^3/s].
LPM_M3_S = 1e-3 / 60.0
#: One centimetre [m] and one square centimetre [m^2].
CM_M = 1e-2
CM2_M2 = 1e-4

#: The track laws that identify can fit and simulate can run, with their coefficient names.
TRACK_LAWS = {
    "quadratic": ("k",),
    "power": ("k", "n"),
    "linear-quadratic": ("a", "k"),
}


def _as_terms(exponents: Sequence[float], coefficients_kpa: Sequence[float]):
    e = np.asarray(exponents, dtype=float)
    c = np.asarray(coefficients_kpa, dtype=float)
    if e.shape != c.shape or e.ndim != 1:
        raise ValueError(
            f"exponents ({e.shape}) and coefficients ({c.shape}) must be 1-D of equal length"
        )
    return e, c


def chamber_pressure(
    volume_m3: ArrayLike, exponents: Sequence[float], coefficients_kpa: Sequence[float]
) -> NDArray[np.float64]:
    """Gauge pressure of a chamber from its volume increment (Eqs. 15–16).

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
    e, c = _as_terms(exponents, coefficients_kpa)
    v_cc = np.asarray(volume_m3, dtype=float) / CC_M3
    terms = c * np.power(v_cc[..., None], e)
    return KPA_PA * terms.sum(axis=-1)


def chamber_slope(
    volume_m3: ArrayLike, exponents: Sequence[float], coefficients_kpa: Sequence[float]
) -> NDArray[np.float64]:
    """Pressure slope dp/dV of a chamber law (Eqs. 15–16) [Pa/m^3].

    Parameters are those of :func:`chamber_pressure`.
    """
    e, c = _as_terms(exponents, coefficients_kpa)
    v_cc = np.asarray(volume_m3, dtype=float) / CC_M3
    keep = e != 0
    e, c = e[keep], c[keep]
    terms = c * e * np.power(v_cc[..., None], e - 1.0)
    return terms.sum(axis=-1) * KPA_PA / CC_M3


def chamber_compliance(
    volume_m3: ArrayLike, exponents: Sequence[float], coefficients_kpa: Sequence[float]
) -> NDArray[np.float64]:
    """Chamber compliance C(V) = dV/dp (the C_1, C_2 of Eqs. 12–13) [m^3/Pa]."""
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
        V [m^3] with p(V) − p_atm = ``gauge_pa``.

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


def trapped_air_pressure(volume_m3: ArrayLike, p_atm_pa: float, air_m3: float) -> NDArray:
    """Absolute pressure of the trapped-air branch for V1 < 0 (Eq. 26b) [Pa].

    Parameters
    ----------
    volume_m3 : array_like
        Upper-chamber volume increment V1 ≤ 0 [m^3].
    p_atm_pa : float
        Atmospheric pressure [Pa].
    air_m3 : float
        Trapped-air volume V̄_air at p_atm [m^3].

    Notes
    -----
    Isothermal expansion of V̄_air by |V1|: p1 = p_atm V̄_air / (V̄_air + |V1|).
    """
    v = np.asarray(volume_m3, dtype=float)
    return p_atm_pa * air_m3 / (air_m3 + np.abs(v))


def upper_chamber_pressure(
    volume_m3: ArrayLike,
    exponents: Sequence[float],
    coefficients_kpa: Sequence[float],
    p_atm_pa: float,
    air_m3: float,
) -> NDArray[np.float64]:
    """Absolute upper-chamber pressure, both branches (Eqs. 26a–b) [Pa].

    Eq. (15) for V1 > 0, the trapped-air law of Eq. (26b) for V1 ≤ 0; both give p_atm at V1 = 0,
    so the law is continuous there.
    """
    v = np.asarray(volume_m3, dtype=float)
    positive = np.maximum(v, 0.0)
    law = p_atm_pa + chamber_pressure(positive, exponents, coefficients_kpa)
    return np.where(v > 0, law, trapped_air_pressure(np.minimum(v, 0.0), p_atm_pa, air_m3))


def k_kpa_lpm_to_si(k_kpa_lpm: float, n: float = 2.0) -> float:
    """Convert an orifice coefficient from kPa/lpm^n to Pa/(m^3/s)^n."""
    return k_kpa_lpm * KPA_PA / LPM_M3_S**n


def k_si_to_kpa_lpm(k_si: float, n: float = 2.0) -> float:
    """Convert an orifice coefficient from Pa/(m^3/s)^n to kPa/lpm^n."""
    return k_si * LPM_M3_S**n / KPA_PA


def discharge_coefficient(k_si: float, area_m2: float, density_kg_m3: float) -> float:
    """Ultimate discharge coefficient C_du of a path (Eq. 17) [-].

    Parameters
    ----------
    k_si : float
        Orifice coefficient of Δp = k q|q| [Pa s^2/m^6].
    area_m2 : float
        Cross-sectional area A_i of the path [m^2].
    density_kg_m3 : float
        Fluid density ρ [kg/m^3].

    Notes
    -----
    Eq. (17), q = C_du A_i (2 Δp/ρ)^(1/2), with Δp = k q² gives C_du = (ρ / (2 k A_i²))^(1/2).

    Examples
    --------
    >>> round(discharge_coefficient(k_kpa_lpm_to_si(0.529), 0.2726e-4, 1059.0), 3)
    0.612
    """
    return float(np.sqrt(density_kg_m3 / (2.0 * k_si * area_m2**2)))


def k_from_discharge_coefficient(c_du: float, area_m2: float, density_kg_m3: float) -> float:
    """Inverse of :func:`discharge_coefficient`: k = ρ / (2 C_du² A_i²) [Pa s^2/m^6]."""
    return density_kg_m3 / (2.0 * c_du**2 * area_m2**2)


def inertance(density_kg_m3: float, length_m: float, area_m2: float) -> float:
    """Fluid inertance of a track path, I = ρ l / A (Eq. 21; A_i2 for path 2) [kg/m^4]."""
    return density_kg_m3 * length_m / area_m2
