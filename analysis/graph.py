"""Small graph kernels shared by the cluster stages (pure numpy).

Both the fluctuation stage and the Shannon stage grow clusters from many seeds at once: a
breadth-first search per seed yields (seed row, particle) pairs that each stage sorts by
its own documented rule. ``prefix_table`` turns the sorted pairs into the cluster order of
every seed, so that the cluster of size n of seed s is ``table[s, :n]``.
"""

from __future__ import annotations

import numpy as np


def prefix_table(rows: np.ndarray, nodes: np.ndarray, n_rows: int, n_max: int) -> np.ndarray:
    """Cluster order of each seed from (row, node) pairs already sorted by row, then rank.

    rows : (K,) int, seed row of each pair, non-decreasing; nodes : (K,) int particle.
    Returns (n_rows, n_max) int64: entry [s, k] is the k-th particle of seed s, -1 where the
    seed reached fewer than k + 1 particles.
    """
    rows = np.asarray(rows, dtype=np.int64)
    nodes = np.asarray(nodes, dtype=np.int64)
    start = np.searchsorted(rows, np.arange(n_rows))
    rank = np.arange(len(rows)) - start[rows]
    keep = rank < n_max
    out = np.full((n_rows, n_max), -1, dtype=np.int64)
    out[rows[keep], rank[keep]] = nodes[keep]
    return out
