"""Cost of a campaign from its Snakemake `benchmark:` files (issue 12, item 8).

    python3 benchmarks/campaign_cost.py RESULTS_DIR [RESULTS_DIR ...]

Reads ``<results>/benchmarks/<rule>/<sp>.tsv`` (Snakemake's benchmark records: wall ``s``
and ``cpu_time``, seconds) of the rules that have them (packing, fluctuations, shannon) and
the state point of each from its id (``mu.._Gamma.._phii.._N.._seed..``), and prints

1. per rule, N and Gamma: packings, median / min / max wall time, total wall and CPU time;
2. per rule: the totals.

Wall times on a shared machine depend on its load (the ``mean_load`` column, in % of one
core, is printed as its median); compare CPU times between runs.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pandas as pd

SP = re.compile(
    r"mu(?P<mu>[^_]+)_Gamma(?P<Gamma>[^_]+)_phii(?P<phi_i>[^_]+)_N(?P<N>\d+)_seed(?P<seed>\d+)"
)


def read_benchmarks(results: Path) -> pd.DataFrame:
    """One row per (rule, packing): rule, sp, mu, Gamma, phi_i, N, seed, wall_s, cpu_s, load."""
    rows = []
    for tsv in sorted(results.glob("benchmarks/*/*.tsv")):
        m = SP.fullmatch(tsv.stem)
        if m is None:
            continue
        b = pd.read_csv(tsv, sep="\t").iloc[-1]
        rows.append(
            dict(
                rule=tsv.parent.name,
                sp=tsv.stem,
                mu=float(m["mu"]),
                Gamma=float(m["Gamma"]),
                phi_i=float(m["phi_i"]),
                N=int(m["N"]),
                seed=int(m["seed"]),
                wall_s=float(b["s"]),
                cpu_s=float(b["cpu_time"]),
                load=float(b["mean_load"]),
            )  # fmt: skip
        )
    return pd.DataFrame(rows)


def cost_tables(bench: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(per rule, N and Gamma; per rule) summaries of ``read_benchmarks`` rows."""
    per = (
        bench.groupby(["rule", "N", "Gamma"])
        .agg(
            packings=("sp", "size"),
            wall_median_s=("wall_s", "median"),
            wall_min_s=("wall_s", "min"),
            wall_max_s=("wall_s", "max"),
            wall_total_h=("wall_s", lambda x: x.sum() / 3600),
            cpu_total_h=("cpu_s", lambda x: x.sum() / 3600),
            load_median=("load", "median"),
        )  # fmt: skip
        .reset_index()
    )
    tot = (
        bench.groupby("rule")
        .agg(
            jobs=("sp", "size"),
            wall_total_h=("wall_s", lambda x: x.sum() / 3600),
            cpu_total_h=("cpu_s", lambda x: x.sum() / 3600),
        )  # fmt: skip
        .reset_index()
    )
    return per, tot


def main() -> None:
    bench = pd.concat([read_benchmarks(Path(p)) for p in sys.argv[1:]], ignore_index=True)
    if bench.empty:
        sys.exit(f"no benchmark files under {sys.argv[1:]}/benchmarks/<rule>/")
    per, tot = cost_tables(bench)
    print(per.to_markdown(index=False, floatfmt=".3g"))
    print()
    print(tot.to_markdown(index=False, floatfmt=".3g"))


if __name__ == "__main__":
    main()
