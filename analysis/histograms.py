r"""Compactivity differences by overlapping histograms (pure numerical core).

McNamara, Richard, Kiesgen de Richter, Le Caer, Delannay, "Measurement of granular
entropy", PRE 80, 031301 (2009); Dean and Lefevre, PRL 90, 198301 (2003). A second
estimator of the compactivity, independent of the fluctuation density of Eq. (1).

Formula
-------
In Edwards' canonical ensemble a subsystem (a cluster of n grains) of volume W has

    P(W | X) = Omega(W) exp(-W / (lambda X)) / Z(X),

with a density of states Omega(W) that does not depend on X. For two packings of one
Z(mu) line, at compactivities X1 and X2, Omega cancels in the ratio:

    ln [P(W | X1) / P(W | X2)] = -(1/X1 - 1/X2) W / lambda + ln[Z(X2) / Z(X1)],

linear in W over the volumes both packings reach. The slope b of ln(c1/c2) against W,
c1 and c2 the histogram counts in common bins, gives

    Delta(1/X) = 1/X1 - 1/X2 = -b    (lambda = 1; W in V_g, so 1/X in 1/V_g, as Eq. (1)).

Eq. (1) predicts the same difference as the integral of dphi / (phi^2 sigma2) between the
two packings. A curved log ratio says the two histograms are not two members of one
exponential family: the fit's chi2/dof is reported.

Statistics
----------
Bins where both counts reach ``min_count`` enter a weighted straight-line fit of
y = ln(c1/c2) with var(y) = 1/c1 + 1/c2 (Poisson counts, delta method). Counts of
neighbouring cells are correlated, so the slope's error is scaled by
sqrt(max(1, chi2/dof)) (the PDG's scaling); with ``groups`` a delete-one-group jackknife
over spatial blocks of the samples is used instead (``inverse_compactivity_difference``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from analysis.settings import ConfigSection

__all__ = [
    "common_edges",
    "log_ratio_fit",
    "inverse_compactivity_difference",
    "rebin",
    "proportionality_fit",
    "eq1_difference",
    "gaussian_difference",
    "HistogramSettings",
    "OverlappingHistograms",
    "summarise",
]


def common_edges(w1, w2, bins: int) -> np.ndarray:
    """(bins + 1,) equal-width edges over the range both samples reach, [max min, min max]."""
    w1, w2 = np.asarray(w1, dtype=float), np.asarray(w2, dtype=float)
    lo, hi = max(w1.min(), w2.min()), min(w1.max(), w2.max())
    if not hi > lo:
        raise ValueError(f"the samples do not overlap (common range [{lo:.4g}, {hi:.4g}])")
    if int(bins) < 3:
        raise ValueError(f"need at least 3 bins, got {bins}")
    return np.linspace(lo, hi, int(bins) + 1)


def rebin(edges_from, counts, edges_to) -> np.ndarray:
    """Counts (K,) of bins ``edges_from`` (K + 1,) moved to bins ``edges_to`` by bin centre.

    Each source bin's count goes whole to the target bin that holds its centre (centres
    outside ``edges_to`` are dropped). Exact when the target bins are unions of source bins;
    otherwise it blurs the histogram by at most one source bin width.
    """
    e = np.asarray(edges_from, dtype=float)
    centres = 0.5 * (e[1:] + e[:-1])
    out, _ = np.histogram(centres, np.asarray(edges_to, dtype=float),
                          weights=np.asarray(counts, dtype=float))  # fmt: skip
    return out


def log_ratio_fit(edges, counts1, counts2, min_count: float) -> dict:
    """Straight-line fit of ln(c1/c2) against the bin centre W (module docstring).

    Parameters
    ----------
    edges : (K + 1,) common bin edges (V_g); counts1, counts2 : (K,) counts of the two
        packings in them (need not be integers after rebinning); min_count : smallest count
        of either packing for a bin to enter.

    Returns
    -------
    dict: ``delta_inv_x`` = -slope = 1/X1 - 1/X2 (1/V_g), ``delta_inv_x_err`` (the fit's
    error scaled by sqrt(max(1, chi2/dof))), ``delta_inv_x_err_raw``, ``intercept``,
    ``chi2``, ``dof``, ``n_bins`` (bins used), ``w`` and ``y``, ``y_err`` (used bins).
    NaN values (and n_bins < 3) when fewer than 3 bins qualify.
    """
    edges = np.asarray(edges, dtype=float)
    c1, c2 = np.asarray(counts1, dtype=float), np.asarray(counts2, dtype=float)
    if not (c1.shape == c2.shape == (edges.size - 1,)):
        raise ValueError("counts1, counts2 must have one entry per bin of edges")
    w = 0.5 * (edges[1:] + edges[:-1])
    ok = (c1 >= min_count) & (c2 >= min_count) & (c1 > 0) & (c2 > 0)
    nan = float("nan")
    out = {"delta_inv_x": nan, "delta_inv_x_err": nan, "delta_inv_x_err_raw": nan,
           "intercept": nan, "chi2": nan, "dof": 0, "n_bins": int(ok.sum()),
           "w": w[ok], "y": np.zeros(0), "y_err": np.zeros(0)}  # fmt: skip
    if ok.sum() < 3:
        return out
    y = np.log(c1[ok] / c2[ok])
    var = 1.0 / c1[ok] + 1.0 / c2[ok]
    (slope, icpt), cov = np.polyfit(w[ok], y, 1, w=1.0 / np.sqrt(var), cov="unscaled")
    chi2 = float(np.sum((y - (slope * w[ok] + icpt)) ** 2 / var))
    dof = int(ok.sum() - 2)
    raw = float(np.sqrt(cov[0, 0]))
    out.update(
        delta_inv_x=float(-slope),
        delta_inv_x_err=raw * float(np.sqrt(max(1.0, chi2 / dof))),
        delta_inv_x_err_raw=raw,
        intercept=float(icpt),
        chi2=chi2,
        dof=dof,
        y=y,
        y_err=np.sqrt(var),
    )
    return out


def inverse_compactivity_difference(
    w1, w2, bins: int, min_count: float, groups1=None, groups2=None
) -> dict:
    """1/X1 - 1/X2 from two samples of subsystem volumes (V_g) by overlapping histograms.

    Parameters
    ----------
    w1, w2 : (M1,), (M2,) volumes of the subsystems (e.g. clusters of n grains) of the two
        packings, in V_g.
    bins : number of common bins over the range both samples reach (``common_edges``).
    min_count : see ``log_ratio_fit``.
    groups1, groups2 : (M1,), (M2,) integer group (spatial block) of each sample, or None.
        With groups, the error is a delete-one-group jackknife (group g removed from both
        samples at once, the bins held fixed), which keeps the correlation of samples
        within a block; the two packings are independent, so pairing their groups by
        label is a choice that does not bias the error.

    Returns the dict of ``log_ratio_fit`` plus ``edges`` and, with groups,
    ``delta_inv_x_err`` replaced by the jackknife error (``delta_inv_x_err_fit`` keeps the
    scaled fit error) and ``n_groups``.
    """
    w1, w2 = np.asarray(w1, dtype=float), np.asarray(w2, dtype=float)
    edges = common_edges(w1, w2, bins)
    c1, _ = np.histogram(w1, edges)
    c2, _ = np.histogram(w2, edges)
    res = log_ratio_fit(edges, c1, c2, min_count)
    res["edges"] = edges
    if groups1 is None or groups2 is None:
        return res
    g1, g2 = np.asarray(groups1), np.asarray(groups2)
    labels = np.union1d(np.unique(g1), np.unique(g2))
    if labels.size < 2:
        raise ValueError("need at least 2 groups for the jackknife")
    reps = []
    for g in labels:
        a, _ = np.histogram(w1[g1 != g], edges)
        b, _ = np.histogram(w2[g2 != g], edges)
        reps.append(log_ratio_fit(edges, a, b, min_count)["delta_inv_x"])
    reps = np.asarray(reps)
    k = labels.size
    res["delta_inv_x_err_fit"] = res["delta_inv_x_err"]
    res["delta_inv_x_err"] = float(np.sqrt((k - 1) / k * np.sum((reps - np.nanmean(reps)) ** 2)))
    res["n_groups"] = int(k)
    return res


def proportionality_fit(x, y, x_err, y_err, n_iter: int = 5) -> dict:
    """Fit y = R x through the origin with errors on both (effective variance).

    x, y, x_err, y_err : (K,) (e.g. Eq. (1)'s and the histograms' Delta(1/X) of K pairs).
    Weights w = 1/(y_err^2 + R^2 x_err^2), iterated ``n_iter`` times from R = 1;
    R = sum w x y / sum w x^2, err = 1/sqrt(sum w x^2) scaled by sqrt(max(1, chi2/dof)),
    chi2 = sum w (y - R x)^2, dof = K - 1. Pairs with a non-finite entry are left out.
    Returns ``R``, ``R_err``, ``R_err_raw``, ``chi2``, ``dof``, ``n``.
    """
    x, y, xe, ye = (np.asarray(a, dtype=float) for a in (x, y, x_err, y_err))
    xe, ye = np.where(np.isfinite(xe), xe, 0.0), ye
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(ye) & ((ye > 0) | (xe > 0))
    x, y, xe, ye = x[ok], y[ok], xe[ok], ye[ok]
    nan = float("nan")
    if x.size < 1 or not np.any(x != 0):
        return {"R": nan, "R_err": nan, "R_err_raw": nan, "chi2": nan, "dof": 0,
                "n": int(x.size)}  # fmt: skip
    r = 1.0
    for _ in range(int(n_iter)):
        w = 1.0 / (ye**2 + r**2 * xe**2)
        r = float(np.sum(w * x * y) / np.sum(w * x * x))
    w = 1.0 / (ye**2 + r**2 * xe**2)
    raw = float(1.0 / np.sqrt(np.sum(w * x * x)))
    chi2 = float(np.sum(w * (y - r * x) ** 2))
    dof = int(x.size - 1)
    scale = np.sqrt(max(1.0, chi2 / dof)) if dof > 0 else 1.0
    return {"R": r, "R_err": raw * float(scale), "R_err_raw": raw, "chi2": chi2, "dof": dof,
            "n": int(x.size)}  # fmt: skip


def eq1_difference(phi, X, X_err, X_sys, phi1: float, phi2: float) -> tuple:
    """Eq. (1)'s 1/X(phi1) - 1/X(phi2) on one line's grid, with its errors.

    phi, X, X_err : (K,) the line's grid (X = inf at phi_RLP, 1/X = 0 there); X_sys : (K,)
    the line's systematic errors of X combined in quadrature (0 where none). 1/X is
    interpolated linearly in phi; the errors are |Delta| times the relative errors X_err/X
    (statistical) and X_sys/X (systematic) at the pair's mid phi. Returns (Delta, stat,
    sys) in 1/V_g; NaN for a pair outside the grid (Eq. (1) is not extrapolated).
    """
    order = np.argsort(np.asarray(phi, dtype=float))
    phi = np.asarray(phi, dtype=float)[order]
    X = np.asarray(X, dtype=float)[order]
    X_err = np.asarray(X_err, dtype=float)[order]
    X_sys = np.nan_to_num(np.asarray(X_sys, dtype=float)[order])
    if not (phi[0] <= min(phi1, phi2) and max(phi1, phi2) <= phi[-1]):
        return math.nan, math.nan, math.nan
    inv = np.where(np.isinf(X), 0.0, 1.0 / X)
    delta = float(np.interp(phi1, phi, inv) - np.interp(phi2, phi, inv))
    mid = 0.5 * (phi1 + phi2)
    fin = np.isfinite(X)
    x_mid = float(np.interp(mid, phi[fin], X[fin]))
    rel = float(np.interp(mid, phi[fin], X_err[fin])) / x_mid
    sys = float(np.interp(mid, phi[fin], X_sys[fin])) / x_mid
    return delta, abs(delta) * rel, abs(delta) * sys


def gaussian_difference(n: int, phi1: float, phi2: float, var1: float, var2: float) -> float:
    """n (1/phi2 - 1/phi1) / var(W_n): the Delta(1/X) of two Gaussian histograms of W_n with
    means n/phi (V_g) and the pair's mean variance var(W_n) (V_g^2). At large n, where W_n
    is Gaussian, the log-ratio slope reduces to this, the finite difference of Eq. (1) with
    sigma2 = var(W_n)/n; at n = 1 it is the single cell's own compactivity."""
    return n * (1.0 / phi2 - 1.0 / phi1) / (0.5 * (var1 + var2))


@dataclass(frozen=True)
class HistogramSettings(ConfigSection):
    """The ``overlapping_histograms`` config section (schema: workflow/schemas/
    config.schema.yaml, the one home of its defaults)."""

    SECTION = "overlapping_histograms"

    bins: int
    min_count: float
    z_max: float


#: Columns of overlapping_histograms.csv (declared with units in analysis.tables).
PAIR_COLUMNS = [
    "mu", "sp_1", "sp_2", "phi_1", "phi_2", "n", "delta_inv_x", "delta_inv_x_err",
    "chi2_dof", "n_bins", "delta_inv_x_eq1", "delta_inv_x_eq1_err", "delta_inv_x_eq1_sys",
    "z", "delta_inv_x_gauss",
]  # fmt: skip


class OverlappingHistograms:
    """Delta(1/X) of neighbouring packings of each Z(mu) line from the histograms of W_n,
    against Eq. (1): ``OverlappingHistograms(settings).compute(samples, packings, eos,
    rcp_state) -> (table, summary)``.

    samples : {sp: (n (M,), block (M,), W (M,))}, the n-cluster volumes (V_g) of every seed
    with its spatial block (``analysis.fluctuations.PackingFluctuations``); packings : table
    with ``sp``, ``mu``, ``phi``; eos : the equation of state (``mu``, ``phi``, ``X``,
    ``X_err``, and ``X_sys``, ``X_form``, ``X_gas`` where present); rcp_state : the
    equation of state's RCP state (``inv_X_slope``, ``inv_X_slope_err``: d(1/X)/dphi of the
    mu = 0 packings) or None.

    Along every line the packings are sorted by phi; for each neighbouring pair (1 the
    denser) and each n that both have, ``inverse_compactivity_difference`` over ``bins``
    common bins gives Delta(1/X) = 1/X1 - 1/X2, its error the larger of the delete-one-block
    jackknife (samples of one block removed from both packings: clusters of nearby seeds
    overlap) and the fit's chi2-scaled error. Eq. (1)'s prediction is ``eq1_difference``
    on the line's grid; on the RCP state (mu = 0, no line) d(1/X)/dphi (phi1 - phi2).
    """

    def __init__(self, settings):
        self.settings = HistogramSettings.from_config(settings)

    def _eq1(self, eos_line, rcp, mu, phi1, phi2):
        if len(eos_line) > 1:
            sys_cols = [c for c in ("X_sys", "X_form", "X_gas") if c in eos_line]
            sys = np.sqrt(sum(np.nan_to_num(eos_line[c].to_numpy(float)) ** 2
                              for c in sys_cols)) if sys_cols else 0.0 * eos_line["X"]  # fmt: skip
            return eq1_difference(eos_line["phi"], eos_line["X"], eos_line["X_err"], sys,
                                  phi1, phi2)  # fmt: skip
        if float(mu) == 0.0 and rcp:
            return (rcp["inv_X_slope"] * (phi1 - phi2),
                    rcp["inv_X_slope_err"] * abs(phi1 - phi2), 0.0)  # fmt: skip
        return math.nan, math.nan, math.nan

    def _pair(self, s1, s2, n):
        st = self.settings
        (n1, b1, w1), (n2, b2, w2) = s1, s2
        a, b = n1 == n, n2 == n
        w1, w2, b1, b2 = w1[a], w2[b], b1[a], b2[b]
        ok1, ok2 = np.isfinite(w1), np.isfinite(w2)
        w1, w2, b1, b2 = w1[ok1], w2[ok2], b1[ok1], b2[ok2]
        groups = (b1, b2) if np.union1d(b1, b2).size >= 2 else (None, None)
        try:
            res = inverse_compactivity_difference(w1, w2, st.bins, st.min_count, *groups)
        except ValueError:  # no common range
            res = log_ratio_fit(np.linspace(0, 1, 4), np.zeros(3), np.zeros(3), st.min_count)
        err = res["delta_inv_x_err"]
        if "delta_inv_x_err_fit" in res:
            err = float(np.nanmax([err, res["delta_inv_x_err_fit"]]))
        var = (float(np.var(w1, ddof=1)), float(np.var(w2, ddof=1)))
        return res, err, var

    def compute(self, samples: dict, packings, eos, rcp_state=None):
        import pandas as pd

        rows = []
        for mu, line in packings.sort_values("phi").groupby("mu"):
            line = line[line["sp"].isin(list(samples))]
            eos_line = eos[eos["mu"] == mu]
            pairs = zip(line.iloc[1:].iterrows(), line.iloc[:-1].iterrows(), strict=True)
            for (_, a), (_, b) in pairs:
                s1, s2 = samples[a["sp"]], samples[b["sp"]]
                phi1, phi2 = float(a["phi"]), float(b["phi"])
                d_eq1, e_eq1, s_eq1 = self._eq1(eos_line, rcp_state, mu, phi1, phi2)
                for n in np.intersect1d(np.unique(s1[0]), np.unique(s2[0])):
                    res, err, var = self._pair(s1, s2, n)
                    total = math.sqrt(err**2 + e_eq1**2 + s_eq1**2)
                    rows.append({
                        "mu": mu, "sp_1": a["sp"], "sp_2": b["sp"], "phi_1": phi1,
                        "phi_2": phi2, "n": int(n), "delta_inv_x": res["delta_inv_x"],
                        "delta_inv_x_err": err,
                        "chi2_dof": res["chi2"] / res["dof"] if res["dof"] else math.nan,
                        "n_bins": res["n_bins"], "delta_inv_x_eq1": d_eq1,
                        "delta_inv_x_eq1_err": e_eq1, "delta_inv_x_eq1_sys": s_eq1,
                        "z": (res["delta_inv_x"] - d_eq1) / total if total > 0 else math.nan,
                        "delta_inv_x_gauss": gaussian_difference(int(n), phi1, phi2, *var),
                    })  # fmt: skip
        table = pd.DataFrame(rows, columns=PAIR_COLUMNS)
        return table, summarise(table, self.settings.z_max)


def _agreement(t, z_max: float) -> dict:
    eq1_err = np.hypot(t["delta_inv_x_eq1_err"], t["delta_inv_x_eq1_sys"])
    r = proportionality_fit(t["delta_inv_x_eq1"], t["delta_inv_x"], eq1_err,
                            t["delta_inv_x_err"])  # fmt: skip
    z = t["z"].to_numpy(float)
    r["n_within"] = int(np.sum(np.abs(z[np.isfinite(z)]) <= z_max))
    r["n_pairs"] = int(np.isfinite(z).sum())
    return r


def _summary_at(t, z_max: float) -> dict:
    frictional = t[t["mu"] != 0]
    gauss = proportionality_fit(frictional["delta_inv_x_gauss"], frictional["delta_inv_x"],
                                0.0 * frictional["delta_inv_x"],
                                frictional["delta_inv_x_err"])  # fmt: skip
    return {
        "all": _agreement(t, z_max) if len(t) else None,
        "frictional": _agreement(frictional, z_max) if len(frictional) else None,
        "lines": {str(mu): _agreement(g, z_max) for mu, g in t.groupby("mu")},
        "gauss_frictional": gauss,
    }


def summarise(table, z_max: float) -> dict:
    """Agreement of the histograms with Eq. (1), for each cluster size n (``by_n``) and at
    the largest n (the headline, the top-level keys): the slope R of Delta_hist = R Delta_Eq1
    through the origin (``proportionality_fit``) per line, over the frictional lines and
    over all pairs, the pairs within z_max, and R against ``gaussian_difference``."""
    by_n = {str(int(n)): _summary_at(t, z_max) for n, t in table.groupby("n")}
    n_top = int(table["n"].max()) if len(table) else None
    head = by_n[str(n_top)] if n_top is not None else _summary_at(table, z_max)
    return {
        "rule": "Delta_hist = R Delta_Eq1 through the origin (effective variance, error scaled "
        "by sqrt(max(1, chi2/dof))); R = 1 when the two estimators agree; headline at the "
        "largest cluster size n",
        "z_max": float(z_max),
        "n": n_top,
        **head,
        "by_n": by_n,
    }
