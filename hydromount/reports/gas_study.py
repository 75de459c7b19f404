"""The paper's section 5.3–5.4 on our numbers: Fig. 7 (F_T–x loops at 15 Hz against X) and
Fig. 8 (min p1), for the paper's model and the gas model side by side (docs/gas-release.md).

:func:`amplitude_study` runs the steady states, :class:`AmplitudeStudy` holds the table (loop
area W, W/X², K, φ_K, min p1, mean free air) and draws the figure.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..datasets.figures import save_figure
from ..params import MountParams
from ..simulate import SteadyState, steady_state

__all__ = ["FIG7_AMPLITUDES_M", "AmplitudeStudy", "amplitude_study"]

#: Fig. 7: X = 0.5 … 1.0 mm in steps of 0.1 mm [m].
FIG7_AMPLITUDES_M = tuple(np.round(np.arange(0.5, 1.01, 0.1), 3) * 1e-3)

_COLUMNS = ("X [mm]", "W [J]", "W/X^2 [J/mm^2]", "K [N/mm]", "phi_K [deg]", "p1_min [kPa]",
            "gas_mean [cc]")  # fmt: skip


@dataclass
class AmplitudeStudy:
    """Steady states of several parameter sets at one frequency over amplitudes.

    ``runs[label]`` is the list of :class:`~hydromount.simulate.SteadyState` in amplitude order.
    """

    frequency_hz: float
    amplitudes_m: tuple[float, ...]
    runs: dict[str, list[SteadyState]] = field(default_factory=dict)

    def rows(self, label: str) -> list[tuple[float, ...]]:
        """One row per amplitude in the units of the table's header (``_COLUMNS``)."""
        out = []
        for X, ss in zip(self.amplitudes_m, self.runs[label], strict=True):
            gas = ss.values.get("gas_mean")
            out.append((X * 1e3, ss.loop_area_J, ss.loop_area_J / (X * 1e3) ** 2,
                        ss.K_N_m * 1e-3, float(np.degrees(ss.phi_K_rad)), ss.p1_min_pa * 1e-3,
                        np.nan if gas is None else gas * 1e6))  # fmt: skip
        return out

    def table(self) -> str:
        """The study as a markdown table per parameter set."""
        lines = []
        for label in self.runs:
            lines += [f"{label}, f = {self.frequency_hz:g} Hz", "",
                      "| " + " | ".join(_COLUMNS) + " |", "|" + "---|" * len(_COLUMNS)]  # fmt: skip
            for row in self.rows(label):
                cells = [f"{row[0]:.1f}", f"{row[1]:.3f}", f"{row[2]:.3f}", f"{row[3]:.1f}",
                         f"{row[4]:.2f}", f"{row[5]:.2f}",
                         "–" if np.isnan(row[6]) else f"{row[6]:.3f}"]  # fmt: skip
                lines.append("| " + " | ".join(cells) + " |")
            lines.append("")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {
            "frequency_Hz": self.frequency_hz,
            "columns": list(_COLUMNS),
            "rows": {label: [list(map(float, r)) for r in self.rows(label)] for label in self.runs},
        }

    def plot(self, path=None, measured_p1_min_kpa: float | None = None):
        """F_T–x loops per set (Fig. 7), W/X² and φ_K against X, min p1 against X (Fig. 8)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        labels = list(self.runs)
        fig, ax = plt.subplots(2, 2, figsize=(11, 8))
        for k, label in enumerate(labels[:2]):
            a = ax[0, k]
            runs = self.runs[label]
            for j, ss in enumerate(runs):
                colour = plt.cm.viridis(j / max(len(runs) - 1, 1))
                a.plot(ss.x * 1e3, ss.F_T, color=colour, lw=1.0,
                       label=f"X = {self.amplitudes_m[j] * 1e3:.1f} mm")  # fmt: skip
            a.set_xlabel("x [mm]")
            a.set_ylabel("F_T [N]")
            a.set_title(f"{label}: F_T–x at {self.frequency_hz:g} Hz")
            a.legend(fontsize=7, loc="upper left")
        X_mm = np.asarray(self.amplitudes_m) * 1e3
        a, b = ax[1, 0], ax[1, 0].twinx()
        for k, label in enumerate(labels):
            rows = np.array(self.rows(label))
            a.plot(X_mm, rows[:, 2], f"C{k}o-", label=f"W/X² {label}")
            b.plot(X_mm, rows[:, 4], f"C{k}s--", label=f"φ_K {label}")
        a.set_xlabel("X [mm]")
        a.set_ylabel("W/X² [J/mm²] (o, solid)")
        b.set_ylabel("φ_K [deg] (s, dashed)")
        a.set_title("loop area per X² and loss angle")
        a.legend(fontsize=7, loc="lower left")
        b.legend(fontsize=7, loc="upper right")
        a = ax[1, 1]
        for k, label in enumerate(labels):
            a.plot(X_mm, np.array(self.rows(label))[:, 5], f"C{k}o-", label=label)
        if measured_p1_min_kpa is not None:
            a.plot([X_mm[0]], [measured_p1_min_kpa], "k*", ms=10, label="measured (Fig. 8)")
        a.set_xlabel("X [mm]")
        a.set_ylabel("min p1 [kPa, abs]")
        a.set_title("lowest upper-chamber pressure (Fig. 8)")
        a.legend(fontsize=7)
        fig.tight_layout()
        if path is None:
            return fig
        out = save_figure(fig, path)
        plt.close(fig)
        return out


def amplitude_study(
    sets: dict[str, MountParams],
    frequency_hz: float = 15.0,
    amplitudes_m: Sequence[float] = FIG7_AMPLITUDES_M,
    **options,
) -> AmplitudeStudy:
    """Steady states of each set at ``frequency_hz`` for each amplitude (section 5.3, Fig. 7).

    Parameters
    ----------
    sets : dict of str to MountParams
        Label → parameter set (e.g. ``{"paper's model": N, "gas model": N_gas}``).
    frequency_hz : float
        f [Hz], default 15 (the paper's Figs. 7–8).
    amplitudes_m : sequence of float
        X [m], default 0.5 … 1.0 mm by 0.1 mm.
    **options
        Passed to :func:`~hydromount.simulate.steady_state`.
    """
    study = AmplitudeStudy(float(frequency_hz), tuple(float(x) for x in amplitudes_m))
    for label, params in sets.items():
        study.runs[label] = [steady_state(params, frequency_hz, X, **options)
                             for X in study.amplitudes_m]  # fmt: skip
    return study
