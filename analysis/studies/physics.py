"""The physics table of a finished campaign (rule study_physics, docs/paper_scale/physics.md).

Reads a campaign's tables/packings.csv, rlp.csv, equation_of_state.csv with its provenance,
and paper_comparison.csv. Each criterion of the paper-scale campaign's "physics to show" is
one section: the measured numbers, the target, and whether it is met. Nothing here is fitted
or cut after the fact: the targets are named once below, the paper's phi_RLP and the
collapse test are the workflow's own (paper_comparison.csv, and analysis.eos.collapse_test
as recorded by rule equation_of_state).
"""

from pathlib import Path

import numpy as np
import pandas as pd
from scipy.stats import chi2 as chi2_dist
from scipy.stats import norm

from analysis.io import read_json
from analysis.studies import mu_label, read_table, write_markdown

# The campaign's targets ("physics to show"), each named once.
GAS_S_KMIN, GAS_S_KMIN_TOL = 0.04, 0.3  # fluid gas at phi_i = 0.4: within 30 % of 0.04
PLATEAU_MAX, PLATEAU_FRACTION = 1.15, 0.9  # >= 90 % of packings at plateau <= 1.15
MU0_PHI = (0.634, 0.642)  # mu = 0: phi range for every Gamma and phi_i
MU0_Z = (5.9, 6.1)  # mu = 0: Z range
PHI_RCP_LINE_END = 0.634  # the dense end of every Z line
SPAN_MIN = 0.8  # a frictional Z line spans >= 80 % of [phi_RLP, 0.634]


def _yes(ok: bool) -> str:
    return "**yes**" if ok else "**no**"


def gas_section(pk: pd.DataFrame, summary: list) -> list[str]:
    rows = pk[(pk.phi_i == 0.4) & (pk.gas == "fluid")]
    rel = rows.gas_S_kmin / GAS_S_KMIN - 1.0
    ok = bool((rel.abs() <= GAS_S_KMIN_TOL).all()) and len(rows) > 0
    seeds = rows.drop_duplicates("seed").sort_values("seed")
    out = [
        "## 1. The fluid gas at phi_i = 0.4: S_kmin within 30 % of 0.04",
        "",
        "| seed | gas S_kmin | sd over snapshots | gas Q6 | snapshots | off 0.04 by |",
        "|---|---|---|---|---|---|",
    ]
    for _, r in seeds.iterrows():
        out.append(
            f"| {r.seed} | {r.gas_S_kmin:.4f} | {r.gas_S_kmin_sd:.4f} | {r.gas_Q6:.4f} "
            f"| {r.gas_snapshots} | {100 * (r.gas_S_kmin / GAS_S_KMIN - 1):+.0f} % |"
        )
    out += ["", f"Met: {_yes(ok)} ({len(rows)} packings from {len(seeds)} gases).", ""]
    measured = ", ".join(f"{v:.4f}" for v in seeds.gas_S_kmin)
    summary.append(("fluid gas at phi_i = 0.4: S_kmin within 30 % of 0.04", measured, ok))
    return out


def plateau_section(pk: pd.DataFrame, summary: list) -> list[str]:
    p = pk.plateau.to_numpy()
    # Every packing has its plateau's error (packings made since plateau_err existed).
    has_err = "plateau_err" in pk and bool(np.isfinite(pk.plateau_err).all())
    frac = float(np.mean(p <= PLATEAU_MAX))
    qs = np.quantile(p, [0.0, 0.25, 0.5, 0.75, 1.0])
    out = [
        "## 2. The plateau var(W_n)/n at n = N/10 over n = N/100",
        "",
        f"All {len(p)} packings: {100 * frac:.0f} % at <= 1.15 (target >= 90 %); "
        f"min {qs[0]:.2f}, quartiles {qs[1]:.2f} / {qs[2]:.2f} / {qs[3]:.2f}, max {qs[4]:.2f}.",
        "",
        "| mu | packings | at <= 1.15 | median | loosest packing (Gamma, phi_i, seed) | its phi "
        "| its plateau |",
        "|---|---|---|---|---|---|---|",
    ]
    loosest_ok, loosest = True, []
    for mu, g in pk.groupby("mu"):
        lo = g.loc[g.phi.idxmin()]
        loosest_ok &= bool(lo.plateau <= PLATEAU_MAX)
        loosest.append(f"{mu_label(mu)}: {lo.plateau:.2f}")
        out.append(
            f"| {mu_label(mu)} | {len(g)} | {int((g.plateau <= PLATEAU_MAX).sum())} "
            f"| {g.plateau.median():.2f} | {lo.Gamma:g}, {lo.phi_i:g}, {lo.seed} "
            f"| {lo.phi:.4f} | {lo.plateau:.2f}"
            + (f" +- {lo.plateau_err:.2f} |" if has_err else " |")
        )
    above = pk[pk.plateau > PLATEAU_MAX].sort_values("plateau", ascending=False)
    summary.append(
        (
            "plateau <= 1.15 on >= 90 % of packings and on the loosest of every mu",
            f"{100 * frac:.0f} % ({int((p <= PLATEAU_MAX).sum())} of {len(p)}; median "
            f"{qs[2]:.2f}, max {qs[4]:.2f}); loosest: {', '.join(loosest)}",
            frac >= PLATEAU_FRACTION and loosest_ok,
        )
    )
    out += [
        "",
        f"Met: {_yes(frac >= PLATEAU_FRACTION and loosest_ok)} "
        f"(>= 90 %: {_yes(frac >= PLATEAU_FRACTION)}; "
        f"loosest packing of every mu at <= 1.15: {_yes(loosest_ok)}).",
        "",
    ]
    if has_err:
        out += plateau_noise(pk)
    if len(above):
        out += ["Packings above 1.15:", ""]
        for _, r in above.iterrows():
            err = (
                f" +- {r.plateau_err:.2f} ({(r.plateau - PLATEAU_MAX) / r.plateau_err:.1f} "
                "sigma above 1.15)"
                if has_err
                else ""
            )
            out.append(
                f"- {r.id}: plateau {r.plateau:.2f}{err}, phi {r.phi:.4f}, "
                f"S_kmin {r.S_kmin:.4f}, Q6 {r.Q6:.3f}"
            )
        out.append("")
    return out


def _log_mean(g: pd.DataFrame) -> tuple[float, float, float, int, float]:
    """Weighted mean of ln plateau (errors plateau_err / plateau), as (geometric mean, its
    error, chi2 about it, dof, fraction at <= 1.15 that the errors alone would give about
    it: mean_i Phi((ln 1.15 - mean) / r_i), Phi the normal distribution function)."""
    lp, r = np.log(g.plateau.to_numpy()), (g.plateau_err / g.plateau).to_numpy()
    w = 1 / r**2
    m = float(np.sum(w * lp) / np.sum(w))
    expected = float(np.mean(norm.cdf((np.log(PLATEAU_MAX) - m) / r)))
    return np.exp(m), np.exp(m) / np.sqrt(np.sum(w)), float(np.sum(w * (lp - m) ** 2)), \
        len(g) - 1, expected  # fmt: skip


def plateau_noise(pk: pd.DataFrame) -> list[str]:
    """How much of the plateau's spread its own statistical error (plateau_err) explains.

    In ln plateau (the errors are close to proportional to the plateau): the weighted mean
    and chi2 of the scatter about it, for all packings and for each phi_i (each gas); the
    fraction at <= 1.15 that the errors alone would give about each mean; the number of
    packings above 1.15 by more than twice their own error.
    """
    p, e = pk.plateau.to_numpy(), pk.plateau_err.to_numpy()
    m, m_err, chi2, dof, expected = _log_mean(pk)
    out = [
        f"Statistical errors (`plateau_err`, jackknife over spatial blocks): median "
        f"{np.median(e):.2f}, {100 * np.median(e / p):.0f} % of the plateau (min "
        f"{100 * np.min(e / p):.0f} %, max {100 * np.max(e / p):.0f} %). "
        f"{int(np.sum(p - PLATEAU_MAX > 2 * e))} of {len(p)} packings lie above 1.15 by more "
        f"than twice their own error. In ln plateau, one mean for all: {m:.3f} +- "
        f"{m_err:.3f}, chi2/dof = {chi2:.1f}/{dof} = {chi2 / dof:.2f} "
        f"(p = {chi2_dist.sf(chi2, dof):.2g}). One mean per phi_i (per gas):",
        "",
        "| phi_i | packings | plateau (weighted geometric mean) | chi2/dof about it | p "
        "| at <= 1.15 from the errors alone | measured |",
        "|---|---|---|---|---|---|---|",
    ]
    tot, tot_dof = 0.0, 0
    for phi_i, g in pk.groupby("phi_i"):
        m, m_err, chi2, dof, expected = _log_mean(g)
        tot, tot_dof = tot + chi2, tot_dof + dof
        out.append(
            f"| {phi_i:g} | {len(g)} | {m:.3f} +- {m_err:.3f} | {chi2 / dof:.2f} "
            f"| {chi2_dist.sf(chi2, dof):.2g} | {100 * expected:.0f} % "
            f"| {100 * np.mean(g.plateau <= PLATEAU_MAX):.0f} % |"
        )
    out += [
        "",
        f"Within the phi_i groups: chi2/dof = {tot:.1f}/{tot_dof} = {tot / tot_dof:.2f} "
        f"(p = {chi2_dist.sf(tot, tot_dof):.2g}).",
        "",
    ]
    return out


def mu0_section(pk: pd.DataFrame, summary: list) -> list[str]:
    g = pk[pk.mu == 0].sort_values(["phi_i", "Gamma", "seed"])
    out = [
        "## 3. mu = 0: phi in [0.634, 0.642] and Z in [5.9, 6.1] for every Gamma and phi_i",
        "",
        "| Gamma | phi_i | seed | phi | Z | Q6 | S_kmin | phi in range | Z in range |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    in_phi, in_z = g.phi.between(*MU0_PHI), g.Z.between(*MU0_Z)
    for i, r in g.iterrows():
        out.append(
            f"| {r.Gamma:g} | {r.phi_i:g} | {r.seed} | {r.phi:.4f} | {r.Z:.3f} | {r.Q6:.3f} "
            f"| {r.S_kmin:.4f} | {'yes' if in_phi[i] else 'no'} | {'yes' if in_z[i] else 'no'} |"
        )
    ok_phi, ok_z = bool(in_phi.all()), bool(in_z.all())
    out += ["", f"Met: phi {_yes(ok_phi)}, Z {_yes(ok_z)} ({len(g)} packings).", ""]
    for name, col, ok, inside in (("phi", g.phi, ok_phi, in_phi), ("Z", g.Z, ok_z, in_z)):
        lo, hi = MU0_PHI if name == "phi" else MU0_Z
        summary.append(
            (
                f"mu = 0: {name} in [{lo:g}, {hi:g}] for every Gamma and phi_i",
                f"{int(inside.sum())} of {len(g)} ({col.min():.{4 if name == 'phi' else 3}f}-"
                f"{col.max():.{4 if name == 'phi' else 3}f})",
                ok,
            )
        )
    return out


def rlp_section(rlp: pd.DataFrame, comparison: pd.DataFrame, summary: list) -> list[str]:
    """rlp.csv, and the workflow's own comparison of phi_RLP with the paper's
    (paper_comparison.csv, analysis.comparison: the paper's value and error live there)."""
    out = [
        "## 4. phi_RLP(Gamma -> 0), rlp.csv, against the paper's value at mu = inf",
        "",
        "| mu | Z | phi_RLP | stat | sys | packings | Gamma_min | method |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for _, r in rlp.iterrows():
        out.append(
            f"| {mu_label(r.mu)} | {r.Z:.3f} | {r.phi_rlp:.4f} | {r.phi_rlp_err:.4f} "
            f"| {r.phi_rlp_sys:.4f} | {r.n_packings} | {r.Gamma_min:g} | {r.method} |"
        )
    row = comparison[comparison.quantity.str.startswith("phi_RLP")].iloc[0]
    out += [
        "",
        f"paper_comparison.csv, {row.quantity}: ours {row.ours:.4f} +- {row.ours_err:.4f} "
        f"(sys {row.ours_sys:.4f}) against the paper's {row.paper:g} +- {row.paper_err:g}: "
        f"{row.deviation:+.4f}, {row.deviation_sigma:.1f} sigma; agrees: {row.agrees}. "
        f"{row.note}.",
        "",
    ]
    summary.append(
        (
            f"phi_RLP(Gamma -> 0) at mu = inf against the paper's {row.paper:g}",
            f"{row.ours:.4f} +- {row.ours_err:.4f} (stat) +- {row.ours_sys:.4f} (sys): "
            f"{row.deviation:+.4f}, {row.deviation_sigma:.1f} sigma",
            bool(row.agrees),
        )
    )
    return out


def span_section(
    pk: pd.DataFrame, rlp: pd.DataFrame, eos: pd.DataFrame, summary: list
) -> list[str]:
    out = [
        "## 5. Every frictional Z line spans >= 80 % of [phi_RLP(Z), 0.634] with packings",
        "",
        "phi_RLP(Z) is rlp.csv's extrapolation; the span is the part of [phi_RLP, 0.634] "
        "between the line's loosest and densest measured packing. X at the line's loosest "
        "phi is read from equation_of_state.csv.",
        "",
        "| mu | Z | phi_RLP | loosest phi | densest phi | span | X at loosest phi | met |",
        "|---|---|---|---|---|---|---|---|",
    ]
    all_ok, spans = True, []
    for mu, g in pk[pk.mu > 0].groupby("mu"):
        r = rlp[rlp.mu == mu]
        if not len(r):
            out.append(f"| {mu_label(mu)} | | no rlp fit | | | | | no |")
            spans.append(f"{mu_label(mu)}: no rlp fit")
            all_ok = False
            continue
        phi_rlp = float(r.phi_rlp.iloc[0])
        lo, hi = g.phi.min(), g.phi.max()
        if not np.isfinite(phi_rlp):
            out.append(
                f"| {mu_label(mu)} | {r.Z.iloc[0]:.3f} | no rlp fit | {lo:.4f} | {hi:.4f} "
                "| | | no |"
            )
            spans.append(f"{mu_label(mu)}: no rlp fit")
            all_ok = False
            continue
        covered = max(0.0, min(hi, PHI_RCP_LINE_END) - max(lo, phi_rlp))
        span = covered / (PHI_RCP_LINE_END - phi_rlp)
        line = eos[eos.mu == mu].sort_values("phi")
        x_lo = float(line.X.iloc[0]) if len(line) else float("nan")
        ok = span >= SPAN_MIN and np.isinf(x_lo)
        all_ok &= ok
        spans.append(f"{mu_label(mu)}: {100 * span:.0f} %{'' if np.isinf(x_lo) else ' (X finite)'}")
        out.append(
            f"| {mu_label(mu)} | {r.Z.iloc[0]:.3f} | {phi_rlp:.4f} | {lo:.4f} | {hi:.4f} "
            f"| {100 * span:.0f} % | {x_lo:g} at {line.phi.iloc[0]:.4f} | {'yes' if ok else 'no'} |"
        )
    out += ["", f"Met: {_yes(all_ok)}.", ""]
    summary.append(
        (
            "every frictional Z line spans >= 80 % of [phi_RLP, 0.634], X -> inf at its RLP end",
            ", ".join(spans),
            all_ok,
        )
    )
    return out


def collapse_section(collapse: dict, summary: list) -> list[str]:
    """The collapse test of rule equation_of_state (analysis.eos.collapse_test), as recorded
    in its provenance and written on fig1b."""
    c = collapse
    out = [
        "## 6. Fig. 1b: do the fluctuation densities collapse onto one curve?",
        "",
        f"{c['n_packings']} packings with a fluctuation density (as they enter Eq. 1), "
        f"{c['n_lines']} Z lines, ln sigma2 = polynomial of degree {c['degree']} in phi "
        "(the workflow's sigma2 fit; `sigma2_collapse` of equation_of_state.csv.provenance.json).",
        "",
        "| model | chi2 | dof | chi2/dof |",
        "|---|---|---|---|",
        f"| one curve for all Z (collapse) | {c['chi2_collapse']:.1f} | {c['dof_collapse']} "
        f"| {c['chi2_dof_collapse']:.2f} |",
        f"| one curve per Z line | {c['chi2_per_line']:.1f} | {c['dof_per_line']} "
        f"| {c['chi2_dof_per_line']:.2f} |",
        "",
        f"Separate lines improve chi2 by {c['delta_chi2']:.1f} for {c['delta_dof']} more "
        f"parameters: p = {c['p_value']:.2g} that one curve is enough with the errors as "
        f"given; the per-line fits have chi2/dof = S^2 = {c['scale2']:.2f}, and with the "
        f"errors scaled by S, p = {c['p_value_scaled']:.2g}. Verdict at the {c['alpha']:g} "
        f"level (analysis.eos.collapse_test): **{c['verdict']}**.",
        "",
        "| mu | packings | mean residual of ln sigma2 from the one curve | its error |",
        "|---|---|---|---|",
    ]
    summary.append(
        (
            "Fig. 1b: the fluctuation densities collapse onto one curve",
            f"chi2/dof {c['chi2_dof_collapse']:.2f} (one curve) against "
            f"{c['chi2_dof_per_line']:.2f} (per line); p = {c['p_value']:.2g} as given, "
            f"{c['p_value_scaled']:.2g} scaled; {c['verdict']}",
            c["collapses"],
        )
    )
    for r in c["lines"]:
        out.append(
            f"| {mu_label(float(r['mu']))} | {r['n']} | {r['mean_residual']:+.3f} "
            f"| {r['mean_residual_err']:.3f} |"
        )
    out.append("")
    return out


def render(tables, name: str) -> str:
    """The physics page (markdown) of the campaign ``name`` from its ``tables`` folder."""
    tables = Path(tables)
    pk = read_table(tables, "packings.csv")
    rlp = read_table(tables, "rlp.csv")
    eos = read_table(tables, "equation_of_state.csv")
    comparison = read_table(tables, "paper_comparison.csv")
    prov = read_json(tables / "equation_of_state.csv.provenance.json")
    lines = [
        f"# Physics of the campaign {name}",
        "",
        f"Generated by rule `study_physics` (`analysis/studies/physics.py`) from {len(pk)} "
        f"packings of N = {', '.join(str(n) for n in sorted(pk.N.unique()))}.",
        "",
    ]
    summary: list = []  # (criterion, measured, met: True, False or None = undecided)
    body = gas_section(pk, summary)
    body += plateau_section(pk, summary)
    body += mu0_section(pk, summary)
    body += rlp_section(rlp, comparison, summary)
    body += span_section(pk, rlp, eos, summary)
    body += collapse_section(prov["sigma2_collapse"], summary)
    lines += ["## Summary", "", "| criterion | measured | met |", "|---|---|---|"]
    met = {True: "yes", False: "no", None: "undecided"}
    lines += [f"| {c} | {m} | {met[ok if ok is None else bool(ok)]} |" for c, m, ok in summary]
    lines += [""] + body
    return "\n".join(lines)


def study_physics(tables, name: str, output) -> None:
    """Write the physics page of campaign ``name`` (its ``tables`` folder) to ``output``."""
    write_markdown(render(tables, name), output)
