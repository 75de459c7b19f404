"""The loop-shape distance's nearest-segment search against a brute-force computation."""

import numpy as np
from numpy.testing import assert_allclose

from hydromount.compare.loops import polyline_distance


def _brute(points, vertices):
    a = vertices
    d = np.roll(vertices, -1, axis=0) - a
    p = points[:, None, :] - a[None]
    dd = np.einsum("kj,kj->k", d, d)
    s = np.clip(np.einsum("pkj,kj->pk", p, d) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    r = p - s[:, :, None] * d[None]
    return np.sqrt(np.min(np.einsum("pkj,pkj->pk", r, r), axis=1))


def test_matches_brute_force_on_an_unevenly_sampled_noisy_loop():
    rng = np.random.default_rng(7)
    # a loop sampled densely on one side and with a few long segments on the other (where a
    # fast-moving loop has few samples), plus points near it, far from it and outliers
    psi = np.sort(np.concatenate([rng.uniform(0, 1.0, 300), rng.uniform(1.0, 2 * np.pi, 12)]))
    vertices = np.column_stack([np.sin(psi), np.cos(psi) + 0.3 * np.sin(2 * psi)])
    phi = rng.uniform(0, 2 * np.pi, 3000)
    near = np.column_stack([np.sin(phi), np.cos(phi) + 0.3 * np.sin(2 * phi)])
    points = np.concatenate(
        [near + 0.02 * rng.standard_normal(near.shape), rng.uniform(-3, 3, (300, 2))]
    )
    # exact up to rounding: both compute the same point-to-segment formula
    assert_allclose(
        polyline_distance(points, vertices), _brute(points, vertices), rtol=1e-12, atol=1e-15
    )
    assert_allclose(
        polyline_distance(points, vertices, neighbours=2),
        _brute(points, vertices),
        rtol=1e-12,
        atol=1e-15,
    )
