"""A parameter set's model laid out: its components, slots and tables (from their declarations).

:func:`layout` chooses the components a parameter set asks for
(:func:`hydromount.components.components` in their order, the optional ones where ``active``)
and fills the integer table ``ic`` from what each declares
(:class:`~hydromount.components.spec.Slot`): the framework's sizes, each state slot, each
rate's place, each count, and the table of the harmonic signals' slots.  :func:`pack_constants`
writes the float table ``c``: the head, then each component's sections, their offsets into
``ic``.  Nothing here names a component.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..components import components
from ..components.spec import (
    C_HEAD,
    DOMAINS,
    HEAD,
    IC_HTAB,
    IC_NH,
    IC_NL,
    IC_S,
    N_ROWS_EXTRA,
    State,
    slot_count,
)

__all__ = ["Layout", "head_values", "layout", "model_parts", "optional_components",
           "pack_constants"]  # fmt: skip


def optional_components() -> tuple[str, ...]:
    """The optional components, in the order of the kernel's specialization key."""
    return tuple(c.name for c in components() if c.optional)


@dataclass(frozen=True)
class Layout:
    """Names → slots of one model (one combination of components), built once per set.

    Attributes
    ----------
    components : tuple of str
        The components, in the order they are laid out.
    key : tuple
        The combination the compiled kernel is specialized for (see :mod:`.jit`): one flag
        per optional component.
    states : tuple of State
    signals : tuple of str
        Harmonic signals (their first harmonics are integrated; |signal| max is tracked).
    rates : tuple of str
        Integrated rates, in the order of the quadratures (each component's losses, then its
        means).
    losses : tuple of str
        The rates that are dissipation rates.
    index : dict
        State name → slot.
    ic : numpy.ndarray of int64
        The integer table of the kernel.
    flow_slots : slice
        The slots of the track-path flows.
    outputs : tuple of :class:`~hydromount.components.spec.Output`
        The components' declared outputs, in the components' order.
    domain : str
        ``"frequency"`` or ``"time"`` (:func:`layout`).
    """

    components: tuple[str, ...]
    key: tuple
    states: tuple[State, ...]
    signals: tuple[str, ...]
    rates: tuple[str, ...]
    losses: tuple[str, ...]
    index: dict[str, int]
    ic: np.ndarray
    flow_slots: slice = field(default_factory=lambda: slice(0, 0))
    outputs: tuple = ()
    domain: str = "frequency"
    _quads: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def state_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.states)

    @property
    def means(self) -> tuple[str, ...]:
        """The rates integrated for their cycle mean, not dissipated."""
        return tuple(r for r in self.rates if r not in self.losses)

    def slot(self, name: str) -> int:
        """The slot of a state, e.g. ``"V"``, ``"q_i2"``, ``"x_d"``."""
        try:
            return self.index[name]
        except KeyError:
            raise KeyError(
                f"the model has no state {name!r}; its states are {', '.join(self.index)}"
            ) from None

    def rate(self, name: str) -> int:
        """The place of a rate (a loss or a mean) among the integrated rates."""
        try:
            return self.rates.index(name)
        except ValueError:
            raise KeyError(
                f"the model has no rate {name!r}; its rates are {', '.join(self.rates)}"
            ) from None

    def outputs_of(self, *kinds: str) -> tuple:
        """The declared outputs of the given kinds (``cycle``, ``amplitude``, ``mean``)."""
        return tuple(o for o in self.outputs if o.kind in kinds)

    def has(self, component: str) -> bool:
        return component in self.components

    @property
    def flows(self) -> slice:
        """The slots of the track-path flows q_j."""
        return self.flow_slots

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
        the track flows' as slices), ``work`` (∮ F_T dx), then ``<rate>_rate`` per integrated
        rate (a loss's: [J]), and ``size``.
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
        flows = [self.signals.index(s.name) for s in self.states[self.flows]]
        first = flows[0] if flows else 0
        out["qsin"] = slice(base + 2 * first, base + 2 * (first + len(flows)), 2)
        out["qcos"] = slice(base + 2 * first + 1, base + 2 * (first + len(flows)) + 1, 2)
        base += 2 * len(self.signals)
        out["work"] = base
        for i, name in enumerate(self.rates):
            out[f"{name}_rate"] = base + 1 + i
        out["size"] = base + 1 + len(self.rates)
        self._quads[harmonics] = out  # (read only: the callers index it)
        return out


def layout(params, domain: str = "frequency") -> Layout:
    """The layout of the model a parameter set asks for (components in their fixed order), in
    the frequency domain (the periodic solver) or the time domain (a drive x(t)): each
    component where it declares itself active and of that domain.

    The slots do not depend on the numbers (:func:`pack_constants` writes those).
    """
    if domain not in DOMAINS:
        raise ValueError(f"unknown domain {domain!r}; expected one of {', '.join(DOMAINS)}")
    chosen = [comp for comp in components() if domain in comp.domains and comp.active(params)]
    states: list[State] = []
    signals: list[str] = []
    rates: list[str] = []
    losses: list[str] = []
    for comp in chosen:
        states.extend(comp.states(params))
        signals.extend(comp.signals(params))
        rates.extend(comp.rates)
        losses.extend(comp.losses)
    index = {s.name: i for i, s in enumerate(states)}
    head = slot_count()
    ic = np.full(head + len(signals), -1, np.int64)
    ic[IC_S], ic[IC_NH], ic[IC_NL], ic[IC_HTAB] = len(states), len(signals), len(rates), head
    for i, name in enumerate(signals):
        ic[head + i] = index[name]
    flows = slice(0, 0)
    for comp in chosen:
        for s in comp.slots:
            if s.kind == "state":
                ic[comp.slot(s.name)] = index[s.ref]
            elif s.kind == "rate":
                ic[comp.slot(s.name)] = rates.index(s.ref)
            elif s.kind == "count":
                ic[comp.slot(s.name)] = int(s.ref(params))
    names = tuple(c.name for c in chosen)
    key = tuple(int(name in names) for name in optional_components())
    flow_names = [n for n in signals if n.startswith("q_i")]
    if flow_names:
        flows = slice(index[flow_names[0]], index[flow_names[0]] + len(flow_names))
    outputs = tuple(o for comp in chosen for o in comp.outputs)
    return Layout(names, key, tuple(states), tuple(signals), tuple(rates), tuple(losses), index,
                  ic, flows, outputs, domain)  # fmt: skip


def model_parts(lay: Layout) -> list[str]:
    """How the files' ``# model:`` line names the layout's optional components
    (``with a decoupler``), in their order."""
    return [c.describes for c in components() if c.name in lay.components and c.describes]


def head_values(params, lay: Layout) -> dict[str, float]:
    """The head entries the layout's components set (:attr:`Component.head`), by name."""
    out: dict[str, float] = {}
    for comp in components():
        if comp.name in lay.components and comp.head is not None:
            out.update(comp.head(params))
    return out


def pack_constants(params, system, lay: Layout) -> tuple[np.ndarray, np.ndarray]:
    """The float table ``c`` (the head, then each component's sections) and ``ic`` with the
    sections' offsets filled in."""
    head = np.array([getattr(system, name) for name in HEAD], float)
    parts = [head]
    ic = lay.ic.copy()
    offset = C_HEAD
    for comp in components():
        if comp.name not in lay.components or comp.pack is None:
            continue
        sections = comp.pack(params, system)
        for s in comp.slots:
            if s.kind != "section":
                continue
            arr = np.asarray(sections[s.ref], float).ravel()
            ic[comp.slot(s.name)] = offset
            parts.append(arr)
            offset += arr.size
    return np.concatenate(parts), ic
