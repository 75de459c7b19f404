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
from hydromount.components.maxwell import fit_branches
from hydromount.datasets import builtin_params
from hydromount.errors import InputError
from hydromount.identify.dynamic.names import POSITIVE_FLOOR, default_bounds, unit_of
from hydromount.params import MountParams

DOCS = Path(__file__).resolve().parents[2] / "docs" / "formats.md"


def with_branches() -> MountParams:
    """Code N with a rubber table (1-50 Hz) and its Maxwell branches in ``[rubber]``."""
    d = builtin_params("kim-singh-1993-N").to_dict()
    f, k, b = [1.0, 10.0, 50.0], [2.0e5, 2.1e5, 2.2e5], [150.0, 150.0, 150.0]
    fit = fit_branches(f, k, b)
    d["rubber"].update(frequency_Hz=f, stiffness_N_m=k, damping_N_s_m=b,
                       maxwell_stiffness_N_m=list(fit.stiffness_N_m),
                       maxwell_time_s=list(fit.time_s))  # fmt: skip
    return MountParams.from_dict(d)


#: A set that has each section: a built-in one, or one made here.
HOLDER = {"decoupler": lambda: builtin_params("kim-singh-1993-N-decoupler"),
          "upper_chamber.gas": lambda: builtin_params("kim-singh-1993-N-gas"),
          "rubber.maxwell": with_branches}  # fmt: skip


def key_of(sec, f) -> str:
    """The dotted path of a key's (first) value in the file: in the table it is written in."""
    return f"{sec.table}.{f.key}" + (".0" if f.is_list else "")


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
    params = HOLDER[sec.path]()
    values = params.section(sec.path)
    assert tuple(values.to_dict()) == sec.keys
    for f in sec.fields:
        v = getattr(values, f.key)
        want = tuple(x * f.si_factor for x in v) if f.is_list else v * f.si_factor
        assert getattr(values, f.si_name) == want
    assert pickle.loads(pickle.dumps(params)) == params  # workers receive parameter sets
    assert type(values).__module__.startswith("hydromount.components.")


@pytest.mark.parametrize(
    ("sec", "f"), CASES, ids=lambda c: getattr(c, "key", getattr(c, "path", ""))
)
def test_plausible_range_is_enforced_at_its_bounds(sec, f):
    params = HOLDER[sec.path]()
    key = key_of(sec, f)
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
    key = key_of(sec, f)
    expect = {"positive": (POSITIVE_FLOOR * 2.0, math.inf), "non-negative": (0.0, math.inf),
              "free": (-math.inf, math.inf)}[f.fit]  # fmt: skip
    assert default_bounds(key, 2.0) == expect
    assert unit_of(key) == (f.unit or "-")
