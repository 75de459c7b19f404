"""Loop areas, loss angles and loop distances against closed forms.

An ellipse x = a sin ψ, F = b sin(ψ + φ) encloses π a b sin φ; the polygon through N samples
equally spaced in ψ is the affine image of a regular N-gon, so it encloses exactly
π a b sin φ · sin(h)/h with h = 2π/N.  Distances to a polyline are checked against a brute
force over every segment, and on concentric circles against their radii.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.compare.loops import (
    energy_loss_angle,
    loop_area,
    loop_shape_distance,
    polyline_distance,
)


def _ellipse(n, cycles=1, a=0.5e-3, b=300.0, phi=0.6, start=0.3):
    psi = start + 2 * np.pi * np.arange(n * cycles) / n
    return a * np.sin(psi), b * np.sin(psi + phi)


@pytest.mark.parametrize("cycles", [1, 3])
def test_ellipse_area_is_pi_a_b_sin_phi(cycles):
    """W = π a b sin φ once the polygon factor is removed; the raw polygon is that times
    sin(h)/h exactly (a regular N-gon's area, affinely mapped); both per cycle (1e-12:
    rounding of N terms)."""
    n, a, b, phi = 37, 0.5e-3, 300.0, 0.6
    h = 2 * np.pi / n
    x, F = _ellipse(n, cycles, a, b, phi)
    exact = np.pi * a * b * np.sin(phi)
    assert_allclose(loop_area(x, F, cycles, h), exact, rtol=1e-12)
    assert_allclose(loop_area(x, F, cycles), exact * np.sin(h) / h, rtol=1e-12)
    assert_allclose(loop_area(x, F, cycles, 0.0), exact * np.sin(h) / h, rtol=1e-12)


def test_area_sign_follows_the_direction_of_the_loop():
    """F leading x (φ > 0, a damper) dissipates: W > 0; lagging (φ < 0): W < 0, the same
    magnitude (time reversed)."""
    n = 64
    h = 2 * np.pi / n
    x, F = _ellipse(n, phi=-0.6)
    assert_allclose(loop_area(x, F, 1, h), -np.pi * 0.5e-3 * 300.0 * np.sin(0.6), rtol=1e-12)


def test_area_of_a_spring_is_zero_and_closes_over_the_last_segment():
    """F = k x: the closed trapezoid sum telescopes to 0; without the closing segment from the
    last sample to the first it would be −½ (F_last + F_0)(x_0 − x_last) ≠ 0 here."""
    x, _ = _ellipse(40)
    assert abs(loop_area(x, 600e3 * x, 1, 2 * np.pi / 40)) < 1e-15
    xd, Fd = _ellipse(40, phi=np.pi / 2)
    closing = 0.5 * (Fd[-1] + Fd[0]) * (xd[0] - xd[-1])
    assert abs(closing) > 1e-3 * abs(loop_area(xd, Fd, 1))  # the closing segment matters


def test_energy_loss_angle_inverts_the_area():
    """asin(W/(π F̂ X)) returns φ for an ellipse's area; beyond ±1 it is clipped to ±90°."""
    a, b = 0.5e-3, 300.0
    for phi in (-1.2, -0.3, 0.0, 0.4, 1.5):
        w = np.pi * a * b * np.sin(phi)
        assert_allclose(energy_loss_angle(w, b, a), phi, atol=1e-12)
    assert energy_loss_angle(1.5 * np.pi * a * b, b, a) == pytest.approx(np.pi / 2, abs=1e-15)
    assert energy_loss_angle(-2.0 * np.pi * a * b, b, a) == pytest.approx(-np.pi / 2, abs=1e-15)


def _brute(points, vertices):
    """Distance to the nearest point of each segment, over every segment (no search)."""
    best = np.full(len(points), np.inf)
    for i in range(len(vertices)):
        a, b = vertices[i], vertices[(i + 1) % len(vertices)]
        d = b - a
        dd = float(d @ d)
        s = np.zeros(len(points)) if dd == 0 else np.clip((points - a) @ d / dd, 0.0, 1.0)
        best = np.minimum(best, np.hypot(*(points - a - s[:, None] * d).T))
    return best


def test_distance_to_a_polyline_with_repeated_and_tiny_vertices():
    """A loop of scale 1e-3 (segments ≪ 1) whose vertices are each written three times (zero-
    length segments; the median segment is 0): the same distances as the brute force, no
    division by zero (1e-12: the same formula in another order)."""
    rng = np.random.default_rng(11)
    psi = np.sort(rng.uniform(0, 2 * np.pi, 60))
    loop = 1e-3 * np.column_stack([np.cos(psi), np.sin(psi) + 0.2 * np.sin(2 * psi)])
    verts = np.repeat(loop, 3, axis=0)
    pts = 1.5e-3 * rng.uniform(-1, 1, (400, 2))
    assert_allclose(polyline_distance(pts, verts), _brute(pts, loop), rtol=1e-12, atol=1e-18)
    assert_allclose(polyline_distance(pts, loop, 1), _brute(pts, loop), rtol=1e-12, atol=1e-18)


def test_distance_to_a_single_point_and_to_a_triangle():
    """Every vertex the same: the distance to that point.  A triangle (3 vertices, fewer than
    the 4 neighbours searched): the distance to its edges, (0.5, −1) being 1 below the base."""
    pts = np.array([[3.0, 4.0], [0.0, 0.0]])
    assert_allclose(polyline_distance(pts, np.zeros((5, 2))), [5.0, 0.0], atol=1e-15)
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    q = np.array([[0.5, -1.0], [0.5, 0.5], [-1.0, 2.0], [0.2, 0.2]])
    want = [1.0, 0.0, np.sqrt(2.0), 0.2]
    assert_allclose(polyline_distance(q, tri), want, rtol=1e-12, atol=1e-15)


def test_distance_to_a_loop_with_one_long_segment():
    """A dense arc closed by one long chord (the search's bound then rests on subdivided
    pieces): points near the chord's middle are found at their distance to the chord."""
    psi = np.linspace(0.0, np.pi, 400)
    arc = np.column_stack([np.cos(psi), np.sin(psi)])  # closed by the chord y = 0
    pts = np.column_stack([np.linspace(-0.5, 0.5, 21), np.full(21, -0.1)])
    assert_allclose(polyline_distance(pts, arc), 0.1, rtol=1e-12)
    assert_allclose(polyline_distance(pts, arc), _brute(pts, arc), rtol=1e-12)


def test_loop_shape_distance_of_concentric_scaled_ellipses():
    """Measured x = X cos ψ, F = S sin ψ; predicted the same ×1.1: in units of X and S both
    are circles, radii 1 and 1.1, so every measured point is 0.1 from the predicted loop
    (its 4000-gon lies within 1.1 (1 − cos(h/2)) = 3e-7 of the circle)."""
    X, S = 0.5e-3, 250.0
    psi = np.linspace(0, 2 * np.pi, 300, endpoint=False) + 0.1
    pred = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    d = loop_shape_distance(
        X * np.cos(psi), S * np.sin(psi), 1.1 * X * np.cos(pred), 1.1 * S * np.sin(pred), X, S
    )
    assert_allclose(d, 0.1, atol=1e-6)
    # the same loops, scaled in F only: the result is in units of the given scales
    d2 = loop_shape_distance(
        X * np.cos(psi), S * np.sin(psi), X * np.cos(pred), 1.2 * S * np.sin(pred), X, 2 * S
    )
    # in units (X, 2S): measured (cos, ½ sin), predicted (cos, 0.6 sin): at ψ = π/2 the gap
    # is 0.1; the mean over the ellipse is below that and above 0
    assert 0.0 < d2 < 0.1
    assert_allclose(
        d2,
        np.mean(
            _brute(
                np.column_stack([np.cos(psi), 0.5 * np.sin(psi)]),
                np.column_stack([np.cos(pred[::10]), 0.6 * np.sin(pred[::10])]),
            )
        ),
        atol=1e-4,  # 400 vs 4000 vertices: chords sag by < 0.6 (1 − cos(π/400)) = 2e-5
    )


def test_distance_to_random_tangled_polylines_with_few_neighbours():
    """Random closed polylines of 3–8 vertices (self-intersecting, hairpins) and points
    around them, searched with 1, 2 and 3 neighbours: the certified search is exact (against
    the brute force, 1e-12) however few vertices it starts from — the candidate segments are
    the two at each nearest vertex, before and after it."""
    rng = np.random.default_rng(2026)
    for _ in range(30):
        verts = rng.uniform(-1, 1, (int(rng.integers(3, 9)), 2))
        pts = rng.uniform(-1.5, 1.5, (60, 2))
        want = _brute(pts, verts)
        for k in (1, 2, 3):
            assert_allclose(polyline_distance(pts, verts, k), want, rtol=1e-12, atol=1e-15)


def test_distance_with_integer_coordinates():
    """A unit square and points given as integers (a list and an int array): the same
    distances as in floats (1 from (2, 0) and (0, −1); 0 at a vertex and on an edge)."""
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]])
    pts = np.array([[2, 0], [0, -1], [1, 1], [0, 0]])
    assert_allclose(polyline_distance(pts, square), [1.0, 1.0, 0.0, 0.0], atol=1e-15)
    assert_allclose(polyline_distance(pts, square.tolist()), [1.0, 1.0, 0.0, 0.0], atol=1e-15)
