"""k-Gamma fits of single-cell volumes: samples of a known k-Gamma, then the step on a packing."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from analysis import kgamma as kg
from analysis.campaign import validate_config
from analysis.steps.kgamma import kgamma, kgamma_figure

TINY = Path(__file__).parents[1] / "data" / "packing_tiny"


def draw(k, v_min, v_mean, size, seed):
    """Samples of the k-Gamma law of shape k, location v_min and mean v_mean."""
    rng = np.random.default_rng(seed)
    return stats.gamma.rvs(k, loc=v_min, scale=(v_mean - v_min) / k, size=size, random_state=rng)


@pytest.mark.parametrize("k", [12.0, 5.0])
def test_kgamma_fit_recovers_known_law(k):
    v_min, v_mean = 0.694, 0.82  # d^3, as for a dense packing
    v = draw(k, v_min, v_mean, 4000, seed=int(k))
    groups = np.random.default_rng(0).integers(0, 8, len(v))
    free = kg.kgamma_fit(v, groups)
    fixed = kg.kgamma_fit(v, groups, v_min=v_min)
    assert free["k"] == pytest.approx(k, abs=3 * free["k_err"])
    assert free["v_min"] == pytest.approx(v_min, abs=3 * free["v_min_err"])
    assert fixed["k"] == pytest.approx(k, abs=3 * fixed["k_err"])
    assert fixed["v_min"] == v_min and fixed["v_min_err"] == 0.0
    assert fixed["k_err"] < free["k_err"]  # V_min known: k much better determined
    assert free["v_mean"] == pytest.approx(v.mean())
    # Wrong fixed V_min: k moves away from the truth by many errors.
    wrong = kg.kgamma_fit(v, groups, v_min=0.60)
    assert abs(wrong["k"] - k) > 5 * wrong["k_err"]


def test_kgamma_jackknife_error_matches_scatter():
    k, v_min, v_mean = 12.0, 0.694, 0.82
    fits = [kg.kgamma_fit(draw(k, v_min, v_mean, 1000, s), np.arange(1000) % 8, v_min)
            for s in range(60)]  # fmt: skip
    ks = np.array([f["k"] for f in fits])
    err = np.sqrt(np.mean([f["k_err"] ** 2 for f in fits]))
    assert 0.7 < ks.std() / err < 1.4


def test_collapsed_histogram_and_pdf():
    v = draw(10.0, 0.694, 0.82, 20000, seed=3)
    x, dens = kg.collapsed_histogram(v, 0.694, bins=40, x_max=4.0)
    assert len(x) == 40 and np.sum(dens) * (x[1] - x[0]) == pytest.approx(1.0, abs=1e-3)
    # The reduced volume has mean 1 and follows Gamma(k, 1/k).
    np.testing.assert_allclose(dens, kg.kgamma_pdf(x, 10.0), atol=0.08)
    assert np.trapezoid(kg.kgamma_pdf(np.linspace(0, 10, 4001), 10.0), dx=10 / 4000) == (
        pytest.approx(1.0, abs=1e-6)
    )


def test_bad_inputs():
    v = draw(10.0, 0.694, 0.82, 100, seed=1)
    with pytest.raises(ValueError, match="groups"):
        kg.kgamma_fit(v, np.zeros(100))
    with pytest.raises(ValueError, match="below"):
        kg.kgamma_fit(v, np.arange(100) % 4, v_min=float(v.min()))


@pytest.mark.skipif(not (TINY / "final.dump").exists(), reason="tests/data/packing_tiny missing")
def test_step_on_tiny_packing(tmp_path):
    cfg = validate_config({"sweep": {"N": 250}})["kgamma"]
    table, hist, fig = tmp_path / "k.csv", tmp_path / "h.csv", tmp_path / "k.png"
    kgamma([TINY / "final.dump"], [TINY / "summary.json"], table, hist, cfg)
    t = pd.read_csv(table)
    assert list(t.columns[5:14]) == ["sp", "phi", "Z", "k", "k_err", "V_min", "V_min_err",
                                     "k_fixed", "k_fixed_err"]  # fmt: skip
    row = t.iloc[0]
    assert row["sp"] == "mu0.5_Gamma0.0001_phii0.4_N250_seed7"
    # Mean cell volume in d^3: (pi / 6) / phi.
    assert row["V_mean"] == pytest.approx(np.pi / 6 / row["phi"], rel=1e-6)
    assert 2 < row["k_fixed"] < 40 and row["k_fixed_err"] > 0
    assert row["V_min"] < row["V_mean"]
    h = pd.read_csv(hist)
    assert len(h) == cfg["bins"] and set(h["sp"]) == {row["sp"]}
    kgamma_figure(table, hist, fig)
    assert fig.stat().st_size > 10_000
