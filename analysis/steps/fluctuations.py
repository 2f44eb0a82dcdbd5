"""Steps ``fluctuations`` (one packing) and ``fluctuation_tables`` (all packings).

``fluctuations`` writes, under ``results/fluctuations/{sp}/``:

- ``clusters.csv``: one row per cluster size n = 1..n_max: ``n``, ``mean_W``, ``mean_W_err``,
  ``var_W``, ``var_W_err``, ``n_clusters`` (W in units of V_g; errors: delete-one-block
  jackknife over spatial blocks of seeds).
- ``density.json``: the extensivity fit (``analysis.fluctuations.extensivity_fit``), the
  packing's state point, phi, Z, the cluster rule and provenance.

``fluctuation_tables`` gathers these into ``results/tables/fluctuations.csv`` and
``results/tables/fluctuation_density.csv``.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pandas as pd

from analysis import fluctuations as fl
from analysis.io import (
    STATE_POINT_COLUMNS,
    atomic_write_csv,
    atomic_write_json,
    read_json,
    read_packing,
    read_summary,
    versions,
)
from analysis.packing import geometric_contacts
from analysis.voronoi import voronoi_volumes

log = logging.getLogger(__name__)

DEFAULTS = {
    "n_max_fraction": 0.1,
    "n_seeds": 0,
    "seed": 1,
    "blocks_per_side": 3,
    "n_min_floor": 8,
    "min_window_ratio": 3.0,
    "exponent_tol": 0.1,
    "exponent_err_max": 0.05,
    "exponent_z": 2.0,
    "finite_size_correction": True,
    "grid_points": 40,
    "gap_tol": 1.0e-3,
    "tie_break": "random",
}

CLUSTER_RULE = (
    "clusters grow on the largest connected component of the contact network; order from "
    "a seed by (BFS hop level, tie-break, row index); the n-cluster "
    "is the first n particles; errors: delete-one-block jackknife over b^3 spatial blocks of "
    "seeds"
)


def _params(params: dict | None) -> dict:
    p = dict(DEFAULTS)
    unknown = set(params or {}) - set(DEFAULTS)
    if unknown:
        raise ValueError(f"fluctuations: unknown parameter(s) {sorted(unknown)}")
    p.update(params or {})
    if not 0 < p["n_max_fraction"] <= 0.5:
        raise ValueError(f"fluctuations.n_max_fraction must be in (0, 0.5], got {p}")
    return p


def packing_fluctuations(packing, params: dict | None = None) -> tuple[pd.DataFrame, dict]:
    """Cluster moments and extensivity fit of one ``Packing`` (no file I/O).

    Returns the per-n table (W in V_g) and the fit record (see module docstring).
    """
    p = _params(params)
    vg = packing.grain_volume
    w = voronoi_volumes(packing) / vg
    if len(packing.contacts):
        pairs, source = packing.contacts, "force-carrying contacts (contacts.dump)"
    else:
        pairs, _ = geometric_contacts(packing, p["gap_tol"])
        source = f"geometric contacts, gap <= {p['gap_tol']:g} d"
    adj = fl.adjacency(pairs, packing.N)
    comp = fl.largest_component(adj)
    members = np.flatnonzero(comp)
    n_max = max(1, int(np.floor(p["n_max_fraction"] * packing.N)))
    n_max = min(n_max, len(members))
    if p["n_seeds"] and p["n_seeds"] < len(members):
        rng = np.random.default_rng(p["seed"])
        seeds = np.sort(rng.choice(members, size=p["n_seeds"], replace=False))
    else:
        seeds = members
    blocks = fl.seed_blocks(
        packing.positions[seeds], packing.box_lo, packing.box_length, p["blocks_per_side"]
    )
    log.info("N=%d, component %d, seeds %d, n_max %d", packing.N, len(members), len(seeds), n_max)
    mom = fl.cluster_moments(w, pairs, packing.positions, packing.box_length, seeds, blocks, n_max)
    mean, var = mom.mean_var()
    mean_jk, var_jk = mom.jackknife()
    table = pd.DataFrame(
        {
            "n": mom.n,
            "mean_W": mean,
            "mean_W_err": fl.jackknife_error(mean_jk),
            "var_W": var,
            "var_W_err": fl.jackknife_error(var_jk),
            "n_clusters": mom.count.sum(0).astype(np.int64),
        }
    )
    fit = fl.extensivity_fit(
        mom.n,
        var,
        var_jk,
        packing.N,
        n_min_floor=p["n_min_floor"],
        min_window_ratio=p["min_window_ratio"],
        exponent_tol=p["exponent_tol"],
        exponent_err_max=p["exponent_err_max"],
        exponent_z=p["exponent_z"],
        finite_size_correction=p["finite_size_correction"],
        grid_points=p["grid_points"],
    )
    phi = packing.N * vg / packing.volume
    # <W_n> = n V_g / phi: the largest relative deviation is a check on the cluster rule.
    mean_dev = float(np.nanmax(np.abs(mean / (mom.n / phi) - 1.0)))
    fit.update(
        phi=phi,
        mean_W_dev=mean_dev,
        var_W1=float(var[0]),
        n_seeds=len(seeds),
        n_component=len(members),
        n_blocks=int((mom.count.sum(1) > 0).sum()),
        contact_source=source,
        n_contacts=len(pairs),
        cluster_rule=CLUSTER_RULE,
        params=p,
    )
    return table, fit


def fluctuations(packing_dir, clusters_csv, density_json, params: dict | None = None) -> None:
    """Step ``fluctuations``: one packing folder -> ``clusters.csv`` + ``density.json``."""
    packing_dir = Path(packing_dir)
    packing = read_packing(packing_dir)
    summary = read_summary(packing_dir)
    missing = [k for k in [*STATE_POINT_COLUMNS, "Z"] if k not in summary]
    if missing:
        raise KeyError(f"{packing_dir / 'summary.json'}: missing key(s) {missing}")
    table, fit = packing_fluctuations(packing, params)
    record = {"sp": packing_dir.name, **{k: summary[k] for k in STATE_POINT_COLUMNS}}
    record.update(Z=summary["Z"], **fit)
    record["provenance"] = {
        "packing": str(packing_dir),
        "versions": versions(),
    }
    log.info(
        "sigma2 = %s +- %s, window [%s, %s], status %s",
        fit["sigma2"],
        fit["sigma2_err"],
        fit["n_min"],
        fit["n_max"],
        fit["status"],
    )
    atomic_write_csv(table, clusters_csv, provenance=record["provenance"])
    atomic_write_json(record, density_json)


DENSITY_COLUMNS = [
    "phi",
    "Z",
    "sigma2",
    "sigma2_err",
    "n_min",
    "n_max",
    "alpha",
    "alpha_err",
    "fit_status",
    "var_W1",
    "mean_W_dev",
    "n_seeds",
    "n_component",
]


def fluctuation_tables(
    clusters_csvs, density_jsons, fluctuations_csv, density_csv, config: dict | None = None
) -> None:
    """Step ``fluctuation_tables``: gather every packing's outputs into two tables.

    ``fluctuations.csv``: state point, ``sp``, ``n``, ``mean_W``, ``var_W``, ``var_W_err``.
    ``fluctuation_density.csv``: state point, ``sp``, ``DENSITY_COLUMNS`` (``alpha`` and
    ``alpha_err`` are the fit quality: log-log slope of the corrected variance, 1 when
    extensive; ``fit_status`` 'ok' or why sigma2 is NaN).
    """
    clusters_csvs, density_jsons = list(clusters_csvs), list(density_jsons)
    if len(clusters_csvs) != len(density_jsons):
        raise ValueError("fluctuation_tables: need one clusters.csv per density.json")
    rows, per_n = [], []
    for c_path, d_path in zip(clusters_csvs, density_jsons, strict=True):
        rec = read_json(d_path)
        sp_cols = {k: rec[k] for k in STATE_POINT_COLUMNS}
        row = {**sp_cols, "sp": rec["sp"]}
        row.update({k: rec[k] for k in DENSITY_COLUMNS if k != "fit_status"})
        row["fit_status"] = rec["status"]
        rows.append(row)
        t = pd.read_csv(c_path)
        missing = {"n", "mean_W", "var_W", "var_W_err"} - set(t.columns)
        if missing:
            raise ValueError(f"{c_path}: missing column(s) {sorted(missing)}")
        t = t[["n", "mean_W", "var_W", "var_W_err"]].copy()
        for k, v in sp_cols.items():
            t[k] = v
        t["sp"] = rec["sp"]
        per_n.append(t)
    cols = [*STATE_POINT_COLUMNS, "sp"]
    density = pd.DataFrame(rows, columns=[*cols, *DENSITY_COLUMNS])
    fluct = pd.concat(per_n, ignore_index=True) if per_n else pd.DataFrame()
    fluct = fluct.reindex(columns=[*cols, "n", "mean_W", "var_W", "var_W_err"])
    prov = {
        "inputs": [str(p) for p in density_jsons],
        "units": "W in V_g; sigma2 = var(W_n)/n in V_g^2 per particle",
        "cluster_rule": CLUSTER_RULE,
        "config": config or {},
    }
    atomic_write_csv(fluct, fluctuations_csv, provenance=prov)
    atomic_write_csv(density, density_csv, provenance=prov)


def fig1b(density_csv, fluctuations_csv, figure, color_by: str = "Z", max_curves: int = 4):
    """Step ``fig1b``: sigma2 against phi, inset var(W_n) against n with the fit windows."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from analysis.io import atomic_savefig
    from analysis.plots.fluctuations import plot_extensivity, plot_fluctuation_density

    density = pd.read_csv(density_csv)
    fluct = pd.read_csv(fluctuations_csv)
    fig, ax = plt.subplots(figsize=(5.0, 4.0), layout="constrained")
    plot_fluctuation_density(ax, density, color_by=color_by)
    inset = ax.inset_axes([0.55, 0.55, 0.42, 0.42])
    plot_extensivity(inset, fluct, density, max_curves=max_curves)
    inset.tick_params(labelsize=6)
    inset.xaxis.label.set_size(7)
    inset.yaxis.label.set_size(7)
    atomic_savefig(fig, figure, dpi=150)
    plt.close(fig)
