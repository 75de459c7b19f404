"""A study run serially: each variant's rows are that variant's sweep; an interrupted study
resumes from its variant files and ends with the same results; the command line."""

import json

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from study_files import write_study

from hydromount.cli import main
from hydromount.study import read_study, run_study


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    d = tmp_path_factory.mktemp("study")
    spec = read_study(write_study(d))
    return spec, run_study(spec, d / "out")


def test_rows_are_the_variants_sweeps(serial):
    from hydromount.simulate import sweep

    spec, result = serial
    table = result.table
    assert len(table) == 6 * 12
    v = spec.variants[3]
    truth = sweep(spec.base.with_values(v.values), spec.frequencies_hz, spec.amplitudes_m)
    rows = table[table["variant"] == 3]
    # the same computation in the same process; only the unit conversion's rounding (1 ulp)
    assert_allclose(rows["K [N/mm]"].to_numpy(), truth.K.ravel() / 1e3, rtol=1e-15)
    assert_allclose(rows["phi_K [deg]"].to_numpy(), np.degrees(truth.phi_K.ravel()), rtol=1e-15)
    assert (rows["track.paths.0.area_cm2"] == v.values["track.paths.0.area_cm2"]).all()
    assert list(table.columns[:5]) == ["variant", "track.paths.0.length_cm",
                                       "track.paths.0.area_cm2", "frequency [Hz]",
                                       "amplitude [mm]"]  # fmt: skip


def test_files_written(serial):
    from hydromount.datasets.paramfile import read_toml

    _spec, result = serial
    out = result.paths["parquet"].parent
    assert pd.read_parquet(out / "results.parquet").equals(result.table)
    csv = pd.read_csv(out / "results.csv", comment="#")
    assert np.allclose(csv["K [N/mm]"], result.table["K [N/mm]"], rtol=1e-15)  # repr round-trips
    record = read_toml(out / "study.toml")
    assert record["study"]["variants"] == 6
    assert len(record["variants"]) == 6
    assert (out / "study.png").read_bytes().startswith(b"\x89PNG")
    assert not [p for p in out.rglob("*.tmp*")]


def test_interrupted_study_resumes_to_the_same_results(serial, tmp_path):
    spec, full = serial
    seen = []

    def stop_after_two(n):
        seen.append(n)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(spec, tmp_path, progress=stop_after_two)
    assert len(list((tmp_path / "variants").glob("*.parquet"))) == 2
    assert not (tmp_path / "results.parquet").exists()  # no result before the study ends
    again = run_study(spec, tmp_path, figure=False)
    assert again.reused == 2
    assert again.table.equals(full.table)


def test_cli_study_json_and_rerun(tmp_path, capsys):
    path = write_study(tmp_path)
    out = tmp_path / "out"
    assert main(["study", str(path), "-o", str(out), "--json", "--no-figure"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert (d["variants"], d["rows"], d["reused_variants"]) == (6, 72, 0)
    assert main(["study", str(path), "-o", str(out), "--json", "--no-figure"]) == 0
    assert json.loads(capsys.readouterr().out)["reused_variants"] == 6


def test_cli_bad_scheduler_exit_2(tmp_path, capsys):
    path = write_study(tmp_path)
    assert main(["study", str(path), "-o", str(tmp_path), "--scheduler", "nowhere"]) == 2
    assert "scheduler" in capsys.readouterr().err


def test_a_failed_variant_is_its_rows_status(tmp_path, monkeypatch):
    import hydromount.simulate
    from hydromount.errors import DomainError

    real = hydromount.simulate.sweep

    def sweep(params, f, x, **kw):  # the variant with the longest track cannot be solved
        if params.get("track.paths.0.length_cm") == 20.0:
            raise DomainError("V2 left its domain (stand-in)")
        return real(params, f, x, **kw)

    monkeypatch.setattr(hydromount.simulate, "sweep", sweep)
    spec = read_study(write_study(tmp_path))
    result = run_study(spec, tmp_path / "out", figure=True)
    bad = result.table[result.table["track.paths.0.length_cm"] == 20.0]
    assert len(bad) == 24  # 2 variants × 12 points, none dropped
    assert bad["status"].str.startswith("failed: DomainError: V2 left").all()
    assert bad["K [N/mm]"].isna().all()
    assert (result.table[result.table["track.paths.0.length_cm"] < 20.0]["status"] == "ok").all()
    assert result.to_dict()["failed_variants"] == 2
