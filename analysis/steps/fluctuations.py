"""Steps ``fluctuations`` (one packing), ``fluctuation_tables`` (all packings), ``fig1b``.

``fluctuations`` reads the files of one packing (``dump``, ``contacts``, ``summary``) and
writes, under ``results/fluctuations/{sp}/``:

- ``clusters.csv``: one row per cluster size n = 1..n_max: ``n``, ``mean_W``,
  ``mean_W_err``, ``var_W``, ``var_W_err``, ``n_clusters`` for clusters grown on the
  contact network, and ``mean_W_euclid``, ``var_W_euclid``, ``var_W_euclid_err`` for the
  clusters of the n nearest centres (W in units of V_g; errors: delete-one-block jackknife
  over b^3 spatial blocks of seeds).
- ``density.json`` (the ``record``): the surface-corrected extensivity fit
  (``analysis.fluctuations.extensivity_fit``) of both cluster rules, the structure-factor
  estimate, var(W_n)/n at n_max, the plateau ratio, the state point, phi, Z, the cluster
  rule and provenance.

``fluctuation_tables`` gathers them into ``results/tables/fluctuations.csv`` and
``results/tables/fluctuation_density.csv`` (columns: ``DENSITY_COLUMNS``, documented
there). The settings are the validated ``fluctuations`` section of the config: the schema
holds every default and bound, ``analysis.campaign.CROSS_KEY_RULES`` the cross-key rules.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pandas as pd

from analysis import fluctuations as fl
from analysis.io import (
    STATE_POINT_COLUMNS,
    atomic_write_csv,
    atomic_write_json,
    read_json,
    read_packing_files,
    versions,
)
from analysis.packing import geometric_contacts
from analysis.structure import s_kmin
from analysis.voronoi import voronoi_volumes

log = logging.getLogger(__name__)

CLUSTER_RULE = (
    "clusters grow on the largest connected component of the contact network; order from "
    "a seed by (BFS hop level, tie-break, row index); the n-cluster is the first n "
    "particles. Cross-check: the seed and its n - 1 nearest centres. Errors: delete-one-"
    "block jackknife over b^3 spatial blocks of seeds"
)

#: Keys of the fluctuations section that only the figure reads.
FIGURE_KEYS = ("color_by", "max_curves")


def _fit(moments: list, truth: np.ndarray, n_particles: int, cfg: dict) -> tuple:
    """Surrogate-calibrated extensivity fit of the packing's moments ``moments[0]``.

    ``moments[1:]`` are the independent-volume surrogates (variances ``truth``) on the same
    clusters. Returns (fit, var_jk (B, n_max), (<W_n>, var(W_n))).
    """
    mom = moments[0]
    scale, scale_err = fl.surrogate_error_scale(
        moments[1:], truth, n_particles, cfg["n_lo"], grid_points=cfg["grid_points"]
    )
    mean, var = mom.mean_var()
    var_jk = mom.jackknife()[1]
    fit = fl.extensivity_fit(
        mom.n,
        var,
        var_jk,
        n_particles,
        n_lo=cfg["n_lo"],
        grid_points=cfg["grid_points"],
        chi2_max=cfg["chi2_max"],
        shift_z=cfg["shift_z"],
        error_scale=scale if np.isfinite(scale) else 1.0,
    )
    fit["error_scale_err"] = scale_err
    return fit, var_jk, (mean, var)


def packing_fluctuations(packing, config: dict) -> tuple[pd.DataFrame, dict]:
    """Cluster moments and extensivity fits of one ``Packing`` (no file I/O).

    ``config`` is the validated ``fluctuations`` section. Returns the per-n table (W in
    V_g) and the fit record (see the module docstring and ``DENSITY_COLUMNS``).
    """
    cfg = config
    vg = packing.grain_volume
    w = voronoi_volumes(packing) / vg
    if len(packing.contacts):
        pairs, source = packing.contacts, "force-carrying contacts (contacts.dump)"
    else:
        pairs, _ = geometric_contacts(packing, cfg["gap_tol"])
        source = f"geometric contacts, gap <= {cfg['gap_tol']:g} d"
    comp = fl.largest_component(fl.adjacency(pairs, packing.N))
    members = np.flatnonzero(comp)
    n_max = max(1, int(np.floor(cfg["n_max_fraction"] * packing.N)))
    n_max = min(n_max, len(members))
    rng = np.random.default_rng(cfg["seed"])
    seeds = members
    if cfg["n_seeds"] and cfg["n_seeds"] < len(members):
        seeds = np.sort(rng.choice(members, size=cfg["n_seeds"], replace=False))
    # The n-nearest-centre cross-check seeds from any particle, at most euclid_seeds of them.
    n_euclid = min(cfg["n_seeds"] or packing.N, cfg["euclid_seeds"] or packing.N)
    all_seeds = np.arange(packing.N)
    if n_euclid < packing.N:
        all_seeds = np.sort(rng.choice(packing.N, size=n_euclid, replace=False))
    b = cfg["blocks_per_side"]
    blocks = fl.seed_blocks(packing.positions[seeds], packing.box_lo, packing.box_length, b)
    log.info("N=%d, component %d, seeds %d, n_max %d", packing.N, len(members), len(seeds), n_max)
    # Independent-volume surrogates on the same clusters calibrate the jackknife errors. Their
    # stream is not the tie-break's (default_rng(seed)), else values and ranks would correlate.
    surrogate_rng = np.random.default_rng([cfg["seed"], 2])
    surrogates = surrogate_rng.standard_normal((cfg["surrogates"], packing.N))
    fields = np.vstack([w, surrogates])
    grid = fl.log_grid(n_max, cfg["grid_points"])  # the surrogates are needed on the fit grid only
    moms = fl.cluster_moments(
        fields,
        pairs,
        packing.positions,
        packing.box_length,
        seeds,
        blocks,
        n_max,
        tie_break=cfg["tie_break"],
        tie_seed=cfg["seed"],
        surrogate_sizes=grid,
    )
    mom = moms[0]
    fit, var_jk, (mean, var) = _fit(moms, surrogates[:, members].var(1, ddof=1), packing.N, cfg)
    e_blocks = fl.seed_blocks(packing.positions[all_seeds], packing.box_lo, packing.box_length, b)
    e_moms = fl.euclid_cluster_moments(
        fields, packing.positions, packing.box_length, all_seeds, e_blocks, n_max,
        surrogate_sizes=grid,
    )  # fmt: skip
    e_fit, e_var_jk, (e_mean, e_var) = _fit(e_moms, surrogates.var(1, ddof=1), packing.N, cfg)
    table = pd.DataFrame(
        {
            "n": mom.n,
            "mean_W": mean,
            "mean_W_err": fit["error_scale"] * fl.jackknife_error(mom.jackknife()[0]),
            "var_W": var,
            "var_W_err": fit["error_scale"] * fl.jackknife_error(var_jk),
            "n_clusters": mom.count.sum(0).astype(np.int64),
            "mean_W_euclid": e_mean,
            "var_W_euclid": e_var,
            "var_W_euclid_err": e_fit["error_scale"] * fl.jackknife_error(e_var_jk),
        }
    )
    phi = packing.N * vg / packing.volume
    sk = s_kmin(packing.positions, packing.box_length)
    s2_nmax, s2_nmax_err = fl.var_per_n_at(mom.n, var, var_jk, n_max)
    s2_nmax_err *= fit["error_scale"]
    try:
        plateau = fl.plateau_ratio(mom.n, var, packing.N)
        plateau_err = fit["error_scale"] * fl.plateau_ratio_error(mom.n, var_jk, packing.N)
    except ValueError as exc:  # N < 100, or n_max_fraction < 0.1: no N/100 or N/10 cluster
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
        config=dict(cfg),
    )
    return table, record


def fluctuations(dump, contacts, summary, clusters, record, config: dict) -> None:
    """Step ``fluctuations``: one packing's files -> ``clusters`` csv + ``record`` json."""
    packing = read_packing_files(dump, contacts)
    state = read_json(summary)
    missing = [k for k in [*STATE_POINT_COLUMNS, "Z", "id"] if k not in state]
    if missing:
        raise KeyError(f"{summary}: missing key(s) {missing}")
    cfg = {k: v for k, v in config.items() if k not in FIGURE_KEYS}
    table, fit = packing_fluctuations(packing, cfg)
    rec = {"sp": state["id"], **{k: state[k] for k in STATE_POINT_COLUMNS}, "Z": state["Z"]}
    rec.update(fit)
    rec["provenance"] = {
        "inputs": {"dump": str(dump), "contacts": str(contacts), "summary": str(summary)},
        "versions": versions(),
    }
    log.info(
        "sigma2 = %.5g +- %.3g, b = %.3g +- %.3g, chi2/dof %.2f, shift %.3g: %s; "
        "sigma2_euclid = %.5g +- %.3g (%s); sigma2_sk = %.5g; plateau %.3f +- %.2g",
        fit["sigma2"],
        fit["sigma2_err"],
        fit["surface_b"],
        fit["surface_b_err"],
        fit["chi2_dof"],
        fit["sigma2_window_shift"],
        fit["fit_status"],
        fit["sigma2_euclid"],
        fit["sigma2_euclid_err"],
        fit["fit_status_euclid"],
        fit["sigma2_sk"],
        fit["plateau"],
        fit["plateau_err"],
    )
    atomic_write_csv(table, clusters, provenance=rec["provenance"])
    atomic_write_json(rec, record)


#: Columns of fluctuation_density.csv after the state point and ``sp`` (V_g^2 units):
#:
#: - ``sigma2``, ``sigma2_err``: fluctuation density of the fit
#:   var(W_n) = sigma2 n (1 - n/N) + b n^(2/3) over [n_min, n_max] (contact clusters);
#:   ``surface_b``, ``surface_b_err``: b; ``chi2_dof``: mean squared residual / its error;
#:   ``sigma2_window_shift``: sigma2 over [2 n_min, n_max] minus sigma2; ``error_scale``:
#:   the surrogate factor applied to the jackknife errors (``surrogate_error_scale``);
#: - ``fit_status``: ``extensive`` when the fit passed both tests (residuals consistent with
#:   their errors, sigma2 stable under the window shift); else ``residuals_inconsistent``,
#:   ``window_unstable`` (or both, joined by '+') or ``too_few_points``. sigma2 is kept
#:   whatever the status;
#: - ``sigma2_euclid``, ``sigma2_euclid_err``, ``fit_status_euclid``: the same fit for
#:   clusters of the n nearest centres;
#: - ``sigma2_sk`` = S_kmin / phi^2, ``S_kmin``: S(k) averaged over the box wave vectors
#:   with 0 < |k| <= 3 (2 pi / L) (``analysis.structure.s_kmin``);
#: - ``sigma2_nmax``, ``sigma2_nmax_err``: var(W_n)/n at n = n_max (~N/10), the paper's
#:   reading; ``plateau``: var(W_n)/n at N/10 over that at N/100 (contact clusters);
#:   ``plateau_err``: its jackknife error (``plateau_ratio_error``, times error_scale;
#:   NaN in records made before it existed);
#: - ``alpha``, ``alpha_err``: log-log slope of var(W_n)/(1 - n/N) over the window
#:   (diagnostic only); ``var_W1``: single-cell variance; ``mean_W_dev``: largest
#:   |<W_n> phi / n - 1|; ``n_seeds``, ``n_component``.
DENSITY_COLUMNS = [
    "phi",
    "Z",
    "sigma2",
    "sigma2_err",
    "surface_b",
    "surface_b_err",
    "chi2_dof",
    "sigma2_window_shift",
    "fit_status",
    "error_scale",
    "n_min",
    "n_max",
    "sigma2_euclid",
    "sigma2_euclid_err",
    "fit_status_euclid",
    "sigma2_sk",
    "S_kmin",
    "sigma2_nmax",
    "sigma2_nmax_err",
    "plateau",
    "plateau_err",
    "alpha",
    "alpha_err",
    "var_W1",
    "mean_W_dev",
    "n_seeds",
    "n_component",
]

PER_N_COLUMNS = ["n", "mean_W", "var_W", "var_W_err", "var_W_euclid", "var_W_euclid_err"]


def fluctuation_tables(clusters, records, fluctuations, density, config: dict) -> None:
    """Step ``fluctuation_tables``: every packing's outputs -> two tables.

    ``fluctuations``: state point, ``sp`` and ``PER_N_COLUMNS`` per cluster size.
    ``density``: state point, ``sp`` and ``DENSITY_COLUMNS``. ``config`` (the
    fluctuations section) goes into the provenance.
    """
    clusters, records = list(clusters), list(records)
    if len(clusters) != len(records):
        raise ValueError("fluctuation_tables: need one clusters.csv per record")
    rows, per_n = [], []
    for c_path, r_path in zip(clusters, records, strict=True):
        rec = read_json(r_path)
        sp_cols = {k: rec[k] for k in STATE_POINT_COLUMNS}
        rec.setdefault("plateau_err", math.nan)  # records made before it existed
        rows.append({**sp_cols, "sp": rec["sp"], **{k: rec[k] for k in DENSITY_COLUMNS}})
        t = pd.read_csv(c_path)
        missing = set(PER_N_COLUMNS) - set(t.columns)
        if missing:
            raise ValueError(f"{c_path}: missing column(s) {sorted(missing)}")
        t = t[PER_N_COLUMNS].copy()
        for k, v in sp_cols.items():
            t[k] = v
        t["sp"] = rec["sp"]
        per_n.append(t)
    cols = [*STATE_POINT_COLUMNS, "sp"]
    table = pd.DataFrame(rows, columns=[*cols, *DENSITY_COLUMNS])
    fluct = pd.concat(per_n, ignore_index=True) if per_n else pd.DataFrame()
    fluct = fluct.reindex(columns=[*cols, *PER_N_COLUMNS])
    prov = {
        "inputs": [str(p) for p in records],
        "units": "W in V_g; sigma2 = var(W_n)/n in V_g^2 per particle",
        "cluster_rule": CLUSTER_RULE,
        "columns": "see analysis.steps.fluctuations.DENSITY_COLUMNS",
        "config": dict(config),
    }
    atomic_write_csv(fluct, fluctuations, provenance=prov)
    atomic_write_csv(table, density, provenance=prov)


def fig1b(density, fluctuations, eos_provenance, figure, color_by: str, max_curves: int) -> None:
    """Step ``fig1b``: sigma2 against phi; inset var(W_n)/n against n, both cluster rules;
    the title states the collapse test of the equation of state (``sigma2_collapse`` of
    ``eos_provenance``, analysis.eos.collapse_test)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from analysis.io import atomic_savefig, read_json
    from analysis.plots.fluctuations import (
        collapse_title,
        plot_extensivity,
        plot_fluctuation_density,
    )

    density_df = pd.read_csv(density)
    fluct = pd.read_csv(fluctuations)
    fig, ax = plt.subplots(figsize=(5.0, 4.0), layout="constrained")
    plot_fluctuation_density(ax, density_df, color_by=color_by)
    collapse_title(ax, read_json(eos_provenance).get("sigma2_collapse"))
    inset = ax.inset_axes([0.55, 0.58, 0.42, 0.39])
    plot_extensivity(inset, fluct, density_df, max_curves=max_curves)
    inset.tick_params(labelsize=6)
    inset.xaxis.label.set_size(7)
    inset.yaxis.label.set_size(7)
    atomic_savefig(fig, figure, dpi=150)
    plt.close(fig)
