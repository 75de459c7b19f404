"""Track fits on reverse flows: every law is odd, Δp(−q) = −Δp(q), so readings taken with the
flow reversed (q < 0, Δp < 0) carry the same information as forward ones.  Mirroring some or
all readings must leave every fit unchanged, with either weighting; the relative weights
1/|Δp̂| in particular must stay positive on negative flows."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.datasets.synthetic.track import track_readings
from hydromount.datasets.track import TrackData
from hydromount.identify.track import fit_track

TRUTH = {
    "quadratic": {"k_kPa_per_lpm2": 0.958},
    "linear-quadratic": {"linear_kPa_per_lpm": 0.2, "k_kPa_per_lpm2": 0.958},
    "power": {"k_kPa_per_lpm_n": 0.958, "exponent": 1.8},
}


def _data(r, sign) -> TrackData:
    """The in-range readings with their flows (and drops) multiplied by ``sign`` (±1 each)."""
    m = r.in_range
    s = np.broadcast_to(sign, m.sum())
    return TrackData(
        r.channel, r.path, r.length_cm * 1e-2, r.area_cm2 * 1e-4, r.density_kg_m3,
        s * r.q_m3_s[m], s * r.dp_pa[m], np.arange(m.sum()) + 1, f"<{r.channel}{r.path}>",
    )  # fmt: skip


@pytest.mark.parametrize("weights", ["none", "relative"])
@pytest.mark.parametrize("law", list(TRUTH))
def test_mirrored_readings_give_the_same_fit(law, weights):
    """All reversed, or every other one reversed: the same coefficients and standard errors
    (1e-9 relative for the linear solvers, rounding only; 1e-6 for lmfit's iterations)."""
    r = track_readings(law=law, truth=TRUTH[law], seed=21)
    base = fit_track([_data(r, 1.0)], law=law, weights=weights)[0]
    n = int(r.in_range.sum())
    alternate = np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
    rtol = 1e-6 if law == "power" else 1e-9
    for sign in (-1.0, alternate):
        fit = fit_track([_data(r, sign)], law=law, weights=weights)[0]
        for key, value in base.coefficients.items():
            assert_allclose(fit.coefficients[key], value, rtol=rtol, err_msg=key)
            assert_allclose(fit.stderr[key], base.stderr[key], rtol=rtol, err_msg=key)
    for key, true in TRUTH[law].items():  # and the fit is the truth's, to its own errors
        assert abs(base.coefficients[key] - true) < 4 * base.stderr[key]
