"""sweep()'s wiring, each call made in the test's own body (a sweep run in a module fixture is
not traced to the tests that read it, so a mutation of the wiring would go unseen): the static
state it was asked for reaches every point, on one thread and on two; p1's extremes are values;
explicit threads deal the amplitudes out; a failed lane carries its start on; and the warnings
point at the caller's line."""

import importlib
import sys
import warnings

import numpy as np
import pytest

from hydromount.datasets import load_params
from hydromount.errors import ConvergenceWarning, RangeWarning
from hydromount.simulate import steady_state, sweep

sweep_module = importlib.import_module("hydromount.simulate.sweep")
points = importlib.import_module("hydromount.simulate.sweep_points")


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("amplitudes", [[0.5e-3], [0.5e-3, 1e-3]])
def test_the_asked_static_state_reaches_every_point(params_n, threads, amplitudes):
    """equilibrium_method='exact' moves K at 8 Hz by 0.3–0.6 % from the paper's static state
    (measured): each point is the single point's 'exact' steady state (both converged to tol
    1e-7: 1e-6), and far from the 'paper' one, whichever path (joint call, one lane, two
    threads) solved it."""
    ex = sweep(params_n, [8.0], amplitudes, equilibrium_method="exact", threads=threads)
    paper = sweep(params_n, [8.0], amplitudes, threads=threads)
    for j, x in enumerate(amplitudes):
        ss = steady_state(params_n, 8.0, x, equilibrium_method="exact", samples_per_cycle=16)
        assert ex.K[0, j] == pytest.approx(ss.K_N_m, rel=1e-6)
        assert abs(paper.K[0, j] / ex.K[0, j] - 1) > 1e-3


def test_p1_extremes_are_pressures(params_n):
    """p1_min and p1_max are the single point's extremes (each over its own integrator's
    steps, which miss the orbit's extreme by up to 0.3 %: 1 %), not the phases where they
    occurred."""
    r = sweep(params_n, [5.0, 20.0], [1e-3])
    for i, f in enumerate([5.0, 20.0]):
        ss = steady_state(params_n, f, 1e-3, samples_per_cycle=16)
        assert r.p1_min[i, 0] == pytest.approx(ss.p1_min_pa, rel=1e-2)
        assert r.p1_max[i, 0] == pytest.approx(ss.p1_max_pa, rel=1e-2)


def _spy_split(mp, fail_at=None):
    """Record (frequency, guess, h, amplitudes) of every solve_points call; with ``fail_at =
    (f, X)`` replace the result of the call at frequency f whose amplitudes are [X] (a share of
    one amplitude) by a failure."""
    calls = []
    points_of = sweep_module.solve_points

    def spy(params, eq, frequency_hz, X, guess, h, on_failure, solver, **kw):
        calls.append((frequency_hz, None if guess is None else np.array(guess),
                      None if h is None else np.array(h), np.array(X)))  # fmt: skip
        parts = points_of(params, eq, frequency_hz, X, guess, h, on_failure, solver, **kw)
        if fail_at is not None and (frequency_hz, list(X)) == (fail_at[0], [fail_at[1]]):
            parts = [(lanes, None, "injected") for lanes, _sol, _reason in parts]
        return parts

    mp.setattr(sweep_module, "solve_points", spy)
    return calls


def _spy_march(mp):
    """Record (amplitudes, i0, i1, ys, h) of every compiled run of frequencies."""
    runs = []
    march = sweep_module.march

    def spy(params, eq, freqs, X, i0, i1, ys, h, like, solver):
        runs.append((np.array(X), i0, i1, [np.array(y) for y in ys],
                     None if h is None else np.array(h)))  # fmt: skip
        return march(params, eq, freqs, X, i0, i1, ys, h, like, solver)

    mp.setattr(sweep_module, "march", spy)
    return runs


def test_threads_asked_for_deal_the_amplitudes_out(params_n):
    """threads=2 deals the amplitudes out also for a small map: each amplitude is marched
    over every frequency on its own share, and the result says two threads were used."""
    with pytest.MonkeyPatch.context() as mp:
        runs = _spy_march(mp)
        r = sweep(params_n, [20.0, 25.0, 30.0], [0.1e-3, 0.2e-3], threads=2)
    seen = sorted((run[0].tolist(), run[1], run[2]) for run in runs)
    assert seen == [([0.1e-3], 0, 3), ([0.2e-3], 0, 3)]
    assert r.threads == 2


def test_a_lane_failed_after_the_first_frequency_carries_its_start_on():
    """The stiff rubber at 1.8 mm: the point at 8 Hz leaves V2's domain (6 and 20 Hz do not).
    That lane's compiled run stops there, the frequency is solved point by point (and
    flagged), and the next run continues from a history whose entry for the failed frequency
    is the start the lane was given there (the predicted state, not zeros), with the step it
    was given there."""
    stiff = load_params("kim-singh-1993-N").with_values({"rubber.stiffness_N_m": 6e5})
    with pytest.MonkeyPatch.context() as mp, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # (the failed point; the stiff set leaves fitted ranges)
        runs = _spy_march(mp)
        calls = _spy_split(mp)
        r = sweep(stiff, [6.0, 8.0, 20.0], [0.5e-3, 1.8e-3], threads=2)
    assert r.failed.tolist() == [[False, False], [False, True], [False, False]]
    assert str(r.status[1, 1]).startswith("failed: the lower chamber law (Eq. 16")
    mine = [run for run in runs if run[0].tolist() == [1.8e-3]]
    assert [(run[1], run[2]) for run in mine] == [(0, 3), (2, 3)]
    ((f1, g1, h1, x1),) = calls  # the failed frequency, point by point
    assert (f1, x1.tolist()) == (8.0, [1.8e-3])
    np.testing.assert_array_equal(mine[1][3][-1], g1)  # the failed lane's history: its start
    np.testing.assert_array_equal(mine[1][4], h1)  # ... and its step
    assert np.abs(g1).max() > 0
    assert h1[0] != 2 * np.pi / 256
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RangeWarning)
        alone = sweep(stiff, [20.0], [1.8e-3])
    assert r.K[2, 1] == pytest.approx(alone.K[0, 0], rel=1e-6)


def _named_file(chain, stacklevel):
    """The file of the frame that ``warnings.warn(..., stacklevel)`` names when issued in
    ``chain[0]``, called by ``chain[1]`` ..., called by this test.  Normally the test's own
    file for the levels the library uses; under mutmut each function of a mutated module runs
    through two frames of mutmut's own file (a wrapper whose ``__wrapped__`` is the function,
    and a trampoline), which the levels then count too."""
    files = []
    for fn in chain:
        files.append(sys.modules[fn.__module__].__file__)
        if hasattr(fn, "__wrapped__"):
            files += [fn.__code__.co_filename] * 2
    files.append(__file__)
    return files[stacklevel - 1]


def test_warnings_point_at_the_callers_line(params_a):
    """RangeWarning (code A leaves its flow range at 30 Hz) and both ConvergenceWarnings
    (one cycle is too few; the stiff rubber's 5 Hz, 2 mm fails) name the file of the line that
    called sweep or steady_state (this one), not a line of the library (stacklevel)."""
    stiff = load_params("kim-singh-1993-N").with_values({"rubber.stiffness_N_m": 6e5})
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        sweep(params_a, [30.0], [1e-3])
        sweep(params_a, [30.0], [1e-3], max_cycles=1)
        sweep(stiff, [5.0], [0.5e-3, 2e-3])
    range_w = [w for w in rec if issubclass(w.category, RangeWarning)]
    conv = [w for w in rec if issubclass(w.category, ConvergenceWarning)]
    assert len(range_w) >= 2
    assert sum("did not converge" in str(w.message) for w in conv) == 1
    assert sum("failed" in str(w.message) for w in conv) == 1
    for w in range_w:
        assert w.filename == _named_file([sweep], 2), str(w.message)[:80]
    for w in conv:  # issued by warn_status, which sweep calls
        assert w.filename == _named_file([points.warn_status, sweep], 3), str(w.message)[:80]
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        steady_state(params_a, 30.0, 1e-3)
        steady_state(params_a, 30.0, 1e-3, max_cycles=1)
    kinds = {w.category for w in rec}
    assert {RangeWarning, ConvergenceWarning} <= kinds
    for w in rec:
        if w.category in (RangeWarning, ConvergenceWarning):
            assert w.filename == _named_file([steady_state], 2), str(w.message)[:80]
