"""The convergence of H(n) and s with the sample size m and the cluster size n.

Page: docs/shannon_convergence.md.

Rule study_shannon_convergence writes campaigns/studies/shannon_convergence.csv from the
packings of ``studies.convergence_packings``, each with its own arguments: ``m_max`` (the
primary reading at m = 1e4 .. m_max, snapshots of one stream of random points, so the
smaller m are prefixes of the larger), ``n_max`` (sizes 1..n_max), ``m_readings`` (the three
alternative readings, face cut 0.02, the contact network and the deterministic rule, at
that m; 0: skipped) and ``m_big`` (m_big points at n = 9, 10 only; 0: skipped). Points are
seeded (20100, crc32(folder name), reading). One row per packing, reading, m and n:
``packing, N, phi, Z, mu, rule, network, min_face_area, n, m, classes, H, H_err, dH, dH_err,
m_eff, coverage, H_plugin, H_miller_madow`` (``analysis.shannon.entropy_from_census`` with
the schema's estimator options and ``s_estimator: last``; nats).
"""

from __future__ import annotations

import zlib
from pathlib import Path

import numpy as np
import pandas as pd

from analysis import shannon as sh
from analysis.graph import as_simple_pairs
from analysis.io import atomic_write_csv, read_json, read_packing
from analysis.voronoi import voronoi_network

#: The snapshots of the primary reading's stream of points.
SNAPSHOTS = (10**4, 3 * 10**4, 10**5, 3 * 10**5, 5 * 10**5, 10**6, 2 * 10**6)
#: The alternative readings: (rule, network, face-area cut).
ALTERNATIVES = (
    ("random_point", "voronoi", 0.02),
    ("random_point", "contact", np.nan),
    ("deterministic", "voronoi", 0.0),
)


def census_rows(census, meta: dict, estimator: dict) -> list[dict]:
    """One row per n of a census: H and dH with their errors, the classes, m_eff, the
    coverage and the plug-in and Miller-Madow estimates, after ``meta``."""
    r = sh.entropy_from_census(census, **{**estimator, "s_estimator": "last"})
    mm = [sh.entropy_miller_madow(c) for c in census.counts]
    return [
        dict(meta, n=int(r.n[k]), m=int(census.m), classes=int(r.classes[k]), H=r.H[k],
             H_err=r.H_err[k], dH=r.dH[k], dH_err=r.dH_err[k], m_eff=int(r.m_eff[k]),
             coverage=r.coverage[k], H_plugin=r.H_plugin[k], H_miller_madow=mm[k])
        for k in range(len(r.n))
    ]  # fmt: skip


def convergence_rows(folder, shannon: dict, *, m_max: int, n_max: int, m_readings: int = 0,
                     m_big: int = 0) -> list[dict]:  # fmt: skip
    """The rows of one packing folder (results/packing/<sp>/; phi and Z from its
    characterise.json, else its summary.json); ``shannon``: the validated config section."""
    folder = Path(folder)
    p = read_packing(folder)
    record = folder.parent.parent / "characterise" / folder.name / "characterise.json"
    st = read_json(record if record.exists() else folder / "summary.json")
    base = dict(packing=folder.name, N=p.N, phi=st["phi"], Z=st["Z"], mu=st["mu"])
    grow, est = sh.growth_options(shannon), sh.estimator_options(shannon)
    vor, area = voronoi_network(p, 0.0)
    tag = zlib.crc32(folder.name.encode())
    sizes = range(1, int(n_max) + 1)
    primary = dict(base, rule="random_point", network="voronoi", min_face_area=0.0)
    full = as_simple_pairs(vor, p.N)
    rows = []
    rng = np.random.default_rng([20100, tag, 0])
    snaps = [m for m in SNAPSHOTS if m <= m_max]
    for c in sh.census_random_point(full, p.positions, p.box_length, sizes, int(m_max), rng,
                                    **grow, snapshots=snaps):  # fmt: skip
        rows += census_rows(c, primary, est)
    for k, (rule, net, cut) in enumerate(ALTERNATIVES if m_readings else ()):
        pairs = as_simple_pairs(vor[area >= cut] if net == "voronoi" else p.contacts, p.N)
        rng = np.random.default_rng([20100, tag, k + 1])
        if rule == "random_point":
            c = sh.census_random_point(pairs, p.positions, p.box_length, sizes,
                                       int(m_readings), rng, **grow)  # fmt: skip
        else:
            seeds, w = sh.draw_seeds(p.N, int(m_readings), rng)
            c = sh.census_deterministic(pairs, p.positions, p.box_length, sizes, seeds, w,
                                        **grow)  # fmt: skip
        rows += census_rows(c, dict(base, rule=rule, network=net, min_face_area=cut), est)
    if m_big:
        rng = np.random.default_rng([20100, tag, 9])
        c = sh.census_random_point(full, p.positions, p.box_length, [9, 10], int(m_big), rng,
                                   **grow)  # fmt: skip
        rows += census_rows(c, primary, est)
    return rows


def study_shannon_convergence(packings, shannon: dict, table) -> None:
    """Rule study_shannon_convergence: ``packings`` (each ``{folder, m_max, n_max,
    m_readings, m_big}``) -> ``table`` (csv)."""
    rows = []
    for item in packings:
        args = {k: item[k] for k in ("m_max", "n_max", "m_readings", "m_big") if k in item}
        rows += convergence_rows(item["folder"], shannon, **args)
    atomic_write_csv(pd.DataFrame(rows), table, provenance={
        "study": "shannon_convergence", "packings": list(packings)})  # fmt: skip
