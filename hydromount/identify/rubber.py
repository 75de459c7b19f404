"""The top element: a frequency table of k_r(ω), b_r(ω) from a rubber test (section 2.2).

There is no law to fit in the frequency domain: the table is the measurement, sorted by
frequency, with repeated frequencies averaged (each such group is reported), and
:class:`hydromount.params.Rubber` interpolates it linearly for the simulator (held constant
beyond its ends).  For the time domain the table's Maxwell branches are fitted with it
(:func:`hydromount.components.maxwell.fit_branches`) and written with their largest error
over the band.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..components.maxwell import PARAMS as MAXWELL
from ..components.maxwell import BranchFit, fit_branches
from ..datasets.rubber import RubberData
from ..errors import InputError, LeftOutRow
from ..params import Rubber
from ..plausibility import check_rubber

__all__ = ["RubberFit", "fit_rubber"]


@dataclass
class RubberFit:
    """A rubber frequency table.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Strictly increasing frequencies [Hz].
    stiffness_N_m, damping_N_s_m : numpy.ndarray
        k_r [N/m], b_r [N s/m] (means over repeated frequencies).
    piston_area_m2 : float or None
        A_p from the file's metadata [m^2].
    rows_used : int
        Rows that went into the table.
    rows_left_out : list of LeftOutRow
        Rows the reader left out.
    duplicates : list of dict
        ``{frequency_Hz, rows, stiffness_spread_N_m, damping_spread_N_s_m}`` for each frequency
        given more than once (spread: max − min of the repeats).
    source : str
        The file.
    form : str
        ``"k_r, b_r"`` or ``"K, phi"``.
    branches : BranchFit or None
        The table's Maxwell branches (the time domain's rubber) and their largest errors.
    """

    frequency_hz: np.ndarray
    stiffness_N_m: np.ndarray
    damping_N_s_m: np.ndarray
    piston_area_m2: float | None
    rows_used: int
    rows_left_out: list[LeftOutRow]
    source: str
    form: str
    duplicates: list[dict[str, Any]] = field(default_factory=list)
    metadata: dict[str, Any] = field(default_factory=dict, repr=False)
    branches: BranchFit | None = None

    def to_rubber(self, piston_area_m2: float | None = None) -> Rubber:
        """The ``[rubber]`` section, validated (A_p from the argument, else the file's)."""
        area = piston_area_m2 if piston_area_m2 is not None else self.piston_area_m2
        if area is None:
            raise InputError(
                "no piston area: give one (the file has no '# piston_area: ...' line)",
                file=self.source,
            )
        table, _branches = MAXWELL.split(self.section())  # (the branches: their own section)
        return Rubber.from_dict({**table, "piston_area_m2": area})

    def section(self) -> dict[str, Any]:
        """The fragment's ``[rubber]`` table (``piston_area_m2`` only if the file gave it)."""
        d: dict[str, Any] = {
            "frequency_Hz": self.frequency_hz.tolist(),
            "stiffness_N_m": self.stiffness_N_m.tolist(),
            "damping_N_s_m": self.damping_N_s_m.tolist(),
        }
        if self.branches is not None:
            d["maxwell_stiffness_N_m"] = list(self.branches.stiffness_N_m)
            d["maxwell_time_s"] = list(self.branches.time_s)
        if self.piston_area_m2 is not None:
            d["piston_area_m2"] = self.piston_area_m2
        return d

    def __repr__(self) -> str:
        from .._frames import short_repr

        f = self.frequency_hz
        return short_repr(
            self, source=self.source, points=len(f), frequency_range_Hz=(float(f[0]), float(f[-1]))
        )

    def to_pandas(self):
        """The table: ``frequency [Hz]``, ``k_r [N/mm]``, ``b_r [N s/m]``."""
        from .._frames import frame

        return frame(
            {
                "frequency [Hz]": self.frequency_hz,
                "k_r [N/mm]": self.stiffness_N_m / 1e3,
                "b_r [N s/m]": self.damping_N_s_m,
            }
        )

    def to_dict(self) -> dict[str, Any]:
        """The ``fit rubber --json`` output."""
        return {
            **self.section(),
            "rows_used": self.rows_used,
            "rows_left_out": [r.to_dict() for r in self.rows_left_out],
            "duplicates_averaged": list(self.duplicates),
            "frequency_range_Hz": [float(self.frequency_hz[0]), float(self.frequency_hz[-1])],
            "form": self.form,
            "file": self.source,
            **(
                {}
                if self.branches is None
                else {
                    "maxwell_max_error_percent": self.branches.max_error_percent,
                    "maxwell_max_phase_error_deg": self.branches.max_phase_error_deg,
                }
            ),
        }

    def summary(self) -> str:
        """The table with units, the rows left out and the repeats averaged."""
        area = (
            "not given (build uses its default)"
            if self.piston_area_m2 is None
            else f"{self.piston_area_m2:.5g} m²"
        )
        lines = [
            f"rubber table from {self.source} ({self.form}); piston area A_p {area}",
            f"  {'f [Hz]':>10}  {'k_r [N/mm]':>11}  {'b_r [N s/m]':>11}",
        ]
        for f, k, b in zip(self.frequency_hz, self.stiffness_N_m, self.damping_N_s_m, strict=True):
            lines.append(f"  {f:>10.4g}  {k / 1e3:>11.5g}  {b:>11.5g}")
        lines.append(
            f"  rows       {self.rows_used} used, {len(self.rows_left_out)} left out"
            + (f", {len(self.duplicates)} repeated frequencies averaged" if self.duplicates else "")
        )
        lines += [f"  left out   line {r.row}: {r.reason}" for r in self.rows_left_out]
        lines += [
            f"  averaged   {d['frequency_Hz']:g} Hz: lines {', '.join(map(str, d['rows']))}"
            for d in self.duplicates
        ]
        br = self.branches
        if br is not None:
            lines.append(
                f"  Maxwell    k_0 {br.stiffness_N_m[0] / 1e3:.5g} N/mm and {len(br.time_s)} "
                f"branches (tau {br.time_s[-1] * 1e3:.3g}-{br.time_s[0] * 1e3:.3g} ms), the "
                f"time domain's rubber: within {br.max_error_percent:.2f} % in |K*| and "
                f"{br.max_phase_error_deg:.2f} deg of the table over "
                f"{br.band_hz[0]:g}-{br.band_hz[1]:g} Hz"
            )
        return "\n".join(lines)


def fit_rubber(data: RubberData) -> RubberFit:
    """The rubber frequency table of a test: sorted, repeated frequencies averaged.

    Parameters
    ----------
    data : RubberData
        As read by :func:`hydromount.datasets.rubber.read_rubber`.

    Returns
    -------
    RubberFit
        k_r(f), b_r(f) at the distinct frequencies; :meth:`RubberFit.to_rubber` gives the
        interpolating :class:`~hydromount.params.Rubber`.

    Notes
    -----
    Repeated frequencies are averaged rather than rejected: a lab repeats points to check
    drift, and the spread of the repeats is reported with them.
    """
    check_rubber(data)  # plausible k_r, b_r, A_p (names the file and row)
    f = np.asarray(data.frequency_hz, dtype=float)
    uniq, inverse = np.unique(f, return_inverse=True)
    count = np.bincount(inverse)
    k = np.bincount(inverse, weights=data.stiffness_N_m) / count
    b = np.bincount(inverse, weights=data.damping_N_s_m) / count
    dups = []
    for j in np.flatnonzero(count > 1):
        m = inverse == j
        dups.append(
            {
                "frequency_Hz": float(uniq[j]),
                "rows": [int(x) for x in data.lines[m]],
                "stiffness_spread_N_m": float(np.ptp(data.stiffness_N_m[m])),
                "damping_spread_N_s_m": float(np.ptp(data.damping_N_s_m[m])),
            }
        )
    return RubberFit(
        frequency_hz=uniq,
        stiffness_N_m=k,
        damping_N_s_m=b,
        piston_area_m2=data.piston_area_m2,
        rows_used=len(f),
        rows_left_out=list(data.rows_left_out),
        source=data.source,
        form=data.form,
        duplicates=dups,
        metadata=dict(data.all_metadata),
        branches=fit_branches(uniq, k, b),
    )
