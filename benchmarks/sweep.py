"""Speed and accuracy of the frequency-amplitude map (issues 3, 8): hydromount against solve_ivp.

Runs, in one process:

1. hydromount's map: 50 frequencies 1–50 Hz × 10 amplitudes 0.1–1.0 mm, channel code N
   (``hydromount.simulate.sweep``), several times, serial and on two threads
   (``sweep(..., threads=2)``) alternately, and a few smaller maps the same way; the median
   wall times, and the right-hand-side evaluations per point (with and without the
   variational equations).  The cold start is measured apart, in child processes:
   ``import hydromount.simulate``, and the first ``hydromount sweep`` with an empty numba
   cache (whole process), then with the cache filled.
2. The baseline written the obvious way: ``scipy.integrate.solve_ivp(method="LSODA",
   rtol=1e-6)`` from rest for 12 cycles, the last 4 kept, sampled at 256 points per cycle and
   filtered by least squares (hydromount.simulate.fourier_filter), with the model's equations
   written in numpy here (as the simulator had them before issue 8, so that the baseline's
   cost does not move with the library's wrappers).  It is timed on a subset of the map
   points and scaled to the 500 points (printed as such); before each of its points the map
   of 1. runs once more, serial and on two threads, so that a second ratio compares times
   taken in the same minutes (this machine's speed drifts between minutes).
3. A tight reference on 11 map points: LSODA at rtol = 1e-10 from rest, with the Fourier
   integrals of F_T integrated as extra states (no sampling error), cycle after cycle until its
   own K changes by less than 1e-10 from one cycle to the next.

Prints the wall times, their ratios (serial, 2 threads) to the baseline's, and the largest
|ΔK|/K and |Δφ_K| of each method against the reference; then the same map for
``kim-singh-1993-N-decoupler``.  Usage:
``python benchmarks/sweep.py [--repeat N] [--quick]``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hydromount import laws
from hydromount.datasets import load_params
from hydromount.errors import ConvergenceWarning
from hydromount.simulate import fourier_filter, sweep
from hydromount.simulate.kernel import default_backend
from hydromount.simulate.model import system

FREQS = np.linspace(1.0, 50.0, 50)
AMPS = np.linspace(0.1e-3, 1.0e-3, 10)
#: The 11 reference points (f [Hz], X [m]): low, near the track resonance, the trapped-air
#: regime at large X, high frequency, and the two points where hydromount's map differs most
#: from its own rtol = 1e-11 solution (39 Hz / 0.9 mm and 47 Hz / 0.6 mm).
REF_POINTS = [
    (1.0, 1e-3), (5.0, 0.5e-3), (8.0, 1e-3), (10.0, 0.3e-3), (12.0, 0.8e-3),
    (15.0, 0.5e-3), (15.0, 1e-3), (22.0, 0.2e-3), (39.0, 0.9e-3), (47.0, 0.6e-3),
    (50.0, 0.1e-3),
]  # fmt: skip
#: The baseline's timing subset: 10 frequencies × 2 amplitudes, plus the reference points.
BASE_FREQS = [1.0, 5.0, 8.0, 10.0, 12.0, 15.0, 22.0, 30.0, 35.0, 50.0]
BASE_AMPS = [0.3e-3, 1e-3]
#: Smaller maps (frequencies, amplitudes) timed serial and on two threads.
SMALL_MAPS = [(10, 10), (20, 6), (50, 4)]


def _series(v_cc, exponents, coefficients_pa):
    v = np.asarray(v_cc, float)[..., None]
    return (coefficients_pa * np.power(v, exponents)).sum(axis=-1)


def upper_pressure(V1, s):
    """p1 of Eqs. (15), (26) in numpy (the baseline's own copy of the equations)."""
    v1 = np.asarray(V1, float)
    pos = v1 > 0.0
    value = _series(np.where(pos, v1, 0.0) / laws.CC_M3, s.upper_exponents,
                    s.upper_coefficients_pa)  # fmt: skip
    air = s.p_atm_pa * s.air_m3 / (s.air_m3 - np.minimum(v1, 0.0))
    return np.where(pos, s.p_atm_pa + value, air)


def transmitted_force(x, xd, p1, s):
    return s.k_r_N_m * x + s.b_r_N_s_m * xd + s.piston_area_m2 * (s.p_bar_pa - p1)


def rhs(t, y, inputs, s):
    """dV/dt, dq_j/dt (Eqs. 19-26) in numpy, as the simulator had them before issue 8."""
    V, q = y[0], y[1:]
    V1 = s.V1_bar_m3 + V - s.piston_area_m2 * inputs[0]
    V2 = s.V2_bar_m3 - V
    p2 = s.p_atm_pa + _series(V2 / laws.CC_M3, s.lower_exponents, s.lower_coefficients_pa)
    dp = p2 - upper_pressure(V1, s)
    drop = s.track_a * q + s.track_k * np.sign(q) * np.abs(q) ** s.track_n
    return np.concatenate([[q.sum()], (dp - drop) / s.inertance])


def _fun(s, X, with_quad):
    w = s.omega

    def fun(t, y):
        x, xd = X * np.sin(w * t), X * w * np.cos(w * t)
        dy = rhs(t, y[:3], (x, xd), s)
        if not with_quad:
            return dy
        v1 = s.V1_bar_m3 + y[0] - s.piston_area_m2 * x
        F = transmitted_force(x, xd, upper_pressure(v1, s), s)
        return np.concatenate([dy, [F * np.sin(w * t), F * np.cos(w * t)]])

    return fun


def baseline_point(params, f, X):
    """The obvious way: LSODA, rtol 1e-6, 12 cycles from rest, the last 4 filtered."""
    s = system(params, f)
    T = 1.0 / f
    scale = np.array([s.piston_area_m2 * X] + [s.piston_area_m2 * X * s.omega] * 2)
    t_eval = np.linspace(8 * T, 12 * T, 4 * 256 + 1)
    sol = solve_ivp(_fun(s, X, False), (0.0, 12 * T), np.zeros(3), method="LSODA", rtol=1e-6,
                    atol=1e-6 * scale, t_eval=t_eval)  # fmt: skip
    x = X * np.sin(s.omega * sol.t)
    v1 = s.V1_bar_m3 + sol.y[0] - s.piston_area_m2 * x
    F = transmitted_force(x, X * s.omega * np.cos(s.omega * sol.t), upper_pressure(v1, s), s)
    h = fourier_filter(sol.t[:-1], F[:-1], f, harmonics=5)
    return h.amplitude[0] / X, h.phase[0]


def reference_point(params, f, X, max_cycles=80):
    """LSODA at rtol 1e-10 with the Fourier integrals as states, until K settles to 1e-10."""
    s = system(params, f)
    T = 1.0 / f
    scale = np.array([s.piston_area_m2 * X] + [s.piston_area_m2 * X * s.omega] * 2)
    fscale = 1e6 * X * T
    atol = 1e-10 * np.concatenate([scale, [fscale, fscale]])
    y = np.zeros(5)
    k_prev = None
    for n in range(max_cycles):
        y[3:] = 0.0
        sol = solve_ivp(_fun(s, X, True), (n * T, (n + 1) * T), y, method="LSODA", rtol=1e-10,
                        atol=atol)  # fmt: skip
        y = sol.y[:, -1].copy()
        a, b = 2 * y[3] / T, 2 * y[4] / T
        k, phi = np.hypot(a, b) / X, np.arctan2(b, a)
        if k_prev is not None and abs(k - k_prev) < 1e-10 * k:
            return k, phi, n + 1
        k_prev = k
    return k, phi, max_cycles


def _child(code: str, cache: str | None = None) -> tuple[float, str]:
    env = dict(os.environ)
    if cache is not None:
        env["NUMBA_CACHE_DIR"] = cache
    root = str(Path(__file__).resolve().parents[1])
    env["PYTHONPATH"] = root + os.pathsep + env.get("PYTHONPATH", "")
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True, cwd=root)  # fmt: skip
    return time.perf_counter() - t0, out.stdout


def cold_start() -> dict:
    """Whole-process times of ``import hydromount.simulate`` and of the first ``hydromount
    sweep`` (10 x 10 points) with an empty numba cache, then with the cache it filled; then of
    the first 50 x 10 sweep on that cache (its Newton iteration runs compiled: one more
    compile), and again."""
    imp = "import time; t = time.perf_counter(); import hydromount.simulate; "
    imp += "print(time.perf_counter() - t)"
    cmd = ("from hydromount.cli import main; main(['sweep', 'kim-singh-1993-N', '--frequency', "
           "'5:50:10', '--amplitude', '0.1:1:10', '--json'])")  # fmt: skip
    big = cmd.replace("'5:50:10'", "'1:50:50'")  # 500 points: the Newton iteration compiled too
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        out["import_s"] = min(float(_child(imp, cache)[1].split()[-1]) for _ in range(3))
        out["first_sweep_s"] = _child(cmd, cache)[0]
        out["cached_sweep_s"] = _child(cmd, cache)[0]
        out["first_big_sweep_s"] = _child(big, cache)[0]
        out["cached_big_sweep_s"] = _child(big, cache)[0]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7, help="timed repeats of the map (median)")
    ap.add_argument("--quick", action="store_true", help="fewer baseline and reference points")
    args = ap.parse_args()
    params = load_params("kim-singh-1993-N")
    print(f"hydromount backend: {default_backend()}; machine: {os.cpu_count()} cores")

    print(f"load average at start: {os.getloadavg()[0]:.2f}")
    cold = cold_start()
    print(f"cold start (child processes): import hydromount.simulate {cold['import_s']:.2f} s; "
          f"first `hydromount sweep` (10 x 10 points) with an empty numba cache "
          f"{cold['first_sweep_s']:.1f} s whole-process, with the cache "
          f"{cold['cached_sweep_s']:.1f} s; the first 50 x 10 sweep after it (compiles the "
          f"Newton iteration, sweep_points.COMPILED_MIN_POINTS) {cold['first_big_sweep_s']:.1f} s, "
          f"then {cold['cached_big_sweep_s']:.1f} s")  # fmt: skip
    sweep(params, [50.0], [1e-4, 2e-4], threads=2)  # load (or compile) the compiled iteration too

    # serial and two threads, alternated so that both see the same load (the numbers agree bit
    # for bit: each amplitude's integration does not depend on the other lanes of its call)
    times: dict[int, list[float]] = {1: [], 2: []}
    out = {}
    for _ in range(args.repeat):
        for n in (1, 2):
            t0 = time.perf_counter()
            out[n] = sweep(params, FREQS, AMPS, threads=n)
            times[n].append(time.perf_counter() - t0)
    res = out[1]
    same = all(np.array_equal(getattr(out[1], k), getattr(out[2], k), equal_nan=True)
               for k in ("K", "phi_K", "F_T0", "Q", "cycles", "steps", "delta_F"))  # fmt: skip
    t_1, t_2 = float(np.median(times[1])), float(np.median(times[2]))
    t_hm = min(t_1, t_2)
    for n, word in ((1, "serial"), (2, "2 threads")):
        tn = times[n]
        print(f"hydromount map 50 x 10 = 500 points, {word}: median {np.median(tn):.3f} s over "
              f"{args.repeat} runs (min {min(tn):.3f}, max {max(tn):.3f})")  # fmt: skip
    print(f"2 threads / serial: {t_1 / t_2:.2f}x faster; identical to the serial map: {same}; "
          f"{res.converged.sum()} of 500 converged (tol {res.tol:g}); mean cycles/point "
          f"{res.cycles.mean():.2f}, mean steps/cycle {res.steps.mean():.0f}")  # fmt: skip
    t0 = time.perf_counter()
    auto = sweep(params, FREQS, AMPS)
    print(f"default (threads=None): {time.perf_counter() - t0:.3f} s, amplitudes dealt out to "
          f"{auto.threads} thread(s)")  # fmt: skip
    for nf, na in SMALL_MAPS:  # where two threads start to pay
        ts: dict[int, list[float]] = {1: [], 2: []}
        for _ in range(args.repeat):
            for n in (1, 2):
                t0 = time.perf_counter()
                sweep(params, np.linspace(1.0, 50.0, nf), np.linspace(0.1e-3, 1e-3, na), threads=n)
                ts[n].append(time.perf_counter() - t0)
        m1, m2 = float(np.median(ts[1])), float(np.median(ts[2]))
        print(f"  map {nf} x {na}: serial {m1 * 1e3:.0f} ms, 2 threads {m2 * 1e3:.0f} ms "
              f"({m1 / m2:.2f}x)")  # fmt: skip
    ev = res.evaluations.reshape(-1, 2)
    print(
        f"right-hand-side evaluations per point: {ev.sum(1).mean():.0f} "
        f"({ev[:, 0].mean():.0f} plain, {ev[:, 1].mean():.0f} with the variational equations)"
    )

    base_pts = [(f, x) for f in BASE_FREQS for x in BASE_AMPS]
    base_pts += [p for p in REF_POINTS if p not in base_pts]
    if args.quick:
        base_pts = REF_POINTS[:4]
    base = {}
    base_t = []
    # the map again, serial and on two threads, right before each baseline point: this machine
    # runs at different speeds from one minute to the next (and its second core comes and
    # goes), so the ratio is also taken between times measured in the same minutes
    inter: dict[int, list[float]] = {1: [], 2: []}
    for f, x in base_pts:
        for n in (1, 2):
            t0 = time.perf_counter()
            sweep(params, FREQS, AMPS, threads=n)
            inter[n].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        base[(f, x)] = baseline_point(params, f, x)
        base_t.append(time.perf_counter() - t0)
    per_point = float(np.median(base_t))
    t_base = per_point * FREQS.size * AMPS.size
    print(f"baseline solve_ivp LSODA rtol=1e-6 (12 cycles from rest, last 4 kept): timed on "
          f"{len(base_pts)} map points, median {per_point * 1e3:.0f} ms/point (mean "
          f"{np.mean(base_t) * 1e3:.0f}), scaled to 500 points: {t_base:.1f} s")  # fmt: skip
    print(f"ratio baseline / hydromount (the map timed above): serial {t_base / t_1:.0f}x, "
          f"2 threads {t_base / t_2:.0f}x")  # fmt: skip
    i_1, i_2 = float(np.median(inter[1])), float(np.median(inter[2]))
    print(f"the map timed between the baseline's points ({len(base_pts)} times each): serial "
          f"median {i_1:.3f} s, 2 threads {i_2:.3f} s; ratio serial {t_base / i_1:.0f}x, "
          f"2 threads {t_base / i_2:.0f}x")  # fmt: skip

    ref_pts = REF_POINTS[:4] if args.quick else REF_POINTS
    dk_hm, dp_hm, dk_b, dp_b = [], [], [], []
    print("reference LSODA rtol=1e-10 with integrated Fourier sums:")
    print("    f [Hz]  X [mm]   K_ref [N/mm]  phi_ref [deg]  cycles  dK/K hydromount  "
          "dphi [deg]    dK/K baseline  dphi [deg]")  # fmt: skip
    for f, x in ref_pts:
        k_ref, phi_ref, n = reference_point(params, f, x)
        i, j = (
            int(np.argmin(abs(res.frequencies_hz - f))),
            int(np.argmin(abs(res.amplitudes_m - x))),
        )
        dk_hm.append(abs(res.K[i, j] / k_ref - 1))
        dp_hm.append(abs(np.degrees(res.phi_K[i, j] - phi_ref)))
        kb, pb = base[(f, x)]
        dk_b.append(abs(kb / k_ref - 1))
        dp_b.append(abs(np.degrees(pb - phi_ref)))
        print(f"  {f:8g} {x * 1e3:7g} {k_ref / 1e3:14.4f} {np.degrees(phi_ref):14.5f} {n:7d} "
              f"{dk_hm[-1]:16.1e} {dp_hm[-1]:11.1e} {dk_b[-1]:16.1e} {dp_b[-1]:11.1e}")  # fmt: skip
    print(f"max deviation from the reference on {len(ref_pts)} points: hydromount |dK|/K = "
          f"{max(dk_hm):.1e}, |dphi_K| = {max(dp_hm):.1e} deg; baseline |dK|/K = {max(dk_b):.1e}, "
          f"|dphi_K| = {max(dp_b):.1e} deg")  # fmt: skip
    acc_ok = max(dk_hm) <= 1e-5 and max(dp_hm) <= 0.005
    for word, t_map in (("timed above", t_hm), ("timed between", min(i_1, i_2))):
        ok = t_base / t_map >= 700 and acc_ok
        print(f"targets (>= 700x at the faster of serial and 2 threads, the map {word}, "
              f"|dK|/K <= 1e-5, |dphi| <= 0.005 deg): {'met' if ok else 'NOT met'}")  # fmt: skip
    cold_ok = cold["first_sweep_s"] <= 10.0 and cold["import_s"] <= 0.5
    print(f"cold-start targets (first sweep <= 10 s, import <= 0.5 s): "
          f"{'met' if cold_ok else 'NOT met'}")  # fmt: skip

    dec = load_params("kim-singh-1993-N-decoupler")
    warnings.simplefilter("ignore", ConvergenceWarning)  # 2 points, printed below
    sweep(dec, [50.0], [1e-4, 2e-4], threads=2)  # compile (or load) the decoupler's kernels
    t0 = time.perf_counter()
    rd = sweep(dec, FREQS, AMPS, threads=1)
    t_dec = time.perf_counter() - t0
    evd = rd.evaluations.reshape(-1, 2)
    t0 = time.perf_counter()
    sweep(dec, FREQS, AMPS, threads=2)
    t_dec2 = time.perf_counter() - t0
    t0 = time.perf_counter()
    rd_auto = sweep(dec, FREQS, AMPS)
    t_dec_auto = time.perf_counter() - t0
    print(f"kim-singh-1993-N-decoupler map 50 x 10: {t_dec:.2f} s serial, {t_dec2:.2f} s on 2 "
          f"threads, {t_dec_auto:.2f} s by default ({rd_auto.threads} thread(s)); "
          f"{rd.converged.sum()} of 500 "
          f"converged; mean cycles/point {rd.cycles.mean():.2f}, mean steps/cycle "
          f"{rd.steps.mean():.0f}, evaluations per point {evd.sum(1).mean():.0f}; peak loss "
          f"angle at 1 mm {np.degrees(rd.peak_loss_angle()[1]):.1f} deg at "
          f"{rd.peak_loss_angle()[0]:g} Hz (code N: {np.degrees(res.peak_loss_angle()[1]):.1f} "
          f"deg at {res.peak_loss_angle()[0]:g} Hz)")  # fmt: skip
    print(f"load average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
