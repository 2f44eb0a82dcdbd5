r"""phi_RLP of one friction line by a rule that cannot impose its answer (pure core).

The paper obtains RLP "when Gamma -> 0 and phi_i < 0.55". A fit with a fixed exponent
decides the limit by the exponent (at mu = inf, version 3: beta = 0.30, 0.45, 0.60 give
0.5616, 0.5716, 0.5766), so no exponent is fixed here. Two rules, in this order:

1. ``plateau``: the values y (phi_J where every packing has one, else phi) at the loose
   end of the controlling knob x (for the rlp step: the slowest compressions, smallest
   Gamma) level off. Take the longest run of consecutive knob values that ends at the loose
   end, at least ``min_points`` long, in which every value agrees with the run's weighted
   mean within ``sigma`` combined errors, |y_k - m| <= sigma sqrt(e_k^2 + e_m^2). The limit
   is m with error e_m = (sum 1/e_k^2)^(-1/2), widened by sqrt(chi2/dof) when that exceeds
   1. A value needs its error: the standard error over its seeds (two or more), or a stated
   error; a single seed without one cannot join a plateau.
2. ``beta_free``: phi(x) = phi_RLP + a x^beta with all three free (scipy curve_fit), errors
   from the covariance (scaled by the residual scatter); it needs ``n_free`` distinct knob
   values (>= 4, so that the fit has a degree of freedom). beta and its error are reported.

If neither applies the line has no limit (rule ``none``, phi_rlp NaN, and why).

A limit is refused when a packing of the same mu, made by any protocol, is looser than it
beyond the errors of both: min(y) < phi_rlp - sigma sqrt(e^2 + s^2), s the seed-to-seed
scatter of one packing (``refuse_above_looser``, ``packing_scatter``); the row keeps the
rejected value in ``phi_rlp_fit`` and says so. Units: all dimensionless.

The table ``rlp.csv`` (``rlp_table``)
-------------------------------------
For each mu of the packings table, the packings made at that line's lowest phi_i, with the
compression rate Gamma as the knob (loose end: the smallest Gamma), give ``rlp_limit``. The
quantity is phi_J (the p -> 0 limit of rule jamming_point, error sqrt(phi_J_err^2 +
phi_J_sys^2)) when every packing of the line has one, else phi; the refusal compares like
with like, over every packing of the mu. One row per mu, columns ``RLP_COLUMNS``:

- ``mu``, ``Z`` (mean Z of the packings used), ``phi_i`` (the lowest phi_i of the line);
- ``phi_rlp``, ``phi_rlp_err`` (statistical), ``phi_rlp_sys`` (0: no exponent is varied);
- ``rule`` (plateau | beta_free | none) and ``method`` (what it found, or why not);
- ``quantity`` (phi_J | phi), ``n_packings``, ``n_points`` (knob values used),
  ``Gamma_min``, ``beta``, ``beta_err``, ``amplitude`` (beta_free only);
- ``phi_rlp_fit`` (the limit before the refusal), ``phi_loosest`` (the loosest packing of
  that mu), ``refused``.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pandas as pd
from scipy import optimize

__all__ = [
    "knob_points", "plateau", "fit_beta_free", "refuse_above_looser", "packing_scatter",
    "rlp_limit", "rlp_table", "RLP_COLUMNS", "PACKING_COLUMNS",
]  # fmt: skip

log = logging.getLogger(__name__)


def knob_points(x, y, y_err=None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One point per distinct knob value: (x, mean y, its error, number of packings).

    The error is the standard error over the packings (>= 2), combined in quadrature with
    the mean stated error when ``y_err`` is given; for a single packing, its stated error
    (NaN without one).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    e = np.full_like(y, np.nan) if y_err is None else np.asarray(y_err, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y, e = x[ok], y[ok], e[ok]
    xs = np.unique(x)
    means, errs, ns = [], [], []
    for v in xs:
        sel = x == v
        yy, ee = y[sel], e[sel]
        n = int(sel.sum())
        stated = float(np.nanmean(ee)) if np.isfinite(ee).any() else math.nan
        if n >= 2:
            se = float(np.std(yy, ddof=1) / math.sqrt(n))
            err = math.hypot(se, stated) if math.isfinite(stated) else se
        else:
            err = stated
        means.append(float(yy.mean()))
        errs.append(err)
        ns.append(n)
    return xs, np.array(means), np.array(errs), np.array(ns)


def _weighted_mean(y: np.ndarray, e: np.ndarray) -> tuple[float, float, float]:
    w = 1.0 / e**2
    m = float(np.sum(w * y) / np.sum(w))
    em = float(1.0 / math.sqrt(np.sum(w)))
    chi2 = float(np.sum(((y - m) / e) ** 2))
    return m, em, chi2


def plateau(
    x, y, y_err, *, min_points: int = 3, sigma: float = 2.0, loose_end: str = "min"
) -> dict:
    """The plateau at the loose end of the knob (module docstring, rule 1).

    x, y, y_err : (n,) one point per knob value (``knob_points``).
    loose_end : ``min`` (the loose end is the smallest x, e.g. Gamma) or ``max``.

    Returns ``found``, ``value``, ``err``, ``n_points``, ``x_range`` (lo, hi), ``chi2``.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    e = np.asarray(y_err, dtype=float)
    order = np.argsort(x)
    if loose_end == "max":
        order = order[::-1]
    elif loose_end != "min":
        raise ValueError(f"loose_end must be 'min' or 'max', got {loose_end!r}")
    x, y, e = x[order], y[order], e[order]  # loose end first
    out = {"found": False, "value": math.nan, "err": math.nan, "n_points": 0,
           "x_range": (math.nan, math.nan), "chi2": math.nan}  # fmt: skip
    best = None
    for k in range(min_points, len(x) + 1):
        yy, ee = y[:k], e[:k]
        if not np.all(np.isfinite(ee) & (ee > 0)):
            break  # a point without an error ends the run
        m, em, chi2 = _weighted_mean(yy, ee)
        if np.all(np.abs(yy - m) <= sigma * np.sqrt(ee**2 + em**2)):
            best = (k, m, em, chi2)
    if best is None:
        return out
    k, m, em, chi2 = best
    scale = math.sqrt(max(1.0, chi2 / (k - 1)))
    out.update(found=True, value=m, err=em * scale, n_points=k,
               x_range=(float(x[:k].min()), float(x[:k].max())), chi2=chi2)  # fmt: skip
    return out


def fit_beta_free(x, y, y_err=None, *, n_free: int = 4) -> dict:
    """phi = phi_RLP + a x^beta, all free (module docstring, rule 2).

    Returns ``ok``, ``phi_rlp``, ``phi_rlp_err``, ``amplitude``, ``beta``, ``beta_err``,
    ``dof`` and ``why`` (when not ok).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0)
    sig = None
    if y_err is not None:
        y_err = np.asarray(y_err, dtype=float)
        if np.all(np.isfinite(y_err[ok]) & (y_err[ok] > 0)):
            sig = y_err[ok]
    x, y = x[ok], y[ok]
    out = {"ok": False, "phi_rlp": math.nan, "phi_rlp_err": math.nan, "amplitude": math.nan,
           "beta": math.nan, "beta_err": math.nan, "dof": 0, "why": ""}  # fmt: skip
    n_x = int(np.unique(x).size)
    if n_x < max(n_free, 4):
        out["why"] = f"{n_x} distinct knob values (beta free needs at least {max(n_free, 4)})"
        return out
    b0 = 0.5
    p0 = (y.min() - 0.01, max((y.max() - y.min()) / max(x.max() ** b0, 1e-300), 1e-12), b0)
    try:
        popt, pcov = optimize.curve_fit(
            lambda g, y0, a, b: y0 + a * g**b, x, y, p0=p0, sigma=sig, absolute_sigma=False,
            bounds=([0.0, 0.0, 1e-3], [1.0, np.inf, 3.0]), maxfev=20000,
        )  # fmt: skip
    except (RuntimeError, ValueError) as exc:
        out["why"] = f"beta free did not converge ({exc})"
        return out
    err = np.sqrt(np.diag(pcov))
    if not np.all(np.isfinite(err)):
        out["why"] = "beta free: covariance not finite (the data do not fix three parameters)"
        return out
    out.update(ok=True, phi_rlp=float(popt[0]), phi_rlp_err=float(err[0]),
               amplitude=float(popt[1]), beta=float(popt[2]), beta_err=float(err[2]),
               dof=int(y.size - 3))  # fmt: skip
    return out


def refuse_above_looser(
    limit: float, limit_err: float, y_all, sigma: float, packing_err: float = 0.0
) -> tuple[bool, float]:
    """(refused, loosest y): refused when one packing is looser than the limit beyond the
    errors of both, min(y_all) < limit - sigma sqrt(limit_err^2 + packing_err^2);
    ``packing_err`` is the scatter of one packing (seed to seed)."""
    y_all = np.asarray(y_all, dtype=float)
    y_all = y_all[np.isfinite(y_all)]
    loosest = float(y_all.min()) if y_all.size else math.nan
    if not (math.isfinite(limit) and y_all.size):
        return False, loosest
    e = limit_err if math.isfinite(limit_err) else 0.0
    s = packing_err if math.isfinite(packing_err) else 0.0
    return bool(loosest < limit - sigma * math.hypot(e, s)), loosest


def packing_scatter(x, y) -> float:
    """Seed-to-seed scatter of one packing: the pooled standard deviation of y over the
    packings that share a knob value (NaN without replicas)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ss, dof = 0.0, 0
    for v in np.unique(x[np.isfinite(x)]):
        yy = y[(x == v) & np.isfinite(y)]
        if yy.size >= 2:
            ss += float(np.sum((yy - yy.mean()) ** 2))
            dof += yy.size - 1
    return math.sqrt(ss / dof) if dof else math.nan


def rlp_limit(x, y, y_err=None, y_all=None, *, min_points: int = 3, sigma: float = 2.0,
              n_free: int = 4, loose_end: str = "min") -> dict:  # fmt: skip
    """phi_RLP of one line: ``plateau``, else ``beta_free``, else ``none``; then the refusal.

    x, y, y_err : (n,) per packing: knob (e.g. Gamma), phi or phi_J, stated error or None.
    y_all : every packing of the same mu (any protocol), for the refusal (default: y).

    Returns ``phi_rlp`` (NaN when refused or none), ``phi_rlp_err``, ``phi_rlp_fit`` (the
    value before the refusal), ``rule``, ``method``, ``beta``, ``beta_err``, ``amplitude``,
    ``n_points`` (knob values in the plateau, or fitted), ``phi_loosest``, ``refused``.
    """
    xs, ym, ye, _ = knob_points(x, y, y_err)
    out = {"phi_rlp": math.nan, "phi_rlp_err": math.nan, "phi_rlp_fit": math.nan,
           "rule": "none", "method": "", "beta": math.nan, "beta_err": math.nan,
           "amplitude": math.nan, "n_points": 0, "phi_loosest": math.nan,
           "refused": False}  # fmt: skip
    pl = plateau(xs, ym, ye, min_points=min_points, sigma=sigma, loose_end=loose_end)
    if pl["found"]:
        out.update(phi_rlp=pl["value"], phi_rlp_err=pl["err"], rule="plateau",
                   n_points=pl["n_points"],
                   method=(f"plateau of {pl['n_points']} knob values "
                           f"{pl['x_range'][0]:.3g}-{pl['x_range'][1]:.3g} agreeing within "
                           f"{sigma:g} sigma"))  # fmt: skip
    else:
        bf = fit_beta_free(x, y, y_err, n_free=n_free)
        if bf["ok"]:
            out.update(phi_rlp=bf["phi_rlp"], phi_rlp_err=bf["phi_rlp_err"], rule="beta_free",
                       beta=bf["beta"], beta_err=bf["beta_err"], amplitude=bf["amplitude"],
                       n_points=int(xs.size),
                       method=(f"phi = phi_RLP + a x^beta, beta free = {bf['beta']:.3g} +- "
                               f"{bf['beta_err']:.2g} ({xs.size} knob values)"))  # fmt: skip
        else:
            out["method"] = (f"no limit: no plateau of {min_points} agreeing values at the "
                             f"loose end; {bf['why']}")  # fmt: skip
    out["phi_rlp_fit"] = out["phi_rlp"]
    scatter = packing_scatter(x, y)
    if y_err is not None and np.isfinite(np.asarray(y_err, dtype=float)).any():
        scatter = math.hypot(scatter if math.isfinite(scatter) else 0.0,
                             float(np.nanmean(np.asarray(y_err, dtype=float))))  # fmt: skip
    refused, loosest = refuse_above_looser(
        out["phi_rlp"], out["phi_rlp_err"], y if y_all is None else y_all, sigma, scatter
    )
    out["phi_loosest"] = loosest
    if refused:
        out.update(refused=True, phi_rlp=math.nan, phi_rlp_err=math.nan,
                   method=(f"refused: {out['rule']} limit {out['phi_rlp_fit']:.4f} lies above "
                           f"a measured looser packing ({loosest:.4f}) beyond {sigma:g} sigma; "
                           + out["method"]))  # fmt: skip
    return out


PACKING_COLUMNS = ["mu", "Gamma", "phi_i", "phi", "Z"]
RLP_COLUMNS = [
    "mu",
    "Z",
    "phi_rlp",
    "phi_rlp_err",
    "phi_rlp_sys",
    "rule",
    "method",
    "quantity",
    "n_packings",
    "n_points",
    "Gamma_min",
    "phi_i",
    "beta",
    "beta_err",
    "amplitude",
    "phi_rlp_fit",
    "phi_loosest",
    "refused",
]


def _quantity(sel: pd.DataFrame) -> tuple[str, np.ndarray, np.ndarray | None]:
    """phi_J (with its fit and ladder errors) when every packing has one, else phi."""
    if "phi_J" in sel and np.all(np.isfinite(sel["phi_J"].to_numpy(float))):
        err = np.hypot(sel.get("phi_J_err", 0.0), sel.get("phi_J_sys", 0.0))
        err = np.asarray(err, dtype=float)
        return "phi_J", sel["phi_J"].to_numpy(float), np.where(np.isfinite(err), err, np.nan)
    return "phi", sel["phi"].to_numpy(float), None


def rlp_table(packings: pd.DataFrame, *, min_points, sigma, n_free) -> pd.DataFrame:
    """``rlp.csv`` from the packings table in memory: one row per mu, ``RLP_COLUMNS``
    (module docstring). ``packings``: one row per packing with ``PACKING_COLUMNS`` (and
    ``phi_J``, ``phi_J_err``, ``phi_J_sys`` where measured); ``min_points``, ``sigma``,
    ``n_free``: those of ``rlp_limit``."""
    missing = [c for c in PACKING_COLUMNS if c not in packings.columns]
    if missing:
        raise ValueError(f"packings table: missing columns {missing}")
    rows = []
    for mu, line in packings.groupby("mu", sort=True):
        phi_i = float(line["phi_i"].min())
        sel = line[line["phi_i"] == phi_i]
        quantity, y, y_err = _quantity(sel)
        # the refusal compares like with like: every packing of the mu, same quantity
        y_all = line["phi_J" if quantity == "phi_J" else "phi"].to_numpy(float)
        fit = rlp_limit(sel["Gamma"].to_numpy(float), y, y_err, y_all,
                        min_points=min_points, sigma=sigma, n_free=n_free)  # fmt: skip
        rows.append({
            "mu": float(mu), "Z": float(sel["Z"].mean()), "phi_i": phi_i,
            "phi_rlp_sys": 0.0 if np.isfinite(fit["phi_rlp"]) else np.nan,
            "quantity": quantity, "n_packings": int(len(sel)),
            "Gamma_min": float(sel["Gamma"].min()), **fit,
        })  # fmt: skip
        log.info("mu=%g: phi_RLP = %.4f +- %.4f [%s, %s] from %d packings at phi_i=%g; %s",
                 mu, fit["phi_rlp"], fit["phi_rlp_err"], fit["rule"], quantity, len(sel), phi_i,
                 fit["method"])  # fmt: skip
    return pd.DataFrame(rows).reindex(columns=RLP_COLUMNS)
