"""Cluster volume fluctuations: analytic cases first, then the step on the tiny real packing."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis import fluctuations as fl
from analysis.packing import Packing
from analysis.steps.fluctuations import fluctuation_tables, fluctuations, packing_fluctuations

TINY = Path(__file__).parent / "data" / "packing_tiny"


def cubic_graph(m: int):
    """Periodic simple-cubic lattice graph of m^3 sites: pairs, positions, box length."""
    idx = np.arange(m**3).reshape(m, m, m)
    pairs = []
    for ax in range(3):
        a, b = idx.ravel(), np.roll(idx, -1, axis=ax).ravel()
        pairs.append(np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1))
    g = np.arange(m, dtype=float)
    pos = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    return np.concatenate(pairs), pos, np.full(3, float(m))


def chain_graph(n: int):
    """Periodic chain (ring) of n sites on the x axis."""
    i = np.arange(n)
    pairs = np.sort(np.stack([i, (i + 1) % n], axis=1), axis=1)
    pos = np.zeros((n, 3))
    pos[:, 0] = i
    return pairs, pos, np.array([float(n), 1.0, 1.0])


def moments(vol, pairs, pos, box, n_max, seeds=None, b=3):
    seeds = np.arange(len(vol)) if seeds is None else seeds
    blocks = fl.seed_blocks(pos[seeds], np.zeros(3), box, b)
    return fl.cluster_moments(vol, pairs, pos, box, seeds, blocks, n_max)


def test_clusters_are_connected_prefixes_bfs_ordered():
    pairs, pos, box = cubic_graph(6)
    vol = np.arange(216, dtype=float)  # W_n then encodes the members' indices
    w = fl.cluster_volumes(vol, pairs, pos, box, np.array([0]), 7, tie_break="distance")
    # Seed 0 at the origin: itself, then its 6 lattice neighbours (level 1, all at distance 1).
    neighbours = sorted({1, 5, 6, 30, 36, 180})
    expected = np.cumsum([0, *neighbours])
    np.testing.assert_allclose(w[0], expected)


def test_chain_cluster_rule():
    pairs, pos, box = chain_graph(20)
    vol = np.ones(20)
    for tie in fl.TIE_BREAKS:
        w = fl.cluster_volumes(vol, pairs, pos, box, np.arange(20), 5, tie_break=tie)
        np.testing.assert_allclose(w, np.tile(np.arange(1, 6), (20, 1)))
    # Distance tie-break on a ring: seed, then +-1 (lower index first), then +-2, ...
    w = fl.cluster_volumes(np.arange(20.0), pairs, pos, box, np.array([10]), 5, "distance")
    np.testing.assert_allclose(w[0], np.cumsum([10, 9, 11, 8, 12]))


def test_random_tie_break_is_seeded():
    pairs, pos, box = cubic_graph(5)
    vol = np.random.default_rng(0).random(125)
    a = fl.cluster_volumes(vol, pairs, pos, box, np.arange(10), 4, tie_seed=3)
    b = fl.cluster_volumes(vol, pairs, pos, box, np.arange(10), 4, tie_seed=3)
    c = fl.cluster_volumes(vol, pairs, pos, box, np.arange(10), 4, tie_seed=4)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    with pytest.raises(ValueError, match="tie_break"):
        fl.cluster_volumes(vol, pairs, pos, box, np.arange(3), 4, tie_break="bogus")


def test_perfect_lattice_zero_fluctuation():
    pairs, pos, box = cubic_graph(8)
    vol = np.full(512, 1.0 / 0.52)  # all cells equal: W_n = n V/N exactly
    m = moments(vol, pairs, pos, box, 51)
    mean, var = m.mean_var()
    np.testing.assert_allclose(mean, m.n / 0.52, rtol=1e-12)
    np.testing.assert_allclose(var, 0.0, atol=1e-20)


@pytest.mark.parametrize("kind, gap_tol", [("sc", 1.6), ("bcc", 1.2), ("fcc", 0.8)])
def test_crystal_packing_zero_fluctuation(kind, gap_tol):
    from tests.test_voronoi import lattice

    p = lattice(kind, 4)  # radii 0.2 a: gap_tol reaches the nearest neighbours only
    table, fit = packing_fluctuations(p, {"gap_tol": gap_tol})
    assert fit["n_component"] == p.N
    # Zero up to freud's float32 rounding of the cell volumes (~1e-7 relative).
    assert np.all(np.abs(table["var_W"]) < 1e-10 * table["mean_W"] ** 2)
    np.testing.assert_allclose(table["mean_W"], table["n"] / fit["phi"], rtol=1e-6)
    assert fit["status"] != "ok" and np.isnan(fit["sigma2"])  # no fluctuation: no window


def test_iid_volumes_extensive():
    # Independent volumes: var(W_n) = n var(W) (1 - n/N) for n-subsets of a fixed population.
    pairs, pos, box = cubic_graph(12)
    n_part = 12**3
    rng = np.random.default_rng(7)
    vol = 1.6 + 0.1 * rng.standard_normal(n_part)
    m = moments(vol, pairs, pos, box, n_part // 10)
    mean, var = m.mean_var()
    _, var_jk = m.jackknife()
    s2 = vol.var(ddof=1)
    ratio = var / (m.n * s2 * (1 - m.n / n_part))
    assert var[0] == pytest.approx(s2, rel=1e-9)  # n = 1: every particle once
    assert np.all(np.abs(ratio[:20] - 1) < 0.1)
    np.testing.assert_allclose(mean, m.n * vol.mean(), rtol=2e-3)  # <W_n> = n V/N
    fit = fl.extensivity_fit(m.n, var, var_jk, n_part)
    assert fit["status"] == "ok"
    assert fit["sigma2"] == pytest.approx(s2, abs=4 * fit["sigma2_err"])
    assert abs(fit["alpha"] - 1) < 0.1


def test_iid_on_chain_var_linear():
    n_part = 3000
    pairs, pos, box = chain_graph(n_part)
    rng = np.random.default_rng(3)
    vol = rng.exponential(1.0, n_part) + 1.0
    m = moments(vol, pairs, pos, box, 100, b=2)
    _, var = m.mean_var()
    expected = m.n * vol.var(ddof=1) * (1 - m.n / n_part)
    # ~N/n independent clusters: relative error ~ sqrt(2 n / N) < 0.1 for n <= 10.
    assert np.all(np.abs(var[:10] / expected[:10] - 1) < 0.1)


def test_extensivity_fit_recovers_slope():
    n = np.arange(1, 2001)
    n_part = 20000
    sigma2 = 0.037
    # Non-extensive start (anticorrelated neighbours) crossing over to sigma2 n (1 - n/N).
    true = sigma2 * n * (1 - n / n_part) * (1 + 2.0 / np.sqrt(n) * np.exp(-n / 30))
    rng = np.random.default_rng(0)
    reps = true * (
        1 + 0.01 * rng.standard_normal((27, 1)) + 0.002 * rng.standard_normal((27, len(n)))
    )
    fit = fl.extensivity_fit(n, true, reps, n_part)
    assert fit["status"] == "ok"
    assert fit["sigma2"] == pytest.approx(sigma2, rel=0.02)
    assert fit["n_min"] > 8  # the non-linear start is excluded
    assert fit["n_max"] == 2000


def test_extensivity_fit_no_linear_range():
    n = np.arange(1, 201)
    var = 0.05 * n ** (2.0 / 3.0)  # surface-like (hyperuniform) growth: never extensive
    reps = var * (1 + 0.005 * np.random.default_rng(1).standard_normal((27, 1)))
    fit = fl.extensivity_fit(n, var, reps, 2000, finite_size_correction=False)
    assert fit["status"] == "no_linear_range"
    assert np.isnan(fit["sigma2"]) and np.isnan(fit["n_min"])
    assert fit["alpha"] == pytest.approx(2.0 / 3.0, abs=0.02)


def test_extensivity_fit_small_packing_has_no_window():
    n = np.arange(1, 6)  # N = 50: n_max = 5 < n_min_floor
    fit = fl.extensivity_fit(n, 0.01 * n, np.tile(0.01 * n, (8, 1)), 50)
    assert fit["status"] == "no_linear_range" and np.isnan(fit["sigma2"])


def test_component_smaller_than_n_gives_nan():
    pairs = np.array([[0, 1], [1, 2], [3, 4]])
    pos = np.arange(15, dtype=float).reshape(5, 3)
    w = fl.cluster_volumes(np.ones(5), pairs, pos, np.full(3, 100.0), np.array([0, 3]), 3)
    np.testing.assert_allclose(w[0], [1, 2, 3])
    assert np.isnan(w[1, 2])


def test_bad_inputs():
    pairs, pos, box = chain_graph(10)
    with pytest.raises(ValueError, match="n_max"):
        moments(np.ones(10), pairs, pos, box, 11)
    with pytest.raises(ValueError, match="contact indices"):
        fl.adjacency(np.array([[0, 12]]), 10)


def jittered_fcc(m=5, jitter=0.03, seed=0):
    from tests.test_voronoi import lattice

    p = lattice("fcc", m)
    rng = np.random.default_rng(seed)
    a = p.box_length[0] / m
    pos = p.positions + rng.normal(0.0, jitter * a, p.positions.shape)
    return Packing(pos, p.radii, p.box_lo, p.box_length)


@pytest.mark.parametrize("tie, rtol", [("random", 3e-3), ("distance", 1e-2)])
def test_packing_mean_is_n_over_phi(tie, rtol):
    p = jittered_fcc()
    # gap_tol 1.1 d: the 12 nearest neighbours of the jittered crystal.
    table, fit = packing_fluctuations(p, {"gap_tol": 1.1, "tie_break": tie})
    assert fit["n_component"] == p.N
    assert table["var_W"].iloc[0] > 0
    # Voronoi cells tile the box: <W_n> = n V_g / phi up to the cluster-rule bias.
    np.testing.assert_allclose(table["mean_W"], table["n"] / fit["phi"], rtol=rtol)
    assert fit["mean_W_dev"] < rtol


@pytest.mark.skipif(not (TINY / "final.dump").exists(), reason="tests/data/packing_tiny missing")
def test_step_on_tiny_packing(tmp_path):
    clusters, density = tmp_path / "c.csv", tmp_path / "d.json"
    fluctuations(TINY, clusters, density, {"n_max_fraction": 0.2})
    t = pd.read_csv(clusters)
    rec = json.loads(density.read_text())
    assert list(t["n"]) == list(range(1, 51))
    assert np.all(t["var_W"] > 0) and np.all(t["var_W_err"] > 0)
    assert rec["N"] == 250 and rec["n_component"] <= 250
    assert rec["mean_W_dev"] < 0.05
    assert rec["status"] in ("ok", "no_linear_range")
    if rec["status"] != "ok":
        assert rec["sigma2"] == "nan"
    out1, out2 = tmp_path / "f.csv", tmp_path / "fd.csv"
    fluctuation_tables([clusters], [density], out1, out2)
    dens = pd.read_csv(out2)
    assert list(dens.columns[:6]) == ["mu", "Gamma", "phi_i", "N", "seed", "sp"]
    for col in ("phi", "Z", "sigma2", "sigma2_err", "n_min", "n_max", "alpha", "fit_status"):
        assert col in dens.columns
    assert len(pd.read_csv(out1)) == 50


def test_plots_draw_points_and_windows():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from analysis.plots.fluctuations import plot_extensivity, plot_fluctuation_density

    density = pd.DataFrame({
        "sp": ["a", "b", "c"], "N": [1000, 1000, 1000], "phi": [0.56, 0.60, 0.63],
        "Z": [4.1, 5.0, 6.0], "mu": [1.0, 0.1, 0.0], "sigma2": [0.02, 0.01, np.nan],
        "sigma2_err": [0.002, 0.001, np.nan], "n_min": [10, 12, np.nan],
        "n_max": [100, 100, np.nan],
    })  # fmt: skip
    n = np.arange(1, 101)
    fluct = pd.concat(
        [pd.DataFrame({"sp": s, "n": n, "var_W": v * n, "var_W_err": 0.1 * v * n})
         for s, v in (("a", 0.02), ("b", 0.01), ("c", 0.005))]
    )  # fmt: skip
    fig, ax = plt.subplots()
    assert plot_fluctuation_density(ax, density) is ax
    assert len(ax.containers) == 2  # two error bars; the NaN packing is only noted
    inset = ax.inset_axes([0.5, 0.5, 0.4, 0.4])
    assert plot_extensivity(inset, fluct, density) is inset
    assert len(inset.get_lines()) == 2 + 2 + 1  # curves a, b; their fits; the n guide
    plt.close(fig)
