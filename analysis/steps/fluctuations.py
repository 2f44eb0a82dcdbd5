"""Steps ``fluctuations`` (one packing), ``fluctuation_tables`` (all packings), ``fig1b``.

``fluctuations`` reads the files of one packing (``dump``, ``contacts``, ``summary``), calls
``analysis.fluctuations.PackingFluctuations`` (the numerics) and writes, under
``results/fluctuations/{sp}/``:

- ``clusters.csv``: one row per cluster size n = 1..n_max: ``n``, ``mean_W``,
  ``mean_W_err``, ``var_W``, ``var_W_err``, ``n_clusters`` for clusters grown on the
  contact network, and ``mean_W_euclid``, ``var_W_euclid``, ``var_W_euclid_err`` for the
  clusters of the n nearest centres (W in units of V_g; errors: delete-one-block jackknife
  over b^3 spatial blocks of seeds).
- ``cluster_volumes.csv``: ``n``, ``block``, ``W``: the volume W (V_g) of every seed's
  n-cluster for n in ``histogram_sizes`` (up to n_max), with the seed's jackknife block;
  read by step ``overlapping_histograms``.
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

import pandas as pd

from analysis import fluctuations as fl
from analysis.io import (
    STATE_POINT_COLUMNS,
    atomic_write_csv,
    atomic_write_json,
    read_json,
    read_packing_files,
    versions,
    write_table,
)

log = logging.getLogger(__name__)


def fluctuations(dump, contacts, summary, clusters, record, cluster_volumes,
                 config: dict) -> None:  # fmt: skip
    """Step ``fluctuations``: one packing's files -> ``clusters`` csv, ``record`` json and
    ``cluster_volumes`` csv (the samples of W_n at the histogram sizes)."""
    packing = read_packing_files(dump, contacts)
    state = read_json(summary)
    missing = [k for k in [*STATE_POINT_COLUMNS, "Z", "id"] if k not in state]
    if missing:
        raise KeyError(f"{summary}: missing key(s) {missing}")
    result = fl.PackingFluctuations(fl.FluctuationSettings.from_config(config)).compute(packing)
    table, fit = pd.DataFrame(result.table), result.record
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
    atomic_write_csv(pd.DataFrame(result.samples), cluster_volumes, provenance=rec["provenance"])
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
        "cluster_rule": fl.CLUSTER_RULE,
        "config": dict(config),
    }
    write_table(fluct, fluctuations, "fluctuations", prov)
    write_table(table, density, "fluctuation_density", prov)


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
