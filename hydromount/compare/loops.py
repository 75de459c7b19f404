"""The F_T–x (Lissajous) loop: its area, the loss angle it implies, and the distance of two loops.

The loop area W = ∮ F_T dx is the energy the mount dissipates per cycle.  For a linear mount,
F_T = k x + b ẋ with x = X sin ωt, W = π b ω X² = π F̂_T1 X sin φ_K.  More generally, when x is
a pure sine only the first harmonic of F_T does work over a cycle (the others are orthogonal to
ẋ), so asin(W/(π F̂_T1 X)) equals φ_K for |φ_K| ≤ 90°; where the two disagree the harmonics of x
are doing work with the harmonics of F_T — a loop that the first harmonic does not describe.
"""

from __future__ import annotations

import numpy as np

__all__ = ["energy_loss_angle", "loop_area", "loop_shape_distance", "polyline_distance"]


def loop_area(x: np.ndarray, F: np.ndarray, cycles: int, step_rad: float = 0.0) -> float:
    """W = ∮ F dx per cycle by the trapezoidal rule over the closed sample path [J].

    Parameters
    ----------
    x : numpy.ndarray
        Displacement over whole cycles, in time order [m].
    F : numpy.ndarray
        Force at the same samples [N].
    cycles : int
        Number of whole cycles the samples cover [-].
    step_rad : float, optional
        h = ω Δt, the phase step of uniform samples; when given, the result is divided by
        sin(h)/h (below).  Default 0: no correction [rad].

    Notes
    -----
    The path is closed by a segment from the last sample back to the first (the samples cover
    whole cycles, so that segment is at most one sample step long).  For a pure spring the sum
    telescopes to exactly 0.  For a pure damper sampled N times per cycle the trapezoidal rule
    gives π F X · sin(h)/h with h = 2π/N, a relative error of h²/6 (7·10⁻⁵ at N = 300): the
    polygon through the samples of an ellipse encloses sin(h)/h of its area.  Only the first
    harmonic of F does work against a sinusoidal x, so dividing by sin(h)/h (``step_rad=h``)
    removes that bias for any F_T; it leaves O(h²) of the small work done with x's harmonics.

    Examples
    --------
    >>> psi = np.linspace(0, 2 * np.pi, 1000, endpoint=False)
    >>> round(loop_area(np.sin(psi), np.cos(psi), 1) / np.pi, 7)  # 1 - h²/6
    0.9999934
    >>> round(loop_area(np.sin(psi), np.cos(psi), 1, 2 * np.pi / 1000) / np.pi, 12)
    1.0
    """
    xn = np.roll(x, -1)
    Fn = np.roll(F, -1)
    area = float(np.sum(0.5 * (F + Fn) * (xn - x)) / cycles)
    return float(area * (step_rad / np.sin(step_rad) if step_rad > 0 else 1.0))


def energy_loss_angle(area_j: float, force_amplitude_n: float, amplitude_m: float) -> float:
    """The loss angle of the loop area, asin(W / (π F̂_T1 X)) [rad] (argument clipped to ±1)."""
    s = area_j / (np.pi * force_amplitude_n * amplitude_m)
    return float(np.arcsin(np.clip(s, -1.0, 1.0)))


def _segment_distance(points: np.ndarray, a: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Distance of points (P, 2) to segments a + s d, s in [0, 1], given per point: (P, K, 2)."""
    p = points[:, None, :] - a
    dd = np.einsum("pij,pij->pi", d, d)
    s = np.clip(np.einsum("pij,pij->pi", p, d) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    r = p - s[:, :, None] * d
    return np.sqrt(np.min(np.einsum("pij,pij->pi", r, r), axis=1))


def polyline_distance(points: np.ndarray, vertices: np.ndarray, neighbours: int = 16) -> np.ndarray:
    """Distance of each point to a closed polyline (through ``vertices`` and back to the first).

    Parameters
    ----------
    points : numpy.ndarray
        Shape (P, 2).
    vertices : numpy.ndarray
        Shape (S, 2), in path order; the path is closed.
    neighbours : int, optional
        Vertices nearest each point whose two segments are searched first, default 16.

    Returns
    -------
    numpy.ndarray
        Shape (P,), the Euclidean distance to the nearest point of the polyline.

    Notes
    -----
    Exact, not approximate: the nearest point of a segment of length ≤ L lies within L/2 of one
    of its ends, so when the ``neighbours``-th nearest vertex is farther than the distance found
    plus L/2, no other segment can be nearer; points where that does not hold are searched
    against every segment.

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> polyline_distance(np.array([[0.5, 0.2], [2.0, 0.5]]), square).round(12).tolist()
    [0.2, 1.0]
    """
    from scipy.spatial import cKDTree

    nxt = np.roll(vertices, -1, axis=0)
    seg = nxt - vertices
    half_max = 0.5 * float(np.max(np.hypot(seg[:, 0], seg[:, 1])))
    k = min(neighbours, len(vertices))
    dist_v, idx = cKDTree(vertices).query(points, k=k)
    dist_v, idx = dist_v.reshape(len(points), k), idx.reshape(len(points), k)
    cand = np.concatenate([idx, (idx - 1) % len(vertices)], axis=1)
    out = _segment_distance(points, vertices[cand], seg[cand])
    unsure = np.flatnonzero(dist_v[:, -1] < out + half_max) if k < len(vertices) else []
    for i in range(0, len(unsure), 128):
        chunk = unsure[i : i + 128]
        n = len(chunk)
        out[chunk] = _segment_distance(
            points[chunk],
            np.broadcast_to(vertices, (n, *vertices.shape)),
            np.broadcast_to(seg, (n, *seg.shape)),
        )
    return out


def loop_shape_distance(
    x_meas: np.ndarray,
    F_meas: np.ndarray,
    x_pred_loop: np.ndarray,
    F_pred_loop: np.ndarray,
    x_scale_m: float,
    F_scale_n: float,
    neighbours: int = 16,
) -> float:
    """Mean distance of the measured loop's points to the predicted loop, scaled [-].

    Parameters
    ----------
    x_meas, F_meas : numpy.ndarray
        Points of the measured loop (x about its own centre) [m], [N].
    x_pred_loop, F_pred_loop : numpy.ndarray
        The predicted loop as a closed polyline, in phase order [m], [N].
    x_scale_m : float
        The measured amplitude X [m].
    F_scale_n : float
        The measured half range (max F − min F)/2 [N].
    neighbours : int, optional
        Passed to :func:`polyline_distance` (a speed setting; the result is exact).

    Returns
    -------
    float
        mean over measured points of the distance to the predicted loop, with x in units of X
        and F in units of the half range: 0 for coincident loops; 0.1 means the loops sit a
        tenth of the half range (or of X) apart on average.
    """
    pts = np.column_stack([x_meas / x_scale_m, F_meas / F_scale_n])
    poly = np.column_stack([x_pred_loop / x_scale_m, F_pred_loop / F_scale_n])
    return float(np.mean(polyline_distance(pts, poly, neighbours)))
