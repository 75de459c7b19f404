"""Bench files as labs write them: semicolons and decimal commas, tabs, xlsx, unit spellings.

Each lab-style file holds the same readings as a plain hydromount CSV; the truth is that CSV read
by the same reader, so every comparison is exact (the numbers are the same decimal text).
"""

import re

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from hydromount.datasets.compliance import read_compliance
from hydromount.datasets.rubber import read_rubber
from hydromount.datasets.table import read_table
from hydromount.datasets.track import read_track
from hydromount.errors import InputError

PLAIN = (
    "# hydromount: compliance\n# chamber: upper\n# p_atm: 98.7 kPa\n# specimen: HM-7\n"
    "run,p_abs [kPa],volume [cm^3]\n"
    "loading,98.7,0.0\nloading,110.25,1.5\nloading,120.5,2.75\nunloading,105.125,0.5\n"
)


def _write(tmp_path, text, name="f.csv"):
    f = tmp_path / name
    f.write_bytes(text.encode("utf-8"))
    return f


def _same(a, b):
    assert_array_equal(a.gauge_pa, b.gauge_pa)
    assert_array_equal(a.volume_m3, b.volume_m3)
    assert a.run == b.run
    assert a.p_atm_pa == b.p_atm_pa


@pytest.mark.parametrize(
    ("sep", "decimal", "eol"),
    [(";", ",", "\r\n"), ("\t", ",", "\n"), ("\t", ".", "\n"), (";", ".", "\r\n")],
)
def test_separators_and_decimal_comma(tmp_path, sep, decimal, eol):
    truth = read_compliance(_write(tmp_path, PLAIN, "plain.csv"))
    head, body = PLAIN.split("run,")
    lab = head.replace("98.7 kPa", f"98{decimal}7 kPa") + "run," + body
    lines = lab.splitlines()
    n_meta = 4
    out = lines[:n_meta] + [
        line.replace(",", sep).replace(".", decimal) if i >= n_meta else line
        for i, line in enumerate(lines)
        if i >= n_meta
    ]
    got = read_compliance(_write(tmp_path, eol.join(out) + eol, "lab.csv"))
    _same(got, truth)
    assert got.specimen == "HM-7"


def test_semicolon_file_numbers_lines_and_reports_bad_rows(tmp_path):
    f = _write(
        tmp_path,
        "\ufeff# hydromount: compliance\r\n# chamber: lower\r\n"
        "p_gauge [kPa];volume [cm3]\r\n"
        "0;0,0\r\n\r\n# a comment line\r\n10;1,5\r\n20;\r\n30;1.5\r\n40;2,5;\r\n50;3;4\r\n",
    )
    d = read_compliance(f)
    assert list(d.lines) == [4, 7, 10]  # line 10 has a trailing separator (an empty column)
    assert [(r.row, r.reason) for r in d.rows_left_out] == [
        (8, "column 'volume [cm3]': empty"),
        (9, "column 'volume [cm3]': '1.5' is not a number (this file's decimal mark is a comma)"),
        (11, "has 3 cells, the header has 2"),
    ]


def test_quoted_cells_go_through_the_csv_module(tmp_path):
    f = _write(tmp_path, PLAIN.replace("\nloading,", '\n"loading",'))
    _same(read_compliance(f), read_compliance(_write(tmp_path, PLAIN, "plain.csv")))


def _xlsx(path, rows, metadata=None):
    openpyxl = pytest.importorskip("openpyxl")
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "readings"
    for r in rows:
        ws.append(r)
    if metadata is not None:
        m = wb.create_sheet("metadata")
        for r in metadata:
            m.append(r)
    wb.save(path)
    return path


def test_xlsx_with_metadata_rows_and_with_a_metadata_sheet(tmp_path):
    truth = read_compliance(_write(tmp_path, PLAIN))
    data = [
        ["loading", 98.7, 0.0],
        ["loading", 110.25, 1.5],
        [],
        ["loading", 120.5, 2.75],
        ["unloading", 105.125, 0.5],
    ]
    header = ["run", "p_abs [kPa]", "volume [cm^3]"]
    first = _xlsx(
        tmp_path / "a.xlsx",
        [
            ["# hydromount: compliance"],
            ["# chamber:", "upper"],
            ["# p_atm: 98,7 kPa"],
            ["# specimen: HM-7"],
            header,
            *data,
        ],
    )
    second = _xlsx(
        tmp_path / "b.xlsx",
        [header, *data],
        metadata=[
            ["key", "value", "unit"],
            ["hydromount", "compliance"],
            ["chamber", "upper"],
            ["p_atm", 98.7, "kPa"],
            ["specimen", "HM-7"],
        ],
    )
    for f in (first, second):
        got = read_compliance(f)
        _same(got, truth)
        assert got.specimen == "HM-7"
    assert list(read_compliance(first).lines) == [6, 7, 9, 10]  # the sheet's row numbers


def test_xlsx_bad_cells_name_the_sheet_row(tmp_path):
    f = _xlsx(
        tmp_path / "bad.xlsx",
        [
            ["# hydromount: compliance"],
            ["# chamber: upper"],
            ["p_gauge [kPa]", "volume [cc]"],
            [0, 0.0],
            [10, None],
            [20, "abc"],
            [30, "2,5"],
        ],
    )
    d = read_compliance(f)
    assert [(r.row, r.reason) for r in d.rows_left_out] == [
        (5, "column 'volume [cc]': empty"),
        (6, "column 'volume [cc]': 'abc' is not a number"),
    ]
    np.testing.assert_allclose(d.volume_m3, [0.0, 2.5e-6], rtol=1e-15)


def test_not_a_workbook(tmp_path):
    with pytest.raises(InputError, match=r"x.xlsx: is not an xlsx workbook"):
        read_table(_write(tmp_path, "# hydromount: track\n", "x.xlsx"), "track")


# each alias against the canonical spelling, read from the same numbers
@pytest.mark.parametrize(
    ("column", "alias", "canonical"),
    [
        ("p_gauge", "PSI", "psi"),
        ("p_gauge", "psig", "psi"),
        ("p_gauge", "kpa", "kPa"),
        ("p_gauge", "KPA", "kPa"),
        ("p_gauge", "kPa(g)", "kPa"),
        ("p_gauge", "barg", "bar"),
        ("p_abs", "psia", "psi"),
        ("p_abs", "kPa(a)", "kPa"),
        ("volume", "cm3", "cm^3"),
        ("volume", "in3", "in^3"),
        ("volume", "CC", "cc"),
    ],
)
def test_compliance_unit_aliases(tmp_path, column, alias, canonical):
    def read(unit, name):
        units = {"p_gauge": "kPa", "volume": "cc"}
        if column == "p_abs":
            units = {"p_abs": "kPa", "volume": "cc"}
        units[column] = unit
        header = ",".join(f"{n} [{u}]" for n, u in units.items())
        text = f"# hydromount: compliance\n# chamber: upper\n{header}\n1.5,2\n3.25,4\n"
        return read_compliance(_write(tmp_path, text, name))

    _same(read(alias, "alias.csv"), read(canonical, "canonical.csv"))


@pytest.mark.parametrize(("alias", "canonical"), [("LPM", "lpm"), ("GPM", "gpm"), ("Lpm", "lpm")])
def test_flow_unit_aliases(tmp_path, alias, canonical):
    def f(unit, name):
        return _write(
            tmp_path,
            "# hydromount: track\n# channel: N\n# path: 1\n# length: 16,1 cm\n# area: 0.5 cm^2\n"
            f"q [{unit}];dp [KPA]\n1,5;2\n3;4,25\n",
            name,
        )

    a, b = read_track(f(alias, "a.csv")), read_track(f(canonical, "b.csv"))
    assert_array_equal(a.q_m3_s, b.q_m3_s)
    assert_array_equal(a.dp_pa, [2000.0, 4250.0])
    assert a.length_m == pytest.approx(0.161, rel=1e-15)


@pytest.mark.parametrize(
    ("column", "unit", "match"),
    [
        ("p_abs", "psig", "unit 'psig' marks a gauge pressure: this column holds absolute"),
        ("p_abs", "kPa(g)", "unit 'kPa\\(g\\)' marks a gauge pressure"),
        ("p_gauge", "psia", "unit 'psia' marks an absolute pressure: this column holds gauge"),
    ],
)
def test_gauge_unit_in_an_absolute_column_is_an_error(tmp_path, column, unit, match):
    f = _write(
        tmp_path,
        f"# hydromount: compliance\n# chamber: upper\n{column} [{unit}],volume [cc]\n1,2\n",
    )
    where = re.escape(f"column '{column} [{unit}]': ")
    with pytest.raises(InputError, match=where + match):
        read_compliance(f)


def test_flowmeter_message_in_the_meters_own_unit(tmp_path):
    f = _write(
        tmp_path,
        "# hydromount: track\n# channel: N\n# path: 1\n# length: 16 cm\n# area: 0.5 cm^2\n"
        "# flowmeter.low: 0,05..0,5 gpm\nq [lpm],dp [kPa],flowmeter\n1,2,low\n0.1514,1,low\n",
    )
    d = read_track(f)
    # 0.1514 lpm / 3.785411784 l/gal = 0.04 gpm
    assert [r.reason for r in d.rows_left_out] == [
        "q = 0.04 gpm is outside flowmeter 'low' range 0,05..0,5 gpm"
    ]


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("# tube_diameter: 1e308 m\np_gauge [kPa],level_drop [mm]\n1,2\n", "tube_diameter"),
        ("# p_atm: 1e400 kPa\np_abs [kPa],volume [cc]\n1,2\n", "p_atm"),
        ("p_gauge [kPa],volume [cc]\n1," + "9" * 2000 + "\n", r":4: column 'volume \[cc\]'"),
    ],
)
def test_overflow_and_huge_cells_are_errors_naming_the_place(tmp_path, text, match):
    f = _write(tmp_path, "# hydromount: compliance\n# chamber: upper\n" + text)
    with pytest.raises(InputError, match=match):
        read_compliance(f)


def test_overflowing_reading_is_left_out_with_its_reason(tmp_path):
    f = _write(
        tmp_path,
        "# hydromount: rubber\nfrequency [Hz],k_r [N/mm],b_r [N s/m]\n"
        "1,100,50\n2,1e306,50\n3,inf,50\n4,nan,50\n",
    )
    d = read_rubber(f)
    assert [(r.row, r.reason) for r in d.rows_left_out] == [
        (4, "column 'k_r [N/mm]': '1e306' is out of range once converted to SI units"),
        (5, "column 'k_r [N/mm]': 'inf' is not a finite number"),
        (6, "column 'k_r [N/mm]': 'nan' is not a finite number"),
    ]


def _as_lab_exports(tmp_path, sample):
    """One test as a European CSV export (semicolon, decimal comma) and as an xlsx workbook."""
    lines = sample.read_text(encoding="utf-8").splitlines()
    n_meta = sum(1 for line in lines if line.startswith("#"))
    meta, header, rows = lines[:n_meta], lines[n_meta], lines[n_meta + 1 :]
    csv_text = "\n".join(
        [*meta, header.replace(",", ";"), *(r.replace(",", ";").replace(".", ",") for r in rows)]
    )
    csv_path = _write(tmp_path, csv_text + "\n", "export.csv")
    table = [[cell for cell in r.split(",")] for r in rows]
    sheet = [[float(c) if c.replace(".", "").replace("-", "").replace("e", "").isdigit() else c
              for c in r] for r in table]  # fmt: skip
    xlsx_path = _xlsx(tmp_path / "export.xlsx", [[m] for m in meta] + [header.split(",")] + sheet)
    return csv_path, xlsx_path


@pytest.mark.parametrize(
    ("sample", "fit_name"),
    [("compliance-upper.csv", "compliance"), ("track-N1.csv", "track"), ("rubber.csv", "rubber")],
)
def test_the_same_fit_from_a_csv_and_an_xlsx_of_one_test(tmp_path, sample, fit_name):
    from pathlib import Path

    import hydromount

    src = Path(hydromount.__file__).parent / "datasets" / "data" / "samples" / sample
    csv_path, xlsx_path = _as_lab_exports(tmp_path, src)
    fit = getattr(hydromount, f"fit_{fit_name}")
    plain, a, b = fit(src), fit(csv_path), fit(xlsx_path)
    if fit_name == "track":
        plain, a, b = plain[0], a[0], b[0]
    # the three files hold the same decimal numbers, so the fits agree to rounding (1e-12)
    for other in (a, b):
        assert_close = np.testing.assert_allclose
        if fit_name == "compliance":
            assert_close(other.coefficients_kPa, plain.coefficients_kPa, rtol=1e-12)
            assert_close(other.stderr_kPa, plain.stderr_kPa, rtol=1e-12)
            assert other.rows_used == plain.rows_used
        elif fit_name == "track":
            assert_close(other.k_kPa_per_lpm2, plain.k_kPa_per_lpm2, rtol=1e-12)
            assert_close(other.discharge_coefficient, plain.discharge_coefficient, rtol=1e-12)
            assert other.rows_used == plain.rows_used
            assert len(other.rows_left_out) == len(plain.rows_left_out)
        else:
            assert_close(other.stiffness_N_m, plain.stiffness_N_m, rtol=1e-12)
            assert_close(other.damping_N_s_m, plain.damping_N_s_m, rtol=1e-12)


def test_the_decimal_comma_example_of_docs_formats(tmp_path):
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "formats.md").read_text("utf-8")
    block = next(
        b for b in re.findall(r"^```text\n(.*?)^```", doc, flags=re.M | re.S) if "98,7" in b
    )
    d = read_compliance(_write(tmp_path, block))
    np.testing.assert_allclose(d.gauge_pa, [0.0, 11550.0], atol=1e-9)  # 110.25 − 98.7 kPa
    np.testing.assert_allclose(d.volume_m3, [0.0, 1.5e-6], rtol=1e-15)
