"""Figures of the simulator: the paper's Fig. 6/8 views of a steady state, Figs. 9–10 of sweeps.

matplotlib is imported here only, with the Agg backend (files, no display).
"""

from __future__ import annotations

import numpy as np

from ..datasets.figures import save_figure

__all__ = ["plot_drive", "plot_steady_state", "plot_sweep_results"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path):
    if path is not None:
        p = save_figure(fig, path)
        _pyplot().close(fig)
        return p
    return fig


def plot_steady_state(ss, path=None):
    """x(t) and F_T(t), the F_T–x loop, p1(t) and the p1–x loop (Figs. 6 and 8).

    Returns the saved path, or the figure when ``path`` is None.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(2, 2, figsize=(10, 7.5))
    t_ms = ss.t * 1e3
    x_mm = ss.x * 1e3
    a = ax[0, 0]
    a.plot(t_ms, ss.F_T, "C0", label="F_T")
    a.set_xlabel("t [ms]")
    a.set_ylabel("F_T [N]", color="C0")
    b = a.twinx()
    b.plot(t_ms, x_mm, "C1--", label="x")
    b.set_ylabel("x [mm]", color="C1")
    a.set_title("transmitted force and stroke")
    ax[0, 1].plot(x_mm, ss.F_T, "C0")
    ax[0, 1].set_xlabel("x [mm]")
    ax[0, 1].set_ylabel("F_T [N]")
    ax[0, 1].set_title(f"F_T–x loop (K = {ss.K_N_m / 1e3:.4g} N/mm, φ_K = "
                       f"{np.degrees(ss.phi_K_rad):.2f}°)")  # fmt: skip
    p_atm = ss.p_atm_pa / 1e3
    ax[1, 0].plot(t_ms, ss.p1 / 1e3, "C2")
    ax[1, 0].axhline(p_atm, color="0.6", lw=0.8, ls=":")
    ax[1, 0].set_xlabel("t [ms]")
    ax[1, 0].set_ylabel("p1 [kPa, abs]")
    ax[1, 0].set_title(f"upper chamber pressure (min {ss.p1_min_pa / 1e3:.4g} kPa)")
    ax[1, 1].plot(x_mm, ss.p1 / 1e3, "C2")
    ax[1, 1].axhline(p_atm, color="0.6", lw=0.8, ls=":")
    ax[1, 1].set_xlabel("x [mm]")
    ax[1, 1].set_ylabel("p1 [kPa, abs]")
    ax[1, 1].set_title("p1–x loop")
    for a in ax.flat:
        a.grid(alpha=0.3)
    fig.suptitle(f"{ss.params_name or 'mount'}: f = {ss.frequency_hz:g} Hz, "
                 f"X = {ss.amplitude_m * 1e3:g} mm (predicted)")  # fmt: skip
    fig.tight_layout()
    return _save(fig, path)


def plot_sweep_results(results, path=None, labels=None):
    """K(f) and φ_K(f), one curve per amplitude and parameter set (Figs. 9–10)."""
    plt = _pyplot()
    fig, (ak, ap) = plt.subplots(2, 1, figsize=(8, 8), sharex=True)
    styles = ["-", "--", ":", "-."]
    labels = labels or [r.params_name or f"set {i + 1}" for i, r in enumerate(results)]
    for i, (r, lab) in enumerate(zip(results, labels, strict=True)):
        cmap = plt.get_cmap("viridis")
        na = len(r.amplitudes_m)
        for j, x in enumerate(r.amplitudes_m):
            color = cmap(j / max(na - 1, 1)) if len(results) == 1 else f"C{i}"
            alpha = 1.0 if len(results) == 1 else 0.35 + 0.65 * (j + 1) / na
            if len(results) == 1:  # one set: its name goes in the title
                name = f"X = {x * 1e3:g} mm"
            else:
                name = f"{lab}, X = {x * 1e3:g} mm" if na <= 4 else None
            if name is None and j == na - 1:
                name = f"{lab} (X = {r.amplitudes_m[0] * 1e3:g}–{x * 1e3:g} mm)"
            kw = {"color": color, "ls": styles[i % len(styles)], "alpha": alpha, "label": name}
            ak.plot(r.frequencies_hz, r.K[:, j] / 1e3, **kw)
            ap.plot(r.frequencies_hz, np.degrees(r.phi_K[:, j]), **kw)
    ak.set_ylabel("K [N/mm]")
    ap.set_ylabel("φ_K [deg]")
    ap.set_xlabel("f [Hz]")
    title = "dynamic stiffness (predicted)"
    ak.set_title(f"{title}: {labels[0]}" if len(results) == 1 else title, fontsize=10)
    for a in (ak, ap):
        a.grid(alpha=0.3)
    ak.legend(fontsize=7, ncol=1 if len(results) == 1 else 2, loc="upper left")  # K rises with f
    fig.tight_layout()
    return _save(fig, path)


def plot_drive(result, path=None):
    """A drive's response: x(t), F_T(t), p1(t) over the record and the F_T–x loop.

    Returns the saved path, or the figure when ``path`` is None.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(2, 2, figsize=(11, 7.5))
    t = result.t
    x_mm = result.x * 1e3
    ax[0, 0].plot(t, x_mm, "C1", lw=0.7)
    ax[0, 0].set_ylabel("x [mm]")
    ax[0, 0].set_title("the drive: stroke about the static position")
    ax[1, 0].plot(t, result.F_T, "C0", lw=0.7)
    ax[1, 0].set_ylabel("F_T [N]")
    ax[1, 0].set_title("transmitted force about the preload")
    ax[1, 1].plot(t, result.p1 / 1e3, "C2", lw=0.7)
    ax[1, 1].set_ylabel("p1 [kPa, abs]")
    ax[1, 1].set_title(f"upper chamber pressure (min {result.p1.min() / 1e3:.4g} kPa)")
    for a in (ax[0, 0], ax[1, 0], ax[1, 1]):
        a.set_xlabel("t [s]")
    ax[0, 1].plot(x_mm, result.F_T, "C0", lw=0.5)
    ax[0, 1].set_xlabel("x [mm]")
    ax[0, 1].set_ylabel("F_T [N]")
    ax[0, 1].set_title("F_T–x")
    for a in ax.flat:
        a.grid(alpha=0.3)
    fig.suptitle(f"{result.params_name or 'mount'}: a drive of {len(t)} samples, "
                 f"{t[-1] - t[0]:.4g} s (predicted; {result.model})")  # fmt: skip
    fig.tight_layout()
    return _save(fig, path)
