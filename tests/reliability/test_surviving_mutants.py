"""The checks the tests missed (issue 31's surviving mutants outside simulate/ and params):
each a test against a known truth, at the boundary where a one-line bug would show.

- a sweep file's |K| and φ_K range checks (a φ_K of 400° was accepted with the check broken);
- a gauge mark on a time history's p1 column (``p1 [kPa(g)]``);
- a repeated time in a time history;
- ``tune`` of a negative-valued parameter (the preload) with the default bounds;
- the frequency and amplitude columns of a failed study variant's rows.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hostile import refused
from numpy.testing import assert_allclose

from hydromount.datasets import builtin_params
from hydromount.datasets.sweepfile import read_sweep
from hydromount.datasets.timehistory import read_timehistory
from hydromount.errors import InputError

MEAS = Path(__file__).parents[2] / "hydromount/datasets/data/samples/measured"
SPECTRUM, RECORD = MEAS / "N_spectrum_1mm.csv", MEAS / "N_10Hz_0.5mm.csv"


def _cell(tmp_path, src: Path, header: str, col: int, value: str, row: int = 2):
    """``src`` with data row ``row`` (0-based after the header) column ``col`` set to value."""
    lines = src.read_text().splitlines()
    h = next(i for i, t in enumerate(lines) if t.startswith(header))
    cells = lines[h + 1 + row].split(",")
    cells[col] = value
    lines[h + 1 + row] = ",".join(cells)
    f = tmp_path / src.name
    f.write_text("\n".join(lines) + "\n")
    return f, h + 2 + row


# --------------------------------------------------------------------------- sweep file ranges
@pytest.mark.parametrize(
    ("col", "value", "ok"),
    [
        (3, "359.9", True), (3, "-359.9", True), (3, "360.1", False), (3, "400", False),
        (3, "-400", False),
        # |K| in [1, 1e9] N/m, the file in N/mm: 1e6 N/mm is the top, 1e-3 N/mm the bottom
        (2, "1000000", True), (2, "1000001", False), (2, "0.001", True), (2, "0.0009", False),
        (2, "-1000001", False),
    ],
)  # fmt: skip
def test_a_sweep_files_k_and_phi_ranges(tmp_path, capsys, col, value, ok):
    f, line = _cell(tmp_path, SPECTRUM, "frequency", col, value)
    if ok:
        d = read_sweep(f)  # (no row left out: the edited row is the third)
        assert d.rows_left_out == []
        got = np.degrees(d.values["phi_K"][2]) if col == 3 else d.values["K"][2] * 1e-3
        assert_allclose(got, float(value), rtol=1e-12)  # read as written
    else:
        what = "φ_K" if col == 3 else "|K|"
        with pytest.raises(InputError, match=rf"^{f}:{line}: {what} = "):
            read_sweep(f)


# --------------------------------------------------------------------------- time history
def test_a_gauge_mark_on_p1_is_refused(tmp_path, capsys):
    text = RECORD.read_text()
    f = tmp_path / "g.csv"
    f.write_text(text.replace("p1 [kPa]", "p1 [kPa(g)]"))
    line = refused("mutants", ["compare", f, "kim-singh-1993-N"], capsys,
                   f"{f}: column 'p1 [kPa(g)]': unit 'kPa(g)' marks a gauge pressure")  # fmt: skip
    assert "this column holds absolute pressures" in line
    a = tmp_path / "a.csv"
    a.write_text(text.replace("p1 [kPa]", "p1 [kPa(a)]"))  # the absolute mark is the same p1
    assert np.array_equal(read_timehistory(a).p1, read_timehistory(RECORD).p1)


@pytest.mark.parametrize("where", ["next", "apart"])
def test_a_repeated_time_is_refused_naming_both_lines(tmp_path, where):
    lines = RECORD.read_text().splitlines()
    h = next(i for i, t in enumerate(lines) if t.startswith("t [s]"))
    src = h + 5 if where == "next" else h + 500
    dst = h + 6
    t_same = lines[src].split(",")[0]
    cells = lines[dst].split(",")
    cells[0] = t_same
    lines[dst] = ",".join(cells)
    f = tmp_path / "r.csv"
    f.write_text("\n".join(lines) + "\n")
    a, b = sorted((src + 1, dst + 1))
    with pytest.raises(InputError, match=(
        rf"^{f}:{b}: column 't \[s\]': lines {a} and {b} hold the same time "
        rf"t = {float(t_same):.10g} s \(1 repeated time\): times must be distinct$"
    )):  # fmt: skip
        read_timehistory(f)


# --------------------------------------------------------------------------- tune
def test_default_bounds_of_a_negative_start_are_mirrored():
    from hydromount.study.tune import default_tune_bounds

    assert default_tune_bounds(-1200.0) == (-6000.0, -240.0)  # [5 start, start / 5]
    assert default_tune_bounds(2.0) == (0.4, 10.0)
    with pytest.raises(InputError, match="starts at 0"):
        default_tune_bounds(0.0)


def test_tune_of_the_preload_with_default_bounds_finds_the_known_preload():
    """Known truth: K at 15 Hz, 0.5 mm of the set at a preload of -1000 N is the target; tuned
    from the set's -1200 N inside the default bounds, the preload comes back to -1000 N.
    (Measured: within 5e-4 N; allowed 1 N, where K moves by 0.05 N/mm, 5e-5 of K.)"""
    from hydromount.simulate import steady_state
    from hydromount.study import parse_target, tune

    p = builtin_params("kim-singh-1993-N")
    k = steady_state(p.with_values({"operating.preload_N": -1000.0}), 15.0, 0.5e-3).K_N_m
    r = tune(p, ["operating.preload_N"], [parse_target(f"K_at_15Hz={k * 1e-3!r}")],
             amplitude_m=0.5e-3)  # fmt: skip
    assert r.bounds == [(-6000.0, -240.0)]
    assert_allclose(r.values, [-1000.0], atol=1.0)
    assert all(r.met)


# --------------------------------------------------------------------------- failed variants
def test_a_failed_variants_rows_carry_the_grid_as_an_ok_variants_do(monkeypatch):
    """Known truth: the rows of a variant whose sweep raised hold the same (frequency,
    amplitude) pairs, in the same order, as a variant that ran — 2 frequencies × 3 amplitudes,
    so that a repeat taken for a tile (or the reverse) shows."""
    import hydromount.simulate as simulate
    from hydromount.study.run import run_variant
    from hydromount.study.spec import Variant

    base = builtin_params("kim-singh-1993-N")
    f, x = np.array([5.0, 12.0]), np.array([0.2e-3, 0.5e-3, 1.0e-3])
    ok = run_variant((base, Variant(0, {}, "k0"), f, x))
    assert ok.error is None

    def broken(*_a, **_k):
        raise FloatingPointError("a variant that cannot be swept")

    monkeypatch.setattr(simulate, "sweep", broken)
    bad = run_variant((base, Variant(1, {}, "k1"), f, x))
    assert bad.error == "failed: FloatingPointError: a variant that cannot be swept"
    for h in ("frequency [Hz]", "amplitude [mm]"):
        assert_allclose(bad.columns[h], ok.columns[h], rtol=1e-15)
    assert bad.columns["frequency [Hz]"].tolist() == [5.0, 5.0, 5.0, 12.0, 12.0, 12.0]
    assert_allclose(bad.columns["amplitude [mm]"], [0.2, 0.5, 1.0] * 2, rtol=1e-15)
    assert np.isnan(bad.columns["K [N/mm]"]).all()
    assert bad.status == [bad.error] * 6


@pytest.mark.parametrize(
    ("coefficients_kPa", "is_refused"),
    [
        # p − p_atm = c1 V + c2 V², V in cc, at the top of 0..7 cc: (gauge, slope)
        ((10.0, -1.0), True),  # 21 kPa, falling (−4 kPa/cc): one half of the condition fails
        ((-10.0, 1.0), True),  # −21 kPa, rising (+4 kPa/cc): the other half fails
        ((10.0, 1.0), False),  # 119 kPa, rising (+24 kPa/cc): a chamber that fills
    ],
)
def test_a_chamber_law_must_be_positive_and_rising_at_the_top(coefficients_kPa, is_refused):
    """The compound check of plausibility._check_law: both p − p_atm > 0 and dp/dV > 0 at the
    top of the fitted range; either failing alone refuses the file, naming the key."""
    from hydromount.params import MountParams

    d = builtin_params("kim-singh-1993-N").to_dict()
    d["upper_chamber"].update(exponents=[1.0, 2.0], coefficients_kPa=list(coefficients_kPa),
                              volume_range_cc=[0.0, 7.0])  # fmt: skip
    d["upper_chamber"].pop("stderr_kPa", None)
    d["upper_chamber"].pop("covariance_kPa2", None)
    if is_refused:
        with pytest.raises(InputError, match="a chamber's pressure rises as it fills") as info:
            MountParams.from_dict(d)
        assert info.value.key == "upper_chamber.coefficients_kPa"
    else:
        assert MountParams.from_dict(d).upper_chamber.coefficients_kPa == coefficients_kPa
