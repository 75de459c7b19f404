"""Plain-text tables (with units) of a comparison's ``to_dict()``: what ``compare`` prints."""

from __future__ import annotations

from typing import Any

__all__ = ["compare_table", "spectra_table"]


def _f(v: Any, fmt: str = ".4g") -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return format(v, fmt)
    return str(v)


def _rows(rows: list[tuple[str, ...]]) -> list[str]:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    out = []
    for r in rows:
        cells = [c.rjust(w) for c, w in zip(r, widths, strict=True)]
        cells[0] = r[0].ljust(widths[0])
        out.append("  ".join(cells))
    return out


def _left_out(side: str, rows: list[dict]) -> list[str]:
    if not rows:
        return []
    out = [f"{side}: {len(rows)} rows left out"]
    out += [f"  line {r['row']}: {r['reason']}" for r in rows[:10]]
    if len(rows) > 10:
        out.append(f"  ... and {len(rows) - 10} more (see --json)")
    return out


def compare_table(d: dict[str, Any]) -> str:
    """The ``compare`` table of a time-history pair."""
    m, p = d["measured"], d["predicted"]

    def side(key: str, fmt: str = ".4g") -> tuple[str, str]:
        return _f(m[key], fmt), _f(p[key], fmt)

    h2 = (_f(m["F_T_harmonics_percent"].get("2")), _f(p["F_T_harmonics_percent"].get("2")))
    h3 = (_f(m["F_T_harmonics_percent"].get("3")), _f(p["F_T_harmonics_percent"].get("3")))
    rows = [
        ("", "measured", "predicted", "error"),
        ("frequency [Hz]", *side("frequency_hz", ".6g"), ""),
        ("amplitude X [mm]", *side("amplitude_mm"), ""),
        ("sine-fit residual of x [%]", *side("sine_fit_residual_percent", ".3g"), ""),
        ("cycles in record [-]", *side("cycles_in_record", ".3g"), ""),
        ("settled cycles used [-]", *side("cycles_used", "d"), ""),
        ("K [N/mm]", *side("K_N_per_mm"), _f(d["K_error_percent"], "+.3g") + " %"),
        ("phi_K [deg]", *side("phi_K_deg"), _f(d["phi_error_deg"], "+.3g") + " deg"),
        (
            "loss angle from W [deg]",
            *side("loss_angle_energy_deg"),
            _f(d["loss_angle_energy_error_deg"], "+.3g") + " deg",
        ),
        ("loop area W [J]", *side("loop_area_J"), _f(d["loop_area_error_percent"], "+.3g") + " %"),
        ("F_T mean [N]", *side("F_T_mean_N"), "removed" if not d["keep_mean"] else "kept"),
        ("F_T harmonic 2 [% of F_T1]", *h2, "ratio " + _f(d["harmonic_ratio_2"], ".3g")),
        ("F_T harmonic 3 [% of F_T1]", *h3, "ratio " + _f(d["harmonic_ratio_3"], ".3g")),
        ("p1 min [kPa]", *side("p1_min_kPa"), _f(d["p1_min_error_kPa"], "+.3g") + " kPa"),
    ]
    p1 = d["p1"] or {"nrmse": None, "fit_percent": None}
    scores = [
        ("score", "F_T", "p1"),
        ("nrmse [-]", _f(d["F_T"]["nrmse"], ".3g"), _f(p1["nrmse"], ".3g")),
        ("fit [%]", _f(d["F_T"]["fit_percent"], ".4g"), _f(p1["fit_percent"], ".4g")),
        ("loop shape distance [-]", _f(d["loop_shape_distance"], ".3g"), ""),
    ]
    lines = [f"measured:  {m['file']}", f"predicted: {p['file']}", ""]
    lines += [*_rows(rows), "", *_rows(scores)]
    if d["loss_angle_flag"]:
        lines += [
            "",
            "note: the loss angle from the loop area differs from phi_K by more than 2 deg: "
            "the loop is not described by its first harmonic",
        ]
    lines += _left_out("measured", m["rows_left_out"]) + _left_out("predicted", p["rows_left_out"])
    return "\n".join(lines)


def spectra_table(d: dict[str, Any]) -> str:
    """The ``compare`` table of a spectra pair."""
    rows = [
        (
            "frequency [Hz]",
            "X [mm]",
            "K meas [N/mm]",
            "K pred [N/mm]",
            "K err [%]",
            "phi meas [deg]",
            "phi pred [deg]",
            "phi err [deg]",
            "",
        )
    ]
    for p in d["points"]:
        rows.append(
            (
                _f(p["frequency_hz"], ".5g"),
                _f(p["amplitude_mm"], ".4g"),
                _f(p["K_measured_N_per_mm"]),
                _f(p["K_predicted_N_per_mm"]),
                _f(p["K_error_percent"], "+.3g"),
                _f(p["phi_K_measured_deg"]),
                _f(p["phi_K_predicted_deg"]),
                _f(p["phi_error_deg"], "+.3g"),
                "interpolated" if p["interpolated"] else "",
            )
        )
    wk, wp = d["worst_K_error_at"], d["worst_phi_error_at"]
    lines = [f"measured:  {d['measured']['file']}", f"predicted: {d['predicted']['file']}", ""]
    lines += _rows(rows)
    lines += [
        "",
        f"worst K error   {_f(d['K_error_percent'], '+.3g')} % at {wk['frequency_hz']:.5g} Hz, "
        f"X = {wk['amplitude_mm']:.4g} mm (rms {_f(d['K_error_rms_percent'], '.3g')} %)",
        f"worst phi error {_f(d['phi_error_deg'], '+.3g')} deg at {wp['frequency_hz']:.5g} Hz, "
        f"X = {wp['amplitude_mm']:.4g} mm (rms {_f(d['phi_error_rms_deg'], '.3g')} deg)",
        f"points compared {d['points_compared']} ({d['points_interpolated']} interpolated "
        "in frequency)",
    ]
    if d["points_left_out"]:
        lines.append(f"measured points left out: {len(d['points_left_out'])}")
        lines += [
            f"  {q['frequency_hz']:.5g} Hz, X = {q['amplitude_mm']:.4g} mm: {q['reason']}"
            for q in d["points_left_out"]
        ]
    lines += _left_out("measured", d["measured"]["rows_left_out"])
    lines += _left_out("predicted", d["predicted"]["rows_left_out"])
    return "\n".join(lines)
