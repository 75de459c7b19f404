"""Simulate the mount: static equilibrium, the governing equations, periodic steady states,
the Fourier filter, and fast frequency–amplitude sweeps (Kim & Singh, sections 4–5).

The API that the command line, the comparator and the dynamic fit call:

- :func:`equilibrium` — V̄1, V̄2, p̄ under the preload (section 4.1, Eq. 18).
- :func:`steady_state` — the periodic response to x = X sin ωt, its harmonics, K, φ_K,
  Q_i1*, Q_i2*, p1 extremes and the time history (Eqs. 14, 19–36).
- :func:`sweep` — K(ω, X), φ_K(ω, X) and the rest over a frequency–amplitude map.
- :func:`linear_stiffness` — K*(jω) of the linearized mount.
"""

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
    "steady_state",
    "sweep",
    "track_resonance_hz",
]
