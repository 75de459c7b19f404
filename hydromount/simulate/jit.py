"""Compile the model once per combination of components.

Kernel functions are plain scalar Python functions marked with
:func:`~.kernelfn.kernel_function` (the registry of :mod:`.kernelfn`).  For the ``numba``
backend each is copied with its global names re-bound to the compiled copies of the others and
handed to ``numba.njit``; for the ``python`` backend the very same functions run interpreted.
The right-hand side (:mod:`.rhs`, generated from the components' phases) and the cycle
integrator (:mod:`.kernel_dopri`) are closures over the combination's key (which optional
components are present, and a hash of the kernel sources), so numba's on-disk cache holds one
entry per combination and a changed source file is never served stale.
"""

from __future__ import annotations

import functools
import hashlib
import os
import threading
import types
from pathlib import Path

import numpy as np

from .. import components
from ..components import spec
from ..components.kernelfn import HAVE_NUMBA, generation, registered, source_files
from . import assemble, drive_kernel, kernel_dopri, march_kernel, periodic_kernel, rhs

__all__ = ["build", "default_backend", "source_hash"]

#: The number of harmonics the compiled cycle is specialized for (the default of
#: ``sweep`` and ``steady_state``); the others run one generic compile (M an argument).
FIXED_HARMONICS = 5


def _numba():
    try:
        import numba
    except ImportError as exc:  # pragma: no cover - exercised where numba is absent
        return None, str(exc)
    return numba, None


def _rebind(fn: types.FunctionType, namespace: dict, suffix: str = "") -> types.FunctionType:
    """A copy of ``fn`` whose global names resolve in ``namespace`` first.

    ``suffix`` makes the qualified name (and so numba's symbol and cache-file names) unique per
    combination: two cached closures of one qualified name would share a symbol, and the
    second one loaded would call the first one's code.
    """
    g = dict(fn.__globals__)
    g.update(namespace)
    out = types.FunctionType(fn.__code__, g, fn.__name__ + suffix, fn.__defaults__, fn.__closure__)
    out.__qualname__ = fn.__qualname__ + suffix
    out.__module__ = fn.__module__
    out.__doc__ = fn.__doc__
    return out


def _compiled_namespace() -> dict:
    """Every registered kernel function compiled (lazily, at first call) by numba."""
    return _compiled_for(generation())


@functools.cache
def _compiled_for(_generation: int) -> dict:
    """Every registered kernel function compiled (lazily, at first call) by numba."""
    numba, err = _numba()
    if numba is None:  # pragma: no cover
        raise ImportError(f"numba is not available: {err}")
    ns: dict = {}
    copies = []
    for name, fn in registered().items():
        g = dict(fn.__globals__)
        clone = types.FunctionType(fn.__code__, g, fn.__name__, fn.__defaults__, fn.__closure__)
        clone.__qualname__ = fn.__qualname__
        clone.__module__ = fn.__module__
        copies.append(g)
        ns[name] = numba.njit(cache=False, error_model="numpy", inline="always")(clone)
    for g in copies:
        g.update(ns)
    return ns


def source_hash() -> int:
    """A hash of the kernel's source files (part of the compiled functions' cache key): every
    file that defines a kernel function, and the framework's that write and compile them."""
    return _hash_for(generation())


@functools.cache
def _hash_for(_generation: int) -> int:
    framework = [Path(m.__file__).resolve()
                 for m in (assemble, components, rhs, spec, drive_kernel)]  # fmt: skip
    framework.append(Path(__file__).resolve().parents[1] / "components" / "kernelfn.py")
    files = sorted({*source_files(), *framework, Path(__file__).resolve()})
    h = hashlib.sha256()
    for f in files:
        h.update(f.read_bytes())
    return int(h.hexdigest()[:15], 16)


class Kernel:
    """The compiled (or interpreted) model of one combination: ``rhs`` and ``cycle``, and the
    kernel functions by name (``fn``), for the wrappers in :mod:`.model`."""

    def __init__(self, key: tuple, backend: str, rhs, cycle, fn: dict, special=None,
                 periodic=None, march=None, drive=None) -> None:  # fmt: skip
        self.key, self.backend, self.rhs, self.cycle, self.fn = key, backend, rhs, cycle, fn
        self.periodic, self.march = periodic, march
        #: The model driven by a sampled x(t) (:func:`.drive_kernel.make_drive`).
        self.drive = drive
        self._special = special
        self._cycles: dict = {}
        self._lock = threading.Lock()

    def _for(self, ic, harmonics: int) -> tuple:
        fixed = int(harmonics) if int(harmonics) == FIXED_HARMONICS else None
        k = (np.asarray(ic, np.int64).tobytes(), fixed)
        got = self._cycles.get(k)
        if got is None:
            with self._lock:  # two sweep threads may ask for it first at once: compile once
                if k not in self._cycles:
                    self._cycles[k] = self._special(tuple(int(i) for i in ic), fixed)
                got = self._cycles[k]
        return got

    def cycle_for(self, ic, harmonics: int) -> object:
        """The cycle integrator specialized for one integer table and, if it is
        :data:`FIXED_HARMONICS`, the number of harmonics (numba: the slots, sizes and loop
        lengths are then constants, ~15 % faster; compiled and cached once per model structure;
        any other number of harmonics shares one more compile).  With numba, an interpreted
        wrapper that allocates the work arrays around the compiled step loop."""
        return self.cycle if self._special is None else self._for(ic, harmonics)[0]

    def periodic_for(self, ic, harmonics: int, compiled: bool = True) -> object:
        """The Newton iteration on the periodic orbit (:mod:`.periodic_kernel`) over the step
        loop of :meth:`cycle_for`'s integrator: compiled, or (``compiled=False``) the same
        source interpreted around the compiled step loop."""
        if self._special is None:
            return self.periodic
        return self._for(ic, harmonics)[1 if compiled else 2]

    def march_for(self, ic, harmonics: int) -> object:
        """A sweep's continuation over frequencies (:func:`.march_kernel.make_march`)
        around :meth:`periodic_for`'s compiled iteration (interpreted with the interpreted
        backend)."""
        return self.march if self._special is None else self._for(ic, harmonics)[3]


_BUILD_LOCK = threading.Lock()


def build(key: tuple, backend: str) -> Kernel:
    """The right-hand side and the cycle integrator for a layout key, on a backend (built once,
    also when two sweep threads ask for it at the same time)."""
    with _BUILD_LOCK:
        return _build(key, backend, generation())


@functools.cache
def _build(key: tuple, backend: str, _generation: int) -> Kernel:
    full = (*key, source_hash())
    tag = "_" + "".join(str(int(k)) for k in key)
    rhs_py = rhs.make_rhs(full)
    cycle_py, steps_py = kernel_dopri.make_cycle(full)
    if backend == "python":
        fn = registered()
        rhs_ns = {"_rhs": rhs_py, "_rhs_jac": rhs_py}
        steps = _rebind(steps_py, rhs_ns)
        cycle = _rebind(cycle_py, {**rhs_ns, "_steps": steps})
        periodic = _rebind(periodic_kernel.make_periodic(full), {"_steps": steps})
        march = _rebind(march_kernel.make_march(full), {"_periodic": periodic})
        drive = _rebind(drive_kernel.make_drive(full), {"_rhs": rhs_py})
        return Kernel(key, backend, rhs_py, cycle, fn, periodic=periodic, march=march,
                      drive=drive)  # fmt: skip
    numba, err = _numba()
    if numba is None:  # pragma: no cover
        raise ImportError(f"numba is not available: {err}")
    ns = _compiled_namespace()
    rhs_nb = numba.njit(cache=True, error_model="numpy")(_rebind(rhs_py, ns, tag))
    # inside the cycle the right-hand side (and each kernel function) is inlined: straight-line
    # code with no calls in the hot loop

    def special(ic, harmonics):
        itag = tag + "_" + hashlib.sha256(repr((ic, harmonics)).encode()).hexdigest()[:12]
        inline = {}
        for name, with_jac in (("_rhs", False), ("_rhs_jac", True)):
            # the plain copy is inlined (most stages); the Jacobian copy is called (39 % of
            # the stages on a sweep), which halves what numba compiles
            how = "never" if with_jac else "always"
            inline[name] = numba.njit(error_model="numpy", inline=how, _nrt=False)(
                _rebind(rhs.make_rhs(full, with_jac, ic), ns, itag + name)
            )
        cycle, steps = kernel_dopri.make_cycle(full, ic, harmonics)
        # nogil: a sweep's two halves of amplitudes run these on two threads (sweep.py); the
        # steps without reference counting (_nrt=False: they allocate nothing, and numba's
        # atomic increments of the arrays handed to the inlined kernel functions cost half
        # their time)
        steps_nb = numba.njit(cache=True, error_model="numpy", nogil=True, _nrt=False)(
            _rebind(steps, {**ns, **inline}, itag + "_steps")
        )
        # the cycle's wrapper (it allocates the work arrays) runs interpreted: compiled, it
        # re-optimized the linked step loop, ~1 s of the first sweep's compile
        cycle_fn = _rebind(cycle, {"_steps": steps_nb})
        periodic = periodic_kernel.make_periodic(full, ic)
        periodic_nb = numba.njit(cache=True, error_model="numpy", nogil=True)(
            _rebind(periodic, {**ns, "_steps": steps_nb}, itag + "_periodic")
        )
        # the same Newton iteration interpreted around the compiled step loop (no compile)
        periodic_py = _rebind(periodic_kernel.make_periodic(full, ic), {"_steps": steps_nb})
        # a sweep's continuation over the frequencies around the compiled iteration
        march_nb = numba.njit(cache=True, error_model="numpy", nogil=True)(
            _rebind(march_kernel.make_march(full, ic), {**ns, "_periodic": periodic_nb},
                    itag + "_march")
        )  # fmt: skip
        return cycle_fn, periodic_nb, periodic_py, march_nb

    # a drive x(t): the right-hand side inlined into the time-axis loop (compiled at first use)
    drive_rhs = numba.njit(error_model="numpy", inline="always")(
        _rebind(rhs.make_rhs(full, False), ns, tag + "_drive_rhs")
    )
    drive_nb = numba.njit(cache=True, error_model="numpy", nogil=True)(
        _rebind(drive_kernel.make_drive(full), {**ns, "_rhs": drive_rhs}, tag + "_drive")
    )
    return Kernel(key, backend, rhs_nb, None, ns, special, drive=drive_nb)


def default_backend() -> str:
    """``numba`` when installed (and not disabled by HYDROMOUNT_NO_NUMBA), else ``python``."""
    if os.environ.get("HYDROMOUNT_NO_NUMBA", "").strip() not in ("", "0"):
        return "python"
    return "numba" if HAVE_NUMBA else "python"
