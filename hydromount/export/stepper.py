"""The time-domain model for an arbitrary stroke x(t): the one seam between the FMU and simulate.

Everything the co-simulation unit needs from :mod:`hydromount.simulate` goes through
:class:`TimeStepper`: the static state (:func:`hydromount.simulate.equilibrium`), the model's
numbers and its layout of named states (:func:`hydromount.simulate.model.system`,
:mod:`hydromount.simulate.assemble`), and the compiled right-hand side of the model specification
(:mod:`hydromount.simulate.rhs`: the base model's Eqs. 14, 19–26 and whichever optional
components the parameter set has: the decoupler, the gas model, the rubber's Maxwell
branches), which writes dy/dt and the signals p1, p2, V1, V2, F_T of each evaluation.  The
outputs are those signals, so the FMU uses the model's own laws (the gas model's consistent
p1, the decoupler's volumes).

The periodic kernel of :mod:`hydromount.simulate.kernel` integrates in phase for x = X sin θ
only, so it cannot step an arbitrary input; a step here is one interval of the compiled drive
loop of ``simulate --drive`` (:mod:`hydromount.simulate.drive_kernel`: the same Dormand–Prince
5(4) pair and error control on the time axis), with x(t) a cubic over the step.  The model is
the time domain's: a rubber table is its Maxwell branches (:mod:`hydromount.components.maxwell`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..components.spec import N_ROWS_EXTRA, SIG_F, SIG_HEAD, SIG_P1, SIG_V1, SIG_V2
from ..errors import DomainError
from ..params import MountParams
from ..simulate import equilibrium
from ..simulate.assemble import Layout
from ..simulate.assemble import layout as model_layout
from ..simulate.drive_kernel import N_SIGNALS, STATS
from ..simulate.jit import build, default_backend
from ..simulate.model import system

__all__ = ["DEFAULT_RTOL", "Output", "TimeStepper", "outputs_of"]

#: Relative tolerance of the step control [-] (the periodic solver's default is of this order).
DEFAULT_RTOL = 1e-8
#: Stroke and frequency that set the states' absolute tolerance scales: 1 mm, 50 Hz.
_X_REF_M, _W_REF = 1e-3, 2 * math.pi * 50.0


@dataclass(frozen=True)
class Output:
    """One output of the time-domain model (an FMU output variable).

    Attributes
    ----------
    name, unit, description : str
        The FMU variable's name, unit (FMI unit name) and description.
    direct : bool
        Whether it depends on the input x directly (F_T, p1), or on the state only (x_d, n).
    value : callable(sig, y, system) -> float
        Reads it from the right-hand side's signal vector ``sig``, the state ``y`` and the
        model's numbers ``system``.
    """

    name: str
    unit: str
    description: str
    direct: bool
    value: Callable


def outputs_of(params: MountParams | Layout) -> tuple[Output, ...]:
    """The outputs of the model a parameter set asks for: F_T and p1 always, the decoupler
    plate's travel ``x_d`` [m] and the gas model's free air ``n`` [m^3] where it has them.

    Examples
    --------
    >>> from hydromount.datasets import load_params
    >>> [o.name for o in outputs_of(load_params("kim-singh-1993-N-decoupler"))]
    ['F_T', 'p1', 'x_d']
    >>> [o.name for o in outputs_of(load_params("kim-singh-1993-N-gas"))]
    ['F_T', 'p1', 'n']
    """
    lay = params if isinstance(params, Layout) else model_layout(params, "time")
    out = [
        Output("F_T", "N", "transmitted force about the preload, Eq. (14) [N]", True,
               lambda sig, y, s: sig[SIG_F]),
        Output("p1", "Pa", "upper chamber pressure, absolute, Eq. (26)"
               + (" (the gas model's consistent law)" if lay.has("gas") else "") + " [Pa]", True,
               lambda sig, y, s: sig[SIG_P1]),
    ]  # fmt: skip
    names = lay.state_names
    for o in lay.outputs_of("cycle"):  # the components' declared outputs over time
        if o.fmu_name is None:
            continue

        def value(sig, y, s, o=o):
            return o.ref(dict(zip(names, y, strict=True)), s)

        unit = o.si_unit.replace("^", "")  # FMI's unit names: m3
        out.append(Output(o.fmu_name, unit, f"{o.doc} [{o.si_unit}]", False, value))
    return tuple(out)


class TimeStepper:
    """The mount's state (the model's layout) stepped through time for a given stroke x(t).

    Parameters
    ----------
    params : MountParams
        The parameter set.
    rubber_frequency_hz : float, optional
        Kept for the FMU's parameter of that name; it has no effect: a rubber table is its
        Maxwell branches in the time domain, and a rubber of constants has one k_r, b_r [Hz].
    rtol : float, optional
        Relative tolerance of the step control [-].
    equilibrium_method : {"paper", "exact"}, optional
        The static state (see :func:`hydromount.simulate.equilibrium`).
    backend : {"numba", "python"}, optional
        Of the compiled right-hand side (default :func:`hydromount.simulate.jit.default_backend`).

    Attributes
    ----------
    state_names : tuple of str
        The states in order, from the model's layout: ``V``, ``q_i1`` … ``q_iJ``, then
        ``f_m1`` … with the rubber's Maxwell branches, ``x_d``, ``v_d`` with a decoupler and
        ``dn`` with the gas model.
    outputs_info : tuple of Output
        What :meth:`values` returns (:func:`outputs_of`).

    Notes
    -----
    The state starts at the static equilibrium, x = 0 there: every state of the layout is
    measured from the static state, so that is the zero vector (V = 0, q_j = 0 so V1 = V̄1,
    V2 = V̄2 and p1 = p2 = p̄; the plate centred, x_d = v_d = 0; the free air at its static
    amount, dn = n − V̄_air = 0).  :meth:`step` advances it over [t, t + h] with x(t) a given
    polynomial over the step; :meth:`values` gives the outputs for a stroke and its velocity,
    as the right-hand side's own signals.

    Examples
    --------
    >>> from hydromount.datasets import load_params
    >>> st = TimeStepper(load_params("kim-singh-1993-N"))
    >>> F, p1 = st.outputs(0.0, 0.0)  # at rest: no dynamic force, p1 = p-bar
    >>> round(F, 9), round(p1 / 1e3, 3)
    (0.0, 116.487)
    >>> st.state_names
    ('V', 'q_i1', 'q_i2')
    """

    def __init__(
        self,
        params: MountParams,
        *,
        rubber_frequency_hz: float | None = None,
        rtol: float = DEFAULT_RTOL,
        equilibrium_method: str = "paper",
        backend: str | None = None,
    ) -> None:
        if rubber_frequency_hz is None:
            freqs = params.rubber.frequency_Hz
            rubber_frequency_hz = float(freqs[0]) if freqs else 1.0
        self.equilibrium = equilibrium(params, equilibrium_method)
        self.system = system(params, rubber_frequency_hz, self.equilibrium, domain="time")
        self.layout = self.system.layout
        self.state_names = self.layout.state_names
        self.outputs_info = outputs_of(self.layout)
        n = self.layout.n_states
        self.rtol = float(rtol)
        # each state's own natural size at the reference stroke and frequency (the layout's)
        self._atol = self.rtol * self.layout.scales(np.array([_X_REF_M]), _W_REF, self.system)[0]
        kern = build(self.layout.key, backend or default_backend())
        self._rhs, self._drive = kern.rhs, kern.drive
        self._f_buf = np.empty(n)
        self._J = np.zeros((n + N_ROWS_EXTRA, n + 2))
        self._sig = np.empty(SIG_HEAD + len(self.layout.rates))
        # the drive loop's arguments for one interval (simulate.drive_kernel)
        self._coef, self._t = np.zeros((1, 4)), np.zeros(2)
        self._ctrl = np.array([self.rtol, 0.0, 2000.0])
        self._y0, self._y_out = np.zeros(n), np.zeros((2, n))
        self._sig_out, self._stats = np.zeros((2, N_SIGNALS)), np.zeros(len(STATS))
        self.state = np.zeros(n)
        self.t = 0.0
        self._h = None  # the step size the control proposes next [s]

    def static_state(self) -> np.ndarray:
        """The state at the static equilibrium: the layout's zero vector (class notes)."""
        return np.zeros(self.layout.n_states)

    def reset(self) -> None:
        """Back to the static equilibrium at t = 0."""
        self.state = self.static_state()
        self.t, self._h = 0.0, None

    def _eval(self, y: np.ndarray, x: float, xdot: float, t: float) -> np.ndarray:
        """dy/dt at (y, x, ẋ) (the compiled right-hand side); its signals stay in ``_sig``."""
        status = self._rhs(x, xdot, y, self.system.c, self.system.ic, self._f_buf, self._J,
                           False, self._sig)  # fmt: skip
        if status:
            raise DomainError(
                "the lower chamber law (Eq. 16, lower_chamber) is defined for V2 > 0 only; the "
                f"state reaches V2 = {self._sig[SIG_V2] * 1e6:.4g} cc at t = {t:.6g} s "
                f"(x = {x * 1e3:.4g} mm, V1 = {self._sig[SIG_V1] * 1e6:.4g} cc)"
            )
        return self._f_buf.copy()

    def step(self, h: float, x_poly) -> None:
        """Advance the state from t to t + h with x(t + s) = Σ_k c_k s^k over the step.

        Parameters
        ----------
        h : float
            The step [s].
        x_poly : sequence of float
            The stroke over the step as polynomial coefficients in s, lowest order first, up
            to the cubic (``[x0, (x1 - x0) / h]`` is x linear from x0 to x1) [m, m/s, m/s^2,
            m/s^3].

        Raises
        ------
        DomainError
            When the state leaves the lower chamber law's domain (V2 ≤ 0) or a value becomes
            non-finite, naming the time; the state is then left as it was at t.
        """
        if not h > 0:
            raise ValueError(f"the step must be positive, got {h} s")
        c = [float(v) for v in x_poly]
        if len(c) > 4:
            raise ValueError(f"x over a step is at most a cubic, got {len(c) - 1}th order")
        c += [0.0] * (4 - len(c))
        # the drive loop of simulate --drive over one interval (x a cubic in s over it)
        self._coef[0] = c[::-1]
        self._t[1] = h
        self._ctrl[1] = min(self._h or h, h)
        self._y0[:] = self.state
        self._drive(self._coef, self._t, self.system.c, self.system.ic, self._y0, self._atol,
                    self._ctrl, self._y_out, self._sig_out, self._stats)  # fmt: skip
        status = int(self._stats[0])
        if status:
            at = self.t + float(self._stats[1])
            if status == 1:
                raise DomainError(
                    "the lower chamber law (Eq. 16, lower_chamber) is defined for V2 > 0 only; "
                    f"the state reaches V2 = {self._stats[2] * 1e6:.4g} cc at t = {at:.6g} s"
                )
            raise DomainError(f"the integration failed: a value became non-finite "
                              f"at t = {at:.6g} s")  # fmt: skip
        self.state = self._y_out[1].copy()
        self._h = float(self._stats[5])
        self.t += h

    def values(self, x: float, xdot: float) -> dict[str, float]:
        """The outputs (:attr:`outputs_info`) of the current state at stroke ``x`` [m] and
        velocity ``xdot`` [m/s]: the right-hand side's signals (F_T of Eq. 14 about the
        preload [N], p1 absolute [Pa]) and, where the model has them, x_d [m] and n [m^3]."""
        self._eval(self.state, float(x), float(xdot), self.t)
        return {o.name: float(o.value(self._sig, self.state, self.system))
                for o in self.outputs_info}  # fmt: skip

    def outputs(self, x: float, xdot: float) -> tuple[float, float]:
        """(F_T [N], p1 [Pa]) of the current state at stroke ``x`` [m] and velocity ``xdot`` [m/s].

        F_T = k_r x + b_r ẋ + A_p (p̄ − p1) (Eq. 14) is the dynamic force on the base about the
        preload; p1 is absolute (Eqs. 15, 26; the gas model's consistent law where it has one).
        """
        v = self.values(x, xdot)
        return v["F_T"], v["p1"]
