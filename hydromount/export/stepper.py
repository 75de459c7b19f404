"""The time-domain model for an arbitrary stroke x(t): the one seam between the FMU and simulate.

Everything the co-simulation unit needs from :mod:`hydromount.simulate` goes through
:class:`TimeStepper`: the static state (:func:`hydromount.simulate.equilibrium`), the packed
numbers (:func:`hydromount.simulate.model.system`), the right-hand side of the governing
equations (:func:`hydromount.simulate.model.rhs`, Eqs. 19–26) and the outputs
(:func:`~hydromount.simulate.model.upper_pressure`,
:func:`~hydromount.simulate.model.transmitted_force`, Eqs. 14, 26).  The periodic kernel of
:mod:`hydromount.simulate.kernel` integrates in phase for x = X sin θ only, so it cannot step an
arbitrary input; the steps here are the same Dormand–Prince 5(4) pair with the same kind of
error control, on the time axis, with x(t) linear over each step.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DomainError
from ..params import MountParams
from ..simulate import equilibrium
from ..simulate.model import chamber_volumes, rhs, system, transmitted_force, upper_pressure

__all__ = ["DEFAULT_RTOL", "TimeStepper"]

#: Relative tolerance of the step control [-] (the periodic solver's default is of this order).
DEFAULT_RTOL = 1e-8
#: Stroke and frequency that set the states' absolute tolerance scales: 1 mm, 50 Hz.
_X_REF_M, _W_REF = 1e-3, 2 * math.pi * 50.0

# Dormand–Prince 5(4): nodes, stage weights, 5th-order weights, error weights (b5 - b4)
_C = (0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0)
_A = (
    (),
    (1 / 5,),
    (3 / 40, 9 / 40),
    (44 / 45, -56 / 15, 32 / 9),
    (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
    (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
    (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84),
)
_E = np.array([71 / 57600, 0.0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])


class TimeStepper:
    """The mount's state (V, q_1 … q_J) stepped through time for a given stroke x(t).

    Parameters
    ----------
    params : MountParams
        The parameter set.
    rubber_frequency_hz : float, optional
        Frequency at which k_r(f), b_r(f) of a rubber table are taken: a Voigt element in the
        time domain has one k_r and one b_r [Hz].  Default: the table's lowest frequency (no
        effect for constant k_r, b_r).
    rtol : float, optional
        Relative tolerance of the step control [-].
    equilibrium_method : {"paper", "exact"}, optional
        The static state (see :func:`hydromount.simulate.equilibrium`).

    Notes
    -----
    The state starts at the static equilibrium (V = 0, q_j = 0, so V1 = V̄1, V2 = V̄2,
    p1 = p2 = p̄) with x = 0 there.  :meth:`step` advances it over [t, t + h] with x(t) a
    given polynomial over the step; :meth:`outputs` gives F_T (Eq. 14) and p1 (Eq. 26) for a
    stroke and its velocity.

    Examples
    --------
    >>> from hydromount.datasets import load_params
    >>> st = TimeStepper(load_params("kim-singh-1993-N"))
    >>> F, p1 = st.outputs(0.0, 0.0)  # at rest: no dynamic force, p1 = p-bar
    >>> round(F, 9), round(p1 / 1e3, 3)
    (0.0, 116.487)
    """

    def __init__(
        self,
        params: MountParams,
        *,
        rubber_frequency_hz: float | None = None,
        rtol: float = DEFAULT_RTOL,
        equilibrium_method: str = "paper",
    ) -> None:
        if rubber_frequency_hz is None:
            freqs = params.rubber.frequency_Hz
            rubber_frequency_hz = float(freqs[0]) if freqs else 1.0
        self.equilibrium = equilibrium(params, equilibrium_method)
        self.system = system(params, rubber_frequency_hz, self.equilibrium)
        n = 1 + self.system.n_paths
        self.rtol = float(rtol)
        v_ref = self.system.piston_area_m2 * _X_REF_M
        self._atol = self.rtol * np.array([v_ref] + [v_ref * _W_REF] * (n - 1))
        self.state = np.zeros(n)
        self.t = 0.0
        self._h = None  # the step size the control proposes next [s]
        self._k0 = None  # FSAL: (x, the derivative at the current state and that x), if known

    def reset(self) -> None:
        """Back to the static equilibrium at t = 0."""
        self.state[:] = 0.0
        self.t, self._h, self._k0 = 0.0, None, None

    def _f(self, y: np.ndarray, x: float, t: float) -> np.ndarray:
        v2 = self.system.V2_bar_m3 - y[0]  # Eq. (23)
        if not v2 > 0.0:
            raise DomainError(
                "the lower chamber law (Eq. 16, lower_chamber) is defined for V2 > 0 only; the "
                f"state reaches V2 = {v2 * 1e6:.4g} cc at t = {t:.6g} s (x = {x * 1e3:.4g} mm)"
            )
        return rhs(t, y, (x, 0.0), self.system)

    def step(self, h: float, x_poly) -> None:
        """Advance the state from t to t + h with x(t + s) = Σ_k c_k s^k over the step.

        Parameters
        ----------
        h : float
            The step [s].
        x_poly : sequence of float
            The stroke over the step as polynomial coefficients in s, lowest order first
            (``[x0, (x1 - x0) / h]`` is x linear from x0 to x1) [m, m/s, m/s^2, ...].

        Raises
        ------
        DomainError
            When the state leaves the lower chamber law's domain (V2 ≤ 0) or a value becomes
            non-finite, naming the time; the state is then left as it was at t.
        """
        if not h > 0:
            raise ValueError(f"the step must be positive, got {h} s")
        c = [float(v) for v in x_poly][::-1]  # highest order first

        def x_at(s: float) -> float:
            value = 0.0
            for ck in c:  # Horner
                value = value * s + ck
            return value

        y, s = self.state, 0.0
        dt = min(self._h or h, h)
        x_start = x_at(0.0)
        # FSAL: the last stage of the previous step is the first of this one if x is the same
        k0 = self._k0[1] if self._k0 and self._k0[0] == x_start else self._f(y, x_start, self.t)
        while s < h * (1 - 1e-12):
            free, dt = dt, min(dt, h - s)  # the proposal, and the step cut to the interval
            k = [k0]
            for i in range(1, 7):
                yi = y + dt * sum(a * kj for a, kj in zip(_A[i], k, strict=False) if a)
                k.append(self._f(yi, x_at(s + _C[i] * dt), self.t + s + _C[i] * dt))
            y_new = yi  # the 7th stage is the 5th-order solution (FSAL)
            err = dt * sum(e * kj for e, kj in zip(_E, k, strict=True) if e)
            scale = self._atol + self.rtol * np.maximum(np.abs(y), np.abs(y_new))
            ratio = float(np.sqrt(np.mean((err / scale) ** 2)))
            if not np.all(np.isfinite(y_new)) or not math.isfinite(ratio):
                if dt < 1e-14 * max(h, 1.0):
                    raise DomainError(f"the integration failed: a value became non-finite "
                                      f"at t = {self.t + s:.6g} s")  # fmt: skip
                dt *= 0.25
                continue
            if ratio <= 1.0:
                s += dt
                y, k0 = y_new, k[6]
            dt *= min(5.0, max(0.2, 0.9 * ratio**-0.2)) if ratio > 0 else 5.0
            if ratio <= 1.0 and free > dt:
                dt = free  # a step cut short by the interval does not shrink the next one
        self.state, self._k0, self._h = y, (x_at(h), k0), dt
        self.t += h

    def outputs(self, x: float, xdot: float) -> tuple[float, float]:
        """(F_T [N], p1 [Pa]) of the current state at stroke ``x`` [m] and velocity ``xdot`` [m/s].

        F_T = k_r x + b_r ẋ + A_p (p̄ − p1) (Eq. 14) is the dynamic force on the base about the
        preload; p1 is absolute (Eqs. 15, 26).
        """
        v1, _v2 = chamber_volumes(self.state[0], x, self.system)
        p1 = float(upper_pressure(v1, self.system))
        return float(transmitted_force(x, xdot, p1, self.system)), p1
