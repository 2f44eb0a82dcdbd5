"""Steps ``meso``, ``fig1e`` and ``fig1f``: the mesoscopic Z-ensemble theory (Eq. 5).

``meso`` writes ``meso.csv`` with columns ``Z, h_z, X, phi, s_meso`` (one row per Z and
compactivity of a log grid; X in V_g/lambda, s_meso in lambda, phi dimensionless) and a
provenance JSON with the normalisation, its zero crossing and the X -> inf / X -> 0 limits.
``fig1e`` plots s_meso/lambda + s(phi_RCP) against phi, ``fig1f`` phi against X.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pandas as pd

import analysis
from analysis import meso as core
from analysis.io import atomic_savefig, write_table

log = logging.getLogger(__name__)

MESO_COLUMNS = ["Z", "h_z", "X", "phi", "s_meso"]


def compute_meso_table(Z, h_z: float, X_min: float, X_max: float, n_X: int, normalisation: str):
    """The theory table in memory: (DataFrame with MESO_COLUMNS, provenance dict).

    Z : list of coordinations in [4, 6]; h_z in (0, 1); X_min < X_max, both > 0; n_X >= 2
    (the ``meso`` section, validated by the schema and ``analysis.campaign.CROSS_KEY_RULES``).
    """
    Z = [float(z) for z in np.atleast_1d(Z)]
    X = np.geomspace(X_min, X_max, int(n_X))
    tables, limits = [], []
    for z in Z:
        phi, s = core.meso_state(X, z, h_z, normalisation)
        tables.append(pd.DataFrame({"Z": z, "h_z": h_z, "X": X, "phi": phi, "s_meso": s}))
        limits.append(
            {
                "Z": z,
                "ln_C": core.log_normalisation(z, h_z, normalisation),
                "phi_X_inf_exact": core.phi_loose_limit(z, h_z),
                "phi_X_inf_mean_z_form": core.phi_loose_mean_z(z, h_z),
                "mean_z_X_inf": core.mean_z_loose(z, h_z),
                "s_X_inf": core.s_loose_limit(z, h_z, normalisation),
            }
        )
        log.info(
            "Z=%g: phi from %.5f (X=%g) to %.5f (X=%g); s_meso from %.4g to %.4g",
            z, phi[0], X[0], phi[-1], X[-1], s[0], s[-1],
        )  # fmt: skip
    x_star, dphi_star = core.zero_crossing(h_z, normalisation, Z=Z[0])
    provenance = {
        "step": "meso",
        "analysis_version": analysis.__version__,
        "units": {"X": "V_g / lambda", "s_meso": "lambda", "phi": "1"},
        "equations": {
            "w": "w(z) = 2 sqrt(3) V_g / z",
            "g": "g(z) = C h_z^z on z in [Z, 6]",
            "s_meso": "s = <w>/X + ln int_Z^6 g(z) exp(-w(z)/X) dz  (Eq. 5, lambda = 1)",
            "phi": "phi = V_g / (V_g + <w>)",
            "Z=6": "single state at z = 6 of weight g(6) h_z",
            "quadrature": "scipy.integrate.quad (QAGP), exponent shifted by its maximum, "
            "break points at the peak +- sigma 4^k",
        },
        "config": {
            "Z": Z,
            "h_z": h_z,
            "X_min": X_min,
            "X_max": X_max,
            "n_X": int(n_X),
            "normalisation": normalisation,
        },
        "phi_rcp_theory": core.PHI_RCP,
        "zero_crossing_leading_order": {
            "X_star": x_star,
            "phi_rcp_minus_phi_star": dphi_star,
            "formula": "X* = |w'(6)| / (e C h^6), dphi* = phi_RCP^2 X*",
        },
        "limits": limits,
    }
    return pd.concat(tables, ignore_index=True)[MESO_COLUMNS], provenance


def meso(table, *, Z, h_z, X_min, X_max, n_X, normalisation) -> None:
    """Step ``meso``: write ``meso.csv`` (MESO_COLUMNS) and its provenance JSON.

    table : output path. The keyword arguments are the ``meso`` config section.
    """
    df, prov = compute_meso_table(Z, h_z, X_min, X_max, n_X, normalisation)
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
