"""Cost of a campaign from its Snakemake `benchmark:` files.

Rule study_cost (docs/paper_scale/cost.md). Reads ``<results>/benchmarks/<rule>/<sp>.tsv``
(Snakemake's benchmark records: wall ``s`` and ``cpu_time``, seconds) of the rules that have
them (packing, fluctuations, shannon) and the state point of each from its id
(``mu.._Gamma.._phii.._N.._seed..``), and writes

1. per rule, N and Gamma: packings, median / min / max wall time, total wall and CPU time;
2. per rule: the totals;
3. the analysis against the simulation of each packing (``analysis_share``): the CPU time
   of its analysis rules (``ANALYSIS_RULES``) over that of its packing rule, per N and Gamma;
4. the share of the gas in the packings' LAMMPS time, from ``<results>/logs/packing/<sp>.log``
   (the loop times before the first checkpoint of stage compress, against all loop times),
   and what it would be if each distinct gas were made once. Two packings share a gas when
   their deck parameters agree except those that act only from the compression on
   (``COMPRESSION_KEYS``): friction and dissipation come on when compression starts, and
   the gas diagnostics of packings.csv (gas_S_kmin) are the same for every mu and Gamma at
   one phi_i, seed and timestep.

Wall times on a shared machine depend on its load (the ``mean_load`` column, in % of one
core, is printed as its median); compare CPU times between runs.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from analysis.campaign import gas_id, same_Gamma, state_points, timestep
from analysis.studies import write_markdown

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


# deck parameters that act only from the compression on (see the docstring, point 3)
COMPRESSION_KEYS = {
    "mu", "Gamma", "e_rest", "strain_step", "relax_steps", "relax_damp", "check_every",
    "check_strain", "checkpoint_every", "p_min", "p_max", "ke_tol", "f_tol", "max_refine",
    "max_steps",
}  # fmt: skip
LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on")
COMPRESS = re.compile(r"CHECKPOINT \d+ at step 0: stage compress")


def gas_times(results: Path) -> pd.DataFrame:
    """One row per packing with a log: sp, gas_s, lammps_s (LAMMPS loop seconds), gas_key."""
    rows = []
    for log in sorted(results.glob("logs/packing/*.log")):
        summary = results / "packing" / log.stem / "summary.json"
        text = log.read_text(errors="replace")
        start = COMPRESS.search(text)
        if start is None or not summary.is_file():
            continue
        deck = json.loads(summary.read_text())["params"]["deck"]
        loops = [(m.start(), float(m.group(1))) for m in LOOP.finditer(text)]
        rows.append(
            dict(
                sp=log.stem,
                gas_s=sum(s for at, s in loops if at < start.start()),
                lammps_s=sum(s for _, s in loops),
                gas_key=json.dumps({k: v for k, v in deck.items() if k not in COMPRESSION_KEYS}),
            )  # fmt: skip
        )
    return pd.DataFrame(rows)


def gas_share_table(gas: pd.DataFrame) -> pd.DataFrame:
    """Totals of ``gas_times`` rows, in hours: LAMMPS, gas, and gas made once per distinct gas."""
    once = gas.groupby("gas_key").gas_s.median().sum()
    return pd.DataFrame(
        [
            dict(
                packings=len(gas),
                distinct_gases=gas.gas_key.nunique(),
                lammps_h=gas.lammps_s.sum() / 3600,
                gas_h=gas.gas_s.sum() / 3600,
                gas_share=gas.gas_s.sum() / gas.lammps_s.sum(),
                gas_once_h=once / 3600,
                saving_h=(gas.gas_s.sum() - once) / 3600,
            )  # fmt: skip
        ]
    )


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


#: The per-packing analysis rules that have benchmark files (characterise and homogeneity,
#: seconds each, have none); the simulation is rule packing (its gas, shared, apart).
ANALYSIS_RULES = ("fluctuations", "shannon")


def analysis_share(bench: pd.DataFrame) -> pd.DataFrame:
    """Per N and Gamma: packings with a packing and every analysis benchmark, and the
    median and largest ratio of their analysis CPU time to their packing CPU time."""
    cpu = bench.pivot_table(index=["sp", "N", "Gamma"], columns="rule", values="cpu_s")
    need = ["packing", *ANALYSIS_RULES]
    if not set(need) <= set(cpu.columns):
        return pd.DataFrame()
    cpu = cpu.dropna(subset=need)
    ratio = cpu[list(ANALYSIS_RULES)].sum(axis=1) / cpu["packing"]
    return (
        ratio.rename("ratio")
        .reset_index()
        .groupby(["N", "Gamma"])
        .agg(
            packings=("ratio", "size"),
            analysis_share_median=("ratio", "median"),
            analysis_share_max=("ratio", "max"),
        )  # fmt: skip
        .reset_index()
    )


def render(results_dirs) -> str:
    """The cost tables (markdown) of the campaigns in ``results_dirs``."""
    dirs = [Path(p) for p in results_dirs]
    bench = pd.concat([read_benchmarks(p) for p in dirs], ignore_index=True)
    if bench.empty:
        raise FileNotFoundError(f"no benchmark files under {[str(p) for p in dirs]}/benchmarks/")
    per, tot = cost_tables(bench)
    out = [per.to_markdown(index=False, floatfmt=".3g"), "", tot.to_markdown(index=False,
           floatfmt=".3g")]  # fmt: skip
    share = analysis_share(bench)
    if not share.empty:
        out += ["", share.to_markdown(index=False, floatfmt=".3g")]
    gas = pd.concat([gas_times(p) for p in dirs], ignore_index=True)
    if not gas.empty:
        out += ["", gas_share_table(gas).to_markdown(index=False, floatfmt=".3g")]
    return "\n".join(out)


def study_cost(results_dirs, output) -> None:
    """Write the cost tables of the campaigns in ``results_dirs`` to ``output``."""
    write_markdown(render(results_dirs), output)


# --------------------------------------------------------------------------- estimate
@dataclass(frozen=True)
class UnitCosts:
    """Measured core-seconds per job, from which ``estimate_campaign`` projects a config.

    N : grains of the measurement. gas_s : one gas made at ``gas_dt`` (t0).
    packing_s : {Gamma: core-s of one packing after its gas}, made at ``packing_dt[Gamma]``
    (t0), averaged over the measured frictions. per_packing_s : {rule: core-s per packing}
    of the rules that run once per packing after it (jamming_point, shannon, fluctuations,
    characterise, homogeneity). source : where each number was measured.
    """

    N: int
    gas_s: float
    gas_dt: float
    packing_s: dict
    packing_dt: dict
    per_packing_s: dict
    source: str = ""


#: How a rule's cost grows with N at fixed settings: LAMMPS (gas, packing, jamming_point)
#: and the fluctuation stage grow linearly (measured: a packing at N = 5 x 10^4 costs 3-8
#: times, median 5.5, the one at 10^4; BENCHMARKS.md); the Shannon census draws a fixed m
#: clusters, O(log N) each, so it is taken as constant.
N_EXPONENT = {"gas": 1.0, "packing": 1.0, "jamming_point": 1.0, "fluctuations": 1.0}


def estimate_campaign(config: dict, units: UnitCosts) -> pd.DataFrame:
    """Core-hours of every rule of ``config``'s sweep, projected from measured unit costs.

    core_h(rule) = sum over its jobs of c(rule) (N / units.N)^a(rule) (dt_unit / dt)^b, with
    a from ``N_EXPONENT`` (0 where absent), b = 1 for the LAMMPS rules gas and packing (the
    MD steps of a protocol go as 1 / dt) and 0 otherwise. Gases are counted once per
    ``analysis.campaign.gas_id``; packings by Gamma (matched to a measured one by
    ``analysis.campaign.same_Gamma``), with dt from ``analysis.campaign.timestep``. A Gamma
    with no measured cost is an error (no extrapolation in the rate). Returns rows (rule,
    jobs, core_h), then a row ``total``.
    """

    def scale(rule, n):
        return (n / units.N) ** N_EXPONENT.get(rule, 0.0)

    points = state_points(config)
    proto = config["protocol"]
    gases = {gas_id(config, sp): sp["N"] for sp in points.values()}
    rows = {"gas": [units.gas_s * scale("gas", n) * units.gas_dt / proto["gas_timestep"]
                    for n in gases.values()]}  # fmt: skip
    rows["packing"] = []
    for sp in points.values():
        known = [g for g in units.packing_s if same_Gamma(g, sp["Gamma"])]
        if not known:
            raise ValueError(
                f"no measured packing cost at Gamma = {sp['Gamma']:g} (measured: "
                f"{sorted(units.packing_s)}); {units.source}"
            )
        g = known[0]
        dt = timestep(proto, sp["Gamma"], sp["mu"])
        rows["packing"].append(
            units.packing_s[g] * scale("packing", sp["N"]) * units.packing_dt[g] / dt
        )
    for rule, c in units.per_packing_s.items():
        rows[rule] = [c * scale(rule, sp["N"]) for sp in points.values()]
    out = pd.DataFrame(
        [{"rule": r, "jobs": len(v), "core_h": sum(v) / 3600} for r, v in rows.items()]
    )
    total = {"rule": "total", "jobs": int(out.jobs.sum()), "core_h": out.core_h.sum()}
    return pd.concat([out, pd.DataFrame([total])], ignore_index=True)
