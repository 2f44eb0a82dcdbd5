"""Benchmark of the Shannon cluster-class census (analysis.shannon), one core.

    python benchmarks/shannon.py            # ~30 s on one core

Target (issue 4): >= 200,000 cluster classifications per second for n <= 12, i.e. m = 10^6
clusters in <= 5 s per n, memory bounded by the number of distinct classes.

Networks: Voronoi networks (analysis.voronoi) of an FCC lattice with Gaussian jitter of
0.3 lattice constants (mean degree ~15, packing-like disorder, many classes).

Case A, m = 10^6 seeds drawn with replacement from N = 10,000 particles (the workflow's
regime: m > N). Repeated seeds are the same cluster, so only the m_eff <= N distinct seeds
are grown and classified; the rate is m per second.
Case B, N = 100,000 and m = N distinct seeds (every cluster grown and classified; no
repeats): the rate of distinct clusters per second, the worst case for the nauty calls.
"""

from __future__ import annotations

import resource
import time
import tracemalloc

import numpy as np

from analysis import shannon as sh
from analysis.packing import Packing
from analysis.voronoi import voronoi_network

N_MAX = 12


def jittered_fcc(n_target: int, rng) -> Packing:
    cells = round((n_target / 4) ** (1 / 3))
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), -1).reshape(-1, 3)
    pos = (grid[:, None, :] + basis[None]).reshape(-1, 3)
    pos = pos + 0.3 * rng.standard_normal(pos.shape)
    box = np.full(3, float(cells))
    return Packing(pos % box, np.full(len(pos), 0.3), np.zeros(3), box)


def run_case(name: str, n_points: int, m: int | None, rng) -> None:
    """m = None: every particle is a seed once (m = N, without replacement)."""
    packing = jittered_fcc(n_points, rng)
    m = packing.N if m is None else m
    t = time.perf_counter()
    pairs, _ = voronoi_network(packing)
    t_vor = time.perf_counter() - t
    t0 = time.perf_counter()
    seeds, weights = sh.draw_seeds(packing.N, m, rng)
    order = sh.grow_clusters(pairs, packing.positions, packing.box_length, seeds, N_MAX)
    t_grow = time.perf_counter() - t0
    t = time.perf_counter()
    rows = sh.cluster_bitrows(order, pairs, packing.N)
    t_rows = time.perf_counter() - t
    print(
        f"\n## {name}: N = {packing.N}, mean degree {2 * len(pairs) / packing.N:.2f}, m = {m}, "
        f"distinct seeds m_eff = {len(seeds)}"
    )
    print(
        f"Voronoi network {t_vor:.2f} s (not counted); seed draw + growth (all n) {t_grow:.2f} s;"
    )
    print(f"adjacency bitmasks (all n) {t_rows:.2f} s")
    print("| n | classes | labelled graphs (nauty calls) | classify s | m/s | distinct/s |")
    print("|---|---|---|---|---|---|")
    valid = order >= 0
    total = 0.0
    for n in range(2, N_MAX + 1):
        t = time.perf_counter()
        ci, nc, _ = sh.classify_clusters(rows, valid, [n])
        dt = time.perf_counter() - t
        total += dt
        ids = np.unique(
            np.ascontiguousarray(rows[:, :n]).view(np.dtype((np.void, 8 * n))), return_counts=False
        )
        print(f"| {n} | {nc[0]} | {len(ids)} | {dt:.3f} | {m / dt:.3g} | {len(seeds) / dt:.3g} |")
    shared = t_grow + t_rows
    per_n = shared / (N_MAX - 1) + total / (N_MAX - 1)
    # Memory, in an untimed second pass (tracemalloc slows Python allocations several-fold).
    tracemalloc.start()
    order = sh.grow_clusters(pairs, packing.positions, packing.box_length, seeds, N_MAX)
    rows = sh.cluster_bitrows(order, pairs, packing.N)
    sh.classify_clusters(rows, order >= 0, range(1, N_MAX + 1))
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    print(
        f"Per n, growth and bitmasks amortised over n = 2..{N_MAX}: {per_n:.3f} s -> "
        f"{m / per_n:.3g} clusters/s ({len(seeds) / per_n:.3g} distinct clusters/s); "
        f"n = {N_MAX} alone incl. all growth: {(shared + dt):.2f} s. "
        f"Peak traced memory (growth + all n) {peak / 2**20:.0f} MiB."
    )


def main() -> None:
    rng = np.random.default_rng(2024)
    run_case("Case A (m > N, with replacement)", 10_000, 1_000_000, rng)
    run_case("Case B (all clusters distinct)", 100_000, None, rng)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"\nmax RSS of the process {rss:.0f} MiB")


if __name__ == "__main__":
    main()
