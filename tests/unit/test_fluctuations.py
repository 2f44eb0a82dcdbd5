"""Cluster volume fluctuations: analytic cases first, then the step on the tiny real packing."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis import fluctuations as fl
from analysis.campaign import ConfigError, validate_config
from analysis.io import sidecar_path
from analysis.packing import Packing
from analysis.steps.fluctuations import fluctuation_tables, fluctuations

#: The schema defaults of the fluctuations section.
FL = validate_config({})["fluctuations"]
TIE, GRID = FL["tie_break"], FL["grid_points"]
FIT = dict(grid_points=GRID, chi2_max=FL["chi2_max"], shift_z=FL["shift_z"])


def packing_fluctuations(packing, section):
    """The core's PackingFluctuations on one packing: (per-n DataFrame, record)."""
    result = fl.PackingFluctuations(fl.FluctuationSettings.from_config(section)).compute(packing)
    return pd.DataFrame(result.table), result.record


def settings(**overrides) -> dict:
    """The validated (schema-defaulted) fluctuations section, with overrides.

    The crystal tests then set gap_tol beyond its schema bound (their neighbours sit at a
    lattice spacing, not at contact).
    """
    cfg = validate_config({"sweep": {"N": 250}, "fluctuations": overrides})
    return cfg["fluctuations"]


TINY = Path(__file__).parents[1] / "data" / "packing_tiny"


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


def knn_graph(n: int, k: int = 6, seed: int = 1):
    """Random points in a periodic cube of unit density, each linked to its k nearest
    neighbours: an amorphous, packing-like contact network (compact BFS clusters)."""
    import freud

    length = n ** (1.0 / 3.0)
    pos = np.random.default_rng(seed).random((n, 3)) * length
    box = freud.box.Box.cube(length)
    pts = box.wrap(pos - length / 2)
    nl = freud.locality.AABBQuery(box, pts).query(pts, {"num_neighbors": k, "exclude_ii": True})
    nl = nl.toNeighborList()
    pairs = np.sort(np.stack([nl.query_point_indices, nl.point_indices], 1), 1)
    return np.unique(pairs.astype(np.int64), axis=0), pos, np.full(3, length)


def moments(vol, pairs, pos, box, n_max, seeds=None, b=3):
    seeds = np.arange(len(vol)) if seeds is None else seeds
    blocks = fl.seed_blocks(pos[seeds], np.zeros(3), box, b)
    return fl.cluster_moments(vol, pairs, pos, box, seeds, blocks, n_max, TIE)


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


def test_cluster_volumes_at_chosen_sizes_are_the_columns_of_all_sizes():
    pairs, pos, box = cubic_graph(5)
    vol = np.random.default_rng(1).random(125)
    full = fl.cluster_volumes(vol, pairs, pos, box, np.arange(125), 30, TIE, tie_seed=2)
    some = fl.cluster_volumes(vol, pairs, pos, box, np.arange(125), 30, TIE, tie_seed=2,
                              sizes=[1, 8, 30])  # fmt: skip
    np.testing.assert_array_equal(some, full[:, [0, 7, 29]])
    with pytest.raises(ValueError, match="cluster sizes"):
        fl.cluster_volumes(vol, pairs, pos, box, np.arange(3), 4, TIE, sizes=[5])


def test_random_tie_break_is_seeded():
    pairs, pos, box = cubic_graph(5)
    vol = np.random.default_rng(0).random(125)
    a = fl.cluster_volumes(vol, pairs, pos, box, np.arange(10), 4, TIE, tie_seed=3)
    b = fl.cluster_volumes(vol, pairs, pos, box, np.arange(10), 4, TIE, tie_seed=3)
    c = fl.cluster_volumes(vol, pairs, pos, box, np.arange(10), 4, TIE, tie_seed=4)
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
    from tests.unit.test_voronoi import lattice

    p = lattice(kind, 4)  # radii 0.2 a: gap_tol reaches the nearest neighbours only
    table, fit = packing_fluctuations(p, {**settings(n_lo=2), "gap_tol": gap_tol})
    assert fit["n_component"] == p.N
    # Zero up to freud's float32 rounding of the cell volumes (~1e-7 relative).
    assert np.all(np.abs(table["var_W"]) < 1e-10 * table["mean_W"] ** 2)
    assert np.all(np.abs(table["var_W_euclid"]) < 1e-10 * table["mean_W"] ** 2)
    np.testing.assert_allclose(table["mean_W"], table["n"] / fit["phi"], rtol=1e-6)
    # No fluctuation: sigma2 is zero (not NaN), and the crystal's S(k) is 0 too.
    assert abs(fit["sigma2"]) < 1e-10 and abs(fit["sigma2_euclid"]) < 1e-10
    assert fit["sigma2_sk"] < 1e-10


def test_iid_volumes_poisson_like():
    # Independent volumes: var(W_n) = n var(W_1) (1 - n/N) exactly for n-subsets of a fixed
    # population, so the fit must give sigma2 = var(W_1) and no surface term (b = 0).
    n_part = 2000
    pairs, pos, box = knn_graph(n_part)
    rng = np.random.default_rng(7)
    vol = 1.6 + 0.1 * rng.standard_normal(n_part)
    m = moments(vol, pairs, pos, box, n_part // 10, b=2)
    mean, var = m.mean_var()
    _, var_jk = m.jackknife()
    s2 = vol.var(ddof=1)
    ratio = var / (m.n * s2 * (1 - m.n / n_part))
    assert var[0] == pytest.approx(s2, rel=1e-9)  # n = 1: every particle once
    # ~N/n independent clusters: relative sampling error ~ sqrt(n / N) <= 0.1 for n <= 20.
    assert np.all(np.abs(ratio[:20] - 1) < 0.25)
    np.testing.assert_allclose(mean, m.n * vol.mean(), rtol=2e-3)  # <W_n> = n V/N
    # Errors calibrated by independent-volume surrogates on the same clusters.
    fields = rng.standard_normal((32, n_part))
    surrogates = moments(fields, pairs, pos, box, n_part // 10, b=2)
    scale, scale_err = fl.surrogate_error_scale(
        surrogates, fields.var(1, ddof=1), n_part, 10, grid_points=GRID
    )
    assert 0.8 < scale < 2.5 and scale_err < 0.2 * scale
    fit = fl.extensivity_fit(m.n, var, var_jk, n_part, n_lo=10, **FIT, error_scale=scale)
    assert fit["status"] == "extensive"
    assert fit["sigma2"] == pytest.approx(s2, abs=3 * fit["sigma2_err"])
    assert fit["sigma2_err"] < 0.4 * s2
    assert abs(fit["surface_b"]) < 3 * fit["surface_b_err"]
    assert len(fit["fit_residual"]) == len(fit["fit_n"]) > 10


def test_surrogate_scaled_errors_match_the_scatter():
    # Independent volumes on an amorphous network: the truth is known for every realization.
    # The scale measured on one set of surrogates makes the errors of another set match
    # their scatter.
    n_part = 2000
    pairs, pos, box = knn_graph(n_part)
    rng = np.random.default_rng(21)
    fields = rng.standard_normal((72, n_part))
    moms = moments(fields, pairs, pos, box, n_part // 10, b=2)
    truth = fields.var(1, ddof=1)
    scale, _ = fl.surrogate_error_scale(moms[:32], truth[:32], n_part, 10, grid_points=GRID)
    fits = [fl.extensivity_fit(m.n, m.mean_var()[1], m.jackknife()[1], n_part, n_lo=10,
                               **FIT, error_scale=scale) for m in moms[32:]]  # fmt: skip
    dev = np.array([f["sigma2"] for f in fits]) - truth[32:]
    err = np.array([f["sigma2_err"] for f in fits])
    assert 0.7 < np.sqrt(np.mean(dev**2)) / np.sqrt(np.mean(err**2)) < 1.4
    # ... and the extensive law passes most of them (chi2_max = 3, shift_z = 2).
    assert np.mean([f["status"] == "extensive" for f in fits]) >= 0.8


def test_euclid_clusters_are_nearest_centres():
    pairs, pos, box = cubic_graph(6)
    vol = np.arange(216, dtype=float)
    m = fl.euclid_cluster_moments(vol, pos, box, np.array([0]), np.array([0]), 7)
    # Seed 0, then its 6 neighbours at distance 1 (in any order): as on the network.
    w = m.s1[0] + m.n * m.w_ref
    assert w[0] == 0 and w[6] == 0 + 1 + 5 + 6 + 30 + 36 + 180
    assert set(np.diff(w)) == {1, 5, 6, 30, 36, 180}
    # Independent volumes: the same extensive law as for network clusters.
    rng = np.random.default_rng(5)
    pairs, pos, box = cubic_graph(12)
    vol = 1.0 + 0.1 * rng.standard_normal(12**3)
    seeds = np.arange(12**3)
    me = fl.euclid_cluster_moments(vol, pos, box, seeds, fl.seed_blocks(pos, 0, box, 2), 172)
    _, var = me.mean_var()
    fit = fl.extensivity_fit(me.n, var, me.jackknife()[1], 12**3, n_lo=FL["n_lo"], **FIT)
    assert fit["sigma2"] == pytest.approx(vol.var(ddof=1), abs=3 * fit["sigma2_err"])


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


def surface_law(n, n_part, sigma2, b):
    return sigma2 * n * (1 - n / n_part) + b * n ** (2.0 / 3.0)


def synthetic(rng, n, truth, n_blocks=8, noise=0.25):
    """Estimate and delete-one-block replicates of a var(W_n) built from n_blocks block
    estimates with errors correlated over n (as for clusters grown from the same seeds)."""
    a = rng.standard_normal((n_blocks, 1))
    c = rng.standard_normal((n_blocks, 1))
    x = np.sqrt(n / n.max())
    blocks = truth * (
        1 + noise * (0.3 * a + c * x) + 0.01 * rng.standard_normal((n_blocks, len(n)))
    )
    total = blocks.sum(0)
    return total / n_blocks, (total - blocks) / (n_blocks - 1)


def test_surface_law_recovered_where_a_power_law_fails():
    n_part, sigma2, b = 10000, 0.010, -0.015  # b / sigma2 = -1.5, as on contact clusters
    n = np.arange(1, 1001)
    truth = surface_law(n, n_part, sigma2, b)
    var, var_jk = synthetic(np.random.default_rng(3), n, truth)
    fit = fl.extensivity_fit(n, var, var_jk, n_part, n_lo=10, **FIT)
    assert fit["status"] == "extensive"
    assert fit["sigma2"] == pytest.approx(sigma2, abs=2 * fit["sigma2_err"])
    assert fit["surface_b"] == pytest.approx(b, abs=2 * fit["surface_b_err"])
    assert fit["sigma2_err"] < 0.3 * sigma2
    assert fit["n_min"] == 10 and fit["n_max"] == 1000
    # The old test (log-log slope over the window, |alpha - 1| <= 0.1) rejects this
    # perfectly extensive system: the surface term bends var(W_n) upwards.
    assert fit["alpha"] - 1 > 0.1 + 2 * fit["alpha_err"]


def test_surface_fit_errors_match_the_scatter():
    # Over many synthetic packings, the reported errors of sigma2 and b are the scatter.
    n_part, sigma2, b = 3000, 0.008, -0.006
    n = np.arange(1, 301)
    truth = surface_law(n, n_part, sigma2, b)
    rng = np.random.default_rng(11)
    fits = [fl.surface_fit(n, *synthetic(rng, n, truth), n_part, 10, 300, GRID) for _ in range(300)]
    for key, true in (("sigma2", sigma2), ("b", b)):
        est = np.array([f[key] for f in fits])
        err = np.array([f[key + "_err"] for f in fits])
        assert abs(est.mean() - true) < 3 * est.std() / np.sqrt(len(est))  # unbiased
        assert 0.8 < np.sqrt(np.mean(err**2)) / est.std() < 1.25
    chi2 = np.array([f["chi2_dof"] for f in fits])
    assert 0.7 < np.median(chi2) < 2.0  # ~1 (Student t of 7 dof) when the model holds


def test_non_extensive_packing_keeps_sigma2_and_says_why():
    # var(W_n)/n still growing (long-wave fluctuations): the fit fails, sigma2 is kept.
    n_part = 3000
    n = np.arange(1, 301)
    truth = 0.01 * n**1.25
    var, var_jk = synthetic(np.random.default_rng(2), n, truth, noise=0.05)
    fit = fl.extensivity_fit(n, var, var_jk, n_part, n_lo=10, **FIT)
    assert fit["status"] != "extensive"
    assert set(fit["status"].split("+")) <= {"residuals_inconsistent", "window_unstable"}
    assert np.isfinite(fit["sigma2"]) and np.isfinite(fit["sigma2_err"])
    assert fit["sigma2_window_shift"] > 0  # the larger the clusters, the larger var/n


def test_too_small_packing_has_no_fit_and_says_so():
    n = np.arange(1, 6)  # N = 50: n_max = 5 < n_lo
    fit = fl.extensivity_fit(n, 0.01 * n, np.tile(0.01 * n, (8, 1)) * 1.01, 50, n_lo=10, **FIT)
    assert fit["status"] == "too_few_points" and np.isnan(fit["sigma2"])


def test_plateau_ratio():
    n = np.arange(1, 301)
    assert fl.plateau_ratio(n, 0.01 * n, 3000) == pytest.approx(1.0)
    # var/n ~ n^0.1 grows by 10^0.1 from N/100 to N/10.
    assert fl.plateau_ratio(n, 0.01 * n**1.1, 3000) == pytest.approx(10**0.1)
    # The finite-box factor alone: (1 - 0.1) / (1 - 0.01).
    assert fl.plateau_ratio(n, surface_law(n, 3000, 0.01, 0.0), 3000) == pytest.approx(0.9 / 0.99)
    with pytest.raises(ValueError, match="needs n"):
        fl.plateau_ratio(n[:100], 0.01 * n[:100], 3000)


def test_plateau_ratio_error_keeps_the_correlation_of_the_two_sizes():
    n = np.arange(1, 301)
    # Replicates that scale var(W_n) at every n alike: the ratio does not move, even though
    # var(W_n) at N/10 and N/100 each have a 10 % error.
    common = np.stack([0.01 * n * f for f in (0.9, 1.1, 0.95, 1.05)])
    assert fl.plateau_ratio_error(n, common, 3000) == pytest.approx(0.0, abs=1e-12)
    # Only var(W_300) moves, by d_k: r_k = 1 + d_k, err = sqrt((B-1)/B sum d_k^2).
    d = np.array([0.1, -0.1, 0.2, -0.2])
    reps = np.tile(0.01 * n, (4, 1))
    reps[:, 299] *= 1 + d
    expected = np.sqrt(3 / 4 * np.sum(d**2))
    assert fl.plateau_ratio_error(n, reps, 3000) == pytest.approx(expected)
    assert np.isnan(fl.plateau_ratio_error(n, reps[:1], 3000))  # one replicate: no error


def test_var_per_n_at():
    n = np.arange(1, 11)
    v, e = fl.var_per_n_at(n, 0.5 * n, np.stack([0.4 * n, 0.6 * n]), 10)
    assert v == pytest.approx(0.5) and e == pytest.approx(np.sqrt(0.5 * 2 * 0.1**2))
    with pytest.raises(ValueError):
        fl.var_per_n_at(n, n, np.stack([n, n]), 11)


def test_cross_key_rule_fit_window():
    with pytest.raises(ConfigError, match="fluctuations.n_lo"):
        validate_config({"sweep": {"N": 200}, "fluctuations": {"n_lo": 19}})
    assert validate_config({"sweep": {"N": 200}, "fluctuations": {"n_lo": 18}})


def test_component_smaller_than_n_gives_nan():
    pairs = np.array([[0, 1], [1, 2], [3, 4]])
    pos = np.arange(15, dtype=float).reshape(5, 3)
    w = fl.cluster_volumes(np.ones(5), pairs, pos, np.full(3, 100.0), np.array([0, 3]), 3, TIE)
    np.testing.assert_allclose(w[0], [1, 2, 3])
    assert np.isnan(w[1, 2])


def test_bad_inputs():
    pairs, pos, box = chain_graph(10)
    with pytest.raises(ValueError, match="n_max"):
        moments(np.ones(10), pairs, pos, box, 11)
    with pytest.raises(ValueError, match="contact indices"):
        fl.adjacency(np.array([[0, 12]]), 10)


def jittered_fcc(m=5, jitter=0.03, seed=0):
    from tests.unit.test_voronoi import lattice

    p = lattice("fcc", m)
    rng = np.random.default_rng(seed)
    a = p.box_length[0] / m
    pos = p.positions + rng.normal(0.0, jitter * a, p.positions.shape)
    return Packing(pos, p.radii, p.box_lo, p.box_length)


@pytest.mark.parametrize("tie, rtol", [("random", 3e-3), ("distance", 1e-2)])
def test_packing_mean_is_n_over_phi(tie, rtol):
    p = jittered_fcc()
    # gap_tol 1.1 d: the 12 nearest neighbours of the jittered crystal.
    table, fit = packing_fluctuations(p, {**settings(tie_break=tie), "gap_tol": 1.1})
    assert fit["n_component"] == p.N
    assert table["var_W"].iloc[0] > 0
    # Voronoi cells tile the box: <W_n> = n V_g / phi up to the cluster-rule bias.
    np.testing.assert_allclose(table["mean_W"], table["n"] / fit["phi"], rtol=rtol)
    assert fit["mean_W_dev"] < rtol


@pytest.mark.skipif(not (TINY / "final.dump").exists(), reason="tests/data/packing_tiny missing")
def test_step_on_tiny_packing(tmp_path):
    clusters, record = tmp_path / "c.csv", tmp_path / "d.json"
    volumes = tmp_path / "v.csv"
    cfg = settings(n_max_fraction=0.2, n_lo=4, color_by="mu")
    fluctuations(TINY / "final.dump", TINY / "contacts.dump", TINY / "summary.json",
                 clusters, record, volumes, cfg)  # fmt: skip
    t = pd.read_csv(clusters)
    rec = json.loads(record.read_text())
    assert list(t["n"]) == list(range(1, 51))
    # the W_n samples are the moments' clusters: their mean and variance are the table's
    # (to the 10 digits of the csv)
    v = pd.read_csv(volumes)
    sizes = [n for n in cfg["histogram_sizes"] if n <= 50]
    assert sorted(v["n"].unique()) == sizes and len(v) == len(sizes) * rec["n_seeds"]
    assert set(v["block"]) <= set(range(cfg["blocks_per_side"] ** 3))
    for n, g in v.groupby("n"):
        assert g["W"].mean() == pytest.approx(t["mean_W"].iloc[n - 1], rel=1e-8)
        assert g["W"].var(ddof=1) == pytest.approx(t["var_W"].iloc[n - 1], rel=1e-6)
    assert np.all(t["var_W"] > 0) and np.all(t["var_W_err"] > 0)
    assert np.all(t["var_W_euclid"] > 0)
    assert rec["N"] == 250 and rec["n_component"] <= 250
    assert rec["sp"] == "mu0.5_Gamma0.0001_phii0.4_N250_seed7"
    assert rec["mean_W_dev"] < 0.05
    assert rec["fit_status"] in ("extensive", "residuals_inconsistent", "window_unstable",
                                 "residuals_inconsistent+window_unstable")  # fmt: skip
    assert float(rec["sigma2"]) > 0  # kept whatever the status
    assert rec["sigma2_sk"] == pytest.approx(rec["S_kmin"] / rec["phi"] ** 2)
    assert rec["sigma2_nmax"] == pytest.approx(t["var_W"].iloc[-1] / 50)
    # Plateau: var(W_n)/n at n = N/10 = 25 over that at n = floor(N/100) = 2.
    assert rec["plateau"] == pytest.approx((t["var_W"].iloc[24] / 25) / (t["var_W"].iloc[1] / 2))
    # Its error: positive and below the two sizes' errors added as if independent (the same
    # seeds grow both clusters, so they are positively correlated).
    rel = np.hypot(*(t["var_W_err"].iloc[i] / t["var_W"].iloc[i] for i in (24, 1)))
    assert 0 < rec["plateau_err"] < rec["plateau"] * rel
    assert rec["provenance"]["inputs"]["dump"].endswith("final.dump")
    out1, out2 = tmp_path / "f.csv", tmp_path / "fd.csv"
    fluctuation_tables([clusters], [record], out1, out2, cfg)
    dens = pd.read_csv(out2)
    assert list(dens.columns[:6]) == ["mu", "Gamma", "phi_i", "N", "seed", "sp"]
    for col in (
        "phi",
        "Z",
        "mu",
        "sigma2",
        "sigma2_err",
        "fit_status",
        "surface_b",
        "surface_b_err",
        "chi2_dof",
        "sigma2_window_shift",
        "sigma2_euclid",
        "sigma2_euclid_err",
        "sigma2_sk",
        "sigma2_nmax",
        "sigma2_nmax_err",
        "plateau",
        "plateau_err",
    ):
        assert col in dens.columns, col  # fmt: skip
    assert len(pd.read_csv(out1)) == 50
    # A record made before plateau_err existed still tabulates, with NaN there.
    rec.pop("plateau_err")
    record.write_text(json.dumps(rec))
    sidecar_path(record).unlink()  # an old record: written before checksums existed
    fluctuation_tables([clusters], [record], out1, out2, cfg)
    assert np.isnan(pd.read_csv(out2)["plateau_err"].iloc[0])


def test_plots_draw_points_and_windows():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from analysis.plots.fluctuations import plot_extensivity, plot_fluctuation_density

    density = pd.DataFrame({
        "sp": ["a", "b", "c"], "N": [1000, 1000, 1000], "phi": [0.56, 0.60, 0.63],
        "Z": [4.1, 5.0, 6.0], "mu": [1.0, 0.1, 0.0], "sigma2": [0.02, 0.01, np.nan],
        "sigma2_err": [0.002, 0.001, np.nan], "n_min": [10, 12, np.nan],
        "n_max": [100, 100, np.nan], "surface_b": [-0.01, 0.0, np.nan],
        "fit_status": ["extensive", "window_unstable", "too_few_points"],
        "sigma2_euclid": [0.021, 0.011, np.nan], "sigma2_euclid_err": [0.002, 0.001, np.nan],
    })  # fmt: skip
    n = np.arange(1, 101)
    fluct = pd.concat(
        [pd.DataFrame({"sp": s, "n": n, "var_W": v * n, "var_W_err": 0.1 * v * n,
                       "var_W_euclid": 1.1 * v * n})
         for s, v in (("a", 0.02), ("b", 0.01), ("c", 0.005))]
    )  # fmt: skip
    fig, ax = plt.subplots()
    assert plot_fluctuation_density(ax, density, color_by=FL["color_by"]) is ax
    # Two contact-cluster error bars (the NaN packing is only noted) and one for the Euclid
    # estimates; the failed fit of "b" is drawn open.
    assert len(ax.containers) == 3
    faces = [c.lines[0].get_markerfacecolor() for c in ax.containers[:2]]
    assert faces[1] == "white" and faces[0] != "white"
    inset = ax.inset_axes([0.5, 0.5, 0.4, 0.4])
    assert plot_extensivity(inset, fluct, density, max_curves=FL["max_curves"]) is inset
    # Curves a, b; their Euclid curves; their fits; sigma2 and sigma2_euclid markers.
    assert len(inset.get_lines()) == 2 + 2 + 2 + 4
    plt.close(fig)


def test_surrogate_sizes_keep_the_same_moments():
    pairs, pos, box = cubic_graph(6)
    fields = np.random.default_rng(4).random((3, 216))
    seeds = np.arange(216)
    blocks = fl.seed_blocks(pos, np.zeros(3), box, 2)
    full = fl.cluster_moments(fields, pairs, pos, box, seeds, blocks, 20, TIE)
    sizes = np.array([1, 4, 9, 20])
    sub = fl.cluster_moments(fields, pairs, pos, box, seeds, blocks, 20, TIE, surrogate_sizes=sizes)
    e_sub = fl.euclid_cluster_moments(fields, pos, box, seeds, blocks, 20, surrogate_sizes=sizes)
    e_full = fl.euclid_cluster_moments(fields, pos, box, seeds, blocks, 20)
    assert len(sub[0].n) == 20 and list(sub[1].n) == [1, 4, 9, 20]
    for a, b in ((full, sub), (e_full, e_sub)):
        np.testing.assert_allclose(a[0].s2, b[0].s2)
        for f in (1, 2):
            np.testing.assert_allclose(a[f].s2[:, sizes - 1], b[f].s2)
            np.testing.assert_allclose(a[f].mean_var()[1][sizes - 1], b[f].mean_var()[1])
    with pytest.raises(ValueError, match="surrogate_sizes"):
        fl.cluster_moments(fields, pairs, pos, box, seeds, blocks, 20, TIE, surrogate_sizes=[3, 2])


# --------------------------------------------------------------------------- finite box
@pytest.mark.parametrize("constraint", ["shifted", "rescaled"])
def test_fixed_sum_volumes_give_the_finite_box_reference(constraint):
    """i.i.d. volumes constrained to a fixed sum: var(W_n) = sigma2 n (1 - n/N) exactly.

    ``shifted``: W_i - mean(W) + 1 (exchangeable, sigma2 = var(W_i)); ``rescaled``: i.i.d.
    Gamma(k) volumes divided by their sum (Dirichlet: sigma2 = 1 / (N (N k + 1)) for a unit
    box). The plateau ratio of these variances is plateau_reference(N), within its error.
    """
    rng = np.random.default_rng(11)
    N, M, k = 300, 40000, 3.0
    w = rng.gamma(k, 1.0 / k, size=(M, N))
    if constraint == "shifted":
        w = w - w.mean(axis=1, keepdims=True) + 1.0
        sigma2 = 1.0 / k
    else:
        w = w / w.sum(axis=1, keepdims=True)
        sigma2 = 1.0 / (N * (N * k + 1.0))
    np.testing.assert_allclose(w.sum(axis=1), w.sum(axis=1)[0], rtol=1e-12)
    n = np.arange(1, N + 1)
    var = np.cumsum(w, axis=1).var(axis=0, ddof=1)
    expect = sigma2 * n * (1 - n / N)
    rel = np.sqrt(2.0 / (M - 1))  # relative error of a variance of M Gaussian-ish samples
    sel = n < N - 10  # var -> 0 at n = N, where the relative error is not Gaussian
    assert np.all(np.abs(var[sel] / expect[sel] - 1) < 5 * rel)
    ratio = fl.plateau_ratio(n, var, N)
    assert ratio == pytest.approx(fl.plateau_reference(N), abs=5 * rel * np.sqrt(2))
    # and not 1: the reference differs from 1 by more than this test's error
    assert abs(fl.plateau_reference(N) - 1) > 10 * rel


def test_plateau_reference_values_and_verdict():
    assert fl.plateau_reference(10_000) == pytest.approx(0.9 / 0.99)
    with pytest.raises(ValueError, match="too small"):
        fl.plateau_reference(50)
    ref = fl.plateau_reference(10_000)
    res = fl.extensivity_against_reference(
        [ref, ref * 1.2, ref + 0.5, np.nan], [0.1, 0.1, 0.1, 0.1], 10_000, 2.0, 1.15
    )
    assert res["n"] == 3 and res["n_within"] == 2 and res["n_below"] == 1
    np.testing.assert_allclose(res["z"][:3], [0.0, 0.2 * ref / 0.1, 5.0])
    assert res["expected_within"] == pytest.approx(0.9545, abs=1e-4)
    assert res["expected_within_err"] == pytest.approx(np.sqrt(0.9545 * 0.0455 / 3), rel=1e-3)


def test_settings_take_the_section_whole_and_name_a_missing_key():
    section = settings()
    st = fl.FluctuationSettings.from_config(section)
    assert st.as_dict() == {k: v for k, v in section.items() if k not in ("color_by", "max_curves")}
    with pytest.raises(KeyError, match=r"fluctuations: missing config keys \['n_lo'\]"):
        fl.FluctuationSettings.from_config({k: v for k, v in section.items() if k != "n_lo"})
