"""The linearized mount: complex dynamic stiffness K*(jω) and track flows Q_j*(jω).

Small motions about the static equilibrium (section 4.1) of the model's equations: the
compiled right-hand side (:mod:`.rhs`) gives its Jacobian at the static state (y = 0, x = ẋ = 0),

    dy/dt = A y + B x + B' ẋ,     F_T = C y + D x + E ẋ ,

so for x = X e^{jωt}, y = (jω I − A)⁻¹ (B + jω B') X and

    K*(jω) = F_T / x = C (jω I − A)⁻¹ (B + jω B') + D + jω E ,
    Q_j*(jω) = q_j / (jω x) .

For the base model this is the familiar two-chamber result: with C1 = dV1/dp1, C2 = dV2/dp2
at V̄1, V̄2, R_j = dΔp_j/dq at q = 0 and Z(s) = 1 / Σ_j 1/(I_j s + R_j),

    K*(s) = k_r + s b_r + A_p²/C1 − (A_p²/C1²) / (s Z + 1/C1 + 1/C2) .

For x = X sin ωt, F_T = |K*| X sin(ωt + arg K*): φ_K = arg K* is the phase lead of F_T over
x (Eqs. 33–34), and arg Q_j* the phase lead of q_j over ẋ (Eqs. 35–36).  With the pure
quadratic law R_j = 0 and the linear model is undamped (a pole at the track resonance).  A
decoupler enters with its plate inside the gap (the stops inactive, unless the gap is 0).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..components.spec import R_F
from ..params import MountParams
from .equilibrium import Equilibrium, equilibrium
from .model import evaluate, lower_pressure, system, upper_pressure

__all__ = ["linear_flows", "linear_response", "linear_stiffness", "track_resonance_hz"]


def linear_response(
    params: MountParams, frequency_hz: ArrayLike, *, eq: Equilibrium | None = None
) -> tuple[np.ndarray, np.ndarray, object]:
    """K*(jω) [N/m] and the states per unit stroke, y/x (shape (..., S)), and the layout.

    k_r(f) and b_r(f) are taken at each frequency.
    """
    eq = equilibrium(params) if eq is None else eq
    f = np.asarray(frequency_hz, float)
    flat = np.atleast_1d(f).ravel()
    uniq, inv = np.unique(flat, return_inverse=True)
    K = np.empty(uniq.size, complex)
    Y = None
    lay = None
    for i, fi in enumerate(uniq):
        s = system(params, float(fi), eq)
        lay = s.layout
        S = s.n_states
        ev = evaluate(s, np.zeros(S), 0.0, 0.0, jacobian=True)
        Jm = ev.J
        A, B, B2 = Jm[:S, :S], Jm[:S, S], Jm[:S, S + 1]
        C, D, E = Jm[S + R_F, :S], Jm[S + R_F, S], Jm[S + R_F, S + 1]
        jw = 2j * np.pi * fi
        y = np.linalg.solve(jw * np.eye(S) - A, B + jw * B2)
        K[i] = C @ y + D + jw * E
        if Y is None:
            Y = np.empty((uniq.size, S), complex)
        Y[i] = y
    K = K[inv].reshape(f.shape)
    Y = Y[inv].reshape((*f.shape, Y.shape[1]))
    return K, Y, lay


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
    k, _y, _lay = linear_response(params, frequency_hz, eq=eq)
    return complex(k) if np.ndim(k) == 0 else k


def linear_flows(
    params: MountParams, frequency_hz: ArrayLike, *, eq: Equilibrium | None = None
) -> np.ndarray:
    """Track-path flows against the stroke velocity, Q_j* = q̂_j / (jω X), linearized [m^2].

    Returns an array with the paths on the last axis (Eqs. 35–36; arg is the phase lead of q_j
    over ẋ).
    """
    f = np.asarray(frequency_hz, float)
    _k, y, lay = linear_response(params, f, eq=eq)
    jw = 2j * np.pi * f
    return y[..., lay.flows] / jw[..., None]


def track_resonance_hz(params: MountParams, *, eq: Equilibrium | None = None) -> float:
    """Undamped track resonance of the linear model, √((1/C1 + 1/C2) Σ 1/I_j) / 2π [Hz]."""
    eq = eq or equilibrium(params)
    s = system(params, 1.0, eq)
    _p1, s1 = upper_pressure(eq.V1_m3, s, slope=True)
    _p2, s2 = lower_pressure(eq.V2_m3, s, slope=True)
    return float(np.sqrt((float(s1) + float(s2)) * (1.0 / s.inertance).sum()) / (2.0 * np.pi))
