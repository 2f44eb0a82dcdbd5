"""Tests of the composite Fig. 1 and the comparison with the paper (analysis.steps.report)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis import meso
from analysis.steps import report
from analysis.steps.meso import compute_meso_table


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


def shannon_table():
    return pd.DataFrame({"mu": [0.0, 0.0, np.inf], "s": [1.0, 1.2, 2.0], "s_err": 0.05})


def meso_table():
    return compute_meso_table([4.0, 5.0, 6.0], 0.01, 1e-6, 1e2, 81)[0]


def by_key(df):
    return df.set_index("quantity")


def test_comparison_values_from_synthetic_tables():
    df = report.compare_with_paper(packings_table(), eos_table(), shannon_table(), meso_table())
    assert list(df.columns) == report.COMPARISON_COLUMNS
    t = by_key(df)
    rcp = t.loc["phi_RCP (mean phi, mu = 0)"]
    assert rcp["ours"] == pytest.approx(0.64)
    assert rcp["ours_err"] == pytest.approx(np.std([0.63, 0.65], ddof=1) / math.sqrt(2))
    assert rcp["agrees"]
    # the loosest protocol at the largest mu: Gamma = 1e-5 (phi 0.54, 0.56)
    rlp = t.loc["phi_RLP (loosest protocol at largest mu)"]
    assert rlp["ours"] == pytest.approx(0.55)
    assert "Gamma=1e-05" in rlp["note"]
    assert t.loc["Z at mu = 0 (isostatic 2d)", "ours"] == pytest.approx(6.0)
    assert t.loc["Z at largest mu (isostatic d+1)", "ours"] == pytest.approx(4.25)
    assert t.loc["Z at largest mu (isostatic d+1)", "agrees"]
    assert t.loc["s(phi_RCP) / lambda (Shannon, mu = 0)", "ours"] == pytest.approx(1.1)
    assert t.loc["fraction of Z lines with s(phi) decreasing", "ours"] == 1.0
    assert t.loc["s(RLP) > s(RCP) (1 = yes)", "ours"] == 1.0
    assert t.loc["theory phi(X -> 0), every Z", "ours"] == pytest.approx(0.634, abs=1e-3)
    zero = t.loc["theory phi where s_meso = 0"]
    phi_star = meso.PHI_RCP - meso.zero_crossing(0.01)[1]
    assert zero["ours"] == pytest.approx(phi_star, abs=2e-5)  # linear interpolation on the grid
    assert zero["agrees"]
    assert t.loc["theory: fraction of Z with s_meso(phi) decreasing", "ours"] == 1.0
    assert df["agrees"].all()


def test_comparison_flags_disagreement():
    pk = packings_table()
    pk.loc[pk["mu"] == 0, "phi"] = [0.58, 0.59]  # far from 0.64
    df = by_key(report.compare_with_paper(pk, eos_table(decreasing=False), None, None))
    assert not df.loc["phi_RCP (mean phi, mu = 0)", "agrees"]
    assert df.loc["fraction of Z lines with s(phi) decreasing", "ours"] == 0.0
    assert not df.loc["fraction of Z lines with s(phi) decreasing", "agrees"]
    assert not df.loc["s(RLP) > s(RCP) (1 = yes)", "agrees"]
    # absent tables give NaN rows that do not agree
    s = df.loc["s(phi_RCP) / lambda (Shannon, mu = 0)"]
    assert math.isnan(s["ours"]) and not s["agrees"]
    assert "not available" in s["note"]


def test_paper_comparison_step_and_print(tmp_path, capsys):
    paths = {}
    for name, df in (
        ("packings", packings_table()),
        ("equation_of_state", eos_table()),
        ("shannon", shannon_table()),
        ("meso", meso_table()),
    ):
        paths[name] = tmp_path / f"{name}.csv"
        df.to_csv(paths[name], index=False)
    out = tmp_path / "paper_comparison.csv"
    report.paper_comparison(out, **paths)
    df = pd.read_csv(out)
    assert len(df) == 10 and df["agrees"].all()
    report.print_paper_comparison(out)
    printed = capsys.readouterr().out
    assert "10 of 10 agree" in printed and "phi_RCP" in printed
    report.print_paper_comparison(tmp_path / "absent.csv")  # no-op
    assert capsys.readouterr().out == ""


def test_paper_comparison_rejects_bad_table(tmp_path):
    bad = tmp_path / "packings.csv"
    pd.DataFrame({"mu": [0.0]}).to_csv(bad, index=False)
    with pytest.raises(ValueError, match="missing columns"):
        report.paper_comparison(tmp_path / "out.csv", packings=bad)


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
        ("shannon", shannon_table()),
    ):
        paths[name] = tmp_path / f"{name}.csv"
        df.to_csv(paths[name], index=False)
    report.fig1(tmp_path / "fig1.png", s_rcp_source="shannon", **paths)
    assert nontrivial_png(tmp_path / "fig1.png")


def test_figure1_panels_and_notes():
    from analysis.plots.figure1 import figure1

    fig = figure1(meso=meso_table(), equation_of_state=eos_table(), s_rcp=1.1)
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
        figure1(meso=meso_table(), s_rcp=float("nan"))
