"""Drive records in the timehistory format: what they need, what is refused (file, line, column,
exit 2), and sine records read exactly as before."""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from hydromount.cli import main
from hydromount.datasets.timehistory import TimeHistory, read_timehistory, write_timehistory
from hydromount.errors import InputError

HEAD = "# hydromount: timehistory\n# excitation: drive\n"


def _rows(n=6, dt=0.001):
    return "".join(f"{i * dt:.10g},{np.sin(i):.6f}\n" for i in range(n))


def test_a_drive_needs_only_t_and_x(tmp_path):
    f = tmp_path / "d.csv"
    f.write_text(HEAD + "# preload: -1200 N\n# temperature: 60 degC\nt [ms],x [mm]\n"
                 + _rows(5, 1.0))  # fmt: skip
    d = read_timehistory(f)
    assert d.excitation == "drive"
    assert (d.F_T, d.frequency_hz, d.amplitude_m, d.preload_n) == (None, None, None, -1200.0)
    assert_allclose(d.t, [0.0, 0.001, 0.002, 0.003, 0.004])
    assert_allclose(d.sample_rate_hz, 1000.0)
    assert d.metadata == {"temperature": "60 degC"}
    assert "F_T [N]" not in d.to_pandas().columns
    assert "excitation='drive'" in repr(d)


def test_a_measured_drive_keeps_its_force_and_pressure(tmp_path):
    t = np.arange(200) / 2000.0
    d = TimeHistory(t=t, x=1e-4 * np.sin(40 * t), F_T=30 * np.cos(40 * t), frequency_hz=None,
                    amplitude_m=None, signals={"p1": 1.1e5 + 5e3 * np.sin(40 * t)},
                    source="measured", excitation="drive")  # fmt: skip
    path = write_timehistory(tmp_path / "m.csv", d)
    head = path.read_text().splitlines()[:4]
    assert head == ["# hydromount: timehistory", "# excitation: drive", "# source: measured",
                    "t [s],x [mm],F_T [N],p1 [kPa]"]  # fmt: skip
    back = read_timehistory(path)
    # 10 significant digits: 5e-10 of each value (the unit conversions add ~1e-16)
    assert_allclose(back.F_T, d.F_T, rtol=5.1e-10)
    assert_allclose(back.p1, d.signals["p1"], rtol=5.1e-10)
    assert back.source == "measured"


def test_sine_records_are_as_before(tmp_path):
    t = np.linspace(0, 0.2, 101)
    sine = TimeHistory(t=t, x=0.5e-3 * np.sin(2 * np.pi * 10 * t),
                       F_T=300 * np.sin(2 * np.pi * 10 * t), frequency_hz=10.0,
                       amplitude_m=0.5e-3)  # fmt: skip
    assert sine.excitation == "sine"
    text = write_timehistory(tmp_path / "s.csv", sine).read_text()
    assert text.startswith("# hydromount: timehistory\n# frequency: 10 Hz\n# amplitude: 0.5 mm\n")
    assert "excitation" not in text
    explicit = tmp_path / "e.csv"
    explicit.write_text(text.replace("# frequency", "# excitation: sine\n# frequency", 1))
    a, b = read_timehistory(tmp_path / "s.csv"), read_timehistory(explicit)
    for field in dataclasses.fields(TimeHistory):
        if field.name not in ("path", "t", "x", "F_T"):
            assert getattr(a, field.name) == getattr(b, field.name), field.name
    for name in ("t", "x", "F_T"):
        assert_array_equal(getattr(a, name), getattr(b, name))
    # a sine still leaves out a bad row (a drive refuses it, below)
    bad = tmp_path / "b.csv"
    lines = text.splitlines()
    lines[5] = lines[5].split(",")[0] + ",,1"
    bad.write_text("\n".join(lines) + "\n")
    assert [r.row for r in read_timehistory(bad).rows_left_out] == [6]
    with pytest.raises(ValueError, match="a sine record needs"):
        TimeHistory(t=t, x=t, F_T=None, frequency_hz=10.0, amplitude_m=1e-3)


BAD = {
    # name: (file text, line, column, message)
    "non-uniform t": (HEAD + "t [s],x [mm]\n0,0\n0.001,1\n0.002,2\n0.0031,3\n0.0041,4\n", 7,
                      "t [s]", "not uniformly sampled: a gap of 0.0011 s"),
    "a dropped row": (HEAD + "t [s],x [mm]\n0,0\n0.001,1\n0.003,3\n0.004,4\n0.005,5\n", 6,
                      "t [s]", "a gap of 0.002 s"),
    "a step off by 1e-5": (HEAD + "t [s],x [mm]\n0,0\n1,1\n2,2\n3.00001,3\n4.00001,4\n", 7,
                           "t [s]", "a gap of 1.00001 s"),
    "NaN in x": (HEAD + "t [s],x [mm]\n0,0\n0.001,nan\n0.002,2\n", 5, "x [mm]",
                 "'nan' is not a finite number: a drive record cannot leave out a row"),
    "empty x": (HEAD + "t [s],x [mm]\n0,0\n0.001,\n0.002,2\n", 5, "x [mm]", "empty"),
    "empty t": (HEAD + "t [s],x [mm]\n0,0\n,1\n0.002,2\n", 5, "t [s]", "empty"),
    "text in x": (HEAD + "t [s],x [mm]\n0,0\n0.001,1\n0.002,abc\n", 6, "x [mm]",
                  "'abc' is not a number"),
    "bad F_T": (HEAD + "t [s],x [mm],F_T [N]\n0,0,1\n0.001,1,\n0.002,2,3\n", 5, "F_T [N]",
                "empty"),
    "one sample": (HEAD + "t [s],x [mm]\n0,0\n", 4, "t [s]", "at least 2 samples, this one has 1"),
    "unknown excitation": ("# hydromount: timehistory\n# excitation: chirp\nt [s],x [mm]\n0,0\n"
                           "1,1\n", 2, None, "metadata 'excitation' is 'chirp': expected one "
                           "of sine, drive"),
}  # fmt: skip


@pytest.mark.parametrize("case", list(BAD))
def test_bad_drive_records_name_the_line_and_column(tmp_path, case, capsys):
    text, line, column, message = BAD[case]
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(InputError) as info:
        read_timehistory(f)
    e = info.value
    assert (e.file, e.row, e.column) == (str(f), line, column)
    assert message in e.message
    # through the command line (any command that reads the record): exit 2, one line
    assert main(["compare", str(f), "kim-singh-1993-N"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"hydromount: error: {f}:{line}: ")
    assert message in err
    assert err.count("\n") == 1


def test_a_drive_written_with_rounded_times_is_uniform(tmp_path):
    """t = n / 3000 to 10 digits deviates from a uniform step by up to 1.5e-5 of it at 40 s:
    the written digits' allowance, not a gap (a gap is 100 % of a step)."""
    n = np.arange(38000, 38006)
    f = tmp_path / "d.csv"
    f.write_text(HEAD + "t [s],x [mm]\n" + "".join(f"{v / 3000:.10g},0\n" for v in n))
    # five steps span 1.7 ms, each end rounded by up to 6.7e-9 s: 1e-5 of the rate
    assert_allclose(read_timehistory(f).sample_rate_hz, 3000.0, rtol=1e-5)
    f.write_text(HEAD + "t [s],x [mm]\n" + "".join(f"{v / 3000:.6g},0\n" for v in n))
    with pytest.raises(InputError, match="not uniformly sampled"):
        read_timehistory(f)  # 6 digits: steps of 0.3 and 0.4 ms
