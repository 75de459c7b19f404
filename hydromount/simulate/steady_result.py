"""The result of :func:`~.steady.steady_state`: the periodic steady state at one test point,
its time history, its table row and its figures."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import laws
from ..datasets.timehistory import TimeHistory
from ..datasets.units import to_si
from .equilibrium import Equilibrium
from .fourier import Harmonics

__all__ = ["SteadyState"]


@dataclass
class SteadyState:
    """The periodic steady state at one frequency and amplitude (SI throughout).

    Attributes
    ----------
    params_name : str or None
        Name of the parameter set.
    frequency_hz, amplitude_m : float
        f [Hz] and X [m].
    equilibrium : Equilibrium
        The static state about which x moves.
    harmonics : Harmonics
        F_T0, F̂_Tm, φ_m of F_T (Eqs. 28–32), exact to the integrator's tolerance.
    Q : numpy.ndarray of complex
        Q_j* = q̂_j / (jωX) per track path (Eqs. 35–36) [m^2].
    p1_min_pa, p1_max_pa : float
        Extremes of the upper-chamber pressure over the cycle (absolute) [Pa].
    cycles, delta_F, residual, tol, converged
        Convergence: cycles integrated, last cycle-to-cycle change of F_T (relative), the
        periodicity residual of the last cycle (scaled), the tolerance both had to meet.
    steps_per_cycle : int
        Accepted integrator steps of the last cycle.
    loop_area_J : float
        ∮ F_T dx over one cycle [J].
    losses_J : dict of str to float
        The energy each component dissipates per cycle, by its loss's name (``track``,
        ``rubber``, and ``decoupler``, ``gas`` where the model has them) [J].
    t, x, F_T, p1, p2, V1, V2 : numpy.ndarray
        One steady cycle sampled at ``samples_per_cycle`` + 1 points from t = 0 to T
        (x = X sin ωt) [s, m, N, Pa, Pa, m^3, m^3].
    q : dict of str to numpy.ndarray
        Path flows over that cycle, keyed ``q_i1``, ``q_i2``, … [m^3/s].
    outputs : dict of str to numpy.ndarray
        The components' declared outputs over that cycle, by name (SI: the decoupler plate's
        travel ``x_d`` [m], the gas model's free air ``gas`` [m^3]).
    values : dict of str to float
        The components' declared amplitudes and means, by name (SI: the plate's first
        harmonic ``X_d`` [m], the mean free air ``gas_mean`` [m^3]).
    declared : tuple of Output
        The declarations of those outputs (their units and docs), in the components' order.
    model : str
        What the model is (the equations and its optional components, for the files).
    """

    params_name: str | None
    frequency_hz: float
    amplitude_m: float
    equilibrium: Equilibrium
    harmonics: Harmonics
    Q: np.ndarray
    p1_min_pa: float
    p1_max_pa: float
    cycles: int
    delta_F: float
    residual: float
    tol: float
    converged: bool
    steps_per_cycle: int
    loop_area_J: float
    losses_J: dict[str, float]
    t: np.ndarray
    x: np.ndarray
    F_T: np.ndarray
    p1: np.ndarray
    p2: np.ndarray
    V1: np.ndarray
    V2: np.ndarray
    q: dict[str, np.ndarray]
    preload_n: float | None = None
    path_names: tuple[str, ...] = ()
    p_atm_pa: float = laws.P_ATM_PA
    outputs: dict[str, np.ndarray] = field(default_factory=dict)
    values: dict[str, float] = field(default_factory=dict)
    declared: tuple = ()
    model: str = "Kim & Singh (1993) Eqs. 14, 19-26"
    _resample: object = field(default=None, repr=False)

    # ---- the paper's frequency-response quantities (Eqs. 33-36)
    @property
    def K_N_m(self) -> float:
        """K = F̂_T1 / X (Eq. 34) [N/m]."""
        return float(self.harmonics.amplitude[0] / self.amplitude_m)

    @property
    def phi_K_rad(self) -> float:
        """φ_K, phase lead of F_T over x (Eq. 34) [rad]."""
        return float(self.harmonics.phase[0])

    @property
    def F_T0_N(self) -> float:
        """F_T0, mean of F_T (Eq. 28) [N]."""
        return float(self.harmonics.mean)

    @property
    def q_i1(self) -> np.ndarray:
        return self.q["q_i1"]

    @property
    def q_i2(self) -> np.ndarray:
        return self.q["q_i2"]

    @property
    def Q_i1_m2(self) -> float:
        """Q_i1 = |q̂_i1| / |ẋ̂| (Eq. 35) [m^2]."""
        return float(abs(self.Q[0]))

    @property
    def phi_qi1_rad(self) -> float:
        """φ_qi1, phase lead of q_i1 over ẋ (Eq. 35) [rad]."""
        return float(np.angle(self.Q[0]))

    @property
    def Q_i2_m2(self) -> float:
        """Q_i2 (Eq. 36) [m^2] (NaN-free: 0 for a one-path track)."""
        return float(abs(self.Q[1])) if len(self.Q) > 1 else 0.0

    @property
    def phi_qi2_rad(self) -> float:
        """φ_qi2 (Eq. 36) [rad]."""
        return float(np.angle(self.Q[1])) if len(self.Q) > 1 else 0.0

    @property
    def track_loss_J(self) -> float:
        """Energy dissipated per cycle in the track's resistances [J]."""
        return self.losses_J["track"]

    @property
    def rubber_loss_J(self) -> float:
        """Energy dissipated per cycle by the rubber's damping b_r [J]."""
        return self.losses_J["rubber"]

    @property
    def dissipated_J(self) -> float:
        """Energy dissipated per cycle by every component [J]."""
        return sum(self.losses_J.values())

    def output(self, name: str):
        """A declared output by name: an amplitude or a mean (``X_d``, ``gas_mean``) [SI], or
        an array over the cycle (``x_d``, ``gas``)."""
        if name in self.values:
            return self.values[name]
        if name in self.outputs:
            return self.outputs[name]
        have = ", ".join([*self.values, *self.outputs]) or "none"
        raise KeyError(f"this model has no output {name!r}; its outputs: {have}")

    @property
    def energy_balance(self) -> float:
        """(∮F_T dx − dissipation) / ∮F_T dx: zero for an exact periodic solution [-]."""
        loss = self.dissipated_J
        return float((self.loop_area_J - loss) / self.loop_area_J) if self.loop_area_J else 0.0

    # ---- outputs
    def to_timehistory(self, cycles: int = 1, samples_per_cycle: int | None = None) -> TimeHistory:
        """The steady state as a ``timehistory`` (source ``predicted``), time from 0 with
        x = X sin ωt, ``cycles`` whole cycles at ``samples_per_cycle`` (default: as stored)."""
        stored = len(self.t) - 1
        arrs = (
            self if samples_per_cycle in (None, stored) else self._resample(int(samples_per_cycle))
        )
        period = 1.0 / self.frequency_hz
        reps = max(int(cycles), 1)

        def tile(a):
            return np.concatenate([np.asarray(a)[:-1]] * reps + [np.asarray(a)[-1:]])

        t = np.concatenate([arrs.t[:-1] + k * period for k in range(reps)] + [[reps * period]])
        signals = {"p1": tile(arrs.p1), "p2": tile(arrs.p2), "V1": tile(arrs.V1),
                   "V2": tile(arrs.V2)}  # fmt: skip
        for name, v in arrs.q.items():
            signals[name] = tile(v)
        for name, v in arrs.outputs.items():
            signals[name] = tile(v)
        return TimeHistory(
            t=t,
            x=self.amplitude_m * np.sin(2.0 * np.pi * self.frequency_hz * t),
            F_T=tile(arrs.F_T),
            frequency_hz=self.frequency_hz,
            amplitude_m=self.amplitude_m,
            signals=signals,
            preload_n=self.preload_n,
            channel=_channel_code(self.path_names) or self.params_name,
            source="predicted",
            metadata={
                "params": str(self.params_name),
                "model": self.model,
                "generator": "hydromount simulate",
            },
        )

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(
            self,
            params=self.params_name,
            frequency_Hz=self.frequency_hz,
            amplitude_mm=self.amplitude_m * 1e3,
            K_N_mm=self.K_N_m / 1e3,
            phi_K_deg=float(np.degrees(self.phi_K_rad)),
            converged=bool(self.converged),
        )

    def to_pandas(self):
        """One steady cycle, the ``timehistory`` CSV's columns (``t [s]``, ``x [mm]``, ...)."""
        return self.to_timehistory().to_pandas()

    def to_dict(self) -> dict:
        """Machine-readable results (units in the keys), as printed by ``--json``."""
        h = self.harmonics
        out = {
            "params": self.params_name,
            "frequency_Hz": self.frequency_hz,
            "amplitude_mm": self.amplitude_m * 1e3,
            "equilibrium": self.equilibrium.to_dict(),
            "F_T0_N": self.F_T0_N,
            "harmonics": [
                {
                    "m": m + 1,
                    "amplitude_N": float(h.amplitude[m]),
                    "phase_deg": float(np.degrees(h.phase[m])),
                }
                for m in range(len(h.amplitude))
            ],
            "K_N_per_mm": self.K_N_m * 1e-3,
            "phi_K_deg": float(np.degrees(self.phi_K_rad)),
            "p1_min_kPa": self.p1_min_pa / laws.KPA_PA,
            "p1_max_kPa": self.p1_max_pa / laws.KPA_PA,
            "loop_area_J": self.loop_area_J,
            "dissipated_J": self.dissipated_J,
            "convergence": {
                "converged": bool(self.converged),
                "cycles": int(self.cycles),
                "delta_F": _finite_or_none(self.delta_F),
                "residual": _finite_or_none(self.residual),
                "tol": float(self.tol),
                "steps_per_cycle": int(self.steps_per_cycle),
            },
        }
        for o in self.declared:  # in the files' units, the unit in the key
            scale = 1.0 / to_si(1.0, o.unit, o.quantity)
            if o.kind == "cycle":
                arr = self.outputs[o.name]
                out[f"{o.name}_min_{o.unit}"] = float(arr.min() * scale)
                out[f"{o.name}_max_{o.unit}"] = float(arr.max() * scale)
            else:
                out[f"{o.name}_{o.unit}"] = float(self.values[o.name] * scale)
        for name, loss in self.losses_J.items():
            if name not in ("track", "rubber"):  # (the base model's: in dissipated_J)
                out[f"{name}_loss_J"] = loss
        for j, name in enumerate(self.path_names):
            out[f"Q_i{j + 1}_cm2"] = float(abs(self.Q[j]) * 1e4)
            out[f"phi_qi{j + 1}_deg"] = float(np.degrees(np.angle(self.Q[j])))
            out[f"path{j + 1}_name"] = name
        return out

    def summary(self) -> str:
        """The harmonics table and the frequency-response quantities, as text."""
        h = self.harmonics
        lines = [
            f"steady state of {self.params_name or 'mount'} at f = {self.frequency_hz:g} Hz, "
            f"X = {self.amplitude_m * 1e3:g} mm",
            f"  F_T0 = {self.F_T0_N:.4g} N (mean, Eq. 28)",
            "   m   F_Tm [N]   phi_m [deg]",
        ]
        for m in range(len(h.amplitude)):
            lines.append(f"  {m + 1:2d} {h.amplitude[m]:10.4g} {np.degrees(h.phase[m]):12.3f}")
        phi_k = np.degrees(self.phi_K_rad)
        lines.append(f"  K     = {self.K_N_m * 1e-3:.5g} N/mm,  phi_K = {phi_k:.4f} deg")
        for j, name in enumerate(self.path_names):
            lines.append(
                f"  Q_i{j + 1} ({name}) = {abs(self.Q[j]) * 1e4:.5g} cm^2,  "
                f"phi_qi{j + 1} = {np.degrees(np.angle(self.Q[j])):.3f} deg"
            )
        for o in self.declared:
            scale = 1.0 / to_si(1.0, o.unit, o.quantity)
            if o.kind == "cycle":
                arr = self.outputs[o.name] * scale
                lines.append(f"  {o.name} over the cycle: {arr.min():.4g} .. {arr.max():.4g} "
                             f"{o.unit} ({o.doc})")  # fmt: skip
            else:
                lines.append(f"  {o.name} = {self.values[o.name] * scale:.5g} {o.unit} ({o.doc})")
        extra = {k: v for k, v in self.losses_J.items() if k not in ("track", "rubber")}
        if extra:
            lines.append("  dissipated by " + ", ".join(f"{k} {v:.4g} J" for k, v in extra.items()))
        lines += [
            f"  p1 min/max = {self.p1_min_pa / 1e3:.4g} / {self.p1_max_pa / 1e3:.4g} kPa (abs)",
            f"  loop area {self.loop_area_J:.5g} J, dissipated {self.dissipated_J:.5g} J",
            f"  convergence: {'converged' if self.converged else 'NOT converged'} after "
            f"{self.cycles} cycles; cycle-to-cycle change of F_T {self.delta_F:.1e}, "
            f"periodicity residual {self.residual:.1e} (tol {self.tol:.0e}); "
            f"{self.steps_per_cycle} steps/cycle",
        ]
        return "\n".join(lines)

    def plot(self, path=None):
        """The paper's Fig. 6/8 views: x(t) and F_T(t), the F_T–x loop, p1(t), the p1–x loop."""
        from .plots import plot_steady_state

        return plot_steady_state(self, path)


def _finite_or_none(value: float) -> float | None:
    """JSON has no inf/NaN: a change not yet measured (no second cycle) is None."""
    return float(value) if np.isfinite(value) else None


def _channel_code(path_names) -> str | None:
    """The channel code shared by the path names (``N1``, ``N2`` → ``N``), if any."""
    codes = {name.rstrip("0123456789") for name in path_names}
    return codes.pop() if len(codes) == 1 and "" not in codes else None
