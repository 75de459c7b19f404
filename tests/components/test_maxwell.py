"""The rubber's Maxwell branches (hydromount/components/maxwell.py) against known truth: the
shipped rubber table, branches the fit must recover, the analytic modulus of a sine through
the time-domain model, and the ``[rubber]`` keys as a file holds them."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.components.maxwell import (
    ABOVE,
    PER_DECADE,
    branches,
    fit_branches,
    maxwell_modulus,
)
from hydromount.datasets.rubber import read_rubber
from hydromount.errors import InputError
from hydromount.identify.rubber import fit_rubber
from hydromount.params import MountParams
from hydromount.reports.demo import sample_files
from hydromount.simulate import steady_state
from hydromount.simulate.assemble import layout
from hydromount.simulate.drive import simulate_drive


@pytest.fixture(scope="module")
def table():
    """The shipped rubber test, as ``fit rubber`` tables it: f [Hz], k_r [N/m], b_r [N s/m]."""
    fit = fit_rubber(read_rubber(sample_files() / "rubber.csv"))
    return fit.frequency_hz, fit.stiffness_N_m, fit.damping_N_s_m


def with_rubber(params, rubber: dict) -> MountParams:
    d = params.to_dict()
    d["rubber"] = {"piston_area_m2": params.rubber.piston_area_m2, **rubber}
    return MountParams.from_dict(d)


def test_branches_reproduce_the_shipped_table(table):
    """The contract's check: within 2 % in |K*| and 1° in phase over the table's band (the
    fit gives 1.43 % and 0.61°: the table is linear between 1, 2, 5, 10, 20, 50 Hz and its
    kinks are not a sum of relaxations)."""
    fit = fit_branches(*table)
    assert fit.max_error_percent < 2.0
    assert fit.max_phase_error_deg < 1.0
    f, k, b = table
    got = maxwell_modulus(f, fit.stiffness_N_m, fit.time_s)
    want = k + 1j * 2 * np.pi * f * b
    assert np.max(np.abs(np.abs(got) / np.abs(want) - 1)) * 100 <= fit.max_error_percent
    assert fit.band_hz == (1.0, 50.0)
    assert all(v >= 0 for v in fit.stiffness_N_m)


def test_the_relaxation_times_are_two_per_decade(table):
    """τ_j = 1/(2π f_j), f_j log-spaced two per decade from the table's lowest frequency to
    ABOVE × its highest (1 to 500 Hz: 2.7 decades, 7 times)."""
    fit = fit_branches(*table)
    f_j = 1 / (2 * np.pi * np.asarray(fit.time_s))
    assert f_j[0] == pytest.approx(1.0, rel=1e-12)  # (rounding of 1/(2π τ) only)
    assert f_j[-1] == pytest.approx(50.0 * ABOVE, rel=1e-12)
    decades = math.log10(f_j[-1] / f_j[0])
    assert len(f_j) == math.ceil(PER_DECADE * decades) + 1
    assert len(fit.stiffness_N_m) == len(fit.time_s) + 1


def test_a_table_made_of_branches_is_fitted_exactly():
    """A table that is itself a sum of branches on the fit's own τ grid gives back its
    branches, to the least-squares problem's rounding (its condition number ~1e3 × 1e-16 ≈
    1e-13; 1e-9 is the margin for the NNLS active-set iteration's stopping rule)."""
    f = np.geomspace(2.0, 200.0, 15)
    lo, hi = f[0], f[-1] * ABOVE
    n = math.ceil(PER_DECADE * math.log10(hi / lo)) + 1
    tau = 1 / (2 * np.pi * np.geomspace(lo, hi, n))
    k = np.zeros(n + 1)
    k[0], k[2], k[4] = 1.5e5, 4e4, 2e4
    K = maxwell_modulus(f, k, tau)
    fit = fit_branches(f, K.real, K.imag / (2 * np.pi * f))
    assert_allclose(fit.stiffness_N_m, k, rtol=1e-9, atol=1e-9 * k[0])
    assert_allclose(maxwell_modulus(f, fit.stiffness_N_m, fit.time_s), K, rtol=1e-9)
    # (its error over the band is against the table's linear interpolation, which the
    # branches do not follow between the points: not zero)
    assert fit.max_error_percent > 0.01


def test_a_sine_through_the_branches_is_their_modulus(params_n, table):
    """On a mount with a rubber table, a 15 Hz sine driven through the time-domain model
    (the Maxwell branches' states) settles to the periodic steady state of the same mount
    with a Voigt rubber of the branches' K*(ω) at 15 Hz: k_r = Re K*, b_r = Im K*/ω.  Within
    1e-4 of F_T's range (the contract's tolerance for the drive; both integrate to rtol 1e-8,
    the drive's 15 cycles leave its transient below 1e-5)."""
    mount = with_rubber(params_n, {"frequency_Hz": list(table[0]),
                                   "stiffness_N_m": list(table[1]),
                                   "damping_N_s_m": list(table[2])})  # fmt: skip
    br = branches(mount)
    f, X, n = 15.0, 0.5e-3, 400
    K = complex(maxwell_modulus(f, br.stiffness_N_m, br.time_s))
    voigt = with_rubber(params_n, {"stiffness_N_m": K.real,
                                   "damping_N_s_m": K.imag / (2 * np.pi * f),
                                   "static_stiffness_N_m": float(table[1][0])})  # fmt: skip
    t = np.arange(15 * n + 1) / (f * n)
    got = simulate_drive(mount, t, X * np.sin(2 * np.pi * f * t))
    # the static state: k̄_r is the table's first k_r in both (Eq. 9)
    want = steady_state(voigt, f, X, samples_per_cycle=n)
    err = np.max(np.abs(got.F_T[-n - 1 :] - want.F_T)) / np.ptp(want.F_T)
    assert err < 1e-4
    assert set(got.states) >= {f"f_m{j + 1}" for j in range(len(br.time_s))}


def test_only_the_time_domain_has_the_branches(params_n, table):
    mount = with_rubber(params_n, {"frequency_Hz": list(table[0]),
                                   "stiffness_N_m": list(table[1]),
                                   "damping_N_s_m": list(table[2])})  # fmt: skip
    assert not layout(mount).has("maxwell")
    time = layout(mount, "time")
    assert time.has("maxwell")
    assert time.state_names[-len(branches(mount).time_s) :] == tuple(
        f"f_m{j + 1}" for j in range(len(branches(mount).time_s))
    )
    assert not layout(params_n, "time").has("maxwell")  # a rubber of constants: Voigt


def test_the_keys_round_trip_through_the_rubber_table(params_n, table):
    fit = fit_branches(*table)
    rubber = {"frequency_Hz": list(table[0]), "stiffness_N_m": list(table[1]),
              "damping_N_s_m": list(table[2]),
              "maxwell_stiffness_N_m": list(fit.stiffness_N_m),
              "maxwell_time_s": list(fit.time_s)}  # fmt: skip
    mount = with_rubber(params_n, rubber)
    assert mount.section("rubber.maxwell").maxwell_time_s == fit.time_s
    d = mount.to_dict()
    assert d["rubber"]["maxwell_time_s"] == list(fit.time_s)
    assert "rubber.maxwell" not in d
    assert MountParams.from_dict(d) == mount
    assert "rubber.maxwell_stiffness_N_m.0" in mount.numeric_paths()


@pytest.mark.parametrize(
    ("rubber", "key", "words"),
    [
        ({"maxwell_stiffness_N_m": [1e5, 1e4], "maxwell_time_s": [1e-2, 1e-3]},
         "rubber.maxwell_stiffness_N_m", "3 numbers"),
        ({"maxwell_stiffness_N_m": [1e5, -1.0], "maxwell_time_s": [1e-2]},
         "rubber.maxwell_stiffness_N_m", "item 1"),
        ({"maxwell_stiffness_N_m": [1e5, 1e4], "maxwell_time_s": [0.0]},
         "rubber.maxwell_time_s", "item 0"),
        ({"maxwell_stiffness_N_m": [1e5, 1e4]}, "rubber.maxwell_time_s", "missing"),
        ({"maxwell_stiffness_N_m": [1e5, 1e4], "maxwell_time_s": [1e5]},
         "rubber.maxwell_time_s.0", "not plausible"),
    ],
)  # fmt: skip
def test_bad_keys_name_the_key(params_n, rubber, key, words):
    with pytest.raises(InputError) as info:
        with_rubber(params_n, {"stiffness_N_m": 2e5, "damping_N_s_m": 0.0, **rubber})
    assert info.value.key == key
    assert words in str(info.value)
