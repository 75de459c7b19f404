"""The backend asked for is the one that runs: kernel.cycle(backend="python") builds the
interpreted cycle, steady_state passes its backend on to the solver; and a cycle integrated
without the variational equations has no matrix and no sensitivities (None, not a stand-in)."""

import importlib

import numpy as np
import pytest

from hydromount.simulate import equilibrium, kernel, steady_state
from hydromount.simulate.model import system

kernel_module = importlib.import_module("hydromount.simulate.kernel")
steady_module = importlib.import_module("hydromount.simulate.steady")


def _cycle_args(params_n):
    s = system(params_n, 20.0, equilibrium(params_n))
    X = np.array([0.5e-3])
    scale = s.scales(X)
    # F_T's tolerance on a 100 N scale, the order of F̂_T1 at 0.5 mm (K of a few hundred N/mm);
    # the test asks only which backend runs and what a cycle without the matrix returns
    return s, X, np.zeros((1, s.n_states)), 1e-8 * scale, np.array([1e-8 * 100.0])


def test_the_python_backend_builds_the_interpreted_cycle(params_n, monkeypatch):
    asked = []
    build = kernel_module.build
    monkeypatch.setattr(kernel_module, "build", lambda key, backend: asked.append(backend)
                        or build(key, backend))  # fmt: skip
    s, X, y0, atol_y, atol_f = _cycle_args(params_n)
    out = kernel.cycle(y0, X, 1, s, rtol=1e-6, atol_y=atol_y, atol_f=atol_f, backend="python")
    assert asked == ["python"]
    assert out.jac is None
    assert out.sens is None
    assert out.record is None


def test_steady_state_passes_its_backend_on(params_n, monkeypatch):
    """(The solver is stopped at its call: only the arguments matter here.)"""
    seen = {}

    class Stop(Exception):
        pass

    def spy(*args, **kwargs):
        seen.update(kwargs)
        raise Stop

    monkeypatch.setattr(steady_module, "solve_frequency", spy)
    with pytest.raises(Stop):
        steady_state(params_n, 10.0, 0.5e-3, backend="python")
    assert seen["backend"] == "python"
