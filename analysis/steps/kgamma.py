"""Steps ``kgamma`` (k-Gamma fits of every packing's Voronoi volumes) and ``kgamma_figure``.

``kgamma`` reads each packing's ``final.dump`` and ``summary.json`` and writes

- ``results/tables/kgamma.csv``: one row per packing: the state point, ``sp``, ``phi``,
  ``Z``, ``k``, ``k_err``, ``V_min``, ``V_min_err`` (V_min free), ``k_fixed``,
  ``k_fixed_err`` (V_min fixed at ``kgamma.v_min_fixed``; NaN, with a warning in the log,
  where a cell is smaller than that), ``V_mean``; volumes in d^3
  (d the mean diameter); errors: delete-one-block jackknife over b^3 spatial blocks of
  cells (``analysis.kgamma``);
- ``results/tables/kgamma_histograms.csv``: per packing the normalised histogram of
  x = (V - V_min)/(<V> - V_min) with V_min fixed (columns ``sp``, ``phi``, ``x``,
  ``density``).

``kgamma_figure`` draws the collapsed histograms with the k-Gamma law.
"""

from __future__ import annotations

import logging

import pandas as pd

from analysis import kgamma as kg
from analysis.fluctuations import seed_blocks
from analysis.io import STATE_POINT_COLUMNS, read_json, read_packing_files, write_table
from analysis.voronoi import voronoi_volumes

log = logging.getLogger(__name__)

TABLE_COLUMNS = [
    "phi",
    "Z",
    "k",
    "k_err",
    "V_min",
    "V_min_err",
    "k_fixed",
    "k_fixed_err",
    "V_mean",
]


def packing_kgamma(packing, config: dict) -> tuple[dict, pd.DataFrame]:
    """k-Gamma fits (V_min free and fixed) and the collapsed histogram of one ``Packing``.

    ``config``: the validated ``kgamma`` section. Volumes in units of d^3.
    """
    d = packing.mean_diameter
    v = voronoi_volumes(packing) / d**3
    groups = seed_blocks(
        packing.positions, packing.box_lo, packing.box_length, config["blocks_per_side"]
    )
    free = kg.kgamma_fit(v, groups)
    v_min = config["v_min_fixed"]
    if v_min < v.min():
        fixed = kg.kgamma_fit(v, groups, v_min=v_min)
    else:  # overlapping or polydisperse grains (e.g. an imported packing): no fixed fit
        log.warning("smallest cell %.4f d^3 <= v_min_fixed %.4f: k_fixed is NaN", v.min(), v_min)
        fixed = {"k": float("nan"), "k_err": float("nan")}
    x, dens = kg.collapsed_histogram(v, v_min, config["bins"], config["x_max"])
    row = {
        "k": free["k"],
        "k_err": free["k_err"],
        "V_min": free["v_min"],
        "V_min_err": free["v_min_err"],
        "k_fixed": fixed["k"],
        "k_fixed_err": fixed["k_err"],
        "V_mean": free["v_mean"],
    }
    return row, pd.DataFrame({"x": x, "density": dens})


def kgamma(dumps, summaries, table, histograms, config: dict) -> None:
    """Step ``kgamma``: every packing's dump and summary -> ``table`` and ``histograms``."""
    dumps, summaries = list(dumps), list(summaries)
    if len(dumps) != len(summaries):
        raise ValueError("kgamma: need one summary.json per final.dump")
    rows, hists = [], []
    for dump, summary in zip(dumps, summaries, strict=True):
        state = read_json(summary)
        packing = read_packing_files(dump)
        phi = packing.N * packing.grain_volume / packing.volume
        row, hist = packing_kgamma(packing, config)
        log.info("%s: k = %.2f +- %.2f (V_min %.3f), k_fixed = %.2f", state["id"], row["k"],
                 row["k_err"], row["V_min"], row["k_fixed"])  # fmt: skip
        sp_cols = {k: state[k] for k in STATE_POINT_COLUMNS}
        rows.append({**sp_cols, "sp": state["id"], "phi": phi, "Z": state["Z"], **row})
        hist.insert(0, "phi", phi)
        hist.insert(0, "sp", state["id"])
        hists.append(hist)
    cols = [*STATE_POINT_COLUMNS, "sp", *TABLE_COLUMNS]
    prov = {
        "inputs": [str(p) for p in dumps],
        "method": "maximum likelihood (scipy.stats.gamma.fit), jackknife over spatial blocks",
        "config": dict(config),
    }
    write_table(pd.DataFrame(rows, columns=cols), table, "kgamma", prov)
    hist_df = pd.concat(hists, ignore_index=True) if hists else pd.DataFrame()
    write_table(hist_df.reindex(columns=["sp", "phi", "x", "density"]), histograms,
                "kgamma_histograms", prov)  # fmt: skip


def kgamma_figure(table, histograms, figure) -> None:
    """Step ``kgamma_figure``: collapsed histograms of every packing and the k-Gamma law."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from analysis.io import atomic_savefig
    from analysis.plots.kgamma import plot_kgamma_collapse

    fig, ax = plt.subplots(figsize=(5.0, 3.8), layout="constrained")
    plot_kgamma_collapse(ax, pd.read_csv(table), pd.read_csv(histograms))
    atomic_savefig(fig, figure, dpi=150)
    plt.close(fig)
