"""Are the campaign's numbers stable against N? Two campaigns of one protocol, two N.

Rule study_n_stability (docs/paper_scale/n_stability.md). Each of the two campaigns is a
tables folder with packings.csv, rlp.csv and fluctuation_density.csv (rules packings_table,
rlp and fluctuation_tables), made with the same config but sweep.N (either may sweep a
subset of the state points); one of them (the reference; the large N where both do) also has
s_rcp.json and equation_of_state.csv's provenance. Per mu:

1. phi and Z of every state point (mu, Gamma, phi_i, seed) present at both N, and their
   differences; at the state point with several seeds, the seed mean and sd at each N;
2. the plateau and S_kmin at both N (S_kmin is S(k) at the box's smallest wave vectors, so
   it probes longer waves at larger N: a level S_kmin means no long-wave excess);
3. phi_RLP of rule rlp at both N, with its statistical and systematic (beta) errors, and
   the difference in statistical sigma (the systematic one, the fixed beta, is common to
   both N and cancels in the difference to first order).

4. the fluctuation density sigma2 (Fig. 1b) of every state point at both N, with its
   jackknife error, and the pull (large minus small over the errors combined);
5. X(phi) and s(phi) (Eqs. 1 and 2) from the state points the two campaigns share, at
   each N: the workflow's equation of state (``analysis.equation_of_state``) with the reference
   campaign's equation_of_state config (its provenance) and its s(phi_RCP) at both N (the
   Shannon stage was not run at the small N, so s is compared up to that common constant),
   at three phi inside both lines' ranges;
6. where both have tables/shannon_entropy.csv (rule shannon_tables): the
   Shannon entropy s of every state point at both N, and s(phi_RCP) from the mu = 0 state
   points the two share, by ``analysis.eos.s_rcp_estimate`` (rule s_rcp's estimator).

The differences are shown next to the seed scatter, the scale a one-seed difference has to
be compared with.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from analysis.eos import s_rcp_estimate
from analysis.io import read_json
from analysis.studies import (
    equation_of_state_frame,
    measured_line,
    mu_label,
    read_table,
    write_markdown,
)

KEYS = ["mu", "Gamma", "phi_i", "seed"]


def load(tables: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    return read_table(tables, "packings.csv"), read_table(tables, "rlp.csv")


def pair_table(large: pd.DataFrame, small: pd.DataFrame) -> list[str]:
    n_l, n_s = int(large.N.iloc[0]), int(small.N.iloc[0])
    both = large.merge(small, on=KEYS, suffixes=("_l", "_s"), validate="one_to_one")
    out = [
        f"## 1. State points at both N (N = {n_l} and {n_s}): {len(both)}",
        "",
        f"| mu | Gamma | phi_i | seed | phi {n_l} | phi {n_s} | d phi | Z {n_l} | Z {n_s} | d Z "
        f"| plateau {n_l} | plateau {n_s} | S_kmin {n_l} | S_kmin {n_s} |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in both.sort_values(KEYS).itertuples():
        out.append(
            f"| {mu_label(r.mu)} | {r.Gamma:g} | {r.phi_i:g} | {r.seed} "
            f"| {r.phi_l:.4f} | {r.phi_s:.4f} | {r.phi_l - r.phi_s:+.4f} "
            f"| {r.Z_l:.3f} | {r.Z_s:.3f} | {r.Z_l - r.Z_s:+.3f} "
            f"| {r.plateau_l:.2f} | {r.plateau_s:.2f} | {r.S_kmin_l:.4f} | {r.S_kmin_s:.4f} |"
        )
    d_phi, d_z = both.phi_l - both.phi_s, both.Z_l - both.Z_s
    out += [
        "",
        f"Over the {len(both)}: d phi (N = {n_l} minus {n_s}) mean {d_phi.mean():+.4f}, "
        f"sd {d_phi.std(ddof=1):.4f}, range {d_phi.min():+.4f} to {d_phi.max():+.4f}; "
        f"d Z mean {d_z.mean():+.3f}, sd {d_z.std(ddof=1):.3f}. "
        f"Plateau <= 1.15: {int((both.plateau_l <= 1.15).sum())} of {len(both)} at "
        f"N = {n_l}, {int((both.plateau_s <= 1.15).sum())} at N = {n_s}.",
        "",
    ]
    return out


def seed_table(large: pd.DataFrame, small: pd.DataFrame) -> list[str]:
    out = [
        "## 2. Seed scatter (state points with several seeds at both N)",
        "",
        "| mu | Gamma | phi_i | N | seeds | phi mean | phi sd | Z mean | Z sd | plateau mean |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for df in (large, small):
        for (mu, gamma, phi_i), s in df.groupby(["mu", "Gamma", "phi_i"]):
            if len(s) < 2:
                continue
            out.append(
                f"| {mu_label(mu)} | {gamma:g} | {phi_i:g} | {int(s.N.iloc[0])} | {len(s)} "
                f"| {s.phi.mean():.4f} | {s.phi.std(ddof=1):.4f} | {s.Z.mean():.3f} "
                f"| {s.Z.std(ddof=1):.3f} | {s.plateau.mean():.2f} |"
            )
    return out + [""]


def rlp_table(rlp_l: pd.DataFrame, rlp_s: pd.DataFrame, n_l: int, n_s: int) -> list[str]:
    both = rlp_l.merge(rlp_s, on="mu", suffixes=("_l", "_s"))
    out = [
        "## 3. phi_RLP (rule rlp) at both N",
        "",
        f"| mu | phi_RLP {n_l} (stat, sys) | packings | phi_RLP {n_s} (stat, sys) | packings "
        "| difference | in stat sigma |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in both.sort_values("mu").itertuples():
        diff = r.phi_rlp_l - r.phi_rlp_s
        sig = np.hypot(r.phi_rlp_err_l, r.phi_rlp_err_s)
        out.append(
            f"| {mu_label(r.mu)} "
            f"| {r.phi_rlp_l:.4f} ({r.phi_rlp_err_l:.4f}, {r.phi_rlp_sys_l:.4f}) "
            f"| {r.n_packings_l} "
            f"| {r.phi_rlp_s:.4f} ({r.phi_rlp_err_s:.4f}, {r.phi_rlp_sys_s:.4f}) "
            f"| {r.n_packings_s} | {diff:+.4f} | {diff / sig:+.1f} |"
        )
    return out + [""]


def sigma2_table(fd_l: pd.DataFrame, fd_s: pd.DataFrame, n_l: int, n_s: int) -> list[str]:
    both = fd_l.merge(fd_s, on=KEYS, suffixes=("_l", "_s"), validate="one_to_one")
    pull = (both.sigma2_l - both.sigma2_s) / np.hypot(both.sigma2_err_l, both.sigma2_err_s)
    out = [
        f"## 4. Fluctuation density sigma2 at both N: {len(both)} state points",
        "",
        f"| mu | Gamma | phi_i | seed | sigma2 {n_l} | sigma2 {n_s} | ratio | pull "
        f"| plateau {n_l} | plateau {n_s} |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    both["pull"] = pull
    for r in both.sort_values(KEYS).itertuples():
        z = r.pull
        out.append(
            f"| {mu_label(r.mu)} | {r.Gamma:g} | {r.phi_i:g} | {r.seed} "
            f"| {r.sigma2_l:.5f} +- {r.sigma2_err_l:.5f} "
            f"| {r.sigma2_s:.5f} +- {r.sigma2_err_s:.5f} "
            f"| {r.sigma2_l / r.sigma2_s:.2f} | {z:+.1f} | {r.plateau_l:.2f} | {r.plateau_s:.2f} |"
        )
    ratio = both.sigma2_l / both.sigma2_s
    out += [
        "",
        f"Pulls: mean {pull.mean():+.2f}, sd {pull.std(ddof=1):.2f}, chi2/dof "
        f"{float((pull**2).mean()):.2f} on {len(pull)} (1 if sigma2 does not depend on N and "
        f"the errors are right); |pull| > 2 at {int((pull.abs() > 2).sum())}. Ratio "
        f"sigma2({n_l}) / sigma2({n_s}): median {ratio.median():.2f}, range "
        f"{ratio.min():.2f}-{ratio.max():.2f}.",
        "",
    ]
    return out


def eos_table(fd_l, fd_s, record, cfg, n_l, n_s, phi_rcp) -> list[str]:
    shared_l, shared_s = fd_l.merge(fd_s[KEYS], on=KEYS), fd_s.merge(fd_l[KEYS], on=KEYS)
    note = ""
    if cfg["phi_rcp_source"] == "mu0" and not (shared_l.mu == 0).any():
        # No mu = 0 packing among the shared ones: the reference campaign's phi_RCP, at both N.
        cfg = {**cfg, "phi_rcp_source": "value", "phi_rcp": phi_rcp}
        note = (f" No mu = 0 state point is shared, so phi_RCP is the reference campaign's, "
                f"{phi_rcp:.4f}, at both N (X does not depend on it).")  # fmt: skip
    eos_l, eos_s = (equation_of_state_frame(f, record, None, **cfg)[0]
                    for f in (shared_l, shared_s))  # fmt: skip
    out = [
        f"## 5. X and s from the {len(shared_l)} shared state points at both N",
        "",
        f"equation_of_state config of the reference campaign: `{cfg}`; s(phi_RCP) = "
        f"{record['value']:.3f} at both N. Errors: statistical (bootstrap) and systematic "
        "(`X_sys`, `s_sys` of the table; the errors of s(phi_RCP), common to both N, are "
        "taken out of s's); the difference in units of the two statistical errors "
        f"combined, then of all four.{note}",
        "",
        f"| mu | phi_RLP {n_l} | phi_RLP {n_s} | phi | X {n_l} | X {n_s} | d X / err "
        f"| d X / (err + sys) | s {n_l} | s {n_s} | d s / err | d s / (err + sys) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    pulls, pulls_sys = [], []
    for mu in sorted(set(eos_l.mu) & set(eos_s.mu)):
        a, b = measured_line(eos_l, mu), measured_line(eos_s, mu)
        lo, hi = max(a.phi.min(), b.phi.min()), min(a.phi.max(), b.phi.max())
        if not lo < hi:
            out.append(f"| {mu_label(mu)} | no common range | | | | | | |")
            continue
        cols = ("X", "X_err", "X_sys", "s", "s_err", "s_sys")
        for phi in lo + (hi - lo) * np.array([0.25, 0.5, 0.75]):
            va = {k: np.interp(phi, a.phi, a[k]) for k in cols}
            vb = {k: np.interp(phi, b.phi, b[k]) for k in cols}
            # s(phi_RCP)'s errors are common to both N: they cancel in d s.
            for v in (va, vb):
                v["s_err"] = np.sqrt(max(v["s_err"] ** 2 - record["stat_err"] ** 2, 0.0))
                v["s_sys"] = np.sqrt(max(v["s_sys"] ** 2 - record["sys_err"] ** 2, 0.0))
            z = {}
            for q in ("X", "s"):
                d = va[q] - vb[q]
                with np.errstate(divide="ignore"):  # mu = 0's s error: 0 without s(phi_RCP)'s
                    z[q] = d / np.hypot(va[f"{q}_err"], vb[f"{q}_err"])
                z[q + "sys"] = d / np.sqrt(sum(v[f"{q}_{e}"] ** 2 for v in (va, vb)
                                               for e in ("err", "sys")))  # fmt: skip
            if mu > 0:  # the mu = 0 line: below
                pulls += [z["X"], z["s"]]
                pulls_sys += [z["Xsys"], z["ssys"]]
            out.append(
                f"| {mu_label(mu)} | {a.phi_rlp.iloc[0]:.4f} | {b.phi_rlp.iloc[0]:.4f} "
                f"| {phi:.4f} | {va['X']:.3g} +- {va['X_err']:.2g} (sys {va['X_sys']:.2g}) "
                f"| {vb['X']:.3g} +- {vb['X_err']:.2g} (sys {vb['X_sys']:.2g}) "
                f"| {z['X']:+.1f} | {z['Xsys']:+.1f} "
                f"| {va['s']:.3f} +- {va['s_err']:.3f} | {vb['s']:.3f} +- {vb['s_err']:.3f} "
                f"| {z['s']:+.1f} | {z['ssys']:+.1f} |"
            )
    pulls, pulls_sys = np.abs(pulls), np.abs(pulls_sys)
    out += [
        "",
        f"Over the {len(pulls) // 2} phi of the frictional lines: |d| / err median "
        f"{np.median(pulls):.1f}, max {pulls.max():.1f}; |d| / (err + sys) median "
        f"{np.median(pulls_sys):.1f}, max {pulls_sys.max():.1f} (errors added in quadrature; "
        "the three phi of a line share their packings, so they are not independent). The "
        "mu = 0 line spans only its packings' phi, from its lowest to phi_RCP (the mean): "
        "there s is s(phi_RCP) to within 0.003 at both N, and its error without that of "
        "s(phi_RCP) is below 0.0005, so its pulls in s measure nothing.",
        "",
    ]
    return out


def shannon_table(sh_l: pd.DataFrame, sh_s: pd.DataFrame, n_l: int, n_s: int) -> list[str]:
    both = sh_l.merge(sh_s, on=KEYS, suffixes=("_l", "_s"), validate="one_to_one")
    both["pull"] = (both.s_l - both.s_s) / np.hypot(both.s_err_l, both.s_err_s)
    out = [
        f"## 6. Shannon entropy s at both N: {len(both)} state points",
        "",
        f"| mu | Gamma | phi_i | seed | s {n_l} | s {n_s} | d s | pull | s_sys {n_l} "
        f"| s_sys {n_s} |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in both.sort_values(KEYS).itertuples():
        out.append(
            f"| {mu_label(r.mu)} | {r.Gamma:g} | {r.phi_i:g} | {r.seed} "
            f"| {r.s_l:.3f} +- {r.s_err_l:.3f} | {r.s_s:.3f} +- {r.s_err_s:.3f} "
            f"| {r.s_l - r.s_s:+.3f} | {r.pull:+.1f} | {r.s_sys_l:.3f} | {r.s_sys_s:.3f} |"
        )
    d = both.s_l - both.s_s
    out += [
        "",
        f"d s (N = {n_l} minus {n_s}): mean {d.mean():+.3f}, sd {d.std(ddof=1):.3f}; pulls "
        f"(statistical errors) mean {both.pull.mean():+.2f}, chi2/dof "
        f"{float((both.pull**2).mean()):.2f} on {len(both)}.",
        "",
    ]
    mu0 = both[both.mu == 0]
    rows = []
    for tag, n in (("l", n_l), ("s", n_s)):
        v, stat, sys = s_rcp_estimate(mu0[f"s_{tag}"], mu0[f"s_err_{tag}"], mu0[f"s_sys_{tag}"])
        rows.append((n, v, stat, sys))
    (_, v_l, e_l, y_l), (_, v_s, e_s, y_s) = rows
    out += [
        f"s(phi_RCP) from the {len(mu0)} shared mu = 0 state points (rule s_rcp's estimator): "
        f"{v_l:.3f} +- {e_l:.3f} (stat) +- {y_l:.3f} (sys) at N = {n_l}, {v_s:.3f} +- "
        f"{e_s:.3f} +- {y_s:.3f} at N = {n_s}; difference {v_l - v_s:+.3f}, "
        f"{(v_l - v_s) / np.hypot(e_l, e_s):+.1f} statistical sigma (the systematic error, "
        "the face cut and growth rule, is common to both N).",
        "",
    ]
    return out


def render(large, small, names=None) -> str:
    """The N-stability page of two campaigns' tables folders ``large`` and ``small``; names:
    the two campaigns' names (default: the folders' parents)."""
    large_dir, small_dir = Path(large), Path(small)
    name_l, name_s = names or (large_dir.parent.name, small_dir.parent.name)
    (pk_l, rlp_l), (pk_s, rlp_s) = load(large_dir), load(small_dir)
    n_l, n_s = int(pk_l.N.iloc[0]), int(pk_s.N.iloc[0])
    lines = [
        f"# N-stability: {name_l} (N = {n_l}) against {name_s} (N = {n_s})",
        "",
        "Made by rule `study_n_stability` (`analysis/studies/n_stability.py`, see its docstring).",
        "",
    ]
    lines += pair_table(pk_l, pk_s) + seed_table(pk_l, pk_s) + rlp_table(rlp_l, rlp_s, n_l, n_s)
    fd_l, fd_s = (read_table(d, "fluctuation_density.csv") for d in (large_dir, small_dir))
    lines += sigma2_table(fd_l, fd_s, n_l, n_s)
    # The reference campaign (the one that went through rule equation_of_state) gives
    # s(phi_RCP), phi_RCP and the equation_of_state config for both N.
    ref = next((d for d in (large_dir, small_dir) if (d / "s_rcp.json").is_file()), None)
    if ref is None:
        raise FileNotFoundError(f"neither {large_dir} nor {small_dir} has s_rcp.json")
    record = read_json(ref / "s_rcp.json")
    prov = read_json(ref / "equation_of_state.csv.provenance.json")
    lines += eos_table(fd_l, fd_s, record, prov["config"], n_l, n_s, prov["phi_rcp"]["value"])
    if all((d / "shannon_entropy.csv").is_file() for d in (large_dir, small_dir)):
        sh_l, sh_s = (read_table(d, "shannon_entropy.csv") for d in (large_dir, small_dir))
        lines += shannon_table(sh_l, sh_s, n_l, n_s)
    return "\n".join(lines)


def study_n_stability(large, small, output, names=None):
    """Write the N-stability page of the tables folders ``large`` and ``small`` to ``output``."""
    write_markdown(render(large, small, names), output)
