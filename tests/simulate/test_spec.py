"""The model specification: the base model unchanged, the layout by name, every component's
Jacobian against central differences."""

from pathlib import Path

import numpy as np
import pytest

from hydromount.components.spec import N_ROWS_EXTRA, R_F, R_P1, R_P2, R_V1, R_V2
from hydromount.datasets import load_params
from hydromount.simulate import sweep
from hydromount.simulate.assemble import layout
from hydromount.simulate.model import evaluate, system

DATA = Path(__file__).resolve().parents[1] / "data"
#: A subset of the benchmark map: 8 frequencies × 3 amplitudes (the whole map is the benchmark's).
F_SUB = np.array([1.0, 8.0, 15.0, 22.0, 29.0, 36.0, 43.0, 50.0])
A_SUB = np.array([0.1, 0.5, 1.0])


def _rows(name):
    ref = np.loadtxt(DATA / name, delimiter=",", skiprows=2)
    keep = np.isin(ref[:, 0], F_SUB) & np.any(np.isclose(ref[:, 1][:, None], A_SUB), axis=1)
    return ref[keep]


@pytest.mark.slow
def test_base_model_unchanged_at_tight_tolerance(params_n):
    """At rtol = 1e-11 both integrators are far below 1e-6 of the truth, so the rewritten model
    must give today's K within 1e-6 and φ_K within 1e-4° (the issue's criterion)."""
    ref = _rows("base-map-N-tight.csv")
    r = sweep(params_n, F_SUB, A_SUB * 1e-3, rtol=1e-11, tol=1e-10, max_cycles=200)
    np.testing.assert_allclose(r.values["K"] * 1e-3, ref[:, 2], rtol=1e-6)
    np.testing.assert_allclose(np.degrees(r.values["phi_K"]), ref[:, 3], atol=1e-4)
    np.testing.assert_allclose(r.values["F_T0"], ref[:, 4], atol=1e-6 * ref[:, 2].max())
    np.testing.assert_allclose(r.values["Q_i1"] * 1e4, ref[:, 5], rtol=1e-6)


def test_default_map_against_tight_reference(params_n):
    """At the default tolerances the map stays within the benchmark's accuracy targets
    (1e-5 in K, 0.005° in φ_K) of today's tight map."""
    ref = _rows("base-map-N-tight.csv")
    r = sweep(params_n, F_SUB, A_SUB * 1e-3)
    np.testing.assert_allclose(r.values["K"] * 1e-3, ref[:, 2], rtol=1e-5)
    np.testing.assert_allclose(np.degrees(r.values["phi_K"]), ref[:, 3], atol=5e-3)


def test_layout_names_the_slots(params_n):
    lay = layout(params_n)
    assert lay.state_names == ("V", "q_i1", "q_i2")
    assert lay.components == ("track", "chambers", "rubber")
    assert lay.signals == ("q_i1", "q_i2")
    assert lay.losses == ("track", "rubber")
    dec = layout(load_params("kim-singh-1993-N-decoupler"))
    assert dec.state_names == ("V", "q_i1", "q_i2", "x_d", "v_d")
    assert dec.slot("x_d") == 3
    assert dec.key != lay.key  # compiled apart
    with pytest.raises(KeyError, match=r"no state 'n'.*V, q_i1"):
        lay.slot("n")


def _fd_jacobian(s, y, x, xd, h):
    """Central differences of f and of the scratch rows (F_T, p1, p2, V1, V2)."""
    S = s.n_states

    def full(yy, xx, vv):
        ev = evaluate(s, yy, xx, vv)
        assert ev.status == 0
        return np.concatenate([ev.f, [ev.F_T, ev.p1, ev.p2, ev.V1, ev.V2]])

    cols = []
    for k in range(S + 2):
        dy, dx, dv = np.zeros(S), 0.0, 0.0
        if k < S:
            dy[k] = h[k]
        elif k == S:
            dx = h[k]
        else:
            dv = h[k]
        cols.append((full(y + dy, x + dx, xd + dv) - full(y - dy, x - dx, xd - dv)) / (2 * h[k]))
    return np.column_stack(cols)


def _random_states(s, rng, n, X=0.5e-3, decoupler_range=None):
    sc = s.scales(X)[0]
    out = []
    while len(out) < n:
        y = rng.uniform(-1, 1, s.n_states) * sc * 0.5
        if decoupler_range is not None:
            y[s.layout.slot("x_d")] = rng.uniform(*decoupler_range)
        x = rng.uniform(-X, X)
        out.append((y, x, rng.uniform(-1, 1) * X * s.omega))
    return out


CASES = {
    "base": ("kim-singh-1993-N", None, None),
    "trapped-air": ("kim-singh-1993-N", None, "air"),
    "power-law": ("kim-singh-1993-N", "power", None),
    "linear-quadratic": ("kim-singh-1993-N", "linear-quadratic", None),
    "decoupler-in-gap": ("kim-singh-1993-N-decoupler", None, (-0.4e-3, 0.4e-3)),
    "decoupler-on-stop": ("kim-singh-1993-N-decoupler", None, (0.6e-3, 0.9e-3)),
}


@pytest.mark.parametrize("case", list(CASES))
def test_jacobian_against_central_differences(case):
    """J = ∂f/∂(y, x, ẋ) and the rows of F_T, p1, p2, V1, V2 of every component, at random
    states away from the law's kinks, to 1e-6 of each row's size (central differences with
    steps of 1e-6 of the states' scales are exact to O(h²) ~ 1e-12 there, far below that)."""
    from dataclasses import replace

    name, law, where = CASES[case]
    params = load_params(name)
    if law == "power":
        params = replace(params, track=tuple(
            replace(t, law="power", k_kPa_per_lpm_n=t.k_kPa_per_lpm2, exponent=1.75)
            for t in params.track))  # fmt: skip
    elif law == "linear-quadratic":
        params = replace(params, track=tuple(
            replace(t, law="linear-quadratic", linear_kPa_per_lpm=0.3) for t in params.track
        ))  # fmt: skip
    s = system(params, 17.0)
    rng = np.random.default_rng(8)
    S = s.n_states
    dec = where if isinstance(where, tuple) else None
    for y, x, xd in _random_states(s, rng, 5, decoupler_range=dec):
        if where == "air":  # V1 < 0: the trapped-air branch of Eq. (26b)
            y[0] = -s.V1_bar_m3 - 2e-8 + s.piston_area_m2 * x
        ev = evaluate(s, y, x, xd, jacobian=True)
        assert ev.status == 0
        if where == "air":
            assert ev.V1 < 0
        sc = s.scales(0.5e-3)[0]
        h = 1e-6 * np.concatenate([sc, [0.5e-3, 0.5e-3 * s.omega]])
        if where == "air":
            h[0] = 1e-12  # stay on the branch (|V1| = 2e-8 m^3)
        fd = _fd_jacobian(s, y, x, xd, h)
        rows = np.concatenate([np.arange(S), S + np.array([R_F, R_P1, R_P2, R_V1, R_V2])])
        Jm = ev.J[rows]
        assert Jm.shape == (S + N_ROWS_EXTRA, S + 2)
        cols = np.concatenate([sc, [0.5e-3, 0.5e-3 * s.omega]])  # each column in its scale
        for r in range(len(rows)):
            size = np.abs(Jm[r] * cols).max()
            np.testing.assert_allclose(fd[r] * cols, Jm[r] * cols, rtol=0, atol=1e-6 * size,
                                       err_msg=f"{case}: row {r}")  # fmt: skip
