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

The ladder as a whole (``rung_coordination``, ``fit_ladder``, ``ladder_record``)
-------------------------------------------------------------------------------
- Z of a rung (``rung_coordination``): from its contact dump, each pair once, the
  force-carrying contacts (f_n > force_tol <f_n>, ``analysis.packing.force_carrying``), Z
  after rattler removal under the packing's own rule (``min_contacts``) and under both rules
  of ``analysis.packing.RATTLER_RULES`` (``Z_COLUMNS``).
- The fits (``fit_ladder``): ``jamming_point`` over the settled, jammed unloading rungs; the
  unjammed bound ``phi_unjammed`` = phi of the densest rung with p* < p_floor (NaN if none;
  the deck bisects an unjamming dilation back from the last jammed rung to a phi step of
  ``bisect_dphi`` = 1e-4, so a ladder may hold several unjammed rungs).
  An extrapolated phi_J below it has the gap phi_unjammed - phi_J added to ``phi_J_sys``
  (phi_J_sys = max(phi_J_sys, gap)); with too few rungs phi_J is bracketed
  (``jamming_bracket``) between the lowest jammed unloading rung, or the top loading rung
  when the first dilation already unjammed, and ``phi_unjammed``.
- The record (``ladder_record``): ``sp``, the fits, ``jamming_point_wall_s``, ``md_steps``
  (MD steps from the first rung to the last), the settings and criteria, ``ladder_stop``
  (why the ladder ended, one of ``LADDER_STOPS``) and ``bisection_complete`` (False when
  the ladder ended with a bisection still due, ``ladder_stop`` = "max_bisections");
  ``nan_record`` (neither of the two) when the ladder is not run. ``JAMMING_POINT_COLUMNS``
  are the keys packings.csv takes from it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy import optimize

from analysis.packing import coordination, coordination_rules, force_carrying
from analysis.tables import JAMMING_POINT_COLUMNS  # what packings.csv takes from the record

__all__ = [
    "HERTZ_PHI_EXPONENT",
    "HERTZ_Z_EXPONENT",
    "Z_COLUMNS",
    "JAMMING_POINT_COLUMNS",
    "LADDER_STOPS",
    "power_law_limit",
    "jamming_point",
    "jamming_bracket",
    "rung_coordination",
    "fit_ladder",
    "ladder_record",
    "nan_record",
]

#: phi - phi_J ~ p^(2/3) and Z - Z_J ~ p^(1/3): Hertz contacts, force ~ overlap^(3/2).
HERTZ_PHI_EXPONENT = 2.0 / 3.0
HERTZ_Z_EXPONENT = 1.0 / 3.0
#: Z columns of the ladder: the packing's own rattler rule, then both rules.
Z_COLUMNS = ("Z", "Z_rattler2", "Z_rattler4")
#: Why a ladder ended, the ``ladder_stop`` of its record: the reason the deck's last run
#: wrote (lammps_inputs/jamming_point.in, ladder_stop.txt), or the step's limit on the runs.
LADDER_STOPS = {
    "p_stop": "an unloading rung at p* <= p_stop, with min_rungs settled unloading rungs",
    "max_rungs": "the deck's max_rungs rungs reached first (also while a bisection was due)",
    "unjammed": "the packing unjammed within bisect_dphi of the last jammed rung (or at rung 0)",
    "max_bisections": "still bisecting after MAX_BISECTIONS (analysis.steps.jamming_point)",
}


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


def rung_coordination(
    ids, normal_force, n_particles: int, force_tol: float, min_contacts: int
) -> dict[str, float]:
    """Z of one rung from its contact dump.

    Parameters
    ----------
    ids : (m, 2) atom ids 1..N of the dumped pairs (a pair may appear twice, in either
        order: it is counted once, at its first appearance).
    normal_force : (m,) their normal forces f_n (any unit: only f_n / <f_n> enters).
    n_particles : N; force_tol : a contact carries force when f_n > force_tol <f_n>;
    min_contacts : the packing's rattler rule.

    Returns ``n_contacts`` (force-carrying pairs), ``Z`` (the packing's rule),
    ``Z_rattler2``, ``Z_rattler4``. Raises ``ValueError`` for an id outside 1..N.
    """
    ids = np.asarray(ids)
    if len(ids) == 0:
        pairs, fn = np.zeros((0, 2), dtype=np.int64), np.zeros(0)
    else:
        pairs = np.sort(ids.astype(np.int64) - 1, axis=1)
        fn = np.asarray(normal_force, dtype=float)
        if pairs.min() < 0 or pairs.max() >= n_particles:
            raise ValueError(f"atom ids outside 1..{n_particles}")
        _, first = np.unique(pairs, axis=0, return_index=True)
        first = np.sort(first)
        pairs, fn = pairs[first], fn[first]
    carrying = force_carrying(pairs, fn, force_tol)
    rules = coordination_rules(carrying, n_particles)
    return {
        "n_contacts": len(carrying),
        "Z": coordination(carrying, n_particles, min_contacts)["Z"],
        "Z_rattler2": rules["Z_rattler2"],
        "Z_rattler4": rules["Z_rattler4"],
    }


def fit_ladder(ladder: Mapping[str, Any], min_rungs: int) -> dict:
    """The Hertz fits over the settled, jammed unloading rungs, and the unjammed bound.

    ladder : {column: (rungs,) array} in rung order (a DataFrame is such a mapping) with
        ``branch`` (load | unload), ``pstar``, ``phi``, ``settled``, ``jammed`` (bool) and
        ``Z_COLUMNS``. Returns the dict of ``jamming_point`` with ``phi_unjammed``, the
        unjammed gap or the bracket applied (module docstring; ``method`` says which).
    """
    phi = np.asarray(ladder["phi"])
    settled = np.asarray(ladder["settled"], dtype=bool)
    jammed = np.asarray(ladder["jammed"], dtype=bool)
    branch = np.asarray(ladder["branch"])
    sel = (branch == "unload") & settled & jammed
    fit = jamming_point(
        np.asarray(ladder["pstar"])[sel],
        phi[sel],
        {k: np.asarray(ladder[k])[sel] for k in Z_COLUMNS},
        min_rungs=min_rungs,
    )
    unjammed = phi[~jammed]
    # the densest rung that unjammed (a bisected ladder has several): the tightest bound
    fit["phi_unjammed"] = float(unjammed.max()) if len(unjammed) else math.nan
    if not math.isfinite(fit["phi_J"]):
        return _bracketed(fit, phi[sel], phi[(branch == "load") & settled & jammed])
    # The packing unjammed at phi_unjammed: phi_J cannot lie below it. A Hertz extrapolation
    # that does (the approach to p = 0 of a frictional packing is not Hertzian all the way)
    # has the gap added to its systematic, and the method says so.
    gap = fit["phi_unjammed"] - fit["phi_J"]
    if math.isfinite(gap) and gap > 0:
        fit["phi_J_sys"] = max(fit["phi_J_sys"] if math.isfinite(fit["phi_J_sys"]) else 0.0, gap)
        fit["method"] += (
            f"; the extrapolation lies {gap:.2g} below the phi where the ladder unjammed "
            f"({fit['phi_unjammed']:.6f}): that gap is in phi_J_sys"
        )
    return fit


def _bracketed(fit: dict, phi_sel: np.ndarray, phi_top: np.ndarray) -> dict:
    """Too few rungs for the Hertz fit: phi_J bracketed by the ladder, Z_J undefined. The
    upper bound is the lowest jammed unloading rung (phi ``phi_sel``), or, when the first
    dilation from the top of the ladder already unjammed, that top rung (the last of the
    settled, jammed loading rungs ``phi_top``: the state it was dilated from); the lower
    bound is ``phi_unjammed``. ``fit`` unchanged when neither exists."""
    upper = phi_sel if len(phi_sel) else phi_top[-1:]
    if not len(upper):
        return fit
    bracket = jamming_bracket(float(upper.min()), fit["phi_unjammed"])
    if math.isfinite(bracket["phi_J"]):
        fit.update(bracket)
        fit["method"] += (
            f"; phi_J bracketed between the lowest jammed "
            f"{'unloading' if len(phi_sel) else 'top'} rung ({upper.min():.6f}) and "
            f"the unjammed one ({fit['phi_unjammed']:.6f})"
        )
    return fit


def ladder_record(
    sp: str,
    ladder: Mapping[str, Any],
    *,
    min_rungs: int,
    wall_s: float,
    settings: Mapping[str, Any],
    criteria: Mapping[str, Any],
    ladder_stop: str,
) -> dict:
    """The ``jamming_point.json`` record of one ladder (without ``versions``, the step's):
    ``sp``, ``fit_ladder``, ``jamming_point_wall_s`` (wall_s, seconds), ``md_steps`` (the
    span of the ladder's ``step`` column), ``settings`` and ``criteria`` (copies),
    ``ladder_stop`` (why the ladder ended, a key of ``LADDER_STOPS``; ValueError for
    another) and ``bisection_complete`` (False for ``ladder_stop`` = "max_bisections": the
    ladder ended still asking for a bisection, so that its last unjamming dilation is wider
    than bisect_dphi and phi_unjammed a looser bound than the ladder aims at; ``method``
    then says so)."""
    if ladder_stop not in LADDER_STOPS:
        raise ValueError(f"ladder_stop {ladder_stop!r} is not one of {list(LADDER_STOPS)}")
    bisected = ladder_stop != "max_bisections"
    step = np.asarray(ladder["step"])
    fit = fit_ladder(ladder, min_rungs)
    if not bisected:
        fit["method"] += (
            "; bisection incomplete: the last unjamming dilation is wider than bisect_dphi"
        )
    return {
        "sp": sp,
        **fit,
        "jamming_point_wall_s": wall_s,
        "md_steps": int(step.max() - step.min()),
        "settings": dict(settings),
        "criteria": dict(criteria),
        "ladder_stop": ladder_stop,
        "bisection_complete": bisected,
    }


def nan_record(sp: str, reason: str) -> dict:
    """The record of a ladder not run: ``JAMMING_POINT_COLUMNS`` NaN, ``method`` = reason."""
    return {"sp": sp, **{c: math.nan for c in JAMMING_POINT_COLUMNS}, "method": reason}
