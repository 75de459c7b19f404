"""The notebook API: top-level verbs, cheap import, fit results into build_params, DataFrames."""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

import hydromount
from hydromount.errors import InputError
from hydromount.identify.dynamic.names import free_names, validate_free, with_free

SAMPLES = Path(hydromount.__file__).parent / "datasets" / "data" / "samples"
VERBS = ("fit_compliance", "fit_track", "fit_rubber", "build_params", "load_params",
         "equilibrium", "simulate", "sweep", "compare", "fit_dynamic", "run_report", "study",
         "tune", "export")  # fmt: skip


def test_import_is_cheap_and_the_ten_verbs_are_there():
    code = (
        "import sys, hydromount; heavy = [m for m in ('scipy', 'lmfit', 'numba', 'pandas') "
        "if m in sys.modules]; print(heavy)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    for verb in VERBS:
        assert callable(getattr(hydromount, verb)), verb
    assert set(VERBS) <= set(dir(hydromount))


@pytest.fixture(scope="module")
def fits():
    up = hydromount.fit_compliance(SAMPLES / "compliance-upper.csv")
    lo = hydromount.fit_compliance([SAMPLES / "compliance-lower.csv"])
    tr = hydromount.fit_track([SAMPLES / "track-N1.csv", SAMPLES / "track-N2.csv"])
    rb = hydromount.fit_rubber(SAMPLES / "rubber.csv")
    return up, lo, tr, rb


def test_build_params_from_fit_results_equals_build_from_their_fragments(fits, tmp_path):
    from hydromount.identify.fragments import rubber_fragment, track_fragment

    up, lo, tr, rb = fits
    a = hydromount.build_params(up, lo, tr, rb, preload_N=-1000.0)
    b = hydromount.build_params(
        up.to_fragment(),
        lo.to_fragment(),
        track_fragment(tr),
        rubber_fragment(rb),
        preload_N=-1000.0,
    )
    da, db = a.to_dict(), b.to_dict()
    da.pop("provenance"), db.pop("provenance")
    assert da == db
    # the test files' metadata lines reach the mount's provenance
    assert a.provenance["metadata"]["upper"]["specimen"] == "synthetic"
    assert a.provenance["metadata"]["track"]["N1"]["temperature"] == "40 degC"
    with pytest.raises(InputError, match="not an upper-chamber fragment"):
        hydromount.build_params(lo, lo, tr)
    with pytest.raises(InputError, match="expected a track fragment"):
        hydromount.build_params(up, lo, 3.0)


def test_to_pandas_columns_and_short_reprs(fits):
    up, _lo, tr, rb = fits
    df = up.to_pandas()
    assert list(df.columns) == ["volume [cc]", "p_gauge [kPa]", "residual [kPa]", "run"]
    assert len(df) == up.rows_used
    assert_allclose(df["residual [kPa]"], up.residual_kPa, rtol=0, atol=0)
    assert list(tr[0].to_pandas().columns) == ["q [lpm]", "dp [kPa]"]
    assert_allclose(rb.to_pandas()["k_r [N/mm]"], rb.stiffness_N_m / 1e3, rtol=1e-15)
    for obj in (up, tr[0], rb):
        text = repr(obj)
        assert len(text) < 300, text
        assert "array(" not in text, text


def test_simulate_and_sweep_speak_the_command_lines_units():
    s = hydromount.simulate("kim-singh-1993-N", 10.0, 0.5, samples_per_cycle=128)
    df = s.to_pandas()
    assert list(df.columns[:3]) == ["t [s]", "x [mm]", "F_T [N]"]
    # x = X sin ωt with X = 0.5 mm
    assert_allclose(df["x [mm]"].abs().max(), 0.5, rtol=1e-3)
    eq = hydromount.equilibrium("kim-singh-1993-N")
    assert_allclose(eq.to_pandas()["V2 [cc]"][0], eq.V2_m3 * 1e6, rtol=1e-15)
    assert "SteadyState(" in repr(s)
    assert len(repr(s)) < 300


def test_sets_command_lists_the_builtin_sets(capsys):
    from hydromount.cli import main
    from hydromount.datasets.paramfile import BUILTIN_SETS

    assert main(["sets", "--json"]) == 0
    sets = json.loads(capsys.readouterr().out)
    assert [s["name"] for s in sets] == list(BUILTIN_SETS)
    assert main(["sets"]) == 0
    assert capsys.readouterr().out.count("\n") == len(BUILTIN_SETS)
    # each description is whole sentences, and cites only files that ship with the repository
    root = Path(__file__).resolve().parents[2]
    for s in sets:
        assert s["description"].endswith("."), s
        assert "DESIGN.md" not in s["description"], s
        for doc in re.findall(r"docs/[\w-]+\.md", s["description"]):
            assert (root / doc).exists(), doc
    descriptions = {s["name"]: s["description"] for s in sets}
    assert descriptions["kim-singh-1993-N-decoupler"] == (
        "Kim & Singh (1993), channel code N, plus an illustrative decoupler plate "
        "(docs/decoupler.md)."
    )


def test_tabulated_rubber_is_freed_by_one_scale_per_table(fits):
    up, lo, tr, rb = fits
    p = hydromount.build_params(up, lo, tr, rb)
    names = free_names(p)
    assert "rubber.stiffness_scale" in names
    assert "rubber.damping_scale" in names
    assert not any("exponents" in n or "stderr" in n or "covariance" in n for n in names)
    assert not any(n.startswith("rubber.damping_N_s_m") for n in names)
    with pytest.raises(InputError, match=r"is a table .*rubber\.damping_scale"):
        validate_free(p, ["rubber.damping_N_s_m"])
    with pytest.raises(InputError, match="cannot be freed"):
        validate_free(p, ["upper_chamber.exponents.0"])
    q = with_free(p, {"rubber.damping_scale": 1.5, "upper_chamber.trapped_air_cc": 0.03})
    assert_allclose(q.rubber.damping_N_s_m, 1.5 * np.asarray(p.rubber.damping_N_s_m), rtol=1e-15)
    assert_allclose(q.rubber.stiffness_N_m, p.rubber.stiffness_N_m, rtol=0)
    assert q.upper_chamber.trapped_air_cc == 0.03
    paper = hydromount.datasets.load_params("kim-singh-1993-N")  # constant k_r, b_r
    with pytest.raises(InputError, match="not a table"):
        validate_free(paper, ["rubber.damping_scale"])


def test_compare_is_callable_and_its_frame_holds_both_sides():
    measured = SAMPLES / "measured" / "N_10Hz_0.5mm.csv"
    result = hydromount.compare(measured, "kim-singh-1993-N")
    df = result.to_pandas()
    assert list(df.columns) == [
        "t [s]", "x [mm]", "F_T [N]", "F_T_predicted [N]", "p1 [kPa]", "p1_predicted [kPa]"
    ]  # fmt: skip
    assert len(df) == len(result.measured.t)
    # the frame is the compared window, in the CSV's units
    assert_allclose(df["x [mm]"], result.measured.x * 1e3, rtol=1e-15)
    assert_allclose(df["F_T_predicted [N]"], result.aligned["F_T"], rtol=0)
    assert "CompareResult(" in repr(result)


def test_read_kind_reads_only_the_metadata(tmp_path):
    from hydromount.datasets.table import read_kind

    f = tmp_path / "s.csv"
    f.write_text("# hydromount: sweep\nfrequency [Hz]\n" + "x\n" * 10)  # bad rows: not read
    assert read_kind(f, ("timehistory", "sweep")) == "sweep"
    with pytest.raises(InputError, match="this is a 'sweep' file"):
        read_kind(f, ("timehistory",))
    with pytest.raises(InputError, match="no such file"):
        read_kind(tmp_path / "nope.csv", ("sweep",))


def test_fit_track_returns_a_table_of_its_paths(fits):
    _up, _lo, tr, _rb = fits
    from hydromount.identify.track import TrackFits

    assert isinstance(tr, TrackFits)
    assert isinstance(tr, list)
    df = tr.to_pandas()
    assert list(df["path"]) == ["N1", "N2"]
    # the table holds the fits' own numbers, unrounded (the same floats: no tolerance)
    assert list(df["k [kPa/lpm^2]"]) == [f.k_kPa_per_lpm2 for f in tr]
    assert list(df["C_du [-]"]) == [f.discharge_coefficient for f in tr]
    assert list(df["rows used"]) == [f.rows_used for f in tr]
    assert tr.to_dict() == [f.to_dict() for f in tr]
    assert tr.summary().count("channel N") == 2
    assert repr(tr) == "TrackFits(paths=['N1', 'N2'], law='quadratic', rows_used=[36, 36])"


def test_load_params_and_the_registered_subpackages_are_verbs():
    import hydromount.export  # the subpackage imported first: still the verb
    import hydromount.study

    assert hydromount.load_params("kim-singh-1993-N").name == "kim-singh-1993-N"
    assert callable(hydromount.export)
    assert callable(hydromount.study)
    assert hydromount.export.stiffness_table is not None  # ... and still the subpackage
    assert hydromount.study.read_study is not None


@pytest.mark.slow
def test_study_tune_export_verbs_write_what_the_commands_write(tmp_path):
    spec = tmp_path / "study.toml"
    spec.write_text(
        'base = "kim-singh-1993-N"\n[grid]\nfrequency = "5:15:3"\namplitude = "0.5:0.5:1"\n'
        '[[vary]]\nname = "track.paths.0.length_cm"\nvalues = [14.0, 16.1]\n',
        encoding="utf-8",
    )
    result = hydromount.study(spec, tmp_path / "study")
    table = result.to_pandas()
    assert len(table) == 2 * 3  # 2 variants x 3 frequencies x 1 amplitude
    written = pd.read_csv(tmp_path / "study" / "results.csv", comment="#")
    assert list(written.columns) == list(table.columns)
    assert len(repr(result)) <= 300, repr(result)

    tuned = hydromount.tune(
        "kim-singh-1993-N", "track.paths.0.length_cm", {"peak_loss_frequency_Hz": 12}
    )
    frame = tuned.to_pandas()
    assert list(frame["target"]) == ["peak_loss_frequency_Hz"]
    # tune's own tolerance (1 % of the target, its default) is what "met" means
    assert_allclose(frame["achieved"][0], 12.0, rtol=0.01)
    assert bool(frame["met"][0])
    assert len(repr(tuned)) <= 300, repr(tuned)

    out = tmp_path / "K.csv"
    k = hydromount.export("kim-singh-1993-N", out, frequencies_hz=[5, 10], amplitudes_mm=[1.0])
    back = pd.read_csv(out, comment="#")
    assert list(back["frequency [Hz]"]) == [5.0, 10.0]
    # the CSV holds the table's K to the digits it writes (10 significant)
    assert_allclose(back["K [N/mm]"], np.asarray(k.values["K"]) * 1e-3, rtol=1e-9)
    with pytest.raises(InputError, match="format"):
        hydromount.export("kim-singh-1993-N", tmp_path / "x.bin", format="bin")


def test_compare_results_have_short_reprs():
    """A repr is a line to read in a notebook: at most 300 characters, the file's name (not
    its folders) and the key scores."""
    record = hydromount.compare(SAMPLES / "measured" / "N_15Hz_0.5mm.csv", "kim-singh-1993-N")
    spectrum = hydromount.compare(SAMPLES / "measured" / "N_spectrum_1mm.csv", "kim-singh-1993-N")
    for obj in (record, spectrum):
        text = repr(obj)
        assert len(text) <= 300, text
        assert str(SAMPLES) not in text, text
    assert repr(record).startswith("CompareResult(measured='N_15Hz_0.5mm.csv'")
    assert "F_T_fit_percent=" in repr(record)
    assert "K_error_percent=" in repr(spectrum)
