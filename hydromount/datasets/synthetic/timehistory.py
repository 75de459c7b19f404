"""Synthetic "measured" time histories: a clean periodic record as a test rig would record it.

The rig's LVDT, piezoelectric force transducer and absolute pressure transducer each add noise;
the piezoelectric transducer sees no DC, so the mean of F_T is removed (section 5.1); the
analyzer samples at its own rate and starts at an arbitrary phase.  The clean record (one or
more whole periods, e.g. a simulator's steady state) is repeated periodically to the requested
length by interpolation in phase.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..timehistory import TimeHistory

__all__ = ["as_measured", "drive_as_measured"]


def _periodic(t: np.ndarray, y: np.ndarray, period: float, t_new: np.ndarray) -> np.ndarray:
    phase = np.mod(t - t[0], period)
    order = np.argsort(phase)
    ph, yy = phase[order], y[order]
    ph = np.concatenate([ph - period, ph, ph + period])
    yy = np.concatenate([yy, yy, yy])
    return np.interp(np.mod(t_new - t[0], period), ph, yy)


def as_measured(
    clean: TimeHistory,
    *,
    cycles: float = 8.0,
    sample_rate_hz: float | None = None,
    start_phase_rad: float = 0.0,
    x_noise_m: float = 2e-6,
    force_noise_N: float = 2.0,
    p1_noise_pa: float = 200.0,
    remove_force_mean: bool = True,
    seed: int = 0,
    note: str | None = None,
) -> TimeHistory:
    """A rig-like record made from a clean periodic one.

    Parameters
    ----------
    clean : TimeHistory
        Whole periods of the clean signals, t from 0 (e.g. ``steady_state(...).to_timehistory()``).
    cycles : float
        Length of the record in periods (need not be whole) [-].
    sample_rate_hz : float, optional
        Sample rate; default 200 samples per period [Hz].
    start_phase_rad : float
        Phase of x at the first sample [rad].
    x_noise_m, force_noise_N, p1_noise_pa : float
        Standard deviations of the sensor noise on x [m], F_T [N] and p1 [Pa].
    remove_force_mean : bool
        Remove the mean of F_T (a piezoelectric force transducer measures no DC).
    seed : int
        Seed of ``numpy.random.default_rng``.
    note : str, optional
        Written as metadata ``truth`` (what the record was made from).

    Returns
    -------
    TimeHistory
        ``source = "measured"``, ``synthetic = "true"`` in its metadata.
    """
    f = clean.frequency_hz
    period = 1.0 / f
    rate = sample_rate_hz or 200.0 * f
    n = int(np.floor(cycles * period * rate)) + 1
    t_new = np.arange(n) / rate
    shift = start_phase_rad / (2.0 * np.pi * f)
    t_src = t_new + shift

    def resample(y: np.ndarray | None) -> np.ndarray | None:
        return None if y is None else _periodic(clean.t, y, period, t_src)

    return _with_sensors(
        clean, t_new, resample(clean.x), resample(clean.F_T), resample(clean.p1),
        (x_noise_m, force_noise_N, p1_noise_pa), remove_force_mean, seed, note,
        {"sample_rate": f"{rate:g} Hz"},
    )  # fmt: skip


def _with_sensors(
    clean: TimeHistory,
    t: np.ndarray,
    x: np.ndarray,
    force: np.ndarray,
    p1: np.ndarray | None,
    noise: tuple[float, float, float],
    remove_force_mean: bool,
    seed: int,
    note: str | None,
    extra: dict[str, str] | None = None,
) -> TimeHistory:
    """The record as the rig's sensors give it: ``noise`` = (x [m], F_T [N], p1 [Pa]) standard
    deviations added (drawn in that order), F_T's mean removed first if asked, the metadata
    saying so."""
    x_noise_m, force_noise_N, p1_noise_pa = noise
    rng = np.random.default_rng(seed)
    n = len(t)
    x = x + x_noise_m * rng.standard_normal(n)
    if remove_force_mean:
        force = force - force.mean()
    force = force + force_noise_N * rng.standard_normal(n)
    signals = {}
    if p1 is not None:
        signals["p1"] = p1 + p1_noise_pa * rng.standard_normal(n)
    meta = dict(clean.metadata)
    meta["synthetic"] = "true"
    meta["sensor_noise"] = (
        f"x {x_noise_m * 1e3:g} mm, F_T {force_noise_N:g} N, p1 {p1_noise_pa / 1e3:g} kPa"
        f" (1 sigma); F_T mean removed: {'yes' if remove_force_mean else 'no'}"
    )
    meta.update(extra or {})
    if note:
        meta["truth"] = note
    return replace(clean, t=t, x=x, F_T=force, signals=signals, source="measured",
                   metadata=meta, path=None, rows_left_out=[])  # fmt: skip


def drive_as_measured(
    clean: TimeHistory,
    *,
    x_noise_m: float = 2e-6,
    force_noise_N: float = 2.0,
    p1_noise_pa: float = 200.0,
    remove_force_mean: bool = True,
    seed: int = 0,
    note: str | None = None,
) -> TimeHistory:
    """A rig-like drive record made from a clean one (e.g. ``simulate --drive``'s), on its own
    sample times: each sensor's noise added, F_T's mean removed (a piezoelectric transducer).

    Parameters
    ----------
    clean : TimeHistory
        A drive record (``excitation`` ``"drive"``) with F_T and, where wanted, p1.
    x_noise_m, force_noise_N, p1_noise_pa : float
        Standard deviations of the sensor noise on x [m], F_T [N] and p1 [Pa].
    remove_force_mean : bool
        Remove the mean of F_T.
    seed : int
        Seed of ``numpy.random.default_rng``.
    note : str, optional
        Written as metadata ``truth``.

    Returns
    -------
    TimeHistory
        ``source = "measured"``, ``synthetic = "true"`` in its metadata.
    """
    if clean.excitation != "drive" or clean.F_T is None:
        raise ValueError("drive_as_measured needs a drive record with F_T")
    return _with_sensors(
        clean, clean.t, clean.x, clean.F_T, clean.p1, (x_noise_m, force_noise_N, p1_noise_pa),
        remove_force_mean, seed, note,
    )  # fmt: skip
