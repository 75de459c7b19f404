"""The components of the model, each in one module: its states, numbers and kernel functions.

A component module holds a :class:`~hydromount.simulate.spec.Component` (what it declares:
states with units and scales, harmonic signals, rates, its named slots, its float sections,
its kernel functions by phase) and those kernel functions (plain scalar functions marked
:func:`~hydromount.simulate.kernelfn.kernel_function`, which numba compiles into the
right-hand side; the interpreter runs the same source).  The order of ``COMPONENTS`` is the
order of the states and of each phase's calls.  See docs/simulate.md, "How to add a
component".
"""

from __future__ import annotations

from . import chambers, decoupler, gas, rubber, track

__all__ = ["COMPONENTS"]

#: Every component the model knows, in layout order (an optional one is laid out only when the
#: parameter set has it).
COMPONENTS = (
    track.COMPONENT,
    chambers.COMPONENT,
    rubber.COMPONENT,
    decoupler.COMPONENT,
    gas.COMPONENT,
)
