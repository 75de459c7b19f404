"""The linearized mount: complex dynamic stiffness K*(jω) and track flows Q_j*(jω).

Small motions about the static equilibrium (section 4.1) of Eqs. (14), (19)–(26): with v the
transferred volume, C1 = dV1/dp1 and C2 = dV2/dp2 at V̄1, V̄2, and R_j = dΔp_j/dq at q = 0,

    p1' = (v − A_p x) / C1,   p2' = −v / C2,   (I_j s + R_j) q_j = p2' − p1',   s v = Σ q_j .

With Z(s) = 1 / Σ_j 1/(I_j s + R_j) the total flow is (p2' − p1')/Z, so

    v = A_p x / (C1 (s Z + 1/C1 + 1/C2)),
    K*(s) = F_T / x = k_r + s b_r + A_p²/C1 − (A_p²/C1²) / (s Z + 1/C1 + 1/C2),
    Q_j*(s) = q_j / (s x) = (A_p / C1) Z / ((s Z + 1/C1 + 1/C2) (I_j s + R_j)),

at s = jω.  For x = X sin ωt, F_T = |K*| X sin(ωt + arg K*): φ_K = arg K* is the phase lead
of F_T over x (Eqs. 33–34), and arg Q_j* the phase lead of q_j over ẋ (Eqs. 35–36).  With
the pure quadratic law R_j = 0 and the linear model is undamped (a pole at the track resonance).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..params import MountParams
from .equilibrium import Equilibrium, equilibrium
from .model import lower_pressure, system, upper_pressure

__all__ = ["linear_flows", "linear_stiffness", "track_resonance_hz"]


def _parts(params: MountParams, frequency_hz: ArrayLike, eq: Equilibrium | None):
    eq = equilibrium(params) if eq is None else eq
    f = np.asarray(frequency_hz, float)
    s = system(params, float(np.ravel(f)[0]) if f.size else 1.0, eq)
    _p1, s1 = upper_pressure(eq.V1_m3, s, slope=True)
    _p2, s2 = lower_pressure(eq.V2_m3, s, slope=True)
    # R_j = dΔp/dq at q = 0: a_j, plus k_j for a power law with n = 1
    r = s.track_a + np.where(s.track_n == 1.0, s.track_k, 0.0)
    jw = 1j * 2.0 * np.pi * f
    imp = jw[..., None] * s.inertance + r  # I_j s + R_j, paths last
    z = 1.0 / (1.0 / imp).sum(axis=-1)
    denom = jw * z + float(s1) + float(s2)
    return f, s, float(s1), denom, imp, jw, z


def linear_stiffness(
    params: MountParams, frequency_hz: ArrayLike, *, eq: Equilibrium | None = None
) -> complex | np.ndarray:
    """Complex dynamic stiffness K*(jω) of the linearized mount [N/m].

    Parameters
    ----------
    params : MountParams
    frequency_hz : float or array_like
        Excitation frequency f = ω/2π [Hz]; k_r(f), b_r(f) are taken at each frequency.
    eq : Equilibrium, optional
        The static state to linearize about; default :func:`equilibrium` (``paper``).

    Returns
    -------
    complex or numpy.ndarray of complex
        K* = K e^{jφ_K} [N/m]; φ_K = angle(K*) is the phase lead of F_T over x.

    Examples
    --------
    >>> from hydromount.datasets import load_params
    >>> k = linear_stiffness(load_params("kim-singh-1993-N"), 1e-3)
    >>> round(abs(k) / 1e3, 1)  # near static: k_r + A_p^2 / (C1 + C2)
    227.4
    """
    f, s, s1, denom, _imp, jw, _z = _parts(params, frequency_hz, eq)
    a2 = s.piston_area_m2**2
    k_r = params.rubber.stiffness(f)
    b_r = params.rubber.damping(f)
    k = k_r + jw * b_r + a2 * s1 - a2 * s1**2 / denom
    return complex(k) if np.ndim(k) == 0 else k


def linear_flows(
    params: MountParams, frequency_hz: ArrayLike, *, eq: Equilibrium | None = None
) -> np.ndarray:
    """Track-path flows against the stroke velocity, Q_j* = q̂_j / (jω X), linearized [m^2].

    Returns an array with the paths on the last axis (Eqs. 35–36; arg is the phase lead of q_j
    over ẋ).
    """
    _f, s, s1, denom, imp, jw, z = _parts(params, frequency_hz, eq)
    drive = s.piston_area_m2 * s1 * jw * z / denom  # (p2' − p1') per unit x
    return drive[..., None] / (jw[..., None] * imp)


def track_resonance_hz(params: MountParams, *, eq: Equilibrium | None = None) -> float:
    """Undamped track resonance of the linear model, √((1/C1 + 1/C2) Σ 1/I_j) / 2π [Hz]."""
    _f, s, s1, _d, _imp, _jw, _z = _parts(params, 1.0, eq)
    _p2, s2 = lower_pressure((eq or equilibrium(params)).V2_m3, s, slope=True)
    return float(np.sqrt((s1 + float(s2)) * (1.0 / s.inertance).sum()) / (2.0 * np.pi))
