"""Steps ``fig1`` and ``paper_comparison``: the composite Fig. 1 and our numbers beside the
paper's.

``paper_comparison.csv`` has one row per quantity of ``QUANTITIES`` with columns

- ``quantity``  what is compared;
- ``paper``     the paper's value (Briscoe, Song, Wang, Makse), ``paper_err`` half its last
  quoted digit (a value quoted as 0.55 is known to +-0.005; 0 for the yes/no checks);
- ``ours``      our value from the tables of this run (NaN when the input has none);
- ``ours_err``  its statistical error, ``ours_sys`` its systematic error (NaN: none
  assessed; the ``note`` and ``SYSTEMATICS`` say which systematic each row carries);
- ``deviation`` ours - paper;
- ``deviation_sigma`` deviation / sqrt(ours_err^2 + ours_sys^2 + paper_err^2), NaN errors
  counting as 0; +-inf when that total is 0 and the values differ, 0 when they are equal;
- ``agrees``    |deviation_sigma| <= 2 (no fixed tolerance; False when ours is NaN);
- ``note``      where ours comes from.

Systematics (``SYSTEMATICS``), each attached to the rows it affects:

- *N*, finite size: where the mu = 0 packings span several N, phi_RCP and Z at mu = 0 are
  taken at the largest N and the change from the smallest N is their systematic; with one N
  it is not assessed (NaN) and the note says so.
- *Gamma -> 0 extrapolation*: phi_RLP comes from ``rlp.csv`` with ``phi_rlp_sys`` (the
  exponent of phi_RLP + a Gamma^beta moved by +-rlp_beta_sys).
- *face cut and growth rule*: the Shannon entropy at RCP carries the systematic ``sys_err``
  of ``s_rcp.json`` (the minimum Voronoi face area that makes two cells neighbours, and the
  order in which clusters are grown; NaN until the Shannon stage reports ``s_sys``).
- *window*: X and s of the equation of state carry X_sys, s_sys, the change when the
  non-extensive packings enter Eq. (1) with var/n at the window's end (n ~ N/10) or with
  the window fit. The s(phi) checks compare the fall of s along a line with the error of
  that difference (s_err and s_sys of both ends, less the error of s(phi_RCP), which is
  common to the whole line and cancels).
- *theory grid*: the theory rows carry half the phi spacing of meso.csv at the value.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.io import atomic_savefig, atomic_write_csv, provenance_path, read_json

log = logging.getLogger(__name__)

COMPARISON_COLUMNS = [
    "quantity",
    "paper",
    "paper_err",
    "ours",
    "ours_err",
    "ours_sys",
    "deviation",
    "deviation_sigma",
    "agrees",
    "note",
]

SYSTEMATICS = {
    "N": "finite size: change between the smallest and the largest N of the campaign",
    "extrapolation": "phi_rlp_sys of rlp.csv: exponent beta of phi_RLP + a Gamma^beta",
    "face_cut_growth": "sys_err of s_rcp.json: Voronoi face cut and cluster growth rule",
    "window": "X_sys, s_sys of equation_of_state.csv: var/n at n ~ N/10 or the window fit; "
    "X_form, s_form: the form of the sigma2 fit",
    "grid": "half the phi spacing of the meso.csv grid at the value",
}

TABLE_COLUMNS = {
    "packings": ["mu", "Gamma", "phi_i", "phi", "Z", "N"],
    "eos": ["mu", "Z", "phi", "s"],
    "meso": ["Z", "h_z", "X", "phi", "s_meso"],
    "rlp": ["mu", "phi_rlp", "phi_rlp_err", "phi_rlp_sys", "method"],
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


def _largest_n(rows: pd.DataFrame, column: str):
    """(mean, err, sys, note) of ``column`` at the largest N; sys = change from the smallest N."""
    if "N" not in rows or rows["N"].nunique() < 2:
        m, e = _mean_err(rows[column])
        n_txt = f"N = {rows['N'].iloc[0]:g}" if "N" in rows and len(rows) else "one N"
        return m, e, math.nan, f"{len(rows)} packings; {n_txt}: finite-N systematic not assessed"
    big, small = rows["N"].max(), rows["N"].min()
    m, e = _mean_err(rows.loc[rows["N"] == big, column])
    m_small, _ = _mean_err(rows.loc[rows["N"] == small, column])
    return m, e, abs(m - m_small), f"at N = {big:g}; sys = change from N = {small:g}"


# ---------------------------------------------------------------------- where ours comes from
def _phi_rcp(t):
    return _largest_n(t["packings"][t["packings"]["mu"] == 0], "phi")


def _z_mu0(t):
    return _largest_n(t["packings"][t["packings"]["mu"] == 0], "Z")


def _z_mu_max(t):
    pk = t["packings"]
    return _largest_n(pk[pk["mu"] == pk["mu"].max()], "Z")


def _phi_rlp(t):
    rlp, pk = t.get("rlp"), t["packings"]
    if rlp is not None and len(rlp):
        row = rlp[rlp["mu"] == rlp["mu"].max()].iloc[0]
        if math.isfinite(row["phi_rlp"]):
            return (float(row["phi_rlp"]), float(row["phi_rlp_err"]),
                    float(row["phi_rlp_sys"]),
                    f"rlp.csv, mu = {row['mu']:g}: {row['method']}")  # fmt: skip
    top = pk[pk["mu"] == pk["mu"].max()]
    loosest = min((g for _, g in top.groupby(["Gamma", "phi_i"])), key=lambda g: g["phi"].mean())
    m, e = _mean_err(loosest["phi"])
    return (
        m,
        e,
        math.nan,
        (
            f"no rlp fit: loosest protocol mu={top['mu'].iloc[0]:g}, "
            f"Gamma={loosest['Gamma'].iloc[0]:g}, phi_i={loosest['phi_i'].iloc[0]:g} "
            f"({len(loosest)} packings), not extrapolated to Gamma -> 0"
        ),
    )


def _s_rcp(t):
    r = t["s_rcp"]
    return float(r["value"]), float(r["stat_err"]), float(r["sys_err"]), r["source"]


def _trend(g, line) -> float:
    """+1 where s falls from the loosest to the densest phi of ``g`` beyond the error of that
    difference (s_err, s_sys, s_form), -1 where it rises beyond it, 0 else. The error of
    s(phi_RCP), common to every phi of the line (``line``: all its rows; it is their
    smallest error of each kind, reached at phi_RCP), cancels in the difference and is taken
    out of both ends."""
    g = g.sort_values("phi")
    diff = float(g["s"].iloc[0] - g["s"].iloc[-1])
    var = 0.0
    for col in ("s_err", "s_sys", "s_form"):
        if col not in g:
            continue
        common = float(np.nanmin(line[col])) if np.isfinite(line[col]).any() else 0.0
        for v in (g[col].iloc[0], g[col].iloc[-1]):
            if np.isfinite(v):
                var += max(v * v - common * common, 0.0)
    return float(np.sign(diff)) if abs(diff) > math.sqrt(var) else 0.0


def _measured_lines(t):
    """(measured rows, all rows) of every line of the EOS table with two or more measured phi."""
    out = []
    for _, line in t["eos"].groupby("mu"):
        meas = line[~line["extrapolated"].astype(bool)] if "extrapolated" in line else line
        meas = meas[np.isfinite(meas["s"])]
        if len(meas) >= 2:
            out.append((meas, line))
    return out


def _s_decreasing(t):
    lines = _measured_lines(t)
    if not lines:
        return math.nan, math.nan, math.nan, "no line of equation_of_state.csv spans two phi"
    trends = [_trend(g, line) for g, line in lines]
    ok = [tr >= 0 for tr in trends]
    return (
        float(np.mean(ok)),
        0.0,
        0.0,
        (
            f"{sum(ok)} of {len(ok)} lines measured at two or more phi do not rise beyond the "
            f"error of s(loosest) - s(densest) ({sum(tr > 0 for tr in trends)} fall beyond it)"
        ),
    )


def _s_rlp_above_rcp(t):
    eos = t["eos"]
    line = eos[(eos["Z"] == eos["Z"].min()) & np.isfinite(eos["s"])]
    if len(line) < 2:
        return math.nan, math.nan, math.nan, "lowest-Z line has fewer than two rows"
    return (
        float(_trend(line, line) > 0),
        0.0,
        0.0,
        (
            "s at the lowest-Z line's phi_RLP above s at its densest phi beyond the error of the "
            "difference (1 = yes)"
        ),
    )


def _grid_half_step(phi_sorted, value):
    k = int(np.clip(np.searchsorted(phi_sorted, value), 1, len(phi_sorted) - 1))
    return 0.5 * abs(phi_sorted[k] - phi_sorted[k - 1])


def _meso_phi_x0(t):
    meso = t["meso"]
    first = meso.sort_values("X").groupby("Z").head(1)
    lo, hi = float(first["phi"].min()), float(first["phi"].max())
    return lo, hi - lo, 0.0, f"smallest X = {first['X'].min():.3g}; err = spread over Z"


def _meso_zero_entropy(t):
    crossings, grid = [], []
    for _, g in t["meso"].groupby("Z"):
        g = g.sort_values("phi")
        phi, s = g["phi"].to_numpy(float), g["s_meso"].to_numpy(float)
        k = np.nonzero(np.diff(np.sign(s)) != 0)[0]
        if k.size and np.ptp(phi) > 1e-9:
            k = k[-1]
            crossings.append(phi[k] - s[k] * (phi[k + 1] - phi[k]) / (s[k + 1] - s[k]))
            grid.append(_grid_half_step(phi, crossings[-1]))
    m, e = _mean_err(crossings)
    return (
        m,
        e,
        float(max(grid)) if grid else math.nan,
        (
            f"{len(crossings)} Z curves cross zero on the X grid "
            f"(h_z = {t['meso']['h_z'].iloc[0]:g}); linear interpolation between nodes"
        ),
    )


def _meso_s_decreasing(t):
    dec = []
    for _, g in t["meso"].groupby("Z"):
        g = g.sort_values("X")
        phi, s = g["phi"].to_numpy(float), g["s_meso"].to_numpy(float)
        order = np.argsort(phi)
        dec.append(
            bool(
                np.ptp(phi) < 1e-9 or np.all(np.diff(s[order]) <= 1e-9 * max(1.0, np.abs(s).max()))
            )
        )
    return float(np.mean(dec)), 0.0, 0.0, f"{len(dec)} Z curves of meso.csv"


#: (quantity, paper value, half its last quoted digit, tables needed, where ours comes from,
#: systematic). Each quantity is named here once.
QUANTITIES = [
    ("phi_RCP (mean phi, mu = 0)", 0.64, 0.005, ("packings",), _phi_rcp, "N"),
    ("phi_RLP (Gamma -> 0, largest mu)", 0.55, 0.005, ("packings",), _phi_rlp, "extrapolation"),
    ("Z at mu = 0 (isostatic 2d)", 6.0, 0.05, ("packings",), _z_mu0, "N"),
    ("Z at largest mu (isostatic d+1)", 4.0, 0.05, ("packings",), _z_mu_max, "N"),
    ("s(phi_RCP) / lambda (Shannon, mu = 0)", 1.1, 0.05, ("s_rcp",), _s_rcp, "face_cut_growth"),
    ("fraction of Z lines with s(phi) decreasing", 1.0, 0.0, ("eos",), _s_decreasing, "window"),
    ("s(RLP) > s(RCP) (1 = yes)", 1.0, 0.0, ("eos",), _s_rlp_above_rcp, "window"),
    ("theory phi(X -> 0), every Z", 0.634, 0.0005, ("meso",), _meso_phi_x0, "grid"),
    ("theory phi where s_meso = 0", 0.634, 0.0005, ("meso",), _meso_zero_entropy, "grid"),
    ("theory: fraction of Z with s_meso(phi) decreasing", 1.0, 0.0, ("meso",),
     _meso_s_decreasing, "grid"),
]  # fmt: skip


def deviation_sigma(deviation: float, *errors: float) -> float:
    """deviation / sqrt(sum of squared errors), NaN errors as 0; +-inf (0) for a zero total."""
    if not math.isfinite(deviation):
        return math.nan
    total = math.sqrt(sum(e * e for e in errors if math.isfinite(e)))
    if total > 0:
        return deviation / total
    return 0.0 if deviation == 0 else math.copysign(math.inf, deviation)


def compare_with_paper(
    packings: pd.DataFrame | None = None,
    eos: pd.DataFrame | None = None,
    s_rcp: dict | None = None,
    meso: pd.DataFrame | None = None,
    rlp: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """The comparison table (COMPARISON_COLUMNS) from the tables in memory (None: absent)."""
    tables = dict(packings=packings, eos=eos, s_rcp=s_rcp, meso=meso, rlp=rlp)
    rows = []
    for quantity, paper, paper_err, needs, source, systematic in QUANTITIES:
        absent = [n for n in needs if tables[n] is None or len(tables[n]) == 0]
        if absent:
            ours, err, sys, note = math.nan, math.nan, math.nan, f"{absent[0]} not available"
        else:
            ours, err, sys, note = source(tables)
        dev = ours - paper
        dsig = deviation_sigma(dev, err, sys, paper_err)
        rows.append(
            dict(
                quantity=quantity,
                paper=paper,
                paper_err=paper_err,
                ours=ours,
                ours_err=err,
                ours_sys=sys,
                deviation=dev,
                deviation_sigma=dsig,
                agrees=bool(math.isfinite(dsig) and abs(dsig) <= 2.0),
                note=f"{note}; systematic: {SYSTEMATICS[systematic]}",
            )
        )
    return pd.DataFrame(rows, columns=COMPARISON_COLUMNS)


def format_comparison(df: pd.DataFrame) -> str:
    """The comparison as a fixed-width text table (for logs and the end-of-run print)."""
    shown = df.drop(columns=["note"])
    return shown.to_string(index=False, float_format=lambda v: f"{v:.4g}")


def paper_comparison(packings, equation_of_state, s_rcp, meso, rlp, table) -> None:
    """Step ``paper_comparison``: read the result tables and ``s_rcp.json`` (paths; absent
    ones give NaN rows), write ``paper_comparison.csv`` (COMPARISON_COLUMNS) and log it."""
    from analysis.steps.s_rcp import read_s_rcp

    dfs = dict(
        packings=_read(packings, TABLE_COLUMNS["packings"], "packings.csv"),
        eos=_read(equation_of_state, TABLE_COLUMNS["eos"], "equation_of_state.csv"),
        s_rcp=read_s_rcp(s_rcp) if s_rcp is not None and Path(s_rcp).is_file() else None,
        meso=_read(meso, TABLE_COLUMNS["meso"], "meso.csv"),
        rlp=_read(rlp, TABLE_COLUMNS["rlp"], "rlp.csv"),
    )
    df = compare_with_paper(**dfs)
    inputs = dict(packings=packings, equation_of_state=equation_of_state, s_rcp=s_rcp,
                  meso=meso, rlp=rlp)  # fmt: skip
    atomic_write_csv(
        df,
        table,
        {
            "step": "paper_comparison",
            "inputs": {k: v and str(v) for k, v in inputs.items()},
            "rule": "agrees = |deviation_sigma| <= 2, deviation_sigma = (ours - paper) / "
            "sqrt(ours_err^2 + ours_sys^2 + paper_err^2)",
            "systematics": SYSTEMATICS,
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


def fig1(packings, fluctuations, fluctuation_density, equation_of_state, meso, s_rcp,
         figure, color_by: str, max_curves: int) -> None:  # fmt: skip
    """Step ``fig1``: the 2 x 3 composite of Fig. 1 from the result tables (paths; a missing
    table leaves a note in its panel) and s(phi_RCP) of ``s_rcp.json``; panel b as
    ``fluctuations.color_by`` and ``fluctuations.max_curves``."""
    from analysis.plots.figure1 import figure1
    from analysis.steps.s_rcp import read_s_rcp

    def read(path):
        if path is None or not Path(path).is_file():
            if path is not None:
                log.warning("fig1: %s not found, its panel shows a note", path)
            return None
        return pd.read_csv(path)

    record = read_s_rcp(s_rcp)
    log.info("s(phi_RCP) = %.4g (%s)", record["value"], record["source"])
    # panel b states the collapse test recorded beside the equation of state
    collapse = None
    if equation_of_state is not None and provenance_path(equation_of_state).is_file():
        collapse = read_json(provenance_path(equation_of_state)).get("sigma2_collapse")
    fig = figure1(
        packings=read(packings),
        fluctuations=read(fluctuations),
        fluctuation_density=read(fluctuation_density),
        equation_of_state=read(equation_of_state),
        meso=read(meso),
        collapse=collapse,
        s_rcp=record["value"],
        color_by=color_by,
        max_curves=max_curves,
    )
    atomic_savefig(fig, figure, dpi=150)
    log.info("wrote %s", figure)
