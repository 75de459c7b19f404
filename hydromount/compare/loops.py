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


def _segment_distance(points: np.ndarray, cand: np.ndarray, verts: np.ndarray, seg: np.ndarray):
    """Distance of points (P, 2) to their candidate segments ``cand`` (P, K): min over K.

    Segment i runs from ``verts[i]`` to ``verts[i] + seg[i]``; plain component arithmetic
    (no (P, K, 2) temporaries, no einsum).
    """
    px = points[:, :1] - verts[cand, 0]
    py = points[:, 1:] - verts[cand, 1]
    dx, dy = seg[cand, 0], seg[cand, 1]
    dd = dx * dx + dy * dy
    s = np.clip((px * dx + py * dy) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    px -= s * dx
    py -= s * dy
    return np.sqrt(np.min(px * px + py * py, axis=1))


def _subdivided(vertices: np.ndarray) -> np.ndarray:
    """The same closed polyline with its long segments cut into pieces no longer than the median.

    The point set is unchanged, so distances to it are too; but the search below certifies a
    point with a bound of half the longest segment, which a few long segments (where the loop
    moves fast between samples) would otherwise make loose for most points.
    """
    seg = np.roll(vertices, -1, axis=0) - vertices
    length = np.hypot(seg[:, 0], seg[:, 1])
    cap = float(np.median(length))
    if not cap > 0:
        cap = float(np.max(length)) or 1.0
    pieces = np.maximum(1, np.ceil(length / cap).astype(int))
    if np.all(pieces == 1):
        return vertices
    owner = np.repeat(np.arange(len(vertices)), pieces)
    start = np.cumsum(pieces) - pieces
    frac = (np.arange(len(owner)) - start[owner]) / pieces[owner]
    return vertices[owner] + frac[:, None] * seg[owner]


def polyline_distance(points: np.ndarray, vertices: np.ndarray, neighbours: int = 4) -> np.ndarray:
    """Distance of each point to a closed polyline (through ``vertices`` and back to the first).

    Parameters
    ----------
    points : numpy.ndarray
        Shape (P, 2).
    vertices : numpy.ndarray
        Shape (S, 2), in path order; the path is closed.
    neighbours : int, optional
        Vertices nearest each point whose two segments are searched first, default 4
        (the fastest of 2, 4, 8 on a 1M-point loop; the result does not depend on it).

    Returns
    -------
    numpy.ndarray
        Shape (P,), the Euclidean distance to the nearest point of the polyline.

    Notes
    -----
    Exact, not approximate: the nearest point of a segment of length ≤ L lies within L/2 of one
    of its ends, so when the k-th nearest vertex (KD-tree) is farther than the distance found
    plus L/2, no other segment can be nearer.  Long segments are first cut into pieces no longer
    than the median (the same polyline), so that L is small; the points that the bound does not
    yet certify are searched again with 4 k vertices, and so on up to every vertex.  Memory and
    time are O(P k) in chunks, never O(P S).

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> polyline_distance(np.array([[0.5, 0.2], [2.0, 0.5]]), square).round(12).tolist()
    [0.2, 1.0]
    """
    from scipy.spatial import cKDTree

    verts = _subdivided(np.asarray(vertices, dtype=float))
    seg = np.roll(verts, -1, axis=0) - verts
    half_max = 0.5 * float(np.max(np.hypot(seg[:, 0], seg[:, 1])))
    tree = cKDTree(verts)
    n_v = len(verts)
    out = np.empty(len(points))
    todo = np.arange(len(points))
    k = min(neighbours, n_v)
    while todo.size:
        chunk = max(1, _CHUNK_PAIRS // (2 * k))
        left = []
        for i in range(0, len(todo), chunk):
            sel = todo[i : i + chunk]
            dist_v, idx = tree.query(points[sel], k=k)
            dist_v, idx = dist_v.reshape(len(sel), k), idx.reshape(len(sel), k)
            cand = np.concatenate([idx, (idx - 1) % n_v], axis=1)
            d = _segment_distance(points[sel], cand, verts, seg)
            out[sel] = d
            if k < n_v:
                left.append(sel[dist_v[:, -1] < d + half_max])
        todo = np.concatenate(left) if left else np.empty(0, dtype=int)
        k = min(4 * k, n_v)
    return out


_CHUNK_PAIRS = 1 << 21  # (point, segment) pairs per chunk: ~100 MB of temporaries


def loop_shape_distance(
    x_meas: np.ndarray,
    F_meas: np.ndarray,
    x_pred_loop: np.ndarray,
    F_pred_loop: np.ndarray,
    x_scale_m: float,
    F_scale_n: float,
    neighbours: int = 4,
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
