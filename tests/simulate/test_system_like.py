"""system(..., like=): the system of another frequency re-packed at this one is the system packed
from scratch (every field, the float and integer tables, the frequency-free cached values), for
each kind of model; a sweep packs its systems that way."""

import dataclasses
import importlib

import numpy as np
import pytest

from hydromount.datasets import load_params
from hydromount.simulate import equilibrium, sweep
from hydromount.simulate.model import system

sweep_module = importlib.import_module("hydromount.simulate.sweep")


@pytest.mark.parametrize(
    "name",
    ["kim-singh-1993-N", "kim-singh-1993-A", "kim-singh-1993-N-decoupler", "kim-singh-1993-N-gas"],
)
def test_repacked_at_another_frequency_is_packed_from_scratch(name):
    """A rubber table over frequency, so that k_r(f), b_r(f) and ω differ between 5 and 37 Hz
    (the check would be empty otherwise); everything else is the same set and static state."""
    p0 = load_params(name)
    rubber = dataclasses.replace(p0.rubber, frequency_Hz=(1.0, 50.0), stiffness_N_m=(2e5, 2.6e5),
                                 damping_N_s_m=(50.0, 120.0), static_stiffness_N_m=2e5)  # fmt: skip
    p = dataclasses.replace(p0, rubber=rubber)
    eq = equilibrium(p)
    base = system(p, 5.0, eq)
    got, want = system(p, 37.0, eq, like=base), system(p, 37.0, eq)
    assert got.k_r_N_m != base.k_r_N_m
    assert got.b_r_N_s_m != base.b_r_N_s_m
    for f in dataclasses.fields(want):
        a, b = getattr(got, f.name), getattr(want, f.name)
        if isinstance(b, np.ndarray):
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        elif f.name == "layout":  # (holds an array: compared by what it names)
            assert (a.components, a.key, a.state_names, a.signals, a.losses) == (
                b.components, b.key, b.state_names, b.signals, b.losses)  # fmt: skip
            np.testing.assert_array_equal(a.ic, b.ic)
        else:
            assert a == b, f.name
    assert got.omega == want.omega
    np.testing.assert_equal(got.fastest_rate_1_s, want.fastest_rate_1_s)
    assert got.static_upper_slope_pa_m3 == want.static_upper_slope_pa_m3
    assert base.c[0] == got.c[0]  # the base itself unchanged: a copy was re-packed
    assert base.frequency_hz == 5.0


def test_a_sweep_packs_each_frequency_from_its_first(params_n, monkeypatch):
    """Every frequency's solve is given the system packed at the map's first frequency."""
    seen = []
    points = sweep_module.solve_points

    def spy(*args, like=None):
        seen.append((args[2], like.frequency_hz))
        return points(*args, like=like)

    monkeypatch.setattr(sweep_module, "solve_points", spy)
    sweep(params_n, [12.0, 8.0, 10.0], [0.5e-3])
    assert seen == [(8.0, 8.0), (10.0, 8.0), (12.0, 8.0)]
