"""The track reader's rules, each against a known truth: a flowmeter's range includes its ends
(section 3.2's meters), flows are shown in the meter's or the column's own unit (hand
conversions: 1 US gal = 3.785411784 L), every row left out is counted with its line and
reason in line order, and every error names the file, the line or column and what was
expected (docs/formats.md, the ``track`` format)."""

import pytest
from numpy.testing import assert_allclose
from reader_files import write_and_read, write_and_refuse

from hydromount.datasets.track import Flowmeter, read_track

LPM = 1e-3 / 60.0  # [m^3/s], by hand
GAL_L = 3.785411784  # US liquid gallon [L] (231 in^3, exactly)
TOP = "# hydromount: track\n# channel: N\n# path: 1\n# length: 16.1 cm\n# area: 0.2726 cm^2\n"
METERS = "# flowmeter.turbine1: 0.19..1.9 lpm\n# flowmeter.turbine2: 1.9..19 lpm\n"


def _read(tmp_path, text, name="t.csv"):
    return write_and_read(tmp_path, text, read_track, name)


def _error(tmp_path, text):
    return write_and_refuse(tmp_path, text, read_track, "t.csv")


def test_range_ends_are_inside_and_beyond_them_outside(tmp_path):
    """Section 3.2: turbine 1 reads 0.19-1.9 lpm, ends included; 0.18 and 3 lpm on turbine 1
    are left out; a negative flow is judged by |q|."""
    rows = "0.19,1,turbine1\n1.9,1,turbine1\n-1.9,1,turbine1\n0.18,1,turbine1\n3,1,turbine1\n"
    _f, d = _read(tmp_path, TOP + METERS + "q [lpm],dp [kPa],flowmeter\n" + rows)
    assert list(d.lines) == [9, 10, 11]
    assert_allclose(d.q_m3_s, [0.19 * LPM, 1.9 * LPM, -1.9 * LPM], rtol=1e-15)
    assert [r.row for r in d.rows_left_out] == [12, 13]
    assert_allclose(d.out_of_range_q_m3_s, [0.18 * LPM, 3 * LPM], rtol=1e-15)
    m = Flowmeter("t", 0.0, 1.0, "0..1 m^3/s", "m^3/s")
    assert list(m.holds([0.0, 1.0, -1.0, 1.0 + 1e-6, -1.0 - 1e-6])) == [1, 1, 1, 0, 0]
    # the ends widened by 1e-9 of the high end (a reading written in another unit) are inside,
    # up to and including the widened ends themselves
    m = Flowmeter("t", 0.5, 1.0, "0.5..1 m^3/s", "m^3/s")
    inside = [0.5 - 1e-9 * 1.0, 1.0 + 1e-9 * 1.0, 0.5 - 3e-9, 1.0 + 3e-9]
    assert list(m.holds(inside)) == [1, 1, 0, 0]


def test_flows_are_shown_in_the_meters_own_unit(tmp_path):
    """A meter declared in gpm shows the reading in gpm to 4 digits: 1 lpm = 1/3.785411784 gpm
    = 0.2642 gpm; in_unit of 1 gpm in SI gives back '1 gpm'."""
    text = TOP + "# flowmeter.big: 1..5 gpm\nq [lpm],dp [kPa],flowmeter\n1,1,big\n4,1,big\n"
    _f, d = _read(tmp_path, text)
    assert [(r.row, r.reason) for r in d.rows_left_out] == [
        (8, "q = 0.2642 gpm is outside flowmeter 'big' range 1..5 gpm")
    ]
    big = d.flowmeters["big"]
    assert (big.name, big.text, big.unit) == ("big", "1..5 gpm", "gpm")
    assert_allclose([big.low_m3_s, big.high_m3_s], [GAL_L * LPM, 5 * GAL_L * LPM], rtol=1e-14)
    assert big.in_unit(GAL_L * LPM) == "1 gpm"
    assert Flowmeter("x", 0.0, 1.0, "0..1 lpm").in_unit(0.5 * LPM) == "0.5 lpm"  # default lpm


def test_without_a_meter_column_the_reason_uses_the_columns_unit(tmp_path):
    """No flowmeter column: a reading outside every range is shown in the q column's unit
    (25 gpm = 94.64 lpm, beyond 19 lpm), the ranges listed in file order."""
    _f, d = _read(tmp_path, TOP + METERS + "q [gpm],dp [kPa]\n0.1,1\n25,1\n")
    assert [(r.row, r.reason) for r in d.rows_left_out] == [
        (10, "q = 25 gpm is outside every declared flowmeter range "
            "(turbine1 0.19..1.9 lpm, turbine2 1.9..19 lpm)"),
    ]  # fmt: skip
    assert_allclose(d.q_m3_s, [0.1 * GAL_L * LPM], rtol=1e-14)  # 0.379 lpm: turbine 1's range
    assert_allclose(d.out_of_range_q_m3_s, [25 * GAL_L * LPM], rtol=1e-14)
    assert_allclose(d.out_of_range_dp_pa, [1e3])


def test_rows_left_out_are_counted_in_line_order_with_their_reasons(tmp_path):
    """A non-numeric row, an out-of-range row and an empty meter cell, interleaved: every one
    is reported once, in line order; only the out-of-range reading is kept for plots."""
    rows = "0.1,7,turbine1\nx,1,turbine1\n1,0.5,turbine1\n2,1,\n30,9,turbine2\n5,13,turbine2\n"
    _, d = _read(tmp_path, TOP + METERS + "q [lpm],dp [kPa],flowmeter\n" + rows)
    assert [(r.row, r.reason) for r in d.rows_left_out] == [
        (9, "q = 0.1 lpm is outside flowmeter 'turbine1' range 0.19..1.9 lpm"),
        (10, "column 'q [lpm]': 'x' is not a number"),
        (12, "column 'flowmeter': empty"),
        (13, "q = 30 lpm is outside flowmeter 'turbine2' range 1.9..19 lpm"),
    ]
    assert list(d.lines) == [11, 14]
    assert d.meters == ["turbine1", "turbine2"]
    assert_allclose(d.out_of_range_q_m3_s, [0.1 * LPM, 30 * LPM], rtol=1e-15)
    assert_allclose(d.out_of_range_dp_pa, [7e3, 9e3])
    assert_allclose(d.dp_pa, [0.5e3, 13e3])
    # without a meter column the non-numeric row still comes in its place
    _f, d = _read(tmp_path, TOP + METERS + "q [lpm],dp [kPa]\n0.1,1\nx,1\n1,1\n", "u.csv")
    assert [r.row for r in d.rows_left_out] == [9, 10]


def test_no_usable_row_counts_them_and_gives_the_first(tmp_path):
    """Every reading out of range: the error counts the rows and quotes the first reason."""
    f, e = _error(tmp_path, TOP + METERS + "q [lpm],dp [kPa],flowmeter\n,1,turbine1\n"
                  "0.1,1,turbine1\n")  # fmt: skip
    assert str(e) == (f"{f}: no usable row (2 left out; first: line 9: column 'q [lpm]': empty)")


def test_metadata_units_defaults_and_the_rest(tmp_path):
    """Density 1.1 g/cm^3 = 1100 kg/m^3, default 1059 (section 2); a bare temperature is °C
    (40 → 313.15 K); path 2; the metadata the reader does not use is kept, the meters and the
    known keys are not; all_metadata holds every line."""
    text = (
        "# hydromount: track\n# channel: A\n# path: 2\n# length: 186 mm\n# area: 27.26 mm^2\n"
        "# density: 1.1 g/cm^3\n# temperature: 40\n# fluid: glycol\n# operator: someone\n"
        "# flowmeter.rotameter: 2.3..23 lpm\nq [lpm],dp [kPa]\n3,1\n"
    )
    f, d = _read(tmp_path, text)
    assert (d.channel, d.path, d.name, d.fluid) == ("A", 2, "A2", "glycol")
    assert_allclose([d.length_m, d.area_m2], [0.186, 27.26e-6], rtol=1e-15)
    assert_allclose(d.density_kg_m3, 1100.0, rtol=1e-15)
    assert_allclose(d.temperature_K, 313.15, rtol=1e-15)
    assert d.metadata == {"operator": "someone"}
    assert d.all_metadata == {
        "channel": "A", "path": "2", "length": "186 mm", "area": "27.26 mm^2",
        "density": "1.1 g/cm^3", "temperature": "40", "fluid": "glycol", "operator": "someone",
        "flowmeter.rotameter": "2.3..23 lpm",
    }  # fmt: skip
    assert d.source == str(f)
    f, d = _read(tmp_path, TOP + "q [lpm],dp [kPa]\n1,1\n", "plain.csv")
    assert d.density_kg_m3 == 1059.0
    assert d.temperature_K is None
    assert d.fluid is None
    assert d.flowmeters == {}
    assert d.meters is None


def test_flowmeter_ranges_written_every_way(tmp_path):
    """A decimal comma (0,19..1,9), spaces around '..', and a range from 0 are ranges; the meter
    keeps its text and unit."""
    text = TOP + "# flowmeter.a: 0,19..1,9 lpm\n# flowmeter.b:  0 .. 5e-5  m^3/s \n"
    _f, d = _read(tmp_path, text + "q [lpm],dp [kPa],flowmeter\n1,1,a\n0,0,b\n")
    a, b = d.flowmeters["a"], d.flowmeters["b"]
    assert_allclose([a.low_m3_s, a.high_m3_s], [0.19 * LPM, 1.9 * LPM], rtol=1e-15)
    assert (b.low_m3_s, b.high_m3_s, b.unit, b.text) == (0.0, 5e-5, "m^3/s", "0 .. 5e-5  m^3/s")
    assert list(d.lines) == [9, 10]  # q = 0 is inside 0..5e-5 m^3/s


@pytest.mark.parametrize(
    ("meter", "line", "why"),
    [
        ("# flowmeter.: 0.19..1.9 lpm", 6,
         "metadata 'flowmeter.' is '0.19..1.9 lpm': expected '# flowmeter.NAME: LOW..HIGH UNIT' "
         "(e.g. '# flowmeter.turbine1: 0.19..1.9 lpm')"),
        ("# flowmeter.t: 0.1.2..1.9 lpm", 6,
         "metadata 'flowmeter.t': '0.1.2..1.9 lpm' is not LOW..HIGH UNIT"),
        ("# flowmeter.t: 0.19..1.9 furlong", 6,  # a length
         "metadata 'flowmeter.t': unit 'furlong' is not a volume flow rate (lpm, gpm, m^3/s, ...)"),
        ("# flowmeter.t: 1.9..1.9 lpm", 6,
         "metadata 'flowmeter.t': expected 0 ≤ LOW < HIGH, got '1.9..1.9 lpm'"),
        ("# flowmeter.t: -0.1..1.9 lpm", 6,
         "metadata 'flowmeter.t': expected 0 ≤ LOW < HIGH, got '-0.1..1.9 lpm'"),
    ],
)  # fmt: skip
def test_malformed_flowmeter_lines_name_the_line(tmp_path, meter, line, why):
    """docs/formats.md: '# flowmeter.NAME: LOW..HIGH UNIT'; the error names the file, the
    metadata line and what was wrong."""
    f, e = _error(tmp_path, TOP + meter + "\nq [lpm],dp [kPa]\n1,1\n")
    assert str(e) == f"{f}:{line}: {why}"


@pytest.mark.parametrize(
    ("change", "line", "why"),
    [
        (("# area: 0.2726 cm^2", "# area: 0 cm^2"), 5, "metadata 'area' must be positive"),
        (("# length: 16.1 cm", "# length: 0 cm"), 4, "metadata 'length' must be positive"),
        (("# path: 1\n", "# path: 1\n# density: 0 kg/m^3\n"), 4,
         "metadata 'density' must be positive"),
        (("# channel: N", "# channel:"), 2, "metadata 'channel' is empty"),
    ],
)  # fmt: skip
def test_bad_metadata_values_name_the_line(tmp_path, change, line, why):
    """Length, area and density must be positive, the channel non-empty: file:line: reason."""
    f, e = _error(tmp_path, TOP.replace(*change) + "q [lpm],dp [kPa]\n1,1\n")
    assert str(e) == f"{f}:{line}: {why}"


def test_meter_column_errors_name_the_column_and_the_fix(tmp_path):
    """A meter column without declared meters, and an undeclared meter name (row and column),
    with the declared names listed and the line to add."""
    f, e = _error(tmp_path, TOP + "q [lpm],dp [kPa],flowmeter\n1,1,turbine1\n")
    assert str(e) == (
        f"{f}: column 'flowmeter': there is a 'flowmeter' column but no "
        "'# flowmeter.NAME: LOW..HIGH UNIT' line declares a meter's range"
    )
    f, e = _error(tmp_path, TOP + METERS + "q [lpm],dp [kPa],flowmeter\n1,1,turbine1\n2,1,tb2\n")
    assert str(e) == (
        f"{f}:10: column 'flowmeter': flowmeter 'tb2' is not declared; declared: turbine1, "
        "turbine2 (add '# flowmeter.tb2: LOW..HIGH UNIT')"
    )
