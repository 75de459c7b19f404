"""The registry of kernel functions: the scalar functions numba compiles into the model.

A kernel function is a plain Python function of scalars and arrays marked with
:func:`kernel_function`; the component modules, the cycle integrator and the periodic solver
mark theirs.  :mod:`.jit` compiles every registered function for the ``numba`` backend (the
``python`` backend runs the very same functions interpreted) and hashes the files they live
in, so that a changed source is never served from numba's cache.  This module imports nothing
of the simulator: everything that declares a kernel function imports it, and it imports none
of them.
"""

from __future__ import annotations

import functools
import importlib.util
import inspect
import types
from pathlib import Path

import numpy as np

__all__ = [
    "HAVE_NUMBA",
    "NUMBA_ERROR",
    "generation",
    "kernel_function",
    "numpy_form",
    "registered",
    "source_files",
]

_REGISTRY: dict[str, types.FunctionType] = {}
#: How many kernel functions have been registered: what is compiled from the registry is
#: keyed by it, so that a component registered later is compiled too.
_GENERATION = [0]

HAVE_NUMBA = importlib.util.find_spec("numba") is not None
NUMBA_ERROR = None if HAVE_NUMBA else "No module named 'numba'"


def kernel_function(fn):
    """Mark a scalar function as part of the compiled model (its name must be unique)."""
    name = fn.__name__
    if name in _REGISTRY and _REGISTRY[name] is not fn:
        other = _REGISTRY[name]
        if (other.__module__, other.__qualname__) != (fn.__module__, fn.__qualname__):
            raise ValueError(f"two kernel functions are named {name!r}")
    if name not in _REGISTRY:
        _GENERATION[0] += 1
    _REGISTRY[name] = fn
    return fn


def generation() -> int:
    """The registry's generation: it grows with every new kernel function."""
    return _GENERATION[0]


def registered() -> dict[str, types.FunctionType]:
    """Every kernel function by name (a copy)."""
    return dict(_REGISTRY)


def source_files() -> list[Path]:
    """The files that define a registered kernel function, sorted."""
    return sorted({Path(inspect.getsourcefile(fn)).resolve() for fn in _REGISTRY.values()})


def numpy_form(fn, outputs: int = 1, excluded: tuple[int, ...] = ()):
    """The numpy form of a scalar kernel function: the same source, element by element.

    The law is written once, as the kernel function that numba compiles into the model; this
    gives it to the equilibrium, the fits and the plots on arrays, with numpy's broadcasting of
    the arguments.  A function returning a tuple gives one array per element of the tuple
    (``outputs`` of them).  It runs the interpreted function per element (about a microsecond
    each): for data, not for inner loops.  The arguments at the positions ``excluded`` (a
    section of floats, its offset) are passed whole, not broadcast.
    """
    vec = np.vectorize(fn, otypes=[float] * outputs, excluded=set(excluded))

    @functools.wraps(fn)
    def form(*args):
        out = vec(*(a if i in excluded else np.asarray(a, dtype=float) for i, a in enumerate(args)))
        if outputs == 1:
            return out[()] if isinstance(out, np.ndarray) and out.ndim == 0 else out
        return tuple(o[()] if o.ndim == 0 else o for o in out)

    return form
