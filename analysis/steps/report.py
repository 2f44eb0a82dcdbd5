"""Steps ``fig1`` and ``paper_comparison``: the composite Fig. 1 and our numbers beside the
paper's.

``paper_comparison.csv``: its rows, columns, agreement rule and systematics are those of
``analysis.comparison`` (``compare_with_paper``); this step reads the result tables,
``s_rcp.json`` and the provenance beside equation_of_state.csv and
overlapping_histograms.csv (an absent input gives NaN rows), calls it and writes the table.
"""

from __future__ import annotations

import logging
from pathlib import Path

import pandas as pd

from analysis.comparison import (
    AGREEMENT_RULE,
    KINDS,
    SYSTEMATICS,
    TABLE_COLUMNS,
    agreement_count,
    compare_with_paper,
)
from analysis.io import atomic_savefig, provenance_path, read_json, write_table
from analysis.steps.s_rcp import read_s_rcp

log = logging.getLogger(__name__)


def _read(path, columns, name):
    if path is None:
        return None
    path = Path(path)
    if not path.is_file():
        log.warning("%s (%s) not found: its rows of the comparison are NaN", name, path)
        return None
    df = pd.read_csv(path)
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{path}: missing columns {missing} (has {list(df.columns)})")
    return df


def format_comparison(df: pd.DataFrame) -> str:
    """The comparison as a fixed-width text table (for logs and the end-of-run print)."""
    shown = df.drop(columns=["note"])
    if "quantity" in shown:
        shown = shown.assign(quantity=shown["quantity"].str.slice(0, 60))
    return shown.to_string(index=False, float_format=lambda v: f"{v:.4g}")


def _provenance(path, table_path, key=None):
    """The provenance JSON (path, else the one beside table_path), or None if absent."""
    path = path if path is not None else table_path and provenance_path(table_path)
    if path is None or not Path(path).is_file():
        return None
    record = read_json(path)
    return record.get(key) if key else record


def paper_comparison(packings, equation_of_state, s_rcp, meso, rlp, table, *,
                     fluctuation_density=None, overlapping_histograms=None,
                     eos_provenance=None, histograms_provenance=None,
                     plateau_max: float = 1.15) -> None:  # fmt: skip
    """Step ``paper_comparison``: read the result tables and ``s_rcp.json`` (paths; absent
    ones give NaN rows), the provenance beside equation_of_state.csv and
    overlapping_histograms.csv, write ``paper_comparison.csv``
    (``analysis.comparison.compare_with_paper``) and log it."""
    df = compare_with_paper(
        packings=_read(packings, TABLE_COLUMNS["packings"], "packings.csv"),
        eos=_read(equation_of_state, TABLE_COLUMNS["eos"], "equation_of_state.csv"),
        s_rcp=read_s_rcp(s_rcp) if s_rcp is not None and Path(s_rcp).is_file() else None,
        meso=_read(meso, TABLE_COLUMNS["meso"], "meso.csv"),
        rlp=_read(rlp, TABLE_COLUMNS["rlp"], "rlp.csv"),
        eos_provenance=_provenance(eos_provenance, equation_of_state),
        density=_read(fluctuation_density, TABLE_COLUMNS["density"], "fluctuation_density.csv"),
        histograms=_provenance(histograms_provenance, overlapping_histograms, "agreement"),
        plateau_max=plateau_max,
    )
    n_ok, n_tests = agreement_count(df)
    inputs = dict(packings=packings, equation_of_state=equation_of_state, s_rcp=s_rcp,
                  meso=meso, rlp=rlp, fluctuation_density=fluctuation_density,
                  overlapping_histograms=overlapping_histograms)  # fmt: skip
    write_table(df, table, "paper_comparison", {
        "step": "paper_comparison",
        "inputs": {k: v and str(v) for k, v in inputs.items()},
        "rule": AGREEMENT_RULE,
        "agree": {"tests_agreeing": n_ok, "tests": n_tests},
        "systematics": SYSTEMATICS,
    })  # fmt: skip
    log.info("comparison with the paper (%d of %d tests agree; %d rows by construction):\n%s",
             n_ok, n_tests, int((df["kind"] == KINDS[1]).sum()), format_comparison(df))  # fmt: skip


def print_paper_comparison(path) -> None:
    """Print ``paper_comparison.csv`` if it exists (for the Snakefile's ``onsuccess``)."""
    path = Path(path)
    if not path.is_file():
        return
    df = pd.read_csv(path)
    if "kind" in df:
        n_ok, n_tests = agreement_count(df)
        head = f"{n_ok} of {n_tests} tests agree; by construction, not counted: " \
            f"{int((df['kind'] == KINDS[1]).sum())}"  # fmt: skip
    else:  # a table written before the kind column
        head = f"{int(df['agrees'].sum())} of {len(df)} agree"
    print(f"\nComparison with the paper ({head}), {path}:")
    print(format_comparison(df))


def fig1(packings, fluctuations, fluctuation_density, equation_of_state, meso, s_rcp,
         figure, color_by: str, max_curves: int) -> None:  # fmt: skip
    """Step ``fig1``: the 2 x 3 composite of Fig. 1 from the result tables (paths; a missing
    table leaves a note in its panel) and s(phi_RCP) of ``s_rcp.json``; panel b as
    ``fluctuations.color_by`` and ``fluctuations.max_curves``."""
    from analysis.plots.figure1 import figure1

    def read(path):
        if path is None or not Path(path).is_file():
            if path is not None:
                log.warning("fig1: %s not found, its panel shows a note", path)
            return None
        return pd.read_csv(path)

    record = read_s_rcp(s_rcp)
    log.info("s(phi_RCP) = %.4g (%s)", record["value"], record["source"])
    # panel b states the collapse test recorded beside the equation of state
    collapse = None
    if equation_of_state is not None and provenance_path(equation_of_state).is_file():
        collapse = read_json(provenance_path(equation_of_state)).get("sigma2_collapse")
    fig = figure1(
        packings=read(packings),
        fluctuations=read(fluctuations),
        fluctuation_density=read(fluctuation_density),
        equation_of_state=read(equation_of_state),
        meso=read(meso),
        collapse=collapse,
        s_rcp=record["value"],
        color_by=color_by,
        max_curves=max_curves,
    )
    atomic_savefig(fig, figure, dpi=150)
    log.info("wrote %s", figure)
