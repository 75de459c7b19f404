"""Test-wide set-up: no display for matplotlib; pytester for testing the pytest plugin; the
paper's parameter sets and variants of them (the simulator's and the components' tests)."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")  # before anything imports matplotlib

from dataclasses import replace

import pytest

from hydromount.datasets import load_params

pytest_plugins = ["pytester"]

# The example component of docs/simulate.md is registered and run in a child process only
# (tests/components/test_contact_damping.py says why): imported by the doctest collection, it
# would allocate its slots in this process.
collect_ignore = ["components/contact_damping.py"]


@pytest.fixture(scope="session")
def params_n():
    return load_params("kim-singh-1993-N")


@pytest.fixture(scope="session")
def params_a():
    return load_params("kim-singh-1993-A")


@pytest.fixture(scope="session")
def with_track_law():
    """Make a set whose paths follow Δp = a q + k q|q| (a damped linear model)."""

    def make(params, linear_kpa_per_lpm, k_kpa_per_lpm2):
        paths = tuple(
            replace(
                p,
                law="linear-quadratic",
                linear_kPa_per_lpm=linear_kpa_per_lpm,
                k_kPa_per_lpm2=k_kpa_per_lpm2,
            )
            for p in params.track
        )
        return replace(params, track=paths)

    return make
