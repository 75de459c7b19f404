"""``hydromount fit dynamic`` end to end on the shipped synthetic rig records."""

from __future__ import annotations

import json

import pytest
from numpy.testing import assert_allclose

from hydromount.cli import main
from hydromount.datasets import load_params
from hydromount.datasets.provenance import sha256
from hydromount.reports.demo import sample_files

FREE = "upper_chamber.trapped_air_cc"


@pytest.fixture(scope="module")
def record():
    return str(sample_files() / "measured" / "N_15Hz_1mm.csv")


@pytest.fixture(scope="module")
def cli_run(record, tmp_path_factory):
    out = tmp_path_factory.mktemp("fit") / "fitted.toml"
    return out, [
        "fit", "dynamic", "kim-singh-1993-N", record, "--free", FREE, "-o", str(out), "--json",
        "--noise", "F_T=2,p1=0.2",
    ]  # fmt: skip


def test_json_keys_and_output(cli_run, record, capsys):
    out, argv = cli_run
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    assert list(d)[:6] == ["parameters", "correlations", "scores_before", "scores_after",
                           "evaluations", "seconds"]  # fmt: skip
    p = d["parameters"][FREE]
    # the shipped records were made with 0.040 cc; 1 % (this record alone, p1 near vacuum)
    assert_allclose(p["value"], 0.040, rtol=0.01)
    assert p["stderr"] > 0
    assert (
        d["scores_after"][record]["F_T"]["fit_percent"]
        > d["scores_before"][record]["F_T"]["fit_percent"]
    )
    assert all(b["given"] for b in d["noise"])  # --noise: σ given for F_T and p1
    fitted = load_params(out)
    assert_allclose(fitted.get(FREE), p["value"], rtol=1e-12)
    prov = fitted.provenance["dynamic_fit"]
    assert prov["files"] == [{"file": record, "sha256": sha256(record)}]
    assert prov["free"] == [FREE]
    assert_allclose(prov["parameters"][FREE]["stderr"], p["stderr"], rtol=1e-12)


def test_unknown_free_name_exits_2(record, capsys):
    code = main(["fit", "dynamic", "kim-singh-1993-N", record, "--free", "rubber.dampin"])
    assert code == 2
    err = capsys.readouterr().err
    assert "rubber.dampin" in err
    assert "rubber.damping_N_s_m" in err  # the valid names are listed


@pytest.mark.parametrize(
    "extra",
    [["--bounds", "upper_chamber.trapped_air_cc=1"], ["--noise", "F_T=-2"],
     ["--bounds", "rubber.damping_N_s_m=0:10"]],
)  # fmt: skip
def test_bad_options_exit_2(record, extra, capsys):
    assert main(["fit", "dynamic", "kim-singh-1993-N", record, "--free", FREE, *extra]) == 2
    assert "hydromount: error:" in capsys.readouterr().err
