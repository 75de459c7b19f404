"""Speed and accuracy of the drive simulation x(t) → F_T(t), and of ``compare`` on a drive record.

Runs, in one process (the compare's figures in child processes):

1. hydromount's drive (``hydromount.simulate.drive.simulate_drive``, compiled by numba, its
   default rtol = 1e-8) on an exponential sine sweep 5–50 Hz of 0.5 mm, 50 s at 2 kHz
   (100,001 samples, ``hydromount.datasets.drive.sweep_drive``), of ``kim-singh-1993-N`` and
   of ``kim-singh-1993-N-decoupler``, warm (the first call, which compiles or loads the numba
   cache, is timed apart); also at rtol = 1e-6, the baseline's tolerance.
2. The baseline written the obvious way: ``scipy.integrate.solve_ivp(method="LSODA",
   rtol=1e-6)``, x(t) from the scipy ``CubicSpline`` of the samples (not-a-knot, as
   hydromount's), the model's equations in numpy in the benchmark files (code N's from
   ``benchmarks/sweep.py``, the decoupler plate's here, after
   ``hydromount/components/decoupler.py``), ``t_eval`` = the sample times, atol = 1e-6 × each
   state's natural size (A_p X, A_p X ω, and A_p X / A_d, A_p X ω / A_d for the plate, with
   X = max |x|, ω = rms ẋ / rms x).  A drive's cost per sample grows with its frequency (about
   10× from 5 to 50 Hz), so the baseline is timed on 4 windows of the drive, one in the middle
   of each quarter, each started from the reference's state (3.) at its first sample, and the
   sum is scaled linearly to the whole drive (printed as such); without ``--quick`` the
   baseline is also run once over the whole drive from rest, which checks that scaling.  Each
   repeat runs hydromount at rtol 1e-8, at 1e-6 and the baseline's windows in turn (the
   machine is shared: its speed drifts from minute to minute); medians over the repeats.
3. Accuracy, as max |ΔF_T| relative to F_T's range over the samples compared: hydromount
   against the baseline on the baseline's windows (and over the whole drive without
   ``--quick``); every method against a reference, hydromount at rtol 1e-11 over the whole
   drive from rest; every method against a tight LSODA (rtol 1e-10, atol 1e-10 × the scales,
   the same numpy equations) on two short pieces, the first samples (from rest) and the last
   ones (the highest frequencies, from the reference's state there), which also checks the
   reference by another integrator; and the numpy right-hand side against hydromount's
   compiled one at 1,000 states along the drive (the baseline integrates the same model).
4. ``compare`` of a measured drive record of 1,000,001 samples (``BenchFiles.drive_record``:
   the same sweep over 500 s at 2 kHz of code N, with sensor noise) against
   ``kim-singh-1993-N`` (so that compare simulates it): ``python -m hydromount compare FILE
   kim-singh-1993-N --json`` in child processes, wall time and peak resident memory
   (``os.wait4``'s ``ru_maxrss`` of that child); then, also in children, making the record,
   reading it, writing it, and a child that only imports (the floor of the peak).

Targets: the drive ≥ 100× faster than the baseline and ≤ 1 s warm; the compare ≤ 10 s and
≤ 1 GB.  Usage: ``python benchmarks/drive.py [--repeat N] [--quick]`` (``--quick``: a 10 s
drive, 100,001 samples for the compare, no whole-drive baseline; under a minute).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

_HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(_HERE.parent), str(_HERE)]

from sweep import _series, transmitted_force, upper_pressure  # noqa: E402
from sweep import rhs as rhs_code_n  # noqa: E402

from hydromount import laws  # noqa: E402
from hydromount.datasets import load_params  # noqa: E402
from hydromount.datasets.drive import sweep_drive  # noqa: E402
from hydromount.simulate.drive import simulate_drive  # noqa: E402
from hydromount.simulate.kernel import default_backend  # noqa: E402
from hydromount.simulate.model import evaluate, system  # noqa: E402

SETS = ("kim-singh-1993-N", "kim-singh-1993-N-decoupler")
#: The drive: exponential sweep f1–f2 [Hz] of amplitude X [m] at fs [Hz].
F1, F2, AMP, FS = 5.0, 50.0, 0.5e-3, 2000.0
#: Windows the baseline is timed on (one in the middle of each quarter of the drive).
N_WINDOWS = 4


# ------------------------------------------------------------------ the baseline, in numpy
def rhs_decoupler(y, x, s, d):
    """dV/dt, dq_j/dt, dx_d/dt, dv_d/dt in numpy (hydromount/components/decoupler.py's terms):
    V1 += A_d x_d, V2 −= A_d x_d, m_d dv_d/dt = A_d (p2 − p1) − b_d v_d − k_d x_d − k_s dz."""
    V, q, xp, vd = y[0], y[1:-2], y[-2], y[-1]
    V1 = s.V1_bar_m3 + V - s.piston_area_m2 * x + d.area_m2 * xp
    V2 = s.V2_bar_m3 - V - d.area_m2 * xp
    p2 = s.p_atm_pa + _series(V2 / laws.CC_M3, s.lower_exponents, s.lower_coefficients_pa)
    dp = p2 - upper_pressure(V1, s)
    drop = s.track_a * q + s.track_k * np.sign(q) * np.abs(q) ** s.track_n
    g = d.gap_m
    dz = xp - g if xp > g else (xp + g if xp < -g else 0.0)
    a = (d.area_m2 * dp - d.damping_N_s_m * vd - d.stiffness_N_m * xp
         - d.stop_stiffness_N_m * dz) / d.mass_kg  # fmt: skip
    return np.concatenate([[q.sum()], (dp - drop) / s.inertance, [vd, a]])


class Baseline:
    """The obvious solve_ivp(LSODA) of a drive: a cubic spline of the samples for x(t)."""

    def __init__(self, params, t, x):
        self.s = system(params, 1.0)  # a Voigt rubber of constants: k_r, b_r at any f
        self.d = params.section("decoupler")
        self.t = t
        self.spline = CubicSpline(t, x)
        self.dspline = self.spline.derivative()
        s, d = self.s, self.d
        X = float(np.max(np.abs(x)))
        w = float(np.sqrt(np.mean(self.dspline(t) ** 2) / np.mean(x**2)))
        scale = [s.piston_area_m2 * X] + [s.piston_area_m2 * X * w] * s.n_paths
        if d is not None:
            scale += [s.piston_area_m2 * X / d.area_m2, s.piston_area_m2 * X * w / d.area_m2]
        self.scale = np.array(scale)

    def fun(self, t, y):
        x = self.spline(t)
        if self.d is None:
            return rhs_code_n(t, y, (x, self.dspline(t)), self.s)
        return rhs_decoupler(y, x, self.s, self.d)

    def force(self, t, y):
        """F_T at the times t from the states y (S, n) (Eq. 14)."""
        s = self.s
        x = self.spline(t)
        V1 = s.V1_bar_m3 + y[0] - s.piston_area_m2 * x
        if self.d is not None:
            V1 = V1 + self.d.area_m2 * y[-2]
        return transmitted_force(x, self.dspline(t), upper_pressure(V1, s), s)

    def run(self, i0, i1, y0, rtol=1e-6):
        """F_T at samples i0 .. i1 − 1, from the state y0 at sample i0."""
        tt = self.t[i0:i1]
        sol = solve_ivp(self.fun, (tt[0], tt[-1]), y0, method="LSODA", rtol=rtol,
                        atol=rtol * self.scale, t_eval=tt)  # fmt: skip
        if not sol.success:
            raise RuntimeError(f"LSODA failed: {sol.message}")
        return self.force(tt, sol.y), sol.nfev


def _states(res, names) -> np.ndarray:
    return np.column_stack([res.states[k] for k in names])


def _rel(a, b, how=np.max) -> float:
    """max |a − b| (or ``how``'s) relative to b's range."""
    return float(how(np.abs(a - b)) / np.ptp(b))


def rhs_check(params, base, res, every) -> float:
    """The numpy right-hand side against hydromount's compiled one at states along the drive:
    max over the states' derivatives of max |Δf| / max |f|."""
    s = system(params, 1.0, domain="time")
    idx = np.arange(0, len(base.t), every)
    Y = _states(res, s.layout.state_names)[idx]
    x, xd = base.spline(base.t[idx]), base.dspline(base.t[idx])
    f_hm = evaluate(s, Y.T, x, xd).f
    f_np = np.array([base.fun(base.t[i], y) for i, y in zip(idx, Y, strict=True)]).T
    return float(np.max(np.max(np.abs(f_np - f_hm), axis=1) / np.max(np.abs(f_hm), axis=1)))


# ------------------------------------------------------------------ one parameter set's drive
def _timed(fn, *a, **k):
    """fn's result, wall time and CPU time of this process [s]."""
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn(*a, **k)
    return out, time.perf_counter() - w0, time.process_time() - c0


def bench_drive(name, t, x, args) -> dict:
    params = load_params(name)
    n = len(t)
    t0 = time.perf_counter()
    simulate_drive(params, t[:200], x[:200])  # compile, or load the numba cache
    first = time.perf_counter() - t0
    base = Baseline(params, t, x)
    names = system(params, 1.0, domain="time").layout.state_names
    assert len(names) == len(base.scale), (names, base.scale)  # no Maxwell branches
    t0 = time.perf_counter()
    ref = simulate_drive(params, t, x, rtol=1e-11)  # the whole drive's reference
    t_ref = time.perf_counter() - t0
    Y = _states(ref, names)
    m = args.window
    starts = [int((j + 0.5) * (n - 1) / N_WINDOWS) - m // 2 for j in range(N_WINDOWS)]
    times = {"hm": [], "hm6": [], "base": []}  # (wall, CPU) per repeat

    def windows():
        runs = [base.run(i0, i0 + m, Y[i0]) for i0 in starts]
        return [F for F, _ in runs], sum(k for _, k in runs)

    res = res6 = None
    for _ in range(args.repeat):
        res, *tw = _timed(simulate_drive, params, t, x)
        times["hm"].append(tw)
        res6, *tw = _timed(simulate_drive, params, t, x, rtol=1e-6)
        times["hm6"].append(tw)
        (win, nfev), *tw = _timed(windows)
        times["base"].append(tw)
    scale = (n - 1) / (N_WINDOWS * (m - 1))
    out = {}
    for k, v in times.items():
        out[k], out[k + "_cpu"] = (float(u) for u in np.median(np.array(v), axis=0))
    out["base_scaled"] = out["base"] * scale
    out["base_scaled_cpu"] = out["base_cpu"] * scale
    on_windows = np.concatenate([np.arange(i0, i0 + m) for i0 in starts])
    F_win = np.concatenate(win)
    out.update(first=first, t_ref=t_ref, ref_steps=ref.steps, scale=scale, starts=starts,
               nfev=nfev, steps=res.steps, steps6=res6.steps)  # fmt: skip
    out["dev"] = {  # max |dF_T| / range
        "hm_base": _rel(res.F_T[on_windows], F_win),
        "base_ref": _rel(F_win, ref.F_T[on_windows]),
        "hm_ref": _rel(res.F_T, ref.F_T),
        "hm6_ref": _rel(res6.F_T, ref.F_T),
        "hm_ref_med": _rel(res.F_T, ref.F_T, np.median),
        "hm6_ref_med": _rel(res6.F_T, ref.F_T, np.median),
    }
    F_whole = None
    if not args.quick:  # the whole drive by the baseline, once: the check of the scaling
        # hydromount right before and after it: a ratio of times taken in the same minutes
        _, wb, cb = _timed(simulate_drive, params, t, x)
        (F_whole, out["nfev_whole"]), w, c = _timed(base.run, 0, n, np.zeros(len(names)))
        _, wa, ca = _timed(simulate_drive, params, t, x)
        out["base_whole"], out["base_whole_cpu"] = w, c
        out["hm_around"], out["hm_around_cpu"] = (wb + wa) / 2, (cb + ca) / 2
        out["dev"]["whole_ref"] = _rel(F_whole, ref.F_T)
        out["dev"]["whole_ref_med"] = _rel(F_whole, ref.F_T, np.median)
        out["dev"]["hm_whole"] = _rel(res.F_T, F_whole)
    # the tight LSODA on two pieces, from the reference's state: the first samples (from rest)
    # and the last (the highest frequencies)
    rows = []
    for i0 in (0, n - args.tight):
        i1 = i0 + args.tight
        t0 = time.perf_counter()
        F_t, _ = base.run(i0, i1, Y[i0], rtol=1e-10)
        t_tight = time.perf_counter() - t0
        F_b, _ = base.run(i0, i1, Y[i0])
        cols = [_rel(r.F_T[i0:i1], F_t) for r in (ref, res, res6)] + [_rel(F_b, F_t)]
        cols.append(_rel(F_whole[i0:i1], F_t) if F_whole is not None else float("nan"))
        rows.append((i0, i1, t_tight, *cols))
    out["tight"] = rows
    out["rhs_check"] = rhs_check(params, base, res, max(1, n // 1000))
    return out


def report_drive(name, r, n, args) -> bool:
    print(f"\n== {name}: {n:,} samples; the first call (compile or cache load, 200 samples) "
          f"{r['first']:.2f} s")  # fmt: skip
    dev = r["dev"]
    a, rej = r["steps"]
    print(f"hydromount simulate_drive rtol 1e-8 (default): median {r['hm']:.3f} s wall "
          f"({r['hm_cpu']:.3f} s CPU) over {args.repeat} (warm); {a:,} accepted + {rej:,} "
          f"rejected steps ({(a + rej) / (n - 1):.2f} a sample interval)")  # fmt: skip
    a6, rej6 = r["steps6"]
    print(f"hydromount simulate_drive rtol 1e-6: median {r['hm6']:.3f} s wall "
          f"({r['hm6_cpu']:.3f} s CPU); {a6:,} + {rej6:,} steps")  # fmt: skip
    w = ", ".join(f"{i0:,}" for i0 in r["starts"])
    print(f"baseline LSODA rtol 1e-6: timed on {N_WINDOWS} windows of {args.window:,} samples "
          f"(from samples {w}, each from the reference's state there; {r['nfev']:,} "
          f"evaluations), median {r['base']:.2f} s wall ({r['base_cpu']:.2f} s CPU), SCALED "
          f"linearly x{r['scale']:.2f} to the drive: {r['base_scaled']:.1f} s wall "
          f"({r['base_scaled_cpu']:.1f} s CPU)")  # fmt: skip
    ratio = r["base_scaled"] / r["hm"]
    print(f"ratio baseline (scaled) / hydromount: {ratio:.0f}x wall "
          f"({r['base_scaled_cpu'] / r['hm_cpu']:.0f}x CPU) at rtol 1e-8, "
          f"{r['base_scaled'] / r['hm6']:.0f}x wall ({r['base_scaled_cpu'] / r['hm6_cpu']:.0f}x "
          f"CPU) at rtol 1e-6")  # fmt: skip
    if "base_whole" in r:
        print(f"baseline over the whole drive from rest, once (not scaled): "
              f"{r['base_whole']:.1f} s wall ({r['base_whole_cpu']:.1f} s CPU; "
              f"{r['nfev_whole']:,} evaluations; the scaled estimate is "
              f"{r['base_scaled_cpu'] / r['base_whole_cpu']:.2f} of it in CPU time); against "
              f"hydromount 1e-8 timed right before and after it ({r['hm_around']:.3f} s wall, "
              f"{r['hm_around_cpu']:.3f} s CPU): {r['base_whole'] / r['hm_around']:.0f}x wall, "
              f"{r['base_whole_cpu'] / r['hm_around_cpu']:.0f}x CPU")  # fmt: skip
    a11, rej11 = r["ref_steps"]
    print(f"accuracy, max |dF_T| / F_T's range (the reference: hydromount at rtol 1e-11 over "
          f"the whole drive, {r['t_ref']:.2f} s, {a11 + rej11:,} steps):")  # fmt: skip
    print(
        f"   hydromount 1e-8 against the baseline on its windows: {dev['hm_base']:.1e}"
        + (f"; over the whole drive: {dev['hm_whole']:.1e}" if "hm_whole" in dev else "")
    )
    print(
        f"   against the reference, whole drive from rest, max (median): hydromount 1e-8 "
        f"{dev['hm_ref']:.1e} ({dev['hm_ref_med']:.0e}), hydromount 1e-6 {dev['hm6_ref']:.1e} "
        f"({dev['hm6_ref_med']:.0e})"
        + (
            f", baseline {dev['whole_ref']:.1e} ({dev['whole_ref_med']:.0e})"
            if "whole_ref" in dev
            else ""
        )
    )
    print(f"   the baseline on its windows (from the reference's state) {dev['base_ref']:.1e}")
    print("   against a tight LSODA (rtol 1e-10, the numpy equations) from the reference's "
          "state:")  # fmt: skip
    print("       samples           LSODA [s]  ref 1e-11  hm 1e-8  hm 1e-6  baseline piece  "
          "baseline whole")  # fmt: skip
    for i0, i1, t_t, d_ref, d8, d6, db, dw in r["tight"]:
        print(f"     {i0:>7,}-{i1:<9,} {t_t:8.1f} {d_ref:10.1e} {d8:8.1e} {d6:8.1e} "
              f"{db:15.1e} {dw:15.1e}")  # fmt: skip
    print(f"   numpy right-hand side against hydromount's compiled one at "
          f"{len(range(0, n, max(1, n // 1000))):,} states along the drive: max |df|/max|f| "
          f"{r['rhs_check']:.1e}")  # fmt: skip
    ok = ratio >= 100 and r["hm"] <= 1.0
    if "base_whole" in r:
        ok = ok and r["base_whole"] / r["hm_around"] >= 100
    print(f"targets (>= 100x the baseline, <= 1 s warm, hydromount at its default rtol 1e-8): "
          f"{'met' if ok else 'NOT met'}")  # fmt: skip
    return ok


# ------------------------------------------------------------------ compare, in child processes
def _child(argv, cwd) -> tuple[float, float, float, str]:
    """Wall time [s], CPU time (user + system) [s], peak resident memory [MB] and stdout of a
    child process."""
    env = dict(os.environ)
    root = str(_HERE.parent)
    env["PYTHONPATH"] = root + os.pathsep + env.get("PYTHONPATH", "")
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        p = subprocess.Popen(argv, stdout=out, stderr=err, env=env, cwd=cwd)
        _, status, usage = os.wait4(p.pid, 0)  # this child's own rusage
        wall = time.perf_counter() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        if p.returncode:
            raise RuntimeError(f"{argv} failed ({p.returncode}):\n{err.read().decode()}")
        cpu = usage.ru_utime + usage.ru_stime
        return wall, cpu, usage.ru_maxrss / 1024.0, out.read().decode()


def bench_compare(args) -> bool:
    duration = 50.0 if args.quick else 500.0
    py = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        make = (f"import time; t0 = time.perf_counter(); from hydromount.testing import BenchFiles;"
                f" BenchFiles('.').drive_record('drive.csv', params='kim-singh-1993-N', "
                f"kind='sweep', seed=1, f1={F1}, f2={F2}, amplitude_m={AMP}, "
                f"duration_s={duration}, sample_rate_hz={FS}); "
                "print(time.perf_counter() - t0)")  # fmt: skip
        w_make, _, m_make, o = _child([py, "-c", make], tmp)
        path = Path(tmp) / "drive.csv"
        n = sum(1 for line in path.open() if line[:1].isdigit())
        size = path.stat().st_size / 1e6
        print(f"\n== compare of a measured drive record: {n:,} samples ({duration:g} s at "
              f"{FS:g} Hz, sweep {F1:g}-{F2:g} Hz, {AMP * 1e3:g} mm, code N with sensor noise), "
              f"{size:.0f} MB of CSV")  # fmt: skip
        print(f"making the record (simulate the truth, add the noise, write; child process): "
              f"{w_make:.1f} s wall ({float(o.split()[-1]):.1f} s in the call), peak "
              f"{m_make:.0f} MB")  # fmt: skip
        cmd = [py, "-m", "hydromount", "compare", "drive.csv", "kim-singh-1993-N", "--json"]
        walls, peaks, cpus = [], [], []
        scores = {}
        for _ in range(min(args.repeat, 3)):
            w, c, m, o = _child(cmd, tmp)
            walls.append(w)
            peaks.append(m)
            cpus.append(c)
            scores = json.loads(o)
        print(f"`python -m hydromount compare drive.csv kim-singh-1993-N --json` (child "
              f"process, whole): median {np.median(walls):.1f} s over {len(walls)} (min "
              f"{min(walls):.1f}, max {max(walls):.1f}; CPU user + system median "
              f"{np.median(cpus):.1f} s), peak resident {max(peaks):.0f} MB "
              f"(median {np.median(peaks):.0f})")  # fmt: skip
        ft = scores.get("F_T") or {}
        print(f"   its scores: F_T fit {ft.get('fit_percent', float('nan')):.2f} %, FRF K error "
              f"{scores.get('frf_K_error_percent', float('nan')):.3g} %, phi_K error "
              f"{scores.get('frf_phi_error_deg', float('nan')):.3g} deg over "
              f"{scores.get('frf_band_Hz')} Hz")  # fmt: skip
        read = ("import time; t0 = time.perf_counter(); from hydromount.datasets.timehistory "
                "import read_timehistory as r; t1 = time.perf_counter(); h = r('drive.csv'); "
                "print(t1 - t0, time.perf_counter() - t1)")  # fmt: skip
        w_read, _, m_read, o = _child([py, "-c", read], tmp)
        t_imp, t_read = (float(v) for v in o.split())
        write = ("import time; from hydromount.datasets.timehistory import read_timehistory as r,"
                 " write_timehistory as w; h = r('drive.csv'); t0 = time.perf_counter(); "
                 "w('copy.csv', h); print(time.perf_counter() - t0)")  # fmt: skip
        w_write, _, m_write, o = _child([py, "-c", write], tmp)
        floor = "import hydromount.compare, hydromount.simulate.drive, hydromount.cli"
        w_floor, _, m_floor, _ = _child([py, "-c", floor], tmp)
    print(f"reading it (read_timehistory, child): {t_read:.2f} s in the call ({t_imp:.2f} s "
          f"import, {w_read:.1f} s wall), peak {m_read:.0f} MB")  # fmt: skip
    print(f"writing it (write_timehistory of the record read, child): {float(o):.2f} s in the "
          f"call ({w_write:.1f} s wall with the read), peak {m_write:.0f} MB "
          "(read + write)")  # fmt: skip
    print(f"a child that only imports hydromount's compare, drive and cli: {w_floor:.2f} s, "
          f"peak {m_floor:.0f} MB")  # fmt: skip
    ok = float(np.median(walls)) <= 10.0 and max(peaks) <= 1024.0
    what = "" if not args.quick else " (the targets are for 1,000,001 samples; this is --quick)"
    print(f"targets (compare <= 10 s, <= 1 GB peak): {'met' if ok else 'NOT met'}{what}")
    return ok


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=None,
                    help="timed repeats (median; default 5, 3 with --quick)")  # fmt: skip
    ap.add_argument("--quick", action="store_true",
                    help="a 10 s drive, a 100,001-sample record, no whole baseline")  # fmt: skip
    args = ap.parse_args()
    if args.repeat is None:
        args.repeat = 3 if args.quick else 5
    duration = 10.0 if args.quick else 50.0
    args.window = 500 if args.quick else 2500  # the baseline's windows [samples]
    args.tight = 250 if args.quick else 1000  # the tight reference's pieces [samples]
    import numba
    import scipy

    print(f"hydromount backend: {default_backend()}; machine: {os.cpu_count()} cores; numba "
          f"{numba.__version__}, numpy {np.__version__}, scipy {scipy.__version__}")  # fmt: skip
    print(f"load average at start: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    d = sweep_drive(F1, F2, AMP, duration, sample_rate_hz=FS)
    print(f"drive: {d.metadata['drive']}, {FS:g} Hz sampling, {len(d.t):,} samples")
    ok = []
    for name in SETS:
        r = bench_drive(name, d.t, d.x, args)
        ok.append(report_drive(name, r, len(d.t), args))
    ok.append(bench_compare(args))
    print(f"\nload average at end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print(f"targets: code N drive {'met' if ok[0] else 'NOT met'}; decoupler drive "
          f"{'met' if ok[1] else 'NOT met'}; compare {'met' if ok[2] else 'NOT met'}")  # fmt: skip


if __name__ == "__main__":
    main()
