"""Periodic steady states at one frequency for several amplitudes, and what they mean.

Shared by :func:`~hydromount.simulate.steady_state` (one point, with its time history) and
:func:`~hydromount.simulate.sweep` (a map, with continuation from frequency to frequency).
Turns the kernel's quadratures into the Fourier filter's results (Eqs. 27–36), checks the
state against the laws' domains (an error) and fitted ranges (a warning), and says where.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import laws
from ..errors import DomainError
from ..params import MountParams
from . import kernel, periodic
from .equilibrium import Equilibrium
from .fourier import Harmonics
from .model import System, system, upper_pressure

__all__ = ["FrequencySolution", "force_scale", "range_problems", "solve_frequency"]


@dataclass
class FrequencySolution:
    """Steady states at one frequency, one row per amplitude (SI)."""

    system: System
    X: np.ndarray  # (L,) [m]
    y0: np.ndarray  # (L, S) periodic state at θ = 0
    coef: np.ndarray  # (L, 1 + 2M) F_T0, a_m, b_m of F_T [N]
    Q: np.ndarray  # (L, J) complex q̂_j / (jωX)  [m^2]
    extremes: np.ndarray  # (L, 2, 6 + J) values and phases [SI, rad]
    energy: np.ndarray  # (L, 3): ∮F_T dx, track loss, rubber loss per cycle [J]
    cycles: np.ndarray
    delta_F: np.ndarray
    residual: np.ndarray
    converged: np.ndarray
    steps: np.ndarray
    h_next: np.ndarray
    harmonics: int

    def harmonics_of(self, lane: int) -> Harmonics:
        """The Fourier filter of F_T (Eqs. 28–32) for one amplitude."""
        m = self.harmonics
        c = self.coef[lane]
        a, b = c[1 : 1 + m], c[1 + m :]
        return Harmonics(
            mean=float(c[0]),
            amplitude=np.hypot(a, b),
            phase=np.arctan2(b, a),
            frequency_hz=self.system.frequency_hz,
        )

    @property
    def K(self) -> np.ndarray:
        """K = F̂_T1 / X (Eq. 34) [N/m]."""
        m = self.harmonics
        return np.hypot(self.coef[:, 1], self.coef[:, 1 + m]) / self.X

    @property
    def phi_K(self) -> np.ndarray:
        """φ_K = φ_1, phase lead of F_T over x (Eq. 34) [rad]."""
        m = self.harmonics
        return np.arctan2(self.coef[:, 1 + m], self.coef[:, 1])


def force_scale(s: System, X: np.ndarray) -> np.ndarray:
    """A scale of F_T's amplitude, (k_r + A_p^2 dp1/dV1) X, for the quadratures' tolerance [N]."""
    _p1, s1 = upper_pressure(max(s.V1_bar_m3, 0.0), s, slope=True)
    return (s.k_r_N_m + s.piston_area_m2**2 * float(s1)) * X


def solve_frequency(
    params: MountParams,
    eq: Equilibrium,
    frequency_hz: float,
    X: np.ndarray,
    *,
    y_guess: np.ndarray | None = None,
    h0: np.ndarray | None = None,
    harmonics: int = 5,
    tol: float = periodic.DEFAULT_TOL,
    rtol: float = periodic.DEFAULT_RTOL,
    max_cycles: int = 60,
    backend: str | None = None,
) -> FrequencySolution:
    """Periodic steady states at ``frequency_hz`` for the amplitudes ``X`` [m].

    Raises
    ------
    DomainError
        When the state leaves the lower chamber law's domain (V2 ≤ 0), naming the law, the
        volume and the time.
    """
    s = system(params, frequency_hz, eq)
    packed = kernel.pack(s)
    X = np.atleast_1d(np.asarray(X, float))
    y_guess = np.zeros((len(X), 1 + s.n_paths)) if y_guess is None else y_guess

    def fail(lane, status, x_lane):
        code, theta = int(status[0]), float(status[1])
        t = theta / s.omega
        where = f"at f = {frequency_hz:g} Hz, X = {x_lane * 1e3:g} mm, t = {t:.6g} s into a cycle"
        if code == kernel.STATUS_DOMAIN:
            raise DomainError(
                "the lower chamber law (Eq. 16, lower_chamber) is defined for V2 > 0 only; "
                f"the state reaches V2 = {status[2] / laws.CC_M3:.4g} cc {where} "
                f"(V̄2 = {s.V2_bar_m3 / laws.CC_M3:.4g} cc, A_p X = "
                f"{s.piston_area_m2 * x_lane / laws.CC_M3:.4g} cc)"
            )
        reason = (
            "a value became non-finite"
            if code == kernel.STATUS_NONFINITE
            else ("the step control needed too many steps")
        )
        raise DomainError(f"the integration failed: {reason} {where}")

    po = periodic.periodic_states(
        packed, X, y_guess, harmonics=harmonics, force_scale=force_scale(s, X), h0=h0, tol=tol,
        rtol=rtol, max_cycles=max_cycles, backend=backend, on_failure=fail,
    )  # fmt: skip
    lay = kernel.quad_layout(harmonics, s.n_paths)
    quad = po.quad
    coef = periodic.series(quad, harmonics)
    qs, qc = quad[:, lay["qsin"]] / np.pi, quad[:, lay["qcos"]] / np.pi
    # q_j ≈ qs sin θ + qc cos θ: complex amplitude (qs + j qc) against sin θ; ẋ = Xω cos θ
    # = Xω sin(θ + π/2), so Q_j* = (qs + j qc) / (j X ω)
    Q = (qs + 1j * qc) / (1j * (X * s.omega)[:, None])
    energy = np.column_stack(
        [quad[:, lay["work"]], quad[:, lay["track_loss"]], quad[:, lay["rubber_loss"]]]
    )
    return FrequencySolution(
        system=s,
        X=X,
        y0=po.y0,
        coef=coef,
        Q=Q,
        extremes=po.extremes,
        energy=energy,
        cycles=po.cycles,
        delta_F=po.delta_F,
        residual=po.residual,
        converged=po.converged,
        steps=po.steps,
        h_next=po.h_next,
        harmonics=harmonics,
    )


def range_problems(params: MountParams, sol: FrequencySolution) -> list[tuple[str, float, str]]:
    """Where the state leaves a law's fitted range: (law key, how far [SI], message) per lane."""
    out = []
    ext = sol.extremes
    s = sol.system
    up, lo = params.upper_chamber.volume_range_m3, params.lower_chamber.volume_range_m3
    for i, x in enumerate(sol.X):
        where = f"at f = {s.frequency_hz:g} Hz, X = {x * 1e3:g} mm"

        def t_of(col, i=i):
            return ext[i, 1, col] / s.omega

        v1max = ext[i, 0, kernel.EXT_V1MAX]
        if v1max > up[1]:
            out.append(("upper_chamber.volume_range_cc", v1max - up[1],
                        f"the upper chamber law (Eq. 15) was fitted on V1 = {up[0] / laws.CC_M3:g}"
                        f"..{up[1] / laws.CC_M3:g} cc; the state reaches V1 = "
                        f"{v1max / laws.CC_M3:.4g} cc {where}, t = {t_of(kernel.EXT_V1MAX):.4g} s "
                        "into the cycle"))  # fmt: skip
        for col, bound, word in (
            (kernel.EXT_V2MIN, lo[0], "below"),
            (kernel.EXT_V2MAX, lo[1], "above"),
        ):
            v = ext[i, 0, col]
            if (v < bound) if word == "below" else (v > bound):
                out.append(("lower_chamber.volume_range_cc", abs(v - bound),
                            f"the lower chamber law (Eq. 16) was fitted on V2 = "
                            f"{lo[0] / laws.CC_M3:g}..{lo[1] / laws.CC_M3:g} cc; the state reaches "
                            f"V2 = {v / laws.CC_M3:.4g} cc {where}, t = {t_of(col):.4g} s into "
                            "the cycle"))  # fmt: skip
        for j, path in enumerate(params.track):
            if path.flow_range_lpm is None:
                continue
            qmax = ext[i, 0, kernel.EXT_Q + j]
            hi = path.flow_range_lpm[1] * laws.LPM_M3_S
            if qmax > hi:
                out.append((f"track.paths.{j}.flow_range_lpm", qmax - hi,
                            f"the track law of path {path.name} was fitted up to |q| = "
                            f"{path.flow_range_lpm[1]:g} lpm; the flow reaches "
                            f"{qmax / laws.LPM_M3_S:.4g} lpm {where}, "
                            f"t = {t_of(kernel.EXT_Q + j):.4g} s into the cycle"))  # fmt: skip
    return out
