"""Step ``rlp``: phi_RLP of every friction line, ``rlp.csv`` and ``rlp.png``.

For each mu of ``packings.csv``, the packings made at that line's lowest phi_i, with the
compression rate Gamma as the controlling knob (loose end: the smallest Gamma), give the
limit by ``analysis.rlp.rlp_limit``: the plateau of the slowest rates when three or more
agree within their errors, else phi = phi_RLP + a Gamma^beta with beta free, else none. No
exponent is fixed. The quantity is phi_J (packings.csv, the p -> 0 limit of rule
jamming_point) when every packing of the line has one, else phi; the column ``quantity``
says which. A limit above a measured looser packing of the same mu (any phi_i) is refused.

``rlp.csv`` has one row per mu with columns ``RLP_COLUMNS``:

- ``mu``, ``Z`` (mean Z of the packings used), ``phi_i`` (the lowest phi_i of the line);
- ``phi_rlp``, ``phi_rlp_err`` (statistical), ``phi_rlp_sys`` (0: no exponent is varied);
- ``rule`` (plateau | beta_free | none) and ``method`` (what it found, or why not);
- ``quantity`` (phi_J | phi), ``n_packings``, ``n_points`` (knob values used),
  ``Gamma_min``, ``beta``, ``beta_err``, ``amplitude`` (beta_free only);
- ``phi_rlp_fit`` (the limit before the refusal), ``phi_loosest`` (the loosest packing of
  that mu), ``refused``.

``equation_of_state.phi_rlp: extrapolated`` takes its integration limits from this table.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd

from analysis.io import atomic_savefig, write_table
from analysis.rlp import rlp_limit

log = logging.getLogger(__name__)

PACKING_COLUMNS = ["mu", "Gamma", "phi_i", "phi", "Z"]
RLP_COLUMNS = [
    "mu",
    "Z",
    "phi_rlp",
    "phi_rlp_err",
    "phi_rlp_sys",
    "rule",
    "method",
    "quantity",
    "n_packings",
    "n_points",
    "Gamma_min",
    "phi_i",
    "beta",
    "beta_err",
    "amplitude",
    "phi_rlp_fit",
    "phi_loosest",
    "refused",
]


def _quantity(sel: pd.DataFrame) -> tuple[str, np.ndarray, np.ndarray | None]:
    """phi_J (with its fit and ladder errors) when every packing has one, else phi."""
    if "phi_J" in sel and np.all(np.isfinite(sel["phi_J"].to_numpy(float))):
        err = np.hypot(sel.get("phi_J_err", 0.0), sel.get("phi_J_sys", 0.0))
        err = np.asarray(err, dtype=float)
        return "phi_J", sel["phi_J"].to_numpy(float), np.where(np.isfinite(err), err, np.nan)
    return "phi", sel["phi"].to_numpy(float), None


def rlp_table(packings: pd.DataFrame, *, min_points, sigma, n_free) -> pd.DataFrame:
    """``rlp.csv`` (RLP_COLUMNS) from the packings table in memory."""
    missing = [c for c in PACKING_COLUMNS if c not in packings.columns]
    if missing:
        raise ValueError(f"packings table: missing columns {missing}")
    rows = []
    for mu, line in packings.groupby("mu", sort=True):
        phi_i = float(line["phi_i"].min())
        sel = line[line["phi_i"] == phi_i]
        quantity, y, y_err = _quantity(sel)
        # the refusal compares like with like: every packing of the mu, same quantity
        y_all = line["phi_J" if quantity == "phi_J" else "phi"].to_numpy(float)
        fit = rlp_limit(sel["Gamma"].to_numpy(float), y, y_err, y_all,
                        min_points=min_points, sigma=sigma, n_free=n_free)  # fmt: skip
        rows.append({
            "mu": float(mu), "Z": float(sel["Z"].mean()), "phi_i": phi_i,
            "phi_rlp_sys": 0.0 if np.isfinite(fit["phi_rlp"]) else np.nan,
            "quantity": quantity, "n_packings": int(len(sel)),
            "Gamma_min": float(sel["Gamma"].min()), **fit,
        })  # fmt: skip
        log.info("mu=%g: phi_RLP = %.4f +- %.4f [%s, %s] from %d packings at phi_i=%g; %s",
                 mu, fit["phi_rlp"], fit["phi_rlp_err"], fit["rule"], quantity, len(sel), phi_i,
                 fit["method"])  # fmt: skip
    return pd.DataFrame(rows).reindex(columns=RLP_COLUMNS)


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
