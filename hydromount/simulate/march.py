"""A sweep's continuation over several frequencies in one compiled call.

Frequency by frequency, :func:`~hydromount.simulate.sweep` spends ~0.2 ms of Python around
each compiled call of the Newton iteration (packing the system, the tolerances, the outputs);
on two threads that Python runs under the GIL, one thread at a time.  :func:`march` packs the
inputs of a run of frequencies at once and hands them to one compiled loop
(:func:`.march_kernel.make_march`): the predictor, the Newton iteration of every frequency,
the continuation.  The numbers are those of the frequency-by-frequency path (the same
operations; ``tests/simulate/test_march.py``).  A frequency where a lane fails ends the run:
the sweep solves it the ordinary way (each point alone, from the predicted start, then from
rest, with the failure's reason), then marches on.  The map's inputs are packed once
(:func:`map_inputs`; each run slices its frequencies and lanes), and a run's solutions go into
the map's grids (:class:`Grids`) at once (:func:`record_run`); :func:`record` files one
frequency's solutions of the point-by-point path.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import kernel, periodic
from .model import system
from .solve import (
    declared_values,
    filter_quadratures,
    force_scale,
    frequency_solution,
    loss_angle,
    out_of_range,
    range_problems,
    stiffness,
)
from .steady import frequency_rtol
from .sweep_points import STATUS_FAILED, STATUS_NOT_CONVERGED, STATUS_OK

__all__ = [
    "HISTORY",
    "PREDICTOR_ORDER",
    "Grids",
    "MapInputs",
    "RunSolution",
    "Share",
    "keep_worst",
    "map_inputs",
    "march",
    "record",
    "record_run",
]

#: Order of the polynomial predictor in frequency (continuation from the previous frequencies).
PREDICTOR_ORDER = 3  # orders 1-5 nearly alike on the benchmark map: 3,648 / 3,607 / 3,674 /
# 3,757 / 3,920 weighted evaluations a point (docs/performance.md, fourth pass)
#: The periodic states the predictor extrapolates from.
HISTORY = PREDICTOR_ORDER + 1


class MapInputs(NamedTuple):
    """What the Newton iteration is given, packed once for a whole map: per frequency (the
    leading axis) the system, the tolerance, the states' scales and tolerances per amplitude,
    the step budget, the constants and ω (:func:`map_inputs`)."""

    systems: list
    rtol: np.ndarray  # (nf,)
    scale: np.ndarray  # (nf, na, S)
    atol_y: np.ndarray  # (nf, na, S)
    atol_f: np.ndarray  # (nf, na)
    budget: np.ndarray  # (nf,) int64
    max_steps: np.ndarray  # (nf,) int64
    c: np.ndarray  # (nf, NC)
    omega: np.ndarray  # (nf,) [rad/s]

    def share(self, lanes: np.ndarray) -> Share:
        """The inputs of some of the amplitudes (a share of the map's lanes)."""
        return Share(self, np.asarray(lanes, np.int64))


class Share(NamedTuple):
    """A map's packed inputs (:class:`MapInputs`) and the lanes one compiled run solves."""

    inputs: MapInputs
    lanes: np.ndarray


def map_inputs(params, eq, f, X, solver, like) -> MapInputs:
    """Pack the map's frequencies ``f`` [Hz] × amplitudes ``X`` [m] once (``like``: the system
    packed at another frequency), so that each share's runs only slice them."""
    X = np.ascontiguousarray(X, float)
    systems = [system(params, fi, eq, like=like) for fi in f]
    rtol = np.array([frequency_rtol(solver["rtol"], fi) for fi in f])
    got = [periodic.kernel_inputs(s, X, r, force_scale(s, X))
           for s, r in zip(systems, rtol, strict=True)]  # fmt: skip
    scale, atol_y, atol_f = (np.stack([g[k] for g in got]) for k in range(3))
    budget, max_steps = (np.array([g[k] for g in got], np.int64) for k in (3, 4))
    c = np.stack([s.c for s in systems])
    omega = np.array([s.omega for s in systems])
    return MapInputs(systems, rtol, scale, atol_y, atol_f, budget, max_steps, c, omega)


class RunSolution(NamedTuple):
    """A compiled run's solutions: the kernel's outputs of the run's frequencies (the leading
    axis of ``out``) for the amplitudes ``X`` [m]; :func:`record_run` files them."""

    systems: list
    X: np.ndarray
    out: periodic.PeriodicOut
    harmonics: int
    omega: np.ndarray  # (n,) the run's ω [rad/s], as handed to the kernel


def march(params, eq, f, X, i0, i1, ys, h, like, solver) -> tuple[int, RunSolution]:
    """Frequencies ``f[i0:i1]`` for the amplitudes ``X`` [m] in one compiled call.

    Parameters
    ----------
    params, eq
        The parameter set and its static state.
    f : numpy.ndarray
        The sweep's frequencies [Hz].
    X : numpy.ndarray, shape (L,)
        Amplitudes [m].
    i0, i1 : int
        The run of frequencies.
    ys : list of numpy.ndarray, shape (L, S)
        The periodic states of the frequencies before ``i0`` (the last ``len(ys)`` of them,
        oldest first; empty: start from rest).
    h : numpy.ndarray or None
        First steps per lane [rad] (None: 2π/256).
    like : System or Share
        The system packed at another frequency (:func:`~.model.system`), or the map's inputs
        packed once and the lanes ``X`` are of (:meth:`MapInputs.share`: nothing is packed).
    solver : dict
        ``harmonics``, ``tol``, ``rtol``, ``max_cycles``, ``backend``, ``reuse`` as for
        :func:`~.solve.solve_frequency`.

    Returns
    -------
    (int, RunSolution)
        The frequency where a lane failed (``i1`` if none did), and the solutions of the
        run's frequencies (those before it count).
    """
    M = int(solver["harmonics"])
    n = i1 - i0
    X = np.ascontiguousarray(X, float)
    L = len(X)
    if isinstance(like, Share):
        got, at = like.inputs, like.lanes
        run = slice(i0, i1)
        systems = got.systems[run]
        rtols, budget, max_steps = got.rtol[run], got.budget[run], got.max_steps[run]
        # (C-contiguous, as packed for a run alone: numba compiles the run once per layout,
        # and numpy's ``a[i:j][:, lanes]`` comes out in another for several lanes)
        scale, atol_y, atol_f = (np.ascontiguousarray(a[run][:, at])
                                 for a in (got.scale, got.atol_y, got.atol_f))  # fmt: skip
        c_run, omega = np.ascontiguousarray(got.c[run]), np.ascontiguousarray(got.omega[run])
    else:
        got = map_inputs(params, eq, f[i0:i1], X, solver, like)
        systems, rtols, budget, max_steps = got.systems, got.rtol, got.budget, got.max_steps
        scale, atol_y, atol_f, c_run, omega = got.scale, got.atol_y, got.atol_f, got.c, got.omega
    s0 = systems[0]
    lay = s0.layout
    S = lay.n_states
    nq = lay.quad_layout(M)["size"]
    out = periodic.PeriodicOut.empty((n,), L, S, nq, len(lay.signals))
    fail = np.zeros((n, L, 4))
    hist_f = np.zeros(HISTORY)
    hist_y = np.zeros((HISTORY, L, S))
    n_hist = len(ys)
    hist_f[:n_hist] = f[i0 - n_hist : i0]
    for k, y in enumerate(ys):
        hist_y[k] = y
    steps_h = np.full(L, kernel.FIRST_STEP) if h is None else np.array(h, float)
    fn = kernel.build(lay.key, solver["backend"] or kernel.default_backend()).march_for(s0.ic, M)
    ctrl, opts = periodic._settings(rtols, float(solver["tol"]), omega, M,
                                    int(solver["max_cycles"]), bool(solver["reuse"]), budget,
                                    max_steps)  # fmt: skip
    j, _n = fn(
        np.ascontiguousarray(f[i0:i1], float), (0, n, n_hist), (hist_f, hist_y, steps_h),
        (X, np.full((L, S, S), np.nan)), (scale, atol_y, atol_f, c_run, ctrl, opts),
        periodic._sens_rows(lay, M), s0.ic, periodic._outputs(out, fail),
    )  # fmt: skip
    return i0 + int(j), RunSolution(systems, X, out, M, omega)


class Grids(NamedTuple):
    """The map's result grids (nf, na, …) that the shares of amplitudes fill in."""

    K: np.ndarray
    phi: np.ndarray
    f0: np.ndarray
    Q: np.ndarray
    pmin: np.ndarray
    pmax: np.ndarray
    conv: np.ndarray
    cyc: np.ndarray
    dlt: np.ndarray
    steps: np.ndarray
    status: np.ndarray
    outputs: dict  # the components' declared amplitudes and means by name, (nf, na) each
    evals: np.ndarray


def record(params, g: Grids, i, lanes, parts, guess, h, ys, worst):
    """Frequency ``i``'s solutions (``parts``: [(lanes of the share, solution or None,
    reason)]) into the grids and ``worst``; returns the continuation's states and steps."""
    n = len(lanes)
    y_next = None if guess is None else np.array(guess, float)
    h_next = np.full(n, kernel.FIRST_STEP) if h is None else np.array(h, float)
    for sub, sol, reason in parts:
        at = lanes[sub]
        if sol is None:  # a failed point: no result; its lane keeps this start and step
            g.status[i, at] = f"{STATUS_FAILED}: {reason}"
            continue
        if y_next is None:  # (the state's size is the model's: from the solution)
            y_next = np.zeros((n, sol.y0.shape[1]))
        y_next[sub], h_next[sub] = sol.y0, sol.h_next
        _file(g, (i, at), sol.K, sol.phi_K, sol.coef[:, 0], sol.Q, sol.extremes, sol.converged,
              sol.cycles, sol.delta_F, sol.steps, sol.evaluations, sol.output_values)  # fmt: skip
        keep_worst(worst, range_problems(params, sol))
    if y_next is not None:  # (else every point failed: continue from the last)
        ys = [*ys[-(HISTORY - 1) :], y_next]
    return ys, h_next


def record_run(params, g: Grids, i0, lanes, run: RunSolution, n: int, ys, worst):
    """The first ``n`` frequencies of a compiled run (from ``i0``; every lane solved) into the
    grids and ``worst``, at once; returns the continuation's states and steps (as
    :func:`record` frequency by frequency: the same numbers)."""
    if n <= 0:
        raise ValueError("record_run files at least one frequency")
    out, X, M = run.out, run.X, run.harmonics
    lay = run.systems[0].layout
    coef, first, Q, energy = filter_quadratures(lay, out.quad[:n], X, run.omega[:n, None], M)
    f_hz = np.array([s.frequency_hz for s in run.systems[:n]])[:, None]
    _file(g, (slice(i0, i0 + n), lanes), stiffness(coef, X, M), loss_angle(coef, M),
          coef[..., 0], Q, out.extremes[:n], out.converged[:n], out.cycles[:n],
          out.delta_F[:n], out.steps[:n], out.evaluations[:n],
          lambda: declared_values(lay, first, energy, f_hz))  # fmt: skip
    for k in np.flatnonzero(out_of_range(params, out.extremes[:n]).any(axis=1)):
        sol = frequency_solution(run.systems[k], X, out.at(int(k)), M)
        keep_worst(worst, range_problems(params, sol))
    ys = [*ys, *(out.y0[k].copy() for k in range(n))][-HISTORY:]
    return ys, out.h_next[n - 1].copy()


def _file(g: Grids, at, K, phi, f0, Q, extremes, converged, cycles, delta, steps, evals,
          values) -> None:  # fmt: skip
    """Solutions into the grids at ``at`` (one frequency's lanes, or a run's frequencies ×
    lanes): ``values`` is a callable giving the declared outputs by name, asked only where the
    model has some."""
    g.K[at], g.phi[at], g.f0[at], g.Q[at] = K, phi, f0, Q
    g.pmin[at] = extremes[..., 0, kernel.EXT_P1MIN]
    g.pmax[at] = extremes[..., 0, kernel.EXT_P1MAX]
    g.conv[at], g.cyc[at] = converged, cycles
    g.dlt[at], g.steps[at] = delta, steps
    g.evals[at] = evals
    if g.outputs:
        for name, v in values().items():
            g.outputs[name][at] = v
    g.status[at] = np.where(converged, STATUS_OK, STATUS_NOT_CONVERGED)


def keep_worst(worst: dict, problems) -> None:
    """Keep in ``worst`` (key → (excess, message)) the largest excess of each key among
    ``problems`` ((key, excess, message), as :func:`~.solve.range_problems` gives)."""
    for key, excess, message in problems:
        if key not in worst or excess > worst[key][0]:
            worst[key] = (excess, message)
