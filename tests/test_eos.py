"""Compactivity (Eq. 1) and entropy (Eq. 2): analytic cases, fits, bootstrap, step and config."""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
import pytest
from scipy import integrate

from analysis import eos
from analysis.steps.equation_of_state import (
    EOS_COLUMNS,
    compute_equation_of_state,
    equation_of_state,
    fig1c,
    fig1d,
)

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
        eos.eos_grid(0.64, 0.65, 0.634)
    with pytest.raises(ValueError, match="phi_RLP < phi_RCP"):
        eos.entropy_quad([0.6], exp_sigma2(), 0.634, 0.634)
    with pytest.raises(ValueError, match="node"):
        eos.eos_on_grid(np.linspace(0.55, 0.63, 11), np.ones(11), 0.6345)
    with pytest.raises(ValueError, match="unknown sigma2_model"):
        eos.fit_sigma2_model([0.6], [1.0], [0.1], [0], "spline")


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


# --------------------------------------------------------------------------- step (tables)
def test_step_reproduces_quadrature_on_exact_data():
    fn = exp_sigma2()
    flu = synthetic_table(LINES, fn)
    for model in ("collapse", "per_line"):
        table, prov = compute_equation_of_state(
            flu, sigma2_model=model, s_rcp_source="value", s_rcp=1.1, n_boot=0, n_grid=201
        )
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
        assert prov["s_rcp"]["s_rcp"] == 1.1 and "config" in prov["s_rcp"]["source"]


def test_theory_rlp_starts_grid_and_degenerate_lines_skipped(caplog):
    flu = synthetic_table([*LINES, (0.0, 5.95, 0.636, 0.64)], exp_sigma2())
    table, prov = compute_equation_of_state(flu, phi_rlp="theory", n_boot=0)
    for mu, Z, *_ in LINES:
        phi0 = table.loc[table["mu"] == mu, "phi"].iloc[0]
        assert phi0 == pytest.approx(Z / (Z + 2 * np.sqrt(3)))
    # Z = 5.95 gives phi_RLP = 0.632 < 0.634: kept; with 'lowest' (0.636) it is skipped
    assert 0.0 in set(table["mu"])
    with caplog.at_level(logging.WARNING):
        table, prov = compute_equation_of_state(flu, phi_rlp="lowest", n_boot=0)
    assert 0.0 not in set(table["mu"])
    assert any(line.get("skipped") for line in prov["lines"] if line["mu"] == 0.0)
    assert "no range to integrate" in caplog.text


def test_bootstrap_errors_shrink_with_noise():
    fn = exp_sigma2()
    errs = {}
    for noise in (0.1, 0.01):
        flu = synthetic_table(LINES, fn, n_per_line=8, rel_noise=noise, seed=3)
        table, _ = compute_equation_of_state(flu, s_rcp_source="value", n_boot=100, seed=7)
        inner = table[np.isfinite(table["X_err"])]
        assert np.all(inner["X_err"] > 0) and np.all(table["s_err"].dropna() >= 0)
        errs[noise] = (np.median(inner["X_err"] / inner["X"]), table["s_err"].max())
    assert errs[0.01][0] < 0.2 * errs[0.1][0]
    assert errs[0.01][1] < 0.2 * errs[0.1][1]


def test_bootstrap_is_seeded():
    flu = synthetic_table(LINES, exp_sigma2(), rel_noise=0.05)
    a, _ = compute_equation_of_state(flu, sigma2_model="per_line", n_boot=20, seed=5)
    b, _ = compute_equation_of_state(flu, sigma2_model="per_line", n_boot=20, seed=5)
    c, _ = compute_equation_of_state(flu, sigma2_model="per_line", n_boot=20, seed=6)
    pd.testing.assert_frame_equal(a, b)
    assert not np.allclose(a["s_err"], c["s_err"])


def test_s_rcp_from_shannon_table_and_fallback(caplog):
    flu = synthetic_table(LINES, exp_sigma2())
    shannon = pd.DataFrame(
        {"mu": [0.0, 0.0, 1.0], "phi": 0.637, "Z": 5.9, "s": [1.3, 1.5, 9.0], "s_err": 0.1}
    )
    table, prov = compute_equation_of_state(flu, shannon, s_rcp_source="shannon", n_boot=0)
    ref, _ = compute_equation_of_state(flu, s_rcp_source="value", s_rcp=0.0, n_boot=0)
    np.testing.assert_allclose(table["s"] - ref["s"], 1.4, atol=1e-12)
    assert prov["s_rcp"]["s_rcp"] == pytest.approx(1.4)
    assert prov["s_rcp"]["s_rcp_err"] == pytest.approx(0.1)  # scatter 0.141/sqrt2 = 0.1
    assert "shannon" in prov["s_rcp"]["source"]
    # at phi_RCP the entropy is the Shannon constant
    at_rcp = table[np.isclose(table["phi"], PHI_RCP)]
    np.testing.assert_allclose(at_rcp["s"], 1.4, atol=1e-12)
    # non-finite Shannon value -> configured s_rcp, recorded
    bad = shannon.assign(s=np.nan)
    with caplog.at_level(logging.WARNING):
        _, prov = compute_equation_of_state(flu, bad, s_rcp=0.7, n_boot=0)
    assert prov["s_rcp"]["s_rcp"] == 0.7 and "no finite s" in prov["s_rcp"]["source"]
    assert "no finite s" in caplog.text
    # source 'value' ignores the table
    _, prov = compute_equation_of_state(flu, shannon, s_rcp_source="value", s_rcp=2.0, n_boot=0)
    assert prov["s_rcp"]["s_rcp"] == 2.0


def test_phi_rcp_from_mu0_line():
    flu = synthetic_table([*LINES, (0.0, 5.95, 0.636, 0.640)], exp_sigma2())
    table, prov = compute_equation_of_state(flu, phi_rcp_source="mu0", n_boot=0)
    assert prov["phi_rcp"]["value"] == pytest.approx(0.638)
    assert np.isclose(table["phi"], 0.638).sum() == 4  # a node on every line


def test_nan_sigma2_rows_dropped_with_warning(caplog):
    flu = synthetic_table(LINES, exp_sigma2())
    flu.loc[[0, 5], "sigma2"] = np.nan
    with caplog.at_level(logging.WARNING):
        _, prov = compute_equation_of_state(flu, n_boot=0)
    assert len(prov["dropped_packings"]) == 2 and "dropping packing" in caplog.text


def test_per_line_model_follows_each_line():
    """Lines with different sigma2 amplitude: per_line tracks each, collapse averages them."""
    parts = [
        synthetic_table([LINES[0]], exp_sigma2(a=-4.0)),
        synthetic_table([LINES[1]], exp_sigma2(a=-5.0)),
    ]
    flu = pd.concat(parts, ignore_index=True)
    per, prov = compute_equation_of_state(flu, sigma2_model="per_line", n_boot=0)
    col, _ = compute_equation_of_state(flu, sigma2_model="collapse", n_boot=0)
    for (mu, _, lo, _), a in ((LINES[0], -4.0), (LINES[1], -5.0)):
        rows = per[per["mu"] == mu]
        ref = 1.0 / eos.inverse_compactivity_quad(rows["phi"].iloc[1:], exp_sigma2(a=a), lo)
        np.testing.assert_allclose(rows["X"].iloc[1:], ref, rtol=1e-6)
    assert not np.allclose(per["X"].iloc[1:50], col["X"].iloc[1:50])
    assert all("fit" in line for line in prov["lines"])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"sigma2_model": "spline"}, "sigma2_model"),
        ({"phi_rlp": "median"}, "phi_rlp"),
        ({"s_rcp_source": "guess"}, "s_rcp_source"),
        ({"n_boot": -1}, "n_boot"),
        ({"phi_rcp": 0.5}, "every Z"),  # phi_RLP >= phi_RCP on every line
        ({"bogus": 1}, "unknown equation_of_state keys"),
    ],
)
def test_bad_config_raises(kwargs, match):
    flu = synthetic_table(LINES, exp_sigma2())
    with pytest.raises(ValueError, match=match):
        compute_equation_of_state(flu, **{"n_boot": 0, **kwargs})


def test_missing_column_names_the_file():
    flu = synthetic_table(LINES, exp_sigma2()).drop(columns="sigma2_err")
    with pytest.raises(ValueError, match="flu.csv: missing columns"):
        compute_equation_of_state(flu, names=("flu.csv", "sh.csv"))


# --------------------------------------------------------------------------- files, figures
def test_step_files_and_figures(tmp_path):
    flu_path = tmp_path / "fluctuation_density.csv"
    synthetic_table(LINES, exp_sigma2(), rel_noise=0.05).to_csv(flu_path, index=False)
    out = tmp_path / "tables" / "equation_of_state.csv"
    equation_of_state(flu_path, out, shannon=tmp_path / "absent.csv", n_boot=10)
    table = pd.read_csv(out)
    assert list(table.columns) == EOS_COLUMNS and np.isinf(table["X"]).sum() == len(LINES)
    assert (tmp_path / "tables" / "equation_of_state.csv.provenance.json").is_file()
    for step, name in ((fig1c, "fig1c.png"), (fig1d, "fig1d.png")):
        step(out, tmp_path / name)
        assert (tmp_path / name).stat().st_size > 1000


def test_plot_functions_return_axes():
    from matplotlib.figure import Figure

    from analysis.plots.eos import plot_compactivity, plot_entropy

    table, _ = compute_equation_of_state(synthetic_table(LINES, exp_sigma2()), n_boot=5)
    ax = Figure().add_subplot()
    assert plot_compactivity(ax, table) is ax and ax.get_xscale() == "log"
    assert len(ax.get_legend().get_texts()) == len(LINES)
    ax = Figure().add_subplot()
    assert plot_entropy(ax, table) is ax and len(ax.get_legend().get_texts()) == len(LINES)


def test_no_extensive_packing_gives_empty_table_not_a_crash(tmp_path, caplog):
    flu = synthetic_table(LINES, exp_sigma2(), rel_noise=0.05)
    flu["sigma2"] = np.nan  # e.g. packings too small for an extensive regime
    flu_path = tmp_path / "fluctuation_density.csv"
    flu.to_csv(flu_path, index=False)
    with pytest.raises(ValueError, match="no packing has a finite sigma2"):
        compute_equation_of_state(flu)
    out = tmp_path / "equation_of_state.csv"
    with caplog.at_level(logging.WARNING):
        equation_of_state(flu_path, out, s_rcp_source="value")
    table = pd.read_csv(out)
    assert table.empty and list(table.columns) == EOS_COLUMNS
    assert "equation of state not computed" in caplog.text
    import json

    prov = json.loads((tmp_path / "equation_of_state.csv.provenance.json").read_text())
    assert "no packing has a finite sigma2" in prov["empty_reason"]
    for step, name in ((fig1c, "fig1c.png"), (fig1d, "fig1d.png")):
        step(out, tmp_path / name)
        assert (tmp_path / name).stat().st_size > 1000
