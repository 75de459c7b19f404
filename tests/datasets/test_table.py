"""The CSV layer: metadata, units, rows left out with their line numbers."""

import pytest
from numpy.testing import assert_allclose

from hydromount.datasets.table import read_table
from hydromount.errors import InputError


def _write(tmp_path, text, name="t.csv"):
    f = tmp_path / name
    f.write_text(text)
    return f


def test_reads_metadata_units_and_reports_bad_rows(tmp_path):
    f = _write(
        tmp_path,
        "# hydromount: track\n# channel: N\n# length: 16.1 cm\nq [lpm],dp [kPa]\n"
        "1,0.5\n2,\n3,abc\n4,8.4\n",
    )
    t = read_table(f, "track")
    assert t.meta("channel") == "N"
    assert_allclose(t.meta_quantity("length", "length"), 0.161)
    vals, lines, left = t.numeric(
        {"q": (t.require("q"), "flow"), "dp": (t.require("dp"), "pressure")}
    )
    assert_allclose(vals["q"], [1 / 60000, 4 / 60000])
    assert_allclose(vals["dp"], [500.0, 8400.0])
    assert list(lines) == [5, 8]
    assert [(r.row, r.reason) for r in left] == [
        (6, "column 'dp [kPa]': empty"),
        (7, "column 'dp [kPa]': 'abc' is not a number"),
    ]


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("", "empty"),
        ("q [lpm]\n1\n", "first line must be '# hydromount: KIND'"),
        ("# hydromount: rubber\nq [lpm]\n1\n", "this is a 'rubber' file, expected 'track'"),
        ("# hydromount: track\nq [lpm]\n", "no data rows"),
    ],
)
def test_bad_files(tmp_path, text, match):
    with pytest.raises(InputError, match=match):
        read_table(_write(tmp_path, text), "track")


def test_wrong_dimension_names_column(tmp_path):
    t = read_table(_write(tmp_path, "# hydromount: track\nq [mm],dp [kPa]\n1,2\n"), "track")
    with pytest.raises(
        InputError, match=r"t.csv: column 'q \[mm\]': unit 'mm' is not a volume flow"
    ):
        t.numeric({"q": (t.require("q"), "flow")})


def test_missing_column_lists_header(tmp_path):
    t = read_table(_write(tmp_path, "# hydromount: track\nq [lpm]\n1\n"), "track")
    with pytest.raises(InputError, match=r"missing column 'dp \[unit\]'.*has 'q \[lpm\]'"):
        t.require("dp")
