"""Tests of the Shannon entropy of cluster classes (analysis.shannon and its step)."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pandas as pd
import pytest

from analysis import shannon as sh
from analysis.campaign import validate_config
from analysis.packing import Packing, minimum_image
from analysis.voronoi import voronoi_network

#: The schema defaults of the shannon section.
SH = validate_config({})["shannon"]
#: Growth options at their schema values.
GROW = sh.growth_options(SH)
#: Estimator options at their schema values, but s = the last resolved dH ("last"), which
#: these tests of the estimator use (no s_n needed).
EST = {**sh.estimator_options(SH), "s_estimator": "last"}
del EST["s_n"]


def from_census(census, **kw):
    """``sh.entropy_from_census`` with ``EST`` unless overridden."""
    return sh.entropy_from_census(census, **{**EST, **kw})


def shannon(*args, **kw):
    """``sh.shannon_entropy`` of the deterministic rule with ``GROW`` and ``EST`` unless
    overridden."""
    return sh.shannon_entropy(*args, **{"rule": "deterministic", **GROW, **EST, **kw})


def census_random(*args, **kw):
    """``sh.census_random_point`` with ``GROW`` unless overridden."""
    return sh.census_random_point(*args, **{**GROW, **kw})


def census_det(*args, **kw):
    """``sh.census_deterministic`` with ``GROW`` unless overridden."""
    return sh.census_deterministic(*args, **{**GROW, **kw})


# --------------------------------------------------------------------------- helpers
def lattice(kind: str, cells: int = 4, a: float = 1.0):
    basis = {
        "bcc": [[0, 0, 0], [0.5, 0.5, 0.5]],
        "fcc": [[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]],
    }[kind]
    grid = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), -1).reshape(-1, 3)
    pos = (grid[:, None, :] + np.array(basis)[None]).reshape(-1, 3) * a
    return pos, np.full(3, cells * a)


def random_network(n_points=300, seed=0):
    rng = np.random.default_rng(seed)
    box = np.full(3, (n_points / 0.6) ** (1 / 3))
    pos = rng.random((n_points, 3)) * box
    packing = Packing(pos, np.full(n_points, 0.3), np.zeros(3), box)
    pairs, _ = voronoi_network(packing, min_face_area=0.0)
    return pairs, packing.positions, box


def brute_canonical(n, edges, root=False):
    """Smallest sorted edge tuple over all relabellings (fixing vertex 0 when rooted)."""
    best = None
    perms = (
        ((0, *p) for p in itertools.permutations(range(1, n)))
        if root
        else itertools.permutations(range(n))
    )
    for perm in perms:
        form = tuple(sorted(tuple(sorted((perm[a], perm[b]))) for a, b in edges))
        if best is None or form < best:
            best = form
    return (n, best)


def all_graphs(n):
    slots = list(itertools.combinations(range(n), 2))
    for mask in range(1 << len(slots)):
        yield [slots[k] for k in range(len(slots)) if (mask >> k) & 1]


def reference_orders(pairs, positions, box, seeds, n_max):
    """Per-seed Python BFS + sort by (hop, distance, displacement, index): the rule, plainly."""
    n_points = len(positions)
    nbrs = [[] for _ in range(n_points)]
    for i, j in pairs:
        nbrs[i].append(j)
        nbrs[j].append(i)
    scale = np.mean(
        [np.linalg.norm(minimum_image(positions[j] - positions[i], box)) for i, j in pairs]
    )
    out = []
    for s in seeds:
        hop = {s: 0}
        frontier = [s]
        while frontier:
            nxt = []
            for v in frontier:
                for w in nbrs[v]:
                    if w not in hop:
                        hop[w] = hop[v] + 1
                        nxt.append(w)
            frontier = nxt

        def key(v, s=s, hop=hop):
            dr = minimum_image(positions[v] - positions[s], box)
            q = np.rint(dr / (scale * 1e-9)).astype(np.int64)
            d = int(np.rint(np.linalg.norm(dr) / (scale * 1e-9)))
            return (hop[v], d, *q.tolist(), v)

        order = sorted(hop, key=key)[:n_max]
        out.append(order + [-1] * (n_max - len(order)))
    return np.array(out)


# --------------------------------------------------------------------------- certificates
def test_certificate_invariant_under_relabelling():
    rng = np.random.default_rng(1)
    for n in range(2, 13):
        edges = [(a, b) for a in range(n) for b in range(a + 1, n) if rng.random() < 0.4]
        key = sh.canonical_key(n, edges, mark_seed=False)
        rooted = sh.canonical_key(n, edges, mark_seed=True)
        for _ in range(5):
            perm = rng.permutation(n)
            relabelled = [(perm[a], perm[b]) for a, b in edges]
            assert sh.canonical_key(n, relabelled, mark_seed=False) == key
            fix0 = np.concatenate([[0], 1 + rng.permutation(n - 1)])
            relabelled = [(fix0[a], fix0[b]) for a, b in edges]
            assert sh.canonical_key(n, relabelled, mark_seed=True) == rooted


def test_fast_graph_gives_the_public_certificates():
    import pynauty

    rng = np.random.default_rng(3)
    for n in range(1, 16):
        for _ in range(4):
            adj = {v: [w for w in range(v) if rng.random() < 0.5] for v in range(n)}
            edges = [(v, w) for v, ws in adj.items() for w in ws]
            public = pynauty.certificate(pynauty.Graph(n, adjacency_dict=adj))
            assert sh.canonical_key(n, edges, mark_seed=False) == (n, False, public)
            if n > 1:
                coloured = pynauty.Graph(n, adjacency_dict=adj, vertex_coloring=[{0}])
                assert sh.canonical_key(n, edges, mark_seed=True) == (
                    n,
                    True,
                    pynauty.certificate(coloured),
                )


def test_duplicate_and_reversed_edges_are_dropped():
    dup = sh.canonical_key(3, [(0, 1), (1, 0), (1, 2), (1, 2)], mark_seed=False)
    assert dup == sh.canonical_key(3, [(0, 1), (1, 2)], mark_seed=False)


def test_64_labelled_graphs_on_4_vertices_fall_into_11_classes():
    graphs = list(all_graphs(4))
    assert len(graphs) == 64
    keys = [sh.canonical_key(4, g, mark_seed=False) for g in graphs]
    assert len(set(keys)) == 11
    # Same partition as brute force, not only the same count.
    brute = [brute_canonical(4, g) for g in graphs]
    assert len({(k, b) for k, b in zip(keys, brute, strict=True)}) == 11


def test_rooted_classes_match_brute_force():
    graphs = list(all_graphs(4))
    keys = [sh.canonical_key(4, g, mark_seed=True) for g in graphs]
    brute = [brute_canonical(4, g, root=True) for g in graphs]
    assert len(set(keys)) == len(set(brute)) == 20  # rooted graphs on 4 vertices
    assert len({(k, b) for k, b in zip(keys, brute, strict=True)}) == 20


def test_keys_of_different_sizes_never_collide():
    assert sh.canonical_key(3, [], mark_seed=False) != sh.canonical_key(4, [], mark_seed=False)
    assert sh.canonical_key(3, [(0, 1)], mark_seed=False) != sh.canonical_key(
        4, [(0, 1)], mark_seed=False
    )
    assert sh.canonical_key(3, [(0, 1)], mark_seed=False) != sh.canonical_key(
        3, [(0, 1)], mark_seed=True
    )


# --------------------------------------------------------------------------- growth
def test_growth_matches_reference_implementation():
    pairs, pos, box = random_network(120, seed=3)
    seeds = np.arange(0, 120, 7)
    order = sh.grow_clusters(pairs, pos, box, seeds, 15)
    np.testing.assert_array_equal(order, reference_orders(pairs, pos, box, seeds, 15))
    # Clusters are connected: every particle after the seed touches an earlier one.
    rows = sh.cluster_bitrows(order, pairs, len(pos))
    assert np.all(rows[:, 1:] > 0)


def test_bitrows_and_classes_match_brute_force():
    pairs, pos, box = random_network(150, seed=4)
    seeds = np.arange(150)
    order = sh.grow_clusters(pairs, pos, box, seeds, 6)
    rows = sh.cluster_bitrows(order, pairs, len(pos))
    edge_set = {tuple(p) for p in pairs.tolist()}
    for n in (4, 5, 6):
        ci, nc = sh.classify_clusters(rows, order >= 0, [n], mark_seed=False)
        brute = []
        for s in range(len(seeds)):
            members = order[s, :n]
            edges = [
                (a, b)
                for a in range(n)
                for b in range(a)
                if tuple(sorted((members[a], members[b]))) in edge_set
            ]
            for a, b in edges:
                assert (rows[s, a] >> b) & 1
            brute.append(brute_canonical(n, edges))
        # Same partition of the seeds into classes.
        assert len(set(brute)) == nc[0]
        assert len(set(zip(ci[0].tolist(), brute, strict=True))) == nc[0]


@pytest.mark.parametrize("kind", ["bcc", "fcc"])
@pytest.mark.parametrize("mark_seed", [False, True])
def test_crystal_gives_one_class_and_zero_entropy(kind, mark_seed):
    pos, box = lattice(kind)
    perm = np.random.default_rng(5).permutation(len(pos))  # labels must not matter
    packing = Packing(pos[perm], np.full(len(pos), 0.3), np.zeros(3), box)
    pairs, area = voronoi_network(packing, min_face_area=0.0)
    degree = np.bincount(pairs.ravel(), minlength=len(pos))
    assert np.all(degree == {"bcc": 14, "fcc": 12}[kind])
    res = shannon(
        pairs, packing.positions, box, range(1, 11), np.arange(len(pos)), mark_seed=mark_seed
    )
    np.testing.assert_array_equal(res.classes, 1)
    np.testing.assert_allclose(res.H, 0.0, atol=1e-12)
    np.testing.assert_array_equal(res.m_eff, len(pos))


def test_index_tie_breaking_alone_would_split_a_crystal():
    # Guard for the test above: with geometric ties ignored (huge tie_tol) the row index
    # decides, and a relabelled FCC crystal then shows many classes.
    pos, box = lattice("fcc")
    perm = np.random.default_rng(5).permutation(len(pos))
    packing = Packing(pos[perm], np.full(len(pos), 0.3), np.zeros(3), box)
    pairs, _ = voronoi_network(packing, min_face_area=0.0)
    order = sh.grow_clusters(pairs, packing.positions, box, np.arange(len(pos)), 8, tie_tol=1e6)
    rows = sh.cluster_bitrows(order, pairs, len(pos))
    _, nc = sh.classify_clusters(rows, order >= 0, [8], mark_seed=False)
    assert nc[0] > 1


def test_exact_class_distribution_of_components():
    # k1 paths P3 and k2 triangles K3 (disjoint, far apart): clusters of 3 are whole
    # components, so p = (k1, k2) / (k1 + k2) exactly; clusters of 2 are always an edge.
    k1, k2 = 5, 3
    pairs, pos = [], []
    for c in range(k1 + k2):
        base = 3 * c
        pos += [[10.0 * c, 0, 0], [10.0 * c + 1, 0, 0], [10.0 * c + 0.5, 0.8, 0]]
        pairs += [(base, base + 1), (base + 1, base + 2)] + ([(base, base + 2)] if c >= k1 else [])
    pos, pairs = np.array(pos), np.array(pairs)
    box = np.array([10.0 * (k1 + k2), 50.0, 50.0])
    seeds = np.arange(len(pos))
    res = shannon(pairs, pos, box, [1, 2, 3, 4], seeds, bias_correction="none")
    p = np.array([k1, k2]) / (k1 + k2)
    np.testing.assert_array_equal(res.classes, [1, 1, 2, 0])
    np.testing.assert_allclose(res.H[:3], [0.0, 0.0, -(p * np.log(p)).sum()], atol=1e-12)
    assert res.m_eff[3] == 0 and math.isnan(res.H[3])  # no cluster of 4 exists
    # Rooted: P3 seen from its centre (k1 seeds), from an end (2 k1), K3 (3 k2).
    rooted = shannon(pairs, pos, box, [3], seeds, mark_seed=True, bias_correction="none")
    q = np.array([k1, 2 * k1, 3 * k2]) / (3 * (k1 + k2))
    assert rooted.classes[0] == 3
    assert rooted.H[0] == pytest.approx(-(q * np.log(q)).sum(), abs=1e-12)


def test_entropy_invariant_under_particle_relabelling():
    pairs, pos, box = random_network(200, seed=6)
    res = shannon(pairs, pos, box, range(1, 9), np.arange(200))
    perm = np.random.default_rng(7).permutation(200)
    inv = np.argsort(perm)  # new row k holds old particle perm[k]
    res2 = shannon(inv[pairs], pos[perm], box, range(1, 9), np.arange(200))
    np.testing.assert_array_equal(res.classes, res2.classes)
    np.testing.assert_allclose(res.H, res2.H, rtol=1e-12)
    assert res.classes[-1] > 10  # a disordered network: many classes at n = 8


def sc_lattice(cells=6):
    """Simple cubic lattice (a = 1) and its 6-neighbour graph."""
    g = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), -1).reshape(-1, 3)
    idx = lambda v: (v[:, 0] % cells) * cells * cells + (v[:, 1] % cells) * cells + v[:, 2] % cells  # noqa: E731
    pairs = np.concatenate([np.stack([idx(g), idx(g + e)], 1) for e in np.eye(3, dtype=int)])
    return g.astype(float), np.full(3, float(cells)), pairs


def test_random_point_rule_on_a_lattice_has_the_known_classes():
    # Simple cubic lattice: for a point in the cell of site s, the 2nd and 3rd nearest sites
    # are always neighbours of s (n = 2: an edge, n = 3: a path), and the 4th is a third
    # neighbour or the site closing a square: n = 4 has exactly the star K_1,3 and the
    # cycle C_4 (derivation in the test text of docs/shannon_convergence.md).
    pos, box, pairs = sc_lattice()
    census = census_random(pairs, pos, box, range(1, 6), 20000, np.random.default_rng(3))
    np.testing.assert_array_equal(census.n_classes[:4], [1, 1, 1, 2])
    tree = sh._periodic_tree(pos, box)
    order = sh.nearest_clusters(tree, np.random.default_rng(4).random((3000, 3)) * box, 4)
    rows = sh.cluster_bitrows(order, pairs, len(pos))
    keys = {sh._key_from_rows(4, r.tolist(), False) for r in rows}
    star = sh.canonical_key(4, [(0, 1), (0, 2), (0, 3)], mark_seed=False)
    square = sh.canonical_key(4, [(0, 1), (1, 2), (2, 3), (3, 0)], mark_seed=False)
    assert keys == {star, square}
    # Every point is an independent draw: the classes of m points are a multinomial sample,
    # and the random rule on the lattice has H > 0 where the deterministic one has 0.
    res = from_census(census, bias_correction="none")
    assert res.H[3] > 0.1
    det = shannon(pairs, pos, box, range(1, 6), np.arange(len(pos)))
    np.testing.assert_array_equal(det.classes, 1)


def test_classes_match_exact_enumeration_on_a_random_regular_graph():
    # Every connected induced subgraph of size n of a random 3-regular graph, enumerated
    # exactly, classed by brute force over permutations and by the registry (colour
    # refinement where it is discrete, nauty elsewhere): the same partition.
    import networkx as nx

    g = nx.random_regular_graph(3, 20, seed=5)
    pairs = np.array(list(g.edges()))
    edge_keys = sh._edge_keys(pairs, 20)
    for n in (3, 4, 5, 6):
        subsets = set()
        for nodes in itertools.combinations(range(20), n):
            if nx.is_connected(g.subgraph(nodes)):
                subsets.add(nodes)
        members = np.array(sorted(subsets))
        rows = sh._bitrows(members, edge_keys, 20)
        reg = sh.ClassRegistry(n, False)
        ids = reg.classify(rows)
        brute = []
        for sub in members:
            edges = [(a, b) for a in range(n) for b in range(a) if g.has_edge(sub[a], sub[b])]
            brute.append(brute_canonical(n, edges))
        assert reg.n_classes == len(set(brute))
        assert len(set(zip(ids.tolist(), brute, strict=True))) == len(set(brute))
        # Class counts (the census of this network) agree class by class.
        by_brute = sorted(np.unique(np.array([hash(b) for b in brute]), return_counts=True)[1])
        assert by_brute == sorted(np.bincount(ids).tolist())


@pytest.mark.parametrize("mark_seed", [False, True])
def test_refinement_forms_agree_with_nauty(mark_seed):
    pairs, pos, box = random_network(300, seed=14)
    tree = sh._periodic_tree(pos, box)
    order = sh.nearest_clusters(tree, np.random.default_rng(15).random((4000, 3)) * box, 9)
    paths = []
    for n in (5, 7, 9):
        members = sh._set_labelling(order[:, :n], mark_seed)
        rows = sh.cluster_bitrows(members, pairs, len(pos))
        ids = sh.ClassRegistry(n, mark_seed).classify(rows)
        nauty = [sh._key_from_rows(n, r.tolist(), mark_seed) for r in rows]
        paths.append(sh.refinement_forms(rows, mark_seed)[0])
        assert len(set(ids.tolist())) == len(set(nauty))
        assert len(set(zip(ids.tolist(), nauty, strict=True))) == len(set(nauty))
    ok = np.concatenate(paths)
    assert ok.any() and not ok.all()  # both the refinement and the nauty path are exercised


def test_random_point_snapshots_are_prefixes():
    pairs, pos, box = random_network(200, seed=16)
    snaps = census_random(
        pairs, pos, box, range(1, 7), 3000, np.random.default_rng(1), chunk=700, snapshots=[1000]
    )
    alone = census_random(pairs, pos, box, range(1, 7), 1000, np.random.default_rng(1))
    assert [c.m for c in snaps] == [1000, 3000]
    for a, b in zip(snaps[0].counts, alone.counts, strict=True):
        assert sorted(a.tolist()) == sorted(b.tolist())
    np.testing.assert_array_equal(snaps[0].m_eff, alone.m_eff)
    assert np.all(snaps[1].m_eff >= snaps[0].m_eff)


def test_entropy_density_is_intensive_on_a_jittered_lattice():
    # The same jittered FCC crystal at two box sizes (N = 256 and 864): the random-point
    # rule samples the same local structure, so s (fixed n) agrees within its error.
    out = []
    for cells in (4, 6):
        pos, box = lattice("fcc", cells=cells)
        pos = pos + 0.06 * np.random.default_rng(cells).standard_normal(pos.shape)
        packing = Packing(pos % box, np.full(len(pos), 0.3), np.zeros(3), box)
        pairs, _ = voronoi_network(packing, min_face_area=0.0)
        res = shannon(
            pairs,
            packing.positions,
            box,
            range(1, 8),
            rule="random_point",
            m=40_000,
            rng=np.random.default_rng(cells + 10),
            window_start=3,
            s_estimator="fixed",
            s_n=6,
        )
        assert np.isfinite(res.s) and res.s > 0.1 and res.s_err > 0
        out.append(res)
    a, b = out
    assert abs(a.s - b.s) < 3 * np.hypot(a.s_err, b.s_err)
    assert abs(a.s - b.s) < 0.1 * b.s


# --------------------------------------------------------------------------- sampling
def test_draw_seeds_with_and_without_replacement():
    seeds, w = sh.draw_seeds(100, 40, np.random.default_rng(0))
    assert len(np.unique(seeds)) == 40 and np.all(w == 1)
    seeds, w = sh.draw_seeds(100, 5000, np.random.default_rng(0))
    assert w.sum() == 5000 and len(seeds) <= 100 and len(np.unique(seeds)) == len(seeds)
    again = sh.draw_seeds(100, 5000, np.random.default_rng(0))
    np.testing.assert_array_equal(seeds, again[0])


def test_repeated_seeds_add_no_information():
    pairs, pos, box = random_network(150, seed=8)
    seeds, w = sh.draw_seeds(150, 100_000, np.random.default_rng(1))
    assert len(seeds) == 150  # m >> N ln N: a census
    census = shannon(pairs, pos, box, range(1, 8), np.arange(150))
    res = shannon(pairs, pos, box, range(1, 8), seeds, w)
    np.testing.assert_allclose(res.H, census.H)
    assert res.m == 100_000 and np.all(res.m_eff == 150)
    # The paper's f_i / m plug-in differs from the census only by multinomial noise.
    np.testing.assert_allclose(res.H_plugin_m, census.H_plugin, atol=0.05)


# --------------------------------------------------------------------------- estimators
def test_estimator_formulas():
    counts = np.array([5, 5, 5, 5])
    assert sh.entropy_plugin(counts) == pytest.approx(np.log(4))
    assert sh.entropy_miller_madow(counts) == pytest.approx(np.log(4) + 3 / 40)
    assert sh.entropy_plugin([7, 0, 0]) == 0.0
    # Grassberger: H = ln M - G(M) for one class, G_1 = -gamma - ln 2, G_2 = 2 - gamma - ln 2
    # (Grassberger 2003), and G_n -> ln n for large n (correction O(1/M) per class).
    gamma = 0.5772156649015329
    assert sh.entropy_grassberger([1]) == pytest.approx(gamma + np.log(2))
    assert sh.entropy_grassberger([2]) == pytest.approx(2 * np.log(2) + gamma - 2)
    big = np.array([4000, 3001, 2000, 1001])
    assert abs(sh.entropy_grassberger(big) - sh.entropy_plugin(big)) < 1e-3
    with pytest.raises(ValueError, match="bias correction"):
        sh.entropy(counts, "jackknife")


@pytest.mark.parametrize("method", ["miller_madow", "grassberger"])
def test_bias_correction_moves_estimate_toward_exact(method):
    rng = np.random.default_rng(11)
    p = 1.0 / np.arange(1, 201) ** 1.1
    p /= p.sum()
    exact = -(p * np.log(p)).sum()
    plug, corr = [], []
    for _ in range(300):
        counts = rng.multinomial(400, p)
        plug.append(sh.entropy_plugin(counts))
        corr.append(sh.entropy(counts, method))
    bias_plug = np.mean(plug) - exact
    bias_corr = np.mean(corr) - exact
    assert bias_plug < 0
    assert abs(bias_corr) < 0.5 * abs(bias_plug)


def test_bias_correction_on_sampled_clusters():
    # Subsample seeds of a network whose census is known; the corrected mean is closer.
    pairs, pos, box = random_network(400, seed=12)
    n = 6
    census = shannon(pairs, pos, box, [n], np.arange(400), bias_correction="none")
    exact = census.H[0]
    rng = np.random.default_rng(13)
    plug, mm, cs = [], [], []
    for _ in range(60):
        # m << N: the census is the population; draw with replacement (independent samples).
        seeds, w = np.unique(rng.integers(0, 400, 60), return_counts=True)
        counts = census_det(pairs, pos, box, [n], seeds, w).counts_m[0]
        plug.append(sh.entropy_plugin(counts))
        mm.append(sh.entropy_miller_madow(counts))
        cs.append(sh.entropy_chao_shen(counts))
    assert abs(np.mean(mm) - exact) < abs(np.mean(plug) - exact)
    assert abs(np.mean(cs) - exact) < abs(np.mean(plug) - exact)


def test_chao_shen_on_an_undersampled_multinomial():
    # 5000 classes with a Zipf law, 2000 draws: most classes unseen, most seen ones singletons.
    rng = np.random.default_rng(31)
    p = 1.0 / np.arange(1, 5001) ** 0.8
    p /= p.sum()
    exact = -(p * np.log(p)).sum()
    est = {k: [] for k in ("none", "miller_madow", "grassberger", "chao_shen")}
    for _ in range(40):
        counts = rng.multinomial(2000, p)
        for k in est:
            est[k].append(sh.entropy(counts, k))
    bias = {k: np.mean(v) - exact for k, v in est.items()}
    assert bias["none"] < -0.5  # the plug-in is far off in this regime
    # Measured: plug-in -0.88, Miller-Madow -0.60, Chao-Shen -0.34, Grassberger -0.31 nats.
    assert abs(bias["chao_shen"]) < 0.5 * abs(bias["none"])
    assert abs(bias["chao_shen"]) < abs(bias["miller_madow"])
    # Formula check: all singletons (coverage -> 1/M) and a fully covered sample.
    assert sh.entropy_chao_shen([50] * 4) == pytest.approx(np.log(4), abs=1e-9)
    assert sh.entropy_chao_shen([1, 1, 1]) > np.log(3)


def test_window_and_entropy_density():
    n = np.arange(1, 11)
    H = 1.1 * n - 2.0
    classes = np.full(10, 5)
    lo, hi, reason = sh.entropy_window(n, H, classes, 1000, 4, 2.0, 0.1)
    # ln 1000 - 2 = 4.91: H(6) = 4.6 passes, H(7) = 5.7 fails.
    assert (lo, hi, reason) == (4, 6, "")
    assert sh.entropy_density(n, H, lo, hi, "last") == pytest.approx(1.1)
    assert sh.entropy_density(n, H, lo, hi, "fit") == pytest.approx(1.1)
    reps = np.stack([H, 2 * H], axis=1)
    np.testing.assert_allclose(sh.entropy_density(n, reps, lo, hi, "last"), [1.1, 2.2])
    # Class-fraction criterion cuts the window too.
    lo2, hi2, _ = sh.entropy_window(n, H, np.arange(10) * 20, 1000, 4, 2.0, 0.1)
    assert (lo2, hi2) == (4, 6)
    lo3, hi3, _ = sh.entropy_window(n, H, np.arange(1, 11) * 20, 1000, 4, 2.0, 0.1)
    assert (lo3, hi3) == (4, 5)
    # No window: NaN and a reason.
    lo, hi, reason = sh.entropy_window(n, H, classes, 50, 4, 2.0, 0.1)
    assert lo is None and "fails" in reason
    assert math.isnan(sh.entropy_density(n, H, lo, hi))
    lo, hi, reason = sh.entropy_window(n, H, classes, np.exp(3.0 + 2.0), 4, 2.0, 0.1)
    assert lo is None and "need two sizes" in reason


def test_jackknife_errors_and_window_on_random_network():
    pairs, pos, box = random_network(300, seed=9)
    res = shannon(
        pairs,
        pos,
        box,
        range(1, 10),
        np.arange(300),
        blocks_per_side=3,
        window_start=3,
        ceiling_margin=1.5,
        max_class_fraction=0.2,
    )
    assert res.H_err[0] == 0 and np.all(res.H_err[2:] > 0)
    assert res.n_lo == 3 and res.n_hi >= 4
    assert np.isfinite(res.s) and res.s > 0 and res.s_err > 0
    assert np.all(res.H_plugin <= res.ceiling + 1e-12)
    np.testing.assert_allclose(res.dH[1:], np.diff(res.H))
    assert np.all(res.dH_err[2:] > 0)


def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="pair indices"):
        sh.grow_clusters(np.array([[0, 5]]), np.zeros((3, 3)), np.ones(3), [0], 2)
    with pytest.raises(ValueError, match="distinct"):
        census_det(np.array([[0, 1]]), np.eye(3), np.ones(3) * 5, [2], [0, 0])
    with pytest.raises(ValueError, match="rule"):
        shannon(np.array([[0, 1]]), np.eye(3), np.ones(3) * 5, [2], rule="eden")
    with pytest.raises(ValueError, match="s estimator"):
        sh.entropy_density([1, 2], [0.0, 1.0], 1, 2, "median")


# --------------------------------------------------------------------------- step
def write_packing(folder, positions, box, mu=0.0, radius=0.45):
    folder.mkdir(parents=True)
    n = len(positions)
    lines = ["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", str(n), "ITEM: BOX BOUNDS pp pp pp"]
    lines += [f"0 {L}" for L in box]
    lines.append("ITEM: ATOMS id x y z radius ix iy iz")
    lines += [f"{k + 1} {x} {y} {z} {radius} 0 0 0" for k, (x, y, z) in enumerate(positions)]
    (folder / "final.dump").write_text("\n".join(lines) + "\n")
    contacts = ["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ENTRIES", "0", "ITEM: BOX BOUNDS pp pp pp"]
    contacts += [f"0 {L}" for L in box] + ["ITEM: ENTRIES id1 id2 fn ft"]
    (folder / "contacts.dump").write_text("\n".join(contacts) + "\n")
    summary = dict(mu=mu, Gamma=1e-3, phi_i=0.4, N=n, seed=1, phi=0.6, Z=6.0)
    (folder / "summary.json").write_text(json.dumps(summary))


def shannon_config(**overrides) -> dict:
    """The `shannon` section with the schema's defaults filled in (as the workflow gets it)."""
    import jsonschema

    from analysis.campaign import _with_defaults, load_schema

    section = dict(overrides)
    schema = load_schema()["properties"]["shannon"]
    _with_defaults(jsonschema.Draft202012Validator)(schema).validate(section)
    return section


#: Small, fast settings of the step tests (a few thousand clusters, n <= 8).
STEP_PARAMS = dict(
    n_max=8,
    m=5000,
    m_systematics=3000,
    min_face_area=[0.0, 0.1],
    window_n_min=3,
    s_n=6,
    s_estimator="fixed",
    s_window=[5, 7],
    limit_n_min=4,
    ceiling_margin=1.0,
    max_class_fraction=0.3,
)


def packing_paths(folder):
    return dict(
        dump=folder / "final.dump",
        contacts=folder / "contacts.dump",
        summary=folder / "summary.json",
    )


def test_shannon_steps_end_to_end(tmp_path):
    from analysis.shannon import readings
    from analysis.steps.shannon import shannon, shannon_figure, shannon_tables

    cfg = shannon_config(**STEP_PARAMS)
    names = [r["name"] for r in readings(cfg)]
    assert names == [
        "random_point/voronoi/cut0",
        "random_point/voronoi/cut0.1",
        "random_point/contact",
        "grown/voronoi/cut0",
        "deterministic/voronoi/cut0",
        "grown/contact",
    ]
    rng = np.random.default_rng(21)
    pos, box = lattice("fcc", cells=5)
    h_paths, e_paths = [], []
    for k, mu in enumerate([0.0, 0.5]):
        folder = tmp_path / "packings" / f"mu{mu}"
        write_packing(folder, pos + 0.05 * rng.standard_normal(pos.shape), box, mu=mu)
        h_paths.append(tmp_path / "shannon" / f"mu{mu}" / "H.csv")
        e_paths.append(tmp_path / "shannon" / f"mu{mu}" / "entropy.csv")
        shannon(**packing_paths(folder), H=h_paths[k], entropy=e_paths[k], config=cfg)
    out = tmp_path / "tables"
    shannon_tables(
        h_paths,
        e_paths,
        out / "shannon.csv",
        out / "shannon_entropy.csv",
        out / "shannon_thresholds.csv",
        out / "shannon_readings.csv",
        config=cfg,
    )
    H = pd.read_csv(out / "shannon.csv")
    E_all = pd.read_csv(out / "shannon_entropy.csv")
    T = pd.read_csv(out / "shannon_thresholds.csv")
    R = pd.read_csv(out / "shannon_readings.csv")
    # shannon_entropy.csv: the primary row of each packing first, then one row per other
    # cluster rule and network (not the face cuts), flagged by `primary`.
    assert list(E_all["primary"]) == [True, True] + [False] * 8
    assert set(E_all[~E_all["primary"]]["factor"]) == {"network", "rule", "rule_network"}
    for col in ["s_lo", "s_hi", "s_sys_lo", "s_sys_hi", "converged", "dH_slope", "s_window"]:
        assert col in E_all.columns
    assert set(E_all[E_all["rule"] == "grown"]["boundary"]) == {"grains"}
    E = E_all[E_all["primary"]]
    # shannon_readings.csv: H(n) of every reading (6 readings x 8 sizes x 2 packings)
    assert len(R) == 2 * 6 * 8 and set(R["rule"]) == {"random_point", "grown", "deterministic"}
    for col in ["mu", "Gamma", "phi_i", "N", "seed", "n", "m", "classes", "H", "H_err", "dH"]:
        assert col in H.columns
    for col in ["mu", "Gamma", "phi_i", "N", "seed", "phi", "Z", "s", "s_err", "s_sys"]:
        assert col in E.columns
    assert len(H) == 2 * 8 and len(E) == 2 and len(T) == 2 * 6
    assert set(H["m"]) == {5000} and np.all(H["m_eff"] <= 5000)
    assert np.all(H["H"] <= H["ln_m_eff"] + 0.1)
    # s is the increment at s_n; s_sys the largest deviation of the other readings of the
    # sys_factors (default: the face cut only; the other network and rules are rows of
    # their own).
    assert list(T[T["mu"] == 0.0]["factor"].fillna("")) == [
        "", "face_cut", "network", "rule", "rule", "rule_network"
    ]  # fmt: skip
    assert list(T[T["mu"] == 0.0]["in_s_sys"]) == [False, True, False, False, False, False]
    for _, row in E.iterrows():
        h = H[H["mu"] == row["mu"]].set_index("n")["H"]
        assert row["s"] == pytest.approx(h[6] - h[5])
        alt = T[(T["mu"] == row["mu"]) & T["in_s_sys"].astype(bool)]["s"].dropna()
        assert row["s_sys"] == pytest.approx(np.max(np.abs(alt - row["s"])))
    # Step outputs are deterministic.
    again = tmp_path / "again.csv"
    folder = tmp_path / "packings" / "mu0.0"
    shannon(**packing_paths(folder), H=again, entropy=tmp_path / "again_e.csv", config=cfg)
    pd.testing.assert_frame_equal(pd.read_csv(again), pd.read_csv(h_paths[0]))
    shannon_figure(out / "shannon.csv", out / "shannon_entropy.csv", tmp_path / "fig.png")
    assert (tmp_path / "fig.png").stat().st_size > 1000


def test_cross_key_rules_of_the_shannon_section():
    from analysis.campaign import _rule_shannon_n_window

    def errors(**kw):
        return _rule_shannon_n_window({"shannon": shannon_config(**kw), "sweep": {"N": 3000}})

    assert errors() == []
    assert "n_min < n_max" in errors(n_min=5, n_max=5)[0]
    assert any("window_n_min" in e for e in errors(window_n_min=12))
    assert any("shannon.s_n" in e for e in errors(s_n=13))
    assert any("shannon.s_n" in e for e in errors(s_n=4))
    assert any("shannon.s_window" in e for e in errors(s_window=[8, 13]))
    assert any("shannon.s_window" in e for e in errors(s_window=[4, 6]))
    assert any("shannon.s_window" in e for e in errors(s_window=[9, 8]))


def test_shannon_step_on_the_tiny_real_packing(tmp_path):
    from pathlib import Path

    from analysis.steps.shannon import shannon

    folder = Path(__file__).parents[1] / "data" / "packing_tiny"
    cfg = shannon_config(n_max=10, m=40_000, m_systematics=20_000, s_window=[6, 8],
                         limit_n_min=5)  # fmt: skip
    shannon(**packing_paths(folder), H=tmp_path / "H.csv", entropy=tmp_path / "e.csv", config=cfg)
    H = pd.read_csv(tmp_path / "H.csv")
    E = pd.read_csv(tmp_path / "e.csv")
    assert list(E["reading"]) == [
        "random_point/voronoi/cut0",
        "random_point/voronoi/cut0.02",
        "random_point/contact",
        "grown/voronoi/cut0",
        "deterministic/voronoi/cut0",
        "grown/contact",
    ]
    # Random points and grown clusters: m >> N distinct clusters; deterministic: <= N = 250.
    prim = H[H["primary"]].set_index("n")
    assert prim.loc[9, "m_eff"] > 10 * 250
    grown = H[H["reading"] == "grown/voronoi/cut0"].set_index("n")
    assert grown.loc[8, "m_eff"] > 10 * 250
    assert H[H["rule"] == "deterministic"]["m_eff"].max() == 250
    # Grown clusters on the contact network skip the rattlers (isolated grains).
    gc = H[H["reading"] == "grown/contact"].set_index("n")
    assert gc.loc[2, "n_samples"] < gc.loc[1, "n_samples"] == 20_000
    # The cut only removes edges; the contact network is the sparse one.
    deg = E.set_index("reading")["mean_degree"]
    assert deg.iloc[0] > deg.iloc[1] > 10 > 4 < deg.iloc[2] < 8
    row = E.iloc[0]
    dH = prim["dH"]
    assert row["s_window"] == "6-8" and row["s"] == pytest.approx(dH.loc[6:8].mean())
    assert 0.3 < row["s"] < 3 and row["s_err"] > 0 and row["s_sys"] > 0
    assert row["s_lo"] <= row["s"] <= row["s_hi"]
    assert row["s_sys_lo"] == pytest.approx(row["s"] - row["s_lo"])
    assert row["s_sys_hi"] == pytest.approx(row["s_hi"] - row["s"])
    wins = [dH.loc[a:b].mean() for a in range(5, 11) for b in range(a + 1, int(row["n_hi"]) + 1)]
    assert row["s_lo"] == pytest.approx(min(wins)) and row["s_hi"] == pytest.approx(max(wins))
    # s_sys: the face cut only (default sys_factors)
    assert row["s_sys"] == pytest.approx(abs(E["s"].iloc[1] - row["s"]))
    g = E.set_index("reading").loc["grown/voronoi/cut0"]
    assert np.isfinite(g["s"]) and g["boundary"] == "grains" and g["s_err"] > 0
    # With the network among sys_factors the contact reading enters s_sys too.
    cfg_all = shannon_config(**{**cfg, "sys_factors": ["face_cut", "network"]})
    shannon(**packing_paths(folder), H=tmp_path / "H2.csv", entropy=tmp_path / "e2.csv",
            config=cfg_all)  # fmt: skip
    E2 = pd.read_csv(tmp_path / "e2.csv")
    pd.testing.assert_series_equal(E2["s"], E["s"])
    assert E2["s_sys"].iloc[0] == pytest.approx(np.max(np.abs(E["s"].iloc[1:3] - row["s"])))
    win = H[H["primary"] & H["in_window"]]
    assert np.all(win["H_plugin"] <= win["ln_m_eff"] - 2.0)


# --------------------------------------------------------------------------- grown clusters
def exact_growth(pairs, n_points, n, boundary):
    """Exact distribution {frozenset: Fraction} of the grown clusters of size n.

    The rule, plainly: a uniform start grain; each step adds a grain uniform over the
    boundary grains (``grains``) or the far end of a uniform boundary edge (``edges``).
    The next step depends on the set only, so the states are sets.
    """
    from fractions import Fraction

    nbrs = {i: set() for i in range(n_points)}
    for i, j in pairs:
        nbrs[int(i)].add(int(j))
        nbrs[int(j)].add(int(i))
    dist = {frozenset([i]): Fraction(1, n_points) for i in range(n_points)}
    for _ in range(n - 1):
        nxt = {}
        for c, p in dist.items():
            ends = [j for i in c for j in nbrs[i] if j not in c]  # one per boundary edge
            if boundary == "grains":
                ends = sorted(set(ends))
            for j in ends:
                key = c | {j}
                nxt[key] = nxt.get(key, 0) + p / len(ends)
        dist = nxt
    return dist


def grown_sets(pairs, n_points, n, m, boundary, seed=0):
    from analysis.graph import csr_graph, neighbour_table

    table, degree = neighbour_table(csr_graph(pairs, n_points))
    rng = np.random.default_rng(seed)
    order = sh.random_growth(table, degree, rng.integers(0, n_points, m), n, rng, boundary)
    return order


def assert_frequencies(order, exact, m):
    """Sampled set frequencies against exact probabilities, within 5 binomial sigmas."""
    from collections import Counter

    got = Counter(frozenset(r.tolist()) for r in order)
    assert set(got) <= set(exact)
    for c, p in exact.items():
        p = float(p)
        assert abs(got[c] / m - p) <= 5 * math.sqrt(p * (1 - p) / m) + 1e-12, (c, got[c] / m, p)


def test_grown_rule_on_the_paw_graph_by_hand():
    # The paw: triangle 0-1-2 and a tail 2-3. Hand count of P(cluster {0, 1, 2}) at n = 3
    # (start uniform, 1/4 each):
    # grains: from 0 -> {0,1} (1/2) -> 2 surely; {0,2} (1/2) -> 1 or 3 (1/2): 3/4.
    #         same from 1; from 2 -> {2,0}, {2,1}, {2,3} (1/3 each) -> 1/2, 1/2, 0: 1/3;
    #         from 3: 0.  Total (3/4 + 3/4 + 1/3) / 4 = 11/24.
    # edges:  from {0,2} the boundary edges are 0-1, 2-1, 2-3, so 1 is added with 2/3:
    #         from 0: 1/2 + 1/2 * 2/3 = 5/6 (same from 1); from 2: (2/3 + 2/3 + 0) / 3 =
    #         4/9; from 3: 0.  Total (5/6 + 5/6 + 4/9) / 4 = 19/36.
    from fractions import Fraction

    pairs = np.array([[0, 1], [1, 2], [0, 2], [2, 3]])
    m = 200_000
    for boundary, p_tri in (("grains", Fraction(11, 24)), ("edges", Fraction(19, 36))):
        exact = exact_growth(pairs, 4, 3, boundary)
        assert exact[frozenset({0, 1, 2})] == p_tri
        assert sum(exact.values()) == 1
        assert_frequencies(grown_sets(pairs, 4, 3, m, boundary), exact, m)
    # The star K_1,3 (centre 0): every pair {0, leaf} has 1/3 at n = 2 under both rules.
    star = np.array([[0, 1], [0, 2], [0, 3]])
    order = grown_sets(star, 4, 2, m, "grains", seed=1)
    assert_frequencies(order, {frozenset({0, k}): Fraction(1, 3) for k in (1, 2, 3)}, m)


@pytest.mark.parametrize("boundary", ["grains", "edges"])
def test_grown_rule_matches_exact_enumeration_on_a_random_graph(boundary):
    # A random graph of 9 vertices with hubs and leaves (multiplicities c of 1..3 links into
    # a cluster occur): the sampler's set frequencies at n = 4 against the exact
    # distribution of the rule.
    import networkx as nx

    g = nx.gnm_random_graph(9, 16, seed=3)
    assert nx.is_connected(g)
    pairs = np.array(list(g.edges()))
    m = 100_000
    exact = exact_growth(pairs, 9, 4, boundary)
    order = grown_sets(pairs, 9, 4, m, boundary, seed=2)
    assert_frequencies(order, exact, m)
    # the two rules are different measures on this graph
    other = exact_growth(pairs, 9, 4, "edges" if boundary == "grains" else "grains")
    assert max(abs(float(exact[c] - other.get(c, 0))) for c in exact) > 0.01


def test_grown_clusters_are_connected_prefixes_and_stop_at_their_component():
    pairs, pos, box = random_network(300, seed=4)
    order = grown_sets(pairs, 300, 10, 2000, "grains", seed=5)
    adj = {tuple(sorted(e)) for e in sh.as_simple_pairs(pairs, 300).tolist()}
    for row in order[:200]:
        assert len(set(row.tolist())) == 10
        for k in range(1, 10):  # each new grain touches the cluster before it
            assert any(tuple(sorted((int(row[k]), int(b)))) in adj for b in row[:k])
    # Two components (a triangle and an edge): growth stops at the component's size.
    small = np.array([[0, 1], [1, 2], [0, 2], [3, 4]])
    order = grown_sets(small, 5, 4, 500, "grains", seed=6)
    from_edge = np.isin(order[:, 0], [3, 4])
    assert np.all(order[from_edge, 2:] == -1) and np.all(order[~from_edge, 3] == -1)
    assert np.all(order[~from_edge, 2] >= 0)


def test_grown_census_of_the_six_connected_graphs_on_4_vertices():
    # Six components, the six connected graphs on 4 vertices (path, star, cycle, paw,
    # diamond, K4): a grown cluster of 4 is its whole component, so n = 4 has exactly 6
    # classes with p = 1/6 each (the start grain is uniform, every component has 4):
    # H(4) = ln 6. No cluster of 5 exists.
    shapes = [
        [(0, 1), (1, 2), (2, 3)],
        [(0, 1), (0, 2), (0, 3)],
        [(0, 1), (1, 2), (2, 3), (3, 0)],
        [(0, 1), (1, 2), (0, 2), (2, 3)],
        [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2)],
        list(itertools.combinations(range(4), 2)),
    ]
    pairs = np.array([(4 * c + a, 4 * c + b) for c, sh_ in enumerate(shapes) for a, b in sh_])
    pos = np.array([[10.0 * c + k, 0.0, 0.0] for c in range(6) for k in range(4)])
    box = np.array([60.0, 10.0, 10.0])
    census = sh.census_grown(pairs, pos, box, [2, 3, 4, 5], 60_000, np.random.default_rng(8),
                             **GROW)  # fmt: skip
    assert census.n_classes[2] == 6 and census.n_samples[3] == 0
    np.testing.assert_allclose(census.counts[2] / census.n_samples[2], 1 / 6, atol=0.01)
    res = from_census(census, bias_correction="none")
    assert res.H[2] == pytest.approx(math.log(6), abs=2e-3)
    # n = 3: the induced graphs are paths and triangles; the exact probability of a
    # triangle follows from the rule's enumeration on the union.
    exact = exact_growth(pairs, 24, 3, "grains")
    edges = {tuple(sorted(x)) for x in pairs.tolist()}
    p_tri = sum(
        float(p)
        for c, p in exact.items()
        if sum(e in edges for e in itertools.combinations(sorted(c), 2)) == 3
    )
    assert census.n_classes[1] == 2
    tri = np.min(census.counts[1]) if p_tri < 0.5 else np.max(census.counts[1])
    assert tri / census.n_samples[1] == pytest.approx(p_tri, abs=0.01)


def test_grown_rule_on_the_simple_cubic_lattice():
    # The 6-neighbour graph of a simple cubic crystal: no triangles, so clusters of 2 and 3
    # are one class each (an edge, a path: H = 0 exactly), and clusters of 4 are the path
    # P4, the star K_1,3 or the square C4: 3 classes, with the probabilities of the exact
    # enumeration of the rule (the lattice is vertex-transitive).
    pos, box, pairs = sc_lattice(5)
    census = sh.census_grown(pairs, pos, box, [1, 2, 3, 4], 60_000, np.random.default_rng(9),
                             **GROW)  # fmt: skip
    np.testing.assert_array_equal(census.n_classes, [1, 1, 1, 3])
    res = from_census(census, bias_correction="none")
    np.testing.assert_allclose(res.H[:3], 0.0, atol=1e-12)
    exact = exact_growth(pairs, len(pos), 4, "grains")
    edges = {tuple(sorted(e)) for e in sh.as_simple_pairs(pairs, len(pos)).tolist()}
    p_shape: dict = {}
    for c, p in exact.items():
        deg = sorted(sum(tuple(sorted((a, b))) in edges for b in c if b != a) for a in c)
        p_shape[tuple(deg)] = p_shape.get(tuple(deg), 0) + float(p)
    assert set(p_shape) == {(1, 1, 2, 2), (1, 1, 1, 3), (2, 2, 2, 2)}
    p = np.array(list(p_shape.values()))
    assert res.H[3] == pytest.approx(-(p * np.log(p)).sum(), abs=0.01)
    assert sorted(census.counts[3] / census.n_samples[3]) == pytest.approx(sorted(p), abs=0.01)


def poisson_points(n_points, seed):
    rng = np.random.default_rng(seed)
    box = np.full(3, (n_points / 0.6) ** (1 / 3))
    pos = rng.random((n_points, 3)) * box
    pairs, _ = voronoi_network(Packing(pos, np.full(n_points, 0.3), np.zeros(3), box), 0.0)
    return pairs, pos, box


@pytest.mark.parametrize("rule", ["grown", "random_point"])
def test_poisson_point_process_entropy_grows_and_is_intensive(rule):
    # A Poisson point process: no order, so H(n) grows at every n, and its increments do
    # not depend on the size of the box (N = 400 against 1600, same m) within errors.
    kw = dict(rule=rule, m=30_000, **GROW, **{**EST, "s_estimator": "plateau", "s_window": (4, 5)})
    out = []
    for n_points, seed in ((400, 11), (1600, 12)):
        pairs, pos, box = poisson_points(n_points, seed)
        res = sh.shannon_entropy(pairs, pos, box, range(1, 7), rng=np.random.default_rng(seed),
                                 **kw)  # fmt: skip
        assert np.all(np.diff(res.H[1:]) > 0.1)  # H grows with n beyond n = 2
        out.append(res)
    a, b = out
    for n in (4, 5):
        assert abs(a.dH[n - 1] - b.dH[n - 1]) < 4 * math.hypot(a.dH_err[n - 1], b.dH_err[n - 1])
    assert np.isfinite(a.s) and abs(a.s - b.s) < 4 * math.hypot(a.s_err, b.s_err)


def test_plateau_windows_trend_and_convergence():
    n = np.arange(1, 13)
    # H = 1.3 n exactly: every plateau is 1.3, the increments are flat (converged).
    flat = 1.3 * n
    wins = sh.plateau_windows(n, flat, 4, 12, 7, 3)
    assert len(wins) == 10 and all(v == pytest.approx(1.3) for _, _, v in wins)
    assert sh.increment_trend(n, flat, 12, 3) == pytest.approx(0.0, abs=1e-12)
    # increments rising by 0.1 per n: dH(n) = 0.1 n; windows of >= 3 increments in [7, 10]
    # are 7-9, 7-10, 8-10: means 0.8, 0.85, 0.9; the slope is 0.1.
    H = np.cumsum(np.r_[0.0, 0.1 * n[1:]])
    wins = sh.plateau_windows(n, H, 4, 10, 7, 3)
    assert {(a, b): round(float(v), 12) for a, b, v in wins} == {
        (7, 9): 0.8,
        (7, 10): 0.85,
        (8, 10): 0.9,
    }
    assert sh.increment_trend(n, H, 10, 3) == pytest.approx(0.1)
    assert sh.entropy_density(n, H, 4, 10, "plateau", s_window=(8, 10)) == pytest.approx(0.9)
    assert math.isnan(sh.entropy_density(n, H, 4, 9, "plateau", s_window=(8, 10)))


def test_limit_fields_of_a_census():
    # A real census: the plateau, its range over windows and the trend with errors.
    pairs, pos, box = poisson_points(500, 13)
    census = census_random(pairs, pos, box, range(1, 9), 30_000, np.random.default_rng(14))
    res = from_census(census, s_estimator="plateau", s_window=(6, 7), limit_n_min=5,
                      window_start=3, ceiling_margin=1.0, max_class_fraction=0.3)  # fmt: skip
    assert res.s_window_used is not None and res.n_hi >= 7
    a, b = res.s_window_used
    assert res.s == pytest.approx(np.mean(res.dH[a - 1 : b]))
    assert res.s_lo <= res.s <= res.s_hi or not (res.s_window_used == (6, 7))
    wins = sh.plateau_windows(res.n, res.H, res.n_lo, res.n_hi, 5, 2)
    assert res.s_lo == pytest.approx(min(v for *_, v in wins))
    assert res.s_hi == pytest.approx(max(v for *_, v in wins))
    assert res.s_err > 0 and res.dH_slope_err > 0
    assert res.converged == (abs(res.dH_slope) <= 2.0 * res.dH_slope_err)
    # an unresolved s_window falls back to the last resolved increments, and says so
    res2 = from_census(census, s_estimator="plateau", s_window=(9, 10), window_start=3,
                       ceiling_margin=1.0, max_class_fraction=0.3)  # fmt: skip
    assert res2.s_window_used == (res2.n_hi - 1, res2.n_hi) and "not resolved" in res2.reason


def test_settings_take_the_section_whole_and_name_a_missing_key():
    st = sh.ShannonSettings.from_config(SH)
    assert st.s_window == tuple(SH["s_window"]) and sh.ShannonSettings.from_config(st) is st
    assert sh.estimator_options(st) == sh.estimator_options(SH)
    with pytest.raises(KeyError, match=r"shannon: missing config keys \['s_n'\]"):
        sh.ShannonSettings.from_config({k: v for k, v in SH.items() if k != "s_n"})
