"""Intensivity of the Shannon entropy density: H(n), dH(n) and s of each cluster rule
against the number of grains N.

Page: docs/shannon.md ("Grown clusters against random points, and intensivity").

Rule study_shannon_intensivity writes campaigns/studies/shannon_intensivity.csv. Cases, in
this order: the stand-in of ``studies.intensivity_fcc_sizes`` (the Voronoi network of an FCC
lattice with a 0.3 a Gaussian jitter, mean degree ~15 like a packing's 14.3, at N = 4 c^3
nearest each size; no packing physics, only the N dependence), then the packing folders of
``studies.intensivity_packings`` (results_dir/packing/<sp>). Rules: random_point and grown
on the Voronoi network (face cut 0), ``studies.intensivity_m`` draws each, sizes
1..``shannon.n_max``, the config's growth and estimator options (s = the plateau of dH over
``shannon.s_window``; s_lo..s_hi its range over the windows). Case k's rule draws with
``default_rng([20100, k, rule == "grown"])``. One row per case, rule and n:
``case, N, rule, m, n, classes, m_eff, H, H_err, dH, dH_err, in_window, s, s_err, s_lo,
s_hi, converged`` (nats; errors: delete-one-block jackknife).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from analysis import shannon as sh
from analysis.io import atomic_write_csv, read_packing
from analysis.packing import Packing
from analysis.voronoi import voronoi_network

#: The two cluster rules compared, in the order their rows are written.
RULES = ("random_point", "grown")


def jittered_fcc(n_target: int, rng: np.random.Generator, jitter: float = 0.3) -> Packing:
    """FCC lattice of c^3 cells (N = 4 c^3 nearest ``n_target``; unit cell edge 1) with
    a Gaussian jitter of ``jitter`` per coordinate, in its periodic box of edge c; radii 0.3.
    A network stand-in with a packing's disorder, not a packing (grains overlap)."""
    cells = round((n_target / 4) ** (1 / 3))
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), -1).reshape(-1, 3)
    pos = (grid[:, None, :] + basis[None]).reshape(-1, 3)
    pos = pos + jitter * rng.standard_normal(pos.shape)
    box = np.full(3, float(cells))
    return Packing(pos % box, np.full(len(pos), 0.3), np.zeros(3), box)


def intensivity_rows(name: str, packing: Packing, k: int, shannon: dict, m: int) -> list[dict]:
    """The rows of case ``k`` (``name``): both rules of ``RULES`` on its Voronoi network."""
    pairs, _ = voronoi_network(packing, min_face_area=0.0)
    grow, est = sh.growth_options(shannon), sh.estimator_options(shannon)
    sizes = range(1, int(shannon["n_max"]) + 1)
    rows = []
    for rule in RULES:
        rng = np.random.default_rng([20100, k, rule == "grown"])
        r = sh.shannon_entropy(pairs, packing.positions, packing.box_length, sizes, rule=rule,
                               m=m, rng=rng, **grow, **est)  # fmt: skip
        rows += [
            dict(case=name, N=packing.N, rule=rule, m=m, n=int(r.n[j]),
                 classes=int(r.classes[j]), m_eff=int(r.m_eff[j]), H=r.H[j], H_err=r.H_err[j],
                 dH=r.dH[j], dH_err=r.dH_err[j],
                 in_window=bool(r.n_lo is not None and r.n_lo <= r.n[j] <= r.n_hi),
                 s=r.s, s_err=r.s_err, s_lo=r.s_lo, s_hi=r.s_hi, converged=r.converged)
            for j in range(len(r.n))
        ]  # fmt: skip
    return rows


def study_shannon_intensivity(packings, fcc_sizes, m: int, shannon: dict, table) -> None:
    """Rule study_shannon_intensivity: the stand-in at ``fcc_sizes`` and the packing
    folders ``packings`` -> ``table`` (csv); ``shannon``: the validated config section."""
    cases = [(f"jittered FCC N~{n}", jittered_fcc(n, np.random.default_rng(n))) for n in fcc_sizes]
    cases += [(str(f), read_packing(f)) for f in packings]
    rows = []
    for k, (name, packing) in enumerate(cases):
        rows += intensivity_rows(name, packing, k, shannon, int(m))
    atomic_write_csv(pd.DataFrame(rows), table, provenance={
        "study": "shannon_intensivity", "packings": [str(f) for f in packings],
        "fcc_sizes": list(fcc_sizes), "m": int(m)})  # fmt: skip
