r"""The jamming point of one packing as p -> 0: Hertz fits to a pressure ladder (pure core).

A jammed packing of Hertz spheres at reduced pressure p* = p/G sits above its jamming point
by an amount that follows from the contact law alone: a contact force grows as
delta^(3/2), so the pressure as (phi - phi_J)^(3/2) and the contact stiffness as
p^(1/3). Hence, near jamming,

    phi(p*) = phi_J + c  p*^(2/3),        Z(p*) = Z_J + c' p*^(1/3).

The exponents 2/3 and 1/3 are those of the Hertz law (theory, not another study's fit); c
and c' are fitted. The ladder (lammps_inputs/jamming_point.in) gives rungs (p*_k, phi_k,
Z_k) on the unloading branch: relaxed states at fixed volume after affine dilations from
the packing's own restart (its tangential contact history included).

Why a ladder and not a bisection on jammed / unjammed. A bisection at fixed volume finds
phi_J alone, to its step, while Z at the threshold is undefined (contacts open as p -> 0,
the last rung before unjamming has Z fluctuating by the rattlers); and every trial state of
a frictional packing changes its contact history, so the bracket is not one packing's. The
ladder gives phi_J and Z_J from the same rungs, tests the Hertz form by its residuals, and
its errors come from the fit.

Errors
------
- ``*_err``: the statistical error of the intercept from the fit covariance (residual
  scatter, ``absolute_sigma=False``; with two rungs the fit is exact and the error is NaN).
- ``*_sys``: the ladder choice, the largest change of the intercept when one rung is left
  out (leave-one-out over the fitted rungs, at least 3 rungs kept).
- ``phi_J_free``, ``phi_exponent_free``: phi_J with the exponent free (3 parameters);
  ``phi_J_free - phi_J`` is a systematic of the fixed exponent, reported beside it.

Too few rungs for a fit (the packing unjams within one or two rungs of its own pressure):
phi_J is bracketed instead (``jamming_bracket``), between the lowest jammed rung and the
rung that unjammed, as a bisection would bracket it; Z_J is then not defined (NaN).
Units: phi, Z dimensionless; p* = p/G.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize

__all__ = [
    "HERTZ_PHI_EXPONENT",
    "HERTZ_Z_EXPONENT",
    "power_law_limit",
    "jamming_point",
    "jamming_bracket",
]

#: phi - phi_J ~ p^(2/3) and Z - Z_J ~ p^(1/3): Hertz contacts, force ~ overlap^(3/2).
HERTZ_PHI_EXPONENT = 2.0 / 3.0
HERTZ_Z_EXPONENT = 1.0 / 3.0


def _linear_limit(u: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Least squares y = y0 + a u; returns (y0, its standard error, a)."""
    A = np.vstack([np.ones_like(u), u]).T
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    dof = len(y) - 2
    if dof <= 0:
        return float(coef[0]), math.nan, float(coef[1])
    resid = y - A @ coef
    s2 = float(resid @ resid) / dof
    cov = s2 * np.linalg.inv(A.T @ A)
    return float(coef[0]), float(math.sqrt(cov[0, 0])), float(coef[1])


def power_law_limit(p, y, exponent: float) -> dict:
    """Fit y = y0 + a p^exponent (exponent fixed) over the rungs; the p -> 0 limit y0.

    Parameters: p (n,) reduced pressures > 0; y (n,) the quantity; exponent > 0.
    Returns ``limit``, ``limit_err`` (fit covariance), ``limit_sys`` (leave-one-out, NaN
    below 4 rungs), ``amplitude`` (a), ``n`` rungs.
    """
    p = np.asarray(p, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(p) & np.isfinite(y) & (p > 0)
    p, y = p[ok], y[ok]
    out = {"limit": math.nan, "limit_err": math.nan, "limit_sys": math.nan,
           "amplitude": math.nan, "n": int(p.size)}  # fmt: skip
    if p.size < 2:
        return out
    u = p**exponent
    y0, err, a = _linear_limit(u, y)
    out.update(limit=y0, limit_err=err, amplitude=a)
    if p.size >= 4:
        loo = [_linear_limit(np.delete(u, k), np.delete(y, k))[0] for k in range(p.size)]
        out["limit_sys"] = float(np.max(np.abs(np.asarray(loo) - y0)))
    return out


def _free_exponent(p: np.ndarray, phi: np.ndarray, start: float) -> tuple[float, float]:
    """phi = phi_J + c p^a with a free; returns (phi_J, a), NaNs if the fit fails."""
    if p.size < 4:
        return math.nan, math.nan
    c0 = (phi.max() - phi.min()) / max(p.max() ** start - p.min() ** start, 1e-300)
    try:
        popt, _ = optimize.curve_fit(
            lambda x, y0, c, a: y0 + c * x**a,
            p,
            phi,
            p0=(phi.min() - 0.1 * (phi.max() - phi.min()), c0, start),
            bounds=([0.0, 0.0, 0.05], [1.0, np.inf, 3.0]),
            maxfev=20000,
        )
    except (RuntimeError, ValueError):
        return math.nan, math.nan
    return float(popt[0]), float(popt[2])


def jamming_point(p, phi, Z: dict[str, np.ndarray] | None = None, *, min_rungs: int = 3) -> dict:
    """phi_J and Z_J (for every rattler rule in ``Z``) from the unloading rungs.

    Parameters
    ----------
    p : (n,) reduced pressures p* of the settled, jammed unloading rungs.
    phi : (n,) their volume fractions.
    Z : {name: (n,) coordination of each rung}, e.g. {"Z": ..., "Z_rattler4": ...}; each
        gives ``<name>_J``, ``<name>_J_err``, ``<name>_J_sys``.
    min_rungs : fewer rungs give NaN limits (``method`` says why).

    Returns
    -------
    dict with ``phi_J``, ``phi_J_err``, ``phi_J_sys``, ``phi_J_free``,
    ``phi_exponent_free``, ``phi_J_c`` (c), the Z limits, ``n_rungs``, ``p_min_rung``,
    ``p_max_rung`` and ``method``.
    """
    p = np.asarray(p, dtype=float)
    phi = np.asarray(phi, dtype=float)
    Z = {k: np.asarray(v, dtype=float) for k, v in (Z or {}).items()}
    out = {"n_rungs": int(p.size),
           "p_min_rung": float(p.min()) if p.size else math.nan,
           "p_max_rung": float(p.max()) if p.size else math.nan}  # fmt: skip
    keys = ["phi_J", *(f"{k}_J" for k in Z)]
    for key in keys:
        out.update({key: math.nan, f"{key}_err": math.nan, f"{key}_sys": math.nan})
    out.update(phi_J_free=math.nan, phi_exponent_free=math.nan, phi_J_c=math.nan)
    if p.size < min_rungs:
        out["method"] = f"no fit: {p.size} settled unloading rungs (at least {min_rungs})"
        return out
    fit = power_law_limit(p, phi, HERTZ_PHI_EXPONENT)
    out.update(phi_J=fit["limit"], phi_J_err=fit["limit_err"], phi_J_sys=fit["limit_sys"],
               phi_J_c=fit["amplitude"])  # fmt: skip
    for k, z in Z.items():
        fz = power_law_limit(p, z, HERTZ_Z_EXPONENT)
        out.update({f"{k}_J": fz["limit"], f"{k}_J_err": fz["limit_err"],
                    f"{k}_J_sys": fz["limit_sys"]})  # fmt: skip
    out["phi_J_free"], out["phi_exponent_free"] = _free_exponent(p, phi, HERTZ_PHI_EXPONENT)
    out["method"] = (
        f"Hertz fits phi = phi_J + c p*^(2/3), Z = Z_J + c' p*^(1/3) over {p.size} unloading "
        f"rungs, p* = {p.min():.2g}-{p.max():.2g}"
    )
    return out


def jamming_bracket(phi_jammed: float, phi_unjammed: float) -> dict:
    """phi_J bracketed by the ladder: it lies between the densest rung that unjammed,
    ``phi_unjammed``, and the lowest jammed one, ``phi_jammed`` (the unloading lowers phi
    monotonically). Returns ``phi_J`` (the midpoint) and ``phi_J_sys`` (the half-width, a
    two-sided bound: nothing places phi_J within the bracket), NaN unless
    phi_unjammed <= phi_jammed are both finite.
    """
    lo, hi = float(phi_unjammed), float(phi_jammed)
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
        return {"phi_J": math.nan, "phi_J_sys": math.nan}
    return {"phi_J": 0.5 * (lo + hi), "phi_J_sys": 0.5 * (hi - lo)}
