"""The model driven by any sampled stroke x(t): a sine sweep, a multi-sine, a transient.

:func:`simulate_drive` integrates the model from its static state at the record's first sample
(every state measured from the static state is then 0), with x and ẋ between samples from the
not-a-knot cubic spline of the samples, on the time axis (:mod:`.drive_kernel`: Dormand–Prince
5(4), the periodic solver's tolerances), and gives every ``timehistory`` signal at the
record's own sample times.  The model is the time domain's (:func:`~.assemble.layout`): a
rubber given as a frequency table is its Maxwell branches there
(:mod:`hydromount.components.maxwell`); a Voigt rubber of constants stays one.  The compiled
specification is the periodic solver's (the components' phases, :mod:`.rhs`), so every
component (the decoupler, the gas model) takes part.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import laws
from ..errors import DomainError, InputError, RangeWarning
from ..params import MountParams
from .assemble import model_parts
from .drive_kernel import N_SIGNALS, STATS
from .equilibrium import equilibrium
from .jit import build, default_backend
from .model import system
from .periodic import DEFAULT_RTOL

__all__ = ["DriveResult", "simulate_drive"]

#: Stroke and rate below which the states' absolute tolerance scales do not go: 1 µm, 2π·1 Hz.
_X_FLOOR_M, _W_FLOOR = 1e-6, 2.0 * math.pi
#: Steps allowed per sample before the integration is given up (a stiff or failing model).
_STEPS_PER_SAMPLE = 2000


@dataclass
class DriveResult:
    """The model's response to a drive x(t), at the drive's sample times (SI).

    Attributes
    ----------
    t, x : numpy.ndarray
        The drive's times [s] and stroke about the static position [m].
    F_T : numpy.ndarray
        Transmitted force about the preload (Eq. 14) [N].
    signals : dict of str to numpy.ndarray
        ``p1``, ``p2`` absolute [Pa], ``V1``, ``V2`` [m^3], ``q_i1`` … [m^3/s] and the
        components' declared outputs over time (``x_d`` [m], ``gas`` [m^3]).
    states : dict of str to numpy.ndarray
        Every state of the model by name (``f_m1`` … the Maxwell branches' forces [N]).
    params_name, model : str
        The parameter set's name and the model's description (the files' ``# model:``).
    preload_n : float
        F̄ [N].
    steps : (int, int)
        Accepted and rejected steps.
    range_warnings : list of str
        Where the state left a law's fitted range (each also warned).
    """

    t: np.ndarray
    x: np.ndarray
    F_T: np.ndarray
    signals: dict
    states: dict
    params_name: str | None
    model: str
    preload_n: float
    steps: tuple[int, int]
    range_warnings: list[str] = field(default_factory=list)

    @property
    def p1(self) -> np.ndarray:
        """Upper chamber pressure, absolute [Pa]."""
        return self.signals["p1"]

    @property
    def p1_min_pa(self) -> float:
        """The lowest p1 over the record [Pa] (the cavitation check's)."""
        return float(np.min(self.p1))

    def to_timehistory(self, metadata: dict | None = None):
        """As a ``timehistory`` record (``# excitation: drive``, source ``predicted``)."""
        from ..datasets.timehistory import TimeHistory

        meta = {"params": str(self.params_name), "model": self.model,
                "generator": "hydromount simulate --drive"}  # fmt: skip
        meta.update(metadata or {})
        return TimeHistory(t=self.t, x=self.x, F_T=self.F_T, frequency_hz=None,
                           amplitude_m=None, signals=dict(self.signals), preload_n=self.preload_n,
                           channel=self.params_name, source="predicted", metadata=meta,
                           excitation="drive")  # fmt: skip

    def to_pandas(self):
        """The ``timehistory`` CSV's columns (``t [s]``, ``x [mm]``, ``F_T [N]``, ...)."""
        return self.to_timehistory().to_pandas()

    def summary(self) -> str:
        """Ranges of the response, with units."""
        n = len(self.t)
        dur = self.t[-1] - self.t[0]
        lines = [
            f"drive of {n} samples over {dur:.6g} s ({(n - 1) / dur:.6g} Hz sampling) on "
            f"{self.params_name} ({self.model})",
            f"  x     {self.x.min() * 1e3:>10.4g} .. {self.x.max() * 1e3:<10.4g} mm",
            f"  F_T   {self.F_T.min():>10.5g} .. {self.F_T.max():<10.5g} N",
            f"  p1    {self.p1.min() / 1e3:>10.5g} .. {self.p1.max() / 1e3:<10.5g} kPa",
            f"  steps {self.steps[0]} accepted, {self.steps[1]} rejected",
        ]
        lines += [f"  warning: {w}" for w in self.range_warnings]
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """Machine-readable ranges (units in the keys), as ``--json`` prints them."""
        return {
            "params": self.params_name,
            "samples": len(self.t),
            "duration_s": float(self.t[-1] - self.t[0]),
            "x_range_mm": [float(self.x.min() * 1e3), float(self.x.max() * 1e3)],
            "F_T_range_N": [float(self.F_T.min()), float(self.F_T.max())],
            "p1_range_kPa": [float(self.p1.min() / 1e3), float(self.p1.max() / 1e3)],
            "steps_accepted": int(self.steps[0]),
            "steps_rejected": int(self.steps[1]),
            "range_warnings": list(self.range_warnings),
        }

    def plot(self, path):
        """x(t), F_T(t), p1(t) and the F_T–x loop, written to ``path``."""
        from .plots import plot_drive

        return plot_drive(self, path)


def simulate_drive(
    params: MountParams,
    t,
    x,
    *,
    rtol: float = DEFAULT_RTOL,
    equilibrium_method: str = "paper",
    backend: str | None = None,
) -> DriveResult:
    """The mount's response to a sampled stroke x(t), from its static state.

    Parameters
    ----------
    params : MountParams
    t : array_like
        Sample times, strictly increasing [s] (a record's are uniform; any increasing times
        work here).
    x : array_like
        Stroke about the static position under the preload, up positive [m].
    rtol : float, optional
        Relative tolerance of the step control [-]; each state's absolute tolerance is
        ``rtol`` times its natural size at the drive's largest stroke and mean rate (the
        periodic solver's rule).
    equilibrium_method : {"paper", "exact"}, optional
    backend : {"numba", "python"}, optional

    Returns
    -------
    DriveResult

    Raises
    ------
    InputError
        Fewer than two samples, times not increasing, values not finite (naming the sample).
    DomainError
        When the state leaves the lower chamber law's domain (V2 ≤ 0), naming the time.
    """
    from scipy.interpolate import CubicSpline

    t = np.ascontiguousarray(t, float)
    x = np.ascontiguousarray(x, float)
    _check_drive(t, x)
    eq = equilibrium(params, equilibrium_method)
    f_rubber = params.rubber.frequency_Hz[0] if params.rubber.frequency_Hz else 1.0
    s = system(params, f_rubber, eq, domain="time")
    lay = s.layout
    spline = CubicSpline(t, x, bc_type="not-a-knot" if len(t) > 3 else "natural")
    coef = np.ascontiguousarray(spline.c.T)  # (n − 1, 4), highest order first
    X_ref = max(float(np.max(np.abs(x))), _X_FLOOR_M)
    xd = spline(t, 1)
    rms_x = float(np.sqrt(np.mean((x - x.mean()) ** 2)))
    w_ref = max(_W_FLOOR, float(np.sqrt(np.mean(xd**2))) / rms_x) if rms_x > 0 else _W_FLOOR
    atol = np.ascontiguousarray(rtol * lay.scales(np.array([X_ref]), w_ref, s)[0])
    dt = float(np.min(np.diff(t)))
    ctrl = np.array([rtol, min(dt, 0.1 / w_ref), _STEPS_PER_SAMPLE * len(t)])
    S = lay.n_states
    y_out = np.zeros((len(t), S))
    sig_out = np.zeros((len(t), N_SIGNALS))
    stats = np.zeros(len(STATS))
    kern = build(lay.key, backend or default_backend())
    done = kern.drive(coef, t, s.c, s.ic, np.zeros(S), atol, ctrl, y_out, sig_out, stats)
    status = int(stats[0])
    if status:
        at = f"t = {stats[1]:.6g} s (sample {done} of {len(t)})"
        if status == 1:
            raise DomainError(
                "the lower chamber law (Eq. 16, lower_chamber) is defined for V2 > 0 only; the "
                f"state reaches V2 = {stats[2] / laws.CC_M3:.4g} cc at {at}"
            )
        why = "a value became non-finite" if status == 2 else "the step budget ran out"
        raise DomainError(f"the integration of the drive failed: {why} at {at}")
    states = {name: y_out[:, i] for i, name in enumerate(lay.state_names)}
    signals = {"p1": sig_out[:, 0], "p2": sig_out[:, 1], "V1": sig_out[:, 2],
               "V2": sig_out[:, 3]}  # fmt: skip
    for name in lay.state_names[lay.flows]:
        signals[name] = states[name]
    for o in lay.outputs_of("cycle"):
        signals[o.name] = np.asarray(o.ref(states, s), float)
    parts = model_parts(lay)
    model = "Kim & Singh" + (" " + ", ".join(parts) if parts else "")
    result = DriveResult(t, x, sig_out[:, 4].copy(), signals, states, params.name, model,
                         params.operating.preload_N, (int(stats[3]), int(stats[4])))  # fmt: skip
    result.range_warnings = _range_warnings(params, result)
    for w in result.range_warnings:
        warnings.warn(w, RangeWarning, stacklevel=2)
    return result


def _check_drive(t: np.ndarray, x: np.ndarray) -> None:
    """Two or more finite samples at increasing times."""
    if t.ndim != 1 or x.shape != t.shape:
        raise InputError(f"t and x must be 1-d of one length, got {t.shape} and {x.shape}")
    if len(t) < 2:
        raise InputError(f"a drive needs at least two samples, got {len(t)}")
    for name, v in (("t", t), ("x", x)):
        bad = np.flatnonzero(~np.isfinite(v))
        if bad.size:
            raise InputError(f"{name} of sample {int(bad[0])} is {v[bad[0]]}: expected a finite "
                             f"number ({bad.size} such samples)")  # fmt: skip
    step = np.diff(t)
    if np.any(step <= 0):
        i = int(np.flatnonzero(step <= 0)[0])
        raise InputError(f"times must increase: sample {i + 1} (t = {t[i + 1]:.10g} s) is not "
                         f"after sample {i} (t = {t[i]:.10g} s)")  # fmt: skip


def _range_warnings(params: MountParams, r: DriveResult) -> list[str]:
    """Where the drive takes the state outside a law's fitted range (as for sweeps)."""
    out = []
    up, lo = params.upper_chamber.volume_range_m3, params.lower_chamber.volume_range_m3
    V1, V2 = r.signals["V1"], r.signals["V2"]
    i = int(np.argmax(V1))
    if V1[i] > up[1]:
        out.append(f"the upper chamber law (Eq. 15) was fitted on V1 = {up[0] / laws.CC_M3:g}.."
                   f"{up[1] / laws.CC_M3:g} cc; the drive takes it to V1 = "
                   f"{V1[i] / laws.CC_M3:.4g} cc at t = {r.t[i]:.6g} s")  # fmt: skip
    for j, bound, word in ((int(np.argmin(V2)), lo[0], "below"), (int(np.argmax(V2)), lo[1],
                                                                  "above")):  # fmt: skip
        if (V2[j] < bound) if word == "below" else (V2[j] > bound):
            out.append(f"the lower chamber law (Eq. 16) was fitted on V2 = "
                       f"{lo[0] / laws.CC_M3:g}..{lo[1] / laws.CC_M3:g} cc; the drive takes it "
                       f"to V2 = {V2[j] / laws.CC_M3:.4g} cc at t = {r.t[j]:.6g} s")  # fmt: skip
    for path in params.track:
        if path.flow_range_lpm is None or path.name not in r.signals:
            continue
        q = np.abs(r.signals[path.name])
        j = int(np.argmax(q))
        hi = path.flow_range_lpm[1] * laws.LPM_M3_S
        if q[j] > hi:
            out.append(f"the track law of path {path.name} was fitted up to |q| = "
                       f"{path.flow_range_lpm[1]:g} lpm; the drive takes the flow to "
                       f"{q[j] / laws.LPM_M3_S:.4g} lpm at t = {r.t[j]:.6g} s")  # fmt: skip
    return out
