"""The one integration constant s(phi_RCP) of Eq. (2): the record of ``s_rcp.json`` (core).

``s_rcp_from_tables`` makes the record from the Shannon entropy table in memory; rule
``s_rcp`` (``analysis.steps.s_rcp``) writes it, and every stage that needs s(phi_RCP)
(``equation_of_state``, ``fig1e``, ``fig1``, ``paper_comparison``) reads that file
(``analysis.steps.s_rcp.read_s_rcp``); none derives it again. Units: s in lambda.

``s_rcp.json`` holds

- ``value``: s(phi_RCP) in lambda;
- ``stat_err``: its statistical error; ``sys_err``: its systematic error (NaN: not assessed);
- ``source``: ``"shannon"`` or ``"value"`` and a sentence saying where the number comes from;
- ``packings``: the packings used (their ``sp`` ids, or state-point columns);
- ``rule``: the error rule;
- ``converged``: whether dH(n) has converged on every mu = 0 packing of the primary
  reading (column ``converged``; false when the column is absent);
- ``range``: [lo, hi], the mean over the mu = 0 packings of the smallest and largest
  plateau of dH over the reasonable windows of n (columns ``s_lo``, ``s_hi``); when
  ``converged`` is false this range, not ``value``, is the result, and ``note`` says so;
- ``sys_lo``, ``sys_hi``: the two-sided window systematic, means of ``s_sys_lo`` and
  ``s_sys_hi`` (NaN without those columns);
- ``per_rule``: one record per reading that is a row of its own in the table (cluster rule
  and network: keys such as ``random_point/voronoi/cut0``, ``grown/voronoi/cut0``,
  ``random_point/contact``, ``grown/contact``), each with ``rule``, ``network``,
  ``primary``, ``value``, ``stat_err``, ``sys_err`` (face cut; NaN where not computed),
  ``sys_lo``, ``sys_hi``, ``range``, ``converged``, ``n_packings``;
- ``note``: a sentence on convergence.

The primary reading is the rows with ``primary`` true (every row when the table has no
``primary`` column, as before the other readings had rows of their own).

Sources (config ``equation_of_state.s_rcp_source``):

- ``shannon``: the mu = 0 packings of ``shannon_entropy.csv`` (columns ``mu``, ``s``,
  ``s_err`` and, when present, ``s_sys``), combined by ``analysis.eos.s_rcp_estimate``:
  value = mean s; statistical error = the larger of the propagated per-packing errors
  sqrt(sum s_err^2)/n and the replica scatter std(s)/sqrt(n); systematic error = mean s_sys
  (common to the packings, it does not average down). Without an ``s_sys`` column the
  systematic error is NaN (not assessed). A table with no finite mu = 0 entropy falls back to
  the configured value, with a warning that the source records.
- ``value``: ``equation_of_state.s_rcp`` with statistical error ``s_rcp_err``; systematic
  NaN (not assessed).
"""

from __future__ import annotations

import logging
import math

import pandas as pd

from analysis import eos
from analysis.tables import STATE_POINT_COLUMNS

log = logging.getLogger(__name__)

SHANNON_COLUMNS = ["mu", "s", "s_err"]
S_RCP_KEYS = ["value", "stat_err", "sys_err", "source", "packings"]
#: Keys added with the limit n -> infinity and the readings of their own (module docstring).
S_RCP_LIMIT_KEYS = ["converged", "range", "sys_lo", "sys_hi", "n_hi", "per_rule", "note"]
ERROR_RULE = (
    "value = mean s of the mu = 0 packings; stat_err = max(sqrt(sum s_err^2)/n, "
    "std(s, ddof=1)/sqrt(n)); sys_err = mean s_sys (NaN: not assessed)"
)


def s_rcp_from_tables(shannon: pd.DataFrame | None, source: str, value, value_err, name=""):
    """The ``s_rcp.json`` record (dict with ``S_RCP_KEYS`` and ``rule``) from a table in memory.

    shannon : the Shannon entropy table or None; source, value, value_err : the config keys
    ``s_rcp_source``, ``s_rcp``, ``s_rcp_err``; name : the table's path, for the record.
    """
    configured = {
        "value": float(value),
        "stat_err": float(value_err),
        "sys_err": math.nan,
        "source": "value: config equation_of_state.s_rcp (+- s_rcp_err)",
        "packings": [],
        "rule": "configured value and error",
        "converged": False,
        "range": [math.nan, math.nan],
        "sys_lo": math.nan,
        "sys_hi": math.nan,
        "n_hi": [],
        "per_rule": {},
        "note": "configured value: convergence in n not assessed",
    }
    if source == "value":
        return configured
    if shannon is None:
        raise FileNotFoundError("s_rcp_source is 'shannon' but no Shannon table was given")
    missing = [c for c in SHANNON_COLUMNS if c not in shannon.columns]
    if missing:
        raise ValueError(f"{name}: missing columns {missing} (has {list(shannon.columns)})")
    finite = shannon[(shannon["mu"] == 0) & shannon["s"].notna()]
    finite = finite[finite["s"].abs() < math.inf]
    if "primary" in finite.columns:
        rcp = finite[finite["primary"].astype(bool)]
    else:
        rcp = finite
    if rcp.empty:
        log.warning("%s has no finite s at mu = 0: using s_rcp = %g", name, value)
        return {**configured, "source": configured["source"] + f" ({name}: no finite s at mu=0)"}
    s_sys = rcp["s_sys"].to_numpy(float) if "s_sys" in rcp.columns else None
    v, stat, sys = eos.s_rcp_estimate(rcp["s"].to_numpy(float), rcp["s_err"].to_numpy(float), s_sys)
    if "sp" in rcp.columns:
        used = rcp["sp"].astype(str).tolist()
    else:
        cols = [c for c in STATE_POINT_COLUMNS if c in rcp.columns]
        used = rcp[cols].to_dict("records")
    record = {
        "value": v,
        "stat_err": stat,
        "sys_err": sys,
        "source": f"shannon: {len(rcp)} mu=0 packings of {name}"
        + ("" if s_sys is not None else " (no s_sys column: systematic not assessed)"),
        "packings": used,
        "rule": ERROR_RULE,
    }
    record.update(_limit_record(rcp, v, stat, sys))
    record["per_rule"] = _per_rule(finite) if "reading" in finite.columns else {}
    record["note"] = _note(record)
    return record


def _mean(df: pd.DataFrame, col: str) -> float:
    if col not in df.columns:
        return math.nan
    x = df[col].to_numpy(float)
    return float(x[pd.notna(x)].mean()) if pd.notna(x).any() else math.nan


def _limit_record(rows: pd.DataFrame, v: float, stat: float, sys: float) -> dict:
    """converged, range, sys_lo, sys_hi of one reading's mu = 0 rows (keys above)."""
    conv = bool(rows["converged"].astype(bool).all()) if "converged" in rows.columns else False
    lo, hi = _mean(rows, "s_lo"), _mean(rows, "s_hi")
    return {
        "converged": conv,
        "range": [lo, hi],
        "sys_lo": _mean(rows, "s_sys_lo"),
        "sys_hi": _mean(rows, "s_sys_hi"),
        "n_hi": [int(x) for x in rows["n_hi"].dropna()] if "n_hi" in rows.columns else [],
    }


def _per_rule(rows: pd.DataFrame) -> dict:
    out = {}
    for reading, g in rows.groupby("reading", sort=False):
        s_sys = g["s_sys"].to_numpy(float) if "s_sys" in g.columns else None
        v, stat, sys = eos.s_rcp_estimate(g["s"].to_numpy(float), g["s_err"].to_numpy(float), s_sys)
        first = g.iloc[0]
        out[str(reading)] = {
            "rule": str(first.get("rule", "")),
            "network": str(first.get("network", "")),
            "primary": bool(first.get("primary", False)),
            "value": v,
            "stat_err": stat,
            "sys_err": sys,
            **_limit_record(g, v, stat, sys),
            "n_packings": len(g),
        }
    return out


def _note(record: dict) -> str:
    lo, hi = record["range"]
    if record["converged"]:
        return "dH(n) has converged (flat within trend_sigma jackknife errors) on every packing"
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return "convergence of dH(n) not assessed (no window columns)"
    return (
        f"dH(n) has NOT converged by n_hi = {max(record['n_hi'], default=0)}: it still changes "
        f"with n, so s(phi_RCP) is the range [{lo:.3f}, {hi:.3f}] of the plateaus of dH over "
        f"the reasonable windows of n; value = {record['value']:.3f} is the plateau over the "
        "configured s_window, a convention, not a limit"
    )
