"""The model specification: named states, constants, signals and losses, laid out once.

The model is the set of components a parameter set asks for (see :mod:`.components`): the
chamber laws, the inertia track (its transferred volume V and one flow per path), the rubber,
and the optional decoupler.  Each component declares its states (name, unit, scale), the
first-harmonic signals and dissipation rates it contributes, and the numbers it needs; its
right-hand-side terms and their derivatives are its kernel functions, written once.

:func:`layout` builds a :class:`Layout` for a parameter set: it maps every name to its slot,
once, so that no module restates an index rule ("every state after V is a track flow").  The
compiled kernel reads the slots from the layout's integer table ``ic`` (the ``IC_*`` names
below) and its numbers from the float table ``c`` (``C_*``, then one section per component).

Scratch rows of the Jacobian matrix ``J`` (shape ``(S + N_ROWS_EXTRA, S + 2)``; the columns are
the states, then the inputs x and ẋ): ``R_F`` ∂F_T, ``R_P1`` ∂p1, ``R_P2`` ∂p2, ``R_V1`` ∂V1,
``R_V2`` ∂V2, each counted from S.  The signals written per evaluation (``sig``): ``SIG_P1``,
``SIG_P2``, ``SIG_V1``, ``SIG_V2``, ``SIG_F``, then the harmonic signals, then the loss rates.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "Component",
    "Layout",
    "State",
    "layout",
]

# ---- the integer table ic: sizes and slots
IC_S, IC_J, IC_NH, IC_NL = 0, 1, 2, 3  # states, track paths, harmonic signals, loss rates
IC_IV, IC_IQ, IC_IXD = 4, 5, 6  # slots of V, q_1, x_d (−1: no decoupler)
IC_UPPER, IC_LOWER, IC_TRACK, IC_DEC = 7, 8, 9, 10  # sections of c (−1: none)
IC_L_TRACK, IC_L_RUBBER, IC_L_DEC = 11, 12, 13  # each loss rate's place among the losses
IC_GAS, IC_IN, IC_L_GAS = 14, 15, 16  # the gas model: its section of c, the slot of n, its loss
# 17..19: free for later components
IC_HTAB = 20  # from here: the slots of the states whose first harmonic is integrated
IC_SIZE = 32

# ---- the head of the float table c
C_AP, C_KR, C_BR, C_PATM, C_PBAR, C_V1B, C_V2B, C_AIR, C_W = range(9)
C_HEAD = 9

# ---- the signals of one evaluation
SIG_P1, SIG_P2, SIG_V1, SIG_V2, SIG_F = range(5)
SIG_HEAD = 5

# ---- scratch rows of J, counted from S
R_F, R_P1, R_P2, R_V1, R_V2 = range(5)
N_ROWS_EXTRA = 5


@dataclass(frozen=True)
class State:
    """One state of the model.

    ``scale(X, omega, system)`` gives its natural size per lane (the periodicity residual and
    the absolute tolerances are measured in it): A_p X for a volume, A_p X ω for a flow.
    """

    name: str
    unit: str
    scale: Callable


@dataclass(frozen=True)
class Component:
    """A part of the model and what it declares (its kernel functions live in its module).

    Attributes
    ----------
    name : str
    states : callable(params) -> tuple of State
        The states it adds, in order.
    signals : callable(params) -> tuple of str
        Signals whose first harmonic and largest magnitude the cycle integrates (q_i1, x_d).
    losses : tuple of str
        Its dissipation rates (integrated over the cycle: the energy balance).
    pack : callable(params, system) -> list of (int, numpy.ndarray)
        Its sections of the float table ``c`` (SI), each with the ``IC_*`` slot that receives
        the section's offset.
    loss_slot : int or None
        The ``IC_L_*`` slot that receives its loss rate's place among the losses.
    active : callable(params) -> bool
        Whether a parameter set has it.
    """

    name: str
    states: Callable = lambda params: ()
    signals: Callable = lambda params: ()
    losses: tuple[str, ...] = ()
    pack: Callable | None = None
    loss_slot: int | None = None
    active: Callable = lambda params: True


@dataclass(frozen=True)
class Layout:
    """Names → slots of one model (one combination of components), built once per set.

    Attributes
    ----------
    components : tuple of str
        The components, in the order they are laid out.
    key : tuple
        The combination the compiled kernel is specialized for (see :mod:`.jit`).
    states : tuple of State
    signals : tuple of str
        Harmonic signals (their first harmonics are integrated; |signal| max is tracked).
    losses : tuple of str
        Dissipation rates, in the order of the quadratures.
    index : dict
        State name → slot.
    ic : numpy.ndarray of int64
        The integer table of the kernel (``IC_*``).
    """

    components: tuple[str, ...]
    key: tuple
    states: tuple[State, ...]
    signals: tuple[str, ...]
    losses: tuple[str, ...]
    index: dict[str, int]
    ic: np.ndarray
    sections: dict[str, tuple[int, int]] = field(default_factory=dict)
    _quads: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def state_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.states)

    def slot(self, name: str) -> int:
        """The slot of a state, e.g. ``"V"``, ``"q_i2"``, ``"x_d"``."""
        try:
            return self.index[name]
        except KeyError:
            raise KeyError(
                f"the model has no state {name!r}; its states are {', '.join(self.index)}"
            ) from None

    def has(self, component: str) -> bool:
        return component in self.components

    @property
    def flows(self) -> slice:
        """The slots of the track-path flows q_j."""
        i = int(self.ic[IC_IQ])
        return slice(i, i + int(self.ic[IC_J]))

    def scales(self, X: np.ndarray, omega: float, system) -> np.ndarray:
        """State scales per lane, shape (L, S) (each state's own ``scale``)."""
        X = np.asarray(X, float)
        return np.column_stack([s.scale(X, omega, system) for s in self.states])

    def n_rows(self) -> int:
        """Rows of the kernel's J (states, then the scratch rows)."""
        return self.n_states + N_ROWS_EXTRA

    def quad_layout(self, harmonics: int) -> dict[str, slice | int]:
        """Index map of the cycle's quadrature vector.

        ``F0``, ``Fsin``, ``Fcos`` (∫F_T, ∫F_T sin mθ, ∫F_T cos mθ dθ), then per harmonic signal
        ``<name>_sin`` and ``<name>_cos`` (∫ s sin θ dθ, ∫ s cos θ dθ; ``qsin``/``qcos`` are
        the track flows' as slices), ``work`` (∮ F_T dx), then ``<loss>_loss`` per loss rate
        [J], and ``size``.
        """
        got = self._quads.get(harmonics)
        if got is not None:
            return got
        m = harmonics
        out: dict[str, slice | int] = {
            "F0": 0,
            "Fsin": slice(1, 1 + m),
            "Fcos": slice(1 + m, 1 + 2 * m),
        }
        base = 1 + 2 * m
        for i, name in enumerate(self.signals):
            out[f"{name}_sin"] = base + 2 * i
            out[f"{name}_cos"] = base + 2 * i + 1
        J = int(self.ic[IC_J])
        out["qsin"] = slice(base, base + 2 * J, 2)
        out["qcos"] = slice(base + 1, base + 1 + 2 * J, 2)
        base += 2 * len(self.signals)
        out["work"] = base
        for i, name in enumerate(self.losses):
            out[f"{name}_loss"] = base + 1 + i
        out["size"] = base + 1 + len(self.losses)
        self._quads[harmonics] = out  # (read only: the callers index it)
        return out


def layout(params, system=None) -> Layout:
    """The layout of the model a parameter set asks for (components in their fixed order).

    ``system`` (a :class:`~.model.System`) supplies the numbers for the float sections; the
    layout's slots do not depend on them.
    """
    from .components import COMPONENTS

    chosen = [comp for comp in COMPONENTS if comp.active(params)]
    states: list[State] = []
    signals: list[str] = []
    losses: list[str] = []
    ic = np.full(IC_SIZE, -1, np.int64)
    for comp in chosen:
        states.extend(comp.states(params))
        signals.extend(comp.signals(params))
        if comp.loss_slot is not None:
            ic[comp.loss_slot] = len(losses)
        losses.extend(comp.losses)
    index = {s.name: i for i, s in enumerate(states)}
    if len(signals) > IC_SIZE - IC_HTAB:
        raise ValueError(f"at most {IC_SIZE - IC_HTAB} harmonic signals, got {len(signals)}")
    for i, name in enumerate(signals):
        ic[IC_HTAB + i] = index[name]
    ic[IC_S], ic[IC_NH], ic[IC_NL] = len(states), len(signals), len(losses)
    ic[IC_J] = len(params.track)
    ic[IC_IV] = index["V"]
    ic[IC_IQ] = index["q_i1"]
    ic[IC_IXD] = index.get("x_d", -1)
    ic[IC_IN] = index.get("dn", -1)
    names = tuple(c.name for c in chosen)
    key = tuple(int(c.name in names) for c in COMPONENTS if c.name in OPTIONAL)
    return Layout(names, key, tuple(states), tuple(signals), tuple(losses), index, ic)


#: The optional components, in the order of the kernel's specialization key.
OPTIONAL = ("decoupler", "gas")


def pack_constants(params, system, lay: Layout) -> tuple[np.ndarray, np.ndarray]:
    """The float table ``c`` (head, then each component's section) and ``ic`` with the
    sections' offsets filled in."""
    from .components import COMPONENTS

    head = np.empty(C_HEAD)
    head[C_AP] = system.piston_area_m2
    head[C_KR] = system.k_r_N_m
    head[C_BR] = system.b_r_N_s_m
    head[C_PATM] = system.p_atm_pa
    head[C_PBAR] = system.p_bar_pa
    head[C_V1B] = system.V1_bar_m3
    head[C_V2B] = system.V2_bar_m3
    head[C_AIR] = system.air_m3
    head[C_W] = system.omega
    parts = [head]
    ic = lay.ic.copy()
    offset = C_HEAD
    for comp in COMPONENTS:
        if comp.name not in lay.components or comp.pack is None:
            continue
        for slot, arr in comp.pack(params, system):
            arr = np.asarray(arr, float)
            ic[slot] = offset
            parts.append(arr)
            offset += arr.size
    return np.concatenate(parts), ic
