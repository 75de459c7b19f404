"""sweep_uncertainty()'s wiring: the nominal map is swept with the caller's options and raises
on a failed point; the perturbed sweeps silence only the range and convergence warnings."""

import importlib
import warnings

import numpy as np
import pytest

from hydromount.datasets import load_params
from hydromount.errors import DomainError
from hydromount.simulate import steady_state, sweep
from hydromount.simulate.uncertainty import sweep_uncertainty

unc = importlib.import_module("hydromount.simulate.uncertainty")
NAME = "rubber.stiffness_N_m"  # 2e5 N/m in code N; σ = 1e3 N/m steps stay valid


def test_the_nominal_map_uses_the_callers_options(params_n):
    """equilibrium_method='exact' reaches the nominal sweep: its K is the single point's
    'exact' steady state (both converged to tol 1e-7: 1e-6), 0.3 % from the 'paper' one."""
    band = sweep_uncertainty(params_n, [8.0], [1e-3], names=[NAME], cov=[[1e3**2]],
                             equilibrium_method="exact")  # fmt: skip
    ss = steady_state(params_n, 8.0, 1e-3, equilibrium_method="exact", samples_per_cycle=16)
    assert band.nominal.K[0, 0] == pytest.approx(ss.K_N_m, rel=1e-6)
    paper = sweep(params_n, [8.0], [1e-3])
    assert abs(paper.K[0, 0] / band.nominal.K[0, 0] - 1) > 1e-3


def test_a_failed_nominal_point_raises():
    """The stiff rubber's 5 Hz, 2 mm leaves V2's domain: a band around a map with a hole in it
    is refused, with the point's reason (not a band with NaNs)."""
    stiff = load_params("kim-singh-1993-N").with_values({"rubber.stiffness_N_m": 6e5})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(DomainError, match="V2 > 0 only"):
            sweep_uncertainty(stiff, [5.0], [0.5e-3, 2e-3], names=[NAME], cov=[[1e3**2]])


def test_perturbed_sweeps_silence_only_range_and_convergence_warnings(params_n, monkeypatch):
    """Another warning from a perturbed sweep (here a UserWarning that every sweep issues)
    reaches the caller: one from the nominal sweep and one from each of the two steps along
    the single principal direction."""
    real = unc.sweep

    def noisy(*a, **kw):
        warnings.warn("from the sweep", UserWarning, stacklevel=2)
        return real(*a, **kw)

    monkeypatch.setattr(unc, "sweep", noisy)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        sweep_uncertainty(params_n, [8.0], [1e-3], names=[NAME], cov=[[1e3**2]])
    assert sum(str(w.message) == "from the sweep" for w in rec) == 3


def test_an_integer_covariance_is_taken_as_float(params_n):
    """cov = [[1000000]] (integers, as a user may type it) is the float covariance: the band
    keeps it as float64 and gives the float matrix's band exactly."""
    ints = sweep_uncertainty(params_n, [8.0], [1e-3], names=[NAME], cov=[[1000000]])
    floats = sweep_uncertainty(params_n, [8.0], [1e-3], names=[NAME], cov=[[1e6]])
    assert ints.covariance.dtype == np.float64
    np.testing.assert_array_equal(ints.K_std, floats.K_std)
