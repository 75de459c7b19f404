"""The components' parameter sections: one declaration gives the values, the checks, the fit
bounds and the docs (hydromount/components/section.py).

Known truth here is the declaration itself: each key's SI factor, bound and plausible range as
its module writes them, and the page docs/formats.md that must show exactly those.
"""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import pytest

from hydromount.components import sections
from hydromount.datasets import builtin_params
from hydromount.errors import InputError
from hydromount.identify.dynamic.names import POSITIVE_FLOOR, default_bounds, unit_of

DOCS = Path(__file__).resolve().parents[2] / "docs" / "formats.md"
#: A built-in set that has each section.
HOLDER = {"decoupler": "kim-singh-1993-N-decoupler", "upper_chamber.gas": "kim-singh-1993-N-gas"}
#: How far outside a plausible bound the test steps: 1e-6 of the bound (or 1e-9 absolute at a
#: bound of 0), far above the rounding of a value read from TOML (exact for these decimals).
STEP = 1e-6

CASES = [(sec, f) for sec in sections() for f in sec.fields]
CASE_IDS = [f"{sec.path}.{f.key}" for sec, f in CASES]


@pytest.mark.parametrize("sec", sections(), ids=lambda s: s.path)
def test_the_docs_show_the_declarations(sec):
    assert sec.markdown() in DOCS.read_text(encoding="utf-8")


@pytest.mark.parametrize("sec", sections(), ids=lambda s: s.path)
def test_values_carry_si_and_round_trip(sec):
    params = builtin_params(HOLDER[sec.path])
    values = params.section(sec.path)
    assert tuple(values.to_dict()) == sec.keys
    for f in sec.fields:
        assert getattr(values, f.si_name) == getattr(values, f.key) * f.si_factor
    assert pickle.loads(pickle.dumps(params)) == params  # workers receive parameter sets
    assert type(values).__module__.startswith("hydromount.components.")


@pytest.mark.parametrize(
    ("sec", "f"), CASES, ids=lambda c: getattr(c, "key", getattr(c, "path", ""))
)
def test_plausible_range_is_enforced_at_its_bounds(sec, f):
    params = builtin_params(HOLDER[sec.path])
    key = f"{sec.path}.{f.key}"
    lo, hi = f.plausible
    for bound in (lo, hi):
        if math.isfinite(bound) and (f.lo is None or bound > f.lo or not f.lo_open):
            assert params.with_values({key: bound}).get(key) == bound  # the bound itself holds
    outside = [hi * (1 + STEP) if hi else 1e-9] if math.isfinite(hi) else []
    if f.lo is None or lo > f.lo:  # below lo: refused as implausible, not by the file's bound
        outside.append(lo * (1 - STEP) if lo else -1e-9)
    for v in outside:
        with pytest.raises(InputError, match=r"is not plausible; expected") as info:
            params.with_values({key: v})
        assert info.value.key == key
        assert f.why in str(info.value)


@pytest.mark.parametrize(
    ("sec", "f"), CASES, ids=lambda c: getattr(c, "key", getattr(c, "path", ""))
)
def test_fit_bounds_and_units_are_the_declared_ones(sec, f):
    key = f"{sec.path}.{f.key}"
    expect = {"positive": (POSITIVE_FLOOR * 2.0, math.inf), "non-negative": (0.0, math.inf),
              "free": (-math.inf, math.inf)}[f.fit]  # fmt: skip
    assert default_bounds(key, 2.0) == expect
    assert unit_of(key) == (f.unit or "-")
