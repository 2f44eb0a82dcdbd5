"""Step ``overlapping_histograms``: a second estimator of the compactivity (analysis.histograms).

Inputs
------
- ``cluster_volumes.csv`` of every packing (step ``fluctuations``, in
  ``fluctuations/{sp}/``): the volume W_n (V_g) of every seed's n-cluster, grown on the
  contact network by the rule of the fluctuations, for n in ``fluctuations.histogram_sizes``
  (1 to ~200), with the seed's spatial block;
- ``fluctuation_density.csv``: the state point, ``sp`` and phi of each packing;
- ``equation_of_state.csv`` and its provenance: Eq. (1)'s 1/X on every line's grid, and
  the RCP state (``rcp_state``: d(1/X)/dphi = 1/(phi^2 sigma2) of the mu = 0 packings).

What is computed (``analysis.histograms.OverlappingHistograms``)
----------------------------------------------------------------
Along every Z(mu) line the packings are sorted by phi; each neighbouring pair (1 the denser,
2 the looser) and each n gives Delta(1/X) = 1/X1 - 1/X2 from the slope of the log ratio of
their W_n histograms on common bins, beside Eq. (1)'s prediction with its statistical and
systematic errors, and ``delta_inv_x_gauss`` = n (1/phi2 - 1/phi1) / var(W_n), what two
Gaussian histograms of the same variance give. At large n, where W_n is nearly Gaussian,
the histograms measure that difference, Eq. (1)'s with sigma2 = var(W_n)/n: agreement there
checks the straight log ratio (chi2_dof) and var(W_n)/n against the fitted sigma2, not an
independent compactivity. At n = 1 the cell volumes are far from Gaussian (k-gamma), and the
comparison is independent of Eq. (1). A cell or a small cluster is not an independent
subsystem (its neighbours share its faces), so the Edwards form P ~ Omega e^{-W/X} holds
for it only approximately.

Output
------
``overlapping_histograms.csv`` (``analysis.tables``), one row per pair and n, and a figure
of the histograms' Delta(1/X) against Eq. (1)'s. The provenance holds the agreement
(``analysis.histograms.summarise``): the slope R of Delta_hist = R Delta_Eq1 through the
origin with its error per line, over the frictional lines and over all pairs, and the pairs
within ``z_max``, for every n (``by_n``) and at the largest n (the headline).
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.histograms import OverlappingHistograms
from analysis.io import atomic_savefig, read_json, read_table, write_table

log = logging.getLogger(__name__)


def overlapping_histograms(cluster_volumes, fluctuation_density, equation_of_state,
                           eos_provenance, table, figure, *, config) -> None:  # fmt: skip
    """Step ``overlapping_histograms``: read the W_n samples of every packing (a list of
    ``fluctuations/{sp}/cluster_volumes.csv``), the packings' phi and the equation of state
    (paths), write ``table`` (with the summary in its provenance) and ``figure``."""
    samples = {}
    for path in cluster_volumes:
        s = read_table(path)
        samples[Path(path).parent.name] = tuple(s[c].to_numpy() for c in ("n", "block", "W"))
    packings = read_table(fluctuation_density)[["sp", "mu", "phi"]]
    rcp = read_json(eos_provenance).get("rcp_state") or None
    out, summary = OverlappingHistograms(config).compute(
        samples, packings, read_table(equation_of_state), rcp
    )
    write_table(out, table, "overlapping_histograms", {
        "step": "overlapping_histograms",
        "inputs": {"cluster_volumes": [str(p) for p in cluster_volumes],
                   "fluctuation_density": str(fluctuation_density),
                   "equation_of_state": str(equation_of_state)},
        "config": dict(config),
        "agreement": summary,
    })  # fmt: skip
    a = summary["frictional"] or summary["all"] or {}
    log.info("overlapping histograms: %d rows; at n = %s: R = %.3g +- %.2g (frictional lines), "
             "%s of %s pairs within %g sigma", len(out), summary["n"], a.get("R", math.nan),
             a.get("R_err", math.nan), a.get("n_within"), a.get("n_pairs"),
             summary["z_max"])  # fmt: skip
    _figure(out, figure)


def _figure(table: pd.DataFrame, figure) -> None:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4.5, 3.8), layout="constrained")
    ax = fig.add_subplot()
    markers = "osD^v<>ph*"
    for i, (n, t) in enumerate(table.groupby("n")):
        ax.errorbar(t["delta_inv_x_eq1"], t["delta_inv_x"], yerr=t["delta_inv_x_err"],
                    xerr=np.hypot(t["delta_inv_x_eq1_err"], t["delta_inv_x_eq1_sys"]),
                    fmt=markers[i % len(markers)], ms=3, capsize=2,
                    label=f"n = {n}")  # fmt: skip
    if len(table):
        lim = np.nanmax(np.abs(table[["delta_inv_x", "delta_inv_x_eq1"]].to_numpy(float)))
        lim = lim if np.isfinite(lim) and lim > 0 else 1.0
        ax.plot([-lim, lim], [-lim, lim], "k--", lw=0.8, label="equal")
    ax.axhline(0, color="0.8", lw=0.5)
    ax.set_xlabel(r"Eq. (1): $1/X_1 - 1/X_2$ ($\lambda/V_g$)")
    ax.set_ylabel(r"overlapping histograms of $W_n$")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6)
    else:
        ax.text(0.5, 0.5, "no pair of packings on one line", ha="center",
                transform=ax.transAxes)  # fmt: skip
    atomic_savefig(fig, figure, dpi=150)
