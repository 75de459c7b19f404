"""The K(f, X) table: K', K'' from K and phi_K, provenance, and the round trip through compare."""

import hashlib
import json

import numpy as np
import pytest

from hydromount.cli import main
from hydromount.compare import compare
from hydromount.datasets import load_params, read_table, save_params
from hydromount.datasets.sweepfile import read_sweep
from hydromount.export import DEFINITIONS, stiffness_table
from hydromount.simulate import steady_state

NAME = "kim-singh-1993-N"
FREQS, AMPS = [8.0, 16.0], [0.5e-3, 1.0e-3]


@pytest.fixture(scope="module")
def table_csv(tmp_path_factory):
    d = tmp_path_factory.mktemp("table")
    params_file = save_params(load_params(NAME), d / "mount.toml")
    table = stiffness_table(load_params(params_file), FREQS, AMPS, source=str(params_file))
    return table.to_csv(d / "table.csv"), params_file


def test_columns_and_units(table_csv):
    path, _ = table_csv
    t = read_table(path, "sweep")
    assert [c.text for c in t.columns] == [
        "frequency [Hz]", "amplitude [mm]", "K [N/mm]", "phi_K [deg]",
        "K' [N/mm]", "K'' [N/mm]", "tan_phi_K [-]",
    ]  # fmt: skip
    got = t.cells.floats(list(range(7)))
    cols = [got[j] for j in range(7)]
    f, x_mm, k, phi_deg, k1, k2, tan = cols
    phi = np.radians(phi_deg)
    # K' = K cos phi_K and K'' = K sin phi_K (SAE J1085), to the file's 10 significant digits
    np.testing.assert_allclose(k1, k * np.cos(phi), rtol=1e-9)
    np.testing.assert_allclose(k2, k * np.sin(phi), rtol=1e-9)
    np.testing.assert_allclose(tan, k2 / k1, rtol=1e-9)
    # K and phi_K are the simulator's, independently computed at one point (Eq. 34)
    ss = steady_state(load_params(NAME), f[1], x_mm[1] * 1e-3)
    np.testing.assert_allclose(k[1], ss.K_N_m * 1e-3, rtol=1e-9)
    np.testing.assert_allclose(phi[1], ss.phi_K_rad, rtol=1e-9)


def test_metadata_provenance_and_definitions(table_csv):
    path, params_file = table_csv
    meta = read_table(path, "sweep").metadata
    assert meta["params_file"] == str(params_file)
    assert meta["params_sha256"] == hashlib.sha256(params_file.read_bytes()).hexdigest()
    # the [provenance] summarised, one short line per entry (the built-in set's own values)
    prov = load_params(NAME).provenance
    assert meta["provenance.source"] == prov["source"]
    assert meta["provenance.notes"] == prov["notes"]
    assert "params_provenance" not in meta
    for key, text in DEFINITIONS.items():
        assert meta[key] == text
    assert meta["source"] == "predicted"
    assert meta["preload"] == "-1200 N"


def test_round_trip_through_compare(table_csv):
    path, params_file = table_csv
    # read back as a measured spectrum: every grid point, nothing left out
    data = read_sweep(path)
    assert len(data) == len(FREQS) * len(AMPS)
    assert not data.rows_left_out
    # against itself: exactly zero
    same = compare(path, path).to_dict()
    assert same["K_error_percent"] == 0.0
    assert same["phi_error_deg"] == 0.0
    # against the parameter set it came from (simulated again on the table's grid): zero to
    # the file's 10 significant digits (K rounded by <= 5e-10 relative = 5e-8 %, phi_K by
    # <= 5e-10 of ~80 deg)
    res = compare(path, params_file).to_dict()
    assert res["points_compared"] == 4
    assert not res["points_left_out"]
    assert abs(res["K_error_percent"]) <= 1e-7
    assert abs(res["phi_error_deg"]) <= 1e-7


def test_cli_table_and_bad_input(tmp_path, capsys):
    out = tmp_path / "t.csv"
    code = main(["export", NAME, "--format", "table", "-o", str(out), "--frequency", "10:20:2",
                 "--amplitude", "0.5", "--json"])  # fmt: skip
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert data["frequency_Hz"] == [10.0, 20.0]
    assert data["amplitude_mm"] == [0.5, 0.5]
    np.testing.assert_allclose(
        data["K_storage_N_per_mm"],
        np.array(data["K_N_per_mm"]) * np.cos(np.radians(data["phi_K_deg"])), rtol=1e-12,
    )  # fmt: skip
    assert read_sweep(out).values["K"].size == 2
    assert main(["export", NAME, "--format", "fmu", "-o", str(tmp_path / "m.fmu"),
                 "--amplitude", "1"]) == 2  # fmt: skip
    assert main(["export", NAME, "--format", "fmu", "-o", str(tmp_path / "m.zip")]) == 2
    assert main(["export", NAME, "--format", "table", "-o", str(out), "--amplitude", "x"]) == 2
    assert "--amplitude" in capsys.readouterr().err


@pytest.mark.parametrize(
    "name", ["kim-singh-1993-A", "kim-singh-1993-N-decoupler", "kim-singh-1993-N-gas"]
)
def test_table_of_every_other_builtin_set(tmp_path, capsys, name):
    # the table of each model (the optional decoupler and gas model included) is its periodic
    # steady state, read back by compare as the spectrum it re-simulates
    out = tmp_path / "t.csv"
    argv = ["export", name, "--format", "table", "-o", str(out), "--frequency", "16",
            "--amplitude", "1", "--json"]  # fmt: skip
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    ss = steady_state(load_params(name), 16.0, 1e-3)
    # K and phi_K of the sweep against a steady state computed on its own (Eq. 34): two solves
    # of one orbit from different starts, each converged to the periodicity tolerance 1e-7;
    # measured up to 1.5e-8 relative in K and 7.5e-8 rad in phi_K, allowed ten times 1e-7
    np.testing.assert_allclose(data["K_N_per_mm"], [ss.K_N_m * 1e-3], rtol=1e-6)
    np.testing.assert_allclose(np.radians(data["phi_K_deg"]), [ss.phi_K_rad], atol=1e-6)
    assert data["metadata"]["params_builtin"] == name
    res = compare(out, name).to_dict()
    assert res["points_compared"] == 1
    # the file's 10 significant digits (see test_round_trip_through_compare)
    assert abs(res["K_error_percent"]) <= 1e-7
    assert abs(res["phi_error_deg"]) <= 1e-7


def test_long_provenance_is_summarised_in_short_lines(tmp_path):
    # a provenance as a lab's files may make it: a long note with a line break, a file recorded
    # under a key with a colon (a Windows path), numbers that the summary leaves to the file
    from hydromount.datasets._cells import MAX_CELL_CHARS

    note = "first line\nsecond line " + "x" * 5000
    prov = {
        "notes": note,
        "fits": {"C:/bench/rig 2": {"fit": "track", "date": "2026-01-02", "covariance": [[1.0]],
                                    "files": [{"file": "C:/bench/t.csv", "sha256": "ab" * 32}]}},
    }  # fmt: skip
    d = load_params(NAME).to_dict()
    d["provenance"] = prov
    params_file = save_params(type(load_params(NAME)).from_dict(d), tmp_path / "mount.toml")
    table = stiffness_table(load_params(params_file), [16.0], [1e-3], source=str(params_file))
    path = table.to_csv(tmp_path / "t.csv")
    assert max(map(len, path.read_text(encoding="utf-8").splitlines())) <= MAX_CELL_CHARS
    meta = read_sweep(path).metadata  # reads back
    assert meta["provenance.notes"].startswith("first line second line xxx")
    assert meta["provenance.notes"].endswith("xxx")  # cut in the middle
    assert meta["provenance.fits.C_/bench/rig_2"] == "fit track; 2026-01-02"
    assert meta["provenance.fits.C_/bench/rig_2.files.0"] == f"C:/bench/t.csv sha256 {'ab' * 32}"
    assert not any("covariance" in key for key in meta)


def test_sweep_writer_writes_only_lines_its_reader_reads(tmp_path):
    from hydromount.datasets.sweepfile import write_sweep

    values = {"frequency": np.array([10.0]), "amplitude": np.array([1e-3]),
              "K": np.array([2e5]), "phi_K": np.array([0.1])}  # fmt: skip
    out = tmp_path / "s.csv"
    # a line break is escaped (one line, no forged metadata line), a long value cut (issue 31)
    for bad, back in (("y" * 1000, "y" * 897 + "..."), ("two\nlines", "two\\nlines")):
        write_sweep(out, values, {"note": bad})
        assert read_sweep(out).metadata["note"] == back
    write_sweep(out, values, {"note": "y" * 900})
    assert read_sweep(out).metadata["note"] == "y" * 900
