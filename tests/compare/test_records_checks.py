"""One record reduced to its settled cycles: the checks' messages, the window, settledness.

Each refusal is asserted with its whole message (it names the record, the column and the
numbers); each boundary (gap length, samples per cycle, whole cycles) is approached from both
sides; the settled window of records built with a known drift is known.
"""

import numpy as np
import pytest
from compare_synth import X_M, force, record
from numpy.testing import assert_allclose

from hydromount.compare.records import analyse_record, find_gaps
from hydromount.datasets.timehistory import TimeHistory
from hydromount.errors import InputError


def _th(t, x=None, F=None, f=10.0, amp=X_M, **kw):
    t = np.asarray(t, float)
    x = X_M * np.sin(2 * np.pi * f * t) if x is None else x
    F = force(2 * np.pi * f * t) if F is None else F
    return TimeHistory(t=t, x=x, F_T=F, frequency_hz=f, amplitude_m=amp, **kw)


def _msg(th, **kw):
    with pytest.raises(InputError) as err:
        analyse_record(th, "measured", **kw)
    return str(err.value)


def test_array_shapes_and_values_are_checked_by_name():
    """Mismatched lengths, 2-D input, NaN in t or x, three samples, a time going back: each
    refused with the record's name (its file, else '<measured record>') and the column."""
    t = np.arange(800) / 2000
    th = _th(t)
    short = _th(t, x=th.x[:-1])
    assert _msg(short) == "<measured record>: t, x and F_T must be 1-D arrays of one length"
    flat2d = _th(t.reshape(2, 400), x=th.x.reshape(2, 400), F=th.F_T.reshape(2, 400))
    assert _msg(flat2d) == "<measured record>: t, x and F_T must be 1-D arrays of one length"
    bad_t = _th(t)
    bad_t.t = t.copy()
    bad_t.t[5] = np.inf
    assert _msg(bad_t) == "<measured record>: column 't': has non-finite values"
    bad_x = _th(t)
    bad_x.x = bad_x.x.copy()
    bad_x.x[7] = np.nan
    assert _msg(bad_x, label="m.csv") == "m.csv: column 'x': has non-finite values"
    three = _th(t[:3])
    assert (
        _msg(three) == "<measured record>: column 't': needs at least 4 samples at increasing times"
    )
    back = _th(t)
    back.t = t.copy()
    back.t[100] = back.t[99]
    assert _msg(back).endswith("column 't': needs at least 4 samples at increasing times")
    named = _th(t, path="rig/run1.csv")
    named.x = short.x
    assert _msg(named).startswith("rig/run1.csv: ")


def test_find_gaps_thresholds_and_fields():
    """Median interval 1 ms: an interval of 2.1 ms is a gap, 2.0 ms (one row missing) is not;
    0.49 ms is uneven sampling, 0.51 ms is not.  Each gap gives the time before it, its length
    in s and in median intervals, and the index of the sample after it."""
    t = np.arange(100) * 1e-3
    assert find_gaps(t) == []
    g = t.copy()
    g[50:] += 1.1e-3  # interval 49→50 is 2.1 ms
    (gap,) = find_gaps(g)
    assert gap["index"] == 50
    assert_allclose(gap["t_s"], 49e-3, rtol=1e-12)
    assert_allclose(gap["interval_s"], 2.1e-3, rtol=1e-9)
    assert_allclose(gap["intervals"], 2.1, rtol=1e-9)
    two = t.copy()
    two[50:] += 1.0e-3
    assert find_gaps(two) == []
    fine = t.copy()
    fine[30] -= 0.49e-3  # intervals 0.51 ms and 1.49 ms
    assert find_gaps(fine) == []
    uneven = t.copy()
    uneven[30] -= 0.51e-3  # intervals 0.49 ms and 1.51 ms
    (u,) = find_gaps(uneven)
    assert u["index"] == 30
    assert_allclose(u["intervals"], 0.49, rtol=1e-9)
    huge = t.copy()
    huge[-1] = 1e300  # an absurd interval is a gap like any other
    assert [x["index"] for x in find_gaps(huge)] == [99]


def test_the_gap_message_names_the_worst_interval():
    """Two irregular intervals, a 2.5 ms gap and a 0.2 ms step (|log 0.2| > |log 2.5|): the
    message counts both and describes the uneven step as the worst, with its time."""
    t = np.arange(2000) * 1e-3 / 2 * 1.0  # 0.5 ms steps, 1 s, 10 cycles at 10 Hz
    t[1000:] += 1.0e-3  # a 1.5 ms interval after t[999] (3 median intervals)
    t[400] -= 0.4e-3  # intervals 0.1 ms and 0.9 ms
    th = _th(t)
    assert _msg(th) == (
        "<measured record>: column 't': 2 irregular sample interval(s); the worst is uneven "
        "sampling of 0.1 ms (0.2 median intervals) after t = 0.1995 s: the scores assume an "
        "evenly sampled record (a gap changes the loop area and the harmonics); pass "
        "--allow-gaps (allow_gaps=True) to compare anyway, with the gaps reported"
    )
    t2 = np.arange(2000) * 0.5e-3
    t2[1000:] += 1.0e-3
    assert "the worst is a gap of 1.5 ms (3 median intervals) after t = 0.4995 s" in _msg(_th(t2))
    rec = analyse_record(_th(t2), "measured", allow_gaps=True)
    assert [g["index"] for g in rec.gaps] == [1000]


def test_under_one_cycle_at_the_metadata_or_the_fitted_frequency():
    """0.9 cycles at the metadata 10 Hz: refused before any fit.  1.02 cycles at the metadata
    10 Hz but x at 9.5 Hz (0.969 of its cycles): refused after the fit, naming that
    frequency.  Exactly 1 cycle (N samples cover N intervals) is enough."""
    assert _msg(record(cycles=0.9)) == (
        "<measured record>: the record covers 0.90 cycles at the metadata frequency 10 Hz; "
        "at least one whole cycle is needed"
    )
    slow = record(cycles=1.02 * 9.5 / 10.0, frequency_hz=9.5, metadata_hz=10.0)
    assert _msg(slow) == (
        "<measured record>: the record covers 0.97 cycles at the fitted frequency 9.5 Hz; "
        "at least one whole cycle is needed"
    )
    one = analyse_record(record(cycles=1.0), "measured")
    assert one.cycles_used == 1
    assert_allclose(one.cycles_in_record, 1.0, rtol=1e-9)


def test_samples_per_cycle_must_exceed_twice_the_harmonics_plus_two():
    """M = 5 needs 2M + 2 = 12 samples per cycle: 12.5 are accepted, 11.5 refused with the
    count; M = 3 accepts 8.5.  (Exactly 12 is decided by the rounding of the fitted period.)"""
    analyse_record(record(cycles=4, samples_per_cycle=12.5), "measured")
    assert _msg(record(cycles=4, samples_per_cycle=11.5)) == (
        "<measured record>: 11.5 samples per cycle cannot resolve 5 harmonics (needs more than 12)"
    )
    analyse_record(record(cycles=4, samples_per_cycle=8.5), "measured", harmonics=3)
    assert "cannot resolve 3 harmonics (needs more than 8)" in _msg(
        record(cycles=4, samples_per_cycle=7.5), harmonics=3
    )


def test_not_sinusoidal_and_off_metadata_messages():
    """A square-ish x (clipped sine) and a 3 % frequency error: the messages' numbers."""
    th = record(cycles=4)
    th.x = np.clip(3 * th.x, -X_M, X_M)
    msg = _msg(th, label="sq.csv")
    assert msg.startswith("sq.csv: column 'x': x is not sinusoidal: the sine fit leaves ")
    assert msg.endswith(" % rms residual (limit 5 % of X/√2)")
    off = record(cycles=6, frequency_hz=10.3, metadata_hz=10.0)
    assert _msg(off) == (
        "<measured record>: x oscillates at 10.3 Hz but the metadata says 10 Hz (+3.0 %, "
        "limit ±2 %)"
    )
    low = record(cycles=6, frequency_hz=9.75, metadata_hz=10.0)
    assert "(-2.5 %, limit ±2 %)" in _msg(low)
    analyse_record(record(cycles=6, frequency_hz=10.19, metadata_hz=10.0), "measured")


@pytest.mark.parametrize("cycles", [3.0, 4.0, 7.0])
def test_whole_cycles_are_counted_exactly(cycles):
    """A record of exactly k cycles (N samples, N intervals) has k whole cycles, not k − 1
    from rounding (the 1e-9 guard); the window ends half a sample after the last one."""
    rec = analyse_record(record(cycles=cycles), "measured")
    assert rec.cycles_used == int(cycles)
    assert len(rec.cycle_changes) == int(cycles)
    dt = 1 / 2000
    assert_allclose(rec.window_s, (-dt / 2, (cycles * 200 - 1) * dt + dt / 2), atol=1e-12)
    assert len(rec.t) == cycles * 200  # every sample in the window


def test_window_of_a_record_with_a_partial_first_cycle():
    """5.5 cycles: 5 whole ones counted back from the end; the samples of the first half
    cycle are not in the window, which starts 5 periods before t_end = t_last + Δt/2."""
    th = record(cycles=5.5)
    rec = analyse_record(th, "measured")
    dt = 1 / 2000
    t_end = th.t[-1] + dt / 2
    assert rec.cycles_used == 5
    assert_allclose(rec.window_s, (t_end - 0.5, t_end), rtol=1e-12)
    assert_allclose(rec.t[0], th.t[100], rtol=1e-12)  # 100 samples = the first half cycle
    assert len(rec.t) == 1000
    assert_allclose(rec.p1, th.p1[100:], rtol=1e-15)
    assert rec.cycle_changes[-1] == 0.0
    assert rec.label == "<measured record>"
    assert rec.role == "measured"
    assert analyse_record(th, "predicted").label == "<predicted record>"


def test_settledness_follows_the_harmonics_and_x():
    """Six cycles: an F_T amplitude growing 5 % over the record (≈0.8 % a cycle) leaves the
    last two settled at 1 % (cycle changes 0, 0.83, 1.7 %, …, monotone); an x amplitude
    drifting the same way does too while F_T is steady; a steady record uses all six."""
    base = record(cycles=6)
    assert analyse_record(base, "measured").cycles_used == 6
    growing = record(cycles=6)
    growing.F_T = growing.F_T * (1 + 0.05 * growing.t / growing.t[-1])
    rec = analyse_record(growing, "measured")
    assert rec.cycles_used == 2
    assert np.all(np.diff(rec.cycle_changes) < 0)  # oldest first, falling to 0
    assert_allclose(rec.cycle_changes[-2], 0.05 * 0.1 / 0.6, rtol=0.05)  # a cycle's growth
    assert_allclose(analyse_record(growing, "measured", settle_tolerance=0.02).cycles_used, 3)
    xdrift = record(cycles=6)
    xdrift.x = xdrift.x * (1 + 0.05 * xdrift.t / xdrift.t[-1])
    xdrift.amplitude_m = 0.0  # metadata amplitude not given: no warning about 0.52 mm
    assert analyse_record(xdrift, "measured").cycles_used == 2


def test_settledness_of_the_mean_only_when_kept():
    """F_T0 drifting from 0 to 30 N (10 % of F̂_1) over six cycles with steady harmonics: the
    removed mean does not count (all six cycles settled); a kept mean does (fewer)."""
    th = record(cycles=6)
    th.F_T = th.F_T + 30.0 * th.t / th.t[-1]
    assert analyse_record(th, "measured").cycles_used == 6
    assert analyse_record(th, "measured", keep_mean=True).cycles_used < 6


def test_noise_is_not_read_as_a_transient():
    """White noise of 3 % of F̂_1 on F_T over 8 cycles of 200 samples: cycle-to-cycle changes
    of ~3 % √(2·2/200)·√(2M) … well over the 1 % tolerance, but within 3σ of noise alone
    (the noise floor of the test), so every cycle counts as settled."""
    rng = np.random.default_rng(15)
    th = record(cycles=8)
    th.F_T = th.F_T + 0.03 * 300 * rng.standard_normal(th.t.size)
    rec = analyse_record(th, "measured")
    assert rec.cycles_used == 8
    assert np.max(rec.cycle_changes) > 0.01  # the tolerance alone would cut cycles
    # noise on x moves the fitted frequency by ~1e-4: 8.5 cycles hold 8 whole ones either way
    xn = record(cycles=8.5)
    xn.x = xn.x + 0.03 * X_M * rng.standard_normal(xn.t.size)
    assert analyse_record(xn, "measured").cycles_used == 8


def test_mean_removed_from_the_samples_and_kept_in_F_T_mean():
    """F_T0 = −1200 N: removed from the window's samples (mean 0 over whole cycles) unless
    kept, reported in F_T_mean_n either way; K and φ do not change."""
    th = record(cycles=4, mean_n=-1200.0)
    rec = analyse_record(th, "measured")
    kept = analyse_record(th, "measured", keep_mean=True)
    assert_allclose(rec.F_T_mean_n, -1200.0, rtol=1e-12)
    assert_allclose(kept.F_T_mean_n, -1200.0, rtol=1e-12)
    assert abs(np.mean(rec.F_T)) < 1e-9
    assert_allclose(np.mean(kept.F_T), -1200.0, rtol=1e-12)
    assert rec.harmonics.mean == 0.0
    assert_allclose(kept.harmonics.mean, -1200.0, rtol=1e-12)
    assert_allclose(rec.K_n_per_m, kept.K_n_per_m, rtol=1e-12)
    assert_allclose(rec.K_n_per_m, 600e3, rtol=1e-9)
    assert rec.keep_mean is False
    assert kept.keep_mean is True


def _stepped(cycles, f_scale=1.0, x_scale=1.0, f_ripple=0.0, x_ripple=0.0):
    """``cycles`` cycles at 200 samples per cycle: every cycle but the last has F_T's harmonics
    ×f_scale and x ×x_scale; F_T and x carry a 20th harmonic (above M = 5, so exactly the
    residual of each cycle's fit: rms ripple/√2 over a whole cycle of uniform samples)."""
    th = record(cycles=cycles)
    psi = 2 * np.pi * 10.0 * th.t
    early = th.t < (cycles - 1) / 10.0 - 1e-9
    th.F_T = force(psi) * np.where(early, f_scale, 1.0) + f_ripple * np.sin(20 * psi)
    th.x = X_M * (np.sin(psi) * np.where(early, x_scale, 1.0) + x_ripple * np.sin(20 * psi))
    th.amplitude_m = 0.0
    return th


def test_noise_limit_of_the_settledness_test_is_three_sigma():
    """The documented limit 3 σ_F √(8M/N)/‖c_last‖ (module docstring), with σ_F made exact by
    a 20th harmonic of 30 N (σ = 30/√2 over the last cycle), M = 5, N = 200 and
    ‖c‖ = √(300² + 24² + 12²): a step of 0.8 of it between the earlier cycles and the last is
    settled (all 6 cycles), 1.25 of it is not (the last only).  The same for x: a 2 % ripple
    (σ_x = 0.02 X/√2) gives 3 σ_x √(8/N)/X = 8.5e-3; steps of 0.8 and 1.25 of it.  (A small
    tol lets the noise limit decide: 1e-4 for F_T; 2e-3 for x, whose ripple moves the fitted
    ω by 1.6e-5 and so turns F_T's phases by up to 5e-4 over the record.)"""
    lim_f = 3 * (30 / np.sqrt(2)) * np.sqrt(8 * 5 / 200) / np.sqrt(300**2 + 24**2 + 12**2)
    for k, used in ((0.8, 6), (1.25, 1)):
        th = _stepped(6, f_scale=1 + k * lim_f, f_ripple=30.0)
        rec = analyse_record(th, "measured", settle_tolerance=1e-4)
        assert rec.cycles_used == used
        assert_allclose(rec.cycle_changes[0], k * lim_f, rtol=1e-6)  # the step, exactly
    lim_x = 3 * (0.02 / np.sqrt(2)) * np.sqrt(8 / 200)
    for k, used in ((0.8, 6), (1.25, 1)):
        th = _stepped(6.5, x_scale=1 + k * lim_x, x_ripple=0.02)  # 6 whole at the fitted ω
        assert analyse_record(th, "measured", settle_tolerance=2e-3).cycles_used == used


def test_a_phase_step_is_a_change_too():
    """Every cycle but the last with F_T's first harmonic turned by 3° (its amplitude the
    same): the change is |e^{j3°} − 1| F̂_1/‖c‖ = 5.2 % against the last cycle, so only the
    last is settled; x turned by 3° while F_T follows it (the loop unchanged) moves x̂ by
    5.2 % too."""
    th = record(cycles=5)
    psi = 2 * np.pi * 10.0 * th.t
    early = th.t < 0.4 - 1e-9
    turned = ((1, 300.0, np.radians(35.0) + np.radians(3.0)), (2, 24.0, 0.7), (3, 12.0, -1.1))
    th.F_T = np.where(early, force(psi, turned), force(psi))
    rec = analyse_record(th, "measured")
    assert rec.cycles_used == 1
    step = abs(np.exp(1j * np.radians(3.0)) - 1) * 300 / np.sqrt(300**2 + 24**2 + 12**2)
    assert_allclose(rec.cycle_changes[:4], step, rtol=1e-3)
    th.F_T = force(psi)
    th.x = X_M * np.sin(psi + np.where(early, np.radians(3.0), 0.0))
    rec_x = analyse_record(th, "measured", settle_tolerance=0.03)
    assert rec_x.cycles_used == 1


def test_x_turned_in_its_last_cycle_alone_is_a_change():
    """6.5 cycles of a pure sine at 20 samples per cycle whose last cycle is 2° behind the
    others: the fit spreads the step over the record as a frequency, and x̂ of the earlier
    cycles differs from the last one's by percents, far over tol = 1e-3, while x has no noise
    (σ_x = 0: the last cycle's own sine fit leaves nothing), so only the last cycle is
    settled.  F_T carries a 7th harmonic of 15 N (3σ limit ≈ 10 % for F_T), so x decides.
    (The last cycle's x is out of phase with the fitted sine: a residual taken with the wrong
    basis columns would read that as noise, 3 σ √(8/20) above every change, and call all six
    cycles settled.)"""
    th = record(cycles=6.5, samples_per_cycle=20)
    psi = 2 * np.pi * 10.0 * th.t
    last = th.t >= 0.55 - 1e-9
    th.x = X_M * np.sin(psi - np.where(last, np.radians(2.0), 0.0))
    th.F_T = force(psi) + 15.0 * np.sin(7 * psi)
    th.amplitude_m = 0.0
    rec = analyse_record(th, "measured", settle_tolerance=1e-3)
    assert rec.cycles_used == 1
