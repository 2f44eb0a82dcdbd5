"""Structural homogeneity diagnostics of a periodic packing (pure numerical core).

Two numbers judge whether a packing (or a gas) is homogeneous and amorphous:

* ``S_kmin``, the static structure factor at the smallest wave vectors of the box,

      S(k) = |sum_j exp(i k . r_j)|^2 / N,      k = 2 pi (nx / Lx, ny / Ly, nz / Lz),

  averaged over every box wave vector with 0 < |k| <= k_max_units 2 pi / L (L the geometric
  mean box length; see ``box_wave_vectors``), one of each +-k pair (S(-k) = S(k) for real
  positions). For a cubic box and k_max_units = 3 these are the 61 smallest wave vectors.
  For compact clusters var(W_n)/n -> S(k -> 0) V_g^2 / phi^2, so S_kmin is the long-wave
  density fluctuation that a var(W_n)/n still growing at large n reveals. Reference
  values: 1 for independent uniform points (ideal gas); (1 - phi)^4 / (1 + 2 phi)^2 for
  the equilibrium hard-sphere fluid (Carnahan-Starling, 0.040 at phi = 0.4); 0 for a
  perfect lattice away from its Bragg peaks; ~0.005 for dense frictionless packings.

  The sum is evaluated directly with numpy, not with
  ``freud.diffraction.StaticStructureFactorDirect``: freud samples the same reciprocal
  lattice points but averages them into |k| bins (and may subsample them), while this
  diagnostic needs the individual box vectors (one per +-k pair) and their mean. The direct
  sum costs O(N n_k) with n_k ~ 61, i.e. milliseconds for N = 10^4; it factorises as
  exp(i k.r) = exp(i kx x) exp(i ky y) exp(i kz z) over integer n.

* ``Q6``, the global Steinhardt bond-orientational order, from ``freud.order.Steinhardt``
  (l = 6, average=False, wl=False, weighted=False) over a neighbour list (the 12 nearest
  neighbours by default, or all neighbours within r_max). The value returned is freud's
  ``Steinhardt.order``: the system-wide Q6 of the particle-averaged q6m,

      Q6 = sqrt(4 pi / 13 sum_m |<q6m(i)>_i|^2),   q6m(i) = <Y6m(r_ij)>_{j in nn(i)},

  which is 0.5745 for FCC (each particle's q6 is 0.5745 and all are aligned) and of order
  1 / sqrt(N) (~0.01-0.03) for an amorphous packing or a fluid, whose local q6 (~0.3-0.5)
  point in random directions. A crystallising fluid or a packing with crystalline domains
  shows up as Q6 >~ 0.05.

Units: positions and box lengths in any one length unit (m for LAMMPS packings); S and Q6
are dimensionless. Positions need not be wrapped (S is periodic in the box; freud wraps).
"""

from __future__ import annotations

import math
from typing import Any

import freud
import numpy as np

__all__ = [
    "K_MAX_UNITS",
    "Q6_NEIGHBOURS",
    "box_wave_vectors",
    "structure_factor_small_k",
    "s_kmin",
    "q6_global",
    "configuration_structure",
    "gas_structure",
]

#: Wave vectors of the homogeneity diagnostics: 0 < |k| <= K_MAX_UNITS 2 pi / L (61 of
#: them for a cubic box).
K_MAX_UNITS = 3.0
#: Neighbours of the global Q6 of the homogeneity diagnostics: the 12 nearest (one
#: close-packed shell).
Q6_NEIGHBOURS = 12


def box_wave_vectors(box_length, k_max_units: float = K_MAX_UNITS) -> tuple[np.ndarray, np.ndarray]:
    """Integer triples n and wave vectors k = 2 pi n / L of the box, one per +-k pair.

    Kept: 0 < |k| <= k_max_units 2 pi / L_mean, with L_mean the geometric mean box length
    (for a cubic box exactly |n| <= k_max_units). Of each pair (n, -n) the one whose first
    non-zero component is positive is kept. Returns ``(n, k)``, shapes (M, 3), int and
    float, sorted by |k|. Units of k: 1 / (unit of box_length).
    """
    L = np.asarray(box_length, dtype=float).reshape(3)
    if np.any(L <= 0):
        raise ValueError(f"box lengths must be positive, got {L}")
    L_mean = float(np.prod(L) ** (1.0 / 3.0))
    k_max = k_max_units * 2.0 * np.pi / L_mean
    n_max = np.floor(k_max * L / (2.0 * np.pi) + 1e-9).astype(int)
    axes = [np.arange(-m, m + 1) for m in n_max]
    n = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    k = 2.0 * np.pi * n / L
    k_abs = np.linalg.norm(k, axis=1)
    keep = (k_abs > 0) & (k_abs <= k_max * (1 + 1e-12))
    # One of each +-n pair: first non-zero component positive.
    first = np.where(n[:, 0] != 0, n[:, 0], np.where(n[:, 1] != 0, n[:, 1], n[:, 2]))
    keep &= first > 0
    n, k, k_abs = n[keep], k[keep], k_abs[keep]
    order = np.lexsort((n[:, 2], n[:, 1], n[:, 0], np.round(k_abs * L_mean, 9)))
    return n[order], k[order]


def structure_factor_small_k(
    positions, box_length, k_max_units: float = K_MAX_UNITS
) -> tuple[np.ndarray, np.ndarray]:
    """S(k) = |sum_j exp(i k . r_j)|^2 / N at every box wave vector of ``box_wave_vectors``.

    positions: (N, 3), box_length: (3,), same length unit; the box is periodic, orthorhombic.
    Returns ``(k, S)``: k of shape (M, 3) in 1 / (length unit), S of shape (M,).
    """
    r = np.asarray(positions, dtype=float)
    if r.ndim != 2 or r.shape[1] != 3 or len(r) == 0:
        raise ValueError(f"positions must have shape (N, 3) with N > 0, got {r.shape}")
    L = np.asarray(box_length, dtype=float).reshape(3)
    n, k = box_wave_vectors(L, k_max_units)
    # Phases per axis, exp(i 2 pi m s) for m = -n_max..n_max, with s = r / L (exact in the
    # box period, also for unwrapped positions); then the product over the three axes.
    s = r / L
    n_max = np.abs(n).max(axis=0)
    rho = np.empty(len(n), dtype=complex)
    tables = [
        np.exp(2j * np.pi * np.outer(s[:, a], np.arange(-n_max[a], n_max[a] + 1))) for a in range(3)
    ]
    for i, (nx, ny, nz) in enumerate(n):
        rho[i] = np.sum(
            tables[0][:, nx + n_max[0]] * tables[1][:, ny + n_max[1]] * tables[2][:, nz + n_max[2]]
        )
    return k, np.abs(rho) ** 2 / len(r)


def s_kmin(positions, box_length, k_max_units: float = K_MAX_UNITS) -> float:
    """Mean of S(k) over the box wave vectors with 0 < |k| <= k_max_units 2 pi / L."""
    return float(np.mean(structure_factor_small_k(positions, box_length, k_max_units)[1]))


def freud_system(positions, box_length) -> tuple[freud.box.Box, np.ndarray, float]:
    """(box, points, a): a periodic packing in freud's units of the mean spacing.

    a = (V/N)^(1/3), the box is L/a and the points r/a wrapped into it (shape (N, 3),
    float). freud holds positions in float32, so SI lengths of 1e-4 m would otherwise lose
    precision in its cell lists; lengths passed to freud (r_max) must be divided by a.
    """
    r = np.asarray(positions, dtype=float)
    L = np.asarray(box_length, dtype=float).reshape(3)
    if r.ndim != 2 or r.shape[1] != 3 or len(r) < 2:
        raise ValueError(f"positions must have shape (N, 3) with N >= 2, got {r.shape}")
    a = float((np.prod(L) / len(r)) ** (1.0 / 3.0))
    box = freud.box.Box(*(L / a))
    return box, box.wrap(r / a - (L / a) / 2), a


def q6_global(
    positions, box_length, r_max: float | None = None, num_neighbors: int = Q6_NEIGHBOURS
) -> float:
    """Global Steinhardt Q6 (freud ``Steinhardt(6).order``, see the module docstring).

    Neighbours: all pairs closer than ``r_max`` (same unit as positions) when it is given,
    else the ``num_neighbors`` nearest neighbours of each particle; positions reach freud
    in units of the mean spacing (``freud_system``).
    """
    box, pts, a = freud_system(positions, box_length)
    query = (
        {"r_max": r_max / a, "exclude_ii": True}
        if r_max is not None
        else {
            "num_neighbors": num_neighbors,
            "exclude_ii": True,
        }
    )
    st = freud.order.Steinhardt(l=6, average=False, wl=False, weighted=False)
    st.compute((box, pts), neighbors=query)
    # freud's ``st.order`` is Q6 = sqrt(4 pi / 13 sum_m |mean_i q6m(i)|^2), but it reduces
    # the per-particle harmonics over threads in a varying order, so it changes in the 8th
    # digit between identical runs. The same mean taken here with numpy (fixed order, in
    # double precision) is reproducible bit for bit and equals freud's to ~1e-8.
    q6m = np.asarray(st.particle_harmonics, dtype=np.complex128)
    return float(np.sqrt(4.0 * np.pi / 13.0 * np.sum(np.abs(q6m.mean(axis=0)) ** 2)))


def configuration_structure(positions, box_length) -> dict[str, float]:
    """S_kmin, its standard error, n_k and Q6 of one configuration.

    positions: (N, 3), box_length: (3,), same length unit (periodic orthorhombic box).
    Returns ``{"S_kmin", "S_kmin_err", "n_k", "Q6"}``: S_kmin = mean of the n_k values
    S(k) of ``structure_factor_small_k`` at k_max_units = ``K_MAX_UNITS``, S_kmin_err =
    sd(S, ddof=1) / sqrt(n_k) (standard error of that mean over the vectors), and Q6 =
    ``q6_global`` over the ``Q6_NEIGHBOURS`` nearest neighbours. All dimensionless.
    """
    _, S = structure_factor_small_k(positions, box_length, K_MAX_UNITS)
    return {
        "S_kmin": float(S.mean()),
        "S_kmin_err": float(S.std(ddof=1) / math.sqrt(len(S))),
        "n_k": len(S),
        "Q6": q6_global(positions, box_length, num_neighbors=Q6_NEIGHBOURS),
    }


def gas_structure(snapshots) -> dict[str, Any]:
    """Mean and standard deviation of S_kmin and Q6 over the snapshots of a gas.

    snapshots: iterable of ``(step, positions, box_length)``, step an int (MD timestep),
    positions (N, 3) and box_length (3,) as in ``configuration_structure``. Per snapshot
    S_kmin = ``s_kmin`` at ``K_MAX_UNITS`` and Q6 = ``q6_global`` over ``Q6_NEIGHBOURS``.
    Returns ``{"snapshots": n, "per_snapshot": [{"step", "S_kmin", "Q6"}, ...] (by step),
    "S_kmin", "S_kmin_sd", "Q6", "Q6_sd"}``: the means over the snapshots and their sd
    (ddof = 1); the sd is NaN for a single snapshot (the gas at rest has one
    configuration), everything NaN and n = 0 for none. All dimensionless.
    """
    rows = [
        {
            "step": int(step),
            "S_kmin": s_kmin(pos, box, K_MAX_UNITS),
            "Q6": q6_global(pos, box, num_neighbors=Q6_NEIGHBOURS),
        }
        for step, pos, box in sorted(snapshots, key=lambda snap: int(snap[0]))
    ]
    out: dict[str, Any] = {"snapshots": len(rows), "per_snapshot": rows}
    for key in ("S_kmin", "Q6"):
        values = np.array([r[key] for r in rows])
        out[key] = float(values.mean()) if len(values) else math.nan
        out[f"{key}_sd"] = float(values.std(ddof=1)) if len(values) > 1 else math.nan
    return out
