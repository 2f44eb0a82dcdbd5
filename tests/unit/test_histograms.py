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


# --------------------------------------------------------------------------- the step
TINY = __import__("pathlib").Path(__file__).parents[1] / "data" / "packing_tiny"


@pytest.mark.skipif(not (TINY / "final.dump").exists(), reason="tests/data/packing_tiny missing")
def test_step_on_the_tiny_packing(tmp_path):
    """The tiny real packing's cell histogram (step kgamma) against itself gives 0, and
    against its copy with every cell 3 % larger (a looser packing of the same shape) a
    positive 1/X1 - 1/X2; Eq. (1)'s difference is read off the line's grid."""
    from analysis.campaign import validate_config
    from analysis.io import atomic_write_json
    from analysis.steps.kgamma import kgamma
    from analysis.steps.overlapping_histograms import COLUMNS, overlapping_histograms

    cfg = validate_config({"sweep": {"N": 250}})["kgamma"]
    ktab, khist = tmp_path / "k.csv", tmp_path / "h.csv"
    kgamma([TINY / "final.dump"], [TINY / "summary.json"], ktab, khist, cfg)
    k, h = pd.read_csv(ktab), pd.read_csv(khist)
    row = k.iloc[0]
    same = row.copy()
    same["sp"], same["seed"] = "copy", 8
    loose = row.copy()
    loose["sp"], loose["seed"], loose["phi"] = "loose", 9, row["phi"] / 1.03
    # every cell 3 % larger: x = (V - V_min)/(<V> - V_min) is unchanged by V -> V_min +
    # (V - V_min) s with <V> -> V_min + (<V> - V_min) s
    loose["V_mean"] = cfg["v_min_fixed"] + (row["V_mean"] - cfg["v_min_fixed"]) * 1.03
    k = pd.DataFrame([row, same, loose])
    h = pd.concat([h, h.assign(sp="copy"), h.assign(sp="loose")], ignore_index=True)
    k.to_csv(ktab, index=False)
    h.to_csv(khist, index=False)
    phi = np.linspace(0.55, 0.64, 10)
    inv_x = 50.0 * (phi - 0.55)  # X = inf at phi_RLP = 0.55
    X = np.divide(1.0, inv_x, out=np.full_like(phi, np.inf), where=inv_x > 0)
    eos_df = pd.DataFrame({"mu": row["mu"], "phi": phi, "X": X, "X_err": 0.0, "X_sys": 0.0})
    eos_path, prov = tmp_path / "eos.csv", tmp_path / "eos.csv.provenance.json"
    eos_df.to_csv(eos_path, index=False)
    atomic_write_json({"rcp_state": None}, prov)
    table, fig = tmp_path / "oh.csv", tmp_path / "oh.png"
    overlapping_histograms(khist, ktab, eos_path, prov, table, fig, v_min=cfg["v_min_fixed"],
                           min_count=5, z_max=2.0)  # fmt: skip
    t = pd.read_csv(table)
    assert list(t.columns) == COLUMNS and len(t) == 2
    first = t[t["sp_2"] == "loose"].iloc[0]  # the looser packing against the tiny one
    assert first["delta_inv_x"] > 0 and first["delta_inv_x_err"] > 0 and first["n_bins"] >= 3
    assert first["delta_inv_x_eq1"] == pytest.approx(50.0 * (first["phi_1"] - first["phi_2"]))
    twin = t[t["sp_2"] != "loose"].iloc[0]
    assert twin["delta_inv_x"] == pytest.approx(0.0, abs=1e-9)
    assert fig.stat().st_size > 10_000
