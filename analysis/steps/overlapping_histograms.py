"""Step ``overlapping_histograms``: a second estimator of the compactivity (analysis.histograms).

Inputs
------
- ``kgamma_histograms.csv`` (step ``kgamma``): per packing the histogram of the single-cell
  reduced volume x = (V - V_min)/(<V> - V_min), V_min = ``kgamma.v_min_fixed`` (d^3),
  as a density over all N cells on equal bins of x;
- ``kgamma.csv``: the state point, phi, ``V_mean`` (d^3) and N of each packing;
- ``equation_of_state.csv`` and its provenance: Eq. (1)'s 1/X on every line's grid, and
  the RCP state (``rcp_state``: d(1/X)/dphi = 1/(phi^2 sigma2) of the mu = 0 packings).

What is computed
----------------
Each histogram is turned back into counts of the cell volume W = V / (pi/6) in V_g
(count = density N dx). Along every Z(mu) line the packings are sorted by phi, and each
neighbouring pair (1 the denser, 2 the looser) gives Delta(1/X) = 1/X1 - 1/X2 from the
slope of ln(c1/c2) against W (``analysis.histograms.log_ratio_fit``; both histograms
rebinned by centre onto common bins as wide as the coarser of the two). Eq. (1)'s
prediction for the pair is 1/X(phi1) - 1/X(phi2) interpolated on the line's grid (1/X = 0
at phi_RLP), with the relative errors X_err/X (statistical) and
hypot(X_sys, X_form, X_gas)/X (systematic) at the pair's mid phi; on the RCP state
(mu = 0) it is d(1/X)/dphi (phi1 - phi2). Both are in 1/V_g (lambda = 1).

Beside them, ``delta_inv_x_cell`` = (1/phi2 - 1/phi1) / var(W_1) (var_W1 of
``fluctuation_density.csv``, the mean of the pair): what a Gaussian single-cell histogram
of variance var(W_1) gives, i.e. the cell's own compactivity. Eq. (1) uses var(W_n)/n at
large n instead; the two differ where the cells' volumes are correlated.

The subsystem is one Voronoi cell (n = 1): the histograms at larger n need W_n samples
that the fluctuations step does not store. A cell is not an independent subsystem (its
neighbours share its faces), so the Edwards form P ~ Omega e^{-W/X} holds for it only
approximately; the fit's chi2/dof says how straight the log ratio is.

Output
------
``overlapping_histograms.csv`` (``COLUMNS``), one row per pair, and a figure of the
histograms' Delta(1/X) against Eq. (1)'s. The provenance holds the agreement: the slope
R of Delta_hist = R Delta_Eq1 through the origin (``proportionality_fit``; 1 if the
estimators agree) with its error, per line and over all pairs, and the pairs within
``z_max`` of each other.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pandas as pd

from analysis import histograms as oh
from analysis.io import STATE_POINT_COLUMNS, atomic_savefig, read_json, write_table

log = logging.getLogger(__name__)

COLUMNS = [
    "mu",
    "sp_1",
    "sp_2",
    "phi_1",
    "phi_2",
    "n",
    "delta_inv_x",
    "delta_inv_x_err",
    "chi2_dof",
    "n_bins",
    "delta_inv_x_eq1",
    "delta_inv_x_eq1_err",
    "delta_inv_x_eq1_sys",
    "z",
    "delta_inv_x_cell",
]
GRAIN_VOLUME_D3 = math.pi / 6.0  # V_g in units of d^3 (monodisperse spheres)


def _require(df, columns, name):
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{name}: missing columns {missing} (has {list(df.columns)})")


def cell_histogram(x, density, n_cells: int, v_min: float, v_mean: float):
    """(edges (K + 1,), counts (K,)) of W in V_g from one packing's reduced-volume density.

    x : (K,) equally spaced bin centres of x = (V - v_min)/(v_mean - v_min); density :
    (K,) counts / (n_cells dx); v_min, v_mean in d^3.
    """
    x = np.asarray(x, dtype=float)
    order = np.argsort(x)
    x, density = x[order], np.asarray(density, dtype=float)[order]
    dx = float(np.median(np.diff(x)))
    if not np.allclose(np.diff(x), dx, rtol=1e-6, atol=1e-9):
        raise ValueError("kgamma histogram bins are not equally spaced")
    edges_x = np.concatenate([x - dx / 2, [x[-1] + dx / 2]])
    edges = (v_min + edges_x * (v_mean - v_min)) / GRAIN_VOLUME_D3
    return edges, density * n_cells * dx


def pair_difference(h1, h2, min_count: float) -> dict:
    """Delta(1/X) of two cell histograms (edges, counts) on common bins (module docstring)."""
    (e1, c1), (e2, c2) = h1, h2
    lo, hi = max(e1[0], e2[0]), min(e1[-1], e2[-1])
    width = max(np.diff(e1).mean(), np.diff(e2).mean())
    if not hi - lo > 3 * width:
        return oh.log_ratio_fit(np.linspace(0, 1, 4), np.zeros(3), np.zeros(3), min_count)
    edges = lo + width * np.arange(int((hi - lo) // width) + 1)
    return oh.log_ratio_fit(edges, oh.rebin(e1, c1, edges), oh.rebin(e2, c2, edges), min_count)


def _eq1(line_rows, phi1, phi2):
    """Eq. (1)'s 1/X(phi1) - 1/X(phi2) on one line's grid with relative stat and sys errors."""
    g = line_rows.sort_values("phi")
    phi = g["phi"].to_numpy(float)
    X = g["X"].to_numpy(float)
    inv = np.where(np.isinf(X), 0.0, 1.0 / X)
    delta = float(np.interp(phi1, phi, inv) - np.interp(phi2, phi, inv))
    mid = 0.5 * (phi1 + phi2)
    fin = np.isfinite(X)
    x_mid = float(np.interp(mid, phi[fin], X[fin]))
    rel = float(np.interp(mid, phi[fin], g["X_err"].to_numpy(float)[fin])) / x_mid
    sys_cols = [c for c in ("X_sys", "X_form", "X_gas") if c in g]
    sys2 = sum(np.interp(mid, phi[fin], np.nan_to_num(g[c].to_numpy(float)[fin])) ** 2
               for c in sys_cols)  # fmt: skip
    return delta, abs(delta) * rel, abs(delta) * math.sqrt(sys2) / x_mid


def compute_overlapping_histograms(hist, kgamma, eos, eos_prov, density=None, *, v_min,
                                   min_count, z_max):  # fmt: skip
    """The pair table (``COLUMNS``) and its summary from the tables in memory (density: the
    fluctuation_density table, for ``delta_inv_x_cell``; None leaves it NaN)."""
    _require(hist, ["sp", "x", "density"], "kgamma_histograms.csv")
    _require(kgamma, [*STATE_POINT_COLUMNS, "sp", "phi", "V_mean"], "kgamma.csv")
    _require(eos, ["mu", "phi", "X", "X_err"], "equation_of_state.csv")
    rcp = (eos_prov or {}).get("rcp_state") or {}
    cells = {
        sp: cell_histogram(g["x"], g["density"], int(row["N"]), v_min, float(row["V_mean"]))
        for sp, g in hist.groupby("sp")
        for row in [kgamma.set_index("sp").loc[sp]]
    }
    var1 = {}
    if density is not None and {"sp", "var_W1"} <= set(density.columns):
        var1 = dict(zip(density["sp"], density["var_W1"].astype(float), strict=True))
    rows = []
    for mu, line in kgamma.sort_values("phi").groupby("mu"):
        line = line[line["sp"].isin(list(cells))]
        eos_line = eos[eos["mu"] == mu]
        pairs = zip(line.iloc[1:].iterrows(), line.iloc[:-1].iterrows(), strict=True)
        for (_, a), (_, b) in pairs:
            res = pair_difference(cells[a["sp"]], cells[b["sp"]], min_count)
            phi1, phi2 = float(a["phi"]), float(b["phi"])
            if len(eos_line) > 1:
                d_eq1, e_eq1, s_eq1 = _eq1(eos_line, phi1, phi2)
            elif float(mu) == 0.0 and rcp:
                d_eq1 = rcp["inv_X_slope"] * (phi1 - phi2)
                e_eq1, s_eq1 = rcp["inv_X_slope_err"] * abs(phi1 - phi2), 0.0
            else:
                d_eq1 = e_eq1 = s_eq1 = math.nan
            total = math.sqrt(res["delta_inv_x_err"] ** 2 + e_eq1**2 + s_eq1**2)
            v1 = 0.5 * (var1.get(a["sp"], math.nan) + var1.get(b["sp"], math.nan))
            cell = (1.0 / phi2 - 1.0 / phi1) / v1
            rows.append({
                "mu": mu, "sp_1": a["sp"], "sp_2": b["sp"], "phi_1": phi1, "phi_2": phi2,
                "n": 1, "delta_inv_x": res["delta_inv_x"],
                "delta_inv_x_err": res["delta_inv_x_err"],
                "chi2_dof": res["chi2"] / res["dof"] if res["dof"] else math.nan,
                "n_bins": res["n_bins"], "delta_inv_x_eq1": d_eq1,
                "delta_inv_x_eq1_err": e_eq1, "delta_inv_x_eq1_sys": s_eq1,
                "z": (res["delta_inv_x"] - d_eq1) / total if total > 0 else math.nan,
                "delta_inv_x_cell": cell,
            })  # fmt: skip
    table = pd.DataFrame(rows, columns=COLUMNS)
    return table, summarise(table, z_max)


def summarise(table: pd.DataFrame, z_max: float) -> dict:
    """Agreement of the histograms with Eq. (1): slope R through the origin, per line and
    over all pairs, and the pairs within z_max (see the module docstring)."""

    def fit(t):
        eq1_err = np.hypot(t["delta_inv_x_eq1_err"], t["delta_inv_x_eq1_sys"])
        r = oh.proportionality_fit(t["delta_inv_x_eq1"], t["delta_inv_x"], eq1_err,
                                   t["delta_inv_x_err"])  # fmt: skip
        z = t["z"].to_numpy(float)
        r["n_within"] = int(np.sum(np.abs(z[np.isfinite(z)]) <= z_max))
        r["n_pairs"] = int(np.isfinite(z).sum())
        return r

    lines = {str(mu): fit(t) for mu, t in table.groupby("mu")}
    frictional = table[table["mu"] != 0]
    cell = oh.proportionality_fit(frictional["delta_inv_x_cell"], frictional["delta_inv_x"],
                                  0.0 * frictional["delta_inv_x"],
                                  frictional["delta_inv_x_err"])  # fmt: skip
    return {
        "rule": "Delta_hist = R Delta_Eq1 through the origin (effective variance, error scaled "
        "by sqrt(max(1, chi2/dof))); R = 1 when the two estimators agree",
        "z_max": float(z_max),
        "all": fit(table) if len(table) else None,
        "frictional": fit(frictional) if len(frictional) else None,
        "lines": lines,
        "cell_frictional": cell,
    }


def overlapping_histograms(histograms, kgamma, equation_of_state, eos_provenance, table,
                           figure, *, fluctuation_density=None, v_min, min_count,
                           z_max) -> None:  # fmt: skip
    """Step ``overlapping_histograms``: read the kgamma tables and the equation of state
    (paths), write ``table`` (with the summary in its provenance) and ``figure``."""
    eos = pd.read_csv(equation_of_state)
    prov = read_json(eos_provenance)
    out, summary = compute_overlapping_histograms(
        pd.read_csv(histograms), pd.read_csv(kgamma), eos, prov,
        pd.read_csv(fluctuation_density) if fluctuation_density is not None else None,
        v_min=v_min, min_count=min_count, z_max=z_max,
    )  # fmt: skip
    write_table(out, table, "overlapping_histograms", {
        "step": "overlapping_histograms",
        "inputs": {"histograms": str(histograms), "kgamma": str(kgamma),
                   "equation_of_state": str(equation_of_state)},
        "config": {"v_min": v_min, "min_count": min_count, "z_max": z_max},
        "agreement": summary,
    })  # fmt: skip
    a = summary["frictional"] or summary["all"] or {}
    log.info("overlapping histograms: %d pairs; R = %.3g +- %.2g (frictional lines), %s of %s "
             "pairs within %g sigma", len(out), a.get("R", math.nan), a.get("R_err", math.nan),
             a.get("n_within"), a.get("n_pairs"), z_max)  # fmt: skip
    _figure(out, figure)


def _figure(table: pd.DataFrame, figure) -> None:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4.5, 3.8), layout="constrained")
    ax = fig.add_subplot()
    for mu, t in table.groupby("mu"):
        ax.errorbar(t["delta_inv_x_eq1"], t["delta_inv_x"], yerr=t["delta_inv_x_err"],
                    xerr=np.hypot(t["delta_inv_x_eq1_err"], t["delta_inv_x_eq1_sys"]),
                    fmt="o", ms=3, capsize=2, label=f"mu = {mu:g}")  # fmt: skip
    if len(table):
        lim = np.nanmax(np.abs(table[["delta_inv_x", "delta_inv_x_eq1"]].to_numpy(float)))
        lim = lim if np.isfinite(lim) and lim > 0 else 1.0
        ax.plot([-lim, lim], [-lim, lim], "k--", lw=0.8, label="equal")
    ax.axhline(0, color="0.8", lw=0.5)
    ax.set_xlabel(r"Eq. (1): $1/X_1 - 1/X_2$ ($\lambda/V_g$)")
    ax.set_ylabel(r"overlapping histograms (single cells)")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6)
    else:
        ax.text(0.5, 0.5, "no pair of packings on one line", ha="center",
                transform=ax.transAxes)  # fmt: skip
    atomic_savefig(fig, figure, dpi=150)
