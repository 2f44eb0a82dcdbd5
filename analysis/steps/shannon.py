"""Steps `shannon`, `shannon_tables`, `shannon_figure`: Shannon entropy of cluster classes.

`shannon` (one packing, the files of its rule): H(n) and s (``analysis.shannon``:
``PackingShannon(settings).compute``, the numerics of this step) for the
*primary reading* of the paper's recipe and, with ``systematics``, for each alternative
reading changed in one factor at a time:

- the primary: cluster rule ``rule``, network ``network``, face-area cut
  ``min_face_area[0]`` (Voronoi only);
- every other cut of ``min_face_area`` (Voronoi network);
- the other network (Voronoi <-> contact; a contact network has no face cut);
- the other cluster rule (random_point <-> deterministic).

The alternative readings use ``m_systematics`` draws (their s only enters s_sys, which is
far larger than their statistical error).

Writes ``H.csv`` (one row per reading per n) and ``entropy.csv`` (one row per reading). The
primary row carries ``s_sys = max |s(reading) - s(primary)|`` over the alternative readings
with a finite s whose changed factor is in ``sys_factors`` (``in_s_sys``; NaN if there is
none): the systematic error of s from what the paper leaves open. The other readings are
computed and reported all the same. The schema's default leaves the rule out of s_sys: the
deterministic rule's s is capped by N (m_eff <= N; 0.50 at N = 10^4, 0.87-0.95 at
N = 2000, docs/shannon_convergence.md), so it is a known artefact, not a reading of the
paper, and an s_sys built on it would depend on N. With the ``fixed`` estimator, an
alternative reading whose window ends below ``s_n`` (the contact network and the
deterministic rule resolve fewer sizes) gives its increment at its own largest resolved
size instead (``s_n_used``), so that every reading contributes.

Why this primary: the random-point rule is Vink & Barkema's sampling and the only rule
whose distinct clusters are not capped by N (``analysis.shannon``); the Voronoi network is
the paper's ("We use the Voronoi cell and Delaunay triangulation ... to define a Voronoi
network"); cut 0 is the network without a tuning parameter (and the only one on which the
random-point clusters are connected).

`shannon_tables` (all packings): ``shannon.csv`` (primary reading, per packing per n),
``shannon_entropy.csv`` (primary reading, per packing: mu, phi, Z, s, s_err, s_sys, window)
and ``shannon_thresholds.csv`` (per packing per reading).

`shannon_figure`: H(n) with its ln m_eff ceiling, and s against phi.

Seeds: one generator per packing and reading, seeded by (shannon.seed, crc32(packing
folder name), reading index). The network holds every particle, rattlers included (Voronoi);
the contact network is the contact list of the packing (rattlers are isolated there).

Units: entropies in nats (lambda = 1), per particle for s.
"""

from __future__ import annotations

import logging
import zlib
from pathlib import Path

import pandas as pd

from analysis import shannon as core
from analysis.io import (
    STATE_POINT_COLUMNS,
    atomic_savefig,
    atomic_write_csv,
    read_json,
    read_packing_files,
    write_table,
)

log = logging.getLogger(__name__)

__all__ = ["shannon", "shannon_tables", "shannon_figure"]

#: What identifies a reading (columns of both per-packing tables).
READING_COLUMNS = [
    "reading",
    "rule",
    "network",
    "min_face_area",
    "factor",
    "primary",
    "in_s_sys",
    "mean_degree",
]
H_COLUMNS = [
    *READING_COLUMNS,
    "n",
    "m",
    "m_eff",
    "classes",
    "coverage",
    "H",
    "H_err",
    "dH",
    "dH_err",
    "H_plugin",
    "H_plugin_m",
    "ln_m_eff",
    "in_window",
    "n_samples",
]
ENTROPY_COLUMNS = [
    "phi",
    "Z",
    *READING_COLUMNS,
    "s",
    "s_err",
    "s_sys",
    "n_window",
    "n_lo",
    "n_hi",
    "m",
    "m_eff",
    "bias_correction",
    "s_estimator",
    "s_n_used",
    "reason",
]
#: Columns added for the limit n -> infinity (``analysis.shannon.ShannonResult``): the
#: plateau window used for s, the range of the plateaus over every reasonable window
#: (s_lo, s_hi; s_sys_lo = s - s_lo and s_sys_hi = s_hi - s, the two-sided window
#: systematic), the trend of dH over the last increments and whether it is flat
#: (converged), and the 1/n extrapolation for information.
LIMIT_COLUMNS = [
    "s_window",
    "s_lo",
    "s_lo_err",
    "s_hi",
    "s_hi_err",
    "s_sys_lo",
    "s_sys_hi",
    "dH_slope",
    "dH_slope_err",
    "converged",
    "s_extrapolate",
    "s_extrapolate_err",
    "boundary",
]
#: Readings whose factor is one of these are rows of their own in shannon_entropy.csv
#: (every cluster rule on every network), beside the primary; face cuts are not.
OWN_ROW_FACTORS = ("network", "rule", "rule_network")


def _state_point(summary: dict, where) -> dict:
    missing = [c for c in [*STATE_POINT_COLUMNS, "phi", "Z"] if c not in summary]
    if missing:
        raise ValueError(f"{where}: summary.json lacks key(s) {missing}")
    return {c: summary[c] for c in STATE_POINT_COLUMNS}


def shannon(dump, contacts, summary, H, entropy, config: dict) -> None:
    """Step `shannon`: one packing's files -> ``H`` and ``entropy`` csv (module docstring).

    config : the validated `shannon` section of the campaign config, whole.
    """
    packing = read_packing_files(dump, contacts)
    state = read_json(summary)
    sp = _state_point(state, summary)
    if packing.N < config["n_max"]:
        raise ValueError(f"{dump}: N = {packing.N} particles < shannon.n_max = {config['n_max']}")
    tag = zlib.crc32(Path(dump).parent.name.encode())
    result = core.PackingShannon(core.ShannonSettings.from_config(config)).compute(packing, tag)
    h_rows = [dict(sp, **row) for row in result.H_rows]
    e_rows = [dict(sp, phi=state["phi"], Z=state["Z"], **row) for row in result.entropy_rows]
    provenance = dict(
        step="shannon",
        inputs=dict(dump=str(dump), contacts=str(contacts), summary=str(summary)),
        config=dict(config),
        lambda_units="nats (lambda = 1)",
        network="voronoi: freud Voronoi faces, periodic images folded, a / <a> < cut dropped; "
        "contact: the packing's contact list",
    )
    atomic_write_csv(
        pd.DataFrame(h_rows, columns=[*STATE_POINT_COLUMNS, *H_COLUMNS]), H, provenance
    )
    atomic_write_csv(
        pd.DataFrame(e_rows, columns=[*STATE_POINT_COLUMNS, *ENTROPY_COLUMNS, *LIMIT_COLUMNS]),
        entropy,
        provenance,
    )


def _read_all(paths, columns, what) -> pd.DataFrame:
    frames = []
    for path in paths:
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"{what} table not found: {path}")
        df = pd.read_csv(path, keep_default_na=True)
        missing = [c for c in columns if c not in df.columns]
        if missing:
            raise ValueError(f"{path}: missing columns {missing}")
        frames.append(df)
    if not frames:
        raise ValueError(f"no {what} tables given")
    return pd.concat(frames, ignore_index=True)


def shannon_tables(
    H,
    entropy,
    shannon,
    shannon_entropy,
    shannon_thresholds,
    shannon_readings,
    config: dict | None = None,
) -> None:
    """Step `shannon_tables`: concatenate the per-packing outputs (see module docstring).

    H, entropy : lists of the per-packing ``H.csv`` / ``entropy.csv``; shannon,
    shannon_entropy, shannon_thresholds, shannon_readings (H(n) and dH(n) of every reading
    of every packing) : output paths; config : recorded as provenance.
    """
    Hdf = _read_all(H, [*STATE_POINT_COLUMNS, *H_COLUMNS], "shannon H")
    E = _read_entropy(entropy)
    primary_H = Hdf[Hdf["primary"].astype(bool)].drop(columns="primary")
    primary_E = _entropy_rows(E)
    provenance = dict(
        step="shannon_tables", inputs=[str(p) for p in [*H, *entropy]], config=config or {}
    )
    write_table(primary_H.reset_index(drop=True), shannon, "shannon", provenance)
    write_table(Hdf.reset_index(drop=True), shannon_readings, "shannon_readings", provenance)
    write_table(primary_E.reset_index(drop=True), shannon_entropy, "shannon_entropy", provenance)
    write_table(E.reset_index(drop=True), shannon_thresholds, "shannon_thresholds", provenance)
    _log_primary(primary_E)


def _read_entropy(entropy) -> pd.DataFrame:
    """The per-packing ``entropy.csv`` tables, concatenated, with the empty strings of their
    text columns restored (CSV gives them back as NaN)."""
    E = _read_all(entropy, [*STATE_POINT_COLUMNS, *ENTROPY_COLUMNS], "shannon entropy")
    text = ["reason", "n_window"]
    if "s_window" in E.columns:  # the LIMIT_COLUMNS: tables made before them have none
        text += ["s_window", "boundary"]
    for col in text:
        E[col] = E[col].astype(object).where(E[col].notna(), "")
    return E


def _entropy_rows(E: pd.DataFrame) -> pd.DataFrame:
    """The rows of shannon_entropy.csv: the primary row of each packing first (as before),
    then one row per other cluster rule and network (``OWN_ROW_FACTORS``), flagged by
    ``primary``."""
    is_primary = E["primary"].astype(bool)
    own = E[~is_primary & E["factor"].isin(OWN_ROW_FACTORS)]
    return pd.concat([E[is_primary], own], ignore_index=True)


def _log_primary(primary_E: pd.DataFrame) -> None:
    """One log line per packing: its state point and the primary reading's s."""
    for _, row in primary_E[primary_E["primary"].astype(bool)].iterrows():
        log.info(
            "mu=%s Gamma=%s phi_i=%s N=%s seed=%s: phi=%.4f Z=%.3f s=%.4f +- %.4f (sys %.3f, "
            "n %s) %s",
            *[row[c] for c in STATE_POINT_COLUMNS],
            row["phi"],
            row["Z"],
            row["s"],
            row["s_err"],
            row["s_sys"],
            row["n_window"],
            row["reason"],
        )


def shannon_figure(shannon, shannon_entropy, figure) -> None:
    """Step `shannon_figure`: H(n) with the ln m_eff ceiling, and s against phi."""
    from matplotlib.figure import Figure

    from analysis.plots.shannon import plot_shannon_H, plot_shannon_s

    H = pd.read_csv(shannon)
    E = pd.read_csv(shannon_entropy)
    fig = Figure(figsize=(9.0, 3.8), layout="constrained")
    ax_h, ax_s = fig.subplots(1, 2)
    plot_shannon_H(ax_h, H)
    plot_shannon_s(ax_s, E)
    atomic_savefig(fig, figure, dpi=150)
