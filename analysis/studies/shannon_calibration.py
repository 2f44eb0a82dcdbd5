"""The error of s against the scatter of replica packings (docs/shannon_convergence.md).

Rule study_shannon_calibration (campaigns/studies/shannon_calibration.csv and its summary).
For each packing (a folder results/packing/<sp>/ with final.dump and contacts.dump; phi
and Z from results/characterise/<sp>/characterise.json, or summary.json) the primary
reading of the schema's `shannon` defaults is run once, exactly as the `shannon` step runs
it (same points: seed (shannon.seed, crc32(folder name), 0)), with the clusters assigned to
a fine 12^3 grid of spatial blocks. The block counts are then merged into coarser grids
b^3, b in {2, 3, 4, 6}, and s_err is the delete-one-block jackknife error on each grid: the
same s, only its error depends on b. Writes one row per packing and b:
``sp, phi, Z, N, b, s, s_err``, and ``summary`` of them as markdown.

``analysis.shannon.estimator_options`` gives the keyword arguments of ``entropy_from_census``
from the `shannon` config section, as the shannon step uses them.
"""

import json
import zlib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from analysis import shannon as core
from analysis.graph import as_simple_pairs
from analysis.io import atomic_write_csv, read_packing_files
from analysis.studies import write_markdown
from analysis.voronoi import voronoi_network

FINE = 12
COARSE = (2, 3, 4, 6)


def coarsen(census: core.Census, fine: int, b: int) -> core.Census:
    """The census with its fine^3 blocks merged into b^3 blocks (fine divisible by b)."""
    f = fine // b
    out = []
    for total, bc in zip(census.counts, census.block_counts, strict=True):
        cx, rest = np.divmod(bc[0], fine * fine)
        cy, cz = np.divmod(rest, fine)
        new = ((cx // f) * b + cy // f) * b + cz // f
        # the census's own reduction of (block << 40 | class, count) rows
        _, merged = core._reduce_block_counts([(new << 40 | bc[1], bc[2])], len(total))
        out.append(merged)
    return replace(census, n_blocks=b**3, block_counts=out)


def replica_rows(folder: Path, cfg: dict) -> list[dict]:
    """The rows of one packing folder, one per coarse grid b."""
    packing = read_packing_files(folder / "final.dump", folder / "contacts.dump")
    record = folder.parent.parent / "characterise" / folder.name / "characterise.json"
    summary = json.loads((record if record.exists() else folder / "summary.json").read_text())
    pairs, _ = voronoi_network(packing, 0.0)
    pairs = as_simple_pairs(pairs, packing.N)
    rng = np.random.default_rng([cfg["seed"], zlib.crc32(folder.name.encode()), 0])
    n_values = np.arange(cfg["n_min"], cfg["n_max"] + 1)
    census = core.census_random_point(
        pairs, packing.positions, packing.box_length, n_values, cfg["m"], rng,
        mark_seed=cfg["mark_seed"], blocks_per_side=FINE,
    )  # fmt: skip
    rows = []
    for b in COARSE:
        res = core.entropy_from_census(coarsen(census, FINE, b), **core.estimator_options(cfg))
        rows.append(
            dict(
                sp=folder.name,
                phi=summary["phi"],
                Z=summary["Z"],
                N=packing.N,
                b=b,
                s=res.s,
                s_err=res.s_err,
            )  # fmt: skip
        )
    return rows


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per grid b: the replica scatter of s against the reported s_err, raw and about s(phi).

    sd = std(s, ddof=1); rms_err = sqrt(mean s_err^2); ratio = sd / rms_err. The linear
    fit s = a + c (phi - <phi>) (least squares) gives slope c +- its error, the residual
    scatter resid_sd = sqrt(sum r^2 / (k - 2)) and resid_ratio = resid_sd / rms_err.
    """
    rows = []
    for b, g in table.groupby("b"):
        s, e, phi = g["s"].to_numpy(), g["s_err"].to_numpy(), g["phi"].to_numpy()
        k, x = len(s), phi - phi.mean()
        if k < 3 or not np.any(x):
            raise ValueError(f"b = {b}: {k} replicas of distinct phi needed >= 3 for the fit")
        c = (x * (s - s.mean())).sum() / (x * x).sum()
        r = s - s.mean() - c * x
        resid_sd = np.sqrt((r * r).sum() / (k - 2))
        rms = np.sqrt((e * e).mean())
        rows.append(dict(b=b, replicas=k, s_mean=s.mean(), sd=s.std(ddof=1), rms_err=rms,
                         ratio=s.std(ddof=1) / rms, slope=c,
                         slope_err=resid_sd / np.sqrt((x * x).sum()), resid_sd=resid_sd,
                         resid_ratio=resid_sd / rms))  # fmt: skip
    return pd.DataFrame(rows)


def study_shannon_calibration(folders, cfg: dict, table, output) -> None:
    """Rows of every packing folder in ``folders`` to ``table`` (csv), their ``summary`` to
    ``output`` (markdown); cfg: the validated `shannon` section."""
    rows = [r for f in folders for r in replica_rows(Path(f), cfg)]
    df = pd.DataFrame(rows)
    atomic_write_csv(df, table)
    if df.groupby("b").size().min() >= 3:
        text = summary(df).to_markdown(index=False, floatfmt=".4g")
    else:
        text = f"{len(folders)} packing(s): the summary needs >= 3 replicas (rows in {table})."
    write_markdown(text, output)
