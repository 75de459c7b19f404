"""The comparator's borderline records (issue 31), each decided and tested against a known truth.

All six are accepted, as docs/scores.md and docs/formats.md promise ("Comparing records: what
is accepted"): a record of exactly one cycle (the documented minimum), ±10 % jitter in the
sample times (inside the even-sampling rule: every interval between half and twice the
median), ``t [min]`` (any pint time unit), rows in reverse time order (sorted on reading), a
clock offset of 5e5 s (inside the plausible ±1e6 s, when the times carry the digits to resolve
the sampling), and a measured record compared with itself.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from hostile import run, tally

ROOT = Path(__file__).parents[2]
SAMPLE = ROOT / "hydromount/datasets/data/samples/measured/N_10Hz_0.5mm.csv"
F_HZ, X_MM, F_N, PHI = 10.0, 0.5, 100.0, 0.3  # x = X sin ωt, F_T = F sin(ωt + φ): K = F/X


def _record(path: Path, t, unit: str = "s", scale: float = 1.0) -> Path:
    """An exact linear mount's record: K = 200 N/mm, φ_K = 0.3 rad (17.19°)."""
    t = np.asarray(t, dtype=float)
    w = 2 * np.pi * F_HZ
    x, F = X_MM * np.sin(w * t), F_N * np.sin(w * t + PHI)
    with path.open("w") as fh:
        fh.write(f"# hydromount: timehistory\n# frequency: {F_HZ:g} Hz\n# amplitude: {X_MM:g} mm\n"
                 f"# source: measured\nt [{unit}],x [mm],F_T [N]\n")  # fmt: skip
        for row in zip(t * scale, x, F, strict=True):
            fh.write(",".join(repr(float(v)) for v in row) + "\n")
    return path


def _compare(capsys, measured, predicted) -> dict:
    code, out, err = run(["compare", measured, predicted, "--json"], capsys)
    tally("comparator", code, err)
    assert code == 0, err
    return json.loads(out)


def _truth(d: dict, rtol: float) -> None:
    np.testing.assert_allclose(d["measured"]["K_N_per_mm"], F_N / X_MM, rtol=rtol)
    np.testing.assert_allclose(np.radians(d["measured"]["phi_K_deg"]), PHI, atol=rtol)


def _zero_errors(d: dict, atol: float = 0.0) -> None:
    """A record against itself: every error is 0, the fit 100 %."""
    for key in ("K_error_percent", "phi_error_deg", "loop_area_error_percent"):
        assert abs(d[key]) <= atol, (key, d[key])
    assert d["F_T"]["nrmse"] <= atol
    assert d["F_T"]["fit_percent"] >= 100.0 - atol


def test_exactly_one_cycle(tmp_path, capsys):
    """200 samples of one 10 Hz period at 2 kHz: span = N·dt = 1 cycle, the minimum."""
    f = _record(tmp_path / "one.csv", np.arange(200) * 5e-4)
    d = _compare(capsys, f, f)
    assert d["measured"]["cycles_used"] == 1
    _truth(d, rtol=1e-9)  # an exact sine fitted by least squares: rounding only
    _zero_errors(d)


def test_ten_percent_jitter_in_the_sample_times(tmp_path, capsys):
    """Uniform ±10 % of the interval: every interval is 0.8-1.2 median intervals, even by the
    rule; the signals are exact at the jittered times, so the sine fit (least squares at the
    actual times) returns the truth to rounding, the harmonics filter likewise."""
    rng = np.random.default_rng(31)
    t = (np.arange(1000) + rng.uniform(-0.1, 0.1, 1000)) * 5e-4
    f = _record(tmp_path / "jitter.csv", t)
    d = _compare(capsys, f, f)
    assert not d.get("gaps")  # no interval counts as irregular
    _truth(d, rtol=1e-6)
    _zero_errors(d)


def test_time_in_minutes_is_the_same_record(tmp_path, capsys):
    s = _record(tmp_path / "s.csv", np.arange(1000) * 5e-4)
    m = _record(tmp_path / "m.csv", np.arange(1000) * 5e-4, unit="min", scale=1 / 60)
    d = _compare(capsys, m, s)  # the record in minutes against the same in seconds
    _truth(d, rtol=1e-9)
    _zero_errors(d, atol=1e-7)  # t/60·60 differs from t in the last bit


def test_rows_in_reverse_time_order_are_sorted(tmp_path, capsys):
    lines = SAMPLE.read_text().splitlines()
    h = next(i for i, t in enumerate(lines) if t.startswith("t [s]"))
    rev = tmp_path / "rev.csv"
    rev.write_text("\n".join(lines[: h + 1] + lines[:h:-1]) + "\n")
    a, b = _compare(capsys, rev, "kim-singh-1993-N"), _compare(capsys, SAMPLE, "kim-singh-1993-N")
    for key in ("K_error_percent", "phi_error_deg", "loop_area_error_percent"):
        assert a[key] == b[key]  # the same samples in the same order once read: the same bits


def test_a_clock_offset_of_5e5_s(tmp_path, capsys):
    """5e5 s (5.8 days) is inside the plausible ±1e6 s; written with 17 digits the times keep
    1e-10 s resolution, and the scores are those of the record at t = 0 to 1e-6."""
    t = np.arange(1000) * 5e-4
    base = _compare(capsys, _record(tmp_path / "a.csv", t), "kim-singh-1993-N")
    late = _compare(capsys, _record(tmp_path / "b.csv", t + 5e5), "kim-singh-1993-N")
    _truth(late, rtol=1e-6)
    for key in ("K_error_percent", "phi_error_deg"):
        np.testing.assert_allclose(late[key], base[key], rtol=1e-6, atol=1e-6)


def test_a_measured_record_against_itself(capsys):
    """The shipped noisy sample against itself: every error exactly 0.  The loop distance is
    the measured points of all settled cycles against the other record's loop: with noise it is
    the scatter between cycles (2 N of noise on a 300 N half range is < 1 %), not 0."""
    d = _compare(capsys, SAMPLE, SAMPLE)
    _zero_errors(d)
    assert 0 <= d["loop_shape_distance"] < 0.01
