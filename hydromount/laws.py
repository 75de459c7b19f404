"""The units and unit conversions of the mount's laws, and the discharge coefficient (Eq. 17).

The chamber laws are the power series of Eqs. (15)–(16) of Kim & Singh,

    p − p_atm = Σ_k c_k V^e_k ,

whose coefficients are stored, as in the paper and in the parameter file, in kPa per cc^e_k
(``coefficients_kPa``); the reference scales 1 cc and 1 kPa (:data:`CC_M3`, :data:`KPA_PA`)
only make the stored numbers readable.  The series is written once, in the chambers component
(:func:`hydromount.components.chambers.chamber_series`, with the trapped-air branch of
Eq. (26b) in :func:`hydromount.components.chambers.upper_pressure`); its numpy form, on
volumes in [m^3] giving gauge pressures in [Pa], is
:func:`hydromount.components.chambers.chamber_pressure` and its slope, compliance and inverse.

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

import numpy as np

__all__ = [
    "CC_M3",
    "CM2_M2",
    "CM_M",
    "GLYCOL_DENSITY_KG_M3",
    "KPA_PA",
    "LPM_M3_S",
    "P_ATM_PA",
    "TRACK_LAWS",
    "discharge_coefficient",
    "inertance",
    "k_from_discharge_coefficient",
    "k_kpa_lpm_to_si",
    "k_si_to_kpa_lpm",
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
