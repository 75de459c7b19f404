"""Simulate the mount: static equilibrium, the governing equations, periodic steady states,
the Fourier filter, and fast frequency–amplitude sweeps (Kim & Singh, sections 4–5).

The API that the command line, the comparator and the dynamic fit call:

- :func:`equilibrium` — V̄1, V̄2, p̄ under the preload (section 4.1, Eq. 18).
- :func:`steady_state` — the periodic response to x = X sin ωt, its harmonics, K, φ_K,
  Q_i1*, Q_i2*, p1 extremes and the time history (Eqs. 14, 19–36).
- :func:`sweep` — K(ω, X), φ_K(ω, X) and the rest over a frequency–amplitude map.
- :func:`linear_stiffness` — K*(jω) of the linearized mount.
"""

from .._callable import make_callable
from .equilibrium import EQUILIBRIUM_METHODS, Equilibrium, equilibrium
from .fourier import Harmonics, fourier_filter
from .kernel import default_backend
from .linear import linear_flows, linear_stiffness, track_resonance_hz
from .steady import SteadyState, steady_state
from .sweep import SweepResult, plot_sweeps, sweep

__all__ = [
    "EQUILIBRIUM_METHODS",
    "Equilibrium",
    "Harmonics",
    "SteadyState",
    "SweepResult",
    "default_backend",
    "equilibrium",
    "fourier_filter",
    "linear_flows",
    "linear_stiffness",
    "plot_sweeps",
    "simulate",
    "steady_state",
    "sweep",
    "track_resonance_hz",
]


def simulate(params, frequency_hz: float, amplitude_mm: float, **options) -> SteadyState:
    """The periodic steady state at one point, in the command line's units.

    ``hydromount.simulate("kim-singh-1993-N", 10, 0.5)`` is ``hydromount simulate
    kim-singh-1993-N --frequency 10 --amplitude 0.5``.

    Parameters
    ----------
    params : MountParams, path or str
        A parameter set, a parameter file or a built-in name.
    frequency_hz : float
        f [Hz].
    amplitude_mm : float
        X [mm] (peak).
    **options
        Passed to :func:`steady_state` (``harmonics``, ``samples_per_cycle``, ...).

    Returns
    -------
    SteadyState
        ``.to_pandas()`` gives one cycle as the ``timehistory`` CSV's columns.
    """
    from ..datasets import load_params

    return steady_state(load_params(params), frequency_hz, amplitude_mm * 1e-3, **options)


make_callable(__name__, "simulate")  # hydromount.simulate(params, f, X_mm) is simulate()
