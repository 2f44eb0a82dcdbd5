"""Tests of the shared graph kernels (analysis.graph): simple pairs, CSR, multi-seed BFS."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse.csgraph import shortest_path

from analysis.graph import as_simple_pairs, bfs_shells, csr_graph, prefix_table


def random_graph(n=60, m=150, seed=0):
    rng = np.random.default_rng(seed)
    return rng.integers(0, n, size=(m, 2)), n


def test_simple_pairs_policy():
    pairs = np.array([[3, 1], [1, 3], [2, 2], [0, 4], [4, 0], [1, 3], [0, 2]])
    out = as_simple_pairs(pairs, 5)
    # Self-pair dropped, both orientations and repeats merged, sorted i < j.
    np.testing.assert_array_equal(out, [[0, 2], [0, 4], [1, 3]])
    # Already simple input comes back unchanged (the fast path).
    np.testing.assert_array_equal(as_simple_pairs(out, 5), out)
    assert as_simple_pairs(np.zeros((0, 2), int), 5).shape == (0, 2)
    with pytest.raises(ValueError, match="pair indices"):
        as_simple_pairs([[0, 5]], 5)
    with pytest.raises(ValueError, match="shape"):
        as_simple_pairs([[0, 1, 2]], 5)


def test_csr_graph_is_the_symmetric_simple_adjacency():
    pairs, n = random_graph()
    a = csr_graph(pairs, n).toarray()
    ref = np.zeros((n, n), dtype=int)
    for i, j in pairs:
        if i != j:
            ref[i, j] = ref[j, i] = 1
    np.testing.assert_array_equal(a, ref)


@pytest.mark.parametrize("n_max", [1, 4, 15, 60])
def test_bfs_shells_match_shortest_paths_and_stop_after_the_shell_reaching_n_max(n_max):
    pairs, n = random_graph(seed=1)
    csr = csr_graph(pairs, n)
    hop = shortest_path(csr, unweighted=True, directed=False)
    seeds = np.array([0, 5, 5, 17, 59])  # repeats are their own searches
    rows, nodes, hops = bfs_shells(csr, seeds, n_max, budget=64)  # tiny budget: many batches
    for r, s in enumerate(seeds):
        sel = rows == r
        got = dict(zip(nodes[sel].tolist(), hops[sel].tolist(), strict=True))
        assert len(got) == sel.sum()  # every particle once per seed
        assert all(hop[s, v] == h for v, h in got.items())  # hop = shortest path
        # Whole shells up to the first that brings the count to >= n_max (or the component).
        reach = np.isfinite(hop[s])
        counts = np.cumsum(np.bincount(hop[s][reach].astype(int)))
        last = int(np.argmax(counts >= n_max)) if counts[-1] >= n_max else len(counts) - 1
        expect = {v for v in np.flatnonzero(reach) if hop[s, v] <= last}
        assert set(got) == expect


def test_bfs_shells_in_prefix_order():
    # A path 0-1-2-3-4: from seed 2 the shells are {2}, {1, 3}, {0, 4}.
    csr = csr_graph([[0, 1], [1, 2], [2, 3], [3, 4]], 5)
    rows, nodes, hops = bfs_shells(csr, [2], 3)
    order = np.lexsort((nodes, hops, rows))
    np.testing.assert_array_equal(nodes[order], [2, 1, 3])
    table = prefix_table(rows[order], nodes[order], 1, 5)
    np.testing.assert_array_equal(table, [[2, 1, 3, -1, -1]])
    with pytest.raises(ValueError, match="seed"):
        bfs_shells(csr, [7], 3)
