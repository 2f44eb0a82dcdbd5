"""Steps ``equation_of_state``, ``fig1c`` and ``fig1d``: X(phi), Eq. (1), and s(phi), Eq. (2).

The numerics, the rules (which density, which limits) and the output columns are
``analysis.equation_of_state`` (``EquationOfState``); this step reads
``fluctuation_density.csv``, ``s_rcp.json`` (and ``rlp.csv`` when ``phi_rlp`` is
``extrapolated``), calls it and writes ``equation_of_state.csv`` with its provenance.
"""

from __future__ import annotations

import logging

import pandas as pd

from analysis.equation_of_state import (
    EOS_COLUMNS,
    EOSSettings,
    EquationOfState,
    NothingToIntegrate,
    require_columns,
)
from analysis.io import atomic_savefig, provenance_path, read_table, write_table
from analysis.steps.s_rcp import read_s_rcp

log = logging.getLogger(__name__)


def equation_of_state(fluctuations, s_rcp, table, provenance, *, settings, rlp=None,
                      packings=None) -> None:  # fmt: skip
    """Step ``equation_of_state``: read the fluctuation table, s_rcp.json, packings.csv (and
    rlp.csv), write ``equation_of_state.csv`` and its provenance JSON.

    fluctuations, s_rcp, rlp, packings : input paths (rlp only with phi_rlp = extrapolated;
        packings for the homogeneity rule and phi_J, none: no packing judged);
    table, provenance : output paths (provenance is the JSON beside the table);
    settings : the ``equation_of_state`` config section, whole (``EOSSettings.from_config``).
    """
    if str(provenance) != str(provenance_path(table)):
        raise ValueError(f"provenance must be {provenance_path(table)}, got {provenance}")
    settings = EOSSettings.from_config(settings)
    flu = pd.read_csv(fluctuations)
    rlp_df = pd.read_csv(rlp) if rlp is not None else None
    packings_df = read_table(packings) if packings is not None else None
    try:
        result = EquationOfState(settings).compute(
            flu, read_s_rcp(s_rcp), rlp_df, packings=packings_df,
            names=(str(fluctuations), str(rlp), str(packings)),
        )  # fmt: skip
        eos_df, prov = pd.DataFrame(result.table), result.provenance
    except NothingToIntegrate as err:
        # A campaign whose packings are too small for an extensive regime still completes:
        # the table is written empty (header only) and says why, and the log warns.
        log.warning("equation of state not computed: %s", err)
        eos_df = pd.DataFrame(columns=EOS_COLUMNS)
        prov = {"step": "equation_of_state", "empty_reason": str(err),
                "config": settings.as_dict()}  # fmt: skip
    prov["inputs"] = {"fluctuations": str(fluctuations), "s_rcp": str(s_rcp), "rlp": rlp,
                      "packings": None if packings is None else str(packings)}  # fmt: skip
    write_table(eos_df, table, "equation_of_state", prov)
    log.info("wrote %s (%d rows, %d lines)", table, len(eos_df), eos_df["mu"].nunique())


def _figure(table, figure, plot):
    from matplotlib.figure import Figure

    from analysis.plots.eos import plot_compactivity, plot_entropy

    eos_df = pd.read_csv(table)
    require_columns(eos_df, ["mu", "Z", "phi", "X", "X_err", "s", "s_err"], str(table))
    fig = Figure(figsize=(4.5, 3.6), layout="constrained")
    ax = fig.add_subplot()
    {"compactivity": plot_compactivity, "entropy": plot_entropy}[plot](ax, eos_df)
    atomic_savefig(fig, figure, dpi=200)
    log.info("wrote %s", figure)


def fig1c(table, figure) -> None:
    """Step ``fig1c``: phi against X (log axis), one curve per Z, from ``equation_of_state.csv``."""
    _figure(table, figure, "compactivity")


def fig1d(table, figure) -> None:
    """Step ``fig1d``: s against phi, one curve per Z, from ``equation_of_state.csv``."""
    _figure(table, figure, "entropy")
