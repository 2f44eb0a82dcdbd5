"""Steps `shannon`, `shannon_tables`, `shannon_figure`: Shannon entropy of cluster classes.

`shannon` (one packing): Voronoi network (``analysis.voronoi.voronoi_network``) for every
face-area threshold, clusters grown from the same seeds, H(n) and s (``analysis.shannon``).
Writes ``H.csv`` (one row per threshold per n) and ``entropy.csv`` (one row per threshold;
the first threshold of the list is the *primary* one, the others show how the result
depends on the cut).

`shannon_tables` (all packings): ``shannon.csv`` (primary threshold, per packing per n),
``shannon_entropy.csv`` (primary threshold, per packing: phi, Z, s, s_err, window) and
``shannon_thresholds.csv`` (per packing per threshold: the dependence on the cut).

`shannon_figure`: H(n) with its ln m_eff ceiling, and s against phi.

The network holds every particle, rattlers included (they own Voronoi cells and faces like
any other particle); the contact network of the packing is not used here.

Units: entropies in nats (lambda = 1), per particle for s.
"""

from __future__ import annotations

import logging
import math
import zlib
from pathlib import Path

import numpy as np
import pandas as pd

from analysis import shannon as core
from analysis.io import (
    STATE_POINT_COLUMNS,
    atomic_savefig,
    atomic_write_csv,
    read_packing,
    read_summary,
)
from analysis.voronoi import voronoi_network

log = logging.getLogger(__name__)

__all__ = ["shannon", "shannon_tables", "shannon_figure", "check_params", "DEFAULTS"]

#: Defaults, identical to the `shannon` section of the config schema.
DEFAULTS = dict(
    n_min=1,
    n_max=12,
    m=1_000_000,
    min_face_area=(0.0, 0.02, 0.1),
    mark_seed=False,
    bias_correction="miller_madow",
    window_n_min=4,
    ceiling_margin=2.0,
    max_class_fraction=0.1,
    s_estimator="last",
    bootstrap=200,
    seed=20100,
)

H_COLUMNS = [
    "min_face_area",
    "primary",
    "mean_degree",
    "n",
    "m",
    "m_eff",
    "classes",
    "H",
    "H_err",
    "H_plugin",
    "H_plugin_m",
    "ln_m_eff",
    "in_window",
]
ENTROPY_COLUMNS = [
    "phi",
    "Z",
    "min_face_area",
    "primary",
    "mean_degree",
    "s",
    "s_err",
    "n_window",
    "n_lo",
    "n_hi",
    "m",
    "m_eff",
    "bias_correction",
    "s_estimator",
    "reason",
]


def check_params(p: dict) -> dict:
    """Validate the `shannon` config values; raise ValueError naming the key."""
    p = {**DEFAULTS, **p}
    unknown = set(p) - set(DEFAULTS)
    if unknown:
        raise ValueError(f"shannon: unknown parameter(s) {sorted(unknown)}")

    def need(ok, key, what):
        if not ok:
            raise ValueError(f"shannon.{key} = {p[key]!r}: {what}")

    for key in ("n_min", "n_max", "m", "window_n_min", "bootstrap", "seed"):
        need(isinstance(p[key], int | np.integer) and not isinstance(p[key], bool), key, "integer")
    need(1 <= p["n_min"] <= core.N_MAX_LIMIT, "n_min", f"must lie in [1, {core.N_MAX_LIMIT}]")
    need(p["n_min"] < p["n_max"] <= core.N_MAX_LIMIT, "n_max", "must lie in (n_min, 40]")
    need(p["m"] >= 1, "m", "must be >= 1")
    need(
        p["n_min"] <= p["window_n_min"] < p["n_max"],
        "window_n_min",
        f"must lie in [n_min, n_max) = [{p['n_min']}, {p['n_max']})",
    )
    need(p["bootstrap"] >= 0, "bootstrap", "must be >= 0")
    need(p["seed"] >= 0, "seed", "must be >= 0")
    areas = p["min_face_area"]
    areas = [areas] if isinstance(areas, int | float) else list(areas)
    need(
        len(areas) >= 1
        and all(isinstance(a, int | float) and math.isfinite(a) and a >= 0 for a in areas)
        and len(set(areas)) == len(areas),
        "min_face_area",
        "a non-empty list of distinct finite numbers >= 0",
    )
    p["min_face_area"] = [float(a) for a in areas]
    need(isinstance(p["mark_seed"], bool), "mark_seed", "true or false")
    need(
        p["bias_correction"] in core.BIAS_CORRECTIONS,
        "bias_correction",
        f"one of {core.BIAS_CORRECTIONS}",
    )
    need(p["s_estimator"] in core.S_ESTIMATORS, "s_estimator", f"one of {core.S_ESTIMATORS}")
    need(
        isinstance(p["ceiling_margin"], int | float) and 0 <= p["ceiling_margin"] <= 20,
        "ceiling_margin",
        "a number in [0, 20] (nats)",
    )
    need(
        isinstance(p["max_class_fraction"], int | float) and 0 < p["max_class_fraction"] <= 1,
        "max_class_fraction",
        "a number in (0, 1]",
    )
    return p


def _state_point(summary: dict, where) -> dict:
    missing = [c for c in [*STATE_POINT_COLUMNS, "phi", "Z"] if c not in summary]
    if missing:
        raise ValueError(f"{where}: summary.json lacks key(s) {missing}")
    return {c: summary[c] for c in STATE_POINT_COLUMNS}


def shannon(packing_dir, H_csv, entropy_csv, **params) -> None:
    """Step `shannon` for one packing folder (``final.dump``, ``contacts.dump``, ``summary.json``).

    params: the `shannon` config section (see ``DEFAULTS`` / the schema).
    Seeds: one draw of m seeds per packing from a Generator seeded by
    (shannon.seed, crc32(folder name)), shared by all thresholds so they compare paired.
    """
    p = check_params(params)
    packing_dir = Path(packing_dir)
    packing = read_packing(packing_dir)
    summary = read_summary(packing_dir)
    sp = _state_point(summary, packing_dir / "summary.json")
    if packing.N < p["n_max"]:
        raise ValueError(f"{packing_dir}: N = {packing.N} particles < shannon.n_max = {p['n_max']}")
    tag = zlib.crc32(packing_dir.name.encode())
    seeds, weights = core.draw_seeds(packing.N, p["m"], np.random.default_rng([p["seed"], tag, 0]))
    log.info("%s: N=%d, m=%d draws, %d distinct seeds", packing_dir, packing.N, p["m"], len(seeds))
    pairs0, area_rel = voronoi_network(packing, 0.0)
    n_values = np.arange(p["n_min"], p["n_max"] + 1)
    h_rows, e_rows = [], []
    for k, threshold in enumerate(p["min_face_area"]):
        keep = area_rel >= threshold
        pairs = pairs0[keep]
        mean_degree = 2.0 * len(pairs) / packing.N
        res = core.shannon_entropy(
            pairs,
            packing.positions,
            packing.box_length,
            n_values,
            seeds,
            weights,
            mark_seed=p["mark_seed"],
            bias_correction=p["bias_correction"],
            n_boot=p["bootstrap"],
            rng=np.random.default_rng([p["seed"], tag, 1 + k]),
            window_start=p["window_n_min"],
            ceiling_margin=p["ceiling_margin"],
            max_class_fraction=p["max_class_fraction"],
            s_estimator=p["s_estimator"],
        )
        log.info(
            "min_face_area=%g: <k>=%.3f, classes=%s, s=%.4f +- %.4f, window=%s..%s %s",
            threshold,
            mean_degree,
            res.classes.tolist(),
            res.s,
            res.s_err,
            res.n_lo,
            res.n_hi,
            res.reason,
        )
        in_window = (
            (res.n >= res.n_lo) & (res.n <= res.n_hi)
            if res.n_lo is not None
            else np.zeros(len(res.n), bool)
        )
        for j in range(len(res.n)):
            h_rows.append(
                dict(
                    sp,
                    min_face_area=threshold,
                    primary=k == 0,
                    mean_degree=mean_degree,
                    n=int(res.n[j]),
                    m=res.m,
                    m_eff=int(res.m_eff[j]),
                    classes=int(res.classes[j]),
                    H=res.H[j],
                    H_err=res.H_err[j],
                    H_plugin=res.H_plugin[j],
                    H_plugin_m=res.H_plugin_m[j],
                    ln_m_eff=res.ceiling[j],
                    in_window=bool(in_window[j]),
                )
            )
        e_rows.append(
            dict(
                sp,
                phi=summary["phi"],
                Z=summary["Z"],
                min_face_area=threshold,
                primary=k == 0,
                mean_degree=mean_degree,
                s=res.s,
                s_err=res.s_err,
                n_window="" if res.n_lo is None else f"{res.n_lo}-{res.n_hi}",
                n_lo=res.n_lo if res.n_lo is not None else np.nan,
                n_hi=res.n_hi if res.n_hi is not None else np.nan,
                m=res.m,
                m_eff=int(res.m_eff.max()),
                bias_correction=p["bias_correction"],
                s_estimator=p["s_estimator"],
                reason=res.reason,
            )
        )
    provenance = dict(
        step="shannon",
        packing=str(packing_dir),
        params=dict(p),
        lambda_units="nats (lambda = 1)",
        network="freud Voronoi faces, periodic images folded, a / <a> < threshold dropped",
    )
    atomic_write_csv(
        pd.DataFrame(h_rows, columns=[*STATE_POINT_COLUMNS, *H_COLUMNS]), H_csv, provenance
    )
    atomic_write_csv(
        pd.DataFrame(e_rows, columns=[*STATE_POINT_COLUMNS, *ENTROPY_COLUMNS]),
        entropy_csv,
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
    H_csvs,
    entropy_csvs,
    shannon_csv,
    shannon_entropy_csv,
    shannon_thresholds_csv,
    config: dict | None = None,
) -> None:
    """Step `shannon_tables`: concatenate the per-packing outputs (see module docstring)."""
    H = _read_all(H_csvs, [*STATE_POINT_COLUMNS, *H_COLUMNS], "shannon H")
    E = _read_all(entropy_csvs, [*STATE_POINT_COLUMNS, *ENTROPY_COLUMNS], "shannon entropy")
    for col in ("reason", "n_window"):  # empty strings come back from CSV as NaN
        E[col] = E[col].astype(object).where(E[col].notna(), "")
    primary_H = H[H["primary"].astype(bool)].drop(columns="primary")
    primary_E = E[E["primary"].astype(bool)].drop(columns="primary")
    provenance = dict(
        step="shannon_tables",
        inputs=[str(p) for p in [*H_csvs, *entropy_csvs]],
        config=config or {},
    )
    atomic_write_csv(primary_H.reset_index(drop=True), shannon_csv, provenance)
    atomic_write_csv(primary_E.reset_index(drop=True), shannon_entropy_csv, provenance)
    atomic_write_csv(E.reset_index(drop=True), shannon_thresholds_csv, provenance)
    for _, row in primary_E.iterrows():
        log.info(
            "mu=%s Gamma=%s phi_i=%s N=%s seed=%s: phi=%.4f Z=%.3f s=%.4f +- %.4f (n %s) %s",
            *[row[c] for c in STATE_POINT_COLUMNS],
            row["phi"],
            row["Z"],
            row["s"],
            row["s_err"],
            row["n_window"],
            row["reason"],
        )


def shannon_figure(shannon_csv, shannon_entropy_csv, figure) -> None:
    """Step `shannon_figure`: H(n) with the ln m_eff ceiling, and s against phi."""
    from matplotlib.figure import Figure

    from analysis.plots.shannon import plot_shannon_H, plot_shannon_s

    H = pd.read_csv(shannon_csv)
    E = pd.read_csv(shannon_entropy_csv)
    fig = Figure(figsize=(9.0, 3.8), layout="constrained")
    ax_h, ax_s = fig.subplots(1, 2)
    plot_shannon_H(ax_h, H)
    plot_shannon_s(ax_s, E)
    atomic_savefig(fig, figure, dpi=150)
