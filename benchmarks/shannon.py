"""Benchmark of the Shannon cluster-class census (analysis.shannon), one core.

    taskset -c 1 python benchmarks/shannon.py                 # synthetic, N ~ 10^4, m = 10^6
    taskset -c 1 python benchmarks/shannon.py PACKING_FOLDER  # and one real packing
    python benchmarks/shannon.py --convergence PACKING OUT.csv M_MAX N_MAX M_READINGS M_BIG
        # the convergence study of docs/shannon_convergence.md (rows of its csv)
    python benchmarks/shannon.py --intensivity OUT.csv [PACKING ...]
        # H(n), dH(n), s of each cluster rule against N (docs/shannon.md)
    python benchmarks/shannon.py --compare PACKING [OLD_COMMIT [REPEATS]]
        # the whole `shannon` step, old code against this tree (BENCHMARKS.md)

Targets: >= 2e5 classified clusters per second on one core, and one N = 10^4
packing through every n (1..12, m = 10^6 random points, the primary reading) in <= 60 s.
A "classified cluster" is one (draw, n) pair: m draws give m clusters at every n.

Network: the Voronoi network (analysis.voronoi) of an FCC lattice with 0.3 a Gaussian
jitter (mean degree ~15, packing-like disorder), or of the given packing. Timed: the census
of the random_point rule (KD-tree query, adjacency bitmasks, set dedup, colour refinement,
nauty for the rest) and the estimators; not timed: the Voronoi network. CPU time of the
process (``time.process_time``) and wall time are both printed: the development machine is
shared, so wall time is an upper bound.
"""

from __future__ import annotations

import resource
import sys
import time

import numpy as np

from analysis import shannon as sh
from analysis.campaign import validate_config
from analysis.packing import Packing
from analysis.shannon import estimator_options, growth_options
from analysis.studies.shannon_intensivity import jittered_fcc, study_shannon_intensivity
from analysis.voronoi import voronoi_network

#: The schema defaults of the shannon section: growth and estimator options.
SH = validate_config({})["shannon"]
GROW = growth_options(SH)
EST = estimator_options(SH)

N_MAX = 12
M = 1_000_000


def run_case(name: str, packing: Packing, m: int = M) -> None:
    pairs, _ = voronoi_network(packing, min_face_area=0.0)
    rng = np.random.default_rng(2024)
    c0, w0 = time.process_time(), time.perf_counter()
    census = sh.census_random_point(
        pairs, packing.positions, packing.box_length, range(1, N_MAX + 1), m, rng, **GROW
    )
    res = sh.entropy_from_census(census, **{**EST, "s_estimator": "fixed", "s_n": 10})
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    print(f"\n## {name}: N = {packing.N}, mean degree {2 * len(pairs) / packing.N:.2f}, m = {m}")
    print("| n | classes | distinct clusters m_eff | coverage | H | dH |")
    print("|---|---|---|---|---|---|")
    for k in range(len(res.n)):
        print(
            f"| {res.n[k]} | {res.classes[k]} | {res.m_eff[k]} | {res.coverage[k]:.3f} | "
            f"{res.H[k]:.3f} | {res.dH[k]:.3f} |"
        )
    clusters = m * N_MAX
    print(
        f"every n = 1..{N_MAX}: CPU {cpu:.1f} s, wall {wall:.1f} s -> "
        f"{clusters / cpu:.3g} classified clusters/s (CPU), {clusters / wall:.3g} (wall); "
        f"s = dH(10) = {res.s:.3f} +- {res.s_err:.3f}"
    )


def convergence(folder, out_csv, m_max: int, n_max: int, m_readings: int, m_big: int) -> None:
    """The convergence study of one packing (rule study_shannon_convergence,
    ``analysis.studies.shannon_convergence``), for a packing outside a campaign config."""
    from analysis.studies.shannon_convergence import study_shannon_convergence

    item = dict(folder=str(folder), m_max=m_max, n_max=n_max, m_readings=m_readings,
                m_big=m_big)  # fmt: skip
    study_shannon_convergence([item], SH, out_csv)


#: The step run in a child process (its CPU time is the child's): one packing, the given
#: code tree on sys.path, the config's shannon section (schema defaults of that tree plus
#: the overrides in argv[4], JSON); prints the primary reading's s, s_err and CPU time.
_CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, sys.argv[1])
from analysis.campaign import validate_config
from analysis.steps.shannon import shannon
folder, out = sys.argv[2], sys.argv[3]
cfg = validate_config({"shannon": json.loads(sys.argv[4])})["shannon"]
import pandas as pd
c0 = time.process_time()
shannon(dump=f"{folder}/final.dump", contacts=f"{folder}/contacts.dump",
        summary=sys.argv[5], H=f"{out}/H.csv", entropy=f"{out}/e.csv", config=cfg)
cpu = time.process_time() - c0
e = pd.read_csv(f"{out}/e.csv")
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps(dict(cpu=cpu, rss_mib=rss, readings=e["reading"].tolist(),
                      s=e["s"].tolist(), s_err=e["s_err"].tolist(),
                      cpu_note="time.process_time of the step call")))
"""


def compare(folder, old_commit: str = "69cc661", repeats: int = 2) -> None:
    """The `shannon` step of one packing, old code (``old_commit``) against this tree.

    Old: the step at old_commit with its schema defaults (m = 10^6, n = 1..12, s = dH(10),
    readings: primary, cut 0.02, contact network, deterministic rule). New: this tree
    (a) with the same readings and estimator as the old (alternative_rules =
    [deterministic], s_estimator fixed) at the new m, and (b) with its defaults (the grown
    rule on both networks added, s = plateau of dH(8..10)). Each run is a child process,
    alternated old, new, old, new; the median CPU time of each is printed.
    """
    import json
    import os
    import subprocess
    import tempfile
    from pathlib import Path

    folder = Path(folder).resolve()
    summary = folder.parent.parent / "characterise" / folder.name / "characterise.json"
    here = Path(__file__).resolve().parent.parent
    tmp = Path(tempfile.mkdtemp(prefix="shannon_bench_"))
    old_tree = tmp / "old"
    old_tree.mkdir()
    archive = subprocess.run(
        ["git", "-C", str(here), "archive", old_commit, "analysis", "workflow/schemas"],
        check=True, capture_output=True,
    ).stdout  # fmt: skip
    subprocess.run(["tar", "-x", "-C", str(old_tree)], input=archive, check=True)
    same = {"alternative_rules": ["deterministic"], "s_estimator": "fixed", "s_n": 10}
    cases = [
        ("old (main)", old_tree, {}),
        ("new, old readings and estimator", here, same),
        ("new, defaults (+ grown rule)", here, {}),
    ]
    runs: dict = {name: [] for name, _, _ in cases}
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    for _ in range(repeats):
        for name, tree, over in cases:
            out = tmp / f"out_{len(runs[name])}_{abs(hash(name)) % 1000}"
            out.mkdir()
            res = subprocess.run(
                [sys.executable, "-c", _CHILD, str(tree), str(folder), str(out),
                 json.dumps(over), str(summary)],
                check=True, capture_output=True, text=True, env=env,
            )  # fmt: skip
            runs[name].append(json.loads(res.stdout.strip().splitlines()[-1]))
    base = float(np.median([r["cpu"] for r in runs[cases[0][0]]]))
    print(f"\n## shannon step, {folder.name} (CPU s, median of {repeats}, alternated)")
    print("| code | CPU s | old / this | primary s | s_err | readings |")
    print("|---|---|---|---|---|---|")
    for name, _, _ in cases:
        r = runs[name]
        cpu = float(np.median([x["cpu"] for x in r]))
        each = ", ".join(f"{x['cpu']:.1f}" for x in r)
        print(
            f"| {name} | {cpu:.1f} ({each}) | "
            f"{base / cpu:.2f} | {r[0]['s'][0]:.4f} | {r[0]['s_err'][0]:.4f} | "
            f"{len(r[0]['readings'])} |"
        )
        for rd, s_, e_ in zip(r[0]["readings"], r[0]["s"], r[0]["s_err"], strict=True):
            print(f"|   {rd} | | | {s_:.4f} | {e_:.4f} | |")


def intensivity(out_csv, *folders) -> None:
    """The intensivity study (rule study_shannon_intensivity) with the schema's defaults on
    the given packing folders, written to out_csv."""
    st = validate_config({})["studies"]
    study_shannon_intensivity(
        folders, st["intensivity_fcc_sizes"], st["intensivity_m"], SH, out_csv
    )


def main() -> None:
    if len(sys.argv) >= 3 and sys.argv[1] == "--intensivity":
        intensivity(sys.argv[2], *sys.argv[3:])
        return
    if len(sys.argv) >= 3 and sys.argv[1] == "--compare":
        compare(sys.argv[2], *sys.argv[3:4], *(int(x) for x in sys.argv[4:5]))
        return
    if len(sys.argv) == 8 and sys.argv[1] == "--convergence":
        a = sys.argv[2:]
        convergence(a[0], a[1], *(int(float(x)) for x in a[2:]))
        return
    run_case("jittered FCC", jittered_fcc(10_000, np.random.default_rng(1)))
    for folder in sys.argv[1:]:
        from analysis.io import read_packing

        run_case(folder, read_packing(folder))
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"\nmax RSS of the process {rss:.0f} MiB")


if __name__ == "__main__":
    main()
