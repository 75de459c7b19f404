"""Certified reference problems of polynomial least squares (NIST StRD, Linear Regression).

The files are in ``tests/data/nist`` (see ``tests/data/README.md`` for where each came from).
As in lmfit's NIST StRD tests, the number of matching significant digits of a value v against
the certified value c is  −log10(|v − c| / |c|); for a certified standard error of exactly zero
(Wampler1, Wampler2: exact fits) the digits are counted against the coefficient instead,
−log10(stderr / |c_coef|).
"""

import re
from pathlib import Path

import numpy as np
import pytest

from hydromount.identify.regression import linear_least_squares

NIST = Path(__file__).parent.parent / "data" / "nist"
PROBLEMS = ["Filip", "Pontius", "Wampler1", "Wampler2", "Wampler3", "Wampler4", "Wampler5"]
#: The issue asks for 6 significant digits on every coefficient and standard error.
MIN_DIGITS = 6.0


def read_strd(name):
    """Certified (estimate, stderr) per parameter and the (y, x) data of an StRD file."""
    certified, data, in_data = [], [], False
    for line in (NIST / f"{name}.dat").read_text().splitlines():
        if re.match(r"^Data:\s+y\s+x", line):
            in_data = True
            continue
        if in_data:
            if line.strip():
                data.append([float(v) for v in line.split()])
            continue
        m = re.match(r"^\s*B(\d+)\s+(\S+)\s+(\S+)\s*$", line)
        if m:
            certified.append((float(m.group(2)), float(m.group(3))))
    return np.array(certified), np.array(data)


def digits(value, certified):
    return -np.log10(np.abs(value - certified) / np.abs(certified) + 1e-300)


@pytest.mark.parametrize("solver", ["lmfit", "qr"])
@pytest.mark.parametrize("name", PROBLEMS)
def test_certified_values(name, solver):
    certified, data = read_strd(name)
    y, x = data[:, 0], data[:, 1]
    p = len(certified)
    design = x[:, None] ** np.arange(p)
    fit = linear_least_squares(design, y, solver=solver)
    value_digits = digits(fit.coefficients, certified[:, 0])
    assert value_digits.min() >= MIN_DIGITS, value_digits
    if np.all(certified[:, 1] == 0.0):
        se_digits = -np.log10(fit.stderr / np.abs(certified[:, 0]) + 1e-300)
    else:
        se_digits = digits(fit.stderr, certified[:, 1])
    assert se_digits.min() >= MIN_DIGITS, se_digits


def test_residual_at_certified_values_is_the_minimum():
    """lmfit's NIST tests first check the residual at the certified parameters."""
    certified, data = read_strd("Pontius")
    y, x = data[:, 0], data[:, 1]
    design = x[:, None] ** np.arange(3)
    fit = linear_least_squares(design, y, solver="qr")
    rss_certified = float(np.sum((y - design @ certified[:, 0]) ** 2))
    # Certified residual sum of squares 0.155761768796992E-05 (Pontius.dat, ANOVA table).
    np.testing.assert_allclose(rss_certified, 0.155761768796992e-05, rtol=1e-9)
    np.testing.assert_allclose(fit.rss, 0.155761768796992e-05, rtol=1e-9)
