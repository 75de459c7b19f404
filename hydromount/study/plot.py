"""The study's figure: K(f) and φ_K(f) of every variant at the smallest and largest amplitude."""

from __future__ import annotations

import numpy as np

from ..datasets.figures import save_figure

__all__ = ["plot_study"]

#: Above this many variants the lines are coloured by index with a colour bar, not a legend.
LEGEND_MAX = 10


def plot_study(spec, table, path):
    """Two panels, |K*| [N/mm] and φ_K [deg] against frequency [Hz]: one colour per variant,
    solid at the smallest amplitude and dashed at the largest (when there are two or more)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ak, ap) = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    n = len(spec.variants)
    cmap = plt.get_cmap("viridis" if n > LEGEND_MAX else "tab10")
    x_mm = spec.amplitudes_m * 1e3
    amps = [(x_mm[0], "-")] + ([(x_mm[-1], "--")] if len(x_mm) > 1 else [])
    for v in spec.variants:
        color = cmap(v.index / max(n - 1, 1)) if n > LEGEND_MAX else cmap(v.index % 10)
        rows = table[table["variant"] == v.index]
        for xa, style in amps:
            curve = rows[np.isclose(rows["amplitude [mm]"], xa)]
            label = v.label() if style == "-" and n <= LEGEND_MAX else None
            f = curve["frequency [Hz]"].to_numpy()
            ak.plot(f, curve["K [N/mm]"].to_numpy(), style, color=color, lw=1.2, label=label)
            ap.plot(f, curve["phi_K [deg]"].to_numpy(), style, color=color, lw=1.2)
    ak.set_xlabel("frequency [Hz]")
    ak.set_ylabel("|K*| [N/mm]")
    ap.set_xlabel("frequency [Hz]")
    ap.set_ylabel("φ_K [deg]")
    amp_text = f"solid X = {amps[0][0]:g} mm" + (f", dashed X = {amps[1][0]:g} mm"
                                                   if len(amps) > 1 else "")  # fmt: skip
    ak.set_title("dynamic stiffness")
    ap.set_title("loss angle")
    fig.suptitle(f"{spec.title}: {n} variants ({amp_text})")
    if n <= LEGEND_MAX:
        fig.legend(loc="outside right upper", fontsize="small", title="variant")
    else:
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, n - 1))
        fig.colorbar(sm, ax=ap, label="variant index")
    for a in (ak, ap):
        a.grid(True, alpha=0.3)
    p = save_figure(fig, path)
    plt.close(fig)
    return p
