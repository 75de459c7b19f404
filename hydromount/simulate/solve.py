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
from .model import System, system

__all__ = [
    "CycleSamples",
    "FrequencySolution",
    "cycle_means",
    "declared_values",
    "filter_quadratures",
    "force_scale",
    "frequency_solution",
    "loss_angle",
    "out_of_range",
    "range_problems",
    "sample_cycle",
    "solve_frequency",
    "stiffness",
]


@dataclass
class FrequencySolution:
    """Steady states at one frequency, one row per amplitude (SI)."""

    system: System
    X: np.ndarray  # (L,) [m]
    y0: np.ndarray  # (L, S) periodic state at θ = 0
    coef: np.ndarray  # (L, 1 + 2M) F_T0, a_m, b_m of F_T [N]
    Q: np.ndarray  # (L, J) complex q̂_j / (jωX)  [m^2]
    extremes: np.ndarray  # (L, 2, 6 + NH) values and phases [SI, rad]
    energy: np.ndarray  # (L, 1 + NL): ∮F_T dx, then each rate's integral per cycle (layout.rates)
    cycles: np.ndarray
    delta_F: np.ndarray
    residual: np.ndarray
    converged: np.ndarray
    steps: np.ndarray
    h_next: np.ndarray
    harmonics: int
    first: dict = None  # signal name → (L,) complex first harmonic ŝ (s ≈ Im(ŝ e^{jθ}))
    matrix: np.ndarray | None = None  # (L, S, S) Newton's last matrix (for the continuation)
    evaluations: np.ndarray | None = None  # (L, 2) rhs evaluations: plain, variational

    def loss_J(self, name: str) -> np.ndarray:
        """Energy dissipated per cycle by one component (``track``, ``rubber``, …) [J]."""
        return self.energy[:, 1 + self.system.layout.rate(name)]

    def output_values(self) -> dict[str, np.ndarray]:
        """The components' declared amplitude and mean outputs per lane, by name (SI)."""
        s = self.system
        return declared_values(s.layout, self.first, self.energy, s.frequency_hz)

    def mean_of(self, name: str) -> np.ndarray:
        """The cycle mean of a rate a component integrates for it (``free_air``: the gas
        model's free air n, normal volume [m^3]) per lane (:func:`cycle_means`)."""
        return cycle_means(self.system.layout, self.energy, self.system.frequency_hz)[name]

    def amplitude_of(self, signal: str) -> np.ndarray:
        """First-harmonic amplitude of a harmonic signal (e.g. ``x_d``) [its unit]."""
        return np.abs(self.first[signal])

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
        return stiffness(self.coef, self.X, self.harmonics)

    @property
    def phi_K(self) -> np.ndarray:
        """φ_K = φ_1, phase lead of F_T over x (Eq. 34) [rad]."""
        return loss_angle(self.coef, self.harmonics)


def stiffness(coef: np.ndarray, X: np.ndarray, harmonics: int) -> np.ndarray:
    """K = F̂_T1 / X (Eq. 34) [N/m] from F_T's series ``coef`` (…, 1 + 2M) [N] and the
    amplitudes ``X`` [m] (broadcast against ``coef``'s leading axes)."""
    return np.hypot(coef[..., 1], coef[..., 1 + harmonics]) / X


def loss_angle(coef: np.ndarray, harmonics: int) -> np.ndarray:
    """φ_K = φ_1 (Eq. 34) [rad], the phase lead of F_T over x, from F_T's series ``coef``."""
    return np.arctan2(coef[..., 1 + harmonics], coef[..., 1])


def force_scale(s: System, X: np.ndarray) -> np.ndarray:
    """A scale of F_T's amplitude, (k_r + A_p^2 dp1/dV1) X, for the quadratures' tolerance [N]."""
    return (s.k_r_N_m + s.piston_area_m2**2 * s.static_upper_slope_pa_m3) * X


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
    matrix: np.ndarray | None = None,
    reuse: bool = False,
    compiled: bool = False,
    like: System | None = None,
) -> FrequencySolution:
    """Periodic steady states at ``frequency_hz`` for the amplitudes ``X`` [m].

    ``y_guess``, ``h0`` and ``matrix`` (Newton's matrix per lane, ``FrequencySolution.matrix``)
    carry a neighbouring frequency's solution into this one (the sweep's continuation);
    ``like``, the system packed at another frequency, saves packing it again
    (:func:`~.model.system`).

    Raises
    ------
    DomainError
        When the state leaves the lower chamber law's domain (V2 ≤ 0), naming the law, the
        volume and the time.
    """
    s = system(params, frequency_hz, eq, like=like)
    X = np.atleast_1d(np.asarray(X, float))
    y_guess = np.zeros((len(X), s.n_states)) if y_guess is None else y_guess

    def fail(lane, status, x_lane, cycle):
        code, theta = int(status[0]), float(status[1])
        t = theta / s.omega
        where = (
            f"at f = {frequency_hz:g} Hz, X = {x_lane * 1e3:g} mm, t = {t:.6g} s into "
            f"integrated cycle {cycle} (x = {x_lane * np.sin(theta) * 1e3:.4g} mm)"
        )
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
            else (
                "the step control needed too many steps (more than the cycle's budget of "
                f"{kernel.step_budget(s)} accepted steps)"
            )
        )
        raise DomainError(f"the integration failed: {reason} {where}")

    po = periodic.periodic_states(
        s, X, y_guess, harmonics=harmonics, force_scale=force_scale(s, X), h0=h0, tol=tol,
        rtol=rtol, max_cycles=max_cycles, backend=backend, on_failure=fail, matrix=matrix,
        reuse=reuse, compiled=compiled,
    )  # fmt: skip
    return frequency_solution(s, X, po, harmonics)


def frequency_solution(
    s: System, X: np.ndarray, po: periodic.PeriodicOut, harmonics: int
) -> FrequencySolution:
    """The Fourier filter's results (Eqs. 27–36) from the periodic states' kernel output."""
    coef, first, Q, energy = filter_quadratures(s.layout, po.quad, X, s.omega, harmonics)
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
        first=first,
        matrix=po.matrix,
        evaluations=po.evaluations,
    )


def filter_quadratures(lay, quad: np.ndarray, X: np.ndarray, omega, harmonics: int) -> tuple:
    """The Fourier filter (Eqs. 27–36) of the kernel's quadratures ``quad`` (…, NQ): F_T's
    series (…, 1 + 2M) [N], each harmonic signal's first harmonic {name: complex ŝ, s ≈ Im(ŝ
    e^{jθ})}, the track flows' Q_j = q̂_j / (jωX) (…, J) [m^2] and the energies per cycle
    (…, 1 + NL) [J] (∮F_T dx, then each loss).  ``X`` [m] and ``omega`` [rad/s] broadcast
    against the leading axes (one frequency's lanes, or a run's frequencies × lanes)."""
    ql = lay.quad_layout(harmonics)
    coef = periodic.series(quad, harmonics)
    # s ≈ a sin θ + b cos θ: complex amplitude a + j b against sin θ
    first = {
        name: (quad[..., ql[f"{name}_sin"]] + 1j * quad[..., ql[f"{name}_cos"]]) / np.pi
        for name in lay.signals
    }
    # ẋ = Xω cos θ = Xω sin(θ + π/2), so Q_j* = q̂_j / (j X ω)
    n_paths = lay.flows.stop - lay.flows.start
    Q = np.stack([first[f"q_i{j + 1}"] for j in range(n_paths)], axis=-1) / (
        1j * (X * omega)[..., None]
    )
    energy = np.stack(
        [quad[..., ql["work"]]] + [quad[..., ql[f"{name}_rate"]] for name in lay.rates], axis=-1
    )
    return coef, first, Q, energy


def declared_values(lay, first: dict, energy: np.ndarray, frequency_hz) -> dict[str, np.ndarray]:
    """The components' declared amplitudes (|ŝ| of a harmonic signal's first harmonic) and
    means (:func:`cycle_means`) by name, from :func:`filter_quadratures`' ``first`` and
    ``energy`` [SI]."""
    means = None
    out = {}
    for o in lay.outputs_of("amplitude", "mean"):
        if o.kind == "amplitude":
            out[o.name] = np.abs(first[o.ref])
        else:
            means = cycle_means(lay, energy, frequency_hz) if means is None else means
            out[o.name] = means[o.ref]
    return out


def cycle_means(lay, energy: np.ndarray, frequency_hz) -> dict[str, np.ndarray]:
    """The cycle mean of each rate the layout integrates for its mean (``lay.means``), from
    the integrals ``energy`` (…, 1 + NL) of :func:`filter_quadratures`: ∫ r dt over one period
    times f.  ``frequency_hz`` broadcasts against the leading axes."""
    return {name: energy[..., 1 + lay.rate(name)] * frequency_hz for name in lay.means}


def out_of_range(params: MountParams, extremes: np.ndarray) -> np.ndarray:
    """Where a cycle's extremes (…, 2, 6 + NH) leave a law's fitted range (V1 above the upper
    law's, V2 outside the lower law's, |q_j| above a path's flow range): bool (…)."""
    ext = extremes
    up, lo = params.upper_chamber.volume_range_m3, params.lower_chamber.volume_range_m3
    out = (
        (ext[..., 0, kernel.EXT_V1MAX] > up[1])
        | (ext[..., 0, kernel.EXT_V2MIN] < lo[0])
        | (ext[..., 0, kernel.EXT_V2MAX] > lo[1])
    )
    for j, path in enumerate(params.track):
        if path.flow_range_lpm is not None:
            out |= ext[..., 0, kernel.EXT_Q + j] > path.flow_range_lpm[1] * laws.LPM_M3_S
    return out


def range_problems(params: MountParams, sol: FrequencySolution) -> list[tuple[str, float, str]]:
    """Where the state leaves a law's fitted range: (law key, how far [SI], message) per lane."""
    out = []
    ext = sol.extremes
    s = sol.system
    up, lo = params.upper_chamber.volume_range_m3, params.lower_chamber.volume_range_m3
    # the lanes with something to report (the messages are built for those only)
    for i in np.flatnonzero(out_of_range(params, ext)):
        x = sol.X[i]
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


@dataclass
class CycleSamples:
    """One sampled cycle: t [s], F_T [N], p1, p2 [Pa], V1, V2 [m^3], q {name: [m^3/s]}, the
    other states by name (``x_d`` [m], ``v_d`` [m/s] with a decoupler) and the components'
    declared cycle outputs by name (SI: ``x_d`` [m], ``gas`` [m^3])."""

    t: np.ndarray
    F_T: np.ndarray
    p1: np.ndarray
    p2: np.ndarray
    V1: np.ndarray
    V2: np.ndarray
    q: dict
    states: dict
    outputs: dict


def sample_cycle(sol: FrequencySolution, lane: int, n: int, rtol: float, backend=None):
    """States at θ_i = 2π i / n over one cycle from the periodic state, and the signals the
    right-hand side computed there."""
    s = sol.system
    X = sol.X[lane : lane + 1]
    scale = s.scales(X)
    out = kernel.cycle(
        sol.y0[lane : lane + 1], X, sol.harmonics, s, rtol=rtol, atol_y=rtol * scale,
        atol_f=rtol * 2 * np.pi * force_scale(s, X), n_samples=n, backend=backend,
    )  # fmt: skip
    rec = out.record[0]
    S = s.n_states
    t = np.arange(n + 1) / (n * s.frequency_hz)
    lay = s.layout
    q = {f"q_i{j + 1}": rec[:, lay.slot(f"q_i{j + 1}")] for j in range(s.n_paths)}
    states = {name: rec[:, i] for i, name in enumerate(lay.state_names)}
    outputs = {o.name: o.ref(states, s) for o in lay.outputs_of("cycle")}
    return CycleSamples(
        t, rec[:, S + kernel.REC_F], rec[:, S + kernel.REC_P1], rec[:, S + kernel.REC_P2],
        rec[:, S + kernel.REC_V1], rec[:, S + kernel.REC_V2], q, states, outputs,
    )  # fmt: skip
