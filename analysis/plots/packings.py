"""Phase diagram of jammed packings: phi against Z (Song, Wang, Makse 2008)."""

from __future__ import annotations

import matplotlib as mpl
import numpy as np

RCP = 0.634
SQRT3 = np.sqrt(3.0)


def rlp_line(Z):
    """Random loose packing line of the mesoscopic theory: phi = Z / (Z + 2 sqrt 3)."""
    Z = np.asarray(Z, dtype=float)
    return Z / (Z + 2.0 * SQRT3)


def plot_phase_diagram(ax, packings):
    """phi against Z for every packing, coloured by mu, with the RLP and RCP lines.

    ``packings``: DataFrame with columns ``mu``, ``Z``, ``phi`` (packings.csv).
    """
    Z = np.linspace(4.0, 6.0, 50)
    ax.plot(Z, rlp_line(Z), "k-", lw=1, label=r"RLP $Z/(Z+2\sqrt{3})$")
    ax.axhline(RCP, color="k", ls="--", lw=1, label=r"RCP 0.634")
    ax.plot([6, 6], [rlp_line(6.0), RCP], "k:", lw=1)
    mus = sorted(packings["mu"].unique())
    cmap = mpl.colormaps["viridis"]
    for k, mu in enumerate(mus):
        sel = packings[packings["mu"] == mu]
        colour = cmap(k / max(len(mus) - 1, 1))
        label = r"$\mu=\infty$" if np.isinf(mu) else rf"$\mu={mu:g}$"
        ax.plot(sel["Z"], sel["phi"], "o", color=colour, label=label, ms=5)
    ax.set_xlabel("mechanical coordination $Z$")
    ax.set_ylabel(r"volume fraction $\phi$")
    ax.set_xlim(3.8, 6.4)
    ax.legend(fontsize="small", frameon=False)
    return ax
