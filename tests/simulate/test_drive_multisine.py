"""A multisine through ``simulate --drive``: its FRF against the stepped-sine map (issue 27).

With linear track laws the mount's FRF from a multisine is the stepped-sine map's K and φ_K
at each line; with code N's quadratic laws it is not, since their equivalent damping follows
the total flow of all the lines, not each line's own amplitude (docs/time-domain.md,
"A multisine on linear track laws and on code N"; the numbers there come from
scripts/time_domain.py).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from hydromount.compare.frf import h1_frequency_response
from hydromount.datasets import builtin_params
from hydromount.datasets.drive import multisine_drive, multisine_lines
from hydromount.simulate import sweep
from hydromount.simulate.drive import simulate_drive

# 24 lines on a 1 Hz grid, every 2 Hz from 3 to 49 Hz (odd lines: the sum and the difference
# of two lines falls on an even bin, so second-order distortion leaves the lines alone)
BAND_HZ, LINES, PERIOD_S, PERIODS, SKIP = (2.0, 50.0), 24, 1.0, 5, 2
FS_HZ = 2000.0  # 40 samples a cycle at the top line
# 0.01 mm rms: the upper chamber swings by about ±0.13 cc about V̄1 = 0.71 cc, so its law
# (Eq. 15) stays close to linear; at 0.1 mm rms V1 goes below 0 (the trapped-air branch,
# Eq. 26) and even the linear-law mount is far from linear (130 %, 45°)
RMS_M = 0.01e-3
#: The flow at which the linear law equals the quadratic law's secant, Δp = (k q_ref) q: about
#: each path's flow amplitude under 1 mm at 5 Hz (5.25 and 5.15 lpm on code N)
Q_REF_LPM = 5.0
COHERENT = 0.99  # the issue's: score the lines where γ² ≥ 0.99


def linear_track(params, q_ref_lpm):
    """Each path's k q|q| replaced by its secant at q_ref: law power, n = 1, k_n = k q_ref."""
    paths = tuple(
        replace(p, law="power", k_kPa_per_lpm_n=p.k_kPa_per_lpm2 * q_ref_lpm, exponent=1.0)
        for p in params.track
    )
    return replace(params, track=paths)


def multisine_against_map(params):
    """(f, K multisine, K map at each line's amplitude, γ²) at the multisine's lines.

    The FRF is the library's H1 (hydromount.compare.frf, what ``compare`` scores) on 1 s
    segments, one period, so every line sits on a bin and its neighbours carry no drive;
    the first SKIP periods (the transient from the static state) are left out.
    """
    d = multisine_drive(BAND_HZ, LINES, RMS_M, PERIOD_S, periods=PERIODS, sample_rate_hz=FS_HZ)
    f = multisine_lines(BAND_HZ, LINES, PERIOD_S) / PERIOD_S
    r = simulate_drive(params, d.t, d.x)
    s = d.t >= SKIP * PERIOD_S - 1e-9
    fr = h1_frequency_response(r.t[s], r.x[s], r.F_T[s], PERIOD_S)
    idx = np.searchsorted(fr.f, f)
    np.testing.assert_allclose(fr.f[idx], f)
    amp = RMS_M * math.sqrt(2.0 / LINES)  # each line's amplitude
    m = sweep(params, f, [amp], on_failure="raise")
    assert (m.status[:, 0] == "ok").all()
    K_map = m.K[:, 0] * np.exp(1j * m.phi_K[:, 0])
    return f, fr.K[idx], K_map, fr.coherence[idx]


def _errors(K, K_map):
    """|K| / |K_map| − 1 [%] and the phase difference [deg]."""
    return 100 * (np.abs(K) / np.abs(K_map) - 1), np.degrees(np.angle(K / K_map))


@pytest.fixture(scope="module")
def code_n():
    return builtin_params("kim-singh-1993-N")


@pytest.fixture(scope="module")
def linear_result(code_n):
    return multisine_against_map(linear_track(code_n, Q_REF_LPM))


def test_on_linear_track_laws_the_multisine_frf_is_the_stepped_sine_map(linear_result):
    """The issue's criterion: within 1 % and 0.5° wherever γ² ≥ 0.99.  Measured 0.13 % and
    0.05° (γ² ≥ 0.99998 at every line); what is left is the upper chamber's curvature
    (Eq. 15), a third-order effect: 0.04 % at 0.005 mm rms, 0.46 % at 0.02 mm."""
    f, K, K_map, coh = linear_result
    good = coh >= COHERENT
    assert good.all(), f"γ² < {COHERENT} at {f[~good]} Hz"
    dK, dphi = _errors(K[good], K_map[good])
    assert np.max(np.abs(dK)) <= 1.0, f"|ΔK| up to {np.max(np.abs(dK)):.3f} %"
    assert np.max(np.abs(dphi)) <= 0.5, f"|Δφ_K| up to {np.max(np.abs(dphi)):.3f}°"


def test_on_quadratic_laws_the_multisine_frf_is_not_the_stepped_sine_map(code_n, linear_result):
    """Code N's quadratic laws: the same drive differs from the map at the lines' amplitude by
    630 % and 62° (at 11 Hz, the notch) around the track resonance, with γ² ≥ 0.9994, against
    0.13 % and 0.05° on the linear laws.  The bounds, 20 % and 10°, are far from both."""
    f, K, K_map, coh = multisine_against_map(code_n)
    good = coh >= COHERENT
    assert good.all()  # the difference is not noise: the response is periodic and coherent
    near = (f >= 9.0) & (f <= 29.0)  # around the resonance (track_resonance_hz: 21.5 Hz)
    dK, dphi = _errors(K[near], K_map[near])
    assert np.max(np.abs(dK)) > 20.0
    assert np.max(np.abs(dphi)) > 10.0
    _f, K_lin, K_map_lin, _coh = linear_result
    dK_lin, _dphi_lin = _errors(K_lin, K_map_lin)
    assert np.max(np.abs(dK)) > 100 * np.max(np.abs(dK_lin))
