"""Tests of the composite Fig. 1 and the comparison with the paper (analysis.comparison,
analysis.steps.report)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis import comparison, meso
from analysis.campaign import validate_config
from analysis.steps import report


def fig_b(fl: dict) -> dict:
    """Panel b options of Fig. 1 from a validated fluctuations section."""
    return dict(color_by=fl["color_by"], max_curves=fl["max_curves"])


def packings_table():
    """Six packings: mu = 0 (phi 0.63, 0.65; Z 5.9, 6.1) and mu = inf at two protocols."""
    return pd.DataFrame(
        {
            "mu": [0.0, 0.0, np.inf, np.inf, np.inf, np.inf],
            "Gamma": [1e-3, 1e-3, 1e-3, 1e-3, 1e-5, 1e-5],
            "phi_i": 0.4,
            "N": 400,
            "seed": [1, 2, 1, 2, 1, 2],
            "phi": [0.63, 0.65, 0.60, 0.62, 0.54, 0.56],
            "Z": [5.9, 6.1, 4.3, 4.5, 4.0, 4.2],
            "z": 6.5,
            "pressure": 1e-7,
            "rattler_fraction": 0.02,
        }
    )


def eos_table(decreasing=True):
    phi = np.linspace(0.55, 0.634, 9)
    rows = []
    for mu, Z, lo in ((0.0, 6.0, 0.62), (np.inf, 4.1, 0.55)):
        p = phi[phi >= lo]
        s = 1.1 + 20 * (0.634 - p) if decreasing else 1.1 + 20 * (p - 0.634)
        rows.append(
            pd.DataFrame(
                {"mu": mu, "Z": Z, "phi": p, "X": 1.0, "X_err": 0.1, "s": s, "s_err": 0.1,
                 "extrapolated": False}
            )
        )  # fmt: skip
    return pd.concat(rows, ignore_index=True)


def s_rcp_record(value=1.1, stat=0.1, sys=0.2):
    return {"value": value, "stat_err": stat, "sys_err": sys, "source": "shannon: test",
            "packings": ["a", "b"]}  # fmt: skip


def rlp_table(phi_rlp=0.56):
    return pd.DataFrame({"mu": [0.0, np.inf], "phi_rlp": [np.nan, phi_rlp],
                         "phi_rlp_err": [np.nan, 0.003], "phi_rlp_sys": [np.nan, 0.004],
                         "method": ["no fit", "fixed beta"]})  # fmt: skip


def meso_table():
    return meso.meso_table([4.0, 5.0, 6.0], 0.01, 1e-6, 1e2, 81, "states")[0]


def by_key(df):
    return df.set_index("quantity")


def test_comparison_gives_the_stated_deviations():
    """Hand-made tables: every deviation and deviation_sigma is the one worked out here."""
    df = comparison.compare_with_paper(
        packings_table(), eos_table(), s_rcp_record(), meso_table(), rlp_table()
    )
    assert list(df.columns) == comparison.COMPARISON_COLUMNS
    assert len(df) == df["quantity"].nunique()
    # every one-row quantity is there (the per-line and per-rule ones need more columns)
    single = {q for q, *_, src, _, _ in comparison.QUANTITIES
              if src not in (comparison._x_at_rcp, comparison._s_rcp_rules)}  # fmt: skip
    assert single <= set(df["quantity"]) and set(df["kind"]) == set(comparison.KINDS)
    t = by_key(df)
    # phi_RCP: mu = 0 packings 0.63, 0.65 -> 0.64 +- 0.01 (std/sqrt 2); one N: no systematic
    rcp = t.loc["phi_RCP (mean phi, mu = 0)"]
    assert rcp["ours"] == pytest.approx(0.64) and rcp["ours_err"] == pytest.approx(0.01)
    assert math.isnan(rcp["ours_sys"]) and "not assessed" in rcp["note"]
    assert rcp["deviation"] == pytest.approx(0.0, abs=1e-12) and rcp["agrees"]
    # phi_RLP from rlp.csv at mu = inf: 0.56 - 0.55 = 0.01 over sqrt(0.003^2 + 0.004^2 + 0.005^2)
    rlp = t.loc["phi_RLP (Gamma -> 0, largest mu)"]
    assert rlp["deviation"] == pytest.approx(0.01)
    assert rlp["deviation_sigma"] == pytest.approx(0.01 / math.sqrt(0.003**2 + 0.004**2 + 0.005**2))
    assert rlp["deviation_sigma"] == pytest.approx(1.4142, abs=1e-3) and rlp["agrees"]
    # s(phi_RCP): 1.1 - 1.1 = 0
    s = t.loc["s(phi_RCP) / lambda (Shannon, mu = 0)"]
    assert (s["ours"], s["ours_err"], s["ours_sys"]) == (1.1, 0.1, 0.2)
    assert s["deviation"] == pytest.approx(0.0) and s["agrees"]
    # Z at the largest mu: 4.0, 4.5, 4.2, 4.5 -> 4.3 +- std/sqrt(4); 0.3 away from 4
    z = t.loc["Z at largest mu (isostatic d+1)"]
    err = np.std([4.3, 4.5, 4.0, 4.2], ddof=1) / 2
    assert z["ours"] == pytest.approx(4.25) and z["ours_err"] == pytest.approx(err)
    assert z["deviation_sigma"] == pytest.approx(0.25 / math.hypot(err, 0.05))
    assert not z["agrees"]  # 2.2 sigma: the old fixed tolerance of 0.3 hid it
    assert t.loc["fraction of Z lines with s(phi) decreasing", "ours"] == 1.0
    assert t.loc["s(RLP) > s(RCP) (1 = yes)", "deviation_sigma"] == 0.0
    zero = t.loc["theory phi where s_meso = 0"]
    norm = validate_config({})["meso"]["normalisation"]
    phi_star = meso.PHI_RCP - meso.zero_crossing(0.01, norm)[1]
    assert zero["ours"] == pytest.approx(phi_star, abs=2e-5)
    assert zero["ours_sys"] > 0 and zero["agrees"]


def test_comparison_flags_disagreement():
    pk = packings_table()
    pk.loc[pk["mu"] == 0, "phi"] = [0.58, 0.59]  # far from 0.64
    df = by_key(comparison.compare_with_paper(pk, eos_table(decreasing=False), None, None, None))
    rcp = df.loc["phi_RCP (mean phi, mu = 0)"]
    assert rcp["deviation"] == pytest.approx(-0.055)
    assert rcp["deviation_sigma"] == pytest.approx(-0.055 / math.hypot(0.005, 0.005))
    assert not rcp["agrees"]
    dec = df.loc["fraction of Z lines with s(phi) decreasing"]
    assert dec["ours"] == 0.0 and dec["deviation_sigma"] == -math.inf and not dec["agrees"]
    assert not df.loc["s(RLP) > s(RCP) (1 = yes)", "agrees"]
    # no rlp.csv: the loosest protocol, said to be not extrapolated
    assert "not extrapolated" in df.loc["phi_RLP (Gamma -> 0, largest mu)", "note"]
    # absent inputs give NaN rows that do not agree
    s = df.loc["s(phi_RCP) / lambda (Shannon, mu = 0)"]
    assert math.isnan(s["ours"]) and math.isnan(s["deviation_sigma"]) and not s["agrees"]
    assert "not available" in s["note"]


def test_s_trend_ignores_the_common_error_of_s_rcp():
    """A 0.5 error of s(phi_RCP) shifts every s of a line alike: a fall of 0.2 stays a fall."""
    eos = eos_table()
    eos["s"] = 1.1 + 0.2 * (0.634 - eos["phi"]) / (0.634 - 0.55)
    eos["s_err"] = 0.5
    row = by_key(comparison.compare_with_paper(None, eos, None, None, None)).loc[
        "fraction of Z lines with s(phi) decreasing"
    ]
    assert row["ours"] == 1.0 and "(2 fall beyond it)" in row["note"]
    # 0.33 beyond the common 0.5 at the loose end of the mu = inf line: its 0.2 no longer counts
    eos["s_err"] = np.where(eos["phi"] < 0.6, 0.6, 0.5)
    row = by_key(comparison.compare_with_paper(None, eos, None, None, None)).loc[
        "fraction of Z lines with s(phi) decreasing"
    ]
    assert row["ours"] == 1.0 and "(1 fall beyond it)" in row["note"]


def test_finite_size_systematic_from_two_N():
    pk = pd.concat([packings_table(), packings_table().assign(N=1600, phi=lambda d: d.phi + 0.004)])
    df = by_key(comparison.compare_with_paper(pk, None, None, None, None))
    rcp = df.loc["phi_RCP (mean phi, mu = 0)"]
    assert rcp["ours"] == pytest.approx(0.644) and rcp["ours_sys"] == pytest.approx(0.004)
    assert "N = 1600" in rcp["note"]


def test_deviation_sigma_edge_cases():
    assert comparison.deviation_sigma(0.3, 0.1, math.nan, 0.0) == pytest.approx(3.0)
    assert comparison.deviation_sigma(0.0, 0.0, 0.0) == 0.0
    assert comparison.deviation_sigma(-0.1, 0.0) == -math.inf
    assert math.isnan(comparison.deviation_sigma(math.nan, 0.1))


def write_s_rcp(path):
    from analysis.io import atomic_write_json

    atomic_write_json(s_rcp_record(), path)
    return path


def test_paper_comparison_step_and_print(tmp_path, capsys):
    paths = {}
    for name, df in (
        ("packings", packings_table()),
        ("equation_of_state", eos_table()),
        ("meso", meso_table()),
        ("rlp", rlp_table(0.55)),
    ):
        paths[name] = tmp_path / f"{name}.csv"
        df.to_csv(paths[name], index=False)
    out = tmp_path / "paper_comparison.csv"
    report.paper_comparison(s_rcp=write_s_rcp(tmp_path / "s_rcp.json"), table=out, **paths)
    df = pd.read_csv(out)
    # tests with a value: phi_RCP, phi_RLP, both Z, s(phi_RCP); the others lack their
    # inputs (NaN, not counted); Z at the largest mu is 2.2 sigma off
    assert comparison.agreement_count(df) == (4, 5)
    report.print_paper_comparison(out)
    printed = capsys.readouterr().out
    assert "4 of 5 tests agree" in printed and "phi_RCP" in printed
    assert f"not counted: {int((df['kind'] == 'by_construction').sum())}" in printed
    report.print_paper_comparison(tmp_path / "absent.csv")  # no-op
    assert capsys.readouterr().out == ""


def test_by_construction_rows_are_not_counted():
    """A by_construction row that 'fails' changes no count; a failing test does."""
    df = comparison.compare_with_paper(packings_table(), eos_table(decreasing=False),
                                       s_rcp_record(), meso_table(), rlp_table())  # fmt: skip
    t = by_key(df)
    assert t.loc["fraction of Z lines with s(phi) decreasing", "kind"] == "by_construction"
    assert not t.loc["fraction of Z lines with s(phi) decreasing", "agrees"]
    assert "cannot fail: Eq. 2" in t.loc["fraction of Z lines with s(phi) decreasing", "note"]
    ok, n = comparison.agreement_count(df)
    good = comparison.compare_with_paper(packings_table(), eos_table(), s_rcp_record(),
                                         meso_table(), rlp_table())  # fmt: skip
    assert comparison.agreement_count(good) == (ok, n)
    tests = df[df["kind"] == "test"]
    assert n == int(np.isfinite(tests["ours"]).sum()) and ok == int(tests["agrees"].sum())


def eos_with_rcp():
    """Two integrated lines with X at their phi_RCP node and an RCP state row."""
    rows = []
    for mu, x_rcp in ((1.0, 0.1), (np.inf, 0.02)):
        phi = np.linspace(0.58, 0.64, 7)
        X = np.where(phi > 0.58, x_rcp * (0.64 - 0.58) / np.maximum(phi - 0.58, 1e-12), np.inf)
        rows.append(pd.DataFrame({"mu": mu, "Z": 4.3, "phi": phi, "X": X, "X_err": 0.01,
                                  "X_sys": 0.03, "X_form": 0.0, "X_gas": 0.04, "s": 1.1,
                                  "s_err": 0.1, "phi_rcp": 0.63, "phi_rlp_source": "lowest",
                                  "phi_rcp_source": "mu0", "extrapolated": False}))  # fmt: skip
    rows.append(pd.DataFrame([{"mu": 0.0, "Z": 6.0, "phi": 0.63, "X": np.nan, "s": 1.1,
                               "s_err": 0.1, "phi_rcp": 0.63, "phi_rcp_source": "rcp_state",
                               "extrapolated": False}]))  # fmt: skip
    return pd.concat(rows, ignore_index=True)


def test_x_at_phi_rcp_is_tested_on_every_integrated_line():
    eos = eos_with_rcp()
    t = by_key(comparison.compare_with_paper(None, eos, None, None, None))
    rows = t[t.index.str.startswith("X(phi_RCP) -> 0")]
    assert list(rows.index) == ["X(phi_RCP) -> 0 (V_g / lambda), mu = 1",
                                "X(phi_RCP) -> 0 (V_g / lambda), mu = inf"]  # fmt: skip
    one = rows.iloc[0]
    x = eos.loc[(eos["mu"] == 1.0) & np.isclose(eos["phi"], 0.63), "X"].iloc[0]
    assert one["ours"] == pytest.approx(x) and one["ours_sys"] == pytest.approx(0.05)
    assert one["deviation_sigma"] == pytest.approx(x / math.hypot(0.01, 0.05))
    assert not one["agrees"] and rows.iloc[1]["agrees"]  # 0.024 is within 2 sigma of 0
    assert set(rows["kind"]) == {"test"}
    # the loosest packing's X = inf is by construction
    inf = t.loc["X = inf at each line's loosest packing (fraction)"]
    assert inf["ours"] == 1.0 and inf["kind"] == "by_construction"


def test_rcp_state_collapse_extensivity_and_histogram_rows():
    from analysis.fluctuations import plateau_reference

    prov = {"rcp_state": {"n": 3, "phi": 0.638, "sigma2": 0.006, "sigma2_err": 0.0006,
                          "inv_X_slope": 400.0, "inv_X_slope_err": 40.0},
            "sigma2_collapse": {"collapses": None, "verdict": "undecided", "alpha": 0.05,
                                "chi2_dof_collapse": 2.1, "chi2_dof_per_line": 2.0,
                                "p_value": 0.002, "p_value_scaled": 0.15}}  # fmt: skip
    ref = plateau_reference(10_000)
    density = pd.DataFrame({"N": 10_000, "plateau": [ref] * 19 + [ref + 1.0],
                            "plateau_err": 0.1})  # fmt: skip
    hist = {"z_max": 2.0, "frictional": {"R": 1.1, "R_err": 0.1, "chi2": 10.0, "dof": 9,
                                         "n": 10, "n_within": 9, "n_pairs": 10},
            "lines": {}}  # fmt: skip
    t = by_key(comparison.compare_with_paper(None, None, None, None, None, eos_provenance=prov,
                                         density=density, histograms=hist))  # fmt: skip
    s2 = t.loc["sigma2 at the RCP state -> 0 (mu = 0 packings)"]
    assert s2["ours"] == 0.006 and s2["deviation_sigma"] == pytest.approx(10.0)
    assert not s2["agrees"]
    col = t.loc["sigma2 collapses onto one curve (Fig. 1b)"]
    assert col["ours"] == 0.5 and not col["agrees"] and "undecided" in col["note"]
    ext = t.loc["extensive at n ~ N/10: fraction within 2 sigma of the box's reference"]
    assert ext["ours"] == pytest.approx(0.95) and ext["paper"] == pytest.approx(0.9545)
    assert ext["ours_err"] == pytest.approx(math.sqrt(0.9545 * 0.0455 / 20), rel=1e-3)
    assert ext["agrees"] and "19 of 20 plateaus" in ext["note"]
    oh = t.loc["overlapping histograms / Eq. (1): slope R of 1/X differences"]
    assert oh["ours"] == 1.1 and oh["deviation_sigma"] == pytest.approx(1.0) and oh["agrees"]
    prov["sigma2_collapse"]["collapses"] = True
    t = by_key(comparison.compare_with_paper(None, None, None, None, None, eos_provenance=prov))
    assert t.loc["sigma2 collapses onto one curve (Fig. 1b)", "agrees"]


@pytest.mark.parametrize("form", ["list", "mapping"])
def test_s_rcp_of_every_cluster_rule_is_a_row(form):
    """s_rcp.json's per-rule records, however listed, give one test row each."""
    rules = {"grown": {"value": 1.15, "stat_err": 0.02, "sys_err": 0.03},
             "nearest": {"value": 1.40, "stat_err": 0.01, "sys_err": 0.05},
             "main": {"value": 1.2, "stat_err": 0.01, "sys_err": 0.0, "primary": True}}  # fmt: skip
    record = s_rcp_record()
    record["cluster_rules"] = (
        [{"rule": k, **v} for k, v in rules.items()] if form == "list" else rules
    )
    t = by_key(comparison.compare_with_paper(None, None, record, None, None))
    grown = t.loc["s(phi_RCP) / lambda (Shannon, mu = 0), cluster rule, grown"]
    assert grown["ours"] == 1.15 and grown["agrees"] and grown["kind"] == "test"
    near = t.loc["s(phi_RCP) / lambda (Shannon, mu = 0), cluster rule, nearest"]
    assert near["deviation_sigma"] == pytest.approx(0.3 / math.sqrt(0.01**2 + 0.05**2 + 0.05**2))
    assert not near["agrees"]
    # the primary reading is the s(phi_RCP) row already, not a second test
    assert not any("cluster rule, main" in q for q in t.index)


def test_paper_comparison_rejects_bad_table(tmp_path):
    bad = tmp_path / "packings.csv"
    pd.DataFrame({"mu": [0.0]}).to_csv(bad, index=False)
    with pytest.raises(ValueError, match="missing columns"):
        report.paper_comparison(bad, None, None, None, None, tmp_path / "out.csv")


# --------------------------------------------------------------------------- figure 1
def fluctuation_tables():
    rows, dens = [], []
    for k, (phi, Z) in enumerate(((0.63, 6.0), (0.56, 4.1))):
        sp = f"sp{k}"
        n = np.array([1, 2, 4, 8, 16, 32, 64])
        var = 0.01 * n * (1 + 0.1 * k)
        rows.append(pd.DataFrame({"sp": sp, "n": n, "mean_W": n / phi, "var_W": var,
                                  "var_W_err": 0.1 * var}))  # fmt: skip
        dens.append({"sp": sp, "mu": [0.0, np.inf][k], "phi": phi, "Z": Z, "N": 400,
                     "sigma2": 0.01 * (1 + 0.1 * k), "sigma2_err": 1e-3, "n_min": 4,
                     "n_max": 64})  # fmt: skip
    return pd.concat(rows, ignore_index=True), pd.DataFrame(dens)


def test_fig1_composite_is_nontrivial(tmp_path):
    from test_meso import nontrivial_png

    fluct, dens = fluctuation_tables()
    paths = {}
    for name, df in (
        ("packings", packings_table()),
        ("fluctuations", fluct),
        ("fluctuation_density", dens),
        ("equation_of_state", eos_table()),
        ("meso", meso_table()),
    ):
        paths[name] = tmp_path / f"{name}.csv"
        df.to_csv(paths[name], index=False)
    fl = validate_config({})["fluctuations"]
    figure = tmp_path / "fig1.png"
    report.fig1(s_rcp=write_s_rcp(tmp_path / "s_rcp.json"), figure=figure, **paths, **fig_b(fl))
    assert nontrivial_png(tmp_path / "fig1.png")


def test_figure1_panels_and_notes():
    from analysis.plots.figure1 import figure1

    b = fig_b(validate_config({})["fluctuations"])
    fig = figure1(meso=meso_table(), equation_of_state=eos_table(), s_rcp=1.1, **b)
    axes = fig.axes
    texts = [" ".join(t.get_text() for t in ax.texts) for ax in axes[:6]]
    assert "packings.csv not available" in texts[0]
    assert "fluctuation_density.csv not available" in texts[1]
    # panel d: the simulation keeps its range; theory (up to s ~ 13) does not squash it
    lo, hi = axes[3].get_ylim()
    assert lo > 0.0 and hi < 5.0
    assert any("theory" in t.get_text() for t in axes[3].get_legend().get_texts())
    # panels e and f carry one curve per Z (Z = 6 is a point)
    assert len(axes[5].get_lines()) >= 3
    with pytest.raises(ValueError, match="s_rcp"):
        figure1(meso=meso_table(), s_rcp=float("nan"), **b)
