"""hydromount: identification and simulation of hydraulic engine mounts with an inertia track.

The model is Kim & Singh's nonlinear lumped-parameter model ("Nonlinear Analysis of Automotive
Hydraulic Engine Mount"); the subpackages follow the data flow: ``identify`` (bench fits),
``simulate``, ``compare``, ``reports``; ``datasets`` reads and writes every file.

The ten verbs of the command line are at the top level (:mod:`hydromount.api`)::

    from hydromount import fit_compliance, fit_track, fit_rubber, build_params, equilibrium
    from hydromount import simulate, sweep, compare, fit_dynamic, run_report

They are loaded on first use, so ``import hydromount`` imports neither scipy, lmfit nor numba.
"""

__version__ = "0.2.0"

#: The notebook API's verbs and the modules that define them (loaded on first access).
_VERBS = {
    "fit_compliance": "hydromount.api",
    "fit_track": "hydromount.api",
    "fit_rubber": "hydromount.api",
    "build_params": "hydromount.api",
    "equilibrium": "hydromount.api",
    "sweep": "hydromount.api",
    "fit_dynamic": "hydromount.api",
    "run_report": "hydromount.api",
}
#: Subpackages that are also verbs: the module itself is callable (hydromount/_callable.py).
_CALLABLE = ("simulate", "compare")

__all__ = ["__version__", *_VERBS, *_CALLABLE]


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
    return sorted({*globals(), *_VERBS, *_CALLABLE})
