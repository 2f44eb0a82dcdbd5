r"""Mesoscopic Z-ensemble theory of jammed matter (paper Eq. 5, Fig. 1e-f).

Units: volumes in grain volumes V_g, compactivity X in V_g / lambda, entropy in lambda
(lambda = V_g = 1 inside this module; convert at the edges).

Model
-----
A grain is described by its geometric coordination z in [Z, 6], where the mechanical
coordination Z (4 <= Z <= 6, set by friction) is the isostatic lower limit. Its mesoscopic
free volume is ``w(z) = A / z`` with ``A = 2 sqrt(3)`` and the density of states is
``g(z) = C h_z**z`` (0 < h_z < 1). With the partition function

    I(X) = Int_Z^6 g(z) exp(-w(z)/X) dz,

the canonical mesoscopic entropy and the equation of state are

    s_meso(X) = <w>/X + ln I(X),      phi(X) = 1 / (1 + <w>),

where ``<w>`` is the Boltzmann-weighted mean of w. Thermodynamics: ds = d<w>/X and
d<w>/dX = var(w)/X**2 > 0, so along a line of constant Z the entropy grows with X and

    ds/dphi = -1 / (X phi**2) < 0:

s_meso decreases monotonically from the loose (RLP, X -> inf) end to the dense (RCP,
X -> 0) end.

Quadrature
----------
The exponent ``f(z) = -L z - A/(X z)`` (L = ln(1/h_z)) is concave in z
(f'' = -2A/(X z**3) < 0), so the integrand is unimodal. Its maximum sits at
``z0 = sqrt(A/(L X))`` clipped to [Z, 6]: at z = 6 for small X (the Boltzmann factor wins),
at z = Z for large X (the weight h_z**z wins). We factor out ``exp(f(z_max))``
(log-sum-exp style), integrate ``exp(f(z) - f(z_max))`` with ``scipy.integrate.quad``
(QAGP) and place break points at ``z_max +- sigma 4**k``, where
``sigma = 1 / max(|f'(z_max)|, sqrt|f''(z_max)|)`` is the width of the peak, so quad
resolves a peak of width ~X near z = 6 as well as a flat integrand. The mean is carried as
``<w - w(z_max)>`` and the entropy as

    s = ln C - L z_max + <w - w(z_max)>/X + ln Int exp(f - f_max) dz,

which has no cancellation of large terms (w(6)/X ~ 1e6 at X = 1e-6). Results are finite and
accurate for X from 1e-6 to 1e6 and for X = inf.

Limits
------
* X -> inf: only the weight remains, <w> = A <1/z>_g with the h_z**z weight on [Z, 6], so

      phi_inf = 1 / (1 + A <1/z>_g),   <1/z>_g = L [E1(L Z) - E1(6 L)] / (h_z**Z - h_z**6)

  (E1 the exponential integral). This is the exact statement in this model. The often
  quoted ``<z>/(<z> + A)`` with ``<z> = Z + 1/L - (6-Z) h^(6-Z)/(1 - h^(6-Z))`` replaces
  <1/z> by 1/<z>; by Jensen's inequality <1/z> >= 1/<z>, so it overestimates phi_inf
  (by 6e-4 at Z = 4, h_z = 0.01: 0.5484 exact against 0.5490). Both tend to
  Z / (Z + A) (0.536 at Z = 4) as h_z -> 0, where the weight concentrates at z = Z.
  ``s_meso(inf) = ln C + ln[(h_z**Z - h_z**6) / L]`` is finite: the entropy is largest at RLP.
* X -> 0: Laplace's method at the end point z = 6, with |w'(6)| = A/36, gives

      I ~ C h^6 exp(-w(6)/X) X / (|w'(6)| - L X),   <w> ~ w(6) + X,
      s_meso ~ 1 + ln C + 6 ln h_z + ln(X / |w'(6)|),

  so phi -> phi_RCP = 6/(6 + A) = 0.634 for every Z and s_meso ~ ln X (slope 1 in ln X).

Normalisation of g (the constant C)
-----------------------------------
"g(z) proportional to h_z**z" leaves C open, and the zero of s_meso depends on it. Near RCP,
phi_RCP - phi = phi_RCP**2 (<w> - w(6)) = phi_RCP**2 X + O(X**2), so

    s_meso ~ 1 + ln(C h^6) + ln[(phi_RCP - phi) / (phi_RCP**2 |w'(6)|)],

which diverges to -inf as phi -> phi_RCP and vanishes at

    X*         = |w'(6)| / (e C h^6),
    dphi*      = phi_RCP - phi* = phi_RCP**2 |w'(6)| / (e C h^6)
               = A / ((6 + A)**2 e C h^6) = 0.01423 / (C h^6).

The paper states (i) the entropy diverges to -inf when phi comes closer to phi_RCP than a
constant proportional to h_z, i.e. dphi* ~ h_z, hence C h^6 ~ 1/h_z and C = K h_z**-7 (not
h_z**-5); and (ii) with h_z = 0.01 the entropy vanishes very close to phi_RCP = 0.634, which
holds for K of order one (dphi* = 0.0142 h_z / K). The default ``"states"`` takes K = 1:

    g(z) = h_z**(z - 7) = (1/h_z) * h_z**(z - 6),

1/h_z discrete states per unit of z (states a distance h_z apart, the "Planck constant"
picture of the paper) with weight h_z**(z-6) relative to the isostatic frictionless state
z = 6. It also satisfies the paper's third statement, that s_meso vanishes for frictionless
packings: the Z = 6 ensemble is one cell of width h_z at z = 6, holding g(6) h_z = 1 state,
so s_meso = ln 1 = 0. With h_z = 0.01: X* = 3.5e-4, dphi* = 1.4e-4 (phi* = 0.6339).
The small-X expansion is valid there, since L X*/|w'(6)| = h_z ln(1/h_z)/e <= e**-2.

The other choices, kept for comparison, each break a stated fact:
``"paper"`` (C = 1, g = h_z**z literally): s_meso <= ln[(h^Z - h^6)/L] ~ -20 at Z = 4,
h_z = 0.01, it never vanishes; ``"unit_at_rcp"`` (C = h_z**-6, g(6) = 1): dphi* = 0.0142
independent of h_z; ``"normalised"`` (Int_Z^6 g dz = 1): s_meso <= 0 everywhere, vanishing
only at X = inf.

Z = 6 exactly gives an empty range. It is taken as the limit in the discrete picture: a
single state at z = 6 of weight g(6) h_z (weight 1 for ``"normalised"``), so phi = phi_RCP
and s_meso = ln(g(6) h_z) for every X. (The continuum integral over [Z, 6] tends to -inf as
Z -> 6; it is below the resolution h_z of the state space once 6 - Z < h_z.)
"""

from __future__ import annotations

import logging
import math

import numpy as np
from scipy import integrate, special

log = logging.getLogger(__name__)

#: w(z) = A_W V_g / z, the mesoscopic free volume (paper: w(z) = 2 sqrt(3) V_g / z).
A_W = 2.0 * math.sqrt(3.0)
#: Bounds of the mechanical coordination: Z = d + 1 = 4 (mu = inf) to Z = 2d = 6 (mu = 0).
Z_MIN = 4.0
Z_MAX = 6.0
#: phi at X -> 0 for every Z: 6 / (6 + 2 sqrt 3) = 0.6340.
PHI_RCP = Z_MAX / (Z_MAX + A_W)
#: |dw/dz| at z = 6: A_W / 36.
W_SLOPE_RCP = A_W / Z_MAX**2
#: Choices of the constant C in g(z) = C h_z**z; see the module docstring.
NORMALISATIONS = ("states", "unit_at_rcp", "paper", "normalised")

_QUAD_EPSREL = 1e-11
_EXP_FLOOR = -745.0  # exp() below this underflows to 0 in double precision


def free_volume(z):
    """w(z) = 2 sqrt(3) / z in V_g; z array-like, any shape, returned as float array."""
    return A_W / np.asarray(z, dtype=float)


def validate(Z: float, h_z: float, normalisation: str | None = None) -> None:
    """Raise ValueError naming the parameter unless 4 <= Z <= 6, 0 < h_z < 1 and the
    normalisation (None: not checked, for the quantities independent of it) is one of
    NORMALISATIONS."""
    try:
        Z = float(Z)
    except (TypeError, ValueError):
        raise ValueError(f"meso: Z must be a number in [4, 6], got {Z!r}") from None
    try:
        h_z = float(h_z)
    except (TypeError, ValueError):
        raise ValueError(f"meso: h_z must be a number in (0, 1), got {h_z!r}") from None
    if not (Z_MIN <= Z <= Z_MAX):
        raise ValueError(f"meso: Z = {Z!r} is outside [4, 6] (isostatic bounds d+1 = 4 to 2d = 6)")
    if not (0.0 < h_z < 1.0):
        raise ValueError(f"meso: h_z = {h_z!r} must lie in (0, 1) (density of states h_z^z)")
    if normalisation is not None and normalisation not in NORMALISATIONS:
        raise ValueError(
            f"meso: normalisation = {normalisation!r} is not one of {list(NORMALISATIONS)}"
        )


def log_weight_integral(Z: float, h_z: float) -> float:
    """ln Int_Z^6 h_z**z dz = ln[(h^Z - h^6) / L], L = ln(1/h_z); -inf for Z = 6."""
    L = -math.log(h_z)
    if Z >= Z_MAX:
        return -math.inf
    # h^Z - h^6 = h^Z (1 - h^(6-Z)), with expm1 for accuracy when (6-Z) L is small
    return -L * Z + math.log(-math.expm1(-L * (Z_MAX - Z))) - math.log(L)


def log_normalisation(Z: float, h_z: float, normalisation: str) -> float:
    """ln C of g(z) = C h_z**z for the chosen normalisation (see the module docstring).

    states: C = h_z**-7;  unit_at_rcp: C = h_z**-6;  paper: C = 1;
    normalised: C = 1 / Int_Z^6 h_z**z dz (for Z = 6 the single state has weight 1).
    """
    validate(Z, h_z, normalisation)
    L = -math.log(h_z)
    if normalisation == "states":
        return 7.0 * L
    if normalisation == "unit_at_rcp":
        return 6.0 * L
    if normalisation == "paper":
        return 0.0
    if Z >= Z_MAX:  # normalised delta: weight g(6) h_z = 1
        return 7.0 * L
    return -log_weight_integral(Z, h_z)


def _peak_breakpoints(zmax: float, sigma: float, lo: float, hi: float) -> list[float]:
    """Break points zmax +- sigma 4**k inside (lo, hi), plus zmax itself if interior."""
    points = []
    if lo < zmax < hi:
        points.append(zmax)
    step = sigma
    while step < (hi - lo):
        for p in (zmax - step, zmax + step):
            if lo < p < hi:
                points.append(p)
        step *= 4.0
    return sorted(points)


def _state_one(X: float, Z: float, h_z: float, log_c: float) -> tuple[float, float]:
    """(phi, s_meso) at one compactivity X > 0 (X = inf allowed), Z in [4, 6)."""
    L = -math.log(h_z)
    beta = 0.0 if math.isinf(X) else 1.0 / X  # 1/X, in lambda / V_g
    if beta == 0.0:
        zmax = Z
    else:
        zmax = min(max(math.sqrt(A_W * beta / L), Z), Z_MAX)
    slope = -L + A_W * beta / zmax**2
    curv = 2.0 * A_W * beta / zmax**3
    sigma = 1.0 / max(abs(slope), math.sqrt(curv), 1e-300)
    wmax = A_W / zmax

    def exponent(z):  # f(z) - f(zmax), written without cancellation of large terms
        dz = z - zmax
        return -L * dz + A_W * beta * dz / (z * zmax)

    def weight(z):
        e = exponent(z)
        return math.exp(e) if e > _EXP_FLOOR else 0.0

    def weighted_dw(z):  # (w(z) - w(zmax)) * weight
        return A_W * (zmax - z) / (z * zmax) * weight(z)

    points = _peak_breakpoints(zmax, sigma, Z, Z_MAX)
    kw = dict(points=points or None, limit=200, epsabs=0.0, epsrel=_QUAD_EPSREL)
    J, _ = integrate.quad(weight, Z, Z_MAX, **kw)
    M, _ = integrate.quad(weighted_dw, Z, Z_MAX, **kw)
    mean_dw = M / J
    phi = 1.0 / (1.0 + wmax + mean_dw)
    s = log_c - L * zmax + mean_dw * beta + math.log(J)
    return phi, s


def meso_state(X, Z: float, h_z: float, normalisation: str):
    """Mesoscopic equation of state and entropy on a grid of compactivities.

    Parameters
    ----------
    X : array-like, any shape, X > 0 in V_g/lambda; ``np.inf`` gives the X -> inf limit.
    Z : mechanical coordination, 4 <= Z <= 6 (lower limit of the z integral).
    h_z : spacing of states, 0 < h_z < 1 (g(z) = C h_z**z).
    normalisation : choice of C, one of NORMALISATIONS ("states": C = h_z**-7).

    Returns
    -------
    phi, s_meso : float arrays shaped like X: phi = 1/(1 + <w>) and
        s_meso = <w>/X + ln Int_Z^6 g(z) exp(-w(z)/X) dz in lambda (lambda = V_g = 1).
    """
    validate(Z, h_z, normalisation)
    X = np.asarray(X, dtype=float)
    if np.isnan(X).any() or (X <= 0).any():
        raise ValueError("meso: compactivity X must be > 0 (np.inf allowed)")
    log_c = log_normalisation(Z, h_z, normalisation)
    Z = float(Z)
    h_z = float(h_z)
    if Z >= Z_MAX:  # single state at z = 6 of weight g(6) h_z
        s0 = log_c + 7.0 * math.log(h_z) + 0.0  # + 0.0 maps -0.0 to 0.0
        return np.full(X.shape, PHI_RCP), np.full(X.shape, s0)
    phi = np.empty(X.shape)
    s = np.empty(X.shape)
    for idx, x in np.ndenumerate(X):
        phi[idx], s[idx] = _state_one(float(x), Z, h_z, log_c)
    return phi, s


def phi_meso(X, Z: float, h_z: float):
    """phi(X) = 1/(1 + <w>); independent of the normalisation. Shapes as ``meso_state``."""
    return meso_state(X, Z, h_z, NORMALISATIONS[0])[0]  # any C gives the same phi


def s_meso(X, Z: float, h_z: float, normalisation: str):
    """s_meso(X) in lambda; shapes as ``meso_state``."""
    return meso_state(X, Z, h_z, normalisation)[1]


# ----------------------------------------------------------------------------- limits
def mean_inverse_z_loose(Z: float, h_z: float) -> float:
    """<1/z> under the weight h_z**z on [Z, 6] (X -> inf), closed form with E1.

    <1/z> = L [E1(L Z) - E1(6 L)] / (h^Z - h^6), L = ln(1/h_z); 1/6 for Z = 6.
    """
    validate(Z, h_z)
    if Z >= Z_MAX:
        return 1.0 / Z_MAX
    L = -math.log(h_z)
    if L * Z_MAX < 700.0:
        num = special.exp1(L * Z) - special.exp1(L * Z_MAX)
        return float(num / math.exp(log_weight_integral(Z, h_z)))
    # E1 underflows for tiny h_z: integrate h^(z-Z)/z and h^(z-Z) directly (scaled by h^Z)
    num, _ = integrate.quad(lambda z: math.exp(-L * (z - Z)) / z, Z, Z_MAX, epsrel=1e-12)
    den = -math.expm1(-L * (Z_MAX - Z)) / L
    return num / den


def mean_z_loose(Z: float, h_z: float) -> float:
    """<z> under the weight h_z**z on [Z, 6]: Z + 1/L - (6-Z) q/(1-q), q = h_z**(6-Z)."""
    validate(Z, h_z)
    if Z >= Z_MAX:
        return Z_MAX
    L = -math.log(h_z)
    q = math.exp(-L * (Z_MAX - Z))
    return Z + 1.0 / L - (Z_MAX - Z) * q / (1.0 - q)


def phi_loose_limit(Z: float, h_z: float) -> float:
    """Exact X -> inf limit of phi in this model: 1 / (1 + 2 sqrt(3) <1/z>)."""
    return 1.0 / (1.0 + A_W * mean_inverse_z_loose(Z, h_z))


def phi_loose_mean_z(Z: float, h_z: float) -> float:
    """The approximate form <z>/(<z> + 2 sqrt 3) (uses 1/<z> for <1/z>; >= the exact one)."""
    zm = mean_z_loose(Z, h_z)
    return zm / (zm + A_W)


def s_loose_limit(Z: float, h_z: float, normalisation: str) -> float:
    """s_meso at X = inf: ln C + ln Int_Z^6 h_z**z dz (ln(g(6) h_z) for Z = 6)."""
    log_c = log_normalisation(Z, h_z, normalisation)
    if Z >= Z_MAX:
        return log_c + 7.0 * math.log(h_z)
    return log_c + log_weight_integral(Z, h_z)


def s_dense_asymptote(X, h_z: float, normalisation: str, Z: float = Z_MIN):
    """Small-X asymptote s ~ 1 + ln C + 6 ln h_z + ln(X/|w'(6)|) (Z enters only via
    the "normalised" C). X array-like; valid for X << |w'(6)| / ln(1/h_z)."""
    log_c = log_normalisation(Z, h_z, normalisation)
    X = np.asarray(X, dtype=float)
    return 1.0 + log_c + 6.0 * math.log(h_z) + np.log(X / W_SLOPE_RCP)


def zero_crossing(h_z: float, normalisation: str, Z: float = Z_MIN):
    """Leading-order zero of s_meso near RCP (module docstring).

    Returns (X*, dphi*) with X* = |w'(6)| / (e C h^6) and
    dphi* = phi_RCP - phi* = phi_RCP**2 X*. For "states": dphi* = 0.01423 h_z.
    """
    log_c = log_normalisation(Z, h_z, normalisation)
    x_star = W_SLOPE_RCP * math.exp(-1.0 - log_c - 6.0 * math.log(h_z))
    return x_star, PHI_RCP**2 * x_star


#: Columns of meso.csv (declared with units in analysis.tables).
MESO_COLUMNS = ["Z", "h_z", "X", "phi", "s_meso"]


def _version() -> str:
    import analysis

    return analysis.__version__


def meso_table(Z, h_z: float, X_min: float, X_max: float, n_X: int, normalisation: str):
    """The theory table of rule meso: (DataFrame with ``MESO_COLUMNS``, provenance dict);
    s_meso and phi on a log grid of X for each Z, with the X -> inf limits and the zero
    crossing of s_meso (the equations are in the provenance).

    Z : list of coordinations in [4, 6]; h_z in (0, 1); X_min < X_max, both > 0; n_X >= 2
    (the ``meso`` section, validated by the schema and ``analysis.campaign.CROSS_KEY_RULES``).
    """
    import pandas as pd

    Z = [float(z) for z in np.atleast_1d(Z)]
    X = np.geomspace(X_min, X_max, int(n_X))
    tables, limits = [], []
    for z in Z:
        phi, s = meso_state(X, z, h_z, normalisation)
        tables.append(pd.DataFrame({"Z": z, "h_z": h_z, "X": X, "phi": phi, "s_meso": s}))
        limits.append(
            {
                "Z": z,
                "ln_C": log_normalisation(z, h_z, normalisation),
                "phi_X_inf_exact": phi_loose_limit(z, h_z),
                "phi_X_inf_mean_z_form": phi_loose_mean_z(z, h_z),
                "mean_z_X_inf": mean_z_loose(z, h_z),
                "s_X_inf": s_loose_limit(z, h_z, normalisation),
            }
        )
        log.info(
            "Z=%g: phi from %.5f (X=%g) to %.5f (X=%g); s_meso from %.4g to %.4g",
            z, phi[0], X[0], phi[-1], X[-1], s[0], s[-1],
        )  # fmt: skip
    x_star, dphi_star = zero_crossing(h_z, normalisation, Z=Z[0])
    provenance = {
        "step": "meso",
        "analysis_version": _version(),
        "units": {"X": "V_g / lambda", "s_meso": "lambda", "phi": "1"},
        "equations": {
            "w": "w(z) = 2 sqrt(3) V_g / z",
            "g": "g(z) = C h_z^z on z in [Z, 6]",
            "s_meso": "s = <w>/X + ln int_Z^6 g(z) exp(-w(z)/X) dz  (Eq. 5, lambda = 1)",
            "phi": "phi = V_g / (V_g + <w>)",
            "Z=6": "single state at z = 6 of weight g(6) h_z",
            "quadrature": "scipy.integrate.quad (QAGP), exponent shifted by its maximum, "
            "break points at the peak +- sigma 4^k",
        },
        "config": {
            "Z": Z,
            "h_z": h_z,
            "X_min": X_min,
            "X_max": X_max,
            "n_X": int(n_X),
            "normalisation": normalisation,
        },
        "phi_rcp_theory": PHI_RCP,
        "zero_crossing_leading_order": {
            "X_star": x_star,
            "phi_rcp_minus_phi_star": dphi_star,
            "formula": "X* = |w'(6)| / (e C h^6), dphi* = phi_RCP^2 X*",
        },
        "limits": limits,
    }
    return pd.concat(tables, ignore_index=True)[MESO_COLUMNS], provenance
