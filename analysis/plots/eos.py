"""Figures 1c (phi against X) and 1d (s against phi) from the equation-of-state table, and
the phi_RLP(Gamma -> 0) figure of the ``rlp`` step.

The first two take an ``Axes`` and the table of ``analysis.equation_of_state``
(columns ``mu, Z, phi, X, X_err, s, s_err`` and optionally ``X_sys``, ``s_sys``, ``X_form``,
``s_form``, ``extrapolated``) and return the ``Axes``. One curve per Z(mu) line with a +-1 sd band
(statistical) and, where a systematic is given, a lighter band of statistical and systematic
errors combined; where the sigma2 model is extrapolated beyond the line's packings the curve
is dashed. A line of a single row (the RCP point of the frictionless line) is a marker.
"""

from __future__ import annotations

import numpy as np


def _lines(eos_df):
    """(label, colour, rows) per Z(mu) line, by decreasing Z."""
    from matplotlib import colormaps

    groups = sorted(eos_df.groupby("mu", sort=True), key=lambda kv: -kv[1]["Z"].iloc[0])
    cmap = colormaps["viridis"]
    for k, (mu, rows) in enumerate(groups):
        colour = cmap(k / max(len(groups) - 1, 1) * 0.9)
        mu_txt = r"\infty" if np.isinf(mu) else f"{mu:g}"
        label = rf"$Z = {rows['Z'].iloc[0]:.2f}$ ($\mu = {mu_txt}$)"
        yield label, colour, rows.sort_values("phi")


def _finish(ax, eos_df):
    if eos_df.empty:
        ax.text(
            0.5,
            0.5,
            "no equation of state:\nno packing with an extensive\nfluctuation regime",
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize="small",
        )
    else:
        ax.legend(fontsize="small", frameon=False)
    return ax


def _measured(rows):
    if "extrapolated" in rows:
        return ~rows["extrapolated"].astype(bool).to_numpy()
    return np.ones(len(rows), dtype=bool)


def _total(rows, err_col, *sys_cols):
    """err (+) every systematic column present, in quadrature; None if none is > 0."""
    err = np.nan_to_num(rows[err_col].to_numpy(float))
    parts = [rows[c].to_numpy(float) for c in sys_cols if c in rows]
    parts = [p for p in parts if np.any(np.isfinite(p) & (p > 0))]
    if not parts:
        return None
    return np.sqrt(err**2 + sum(np.nan_to_num(p) ** 2 for p in parts))


def plot_compactivity(ax, eos_df):
    """phi against X (log X axis), one curve per Z, band X +- X_err (and +- X_err (+) X_sys
    (+) X_form).
    Returns ``ax``."""
    for label, colour, rows in _lines(eos_df):
        X = rows["X"].to_numpy(float)
        phi = rows["phi"].to_numpy(float)
        ok = np.isfinite(X) & (X > 0)
        if not ok.any():
            # the RCP point of the frictionless line: no X; drawn as a line at its phi
            ax.axhline(phi[0], color=colour, lw=1.0, ls=":", label=label + " (RCP point)")
            continue
        meas = _measured(rows) & ok
        ax.plot(X[ok], phi[ok], color=colour, lw=0.8, ls="--")
        ax.plot(np.where(meas, X, np.nan), phi, color=colour, lw=1.6, label=label)
        total = _total(rows, "X_err", "X_sys", "X_form")
        for err, alpha in ((rows["X_err"].to_numpy(float), 0.25), (total, 0.1)):
            if err is None:
                continue
            band = ok & np.isfinite(err)
            lo = np.clip(X - err, X * 1e-3, None)  # a band reaching X <= 0 is cut (log axis)
            ax.fill_betweenx(phi[band], lo[band], (X + err)[band], color=colour, alpha=alpha,
                             lw=0)  # fmt: skip
    if not eos_df.empty:
        ax.set_xscale("log")
    ax.set_xlabel(r"$X\;[V_g/\lambda]$")
    ax.set_ylabel(r"$\phi$")
    return _finish(ax, eos_df)


def plot_entropy(ax, eos_df):
    """s against phi, one curve per Z, band s +- s_err (and +- s_err (+) s_sys (+) s_form).
    Returns ``ax``."""
    for label, colour, rows in _lines(eos_df):
        s = rows["s"].to_numpy(float)
        phi = rows["phi"].to_numpy(float)
        if len(rows) == 1:  # the RCP point
            ax.errorbar(phi, s, yerr=rows["s_err"].to_numpy(float), fmt="o", color=colour,
                        ms=4, label=label)  # fmt: skip
            continue
        meas = _measured(rows)
        ax.plot(phi, s, color=colour, lw=0.8, ls="--")
        ax.plot(phi, np.where(meas, s, np.nan), color=colour, lw=1.6, label=label)
        total = _total(rows, "s_err", "s_sys", "s_form")
        for err, alpha in ((rows["s_err"].to_numpy(float), 0.25), (total, 0.1)):
            if err is None:
                continue
            band = np.isfinite(err)
            ax.fill_between(phi[band], (s - err)[band], (s + err)[band], color=colour,
                            alpha=alpha, lw=0)  # fmt: skip
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(r"$s\;[\lambda]$")
    return _finish(ax, eos_df)


def plot_rlp(ax, packings, rlp_df):
    """phi against Gamma (log axis) at each line's lowest phi_i, with the fit
    phi_RLP + a Gamma^beta and phi_RLP(Gamma -> 0) marked at the left edge. Returns ``ax``.

    packings : packings.csv (mu, Gamma, phi_i, phi); rlp_df : rlp.csv of the ``rlp`` step.
    """
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    rows = list(rlp_df.sort_values("Z", ascending=False).itertuples(index=False))
    g_all = packings["Gamma"].to_numpy(float)
    g_lo = float(np.nanmin(g_all)) / 100.0 if g_all.size else 1e-8
    for k, r in enumerate(rows):
        colour = cmap(k / max(len(rows) - 1, 1) * 0.9)
        sel = packings[(packings["mu"] == r.mu) & (packings["phi_i"] == r.phi_i)]
        mu_txt = r"\infty" if np.isinf(r.mu) else f"{r.mu:g}"
        label = rf"$\mu = {mu_txt}$"
        if np.isfinite(r.phi_rlp):
            err = np.hypot(r.phi_rlp_err if np.isfinite(r.phi_rlp_err) else 0.0, r.phi_rlp_sys)
            label += rf": $\phi_{{RLP}} = {r.phi_rlp:.3f} \pm {err:.3f}$"
            g = np.geomspace(g_lo, sel["Gamma"].max(), 100)
            ax.plot(g, r.phi_rlp + r.amplitude * g**r.beta, color=colour, lw=1.0)
            ax.errorbar([g_lo], [r.phi_rlp], yerr=[err], fmt="<", color=colour, ms=5, capsize=2)
        ax.plot(sel["Gamma"], sel["phi"], "o", color=colour, ms=4, label=label)
    ax.set_xscale("log")
    ax.set_xlabel(r"$\Gamma$")
    ax.set_ylabel(r"$\phi$ (lowest $\phi_i$)")
    if rows:
        ax.legend(fontsize="x-small", frameon=False)
    return ax
