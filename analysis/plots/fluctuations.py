"""Figure 1b: fluctuation density against phi, and the extensivity check var(W_n) vs n.

Both functions take the tables of ``results/tables/`` as DataFrames and an ``Axes``, draw,
and return the ``Axes``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib import cm, colors

__all__ = ["plot_fluctuation_density", "plot_extensivity", "pick_examples"]


def plot_fluctuation_density(ax, density_df: pd.DataFrame, color_by: str = "Z"):
    """sigma2 = var(W_n)/n against phi with error bars, coloured by ``color_by`` (Z or mu).

    Packings without a linear window (NaN sigma2) are listed in a note, not drawn.
    """
    df = density_df.copy()
    ok = np.isfinite(df["sigma2"].to_numpy(dtype=float))
    good, bad = df[ok], df[~ok]
    c = good[color_by].to_numpy(dtype=float) if len(good) else np.zeros(0)
    finite = np.isfinite(c)
    if finite.any():
        lo, hi = np.nanmin(c[finite]), np.nanmax(c[finite])
        norm = colors.Normalize(lo, hi if hi > lo else lo + 1.0)
    else:
        norm = colors.Normalize(0.0, 1.0)
    cmap = cm.viridis
    for (_, row), value in zip(good.iterrows(), c, strict=True):
        col = cmap(norm(value)) if np.isfinite(value) else "0.5"
        ax.errorbar(row["phi"], row["sigma2"], yerr=row["sigma2_err"], fmt="o", ms=4,
                    color=col, ecolor=col, capsize=2)  # fmt: skip
    if finite.any():
        sm = cm.ScalarMappable(norm=norm, cmap=cmap)
        ax.figure.colorbar(sm, ax=ax, label=color_by, fraction=0.05, pad=0.02)
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(r"$\langle(\mathcal{W}_n-\langle\mathcal{W}_n\rangle)^2\rangle/n$  [$V_g^2$]")
    if len(bad):
        ax.text(0.02, 0.02, f"{len(bad)} packing(s) without a linear range (not shown)",
                transform=ax.transAxes, fontsize=7, color="0.35", va="bottom")  # fmt: skip
    if not len(good):
        ax.text(0.5, 0.5, "no packing has a linear (extensive) range", ha="center",
                va="center", transform=ax.transAxes, fontsize=8, color="0.35")  # fmt: skip
    return ax


def pick_examples(density_df: pd.DataFrame, max_curves: int = 4) -> list[str]:
    """Up to ``max_curves`` packing ids spread over phi (those with a window first)."""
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
    max_curves: int = 4,
):
    """var(W_n) against n (log-log) for a few packings, with error bands.

    With ``density_df`` the fitted extensive law sigma2 n (1 - n/N) is drawn over each
    packing's linear window [n_min, n_max] (dashed), and examples are chosen spread over
    phi; a guide of slope 1 is drawn either way.
    """
    if sps is None:
        if density_df is not None:
            sps = pick_examples(density_df, max_curves)
        else:
            sps = list(pd.unique(fluct_df["sp"]))[:max_curves]
    palette = cm.plasma(np.linspace(0.1, 0.85, max(len(sps), 1)))
    for sp, col in zip(sps, palette, strict=False):
        t = fluct_df[fluct_df["sp"] == sp].sort_values("n")
        if not len(t):
            continue
        n = t["n"].to_numpy(dtype=float)
        v = t["var_W"].to_numpy(dtype=float)
        e = t["var_W_err"].to_numpy(dtype=float)
        label = sp
        if density_df is not None and "phi" in density_df:
            d = density_df[density_df["sp"] == sp]
            if len(d):
                label = rf"$\phi$={float(d['phi'].iloc[0]):.3f}"
        ax.plot(n, v, color=col, lw=1.2, label=label)
        ax.fill_between(n, np.maximum(v - e, v * 1e-3), v + e, color=col, alpha=0.25, lw=0)
        if density_df is None:
            continue
        d = density_df[density_df["sp"] == sp]
        if not len(d) or not np.isfinite(float(d["sigma2"].iloc[0])):
            continue
        s2, n_lo, n_hi = (float(d[k].iloc[0]) for k in ("sigma2", "n_min", "n_max"))
        n_part = float(d["N"].iloc[0]) if "N" in d and np.isfinite(float(d["N"].iloc[0])) else 0
        nn = np.geomspace(n_lo, n_hi, 30)
        fsc = (1 - nn / n_part) if n_part > 0 else 1.0
        ax.plot(nn, s2 * nn * fsc, "k--", lw=1.0)
        ax.axvspan(n_lo, n_hi, color=col, alpha=0.06, lw=0)
    if len(fluct_df):
        n_all = fluct_df["n"].to_numpy(dtype=float)
        v_all = fluct_df["var_W"].to_numpy(dtype=float)
        good = np.isfinite(v_all) & (v_all > 0)
        if good.any():
            ref = np.exp(np.median(np.log(v_all[good] / n_all[good])))
            nn = np.geomspace(n_all.min(), n_all.max(), 10)
            ax.plot(nn, ref * nn, color="0.6", lw=0.8, ls=":", label=r"$\propto n$")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$n$")
    ax.set_ylabel(r"var$(\mathcal{W}_n)$  [$V_g^2$]")
    ax.legend(fontsize=6, frameon=False)
    return ax
