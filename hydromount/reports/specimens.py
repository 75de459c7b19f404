"""A campaign over several specimens of one part: their spread in K and φ_K against frequency.

Cases that name a ``specimen`` in the manifest are grouped by it.  At every test point (the
frequency to 3 significant digits, the amplitude to 2) that two or more specimens were measured
at, :func:`spread_rows` gives the specimens' measured K and φ_K — lowest, highest, mean, and the
spread, highest minus lowest — beside the model's prediction; :func:`plot_specimens` draws each
specimen's measured K(f) and φ_K(f) in its own colour over the shaded spread, with the model
dashed.  A specimen measured twice at one point counts once, with the mean of its cases.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["SpreadRow", "plot_specimens", "specimen_groups", "spread_rows"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink",
            "tab:olive", "tab:cyan", "tab:gray", "tab:red")  # fmt: skip
_MARKERS = ("o", "s", "^", "D", "v")


def specimen_groups(outcomes: Sequence[Any]) -> dict[str, list[Any]]:
    """The cases of each specimen, the specimens by name (so each keeps its colour)."""
    out: dict[str, list[Any]] = {}
    for o in outcomes:
        if getattr(o, "specimen", None):
            out.setdefault(o.specimen, []).append(o)
    return dict(sorted(out.items()))


def _key(p: dict) -> tuple[str, str] | None:
    f, x = p.get("frequency_hz"), p.get("amplitude_mm")
    if f is None or x is None:
        return None
    return f"{f:.3g}", f"{x:.2g}"


def _mean(values: list[float]) -> float | None:
    return sum(values) / len(values) if values else None


def _by_point(outcomes: Sequence[Any]) -> dict[tuple[str, str], dict[str, dict[str, list]]]:
    """point → specimen → quantity → values (measured K, φ_K; predicted K, φ_K)."""
    table: dict[tuple[str, str], dict[str, dict[str, list]]] = {}
    for spec, cases in specimen_groups(outcomes).items():
        for o in cases:
            for p in o.points or []:
                k = _key(p)
                if k is None:
                    continue
                cell = table.setdefault(k, {}).setdefault(spec, {})
                for q in ("K_measured_N_per_mm", "phi_K_measured_deg", "K_predicted_N_per_mm",
                          "phi_K_predicted_deg", "frequency_hz", "amplitude_mm"):  # fmt: skip
                    if p.get(q) is not None:
                        cell.setdefault(q, []).append(p[q])
    return table


@dataclass(frozen=True)
class SpreadRow:
    """The specimens at one test point (K [N/mm], φ_K [deg]); the point's frequency [Hz] to 3
    significant digits and amplitude [mm] to 2, as the cases are grouped."""

    frequency_hz: float
    amplitude_mm: float
    specimens: int
    K_min: float
    K_max: float
    K_mean: float
    phi_min: float
    phi_max: float
    phi_mean: float
    K_model: float | None
    phi_model: float | None

    @property
    def K_spread_percent(self) -> float:
        """Highest minus lowest K, in per cent of the specimens' mean [%]."""
        return 100.0 * (self.K_max - self.K_min) / self.K_mean

    @property
    def phi_spread_deg(self) -> float:
        """Highest minus lowest φ_K [deg]."""
        return self.phi_max - self.phi_min


def spread_rows(outcomes: Sequence[Any]) -> list[SpreadRow]:
    """One row per test point that two or more specimens have, by amplitude then frequency."""
    rows = []
    for (f_key, x_key), specs in _by_point(outcomes).items():
        ks = [m for s in specs.values() if (m := _mean(s.get("K_measured_N_per_mm", [])))
              is not None]  # fmt: skip
        phis = [m for s in specs.values() if (m := _mean(s.get("phi_K_measured_deg", [])))
                is not None]  # fmt: skip
        if len(ks) < 2 or len(phis) < 2:
            continue
        k_model = [v for s in specs.values() for v in s.get("K_predicted_N_per_mm", [])]
        phi_model = [v for s in specs.values() for v in s.get("phi_K_predicted_deg", [])]
        rows.append(SpreadRow(
            float(f_key), float(x_key), len(ks), min(ks), max(ks), _mean(ks),
            min(phis), max(phis), _mean(phis), _mean(k_model), _mean(phi_model),
        ))  # fmt: skip
    return sorted(rows, key=lambda r: (r.amplitude_mm, r.frequency_hz))


def plot_specimens(outcomes: Sequence[Any], path: Any = None) -> Figure | None:
    """Each specimen's measured K(f) and φ_K(f), the specimens' spread shaded, the model dashed.

    Returns None when fewer than two specimens have points.
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from ..datasets.figures import save_figure

    groups = specimen_groups(outcomes)
    table = _by_point(outcomes)
    if len(groups) < 2 or not table:
        return None
    colour = {s: _COLOURS[i % len(_COLOURS)] for i, s in enumerate(groups)}
    amps = sorted({k[1] for k in table}, key=float)
    marker = {a: _MARKERS[i % len(_MARKERS)] for i, a in enumerate(amps)}
    fig = Figure(figsize=(9.0, 6.4), layout="constrained")
    ax_k, ax_p = fig.subplots(2, 1, sharex=True)
    rows = spread_rows(outcomes)
    for a in amps:
        for spec in groups:
            pts = sorted(
                (_mean(v["frequency_hz"]), _mean(v.get("K_measured_N_per_mm", [])),
                 _mean(v.get("phi_K_measured_deg", [])))
                for k, s in table.items() if k[1] == a and (v := s.get(spec))
            )  # fmt: skip
            if not pts:
                continue
            f, k_meas, phi_meas = zip(*pts, strict=True)
            style = {"marker": marker[a], "color": colour[spec], "ms": 5, "lw": 1.0}
            ax_k.plot(f, k_meas, **style)
            ax_p.plot(f, phi_meas, **style)
        sel = sorted((r for r in rows if r.amplitude_mm == float(a)), key=lambda r: r.frequency_hz)
        if len(sel) >= 1:
            f = [r.frequency_hz for r in sel]
            ax_k.fill_between(f, [r.K_min for r in sel], [r.K_max for r in sel], color="0.5",
                              alpha=0.2, lw=0)  # fmt: skip
            ax_p.fill_between(f, [r.phi_min for r in sel], [r.phi_max for r in sel],
                              color="0.5", alpha=0.2, lw=0)  # fmt: skip
            model = [(r.frequency_hz, r.K_model, r.phi_model) for r in sel if r.K_model]
            if model:
                fm, km, pm = zip(*model, strict=True)
                ax_k.plot(fm, km, color="k", ls="--", lw=1.0)
                ax_p.plot(fm, pm, color="k", ls="--", lw=1.0)
    ax_k.set_ylabel("K [N/mm]")
    ax_p.set_ylabel("φ_K [deg]")
    ax_p.set_xlabel("frequency [Hz]")
    for ax in (ax_k, ax_p):
        ax.grid(True, lw=0.3, alpha=0.6)
    handles: list[Any] = [Line2D([], [], color=colour[s], marker="o", lw=1.0, label=s)
                          for s in groups]  # fmt: skip
    handles += [Line2D([], [], color="0.4", marker=marker[a], lw=0, label=f"X = {a} mm")
                for a in amps]  # fmt: skip
    handles.append(Patch(color="0.5", alpha=0.35, label="spread of the specimens"))
    handles.append(Line2D([], [], color="k", ls="--", label="model (predicted)"))
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 5),
               frameon=False, fontsize=8)  # fmt: skip
    fig.suptitle(f"{len(groups)} specimens: measured K and φ_K against frequency")
    if path is not None:
        save_figure(fig, path)
    return fig
