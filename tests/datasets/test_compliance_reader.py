"""The ``compliance`` reader: units, gauge/absolute pressure, level drop, runs, bad input."""

import math
import re

import pytest
from numpy.testing import assert_allclose

from hydromount import cli
from hydromount.datasets.compliance import read_compliance
from hydromount.errors import InputError

GOOD = """\
# hydromount: compliance
# chamber: upper
# tube_diameter: 10 mm
# temperature: 23 degC
# specimen: top element T-7
# operator: someone
p_gauge [kPa],level_drop [mm],run
0,0,loading
10,6.5,loading
20,12.0,loading
20,12.5,unloading
10,7.0,unloading
"""


def _write(tmp_path, text, name="c.csv"):
    f = tmp_path / name
    f.write_text(text)
    return f


def test_reads_level_drop_runs_and_metadata(tmp_path):
    d = read_compliance(_write(tmp_path, GOOD))
    area = math.pi * 0.01**2 / 4  # m^2
    assert d.chamber == "upper"
    assert_allclose(d.gauge_pa, [0, 10e3, 20e3, 20e3, 10e3])
    assert_allclose(d.volume_m3, [area * h * 1e-3 for h in (0, 6.5, 12.0, 12.5, 7.0)])
    assert list(d.lines) == [8, 9, 10, 11, 12]
    assert d.run == ["loading"] * 3 + ["unloading"] * 2
    assert d.has_runs
    assert_allclose(d.tube_diameter_m, 0.01)
    assert_allclose(d.temperature_k, 296.15)
    assert d.specimen == "top element T-7"
    assert d.metadata == {"operator": "someone"}
    assert d.rows_left_out == []


def test_absolute_pressure_uses_p_atm_and_volume_units(tmp_path):
    text = (
        "# hydromount: compliance\n# chamber: lower\n# p_atm: 0.99 bar\n"
        "p_abs [psi],volume [in^3]\n20,1\n30,2\n"
    )
    d = read_compliance(_write(tmp_path, text))
    psi, in3 = 6894.757293168361, 1.6387064e-5
    assert_allclose(d.gauge_pa, [20 * psi - 99e3, 30 * psi - 99e3])
    assert_allclose(d.volume_m3, [in3, 2 * in3])
    assert d.run == ["", ""]
    assert not d.has_runs


def test_absolute_pressure_default_p_atm(tmp_path):
    text = "# hydromount: compliance\n# chamber: upper\np_abs [kPa],volume [cc]\n111.325,0.5\n"
    d = read_compliance(_write(tmp_path, text))
    assert_allclose(d.gauge_pa, [10e3])  # default p_atm 101.325 kPa
    assert_allclose(d.volume_m3, [0.5e-6])


def test_bad_cells_are_left_out_with_line_and_reason(tmp_path):
    text = GOOD.replace("10,6.5,loading", "10,,loading").replace("20,12.5,", "abc,12.5,")
    text = text.replace("10,7.0,unloading", "10,7.0,")
    d = read_compliance(_write(tmp_path, text))
    assert [(r.row, r.reason) for r in d.rows_left_out] == [
        (9, "column 'level_drop [mm]': empty"),
        (11, "column 'p_gauge [kPa]': 'abc' is not a number"),
        (12, "column 'run': empty"),
    ]
    assert list(d.lines) == [8, 10]


def test_bad_cells_reported_by_the_command_line(tmp_path, capsys):
    rows = "".join(f"{p},{p * 0.6:.2f},loading\n" for p in range(0, 100, 10))
    text = GOOD.split("p_gauge")[0] + "p_gauge [kPa],level_drop [mm],run\n" + rows + "x,3,loading\n"
    f = _write(tmp_path, text)
    assert cli.main(["fit", "compliance", str(f), "--solver", "qr"]) == 0
    out = capsys.readouterr().out
    assert "rows used:     10 (1 left out)" in out
    assert "line 18: column 'p_gauge [kPa]': 'x' is not a number" in out


BAD = {
    "missing column": (
        "# hydromount: compliance\n# chamber: upper\np_gauge [kPa]\n1\n",
        r"c.csv: missing column 'volume \[unit\]' or 'level_drop \[unit\]' "
        r"\(the header, line 3, has 'p_gauge \[kPa\]'\)",
    ),
    "missing pressure column": (
        "# hydromount: compliance\n# chamber: upper\nvolume [cc]\n1\n",
        r"missing column 'p_gauge \[unit\]' or 'p_abs \[unit\]'",
    ),
    "wrong-dimension unit": (
        "# hydromount: compliance\n# chamber: upper\np_gauge [mm],volume [cc]\n1,1\n",
        r"c.csv: column 'p_gauge \[mm\]': unit 'mm' is not a pressure",
    ),
    "volume in a length unit": (
        "# hydromount: compliance\n# chamber: upper\np_gauge [kPa],volume [mm]\n1,1\n",
        r"column 'volume \[mm\]': unit 'mm' is not a volume",
    ),
    "unknown chamber": (
        "# hydromount: compliance\n# chamber: middle\np_gauge [kPa],volume [cc]\n1,1\n",
        r"c.csv:2: metadata 'chamber' is 'middle': expected one of upper, lower",
    ),
    "no chamber": (
        "# hydromount: compliance\np_gauge [kPa],volume [cc]\n1,1\n",
        r"c.csv: missing metadata line '# chamber: \.\.\.'",
    ),
    "empty file": ("", r"c.csv: the file is empty"),
    "other kind": (
        "# hydromount: track\n# channel: N\nq [lpm],dp [kPa]\n1,1\n",
        r"c.csv:1: this is a 'track' file, expected 'compliance'",
    ),
    "not a hydromount file": (
        "p,V\n1,2\n",
        r"c.csv:1: not a hydromount CSV: the first line must be '# hydromount: KIND'",
    ),
    "level_drop without tube_diameter": (
        "# hydromount: compliance\n# chamber: upper\np_gauge [kPa],level_drop [mm]\n1,1\n",
        r"c.csv:3: column 'level_drop \[mm\]': a level drop needs the sight-glass diameter: "
        r"add a metadata line '# tube_diameter: 10 mm'",
    ),
    "both pressures": (
        "# hydromount: compliance\n# chamber: upper\np_gauge [kPa],p_abs [kPa],volume [cc]\n"
        "1,2,3\n",
        r"both 'p_gauge \[kPa\]' and 'p_abs \[kPa\]' are given",
    ),
    "bad tube diameter": (
        "# hydromount: compliance\n# chamber: upper\n# tube_diameter: wide\n"
        "p_gauge [kPa],level_drop [mm]\n1,1\n",
        r"c.csv:3: metadata 'tube_diameter': expected a number with a unit",
    ),
    "no usable rows": (
        "# hydromount: compliance\n# chamber: upper\np_gauge [kPa],volume [cc]\na,1\n,2\n",
        r"c.csv: no usable readings: all 2 data rows were left out; first: line 4: "
        r"column 'p_gauge \[kPa\]': 'a' is not a number",
    ),
    "no data rows": (
        "# hydromount: compliance\n# chamber: upper\np_gauge [kPa],volume [cc]\n",
        r"c.csv:3: no data rows after the header",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_is_a_clear_error(tmp_path, case):
    text, match = BAD[case]
    with pytest.raises(InputError, match=match):
        read_compliance(_write(tmp_path, text))


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_exits_2_without_traceback(tmp_path, capsys, case):
    text, match = BAD[case]
    f = _write(tmp_path, text)
    assert cli.main(["fit", "compliance", str(f), "--solver", "qr"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith("hydromount: error: ")
    assert "Traceback" not in captured.err
    assert re.search(match, captured.err), captured.err


def test_missing_file_exits_2(tmp_path, capsys):
    assert cli.main(["fit", "compliance", str(tmp_path / "nope.csv")]) == 2
    assert "nope.csv: no such file" in capsys.readouterr().err


def test_examples_in_the_format_docs_read(tmp_path):
    """The two example files of the compliance section of docs/formats.md read as documented."""
    import re
    from pathlib import Path

    doc = (Path(__file__).parents[2] / "docs" / "formats.md").read_text(encoding="utf-8")
    pairs = re.findall(r"^```(\w*)\n(.*?)^```[ \t]*$", doc, flags=re.M | re.S)
    blocks = [body for tag, body in pairs if tag == ""]
    examples = [b for b in blocks if b.startswith("# hydromount: compliance")]
    assert len(examples) == 2
    first = read_compliance(_write(tmp_path, examples[0], "a.csv"))
    assert first.run.count("unloading") == 4
    assert_allclose(first.volume_m3[1], math.pi * 0.01**2 / 4 * 6.5e-3)
    second = read_compliance(_write(tmp_path, examples[1], "b.csv"))
    assert_allclose(second.gauge_pa[0], 14.475 * 6894.757293168361 - 99.8e3, atol=1.0)
