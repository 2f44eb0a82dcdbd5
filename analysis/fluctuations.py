"""Volume fluctuations of clusters of contacting particles (pure numerical core).

Quantities (volumes in units of the grain volume V_g)
----------------------------------------------------
- W_i: Voronoi volume of particle i (``analysis.voronoi``).
- An n-cluster is a connected set of n particles on the contact network; its volume is
  W_n = sum_{i in cluster} W_i. Since Voronoi cells tile the box, <W_n> = n V_g / phi
  (exactly for a vertex-transitive network, to within the bias of the cluster rule else).
- var(W_n) = <(W_n - <W_n>)^2> over many n-clusters. Where the fluctuations are
  extensive, var(W_n) = sigma2 n: ``sigma2`` is the fluctuation density (V_g^2 per particle)
  entering Eq. (1) of the paper.

Cluster rule
------------
Clusters grow on the largest connected component of the contact network (particles outside
it, e.g. rattlers without force-carrying contacts, are never seeds or members). From a seed
s, particles are ordered by (1) hop distance from s on the network (breadth-first levels),
(2) a tie-break within a level, (3) row index. The n-cluster of s is the first n particles
of this order. Every prefix is connected (each particle at level k+1 has a neighbour at
level k, all of which come earlier), so one ordering gives the clusters of every n at once
and W_n is a cumulative sum.

Tie-break ``random`` (default): a fixed random rank per particle (explicit seed), the same
for every seed, so a partly filled shell is a random subset of it. ``distance``: the
Euclidean minimum-image distance to s (most compact clusters). Measured on a jittered FCC
crystal, ``distance`` biases <W_n> low by up to 0.7 % (the nearest neighbours have the
smallest cells) and ``random`` by 0.1 %; the remaining bias is the degree bias of BFS
shells (well-connected particles, with smaller cells, are reached first).

Seeds are every particle of the component (or a random subset with an explicit seed).

Cross-check: the n nearest centres (``euclid_cluster_moments``): the seed and its n - 1
nearest centres by minimum-image distance, contacts ignored (rattlers included). These are
the most compact clusters; a fixed-n volume then fluctuates as the number of centres in a
fixed volume does, so var(W_n)/n -> S(k -> 0) / phi^2 (V_g^2) for n -> infinity.

Statistics and errors
---------------------
Clusters from nearby seeds overlap, so they are far from independent. Seeds are grouped in
B = b^3 spatial blocks (a b x b x b grid of the box) and every error starts as a
delete-one-block jackknife over these blocks: for an estimator theta, theta_(k) is computed
from all seeds outside block k and err^2 = (B-1)/B sum_k (theta_(k) - mean_k theta_(k))^2.
This keeps the correlation between the sizes n grown from the same seeds. But clusters of
seeds in neighbouring blocks overlap too (a cluster of N/10 particles is ~0.58 L across,
a block L/2), so the replicates are too alike and the jackknife is too small. The factor
is measured on each packing's own clusters (``surrogate_error_scale``): F fields of
independent volumes, whose sigma2 is known exactly, are grown on the same clusters and
blocks; rms(fitted - true sigma2) / rms(jackknife error) (~1.5 for N/10 and b = 2) scales
every jackknife error. On 6 replicas at N = 3000 the scaled error of sigma2 matches the
replica scatter (docs/fluctuation_calibration.md).

Finite box
----------
The volumes of the N cells of a periodic box sum exactly to the box volume, so a subsystem
of n of the N particles has its fluctuations suppressed by the factor (1 - n/N) (exact for
exchangeable volumes: sampling without replacement; leading order for short-range
correlations).

The extensive law with its surface term (``surface_fit``, ``extensivity_fit``)
------------------------------------------------------------------------------
For a compact cluster and short-range correlations, var(W_n) is a bulk term plus a
correction from the cluster's surface, ~ n^(2/3):

    var(W_n) = sigma2 n (1 - n/N) + b n^(2/3),        (V_g^2; b in V_g^2 per particle^(2/3))

fitted by weighted least squares (weights 1 / jackknife variance of var(W_n)) on the
log-spaced grid of sizes in [n_lo, n_max]; both coefficients, their errors (jackknife of
the whole fit) and the residuals are reported. A pure power law var ~ n^alpha is not an
extensivity test: with b / sigma2 = -1 (typical of contact-network clusters) a perfectly
extensive system has a local slope of 1.16, 1.09 and 1.06 at n = 30, 100, 300. The fit is
judged ``extensive`` when

1. its residuals agree with their errors: chi2_dof, the mean over the grid points of
   (residual / its jackknife error)^2 (the error of the residual, which keeps the
   correlation between sizes; ~1 for a true model), is at most chi2_max, and
2. sigma2 is stable when the window's lower end doubles: |sigma2([2 n_lo, n_max]) -
   sigma2([n_lo, n_max])| <= shift_z err(sigma2).

Otherwise the status says which test failed, and sigma2 is kept. ``alpha`` (log-log slope
over the window) is reported as a diagnostic only. The surface form can absorb a slow
growth of var(W_n)/n over a short window (with a large negative b), so the paper's reading
var(W_n)/n at n_max (``var_per_n_at``) and the growth ratio ``plateau_ratio`` are reported
beside it.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from analysis.graph import bfs_shells, csr_graph, prefix_table
from analysis.packing import minimum_image
from analysis.settings import ConfigSection

log = logging.getLogger(__name__)

__all__ = [
    "ClusterMoments",
    "adjacency",
    "largest_component",
    "seed_blocks",
    "cluster_volumes",
    "cluster_moments",
    "log_grid",
    "euclid_cluster_moments",
    "extensivity_fit",
    "surface_fit",
    "surrogate_error_scale",
    "var_per_n_at",
    "plateau_ratio",
    "plateau_ratio_error",
    "plateau_reference",
    "homogeneous",
    "extensivity_against_reference",
    "jackknife_error",
]


def adjacency(pairs: np.ndarray, n_particles: int) -> sp.csr_array:
    """Symmetric 0/1 adjacency matrix (N, N) of the contact network.

    Self-pairs and duplicates follow the one policy of ``analysis.graph.as_simple_pairs``.
    """
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    if len(pairs) and (pairs.min() < 0 or pairs.max() >= n_particles):
        raise ValueError(f"contact indices outside [0, {n_particles})")
    return csr_graph(pairs, n_particles)


def largest_component(adj: sp.csr_array) -> np.ndarray:
    """Boolean mask (N,) of the largest connected component (lowest label on ties)."""
    _, labels = connected_components(adj, directed=False)
    counts = np.bincount(labels)
    return labels == int(np.argmax(counts))


def seed_blocks(
    positions: np.ndarray, box_lo: np.ndarray, box_length: np.ndarray, blocks_per_side: int
) -> np.ndarray:
    """Spatial block index (N,) in [0, b^3) of each position on a b x b x b grid of the box."""
    if blocks_per_side < 1:
        raise ValueError(f"blocks_per_side must be >= 1, got {blocks_per_side}")
    frac = np.mod((np.asarray(positions) - box_lo) / box_length, 1.0)
    cell = np.minimum((frac * blocks_per_side).astype(np.int64), blocks_per_side - 1)
    b = blocks_per_side
    return cell[:, 0] * b * b + cell[:, 1] * b + cell[:, 2]


def _ordered_batch(
    adj: sp.csr_array,
    seeds: np.ndarray,
    n_max: int,
    positions: np.ndarray,
    box_length: np.ndarray,
    tie_key: np.ndarray | None = None,
) -> np.ndarray:
    """First n_max particles of the cluster order of each seed, shape (B, n_max), -1 padded.

    Breadth-first shells from ``analysis.graph.bfs_shells`` (all seeds of the batch at once,
    each stopping once it holds n_max particles, so the cost is ~ B n_max z, not B N);
    within a shell, particles are ordered by ``tie_key[node]`` (N,) when given, else by
    minimum-image distance to the seed, then by row index (``_sort_order``).
    """
    n = adj.shape[0]
    b = len(seeds)
    rows, nodes, levels = bfs_shells(adj, seeds, n_max, budget=4.0 * n * max(b, 1))
    if tie_key is not None:
        key = tie_key[nodes]
    else:
        dr = minimum_image(positions[nodes] - positions[seeds[rows]], box_length)
        key = np.linalg.norm(dr, axis=1)
    order = _sort_order(rows, levels, key, nodes, b, int(levels.max(initial=0)), n)
    return prefix_table(rows[order], nodes[order], b, n_max)


def _sort_order(rows, levels, dist, nodes, n_rows, max_level, n_nodes) -> np.ndarray:
    """Order by (row, level, distance, node).

    One sort of a packed int64 key (row | level | quantised distance | node) is ~20x faster
    than ``np.lexsort`` on four keys. The distance is quantised to the bits left over (at
    least 16, else lexsort is used): distances equal to that relative resolution are ties,
    broken by row index.
    """
    b_row = max(int(n_rows - 1).bit_length(), 1)
    b_lev = max(int(max_level).bit_length(), 1)
    b_node = max(int(n_nodes - 1).bit_length(), 1)
    b_dist = 63 - b_row - b_lev - b_node
    if b_dist < 16:
        return np.lexsort((nodes, dist, levels, rows))
    d_max = float(dist.max()) if len(dist) else 0.0
    scale = (2**b_dist - 1) / d_max if d_max > 0 else 0.0
    q = np.minimum((dist * scale).astype(np.int64), 2**b_dist - 1)
    key = (
        (rows.astype(np.int64) << (b_lev + b_dist + b_node))
        | (levels.astype(np.int64) << (b_dist + b_node))
        | (q << b_node)
        | nodes.astype(np.int64)
    )
    return np.argsort(key)


TIE_BREAKS = ("random", "distance")


def _tie_key(tie_break: str, n_particles: int, seed: int) -> np.ndarray | None:
    if tie_break == "distance":
        return None
    if tie_break == "random":
        return np.random.default_rng(seed).random(n_particles)
    raise ValueError(f"tie_break must be one of {TIE_BREAKS}, got {tie_break!r}")


def _batches(n_seeds: int, n_particles: int, n_max: int, budget: float = 3e7):
    """Seed batch size keeping the (B, N) visited mask and (B, n_max) sums ~ budget bytes."""
    size = int(max(1, min(1024, budget // (n_particles + 8 * n_max))))
    for lo in range(0, n_seeds, size):
        yield slice(lo, min(lo + size, n_seeds))


def cluster_volumes(
    volumes: np.ndarray,
    pairs: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    seeds: np.ndarray,
    n_max: int,
    tie_break: str,
    tie_seed: int = 1,
    sizes=None,
) -> np.ndarray:
    """W_n of the n-clusters of each seed, shape (S, n_max): column n-1 is W_n.

    volumes : (N,) per-particle volumes (any unit; V_g in this project)
    pairs : (M, 2) contact pairs; positions : (N, 3) and box_length : (3,) in one length unit,
    used only for the ``distance`` tie-break (see module docstring). Entries are NaN where
    the seed's connected component has fewer than n particles. sizes : (K,) cluster sizes in
    [1, n_max]; then only their columns are kept, shape (S, K), and the seeds are streamed
    in batches (memory S K), as for the W_n histograms of ``PackingFluctuations``. Without
    it memory is S n_max: meant for tests and small inputs; ``cluster_moments`` streams.
    """
    volumes = np.asarray(volumes, dtype=float)
    adj = adjacency(pairs, len(volumes))
    seeds = np.asarray(seeds, dtype=np.int64)
    cols = np.arange(n_max) if sizes is None else np.asarray(sizes, dtype=np.int64) - 1
    if cols.size and (cols.min() < 0 or cols.max() >= n_max):
        raise ValueError(f"cluster sizes must be in [1, n_max={n_max}], got {list(cols + 1)}")
    out = np.empty((len(seeds), len(cols)))
    key = _tie_key(tie_break, len(volumes), tie_seed)
    for sl in _batches(len(seeds), len(volumes), n_max):
        idx = _ordered_batch(adj, seeds[sl], n_max, np.asarray(positions, float), box_length, key)
        w = np.where(idx >= 0, volumes[np.maximum(idx, 0)], np.nan)
        out[sl] = np.cumsum(w, axis=1)[:, cols]
    return out


@dataclass(frozen=True)
class ClusterMoments:
    """Per-block sums over n-clusters; all arrays (B, n_max) except ``n`` (n_max,).

    ``s1``, ``s2`` are sums of D = W_n - n w_ref and D^2 (shifted for numerical accuracy,
    w_ref = mean volume per particle), ``count`` the number of clusters.
    """

    n: np.ndarray
    count: np.ndarray
    s1: np.ndarray
    s2: np.ndarray
    w_ref: float

    def _stats(self, c, s1, s2):
        with np.errstate(invalid="ignore", divide="ignore"):
            m = s1 / c
            var = (s2 - c * m**2) / (c - 1)
        return m + self.n * self.w_ref, var

    def mean_var(self) -> tuple[np.ndarray, np.ndarray]:
        """<W_n> and var(W_n) (ddof = 1) over all clusters, each (n_max,)."""
        return self._stats(self.count.sum(0), self.s1.sum(0), self.s2.sum(0))

    def jackknife(self) -> tuple[np.ndarray, np.ndarray]:
        """Delete-one-block replicates of (<W_n>, var(W_n)), each (B', n_max).

        Only blocks holding seeds count (B' of them).
        """
        used = self.count.sum(1) > 0
        c, s1, s2 = self.count[used], self.s1[used], self.s2[used]
        return self._stats(c.sum(0) - c, s1.sum(0) - s1, s2.sum(0) - s2)


def jackknife_error(replicates: np.ndarray) -> np.ndarray:
    """sqrt((B-1)/B sum_k (x_k - mean x)^2) along axis 0; NaN with fewer than 2 replicates."""
    x = np.asarray(replicates, dtype=float)
    b = x.shape[0]
    if b < 2:
        return np.full(x.shape[1:], np.nan)
    return np.sqrt((b - 1) / b * np.sum((x - x.mean(0)) ** 2, axis=0))


def cluster_moments(
    volumes: np.ndarray,
    pairs: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    seeds: np.ndarray,
    blocks: np.ndarray,
    n_max: int,
    tie_break: str,
    tie_seed: int = 1,
    surrogate_sizes: np.ndarray | None = None,
) -> ClusterMoments | list[ClusterMoments]:
    """Stream the n-clusters of all ``seeds`` (S,) into per-block moment sums.

    volumes : (N,), or (F, N) for F volume fields on the same clusters (one growth, e.g.
    the packing and its surrogates, see ``surrogate_error_scale``): then a list of F
    ``ClusterMoments``. surrogate_sizes : sorted cluster sizes in [1, n_max] at which
    fields 1..F-1 are kept (e.g. the fit grid; all sizes when None); field 0 keeps all.
    blocks : (S,) int block index of each seed (``seed_blocks``). Memory O(N + B n_max),
    time ~ S n_max (z + F). Clusters larger than the seed's component are skipped (NaN).
    """
    fields = np.atleast_2d(np.asarray(volumes, dtype=float))
    positions = np.asarray(positions, dtype=float)
    seeds = np.asarray(seeds, dtype=np.int64)
    blocks = np.asarray(blocks, dtype=np.int64)
    n_part = fields.shape[1]
    if len(seeds) == 0:
        raise ValueError("no seeds")
    if len(blocks) != len(seeds):
        raise ValueError("need one block index per seed")
    if not 1 <= n_max <= n_part:
        raise ValueError(f"n_max must be in [1, N={n_part}], got {n_max}")
    adj = adjacency(pairs, n_part)
    w_ref = fields.mean(axis=1)
    ub, binv = np.unique(blocks, return_inverse=True)
    sizes = _field_sizes(len(fields), n_max, surrogate_sizes)
    sums = [tuple(np.zeros((len(ub), len(n))) for _ in range(3)) for n in sizes]
    key = _tie_key(tie_break, n_part, tie_seed)
    for sl in _batches(len(seeds), n_part, n_max):
        idx = _ordered_batch(adj, seeds[sl], n_max, positions, box_length, key)
        _accumulate(sums, fields, w_ref, idx, sizes, binv[sl], len(ub))
    out = [_moments(sm, n, w) for sm, n, w in zip(sums, sizes, w_ref, strict=True)]
    return out[0] if np.ndim(volumes) == 1 else out


def _field_sizes(n_fields: int, n_max: int, surrogate_sizes) -> list[np.ndarray]:
    """Cluster sizes kept per field: all for field 0, ``surrogate_sizes`` for the others."""
    every = np.arange(1, n_max + 1)
    if surrogate_sizes is None:
        return [every] * n_fields
    sub = np.asarray(surrogate_sizes, dtype=np.int64)
    if len(sub) == 0 or sub.min() < 1 or sub.max() > n_max or np.any(np.diff(sub) <= 0):
        raise ValueError(f"surrogate_sizes must be increasing sizes in [1, {n_max}]")
    return [every] + [sub] * (n_fields - 1)


def _moments(sums: tuple, n: np.ndarray, w_ref: float) -> ClusterMoments:
    count, s1, s2 = sums
    return ClusterMoments(n=n, count=count, s1=s1, s2=s2, w_ref=float(w_ref))


def _accumulate(
    sums: list, fields: np.ndarray, w_ref: np.ndarray, idx: np.ndarray, sizes: list,
    block_rows: np.ndarray, n_blocks: int,
):  # fmt: skip
    """Add the clusters of one batch to the block sums of every field.

    idx : (S, n_max) members in cluster order, -1 past the end of a seed's component (the
    padding is at the tail, so W_n exists exactly where idx[:, n - 1] >= 0). For field f,
    W_n - n w_ref[f] is a cumulative sum, kept at the sizes ``sizes[f]``.
    """
    valid = idx >= 0
    safe = np.where(valid, idx, 0)
    # Surrogate fields (f >= 1) only calibrate errors: float32 halves the memory traffic.
    fields = [fields[0], *np.asarray(fields[1:], dtype=np.float32)]
    onehot = sp.csr_array(
        (np.ones(len(idx)), (block_rows, np.arange(len(idx)))), shape=(n_blocks, len(idx))
    )
    full = idx.shape[1]
    for (count, s1, s2), field, w, n in zip(sums, fields, w_ref, sizes, strict=True):
        d = np.cumsum(field[safe] - field.dtype.type(w), axis=1)
        ok = valid
        if len(n) < full:
            d, ok = d[:, n - 1], valid[:, n - 1]
        d[~ok] = 0.0
        count += onehot @ ok.astype(float)
        s1 += onehot @ d
        s2 += onehot @ (d * d)


def euclid_cluster_moments(
    volumes: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    seeds: np.ndarray,
    blocks: np.ndarray,
    n_max: int,
    batch: int = 256,
    surrogate_sizes: np.ndarray | None = None,
) -> ClusterMoments | list[ClusterMoments]:
    """Per-block moments of W_n for the clusters of the n nearest centres of each seed.

    The n-cluster of seed s is s and its n - 1 nearest centres (minimum-image Euclidean
    distance; the order among equidistant centres is the k-d tree's), whatever the
    contacts: the most compact clusters, and the cross-check of the contact-network rule
    (``cluster_moments``; same output). volumes : (N,) or (F, N), and surrogate_sizes, as
    in ``cluster_moments``; positions : (N, 3) and box_length : (3,) in one length unit;
    seeds, blocks : (S,). Uses ``scipy.spatial.cKDTree`` with periodic ``boxsize`` (k
    nearest neighbours, sorted by distance; faster here than freud's neighbour lists).
    Memory ~ batch n_max.
    """
    from scipy.spatial import cKDTree

    fields = np.atleast_2d(np.asarray(volumes, dtype=float))
    seeds = np.asarray(seeds, dtype=np.int64)
    blocks = np.asarray(blocks, dtype=np.int64)
    n_part = fields.shape[1]
    if len(seeds) == 0 or len(blocks) != len(seeds):
        raise ValueError("need at least one seed and one block index per seed")
    if not 1 <= n_max <= n_part:
        raise ValueError(f"n_max must be in [1, N={n_part}], got {n_max}")
    L = np.asarray(box_length, dtype=float).reshape(3)
    pts = np.mod(np.asarray(positions, dtype=float), L)
    pts[pts >= L] = 0.0  # np.mod may round a tiny negative coordinate up to L
    tree = cKDTree(pts, boxsize=L)
    w_ref = fields.mean(axis=1)
    ub, binv = np.unique(blocks, return_inverse=True)
    sizes = _field_sizes(len(fields), n_max, surrogate_sizes)
    sums = [tuple(np.zeros((len(ub), len(n))) for _ in range(3)) for n in sizes]
    for lo in range(0, len(seeds), batch):
        s = seeds[lo : lo + batch]
        _, idx = tree.query(pts[s], k=n_max)
        idx = np.asarray(idx, dtype=np.int64).reshape(len(s), n_max)
        _accumulate(sums, fields, w_ref, idx, sizes, binv[lo : lo + batch], len(ub))
    out = [_moments(sm, n, w) for sm, n, w in zip(sums, sizes, w_ref, strict=True)]
    return out[0] if np.ndim(volumes) == 1 else out


def log_grid(n_max: int, points: int) -> np.ndarray:
    """About ``points`` log-spaced unique integers in [1, n_max], always including n_max."""
    g = np.unique(np.round(np.geomspace(1, n_max, max(points, 2))).astype(np.int64))
    return g


def extensivity_fit(
    n: np.ndarray,
    var: np.ndarray,
    var_jk: np.ndarray,
    n_particles: int,
    *,
    n_lo: int,
    n_hi: int | None = None,
    grid_points: int,
    chi2_max: float,
    shift_z: float,
    error_scale: float = 1.0,
) -> dict:
    """Fluctuation density from the surface-corrected extensive law, and its judgement.

    Parameters
    ----------
    n : (K,) int, cluster sizes 1..n_max (consecutive, as from ``cluster_moments``)
    var : (K,) var(W_n) in V_g^2; var_jk : (B, K) its delete-one-block replicates
    n_particles : N of the box, for the factor (1 - n/N)
    n_lo, n_hi : fit window (n_hi = n_max when None); grid_points : ``log_grid`` size
    chi2_max, shift_z : the two criteria of the module docstring
    error_scale : factor applied to every jackknife error (``surrogate_error_scale``);
    chi2_dof is computed with the scaled residual errors

    Returns
    -------
    dict with ``sigma2``, ``sigma2_err``, ``surface_b``, ``surface_b_err`` (V_g^2 and
    V_g^2 per particle^(2/3)), ``chi2_dof``, ``sigma2_shifted`` and ``sigma2_window_shift``
    (sigma2 over [2 n_lo, n_hi], and it minus sigma2), ``sigma2_window_shift_err``,
    ``n_min``/``n_max`` (the window), ``alpha``/``alpha_err`` (log-log slope of
    var(W_n)/(1 - n/N) over the window: a diagnostic only), ``fit_n``, ``fit_residual``,
    ``fit_residual_err`` (lists over the window's grid points, in V_g^2) and ``status``:
    'extensive' (both criteria pass), 'residuals_inconsistent', 'window_unstable', both
    joined by '+', or 'too_few_points' (fewer than 3 usable grid points in a window; sigma2
    is then NaN only if the main window itself has fewer than 3).
    """
    n = np.asarray(n, dtype=np.int64)
    n_hi = int(n.max()) if n_hi is None else int(n_hi)
    main = surface_fit(n, var, var_jk, n_particles, n_lo, n_hi, grid_points)
    shifted = surface_fit(n, var, var_jk, n_particles, 2 * n_lo, n_hi, grid_points)
    f = float(error_scale)
    shift_err = jackknife_error((shifted["sigma2_jk"] - main["sigma2_jk"])[:, None])[0]
    result = {
        "sigma2": main["sigma2"],
        "sigma2_err": f * main["sigma2_err"],
        "surface_b": main["b"],
        "surface_b_err": f * main["b_err"],
        "chi2_dof": main["chi2_dof"] / f**2,
        "sigma2_shifted": shifted["sigma2"],
        "sigma2_window_shift": shifted["sigma2"] - main["sigma2"],
        "sigma2_window_shift_err": f * float(shift_err),
        "error_scale": f,
        "n_min": int(n_lo),
        "n_max": n_hi,
        "alpha": main["alpha"],
        "alpha_err": f * main["alpha_err"],
        "fit_n": main["grid"].tolist(),
        "fit_residual": main["residual"].tolist(),
        "fit_residual_err": (f * main["residual_err"]).tolist(),
    }
    if not main["n_points"] or not shifted["n_points"]:
        result["status"] = "too_few_points"
        return result
    failed = []
    if not result["chi2_dof"] <= chi2_max:
        failed.append("residuals_inconsistent")
    if not abs(result["sigma2_window_shift"]) <= shift_z * result["sigma2_err"]:
        failed.append("window_unstable")
    result["status"] = "+".join(failed) if failed else "extensive"
    return result


def surface_fit(
    n: np.ndarray,
    var: np.ndarray,
    var_jk: np.ndarray,
    n_particles: int,
    n_lo: int,
    n_hi: int,
    grid_points: int,
) -> dict:
    """Weighted least squares of var(W_n) = sigma2 n (1 - n/N) + b n^(2/3) over [n_lo, n_hi].

    The fit uses the ``log_grid(n_hi, grid_points)`` sizes inside [n_lo, n_hi] where var and
    every replicate are finite and positive, weighted by 1 / e_i^2 with e_i the jackknife
    error of var(W_{n_i}). Each jackknife replicate is fitted with the same weights, which
    gives the replicates (and errors) of sigma2, b and of every residual
    r_i = var_i - model_i. ``chi2_dof`` is the mean over the K grid points of
    (r_i / err(r_i))^2: the errors of the residuals, not of the data, so that the strong
    correlation between sizes n grown from the same seeds is kept (a diagonal chi2 of such
    data is far below 1 even for a wrong model). It is ~1 when the model describes the
    data (7/5 for a Student t with 8 blocks).

    Returns a dict: ``sigma2``, ``sigma2_err``, ``b``, ``b_err``, ``chi2_dof``, ``alpha``,
    ``alpha_err``, ``n_points`` (K, 0 when fewer than 3 usable points: all values NaN),
    ``grid``, ``residual``, ``residual_err`` (K,) and ``sigma2_jk`` (B,) replicates.
    """
    n = np.asarray(n, dtype=np.int64)
    var = np.asarray(var, dtype=float)
    var_jk = np.atleast_2d(np.asarray(var_jk, dtype=float))
    if var.shape != n.shape or var_jk.shape[1] != len(n):
        raise ValueError("n, var and var_jk must agree in length")
    nan = float("nan")
    empty = np.zeros(0)
    out = {
        "sigma2": nan, "sigma2_err": nan, "b": nan, "b_err": nan, "chi2_dof": nan,
        "alpha": nan, "alpha_err": nan, "n_points": 0, "grid": empty.astype(np.int64),
        "residual": empty, "residual_err": empty, "sigma2_jk": np.full(var_jk.shape[0], nan),
    }  # fmt: skip
    grid = log_grid(int(n_hi), grid_points)
    grid = grid[(grid >= n_lo) & (grid <= n.max())]
    pos = np.searchsorted(n, grid)
    ok = (n[pos] == grid) & np.isfinite(var[pos]) & (var[pos] > 0)
    ok &= np.all(np.isfinite(var_jk[:, pos]) & (var_jk[:, pos] > 0), axis=0)
    grid, pos = grid[ok], pos[ok]
    err = jackknife_error(var_jk[:, pos]) if var_jk.shape[0] >= 2 else np.full(len(pos), nan)
    good = np.isfinite(err) & (err > 0)
    grid, pos, err = grid[good], pos[good], err[good]
    if len(grid) < 3:
        return out
    y, y_jk = var[pos], var_jk[:, pos]
    x = grid.astype(float)
    design = np.stack([x * (1.0 - x / n_particles), x ** (2.0 / 3.0)], axis=1)
    sw = 1.0 / err
    # One pseudo-inverse for the data and all replicates: coef = P y, P (2, K).
    proj = np.linalg.pinv(design * sw[:, None]) * sw[None, :]
    coef, coef_jk = proj @ y, y_jk @ proj.T
    coef_err = jackknife_error(coef_jk)
    res, res_jk = y - design @ coef, y_jk - coef_jk @ design.T
    res_err = jackknife_error(res_jk)
    # Slope of log(var / (1 - n/N)) against log n with weights 1 / err(log var)^2.
    logv, logv_jk = np.log(y / (1 - x / n_particles)), np.log(y_jk / (1 - x / n_particles))
    wl = (y / err) ** 2
    xl = np.log(x) - np.sum(wl * np.log(x)) / wl.sum()
    slope = np.sum(wl * xl * logv) / np.sum(wl * xl * xl)
    slope_jk = (logv_jk @ (wl * xl)) / np.sum(wl * xl * xl)
    with np.errstate(divide="ignore", invalid="ignore"):
        chi2 = float(np.mean((res / res_err) ** 2))
    out.update(
        sigma2=float(coef[0]),
        sigma2_err=float(coef_err[0]),
        b=float(coef[1]),
        b_err=float(coef_err[1]),
        chi2_dof=chi2,
        alpha=float(slope),
        alpha_err=float(jackknife_error(slope_jk[:, None])[0]),
        n_points=len(grid),
        grid=grid,
        residual=res,
        residual_err=res_err,
        sigma2_jk=coef_jk[:, 0],
    )
    return out


def surrogate_error_scale(
    surrogates: list[ClusterMoments],
    truth: np.ndarray,
    n_particles: int,
    n_lo: int,
    n_hi: int | None = None,
    *,
    grid_points: int,
) -> tuple[float, float]:
    """How much the block jackknife underestimates the error of sigma2 on these clusters.

    surrogates : F moments of independent-volume fields on the very clusters and blocks of
    the packing (``cluster_moments`` with (F, N) volumes); truth : (F,) each field's
    variance, which is its exact sigma2 (b = 0). With d_f = sigma2_f - truth_f and e_f the
    jackknife error of the fit over [n_lo, n_hi], the factor is
    rms(d) / rms(e), returned with its approximate error factor / sqrt(2 F). Clusters of
    neighbouring seeds overlap, also across blocks, so the replicates of a delete-one-block
    jackknife are too alike; the factor measures this on the packing's own geometry. For
    n_max = N/10 and 8 blocks it was 1.2-2.0 (N = 2000-4000, docs/fluctuation_calibration.md).
    """
    truth = np.asarray(truth, dtype=float)
    if len(surrogates) != len(truth) or len(surrogates) < 2:
        raise ValueError("need at least 2 surrogates and one truth per surrogate")
    dev, err = [], []
    for mom, t in zip(surrogates, truth, strict=True):
        fit = surface_fit(mom.n, mom.mean_var()[1], mom.jackknife()[1], n_particles, n_lo,
                          int(mom.n.max()) if n_hi is None else n_hi, grid_points)  # fmt: skip
        dev.append(fit["sigma2"] - t)
        err.append(fit["sigma2_err"])
    dev, err = np.asarray(dev), np.asarray(err)
    ok = np.isfinite(dev) & np.isfinite(err)
    if ok.sum() < 2:
        return float("nan"), float("nan")
    scale = float(np.sqrt(np.mean(dev[ok] ** 2)) / np.sqrt(np.mean(err[ok] ** 2)))
    return scale, scale / np.sqrt(2 * ok.sum())


def var_per_n_at(n: np.ndarray, var: np.ndarray, var_jk: np.ndarray, n_at: int) -> tuple:
    """var(W_n)/n and its jackknife error at the cluster size n_at (must be in ``n``)."""
    n = np.asarray(n, dtype=np.int64)
    k = np.flatnonzero(n == int(n_at))
    if not len(k):
        raise ValueError(f"cluster size {n_at} not in n = [{n.min()}, {n.max()}]")
    k = int(k[0])
    jk = np.atleast_2d(np.asarray(var_jk, dtype=float))[:, k] / n_at
    return float(var[k] / n_at), float(jackknife_error(jk[:, None])[0])


def plateau_ratio(n: np.ndarray, var_W: np.ndarray, n_particles: int) -> float:
    """Growth of var(W_n)/n between n = N/100 and N/10: 1 for extensive fluctuations.

    plateau = [var(W_a)/a] / [var(W_c)/c], a = floor(N/10), c = floor(N/100) (the paper-scale
    campaign's definition; for an extensive packing with the surface term b < 0 and the finite-box
    factor it is close to, and slightly above or below, 1). n (K,) must contain a and c.
    """
    n = np.asarray(n, dtype=np.int64)
    var_W = np.asarray(var_W, dtype=float)
    a, c = n_particles // 10, n_particles // 100
    if c < 1:
        raise ValueError(f"N = {n_particles} too small for the plateau ratio (N/100 < 1)")
    ia, ic = np.flatnonzero(n == a), np.flatnonzero(n == c)
    if not len(ia) or not len(ic):
        raise ValueError(f"plateau ratio needs n = {c} and n = {a} (N = {n_particles})")
    return float((var_W[ia[0]] / a) / (var_W[ic[0]] / c))


def plateau_ratio_error(n: np.ndarray, var_jk: np.ndarray, n_particles: int) -> float:
    """Jackknife error of ``plateau_ratio`` from the replicates of var(W_n).

    var_jk (B, K): the delete-one-block replicates of var(W_n) on the sizes n (K,) (those
    whose spread gives var(W_n)'s jackknife error). The ratio is formed in each replicate,
    so the correlation of var(W_n) at N/10 and N/100 (the same seeds grow both) is kept:
    err = sqrt((B-1)/B sum_k (r_k - mean r)^2), r_k = plateau_ratio(n, var_jk[k], N).
    Dimensionless; NaN with fewer than 2 replicates. Multiply by the packing's surrogate
    ``error_scale``, as for var(W_n)'s own error.
    """
    reps = np.atleast_2d(np.asarray(var_jk, dtype=float))
    ratios = np.array([plateau_ratio(n, r, n_particles) for r in reps])
    return float(jackknife_error(ratios[:, None])[0])


def plateau_reference(n_particles: int) -> float:
    r"""``plateau_ratio`` of an exactly extensive packing in a periodic box of N cells.

    The N volumes sum to the box volume, so a subsystem of n cells has
    var(W_n) = sigma2 n (1 - n/N) (module docstring, "Finite box"), and

        [var(W_a)/a] / [var(W_c)/c] = (1 - a/N) / (1 - c/N),  a = floor(N/10), c = floor(N/100)

    (0.9091 at N = 10^4): the value the plateau ratio is judged against, not 1.
    Exact for exchangeable volumes with a fixed sum (e.g. i.i.d. volumes shifted or rescaled
    to the box volume); the surface term of a real packing is not in it. Dimensionless.
    """
    n = int(n_particles)
    a, c = n // 10, n // 100
    if c < 1:
        raise ValueError(f"N = {n_particles} too small for the plateau ratio (N/100 < 1)")
    return (1.0 - a / n) / (1.0 - c / n)


def homogeneous(plateau, plateau_err, n_particles, sigma: float) -> np.ndarray:
    """The homogeneity rule of packings.csv: a packing is homogeneous unless its plateau
    exceeds that of an exactly extensive packing in the same box (``plateau_reference``)
    by more than ``sigma`` of its errors,

        homogeneous = plateau <= plateau_reference(N) + sigma * plateau_err.

    One-sided: density heterogeneity on scales between N/100 and N/10 grains makes var(W_n)/n
    keep growing with n (plateau above the reference); a plateau below it is noise or
    hyperuniformity, not heterogeneity. Arrays of one value per packing in (``n_particles``
    its N), a float array out (1.0 / 0.0, NaN where the plateau or its error is missing)."""
    plateau = np.asarray(plateau, dtype=float)
    err = np.asarray(plateau_err, dtype=float)
    n_part = np.broadcast_to(np.asarray(n_particles), plateau.shape)
    ref = np.array([plateau_reference(int(k)) for k in n_part.ravel()]).reshape(plateau.shape)
    out = (plateau <= ref + sigma * err).astype(float)
    out[~(np.isfinite(plateau) & np.isfinite(err))] = np.nan
    return out


def extensivity_against_reference(plateau, plateau_err, n_particles, z_max: float,
                                  ratio_max: float) -> dict:  # fmt: skip
    """Plateau ratios (K,) judged against exact extensivity in the same box.

    For each packing r = plateau / plateau_reference(N) and z = (plateau - reference) /
    plateau_err. Returns per packing ``ratio``, ``z`` (arrays (K,)), and the counts
    ``n`` (packings with a finite plateau and error), ``n_within`` (|z| <= z_max),
    ``n_below`` (ratio <= ratio_max), their fractions, and ``expected_within``, the
    fraction an exactly extensive set with Gaussian errors would give,
    erf(z_max / sqrt 2), with its binomial error sqrt(p (1 - p) / n).
    plateau, plateau_err, n_particles : (K,) arrays (N may differ per packing).
    """
    from scipy.special import erf

    p = np.asarray(plateau, dtype=float)
    e = np.asarray(plateau_err, dtype=float)
    n_part = np.broadcast_to(np.asarray(n_particles), p.shape)
    ref = np.array([plateau_reference(int(k)) for k in n_part])
    with np.errstate(divide="ignore", invalid="ignore"):
        z = (p - ref) / e
    ok = np.isfinite(p) & np.isfinite(e) & (e > 0)
    n = int(ok.sum())
    within = int(np.sum(np.abs(z[ok]) <= z_max))
    below = int(np.sum(p[ok] / ref[ok] <= ratio_max))
    expected = float(erf(z_max / np.sqrt(2.0)))
    return {
        "ratio": p / ref,
        "z": z,
        "reference": ref,
        "n": n,
        "n_within": within,
        "n_below": below,
        "fraction_within": within / n if n else float("nan"),
        "fraction_below": below / n if n else float("nan"),
        "expected_within": expected,
        "expected_within_err": float(np.sqrt(expected * (1 - expected) / n)) if n else np.nan,
        "z_max": float(z_max),
        "ratio_max": float(ratio_max),
    }


# --------------------------------------------------------------------------- one packing
CLUSTER_RULE = (
    "clusters grow on the largest connected component of the contact network; order from "
    "a seed by (BFS hop level, tie-break, row index); the n-cluster is the first n "
    "particles. Cross-check: the seed and its n - 1 nearest centres. Errors: delete-one-"
    "block jackknife over b^3 spatial blocks of seeds"
)


@dataclass(frozen=True)
class FluctuationSettings(ConfigSection):
    """The ``fluctuations`` config keys of one packing's fluctuations (the schema,
    workflow/schemas/config.schema.yaml, describes, bounds and defaults each; ``color_by``
    and ``max_curves`` belong to the figure). No defaults here: ``from_config``."""

    SECTION = "fluctuations"

    n_max_fraction: float
    n_seeds: int
    euclid_seeds: int
    seed: int
    blocks_per_side: int
    surrogates: int
    n_lo: int
    chi2_max: float
    shift_z: float
    tie_break: str
    grid_points: int
    gap_tol: float
    histogram_sizes: list


@dataclass(frozen=True)
class FluctuationResult:
    """``table``: {column: (n_max,) array}, one row per cluster size n = 1..n_max (W in
    V_g): ``n``, ``mean_W``, ``mean_W_err``, ``var_W``, ``var_W_err``, ``n_clusters``,
    ``mean_W_euclid``, ``var_W_euclid``, ``var_W_euclid_err``; ``record``: the fits and
    diagnostics (``analysis.steps.fluctuations.DENSITY_COLUMNS``) and the settings used;
    ``samples``: {column: (S K,) array}, the volume W (V_g) of the n-cluster of every seed
    for each n of ``histogram_sizes`` up to n_max (long form: ``n``, ``block``, the seed's
    spatial block of the jackknife, ``W``), the input of the overlapping histograms of W_n
    (``analysis.histograms``)."""

    table: dict
    record: dict
    samples: dict


def _calibrated_fit(moments: list, truth: np.ndarray, n_particles: int, st) -> tuple:
    """Surrogate-calibrated extensivity fit of the packing's moments ``moments[0]``.

    ``moments[1:]`` are the independent-volume surrogates (variances ``truth``) on the same
    clusters. Returns (fit, var_jk (B, n_max), (<W_n>, var(W_n))).
    """
    mom = moments[0]
    scale, scale_err = surrogate_error_scale(
        moments[1:], truth, n_particles, st.n_lo, grid_points=st.grid_points
    )
    mean, var = mom.mean_var()
    var_jk = mom.jackknife()[1]
    fit = extensivity_fit(
        mom.n,
        var,
        var_jk,
        n_particles,
        n_lo=st.n_lo,
        grid_points=st.grid_points,
        chi2_max=st.chi2_max,
        shift_z=st.shift_z,
        error_scale=scale if np.isfinite(scale) else 1.0,
    )
    fit["error_scale_err"] = scale_err
    return fit, var_jk, (mean, var)


class PackingFluctuations:
    """Cluster moments and extensivity fits of one ``Packing``:
    ``PackingFluctuations(settings).compute(packing) -> FluctuationResult``.

    W_i = Voronoi volume / V_g; clusters grow on the largest component of the force-carrying
    contacts (geometric contacts within ``gap_tol`` d when the packing has none); var(W_n)
    is fitted by ``extensivity_fit`` (var(W_n) = sigma2 n (1 - n/N) + b n^(2/3)) with
    jackknife errors scaled by independent-volume surrogates (``surrogate_error_scale``);
    the n-nearest-centre clusters are the cross-check (module docstring).
    """

    def __init__(self, settings):
        self.settings = FluctuationSettings.from_config(settings)

    def compute(self, packing) -> FluctuationResult:
        from analysis.packing import geometric_contacts
        from analysis.structure import s_kmin
        from analysis.voronoi import voronoi_volumes

        st = self.settings
        vg = packing.grain_volume
        w = voronoi_volumes(packing) / vg
        if len(packing.contacts):
            pairs, source = packing.contacts, "force-carrying contacts (contacts.dump)"
        else:
            pairs, _ = geometric_contacts(packing, st.gap_tol)
            source = f"geometric contacts, gap <= {st.gap_tol:g} d"
        comp = largest_component(adjacency(pairs, packing.N))
        members = np.flatnonzero(comp)
        n_max = max(1, int(np.floor(st.n_max_fraction * packing.N)))
        n_max = min(n_max, len(members))
        rng = np.random.default_rng(st.seed)
        seeds = members
        if st.n_seeds and st.n_seeds < len(members):
            seeds = np.sort(rng.choice(members, size=st.n_seeds, replace=False))
        # The n-nearest-centre cross-check seeds from any particle, at most euclid_seeds.
        n_euclid = min(st.n_seeds or packing.N, st.euclid_seeds or packing.N)
        all_seeds = np.arange(packing.N)
        if n_euclid < packing.N:
            all_seeds = np.sort(rng.choice(packing.N, size=n_euclid, replace=False))
        b = st.blocks_per_side
        blocks = seed_blocks(packing.positions[seeds], packing.box_lo, packing.box_length, b)
        log.info("N=%d, component %d, seeds %d, n_max %d", packing.N, len(members),
                 len(seeds), n_max)  # fmt: skip
        # Independent-volume surrogates on the same clusters calibrate the jackknife errors.
        # Their stream is not the tie-break's (default_rng(seed)), else values and ranks
        # would correlate.
        surrogate_rng = np.random.default_rng([st.seed, 2])
        surrogates = surrogate_rng.standard_normal((st.surrogates, packing.N))
        fields_ = np.vstack([w, surrogates])
        grid = log_grid(n_max, st.grid_points)  # the surrogates are needed on the fit grid
        moms = cluster_moments(
            fields_,
            pairs,
            packing.positions,
            packing.box_length,
            seeds,
            blocks,
            n_max,
            tie_break=st.tie_break,
            tie_seed=st.seed,
            surrogate_sizes=grid,
        )
        mom = moms[0]
        # W_n of every seed's n-cluster (the clusters of the moments) at the histogram sizes
        sizes = np.array(sorted({int(k) for k in st.histogram_sizes if k <= n_max}), np.int64)
        w_n = np.zeros((len(seeds), 0))
        if sizes.size:
            w_n = cluster_volumes(w, pairs, packing.positions, packing.box_length, seeds,
                                  int(sizes[-1]), st.tie_break, st.seed, sizes=sizes)  # fmt: skip
        samples = {
            "n": np.repeat(sizes, len(seeds)),
            "block": np.tile(blocks, sizes.size),
            "W": w_n.T.reshape(-1),
        }
        truth = surrogates[:, members].var(1, ddof=1)
        fit, var_jk, (mean, var) = _calibrated_fit(moms, truth, packing.N, st)
        e_blocks = seed_blocks(packing.positions[all_seeds], packing.box_lo, packing.box_length,
                               b)  # fmt: skip
        e_moms = euclid_cluster_moments(
            fields_, packing.positions, packing.box_length, all_seeds, e_blocks, n_max,
            surrogate_sizes=grid,
        )  # fmt: skip
        e_fit, e_var_jk, (e_mean, e_var) = _calibrated_fit(
            e_moms, surrogates.var(1, ddof=1), packing.N, st
        )
        table = {
            "n": mom.n,
            "mean_W": mean,
            "mean_W_err": fit["error_scale"] * jackknife_error(mom.jackknife()[0]),
            "var_W": var,
            "var_W_err": fit["error_scale"] * jackknife_error(var_jk),
            "n_clusters": mom.count.sum(0).astype(np.int64),
            "mean_W_euclid": e_mean,
            "var_W_euclid": e_var,
            "var_W_euclid_err": e_fit["error_scale"] * jackknife_error(e_var_jk),
        }
        phi = packing.N * vg / packing.volume
        sk = s_kmin(packing.positions, packing.box_length)
        s2_nmax, s2_nmax_err = var_per_n_at(mom.n, var, var_jk, n_max)
        s2_nmax_err *= fit["error_scale"]
        try:
            plateau = plateau_ratio(mom.n, var, packing.N)
            plateau_err = fit["error_scale"] * plateau_ratio_error(mom.n, var_jk, packing.N)
        except ValueError as exc:  # N < 100, or n_max_fraction < 0.1: no N/100 or N/10
            log.warning("plateau ratio: %s", exc)
            plateau = plateau_err = float("nan")
        # <W_n> = n V_g / phi: the largest relative deviation is a check on the cluster rule.
        mean_dev = float(np.nanmax(np.abs(mean / (mom.n / phi) - 1.0)))
        record = dict(fit)
        record.update(
            fit_status=record.pop("status"),
            sigma2_euclid=e_fit["sigma2"],
            sigma2_euclid_err=e_fit["sigma2_err"],
            error_scale_euclid=e_fit["error_scale"],
            surface_b_euclid=e_fit["surface_b"],
            chi2_dof_euclid=e_fit["chi2_dof"],
            fit_status_euclid=e_fit["status"],
            S_kmin=sk,
            sigma2_sk=sk / phi**2,
            sigma2_nmax=s2_nmax,
            sigma2_nmax_err=s2_nmax_err,
            plateau=plateau,
            plateau_err=plateau_err,
            phi=phi,
            mean_W_dev=mean_dev,
            var_W1=float(var[0]),
            n_seeds=len(seeds),
            n_seeds_euclid=len(all_seeds),
            n_component=len(members),
            n_blocks=int((mom.count.sum(1) > 0).sum()),
            contact_source=source,
            n_contacts=len(pairs),
            cluster_rule=CLUSTER_RULE,
            fit_euclid={k: v for k, v in e_fit.items() if k.startswith("fit_")},
            config=st.as_dict(),
        )
        return FluctuationResult(table, record, samples)
