"""The track reader: metadata, units, flowmeter ranges, rows left out, bad input."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount import laws
from hydromount.cli import main
from hydromount.datasets.synthetic.track import track_readings, write_track_csv
from hydromount.datasets.track import read_track
from hydromount.errors import InputError

HEAD = (
    "# hydromount: track\n# channel: N\n# path: 1\n# length: 16.1 cm\n# area: 0.2726 cm^2\n"
    "# flowmeter.turbine1: 0.19..1.9 lpm\n# flowmeter.turbine2: 1.9..19 lpm\n"
)


def _write(tmp_path, text, name="t.csv"):
    f = tmp_path / name
    f.write_text(text)
    return f


def test_reads_synthetic_file_and_leaves_out_the_out_of_range_readings(tmp_path):
    r = track_readings(seed=3, out_of_range=4)
    f = write_track_csv(tmp_path / "N1.csv", r)
    d = read_track(f)
    assert (d.channel, d.path, d.name) == ("N", 1, "N1")
    assert_allclose([d.length_m, d.area_m2, d.density_kg_m3], [0.161, 0.2726e-4, 1059.0])
    assert_allclose(d.temperature_K, 313.15)
    assert d.fluid == "glycol mixture"
    assert set(d.flowmeters) == {"turbine1", "turbine2", "rotameter"}
    assert_allclose(d.flowmeters["turbine1"].low_m3_s, 0.19 * laws.LPM_M3_S)
    # every reading outside its meter's range is left out, the rest kept (values to 12 digits)
    assert len(d.rows_left_out) == int((~r.in_range).sum()) == 4
    assert_allclose(d.q_m3_s, r.q_m3_s[r.in_range], rtol=1e-11)
    assert_allclose(d.dp_pa, r.dp_pa[r.in_range], rtol=1e-11)
    assert_allclose(d.out_of_range_q_m3_s, r.q_m3_s[~r.in_range], rtol=1e-11)
    for row in d.rows_left_out:
        assert "outside flowmeter" in row.reason
        assert any(
            f"'{m}' range {lo:g}..{hi:g} lpm" in row.reason
            for m, (lo, hi) in r.flowmeters_lpm.items()
        )
    assert d.metadata["synthetic"] == "true"
    assert d.metadata["true_law"].startswith("quadratic: k_kPa_per_lpm2 = 0.529")


def test_reason_names_the_meter_and_its_range(tmp_path):
    f = _write(
        tmp_path,
        HEAD + "q [lpm],dp [kPa],flowmeter\n0.1,0.005,turbine1\n1,0.5,turbine1\n5,13,turbine2\n",
    )
    d = read_track(f)
    assert [(r.row, r.reason) for r in d.rows_left_out] == [
        (9, "q = 0.1 lpm is outside flowmeter 'turbine1' range 0.19..1.9 lpm")
    ]
    assert d.meters == ["turbine1", "turbine2"]


def test_without_a_flowmeter_column_readings_outside_every_range_are_left_out(tmp_path):
    f = _write(tmp_path, HEAD + "q [lpm],dp [kPa]\n0.1,0.005\n1,0.5\n25,300\n")
    d = read_track(f)
    assert [r.row for r in d.rows_left_out] == [9, 11]
    assert "outside every declared flowmeter range (turbine1 0.19..1.9 lpm" in (
        d.rows_left_out[0].reason
    )
    assert d.meters is None


def test_no_flowmeters_declared_keeps_every_numeric_reading(tmp_path):
    text = "# hydromount: track\n# channel: A\n# path: 2\n# length: 18.6 cm\n# area: 27.26 mm^2\n"
    d = read_track(_write(tmp_path, text + "q [gpm],dp [psi]\n0,0\n1,2\n"))
    assert_allclose(d.area_m2, 0.2726e-4)
    assert len(d.q_m3_s) == 2
    assert d.rows_left_out == []


def test_non_numeric_and_empty_cells_are_left_out_with_their_lines(tmp_path):
    f = _write(
        tmp_path,
        HEAD + "q [lpm],dp [kPa],flowmeter\n1,0.5,turbine1\n2,,turbine2\n"
        "abc,3,turbine2\n4,8.4,turbine2\n5,13,\n",
    )
    d = read_track(f)
    assert [(r.row, r.reason) for r in d.rows_left_out] == [
        (10, "column 'dp [kPa]': empty"),
        (11, "column 'q [lpm]': 'abc' is not a number"),
        (13, "column 'flowmeter': empty"),
    ]
    assert list(d.lines) == [9, 12]


_BAD = [
    ("", "the file is empty"),
    (
        "# hydromount: compliance\n# chamber: upper\np_gauge [kPa],volume [cc]\n1,1\n",
        "this is a 'compliance' file, expected 'track'",
    ),
    (HEAD + "flow [lpm],dp [kPa]\n1,1\n", "missing column 'q [unit]'"),
    (HEAD + "q [lpm],p [kPa]\n1,1\n", "missing column 'dp [unit]'"),
    (HEAD + "q [lpm],dp [lpm]\n1,1\n", "column 'dp [lpm]': unit 'lpm' is not a pressure"),
    (HEAD + "q [kPa],dp [kPa]\n1,1\n", "unit 'kPa' is not a volume flow rate"),
    (
        HEAD.replace("# path: 1", "# path: 3") + "q [lpm],dp [kPa]\n1,1\n",
        "metadata 'path' is '3': expected one of 1, 2",
    ),
    (HEAD.replace("# path: 1\n", "") + "q [lpm],dp [kPa]\n1,1\n", "missing metadata line '# path"),
    (
        HEAD.replace("# length: 16.1 cm\n", "") + "q [lpm],dp [kPa]\n1,1\n",
        "missing metadata line '# length: ...'",
    ),
    (
        HEAD.replace("# area: 0.2726 cm^2\n", "") + "q [lpm],dp [kPa]\n1,1\n",
        "missing metadata line '# area: ...'",
    ),
    (
        HEAD.replace("# channel: N\n", "") + "q [lpm],dp [kPa]\n1,1\n",
        "missing metadata line '# channel: ...'",
    ),
    (
        HEAD.replace("0.2726 cm^2", "0.2726 cm") + "q [lpm],dp [kPa]\n1,1\n",
        "metadata 'area': unit 'cm' is not an area",
    ),
    (
        HEAD.replace("0.19..1.9 lpm", "0.19 to 1.9 lpm") + "q [lpm],dp [kPa]\n1,1\n",
        "expected '# flowmeter.NAME: LOW..HIGH UNIT'",
    ),
    (
        HEAD.replace("0.19..1.9 lpm", "1.9..0.19 lpm") + "q [lpm],dp [kPa]\n1,1\n",
        "expected 0 ≤ LOW < HIGH",
    ),
    (
        HEAD.replace("0.19..1.9 lpm", "0.19..1.9 kPa") + "q [lpm],dp [kPa]\n1,1\n",
        "unit 'kPa' is not a volume flow rate",
    ),
    (
        HEAD + "q [lpm],dp [kPa],flowmeter\n1,0.5,turbin1\n",
        "t.csv:9: column 'flowmeter': flowmeter 'turbin1' is not declared; declared: turbine1",
    ),
    (
        HEAD.replace("# flowmeter.turbine1: 0.19..1.9 lpm\n# flowmeter.turbine2: 1.9..19 lpm\n", "")
        + "q [lpm],dp [kPa],flowmeter\n1,0.5,turbine1\n",
        "there is a 'flowmeter' column but no '# flowmeter.NAME",
    ),
    (HEAD + "q [lpm],dp [kPa]\n0.1,x\n", "no usable row (1 left out; first: line 9"),
    (
        HEAD.replace("16.1 cm", "-16.1 cm") + "q [lpm],dp [kPa]\n1,1\n",
        "metadata 'length' must be positive",
    ),
]


@pytest.mark.parametrize(("text", "message"), _BAD)
def test_bad_input_is_a_clear_error_and_exit_code_2(tmp_path, capsys, text, message):
    f = _write(tmp_path, text)
    with pytest.raises(InputError) as exc:
        read_track(f)
    assert message in str(exc.value)
    assert str(f) in str(exc.value)
    assert main(["fit", "track", str(f)]) == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err


def test_missing_file_is_exit_code_2(tmp_path, capsys):
    assert main(["fit", "track", str(tmp_path / "nope.csv")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_reading_at_a_range_end_written_in_other_units_is_kept(tmp_path):
    q_gpm = 1.9 * laws.LPM_M3_S / 6.30901964e-5  # 1.9 lpm in US gpm, to 12 digits
    f = _write(tmp_path, HEAD + f"q [gpm],dp [kPa],flowmeter\n{q_gpm:.12g},1.9,turbine1\n")
    assert read_track(f).rows_left_out == []
    assert np.isclose(read_track(f).q_m3_s[0], 1.9 * laws.LPM_M3_S, rtol=1e-9)
