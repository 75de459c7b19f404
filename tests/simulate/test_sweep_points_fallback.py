"""One frequency's points: the fall-back to each amplitude alone (from the predicted start, then
from rest), the failure reasons, the thread rules, shares of the amplitudes, and the warnings'
text."""

import importlib
import os
import warnings

import numpy as np
import pytest

from hydromount.datasets import load_params
from hydromount.errors import ConvergenceWarning, DomainError
from hydromount.simulate import equilibrium
from hydromount.simulate.solve import solve_frequency
from hydromount.simulate.sweep import STATUS_FAILED, STATUS_NOT_CONVERGED, STATUS_OK, SweepResult
from hydromount.simulate.sweep_points import (
    COMPILED_MIN_POINTS,
    _at,
    compiled_pays,
    solve_points,
    sweep_threads,
    warn_status,
)

points = importlib.import_module("hydromount.simulate.sweep_points")
SOLVER = dict(harmonics=5, tol=1e-7, rtol=1e-8, max_cycles=60, backend=None, reuse=True,
              compiled=False)  # fmt: skip
X = np.array([0.5e-3, 2e-3])


@pytest.fixture(scope="module")
def stiff():
    """k_r = 3× the paper's: 5 Hz, 2 mm leaves V2's domain, 5 Hz, 0.5 mm is fine
    (tests/reliability/test_sweep_status.py)."""
    p = load_params("kim-singh-1993-N").with_values({"rubber.stiffness_N_m": 6e5})
    return p, equilibrium(p)


def _alone(p, eq, f, x, **kw):
    return solve_frequency(p, eq, f, np.array([x]), **_at(SOLVER, f), **kw)


def test_a_bad_lane_fails_alone_the_other_is_its_single_solution(stiff):
    """The joint call fails; each amplitude alone: the good one is exactly the solution of its
    own call (same inputs, same numbers), the bad one has no solution and the reason, on one
    line, that the lower chamber law's domain was left; with on_failure='raise' the error."""
    p, eq = stiff
    parts = solve_points(p, eq, 5.0, X, None, None, "flag", SOLVER)
    assert [lanes.tolist() for lanes, _s, _r in parts] == [[0], [1]]
    (_l0, sol, r0), (_l1, bad, reason) = parts
    assert r0 is None
    assert bad is None
    ref = _alone(p, eq, 5.0, 0.5e-3)
    np.testing.assert_array_equal(sol.K, ref.K)
    np.testing.assert_array_equal(sol.y0, ref.y0)
    assert reason.startswith("the lower chamber law (Eq. 16, lower_chamber) is defined for V2 > 0")
    assert "f = 5 Hz, X = 2 mm" in reason
    assert "\n" not in reason
    assert "  " not in reason
    with pytest.raises(DomainError, match="V2 > 0 only"):
        solve_points(p, eq, 5.0, X, None, None, "raise", SOLVER)
    with pytest.raises(DomainError, match="V2 > 0 only"):
        solve_points(p, eq, 5.0, X[1:], None, None, "raise", SOLVER)


def test_a_bad_predicted_start_falls_back_to_rest(stiff, params_n):
    """A start that leaves V2's domain at once (V = V̄2: the lower chamber emptied) fails; the
    point is then solved from rest with the default first step, exactly as a first frequency
    (the same call); a good start is used with its step sizes."""
    p, eq = params_n, equilibrium(params_n)
    f = 10.0
    ref = solve_frequency(p, eq, f, X, **_at(SOLVER, f))
    guess = ref.y0.copy()
    guess[1, 0] = 2 * eq.V2_m3  # lane 1: V2 = V̄2 − V < 0
    h = np.array([1e-3, 2e-3])
    parts = solve_points(p, eq, f, X, guess, h, "flag", SOLVER)
    assert len(parts) == 2
    assert all(s is not None for _l, s, _r in parts)
    good = _alone(p, eq, f, X[0], y_guess=guess[:1], h0=h[:1])
    rest = _alone(p, eq, f, X[1])
    np.testing.assert_array_equal(parts[0][1].y0, good.y0)
    np.testing.assert_array_equal(parts[0][1].steps, good.steps)
    np.testing.assert_array_equal(parts[1][1].y0, rest.y0)
    np.testing.assert_array_equal(parts[1][1].evaluations, rest.evaluations)
    # one amplitude: no joint call, the start and steps as given
    ((lanes, one, _r),) = solve_points(p, eq, f, X[:1], guess[:1], h[:1], "flag", SOLVER)
    assert lanes.tolist() == [0]
    np.testing.assert_array_equal(one.evaluations, good.evaluations)
    with pytest.raises(DomainError):
        solve_points(p, eq, f, X[1:], guess[1:], h[1:], "raise", SOLVER)
    # from rest (no start to continue from), a point starts as a first frequency does: with
    # the default first step, whatever steps are passed
    ((_l, fresh, _r),) = solve_points(p, eq, f, X[1:], None, h[1:], "flag", SOLVER)
    np.testing.assert_array_equal(fresh.evaluations, rest.evaluations)
    # two amplitudes that both succeed: one joint call (one part holding both lanes)
    ((lanes, both, _r),) = solve_points(p, eq, f, X, None, None, "flag", SOLVER)
    assert lanes.tolist() == [0, 1]
    np.testing.assert_array_equal(both.K, ref.K)


def test_reasons_of_other_errors_name_their_type(monkeypatch, params_n):
    """A DomainError's text is the reason as it is (whitespace folded to single spaces); any
    other arithmetic or value error is named by its type; other exceptions are not caught."""
    eq = equilibrium(params_n)
    for exc, want in ((DomainError("V2 left\n   its   domain"), "V2 left its domain"),
                      (FloatingPointError("overflow\tin  x"), "FloatingPointError: overflow in x"),
                      (ValueError("bad"), "ValueError: bad"),
                      (np.linalg.LinAlgError("singular"), "LinAlgError: singular")):  # fmt: skip

        def boom(*a, exc=exc, **k):
            raise exc

        monkeypatch.setattr(points, "solve_frequency", boom)
        parts = solve_points(params_n, eq, 5.0, X, np.zeros((2, 3)), None, "flag", SOLVER)
        assert [(lanes.tolist(), s, r) for lanes, s, r in parts] == [
            ([0], None, want),
            ([1], None, want),
        ]
    monkeypatch.setattr(points, "solve_frequency", lambda *a, **k: 1 / 0)
    assert solve_points(params_n, eq, 5.0, X[:1], None, None, "flag", SOLVER)[0][2] == (
        "ZeroDivisionError: division by zero"
    )

    def typo(*a, **k):
        raise TypeError("a bug, not a point")

    monkeypatch.setattr(points, "solve_frequency", typo)
    with pytest.raises(TypeError):
        solve_points(params_n, eq, 5.0, X, None, None, "flag", SOLVER)


def test_rtol_is_tied_to_the_frequency():
    """_at: the solver options with rtol = frequency_rtol(rtol, f); the caller's dict kept."""
    solver = {"rtol": 1e-8, "tol": 1e-7}
    assert _at(solver, 50.0) == {"rtol": 1e-8, "tol": 1e-7}
    assert _at(solver, 400.0)["rtol"] == pytest.approx(1e-8 / 16, rel=1e-15)
    assert solver == {"rtol": 1e-8, "tol": 1e-7}


def test_shares_of_the_amplitudes_match_the_serial_lanes(params_n):
    """The shares a sweep deals out to its threads (every threads-th amplitude: 0, 2, 4 / 1, 3
    / 0, 3 …) solved on their own give the lanes of the whole call exactly: each lane is
    independent of the others in its call."""
    eq = equilibrium(params_n)
    x = np.array([0.2e-3, 0.4e-3, 0.6e-3, 0.8e-3, 1e-3])
    ((lanes, sol, _r),) = solve_points(params_n, eq, 10.0, x, None, None, "flag", SOLVER)
    assert lanes.tolist() == [0, 1, 2, 3, 4]
    ref = solve_frequency(params_n, eq, 10.0, x, y_guess=sol.y0, h0=np.full(5, 0.01),
                          **_at(SOLVER, 10.0))  # fmt: skip
    for threads in (2, 3):
        for k in range(threads):
            share = np.arange(k, 5, threads)
            ((sub, s, _r),) = solve_points(params_n, eq, 10.0, x[share], sol.y0[share],
                                           np.full(len(share), 0.01), "flag", SOLVER)  # fmt: skip
            assert sub.tolist() == list(range(len(share)))
            np.testing.assert_array_equal(s.X, x[share])
            np.testing.assert_array_equal(s.K, ref.K[share])
            np.testing.assert_array_equal(s.evaluations, ref.evaluations[share])


def test_thread_rules_at_their_bounds(monkeypatch):
    """threads: at least 1 (the message says what was given); an empty or blank
    HYDROMOUNT_THREADS is not set; the default splits a map of two or more amplitudes and
    COMPILED_MIN_POINTS points on two cores."""
    monkeypatch.delenv("HYDROMOUNT_THREADS", raising=False)
    with pytest.raises(ValueError, match=r"^threads must be at least 1, got 0$"):
        sweep_threads(0, 10, 10, "numba")
    monkeypatch.setenv("HYDROMOUNT_THREADS", "0")
    with pytest.raises(ValueError, match=r"^threads must be at least 1, got 0$"):
        sweep_threads(None, 10, 10, "numba")
    monkeypatch.setenv("HYDROMOUNT_THREADS", " x ")
    with pytest.raises(ValueError, match=r"^HYDROMOUNT_THREADS must be an integer, got 'x'$"):
        sweep_threads(None, 10, 10, "numba")
    monkeypatch.setenv("HYDROMOUNT_THREADS", " 3 ")
    assert sweep_threads(None, 1, 10, "numba") == 3
    assert sweep_threads(None, 1, 10, "python") == 1
    monkeypatch.setenv("HYDROMOUNT_THREADS", "   ")  # blank: as if unset
    monkeypatch.setattr(os, "cpu_count", lambda: 2)
    n = COMPILED_MIN_POINTS
    assert sweep_threads(None, n // 2, 2, "numba") == 2
    assert sweep_threads(None, n // 2 - 1, 2, "numba") == 1  # one point short
    assert sweep_threads(None, n, 1, "numba") == 1  # one amplitude: nothing to split
    assert sweep_threads(5, 1, 4, "numba") == 4
    assert sweep_threads(2.0, 1, 4, "numba") == 2
    assert isinstance(sweep_threads(2.0, 1, 4, "numba"), int)
    monkeypatch.setattr(os, "cpu_count", lambda: None)  # unknown: one core
    assert sweep_threads(None, n, 2, "numba") == 1
    monkeypatch.setattr(os, "cpu_count", lambda: 3)
    assert sweep_threads(None, n, 2, "numba") == 2
    assert not compiled_pays(1, 1, 1)
    assert compiled_pays(2, 1, 1)
    assert not compiled_pays(1, 1, n - 1)
    assert compiled_pays(1, 1, n)


def _status_result(status, delta, cycles):
    nf, na = status.shape
    z = np.zeros((nf, na))
    return SweepResult("s", np.array([5.0, 10.0])[:nf], np.array([0.5e-3, 2e-3])[:na], z, z, z,
                       np.zeros((nf, na, 2), complex), z, z, status == STATUS_OK, cycles,
                       delta, z.astype(int), 1e-7, 0.0, status=status)  # fmt: skip


def test_warnings_name_the_worst_and_the_first_point():
    """Not converged: how many of how many, the tol, and the point of the largest finite Δ
    (with its Δ and cycles); failed: how many, and the first point's reason without the
    'failed: ' prefix; nothing when every point is ok."""
    status = np.array([[STATUS_OK, f"{STATUS_FAILED}: it broke"],
                       [STATUS_NOT_CONVERGED, STATUS_NOT_CONVERGED]], dtype=object)  # fmt: skip
    delta = np.array([[9e-3, np.nan], [2e-6, 4e-6]])  # the ok point's Δ is not the worst
    cycles = np.array([[3, 0], [60, 61]])
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        warn_status(_status_result(status, delta, cycles))
    assert [w.category for w in rec] == [ConvergenceWarning, ConvergenceWarning]
    assert str(rec[0].message) == (
        "2 of 4 sweep points did not converge to tol 1e-07; worst at f = 10 Hz, X = 2 mm "
        "(cycle-to-cycle change of F_T 4.0e-06 after 61 cycles); their status is 'not-converged'"
    )
    assert str(rec[1].message) == (
        "1 of 4 sweep points failed (K and phi_K left empty); the first, f = 5 Hz, X = 2 mm: "
        "it broke"
    )
    # a not-converged point without a measured Δ (one cycle): counted, no worst point
    status2 = np.array([[STATUS_NOT_CONVERGED, STATUS_OK]], dtype=object)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        warn_status(_status_result(status2, np.array([[np.inf, 1e-9]]), np.array([[1, 3]])))
    assert [str(w.message) for w in rec] == [
        "1 of 2 sweep points did not converge to tol 1e-07; their status is 'not-converged'"
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ok = np.array([[STATUS_OK, STATUS_OK]], dtype=object)
        warn_status(_status_result(ok, np.array([[1e-9, 1e-9]]), np.array([[3, 3]])))
