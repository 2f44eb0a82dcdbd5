"""Steps ``meso``, ``fig1e`` and ``fig1f``: the mesoscopic Z-ensemble theory (Eq. 5).

``meso`` writes ``meso.csv`` with columns ``Z, h_z, X, phi, s_meso`` (one row per Z and
compactivity of a log grid; X in V_g/lambda, s_meso in lambda, phi dimensionless) and a
provenance JSON with the normalisation, its zero crossing and the X -> inf / X -> 0 limits.
``fig1e`` plots s_meso/lambda + s(phi_RCP) against phi, ``fig1f`` phi against X.
"""

from __future__ import annotations

import logging
from pathlib import Path

import pandas as pd

from analysis import meso as core
from analysis.io import atomic_savefig, write_table

log = logging.getLogger(__name__)

MESO_COLUMNS = core.MESO_COLUMNS


def meso(table, *, Z, h_z, X_min, X_max, n_X, normalisation) -> None:
    """Step ``meso``: write ``meso.csv`` (MESO_COLUMNS) and its provenance JSON.

    table : output path. The keyword arguments are the ``meso`` config section.
    """
    df, prov = core.meso_table(Z, h_z, X_min, X_max, n_X, normalisation)
    write_table(df, table, "meso", prov)
    log.info(
        "wrote %s (%d rows); s_meso = 0 at phi_RCP - phi = %.3g (X* = %.3g)",
        table, len(df), prov["zero_crossing_leading_order"]["phi_rcp_minus_phi_star"],
        prov["zero_crossing_leading_order"]["X_star"],
    )  # fmt: skip


def read_meso_table(path) -> pd.DataFrame:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"meso table not found: {path}")
    df = pd.read_csv(path)
    missing = [c for c in MESO_COLUMNS if c not in df.columns]
    if missing:
        raise ValueError(f"{path}: missing columns {missing} (has {list(df.columns)})")
    return df


def _single_panel(plot, *args, **kwargs):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4.5, 3.6), layout="constrained")
    plot(fig.add_subplot(), *args, **kwargs)
    return fig


def fig1e(table, s_rcp, figure) -> None:
    """Step ``fig1e``: s_meso/lambda + s(phi_RCP) against phi, one curve per Z.

    table : meso.csv; s_rcp : s_rcp.json of the ``s_rcp`` step; figure : output PNG.
    """
    from analysis.plots.meso import plot_meso_entropy
    from analysis.steps.s_rcp import read_s_rcp

    df = read_meso_table(table)
    record = read_s_rcp(s_rcp)
    log.info("s(phi_RCP) = %.4g (%s)", record["value"], record["source"])
    atomic_savefig(_single_panel(plot_meso_entropy, df, s_rcp=record["value"]), figure, dpi=200)
    log.info("wrote %s", figure)


def fig1f(table, figure) -> None:
    """Step ``fig1f``: phi against X (log axis), one curve per Z, from meso.csv."""
    from analysis.plots.meso import plot_meso_eos

    df = read_meso_table(table)
    atomic_savefig(_single_panel(plot_meso_eos, df), figure, dpi=200)
    log.info("wrote %s", figure)
