"""Step ``s_rcp``: the one integration constant s(phi_RCP) of Eq. (2), ``s_rcp.json``.

Every stage that needs s(phi_RCP) (``equation_of_state``, ``fig1e``, ``fig1``,
``paper_comparison``) reads this file (``read_s_rcp``); none derives it again. The record,
its keys and sources are those of ``analysis.s_rcp`` (``s_rcp_from_tables``).
"""

from __future__ import annotations

import logging

import pandas as pd

from analysis.io import atomic_write_json, read_json
from analysis.s_rcp import S_RCP_KEYS, s_rcp_from_tables

log = logging.getLogger(__name__)


def s_rcp(estimate, *, source, value, value_err, shannon=None) -> None:
    """Step ``s_rcp``: write ``s_rcp.json`` (see the module docstring).

    estimate : output path of ``s_rcp.json``; shannon : path of ``shannon_entropy.csv``
    (an input only when source is ``"shannon"``); source, value, value_err : the config keys
    ``equation_of_state.s_rcp_source``, ``s_rcp``, ``s_rcp_err``.
    """
    table = pd.read_csv(shannon) if source == "shannon" else None
    record = s_rcp_from_tables(table, source, value, value_err, name=str(shannon))
    atomic_write_json(record, estimate)
    log.info(
        "s(phi_RCP) = %.4g +- %.2g (stat) +- %.2g (sys); %s",
        record["value"], record["stat_err"], record["sys_err"], record["source"],
    )  # fmt: skip


def read_s_rcp(path) -> dict:
    """``s_rcp.json`` as a dict (NaN errors restored); raises if a key is missing."""
    record = read_json(path)
    missing = [k for k in S_RCP_KEYS if k not in record]
    if missing:
        raise ValueError(f"{path}: missing keys {missing}")
    return record
