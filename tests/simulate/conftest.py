"""Shared fixtures of the simulator tests: the paper's parameter sets, and variants of them."""

from dataclasses import replace

import pytest

from hydromount.datasets import load_params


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
