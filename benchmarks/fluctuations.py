"""Benchmark of the fluctuations stage (Voronoi + clusters + extensivity fit) on one core.

Synthetic packing: an FCC crystal of m^3 cells (N = 4 m^3) with nearest-neighbour distance
d / 0.95, each centre jittered by a Gaussian of 0.012 d per axis (phi ~ 0.63); contacts are
the geometric pairs with gap <= 0.06 d (the 12 neighbours, as a stand-in for LAMMPS
contacts). Each N runs in its own subprocess so its peak RSS is its own.

    python benchmarks/fluctuations.py            # N ~ 1e3, 1e4 (all seeds), 1e5 (1000 seeds)
    python benchmarks/fluctuations.py --one 14 0 # one run: m, n_seeds (0 = all)
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")


def one(m: int, n_seeds: int) -> dict:
    import numpy as np

    from analysis.fluctuations import FluctuationSettings, PackingFluctuations
    from analysis.packing import Packing, geometric_contacts
    from analysis.voronoi import voronoi_volumes

    d = 1e-4
    rng = np.random.default_rng(0)
    a = np.sqrt(2) * d / 0.95
    g = np.arange(m) * a
    cells = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) * a
    pos = np.concatenate([cells + b for b in basis])
    pos += rng.normal(0.0, 0.012 * d, pos.shape)
    p0 = Packing(pos, np.full(len(pos), d / 2), np.zeros(3), np.full(3, m * a))
    pairs, _ = geometric_contacts(p0, 0.06)
    ones, zeros = np.ones(len(pairs)), np.zeros(len(pairs))
    p = Packing(p0.positions, p0.radii, p0.box_lo, p0.box_length, contacts=pairs,
                normal_force=ones, tangential_force=zeros)  # fmt: skip
    t0 = time.perf_counter()
    voronoi_volumes(p)
    t_vor = time.perf_counter() - t0
    t0 = time.perf_counter()
    from analysis.campaign import validate_config

    cfg = validate_config({"sweep": {"N": p.N}, "fluctuations": {"n_seeds": n_seeds}})
    result = PackingFluctuations(FluctuationSettings.from_config(cfg["fluctuations"])).compute(p)
    n_sizes, fit = len(result.table["n"]), result.record
    t_all = time.perf_counter() - t0
    return {
        "N": p.N,
        "n_seeds": fit["n_seeds"],
        "n_max": int(result.table["n"].max()),
        "voronoi_s": round(t_vor, 3),
        "stage_s": round(t_all, 3),
        "us_per_cluster_member": round(1e6 * (t_all - t_vor) / (fit["n_seeds"] * n_sizes), 4),
        "peak_rss_MiB": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
        "status": fit["fit_status"],
    }


def main() -> None:
    if len(sys.argv) == 4 and sys.argv[1] == "--one":
        print(json.dumps(one(int(sys.argv[2]), int(sys.argv[3]))))
        return
    for m, n_seeds in [(6, 0), (14, 0), (29, 1000)]:
        out = subprocess.run([sys.executable, __file__, "--one", str(m), str(n_seeds)],
                             capture_output=True, text=True, check=True)  # fmt: skip
        print(out.stdout.strip(), flush=True)


if __name__ == "__main__":
    main()
