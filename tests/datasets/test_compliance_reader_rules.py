"""The compliance reader's rules, each against a known truth: hand unit conversions (a bare
p_atm is kPa, a bare tube diameter mm, a bare temperature °C), V = π d²/4 · drop (section
3.1), p_gauge ignores p_atm, rows left out counted with their line and reason in line order,
and errors that name the file, the line or column and what was expected (docs/formats.md,
the ``compliance`` format)."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from reader_files import write_and_read, write_and_refuse

from hydromount.datasets.compliance import read_compliance
from hydromount.errors import InputError

TOP = "# hydromount: compliance\n# chamber: lower\n"


def _read(tmp_path, text, name="c.csv"):
    return write_and_read(tmp_path, text, read_compliance, name)


def _error(tmp_path, text):
    return write_and_refuse(tmp_path, text, read_compliance, "c.csv")


def test_bare_numbers_take_the_documented_units(tmp_path):
    """'# p_atm: 99' is 99 kPa (p_abs 100 kPa → 1 kPa gauge); '# tube_diameter: 30' is 30 mm
    (section 3.1's C_2 sight glass: V = π 0.03²/4 · drop); '# temperature: 23' is 296.15 K."""
    text = (TOP + "# p_atm: 99\n# tube_diameter: 30\n# temperature: 23\n"
            "p_abs [kPa],level_drop [cm]\n100,2\n110,4\n")  # fmt: skip
    _f, d = _read(tmp_path, text)
    assert_allclose(d.p_atm_pa, 99e3, rtol=1e-15)
    assert_allclose(d.gauge_pa, [1e3, 11e3], rtol=1e-12)
    assert_allclose(d.tube_diameter_m, 0.03, rtol=1e-15)
    assert_allclose(d.volume_m3, [math.pi * 0.03**2 / 4 * 0.02, math.pi * 0.03**2 / 4 * 0.04],
                    rtol=1e-14)  # fmt: skip
    assert_allclose(d.temperature_k, 296.15, rtol=1e-15)
    assert (d.pressure_column, d.volume_column) == ("p_abs [kPa]", "level_drop [cm]")
    assert d.chamber == "lower"
    assert d.lines.dtype.kind == "i"
    assert list(d.lines) == [7, 8]
    assert len(d) == 2


def test_gauge_pressure_ignores_p_atm_and_a_volume_column_ignores_the_tube(tmp_path):
    """With p_gauge the barometer is not used; with a volume column the tube is only recorded;
    with neither line the defaults are 101.325 kPa and None."""
    text = TOP + "# p_atm: 90 kPa\n# tube_diameter: 10 mm\np_gauge [bar],volume [L]\n0.5,0.002\n"
    _, d = _read(tmp_path, text)
    assert_allclose(d.gauge_pa, [0.5e5], rtol=1e-15)  # 1 bar = 1e5 Pa
    assert_allclose(d.volume_m3, [2e-6], rtol=1e-15)  # 1 L = 1e-3 m^3
    assert_allclose(d.p_atm_pa, 90e3, rtol=1e-15)
    assert_allclose(d.tube_diameter_m, 0.01, rtol=1e-15)
    _f, d = _read(tmp_path, TOP + "p_gauge [kPa],volume [cc]\n1,1\n", "bare.csv")
    assert d.p_atm_pa == 101325.0
    assert (d.tube_diameter_m, d.temperature_k, d.specimen) == (None, None, None)
    assert d.metadata == {}
    assert d.all_metadata == {"chamber": "lower"}


def test_metadata_not_read_is_kept_and_all_of_it_recorded(tmp_path):
    """The known keys (chamber, tube_diameter, p_atm, temperature, specimen) are read; any other
    goes into metadata; all_metadata holds every line as text."""
    text = (TOP + "# tube_diameter: 1 cm\n# p_atm: 1 bar\n# temperature: 300 K\n# specimen: S1\n"
            "# synthetic: true\np_gauge [kPa],volume [cc]\n1,1\n")  # fmt: skip
    _f, d = _read(tmp_path, text)
    assert d.metadata == {"synthetic": "true"}
    assert d.all_metadata == {"chamber": "lower", "tube_diameter": "1 cm", "p_atm": "1 bar",
                              "temperature": "300 K", "specimen": "S1",
                              "synthetic": "true"}  # fmt: skip
    assert d.specimen == "S1"
    assert d.temperature_k == 300.0


def test_run_labels_follow_the_rows_kept_and_empty_labels_are_counted(tmp_path):
    """A row dropped for a bad number does not shift the labels of the rows after it; an empty
    label leaves its row out; the reasons come in line order whichever check found them."""
    rows = "1,1,\nx,2,loading\n3,3,loading\n4,,unloading\n5,5,unloading\n"
    _f, d = _read(tmp_path, TOP + "p_gauge [kPa],volume [cc],run\n" + rows)
    assert [(r.row, r.reason) for r in d.rows_left_out] == [
        (4, "column 'run': empty"),
        (5, "column 'p_gauge [kPa]': 'x' is not a number"),
        (7, "column 'volume [cc]': empty"),
    ]
    assert list(d.lines) == [6, 8]
    assert d.run == ["loading", "unloading"]
    assert_allclose(d.gauge_pa, [3e3, 5e3])
    assert_allclose(d.volume_m3, [3e-6, 5e-6])
    assert d.has_runs


def test_no_usable_reading_counts_the_rows_and_quotes_the_first(tmp_path):
    """Every row left out (one by its run label, one by its number): the error names the file,
    counts both and quotes the first by line."""
    f, e = _error(tmp_path, TOP + "p_gauge [kPa],volume [cc],run\n1,1,\n2,x,loading\n")
    assert str(e) == (
        f"{f}: no usable readings: all 2 data rows were left out; first: line 4: column 'run': "
        "empty"
    )


@pytest.mark.parametrize(
    ("meta", "line", "why"),
    [
        ("# tube_diameter: 10 m", 3,
         "metadata 'tube_diameter' must be positive and below 10 m (a sight glass), got '10 m'"),
        ("# tube_diameter: 0 mm", 3,
         "metadata 'tube_diameter' must be positive and below 10 m (a sight glass), got '0 mm'"),
        ("# tube_diameter: -3", 3,
         "metadata 'tube_diameter' must be positive and below 10 m (a sight glass), got '-3'"),
        ("# p_atm: 0 kPa", 3, "metadata 'p_atm' must be a positive absolute pressure, got '0 kPa'"),
        ("# p_atm: -1", 3, "metadata 'p_atm' must be a positive absolute pressure, got '-1'"),
    ],
)  # fmt: skip
def test_bad_metadata_values_name_the_line(tmp_path, meta, line, why):
    """A tube of 0 < d < 10 m (a sight glass), a positive barometer: file:line: reason."""
    f, e = _error(tmp_path, TOP + meta + "\np_abs [kPa],volume [cc]\n1,1\n")
    assert str(e) == f"{f}:{line}: {why}"


def test_a_plausible_barometer_is_read_in_its_unit(tmp_path):
    """A barometer inside [30, 120] kPa is read in its own unit (95 000 Pa is 95 kPa); the
    reader refuses one outside (issue 31: 0.5 Pa, or 101325 read as kPa, gave gauge pressures
    off by a whole atmosphere)."""
    text = TOP + "# p_atm: 95000 Pa\np_abs [Pa],volume [cc]\n95002.5,1\n"
    _, d = _read(tmp_path, text)
    assert d.p_atm_pa == 95000.0
    assert_allclose(d.gauge_pa, [2.5], rtol=1e-12)
    with pytest.raises(InputError, match=r":3: metadata 'p_atm' is 0\.0005 kPa, outside the "):
        _read(tmp_path, TOP + "# p_atm: 0.5 Pa\np_abs [Pa],volume [cc]\n2.5,1\n")


def test_a_wide_tube_below_the_limit_is_read(tmp_path):
    """9.5 m is below the 10 m limit: read, and used (V = π d²/4 · drop)."""
    _f, d = _read(tmp_path, TOP + "# tube_diameter: 9.5 m\np_gauge [kPa],level_drop [mm]\n1,1\n")
    assert_allclose(d.volume_m3, [math.pi * 9.5**2 / 4 * 1e-3], rtol=1e-14)


@pytest.mark.parametrize(
    ("header", "why"),
    [
        ("p_gauge [kPa],volume [cc],level_drop [mm]",
         "both 'volume [cc]' and 'level_drop [mm]' are given: expected one volume column, "
         "'volume [unit]' or 'level_drop [unit]'"),
        ("p_abs [kPa],p_gauge [kPa],volume [cc]",
         "both 'p_gauge [kPa]' and 'p_abs [kPa]' are given: expected one pressure column, "
         "'p_gauge [unit]' or 'p_abs [unit]'"),
    ],
)  # fmt: skip
def test_two_columns_of_one_quantity_name_the_header_line(tmp_path, header, why):
    """One pressure and one volume column: the error names the file, the header's line and
    both columns."""
    f, e = _error(tmp_path, TOP + "# tube_diameter: 10 mm\n" + header + "\n1,1,1\n")
    assert str(e) == f"{f}:4: {why}"
    assert np.isscalar(e.row)
    assert e.row == 4
