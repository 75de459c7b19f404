"""hydromount: identification and simulation of hydraulic engine mounts with an inertia track.

The model is Kim & Singh's nonlinear lumped-parameter model ("Nonlinear Analysis of Automotive
Hydraulic Engine Mount"); the subpackages follow the data flow: ``identify`` (bench fits),
``simulate``, ``compare``, ``reports``; ``datasets`` reads and writes every file.

The verbs of the command line are at the top level (:mod:`hydromount.api`)::

    from hydromount import fit_compliance, fit_track, fit_rubber, build_params, load_params
    from hydromount import equilibrium, simulate, sweep, compare, fit_dynamic, run_report
    from hydromount import study, tune, export

They are loaded on first use, so ``import hydromount`` imports neither scipy, lmfit nor numba.
"""

import sys
import types

__version__ = "0.2.0"

#: The notebook API's verbs and the modules that define them (loaded on first access).
_VERBS = {
    "fit_compliance": "hydromount.api",
    "fit_track": "hydromount.api",
    "fit_rubber": "hydromount.api",
    "build_params": "hydromount.api",
    "load_params": "hydromount.api",
    "equilibrium": "hydromount.api",
    "sweep": "hydromount.api",
    "fit_dynamic": "hydromount.api",
    "run_report": "hydromount.api",
    "tune": "hydromount.api",
}
#: Subpackages that are also verbs: the module itself is callable (hydromount/_callable.py).
_CALLABLE = ("simulate", "compare")
#: Subpackages made callable here, with the verb of hydromount.api, whenever they are imported.
_REGISTERED = ("study", "export")

__all__ = ["__version__", *_VERBS, *_CALLABLE, *_REGISTERED]


def _registered(name: str) -> property:
    """``hydromount.NAME``: the subpackage, made callable as the verb ``api.NAME`` when the
    import system sets it here (whoever imports it first)."""
    slot = f"_subpackage_{name}"

    def get(module: types.ModuleType) -> types.ModuleType:
        if slot not in module.__dict__:
            import importlib

            importlib.import_module(f"hydromount.{name}")  # sets it, through the setter below
        return module.__dict__[slot]

    def put(module: types.ModuleType, value: types.ModuleType) -> None:
        from . import api
        from ._callable import make_callable

        make_callable(value.__name__, getattr(api, name))
        module.__dict__[slot] = value

    return property(get, put)


class _Package(types.ModuleType):
    study = _registered("study")
    export = _registered("export")


sys.modules[__name__].__class__ = _Package


def __getattr__(name: str):
    import importlib

    if name in _VERBS:
        value = getattr(importlib.import_module(_VERBS[name]), name)
    elif name in _CALLABLE:
        value = importlib.import_module(f"hydromount.{name}")
    else:
        raise AttributeError(f"module 'hydromount' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted({*globals(), *_VERBS, *_CALLABLE, *_REGISTERED})
