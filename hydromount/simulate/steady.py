"""The periodic steady state at one test point, with its time history (sections 4.2–4.3).

:func:`steady_state` is what ``hydromount simulate`` runs, and what the comparator and the
dynamic fit call: x(t) = X sin ωt about the static equilibrium, the periodic response found by
Newton's method on the one-cycle map (see :mod:`.periodic`), the Fourier filter of F_T
(Eqs. 27–34) from quadratures integrated with the state, and Q_i1*, Q_i2* against ẋ
(Eqs. 35–36).
"""

from __future__ import annotations

import warnings

import numpy as np

from ..errors import ConvergenceWarning, RangeWarning
from ..params import MountParams
from . import kernel, periodic
from .assemble import model_parts
from .equilibrium import Equilibrium, equilibrium
from .solve import range_problems, sample_cycle, solve_frequency
from .steady_result import SteadyState

__all__ = ["DEFAULT_SAMPLES", "SteadyState", "frequency_rtol", "steady_state"]

#: Samples per cycle of the time-history arrays, unless asked otherwise.
DEFAULT_SAMPLES = 512
#: Above this frequency the integrator's rtol tightens as (f / RTOL_KNEE_HZ)^-2 [Hz].
RTOL_KNEE_HZ = 100.0


def frequency_rtol(rtol: float, frequency_hz: float) -> float:
    """The integrator's rtol at a frequency: ``rtol`` up to 100 Hz, then ``rtol (100 Hz / f)^2``.

    Above ~100 Hz the track's inertia dominates and the cycle's work ∮F_T dx becomes a small
    difference of large terms: at rtol = 1e-8 the energy balance (work against track + rubber
    loss) was off by 0.25 % at 150 Hz, 0.8 % at 300 Hz and 4 % at 500 Hz (X = 1 mm, code N),
    growing about as f^2.  With this rule it closes within 0.3 % from 100 to 500 Hz for codes
    N and A, X = 0.01–2 mm (tests/reliability/test_sweep_status.py), at up to 1.9× the steps.
    """
    return float(rtol) * min(1.0, (RTOL_KNEE_HZ / float(frequency_hz)) ** 2)


def steady_state(
    params: MountParams,
    frequency_hz: float,
    amplitude_m: float,
    *,
    harmonics: int = 5,
    samples_per_cycle: int = DEFAULT_SAMPLES,
    tol: float = periodic.DEFAULT_TOL,
    rtol: float = periodic.DEFAULT_RTOL,
    max_cycles: int = 60,
    equilibrium_method: str = "paper",
    eq: Equilibrium | None = None,
    backend: str | None = None,
) -> SteadyState:
    """Periodic steady state of the mount for x(t) = X sin ωt (Eqs. 1, 14, 19–36).

    Parameters
    ----------
    params : MountParams
        The parameter set (:func:`hydromount.datasets.load_params`).
    frequency_hz : float
        Excitation frequency f [Hz].
    amplitude_m : float
        Stroke amplitude X [m].
    harmonics : int, optional
        Highest harmonic M of the Fourier filter, default 5.
    samples_per_cycle : int, optional
        Samples of the stored cycle (time history), default 512.
    tol : float, optional
        Tolerance of the cycle-to-cycle change of F_T and of the periodicity residual.
    rtol : float, optional
        Relative tolerance of the integrator's step control.
    max_cycles : int, optional
        Most cycles to integrate; ``converged`` says whether ``tol`` was met.
    equilibrium_method : {"paper", "exact"}, optional
        See :func:`equilibrium`; ignored when ``eq`` is given.
    eq : Equilibrium, optional
        A static state to use instead.
    backend : {"numba", "python"}, optional
        Integrator backend (default: numba when installed).

    Returns
    -------
    SteadyState

    Raises
    ------
    DomainError
        The state leaves a law's domain (V2 ≤ 0): which law, which volume, at what time.

    Warns
    -----
    RangeWarning
        The state leaves a law's fitted range (once per law).

    Examples
    --------
    >>> from hydromount.datasets import load_params
    >>> ss = steady_state(load_params("kim-singh-1993-N"), 10.0, 0.5e-3)
    >>> round(ss.K_N_m / 1e3, 1), round(float(np.degrees(ss.phi_K_rad)), 2)
    (342.6, 77.67)
    """
    if not frequency_hz > 0 or not amplitude_m > 0:
        raise ValueError("frequency and amplitude must be positive")
    eq = equilibrium(params, equilibrium_method) if eq is None else eq
    rtol = frequency_rtol(rtol, frequency_hz)
    sol = solve_frequency(
        params, eq, frequency_hz, np.array([amplitude_m]), harmonics=harmonics, tol=tol,
        rtol=rtol, max_cycles=max_cycles, backend=backend,
    )  # fmt: skip
    if not sol.converged[0]:
        warnings.warn(
            f"the steady state at f = {frequency_hz:g} Hz, X = {amplitude_m * 1e3:g} mm did not "
            f"converge to tol {tol:.0e} in {int(sol.cycles[0])} cycles (cycle-to-cycle change "
            f"of F_T {float(sol.delta_F[0]):.1e}, periodicity residual "
            f"{float(sol.residual[0]):.1e}); its K and phi_K are those of the last cycle",
            ConvergenceWarning,
            stacklevel=2,
        )
    seen = set()
    for key, _excess, message in range_problems(params, sol):
        if key not in seen:
            seen.add(key)
            warnings.warn(f"{message} ({key})", RangeWarning, stacklevel=2)

    def resample(n):
        return sample_cycle(sol, 0, n, rtol, backend)

    arr = resample(int(samples_per_cycle))
    ext = sol.extremes[0]
    lay = sol.system.layout
    return SteadyState(
        params_name=params.name,
        frequency_hz=float(frequency_hz),
        amplitude_m=float(amplitude_m),
        equilibrium=eq,
        harmonics=sol.harmonics_of(0),
        Q=sol.Q[0],
        p1_min_pa=float(min(ext[0, kernel.EXT_P1MIN], arr.p1.min())),
        p1_max_pa=float(max(ext[0, kernel.EXT_P1MAX], arr.p1.max())),
        cycles=int(sol.cycles[0]),
        delta_F=float(sol.delta_F[0]),
        residual=float(sol.residual[0]),
        tol=float(tol),
        converged=bool(sol.converged[0]),
        steps_per_cycle=int(sol.steps[0]),
        loop_area_J=float(sol.energy[0, 0]),
        losses_J={name: float(sol.loss_J(name)[0]) for name in lay.losses},
        t=arr.t,
        x=amplitude_m * np.sin(2 * np.pi * frequency_hz * arr.t),
        F_T=arr.F_T,
        p1=arr.p1,
        p2=arr.p2,
        V1=arr.V1,
        V2=arr.V2,
        q=arr.q,
        preload_n=params.operating.preload_N,
        path_names=tuple(p.name for p in params.track),
        p_atm_pa=params.operating.p_atm_pa,
        outputs=arr.outputs,
        values={name: float(v[0]) for name, v in sol.output_values().items()},
        declared=lay.outputs,
        model=" ".join(["Kim & Singh (1993) Eqs. 14, 19-26", *model_parts(lay)]),
        _resample=resample,
    )
