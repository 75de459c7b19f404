"""The cavitation flag of simulate and sweep (issue 9, item 2): p1 against a vapour pressure."""

import json

import numpy as np
from numpy.testing import assert_array_equal

from hydromount.cli import main
from hydromount.datasets import load_params
from hydromount.simulate import steady_state


def test_simulate_says_so(capsys):
    # code N at 15 Hz, 0.5 mm: p1 falls to 3.03 kPa (docs/reproduction.md), below 7.4 kPa
    assert main(["simulate", "kim-singh-1993-N", "--frequency", "15", "--amplitude", "0.5",
                 "--json"]) == 0  # fmt: skip
    cap = capsys.readouterr()
    data = json.loads(cap.out)
    assert data["cavitation"] == {"cavitates": True, "vapour_pressure_kPa": 7.4}
    assert "cavitation: p1 falls to 3.03 kPa" in cap.err
    assert main(["simulate", "kim-singh-1993-N", "--frequency", "15", "--amplitude", "0.5",
                 "--json", "--vapour-pressure", "2"]) == 0  # fmt: skip
    assert json.loads(capsys.readouterr().out)["cavitation"]["cavitates"] is False


def test_sweep_column_and_count(tmp_path, capsys):
    out = tmp_path / "s.csv"
    args = ["sweep", "kim-singh-1993-N", "--frequency", "12,15", "--amplitude", "0.5",
            "-o", str(out)]  # fmt: skip
    assert main(args) == 0
    err = capsys.readouterr().err
    assert "cavitation at 1 of 2 points" in err
    lines = out.read_text().splitlines()
    meta = [ln for ln in lines if ln.startswith("#")]
    header, *rows = [ln.split(",") for ln in lines if not ln.startswith("#")]
    names = [c.split(" [")[0] for c in header]
    assert names.index("cavitation") > names.index("p1_max")  # after DESIGN's columns
    assert header[names.index("cavitation")] == "cavitation [-]"
    # independent minima: 12 Hz stays above 7.4 kPa, 15 Hz falls below
    params = load_params("kim-singh-1993-N")
    expected = [steady_state(params, f, 0.5e-3).p1_min_pa < 7.4e3 for f in (12.0, 15.0)]
    flags = [float(r[names.index("cavitation")]) for r in rows]
    assert_array_equal(flags, np.array(expected, float))
    assert "# cavitation: 1 of 2 points" in meta
    assert main([*args, "--vapour-pressure", "1"]) == 0
    assert "cavitation at" not in capsys.readouterr().err
