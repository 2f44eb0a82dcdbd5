"""Step ``rlp``: phi_RLP of every friction line, ``rlp.csv`` and ``rlp.png``.

Reads ``packings.csv``, calls ``analysis.rlp.rlp_table`` (the rules, the quantity phi_J or
phi, the refusal and the columns ``RLP_COLUMNS`` are described there) and writes the table
and its figure. ``equation_of_state.phi_rlp: extrapolated`` takes its integration limits
from this table.
"""

from __future__ import annotations

import logging

import pandas as pd

from analysis.io import atomic_savefig, write_table
from analysis.rlp import rlp_table

log = logging.getLogger(__name__)


def rlp(packings, table, figure, *, min_points, sigma, n_free) -> None:
    """Step ``rlp``: read ``packings.csv``, write ``rlp.csv`` (RLP_COLUMNS) and ``rlp.png``.

    min_points, sigma, n_free : config ``equation_of_state.rlp_plateau_points``,
    ``rlp_sigma``, ``rlp_n_free``.
    """
    from matplotlib.figure import Figure

    from analysis.plots.eos import plot_rlp

    pk = pd.read_csv(packings)
    df = rlp_table(pk, min_points=min_points, sigma=sigma, n_free=n_free)
    write_table(
        df,
        table,
        "rlp",
        {
            "step": "rlp",
            "inputs": {"packings": str(packings)},
            "rules": "plateau of >= rlp_plateau_points slowest rates agreeing within rlp_sigma, "
            "else phi = phi_RLP + a Gamma^beta with beta free, else none; refused above a "
            "looser packing of the same mu",
            "config": {"rlp_plateau_points": min_points, "rlp_sigma": sigma, "rlp_n_free": n_free},
        },
    )
    fig = Figure(figsize=(4.8, 3.6), layout="constrained")
    plot_rlp(fig.add_subplot(), pk, df)
    atomic_savefig(fig, figure, dpi=200)
    log.info("wrote %s and %s (%d lines)", table, figure, len(df))
