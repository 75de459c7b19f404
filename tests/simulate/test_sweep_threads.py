"""A sweep split over two threads gives the serial numbers bit for bit (each amplitude's
integration is independent of the other lanes in its call), failed points included."""

import importlib
import warnings

import numpy as np
import pytest

from hydromount.datasets import load_params
from hydromount.errors import ConvergenceWarning, DomainError
from hydromount.simulate import sweep
from hydromount.simulate.sweep_points import (
    COMPILED_MIN_POINTS,
    compiled_pays,
    sweep_threads,
)

sweep_module = importlib.import_module("hydromount.simulate.sweep")
FIELDS = ("K", "phi_K", "F_T0", "Q", "p1_min", "p1_max", "cycles", "delta_F", "steps",
          "evaluations", "status", "converged")  # fmt: skip


def _same(a, b):
    for name in FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        if x.dtype == object:
            assert (x == y).all(), name
        else:  # identical, not close: the same operations on the same numbers
            assert np.array_equal(x, y, equal_nan=True), name


def test_two_threads_give_the_serial_map_bit_for_bit():
    """(Two threads also run the Newton iteration compiled, this small map on one thread runs
    it interpreted: the same source gives the same numbers both ways.)"""
    p = load_params("kim-singh-1993-N")
    f, X = [5.0, 12.0, 20.0, 35.0], [0.1e-3, 0.3e-3, 0.5e-3, 0.7e-3, 1e-3]
    one, two = sweep(p, f, X, threads=1), sweep(p, f, X, threads=2)
    assert (one.threads, two.threads) == (1, 2)
    _same(one, two)


def test_a_failed_point_is_flagged_on_its_thread_too():
    # the stiff rubber of tests/reliability/test_sweep_status.py: 5 Hz, 2 mm leaves V2 > 0
    stiff = load_params("kim-singh-1993-N").with_values({"rubber.stiffness_N_m": 6e5})
    f, X = [5.0, 10.0], [0.5e-3, 1e-3, 2e-3]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        one, two = sweep(stiff, f, X, threads=1), sweep(stiff, f, X, threads=2)
    assert str(two.status[0, 2]).startswith("failed: the lower chamber law (Eq. 16")
    _same(one, two)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        with pytest.raises(DomainError, match="V2 > 0 only"):
            sweep(stiff, f, X, threads=2, on_failure="raise")


def test_thread_count_rules(monkeypatch):
    monkeypatch.setenv("HYDROMOUNT_THREADS", "1")
    assert sweep_threads(None, 50, 10, "numba") == 1  # the switch that turns it off
    monkeypatch.setenv("HYDROMOUNT_THREADS", "2")
    assert sweep_threads(None, 2, 2, "numba") == 2  # asked for: also a small map
    assert sweep_threads(None, 50, 10, "python") == 1  # interpreted: no GIL released
    assert sweep_threads(4, 50, 3, "numba") == 3  # never more than the amplitudes
    monkeypatch.setenv("HYDROMOUNT_THREADS", "two")
    with pytest.raises(ValueError, match="HYDROMOUNT_THREADS"):
        sweep_threads(None, 50, 10, "numba")
    monkeypatch.delenv("HYDROMOUNT_THREADS")
    assert sweep_threads(None, COMPILED_MIN_POINTS // 10 - 1, 10, "numba") == 1  # small: serial
    assert not compiled_pays(1, COMPILED_MIN_POINTS // 10 - 1, 10)  # ... and interpreted
    assert compiled_pays(1, COMPILED_MIN_POINTS // 10, 10)  # a big map: compiled
    assert compiled_pays(2, 2, 2)  # two threads: compiled (it releases the GIL)
    monkeypatch.setattr("os.cpu_count", lambda: 2)
    assert sweep_threads(None, 50, 10, "numba") == 2
    monkeypatch.setattr("os.cpu_count", lambda: 1)
    assert sweep_threads(None, 50, 10, "numba") == 1


def test_shares_are_dealt_largest_amplitudes_first():
    """One share of every amplitude on one thread; with two, up to SHARES_PER_THREAD shares
    a thread, each amplitude in exactly one, the largest amplitudes first (they cost the
    most, so the shares taken last are the cheap ones)."""
    deal = sweep_module._deal
    X = np.linspace(0.1e-3, 1e-3, 10)
    assert [s.tolist() for s in deal(X, 1)] == [list(range(10))]
    shares = deal(X, 2)
    assert len(shares) == min(10, 2 * sweep_module.SHARES_PER_THREAD)
    assert sorted(np.concatenate(shares).tolist()) == list(range(10))
    assert shares[0].tolist() == [9]  # the largest amplitude first
    many = deal(np.linspace(0.1e-3, 2e-3, 25)[::-1], 2)  # (the input's order does not matter)
    assert len(many) == 2 * sweep_module.SHARES_PER_THREAD
    assert sorted(np.concatenate(many).tolist()) == list(range(25))
    assert 0 in many[0]
    assert {len(s) for s in many} == {2, 3}


def test_a_thread_that_is_held_up_takes_fewer_shares(params_n, monkeypatch):
    """The threads take the shares in turn: while the worker thread is held up in its first
    share (as on a core another job shares), the calling thread takes the other three; the
    map is the serial one bit for bit."""
    import threading

    march = sweep_module.march
    taken = {"main": 0, "worker": 0}
    released, started = threading.Event(), threading.Event()

    def spy(params, eq, freqs, X, i0, i1, ys, h, like, solver):
        main = threading.current_thread() is threading.main_thread()
        if i0 == 0:
            taken["main" if main else "worker"] += 1
        if not main:
            started.set()
            assert released.wait(60), "the calling thread never took the other shares"
        else:  # (the worker has its share before the calling thread goes on)
            assert started.wait(60), "the worker thread never took a share"
        out = march(params, eq, freqs, X, i0, i1, ys, h, like, solver)
        if main and taken["main"] == 3 and i1 == len(freqs):
            released.set()
        return out

    f, X = [10.0, 20.0], [0.2e-3, 0.4e-3, 0.6e-3, 0.8e-3]
    serial = sweep(params_n, f, X, threads=1)
    monkeypatch.setattr(sweep_module, "march", spy)
    two = sweep(params_n, f, X, threads=2)
    assert taken == {"main": 3, "worker": 1}
    _same(serial, two)


def test_shares_of_one_and_of_several_amplitudes_share_one_compile(params_n):
    """The runs of a share of one amplitude and of several are handed to the compiled
    continuation in the same array layouts, so that it is compiled once (a second layout cost
    a second ~7 s compile, once per machine)."""
    from hydromount.simulate import kernel
    from hydromount.simulate.model import system

    sweep(params_n, [20.0, 30.0], np.linspace(0.1e-3, 1e-3, 11), threads=2)  # shares of 1, 2
    sweep(params_n, [20.0, 30.0], [0.5e-3], threads=2)
    s = system(params_n, 20.0)
    march = kernel.build(s.layout.key, "numba").march_for(s.ic, 5)
    assert len(march.overloads) == 1, list(march.overloads)
