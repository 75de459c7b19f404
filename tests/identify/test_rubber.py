"""Rubber tests: the reader's K, φ → k_r, b_r conversion and the frequency table."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.cli import main
from hydromount.datasets.rubber import read_rubber
from hydromount.datasets.synthetic.rubber import rubber_truth, write_rubber_csv
from hydromount.errors import InputError
from hydromount.identify.fragments import rubber_fragment
from hydromount.identify.rubber import fit_rubber
from hydromount.params import Rubber, split_within


@pytest.mark.parametrize("form", ["K, phi", "k_r, b_r"])
def test_noise_free_test_gives_the_true_table(tmp_path, form):
    f = np.array([1.0, 3.0, 10.0, 30.0])
    path = write_rubber_csv(tmp_path / "r.csv", f, form=form)
    fit = fit_rubber(read_rubber(path))
    k, b = rubber_truth(f)
    # the file holds 12 significant digits; cos/sin of φ lose nothing worth counting
    assert_allclose(fit.frequency_hz, f)
    assert_allclose(fit.stiffness_N_m, k, rtol=1e-10)
    assert_allclose(fit.damping_N_s_m, b, rtol=1e-9)
    assert fit.piston_area_m2 == pytest.approx(5.027e-3)
    assert fit.form == form


def test_k_phi_conversion_by_hand(tmp_path):
    text = "# hydromount: rubber\nfrequency [Hz],K [kN/m],phi [deg]\n10,250,30\n"
    (tmp_path / "r.csv").write_text(text)
    d = read_rubber(tmp_path / "r.csv")
    assert_allclose(d.stiffness_N_m, [250e3 * math.cos(math.pi / 6)])
    assert_allclose(d.damping_N_s_m, [250e3 * 0.5 / (2 * math.pi * 10)])
    assert d.piston_area_m2 is None


def test_table_is_sorted_repeats_averaged_and_interpolated(tmp_path):
    text = (
        "# hydromount: rubber\n# piston_area: 50.27 cm^2\n"
        "frequency [Hz],k_r [N/mm],b_r [N*s/m]\n20,210,140\n5,200,150\n20,214,144\n0,1,1\n"
        "10,abc,1\n1,-5,1\n"
    )
    (tmp_path / "r.csv").write_text(text)
    fit = fit_rubber(read_rubber(tmp_path / "r.csv"))
    assert_allclose(fit.frequency_hz, [5.0, 20.0])
    assert_allclose(fit.stiffness_N_m, [200e3, 212e3])
    assert_allclose(fit.damping_N_s_m, [150.0, 142.0])
    assert fit.duplicates == [
        {
            "frequency_Hz": 20.0,
            "rows": [4, 6],
            "stiffness_spread_N_m": 4000.0,
            "damping_spread_N_s_m": 4.0,
        }
    ]
    assert [(r.row, r.reason) for r in fit.rows_left_out] == [
        (7, "column 'frequency [Hz]': frequency 0 Hz is not positive"),
        (8, "column 'k_r [N/mm]': 'abc' is not a number"),
        (9, "k_r = -5000 N/m is negative"),
    ]
    rubber = fit.to_rubber()
    assert isinstance(rubber, Rubber)
    assert_allclose(rubber.piston_area_m2, 5.027e-3)
    assert_allclose(rubber.stiffness(12.5), 206e3)  # linear between 5 and 20 Hz
    assert_allclose(rubber.stiffness([1.0, 100.0]), [200e3, 212e3])  # held beyond the ends
    frag = rubber_fragment(fit)
    table, within = split_within(frag["rubber"], "rubber")  # the table, and its branches
    assert Rubber.from_dict(table) == rubber
    assert within["rubber.maxwell"]["maxwell_time_s"] == list(fit.branches.time_s)
    assert frag["provenance"]["files"][0]["file"] == str(tmp_path / "r.csv")
    assert "frequency [Hz]" in fit.summary()


def test_no_piston_area_needs_one(tmp_path):
    path = write_rubber_csv(tmp_path / "r.csv", piston_area_m2=None)
    fit = fit_rubber(read_rubber(path))
    assert "piston_area_m2" not in rubber_fragment(fit)["rubber"]
    with pytest.raises(InputError, match="no piston area"):
        fit.to_rubber()
    assert fit.to_rubber(4e-3).piston_area_m2 == 4e-3


_BAD = [
    ("", "the file is empty"),
    ("# hydromount: track\nq [lpm],dp [kPa]\n1,1\n", "this is a 'track' file, expected 'rubber'"),
    ("# hydromount: rubber\nf [Hz],k_r [N/m],b_r [N*s/m]\n1,1,1\n", "missing column 'frequency"),
    ("# hydromount: rubber\nfrequency [Hz],k [N/m]\n1,1\n", "expected columns 'k_r [..]' and"),
    ("# hydromount: rubber\nfrequency [Hz],k_r [N/m]\n1,1\n", "missing column 'b_r [unit]'"),
    ("# hydromount: rubber\nfrequency [Hz],K [N/m],phi [N]\n1,1,1\n", "is not an angle"),
    ("# hydromount: rubber\nfrequency [Hz],k_r [N],b_r [N*s/m]\n1,1,1\n", "is not a stiffness"),
    (
        "# hydromount: rubber\n# piston_area: 5 mm\nfrequency [Hz],k_r [N/m],b_r [N*s/m]\n1,1,1\n",
        "metadata 'piston_area': unit 'mm' is not an area",
    ),
    ("# hydromount: rubber\nfrequency [Hz],k_r [N/m],b_r [N*s/m]\n-1,1,1\n", "no usable row"),
]


@pytest.mark.parametrize(("text", "message"), _BAD)
def test_bad_input_is_a_clear_error_and_exit_code_2(tmp_path, capsys, text, message):
    f = tmp_path / "r.csv"
    f.write_text(text)
    with pytest.raises(InputError, match=None) as exc:
        read_rubber(f)
    assert message in str(exc.value)
    assert main(["fit", "rubber", str(f)]) == 2
    assert message in capsys.readouterr().err
