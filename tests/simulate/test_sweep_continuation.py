"""sweep(): its arguments, its points against single steady states (an independent start from
rest), and the continuation it promises (each frequency starts from the cubic extrapolation of
the previous four frequencies' periodic states, with their step sizes)."""

import importlib
import time
import warnings
from dataclasses import replace

import numpy as np
import pytest

from hydromount.datasets import load_params
from hydromount.errors import RangeWarning
from hydromount.simulate import equilibrium, kernel, steady_state, sweep
from hydromount.simulate.model import system

sweep_module = importlib.import_module("hydromount.simulate.sweep")

F_GIVEN = [13.0, 5.0, 9.0, 7.0, 11.0, 5.0, 15.0]  # unsorted, 5 Hz twice
F = np.array([5.0, 7.0, 9.0, 11.0, 13.0, 15.0])
X = [1e-3, 0.4e-3]  # descending: kept in the given order


@pytest.fixture(scope="module")
def spied(params_n):
    """The sweep with its predictor and its per-frequency solver watched (calls recorded, the
    real functions run)."""
    calls = {"predict": [], "split": []}
    predict, split = sweep_module._predict, sweep_module.solve_points

    def spy_predict(f_prev, ys, f_next):
        out = predict(f_prev, ys, f_next)
        calls["predict"].append((np.array(f_prev), [np.array(y) for y in ys], f_next, out))
        return out

    def spy_split(params, eq, frequency_hz, X, guess, h, *args, **kw):
        parts = split(params, eq, frequency_hz, X, guess, h, *args, **kw)
        calls["split"].append((frequency_hz, None if guess is None else np.array(guess),
                               None if h is None else np.array(h), parts))  # fmt: skip
        return parts

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sweep_module, "_predict", spy_predict)
        mp.setattr(sweep_module, "solve_points", spy_split)
        r = sweep(params_n, F_GIVEN, X)
    return r, calls


def test_argument_messages(params_n):
    """Empty, non-finite or non-positive frequencies or amplitudes, each on its own, and an
    unknown on_failure are refused before anything is integrated, with what is wrong."""
    finite = "frequencies and amplitudes must be non-empty and finite"
    positive = "frequencies and amplitudes must be positive"
    for f, x, msg in (([], [1e-3], finite), ([5.0], [], finite), ([np.nan], [1e-3], finite),
                      ([5.0], [np.inf], finite), ([0.0, 5.0], [1e-3], positive),
                      ([5.0], [1e-3, 0.0], positive), ([-5.0], [1e-3], positive),
                      ([5.0], [-1e-3], positive)):  # fmt: skip
        with pytest.raises(ValueError, match="frequencies and amplitudes must") as info:
            sweep(params_n, f, x)
        assert str(info.value) == msg, (f, x)
    with pytest.raises(ValueError, match=r"^on_failure must be 'flag' or 'raise', got 'skip'$"):
        sweep(params_n, [5.0], [1e-3], on_failure="skip")


def test_frequencies_sorted_once_amplitudes_as_given(spied):
    """The map's frequencies are the given ones sorted ascending without repeats (the order of
    the continuation); the amplitudes keep their order; every point converged."""
    r, calls = spied
    assert r.frequencies_hz.tolist() == F.tolist()
    assert r.amplitudes_m.tolist() == X
    assert [c[0] for c in calls["split"]] == F.tolist()
    assert r.converged.all()
    assert r.converged.dtype == bool  # "met tol": a bool per point
    for counts in (r.cycles, r.steps, r.evaluations):  # counts: integers
        assert counts.dtype.kind == "i"
    assert r.status_counts() == {"ok": 12, "not-converged": 0, "failed": 0}
    assert (r.delta_F < r.tol).all()
    assert r.tol == 1e-7
    assert r.threads == 1  # a small map: serial
    assert r.seconds > 0


def test_every_point_is_the_single_point_steady_state(params_n, spied):
    """Each point against steady_state from rest (another start, the same periodic orbit):
    both meet tol = 1e-7, so K, φ_K, F_T0, Q agree far inside 1e-5."""
    r, _calls = spied
    eq = equilibrium(params_n)
    assert r.equilibrium.V2_m3 == eq.V2_m3
    for i, f in enumerate(F):
        for j, x in enumerate(X):
            ss = steady_state(params_n, f, x, samples_per_cycle=16)
            assert r.K[i, j] == pytest.approx(ss.K_N_m, rel=1e-6)
            assert r.phi_K[i, j] == pytest.approx(ss.phi_K_rad, abs=1e-6)
            assert r.F_T0[i, j] == pytest.approx(ss.F_T0_N, abs=1e-5 * ss.harmonics.amplitude[0])
            np.testing.assert_allclose(r.Q[i, j], ss.Q, rtol=1e-5)
            # p1's extremes: each is taken over its own integrator's steps (points of the
            # orbit; the single point's also over its samples), which miss the orbit's extreme
            # by up to 0.3 % at 5 Hz, 1 mm (seen): 1 % allowed (min and max swapped: 30 %)
            assert r.p1_min[i, j] == pytest.approx(ss.p1_min_pa, rel=1e-2)
            assert r.p1_max[i, j] == pytest.approx(ss.p1_max_pa, rel=1e-2)
            assert r.cycles[i, j] >= 1
            assert r.steps[i, j] > 20
            assert (r.evaluations[i, j] >= 0).all()
            assert r.evaluations[i, j].sum() > r.steps[i, j]


def test_each_frequency_starts_from_the_cubic_extrapolation(params_n, spied):
    """Frequency i is started from _predict over the previous min(i, 4) frequencies (cubic
    predictor) and their periodic states, which are the steady states' starts (V, q_i1, q_i2)
    at θ = 0 (to the solvers' tol in the scaling A_p X, A_p X ω: 1e-5 of it allowed); the first
    frequency starts from rest with the default first step; each later one with the steps the
    previous frequency proposed."""
    _r, calls = spied
    order = sweep_module.PREDICTOR_ORDER
    a_p = params_n.rubber.piston_area_m2
    starts = {}
    for i, f in enumerate(F):
        s = system(params_n, f)
        for j, x in enumerate(X):
            ss = steady_state(params_n, f, x, samples_per_cycle=8)
            y = np.array([ss.V1[0] - s.V1_bar_m3, ss.q_i1[0], ss.q_i2[0]])
            starts[i, j] = y, np.array([a_p * x, a_p * x * s.omega, a_p * x * s.omega])
    assert len(calls["predict"]) == len(F)
    for i, (f_prev, ys, f_next, out) in enumerate(calls["predict"]):
        assert f_next == F[i]
        assert f_prev.tolist() == F[max(i - order - 1, 0) : i].tolist()
        assert len(ys) == len(f_prev)
        for k, yk in enumerate(ys):  # the previous frequencies' periodic states
            i_k = i - len(ys) + k
            for j in range(len(X)):
                y, scale = starts[i_k, j]
                assert np.max(np.abs(yk[j] - y) / scale) < 1e-5, (i, k, j)
        _freq, guess, h, _parts = calls["split"][i]
        if i == 0:
            assert out is None
            assert guess is None
            assert h is None
            continue
        np.testing.assert_array_equal(guess, out)
        prev_parts = calls["split"][i - 1][3]
        h_prev = np.empty(len(X))
        for lanes, sol, _reason in prev_parts:
            h_prev[lanes] = sol.h_next
        np.testing.assert_array_equal(h, h_prev)


def test_range_warning_once_per_law_at_the_worst_point(params_a):
    """Code A leaves its track law's fitted flow range (23 lpm) at the high frequencies: one
    RangeWarning for the law, naming the point of the largest flow (found here from the single
    points' sampled flows) and the key."""
    f, x = [20.0, 26.0, 30.0], [0.5e-3, 1e-3]
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        sweep(params_a, f, x)
    range_w = [str(w.message) for w in rec if issubclass(w.category, RangeWarning)]
    flows = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RangeWarning)
        for fi in f:
            for xj in x:
                ss = steady_state(params_a, fi, xj, samples_per_cycle=256)
                flows[fi, xj] = np.abs(ss.q_i1).max()
    fw, xw = max(flows, key=flows.get)
    paths = [m for m in range_w if "path A1" in m]
    assert len(paths) == 1, range_w
    assert f"f = {fw:g} Hz, X = {xw * 1e3:g} mm" in paths[0]
    assert paths[0].endswith("(worst point of the sweep; track.paths.0.flow_range_lpm)")


def test_progress_bar_counts_the_points(params_n, monkeypatch):
    """progress=True: one bar over the map's points (total = frequencies × amplitudes, updated
    as each share's runs are done, closed at the end), labelled with the parameter set, off the
    screen after."""
    import tqdm

    bars = []

    class Bar:
        def __init__(self, **kw):
            self.kw, self.n, self.closed = kw, 0, False
            bars.append(self)

        def update(self, n):
            self.n += n

        def close(self):
            self.closed = True

    monkeypatch.setattr(tqdm, "tqdm", Bar)
    sweep(params_n, [6.0, 8.0, 6.0], [0.5e-3, 1e-3], progress=True)
    (bar,) = bars
    assert bar.kw == {"total": 4, "unit": "point", "desc": "sweep kim-singh-1993-N",
                      "leave": False}  # fmt: skip
    assert bar.n == 4
    assert bar.closed
    sweep(params_n, [6.0], [1e-3])
    assert len(bars) == 1  # progress off: no bar
    sweep(replace(params_n, name=None), [6.0], [1e-3], progress=True)
    assert bars[1].kw["desc"] == "sweep"  # an unnamed set


def test_options_reach_the_solver(params_n):
    """tol, rtol, max_cycles and equilibrium_method reach every point: the result holds the tol;
    a tighter rtol takes more steps per cycle (the step control's tolerance); one cycle is too
    few to converge; the 'exact' static state is the one used."""
    f, x = [8.0, 10.0], [0.5e-3]
    asked = []
    with pytest.MonkeyPatch.context() as mp:
        threads = sweep_module.sweep_threads
        mp.setattr(sweep_module, "sweep_threads", lambda *a: asked.append(a) or threads(*a))
        t0 = time.perf_counter()
        loose = sweep(params_n, f, x, tol=1e-5)
        wall = time.perf_counter() - t0
    # the thread rule sees the map's size and the backend that will run (numba by default)
    assert asked == [(None, 2, 1, kernel.default_backend())]
    assert 0 < loose.seconds <= wall  # the sweep's own wall time
    tight = sweep(params_n, f, x, rtol=1e-10)
    assert loose.tol == 1e-5
    assert loose.converged.all()
    assert (tight.steps > loose.steps).all()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        one = sweep(params_n, f, x, max_cycles=1)
    assert (one.cycles == 1).all()
    assert not one.converged.any()
    ex = sweep(params_n, [8.0], x, equilibrium_method="exact")
    assert ex.equilibrium.V2_m3 == equilibrium(params_n, "exact").V2_m3


def test_grids_are_float64_whatever_the_input(params_n):
    """Integer frequencies and float32 amplitudes: the result holds float64 SI values (the
    amplitude is float32's 1e-3, widened), and the points are those of float64 input."""
    r = sweep(params_n, np.array([8, 6]), np.array([1e-3], np.float32))
    assert r.frequencies_hz.dtype == np.float64
    assert r.frequencies_hz.tolist() == [6.0, 8.0]
    assert r.amplitudes_m.dtype == np.float64
    assert r.amplitudes_m[0] == float(np.float32(1e-3))
    ref = sweep(params_n, [6.0, 8.0], [float(np.float32(1e-3))])
    np.testing.assert_array_equal(r.K, ref.K)


def test_decoupler_column():
    """With a decoupler: X_d is the single point's plate amplitude (both converged to tol 1e-7:
    1e-5), and a column of the table."""
    p = load_params("kim-singh-1993-N-decoupler")
    r = sweep(p, [20.0], [1e-3])
    assert "gas_mean" not in r.outputs
    ss = steady_state(p, 20.0, 1e-3, samples_per_cycle=16)
    assert r.outputs["X_d"][0, 0] == pytest.approx(ss.values["X_d"], rel=1e-5)
    assert r.values["X_d"][0] == r.outputs["X_d"][0, 0]


def test_gas_model_columns_and_vapour_pressure():
    """With [upper_chamber.gas]: the sweep's gas_mean is the single point's mean free air, and
    the cavitation threshold is the gas section's vapour pressure (set here to 9 kPa)."""
    p = load_params("kim-singh-1993-N-gas")
    p = p.with_values({"upper_chamber.gas.vapour_pressure_kPa": 9.0})
    r = sweep(p, [20.0], [1e-3])
    assert r.vapour_pressure_pa == 9e3
    assert "X_d" not in r.outputs
    ss = steady_state(p, 20.0, 1e-3, samples_per_cycle=16)
    # both converged to tol 1e-7 on the same orbit: the mean air agrees to 1e-5
    assert r.outputs["gas_mean"][0, 0] == pytest.approx(ss.values["gas_mean"], rel=1e-5)
    assert r.values["gas_mean"][0] == r.outputs["gas_mean"][0, 0]
    assert r.outputs["gas_mean"].dtype == np.float64


def _watch_split(mp):
    """Record each call of the per-frequency solver: (f, guess, h, solver options, X)."""
    calls = []
    points = sweep_module.solve_points

    def spy(params, eq, frequency_hz, X, guess, h, on_failure, solver, **kw):
        calls.append((frequency_hz, None if guess is None else np.array(guess),
                      None if h is None else np.array(h), dict(solver), np.array(X)))  # fmt: skip
        return points(params, eq, frequency_hz, X, guess, h, on_failure, solver, **kw)

    mp.setattr(sweep_module, "solve_points", spy)
    return calls


def test_a_failed_point_restarts_from_rest_and_a_failed_frequency_is_skipped():
    """The stiff rubber (5 Hz, 2 mm leaves V2's domain; 20 Hz, 2 mm does not): the next
    frequency starts that lane from rest with the default first step 2π/256 (the others from
    their solutions); a first frequency with no result at all leaves the continuation empty,
    so the next one starts from rest, and the map keeps its other points."""
    stiff = load_params("kim-singh-1993-N").with_values({"rubber.stiffness_N_m": 6e5})
    with pytest.MonkeyPatch.context() as mp, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        calls = _watch_split(mp)
        r = sweep(stiff, [5.0, 20.0], [0.5e-3, 2e-3])
        (_f0, g0, h0, *_), (_f1, g1, h1, *_) = calls
        assert g0 is None
        assert h0 is None
        assert r.failed.tolist() == [[False, True], [False, False]]
        np.testing.assert_array_equal(g1[1], np.zeros(3))  # the failed lane: rest
        assert np.abs(g1[0]).max() > 0  # the good lane: its periodic state (extrapolated)
        assert h1[1] == 2 * np.pi / 256
        assert h1[0] != h1[1]
        calls.clear()
        r2 = sweep(stiff, [5.0, 20.0], [2e-3])
        assert r2.failed.tolist() == [[True], [False]]
        assert calls[1][1] is None  # nothing to continue from
        assert r2.status_counts() == {"ok": 1, "not-converged": 0, "failed": 1}
        assert r2.K[1, 0] == pytest.approx(r.K[1, 1], rel=1e-6)  # the same point, other start


def test_two_threads_deal_the_amplitudes_out(params_n):
    """With two threads, the amplitudes are dealt out in shares (here three amplitudes, a
    share each: up to ``SHARES_PER_THREAD`` shares a thread) and each share runs the whole
    continuation on the thread that took it (here in one compiled run of the three
    frequencies from rest: nothing failed, so no frequency is solved point by point); the
    result says two threads were used; the numbers are the serial ones."""
    f, x = [1.0, 3.0, 10.0], [0.3e-3, 0.5e-3, 1e-3]
    serial = sweep(params_n, f, x)
    assert serial.threads == 1  # a small map: serial by default
    runs = []
    march = sweep_module.march

    def spy(params, eq, freqs, X, i0, i1, ys, h, like, solver):
        runs.append((tuple(X), i0, i1, len(ys), h is None, dict(solver)))
        return march(params, eq, freqs, X, i0, i1, ys, h, like, solver)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sweep_module, "sweep_threads", lambda *a: 2)
        mp.setattr(sweep_module, "march", spy)
        calls = _watch_split(mp)
        r = sweep(params_n, f, x)
    assert r.threads == 2
    assert sorted(run[:5] for run in runs) == [((0.3e-3,), 0, 3, 0, True),
                                               ((0.5e-3,), 0, 3, 0, True),
                                               ((1e-3,), 0, 3, 0, True)]  # fmt: skip
    assert calls == []
    np.testing.assert_array_equal(r.K, serial.K)
    # on two threads the Newton iteration runs compiled (only it releases the GIL); Newton's
    # matrix is kept between cycles (Broyden) in a sweep; the caller's options as given
    for run in runs:
        assert run[5] == {"harmonics": 5, "tol": 1e-7, "rtol": 1e-8, "max_cycles": 60,
                          "backend": None, "reuse": True, "compiled": True}  # fmt: skip
    with pytest.MonkeyPatch.context() as mp:
        calls = _watch_split(mp)
        sweep(params_n, f[:1], x, harmonics=3, tol=1e-6, rtol=1e-9, max_cycles=40,
              backend="numba")  # fmt: skip
    assert calls[0][3] == {"harmonics": 3, "tol": 1e-6, "rtol": 1e-9, "max_cycles": 40,
                           "backend": "numba", "reuse": True, "compiled": False}  # fmt: skip
    assert len(calls) == 1  # one thread: all amplitudes in one call
