"""Are the campaign's numbers stable against N? Two campaigns of one protocol, two N.

    python3 docs/paper_scale/n_stability.py RESULTS_LARGE RESULTS_SMALL > n_stability.md

Each RESULTS_* is a results_dir with tables/packings.csv and tables/rlp.csv (rules
packings_table and rlp), made with the same config but sweep.N (RESULTS_SMALL may sweep
a subset of the state points). A study beside the workflow, not a step. Per mu:

1. phi and Z of every state point (mu, Gamma, phi_i, seed) present at both N, and their
   differences; at the state point with several seeds, the seed mean and sd at each N;
2. the plateau and S_kmin at both N (S_kmin is S(k) at the box's smallest wave vectors, so
   it probes longer waves at larger N: a level S_kmin means no long-wave excess);
3. phi_RLP of rule rlp at both N, with its statistical and systematic (beta) errors, and
   the difference in statistical sigma (the systematic one, the fixed beta, is common to
   both N and cancels in the difference to first order).

The differences are shown next to the seed scatter, the scale a one-seed difference has to
be compared with.
"""

import sys
from pathlib import Path

import numpy as np
import pandas as pd
from physics import mu_label  # this folder's physics.py (sys.path[0] when run as a script)

KEYS = ["mu", "Gamma", "phi_i", "seed"]


def load(results: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    pk = pd.read_csv(results / "tables" / "packings.csv")
    rlp = pd.read_csv(results / "tables" / "rlp.csv")
    for df in (pk, rlp):
        df["mu"] = df.mu.astype(float)
    return pk, rlp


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


def main(large_dir: Path, small_dir: Path) -> None:
    (pk_l, rlp_l), (pk_s, rlp_s) = load(large_dir), load(small_dir)
    n_l, n_s = int(pk_l.N.iloc[0]), int(pk_s.N.iloc[0])
    lines = [
        f"# N-stability: {large_dir.name} (N = {n_l}) against {small_dir.name} (N = {n_s})",
        "",
        "Made by `python3 docs/paper_scale/n_stability.py RESULTS_LARGE RESULTS_SMALL` "
        "(see its docstring).",
        "",
    ]
    lines += pair_table(pk_l, pk_s) + seed_table(pk_l, pk_s) + rlp_table(rlp_l, rlp_s, n_l, n_s)
    print("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: python3 docs/paper_scale/n_stability.py RESULTS_LARGE RESULTS_SMALL")
    main(Path(sys.argv[1]), Path(sys.argv[2]))
