"""Synthetic steady-flow tests of an inertia-track path, as three flowmeters read them.

Section 3.2 of the paper: turbine flowmeter 1 (0.19–1.9 lpm), turbine flowmeter 2 (1.9–19 lpm)
and a rotameter (2.3–23 lpm) measure q while a differential pressure transducer reads Δp.  The
generator sweeps each meter over its range (log-spaced; turbine 2 and the rotameter overlap),
adds noise to both readings, and records a few readings outside the range of the meter that read
them, which the reader must leave out.

Noise model (all seeded, ``numpy.random.default_rng(seed)``)::

    q_read  = q_true (1 + ε_q),          ε_q ~ N(0, q_noise_rel)
    dp_read = Δp(q_true) (1 + ε_r) + ε_a, ε_r ~ N(0, dp_noise_rel), ε_a ~ N(0, dp_noise_kPa)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ... import laws
from ...components.track import pressure_drop
from ..atomic import atomic_write
from ..units import to_si

__all__ = [
    "FLOWMETERS_LPM",
    "TABLE_1",
    "TrackReadings",
    "track_readings",
    "write_paper_track_samples",
    "write_track_csv",
]

#: The paper's three flowmeters and their operating ranges [lpm] (section 3.2).
FLOWMETERS_LPM = {"turbine1": (0.19, 1.9), "turbine2": (1.9, 19.0), "rotameter": (2.3, 23.0)}


@dataclass
class TrackReadings:
    """Synthetic readings with their truth.

    Attributes
    ----------
    q_m3_s, dp_pa : numpy.ndarray
        Readings as the meters and the transducer give them [m^3/s], [Pa].
    meters : list of str
        The meter of each reading.
    in_range : numpy.ndarray of bool
        False for the readings outside their meter's range (the reader leaves them out); the
        intended out-of-range readings, and any in-range one that noise pushed across an end.
    law : str
        ``quadratic``, ``power`` or ``linear-quadratic``.
    truth : dict of str to float
        The true coefficients, in the parameter file's units: ``k_kPa_per_lpm2`` (quadratic,
        linear-quadratic), ``linear_kPa_per_lpm`` (linear-quadratic), ``k_kPa_per_lpm_n`` and
        ``exponent`` (power).
    channel, path, length_cm, area_cm2, density_kg_m3
        The metadata written.
    noise : dict of str to float
        ``q_noise_rel``, ``dp_noise_rel``, ``dp_noise_kPa``, ``seed``.
    """

    q_m3_s: np.ndarray
    dp_pa: np.ndarray
    meters: list[str]
    in_range: np.ndarray
    law: str
    truth: dict[str, float]
    channel: str = "N"
    path: int = 1
    length_cm: float = 16.1
    area_cm2: float = 0.2726
    density_kg_m3: float = laws.GLYCOL_DENSITY_KG_M3
    noise: dict[str, float] = field(default_factory=dict)
    flowmeters_lpm: dict[str, tuple[float, float]] = field(
        default_factory=lambda: dict(FLOWMETERS_LPM)
    )

    def true_drop_pa(self, q_m3_s: np.ndarray) -> np.ndarray:
        """The true law Δp(q) [Pa]."""
        return pressure_drop(q_m3_s, *_law_si(self.law, self.truth))[0]


def _law_si(law: str, truth: Mapping[str, float]) -> tuple[float, float, float]:
    if law == "quadratic":
        return 0.0, laws.k_kpa_lpm_to_si(truth["k_kPa_per_lpm2"]), 2.0
    if law == "linear-quadratic":
        a = truth["linear_kPa_per_lpm"] * laws.KPA_PA / laws.LPM_M3_S
        return a, laws.k_kpa_lpm_to_si(truth["k_kPa_per_lpm2"]), 2.0
    if law == "power":
        n = truth["exponent"]
        return 0.0, laws.k_kpa_lpm_to_si(truth["k_kPa_per_lpm_n"], n), n
    raise ValueError(f"unknown law {law!r}: expected quadratic, power or linear-quadratic")


def track_readings(
    *,
    law: str = "quadratic",
    truth: Mapping[str, float] | None = None,
    channel: str = "N",
    path: int = 1,
    length_cm: float = 16.1,
    area_cm2: float = 0.2726,
    density_kg_m3: float = laws.GLYCOL_DENSITY_KG_M3,
    points_per_meter: int = 12,
    q_noise_rel: float = 0.005,
    dp_noise_rel: float = 0.01,
    dp_noise_kPa: float = 0.002,
    out_of_range: int = 3,
    seed: int = 0,
) -> TrackReadings:
    """Steady-flow readings of one path through the three flowmeters of section 3.2.

    Parameters
    ----------
    law : str
        The true law (see :class:`TrackReadings`), default the paper's Δp = k q|q|.
    truth : mapping, optional
        Its coefficients; default k = 0.529 kPa/lpm² (N1 of Table 1).
    points_per_meter : int
        In-range readings per meter, log-spaced over its range, endpoints inset by 2 %.
    q_noise_rel, dp_noise_rel : float
        Relative standard deviations of the q and Δp readings [-].
    dp_noise_kPa : float
        Absolute standard deviation of the Δp reading [kPa].
    out_of_range : int
        Readings outside their meter's range, cycling through the meters (below turbine 1,
        above turbine 2, above the rotameter, ...).
    seed : int
        Seed of ``numpy.random.default_rng``.
    """
    truth = dict(truth or {"k_kPa_per_lpm2": 0.529})
    rng = np.random.default_rng(seed)
    q_lpm, meters, inside = [], [], []
    for name, (lo, hi) in FLOWMETERS_LPM.items():
        q_lpm.extend(np.geomspace(lo * 1.02, hi * 0.98, points_per_meter))
        meters.extend([name] * points_per_meter)
        inside.extend([True] * points_per_meter)
    outside = [("turbine1", 0.6), ("turbine2", 1.12), ("rotameter", 1.1), ("turbine2", 0.7)]
    for i in range(out_of_range):
        name, factor = outside[i % len(outside)]
        lo, hi = FLOWMETERS_LPM[name]
        q_lpm.append(lo * factor if factor < 1 else hi * factor)
        meters.append(name)
        inside.append(False)
    q_true = np.asarray(q_lpm) * laws.LPM_M3_S
    readings = TrackReadings(
        q_m3_s=np.empty(0),
        dp_pa=np.empty(0),
        meters=meters,
        in_range=np.asarray(inside),
        law=law,
        truth=truth,
        channel=channel,
        path=path,
        length_cm=length_cm,
        area_cm2=area_cm2,
        density_kg_m3=density_kg_m3,
        noise={
            "q_noise_rel": q_noise_rel,
            "dp_noise_rel": dp_noise_rel,
            "dp_noise_kPa": dp_noise_kPa,
            "seed": seed,
        },
    )
    dp_true = readings.true_drop_pa(q_true)
    n = len(q_true)
    readings.q_m3_s = q_true * (1.0 + q_noise_rel * rng.standard_normal(n))
    readings.dp_pa = dp_true * (
        1.0 + dp_noise_rel * rng.standard_normal(n)
    ) + dp_noise_kPa * laws.KPA_PA * rng.standard_normal(n)
    # what the reader will see: a noisy reading near a range end may cross it
    q_read_lpm = np.abs(readings.q_m3_s) / laws.LPM_M3_S
    readings.in_range = np.array(
        [
            FLOWMETERS_LPM[m][0] <= v <= FLOWMETERS_LPM[m][1]
            for m, v in zip(meters, q_read_lpm, strict=True)
        ]
    )
    return readings


def write_track_csv(
    path: str | Path,
    readings: TrackReadings,
    *,
    q_unit: str = "lpm",
    dp_unit: str = "kPa",
    order: np.ndarray | None = None,
    extra_metadata: Mapping[str, str] | None = None,
) -> Path:
    """Write readings as a ``track`` CSV, marked ``# synthetic: true`` with the true law.

    Parameters
    ----------
    q_unit, dp_unit : str
        Units of the ``q`` and ``dp`` columns (any pint unit of flow / pressure).
    order : numpy.ndarray, optional
        A permutation of the rows (for row-order tests).
    """
    p = Path(path)
    q = readings.q_m3_s / to_si(1.0, q_unit, "flow")
    dp = readings.dp_pa / to_si(1.0, dp_unit, "pressure")
    idx = np.arange(len(q)) if order is None else np.asarray(order)
    truth = ", ".join(f"{k} = {v:.12g}" for k, v in readings.truth.items())
    meta = {
        "channel": readings.channel,
        "path": str(readings.path),
        "length": f"{readings.length_cm:.10g} cm",
        "area": f"{readings.area_cm2:.10g} cm^2",
        "density": f"{readings.density_kg_m3:.10g} kg/m^3",
        "temperature": "40 degC",
        "fluid": "glycol mixture",
        **{f"flowmeter.{k}": f"{lo:g}..{hi:g} lpm" for k, (lo, hi) in FLOWMETERS_LPM.items()},
        "synthetic": "true",
        "true_law": f"{readings.law}: {truth}",
        "noise": ", ".join(f"{k} = {v:g}" for k, v in readings.noise.items()),
        **(extra_metadata or {}),
    }
    with atomic_write(p) as fh:
        fh.write("# hydromount: track\n")
        for k, v in meta.items():
            fh.write(f"# {k}: {v}\n")
        fh.write(f"q [{q_unit}],dp [{dp_unit}],flowmeter\n")
        for i in idx:
            fh.write(f"{q[i]:.12g},{dp[i]:.12g},{readings.meters[i]}\n")
    return p


#: Table 1 of the paper: path name -> (channel, path, l_i [cm], k [kPa/lpm²]); A_i = 0.2726 cm².
TABLE_1 = {
    "N1": ("N", 1, 16.1, 0.529),
    "N2": ("N", 2, 5.0, 0.958),
    "A1": ("A", 1, 2.5, 0.305),
    "A2": ("A", 2, 18.6, 2.064),
}


def write_paper_track_samples(folder: str | Path, seed: int = 1993) -> list[Path]:
    """Write synthetic steady-flow tests of the paper's four paths (Table 1), one CSV each.

    Files ``track-N1.csv`` … ``track-A2.csv``, made with the default noise of
    :func:`track_readings` and seeds ``seed + i``; returns their paths.
    """
    out = []
    for i, (name, (channel, path, length, k)) in enumerate(TABLE_1.items()):
        r = track_readings(
            truth={"k_kPa_per_lpm2": k},
            channel=channel,
            path=path,
            length_cm=length,
            seed=seed + i,
        )
        out.append(write_track_csv(Path(folder) / f"track-{name}.csv", r))
    return out
