"""A result's views say what its file says: ``to_pandas()`` has the CSV's columns, in its order
and units, and every result's repr is one short line (issue 30).

Known truth: the CSV the result itself writes, read back as text (its header line) and by the
project's own reader, for each built-in set (their optional components add columns).
"""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest

from hydromount.datasets import builtin_params
from hydromount.simulate import steady_state, sweep

SETS = ("kim-singh-1993-N", "kim-singh-1993-N-decoupler", "kim-singh-1993-N-gas")
#: A repr is a line to read in a notebook (issue 30's limit).
MAX_REPR = 300


def _header(path) -> list[str]:
    line = next(ln for ln in path.read_text(encoding="utf-8").splitlines()
                if not ln.startswith("#"))  # fmt: skip
    return line.split(",")


@pytest.mark.parametrize("name", SETS)
def test_sweep_to_pandas_is_the_csv(name, tmp_path):
    params = builtin_params(name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # (range warnings of the 1 mm stroke: not this test's)
        res = sweep(params, [5.0, 15.0], [0.5e-3, 1.0e-3])
    path = res.to_csv(tmp_path / "s.csv")
    df = res.to_pandas()
    assert list(df.columns) == _header(path)
    back = pd.read_csv(path, comment="#")
    for col in df.columns:
        if col == "status":
            assert df[col].tolist() == back[col].tolist()
        else:  # the CSV holds 10 significant digits: its rounding, not a difference
            np.testing.assert_allclose(df[col], back[col], rtol=1e-9, atol=1e-12, err_msg=col)
    assert len(repr(res)) <= MAX_REPR, repr(res)


@pytest.mark.parametrize("name", SETS)
def test_steady_to_pandas_is_the_timehistory_csv(name, tmp_path):
    from hydromount.datasets.timehistory import write_timehistory

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ss = steady_state(builtin_params(name), 15.0, 0.5e-3)
    path = tmp_path / "t.csv"
    write_timehistory(path, ss.to_timehistory())
    assert list(ss.to_pandas().columns) == _header(path)
    assert len(repr(ss)) <= MAX_REPR, repr(ss)
    assert len(repr(builtin_params(name))) <= MAX_REPR
