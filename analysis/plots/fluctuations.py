"""Figure 1b: fluctuation density against phi, and var(W_n)/n against n for both cluster rules.

Both functions take the tables of ``results/tables/`` as DataFrames and an ``Axes``, draw,
and return the ``Axes``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib import cm, colors

__all__ = ["plot_fluctuation_density", "plot_extensivity", "pick_examples", "collapse_title"]


def _extensive(df: pd.DataFrame) -> np.ndarray:
    if "fit_status" not in df:
        return np.isfinite(df["sigma2"].to_numpy(dtype=float))
    return (df["fit_status"] == "extensive").to_numpy()


def plot_fluctuation_density(ax, density_df: pd.DataFrame, color_by: str):
    """sigma2 against phi with error bars, coloured by ``color_by`` (Z or mu).

    Filled markers: the fit passed (``fit_status`` 'extensive'); open markers: it failed
    (sigma2 kept, the status says why). Grey diamonds: ``sigma2_euclid`` (clusters of the
    n nearest centres) where the table has it. Packings with a NaN sigma2 are only counted.
    """
    df = density_df.copy()
    finite = np.isfinite(df["sigma2"].to_numpy(dtype=float))
    ext = _extensive(df)
    c = df[color_by].to_numpy(dtype=float)
    cf = np.isfinite(c) & finite
    if cf.any():
        lo, hi = np.nanmin(c[cf]), np.nanmax(c[cf])
        norm = colors.Normalize(lo, hi if hi > lo else lo + 1.0)
    else:
        norm = colors.Normalize(0.0, 1.0)
    cmap = cm.viridis
    for k in np.flatnonzero(finite):
        row = df.iloc[k]
        col = cmap(norm(c[k])) if np.isfinite(c[k]) else "0.5"
        ax.errorbar(row["phi"], row["sigma2"], yerr=row["sigma2_err"], fmt="o", ms=4,
                    color=col, ecolor=col, capsize=2,
                    markerfacecolor=col if ext[k] else "white")  # fmt: skip
    if "sigma2_euclid" in df:
        e = df["sigma2_euclid"].to_numpy(dtype=float)
        ok = np.isfinite(e)
        if ok.any():
            # Shifted by 0.001 in phi so that both estimates of one packing stay visible.
            ax.errorbar(df["phi"][ok] + 1e-3, e[ok], yerr=df["sigma2_euclid_err"][ok], fmt="D",
                        ms=2.5, color="0.45", capsize=0, lw=0.6,
                        label="n nearest centres")  # fmt: skip
            ax.plot([], [], "ko", ms=4, label="contact network (open: not extensive)")
            ax.legend(fontsize=6, frameon=False, loc="lower left")
    if cf.any():
        sm = cm.ScalarMappable(norm=norm, cmap=cmap)
        ax.figure.colorbar(sm, ax=ax, label=color_by, fraction=0.05, pad=0.02)
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(r"$\sigma^2 = \mathrm{var}(\mathcal{W}_n)/n$  [$V_g^2$]")
    n_nan = int((~finite).sum())
    if n_nan:
        ax.text(0.02, 0.98, f"{n_nan} packing(s) without a fit (too small)",
                transform=ax.transAxes, fontsize=7, color="0.35", va="top")  # fmt: skip
    if not finite.any():
        ax.text(0.5, 0.5, "no packing could be fitted", ha="center",
                va="center", transform=ax.transAxes, fontsize=8, color="0.35")  # fmt: skip
    return ax


def collapse_title(ax, collapse: dict | None):
    """Write the Fig. 1b collapse test (``analysis.eos.collapse_test``) as the panel's title.

    ``collapse`` is the ``sigma2_collapse`` record of the equation of state's provenance;
    None (no equation of state) leaves the title empty.
    """
    if not collapse:
        return ax
    c = collapse
    ax.set_title(
        f"$\\chi^2$/dof: one curve for all Z {c['chi2_dof_collapse']:.2f}, one per Z line "
        f"{c['chi2_dof_per_line']:.2f}\n"
        f"p = {c['p_value']:.2g}; {c['p_value_scaled']:.2g} with errors scaled by "
        f"$S^2$ = {c['scale2']:.2f}\n{c['verdict']} (level {c['alpha']:g})",
        fontsize=7,
    )
    return ax


def pick_examples(density_df: pd.DataFrame, max_curves: int) -> list[str]:
    """Up to ``max_curves`` packing ids spread over phi (those with a finite sigma2 first)."""
    df = density_df.sort_values("phi")
    ok = df[np.isfinite(df["sigma2"].to_numpy(dtype=float))]
    pool = ok if len(ok) else df
    if len(pool) <= max_curves:
        return list(pool["sp"])
    idx = np.unique(np.round(np.linspace(0, len(pool) - 1, max_curves)).astype(int))
    return list(pool["sp"].iloc[idx])


def plot_extensivity(
    ax,
    fluct_df: pd.DataFrame,
    density_df: pd.DataFrame | None = None,
    sps: list[str] | None = None,
    *,
    max_curves: int,
):
    """var(W_n)/n against n (log n) for a few packings, with error bands.

    Solid: contact-network clusters; dashed: the n nearest centres (where the table has
    ``var_W_euclid``). With ``density_df`` the fitted law sigma2 (1 - n/N) + b n^(-1/3) is
    drawn over each packing's window [n_min, n_max] (black), and sigma2 and sigma2_euclid
    are marked at the right edge (circle and diamond).
    """
    if sps is None:
        if density_df is not None:
            sps = pick_examples(density_df, max_curves)
        else:
            sps = list(pd.unique(fluct_df["sp"]))[:max_curves]
    palette = cm.plasma(np.linspace(0.1, 0.85, max(len(sps), 1)))
    x_edge = float(fluct_df["n"].max()) * 1.6 if len(fluct_df) else 1.0
    for sp, col in zip(sps, palette, strict=False):
        t = fluct_df[fluct_df["sp"] == sp].sort_values("n")
        if not len(t):
            continue
        n = t["n"].to_numpy(dtype=float)
        v = t["var_W"].to_numpy(dtype=float) / n
        e = t["var_W_err"].to_numpy(dtype=float) / n
        d = density_df[density_df["sp"] == sp] if density_df is not None else pd.DataFrame()
        label = rf"$\phi$={float(d['phi'].iloc[0]):.3f}" if len(d) and "phi" in d else sp
        ax.plot(n, v, color=col, lw=1.1, label=label)
        ax.fill_between(n, v - e, v + e, color=col, alpha=0.2, lw=0)
        if "var_W_euclid" in t:
            ax.plot(n, t["var_W_euclid"].to_numpy(dtype=float) / n, color=col, lw=0.9, ls="--")
        if not len(d) or not np.isfinite(float(d["sigma2"].iloc[0])):
            continue
        s2, n_lo, n_hi = (float(d[k].iloc[0]) for k in ("sigma2", "n_min", "n_max"))
        b = float(d["surface_b"].iloc[0]) if "surface_b" in d else 0.0
        n_part = float(d["N"].iloc[0]) if "N" in d else np.inf
        nn = np.geomspace(n_lo, n_hi, 30)
        ax.plot(nn, s2 * (1 - nn / n_part) + b * nn ** (-1.0 / 3.0), "k-", lw=0.7)
        ax.plot([x_edge], [s2], "o", color=col, ms=3.5, clip_on=False)
        if "sigma2_euclid" in d and np.isfinite(float(d["sigma2_euclid"].iloc[0])):
            ax.plot([x_edge * 1.25], [float(d["sigma2_euclid"].iloc[0])], "D", color=col,
                    ms=3, clip_on=False)  # fmt: skip
    ax.set_xscale("log")
    ax.set_xlabel(r"$n$")
    ax.set_ylabel(r"var$(\mathcal{W}_n)/n$  [$V_g^2$]")
    ax.legend(fontsize=5.5, frameon=False)
    return ax
