"""The numbers and figures of docs/time-domain.md's drive sections (issue 27).

Four cases, each simulated with ``hydromount.simulate.drive.simulate_drive`` and set against
the periodic stepped-sine map (``hydromount.simulate.sweep``):

1. An exponential sine sweep 2–50 Hz on ``kim-singh-1993-N`` at 0.1 and 1 mm, 20, 40 and 80 s
   at 2 kHz: its H1 frequency response K(f) = S_xF / S_xx with coherence
   (``hydromount.compare.frf.h1_frequency_response``, 1 s Hann segments) against the map at the
   same amplitude, 3–48 Hz.
2. The composite stroke on ``kim-singh-1993-N-decoupler``: a slow stroke (2 or 5 Hz, 1–2 mm)
   plus a fast tone (37 Hz, 0.1 mm), 6 s at 5 kHz; the fast tone's dynamic stiffness (its
   Fourier line over the last 4 s) with and without the slow stroke, and how much of the time
   the plate sits at a stop (|x_d| ≥ the gap).
3. A raised-cosine step of x by ±0.5 mm over 3 ms on ``kim-singh-1993-N``, 3 s at 10 kHz: peak,
   oscillation, decay and settling of F_T and p1, and the final values against the static state
   of the displaced top.
4. A periodic multisine (24 odd lines 3–49 Hz, period 1 s, 5 periods at 2 kHz) through code N
   with linear track laws (the quadratic law's secant at 5 lpm) and through code N itself: the
   FRF at the lines against the map at each line's amplitude.

Prints every number the doc quotes (markdown tables) and writes the figures
``time-domain-sweep.png``, ``time-domain-twotone.png``, ``time-domain-step.png`` and
``time-domain-multisine.png`` to the output folder.  About 10 s (more the first time, while
numba compiles the models).

Usage: ``python scripts/time_domain.py [--out docs]``
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from hydromount import laws  # noqa: E402
from hydromount.compare.frf import h1_frequency_response  # noqa: E402
from hydromount.datasets import builtin_params  # noqa: E402
from hydromount.datasets.drive import (  # noqa: E402
    multisine_drive,
    multisine_lines,
    sweep_drive,
    twotone_drive,
)
from hydromount.datasets.figures import save_figure  # noqa: E402
from hydromount.simulate import (  # noqa: E402
    equilibrium,
    linear_stiffness,
    steady_state,
    sweep,
    track_resonance_hz,
)
from hydromount.simulate.drive import simulate_drive  # noqa: E402

CODE_N = "kim-singh-1993-N"
DECOUPLER = "kim-singh-1993-N-decoupler"
DPI = 100
LPM = laws.LPM_M3_S

# 1. the sweep
SWEEP_BAND_HZ = (2.0, 50.0)
SWEEP_AMPS_M = (0.1e-3, 1.0e-3)
SWEEP_SECONDS = (20.0, 40.0, 80.0)
SWEEP_FS_HZ = 2000.0
SEGMENT_S = 1.0  # compare's default: 1 Hz bins
SWEEP_SCORED_HZ = (3.0, 48.0)  # the end bins see the sweep for half a segment only
SWEEP_TABLE_HZ = (3, 5, 8, 10, 12, 13, 14, 16, 18, 21, 25, 30, 35, 39, 40, 42, 45, 48)

# 2. the composite stroke
FAST_HZ, FAST_M = 37.0, 0.1e-3  # no harmonic of 2 or 5 Hz, nor f2 ± k f1, falls on 37 Hz
SLOW_STROKES = ((2.0, 1.0e-3), (2.0, 1.5e-3), (5.0, 1.0e-3), (5.0, 1.5e-3), (5.0, 2.0e-3))
SLOW_SHOWN = (5.0, 1.5e-3)
TWOTONE_SECONDS, TWOTONE_SKIP_S, TWOTONE_FS_HZ = 6.0, 2.0, 5000.0

# 3. the step
STEP_M = (-0.5e-3, 0.5e-3)
STEP_START_S, STEP_RISE_S = 0.010, 0.003
STEP_SECONDS, STEP_FS_HZ = 3.0, 10000.0

# 4. the multisine
MS_BAND_HZ, MS_LINES, MS_PERIOD_S, MS_PERIODS, MS_SKIP = (2.0, 50.0), 24, 1.0, 5, 2
MS_FS_HZ = 2000.0
MS_RMS_M = 0.01e-3
MS_RMS_SCAN_M = (0.005e-3, 0.01e-3, 0.02e-3, 0.05e-3, 0.1e-3)
Q_REF_LPM = 5.0
MS_TABLE_HZ = (7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 29)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _quiet(fn, *args, **kw):
    """fn(*args, **kw) with its warnings collected: (result, [messages])."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = fn(*args, **kw)
    return out, [str(w.message) for w in caught]


def _wrap_deg(a):
    return (np.asarray(a) + 180.0) % 360.0 - 180.0


def _map_k(params, f_hz, amp_m):
    """The stepped-sine map's complex K at each frequency, one amplitude, and its status."""
    m, msgs = _quiet(sweep, params, f_hz, [amp_m])
    order = np.argsort(np.argsort(f_hz))  # sweep returns the frequencies sorted
    K = (m.K[:, 0] * np.exp(1j * m.phi_K[:, 0]))[order]
    return K, m, msgs


def linear_track(params, q_ref_lpm: float):
    """Each path's quadratic law k q|q| replaced by its secant at q_ref: Δp = (k q_ref) q."""
    paths = tuple(
        replace(p, law="power", k_kPa_per_lpm_n=p.k_kPa_per_lpm2 * q_ref_lpm, exponent=1.0)
        for p in params.track
    )
    return replace(params, track=paths, name=f"{params.name} (linear track laws)")


def _finish(fig, axes, path: Path) -> None:
    """Grid every panel, lay the figure out, write it and close it."""
    for a in axes:
        a.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path, dpi=DPI)
    _pyplot().close(fig)


# --------------------------------------------------------------------------- 1. sweep
def section_sweep(out: Path) -> None:
    print("\n## 1. Sine sweep: H1 FRF against the stepped-sine map (code N)\n")
    p = builtin_params(CODE_N)
    lo, hi = SWEEP_SCORED_HZ
    fbins = np.arange(lo, hi + 0.5, 1.0 / SEGMENT_S)
    runs = {}
    maps = {}
    for X in SWEEP_AMPS_M:
        K_map, m, msgs = _map_k(p, fbins, X)
        maps[X] = (K_map, m)
        if msgs:
            print(f"map at {X * 1e3:g} mm warned: {msgs}")
        for T in SWEEP_SECONDS:
            d = sweep_drive(*SWEEP_BAND_HZ, X, T, sample_rate_hz=SWEEP_FS_HZ)
            t0 = time.perf_counter()
            r, msgs = _quiet(simulate_drive, p, d.t, d.x)
            wall = time.perf_counter() - t0
            fr = h1_frequency_response(r.t, r.x, r.F_T, SEGMENT_S)
            idx = np.searchsorted(fr.f, fbins)
            runs[X, T] = (fr, idx, wall, msgs, r)

    print(
        "| X [mm] | T [s] | median \\|ΔK\\| [%] | max \\|ΔK\\| [%] (at f [Hz]) | median "
        "\\|Δφ_K\\| [deg] | max \\|Δφ_K\\| [deg] (at f [Hz]) | min γ² [-] | max \\|ΔK\\| [%], "
        "\\|Δφ_K\\| [deg] where γ² ≥ 0.99 |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for (X, T), (fr, idx, *_rest) in runs.items():
        K_map = maps[X][0]
        K = fr.K[idx]
        e = 100 * (np.abs(K) / np.abs(K_map) - 1)
        dphi = _wrap_deg(np.degrees(np.angle(K / K_map)))
        coh = fr.coherence[idx]
        good = coh >= 0.99
        i, j = np.argmax(np.abs(e)), np.argmax(np.abs(dphi))
        print(
            f"| {X * 1e3:g} | {T:g} | {np.median(np.abs(e)):.2f} | {np.abs(e[i]):.2f} "
            f"({fbins[i]:g}) | {np.median(np.abs(dphi)):.2f} | {np.abs(dphi[j]):.2f} "
            f"({fbins[j]:g}) | {coh.min():.3f} | {np.max(np.abs(e[good])):.2f}, "
            f"{np.max(np.abs(dphi[good])):.2f} |"
        )
    print(
        "\nsimulation wall times: "
        + ", ".join(f"{X * 1e3:g} mm {T:g} s: {v[2]:.2f} s" for (X, T), v in runs.items())
    )
    for (X, T), v in runs.items():
        if v[3]:
            print(f"warnings {X * 1e3:g} mm {T:g} s: {v[3]}")
        print(f"p1 min over the sweep, {X * 1e3:g} mm {T:g} s: {v[4].p1.min() / 1e3:.2f} kPa abs")

    T_show = SWEEP_SECONDS[1]
    print(
        f"\nper frequency, T = {T_show:g} s (map: K [N/mm], φ_K [deg], p1 min [kPa abs]; "
        "sweep − map: ΔK [%], Δφ [deg]; γ²)\n"
    )
    print(
        "| f [Hz] | "
        + " | ".join(f"{X * 1e3:g} mm: K, φ_K, p1 min | ΔK, Δφ_K, γ²" for X in SWEEP_AMPS_M)
        + " |"
    )
    print("|---|" + "---|---|" * len(SWEEP_AMPS_M))
    for fv in SWEEP_TABLE_HZ:
        k = int(np.flatnonzero(fbins == fv)[0])
        cells = []
        for X in SWEEP_AMPS_M:
            K_map, m = maps[X]
            fr, idx, *_ = runs[X, T_show]
            K = fr.K[idx][k]
            im = int(np.flatnonzero(m.frequencies_hz == fv)[0])
            cells.append(
                f"{abs(K_map[k]) / 1e3:.0f}, {np.degrees(np.angle(K_map[k])):.1f}, "
                f"{m.p1_min[im, 0] / 1e3:.1f} | {100 * (abs(K) / abs(K_map[k]) - 1):+.2f}, "
                f"{_wrap_deg(np.degrees(np.angle(K / K_map[k]))):+.2f}, "
                f"{fr.coherence[idx][k]:.3f}"
            )
        print(f"| {fv:g} | " + " | ".join(cells) + " |")
    fr, idx, *_ = runs[SWEEP_AMPS_M[0], T_show]
    above = fbins > 40.0
    K_above = fr.K[idx][above] / maps[SWEEP_AMPS_M[0]][0][above]
    print(
        f"0.1 mm, {T_show:g} s, f > 40 Hz: max |ΔK| "
        f"{100 * np.max(np.abs(np.abs(K_above) - 1)):.2f} %, "
        f"max |Δφ_K| {np.max(np.abs(np.degrees(np.angle(K_above)))):.2f}°, γ² "
        f"{fr.coherence[idx][above].min():.3f} .. {fr.coherence[idx][above].max():.3f}"
    )
    rate = math.log(SWEEP_BAND_HZ[1] / SWEEP_BAND_HZ[0])
    for fv in (16.0, 40.0):
        print(
            f"sweep rate at {fv:g} Hz: "
            + ", ".join(f"T = {T:g} s: {fv * rate / T:.2f} Hz/s" for T in SWEEP_SECONDS)
        )
    # the map's kinks at 0.1 mm: where p1 enters and leaves the trapped-air branch (V1 < 0)
    fine = np.arange(14.0, 42.01, 0.5)
    mf, _ = _quiet(sweep, p, fine, [SWEEP_AMPS_M[0]])
    below = fine[mf.p1_min[:, 0] < p.operating.p_atm_pa]
    print(
        f"map at 0.1 mm, 0.5 Hz steps: p1 falls below p_atm (V1 < 0, Eq. 26) from "
        f"{below.min():g} to {below.max():g} Hz; K at 15.5/16/16.5 Hz = "
        + "/".join(f"{mf.K[np.flatnonzero(fine == v)[0], 0] / 1e3:.0f}" for v in (15.5, 16, 16.5))
        + " N/mm, at 39/39.5/40/40.5 Hz = "
        + "/".join(
            f"{mf.K[np.flatnonzero(fine == v)[0], 0] / 1e3:.0f}" for v in (39, 39.5, 40, 40.5)
        )
        + " N/mm"
    )
    big = maps[SWEEP_AMPS_M[1]][1]
    print(
        f"map at 1 mm: p1 min {big.p1_min[:, 0].min() / 1e3:.2f} kPa abs (f ≥ 13 Hz: "
        f"{big.p1_min[big.frequencies_hz >= 13, 0].max() / 1e3:.2f} kPa at most)"
    )
    # what a slow sweep's H1 tends to: the map averaged over the Hann window's main lobe,
    # Σ |W(f_bin − f)|² K(f) / Σ |W|² (each segment's bin sees the frequencies the sweep
    # passes within about ±2 bins); the rest of the difference is the sweep's rate
    f_fine = np.arange(1.0, hi + 4.01, 0.05)
    n_seg = round(SEGMENT_S * SWEEP_FS_HZ)
    win = np.hanning(n_seg + 1)[:-1]  # scipy's "hann" (DFT-even)
    tt = np.arange(n_seg) / SWEEP_FS_HZ
    print(
        "\nwhere the sweep differs most: sweep − map ΔK [%], Δφ_K [deg] by sweep time, and the "
        "map averaged over the 1 s Hann window's main lobe − map (what a slow sweep tends to)\n"
    )
    print(
        "| X [mm] | f [Hz] | "
        + " | ".join(f"T = {T:g} s" for T in SWEEP_SECONDS)
        + " | window-averaged map |"
    )
    print("|---|---|" + "---|" * (len(SWEEP_SECONDS) + 1))
    for X, fvs in ((SWEEP_AMPS_M[0], (16, 40)), (SWEEP_AMPS_M[1], (10, 12, 13))):
        mfine, _ = _quiet(sweep, p, f_fine, [X])
        Kf = mfine.K[:, 0] * np.exp(1j * mfine.phi_K[:, 0])
        for fv in fvs:
            near = np.abs(f_fine - fv) < 4.0
            wsq = np.abs(np.exp(-2j * np.pi * np.outer(f_fine[near] - fv, tt)) @ win) ** 2
            K_avg = np.sum(wsq * Kf[near]) / np.sum(wsq)
            k = int(np.flatnonzero(fbins == fv)[0])
            K_map = maps[X][0][k]
            cells = []
            for T in SWEEP_SECONDS:
                fr, idx, *_ = runs[X, T]
                K = fr.K[idx][k]
                cells.append(
                    f"{100 * (abs(K) / abs(K_map) - 1):+.2f}, "
                    f"{_wrap_deg(np.degrees(np.angle(K / K_map))):+.2f}"
                )
            cells.append(
                f"{100 * (abs(K_avg) / abs(K_map) - 1):+.2f}, "
                f"{_wrap_deg(np.degrees(np.angle(K_avg / K_map))):+.2f}"
            )
            print(f"| {X * 1e3:g} | {fv:g} | " + " | ".join(cells) + " |")

    plt = _pyplot()
    fig, ax = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    for c, X in zip(("C0", "C3"), SWEEP_AMPS_M, strict=True):
        K_map, m = maps[X]
        fr, idx, *_ = runs[X, T_show]
        lab = f"{X * 1e3:g} mm"
        ax[0].plot(fbins, np.abs(K_map) / 1e3, "-", color=c, lw=1.2, label=f"stepped sine {lab}")
        ax[0].plot(
            fbins,
            np.abs(fr.K[idx]) / 1e3,
            "o",
            color=c,
            ms=3.5,
            mfc="none",
            label=f"sweep {T_show:g} s, H1, {lab}",
        )
        ax[1].plot(fbins, np.degrees(np.angle(K_map)), "-", color=c, lw=1.2)
        ax[1].plot(fbins, np.degrees(np.angle(fr.K[idx])), "o", color=c, ms=3.5, mfc="none")
        ax[2].plot(fbins, fr.coherence[idx], "o-", color=c, ms=3, lw=0.7, label=lab)
    ax[0].set_ylabel("|K| [N/mm]")
    ax[0].legend(fontsize=8)
    ax[0].set_title("code N: exponential sweep 2–50 Hz against the stepped-sine map")
    ax[1].set_ylabel("φ_K [deg]")
    ax[2].set_ylabel("coherence γ² [-]")
    ax[2].set_xlabel("f [Hz]")
    ax[2].legend(fontsize=8)
    _finish(fig, ax, out / "time-domain-sweep.png")


# --------------------------------------------------------------------------- 2. twotone
def _line(t, F, f_hz, t_from):
    """The complex amplitude of F's line at f over whole seconds from t_from (F = Im(c e^{iωt})).

    Least squares on 1, sin, cos over whole periods: every other line in F_T (the slow
    stroke's harmonics k f1, the products f2 ± k f1) is a whole number of cycles in the window
    and orthogonal to them, so this is the DFT line at f.
    """
    s = t >= t_from - 1e-12
    tt, FF = t[s][:-1], F[s][:-1]  # the last sample closes the period: left out
    w = 2 * np.pi * f_hz * tt
    A = np.column_stack([np.ones_like(tt), np.sin(w), np.cos(w)])
    c, *_ = np.linalg.lstsq(A, FF, rcond=None)
    return complex(c[1], c[2])


def section_twotone(out: Path) -> None:
    print("\n## 2. Composite stroke on the decoupler set\n")
    pd = builtin_params(DECOUPLER)
    pn = builtin_params(CODE_N)
    gap = pd.section("decoupler").gap_mm * 1e-3
    print(
        f"gap δ = {gap * 1e3:g} mm; fast tone {FAST_HZ:g} Hz, {FAST_M * 1e3:g} mm; "
        f"{TWOTONE_SECONDS:g} s at {TWOTONE_FS_HZ:g} Hz, scored over t ≥ {TWOTONE_SKIP_S:g} s"
    )

    def run(params, slow):
        f1, X1 = slow if slow else (1.0, 1e-12)  # 1 pm: the fast tone alone, same code path
        d = twotone_drive(
            (f1, FAST_HZ), (X1, FAST_M), TWOTONE_SECONDS, sample_rate_hz=TWOTONE_FS_HZ
        )
        r, msgs = _quiet(simulate_drive, params, d.t, d.x)
        if msgs:
            print(f"  warnings: {msgs}")
        K = _line(r.t, r.F_T, FAST_HZ, TWOTONE_SKIP_S) / FAST_M
        # the same line over the first and the second half of the window: is it periodic?
        half = TWOTONE_SKIP_S + (TWOTONE_SECONDS - TWOTONE_SKIP_S) / 2
        s1 = r.t <= half + 1e-12
        K1 = _line(r.t[s1], r.F_T[s1], FAST_HZ, TWOTONE_SKIP_S) / FAST_M
        p1_min = float(r.p1[r.t >= TWOTONE_SKIP_S].min())  # after the transient
        return r, K, K1, p1_min

    ss_d = steady_state(pd, FAST_HZ, FAST_M)
    ss_n = steady_state(pn, FAST_HZ, FAST_M)
    print(
        f"steady_state at {FAST_HZ:g} Hz, {FAST_M * 1e3:g} mm: decoupler set K = "
        f"{ss_d.K_N_m / 1e3:.1f} N/mm, φ_K = {np.degrees(ss_d.phi_K_rad):.2f}°, X_d = "
        f"{ss_d.values['X_d'] * 1e3:.3f} mm; code N K = {ss_n.K_N_m / 1e3:.1f} N/mm, "
        f"φ_K = {np.degrees(ss_n.phi_K_rad):.2f}°, p1 min {ss_n.p1_min_pa / 1e3:.1f} kPa"
    )
    r0, K0, K01, p0 = run(pd, None)
    print(
        f"drive, fast tone alone: K = {abs(K0) / 1e3:.1f} N/mm, φ_K = "
        f"{np.degrees(np.angle(K0)):.2f}° (first half of the window: {abs(K01) / 1e3:.1f})"
    )

    def slow_alone(slow):
        """The plate's time at a stop and p2 − p1 under the slow stroke without the fast tone."""
        d = twotone_drive(
            (slow[0], FAST_HZ), (slow[1], 1e-12), TWOTONE_SECONDS, sample_rate_hz=TWOTONE_FS_HZ
        )
        r, _ = _quiet(simulate_drive, pd, d.t, d.x)
        k = r.t >= TWOTONE_SKIP_S
        dp = r.signals["p2"][k] - r.signals["p1"][k]
        return float(np.mean(np.abs(r.signals["x_d"][k]) >= gap)), float(dp.min()), float(dp.max())

    dec = pd.section("decoupler")
    print(
        f"p2 − p1 that holds the plate at a stop (quasi-static): k_d δ / A_d = "
        f"{dec.stiffness_N_m * gap / (dec.area_cm2 * 1e-4) / 1e3:.2f} kPa"
    )
    print(
        "\n| set | slow stroke | at a stop, slow stroke alone [% of time] | p2 − p1, slow stroke "
        "alone [kPa] | at a stop with the fast tone [% of time] (upper, lower) | \\|K\\| at "
        f"{FAST_HZ:g} Hz [N/mm] | φ_K [deg] | \\|K\\| / fast tone alone [-] | p1 min [kPa abs] |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    xd0 = r0.signals["x_d"][r0.t >= TWOTONE_SKIP_S]
    print(
        f"| decoupler | none | — | — | {100 * np.mean(np.abs(xd0) >= gap):.1f} | "
        f"{abs(K0) / 1e3:.0f} | {np.degrees(np.angle(K0)):.1f} | 1 | {p0 / 1e3:.1f} |"
    )
    shown = None
    for slow in SLOW_STROKES:
        r, K, K1, p1m = run(pd, slow)
        xd = r.signals["x_d"][r.t >= TWOTONE_SKIP_S]
        up, down = np.mean(xd >= gap), np.mean(xd <= -gap)
        at0, dp_lo, dp_hi = slow_alone(slow)
        print(
            f"| decoupler | {slow[0]:g} Hz, {slow[1] * 1e3:g} mm | {100 * at0:.1f} | "
            f"{dp_lo / 1e3:.1f} .. {dp_hi / 1e3:.1f} | {100 * (up + down):.1f} "
            f"({100 * up:.1f}, {100 * down:.1f}) | {abs(K) / 1e3:.0f} | "
            f"{np.degrees(np.angle(K)):.1f} | {abs(K) / abs(K0):.2f} | {p1m / 1e3:.1f} |"
        )
        if abs(K1 / K - 1) > 0.01:
            print(f"  (first half of the window differs: {abs(K1) / 1e3:.0f} N/mm)")
        if slow == SLOW_SHOWN:
            shown = (r, K, xd)
    _r, Kn0, _k, pn0 = run(pn, None)
    _r, Kn, _k, pn1 = run(pn, SLOW_SHOWN)
    print(
        f"| code N (no plate) | none | — | — | — | {abs(Kn0) / 1e3:.0f} | "
        f"{np.degrees(np.angle(Kn0)):.1f} | — | {pn0 / 1e3:.1f} |"
    )
    print(
        f"| code N (no plate) | {SLOW_SHOWN[0]:g} Hz, {SLOW_SHOWN[1] * 1e3:g} mm | — | — | — | "
        f"{abs(Kn) / 1e3:.0f} | {np.degrees(np.angle(Kn)):.1f} | — | {pn1 / 1e3:.1f} |"
    )
    r, K, xd = shown
    print(
        f"plate travel with {SLOW_SHOWN[0]:g} Hz, {SLOW_SHOWN[1] * 1e3:g} mm: x_d "
        f"{xd.min() * 1e3:.3f} .. {xd.max() * 1e3:.3f} mm (the stops at ±{gap * 1e3:g} mm)"
    )

    # the slow stroke alone, to show the fast tone's share of F_T
    f1, X1 = SLOW_SHOWN
    ds = twotone_drive((f1, FAST_HZ), (X1, 1e-12), TWOTONE_SECONDS, sample_rate_hz=TWOTONE_FS_HZ)
    rs, _ = _quiet(simulate_drive, pd, ds.t, ds.x)
    plt = _pyplot()
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    w = (r.t >= 4.0) & (r.t <= 4.0 + 2.0 / f1)
    t = r.t[w]
    ax[0].plot(t, r.signals["x_d"][w] * 1e3, "C2", lw=0.8, label="x_d, the plate")
    ax[0].plot(t, r.x[w] * 1e3 / 10, "C1", lw=0.6, alpha=0.7, label="x / 10, the stroke")
    for sgn in (1, -1):
        ax[0].axhline(sgn * gap * 1e3, color="k", ls="--", lw=0.8)
    at = np.abs(r.signals["x_d"][w]) >= gap
    ax[0].fill_between(
        t,
        -1,
        1,
        where=at,
        color="0.85",
        transform=ax[0].get_xaxis_transform(),
        label="plate at a stop",
    )
    ax[0].set_ylabel("[mm]")
    ax[0].legend(fontsize=8, loc="upper right")
    ax[0].set_title(
        f"decoupler set: {f1:g} Hz {X1 * 1e3:g} mm + {FAST_HZ:g} Hz "
        f"{FAST_M * 1e3:g} mm (stops at ±{gap * 1e3:g} mm)"
    )
    ax[1].plot(t, r.F_T[w], "C0", lw=0.7)
    ax[1].set_ylabel("F_T [N]")
    ax[1].set_title("transmitted force about the preload")
    ax[2].plot(t, r.F_T[w] - rs.F_T[w], "C0", lw=0.7)
    ax[2].fill_between(t, -1, 1, where=at, color="0.85", transform=ax[2].get_xaxis_transform())
    ax[2].set_ylabel("F_T − F_T(slow alone) [N]")
    ax[2].set_title(
        f"the fast tone's share, larger with the plate at a stop (grey): "
        f"|K| {abs(K0) / 1e3:.0f} → {abs(K) / 1e3:.0f} N/mm"
    )
    ax[2].set_xlabel("t [s]")
    _finish(fig, ax, out / "time-domain-twotone.png")


# --------------------------------------------------------------------------- 3. step
def static_displaced(params, X_m):
    """The static state of the top held at x: V such that p1(V1) = p2(V2) (no flow), and F_T.

    V1 = V̄1 + V − A_p x, V2 = V̄2 − V (Eqs. 23, 25) and F_T = k_r x + A_p (p̄ − p1) (Eq. 14).
    """
    from scipy.optimize import brentq

    eq = equilibrium(params)
    a_p, k_r = params.rubber.piston_area_m2, params.rubber.static_stiffness()
    up, lo = params.upper_chamber, params.lower_chamber

    def gap(V):
        return float(up.gauge_pa(eq.V1_m3 + V - a_p * X_m)) - float(lo.gauge_pa(eq.V2_m3 - V))

    span = 2 * a_p * abs(X_m) + 1e-9
    V = brentq(gap, a_p * X_m - eq.V1_m3 + 1e-12, a_p * X_m + span, xtol=1e-18)
    p1 = params.operating.p_atm_pa + float(up.gauge_pa(eq.V1_m3 + V - a_p * X_m))
    return k_r * X_m + a_p * (eq.p_pa - p1), p1, V


def _extrema(t, d, t_from):
    """Times and values of the local extrema of d after t_from (sign changes of its slope)."""
    s = t > t_from
    tt, dd = t[s], d[s]
    dd1 = np.diff(dd)
    k = np.flatnonzero(np.sign(dd1[1:]) != np.sign(dd1[:-1])) + 1
    return tt[k], dd[k]


def section_step(out: Path) -> None:
    print("\n## 3. A step in x (code N)\n")
    p = builtin_params(CODE_N)
    eq = equilibrium(p)
    t = np.arange(round(STEP_SECONDS * STEP_FS_HZ) + 1) / STEP_FS_HZ
    s = np.clip((t - STEP_START_S) / STEP_RISE_S, 0.0, 1.0)
    k_lin = abs(linear_stiffness(p, 1e-6))
    f_track = track_resonance_hz(p)
    loss = sweep(p, np.arange(5.0, 25.01, 0.25), [0.1e-3, 0.5e-3])
    pk = [loss.peak_loss_angle(j) for j in range(2)]
    print(
        f"p̄ = {eq.p_pa / 1e3:.2f} kPa abs, V̄1 = {eq.V1_m3 / laws.CC_M3:.3f} cc, V̄2 = "
        f"{eq.V2_m3 / laws.CC_M3:.2f} cc; static stiffness (linear, f → 0) k_r + A_p²/(C1 + C2) = "
        f"{k_lin / 1e3:.1f} N/mm; track resonance with the top held (linear) {f_track:.2f} Hz; "
        f"loss-angle peak {np.degrees(pk[0][1]):.1f}° at {pk[0][0]:g} Hz (0.1 mm), "
        f"{np.degrees(pk[1][1]):.1f}° at {pk[1][0]:g} Hz (0.5 mm)"
    )
    a_p, k_r = p.rubber.piston_area_m2, p.rubber.static_stiffness()
    k_blocked = k_r + a_p**2 * float(p.upper_chamber.slope(eq.V1_m3))
    print(
        f"track blocked (upper chamber alone, linear): k_r + A_p² dp1/dV1 = "
        f"{k_blocked / 1e3:.1f} N/mm, × 0.5 mm = {k_blocked * 0.5e-3:.0f} N; the largest F_T "
        f"an upward step can draw (p1 → 0): k_r × 0.5 mm + A_p p̄ = "
        f"{k_r * 0.5e-3 + a_p * eq.p_pa:.0f} N"
    )
    rows: dict[str, list[str]] = {}
    results = {}
    for X in STEP_M:
        x = X * 0.5 * (1 - np.cos(np.pi * s))
        r, msgs = _quiet(simulate_drive, p, t, x)
        if msgs:
            print(f"warnings ({X * 1e3:+g} mm): {msgs}")
        results[X] = r
        F, p1 = r.F_T, r.p1
        last = t >= t[-1] - 1.0
        F_end, p1_end = float(F[last].mean()), float(p1[last].mean())
        F_st, p1_st, _V = static_displaced(p, X)
        d = F - F_end
        te, de = _extrema(t, d, STEP_START_S + STEP_RISE_S)
        zc = t[t > 0.03][np.flatnonzero(np.diff(np.sign(d[t > 0.03])) != 0)]
        zc = zc[zc < 0.5]
        f_osc = (len(zc) - 1) / (2 * (zc[-1] - zc[0]))
        amp = np.abs(de)
        # quadratic damping: 1/amplitude grows linearly in time (ordinary viscous: ln amplitude)
        sel = (te > 0.05) & (te < 0.5)
        slope = np.polyfit(te[sel], 1 / amp[sel], 1)[0]
        lin = np.corrcoef(te[sel], 1 / amp[sel])[0, 1]
        lgc = np.corrcoef(te[sel], np.log(amp[sel]))[0, 1]

        def settle(frac, F=F, F_end=F_end):
            outside = np.flatnonzero(np.abs(F - F_end) > frac * abs(F_end))
            return t[outside[-1]] - STEP_START_S

        i_pk = int(np.argmax(np.abs(F)))
        i1, i2 = int(np.argmax(p1)), int(np.argmin(p1))
        amp_at = {}
        for tq in (0.1, 0.25, 0.5, 1.0, 2.0):
            w_ = (te > tq - 0.03) & (te < tq + 0.03)
            amp_at[tq] = float(amp[w_].max()) if w_.any() else float("nan")
        col = [
            f"{F[i_pk]:.0f} at {1e3 * t[i_pk]:.1f} ms",
            f"{p1[i1] / 1e3:.1f} at {1e3 * t[i1]:.1f} ms / {p1[i2] / 1e3:.2f} at "
            f"{1e3 * t[i2]:.1f} ms",
            f"{r.signals['V1'].min() / laws.CC_M3:.3f}",
            f"{f_osc:.2f}",
            " / ".join(f"{amp_at[q]:.1f}" for q in (0.1, 0.25, 0.5, 1.0, 2.0)),
            f"{slope:.3f} (r = {lin:.4f}; ln A against t: r = {lgc:.4f})",
            f"{settle(0.05) * 1e3:.0f} / {settle(0.02) * 1e3:.0f} / {settle(0.01) * 1e3:.0f}",
            f"{F_end:.2f} ({F_end / X / 1e3:.1f} N/mm)",
            f"{F_st:.2f} ({F_st / X / 1e3:.1f} N/mm; drive − static {F_end - F_st:+.3f} N)",
            f"{k_lin * X:.2f}",
            f"{p1_end / 1e3:.3f} ({(p1_end - eq.p_pa) / 1e3:+.3f})",
            f"{p1_st / 1e3:.3f} ({(p1_st - eq.p_pa) / 1e3:+.3f})",
        ]
        rows[f"{X * 1e3:+g} mm"] = col
    names = [
        "peak F_T [N]",
        "p1 max / min [kPa abs]",
        "V1 min [cc]",
        "oscillation frequency [Hz] (zero crossings, 30–500 ms)",
        "oscillation amplitude of F_T at 0.1 / 0.25 / 0.5 / 1 / 2 s [N]",
        "growth of 1/amplitude [1/(N s)], 50–500 ms",
        "settled to 5 / 2 / 1 % of the final F_T after [ms]",
        "final F_T, mean of the last second [N] (÷ step)",
        "static state of the displaced top: F_T [N] (÷ step)",
        "linear static stiffness × step [N]",
        "final p1, mean of the last second [kPa abs] (− p̄)",
        "static state: p1 [kPa abs] (− p̄)",
    ]
    keys = list(rows)
    print("| | " + " | ".join(f"step {k}" for k in keys) + " |")
    print("|---|" + "---|" * len(keys))
    for i, nm in enumerate(names):
        print(f"| {nm} | " + " | ".join(rows[k][i] for k in keys) + " |")

    plt = _pyplot()
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    show = t <= 0.4
    for c, X in zip(("C0", "C3"), STEP_M, strict=True):
        r = results[X]
        lab = f"step {X * 1e3:+g} mm"
        ax[0].plot(t[show] * 1e3, r.x[show] * 1e3, color=c, lw=1.0, label=lab)
        ax[1].plot(t[show] * 1e3, r.F_T[show], color=c, lw=0.8, label=lab)
        ax[2].plot(t[show] * 1e3, r.p1[show] / 1e3, color=c, lw=0.8, label=lab)
        ax[1].axhline(k_lin * X, color=c, ls=":", lw=0.8)
    ax[2].axhline(eq.p_pa / 1e3, color="k", ls=":", lw=0.8, label="p̄")
    ax[0].set_ylabel("x [mm]")
    ax[0].legend(fontsize=8)
    ax[0].set_title(f"code N: raised-cosine steps of x over {STEP_RISE_S * 1e3:g} ms")
    ax[1].set_ylabel("F_T [N]")
    ax[1].set_title(f"transmitted force (dotted: static stiffness {k_lin / 1e3:.1f} N/mm × step)")
    ax[2].set_ylabel("p1 [kPa abs]")
    ax[2].set_title(
        f"upper chamber pressure (oscillation at the track resonance, {f_track:.1f} Hz)"
    )
    ax[2].legend(fontsize=8)
    ax[2].set_xlabel("t [ms]")
    _finish(fig, ax, out / "time-domain-step.png")


# --------------------------------------------------------------------------- 4. multisine
def multisine_frf(params, rms_m):
    """The multisine's FRF at its lines (H1 and DFT over the periods after MS_SKIP) and γ²."""
    d = multisine_drive(
        MS_BAND_HZ, MS_LINES, rms_m, MS_PERIOD_S, periods=MS_PERIODS, sample_rate_hz=MS_FS_HZ
    )
    m = multisine_lines(MS_BAND_HZ, MS_LINES, MS_PERIOD_S)
    r, msgs = _quiet(simulate_drive, params, d.t, d.x)
    s = d.t >= MS_SKIP * MS_PERIOD_S - 1e-9
    fr = h1_frequency_response(r.t[s], r.x[s], r.F_T[s], MS_PERIOD_S)
    idx = np.searchsorted(fr.f, m / MS_PERIOD_S)
    K_dft = (
        np.fft.rfft(r.F_T[s])[m * (MS_PERIODS - MS_SKIP)]
        / np.fft.rfft(r.x[s])[m * (MS_PERIODS - MS_SKIP)]
    )
    return m / MS_PERIOD_S, fr.K[idx], K_dft, fr.coherence[idx], r, msgs


def section_multisine(out: Path) -> None:
    print("\n## 4. Multisine: linear track laws against code N\n")
    p = builtin_params(CODE_N)
    pl = linear_track(p, Q_REF_LPM)
    print(
        "linear laws: "
        + ", ".join(
            f"{a.name}: k = {a.k_kPa_per_lpm2:g} kPa/lpm² × {Q_REF_LPM:g} lpm = "
            f"{b.k_kPa_per_lpm_n:g} kPa/lpm"
            for a, b in zip(p.track, pl.track, strict=True)
        )
    )
    fq = np.array([5.0, 10.0])
    mq = sweep(p, fq, [1e-3, 0.5e-3])
    for i, fv in enumerate(fq):
        for j, X in enumerate((1e-3, 0.5e-3)):
            q = np.abs(mq.Q[i, j]) * 2 * np.pi * fv * X / LPM
            print(
                f"code N path flow amplitudes at {fv:g} Hz, {X * 1e3:g} mm: "
                + ", ".join(f"{v:.2f}" for v in q)
                + " lpm"
            )
    lines = multisine_lines(MS_BAND_HZ, MS_LINES, MS_PERIOD_S) / MS_PERIOD_S
    print(
        f"multisine: {MS_LINES} lines {lines[0]:g}–{lines[-1]:g} Hz every "
        f"{lines[1] - lines[0]:g} Hz, period {MS_PERIOD_S:g} s × {MS_PERIODS}, "
        f"{MS_FS_HZ:g} Hz; scored over periods {MS_SKIP + 1}–{MS_PERIODS}"
    )

    print(
        "\nlinear track laws, by rms (against the map at each line's amplitude a = rms √(2/N)):\n"
    )
    print(
        "| rms [mm] | a [mm] | V1 min [cc] | max \\|ΔK\\| H1 [%] | max \\|Δφ_K\\| H1 [deg] | "
        "max \\|ΔK\\| DFT [%] | max \\|Δφ_K\\| DFT [deg] | min γ² [-] |"
    )
    print("|---|---|---|---|---|---|---|---|")
    keep = {}
    for rms in MS_RMS_SCAN_M:
        f, Kh, Kd, coh, r, msgs = multisine_frf(pl, rms)
        a = rms * math.sqrt(2.0 / MS_LINES)
        K_map, _m, mm = _map_k(pl, f, a)
        eh = 100 * (np.abs(Kh) / np.abs(K_map) - 1)
        ph = _wrap_deg(np.degrees(np.angle(Kh / K_map)))
        ed = 100 * (np.abs(Kd) / np.abs(K_map) - 1)
        pd_ = _wrap_deg(np.degrees(np.angle(Kd / K_map)))
        good = coh >= 0.99
        print(
            f"| {rms * 1e3:g} | {a * 1e3:.4f} | {r.signals['V1'].min() / laws.CC_M3:.3f} | "
            f"{np.max(np.abs(eh[good])):.3f} | {np.max(np.abs(ph[good])):.3f} | "
            f"{np.max(np.abs(ed)):.3f} | {np.max(np.abs(pd_)):.3f} | {coh.min():.5f} |"
            + (f" ({good.sum()} of {len(f)} lines with γ² ≥ 0.99)" if not good.all() else "")
            + (f" warnings: {msgs + mm}" if msgs or mm else "")
        )
        if rms == MS_RMS_M:
            keep["linear"] = (f, Kh, K_map, coh)
            h1_dft = 100 * np.max(np.abs(Kh / Kd - 1))

    print(f"linear laws, rms {MS_RMS_M * 1e3:g} mm: H1 − DFT at most {h1_dft:.3f} %")
    f, Kh, Kd, coh, r, msgs = multisine_frf(p, MS_RMS_M)
    a = MS_RMS_M * math.sqrt(2.0 / MS_LINES)
    K_a, _m, m1 = _map_k(p, f, a)
    K_s, _m, m2 = _map_k(p, f, math.sqrt(2.0) * MS_RMS_M)
    if msgs or m1 or m2:
        print(f"warnings: {msgs + m1 + m2}")
    keep["N"] = (f, Kh, K_a, coh)
    print(
        f"\ncode N, rms {MS_RMS_M * 1e3:g} mm: multisine FRF (H1) against the map at the line "
        f"amplitude a = {a * 1e3:.4f} mm and at a sine of the same rms, X = "
        f"{math.sqrt(2) * MS_RMS_M * 1e3:.4f} mm:\n"
    )
    print(
        "| f [Hz] | map at a: K [N/mm], φ_K [deg] | multisine: K [N/mm], φ_K [deg] | ΔK [%], "
        "Δφ_K [deg] against a | against the sine of equal rms | γ² [-] |"
    )
    print("|---|---|---|---|---|---|")
    e_a = 100 * (np.abs(Kh) / np.abs(K_a) - 1)
    p_a = _wrap_deg(np.degrees(np.angle(Kh / K_a)))
    e_s = 100 * (np.abs(Kh) / np.abs(K_s) - 1)
    p_s = _wrap_deg(np.degrees(np.angle(Kh / K_s)))
    for fv in MS_TABLE_HZ:
        k = int(np.flatnonzero(f == fv)[0])
        print(
            f"| {fv:g} | {abs(K_a[k]) / 1e3:.0f}, {np.degrees(np.angle(K_a[k])):.1f} | "
            f"{abs(Kh[k]) / 1e3:.0f}, {np.degrees(np.angle(Kh[k])):.1f} | {e_a[k]:+.1f}, "
            f"{p_a[k]:+.1f} | {e_s[k]:+.1f}, {p_s[k]:+.1f} | {coh[k]:.4f} |"
        )
    ia, ja = np.argmax(np.abs(e_a)), np.argmax(np.abs(p_a))
    is_, js = np.argmax(np.abs(e_s)), np.argmax(np.abs(p_s))
    print(
        f"max over all {len(f)} lines: against a {np.abs(e_a[ia]):.0f} % (at {f[ia]:g} Hz), "
        f"{np.abs(p_a[ja]):.1f}° (at {f[ja]:g} Hz); against the equal-rms sine "
        f"{np.abs(e_s[is_]):.0f} % ({f[is_]:g} Hz), {np.abs(p_s[js]):.1f}° ({f[js]:g} Hz); "
        f"min γ² {coh.min():.4f}; H1 − DFT at most "
        f"{100 * np.max(np.abs(Kh / Kd - 1)):.3f} %"
    )
    print(
        "path flows over the multisine: rms "
        + ", ".join(f"{np.sqrt(np.mean(r.signals[q] ** 2)) / LPM:.3f}" for q in ("q_i1", "q_i2"))
        + " lpm, peak "
        + ", ".join(f"{np.max(np.abs(r.signals[q])) / LPM:.3f}" for q in ("q_i1", "q_i2"))
        + " lpm"
    )

    plt = _pyplot()
    fig, ax = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    styles = {
        "linear": ("C2", f"linear laws (secant at {Q_REF_LPM:g} lpm)"),
        "N": ("C0", "code N (quadratic laws)"),
    }
    for key, (c, lab) in styles.items():
        f, Kh, K_map, coh = keep[key]
        f_fine = np.arange(f[0], f[-1] + 0.01, 0.25)  # the map between the lines, for the eye
        K_fine, _m, _w = _map_k(pl if key == "linear" else p, f_fine, a)
        ax[0].semilogy(
            f_fine,
            np.abs(K_fine) / 1e3,
            "-",
            color=c,
            lw=1.2,
            label=f"{lab}: stepped sine at a = {a * 1e3:.4f} mm",
        )
        ax[0].semilogy(
            f,
            np.abs(Kh) / 1e3,
            "o",
            color=c,
            ms=4,
            mfc="none",
            label=f"{lab}: multisine H1, rms {MS_RMS_M * 1e3:g} mm",
        )
        ax[1].plot(f_fine, np.degrees(np.angle(K_fine)), "-", color=c, lw=1.2)
        ax[1].plot(f, np.degrees(np.angle(Kh)), "o", color=c, ms=4, mfc="none")
    ax[0].set_ylabel("|K| [N/mm]")
    ax[0].legend(fontsize=7.5)
    ax[0].set_title(
        f"multisine {lines[0]:g}–{lines[-1]:g} Hz ({MS_LINES} lines) against the "
        "stepped sine at each line's amplitude"
    )
    ax[1].set_ylabel("φ_K [deg]")
    ax[1].set_xlabel("f [Hz]")
    for a_ in ax:
        a_.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, out / "time-domain-multisine.png", dpi=DPI)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs"), help="folder for the figures")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    section_sweep(out)
    section_twotone(out)
    section_step(out)
    section_multisine(out)
    print(f"\n{time.perf_counter() - t0:.1f} s; figures in {out}")


if __name__ == "__main__":
    main()
