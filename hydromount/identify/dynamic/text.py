"""The plain-text table of a dynamic fit (what ``hydromount fit dynamic`` prints)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .names import unit_of

if TYPE_CHECKING:
    from .result import DynamicFit

__all__ = ["fit_table"]


def _g(v: Any, fmt: str = ".5g") -> str:
    return "-" if v is None else format(v, fmt)


def _score_line(label: str, before: dict, after: dict) -> list[str]:
    if "F_T" in before:
        rows = [
            ("F_T fit [%]", (before["F_T"] or {}).get("fit_percent"),
             (after["F_T"] or {}).get("fit_percent")),
            ("p1 fit [%]", (before.get("p1") or {}).get("fit_percent"),
             (after.get("p1") or {}).get("fit_percent")),
            ("K error [%]", before.get("K_error_percent"), after.get("K_error_percent")),
            ("phi_K error [deg]", before.get("phi_error_deg"), after.get("phi_error_deg")),
            ("loop area error [%]", before.get("loop_area_error_percent"),
             after.get("loop_area_error_percent")),
        ]  # fmt: skip
    else:
        rows = [
            ("K error, worst [%]", before.get("K_error_percent"), after.get("K_error_percent")),
            ("K error, rms [%]", before.get("K_error_rms_percent"),
             after.get("K_error_rms_percent")),
            ("phi_K error, worst [deg]", before.get("phi_error_deg"), after.get("phi_error_deg")),
            ("phi_K error, rms [deg]", before.get("phi_error_rms_deg"),
             after.get("phi_error_rms_deg")),
        ]  # fmt: skip
    out = [f"  {label}"]
    out += [f"    {name:<26s} {_g(b, '10.4g')} -> {_g(a, '10.4g')}" for name, b, a in rows]
    return out


def fit_table(fit: DynamicFit) -> str:
    """Values ± standard errors with units, correlations, noise, scores before → after."""
    lines = [
        f"dynamic fit of {fit.start.name or 'mount'} to {len(fit.targets)} test(s): "
        f"{fit.evaluations} model evaluations in {fit.seconds:.1f} s "
        f"({'converged' if fit.success else 'NOT converged: ' + fit.message})",
        "",
        f"  {'parameter':<34s} {'start':>12s} {'fitted':>12s} {'stderr':>11s} {'rel':>7s}  unit",
    ]
    for j, n in enumerate(fit.names):
        v, se = fit.values[j], fit.stderr[j]
        rel = "-" if se is None or v == 0 else f"{100 * se / abs(v):.2g}%"
        lines.append(
            f"  {n:<34s} {fit.start_values[j]:12.6g} {v:12.6g} {_g(se, '11.3g')} {rel:>7s}  "
            f"{unit_of(n)}"
        )
        ci = (fit.confidence_intervals or {}).get(n)
        if ci:
            lines.append(
                f"  {'':<34s} 1σ [{ci['1sigma'][0]:.6g}, {ci['1sigma'][1]:.6g}]  "
                f"2σ [{ci['2sigma'][0]:.6g}, {ci['2sigma'][1]:.6g}] (lmfit.conf_interval)"
            )
    if fit.correlation is not None and len(fit.names) > 1:
        lines += ["", "  correlations:"]
        for i, a in enumerate(fit.names):
            for j in range(i + 1, len(fit.names)):
                lines.append(f"    {a} ~ {fit.names[j]}: {fit.correlation[i, j]:+.3f}")
    lines += ["", "  noise (sigma behind the error bars; rms residual after the fit):"]
    for b in fit.noise:
        unit = {"Pa": "kPa", "rad": "deg", "-": "%"}.get(b["unit"], b["unit"])
        k = {"Pa": 1e-3, "rad": 57.29577951308232, "-": 100.0}.get(b["unit"], 1.0)
        how = "given" if b["given"] else "from residuals"
        lines.append(
            f"    {b['file']} {b['signal']}: sigma {b['sigma'] * k:.4g} {unit} ({how}), "
            f"rms {b['rms_residual'] * k:.4g} {unit}, {b['points']} points"
        )
    from .evaluate import run_conditions

    notes = [(t.label, c.note) for t in fit.targets if (c := run_conditions(fit.start, t)[1])]
    if notes:
        lines += ["", "  conditions (each record at its own preload):"]
        lines += [f"    {label}: {note}" for label, note in notes]
    lines += ["", "  scores (comparator), before -> after:"]
    for label, before in fit.scores_before.items():
        lines += _score_line(label, before, fit.scores_after[label])
    for w in fit.warnings:
        lines.append(f"  warning: {w}")
    return "\n".join(lines)
