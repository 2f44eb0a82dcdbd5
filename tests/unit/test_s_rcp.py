"""The one s(phi_RCP) of Eq. (2): its formula (analysis.eos.s_rcp_estimate), its record
(analysis.s_rcp) and step s_rcp."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis import eos
from analysis.s_rcp import s_rcp_from_tables
from analysis.steps.s_rcp import read_s_rcp, s_rcp


def test_estimate_is_mean_with_larger_of_propagated_and_scatter():
    # scatter dominates: s = 1.3, 1.5 (sd 0.1414), per-packing errors 0.01
    v, stat, sys = eos.s_rcp_estimate([1.3, 1.5], [0.01, 0.01])
    assert v == pytest.approx(1.4) and stat == pytest.approx(0.1) and math.isnan(sys)
    # propagated dominates: equal s, errors 0.3 and 0.4 -> sqrt(0.09 + 0.16) / 2 = 0.25
    v, stat, _ = eos.s_rcp_estimate([1.0, 1.0], [0.3, 0.4])
    assert v == 1.0 and stat == pytest.approx(0.25)
    # one packing: its own error; the systematic is the mean s_sys, NaN s left out
    v, stat, sys = eos.s_rcp_estimate([1.2, np.nan], [0.05, 1.0], s_sys=[0.2, 9.0])
    assert (v, stat, sys) == (1.2, 0.05, pytest.approx(0.2))
    with pytest.raises(ValueError, match="no finite s"):
        eos.s_rcp_estimate([np.nan], [0.1])


def test_estimate_error_matches_scatter_of_replica_means():
    """Calibration: the stated error of the mean covers the spread of means of n replicas."""
    rng = np.random.default_rng(3)
    means, errs = [], []
    for _ in range(2000):
        s = 1.1 + 0.1 * rng.standard_normal(6)
        v, stat, _ = eos.s_rcp_estimate(s, np.full(6, 0.1))
        means.append(v)
        errs.append(stat)
    assert np.std(means) == pytest.approx(0.1 / np.sqrt(6), rel=0.05)
    assert np.mean(errs) == pytest.approx(np.std(means), rel=0.15)


def shannon_table(with_sys=True):
    df = pd.DataFrame(
        {
            "sp": ["a", "b", "c"],
            "mu": [0.0, 0.0, 1.0],
            "s": [1.3, 1.5, 9.0],
            "s_err": [0.01, 0.01, 0.1],
            "s_sys": [0.2, 0.4, 5.0],
        }
    )
    return df if with_sys else df.drop(columns="s_sys")


def test_from_tables_sources():
    r = s_rcp_from_tables(shannon_table(), "shannon", 1.1, 0.0, name="sh.csv")
    assert r["value"] == pytest.approx(1.4) and r["stat_err"] == pytest.approx(0.1)
    assert r["sys_err"] == pytest.approx(0.3) and r["packings"] == ["a", "b"]
    assert r["source"].startswith("shannon: 2 mu=0 packings of sh.csv")
    r = s_rcp_from_tables(shannon_table(False), "shannon", 1.1, 0.0)
    assert math.isnan(r["sys_err"]) and "systematic not assessed" in r["source"]
    r = s_rcp_from_tables(shannon_table(), "value", 0.7, 0.05)
    assert (r["value"], r["stat_err"], r["packings"]) == (0.7, 0.05, [])
    # no finite s at mu = 0: the configured value, recorded
    r = s_rcp_from_tables(shannon_table().assign(s=np.nan), "shannon", 0.7, 0.0, name="x")
    assert r["value"] == 0.7 and "no finite s" in r["source"]
    with pytest.raises(ValueError, match="missing columns"):
        s_rcp_from_tables(shannon_table().drop(columns="s_err"), "shannon", 1.1, 0.0)


def test_step_writes_json(tmp_path):
    path = tmp_path / "shannon_entropy.csv"
    shannon_table().to_csv(path, index=False)
    out = tmp_path / "tables" / "s_rcp.json"
    s_rcp(out, source="shannon", value=1.1, value_err=0.0, shannon=path)
    r = read_s_rcp(out)
    assert r["value"] == pytest.approx(1.4) and r["sys_err"] == pytest.approx(0.3)
    s_rcp(out, source="value", value=1.1, value_err=0.2)
    r = read_s_rcp(out)
    assert r["value"] == 1.1 and math.isnan(r["sys_err"])


def rule_table():
    """Two mu = 0 packings, each with its primary row and a grown-rule row, plus mu = 1."""
    rows = []
    for sp, shift in (("a", 0.0), ("b", 0.1)):
        rows.append(dict(sp=sp, mu=0.0, reading="random_point/voronoi/cut0",
                         rule="random_point", network="voronoi", primary=True,
                         s=1.2 + shift, s_err=0.01, s_sys=0.03, s_lo=1.0 + shift,
                         s_hi=1.4 + shift, s_sys_lo=0.2, s_sys_hi=0.2, converged=False,
                         n_hi=10))  # fmt: skip
        rows.append(dict(sp=sp, mu=0.0, reading="grown/voronoi/cut0", rule="grown",
                         network="voronoi", primary=False, s=1.5 + shift, s_err=0.02,
                         s_sys=np.nan, s_lo=1.4 + shift, s_hi=1.5 + shift, s_sys_lo=0.1,
                         s_sys_hi=0.0, converged=True, n_hi=9))  # fmt: skip
    rows.append(dict(rows[0], sp="c", mu=1.0, s=9.0))
    return pd.DataFrame(rows)


def test_per_rule_records_and_range(tmp_path):
    r = s_rcp_from_tables(rule_table(), "shannon", 1.1, 0.0, name="sh.csv")
    # the headline value is the primary reading's (the grown rows are not averaged in)
    assert r["value"] == pytest.approx(1.25) and r["packings"] == ["a", "b"]
    assert r["sys_err"] == pytest.approx(0.03)
    # not converged: the range of the window plateaus is the result, and the note says so
    assert r["converged"] is False and r["range"] == pytest.approx([1.05, 1.45])
    assert (r["sys_lo"], r["sys_hi"]) == (pytest.approx(0.2), pytest.approx(0.2))
    assert "NOT converged" in r["note"] and "[1.050, 1.450]" in r["note"]
    per = r["per_rule"]
    assert set(per) == {"random_point/voronoi/cut0", "grown/voronoi/cut0"}
    g = per["grown/voronoi/cut0"]
    assert g["value"] == pytest.approx(1.55) and g["rule"] == "grown" and not g["primary"]
    assert g["converged"] is True and g["range"] == pytest.approx([1.45, 1.55])
    assert g["n_packings"] == 2 and math.isnan(g["sys_err"])
    assert per["random_point/voronoi/cut0"]["value"] == pytest.approx(r["value"])
    # written and read back whole (NaN restored inside the nested records)
    path = tmp_path / "shannon_entropy.csv"
    rule_table().to_csv(path, index=False)
    out = tmp_path / "s_rcp.json"
    s_rcp(out, source="shannon", value=1.1, value_err=0.0, shannon=path)
    back = read_s_rcp(out)
    assert back["per_rule"]["grown/voronoi/cut0"]["value"] == pytest.approx(1.55)
    assert math.isnan(back["per_rule"]["grown/voronoi/cut0"]["sys_err"])
    # a configured value carries the same keys, convergence not assessed
    r = s_rcp_from_tables(None, "value", 0.7, 0.05)
    assert r["per_rule"] == {} and r["converged"] is False and "not assessed" in r["note"]
