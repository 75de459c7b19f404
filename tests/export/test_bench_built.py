"""Exports of mounts built from bench fits (issue 25): the demo's mount and a `fit dynamic` result.

A mount built from the shipped bench files carries what the built-in sets do not: fit
uncertainties among its numeric entries (``covariance_kPa2``, a list of lists), a long
``[provenance]`` (every fragment, bench file and fit, and after ``fit dynamic`` its records,
noise, covariance and scores), and a rubber given as a frequency table.  Its K table must read
back, its FMU must pass fmpy's validator, and the FMU must reproduce ``simulate``.
"""

import contextlib
import io
import json
import warnings

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy", reason="fmpy is in the test extra")
from fmpy import read_model_description  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402
from fmu_runs import fmu_run  # noqa: E402

from hydromount.cli import main  # noqa: E402
from hydromount.datasets import load_params  # noqa: E402
from hydromount.datasets._cells import MAX_CELL_CHARS  # noqa: E402
from hydromount.datasets.compliance import read_compliance  # noqa: E402
from hydromount.datasets.paramfile import save_params, write_toml  # noqa: E402
from hydromount.datasets.provenance import sha256  # noqa: E402
from hydromount.datasets.rubber import read_rubber  # noqa: E402
from hydromount.datasets.track import read_track  # noqa: E402
from hydromount.errors import RangeWarning  # noqa: E402
from hydromount.export.slave import fmi_name  # noqa: E402
from hydromount.identify.build import build_params  # noqa: E402
from hydromount.identify.compliance import fit_compliance  # noqa: E402
from hydromount.identify.fragments import rubber_fragment, track_fragment  # noqa: E402
from hydromount.identify.rubber import fit_rubber  # noqa: E402
from hydromount.identify.track import fit_track  # noqa: E402
from hydromount.reports.demo import sample_files  # noqa: E402
from hydromount.simulate import steady_state  # noqa: E402
from hydromount.simulate.drive import simulate_drive  # noqa: E402

MOUNTS = ("demo", "fitted")
RECORD = "N_15Hz_1mm.csv"
FREE = "upper_chamber.trapped_air_cc"


@pytest.fixture(scope="module")
def mounts(tmp_path_factory):
    """{"demo": mount.toml, "fitted": fitted.toml}: the demo's route (hydromount/reports/demo.py:
    the shipped bench files fitted, the fragments built into a mount), then `fit dynamic` of
    its trapped air to one shipped rig record (the cheap fit of tests/identify)."""
    d = tmp_path_factory.mktemp("bench")
    data = sample_files()
    upper = fit_compliance(read_compliance(data / "compliance-upper.csv"), (1.0, 7.0 / 6.0))
    lower = fit_compliance(read_compliance(data / "compliance-lower.csv"), (2.5, 6.0, 6.5))
    tracks = fit_track([read_track(data / "track-N1.csv"), read_track(data / "track-N2.csv")])
    rubber = fit_rubber(read_rubber(data / "rubber.csv"))
    params = build_params(
        write_toml(upper.to_fragment(), d / "upper.toml"),
        write_toml(lower.to_fragment(), d / "lower.toml"),
        write_toml(track_fragment(tracks), d / "track.toml"),
        write_toml(rubber_fragment(rubber), d / "rubber.toml"),
        name="demo mount (fitted to synthetic bench data)",
    )
    demo = save_params(params, d / "mount.toml")
    fitted = d / "fitted.toml"
    argv = ["fit", "dynamic", str(demo), str(data / "measured" / RECORD), "--free", FREE,
            "-o", str(fitted), "--noise", "F_T=2,p1=0.2", "--json"]  # fmt: skip
    with contextlib.redirect_stdout(io.StringIO()):
        assert main(argv) == 0
    return {"demo": demo, "fitted": fitted}


@pytest.fixture(scope="module", params=MOUNTS)
def fmu(request, mounts, tmp_path_factory):
    """(mount name, parameter file, FMU, what `export` said on stderr): one FMU per mount."""
    params_file = mounts[request.param]
    out = tmp_path_factory.mktemp("fmu") / "mount.fmu"
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        assert main(["export", str(params_file), "--format", "fmu", "-o", str(out)]) == 0
    return request.param, params_file, out, err.getvalue()


def test_the_mounts_carry_what_broke_the_exports(mounts):
    demo, fitted = load_params(mounts["demo"]), load_params(mounts["fitted"])
    # a list of lists among the numeric entries (the FMU's names), a rubber table, and a
    # provenance whose JSON is far longer than a metadata line may be
    assert "upper_chamber.covariance_kPa2.0.1" in demo.numeric_paths()
    assert demo.rubber.frequency_Hz[0] == 1.0
    assert len(json.dumps(fitted.provenance, default=str)) > 5 * MAX_CELL_CHARS
    assert fitted.provenance["dynamic_fit"]["free"] == [FREE]


@pytest.mark.parametrize("mount", MOUNTS)
def test_table_reads_back_and_compares_with_zero_error(mounts, mount, tmp_path, capsys):
    params_file = mounts[mount]
    table = tmp_path / "mount-K.csv"
    argv = ["export", str(params_file), "--format", "table", "-o", str(table),
            "--frequency", "5:30:3", "--amplitude", "0.5,1", "--json"]  # fmt: skip
    assert main(argv) == 0
    exported = json.loads(capsys.readouterr().out)
    lines = table.read_text(encoding="utf-8").splitlines()
    assert max(map(len, lines)) <= MAX_CELL_CHARS  # every line within the reader's limit
    meta = exported["metadata"]
    assert meta["params_file"] == str(params_file)
    assert meta["params_sha256"] == sha256(params_file)
    # the provenance summarised: every file the parameter file's provenance records with its
    # hash is named with it on a line of its own (the bench files, the fragments, the record)
    prov = load_params(params_file).provenance
    recorded = _file_records(prov)
    assert len(recorded) >= 9  # 4 fragments, 5 bench files (and the fitted file's record)
    summary = [v for k, v in meta.items() if k.startswith("provenance.")]
    for file, digest in recorded:
        assert f"{file} sha256 {digest}" in summary
    assert meta["provenance.built"] == prov["built"]
    if mount == "fitted":
        assert meta["provenance.dynamic_fit"].startswith("fit dynamic; ")
        assert meta["provenance.dynamic_fit"].endswith(f"; free {FREE}")

    assert main(["compare", str(table), str(params_file), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["points_compared"] == 6
    assert not res["points_left_out"]
    # compare re-simulates the parameter file on the table's grid (the same periodic steady
    # states), so what is left is the rounding of the written digits: the table writes K and
    # phi_K with 10 significant digits, K to <= 5e-10 relative (5e-8 %) and phi_K (< 100 deg)
    # to <= 5e-9 deg; allowed twice that (measured 1.5e-8 %, 3.7e-9 deg)
    assert abs(res["K_error_percent"]) <= 1e-7
    assert abs(res["phi_error_deg"]) <= 1e-8


def _file_records(node):
    """Every (file, sha256) pair recorded anywhere in a provenance table."""
    out = []
    if isinstance(node, dict):
        if "file" in node and "sha256" in node:
            out.append((node["file"], node["sha256"]))
        node = list(node.values())
    if isinstance(node, list):
        for value in node:
            out += _file_records(value)
    return out


def test_fmu_validates_and_names_nested_lists_by_fmi_rules(fmu):
    _name, params_file, path, _err = fmu
    # fmpy's validator (13 problems before: covariance_kPa2[i][j] is not a structured name)
    assert validate_fmu(str(path)) == []
    by_name = {v.name: v for v in read_model_description(str(path)).modelVariables}
    params = load_params(params_file)
    for dotted in params.numeric_paths():  # every entry, with its value as start
        assert float(by_name[fmi_name(dotted)].start) == params.get(dotted)
    # FMI 2.0 structured names: one bracket pair, indices separated by commas, from 0
    assert "upper_chamber.covariance_kPa2[0,1]" in by_name
    assert "lower_chamber.covariance_kPa2[2,2]" in by_name
    assert "track.paths[1].length_cm" in by_name  # the names that validated before are kept
    assert (by_name["x"].unit, by_name["F_T"].unit, by_name["p1"].unit) == ("m", "N", "Pa")
    assert float(by_name["rubber_frequency_Hz"].start) == params.rubber.frequency_Hz[0]


def test_export_says_the_fmu_rubber_is_its_maxwell_branches(fmu):
    *_, err = fmu
    notes = [line for line in err.splitlines() if line.startswith("note:")]
    assert len(notes) == 1  # one line
    assert "the rubber is a frequency table (1-50 Hz)" in notes[0]
    assert "Maxwell branches, the file's" in notes[0]  # (fit rubber wrote them)
    assert not [line for line in err.splitlines() if line.startswith("warning:")]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("f", "cycles"),
    # cycles: the FMU starts at rest at the static equilibrium; its transient has decayed to
    # below 0.01 % of F_T's range after 2 cycles at 7 Hz, 4 at 15 Hz and 10 at 30 Hz (measured
    # cycle by cycle for both mounts; at 30 Hz the flow circulating through the two paths,
    # with quadratic damping only, is the slow part)
    [(7.0, 3), (15.0, 5), (30.0, 11)],
)
def test_fmu_matches_simulate(fmu, f, cycles):
    """The FMU is the time-domain model: its rubber table is its Maxwell branches.  Against
    ``simulate --drive`` of the same stroke (the same model) within 0.1 % of F_T's range,
    sample for sample; against the periodic ``simulate`` (the table interpolated at f)
    within what the branches' own error allows (docs/time-domain.md)."""
    _name, params_file, path, _err = fmu
    # 500 steps per cycle (docs/export.md: at 250 the input's extrapolation over a step near
    # the trapped-air branch costs 0.17 % at 7 Hz)
    X, n = 1.0e-3, 500
    params = load_params(params_file)
    out = fmu_run(path, f, X, n, cycles)
    F, p1 = out["F_T"], out["p1"]
    t = np.arange(cycles * n + 1) / (f * n)
    with warnings.catch_warnings():  # (at 30 Hz 1 mm takes V1 past the demo's fitted 7.03 cc)
        warnings.simplefilter("ignore", RangeWarning)
        drive = simulate_drive(params, t, X * np.sin(2 * np.pi * f * t))
    # 0.1 % of the range (the criterion), sample for sample on the same times
    assert np.max(np.abs(F - drive.F_T[-n - 1 :])) <= 1e-3 * np.ptp(drive.F_T[-n - 1 :])
    assert np.max(np.abs(p1 - drive.p1[-n - 1 :])) <= 1e-3 * np.ptp(drive.p1[-n - 1 :])
    # the periodic steady state takes the table's k_r(f), b_r(f): the branches follow it to
    # 1.43 % and 0.61° (the table's rising k_r with a constant b_r is no causal modulus), which
    # leaves 0.38 %, 0.10 %, 0.11 % of F_T's range at 7, 15, 30 Hz (demo; Kramers-Kronig
    # ties a rising stiffness to a loss the table lacks): held to 0.5 %
    ss = steady_state(params, f, X, samples_per_cycle=n)
    assert np.max(np.abs(F - ss.F_T)) <= 5e-3 * np.ptp(ss.F_T)
