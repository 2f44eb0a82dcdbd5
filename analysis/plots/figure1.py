"""Figure 1 of the paper as one 2 x 3 composite, simulation and theory side by side.

Panels (tables of ``results/tables/``):

(a) phase diagram phi against Z of the packings (packings.csv; ``plots.packings``);
(b) fluctuation density against phi (fluctuation_density.csv), inset: extensivity of
    var(W_n) against n (fluctuations.csv; ``plots.fluctuations``);
(c) phi against X of the simulations (equation_of_state.csv; ``plots.eos``), theory phi(X)
    of Eq. (5) dotted over it (meso.csv);
(d) s against phi of the simulations, theory s_meso/lambda + s(phi_RCP) dotted over it;
(e) theory s_meso/lambda + s(phi_RCP) against phi, one curve per Z (``plots.meso``);
(f) theory phi against X, one curve per Z.

A table that is ``None`` leaves its panel with a note saying what is missing; any other error
propagates. The plotting functions of the other stages are imported where used.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

PANEL_LETTERS = "abcdef"
THEORY_STYLE = dict(ls=":", lw=1.3, color="0.3")


def _note(ax, text: str):
    ax.text(
        0.5,
        0.5,
        text,
        ha="center",
        va="center",
        transform=ax.transAxes,
        fontsize=8,
        wrap=True,
        color="0.35",
    )
    ax.set_xticks([])
    ax.set_yticks([])
    return ax


def _letter(ax, letter: str) -> None:
    ax.text(
        -0.02,
        1.02,
        f"({letter})",
        transform=ax.transAxes,
        ha="right",
        va="bottom",
        fontweight="bold",
    )


def _theory_legend(ax) -> None:
    """Add one 'theory, Eq. (5)' entry to the legend already on ``ax``."""
    from matplotlib.lines import Line2D

    handles, labels = ax.get_legend_handles_labels()
    handles.append(Line2D([], [], **THEORY_STYLE))
    labels.append("theory, Eq. (5)")
    ax.legend(handles, labels, fontsize="x-small", frameon=False)


def _keep_limits(ax, draw, pad=0.05, log_x=False):
    """Run ``draw(ax)`` (an overlay) and restore the limits set by the simulation curves,
    widened by ``pad`` of their span, so a theory curve cannot squash the data."""
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    draw(ax)
    dy = (y1 - y0) * pad
    ax.set_ylim(y0 - dy, y1 + dy)
    if log_x:
        ax.set_xlim(x0 / 3.0, x1 * 3.0)
    else:
        dx = (x1 - x0) * pad
        ax.set_xlim(x0 - dx, x1 + dx)


def panel_a(ax, packings: pd.DataFrame | None):
    if packings is None:
        return _note(ax, "phase diagram: packings.csv not available")
    from analysis.plots.packings import plot_phase_diagram

    return plot_phase_diagram(ax, packings)


def panel_b(
    ax,
    fluctuation_density: pd.DataFrame | None,
    fluctuations: pd.DataFrame | None,
    *,
    color_by: str,
    max_curves: int,
    collapse: dict | None = None,
):
    if fluctuation_density is None:
        return _note(ax, "fluctuation density: fluctuation_density.csv not available")
    from analysis.plots import fluctuations as fplots

    fplots.plot_fluctuation_density(ax, fluctuation_density, color_by=color_by)
    fplots.collapse_title(ax, collapse)
    if fluctuations is not None:
        inset = ax.inset_axes([0.58, 0.55, 0.38, 0.4])
        fplots.plot_extensivity(
            inset, fluctuations, density_df=fluctuation_density, max_curves=max_curves
        )
        inset.tick_params(labelsize=6)
        inset.xaxis.label.set_size(7)
        inset.yaxis.label.set_size(7)
        legend = inset.get_legend()
        if legend is not None:
            legend.remove()
    return ax


def panel_c(ax, eos: pd.DataFrame | None, meso: pd.DataFrame | None):
    from analysis.plots.meso import plot_meso_eos

    if eos is None:
        if meso is None:
            return _note(ax, "equation of state: equation_of_state.csv not available")
        return plot_meso_eos(ax, meso)
    from analysis.plots.eos import plot_compactivity

    plot_compactivity(ax, eos)
    if meso is not None:
        _keep_limits(ax, lambda a: plot_meso_eos(a, meso, legend=False, **THEORY_STYLE), log_x=True)
        _theory_legend(ax)
    return ax


def panel_d(ax, eos: pd.DataFrame | None, meso: pd.DataFrame | None, s_rcp: float):
    from analysis.plots.meso import plot_meso_entropy

    if eos is None:
        if meso is None:
            return _note(ax, "entropy: equation_of_state.csv not available")
        return plot_meso_entropy(ax, meso, s_rcp=s_rcp)
    from analysis.plots.eos import plot_entropy

    plot_entropy(ax, eos)
    if meso is not None:
        _keep_limits(
            ax, lambda a: plot_meso_entropy(a, meso, s_rcp=s_rcp, legend=False, **THEORY_STYLE)
        )
        _theory_legend(ax)
    return ax


def panel_e(ax, meso: pd.DataFrame | None, s_rcp: float):
    if meso is None:
        return _note(ax, "mesoscopic entropy: meso.csv not available")
    from analysis.plots.meso import plot_meso_entropy

    return plot_meso_entropy(ax, meso, s_rcp=s_rcp)


def panel_f(ax, meso: pd.DataFrame | None):
    if meso is None:
        return _note(ax, "mesoscopic equation of state: meso.csv not available")
    from analysis.plots.meso import plot_meso_eos

    return plot_meso_eos(ax, meso)


def figure1(
    s_rcp: float,
    *,
    color_by: str,
    max_curves: int,
    packings: pd.DataFrame | None = None,
    fluctuations: pd.DataFrame | None = None,
    fluctuation_density: pd.DataFrame | None = None,
    equation_of_state: pd.DataFrame | None = None,
    meso: pd.DataFrame | None = None,
    collapse: dict | None = None,
):
    """The 2 x 3 composite of Fig. 1 (panels a-f, see the module docstring).

    s_rcp : s(phi_RCP) in lambda added to s_meso in panels d and e (``s_rcp.json``).
    collapse : the equation of state's ``sigma2_collapse`` record, stated on panel b.
    Returns a matplotlib ``Figure`` (not attached to pyplot).
    """
    from matplotlib.figure import Figure

    if not np.isfinite(s_rcp):
        raise ValueError(f"figure1: s_rcp must be finite, got {s_rcp!r}")
    fig = Figure(figsize=(15, 9), layout="constrained")
    axes = fig.subplots(2, 3).ravel()
    panel_a(axes[0], packings)
    panel_b(axes[1], fluctuation_density, fluctuations, color_by=color_by, max_curves=max_curves,
            collapse=collapse)  # fmt: skip
    panel_c(axes[2], equation_of_state, meso)
    panel_d(axes[3], equation_of_state, meso, s_rcp)
    panel_e(axes[4], meso, s_rcp)
    panel_f(axes[5], meso)
    for ax, letter in zip(axes, PANEL_LETTERS, strict=True):
        _letter(ax, letter)
    return fig
