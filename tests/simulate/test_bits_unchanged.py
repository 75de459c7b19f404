"""The four built-in sets compute, bit for bit, what they computed before the simulator's
components were made to own themselves (issue 26).

``tests/simulate/data/bits.npz`` was recorded by ``tests/simulate/bits.py`` on the code before
that change: sweep maps, steady cycles (every time-history column) and the linear K*(ω) of codes
N and A, the decoupler and the gas set.  The comparison is exact (``array_equal``, NaN equal to
NaN) where the environment is the one recorded in the file.  On another CPU or other builds of
numpy/numba the compiled code and LAPACK's solves may round differently, so there the check is
relative to 1e-9 of each array's largest magnitude: the periodic solver's tolerance (1e-9 on
the cycle's change, docs/simulate.md), the most a rounding difference can move a converged
orbit; a changed law or wiring moves the results by far more.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from bits import RECORD, environment, record

#: Relative to an array's largest magnitude, where the environment differs (module notes).
OTHER_ENVIRONMENT_RTOL = 1e-9


@pytest.fixture(scope="module")
def now():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the range warnings of the large strokes
        return record()


@pytest.fixture(scope="module")
def before():
    with np.load(RECORD) as data:
        return {k: data[k] for k in data.files}


def test_the_same_arrays_are_computed(now, before):
    recorded = set(before) - {"__environment__"}
    assert set(now) == recorded


def test_every_array_is_unchanged(now, before):
    exact = str(before["__environment__"]) == environment()
    changed = []
    for key, old in before.items():
        if key == "__environment__" or key not in now:
            continue
        new = now[key]
        if old.dtype.kind in "US":
            same = np.array_equal(new.astype(str), old)
        elif exact:
            same = new.shape == old.shape and np.array_equal(new, old, equal_nan=True)
        else:
            scale = np.nanmax(np.abs(old)) if old.size and np.isfinite(old).any() else 1.0
            same = new.shape == old.shape and np.allclose(
                new, old, rtol=0.0, atol=OTHER_ENVIRONMENT_RTOL * scale, equal_nan=True
            )
        if not same:
            changed.append(key)
    assert not changed, f"{len(changed)} arrays changed, e.g. {changed[:5]}"
