"""The governing equations of section 4.2 (Eqs. 14, 19–26), and the optional decoupler.

The equations are written once, as the components' kernel functions (:mod:`.components`,
composed by :mod:`.rhs`); this module packs a parameter set's numbers at one frequency into a
:class:`System` (with its :class:`~.assemble.Layout`) and wraps the compiled functions for use on
arrays.  The base model's states are V, the volume moved from the lower chamber (#2) to the
upper chamber (#1) through the track, and the flows q_j of the track paths (positive #2 → #1);
a decoupler adds x_d and ẋ_d.  The input is the stroke x(t) (up positive) and its velocity:

    V1 = V̄1 + V − A_p x  (+ A_d x_d)                  (Eq. 25)
    V2 = V̄2 − V          (− A_d x_d)                  (Eq. 23)
    dV/dt = Σ_j q_j                                   (Eq. 22)
    p1 = p_atm + p1(V1) for V1 > 0, p_atm V̄_air / (V̄_air + |V1|) for V1 ≤ 0   (Eq. 26)
    p2 = p_atm + p2(V2)                               (Eqs. 16, 24)
    I_j dq_j/dt = p2 − p1 − Δp_j(q_j)                 (Eqs. 19–20), I_j = ρ l_j / A_j (Eq. 21)
    F_T = k_r x + b_r ẋ + A_p (p̄ − p1)                (Eq. 14)

The wrappers take arrays whose trailing axes are "lanes" (several amplitudes or operating
points at once) and loop over them in Python: they are for tests, plots and baselines, not for
inner loops (the cycle integrator calls the compiled right-hand side directly).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
from numpy.typing import ArrayLike

from .. import laws
from ..components.spec import (
    C_BR,
    C_KR,
    IC_NL,
    IC_S,
    N_ROWS_EXTRA,
    SIG_F,
    SIG_HEAD,
    SIG_P1,
    SIG_P2,
    SIG_V1,
    SIG_V2,
)
from ..params import MountParams
from .assemble import Layout, head_values, pack_constants
from .assemble import layout as make_layout
from .equilibrium import Equilibrium, equilibrium
from .jit import build, default_backend

__all__ = [
    "Evaluation",
    "System",
    "chamber_volumes",
    "evaluate",
    "lower_pressure",
    "rhs",
    "system",
    "track_drops",
    "transmitted_force",
    "upper_pressure",
]


@dataclass(frozen=True)
class System:
    """The model's numbers at one excitation frequency, in SI, with its layout.

    Chamber laws are kept as p − p_atm = Σ c_k v^e_k with v = V / 1 cc and c_k in [Pa] (the
    file's kPa coefficients × 1000), which keeps the numbers well scaled.  ``c`` and ``ic`` are
    the kernel's float and integer tables (:mod:`hydromount.components.spec`).
    """

    frequency_hz: float
    piston_area_m2: float
    k_r_N_m: float
    b_r_N_s_m: float
    p_atm_pa: float
    p_bar_pa: float
    V1_bar_m3: float
    V2_bar_m3: float
    air_m3: float
    upper_exponents: np.ndarray
    upper_coefficients_pa: np.ndarray
    lower_exponents: np.ndarray
    lower_coefficients_pa: np.ndarray
    inertance: np.ndarray  # I_j [kg/m^4]
    track_a: np.ndarray  # a_j [Pa s/m^3]
    track_k: np.ndarray  # k_j [Pa (s/m^3)^n]
    track_n: np.ndarray  # n_j [-]
    upper_range_m3: tuple[float, float]
    lower_range_m3: tuple[float, float]
    path_names: tuple[str, ...]
    layout: Layout | None = None
    c: np.ndarray | None = None
    ic: np.ndarray | None = None

    @property
    def omega(self) -> float:
        """ω = 2π f [rad/s]."""
        return 2.0 * np.pi * self.frequency_hz

    @cached_property
    def fastest_rate_1_s(self) -> float:
        """The spectral radius of the state Jacobian ∂f/∂y at the static state (y = 0,
        x = ẋ = 0): the rate of the model's fastest mode [1/s] (the track resonance's 2π f_t for
        the base model, the plate's mode with a decoupler).  An explicit integrator needs about
        this × T / |hλ|_stable steps per period T at least (:func:`~.kernel.step_budget`).
        NaN when the Jacobian is not finite there.

        ∂f/∂y does not depend on the frequency (k_r(f), b_r(f) and ω enter only F_T), so a
        sweep computes it once per parameter set (memoized on the rest of ``c``)."""
        c = np.array(self.c, float)
        c[[C_KR, C_BR]] = 0.0
        return _fastest_rate(self.layout.key, c.tobytes(), np.asarray(self.ic).tobytes())

    @cached_property
    def static_upper_slope_pa_m3(self) -> float:
        """dp1/dV1 of the upper chamber law at the static V̄1 (at 0 if V̄1 < 0) [Pa/m^3]: with
        k_r it sets the scale of F_T's amplitude (:func:`~.solve.force_scale`).  It does not
        depend on the frequency (``system(..., like=)`` carries it)."""
        # one value: the interpreted kernel function (the same source; nothing to compile)
        _p1, s1 = upper_pressure(max(self.V1_bar_m3, 0.0), self, slope=True, backend="python")
        return float(s1)

    @property
    def n_paths(self) -> int:
        return len(self.inertance)

    @property
    def n_states(self) -> int:
        return self.layout.n_states

    def scales(self, X: ArrayLike) -> np.ndarray:
        """Each state's natural size per amplitude, shape (L, S) (A_p X for V, …)."""
        return self.layout.scales(np.atleast_1d(np.asarray(X, float)), self.omega, self)


def system(
    params: MountParams,
    frequency_hz: float,
    eq: Equilibrium | None = None,
    *,
    like: System | None = None,
    domain: str = "frequency",
) -> System:
    """Pack a parameter set at one frequency (k_r(f), b_r(f) interpolated) for the integrators.

    Parameters
    ----------
    params : MountParams
    frequency_hz : float
        Excitation frequency [Hz].
    eq : Equilibrium, optional
        The static state; default :func:`~hydromount.simulate.equilibrium` (``paper``).
    like : System, optional
        The same parameter set and static state packed at another frequency (a sweep's first):
        only what depends on the frequency (k_r, b_r, ω) is packed anew (~5 µs instead of
        ~50 µs); the result is the same.
    domain : {"frequency", "time"}, optional
        The model of the periodic solver, or of a drive x(t) (the rubber's Maxwell branches
        instead of its table: :func:`~.assemble.layout`); in the time domain
        ``frequency_hz`` only names the rubber's frequency for a Voigt rubber.
    """
    if like is not None:
        k_r = float(params.rubber.stiffness(frequency_hz))
        b_r = float(params.rubber.damping(frequency_hz))
        c = like.c.copy()
        c[C_KR], c[C_BR] = k_r, b_r
        for name in ("fastest_rate_1_s", "static_upper_slope_pa_m3"):  # (not of the frequency)
            getattr(like, name)  # computed once, on ``like``, and carried in its __dict__
        # a copy of ``like``'s fields (a frozen dataclass: dataclasses.replace costs 4× more)
        out = object.__new__(System)
        out.__dict__.update(like.__dict__)
        out.__dict__.update(frequency_hz=float(frequency_hz), k_r_N_m=k_r, b_r_N_s_m=b_r, c=c)
        return out
    eq = equilibrium(params) if eq is None else eq
    rho = params.fluid.density_kg_m3
    laws_si = [p.law_si() for p in params.track]
    up, lo = params.upper_chamber, params.lower_chamber
    s = System(
        frequency_hz=float(frequency_hz),
        piston_area_m2=params.rubber.piston_area_m2,
        k_r_N_m=float(params.rubber.stiffness(frequency_hz)),
        b_r_N_s_m=float(params.rubber.damping(frequency_hz)),
        p_atm_pa=params.operating.p_atm_pa,
        p_bar_pa=eq.p_pa,
        V1_bar_m3=eq.V1_m3,
        V2_bar_m3=eq.V2_m3,
        air_m3=up.trapped_air_m3,
        upper_exponents=np.asarray(up.exponents, float),
        upper_coefficients_pa=np.asarray(up.coefficients_kPa, float) * laws.KPA_PA,
        lower_exponents=np.asarray(lo.exponents, float),
        lower_coefficients_pa=np.asarray(lo.coefficients_kPa, float) * laws.KPA_PA,
        inertance=np.array([p.inertance(rho) for p in params.track]),
        track_a=np.array([law[0] for law in laws_si]),
        track_k=np.array([law[1] for law in laws_si]),
        track_n=np.array([law[2] for law in laws_si]),
        upper_range_m3=up.volume_range_m3,
        lower_range_m3=lo.volume_range_m3,
        path_names=tuple(p.name for p in params.track),
    )
    lay = make_layout(params, domain)
    for name, value in head_values(params, lay).items():  # (what a component sets instead)
        object.__setattr__(s, name, float(value))
    c, ic = pack_constants(params, s, lay)
    object.__setattr__(s, "layout", lay)
    object.__setattr__(s, "c", c)
    object.__setattr__(s, "ic", ic)
    return s


@lru_cache(maxsize=64)
def _fastest_rate(key: tuple, c_bytes: bytes, ic_bytes: bytes) -> float:
    """:attr:`System.fastest_rate_1_s` for the tables ``c`` (k_r, b_r zeroed) and ``ic``."""
    c = np.frombuffer(c_bytes, float).copy()
    ic = np.frombuffer(ic_bytes, np.int64).copy()
    S = int(ic[IC_S])
    # one call of the interpreted right-hand side (the same source; nothing to compile)
    J = np.zeros((S + N_ROWS_EXTRA, S + 2))
    sig = np.empty(SIG_HEAD + int(ic[IC_NL]))
    bad = build(key, "python").rhs(0.0, 0.0, np.zeros(S), c, ic, np.empty(S), J, True, sig)
    a = J[:S, :S]
    if bad or not np.isfinite(a).all():
        return np.nan
    return float(np.abs(np.linalg.eigvals(a)).max())


def _kernel(s: System, backend: str | None = None):
    return build(s.layout.key, backend or default_backend())


@dataclass
class Evaluation:
    """The right-hand side at a set of points (the point axes last): dy/dt (states first),
    the signals p1, p2 [Pa], V1, V2 [m^3], F_T [N], the loss rates by name [W], the rates
    integrated for a mean by name (their own units) and, when asked, the Jacobian ∂f/∂(y, x,
    ẋ) with the rows of ∂F_T, ∂p1, ∂p2, ∂V1, ∂V2 below."""

    f: np.ndarray
    p1: np.ndarray
    p2: np.ndarray
    V1: np.ndarray
    V2: np.ndarray
    F_T: np.ndarray
    losses: dict
    status: np.ndarray
    J: np.ndarray | None = None
    means: dict | None = None


def evaluate(
    s: System,
    state: ArrayLike,
    x: ArrayLike,
    xdot: ArrayLike,
    *,
    jacobian: bool = False,
    backend: str | None = None,
) -> Evaluation:
    """The compiled right-hand side (:mod:`.rhs`) at the points ``state`` (S, ...), ``x``,
    ``xdot`` (broadcast to the points).  A point with V2 ≤ 0 has status 1 and NaN values."""
    y = np.asarray(state, float)
    S = s.n_states
    if y.shape[0] != S:
        raise ValueError(f"state has {y.shape[0]} rows, the model {S} ({s.layout.state_names})")
    shape = np.broadcast_shapes(y.shape[1:], np.shape(x), np.shape(xdot))
    # the points' axes right-aligned, as numpy broadcasts: one state (S,) against n strokes
    lead = (1,) * (len(shape) - (y.ndim - 1))
    yy = np.broadcast_to(y.reshape(S, *lead, *y.shape[1:]), (S, *shape)).reshape(S, -1)
    xx = np.broadcast_to(np.asarray(x, float), shape).ravel()
    vv = np.broadcast_to(np.asarray(xdot, float), shape).ravel()
    n = xx.size
    lay = s.layout
    NL = len(lay.rates)
    f = np.full((S, n), np.nan)
    sig_all = np.full((SIG_HEAD + NL, n), np.nan)
    status = np.zeros(n, int)
    jac = np.full((S + N_ROWS_EXTRA, S + 2, n), np.nan) if jacobian else None
    kern = _kernel(s, backend)
    fi = np.empty(S)
    Jm = np.zeros((S + N_ROWS_EXTRA, S + 2))
    sig = np.empty(SIG_HEAD + NL)
    c, ic = s.c, s.ic
    for i in range(n):
        yi = np.ascontiguousarray(yy[:, i])
        status[i] = kern.rhs(float(xx[i]), float(vv[i]), yi, c, ic, fi, Jm, jacobian, sig)
        sig_all[SIG_V1, i], sig_all[SIG_V2, i] = sig[SIG_V1], sig[SIG_V2]
        if status[i] == 0:
            f[:, i] = fi
            sig_all[:, i] = sig
            if jacobian:
                jac[..., i] = Jm
    out_shape = shape

    def r(a):
        return a.reshape(a.shape[:-1] + out_shape)

    return Evaluation(
        f=r(f),
        p1=r(sig_all[SIG_P1]),
        p2=r(sig_all[SIG_P2]),
        V1=r(sig_all[SIG_V1]),
        V2=r(sig_all[SIG_V2]),
        F_T=r(sig_all[SIG_F]),
        losses={name: r(sig_all[SIG_HEAD + lay.rate(name)]) for name in lay.losses},
        status=status.reshape(out_shape),
        J=None if jac is None else r(jac),
        means={name: r(sig_all[SIG_HEAD + lay.rate(name)]) for name in lay.means},
    )


def _vectorized(fn, *arrays):
    arrs = np.broadcast_arrays(*[np.asarray(a, float) for a in arrays])
    flat = [a.ravel() for a in arrs]
    out = [fn(*(float(a[i]) for a in flat)) for i in range(flat[0].size)] if flat else []
    return arrs[0].shape, out


def upper_pressure(V1_m3: ArrayLike, s: System, slope: bool = False, backend: str | None = None):
    """Absolute p1 (Eqs. 15, 26a–b) [Pa]; with ``slope`` also dp1/dV1 [Pa/m^3]."""
    fn = _kernel(s, backend).fn["upper_pressure"]
    shape, out = _vectorized(lambda v: fn(v, s.c, s.ic), V1_m3)
    arr = np.array(out, float).reshape(*shape, 2)
    return (arr[..., 0], arr[..., 1]) if slope else arr[..., 0]


def lower_pressure(V2_m3: ArrayLike, s: System, slope: bool = False, backend: str | None = None):
    """Absolute p2 (Eqs. 16, 24) [Pa] for V2 > 0; with ``slope`` also dp2/dV2 [Pa/m^3]."""
    fn = _kernel(s, backend).fn["lower_pressure"]
    shape, out = _vectorized(lambda v: fn(v, s.c, s.ic), V2_m3)
    arr = np.array(out, float).reshape(*shape, 2)
    return (arr[..., 0], arr[..., 1]) if slope else arr[..., 0]


def chamber_volumes(V_m3: ArrayLike, x_m: ArrayLike, s: System, x_d_m: ArrayLike = 0.0):
    """(V1, V2) from the transferred volume, the stroke and the plate's travel (Eqs. 23, 25)
    [m^3] (the right-hand side's own volumes)."""
    V = np.asarray(V_m3, float)
    y = np.zeros((s.n_states, *np.broadcast_shapes(V.shape, np.shape(x_m), np.shape(x_d_m))))
    y[s.layout.slot("V")] = V
    if s.layout.has("decoupler"):
        y[s.layout.slot("x_d")] = x_d_m
    ev = evaluate(s, y, x_m, 0.0)
    return ev.V1, ev.V2


def track_drops(q_m3_s: ArrayLike, s: System, backend: str | None = None):
    """Δp_j(q_j) of each path; ``q`` has the path axis first [Pa] (Eqs. 19–20, Table 1)."""
    fn = _kernel(s, backend).fn["path_drop"]
    q = np.asarray(q_m3_s, float)
    out = np.empty_like(q)
    for j in range(s.n_paths):
        a, k, n = s.track_a[j], s.track_k[j], s.track_n[j]
        shape, vals = _vectorized(lambda v, a=a, k=k, n=n: fn(v, a, k, n)[0], q[j])
        out[j] = np.array(vals, float).reshape(shape)
    return out


def transmitted_force(x_m, xdot_m_s, p1_pa, s: System, backend: str | None = None):
    """F_T = k_r x + b_r ẋ + A_p (p̄ − p1) (Eq. 14) [N]."""
    fn = _kernel(s, backend).fn["transmitted_force"]
    shape, out = _vectorized(lambda a, b, p: fn(a, b, p, s.c), x_m, xdot_m_s, p1_pa)
    return np.array(out, float).reshape(shape)


def rhs(t_s: float, state: ArrayLike, inputs: tuple, s: System) -> np.ndarray:
    """Time derivative of the state (V, q_1, …, q_J[, x_d, ẋ_d]) (Eqs. 19–26).

    Parameters
    ----------
    t_s : float
        Time [s] (unused: the input carries the time dependence).
    state : array_like, shape (S, ...)
        The state in the layout's order; trailing axes are lanes.
    inputs : (x, xdot)
        Stroke [m] and its velocity [m/s], broadcastable to the lanes.
    s : System

    Returns
    -------
    numpy.ndarray, shape (S, ...)
        dV/dt [m^3/s], dq_j/dt [m^3/s^2], … (NaN where V2 ≤ 0).
    """
    return evaluate(s, state, inputs[0], inputs[1]).f
