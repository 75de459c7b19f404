"""The report's figures: the overview's points, markers and band; legends clear of the traces."""

from dataclasses import dataclass, field

import matplotlib
import numpy as np
import pytest

from hydromount.datasets import builtin_params
from hydromount.datasets.manifest import parse_thresholds
from hydromount.datasets.synthetic.timehistory import as_measured
from hydromount.reports.html import figure_png
from hydromount.reports.overview import case_points, plot_overview

matplotlib.use("Agg")


@dataclass
class _Outcome:
    name: str
    state: str
    points: list = field(default_factory=list)
    scores: dict = field(default_factory=dict)


def _point(f, a, k, p):
    return {
        "frequency_hz": f,
        "amplitude_mm": a,
        "K_error_percent": k,
        "phi_error_deg": p,
        "K_measured_N_per_mm": 500.0,
        "K_predicted_N_per_mm": 500.0 * (1 + k / 100),
        "phi_K_measured_deg": 40.0,
        "phi_K_predicted_deg": 40.0 + p,
    }


@pytest.fixture
def outcomes():
    return [
        _Outcome("a", "pass", [_point(10.0, 0.5, 1.0, 0.5)]),
        _Outcome("b", "fail", [_point(15.0, 0.5, 7.0, -0.5)]),
        _Outcome("c", "pass", [_point(15.0, 1.0, -2.0, 0.2)]),
        _Outcome("s", "pass", [_point(f, 1.0, 0.1 * f, -0.01 * f) for f in (2.0, 6.0, 10.0)]),
        _Outcome("e", "error"),  # no points: left out of the figure, not an error
    ]


def test_case_points_time_history_and_spectrum():
    th = {
        "K_error_percent": 2.5,
        "phi_error_deg": -1.0,
        "measured": {
            "frequency_hz": 9.9,
            "amplitude_mm": 0.5,
            "K_N_per_mm": 400.0,
            "phi_K_deg": 30.0,
        },
        "predicted": {"K_N_per_mm": 410.0, "phi_K_deg": 29.0},
    }
    (p,) = case_points(th)
    assert p == {
        "frequency_hz": 9.9,
        "amplitude_mm": 0.5,
        "K_error_percent": 2.5,
        "phi_error_deg": -1.0,
        "K_measured_N_per_mm": 400.0,
        "K_predicted_N_per_mm": 410.0,
        "phi_K_measured_deg": 30.0,
        "phi_K_predicted_deg": 29.0,
    }
    spec = {"points": [{"frequency_hz": 2.0, "amplitude_mm": 1.0, "K_error_percent": None}]}
    assert case_points(spec)[0]["frequency_hz"] == 2.0
    assert case_points(spec)[0]["phi_error_deg"] is None


def test_overview_markers_band_and_failures(outcomes):
    thresholds = parse_thresholds(
        {"max_abs_K_error_percent": 5.0, "max_phi_error_deg": 2.0}, "m.toml", "thresholds"
    )
    fig = plot_overview(outcomes, thresholds)
    ax_k, ax_p = fig.axes[0], fig.axes[1]
    assert len(fig.axes) == 4  # a spectrum is there: measured and predicted K(f), phi_K(f)
    # the band of |K error| <= 5 is shaded from -5 to +5
    (band,) = [p for p in ax_k.patches]
    ys = band.get_path().transformed(band.get_patch_transform()).vertices[:, 1]
    assert ys.min() == pytest.approx(-5.0)
    assert ys.max() == pytest.approx(5.0)
    # a one-sided limit (max_phi_error_deg = 2) shades from the axis bottom up to 2
    (band_p,) = ax_p.patches
    ys = band_p.get_path().transformed(band_p.get_patch_transform()).vertices[:, 1]
    assert ys.max() == pytest.approx(2.0)
    assert ys.min() == pytest.approx(ax_p.get_ylim()[0])
    # one line per case and amplitude; the amplitude sets the marker
    lines = [ln for ln in ax_k.get_lines() if ln.get_marker() not in ("None", None, "")]
    by_xy = {(tuple(ln.get_xdata()), tuple(np.round(ln.get_ydata(), 9))): ln for ln in lines}
    a, b, c = by_xy[((10.0,), (1.0,))], by_xy[((15.0,), (7.0,))], by_xy[((15.0,), (-2.0,))]
    assert a.get_marker() == b.get_marker() != c.get_marker()  # 0.5 mm vs 1 mm
    assert by_xy[((2.0, 6.0, 10.0), (0.2, 0.6, 1.0))].get_marker() == c.get_marker()
    # the failed case is drawn in red and named; the passed ones are not
    assert matplotlib.colors.to_hex(b.get_color()) == matplotlib.colors.to_hex("tab:red")
    assert matplotlib.colors.to_hex(a.get_color()) != matplotlib.colors.to_hex("tab:red")
    assert [t.get_text() for t in ax_k.texts] == ["b"]
    # the out-of-band failure stays in view
    assert ax_k.get_ylim()[1] > 7.0
    assert plot_overview([_Outcome("e", "error")], thresholds) is None


def _overlaps(a, b):
    return not (a.x1 <= b.x0 or b.x1 <= a.x0 or a.y1 <= b.y0 or b.y1 <= a.y0)


def test_history_figure_legend_is_outside_the_axes_and_names_x():
    from hydromount.compare import compare_histories
    from hydromount.simulate import steady_state

    params = builtin_params("kim-singh-1993-N")
    clean = steady_state(params, 12.0, 0.5e-3).to_timehistory()
    rec = as_measured(clean, cycles=3.5, sample_rate_hz=1500.0, seed=1, start_phase_rad=0.5)
    fig = compare_histories(rec, clean).plot()
    fig.canvas.draw()
    assert all(ax.get_legend() is None for ax in fig.axes)  # no legend on a trace
    (legend,) = fig.legends
    labels = [t.get_text() for t in legend.texts]
    assert labels[:2] == ["measured", "predicted"]
    assert labels[2].startswith("x(t)")
    box = legend.get_window_extent()
    for ax in fig.axes:
        assert not _overlaps(box, ax.get_window_extent()), ax.get_ylabel()
    # print size: 9 in wide, so on an A4 page (7.3 in of text width) 10 pt text stays > 8 pt
    assert fig.get_size_inches()[0] == pytest.approx(9.0)
    assert 7.3 / 9.0 * matplotlib.rcParams["font.size"] >= 8.0


def test_palette_png_is_smaller_and_same_size(outcomes):
    import io

    from PIL import Image

    fig = plot_overview(outcomes, {})
    full = io.BytesIO()
    fig.savefig(full, format="png", dpi=96)
    small = figure_png(fig)
    a, b = Image.open(io.BytesIO(full.getvalue())), Image.open(io.BytesIO(small))
    assert a.size == b.size
    assert b.mode == "P"
    assert len(small) < 0.6 * len(full.getvalue())
    # the palette keeps the pure colours of the lines: red and black survive
    rgb = np.asarray(b.convert("RGB")).reshape(-1, 3)
    assert (rgb == 0).all(axis=1).any()


def test_spectra_figure_legend_is_outside_the_axes():
    from hydromount.compare import compare_spectra
    from hydromount.datasets.sweepfile import SweepData

    f, a = np.meshgrid([2.0, 10.0, 20.0], [0.5e-3, 1.0e-3])
    data = {"frequency": f.ravel(), "amplitude": a.ravel(), "K": 3e5 + 1e4 * f.ravel()}
    data["phi_K"] = np.radians(10.0 + f.ravel())
    fig = compare_spectra(SweepData(data, path="m.csv"), SweepData(data, path="p.csv")).plot()
    fig.canvas.draw()
    assert all(ax.get_legend() is None for ax in fig.axes)
    (legend,) = fig.legends
    labels = [t.get_text() for t in legend.texts]
    assert labels == ["measured", "predicted", "X = 0.5 mm", "X = 1 mm"]
    for ax in fig.axes:
        assert not _overlaps(legend.get_window_extent(), ax.get_window_extent())


def test_overview_shades_a_cases_own_band_over_its_frequencies(outcomes):
    defaults = parse_thresholds({"max_abs_K_error_percent": 5.0}, "m.toml", "thresholds")
    own = parse_thresholds({"max_abs_K_error_percent": 10.0}, "m.toml", "thresholds")
    limits = {o.name: dict(defaults) for o in outcomes}
    limits["s"] = own  # the spectrum (2-10 Hz) has its own, wider, limit
    fig = plot_overview(outcomes, defaults, case_limits=limits)
    ax_k = fig.axes[0]
    hatched = [c for c in ax_k.collections if c.get_hatch()]
    (band,) = hatched  # one case differs from the default: one own band
    xs, ys = band.get_paths()[0].vertices.T
    pad = 0.015 * (15.0 - 2.0)  # the band reaches a little past the case's first/last point
    assert xs.min() == pytest.approx(2.0 - pad)
    assert xs.max() == pytest.approx(10.0 + pad)
    assert ys.min() == pytest.approx(-10.0)
    assert ys.max() == pytest.approx(10.0)
    assert ax_k.get_ylim()[0] < -10.0 < 10.0 < ax_k.get_ylim()[1]  # in view
    labels = [t.get_text() for t in fig.legends[0].texts]
    assert "a case's own limit band" in labels
    assert "default limit band" in labels
    # without a case of its own limit, no hatched band and no legend entry
    plain = plot_overview(outcomes, defaults, case_limits={o.name: defaults for o in outcomes})
    assert not [c for c in plain.axes[0].collections if c.get_hatch()]


def test_overview_legend_markers_are_filled_as_the_plot_draws_them(outcomes):
    fig = plot_overview(outcomes, {})
    legend = fig.legends[0]
    handles = {t.get_text(): h for t, h in zip(legend.texts, legend.legend_handles, strict=True)}
    # passed cases are drawn open, failed ones filled, measured filled and predicted open
    assert handles["pass (open)"].get_markerfacecolor() in ("white", "w")
    assert handles["fail or error (filled)"].get_markerfacecolor() not in ("white", "none")
    assert handles["measured"].get_markerfacecolor() not in ("white", "none")
    assert handles["predicted"].get_markerfacecolor() == "none"
    ax_k_meas = fig.axes[2]
    title = ax_k_meas.get_title()
    assert "black, filled" in title
    assert "red, open" in title


def test_spectra_figure_of_one_amplitude_has_two_colours():
    from hydromount.compare import compare_spectra
    from hydromount.datasets.sweepfile import SweepData

    f = np.array([2.0, 10.0, 20.0])
    data = {"frequency": f, "amplitude": np.full(3, 1e-3), "K": 3e5 + 1e4 * f}
    data["phi_K"] = np.radians(10.0 + f)
    fig = compare_spectra(SweepData(data, path="m.csv"), SweepData(data, path="p.csv")).plot()
    colours = {matplotlib.colors.to_hex(ln.get_color()) for ln in fig.axes[0].get_lines()}
    assert colours == {"#000000", matplotlib.colors.to_hex("tab:red")}
