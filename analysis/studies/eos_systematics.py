"""How the phi_RLP rule and the non-extensive packings move Fig. 1c-d (docs/eos_systematics.md).

Rule study_eos_systematics (eos_systematics_tables.md and eos_systematics.png).
Reads fluctuation_density.csv, fluctuations.csv, packings.csv, shannon_entropy.csv and
meso.csv of a campaign's tables folder and writes, per Z(mu) line, phi_RLP, phi_RCP, s at
phi_RLP, X at phi = 0.62 and at phi_RCP for four treatments (A-D, see the docs note).
Where the density table predates the columns sigma2_nmax / a window sigma2 for failed
fits, they are read off fluctuations.csv: var(W_n)/n at the largest n (~N/10) and at the
window's lower end (n_min, or N/100 where the fit found no window).

The equation of state, phi_RLP, s(phi_RCP) and the comparison with the paper are the
core's (``analysis.equation_of_state``, ``analysis.rlp.rlp_table``,
``analysis.s_rcp.s_rcp_from_tables``, ``analysis.comparison.compare_with_paper``).
"""

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from analysis.campaign import load_schema
from analysis.comparison import compare_with_paper
from analysis.io import atomic_savefig
from analysis.plots.eos import plot_compactivity, plot_entropy
from analysis.rlp import rlp_table
from analysis.s_rcp import s_rcp_from_tables
from analysis.studies import equation_of_state_frame, read_table, write_markdown


def _md(df: pd.DataFrame) -> str:
    return df.to_markdown(index=False, floatfmt=".4g")


def window_ends(dens, per_n):
    rows = []
    for sp, g in per_n.groupby("sp"):
        d = dens[dens["sp"] == sp].iloc[0]
        g = g.sort_values("n")
        top = g.iloc[-1]
        n_lo = d["n_min"] if "n_min" in d and np.isfinite(d["n_min"]) else d["N"] / 100
        lo = g.iloc[(g["n"] - n_lo).abs().argmin()]
        rows.append({"sp": sp, "n_top": top["n"], "s2_top": top["var_W"] / top["n"],
                     "s2_top_err": top["var_W_err"] / top["n"], "n_lo": lo["n"],
                     "s2_lo": lo["var_W"] / lo["n"]})  # fmt: skip
    return dens.merge(pd.DataFrame(rows), on="sp")


def summary(table):
    out = []
    for mu, g in table.groupby("mu"):
        g = g.reset_index(drop=True)
        k_rcp = (g["phi"] - g["phi_rcp"].iloc[0]).abs().idxmin()
        row = {"mu": mu, "Z": g["Z"].iloc[0], "phi_RLP": g["phi"].iloc[0],
               "phi_RCP": g["phi_rcp"].iloc[0], "s_RLP": g["s"].iloc[0],
               "s_RLP_err": g["s_err"].iloc[0], "s_RLP_sys": g["s_sys"].iloc[0],
               "X_RCP": g.loc[k_rcp, "X"], "X_RCP_sys": g.loc[k_rcp, "X_sys"]}  # fmt: skip
        if g["phi"].min() <= 0.62 <= g["phi"].max():
            k = (g["phi"] - 0.62).abs().idxmin()
            row |= {"X_062": g.loc[k, "X"], "X_062_err": g.loc[k, "X_err"],
                    "X_062_sys": g.loc[k, "X_sys"]}  # fmt: skip
        out.append(row)
    return pd.DataFrame(out)


def study_eos_systematics(tables, output, figure) -> None:
    """Write the four treatments' tables to ``output`` (markdown) and Fig. 1c-d to ``figure``."""
    out = [f"# Treatments A-D of the equation of state: {tables}", ""]
    dens = read_table(tables, "fluctuation_density.csv")
    per_n = read_table(tables, "fluctuations.csv")
    pk = read_table(tables, "packings.csv")
    props = load_schema()["properties"]["equation_of_state"]["properties"]
    cfg = {k: prop["default"] for k, prop in props.items()}
    shannon = read_table(tables, "shannon_entropy.csv")
    s_rcp = s_rcp_from_tables(shannon, "shannon", 1.1, 0.0, "shannon_entropy.csv")
    out += [f"s_rcp: { ({k: s_rcp[k] for k in ('value', 'stat_err', 'sys_err')}) }", ""]
    d = window_ends(dens, per_n)
    out += [_md(d[["sp", "phi", "fit_status", "sigma2", "n_lo", "s2_lo", "n_top", "s2_top"]]), ""]
    if "sigma2_nmax" not in d:
        d["sigma2_nmax"], d["sigma2_nmax_err"] = d["s2_top"], d["s2_top_err"]
    d["sigma2"] = d["sigma2"].where(np.isfinite(d["sigma2"]), d["s2_lo"])
    d["sigma2_err"] = d["sigma2_err"].where(np.isfinite(d["sigma2_err"]), d["sigma2_nmax_err"])
    rlp = rlp_table(
        pk,
        min_points=props["rlp_plateau_points"]["default"],
        sigma=props["rlp_sigma"]["default"],
        n_free=props["rlp_n_free"]["default"],
    )
    out += [_md(rlp), ""]
    old = dens[np.isfinite(dens["sigma2"])].drop(columns="fit_status")
    window = d.drop(columns=["sigma2_nmax", "sigma2_nmax_err", "fit_status"])
    variants = {
        "A failed fits dropped, phi_RCP = 0.634": (old, None, {"phi_rcp_source": "value"}),
        "B every packing, window sigma2": (window, None, {}),
        "C every packing, non-extensive at n ~ N/10 (default)": (d, None, {}),
        "D as C, phi_RLP extrapolated": (d, rlp, {"phi_rlp": "extrapolated"}),
    }
    results = {}
    for name, (flu, rl, over) in variants.items():
        results[name] = equation_of_state_frame(flu, s_rcp, rl, **{**cfg, **over})[0]
        out += [f"## {name}", "", _md(summary(results[name])), ""]
        meso = read_table(tables, "meso.csv")
        cmp_ = compare_with_paper(pk, results[name], s_rcp, meso, rlp)
        out += [_md(cmp_.drop(columns="note")), ""]

    fig = Figure(figsize=(9, 3.6), layout="constrained")
    a1, a2 = fig.subplots(1, 2)
    c = results["C every packing, non-extensive at n ~ N/10 (default)"]
    plot_compactivity(a1, c)
    plot_entropy(a2, c)
    for _, g in results["B every packing, window sigma2"].groupby("mu"):
        g = g[np.isfinite(g["X"])]
        a1.plot(g["X"], g["phi"], color="k", lw=0.6, ls=":")
        a2.plot(g["phi"], g["s"], color="k", lw=0.6, ls=":")
    a1.set_title("X(phi): C (colour, bands stat and stat (+) sys) and B (dotted)", fontsize=8)
    a2.set_title("s(phi): C (colour) and B (dotted)", fontsize=8)
    write_markdown("\n".join(out), output)
    atomic_savefig(fig, figure, dpi=110)
