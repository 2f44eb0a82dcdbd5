"""Overlapping histograms (analysis.histograms): analytic exponential families, errors, step."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from analysis import histograms as oh


def test_exact_exponential_counts_give_the_exact_slope():
    edges = np.linspace(0.5, 1.5, 21)
    w = 0.5 * (edges[1:] + edges[:-1])
    omega = 1e4 * np.exp(-((w - 1.0) ** 2) / 0.02)  # any density of states
    c1, c2 = omega * np.exp(-3.0 * w), 2.5 * omega * np.exp(-1.0 * w)
    res = oh.log_ratio_fit(edges, c1, c2, min_count=1.0)
    assert res["delta_inv_x"] == pytest.approx(3.0 - 1.0, rel=1e-10)
    assert res["chi2"] == pytest.approx(0.0, abs=1e-12) and res["dof"] == res["n_bins"] - 2
    # too few populated bins: NaN, not a number from two points
    few = oh.log_ratio_fit(edges, np.where(w < 0.6, c1, 0), c2, min_count=1.0)
    assert np.isnan(few["delta_inv_x"]) and few["n_bins"] < 3


@pytest.mark.parametrize("k", [4.0, 12.0])
def test_gamma_samples_recover_the_known_inverse_compactivity_difference(k):
    """Gamma(k, theta) is Omega(W) = W^(k-1) weighted by exp(-W/theta): 1/X = 1/theta.
    Over 40 independent pairs the pulls are centred and of unit width."""
    rng = np.random.default_rng(5)
    t1, t2 = 0.60 / k, 0.63 / k  # means 0.60 and 0.63 V_g
    truth = 1.0 / t1 - 1.0 / t2
    pulls = []
    for _ in range(40):
        res = oh.inverse_compactivity_difference(
            rng.gamma(k, t1, 20_000), rng.gamma(k, t2, 20_000), bins=30, min_count=10
        )
        pulls.append((res["delta_inv_x"] - truth) / res["delta_inv_x_err"])
    pulls = np.asarray(pulls)
    assert abs(pulls.mean()) < 0.5 and 0.6 < pulls.std(ddof=1) < 1.4
    big = oh.inverse_compactivity_difference(
        rng.gamma(k, t1, 400_000), rng.gamma(k, t2, 400_000), bins=40, min_count=10
    )
    assert abs(big["delta_inv_x"] - truth) < 3 * big["delta_inv_x_err"]
    assert big["delta_inv_x_err"] < 0.1 * abs(truth)


def test_boltzmann_weighted_gaussian_density_of_states():
    """Omega(W) Gaussian (mean m0, variance v): P(W|X) is Gaussian with mean m0 - v/X, so
    1/X1 - 1/X2 = -(m1 - m2)/v; the signs follow Eq. (1): the denser packing has the
    larger 1/X."""
    rng = np.random.default_rng(8)
    v, m1, m2 = 0.004, 1.55, 1.57  # packing 1 is denser (smaller volume)
    res = oh.inverse_compactivity_difference(
        rng.normal(m1, np.sqrt(v), 300_000), rng.normal(m2, np.sqrt(v), 300_000), 40, 10
    )
    truth = -(m1 - m2) / v
    assert truth > 0 and abs(res["delta_inv_x"] - truth) < 3 * res["delta_inv_x_err"]
    assert res["chi2"] / res["dof"] < 2.0


def test_curved_log_ratio_is_flagged():
    """Two Gaussians of different widths are not one exponential family: chi2/dof >> 1,
    and the error is scaled up by sqrt(chi2/dof)."""
    rng = np.random.default_rng(9)
    res = oh.inverse_compactivity_difference(
        rng.normal(1.0, 0.05, 300_000), rng.normal(1.0, 0.08, 300_000), 40, 10
    )
    assert res["chi2"] / res["dof"] > 20
    assert res["delta_inv_x_err"] == pytest.approx(
        res["delta_inv_x_err_raw"] * np.sqrt(res["chi2"] / res["dof"])
    )


def test_group_jackknife_matches_the_fit_error_for_independent_samples():
    rng = np.random.default_rng(10)
    w1, w2 = rng.gamma(8, 0.6 / 8, 100_000), rng.gamma(8, 0.62 / 8, 100_000)
    g1, g2 = rng.integers(0, 8, w1.size), rng.integers(0, 8, w2.size)
    res = oh.inverse_compactivity_difference(w1, w2, 30, 10, g1, g2)
    assert res["n_groups"] == 8
    assert 0.4 < res["delta_inv_x_err"] / res["delta_inv_x_err_fit"] < 2.0
    with pytest.raises(ValueError, match="2 groups"):
        oh.inverse_compactivity_difference(w1, w2, 30, 10, np.zeros(w1.size), np.zeros(w2.size))


def test_rebin_conserves_counts_and_refuses_disjoint_samples():
    src = np.linspace(0.0, 1.0, 11)
    counts = np.arange(10.0)
    out = oh.rebin(src, counts, np.linspace(0.0, 1.0, 6))
    np.testing.assert_allclose(out, counts.reshape(5, 2).sum(1))
    with pytest.raises(ValueError, match="do not overlap"):
        oh.common_edges([0.0, 1.0], [2.0, 3.0], 10)


def test_proportionality_fit_recovers_a_known_slope():
    rng = np.random.default_rng(12)
    x = np.linspace(0.1, 3.0, 200)
    ye = 0.1 * np.ones_like(x)
    res = oh.proportionality_fit(x, 1.7 * x + ye * rng.standard_normal(x.size), 0 * x, ye)
    assert abs(res["R"] - 1.7) < 3 * res["R_err"] and res["dof"] == 199
    assert res["R_err"] == pytest.approx(0.1 / np.sqrt(np.sum(x * x)), rel=0.2)
    # errors on x count too (effective variance): larger error, same slope
    both = oh.proportionality_fit(x, 1.7 * x, 0.05 + 0 * x, ye)
    assert both["R"] == pytest.approx(1.7) and both["R_err_raw"] > res["R_err_raw"]


# ------------------------------------------------------------- pairs along a line, by n
def _gamma_samples(rng, k, theta, n_values, blocks=8, size=20_000):
    """Samples of W_n for each n: Gamma(n k, theta) (the sum of n independent Gamma(k,
    theta) cells: 1/X = 1/theta at every n), with random blocks."""
    ns, bs, ws = [], [], []
    for n in n_values:
        ns.append(np.full(size, n))
        bs.append(rng.integers(0, blocks, size))
        ws.append(rng.gamma(n * k, theta, size))
    return tuple(np.concatenate(a) for a in (ns, bs, ws))


def test_pairs_along_a_line_recover_the_known_differences_at_every_n():
    """Three packings of one line whose cells are Gamma(k, theta_i): Omega(W_n) is the same
    and 1/X_i = 1/theta_i at every n. An equation of state carrying the same 1/X gives
    R = 1 within its error at each n, and the Gaussian value differs at n = 1 (the
    single-cell histograms are far from Gaussian for k = 4)."""
    rng = np.random.default_rng(21)
    k = 4.0
    phis = np.array([0.600, 0.605, 0.610])
    thetas = 1.0 / (phis * k)  # <W_1> = k theta = 1/phi
    samples = {f"p{i}": _gamma_samples(rng, k, t, [1, 8, 64]) for i, t in enumerate(thetas)}
    packings = pd.DataFrame({"sp": list(samples), "mu": 0.3, "phi": phis})
    grid = np.linspace(0.59, 0.62, 31)
    inv_x = np.interp(grid, phis, 1.0 / thetas)  # the truth, linear between the packings
    eos = pd.DataFrame({"mu": 0.3, "phi": grid, "X": 1.0 / inv_x, "X_err": 0.0})
    settings = {"bins": 30, "min_count": 10, "z_max": 2.0}
    table, summary = oh.OverlappingHistograms(settings).compute(samples, packings, eos)
    assert list(table.columns) == oh.PAIR_COLUMNS
    assert sorted(table["n"].unique()) == [1, 8, 64] and len(table) == 6
    truth = 1.0 / thetas[1:] - 1.0 / thetas[:-1]
    for n, t in table.groupby("n"):
        np.testing.assert_allclose(t["delta_inv_x_eq1"], truth, rtol=1e-9)
        pulls = (t["delta_inv_x"] - truth) / t["delta_inv_x_err"]
        assert np.all(np.abs(pulls) < 4), (n, pulls)
        r = summary["by_n"][str(n)]["frictional"]
        assert abs(r["R"] - 1.0) < 3 * r["R_err"] and r["n_pairs"] == 2
    assert summary["n"] == 64 and summary["frictional"] == summary["by_n"]["64"]["frictional"]
    # the Gaussian value n (1/phi2 - 1/phi1)/var(W_n) is k theta... / (n k theta^2): for
    # Gamma cells it equals 1/theta1 - 1/theta2 only to first order; at n = 64 close
    big = table[table["n"] == 64]
    np.testing.assert_allclose(big["delta_inv_x_gauss"], truth, rtol=0.05)


def test_a_line_whose_eq1_is_wrong_by_a_factor_two_fails():
    """The comparison can fail: an equation of state with 1/X twice the truth gives R = 0.5
    and pairs outside z_max."""
    rng = np.random.default_rng(22)
    k, phis = 6.0, np.array([0.58, 0.59, 0.60])
    thetas = 1.0 / (phis * k)
    samples = {f"p{i}": _gamma_samples(rng, k, t, [8], size=50_000) for i, t in enumerate(thetas)}
    packings = pd.DataFrame({"sp": list(samples), "mu": 1.0, "phi": phis})
    eos = pd.DataFrame({"mu": 1.0, "phi": phis, "X": thetas / 2.0, "X_err": 0.0})
    _, summary = oh.OverlappingHistograms({"bins": 30, "min_count": 10, "z_max": 2.0}).compute(
        samples, packings, eos
    )
    r = summary["frictional"]
    assert abs(r["R"] - 0.5) < 3 * r["R_err"] and r["n_within"] == 0


def test_eq1_difference_interpolates_inverse_compactivity_with_relative_errors():
    phi = np.array([0.55, 0.58, 0.61])
    X = np.array([np.inf, 2.0, 1.0])
    d, stat, sys = oh.eq1_difference(phi, X, 0.1 * X, 0.2 * X, 0.61, 0.58)
    assert d == pytest.approx(0.5)
    assert stat == pytest.approx(0.05) and sys == pytest.approx(0.1)
    # a packing beyond the line's grid: no extrapolated prediction
    assert all(np.isnan(oh.eq1_difference(phi, X, 0.1 * X, 0.2 * X, 0.62, 0.58)))


# --------------------------------------------------------------------------- the step
TINY = __import__("pathlib").Path(__file__).parents[1] / "data" / "packing_tiny"


@pytest.mark.skipif(not (TINY / "final.dump").exists(), reason="tests/data/packing_tiny missing")
def test_step_on_the_tiny_packing(tmp_path):
    """The tiny real packing's W_n samples (step fluctuations' core) against themselves give
    0 at every n, and against a copy with every cluster 3 % larger (a looser packing of the
    same shape) a positive 1/X1 - 1/X2; Eq. (1)'s difference is read off the line's grid."""
    from analysis.campaign import validate_config
    from analysis.fluctuations import PackingFluctuations
    from analysis.io import atomic_write_csv, atomic_write_json, read_packing
    from analysis.steps.overlapping_histograms import overlapping_histograms

    cfg = validate_config({"sweep": {"N": 250}})
    result = PackingFluctuations(cfg["fluctuations"]).compute(read_packing(TINY))
    samples = pd.DataFrame(result.samples)
    sizes = sorted(samples["n"].unique())
    assert sizes == [n for n in cfg["fluctuations"]["histogram_sizes"] if n <= 25]
    phi = result.record["phi"]
    paths = []
    for sp, scale in (("tiny", 1.0), ("copy", 1.0), ("loose", 1.03)):
        path = tmp_path / sp / "cluster_volumes.csv"
        path.parent.mkdir()
        atomic_write_csv(samples.assign(W=samples["W"] * scale), path)
        paths.append(path)
    density = tmp_path / "density.csv"
    atomic_write_csv(pd.DataFrame({"sp": ["tiny", "copy", "loose"], "mu": 0.0,
                                   "phi": [phi, phi, phi / 1.03]}), density)  # fmt: skip
    grid = np.linspace(0.55, 0.66, 12)
    inv_x = 50.0 * (grid - 0.55)  # X = inf at phi_RLP = 0.55
    X = np.divide(1.0, inv_x, out=np.full_like(grid, np.inf), where=inv_x > 0)
    eos_path, prov = tmp_path / "eos.csv", tmp_path / "eos.csv.provenance.json"
    atomic_write_csv(pd.DataFrame({"mu": 0.0, "phi": grid, "X": X, "X_err": 0.0,
                                   "X_sys": 0.0}), eos_path)  # fmt: skip
    atomic_write_json({"rcp_state": None}, prov)
    table, fig = tmp_path / "oh.csv", tmp_path / "oh.png"
    overlapping_histograms(paths, density, eos_path, prov, table, fig,
                           config={"bins": 12, "min_count": 5, "z_max": 2.0})  # fmt: skip
    t = pd.read_csv(table)
    assert list(t.columns) == oh.PAIR_COLUMNS and len(t) == 2 * len(sizes)
    loose = t[t["sp_2"] == "loose"]
    assert np.all(loose["delta_inv_x"] > 0) and np.all(loose["delta_inv_x_err"] > 0)
    np.testing.assert_allclose(loose["delta_inv_x_eq1"], 50.0 * (phi - phi / 1.03))
    twin = t[t["sp_2"] != "loose"]
    np.testing.assert_allclose(twin["delta_inv_x"], 0.0, atol=1e-9)
    assert fig.stat().st_size > 10_000
