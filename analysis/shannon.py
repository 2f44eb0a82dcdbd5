"""Shannon entropy of cluster classes of a network (pure numerical core).

Following the paper ("information theory" paragraph; Vink & Barkema's method), clusters of
n connected particles are cut out of the Voronoi network, each is reduced to its
isomorphism class, and the classes are counted:

    p(i) = f_i / m,      H(n) = -lambda sum_i p(i) ln p(i),      s = lim_n [H(n+1) - H(n)],

with lambda = 1 (nats) everywhere in this module. The network is a simple undirected graph
given as unique pairs (M, 2), i < j, of row indices into (N, 3) positions in a periodic
orthorhombic box (M, N: edges and particles; lengths in any one unit).

Cluster growth rule (deterministic given the seed)
---------------------------------------------------
The cluster of size n grown from seed s is s itself followed by the first n - 1 particles
of the list of all other particles sorted by

    1. network (hop) distance from s,
    2. Euclidean minimum-image distance |r_j - r_s|,
    3. the minimum-image displacement (dx, dy, dz) from s, lexicographically,
    4. the row index j.

Keys 2 and 3 are quantised to ``tie_tol`` (default 1e-9) times the mean edge length so that
round-off never breaks a geometric tie. The set is connected (a particle at hop h has a
neighbour at hop h - 1, which comes earlier). Clusters of all sizes are prefixes of one
order per seed. Keys 1-3 are translation invariant, so on a perfect Bravais lattice every
seed grows the same cluster (one class, H = 0); key 4 only matters when two particles sit at
the same displacement from the seed (never in a packing). In a disordered packing key 2
decides among the particles of the last hop shell. A seed whose connected component has
fewer than n particles gives no cluster of size n.

Classes
-------
The cluster's induced subgraph, vertices labelled by their position in the growth order
(seed = 0), is reduced with nauty (``pynauty.certificate``). The class key is
``(n, mark_seed, certificate)``: two clusters share a key only if they are isomorphic (as
vertex-coloured graphs, the seed in its own colour, when ``mark_seed``). A cheap exact
pre-key, the lower-triangular adjacency bitmask rows under the growth labelling, is
deduplicated with numpy first, so nauty runs once per distinct labelled graph.

Sampling seeds, m and m_eff
---------------------------
m seeds are drawn from the N particles with a seeded ``numpy.random.Generator``: without
replacement when m <= N, with replacement when m > N. A repeated seed grows the identical
cluster, so repeats add multinomial noise and no information: the estimators below use each
distinct seed once (counts c_i over the m_eff distinct seeds, m_eff <= N). With m >= N ln N
practically every particle is a seed (a census of the packing). The paper's literal plug-in
p(i) = f_i / m with repeats is also returned (``H_plugin_m``). The ceiling is
H <= ln m_eff, not ln m.

Estimators (counts c_i, M = sum c_i, K = number of classes with c_i > 0)
------------------------------------------------------------------------
- plug-in:       H_ML = ln M - (1/M) sum c_i ln c_i                      (biased low)
- Miller-Madow:  H_MM = H_ML + (K - 1) / (2 M)                            (first-order bias)
- Grassberger:   H_G  = ln M - (1/M) sum c_i G(c_i),
                 G(c) = psi(c) + (1/2) (-1)^c [psi((c + 1)/2) - psi(c/2)]
                 (P. Grassberger, arXiv:physics/0307138, Eq. 35; psi = digamma).
Uncertainty: bootstrap over the distinct seeds (resample m_eff seeds with replacement, the
same resample for every n, so H(n+1) - H(n) keeps its covariance); the error is the standard
deviation of the replicas. Clusters grown from neighbouring seeds overlap and are
correlated, so the effective sample is smaller than m_eff and the bootstrap error is a lower
bound.

Window and entropy density
--------------------------
A size n is *resolved* when the plug-in estimate stays well below the ceiling,

    H_ML(n) <= ln m_eff - margin   and   K(n) <= max_class_fraction * m_eff.

The window is the contiguous run of resolved sizes starting at ``n_start`` (H grows with n,
so it is a prefix of the sizes from n_start). With at least two sizes, s is either the last
difference H(n_hi) - H(n_hi - 1) ("last", the closest to the limit n -> infinity that is
still resolved) or the least-squares slope of H(n) over the window ("fit"). Otherwise s is
NaN and a reason is returned.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pynauty
from scipy.special import digamma

from analysis.graph import prefix_table
from analysis.packing import minimum_image

__all__ = [
    "BIAS_CORRECTIONS",
    "S_ESTIMATORS",
    "ClusterCensus",
    "ShannonResult",
    "canonical_key",
    "draw_seeds",
    "grow_clusters",
    "cluster_bitrows",
    "classify_clusters",
    "cluster_census",
    "entropy_plugin",
    "entropy_miller_madow",
    "entropy_grassberger",
    "entropy",
    "bootstrap_entropy",
    "entropy_window",
    "entropy_density",
    "shannon_entropy",
]

BIAS_CORRECTIONS = ("none", "miller_madow", "grassberger")
S_ESTIMATORS = ("last", "fit")
#: Largest cluster size: keeps the incremental pre-key ids (id * 2^(n-1) + row) in int64.
N_MAX_LIMIT = 40
#: Seeds grown per vectorised block (bounds the memory of the neighbourhood lists).
BLOCK = 8192


# --------------------------------------------------------------------------- graph helpers
def _check_pairs(pairs: np.ndarray, n_points: int) -> np.ndarray:
    pairs = np.asarray(pairs)
    if pairs.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if pairs.ndim != 2 or pairs.shape[1] != 2:
        raise ValueError(f"pairs must have shape (M, 2), got {pairs.shape}")
    pairs = pairs.astype(np.int64)
    if pairs.min() < 0 or pairs.max() >= n_points:
        raise ValueError(
            f"pair indices must lie in [0, {n_points}), got [{pairs.min()}, {pairs.max()}]"
        )
    if np.any(pairs[:, 0] == pairs[:, 1]):
        raise ValueError("pairs contain self-loops (i == j)")
    # Fast path: already i < j, unique and sorted (what voronoi_network returns).
    keys = pairs[:, 0] * n_points + pairs[:, 1]
    if np.all(pairs[:, 0] < pairs[:, 1]) and np.all(keys[1:] > keys[:-1]):
        return pairs
    # Simple graph: sort each pair and drop duplicates (periodic images share a pair).
    return np.unique(np.sort(pairs, axis=1), axis=0)


def _csr(pairs: np.ndarray, n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Symmetric CSR (indptr (N+1,), indices (2M,)) of a simple graph given unique pairs."""
    src = np.concatenate([pairs[:, 0], pairs[:, 1]])
    dst = np.concatenate([pairs[:, 1], pairs[:, 0]])
    order = np.argsort(src, kind="stable")
    indptr = np.zeros(n_points + 1, dtype=np.int64)
    np.cumsum(np.bincount(src, minlength=n_points), out=indptr[1:])
    return indptr, dst[order]


def _gather(indptr: np.ndarray, indices: np.ndarray, nodes: np.ndarray):
    """Neighbours of many nodes at once: (owner position in ``nodes``, neighbour)."""
    starts = indptr[nodes]
    lens = indptr[nodes + 1] - starts
    owner = np.repeat(np.arange(len(nodes)), lens)
    offset = np.arange(int(lens.sum())) - np.repeat(np.cumsum(lens) - lens, lens)
    return owner, indices[starts[owner] + offset]


# --------------------------------------------------------------------------- canonical keys
_BITS_TABLE = 1 << 12
#: Set bits of every r < 2^12 (rows of clusters with n <= 13), larger r computed on demand.
_BITS = [[b for b in range(r.bit_length()) if (r >> b) & 1] for r in range(_BITS_TABLE)]


def _bits(r: int) -> list[int]:
    if r < _BITS_TABLE:
        return _BITS[r]
    return [b for b in range(r.bit_length()) if (r >> b) & 1]


class _TrustedGraph(pynauty.Graph):
    """A ``pynauty.Graph`` built without its per-call validation.

    ``pynauty.Graph.__init__`` checks every vertex and copies every neighbour list through a
    set (~30 us for a 12-vertex graph, five times the nauty call itself). Cluster graphs are
    simple and valid by construction, so this subclass sets the four attributes that
    ``pynauty.certificate`` reads (number_of_vertices, directed, adjacency_dict,
    vertex_coloring) directly. ``tests/test_shannon.py`` checks that it yields the same
    certificates as the public constructor.
    """

    adjacency_dict = None  # shadow the read-only properties of the base class
    vertex_coloring = None

    def __init__(self, n: int, adjacency: dict, coloring: list):  # noqa: D107
        self.number_of_vertices = n
        self.directed = False
        self.adjacency_dict = adjacency
        self.vertex_coloring = coloring


def _key_from_rows(n: int, rows, mark_seed: bool) -> tuple[int, bool, bytes]:
    """Class key of the graph whose vertex k is adjacent to the set bits of rows[k] (< k).

    rows : sequence of n Python ints (row 0 is ignored).
    """
    table = _BITS
    adjacency = {
        k: table[r] if r < _BITS_TABLE else _bits(r) for k, r in enumerate(rows) if k and r
    }
    coloring = [{0}, set(range(1, n))] if (mark_seed and n > 1) else []
    return (n, bool(mark_seed), pynauty.certificate(_TrustedGraph(n, adjacency, coloring)))


def canonical_key(n: int, edges, mark_seed: bool = False) -> tuple[int, bool, bytes]:
    """Isomorphism-class key of a simple graph on vertices 0..n-1.

    edges : (E, 2) int, any order; duplicates and both orientations are allowed (dropped).
    mark_seed : vertex 0 gets its own colour (rooted graphs).
    Returns ``(n, mark_seed, certificate)``: equal keys iff the graphs are isomorphic (as
    coloured graphs when ``mark_seed``).
    """
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    if len(edges) and (edges.min() < 0 or edges.max() >= n):
        raise ValueError(f"edge endpoints must lie in [0, {n})")
    if np.any(edges[:, 0] == edges[:, 1]):
        raise ValueError("self-loops are not allowed")
    rows = [0] * n
    for a, b in {(int(max(e)), int(min(e))) for e in edges.tolist()}:
        rows[a] |= 1 << b
    return _key_from_rows(n, rows, mark_seed)


# --------------------------------------------------------------------------- seeds, growth
def draw_seeds(n_points: int, m: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Draw m seeds among n_points particles; return (distinct seeds (S,), multiplicity (S,)).

    Without replacement for m <= n_points (S = m, multiplicities 1), with replacement for
    m > n_points (S <= n_points, multiplicities sum to m).
    """
    if n_points < 1:
        raise ValueError("need at least one particle")
    if m < 1:
        raise ValueError(f"m must be >= 1, got {m}")
    if m <= n_points:
        seeds = np.sort(rng.choice(n_points, size=m, replace=False))
        return seeds.astype(np.int64), np.ones(m, dtype=np.int64)
    draws = rng.integers(0, n_points, size=m)
    counts = np.bincount(draws, minlength=n_points)
    seeds = np.flatnonzero(counts)
    return seeds.astype(np.int64), counts[seeds].astype(np.int64)


def grow_clusters(
    pairs: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    seeds: np.ndarray,
    n_max: int,
    tie_tol: float = 1e-9,
) -> np.ndarray:
    """Growth order of the cluster of each seed (rule in the module docstring).

    pairs : (M, 2) int network edges; positions : (N, 3); box_length : (3,) periodic box;
    seeds : (S,) int row indices; n_max : largest cluster size.
    Returns order (S, n_max) int64: order[s, k] is the k-th particle of seed s's cluster
    (order[s, 0] = seed), -1 where the seed's component has fewer than k + 1 particles.
    """
    positions = np.asarray(positions, dtype=float)
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {positions.shape}")
    n_points = len(positions)
    box_length = np.asarray(box_length, dtype=float).reshape(3)
    pairs = _check_pairs(pairs, n_points)
    seeds = np.asarray(seeds, dtype=np.int64).reshape(-1)
    if len(seeds) and (seeds.min() < 0 or seeds.max() >= n_points):
        raise ValueError("seed indices out of range")
    if not 1 <= n_max <= N_MAX_LIMIT:
        raise ValueError(f"n_max must lie in [1, {N_MAX_LIMIT}], got {n_max}")
    indptr, indices = _csr(pairs, n_points)
    if len(pairs):
        dr = minimum_image(positions[pairs[:, 1]] - positions[pairs[:, 0]], box_length)
        scale = float(np.linalg.norm(dr, axis=1).mean()) * tie_tol
    else:
        scale = float(box_length.max()) * tie_tol
    order = np.full((len(seeds), n_max), -1, dtype=np.int64)
    for start in range(0, len(seeds), BLOCK):
        block = seeds[start : start + BLOCK]
        order[start : start + len(block)] = _grow_block(
            indptr, indices, positions, box_length, block, n_max, scale
        )
    return order


def _grow_block(indptr, indices, positions, box_length, seeds, n_max, scale) -> np.ndarray:
    n_points = len(positions)
    n_seeds = len(seeds)
    # Reached (seed slot, particle, hop) triples, grown shell by shell, vectorised over seeds
    # (a per-seed Python BFS would dominate the run time).
    r_s, r_v, r_h = [np.arange(n_seeds)], [seeds], [np.zeros(n_seeds, dtype=np.int64)]
    reached_keys = np.sort(np.arange(n_seeds) * n_points + seeds)
    count = np.ones(n_seeds, dtype=np.int64)
    f_s, f_v = np.arange(n_seeds), seeds
    hop = 0
    while len(f_s):
        hop += 1
        need = count[f_s] < n_max
        f_s, f_v = f_s[need], f_v[need]
        if not len(f_s):
            break
        owner, w = _gather(indptr, indices, f_v)
        keys = f_s[owner] * n_points + w
        # From one node per seed (hop 1) the neighbours are already distinct.
        keys = keys if hop == 1 else np.unique(keys)
        pos = np.searchsorted(reached_keys, keys)
        pos[pos == len(reached_keys)] = 0
        keys = keys[reached_keys[pos] != keys]
        f_s, f_v = keys // n_points, keys % n_points
        r_s.append(f_s)
        r_v.append(f_v)
        r_h.append(np.full(len(f_s), hop, dtype=np.int64))
        count += np.bincount(f_s, minlength=n_seeds)
        reached_keys = np.union1d(reached_keys, keys)
    s = np.concatenate(r_s)
    v = np.concatenate(r_v)
    h = np.concatenate(r_h)
    dr = minimum_image(positions[v] - positions[seeds[s]], box_length)
    q = np.rint(dr / scale).astype(np.int64)
    dist = np.rint(np.linalg.norm(dr, axis=1) / scale).astype(np.int64)
    sort = np.lexsort((v, q[:, 2], q[:, 1], q[:, 0], dist, h, s))
    return prefix_table(s[sort], v[sort], n_seeds, n_max)


def cluster_bitrows(order: np.ndarray, pairs: np.ndarray, n_points: int) -> np.ndarray:
    """Lower-triangular adjacency bitmasks of the clusters under their growth labelling.

    order : (S, n_max) from ``grow_clusters``. Returns rows (S, n_max) int64 with bit b of
    rows[s, k] set iff order[s, k] and order[s, b] (b < k) are adjacent. The cluster of size
    n is the graph rows[s, :n] (row 0 is always 0).
    """
    order = np.asarray(order, dtype=np.int64)
    pairs = _check_pairs(pairs, n_points)
    edge_keys = np.sort(pairs[:, 0] * n_points + pairs[:, 1])
    n_seeds, n_max = order.shape
    rows = np.zeros((n_seeds, n_max), dtype=np.int64)
    if not len(edge_keys):
        return rows
    for k in range(1, n_max):
        a = order[:, k : k + 1]
        b = order[:, :k]
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        keys = lo * n_points + hi
        pos = np.searchsorted(edge_keys, keys)
        pos[pos == len(edge_keys)] = 0
        adj = (edge_keys[pos] == keys) & (lo >= 0)
        rows[:, k] = (adj.astype(np.int64) << np.arange(k, dtype=np.int64)).sum(axis=1)
    return rows


@dataclass(frozen=True)
class ClusterCensus:
    """Classes of the clusters grown from a set of distinct seeds.

    n_values : (K,) int cluster sizes; seeds : (S,) distinct seeds; weights : (S,) int
    multiplicities of the seeds among the m draws; class_index : (K, S) int class id of seed
    s's cluster of size n_values[k] (-1: component too small); n_classes : (K,) int;
    keys : per size, the list of class keys (index = class id).
    """

    n_values: np.ndarray
    seeds: np.ndarray
    weights: np.ndarray
    class_index: np.ndarray
    n_classes: np.ndarray
    keys: list

    def counts(self, k: int, weighted: bool = False) -> np.ndarray:
        """Class counts at size n_values[k]: over distinct seeds, or with multiplicities."""
        ci = self.class_index[k]
        valid = ci >= 0
        w = self.weights[valid] if weighted else None
        return np.bincount(ci[valid], weights=w, minlength=self.n_classes[k]).astype(np.int64)


def classify_clusters(
    rows: np.ndarray, valid: np.ndarray, n_values, mark_seed: bool = False
) -> tuple[np.ndarray, np.ndarray, list]:
    """Class id of every cluster prefix.

    rows : (S, n_max) from ``cluster_bitrows``; valid : (S, n_max) bool, order >= 0;
    n_values : sizes to classify (1 <= n <= n_max).
    Returns class_index (K, S) int64 (-1 invalid), n_classes (K,), keys (list of lists).
    Pre-key: ids of distinct labelled prefixes, built incrementally
    id_n = unique(id_{n-1} * 2^(n-1) + rows[:, n-1]); nauty runs once per distinct id.
    """
    rows = np.asarray(rows, dtype=np.int64)
    n_seeds, n_max = rows.shape
    n_values = [int(n) for n in n_values]
    if any(not 1 <= n <= n_max for n in n_values):
        raise ValueError(f"cluster sizes must lie in [1, {n_max}], got {n_values}")
    class_index = np.full((len(n_values), n_seeds), -1, dtype=np.int64)
    n_classes = np.zeros(len(n_values), dtype=np.int64)
    keys_out: list = [[] for _ in n_values]
    slot = {n: k for k, n in enumerate(n_values)}
    ids = np.zeros(n_seeds, dtype=np.int64)
    for n in range(1, max(n_values) + 1):
        if n > 1:
            ids = np.unique((ids << (n - 1)) | rows[:, n - 1], return_inverse=True)[1]
            ids = ids.reshape(-1).astype(np.int64)
        if n not in slot:
            continue
        k = slot[n]
        ok = np.flatnonzero(valid[:, n - 1])
        if not len(ok):
            continue
        uniq, first, inverse = np.unique(ids[ok], return_index=True, return_inverse=True)
        class_of_key: dict = {}
        class_of_prefix = np.empty(len(uniq), dtype=np.int64)
        for u, rep in enumerate(ok[first]):
            key = _key_from_rows(n, rows[rep, :n].tolist(), mark_seed)
            cid = class_of_key.get(key)
            if cid is None:
                cid = class_of_key[key] = len(class_of_key)
                keys_out[k].append(key)
            class_of_prefix[u] = cid
        class_index[k, ok] = class_of_prefix[inverse.reshape(-1)]
        n_classes[k] = len(class_of_key)
    return class_index, n_classes, keys_out


def cluster_census(
    pairs: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    n_values,
    seeds: np.ndarray,
    weights: np.ndarray | None = None,
    mark_seed: bool = False,
) -> ClusterCensus:
    """Grow and classify the clusters of all sizes ``n_values`` from distinct ``seeds``."""
    n_values = np.asarray(sorted({int(n) for n in n_values}), dtype=np.int64)
    seeds = np.asarray(seeds, dtype=np.int64)
    if len(np.unique(seeds)) != len(seeds):
        raise ValueError("seeds must be distinct (pass multiplicities as weights)")
    weights = np.ones(len(seeds), dtype=np.int64) if weights is None else np.asarray(weights)
    n_points = len(positions)
    order = grow_clusters(pairs, positions, box_length, seeds, int(n_values.max()))
    rows = cluster_bitrows(order, pairs, n_points)
    class_index, n_classes, keys = classify_clusters(rows, order >= 0, n_values, mark_seed)
    return ClusterCensus(n_values, seeds, weights.astype(np.int64), class_index, n_classes, keys)


# --------------------------------------------------------------------------- estimators
def _positive(counts) -> np.ndarray:
    c = np.asarray(counts, dtype=float).reshape(-1)
    if np.any(c < 0):
        raise ValueError("counts must be non-negative")
    return c[c > 0]


def entropy_plugin(counts) -> float:
    """H_ML = ln M - (1/M) sum c ln c for class counts c (M = sum c). Nats; NaN if M = 0."""
    c = _positive(counts)
    if not len(c):
        return float("nan")
    total = c.sum()
    return float(np.log(total) - (c * np.log(c)).sum() / total)


def entropy_miller_madow(counts) -> float:
    """H_MM = H_ML + (K - 1) / (2 M), K = number of non-empty classes. Nats."""
    c = _positive(counts)
    if not len(c):
        return float("nan")
    return entropy_plugin(c) + (len(c) - 1) / (2.0 * c.sum())


def entropy_grassberger(counts) -> float:
    """Grassberger (2003) H_G = ln M - (1/M) sum c G(c), integer counts c. Nats."""
    c = _positive(counts)
    if not len(c):
        return float("nan")
    if not np.allclose(c, np.round(c)):
        raise ValueError("Grassberger's estimator needs integer counts")
    sign = np.where(np.round(c) % 2 == 0, 1.0, -1.0)
    g = digamma(c) + 0.5 * sign * (digamma((c + 1) / 2) - digamma(c / 2))
    total = c.sum()
    return float(np.log(total) - (c * g).sum() / total)


def entropy(counts, method: str = "miller_madow") -> float:
    """Entropy of class counts with ``method`` in BIAS_CORRECTIONS ('none' = plug-in)."""
    if method == "none":
        return entropy_plugin(counts)
    if method == "miller_madow":
        return entropy_miller_madow(counts)
    if method == "grassberger":
        return entropy_grassberger(counts)
    raise ValueError(f"bias correction must be one of {BIAS_CORRECTIONS}, got {method!r}")


def bootstrap_entropy(
    census: ClusterCensus, method: str, n_boot: int, rng: np.random.Generator
) -> np.ndarray:
    """Bootstrap replicas (K, n_boot) of H(n): resample the distinct seeds with replacement.

    One resample of the seeds serves all sizes, so differences in n keep their covariance.
    """
    n_seeds = len(census.seeds)
    out = np.full((len(census.n_values), n_boot), np.nan)
    if n_boot == 0 or n_seeds == 0:
        return out
    for b in range(n_boot):
        w = rng.multinomial(n_seeds, np.full(n_seeds, 1.0 / n_seeds))
        for k in range(len(census.n_values)):
            ci = census.class_index[k]
            valid = ci >= 0
            counts = np.bincount(ci[valid], weights=w[valid], minlength=census.n_classes[k])
            out[k, b] = entropy(np.round(counts), method)
    return out


def entropy_window(
    n_values,
    H_plugin,
    n_classes,
    m_eff,
    n_start: int,
    margin: float,
    max_class_fraction: float,
) -> tuple[int | None, int | None, str]:
    """Window [n_lo, n_hi] of resolved sizes (criterion in the module docstring).

    n_values, H_plugin, n_classes, m_eff : (K,) arrays per size (m_eff may be a scalar).
    Returns (n_lo, n_hi, reason); n_lo = n_hi = None with a reason when fewer than two
    consecutive sizes from n_start are resolved; reason is '' when the window is usable.
    """
    n_values = np.asarray(n_values, dtype=np.int64)
    H_plugin = np.asarray(H_plugin, dtype=float)
    n_classes = np.asarray(n_classes, dtype=float)
    m_eff = np.broadcast_to(np.asarray(m_eff, dtype=float), n_values.shape)
    with np.errstate(divide="ignore"):
        ceiling = np.log(m_eff)
    resolved = (
        np.isfinite(H_plugin)
        & (m_eff > 0)
        & (H_plugin <= ceiling - margin)
        & (n_classes <= max_class_fraction * m_eff)
    )
    crit = f"H_plugin <= ln m_eff - {margin:g} and classes <= {max_class_fraction:g} m_eff"
    if n_start not in set(n_values.tolist()):
        return None, None, f"window start n={n_start} is not among the computed sizes"
    n_hi = None
    n = n_start
    by_n = dict(zip(n_values.tolist(), resolved.tolist(), strict=True))
    while by_n.get(n, False):
        n_hi = n
        n += 1
    if n_hi is None:
        return None, None, f"n={n_start} already fails the window criterion ({crit})"
    if n_hi == n_start:
        return None, None, f"only n={n_start} meets the window criterion ({crit}); need two sizes"
    return n_start, n_hi, ""


def entropy_density(
    n_values, H, n_lo: int | None, n_hi: int | None, estimator: str = "last"
) -> float:
    """s from H(n) over [n_lo, n_hi]: 'last' = H(n_hi) - H(n_hi - 1); 'fit' = LSQ slope.

    H may be (K,) or (K, B) (replicas along the last axis); returns a float or (B,) array.
    NaN when there is no window.
    """
    if estimator not in S_ESTIMATORS:
        raise ValueError(f"s estimator must be one of {S_ESTIMATORS}, got {estimator!r}")
    H = np.asarray(H, dtype=float)
    n_values = np.asarray(n_values, dtype=np.int64)
    if n_lo is None or n_hi is None:
        return np.full(H.shape[1:], np.nan) if H.ndim > 1 else float("nan")
    idx = {int(n): k for k, n in enumerate(n_values)}
    if estimator == "last":
        out = H[idx[n_hi]] - H[idx[n_hi - 1]]
    else:
        ks = [idx[n] for n in range(n_lo, n_hi + 1)]
        x = n_values[ks].astype(float)
        x = x - x.mean()
        out = np.tensordot(x, H[ks], axes=(0, 0)) / (x * x).sum()
    return float(out) if np.ndim(out) == 0 else out


# --------------------------------------------------------------------------- driver
@dataclass(frozen=True)
class ShannonResult:
    """Per-size arrays (K,) and the entropy density of one network.

    n, classes, m_eff, H (bias-corrected), H_err (bootstrap std, NaN without replicas),
    H_plugin (plug-in over distinct seeds), H_plugin_m (plug-in with repeats, f_i / m),
    ceiling = ln m_eff; s, s_err, n_lo, n_hi, reason (see ``entropy_window``); m.
    """

    n: np.ndarray
    classes: np.ndarray
    m_eff: np.ndarray
    H: np.ndarray
    H_err: np.ndarray
    H_plugin: np.ndarray
    H_plugin_m: np.ndarray
    ceiling: np.ndarray
    m: int
    s: float
    s_err: float
    n_lo: int | None
    n_hi: int | None
    reason: str


def shannon_entropy(
    pairs: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    n_values,
    seeds: np.ndarray,
    weights: np.ndarray | None = None,
    *,
    mark_seed: bool = False,
    bias_correction: str = "miller_madow",
    n_boot: int = 0,
    rng: np.random.Generator | None = None,
    window_start: int = 4,
    ceiling_margin: float = 2.0,
    max_class_fraction: float = 0.1,
    s_estimator: str = "last",
) -> ShannonResult:
    """H(n) for every size and s over the window, for one network (see module docstring).

    seeds, weights : distinct seeds and multiplicities, e.g. from ``draw_seeds``.
    rng : needed when n_boot > 0.
    """
    if bias_correction not in BIAS_CORRECTIONS:
        raise ValueError(
            f"bias_correction must be one of {BIAS_CORRECTIONS}, got {bias_correction!r}"
        )
    if s_estimator not in S_ESTIMATORS:
        raise ValueError(f"s_estimator must be one of {S_ESTIMATORS}, got {s_estimator!r}")
    census = cluster_census(pairs, positions, box_length, n_values, seeds, weights, mark_seed)
    K = len(census.n_values)
    H = np.empty(K)
    H_pl = np.empty(K)
    H_pl_m = np.empty(K)
    m_eff = np.empty(K, dtype=np.int64)
    for k in range(K):
        c = census.counts(k)
        m_eff[k] = c.sum()
        H[k] = entropy(c, bias_correction)
        H_pl[k] = entropy_plugin(c)
        H_pl_m[k] = entropy_plugin(census.counts(k, weighted=True))
    if n_boot > 0:
        if rng is None:
            raise ValueError("rng is required for bootstrap replicas")
        reps = bootstrap_entropy(census, bias_correction, n_boot, rng)
        H_err = reps.std(axis=1, ddof=1) if n_boot > 1 else np.full(K, np.nan)
    else:
        reps = None
        H_err = np.full(K, np.nan)
    n_lo, n_hi, reason = entropy_window(
        census.n_values,
        H_pl,
        census.n_classes,
        m_eff,
        window_start,
        ceiling_margin,
        max_class_fraction,
    )
    s = entropy_density(census.n_values, H, n_lo, n_hi, s_estimator)
    if reps is not None and n_lo is not None and n_boot > 1:
        s_err = float(
            np.std(entropy_density(census.n_values, reps, n_lo, n_hi, s_estimator), ddof=1)
        )
    else:
        s_err = float("nan")
    with np.errstate(divide="ignore"):
        ceiling = np.log(m_eff.astype(float))
    return ShannonResult(
        n=census.n_values,
        classes=census.n_classes,
        m_eff=m_eff,
        H=H,
        H_err=H_err,
        H_plugin=H_pl,
        H_plugin_m=H_pl_m,
        ceiling=ceiling,
        m=int(census.weights.sum()),
        s=float(s),
        s_err=s_err,
        n_lo=n_lo,
        n_hi=n_hi,
        reason=reason,
    )
