"""Shannon entropy of cluster classes of a network (pure numerical core).

Following the paper ("information theory" paragraph; Vink & Barkema's method), clusters of
n particles are cut out of a network (the Voronoi network, or the contact network), each is
reduced to its isomorphism class, and the classes are counted:

    p(i) = f_i / m,      H(n) = -lambda sum_i p(i) ln p(i),      s = lim_n [H(n+1) - H(n)],

with lambda = 1 (nats) everywhere in this module. The network is a simple undirected graph
(``analysis.graph.as_simple_pairs``: self-pairs dropped, duplicates merged) on (N, 3)
positions in a periodic orthorhombic box (lengths in any one unit).

Cluster rules
-------------
``random_point`` (default; Vink & Barkema's sampling as a secondary account of their paper
describes it - clusters of the n particles nearest to random points in space - since the
full text was not available here: docs/shannon_convergence.md). A point x is drawn uniformly
in the box (seeded ``numpy.random.Generator``); the cluster of size n is the n particles
nearest to x (minimum-image distance, ``scipy.spatial.cKDTree`` with periodic ``boxsize``),
so clusters of all sizes are prefixes of one distance order per point. Every point is an
independent draw, so the class of a cluster is an i.i.d. sample of one fixed distribution
and the multinomial estimators below apply as they stand; the number of distinct clusters is
the number of order-n Voronoi regions of the box (measured on packings: ~150 N at n = 10),
not N, so m >> N draws add information. Sampling bias: a cluster is drawn with probability
proportional to the volume of its order-n Voronoi region (the set of points whose n nearest
particles it is), so clusters in loose regions weigh more than under uniform sampling of
connected n-subsets; this is the spatial measure of the method, not a defect. On the full
Voronoi network (cut 0, the Delaunay graph) such a set is connected (a particle that is not
the nearest to x has a Delaunay neighbour nearer to x); after a face-area cut or on the
contact network a cluster may be disconnected, and it is classified as the graph it is
(nauty handles disconnected graphs).

``grown`` (the paper's "clusters of n contacting particles": connected clusters grown on
the network, after Vink & Barkema, PRL 89, 076405). A start grain is drawn uniformly among
the N grains; the cluster C grows one grain at a time, the grain added being drawn
uniformly among the boundary grains B(C) = {j not in C : j shares a network edge with a
member of C} (``boundary='grains'``, the default), or as the far end of a boundary edge
drawn uniformly (``boundary='edges'``: a grain with c links into C is c times as likely).
The cluster of size n is the first n grains of the growth (prefixes, so one growth serves
every n), always connected; a start grain whose component holds fewer than n grains
(a rattler of the contact network) gives no cluster of size n. Draws are independent
(start grains with replacement, fresh randomness per growth), so the class counts are a
multinomial sample as for random points, and m >> N adds information (the number of
connected n-sets is >> N). Bias: a connected set is drawn with the probability of the
growth histories that build it, not uniformly among connected n-sets (a compact set has
more histories than a chain of the same size); the sampler (``random_growth``) is exact for
its measure (tests/unit/test_shannon.py enumerates it on small graphs).

``deterministic`` (the former rule, kept as an option). A seed particle s grows s followed
by the first n - 1 other particles sorted by (1) hop distance from s on the network, (2)
Euclidean minimum-image distance, (3) the minimum-image displacement (dx, dy, dz), (4) the
row index; keys 2-3 quantised to ``tie_tol`` times the mean edge length. A seed grows one
cluster, so at most N distinct clusters exist (m_eff <= N), and for n below the minimum
degree + 1 the cluster is the seed plus its nearest first-shell neighbours. On a Bravais
lattice every seed grows the same cluster (one class).

Classes
-------
The cluster's induced subgraph is reduced to an exact class key, ``(n, mark_seed, form)``:
equal keys iff the graphs are isomorphic (as vertex-coloured graphs, the seed - the
particle nearest to the point, or the seed particle - in its own colour, when
``mark_seed``). Two exact canonical forms are used:
- *refinement form* (vectorised numpy): colour refinement (1-dimensional Weisfeiler-Lehman:
  a vertex's new colour is a 64-bit hash of its colour and of the multiset of its
  neighbours' colours), each graph stopping at the first round that splits no colour class
  (an isomorphism invariant); when the colours of a graph end all distinct, the adjacency
  matrix with vertices sorted by colour is canonical (isomorphic graphs give the same
  matrix; equal matrices are isomorphic whatever the hashes: a collision can only send a
  graph to nauty);
- *nauty form* (``pynauty.certificate``) for the graphs whose refinement is not discrete
  (graphs with automorphisms, mostly). The two forms never meet: discreteness of the
  refinement is itself an isomorphism invariant.
Labelled duplicates (the same particle set, or the same labelled graph) are removed first,
grouped by 64-bit row hashes and verified row by row (exact); the class table keeps one
form per class and verifies every lookup (a collision raises instead of merging classes).

Estimators (class counts c_i, M = sum c_i, K classes with c_i > 0, f1 classes with c = 1)
-----------------------------------------------------------------------------------------
- plug-in:       H_ML = ln M - (1/M) sum c_i ln c_i                      (biased low)
- Miller-Madow:  H_MM = H_ML + (K - 1) / (2 M)
- Grassberger:   H_G  = ln M - (1/M) sum c_i G(c_i),
                 G(c) = psi(c) + (1/2) (-1)^c [psi((c + 1)/2) - psi(c/2)]
                 (P. Grassberger, arXiv:physics/0307138, Eq. 35; psi = digamma).
- Chao-Shen:     coverage C = 1 - f1/M (f1 = M - 1 if all are singletons), p_i = C c_i / M,
                 H_CS = -sum_i p_i ln p_i / (1 - (1 - p_i)^M)
                 (A. Chao, T.-J. Shen, Environ. Ecol. Stat. 10, 429 (2003)): corrects both
                 the unseen classes (coverage) and the inclusion probability of the seen.
Errors: delete-one-block jackknife over B = b^3 spatial blocks of the box (the block of a
cluster is that of its point, or of its seed particle): clusters from nearby points overlap
and are correlated, and the jackknife keeps that correlation (and the covariance of H(n)
over n, so dH(n) gets its own error).

Window and entropy density
--------------------------
m_eff(n) is the number of distinct clusters (particle sets) among the draws. A size n is
*resolved* when the plug-in estimate stays well below that ceiling,

    H_ML(n) <= ln m_eff(n) - margin   and   K(n) <= max_class_fraction * m_eff(n),

i.e. every class holds on average >= e^margin distinct clusters: the box itself, not only
the sample, resolves the class distribution. The window is the contiguous run of resolved
sizes from ``n_start``. s from the increments dH(n) = H(n) - H(n - 1) over the window:
``plateau`` (default) = the mean of dH(n) over a configured window s_window = (a, b)
(NaN unless n_lo < a and b <= n_hi; the step then uses the last b - a + 1 resolved
increments and says so); ``fixed`` = dH(s_n) at one configured size (NaN unless s_n is
resolved); ``last`` =
dH(n_hi); ``fit`` = least-squares slope of H(n) over the window; ``extrapolate`` =
intercept of a least-squares fit dH(n) = s + a / n over the window (the limit n -> infinity
of the increments if they approach s as 1/n, H(n) = s n + c + O(ln n)).

The limit n -> infinity is not assumed: ``plateau_windows`` gives the plateau over every
reasonable window (every run of >= limit_increments consecutive increments between
limit_n_min and n_hi); their smallest and largest, s_lo and s_hi, bound s two-sidedly
(the window systematic), and ``increment_trend`` (least-squares slope of dH over the last
increments, with its jackknife error) says whether dH has stopped changing (converged: the
slope within trend_sigma errors of zero).

Kernel
------
Vectorised numpy throughout (no compiled extension): adjacency of cluster members by an
open-addressing hash table of the edge keys (``_EdgeSet``, ~1 probe a lookup), colour
refinement and canonical forms on 64-bit adjacency bitmasks ((U, n) arrays, no (U, n, n)
matrices), row hashes by a multiply-xor chain; the classes are the same as those of the
former searchsorted / matrix kernel (only the speed differs, BENCHMARKS.md).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import pynauty
from scipy.spatial import cKDTree
from scipy.special import digamma

from analysis.graph import as_simple_pairs, bfs_shells, csr_graph, neighbour_table, prefix_table
from analysis.packing import minimum_image
from analysis.settings import ConfigSection
from analysis.voronoi import voronoi_network

log = logging.getLogger(__name__)

__all__ = [
    "BIAS_CORRECTIONS",
    "BOUNDARY_RULES",
    "GROWTH_RULES",
    "S_ESTIMATORS",
    "Census",
    "ShannonResult",
    "canonical_key",
    "draw_seeds",
    "grow_clusters",
    "nearest_clusters",
    "random_growth",
    "census_grown",
    "cluster_bitrows",
    "classify_clusters",
    "classify_sets",
    "census_deterministic",
    "census_random_point",
    "entropy_plugin",
    "entropy_miller_madow",
    "entropy_grassberger",
    "entropy_chao_shen",
    "entropy",
    "entropy_window",
    "entropy_density",
    "plateau_windows",
    "increment_trend",
    "entropy_from_census",
    "shannon_entropy",
    "ShannonSettings",
    "readings",
    "growth_options",
    "estimator_options",
    "PackingShannon",
    "PackingShannonResult",
]

BIAS_CORRECTIONS = ("none", "miller_madow", "grassberger", "chao_shen")
S_ESTIMATORS = ("plateau", "fixed", "last", "fit", "extrapolate")
GROWTH_RULES = ("random_point", "grown", "deterministic")
#: Largest cluster size: keeps the incremental pre-key ids (id * 2^(n-1) + row) in int64.
N_MAX_LIMIT = 40
#: Points or seeds handled per vectorised chunk (bounds the memory of the cluster tables).
CHUNK = 1 << 17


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
    vertex_coloring) directly. ``tests/unit/test_shannon.py`` checks that it yields the same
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


def canonical_key(n: int, edges, mark_seed: bool) -> tuple[int, bool, bytes]:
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


# --------------------------------------------------------------------------- refinement form
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_GOLD = np.uint64(0x9E3779B97F4A7C15)
_SALT = np.uint64(0xD6E8FEB86659FD93)


def _mix(x: np.ndarray) -> np.ndarray:
    """splitmix64 finaliser on uint64 arrays (wrapping arithmetic)."""
    x = x + _GOLD
    x = (x ^ (x >> np.uint64(30))) * _M1
    x = (x ^ (x >> np.uint64(27))) * _M2
    return x ^ (x >> np.uint64(31))


def _n_distinct(h: np.ndarray) -> np.ndarray:
    hs = np.sort(h, axis=1)
    return 1 + (hs[:, 1:] != hs[:, :-1]).sum(axis=1)


def _symmetric_rows(rows: np.ndarray) -> np.ndarray:
    """Full adjacency bitmasks (U, n) int64 from lower-triangular ones (bit b < k of row k)."""
    sym = rows.copy()
    n = rows.shape[1]
    for j in range(1, n):
        bits = (rows[:, j : j + 1] >> np.arange(j, dtype=np.int64)) & 1  # (U, j): j ~ b
        sym[:, :j] |= bits << np.int64(j)
    return sym


def refinement_forms(rows: np.ndarray, mark_seed: bool) -> tuple[np.ndarray, np.ndarray]:
    """Canonical forms by colour refinement, for the graphs where it ends discrete.

    rows : (U, n) int64 lower-triangular adjacency bitmasks (vertex 0 = the seed).
    Returns (ok (U,) bool, forms (U, n) int64): row i of a form is the lower-triangular
    bitmask of the vertex of colour rank i (with mark_seed the seed is rank 0). For ok
    graphs (all colours distinct) the form is canonical; for the others it is the graph
    relabelled by colour with ties in input order: isomorphic to the input, not canonical,
    but it removes most of the labelled variety before nauty.

    Kernel: every step works on (U, n) arrays of 64-bit words (the adjacency stays a
    bitmask per vertex): the multiset of a vertex's neighbour colours is summed with one
    masked add per vertex column, and the form is read off the bitmasks; no (U, n, n)
    array is built.
    """
    rows = np.asarray(rows, dtype=np.int64)
    u, n = rows.shape
    sym = _symmetric_rows(rows)
    h = _mix(np.bitwise_count(sym).astype(np.uint64))
    if mark_seed:
        h[:, 0] = _mix(h[:, 0] ^ _SALT)
    count = _n_distinct(h)
    # Each graph stops at the first round that splits no colour class (an isomorphism
    # invariant), so the final colours, and the order they give, are those of the graph
    # alone and not of the batch it came in.
    act = np.flatnonzero(count < n)
    for _ in range(n):
        if not len(act):
            break
        ha = h[act]
        sa = sym[act]
        g = _mix(ha ^ _SALT)
        acc = np.zeros_like(ha)
        for w in range(n):
            acc += ((sa >> np.int64(w)) & 1).astype(np.uint64) * g[:, w : w + 1]
        ha = _mix(ha * _M1 + acc)
        c = _n_distinct(ha)
        grew = c > count[act]
        h[act[grew]] = ha[grew]
        count[act[grew]] = c[grew]
        act = act[grew & (c < n)]
    ok = count == n
    if mark_seed:
        h[:, 0] = 0  # the seed (its own colour) first; the order of the others is unchanged
    perm = np.argsort(h, axis=1, kind="stable")  # perm[:, i]: vertex of colour rank i
    sp = np.take_along_axis(sym, perm, axis=1)  # neighbours of the vertex of rank i
    forms = np.zeros((u, n), dtype=np.int64)
    for j in range(n - 1):
        bit = (sp[:, j + 1 :] >> perm[:, j : j + 1]) & 1  # rank i > j adjacent to rank j
        forms[:, j + 1 :] |= bit << np.int64(j)
    return ok, forms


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


def _check_positions(positions, box_length):
    positions = np.asarray(positions, dtype=float)
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {positions.shape}")
    return positions, np.asarray(box_length, dtype=float).reshape(3)


def grow_clusters(
    pairs: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    seeds: np.ndarray,
    n_max: int,
    tie_tol: float = 1e-9,
) -> np.ndarray:
    """Growth order of the ``deterministic`` rule (module docstring) of each seed.

    pairs : (M, 2) int network edges; positions : (N, 3); box_length : (3,) periodic box;
    seeds : (S,) int row indices; n_max : largest cluster size.
    Returns order (S, n_max) int64: order[s, k] is the k-th particle of seed s's cluster
    (order[s, 0] = seed), -1 where the seed's component has fewer than k + 1 particles.
    """
    positions, box_length = _check_positions(positions, box_length)
    n_points = len(positions)
    pairs = as_simple_pairs(pairs, n_points)
    seeds = np.asarray(seeds, dtype=np.int64).reshape(-1)
    if not 1 <= n_max <= N_MAX_LIMIT:
        raise ValueError(f"n_max must lie in [1, {N_MAX_LIMIT}], got {n_max}")
    if len(pairs):
        dr = minimum_image(positions[pairs[:, 1]] - positions[pairs[:, 0]], box_length)
        scale = float(np.linalg.norm(dr, axis=1).mean()) * tie_tol
    else:
        scale = float(box_length.max()) * tie_tol
    s, v, h = bfs_shells(csr_graph(pairs, n_points), seeds, n_max)
    # The ordering key of this rule: hop, quantised distance, displacement, row index.
    dr = minimum_image(positions[v] - positions[seeds[s]], box_length)
    q = np.rint(dr / scale).astype(np.int64)
    dist = np.rint(np.linalg.norm(dr, axis=1) / scale).astype(np.int64)
    sort = np.lexsort((v, q[:, 2], q[:, 1], q[:, 0], dist, h, s))
    return prefix_table(s[sort], v[sort], len(seeds), n_max)


def nearest_clusters(
    tree: cKDTree, points: np.ndarray, n_max: int
) -> tuple[np.ndarray, np.ndarray]:
    """The ``random_point`` rule: the n_max particles nearest to each point, by distance.

    tree : ``cKDTree`` of the positions wrapped into [0, L) with ``boxsize=L`` (periodic);
    points : (S, 3) in the same frame. Returns order (S, n_max) int64 (order[s, :n] is the
    cluster of size n of point s; ties of distance, of measure zero, as the tree returns).
    """
    _, idx = tree.query(points, k=n_max)
    return np.asarray(idx, dtype=np.int64).reshape(len(points), n_max)


#: Boundary measures of the ``grown`` rule: each step adds a grain drawn uniformly among the
#: cluster's boundary grains, or the far end of a boundary edge drawn uniformly.
BOUNDARY_RULES = ("grains", "edges")
#: Candidate (member, neighbour slot) pairs tried per cluster and round of the sampler.
_TRIES = 8
#: Rounds of vectorised rejection before the rest of the clusters is drawn exactly.
_ROUNDS = 24


def random_growth(
    table: np.ndarray,
    degree: np.ndarray,
    seeds: np.ndarray,
    n_max: int,
    rng: np.random.Generator,
    boundary: str = "grains",
) -> np.ndarray:
    """Growth order of the ``grown`` rule (module docstring) from each seed grain.

    table, degree : ``analysis.graph.neighbour_table`` of the network (N, d_max), (N,);
    seeds : (S,) int start grains; n_max : final size; boundary : 'grains' (the grain added
    is uniform over the boundary grains B(C) = {j not in C : j adjacent to C}) or 'edges'
    (uniform over the boundary edges {(i, j) : i in C, j not in C, i ~ j}, so a grain with
    c links into C is c times as likely).
    Returns order (S, n_max) int64: order[s, :k] is the cluster of size k grown from
    seeds[s] (order[s, 0] = seed); -1 from the size where the seed's component is exhausted.

    Sampler (exact for both measures, vectorised over clusters): a candidate is a member
    drawn uniformly among the k members and a slot uniformly among d_max, so every
    (member, neighbour) pair has probability 1 / (k d_max); it is rejected if the slot is
    empty or the neighbour is a member, so an accepted pair is uniform over the boundary
    edges ('edges'); for 'grains' it is further accepted with probability 1/c, c the
    number of members adjacent to the neighbour, which makes every boundary grain equally
    likely. A round draws ``_TRIES`` candidates per cluster; the first valid one is a
    uniform boundary edge (the first success of i.i.d. tries is distributed as one try
    conditioned on success), and for 'grains' it is kept with probability 1/c, else the
    cluster waits for the next round. Clusters still unserved after ``_ROUNDS`` rounds
    (small boundaries, exhausted components) draw from their explicitly listed boundary
    with the same measure. Cost per step ~ S (k + k d_max / rounds), no per-cluster
    Python loop but for that remainder.
    """
    if boundary not in BOUNDARY_RULES:
        raise ValueError(f"boundary must be one of {BOUNDARY_RULES}, got {boundary!r}")
    table = np.asarray(table, dtype=np.int64)
    degree = np.asarray(degree, dtype=np.int64)
    seeds = np.asarray(seeds, dtype=np.int64).reshape(-1)
    n_points, d_max = table.shape
    if len(seeds) and (seeds.min() < 0 or seeds.max() >= n_points):
        raise ValueError("seed indices out of range")
    if not 1 <= n_max <= N_MAX_LIMIT:
        raise ValueError(f"n_max must lie in [1, {N_MAX_LIMIT}], got {n_max}")
    order = np.full((len(seeds), n_max), -1, dtype=np.int64)
    order[:, 0] = seeds
    live = np.flatnonzero(degree[seeds] > 0)
    if boundary == "grains":
        i = np.repeat(np.arange(n_points, dtype=np.int64), degree)
        j = table[table >= 0]
        edges = _EdgeSet(np.unique(np.minimum(i, j) * n_points + np.maximum(i, j)))
    for k in range(1, n_max):
        pending = live
        for _ in range(_ROUNDS):
            if not len(pending):
                break
            p = len(pending)
            r = rng.integers(0, k, size=(p, _TRIES))
            slot = rng.integers(0, d_max, size=(p, _TRIES))
            u = rng.random(p)
            mem = order[pending, :k]  # (p, k)
            cand = table[np.take_along_axis(mem, r, axis=1), slot]  # (p, T), -1 empty
            ok = cand >= 0
            ok &= ~(cand[:, :, None] == mem[:, None, :]).any(axis=2)
            hit = ok.any(axis=1)
            # the first valid try of a cluster is distributed as one uniform boundary edge
            pick = cand[np.arange(p), np.argmax(ok, axis=1)]
            if boundary == "grains" and k > 1:
                # c = members adjacent to the picked grain (>= 1 where hit): accept w.p. 1/c
                lo, hi = np.minimum(mem, pick[:, None]), np.maximum(mem, pick[:, None])
                c = edges.contains(np.where(hit[:, None], lo * n_points + hi, -2)).sum(axis=1)
                hit &= u * c < 1.0
            order[pending[hit], k] = pick[hit]
            pending = pending[~hit]
        for row in pending:  # exact draw from the explicit boundary
            mem = order[row, :k]
            nb = table[mem]
            nb = nb[(nb >= 0) & ~np.isin(nb, mem)]
            if not len(nb):
                continue  # component exhausted: the cluster stops at size k
            if boundary == "grains":
                nb = np.unique(nb)
            order[row, k] = nb[rng.integers(0, len(nb))]
        live = live[order[live, k] >= 0]
    return order


def _periodic_tree(positions, box_length) -> cKDTree:
    wrapped = np.mod(positions, box_length)
    wrapped[wrapped >= box_length] = 0.0  # np.mod(-tiny, L) rounds to L
    return cKDTree(wrapped, boxsize=box_length)


def cluster_bitrows(order: np.ndarray, pairs: np.ndarray, n_points: int) -> np.ndarray:
    """Lower-triangular adjacency bitmasks of the clusters under their labelling.

    order : (S, n) member table (-1 = absent). Returns rows (S, n) int64 with bit b of
    rows[s, k] set iff order[s, k] and order[s, b] (b < k) are adjacent. The cluster of
    size n is the graph rows[s, :n] (row 0 is always 0).
    """
    order = np.asarray(order, dtype=np.int64)
    edge_keys = _edge_keys(pairs, n_points)
    return _bitrows(order, edge_keys, n_points)


def _edge_keys(pairs, n_points) -> np.ndarray:
    e = as_simple_pairs(pairs, n_points)
    return e[:, 0] * n_points + e[:, 1]


class _EdgeSet:
    """Membership test of edge keys lo * N + hi: an open-addressing hash table.

    The keys sit in a table of 2^b >= 4 E slots (linear probing, Fibonacci hashing of the
    key), so a lookup costs ~1.2 probes instead of the ~log2(E) of a binary search.
    ``contains`` is exact (keys are compared, not hashes).
    """

    def __init__(self, keys: np.ndarray):
        keys = np.asarray(keys, dtype=np.int64)
        self.bits = max(4, int(4 * max(len(keys), 1) - 1).bit_length())
        size = 1 << self.bits
        self.mask = np.int64(size - 1)
        self.table = np.full(size, -1, dtype=np.int64)
        slot = self._slot(keys)
        pending = np.arange(len(keys))
        while len(pending):
            sl = slot[pending]
            free = self.table[sl] == -1
            self.table[sl[free]] = keys[pending[free]]  # one of the colliding writes lands
            placed = self.table[sl] == keys[pending]
            pending = pending[~placed]
            slot[pending] = (slot[pending] + 1) & self.mask

    def _slot(self, keys: np.ndarray) -> np.ndarray:
        # multiplicative (Fibonacci) hashing: the top bits of key * 2^64 / golden ratio
        h = keys.astype(np.uint64) * _GOLD
        return (h >> np.uint64(64 - self.bits)).astype(np.int64)

    def contains(self, keys: np.ndarray) -> np.ndarray:
        """Boolean array of keys.shape: key in the set (keys >= 0)."""
        flat = np.asarray(keys, dtype=np.int64).reshape(-1)
        out = np.zeros(len(flat), dtype=bool)
        pos = self._slot(flat)
        act = np.arange(len(flat))
        while len(act):
            t = self.table[pos]
            hit = t == flat[act]
            out[act[hit]] = True
            more = ~hit & (t != -1)
            act, pos = act[more], (pos[more] + 1) & self.mask
        return out.reshape(np.shape(keys))


def _bitrows(order, edge_keys, n_points) -> np.ndarray:
    """Lower-triangular bitmasks (S, n) of the clusters ``order`` (see ``cluster_bitrows``).

    edge_keys : sorted edge keys (``_edge_keys``) or an ``_EdgeSet`` of them.
    """
    n_seeds, n_max = order.shape
    rows = np.zeros((n_seeds, n_max), dtype=np.int64)
    edges = edge_keys if isinstance(edge_keys, _EdgeSet) else _EdgeSet(edge_keys)
    if not (edges.table >= 0).any():
        return rows
    for k in range(1, n_max):
        a = order[:, k : k + 1]
        b = order[:, :k]
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        adj = edges.contains(np.where(lo >= 0, lo * n_points + hi, -2)) & (lo >= 0)
        rows[:, k] = (adj.astype(np.int64) << np.arange(k, dtype=np.int64)).sum(axis=1)
    return rows


# --------------------------------------------------------------------------- classification
def _void_rows(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    return a.view(np.dtype((np.void, a.dtype.itemsize * a.shape[1]))).reshape(-1)


def _unique_rows(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact (first index, inverse) of the distinct rows of a (S, n) int64.

    Rows are grouped by a 64-bit hash (one fast integer sort) and the grouping is verified
    row by row; only on a hash collision are the rows sorted as bytes instead.
    """
    _, first, inv = np.unique(_hash_rows(a), return_index=True, return_inverse=True)
    inv = inv.reshape(-1)
    if not np.array_equal(a, a[first][inv]):
        _, first, inv = np.unique(_void_rows(a), return_index=True, return_inverse=True)
        inv = inv.reshape(-1)
    return first, inv


class ClassRegistry:
    """Class ids of one cluster size n, in order of first appearance.

    Refinement forms are kept as a sorted table of their 64-bit hashes with one stored form
    per class (every lookup is verified against it); nauty certificates in a dict.
    """

    def __init__(self, n: int, mark_seed: bool):
        self.n = n
        self.mark_seed = bool(mark_seed)
        self.n_classes = 0
        self._nauty: dict = {}
        self._hash = np.zeros(0, dtype=np.uint64)  # sorted
        self._hash_id = np.zeros(0, dtype=np.int64)
        self._forms = np.zeros((0, n), dtype=np.int64)  # by class id (nauty classes: 0)

    def _new_ids(self, k: int, forms: np.ndarray | None = None) -> np.ndarray:
        ids = np.arange(self.n_classes, self.n_classes + k, dtype=np.int64)
        self.n_classes += k
        if self.n_classes > len(self._forms):  # grow the buffer geometrically
            grown = np.zeros((max(2 * len(self._forms), self.n_classes, 64), self.n), np.int64)
            grown[: len(self._forms)] = self._forms
            self._forms = grown
        if forms is not None:
            self._forms[ids] = forms
        return ids

    def _refined_ids(self, forms: np.ndarray) -> np.ndarray:
        """Class ids of distinct canonical forms (F, n)."""
        h = _hash_rows(forms)
        ids = np.empty(len(h), dtype=np.int64)
        found = np.zeros(len(h), dtype=bool)
        if len(self._hash):
            pos = np.minimum(np.searchsorted(self._hash, h), len(self._hash) - 1)
            found = self._hash[pos] == h
            ids[found] = self._hash_id[pos[found]]
        new = np.flatnonzero(~found)
        if len(new):
            if len(np.unique(h[new])) != len(new):
                raise RuntimeError("64-bit hash collision between canonical forms")
            ids[new] = self._new_ids(len(new), forms[new])
            order = np.argsort(np.concatenate([self._hash, h[new]]), kind="stable")
            self._hash = np.concatenate([self._hash, h[new]])[order]
            self._hash_id = np.concatenate([self._hash_id, ids[new]])[order]
        if not np.array_equal(self._forms[ids], forms):
            raise RuntimeError("64-bit hash collision between canonical forms")
        return ids

    def _nauty_id(self, rows) -> int:
        key = _key_from_rows(self.n, rows, self.mark_seed)
        cid = self._nauty.get(key)
        if cid is None:
            cid = self._nauty[key] = int(self._new_ids(1)[0])
        return cid

    def classify(self, rows: np.ndarray) -> np.ndarray:
        """Class id (U,) of each graph rows (U, n) (lower-triangular bitmasks, vertex 0 seed)."""
        n = self.n
        rows = np.asarray(rows, dtype=np.int64).reshape(-1, n)
        if not len(rows):
            return np.empty(0, dtype=np.int64)
        first, inverse = _unique_rows(rows)
        labelled = rows[first]
        cls = np.empty(len(labelled), dtype=np.int64)
        ok, forms = refinement_forms(labelled, self.mark_seed)
        if ok.any():
            f_first, f_inv = _unique_rows(forms[ok])
            cls[ok] = self._refined_ids(forms[ok][f_first])[f_inv]
        if not ok.all():
            g_first, g_inv = _unique_rows(forms[~ok])
            graphs = forms[~ok][g_first]
            g_ids = np.array([self._nauty_id(g.tolist()) for g in graphs], dtype=np.int64)
            cls[~ok] = g_ids[g_inv]
        return cls[inverse]


def classify_clusters(
    rows: np.ndarray, valid: np.ndarray, n_values, mark_seed: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Class id of every cluster prefix of a member table under its own labelling.

    rows : (S, n_max) from ``cluster_bitrows``; valid : (S, n_max) bool, order >= 0;
    n_values : sizes to classify (1 <= n <= n_max).
    Returns class_index (K, S) int64 (-1 invalid) and n_classes (K,).
    """
    rows = np.asarray(rows, dtype=np.int64)
    n_seeds, n_max = rows.shape
    n_values = [int(n) for n in n_values]
    if any(not 1 <= n <= n_max for n in n_values):
        raise ValueError(f"cluster sizes must lie in [1, {n_max}], got {n_values}")
    class_index = np.full((len(n_values), n_seeds), -1, dtype=np.int64)
    n_classes = np.zeros(len(n_values), dtype=np.int64)
    for k, n in enumerate(n_values):
        reg = ClassRegistry(n, mark_seed)
        ok = np.flatnonzero(valid[:, n - 1])
        class_index[k, ok] = reg.classify(rows[ok, :n])
        n_classes[k] = reg.n_classes
    return class_index, n_classes


def _set_labelling(order: np.ndarray, mark_seed: bool) -> np.ndarray:
    """Members of each cluster in a labelling that depends on the particle set only."""
    if mark_seed and order.shape[1] > 1:
        return np.concatenate([order[:, :1], np.sort(order[:, 1:], axis=1)], axis=1)
    return np.sort(order, axis=1)


def _hash_rows(a: np.ndarray) -> np.ndarray:
    """64-bit hash (S,) of the rows of a (S, n) int64: a multiply-xor chain over the
    columns, one splitmix64 at the end. Every use verifies equality exactly, so the hash
    only has to spread the rows, not to be collision-free."""
    a = np.ascontiguousarray(a)
    h = np.full(len(a), _GOLD, dtype=np.uint64)
    for col in a.view(np.uint64).T:
        h = (h ^ col) * _M1
    return _mix(h)


def classify_sets(
    order: np.ndarray, rows: np.ndarray, registry: ClassRegistry
) -> tuple[np.ndarray, np.ndarray]:
    """Class ids (S,) of the clusters order (S, n) and the 64-bit hashes of their sets.

    rows : (S, n) their bitmasks under the order's labelling (``cluster_bitrows``; vertex 0
    is the seed). A particle set drawn from several points is classified once.
    """
    members = _set_labelling(np.asarray(order, dtype=np.int64), registry.mark_seed)
    first, inverse = _unique_rows(members)
    ids = registry.classify(np.asarray(rows)[first])
    return ids[inverse], _hash_rows(members[first])


# --------------------------------------------------------------------------- census
def _blocks(points: np.ndarray, box_length: np.ndarray, per_side: int) -> np.ndarray:
    """Block index (S,) in [0, b^3) of points on a b x b x b grid of the periodic box."""
    frac = np.mod(points / box_length, 1.0)
    cell = np.minimum((frac * per_side).astype(np.int64), per_side - 1)
    return (cell[:, 0] * per_side + cell[:, 1]) * per_side + cell[:, 2]


@dataclass
class Census:
    """Class counts of the clusters of every size, per spatial block.

    n_values : (K,) sizes; rule : cluster rule; m : draws (points, or seed draws);
    n_blocks : B; counts[k] : (C_k,) int total count of each class at size n_values[k];
    block_counts[k] : (3, L) int rows (block, class, count) of the non-zero entries;
    m_eff : (K,) distinct clusters (particle sets) among the draws; n_samples : (K,) draws
    that gave a cluster of that size; counts_m : per size the counts with seed repeats
    (deterministic rule, f_i / m of the paper; None for random_point, where every draw is
    its own sample).
    """

    n_values: np.ndarray
    rule: str
    m: int
    n_blocks: int
    counts: list = field(default_factory=list)
    block_counts: list = field(default_factory=list)
    m_eff: np.ndarray | None = None
    n_samples: np.ndarray | None = None
    counts_m: list | None = None

    @property
    def n_classes(self) -> np.ndarray:
        return np.array([len(c) for c in self.counts], dtype=np.int64)


def _reduce_block_counts(parts: list, n_classes: int) -> tuple[np.ndarray, np.ndarray]:
    if not parts:
        return np.zeros(n_classes, dtype=np.int64), np.zeros((3, 0), dtype=np.int64)
    key = np.concatenate([p[0] for p in parts])
    cnt = np.concatenate([p[1] for p in parts])
    uk, inv = np.unique(key, return_inverse=True)
    uc = np.bincount(inv.reshape(-1), weights=cnt).astype(np.int64)
    blk, cid = np.divmod(uk, np.int64(1) << 40)
    total = np.bincount(cid, weights=uc, minlength=n_classes).astype(np.int64)
    return total, np.stack([blk, cid, uc])


def _block_part(blk: np.ndarray, cid: np.ndarray, weights=None):
    key = (blk.astype(np.int64) << 40) | cid
    uk, inv = np.unique(key, return_inverse=True)
    w = np.bincount(inv.reshape(-1), weights=weights, minlength=len(uk))
    return uk, np.round(w).astype(np.int64)


def census_random_point(
    pairs: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    n_values,
    m: int,
    rng: np.random.Generator,
    mark_seed: bool,
    blocks_per_side: int,
    chunk: int = CHUNK,
    snapshots=None,
) -> Census | list[Census]:
    """Classes of the clusters of the ``random_point`` rule at m uniform points (all n).

    snapshots : optional sorted draw counts <= m; then the censuses of the first m' draws
    for every m' in snapshots (and m) are returned as a list, from one pass (the draws of a
    smaller m' are a prefix of those of a larger one: a convergence study in m).
    """
    positions, box_length = _check_positions(positions, box_length)
    n_values = _check_sizes(n_values, len(positions), m)
    tree = _periodic_tree(positions, box_length)
    n_max = int(n_values.max())

    def draw(size):
        pts = rng.random((size, 3)) * box_length
        return nearest_clusters(tree, pts, n_max), pts

    return _census_of_draws(
        draw, pairs, len(positions), box_length, n_values, m, "random_point",
        mark_seed, blocks_per_side, chunk, snapshots,
    )  # fmt: skip


def census_grown(
    pairs: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    n_values,
    m: int,
    rng: np.random.Generator,
    mark_seed: bool,
    blocks_per_side: int,
    boundary: str = "grains",
    chunk: int = CHUNK,
    snapshots=None,
) -> Census | list[Census]:
    """Classes of the clusters of the ``grown`` rule from m uniform seed grains (all n).

    Each draw is an independent seed grain (uniform over the N grains, with replacement)
    and its cluster is grown by ``random_growth`` with ``boundary``; the cluster of size n
    is the first n grains of the growth, so one growth serves every n. A seed whose
    component holds fewer than n grains (a rattler of the contact network) gives no cluster
    of size n (``n_samples`` counts those that do). Blocks: the seed grain's position.
    snapshots : as for ``census_random_point``.
    """
    positions, box_length = _check_positions(positions, box_length)
    n_points = len(positions)
    n_values = _check_sizes(n_values, n_points, m)
    if boundary not in BOUNDARY_RULES:
        raise ValueError(f"boundary must be one of {BOUNDARY_RULES}, got {boundary!r}")
    table, degree = neighbour_table(csr_graph(pairs, n_points))
    n_max = int(n_values.max())

    def draw(size):
        seeds = rng.integers(0, n_points, size=size)
        return random_growth(table, degree, seeds, n_max, rng, boundary), positions[seeds]

    return _census_of_draws(
        draw, pairs, n_points, box_length, n_values, m, "grown",
        mark_seed, blocks_per_side, chunk, snapshots,
    )  # fmt: skip


def _check_sizes(n_values, n_points: int, m: int) -> np.ndarray:
    n_values = np.asarray(sorted({int(n) for n in n_values}), dtype=np.int64)
    if not len(n_values) or n_values.min() < 1 or n_values.max() > min(N_MAX_LIMIT, n_points):
        raise ValueError(
            f"cluster sizes must lie in [1, min({N_MAX_LIMIT}, N)], got {n_values.tolist()}"
        )
    if m < 1:
        raise ValueError(f"m must be >= 1, got {m}")
    return n_values


def _census_of_draws(
    draw, pairs, n_points, box_length, n_values, m, rule, mark_seed, blocks_per_side, chunk,
    snapshots,
):  # fmt: skip
    """The census loop shared by the rules whose draws are independent clusters.

    draw(size) -> (order (size, n_max) int64 with -1 where a cluster stops, anchors
    (size, 3): the point that assigns each draw to a jackknife block).
    """
    stops = sorted({int(x) for x in (snapshots or []) if 0 < int(x) < m} | {int(m)})
    edge_keys = _EdgeSet(_edge_keys(pairs, n_points))
    regs = [ClassRegistry(int(n), mark_seed) for n in n_values]
    parts: list = [[] for _ in n_values]
    hashes: list = [[] for _ in n_values]  # per size: distinct-set hashes of each chunk
    n_samples = np.zeros(len(n_values), dtype=np.int64)
    out = []
    lo = 0
    for stop in stops:
        while lo < stop:
            size = min(chunk, stop - lo)
            lo += size
            order, anchors = draw(size)
            rows = _bitrows(order, edge_keys, n_points)  # once for all n: prefixes
            blk = _blocks(anchors, box_length, blocks_per_side)
            for k, n in enumerate(n_values):
                ok = order[:, n - 1] >= 0
                sel = slice(None) if ok.all() else ok
                cid, h = classify_sets(order[sel, :n], rows[sel, :n], regs[k])
                parts[k].append(_block_part(blk[sel], cid))
                hashes[k].append(h)  # merged once per snapshot, not per chunk
                n_samples[k] += int(ok.sum())
        census = Census(n_values, rule, int(stop), blocks_per_side**3)
        for k in range(len(n_values)):
            total, bc = _reduce_block_counts(parts[k], regs[k].n_classes)
            parts[k] = [(bc[0] << 40 | bc[1], bc[2])]  # keep the reduced form
            census.counts.append(total)
            census.block_counts.append(bc)
        hashes = [[np.unique(np.concatenate(h))] for h in hashes]
        census.m_eff = np.array([len(h[0]) for h in hashes], dtype=np.int64)
        census.n_samples = n_samples.copy()
        out.append(census)
    return out if snapshots is not None else out[-1]


def census_deterministic(
    pairs: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    n_values,
    seeds: np.ndarray,
    weights: np.ndarray | None = None,
    *,
    mark_seed: bool,
    blocks_per_side: int,
) -> Census:
    """Classes of the ``deterministic`` clusters grown from distinct ``seeds`` (all n).

    weights : multiplicity of each seed among the m draws (``draw_seeds``); the counts use
    each distinct seed once (a repeated seed is the same cluster), ``counts_m`` the repeats.
    """
    positions, box_length = _check_positions(positions, box_length)
    n_points = len(positions)
    n_values = np.asarray(sorted({int(n) for n in n_values}), dtype=np.int64)
    seeds = np.asarray(seeds, dtype=np.int64).reshape(-1)
    if len(np.unique(seeds)) != len(seeds):
        raise ValueError("seeds must be distinct (pass multiplicities as weights)")
    if len(seeds) and (seeds.min() < 0 or seeds.max() >= n_points):
        raise ValueError("seed indices out of range")
    weights = np.ones(len(seeds), dtype=np.int64) if weights is None else np.asarray(weights)
    order = grow_clusters(pairs, positions, box_length, seeds, int(n_values.max()))
    rows = cluster_bitrows(order, pairs, n_points)
    class_index, n_classes = classify_clusters(rows, order >= 0, n_values, mark_seed)
    blk = _blocks(positions[seeds], box_length, blocks_per_side)
    census = Census(n_values, "deterministic", int(weights.sum()), blocks_per_side**3)
    census.counts_m = []
    for k in range(len(n_values)):
        ci = class_index[k]
        ok = ci >= 0
        total, bc = _reduce_block_counts([_block_part(blk[ok], ci[ok])], int(n_classes[k]))
        census.counts.append(total)
        census.block_counts.append(bc)
        census.counts_m.append(
            np.bincount(ci[ok], weights=weights[ok], minlength=n_classes[k]).astype(np.int64)
        )
    census.n_samples = np.array([c.sum() for c in census.counts], dtype=np.int64)
    census.m_eff = census.n_samples.copy()
    return census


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


def entropy_chao_shen(counts) -> float:
    """Chao-Shen (2003) coverage-adjusted entropy of integer class counts. Nats.

    C = 1 - f1 / M (f1 singletons; f1 = M - 1 when every class is a singleton),
    p_i = C c_i / M, H = -sum p_i ln p_i / (1 - (1 - p_i)^M).
    """
    c = _positive(counts)
    if not len(c):
        return float("nan")
    total = c.sum()
    f1 = float((c == 1).sum())
    if f1 == total:
        f1 = total - 1.0
    p = (1.0 - f1 / total) * c / total
    with np.errstate(divide="ignore", invalid="ignore"):
        incl = -np.expm1(total * np.log1p(-p))  # 1 - (1 - p)^M, accurate for small p
        terms = np.where(p > 0, -p * np.log(p) / incl, 0.0)
    return float(terms.sum())


def entropy(counts, method: str = "miller_madow") -> float:
    """Entropy of class counts with ``method`` in BIAS_CORRECTIONS ('none' = plug-in)."""
    if method == "none":
        return entropy_plugin(counts)
    if method == "miller_madow":
        return entropy_miller_madow(counts)
    if method == "grassberger":
        return entropy_grassberger(counts)
    if method == "chao_shen":
        return entropy_chao_shen(counts)
    raise ValueError(f"bias correction must be one of {BIAS_CORRECTIONS}, got {method!r}")


def jackknife_entropy(census: Census, method: str) -> np.ndarray:
    """Delete-one-block replicas (K, B') of H(n): block b's clusters removed, B' blocks used.

    Every size uses the same blocks, so differences in n keep their covariance.
    """
    used = np.unique(np.concatenate([bc[0] for bc in census.block_counts] + [np.zeros(0, int)]))
    out = np.full((len(census.n_values), len(used)), np.nan)
    for k, (total, bc) in enumerate(zip(census.counts, census.block_counts, strict=True)):
        for j, b in enumerate(used):
            sel = bc[0] == b
            c = total.copy()
            c[bc[1, sel]] -= bc[2, sel]
            out[k, j] = entropy(c, method)
    return out


def jackknife_error(replicas: np.ndarray) -> np.ndarray:
    """sqrt((B-1)/B sum_b (x_b - mean x)^2) along the last axis; NaN with fewer than 2."""
    x = np.asarray(replicas, dtype=float)
    b = x.shape[-1]
    if b < 2:
        return np.full(x.shape[:-1], np.nan)
    dev = x - x.mean(axis=-1, keepdims=True)
    return np.sqrt((b - 1) / b * np.sum(dev * dev, axis=-1))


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
    n_values,
    H,
    n_lo: int | None,
    n_hi: int | None,
    estimator: str = "last",
    s_n: int | None = None,
    s_window: tuple[int, int] | None = None,
) -> float:
    """s from H(n) over [n_lo, n_hi] (estimators in the module docstring).

    'plateau' = mean of dH(n) over s_window[0] <= n <= s_window[1] (NaN unless
    n_lo < s_window[0] and s_window[1] <= n_hi);

    'fixed' = H(s_n) - H(s_n - 1) (NaN unless n_lo < s_n <= n_hi);
    'last' = H(n_hi) - H(n_hi - 1); 'fit' = LSQ slope of H(n); 'extrapolate' = intercept s
    of the LSQ fit H(n) - H(n - 1) = s + a / n over n_lo < n <= n_hi (NaN with fewer than
    two increments). H may be (K,) or (K, B) (replicas along the last axis); returns a float
    or (B,) array. NaN when there is no window.
    """
    if estimator not in S_ESTIMATORS:
        raise ValueError(f"s estimator must be one of {S_ESTIMATORS}, got {estimator!r}")
    H = np.asarray(H, dtype=float)
    n_values = np.asarray(n_values, dtype=np.int64)
    nan = np.full(H.shape[1:], np.nan) if H.ndim > 1 else float("nan")
    if n_lo is None or n_hi is None:
        return nan
    idx = {int(n): k for k, n in enumerate(n_values)}
    if estimator == "plateau":
        if s_window is None or not (n_lo < s_window[0] <= s_window[1] <= n_hi):
            return nan
        ns = range(int(s_window[0]), int(s_window[1]) + 1)
        out = np.mean([H[idx[n]] - H[idx[n - 1]] for n in ns], axis=0)
    elif estimator == "fixed":
        if s_n is None or not n_lo < s_n <= n_hi:
            return nan
        out = H[idx[s_n]] - H[idx[s_n - 1]]
    elif estimator == "last":
        out = H[idx[n_hi]] - H[idx[n_hi - 1]]
    elif estimator == "fit":
        ks = [idx[n] for n in range(n_lo, n_hi + 1)]
        x = n_values[ks].astype(float)
        x = x - x.mean()
        out = np.tensordot(x, H[ks], axes=(0, 0)) / (x * x).sum()
    else:
        ns = np.arange(n_lo + 1, n_hi + 1)
        if len(ns) < 2:
            return nan
        dH = np.stack([H[idx[int(n)]] - H[idx[int(n) - 1]] for n in ns])
        design = np.stack([np.ones(len(ns)), 1.0 / ns], axis=1)
        coef = np.linalg.pinv(design) @ dH.reshape(len(ns), -1)
        out = coef[0].reshape(H.shape[1:]) if H.ndim > 1 else coef[0, 0]
    return float(out) if np.ndim(out) == 0 else out


def plateau_windows(
    n_values, H, n_lo: int | None, n_hi: int | None, n_min: int, min_increments: int
) -> list[tuple[int, int, object]]:
    """Plateau estimates of s over every reasonable window of increments.

    A window is a run of consecutive increments dH(a..b) with max(n_min, n_lo + 1) <= a and
    b <= n_hi, b - a + 1 >= min_increments; its estimate is the mean of dH over the run.
    H : (K,) or (K, B) (replicas along the last axis). Returns [(a, b, estimate)], empty
    without a window or when the resolved range is too short.
    """
    if n_lo is None or n_hi is None:
        return []
    start = max(int(n_min), int(n_lo) + 1)
    out = []
    for a in range(start, int(n_hi) + 1):
        for b in range(a + int(min_increments) - 1, int(n_hi) + 1):
            v = entropy_density(n_values, H, n_lo, n_hi, "plateau", s_window=(a, b))
            out.append((a, b, v))
    return out


def increment_trend(n_values, H, n_hi: int | None, n_last: int):
    """Least-squares slope of dH(n) against n over the last n_last increments up to n_hi.

    H : (K,) or (K, B). Returns the slope (float or (B,)), NaN without n_hi or when the
    increments n_hi - n_last + 1 .. n_hi are not all computed (n_last >= 2).
    """
    H = np.asarray(H, dtype=float)
    nan = np.full(H.shape[1:], np.nan) if H.ndim > 1 else float("nan")
    idx = {int(n): k for k, n in enumerate(np.asarray(n_values, dtype=np.int64))}
    if n_hi is None or n_last < 2:
        return nan
    ns = np.arange(int(n_hi) - n_last + 1, int(n_hi) + 1)
    if any(int(n) not in idx or int(n) - 1 not in idx for n in ns):
        return nan
    dH = np.stack([H[idx[int(n)]] - H[idx[int(n) - 1]] for n in ns])
    x = ns - ns.mean()
    out = np.tensordot(x, dH, axes=(0, 0)) / (x * x).sum()
    return float(out) if np.ndim(out) == 0 else out


# --------------------------------------------------------------------------- driver
@dataclass(frozen=True)
class ShannonResult:
    """Per-size arrays (K,) and the entropy density of one network.

    n, classes, m_eff (distinct clusters), n_samples (draws with a cluster of size n),
    H (bias-corrected), H_err (jackknife, NaN with < 2 blocks), H_plugin, H_plugin_m
    (plug-in with seed repeats, f_i / m; = H_plugin for random_point), ceiling = ln m_eff,
    coverage = 1 - f1 / n_samples (Good-Turing sample coverage), dH = H(n) - H(n - 1) and
    dH_err (NaN for the first size or a gap); s, s_err, n_lo, n_hi, reason
    (``entropy_window``); m, rule.

    The limit n -> infinity (``plateau_windows``, ``increment_trend``): s_window_used, the
    (a, b) whose plateau is s for the 'plateau' estimator (the configured window, or the
    last window of the same length inside the resolved range; None otherwise); s_lo, s_hi
    (s_lo_err, s_hi_err): the smallest and largest plateau over every reasonable window
    and the window of s, with their jackknife errors; dH_slope, dH_slope_err: the slope
    of dH(n) over the last increments; converged: |dH_slope| <= trend_sigma *
    dH_slope_err (False when not computable); s_extrapolate, s_extrapolate_err: the
    intercept of dH = s + a/n over [limit_n_min, n_hi].
    """

    n: np.ndarray
    classes: np.ndarray
    m_eff: np.ndarray
    n_samples: np.ndarray
    H: np.ndarray
    H_err: np.ndarray
    H_plugin: np.ndarray
    H_plugin_m: np.ndarray
    ceiling: np.ndarray
    coverage: np.ndarray
    dH: np.ndarray
    dH_err: np.ndarray
    m: int
    rule: str
    s: float
    s_err: float
    n_lo: int | None
    n_hi: int | None
    reason: str
    s_window_used: tuple[int, int] | None = None
    s_lo: float = float("nan")
    s_hi: float = float("nan")
    s_lo_err: float = float("nan")
    s_hi_err: float = float("nan")
    dH_slope: float = float("nan")
    dH_slope_err: float = float("nan")
    converged: bool = False
    s_extrapolate: float = float("nan")
    s_extrapolate_err: float = float("nan")


def entropy_from_census(
    census: Census,
    *,
    bias_correction: str,
    window_start: int,
    ceiling_margin: float,
    max_class_fraction: float,
    s_estimator: str,
    s_n: int | None = None,
    s_window: tuple[int, int] | None = None,
    limit_n_min: int = 7,
    limit_increments: int = 2,
    trend_sigma: float = 2.0,
) -> ShannonResult:
    """H(n), dH(n), their jackknife errors, the window, s and its limit of one census.

    s_n : the size of the 'fixed' estimator; s_window : (a, b), the increments averaged by
    the 'plateau' estimator (when they are not all resolved, the last b - a + 1 resolved
    increments are used and the reason says so); limit_n_min, limit_increments : the
    reasonable windows of ``plateau_windows`` (s_lo, s_hi) and the increments of
    ``increment_trend``; trend_sigma : the convergence criterion (``ShannonResult``).
    """
    if bias_correction not in BIAS_CORRECTIONS:
        raise ValueError(
            f"bias_correction must be one of {BIAS_CORRECTIONS}, got {bias_correction!r}"
        )
    if s_estimator not in S_ESTIMATORS:
        raise ValueError(f"s_estimator must be one of {S_ESTIMATORS}, got {s_estimator!r}")
    nv = census.n_values
    K = len(nv)
    H = np.array([entropy(c, bias_correction) for c in census.counts])
    H_pl = np.array([entropy_plugin(c) for c in census.counts])
    cm = census.counts_m if census.counts_m is not None else census.counts
    H_pl_m = np.array([entropy_plugin(c) for c in cm])
    cover = np.array([1.0 - (c == 1).sum() / c.sum() if c.sum() else np.nan for c in census.counts])
    reps = jackknife_entropy(census, bias_correction)
    H_err = jackknife_error(reps)
    dH = np.full(K, np.nan)
    dH_err = np.full(K, np.nan)
    for k in range(1, K):
        if nv[k] == nv[k - 1] + 1:
            dH[k] = H[k] - H[k - 1]
            dH_err[k] = jackknife_error(reps[k] - reps[k - 1])
    n_lo, n_hi, reason = entropy_window(
        nv, H_pl, census.n_classes, census.m_eff, window_start, ceiling_margin, max_class_fraction
    )
    window_used = None
    if s_estimator == "plateau" and s_window is not None and n_lo is not None:
        a, b = int(s_window[0]), int(s_window[1])
        if not (n_lo < a <= b <= n_hi) and n_hi - (b - a) > n_lo:
            reason = reason or (
                f"s_window {a}-{b} not resolved: plateau of the last {b - a + 1} resolved "
                f"increments {n_hi - (b - a)}-{n_hi}"
            )
            a, b = n_hi - (b - a), n_hi
        if n_lo < a <= b <= n_hi:
            window_used = (a, b)
    s = entropy_density(nv, H, n_lo, n_hi, s_estimator, s_n, window_used)
    s_err = float("nan")
    jack = n_lo is not None and reps.shape[1] > 1
    if jack:
        s_err = float(
            jackknife_error(entropy_density(nv, reps, n_lo, n_hi, s_estimator, s_n, window_used))
        )
    # the limit n -> infinity: plateaus over every reasonable window, trend, 1/n fit
    limit = {}
    wins = plateau_windows(nv, H, n_lo, n_hi, limit_n_min, limit_increments)
    if window_used is not None and s_estimator == "plateau":
        wins.append((*window_used, s))  # the range always holds s itself
    wins = [w for w in wins if np.isfinite(w[2])]
    if wins:
        lo = min(wins, key=lambda w: w[2])
        hi = max(wins, key=lambda w: w[2])
        limit.update(s_lo=float(lo[2]), s_hi=float(hi[2]))
        if jack:
            for key, w in (("s_lo_err", lo), ("s_hi_err", hi)):
                rep = entropy_density(nv, reps, n_lo, n_hi, "plateau", s_window=w[:2])
                limit[key] = float(jackknife_error(rep))
    slope = increment_trend(nv, H, n_hi, limit_increments)
    if np.isfinite(slope):
        limit["dH_slope"] = float(slope)
        if jack:
            err = float(jackknife_error(increment_trend(nv, reps, n_hi, limit_increments)))
            limit["dH_slope_err"] = err
            limit["converged"] = bool(abs(slope) <= trend_sigma * err)
    if n_lo is not None and n_hi - max(limit_n_min, n_lo) >= 2:
        ext_lo = max(limit_n_min, n_lo + 1) - 1
        ext = entropy_density(nv, H, ext_lo, n_hi, "extrapolate")
        limit["s_extrapolate"] = float(ext)
        if jack:
            rep = entropy_density(nv, reps, ext_lo, n_hi, "extrapolate")
            limit["s_extrapolate_err"] = float(jackknife_error(rep))
    if n_lo is not None and not np.isfinite(s) and not reason:
        reason = (
            f"s_n={s_n} outside the window {n_lo}-{n_hi}"
            if s_estimator == "fixed"
            else f"window {n_lo}-{n_hi} too short for s_estimator={s_estimator}"
        )
    with np.errstate(divide="ignore"):
        ceiling = np.log(census.m_eff.astype(float))
    return ShannonResult(
        n=nv,
        classes=census.n_classes,
        m_eff=census.m_eff,
        n_samples=census.n_samples,
        H=H,
        H_err=H_err,
        H_plugin=H_pl,
        H_plugin_m=H_pl_m,
        ceiling=ceiling,
        coverage=cover,
        dH=dH,
        dH_err=dH_err,
        m=census.m,
        rule=census.rule,
        s=float(s),
        s_err=s_err,
        n_lo=n_lo,
        n_hi=n_hi,
        reason=reason,
        s_window_used=window_used,
        **limit,
    )


def shannon_entropy(
    pairs: np.ndarray,
    positions: np.ndarray,
    box_length: np.ndarray,
    n_values,
    seeds: np.ndarray | None = None,
    weights: np.ndarray | None = None,
    *,
    rule: str,
    m: int | None = None,
    rng: np.random.Generator | None = None,
    mark_seed: bool,
    blocks_per_side: int,
    boundary: str = "grains",
    **estimate,
) -> ShannonResult:
    """Census (``rule``) and ``entropy_from_census`` in one call, for one network.

    deterministic : distinct ``seeds`` and multiplicities ``weights`` (``draw_seeds``);
    random_point : ``m`` uniform points from ``rng``; grown : ``m`` uniform seed grains
    from ``rng``, grown with ``boundary``. ``estimate``: the keyword arguments
    of ``entropy_from_census``.
    """
    if rule == "deterministic":
        if seeds is None:
            raise ValueError("the deterministic rule needs seeds")
        census = census_deterministic(
            pairs,
            positions,
            box_length,
            n_values,
            seeds,
            weights,
            mark_seed=mark_seed,
            blocks_per_side=blocks_per_side,
        )
    elif rule == "random_point":
        if m is None or rng is None:
            raise ValueError("the random_point rule needs m and rng")
        census = census_random_point(
            pairs, positions, box_length, n_values, m, rng, mark_seed, blocks_per_side
        )
    elif rule == "grown":
        if m is None or rng is None:
            raise ValueError("the grown rule needs m and rng")
        census = census_grown(
            pairs, positions, box_length, n_values, m, rng, mark_seed, blocks_per_side, boundary
        )
    else:
        raise ValueError(f"rule must be one of {GROWTH_RULES}, got {rule!r}")
    return entropy_from_census(census, **estimate)


# --------------------------------------------------------------------------- one packing
OTHER_NETWORK = {"voronoi": "contact", "contact": "voronoi"}


@dataclass(frozen=True)
class ShannonSettings(ConfigSection):
    """The ``shannon`` config section (the schema, workflow/schemas/config.schema.yaml,
    describes, bounds and defaults every key). No defaults here: ``from_config``."""

    SECTION = "shannon"
    LISTS_AS_TUPLES = True

    n_min: int
    n_max: int
    m: int
    m_systematics: int
    rule: str
    alternative_rules: tuple
    boundary: str
    network: str
    min_face_area: tuple
    systematics: bool
    sys_factors: tuple
    mark_seed: bool
    bias_correction: str
    window_n_min: int
    ceiling_margin: float
    max_class_fraction: float
    s_estimator: str
    s_window: tuple
    limit_n_min: int
    limit_increments: int
    trend_sigma: float
    s_n: int
    blocks_per_side: int
    seed: int


def readings(settings) -> list[dict]:
    """The readings of one `shannon` section: the primary first, then one-factor changes.

    Each is ``{name, rule, network, min_face_area, factor}`` (min_face_area NaN on the
    contact network; factor: the one changed, '' for the primary, else face_cut, network,
    rule or rule_network).
    """
    st = ShannonSettings.from_config(settings)
    cuts = [float(a) for a in st.min_face_area]
    rule, net = st.rule, st.network

    def reading(rule, net, cut, factor):
        cut = cut if net == "voronoi" else float("nan")
        name = f"{rule}/{net}" + (f"/cut{cut:g}" if net == "voronoi" else "")
        return dict(name=name, rule=rule, network=net, min_face_area=cut, factor=factor)

    out = [reading(rule, net, cuts[0], "")]
    if st.systematics:
        if net == "voronoi":
            out += [reading(rule, net, c, "face_cut") for c in cuts[1:]]
        out.append(reading(rule, OTHER_NETWORK[net], cuts[0], "network"))
        others = [r for r in st.alternative_rules if r != rule]
        out += [reading(r, net, cuts[0], "rule") for r in others]
        out += [
            reading(r, OTHER_NETWORK[net], cuts[0], "rule_network")
            for r in others
            if r != "deterministic"
        ]
    return out


def growth_options(settings) -> dict:
    """Cluster-census keyword arguments (``census_*``) from the `shannon` section."""
    st = ShannonSettings.from_config(settings)
    return dict(mark_seed=st.mark_seed, blocks_per_side=st.blocks_per_side)


def estimator_options(settings) -> dict:
    """``entropy_from_census`` keyword arguments from the `shannon` section."""
    st = ShannonSettings.from_config(settings)
    return dict(
        bias_correction=st.bias_correction,
        window_start=st.window_n_min,
        ceiling_margin=st.ceiling_margin,
        max_class_fraction=st.max_class_fraction,
        s_estimator=st.s_estimator,
        s_n=st.s_n,
        s_window=tuple(st.s_window),
        limit_n_min=st.limit_n_min,
        limit_increments=st.limit_increments,
        trend_sigma=st.trend_sigma,
    )


@dataclass(frozen=True)
class PackingShannonResult:
    """Rows of one packing's readings, without its state point (the step adds it):
    ``H_rows``, one per reading per n (columns of ``analysis.steps.shannon.H_COLUMNS``);
    ``entropy_rows``, one per reading (``ENTROPY_COLUMNS`` but phi, Z, and
    ``LIMIT_COLUMNS``), the primary first with its s_sys."""

    H_rows: list
    entropy_rows: list


class PackingShannon:
    """H(n) and s of every reading of one packing (``readings``):
    ``PackingShannon(settings).compute(packing, tag) -> PackingShannonResult``.

    The reading k draws from ``default_rng([seed, tag, k])`` (tag: an integer naming the
    packing, the step's crc32 of its folder name). The primary's s_sys = max |s(reading) -
    s(primary)| over the alternative readings with a finite s whose factor is in
    ``sys_factors`` (NaN if none). Entropies in nats (lambda = 1), s per particle.
    """

    def __init__(self, settings):
        self.settings = ShannonSettings.from_config(settings)

    def _one_reading(self, packing, pairs, rd, rng, alternative) -> ShannonResult:
        st = self.settings
        n_values = np.arange(st.n_min, st.n_max + 1)
        m = st.m_systematics if alternative else st.m
        grow = growth_options(st)
        args = (pairs, packing.positions, packing.box_length, n_values)
        if rd["rule"] == "random_point":
            census = census_random_point(*args, m, rng, **grow)
        elif rd["rule"] == "grown":
            census = census_grown(*args, m, rng, boundary=st.boundary, **grow)
        else:
            seeds, weights = draw_seeds(packing.N, m, rng)
            census = census_deterministic(*args, seeds, weights, **grow)
        kw = estimator_options(st)
        res = entropy_from_census(census, **kw)
        if alternative and st.s_estimator == "fixed" and res.n_hi is not None:
            if res.n_hi < st.s_n:  # s_n unresolved in this reading: its largest resolved n
                res = entropy_from_census(census, **{**kw, "s_n": res.n_hi})
        return res

    def _s_n_used(self, res: ShannonResult) -> float:
        """The n whose increment is s (NaN without a window or for non-fixed estimators)."""
        st = self.settings
        if st.s_estimator != "fixed" or res.n_hi is None or not np.isfinite(res.s):
            return float("nan")
        return float(min(st.s_n, res.n_hi))

    def _limit_columns(self, res: ShannonResult, rd: dict) -> dict:
        """The limit n -> infinity columns of one reading."""
        w = res.s_window_used
        return dict(
            s_window="" if w is None else f"{w[0]}-{w[1]}",
            s_lo=res.s_lo,
            s_lo_err=res.s_lo_err,
            s_hi=res.s_hi,
            s_hi_err=res.s_hi_err,
            s_sys_lo=max(res.s - res.s_lo, 0.0) if np.isfinite(res.s_lo) else np.nan,
            s_sys_hi=max(res.s_hi - res.s, 0.0) if np.isfinite(res.s_hi) else np.nan,
            dH_slope=res.dH_slope,
            dH_slope_err=res.dH_slope_err,
            converged=bool(res.converged),
            s_extrapolate=res.s_extrapolate,
            s_extrapolate_err=res.s_extrapolate_err,
            boundary=self.settings.boundary if rd["rule"] == "grown" else "",
        )

    def compute(self, packing, tag: int) -> PackingShannonResult:
        st = self.settings
        if packing.N < st.n_max:
            raise ValueError(f"N = {packing.N} particles < shannon.n_max = {st.n_max}")
        vor_pairs, area_rel = voronoi_network(packing, 0.0)
        h_rows, e_rows = [], []
        for k, rd in enumerate(readings(st)):
            if rd["network"] == "voronoi":
                pairs = vor_pairs[area_rel >= rd["min_face_area"]]
            else:
                pairs = packing.contacts
            pairs = as_simple_pairs(pairs, packing.N)
            mean_degree = 2.0 * len(pairs) / packing.N
            rng = np.random.default_rng([st.seed, tag, k])
            res = self._one_reading(packing, pairs, rd, rng, alternative=k > 0)
            log.info("%s: <k>=%.3f, classes=%s, s=%.4f +- %.4f, window=%s..%s %s", rd["name"],
                     mean_degree, res.classes.tolist(), res.s, res.s_err, res.n_lo, res.n_hi,
                     res.reason)  # fmt: skip
            in_window = (
                (res.n >= res.n_lo) & (res.n <= res.n_hi)
                if res.n_lo is not None
                else np.zeros(len(res.n), bool)
            )
            common = dict(
                reading=rd["name"],
                rule=rd["rule"],
                network=rd["network"],
                min_face_area=rd["min_face_area"],
                factor=rd["factor"],
                primary=k == 0,
                in_s_sys=k > 0 and rd["factor"] in st.sys_factors,
                mean_degree=mean_degree,
            )
            for j in range(len(res.n)):
                h_rows.append(
                    dict(
                        common,
                        n=int(res.n[j]),
                        m=res.m,
                        m_eff=int(res.m_eff[j]),
                        classes=int(res.classes[j]),
                        coverage=res.coverage[j],
                        H=res.H[j],
                        H_err=res.H_err[j],
                        dH=res.dH[j],
                        dH_err=res.dH_err[j],
                        H_plugin=res.H_plugin[j],
                        H_plugin_m=res.H_plugin_m[j],
                        ln_m_eff=res.ceiling[j],
                        in_window=bool(in_window[j]),
                        n_samples=int(res.n_samples[j]),
                    )
                )
            e_rows.append(
                dict(
                    common,
                    s=res.s,
                    s_err=res.s_err,
                    s_sys=np.nan,
                    n_window="" if res.n_lo is None else f"{res.n_lo}-{res.n_hi}",
                    n_lo=res.n_lo if res.n_lo is not None else np.nan,
                    n_hi=res.n_hi if res.n_hi is not None else np.nan,
                    m=res.m,
                    m_eff=int(res.m_eff.max()),
                    bias_correction=st.bias_correction,
                    s_estimator=st.s_estimator,
                    s_n_used=self._s_n_used(res),
                    reason=res.reason,
                    **self._limit_columns(res, rd),
                )
            )
        alt = np.array([r["s"] for r in e_rows if r["in_s_sys"]], dtype=float)
        alt = alt[np.isfinite(alt)]
        if len(alt) and np.isfinite(e_rows[0]["s"]):
            e_rows[0]["s_sys"] = float(np.max(np.abs(alt - e_rows[0]["s"])))
        return PackingShannonResult(h_rows, e_rows)
