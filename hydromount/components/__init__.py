"""The components of the model, each in one module: its parameters, states, laws and outputs.

A component module holds a :class:`~hydromount.components.spec.Component` named ``COMPONENT``
(what it declares: states with units and scales, harmonic signals, rates, its named slots,
its float sections, its kernel functions by phase, its place in the order) and, where it has
keys of its own, their :class:`~hydromount.components.section.ParamSection` named ``PARAMS``.
Its kernel functions are plain scalar functions marked
:func:`~hydromount.components.kernelfn.kernel_function`, which numba compiles into the
right-hand side (the interpreter runs the same source).

Every module of this package that declares a ``COMPONENT`` is found here by itself: adding a
component is adding its module.  A component defined elsewhere (a lab's own, a test's) joins
with :func:`register`.  :func:`components` lists them by their declared ``order`` (the order of
the states and of each phase's calls).  See docs/simulate.md, "How to add a component".
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType

from .section import ParamSection
from .spec import Component

__all__ = ["components", "register", "sections"]

_MODULES: dict[str, ModuleType] = {}


def register(module: ModuleType) -> None:
    """Add a component module (one with ``COMPONENT``, and ``PARAMS`` if it has keys).

    Raises
    ------
    ValueError
        If it declares no component, or another module declared one of the same name.
    """
    comp = getattr(module, "COMPONENT", None)
    if not isinstance(comp, Component):
        raise ValueError(f"module {module.__name__} declares no COMPONENT")
    other = _MODULES.get(comp.name)
    if other is not None and other is not module and other.__name__ != module.__name__:
        raise ValueError(f"two components are named {comp.name!r}: {other.__name__} and "
                         f"{module.__name__}")  # fmt: skip
    _MODULES[comp.name] = module


def components() -> tuple[Component, ...]:
    """Every component, in its declared order."""
    return tuple(sorted((m.COMPONENT for m in _MODULES.values()), key=lambda c: c.order))


def sections() -> tuple[ParamSection, ...]:
    """The parameter sections the components declare (their own keys: units, bounds,
    plausible ranges, fit bounds), in the components' order."""
    by_name = {m.COMPONENT.name: m for m in _MODULES.values()}
    return tuple(by_name[c.name].PARAMS for c in components()
                 if isinstance(getattr(by_name[c.name], "PARAMS", None), ParamSection))  # fmt: skip


for _info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
    _module = importlib.import_module(f"{__name__}.{_info.name}")
    if isinstance(getattr(_module, "COMPONENT", None), Component):
        register(_module)
