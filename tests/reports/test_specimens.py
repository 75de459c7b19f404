"""Cases grouped by specimen: the spread of their measured K and φ_K at each shared point."""

from dataclasses import dataclass, field

import matplotlib
import pytest
from numpy.testing import assert_allclose
from report_checks import read_scores

from hydromount.cli import main
from hydromount.datasets import builtin_params
from hydromount.datasets.synthetic.timehistory import as_measured
from hydromount.datasets.timehistory import write_timehistory
from hydromount.errors import InputError
from hydromount.reports.specimens import plot_specimens, specimen_groups, spread_rows
from hydromount.simulate import steady_state

matplotlib.use("Agg")


@dataclass
class _O:
    name: str
    specimen: str | None
    points: list = field(default_factory=list)
    state: str = "pass"


def _p(f, x, k, phi, k_model=None, phi_model=None):
    return {"frequency_hz": f, "amplitude_mm": x, "K_measured_N_per_mm": k,
            "phi_K_measured_deg": phi, "K_predicted_N_per_mm": k_model,
            "phi_K_predicted_deg": phi_model}  # fmt: skip


def test_spread_at_each_point_two_specimens_share():
    outcomes = [
        _O("a10", "S1", [_p(10.0, 0.5, 100.0, 40.0, 105.0, 41.0)]),
        _O("b10", "S2", [_p(10.00002, 0.49998, 120.0, 44.0, 105.0, 41.0)]),  # the same point
        _O("c10", "S3", [_p(10.0, 0.5, 110.0, 42.0, 105.0, 41.0)]),
        _O("a20", "S1", [_p(20.0, 0.5, 300.0, 10.0)]),  # one specimen only: no spread row
        _O("n", None, [_p(10.0, 0.5, 999.0, 99.0)]),  # no specimen: not grouped
    ]
    assert list(specimen_groups(outcomes)) == ["S1", "S2", "S3"]
    (row,) = spread_rows(outcomes)
    assert row.specimens == 3
    # exact sums of three numbers: the numbers themselves, no tolerance needed beyond rounding
    assert (row.K_min, row.K_max, row.K_mean) == (100.0, 120.0, 110.0)
    assert_allclose(row.K_spread_percent, 100 * 20 / 110, rtol=1e-15)
    assert (row.phi_min, row.phi_max, row.phi_spread_deg) == (40.0, 44.0, 4.0)
    assert (row.K_model, row.phi_model) == (105.0, 41.0)
    fig = plot_specimens(outcomes)
    labels = [t.get_text() for t in fig.legends[0].texts]
    assert labels[:3] == ["S1", "S2", "S3"]
    assert "spread of the specimens" in labels
    assert plot_specimens(outcomes[:1]) is None  # one specimen: nothing to spread


def test_manifest_specimen_must_be_a_string(tmp_path):
    from hydromount.datasets.manifest import read_manifest

    m = tmp_path / "m.toml"
    m.write_text('title = "t"\n[[cases]]\nmeasured = "a.csv"\nparams = "kim-singh-1993-N"\n'
                 "specimen = 3\n")  # fmt: skip
    with pytest.raises(InputError, match=r"cases\.0\.specimen"):
        read_manifest(m)
    m.write_text('title = "t"\n[[cases]]\nmeasured = "a.csv"\nparams = "kim-singh-1993-N"\n'
                 'specimen = " S1 "\n')  # fmt: skip
    assert read_manifest(m).cases[0].specimen == "S1"


@pytest.mark.slow
def test_report_groups_the_specimens(tmp_path):
    """Two specimens of one part, differing in trapped air (0.025 and 0.035 cc), each at 8 Hz."""
    params = builtin_params("kim-singh-1993-N")
    cases = []
    for i, air in enumerate((0.025, 0.035)):
        p = params.with_values({"upper_chamber.trapped_air_cc": air})
        clean = steady_state(p, 8.0, 0.5e-3).to_timehistory()
        rec = as_measured(clean, cycles=4.5, sample_rate_hz=1500.0, seed=i, start_phase_rad=1.0)
        write_timehistory(tmp_path / f"s{i}.csv", rec)
        cases.append(f'[[cases]]\nname = "S{i} 8 Hz"\nmeasured = "s{i}.csv"\n'
                     f'params = "kim-singh-1993-N"\nspecimen = "S{i}"\n')  # fmt: skip
    (tmp_path / "m.toml").write_text('title = "Two specimens"\n' + "".join(cases))
    assert main(["report", str(tmp_path / "m.toml"), "-o", str(tmp_path / "out")]) == 0
    rows = read_scores(tmp_path / "out" / "scores-all.csv")
    assert [rows[f"S{i} 8 Hz"]["specimen"] for i in (0, 1)] == ["S0", "S1"]
    k = sorted(float(rows[f"S{i} 8 Hz"]["measured_K_N_per_mm"]) for i in (0, 1))
    html = (tmp_path / "out" / "index.html").read_text(encoding="utf-8")
    assert '<h2 id="specimens">Specimens</h2>' in html
    assert 'alt="specimens: measured K and phi_K against frequency"' in html
    # the spread row's K min and max are the two specimens' measured K (4 digits on the page)
    assert f'data-label="K min [N/mm]">{k[0]:.4g}</td>' in html
    assert f'data-label="K max [N/mm]">{k[1]:.4g}</td>' in html
    assert k[1] > k[0] * 1.001  # the extra air shows: the spread is not the noise's
