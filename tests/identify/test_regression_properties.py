"""linear_least_squares against independent computations of the same least-squares problem.

Known truths: numpy's SVD solver (``lstsq``), ``polyfit`` and ``scipy.stats.linregress`` on the
same data; the analytic covariance of ordinary least squares s² (AᵀA)⁻¹, s² = RSS/(n − p),
written out with ``numpy.linalg.inv``; Student's t quantiles from scipy; the weighted problem
as the ordinary one on rows scaled by w.  The designs here are well conditioned (scaled
condition number < 1e3), so any two double-precision solvers agree to ~1e-13 relative; the
tolerances (1e-10 for values, 1e-9 for covariances, which square the design) leave a margin
of 1000 over that.
"""

import re

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import stats

from hydromount.identify.regression import (
    SOLVERS,
    LinearFit,
    RankDeficient,
    linear_least_squares,
)


def _exactly(message: str) -> str:
    """A ``match`` pattern for exactly this message."""
    return f"^{re.escape(message)}$"


def _line(n=25, seed=1):
    """y = 2 + 0.5 x + noise (σ 0.1) on 0..3: a straight line of known intercept and slope."""
    rng = np.random.default_rng(seed)
    x = np.linspace(0.0, 3.0, n)
    y = 2.0 + 0.5 * x + 0.1 * rng.standard_normal(n)
    return x, y, np.column_stack([np.ones_like(x), x])


def _analytic(a, y):
    """b = (AᵀA)⁻¹Aᵀy, its covariance s²(AᵀA)⁻¹ and the RSS, written out directly."""
    inv = np.linalg.inv(a.T @ a)
    b = inv @ a.T @ y
    r = y - a @ b
    rss = float(r @ r)
    return b, rss / (len(y) - a.shape[1]) * inv, rss, r


@pytest.mark.parametrize("solver", SOLVERS)
def test_a_straight_line_is_scipy_linregress(solver):
    """Intercept, slope and both standard errors are linregress's (its closed forms)."""
    x, y, a = _line()
    fit = linear_least_squares(a, y, solver=solver)
    lr = stats.linregress(x, y)
    assert_allclose(fit.coefficients, [lr.intercept, lr.slope], rtol=1e-10)
    # lmfit's covariance comes from MINPACK's own factorization: 1e-7 (test_regression_nist)
    rtol = 1e-7 if solver == "lmfit" else 1e-10
    assert_allclose(fit.stderr, [lr.intercept_stderr, lr.stderr], rtol=rtol)
    assert_allclose(np.polyfit(x, y, 1)[::-1], fit.coefficients, rtol=1e-10)
    assert fit.solver == solver


@pytest.mark.parametrize("solver", SOLVERS)
def test_a_cubic_is_numpy_lstsq_with_the_analytic_covariance(solver):
    """A 4-column polynomial design: coefficients, residuals, RSS, dof, covariance, norms and
    the scaled condition number, each against its definition computed by numpy."""
    rng = np.random.default_rng(2)
    x = np.linspace(-1.0, 2.0, 40)
    a = x[:, None] ** np.arange(4)
    y = 1.0 - 2.0 * x + 0.3 * x**3 + 0.05 * rng.standard_normal(len(x))
    fit = linear_least_squares(a, y, solver=solver)
    b, cov, rss, r = _analytic(a, y)
    assert_allclose(fit.coefficients, np.linalg.lstsq(a, y, rcond=None)[0], rtol=1e-10)
    assert_allclose(fit.coefficients, b, rtol=1e-10)
    assert_allclose(fit.residuals, r, rtol=1e-9, atol=1e-14)
    assert_allclose(fit.rss, rss, rtol=1e-10)
    assert fit.dof == 40 - 4
    rtol = 1e-7 if solver == "lmfit" else 1e-9  # lmfit: see the linregress test
    assert_allclose(fit.covariance, cov, rtol=rtol, atol=1e-7 * np.abs(cov).max())
    assert_allclose(fit.stderr, np.sqrt(np.diag(cov)), rtol=rtol)
    norms = np.linalg.norm(a, axis=0)
    assert_allclose(fit.column_norms, norms, rtol=1e-15)
    assert_allclose(fit.condition_scaled, np.linalg.cond(a / norms), rtol=1e-10)
    # the derived scalars, by their definitions
    assert_allclose(fit.rms_residual, np.sqrt(rss / 40), rtol=1e-10)
    assert_allclose(fit.residual_std, np.sqrt(rss / 36), rtol=1e-10)


def test_lmfit_result_is_in_scaled_coordinates_and_qr_has_none():
    """The documented solver_result: lmfit's parameters b0, b1 = coefficient × column norm;
    the QR solver has no such result."""
    _x, y, a = _line()
    fit = linear_least_squares(a, y, solver="lmfit")
    res = fit.solver_result
    assert res.success
    assert list(res.params) == ["b0", "b1"]
    scaled = np.array([res.params["b0"].value, res.params["b1"].value])
    # lmfit iterates from the QR solution of a linear problem: it stays there to ~1e-10
    assert_allclose(scaled, fit.coefficients * fit.column_norms, rtol=1e-9)
    # the analytic Jacobian is used: MINPACK then needs no finite-difference evaluations,
    # one Jacobian per iteration, and it starts at the minimum
    assert res.nfev < 10
    assert linear_least_squares(a, y, solver="qr").solver_result is None


def test_lmfit_without_a_covariance_falls_back_to_the_qr_one(monkeypatch):
    """When lmfit returns no covariance (it could not invert JᵀJ) the QR covariance — the
    analytic one — is kept and the result's message says so."""
    import lmfit

    real = lmfit.minimize

    def no_covar(*args, **kwargs):
        out = real(*args, **kwargs)
        out.covar = None
        return out

    monkeypatch.setattr(lmfit, "minimize", no_covar)
    _x, y, a = _line()
    fit = linear_least_squares(a, y, solver="lmfit")
    _b, cov, _rss, _r = _analytic(a, y)
    assert_allclose(fit.covariance, cov, rtol=1e-9)
    assert fit.solver_result.message.endswith(
        "; lmfit gave no covariance, s²(R^T R)^-1 from QR used"
    )
    assert len(fit.solver_result.message) > len(
        "; lmfit gave no covariance, s²(R^T R)^-1 from QR used"
    )  # lmfit's own message comes first


def test_one_degree_of_freedom_has_a_residual_std():
    """n = p + 1: s = sqrt(RSS/1), and the t interval uses 1 dof (t_0.975,1 = 12.706)."""
    a = np.column_stack([np.ones(3), [0.0, 1.0, 2.0]])
    y = np.array([0.0, 2.0, 1.0])  # a line through these three points leaves RSS = 1.5
    fit = linear_least_squares(a, y, solver="qr")
    b, cov, rss, _r = _analytic(a, y)
    assert fit.dof == 1
    assert_allclose(rss, 1.5, rtol=1e-12)  # residuals -0.5, 1, -0.5
    assert_allclose(fit.residual_std, np.sqrt(1.5), rtol=1e-12)
    ci = fit.confidence_intervals(0.95)
    assert_allclose(stats.t.ppf(0.975, 1), 12.706204736, rtol=1e-9)
    half = 12.706204736174705 * np.sqrt(np.diag(cov))
    assert_allclose(ci, np.column_stack([b - half, b + half]), rtol=1e-9)


@pytest.mark.parametrize("level", [0.5, 0.9, 0.99])
def test_confidence_intervals_are_t_quantile_times_stderr(level):
    """b ± t_{(1+level)/2, n−p} · stderr, shape (p, 2), with the quantile from scipy."""
    _x, y, a = _line()
    fit = linear_least_squares(a, y, solver="qr")
    ci = fit.confidence_intervals(level)
    q = stats.t.ppf(0.5 + level / 2, 23)
    assert ci.shape == (2, 2)
    assert_allclose(ci[:, 0], fit.coefficients - q * fit.stderr, rtol=1e-12)
    assert_allclose(ci[:, 1], fit.coefficients + q * fit.stderr, rtol=1e-12)


@pytest.mark.parametrize("level", [0.0, 1.0, -0.5, 1.5])
def test_confidence_level_outside_0_1_is_refused(level):
    """The message names the level and the allowed range."""
    _x, y, a = _line()
    fit = linear_least_squares(a, y, solver="qr")
    with pytest.raises(
        ValueError, match=_exactly(f"confidence level {level!r} must be between 0 and 1")
    ):
        fit.confidence_intervals(level)


@pytest.mark.parametrize("solver", SOLVERS)
def test_weights_are_ordinary_least_squares_on_scaled_rows(solver):
    """min ‖w (y − A b)‖²: the same b and covariance as OLS on rows (w A, w y); the residuals
    stay y − A b (unweighted), rss is the weighted one."""
    x, y, a = _line(30, seed=3)
    w = 1.0 / (0.5 + x)  # positive, varying weights
    fit = linear_least_squares(a, y, solver=solver, weights=w)
    b, cov, rss, _r = _analytic(a * w[:, None], y * w)
    assert_allclose(fit.coefficients, b, rtol=1e-10)
    rtol = 1e-7 if solver == "lmfit" else 1e-9
    assert_allclose(fit.covariance, cov, rtol=rtol)
    assert_allclose(fit.rss, rss, rtol=1e-10)
    assert_allclose(fit.residuals, y - a @ b, rtol=1e-9, atol=1e-14)
    assert fit.solver == solver
    assert (fit.solver_result is None) == (solver == "qr")
    # unit weights are OLS itself
    ols = linear_least_squares(a, y, solver="qr")
    one = linear_least_squares(a, y, solver="qr", weights=np.ones_like(y))
    assert_allclose(one.coefficients, ols.coefficients, rtol=1e-14)
    assert_allclose(one.stderr, ols.stderr, rtol=1e-14)


def test_weights_pass_the_names_and_refinement_on():
    """The weighted call names the columns in its errors and refines as asked."""
    a = np.column_stack([np.ones(5), 2.0 * np.ones(5)])
    with pytest.raises(RankDeficient, match="the columns k, a are linearly dependent"):
        linear_least_squares(a, np.arange(5.0), names=["k", "a"], weights=np.ones(5))
    _x, y, a = _line()
    fit = linear_least_squares(a, y, solver="qr", refine_steps=0, weights=np.ones_like(y))
    assert_allclose(fit.coefficients, np.polyfit(_x, y, 1)[::-1], rtol=1e-10)


@pytest.mark.parametrize(
    "w",
    [np.ones(4), np.r_[np.ones(24), 0.0], np.r_[np.ones(24), -1.0], np.r_[np.ones(24), np.inf],
     np.r_[np.ones(24), np.nan]],
)  # fmt: skip
def test_bad_weights_are_refused(w):
    """One positive finite weight per observation, or the exact message."""
    _x, y, a = _line()
    with pytest.raises(
        ValueError, match=_exactly("weights must be positive and finite, one per observation")
    ):
        linear_least_squares(a, y, weights=w)


def test_input_errors_name_what_is_wrong():
    """Each refusal says what it refuses: the shapes, the counts, the solver names."""
    _x, y, a = _line()
    with pytest.raises(
        ValueError, match=_exactly("design (25, 2) and y (24,) do not fit together")
    ):
        linear_least_squares(a, y[:-1])
    with pytest.raises(ValueError, match=_exactly("design (25,) and y (25,) do not fit together")):
        linear_least_squares(a[:, 0], y)
    with pytest.raises(
        ValueError, match=_exactly("2 observations for 2 coefficients: need more than 2")
    ):
        linear_least_squares(a[:2], y[:2])
    bad = y.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match=_exactly("design and observations must be finite")):
        linear_least_squares(a, bad)
    inf = a.copy()
    inf[4, 1] = np.inf
    with pytest.raises(ValueError, match=_exactly("design and observations must be finite")):
        linear_least_squares(inf, y)
    with pytest.raises(ValueError, match=_exactly("solver 'svd': expected one of lmfit, qr")):
        linear_least_squares(a, y, solver="svd")


def test_three_rows_for_two_coefficients_are_enough():
    """n = p + 1 is the smallest problem with a residual: it is solved, not refused."""
    a = np.column_stack([np.ones(3), [0.0, 1.0, 3.0]])
    fit = linear_least_squares(a, np.array([1.0, 2.0, 4.0]), solver="qr")  # exactly 1 + x
    assert_allclose(fit.coefficients, [1.0, 1.0], rtol=1e-14)


def test_dependent_columns_are_named():
    """A zero column is named alone (default names 'column j'); dependent columns are listed
    with the condition number of the scaled design."""
    x = np.linspace(0.0, 1.0, 6)
    zero = np.column_stack([np.ones(6), x, np.zeros(6)])
    with pytest.raises(RankDeficient) as err:
        linear_least_squares(zero, x)
    assert str(err.value) == "column 2 is zero on every row"
    with pytest.raises(RankDeficient) as err:
        linear_least_squares(zero, x, names=["c", "V", "V^2"])
    assert str(err.value) == "V^2 is zero on every row"
    dep = np.column_stack([x, 3.0 * x])  # scaled, the two columns are equal
    with pytest.raises(RankDeficient) as err:
        linear_least_squares(dep, x + 1.0)
    msg = str(err.value)
    m = re.fullmatch(
        r"the columns column 0, column 1 are linearly dependent on these data "
        r"\(condition number of the scaled design (\S+)\)",
        msg,
    )
    assert m, msg
    # exactly dependent: the smallest singular value is at rounding level (or 0), so the
    # number printed is at least 1e13 (the threshold) — or 1/1e-300 when it is exactly 0
    assert float(m.group(1)) >= 1e13
    assert isinstance(err.value, ValueError)


def test_nearly_dependent_columns_at_the_threshold():
    """Columns whose scaled design has σ_min/σ_max just above 1e-13 are fitted, below refused:
    a design [1, 1 + δ e] with e orthogonal to 1 has σ_min/σ_max ≈ δ‖e‖/(2 √n)."""
    n = 10
    e = np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
    for delta, ok in ((1e-9, True), (1e-15, False)):
        a = np.column_stack([np.ones(n), 1.0 + delta * e])
        sv = np.linalg.svd(a / np.linalg.norm(a, axis=0), compute_uv=False)
        assert (sv[-1] > 1e-13 * sv[0]) == ok
        if ok:
            fit = linear_least_squares(a, 2.0 + e, solver="qr")
            assert_allclose(fit.condition_scaled, sv[0] / sv[-1], rtol=1e-6)
        else:
            with pytest.raises(RankDeficient):
                linear_least_squares(a, 2.0 + e, solver="qr")


def test_a_linear_fit_dataclass_by_hand():
    """The properties by their formulas on chosen numbers: rms = sqrt(RSS/n), s = sqrt(RSS/dof)."""
    fit = LinearFit(
        coefficients=np.array([1.0]),
        stderr=np.array([0.5]),
        covariance=np.array([[0.25]]),
        residuals=np.array([1.0, -1.0, 1.0, -1.0]),
        rss=4.0,
        dof=2,
        condition_scaled=1.0,
        solver="qr",
        solver_result=None,
        column_norms=np.array([1.0]),
    )
    assert fit.rms_residual == 1.0
    assert fit.residual_std == pytest.approx(np.sqrt(2.0), rel=1e-15)
    fit.dof = 1
    assert fit.residual_std == 2.0
    fit.dof = 0  # an exact fit has no residual standard deviation
    assert np.isnan(fit.residual_std)


def _exact_scaled_solution(a, y):
    """The exact least-squares solution of the column-scaled double problem A_s = A / ‖A_j‖:
    the normal equations solved in rational arithmetic (fractions), then unscaled."""
    from fractions import Fraction

    norms = np.linalg.norm(a, axis=0)
    a_s = a / norms
    p = a.shape[1]
    rows = [[Fraction(v) for v in row] for row in a_s]
    yf = [Fraction(v) for v in y]
    m = [[sum(r[i] * r[j] for r in rows) for j in range(p)] for i in range(p)]
    rhs = [sum(r[i] * yi for r, yi in zip(rows, yf, strict=True)) for i in range(p)]
    for k in range(p):  # Gauss elimination, exact (the matrix is positive definite)
        for i in range(k + 1, p):
            f = m[i][k] / m[k][k]
            m[i] = [mi - f * mk for mi, mk in zip(m[i], m[k], strict=True)]
            rhs[i] -= f * rhs[k]
    b = [Fraction(0)] * p
    for i in range(p - 1, -1, -1):
        b[i] = (rhs[i] - sum(m[i][j] * b[j] for j in range(i + 1, p))) / m[i][i]
    return np.array([float(v) for v in b]) / norms


@pytest.mark.parametrize("name", ["Wampler4", "Wampler5"])
def test_refinement_reaches_the_exact_least_squares_solution(name):
    """Iterative refinement with residuals in twice the working precision brings the QR
    solution to the exact least-squares solution of the scaled problem it solves (computed here
    in rational arithmetic), correctly rounded.  Bound 2 u relative per coefficient: the
    refined b_s is the exact one rounded (the refinement contracts the error by c u κ ≈ 1e-12
    a step, κ = 2220, and stops once the next correction is below half an ulp), then both sides
    are unscaled by the same division (u).  Refinement whose residuals carry only 11 extra bits
    (80-bit ``longdouble``) stalls at u_ext κ² r/(‖A‖‖b‖): 6e-10 on Wampler5, whose residual is
    9e7.  Without refinement the QR solution is 2e-6 (Wampler5) and 2e-8 (Wampler4) away."""
    from test_regression_nist import read_strd

    certified, data = read_strd(name)
    y, x = data[:, 0], data[:, 1]
    a = x[:, None] ** np.arange(len(certified))
    exact = _exact_scaled_solution(a, y)
    fit = linear_least_squares(a, y, solver="qr")
    assert np.max(np.abs(fit.coefficients - exact) / np.abs(exact)) <= 2 * 2.0**-53
    raw = linear_least_squares(a, y, solver="qr", refine_steps=0)
    assert np.max(np.abs(raw.coefficients - exact) / np.abs(exact)) > 1e-8
    # unit weights are the unweighted problem to the bit (w a = a, w y = y exactly), with the
    # refinement asked for passed on: no refinement stays as far from the exact solution
    weighted = linear_least_squares(a, y, solver="qr", refine_steps=0, weights=np.ones_like(y))
    np.testing.assert_array_equal(weighted.coefficients, raw.coefficients)


def test_three_columns_one_a_sum_of_the_others_are_dependent():
    """V, V², V + V²: the third column is the sum of the others, σ_min of the scaled design is
    at rounding level; the message gives σ_max/σ_min of that design (numpy's SVD)."""
    x = np.linspace(0.5, 3.0, 8)
    a = np.column_stack([x, x**2, x + x**2])
    with pytest.raises(RankDeficient) as err:
        linear_least_squares(a, 1.0 + x, names=["V", "V^2", "V+V^2"])
    sv = np.linalg.svd(a / np.linalg.norm(a, axis=0), compute_uv=False)
    assert sv[-1] < 1e-13 * sv[0] < sv[1]
    assert str(err.value) == (
        "the columns V, V^2, V+V^2 are linearly dependent on these data (condition number of "
        f"the scaled design {sv[0] / max(sv[-1], 1e-300):.3g})"
    )


@pytest.mark.parametrize(("t", "refused"), [(1.5e-13, True), (3e-13, False)])
def test_rank_threshold_is_relative_to_the_largest_singular_value(t, refused):
    """A = [[1, 1], [0, t], [0, 0]]: unit columns (to rounding), σ_max ≈ √2, σ_min = t/σ_max,
    so σ_min/σ_max = t/2: refused when t/2 ≤ 1e-13, i.e. t = 1.5e-13 is refused (σ_min = 1.06e-13,
    above 1e-13 in absolute terms) and t = 3e-13 is not."""
    a = np.array([[1.0, 1.0], [0.0, t], [0.0, 0.0]])
    sv = np.linalg.svd(a / np.linalg.norm(a, axis=0), compute_uv=False)
    assert_allclose(sv[-1] / sv[0], t / 2, rtol=1e-3)  # LAPACK resolves the bidiagonal σ_min
    if refused:
        with pytest.raises(RankDeficient, match="linearly dependent"):
            linear_least_squares(a, np.array([1.0, 1.0, 0.0]), solver="qr")
    else:
        fit = linear_least_squares(a, np.array([2.0, t, 0.0]), solver="qr")  # b = (1, 1)
        assert_allclose(fit.condition_scaled, 2 / t, rtol=1e-3)


def test_refinement_on_an_ill_conditioned_polynomial_basis():
    """Degree 7 on x = 1..29 (integer powers, exact in double; κ of the scaled design 1e5),
    y = Σ x^k + noise 1e-3: the refined solution is the exact least-squares solution of the
    scaled problem, correctly rounded: within 2 u per coefficient (the rounding of b_s and of
    the unscaling; c u κ ≈ 1e-11 < 1, so the refinement converges).  The unrefined QR solution
    is 2e-6 away, and a refinement with 80-bit residuals 2e-10."""
    x = np.arange(1.0, 30.0)
    a = x[:, None] ** np.arange(8)
    y = a @ np.ones(8) + 1e-3 * np.random.default_rng(0).standard_normal(len(x))
    fit = linear_least_squares(a, y, solver="qr")
    u = 2.0**-53
    assert 5e4 < fit.condition_scaled < 2e5
    exact = _exact_scaled_solution(a, y)
    err = np.max(np.abs(fit.coefficients - exact) / np.abs(exact))
    assert err <= 2 * u, err
    raw = linear_least_squares(a, y, solver="qr", refine_steps=0)
    assert np.max(np.abs(raw.coefficients - exact) / np.abs(exact)) > 1e3 * u * fit.condition_scaled
