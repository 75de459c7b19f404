"""A parameter set's model laid out: its components, slots and tables (from their declarations).

:func:`layout` chooses the components a parameter set asks for (:data:`.components.COMPONENTS`
in their order, the optional ones where ``active``) and fills the integer table ``ic`` from
what each declares (:class:`~.spec.Slot`): the framework's sizes, each state slot, each rate's
place, each count, and the table of the harmonic signals' slots.  :func:`pack_constants`
writes the float table ``c``: the head, then each component's sections, their offsets into
``ic``.  Nothing here names a component.
"""

from __future__ import annotations

import numpy as np

from .components import COMPONENTS
from .spec import (
    C_HEAD,
    HEAD,
    IC_HTAB,
    IC_NH,
    IC_NL,
    IC_S,
    Layout,
    State,
    slot_count,
)

__all__ = ["OPTIONAL", "layout", "pack_constants"]

#: The optional components, in the order of the kernel's specialization key.
OPTIONAL = tuple(c.name for c in COMPONENTS if c.optional)


def layout(params, system=None) -> Layout:
    """The layout of the model a parameter set asks for (components in their fixed order).

    ``system`` (a :class:`~.model.System`) is not needed: the slots do not depend on the
    numbers (:func:`pack_constants` writes those).
    """
    chosen = [comp for comp in COMPONENTS if comp.active(params)]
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
    key = tuple(int(name in names) for name in OPTIONAL)
    flow_names = [n for n in signals if n.startswith("q_i")]
    if flow_names:
        flows = slice(index[flow_names[0]], index[flow_names[0]] + len(flow_names))
    return Layout(names, key, tuple(states), tuple(signals), tuple(rates), tuple(losses), index,
                  ic, flows)  # fmt: skip


def pack_constants(params, system, lay: Layout) -> tuple[np.ndarray, np.ndarray]:
    """The float table ``c`` (the head, then each component's sections) and ``ic`` with the
    sections' offsets filled in."""
    head = np.array([getattr(system, name) for name in HEAD], float)
    parts = [head]
    ic = lay.ic.copy()
    offset = C_HEAD
    for comp in COMPONENTS:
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
