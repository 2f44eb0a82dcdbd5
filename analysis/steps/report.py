"""Steps ``fig1`` and ``paper_comparison``: the composite Fig. 1 and our numbers beside the
paper's.

``paper_comparison.csv`` has one row per quantity with columns

- ``quantity``  what is compared;
- ``paper``     the paper's value (Briscoe, Song, Wang, Makse);
- ``ours``      our value from the tables of this run (NaN when the input has none);
- ``ours_err``  its standard error (NaN when it has none, e.g. a single packing);
- ``tolerance`` the allowed difference beside 2 ours_err;
- ``agrees``    |ours - paper| <= tolerance + 2 ours_err (False when ours is NaN);
- ``note``      where ours comes from.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.io import atomic_savefig, atomic_write_csv

log = logging.getLogger(__name__)

COMPARISON_COLUMNS = ["quantity", "paper", "ours", "ours_err", "tolerance", "agrees", "note"]

#: The paper's values and the tolerances we accept.
PAPER = {
    "phi_RCP": (0.64, 0.02),
    "phi_RLP": (0.55, 0.02),
    "Z_mu0": (6.0, 0.3),
    "Z_mu_max": (4.0, 0.3),
    "s_RCP": (1.1, 0.2),
    "s_decreasing": (1.0, 0.0),
    "s_RLP_minus_s_RCP_positive": (1.0, 0.0),
    "meso_phi_X0": (0.634, 1e-3),
    "meso_phi_zero_entropy": (0.634, 1e-3),
    "meso_s_decreasing": (1.0, 0.0),
}


def _read(path, columns, name):
    if path is None:
        return None
    path = Path(path)
    if not path.is_file():
        log.warning("%s (%s) not found: its rows of the comparison are NaN", name, path)
        return None
    df = pd.read_csv(path)
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{path}: missing columns {missing} (has {list(df.columns)})")
    return df


def _mean_err(values) -> tuple[float, float]:
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return math.nan, math.nan
    err = v.std(ddof=1) / math.sqrt(v.size) if v.size > 1 else math.nan
    return float(v.mean()), float(err)


def _row(key, quantity, ours, ours_err, note):
    paper, tol = PAPER[key]
    err = 0.0 if not np.isfinite(ours_err) else ours_err
    agrees = bool(np.isfinite(ours) and abs(ours - paper) <= tol + 2.0 * err + 1e-12)
    return dict(
        quantity=quantity,
        paper=paper,
        ours=ours,
        ours_err=ours_err,
        tolerance=tol,
        agrees=agrees,
        note=note,
    )


def _decreasing(phi, s) -> bool:
    """s falls (weakly, to round-off) as phi grows along one line."""
    order = np.argsort(phi)
    phi, s = np.asarray(phi, float)[order], np.asarray(s, float)[order]
    ok = np.isfinite(phi) & np.isfinite(s)
    phi, s = phi[ok], s[ok]
    if phi.size < 2:
        return False
    return bool(np.all(np.diff(s) <= 1e-9 * max(1.0, np.abs(s).max())))


def compare_with_paper(
    packings: pd.DataFrame | None,
    eos: pd.DataFrame | None,
    shannon: pd.DataFrame | None,
    meso: pd.DataFrame | None,
) -> pd.DataFrame:
    """The comparison table (COMPARISON_COLUMNS) from the tables in memory (None: absent)."""
    nan = math.nan
    rows = []
    # --- packings: phi_RCP at mu = 0, phi_RLP at the largest mu, the Z range
    if packings is not None and len(packings):
        mu0 = packings[packings["mu"] == 0]
        m, e = _mean_err(mu0["phi"])
        rows.append(
            _row(
                "phi_RCP",
                "phi_RCP (mean phi, mu = 0)",
                m,
                e,
                f"{len(mu0)} mu=0 packings of packings.csv",
            )
        )
        mu_max = packings["mu"].max()
        top = packings[packings["mu"] == mu_max]
        groups = [g for _, g in top.groupby(["Gamma", "phi_i"])]
        loosest = min(groups, key=lambda g: g["phi"].mean())
        m, e = _mean_err(loosest["phi"])
        rows.append(
            _row(
                "phi_RLP",
                "phi_RLP (loosest protocol at largest mu)",
                m,
                e,
                f"mu={mu_max:g}, Gamma={loosest['Gamma'].iloc[0]:g}, "
                f"phi_i={loosest['phi_i'].iloc[0]:g}: {len(loosest)} packings; "
                "paper: mu->inf, Gamma->0, phi_i<0.55",
            )
        )
        m, e = _mean_err(mu0["Z"])
        rows.append(
            _row(
                "Z_mu0",
                "Z at mu = 0 (isostatic 2d)",
                m,
                e,
                f"{len(mu0)} mu=0 packings, rattlers removed",
            )
        )
        m, e = _mean_err(top["Z"])
        rows.append(
            _row(
                "Z_mu_max",
                "Z at largest mu (isostatic d+1)",
                m,
                e,
                f"{len(top)} packings at mu={mu_max:g}",
            )
        )
    else:
        for key, q in (
            ("phi_RCP", "phi_RCP (mean phi, mu = 0)"),
            ("phi_RLP", "phi_RLP (loosest protocol at largest mu)"),
            ("Z_mu0", "Z at mu = 0 (isostatic 2d)"),
            ("Z_mu_max", "Z at largest mu (isostatic d+1)"),
        ):
            rows.append(_row(key, q, nan, nan, "packings.csv not available"))
    # --- Shannon: s(phi_RCP)
    if shannon is not None:
        s0 = shannon.loc[shannon["mu"] == 0, "s"]
        m, e = _mean_err(s0)
        rows.append(
            _row(
                "s_RCP",
                "s(phi_RCP) / lambda (Shannon, mu = 0)",
                m,
                e,
                f"{np.isfinite(s0).sum()} mu=0 packings of shannon_entropy.csv",
            )
        )
    else:
        rows.append(
            _row(
                "s_RCP",
                "s(phi_RCP) / lambda (Shannon, mu = 0)",
                nan,
                nan,
                "shannon_entropy.csv not available",
            )
        )
    # --- shape of s(phi) from the simulations
    if eos is not None and len(eos):
        meas = eos
        if "extrapolated" in eos:
            meas = eos[~eos["extrapolated"].astype(bool)]
        # A line measured at a single phi (one packing) cannot show a trend: left out.
        lines = [g for _, g in meas.groupby("mu") if np.isfinite(g["s"]).sum() >= 2]
        dec = [_decreasing(g["phi"], g["s"]) for g in lines]
        frac = float(np.mean(dec)) if dec else nan
        rows.append(
            _row(
                "s_decreasing",
                "fraction of Z lines with s(phi) decreasing",
                frac,
                nan,
                f"{sum(dec)} of {len(dec)} lines of equation_of_state.csv measured at two or "
                "more phi (measured phi range)",
            )
        )
        loose = eos[eos["Z"] == eos["Z"].min()].sort_values("phi")
        loose = loose[np.isfinite(loose["s"])]
        diff = float(loose["s"].iloc[0] - loose["s"].iloc[-1]) if len(loose) > 1 else nan
        rows.append(
            _row(
                "s_RLP_minus_s_RCP_positive",
                "s(RLP) > s(RCP) (1 = yes)",
                float(diff > 0) if np.isfinite(diff) else nan,
                nan,
                f"s(RLP) - s(RCP) = {diff:.3g} lambda along the lowest-Z line "
                "(its loosest against its densest phi)",
            )
        )
    else:
        rows.append(
            _row(
                "s_decreasing",
                "fraction of Z lines with s(phi) decreasing",
                nan,
                nan,
                "equation_of_state.csv not available",
            )
        )
        rows.append(
            _row(
                "s_RLP_minus_s_RCP_positive",
                "s(RLP) > s(RCP) (1 = yes)",
                nan,
                nan,
                "equation_of_state.csv not available",
            )
        )
    # --- theory
    if meso is not None and len(meso):
        first = meso.sort_values("X").groupby("Z").head(1)
        rows.append(
            _row(
                "meso_phi_X0",
                "theory phi(X -> 0), every Z",
                float(first["phi"].min()),
                float(first["phi"].max() - first["phi"].min()),
                f"smallest X = {first['X'].min():.3g}; err = spread over Z",
            )
        )
        crossings, dec = [], []
        for _, g in meso.groupby("Z"):
            g = g.sort_values("X")
            phi, s = g["phi"].to_numpy(float), g["s_meso"].to_numpy(float)
            dec.append(bool(np.ptp(phi) < 1e-9 or _decreasing(phi, s)))
            sign = np.nonzero(np.diff(np.sign(s)) > 0)[0]
            if sign.size:
                k = sign[0]
                t = -s[k] / (s[k + 1] - s[k])
                crossings.append(phi[k] + t * (phi[k + 1] - phi[k]))
        m, e = _mean_err(crossings)
        rows.append(
            _row(
                "meso_phi_zero_entropy",
                "theory phi where s_meso = 0",
                m,
                e,
                f"{len(crossings)} Z curves cross zero on the X grid "
                f"(h_z = {meso['h_z'].iloc[0]:g})",
            )
        )
        rows.append(
            _row(
                "meso_s_decreasing",
                "theory: fraction of Z with s_meso(phi) decreasing",
                float(np.mean(dec)),
                nan,
                f"{len(dec)} Z curves of meso.csv",
            )
        )
    else:
        for key, q in (
            ("meso_phi_X0", "theory phi(X -> 0), every Z"),
            ("meso_phi_zero_entropy", "theory phi where s_meso = 0"),
            ("meso_s_decreasing", "theory: fraction of Z with s_meso(phi) decreasing"),
        ):
            rows.append(_row(key, q, nan, nan, "meso.csv not available"))
    return pd.DataFrame(rows, columns=COMPARISON_COLUMNS)


def format_comparison(df: pd.DataFrame) -> str:
    """The comparison as a fixed-width text table (for logs and the end-of-run print)."""
    shown = df.drop(columns=["note"])
    return shown.to_string(index=False, float_format=lambda v: f"{v:.4g}")


def paper_comparison(
    table, *, packings=None, equation_of_state=None, shannon=None, meso=None
) -> None:
    """Step ``paper_comparison``: read the result tables (paths; absent ones give NaN rows),
    write ``paper_comparison.csv`` (COMPARISON_COLUMNS) and log it."""
    from analysis.steps.meso import MESO_COLUMNS

    dfs = dict(
        packings=_read(packings, ["mu", "Gamma", "phi_i", "phi", "Z"], "packings.csv"),
        eos=_read(equation_of_state, ["mu", "Z", "phi", "s"], "equation_of_state.csv"),
        shannon=_read(shannon, ["mu", "s"], "shannon_entropy.csv"),
        meso=_read(meso, MESO_COLUMNS, "meso.csv"),
    )
    df = compare_with_paper(**dfs)
    inputs = dict(
        packings=packings, equation_of_state=equation_of_state, shannon=shannon, meso=meso
    )
    atomic_write_csv(
        df,
        table,
        {
            "step": "paper_comparison",
            "inputs": {k: v and str(v) for k, v in inputs.items()},
            "rule": "agrees = |ours - paper| <= tolerance + 2 ours_err",
        },
    )
    log.info(
        "comparison with the paper (%d of %d agree):\n%s",
        int(df["agrees"].sum()),
        len(df),
        format_comparison(df),
    )


def print_paper_comparison(path) -> None:
    """Print ``paper_comparison.csv`` if it exists (for the Snakefile's ``onsuccess``)."""
    path = Path(path)
    if not path.is_file():
        return
    df = pd.read_csv(path)
    print(f"\nComparison with the paper ({int(df['agrees'].sum())} of {len(df)} agree), {path}:")
    print(format_comparison(df))


def fig1(
    figure,
    *,
    packings=None,
    fluctuations=None,
    fluctuation_density=None,
    equation_of_state=None,
    meso=None,
    s_rcp_source="shannon",
    s_rcp=1.1,
    shannon=None,
) -> None:
    """Step ``fig1``: the 2 x 3 composite of Fig. 1 from the result tables (paths; a missing
    path leaves a note in its panel). s(phi_RCP) follows the equation_of_state switch."""
    from analysis.plots.figure1 import figure1
    from analysis.steps.meso import resolve_s_rcp

    def read(path):
        if path is None or not Path(path).is_file():
            if path is not None:
                log.warning("fig1: %s not found, its panel shows a note", path)
            return None
        return pd.read_csv(path)

    value, source = resolve_s_rcp(s_rcp_source, s_rcp, shannon)
    log.info("s(phi_RCP) = %.4g (%s)", value, source)
    fig = figure1(
        packings=read(packings),
        fluctuations=read(fluctuations),
        fluctuation_density=read(fluctuation_density),
        equation_of_state=read(equation_of_state),
        meso=read(meso),
        s_rcp=value,
    )
    atomic_savefig(fig, figure, dpi=150)
    log.info("wrote %s", figure)
