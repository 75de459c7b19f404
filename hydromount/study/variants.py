"""Design variants over dotted names: a full factorial, and a seeded Latin hypercube."""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence

import numpy as np

__all__ = ["factorial", "latin_hypercube"]


def factorial(axes: Mapping[str, Sequence[float]]) -> list[dict[str, float]]:
    """Every combination of the axes' values, the first axis slowest; ``[{}]`` for no axes.

    >>> factorial({"a": [1, 2], "b": [10, 20]})
    [{'a': 1.0, 'b': 10.0}, {'a': 1.0, 'b': 20.0}, {'a': 2.0, 'b': 10.0}, {'a': 2.0, 'b': 20.0}]
    """
    names = list(axes)
    return [
        {n: float(v) for n, v in zip(names, combo, strict=True)}
        for combo in itertools.product(*(axes[n] for n in names))
    ]


def latin_hypercube(
    ranges: Mapping[str, tuple[float, float]], n: int, seed: int = 0
) -> list[dict[str, float]]:
    """``n`` samples of the box ``ranges``, one in each of the ``n`` equal strata of every name.

    Each name's range is cut into ``n`` equal intervals; each interval holds exactly one sample
    (at a uniformly random place in it), and the intervals are paired across names by
    independent random permutations (McKay, Beckman & Conover 1979).  The generator is numpy's
    PCG64 seeded with ``seed``, so a study file gives the same variants on every machine.

    >>> s = latin_hypercube({"a": (0.0, 1.0)}, 4, seed=1)
    >>> sorted(int(d["a"] * 4) for d in s)
    [0, 1, 2, 3]
    """
    rng = np.random.default_rng(seed)
    names = list(ranges)
    cols = {}
    for name in names:
        lo, hi = ranges[name]
        u = (rng.permutation(n) + rng.random(n)) / n
        cols[name] = lo + u * (hi - lo)
    return [{name: float(cols[name][i]) for name in names} for i in range(n)]
