"""Compactivity (Eq. 1) and entropy (Eq. 2): analytic cases, fits, bootstrap, step and config."""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
import pytest
from scipy import integrate, stats

from analysis import eos
from analysis.campaign import load_schema
from analysis.equation_of_state import (
    EOS_COLUMNS,
    EOSSettings,
    EquationOfState,
    alternative_forms,
)
from analysis.io import atomic_write_json
from analysis.steps.equation_of_state import equation_of_state, fig1c, fig1d

PHI_RCP = 0.634


# --------------------------------------------------------------------------- helpers
def exp_sigma2(a=-4.6, b=-30.0, phi0=0.6):
    """sigma2 = exp(a + b (phi - phi0)): exactly the degree-1 log-polynomial model."""
    return lambda phi: np.exp(a + b * (np.asarray(phi) - phi0))


def synthetic_table(lines, sigma2_fn, n_per_line=8, rel_noise=0.0, seed=0):
    """Per-packing fluctuation table; lines = [(mu, Z, phi_lo, phi_hi)]; lognormal noise."""
    rng = np.random.default_rng(seed)
    rows = []
    for mu, Z, lo, hi in lines:
        for k, phi in enumerate(np.linspace(lo, hi, n_per_line)):
            true = float(sigma2_fn(phi))
            noisy = true * np.exp(rel_noise * rng.standard_normal()) if rel_noise else true
            rows.append(
                {
                    "mu": mu,
                    "Gamma": 1e-3,
                    "phi_i": 0.4,
                    "N": 400,
                    "seed": k + 1,
                    "phi": phi,
                    "Z": Z,
                    "sigma2": noisy,
                    "sigma2_err": max(rel_noise, 1e-3) * noisy,
                    "n_min": 50,
                    "n_max": 200,
                }
            )
    return pd.DataFrame(rows)


LINES = [(np.inf, 4.1, 0.55, 0.63), (1.0, 4.6, 0.57, 0.63), (0.1, 5.2, 0.60, 0.635)]

#: The ``equation_of_state`` section at its schema defaults (every key, as the rule passes it).
EOS_SCHEMA = load_schema()["properties"]["equation_of_state"]
DEFAULTS = {k: prop["default"] for k, prop in EOS_SCHEMA["properties"].items()}


def s_rcp_record(value=1.1, stat=0.0, sys=float("nan")):
    return {"value": value, "stat_err": stat, "sys_err": sys, "source": "value: test",
            "packings": []}  # fmt: skip


def run(flu, s_rcp=None, rlp=None, **kw):
    """EquationOfState at the schema defaults (phi_RCP = 0.634 unless overridden): the table
    as a DataFrame and the provenance."""
    settings = EOSSettings.from_config({**DEFAULTS, "phi_rcp_source": "value", **kw})
    result = EquationOfState(settings).compute(flu, s_rcp or s_rcp_record(), rlp)
    return pd.DataFrame(result.table), result.provenance


# --------------------------------------------------------------------------- core integrals
def test_constant_integrand_closed_form():
    """sigma2 = c / phi^2: 1/X = (phi - L)/c, s - s_RCP = [ln(R/phi) + L/R - L/phi] / c."""
    c, L, R = 2e-3, 0.55, PHI_RCP
    grid = eos.eos_grid(L, 0.62, R, 301)
    assert grid[0] == L and np.any(grid == R)
    inv_x, ds = eos.eos_on_grid(grid, c / grid**2, R)
    np.testing.assert_allclose(inv_x, (grid - L) / c, rtol=1e-9, atol=1e-9)
    exact = (np.log(R / grid) + L / R - L / grid) / c
    np.testing.assert_allclose(ds, exact, rtol=1e-6, atol=1e-6)
    # X -> infinity at phi_RLP, decreasing above; s maximal at RLP, falling towards RCP
    with np.errstate(divide="ignore"):
        X = 1.0 / inv_x
    assert np.isinf(X[0]) and np.all(np.diff(X[1:]) < 0)
    assert np.all(np.diff(ds) < 0) and ds[np.flatnonzero(grid == R)[0]] == 0.0
    assert np.all(ds[grid < R] > 0)


def test_quadrature_reference_constant_form():
    c, L, R = 2e-3, 0.55, PHI_RCP
    phi = np.array([0.56, 0.6, 0.63])
    fn = lambda u: c / u**2  # noqa: E731
    np.testing.assert_allclose(eos.inverse_compactivity_quad(phi, fn, L), (phi - L) / c, 1e-10)
    exact = (np.log(R / phi) + L / R - L / phi) / c
    np.testing.assert_allclose(eos.entropy_quad(phi, fn, L, R), exact, rtol=1e-9)


def test_grid_matches_nested_quad_for_exponential_sigma2():
    """Non-trivial integrand: cumulative Simpson grid vs adaptive quad vs the double integral."""
    fn = exp_sigma2()
    L, R = 0.56, PHI_RCP
    grid = eos.eos_grid(L, 0.64, R, 401)  # extends beyond phi_RCP
    inv_x, ds = eos.eos_on_grid(grid, fn(grid), R)
    pick = np.arange(1, grid.size, 37)
    np.testing.assert_allclose(
        inv_x[pick], eos.inverse_compactivity_quad(grid[pick], fn, L), rtol=1e-6
    )
    np.testing.assert_allclose(ds[pick], eos.entropy_quad(grid[pick], fn, L, R), atol=1e-6)

    # the single-integral form used by entropy_quad equals the literal double integral
    def double(phi):
        inner = lambda v: eos.inverse_compactivity_quad([v], fn, L)[0] / v**2  # noqa: E731
        return integrate.quad(inner, phi, R, epsrel=1e-11)[0]

    for phi in (0.57, 0.61):
        assert eos.entropy_quad([phi], fn, L, R)[0] == pytest.approx(double(phi), rel=1e-8)
    # beyond RCP the entropy keeps falling: s < s_RCP
    assert np.all(ds[grid > R] < 0)


def test_bad_limits_raise():
    with pytest.raises(ValueError, match="phi_RLP < phi_RCP"):
        eos.eos_grid(0.64, 0.65, 0.634, 101)
    with pytest.raises(ValueError, match="phi_RLP < phi_RCP"):
        eos.entropy_quad([0.6], exp_sigma2(), 0.634, 0.634)
    with pytest.raises(ValueError, match="node"):
        eos.eos_on_grid(np.linspace(0.55, 0.63, 11), np.ones(11), 0.6345)
    with pytest.raises(ValueError, match="unknown sigma2_model"):
        eos.fit_sigma2_model([0.6], [1.0], [0.1], [0], "spline", 1)


def test_theory_rlp():
    assert eos.phi_rlp_theory(4.0) == pytest.approx(4 / (4 + 2 * np.sqrt(3)))
    assert eos.phi_rlp_theory(6.0) == pytest.approx(0.634, abs=1e-3)


# --------------------------------------------------------------------------- fits
def test_log_fit_exact_on_noiseless_data():
    phi = np.linspace(0.55, 0.64, 7)
    s2 = np.exp(-4.0 - 25.0 * (phi - 0.6) + 80.0 * (phi - 0.6) ** 2)
    fit = eos.fit_log_sigma2(phi, s2, 0.01 * s2, degree=2, phi0=0.6)
    np.testing.assert_allclose(fit.coef, [80.0, -25.0, -4.0], rtol=1e-8)
    assert fit.dof == 4 and fit.chi2 < 1e-12
    np.testing.assert_allclose(fit(phi), s2, rtol=1e-10)
    # degree capped by the number of distinct phi
    one = eos.fit_log_sigma2([0.6, 0.6], [1e-2, 1.2e-2], [1e-3, 1e-3], degree=3)
    assert one.degree == 0


def test_collapse_fit_error_coverage():
    """Fit parameters scatter around the truth with ~68 % inside +-1 reported sd."""
    rng = np.random.default_rng(42)
    true = np.array([-30.0, -4.6])  # slope, intercept at phi0 = 0.6
    phi = rng.uniform(0.55, 0.64, 30)
    rel = rng.uniform(0.03, 0.15, phi.size)
    inside, chi2_dof = [], []
    for _ in range(400):
        s2 = np.exp(np.polyval(true, phi - 0.6) + rel * rng.standard_normal(phi.size))
        fit = eos.fit_log_sigma2(phi, s2, rel * s2, degree=1, phi0=0.6)
        inside.append(np.abs(fit.coef - true) < np.sqrt(np.diag(fit.cov)))
        chi2_dof.append(fit.chi2_dof)
    coverage = np.mean(inside, axis=0)
    assert np.all((coverage > 0.62) & (coverage < 0.74)), coverage
    assert np.mean(chi2_dof) == pytest.approx(1.0, abs=0.05)


def _two_lines(rng, offset, rel=0.05, n=12):
    """Two lines of n packings on ln sigma2 = -4.6 - 30 (phi - 0.6), the second shifted."""
    phi = np.tile(np.linspace(0.57, 0.63, n), 2)
    line = np.repeat([0, 1], n)
    ln = -4.6 - 30.0 * (phi - 0.6) + offset * line + rel * rng.standard_normal(phi.size)
    return phi, np.exp(ln), rel * np.exp(ln), line


def test_collapse_test_is_calibrated_on_one_curve():
    """Densities that do collapse: p is uniform, so p < alpha in about alpha of the trials."""
    rng = np.random.default_rng(7)
    ps = [eos.collapse_test(*_two_lines(rng, 0.0), degree=1, alpha=0.05)["p_value"]
          for _ in range(400)]  # fmt: skip
    assert np.mean(np.asarray(ps) < 0.05) == pytest.approx(0.05, abs=0.03)
    assert np.mean(ps) == pytest.approx(0.5, abs=0.05)


def test_collapse_test_rejects_separate_lines():
    """A 10 % shift between two lines at 5 % errors is found (about 7 sigma), with its sign."""
    rng = np.random.default_rng(8)
    res = eos.collapse_test(*_two_lines(rng, 0.10), degree=1, alpha=0.05)
    assert res["collapses"] is False and res["p_value"] < 1e-6
    assert res["delta_dof"] == 2 and res["dof_collapse"] == 22 and res["dof_per_line"] == 20
    lo, hi = res["lines"]
    assert lo["mean_residual"] < 0 < hi["mean_residual"]
    err = np.hypot(lo["mean_residual_err"], hi["mean_residual_err"])  # 0.05 / sqrt(6)
    assert err == pytest.approx(0.05 / np.sqrt(6))
    assert hi["mean_residual"] - lo["mean_residual"] == pytest.approx(0.10, abs=3 * err)
    # nested: the difference is the collapse fit's chi2 minus the two lines' own fits'
    phi, s2, e, line = _two_lines(np.random.default_rng(8), 0.10)
    own = [eos.fit_log_sigma2(phi[line == k], s2[line == k], e[line == k], 1) for k in (0, 1)]
    one = eos.fit_log_sigma2(phi, s2, e, 1)
    assert res["delta_chi2"] == pytest.approx(one.chi2 - own[0].chi2 - own[1].chi2)


def test_collapse_test_one_line_is_not_testable():
    rng = np.random.default_rng(9)
    phi, s2, e, _ = _two_lines(rng, 0.0)
    res = eos.collapse_test(phi, s2, e, np.zeros(phi.size, int), degree=1, alpha=0.05)
    assert res["delta_dof"] == 0 and np.isnan(res["p_value"]) and res["collapses"] is None
    with pytest.raises(ValueError, match="alpha"):
        eos.collapse_test(phi, s2, e, np.zeros(phi.size, int), degree=1, alpha=1.5)


def test_collapse_title_states_the_verdict():
    from matplotlib.figure import Figure

    from analysis.plots.fluctuations import collapse_title

    apart = eos.collapse_test(*_two_lines(np.random.default_rng(8), 0.10), 1, 0.05)
    phi = np.tile(np.linspace(0.57, 0.63, 6), 2)
    s2 = np.exp(-4.6 - 30.0 * (phi - 0.6))  # exactly one curve: chi2 = 0, p = 1
    together = eos.collapse_test(phi, s2, 0.05 * s2, np.repeat([0, 1], 6), 1, 0.05)
    assert together["p_value"] == pytest.approx(1.0) and together["collapses"] is True
    titles = []
    for rec in (apart, together, None):
        ax = Figure().add_subplot()
        collapse_title(ax, rec)
        titles.append(ax.get_title())
    assert f"p = {apart['p_value']:.2g};" in titles[0]
    assert titles[0].endswith("\nno collapse (level 0.05)")
    assert titles[1].endswith("\ncollapse (level 0.05)")
    assert titles[2] == ""


def test_collapse_test_scales_errors_that_are_too_small():
    """Per-line scatter twice the quoted errors: S^2 ~ 4.8 and a 1.6-error shift between the
    lines is significant only with the errors as given: undecided."""
    n, e = 12, 0.05
    phi = np.tile(np.linspace(0.57, 0.63, n), 2)
    line = np.repeat([0, 1], n)
    wiggle = 2.0 * e * (-1.0) ** np.arange(2 * n)  # residuals +-2e, orthogonal to a line
    ln = -4.6 - 30.0 * (phi - 0.6) + 1.6 * e * line + wiggle
    res = eos.collapse_test(phi, np.exp(ln), e * np.exp(ln), line, degree=1, alpha=0.05)
    assert res["scale2"] == pytest.approx(res["chi2_per_line"] / res["dof_per_line"])
    assert res["chi2_dof_per_line"] == res["scale2"]
    assert res["scale2"] == pytest.approx(4.8, rel=0.1)
    assert res["p_value_scaled"] == pytest.approx(
        stats.chi2.sf(res["delta_chi2"] / res["scale2"], res["delta_dof"])
    )
    assert res["p_value"] < 0.05 <= res["p_value_scaled"]
    assert res["collapses"] is None and res["verdict"].startswith("undecided")


# --------------------------------------------------------------------------- step (tables)
def test_step_reproduces_quadrature_on_exact_data():
    fn = exp_sigma2()
    flu = synthetic_table(LINES, fn)
    for model in ("collapse", "per_line"):
        table, prov = run(flu, sigma2_model=model, n_boot=0, n_grid=201)
        assert list(table.columns) == EOS_COLUMNS
        for mu, Z, lo, hi in LINES:
            rows = table[table["mu"] == mu]
            assert rows["Z"].iloc[0] == pytest.approx(Z)
            phi = rows["phi"].to_numpy()
            assert phi[0] == pytest.approx(lo) and phi[-1] == pytest.approx(max(hi, PHI_RCP))
            assert np.isinf(rows["X"].iloc[0])
            ref_x = 1.0 / eos.inverse_compactivity_quad(phi[1:], fn, lo)
            np.testing.assert_allclose(rows["X"].to_numpy()[1:], ref_x, rtol=1e-6)
            ref_s = 1.1 + eos.entropy_quad(phi, fn, lo, PHI_RCP)
            np.testing.assert_allclose(rows["s"].to_numpy(), ref_s, atol=1e-6)
            assert rows["extrapolated"].to_numpy().tolist() == list(phi > hi + 1e-12)
            assert set(rows["phi_rlp_source"]) == {"lowest"} and set(rows["phi_rcp"]) == {PHI_RCP}
            # every packing extensive: no growth systematic
            assert np.all(rows["X_sys"].iloc[1:] == 0) and np.all(rows["s_sys"] == 0)
        assert prov["s_rcp"]["value"] == 1.1


def test_theory_rlp_starts_grid():
    table, _ = run(synthetic_table(LINES, exp_sigma2()), phi_rlp="theory", n_boot=0)
    for mu, Z, *_ in LINES:
        rows = table[table["mu"] == mu]
        assert rows["phi"].iloc[0] == pytest.approx(Z / (Z + 2 * np.sqrt(3)))
        assert set(rows["phi_rlp_source"]) == {"theory"}


def test_mu0_packings_are_the_rcp_state_point_not_a_line():
    """The frictionless packings are the RCP state: one row at their mean phi with
    s = s(phi_RCP) and X unknown, however wide their phi; their sigma2 is recorded as the
    test of X -> 0 (Eq. 1 needs sigma2 -> 0 there), with d(1/X)/dphi = 1/(phi^2 sigma2)."""
    fn = exp_sigma2()
    flu = synthetic_table([*LINES, (0.0, 5.95, 0.636, 0.64)], fn)
    table, prov = run(flu, n_boot=0, s_rcp=s_rcp_record(1.3, stat=0.1))
    mu0 = table[table["mu"] == 0.0]
    assert len(mu0) == 1 and mu0["phi_rcp_source"].iloc[0] == "rcp_state"
    assert mu0["phi"].iloc[0] == pytest.approx(0.638)
    assert np.isnan(mu0["X"].iloc[0]) and mu0["s"].iloc[0] == 1.3 and mu0["s_err"].iloc[0] == 0.1
    rcp = prov["rcp_state"]
    true = fn(np.linspace(0.636, 0.64, 8))
    w = 1.0 / (1e-3 * true) ** 2
    assert rcp["n"] == 8 and rcp["phi"] == pytest.approx(0.638)
    assert rcp["sigma2"] == pytest.approx(np.sum(w * true) / np.sum(w))
    # the error is the larger of the propagated one and the scatter of the 8 packings
    assert rcp["sigma2_err"] == pytest.approx(np.std(true, ddof=1) / np.sqrt(8))
    assert rcp["inv_X_slope"] == pytest.approx(1.0 / (0.638**2 * rcp["sigma2"]))
    # the other lines keep phi_RCP = 0.634 and are integrated as before
    assert set(table.loc[table["mu"] != 0, "phi_rcp"]) == {PHI_RCP}
    # no mu = 0 packing: no RCP state recorded
    _, prov = run(synthetic_table(LINES, fn), n_boot=0)
    assert prov["rcp_state"] is None


def test_frictional_line_above_phi_rcp_is_integrated_to_its_densest_packing():
    """A frictional line whose packings all lie above phi_RCP = 0.634 ends at s(phi_RCP) at
    its densest packing; a line at one phi is the RCP point itself."""
    flu = synthetic_table([*LINES, (0.05, 5.9, 0.636, 0.64)], exp_sigma2())
    table, prov = run(flu, n_boot=0, s_rcp=s_rcp_record(1.3))
    line = table[table["mu"] == 0.05]
    assert set(line["phi_rcp_source"]) == {"densest"} and set(line["phi_rcp"]) == {0.64}
    assert line["phi"].iloc[0] == pytest.approx(0.636) and np.isinf(line["X"].iloc[0])
    assert line["s"].iloc[-1] == pytest.approx(1.3, abs=1e-12)
    assert np.all(np.diff(line["s"]) < 0)
    ref = eos.entropy_quad(line["phi"].iloc[:-1], exp_sigma2(), 0.636, 0.64)
    np.testing.assert_allclose(line["s"].iloc[:-1] - 1.3, ref, atol=1e-6)
    one = pd.concat([synthetic_table(LINES, exp_sigma2()),
                     synthetic_table([(0.05, 6.0, 0.638, 0.638)], exp_sigma2(), 1)])  # fmt: skip
    table, _ = run(one, n_boot=0, s_rcp=s_rcp_record(1.3, stat=0.1))
    line = table[table["mu"] == 0.05]
    assert len(line) == 1 and line["phi_rcp_source"].iloc[0] == "degenerate"
    assert np.isnan(line["X"].iloc[0]) and line["s"].iloc[0] == 1.3


def test_phi_rcp_from_mu0_line():
    flu = synthetic_table([*LINES, (0.0, 5.95, 0.636, 0.640)], exp_sigma2())
    table, prov = run(flu, phi_rcp_source="mu0", n_boot=0)
    assert prov["phi_rcp"]["value"] == pytest.approx(0.638)
    # a node on every frictional line, and the RCP state point of mu = 0
    assert np.isclose(table["phi"], 0.638).sum() == 4
    assert set(table.loc[table["mu"] == 0.1, "phi_rcp_source"]) == {
        "mu0: mean phi of 8 mu=0 packings"
    }
    assert set(table.loc[table["mu"] == 0, "phi_rcp_source"]) == {"rcp_state"}
    # no mu = 0 packing: the configured value, recorded
    _, prov = run(synthetic_table(LINES, exp_sigma2()), phi_rcp_source="mu0", n_boot=0)
    assert prov["phi_rcp"]["value"] == PHI_RCP and "no mu = 0" in prov["phi_rcp"]["source"]


def test_bootstrap_errors_shrink_with_noise():
    fn = exp_sigma2()
    errs = {}
    for noise in (0.1, 0.01):
        flu = synthetic_table(LINES, fn, n_per_line=8, rel_noise=noise, seed=3)
        table, _ = run(flu, n_boot=100, seed=7)
        inner = table[np.isfinite(table["X_err"])]
        assert np.all(inner["X_err"] > 0) and np.all(table["s_err"].dropna() >= 0)
        errs[noise] = (np.median(inner["X_err"] / inner["X"]), table["s_err"].max())
    assert errs[0.01][0] < 0.2 * errs[0.1][0]
    assert errs[0.01][1] < 0.2 * errs[0.1][1]


def test_bootstrap_is_seeded_and_carries_s_rcp_error():
    flu = synthetic_table(LINES, exp_sigma2(), rel_noise=0.05)
    a, _ = run(flu, sigma2_model="per_line", n_boot=20, seed=5)
    b, _ = run(flu, sigma2_model="per_line", n_boot=20, seed=5)
    c, _ = run(flu, sigma2_model="per_line", n_boot=20, seed=6)
    pd.testing.assert_frame_equal(a, b)
    assert not np.allclose(a["s_err"], c["s_err"])
    # at phi_RCP the bootstrap spread of s is that of s(phi_RCP) alone
    flu = synthetic_table(LINES, exp_sigma2())
    t, _ = run(flu, n_boot=400, s_rcp=s_rcp_record(1.1, stat=0.2, sys=0.3))
    at_rcp = t[np.isclose(t["phi"], PHI_RCP)]
    np.testing.assert_allclose(at_rcp["s_err"], 0.2, rtol=0.15)
    np.testing.assert_allclose(at_rcp["s_sys"], 0.3)  # the systematic of s(phi_RCP)


def test_loosest_packing_failing_its_fit_keeps_phi_rlp_under_lowest(caplog):
    """A failed fit never moves the integration limit."""
    flu = synthetic_table(LINES, exp_sigma2())
    loosest = flu.loc[flu["mu"] == 1.0, "phi"].idxmin()
    flu.loc[loosest, ["sigma2", "sigma2_err"]] = np.nan
    flu["fit_status"] = "extensive"
    flu.loc[loosest, "fit_status"] = "no extensive window"
    with caplog.at_level(logging.WARNING):
        table, prov = run(flu, n_boot=0)
    rows = table[table["mu"] == 1.0]
    assert rows["phi"].iloc[0] == pytest.approx(0.57) and np.isinf(rows["X"].iloc[0])
    np.testing.assert_allclose(rows["phi_rlp"], 0.57)
    # the model is extrapolated between phi_RLP and the loosest fitted packing
    fitted_lo = np.linspace(0.57, 0.63, 8)[1]
    outside = (rows["phi"] < fitted_lo - 1e-12) | (rows["phi"] > 0.63 + 1e-12)
    assert rows["extrapolated"].to_numpy().tolist() == outside.tolist()
    assert len(prov["packings_not_fitted"]) == 1 and "left out of the fit" in caplog.text
    # collapse model: still the exact X of the true sigma2 from phi_RLP = 0.57
    ref = 1.0 / eos.inverse_compactivity_quad(rows["phi"].iloc[1:], exp_sigma2(), 0.57)
    np.testing.assert_allclose(rows["X"].iloc[1:], ref, rtol=1e-6)


def test_non_extensive_packings_enter_at_n_max_with_growth_systematic():
    fn = exp_sigma2()
    flu = synthetic_table(LINES, fn)
    grow = flu["mu"] == np.inf
    flu["fit_status"] = np.where(grow, "growing", "extensive")
    flu["sigma2_nmax"] = np.where(grow, 1.5 * flu["sigma2"], flu["sigma2"])
    table, prov = run(flu, sigma2_model="per_line", n_boot=0)
    assert "1 non-extensive" not in prov["fluctuation_density"]
    assert "8 non-extensive packings enter with sigma2_nmax" in prov["fluctuation_density"]
    rows = table[table["mu"] == np.inf]
    phi = rows["phi"].to_numpy()[1:]
    x_nmax = 1.0 / eos.inverse_compactivity_quad(phi, lambda u: 1.5 * fn(u), 0.55)
    x_win = 1.0 / eos.inverse_compactivity_quad(phi, fn, 0.55)
    np.testing.assert_allclose(rows["X"].iloc[1:], x_nmax, rtol=1e-6)
    np.testing.assert_allclose(rows["X_sys"].iloc[1:], np.abs(x_nmax - x_win), rtol=1e-5)
    ds_nmax = eos.entropy_quad(rows["phi"], lambda u: 1.5 * fn(u), 0.55, PHI_RCP)
    ds_win = eos.entropy_quad(rows["phi"], fn, 0.55, PHI_RCP)
    np.testing.assert_allclose(rows["s_sys"], np.abs(ds_nmax - ds_win), atol=1e-6)
    # extensive lines carry no systematic
    assert np.all(table.loc[table["mu"] != np.inf, "s_sys"] < 1e-9)
    # without the sigma2_nmax column: the window sigma2 is used, no systematic, said so
    table, prov = run(flu.drop(columns="sigma2_nmax"), sigma2_model="per_line", n_boot=0)
    np.testing.assert_allclose(table.loc[table["mu"] == np.inf, "X"].iloc[1:], x_win, rtol=1e-6)
    assert "sigma2_nmax absent" in prov["fluctuation_density"]


def test_plateau_above_threshold_counts_as_non_extensive():
    """A packing that passes the window fit but whose var/n still grows (plateau > 1.15)."""
    fn = exp_sigma2()
    flu = synthetic_table(LINES, fn)
    flu["fit_status"] = "extensive"
    grow = flu["mu"] == 1.0
    flu["plateau"] = np.where(grow, 1.3, 1.05)
    flu["sigma2_nmax"] = np.where(grow, 0.8 * flu["sigma2"], flu["sigma2"])
    table, prov = run(flu, sigma2_model="per_line", n_boot=0)
    assert "8 non-extensive packings" in prov["fluctuation_density"]
    rows = table[table["mu"] == 1.0]
    ref = 1.0 / eos.inverse_compactivity_quad(rows["phi"].iloc[1:], lambda u: 0.8 * fn(u), 0.57)
    np.testing.assert_allclose(rows["X"].iloc[1:], ref, rtol=1e-6)
    assert np.all(rows["X_sys"].iloc[1:] > 0)
    # a looser threshold: every packing at its window fit, but the systematic is the
    # same: it spans every plateau_max (window fit against every packing at n ~ N/10)
    loose, _ = run(flu, sigma2_model="per_line", n_boot=0, plateau_max=1.5)
    x_win = loose.loc[loose["mu"] == 1.0, "X"].iloc[1:]
    ref_win = 1.0 / eos.inverse_compactivity_quad(rows["phi"].iloc[1:], fn, 0.57)
    np.testing.assert_allclose(x_win, ref_win, rtol=1e-6)
    np.testing.assert_allclose(loose.loc[loose["mu"] == 1.0, "X_sys"].iloc[1:],
                               rows["X_sys"].iloc[1:], rtol=1e-5)  # fmt: skip
    np.testing.assert_allclose(rows["X_sys"].iloc[1:], np.abs(ref - ref_win), rtol=1e-5)
    # lines whose packings read the same at both ends carry none
    assert np.all(loose.loc[loose["mu"] != 1.0, "X_sys"].dropna() < 1e-12)


def test_phi_rlp_extrapolated_from_rlp_table():
    flu = synthetic_table(LINES, exp_sigma2())
    rlp = pd.DataFrame({"mu": [np.inf, 1.0], "phi_rlp": [0.54, np.nan],
                        "method": ["fit", "no fit: 1 distinct Gamma"]})  # fmt: skip
    table, _ = run(flu, rlp=rlp, phi_rlp="extrapolated", n_boot=0)
    inf = table[table["mu"] == np.inf]
    assert inf["phi"].iloc[0] == pytest.approx(0.54) and set(inf["phi_rlp_source"]) == {
        "extrapolated"
    }
    assert inf["extrapolated"].iloc[0]
    assert not inf.loc[inf["phi"].between(0.551, 0.629), "extrapolated"].any()
    one = table[table["mu"] == 1.0]
    assert one["phi"].iloc[0] == pytest.approx(0.57)
    assert one["phi_rlp_source"].iloc[0] == "lowest (rlp.csv: no fit: 1 distinct Gamma)"
    assert table.loc[table["mu"] == 0.1, "phi_rlp_source"].iloc[0] == "lowest (not in rlp.csv)"
    with pytest.raises(ValueError, match="no rlp table"):
        run(flu, phi_rlp="extrapolated", n_boot=0)


def test_per_line_model_follows_each_line():
    """Lines with different sigma2 amplitude: per_line tracks each, collapse averages them."""
    parts = [
        synthetic_table([LINES[0]], exp_sigma2(a=-4.0)),
        synthetic_table([LINES[1]], exp_sigma2(a=-5.0)),
    ]
    flu = pd.concat(parts, ignore_index=True)
    per, prov = run(flu, sigma2_model="per_line", n_boot=0)
    col, _ = run(flu, sigma2_model="collapse", n_boot=0)
    for (mu, _, lo, _), a in ((LINES[0], -4.0), (LINES[1], -5.0)):
        rows = per[per["mu"] == mu]
        ref = 1.0 / eos.inverse_compactivity_quad(rows["phi"].iloc[1:], exp_sigma2(a=a), lo)
        np.testing.assert_allclose(rows["X"].iloc[1:], ref, rtol=1e-6)
    assert not np.allclose(per["X"].iloc[1:50], col["X"].iloc[1:50])
    assert all("fit" in line for line in prov["lines"])
    test = prov["sigma2_collapse"]
    # the lines of the test are the equation of state's, in its order (mu ascending)
    assert test["collapses"] is False
    assert [r["mu"] for r in test["lines"]] == [line["mu"] for line in prov["lines"]]
    assert [r["n"] for r in test["lines"]] == [line["n_fitted"] for line in prov["lines"]]


@pytest.mark.parametrize(
    "section, ok",
    [
        ({}, True),
        ({"phi_rlp": "extrapolated", "phi_rcp_source": "value"}, True),
        ({"sigma2_model": "spline"}, False),
        ({"phi_rlp": "median"}, False),
        ({"s_rcp_source": "guess"}, False),
        ({"n_boot": -1}, False),
        ({"rlp_plateau_points": 2}, False),
        ({"bogus": 1}, False),
    ],
)
def test_schema_bounds_equation_of_state_section(section, ok):
    import jsonschema

    errors = list(jsonschema.Draft202012Validator(EOS_SCHEMA).iter_errors(section))
    assert (not errors) == ok


def test_missing_column_names_the_file():
    flu = synthetic_table(LINES, exp_sigma2()).drop(columns="sigma2_err")
    with pytest.raises(ValueError, match="flu.csv: missing columns"):
        EquationOfState(EOSSettings.from_config(DEFAULTS)).compute(
            flu, s_rcp_record(), names=("flu.csv", "r.csv")
        )


# --------------------------------------------------------------------------- files, figures
def write_s_rcp(path, value=1.1):
    atomic_write_json(s_rcp_record(value), path)
    return path


def step_kwargs(tmp_path, **kw):
    return {"settings": {**DEFAULTS, "phi_rcp_source": "value", **kw}}


def test_step_files_and_figures(tmp_path):
    flu_path = tmp_path / "fluctuation_density.csv"
    synthetic_table(LINES, exp_sigma2(), rel_noise=0.05).to_csv(flu_path, index=False)
    out = tmp_path / "tables" / "equation_of_state.csv"
    prov = tmp_path / "tables" / "equation_of_state.csv.provenance.json"
    equation_of_state(flu_path, write_s_rcp(tmp_path / "s_rcp.json"), out, prov,
                      **step_kwargs(tmp_path, n_boot=10))  # fmt: skip
    table = pd.read_csv(out)
    assert list(table.columns) == EOS_COLUMNS and np.isinf(table["X"]).sum() == len(LINES)
    assert prov.is_file()
    for step, name in ((fig1c, "fig1c.png"), (fig1d, "fig1d.png")):
        step(out, tmp_path / name)
        assert (tmp_path / name).stat().st_size > 1000


def test_plot_functions_return_axes():
    from matplotlib.figure import Figure

    from analysis.plots.eos import plot_compactivity, plot_entropy

    table, _ = run(synthetic_table(LINES, exp_sigma2()), n_boot=5)
    ax = Figure().add_subplot()
    assert plot_compactivity(ax, table) is ax and ax.get_xscale() == "log"
    assert len(ax.get_legend().get_texts()) == len(LINES)
    ax = Figure().add_subplot()
    assert plot_entropy(ax, table) is ax and len(ax.get_legend().get_texts()) == len(LINES)
    # the RCP point of a frictionless line at one phi, and a systematic band
    one = pd.concat([synthetic_table(LINES, exp_sigma2()),
                     synthetic_table([(0.0, 6.0, 0.638, 0.638)], exp_sigma2(), 1)])  # fmt: skip
    table, _ = run(one, n_boot=5)
    table["s_sys"] = 0.1
    ax = Figure().add_subplot()
    plot_compactivity(ax, table)
    assert any("RCP point" in t.get_text() for t in ax.get_legend().get_texts())
    ax = Figure().add_subplot()
    plot_entropy(ax, table)
    assert len(ax.collections) >= 2 * len(LINES)  # stat and stat (+) sys bands


def test_no_extensive_packing_gives_empty_table_not_a_crash(tmp_path, caplog):
    flu = synthetic_table(LINES, exp_sigma2(), rel_noise=0.05)
    flu["sigma2"] = np.nan  # e.g. packings too small for an extensive regime
    flu_path = tmp_path / "fluctuation_density.csv"
    flu.to_csv(flu_path, index=False)
    with pytest.raises(ValueError, match="no packing has a finite sigma2"):
        run(flu)
    out = tmp_path / "equation_of_state.csv"
    prov_path = tmp_path / "equation_of_state.csv.provenance.json"
    with caplog.at_level(logging.WARNING):
        equation_of_state(flu_path, write_s_rcp(tmp_path / "s.json"), out, prov_path,
                          **step_kwargs(tmp_path))  # fmt: skip
    table = pd.read_csv(out)
    assert table.empty and list(table.columns) == EOS_COLUMNS
    assert "equation of state not computed" in caplog.text
    import json

    prov = json.loads(prov_path.read_text())
    assert "no packing has a finite sigma2" in prov["empty_reason"]
    for step, name in ((fig1c, "fig1c.png"), (fig1d, "fig1d.png")):
        step(out, tmp_path / name)
        assert (tmp_path / name).stat().st_size > 1000


def test_too_flexible_sigma2_form_is_refused_naming_the_keys():
    """A per-line cubic through four zigzag densities, extrapolated to phi_RCP, overflows:
    the step says which line and which config keys, instead of failing in the quadrature."""
    flu = synthetic_table([(1.0, 4.6, 0.55, 0.56)], exp_sigma2(), n_per_line=4)
    flu["sigma2"] = np.exp([-4.0, 4.0, -4.0, 4.0])
    flu["sigma2_err"] = 0.01 * flu["sigma2"]
    with pytest.raises(ValueError, match=r"line mu=1: the fit of the sigma2 model") as err:
        run(flu, sigma2_model="per_line", degree=3, n_boot=0)
    assert "equation_of_state.degree" in str(err.value)
    table, _ = run(flu, sigma2_model="per_line", degree=1, n_boot=0)  # a line: fine
    assert np.isfinite(table["X"].iloc[1:]).all()


def test_form_systematic_is_the_spread_over_the_alternative_forms():
    """X_form, s_form = max |difference| from the other sigma2_model and from degree + 1;
    zero (to rounding) on data that every form fits exactly."""
    parts = [
        synthetic_table([LINES[0]], exp_sigma2(a=-4.0)),
        synthetic_table([LINES[1]], exp_sigma2(a=-5.0)),
    ]
    flu = pd.concat(parts, ignore_index=True)
    assert alternative_forms("collapse", 1) == [("per_line", 1), ("collapse", 2)]
    col, prov = run(flu, sigma2_model="collapse", n_boot=0)
    per, _ = run(flu, sigma2_model="per_line", n_boot=0)
    col2, _ = run(flu, sigma2_model="collapse", degree=2, n_boot=0)
    assert prov["sigma2_forms"] == {"used": ["per_line, degree 1", "collapse, degree 2"],
                                    "failed": {}}  # fmt: skip
    for q in ("X", "s"):
        spread = np.maximum(np.abs(col[q] - per[q]), np.abs(col[q] - col2[q]))
        ok = np.isfinite(col[q])
        np.testing.assert_allclose(col[f"{q}_form"][ok], spread[ok], rtol=1e-9, atol=1e-12)
        assert (col[f"{q}_form"][ok] > 0).any()  # the lines differ: the forms do too
    exact, _ = run(synthetic_table(LINES, exp_sigma2()), n_boot=0)
    ok = np.isfinite(exact["X"])
    assert (exact["X_form"][ok] <= 1e-6 * exact["X"][ok]).all()
    assert (exact["s_form"] <= 1e-6).all()


# --------------------------------------------------------------------------- the gas
def two_gas_table(offset, noise=0.0, seed=0):
    """LINES with alternate packings from two gases (phi_i 0.4 and 0.6); the second gas's
    sigma2 is exp(offset) times the first's at the same phi."""
    flu = synthetic_table(LINES, exp_sigma2(), rel_noise=noise, seed=seed)
    second = np.arange(len(flu)) % 2 == 1
    flu["phi_i"] = np.where(second, 0.6, 0.4)
    flu.loc[second, ["sigma2", "sigma2_err"]] *= np.exp(offset)
    return flu


def test_gas_offsets_are_recovered_exactly():
    flu = two_gas_table(-0.3)
    fit = eos.fit_log_sigma2_offsets(flu["phi"], flu["sigma2"], flu["sigma2_err"],
                                     flu["phi_i"], 1)  # fmt: skip
    assert fit["offsets"] == pytest.approx([0.0, -0.3], abs=1e-10)
    np.testing.assert_allclose(fit["shape"](flu["phi"]), exp_sigma2()(flu["phi"]), rtol=1e-9)
    assert fit["chi2"] == pytest.approx(0.0, abs=1e-12) and fit["dof"] == len(flu) - 3


def test_gas_dependence_test_separates_gas_from_lines():
    """Noisy data with a gas offset and no line dependence: the gases differ (p_gas tiny),
    separate lines add nothing (p_lines_given_gas not small); and without an offset p_gas
    is uniform-ish (not small)."""
    flu = two_gas_table(-0.3, noise=0.05, seed=4)
    res = eos.gas_dependence_test(flu["phi"], flu["sigma2"], flu["sigma2_err"], flu["phi_i"],
                                  flu["mu"], 1)  # fmt: skip
    assert res["p_gas"] < 1e-6 and res["p_lines_given_gas"] > 0.01
    assert res["offsets"][1] == pytest.approx(-0.3, abs=3 * res["offset_err"][1])
    none = two_gas_table(0.0, noise=0.05, seed=4)
    res = eos.gas_dependence_test(none["phi"], none["sigma2"], none["sigma2_err"],
                                  none["phi_i"], none["mu"], 1)  # fmt: skip
    assert res["p_gas"] > 0.01


def test_gas_systematic_is_the_spread_of_each_gas_eos():
    """X_gas = max over gases of |X_g - X| with 1/X_g = exp(-c_g) 1/X_0 exactly."""
    c = -0.3
    flu = two_gas_table(c)
    table, prov = run(flu, n_boot=0)
    assert prov["sigma2_gas"]["offsets"] == pytest.approx([0.0, c], abs=1e-9)
    for mu, _, lo, _ in LINES:
        rows = table[table["mu"] == mu].iloc[1:]
        x0 = 1.0 / eos.inverse_compactivity_quad(rows["phi"], exp_sigma2(), lo)
        expect = np.maximum(np.abs(x0 - rows["X"]), np.abs(np.exp(c) * x0 - rows["X"]))
        np.testing.assert_allclose(rows["X_gas"], expect, rtol=1e-5)
        below = rows["phi"] < PHI_RCP - 1e-9
        assert np.all(rows.loc[below, "s_gas"] > 0)
    # one gas: nothing to compare
    table, prov = run(synthetic_table(LINES, exp_sigma2()), n_boot=0)
    assert table["X_gas"].isna().all() and "one gas" in prov["sigma2_gas"]["note"]


# --------------------------------------------------------------------------- settings
def test_settings_take_the_section_whole_and_name_a_missing_key():
    """The rule passes the section whole: the keys of rules s_rcp and rlp are ignored; the
    provenance records the equation of state's own keys; a missing or bad key is named."""
    settings = EOSSettings.from_config(DEFAULTS)
    assert set(settings.as_dict()) < set(DEFAULTS) and "s_rcp_source" not in settings.as_dict()
    assert settings.as_dict() == {k: DEFAULTS[k] for k in settings.as_dict()}
    assert EOSSettings.from_config(settings) is settings
    with pytest.raises(KeyError, match=r"missing config keys \['degree'\]"):
        EOSSettings.from_config({k: v for k, v in DEFAULTS.items() if k != "degree"})
    with pytest.raises(ValueError, match="equation_of_state.phi_rlp = 'median'"):
        EOSSettings.from_config({**DEFAULTS, "phi_rlp": "median"})
    _, prov = run(synthetic_table(LINES, exp_sigma2()), n_boot=0, degree=2)
    assert prov["config"] == {**settings.as_dict(), "phi_rcp_source": "value", "n_boot": 0,
                              "degree": 2}  # fmt: skip


def test_dict_of_arrays_and_dataframe_give_the_same_table():
    """The core takes columns (a mapping of arrays), not a DataFrame."""
    flu = synthetic_table(LINES, exp_sigma2(), rel_noise=0.05)
    settings = EOSSettings.from_config({**DEFAULTS, "n_boot": 10})
    a = EquationOfState(settings).compute(flu, s_rcp_record())
    b = EquationOfState(settings).compute({c: flu[c].to_numpy() for c in flu}, s_rcp_record())
    assert list(a.table) == EOS_COLUMNS
    pd.testing.assert_frame_equal(pd.DataFrame(a.table), pd.DataFrame(b.table))


def _judged(flu, heterogeneous_rows=(), gap=3e-4):
    """packings.csv columns for a fluctuation table: homogeneous = 0 on the given rows, and
    phi_J = phi - gap."""
    pk = flu[["mu", "Gamma", "phi_i", "N", "seed"]].copy()
    pk["homogeneous"] = 1.0
    pk.loc[list(heterogeneous_rows), "homogeneous"] = 0.0
    pk["phi_J"] = flu["phi"] - gap
    return pk


@pytest.mark.parametrize("rule", ["exclude", "keep"])
def test_heterogeneous_packing_is_left_out_or_kept_and_the_other_way_is_the_systematic(rule):
    """The loosest packing of the mu = 1 line judged heterogeneous: `exclude` starts the line
    at the next packing (phi_RLP moves up), `keep` at it; either way X_hom is the exact
    difference of the two compactivities, and the other lines, fitted exactly either way,
    do not move."""
    flu = synthetic_table(LINES, exp_sigma2())
    loosest = flu.loc[flu["mu"] == 1.0, "phi"].idxmin()
    settings = EOSSettings.from_config({**DEFAULTS, "phi_rcp_source": "value", "n_boot": 0,
                                        "heterogeneous": rule})  # fmt: skip
    res = EquationOfState(settings).compute(flu, s_rcp_record(), None,
                                            packings=_judged(flu, [loosest]))  # fmt: skip
    table, prov = pd.DataFrame(res.table), res.provenance
    phis = np.linspace(0.57, 0.63, 8)
    rows = table[table["mu"] == 1.0]
    start, other = (phis[1], phis[0]) if rule == "exclude" else (phis[0], phis[1])
    np.testing.assert_allclose(rows["phi_rlp"], start)
    inner = rows[rows["phi"] > phis[1] + 1e-9]
    x_this = 1.0 / eos.inverse_compactivity_quad(inner["phi"], exp_sigma2(), start)
    x_other = 1.0 / eos.inverse_compactivity_quad(inner["phi"], exp_sigma2(), other)
    np.testing.assert_allclose(inner["X"], x_this, rtol=1e-5)
    np.testing.assert_allclose(inner["X_hom"], np.abs(x_this - x_other), rtol=1e-3)
    assert (inner["X_hom"] > 0).all() and np.isfinite(inner["s_hom"]).all()
    for mu in (np.inf, 0.1):
        line = table[(table["mu"] == mu) & np.isfinite(table["X"])]
        np.testing.assert_allclose(line["X_hom"], 0.0, atol=1e-9 * line["X"].max())
    hom = prov["homogeneity"]
    assert hom["judged"] and hom["heterogeneous"] == rule
    assert len(hom["heterogeneous_packings"]) == 1
    assert hom["heterogeneous_packings"][0]["mu"] == 1.0
    assert "not phi_J" in prov["phi_used"]
    gaps = {g["mu"]: g["mean"] for g in prov["phi_minus_phi_J"]}
    assert gaps[1.0] == pytest.approx(3e-4) and gaps[np.inf] == pytest.approx(3e-4)


def test_without_packings_nothing_is_judged_and_the_homogeneity_systematic_is_zero():
    flu = synthetic_table(LINES, exp_sigma2())
    table, prov = run(flu, n_boot=0)
    finite = np.isfinite(table["X"])
    assert (table.loc[finite, "X_hom"] == 0).all() and (table["s_hom"] == 0).all()
    assert not prov["homogeneity"]["judged"]
    assert prov["homogeneity"]["not_judged"] == len(flu)
