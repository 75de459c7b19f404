"""The Fig. 7/8 amplitude study (docs/gas-release.md): its table against the steady states."""

import io

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.datasets import load_params
from hydromount.reports.gas_study import FIG7_AMPLITUDES_M, amplitude_study


def test_amplitudes_are_fig7s():
    assert_allclose(FIG7_AMPLITUDES_M, [0.5e-3, 0.6e-3, 0.7e-3, 0.8e-3, 0.9e-3, 1.0e-3])


@pytest.mark.slow
def test_table_rows_and_figure():
    p = load_params("kim-singh-1993-N")
    study = amplitude_study({"paper": p}, 15.0, (0.5e-3, 1.0e-3))
    rows = np.array(study.rows("paper"))
    for row, ss in zip(rows, study.runs["paper"], strict=True):
        X = row[0] * 1e-3
        # only the first harmonic does work against x = X sin ωt: W = π F̂_T1 X sin φ_K
        W = np.pi * ss.harmonics.amplitude[0] * X * np.sin(ss.phi_K_rad)
        assert_allclose(row[1], W, rtol=1e-4)  # the quadratures' tolerance, 1e-7 per cycle
        assert_allclose(row[2], row[1] / row[0] ** 2)
    # docs/reproduction.md: the area grows, W/X² and φ_K fall from 0.5 to 1.0 mm
    assert rows[1, 1] > rows[0, 1]
    assert rows[1, 2] < rows[0, 2]
    assert rows[1, 4] < rows[0, 4]
    assert "| 0.5 | 0.748 |" in study.table()
    buf = io.BytesIO()
    study.plot(buf, measured_p1_min_kpa=56.5)
    assert buf.getvalue().startswith(b"\x89PNG")
