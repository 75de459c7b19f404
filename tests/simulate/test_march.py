"""The compiled continuation over runs of frequencies (simulate/march.py) gives the numbers of
the frequency-by-frequency path bit for bit: the same predictor, the same compiled Newton
iteration, the same outputs; a frequency with a failed point ends a run and is solved point by
point, with the same reasons."""

import importlib
import warnings

import numpy as np

from hydromount.datasets import load_params
from hydromount.simulate import sweep

sweep_module = importlib.import_module("hydromount.simulate.sweep")
FIELDS = ("K", "phi_K", "F_T0", "Q", "p1_min", "p1_max", "cycles", "delta_F", "steps",
          "evaluations", "status", "converged")  # fmt: skip


def _both(mp, params, f, x):
    """The map with the compiled Newton iteration, marched in runs, and frequency by frequency
    (the march declining every run); and the runs the first one made."""
    runs = []
    march = sweep_module.march

    def spy(params, eq, freqs, X, i0, i1, ys, h, like, solver):
        j, sols = march(params, eq, freqs, X, i0, i1, ys, h, like, solver)
        runs.append((i0, i1, j))
        return j, sols

    mp.setattr(sweep_module, "compiled_pays", lambda *a: True)
    mp.setattr(sweep_module, "march", spy)
    marched = sweep(params, f, x, threads=1)
    mp.setattr(sweep_module, "march", lambda p, e, fr, X, i0, *a: (i0, []))
    stepped = sweep(params, f, x, threads=1)
    return marched, stepped, runs


def _same(a, b):
    for name in FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        if x is None or y is None:
            assert (x, y) == (None, None), name
        elif x.dtype == object:
            assert (x == y).all(), name
        else:  # identical, not close: the same operations on the same numbers
            assert np.array_equal(x, y, equal_nan=True), name
    assert a.outputs.keys() == b.outputs.keys()  # the declared outputs (X_d, gas_mean)
    for name in a.outputs:
        assert np.array_equal(a.outputs[name], b.outputs[name], equal_nan=True), name


def test_runs_of_frequencies_are_the_frequency_by_frequency_map(params_n, monkeypatch):
    """23 frequencies of 3 amplitudes, at most 30 points a run: runs of 10 frequencies
    (0–9, 10–19, 20–22), none failed.  (One model: the runs do not depend on its components,
    and each other model's compiled iteration would cost the suite ~6 s of compile.)"""
    f, x = np.arange(1.0, 46.0, 2.0), [0.2e-3, 0.6e-3, 1e-3]
    monkeypatch.setattr(sweep_module, "MARCH_POINTS", 30)
    assert sweep_module.march_run(3) == 10
    marched, stepped, runs = _both(monkeypatch, params_n, f, x)
    assert runs == [(0, 10, 10), (10, 20, 20), (20, 23, 23)]
    _same(marched, stepped)


def test_run_length_by_points():
    """A compiled call takes MARCH_POINTS = 100 points: a share of one amplitude its 100 next
    frequencies, ten amplitudes 10, and more than 100 amplitudes still one frequency."""
    assert sweep_module.MARCH_POINTS == 100
    assert [sweep_module.march_run(n) for n in (1, 3, 10, 100, 250)] == [100, 33, 10, 1, 1]


def test_a_failed_point_ends_a_run(monkeypatch):
    """The stiff rubber at 1.8 mm leaves V2's domain at 8 and 10 Hz (6 and 20 Hz do not): the
    first run stops at 8 Hz, which is solved point by point (failed, with its reason), the next
    run at 10 Hz, and the last covers 20 Hz; the map is the frequency-by-frequency one, failure
    reasons included."""
    stiff = load_params("kim-singh-1993-N").with_values({"rubber.stiffness_N_m": 6e5})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # (the failed points; fitted ranges left)
        marched, stepped, runs = _both(monkeypatch, stiff, [6.0, 8.0, 10.0, 20.0],
                                       [0.5e-3, 1.8e-3])  # fmt: skip
    assert runs == [(0, 4, 1), (2, 4, 2), (3, 4, 4)]
    assert marched.failed.tolist() == [[False, False], [False, True], [False, True],
                                       [False, False]]  # fmt: skip
    assert str(marched.status[1, 1]).startswith("failed: the lower chamber law (Eq. 16")
    _same(marched, stepped)
