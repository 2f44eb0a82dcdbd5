r"""The equation of state of rule ``equation_of_state``: X(phi), Eq. (1), and s(phi), Eq. (2).

Interface (the freud / MDAnalysis style)::

    settings = EOSSettings.from_config(config["equation_of_state"])
    result = EquationOfState(settings).compute(fluctuation_density, s_rcp, rlp)
    result.table        # {column: (rows,) array}, the columns EOS_COLUMNS
    result.provenance   # fits, limits, tests and the settings used

Tables go in and out as mappings of column name -> 1-D array (a dict of numpy arrays; a
pandas DataFrame is such a mapping too, but this module does not import pandas).
The numerics (quadratures, fits, bootstrap, tests) are in ``analysis.eos``.

.. math::

    \frac{1}{X(\phi)} = \lambda \int_{\phi_{RLP}}^{\phi}
        \frac{d\phi'}{\phi'^2 \sigma^2(\phi')}  \quad (1)
    \qquad
    s(\phi) - s(\phi_{RCP}) = \lambda \int_{\phi}^{\phi_{RCP}}
        \frac{d\phi'}{X(\phi') \phi'^2}  \quad (2)

Units: X in V_g / lambda, s in lambda, sigma2 = var(W_n)/n in V_g^2 per particle.

Inputs
------
- ``fluctuation_density``: one row per packing, state-point columns, ``phi``, ``Z``,
  ``sigma2`` = var(W_n)/n in V_g^2 per particle, ``sigma2_err``, and where present
  ``fit_status`` and ``sigma2_nmax`` (var(W_n)/n at n ~ N/10, with ``sigma2_nmax_err``).
- ``s_rcp``: the record of rule ``s_rcp`` (``s_rcp.json``): the integration constant
  s(phi_RCP) with its statistical and systematic errors.
- ``rlp``: the table of rule ``rlp`` (``mu``, ``phi_rlp``, ``method``), when ``phi_rlp`` is
  ``extrapolated``.

Which fluctuation density enters Eq. (1)
----------------------------------------
A packing whose ``fit_status`` is ``extensive`` (or ``ok``, the older name; every packing
when the column is absent) and whose ``plateau`` (var(W_n)/n at N/10 over that at N/100,
where the column exists) is at most ``plateau_max`` enters with its window fit ``sigma2``.
Any other packing, whose var(W_n)/n still grows over the window (the surface-corrected fit
can pass a packing whose var/n still grows by 25-40 %), enters as the paper takes it, at
n ~ N/10:
``sigma2_nmax`` (error ``sigma2_nmax_err``, else ``sigma2_err``). Which packings that is
depends on ``plateau_max``, a chosen threshold, so its whole range is a systematic error: the
equation of state is computed again (a) with the window fit ``sigma2`` of those packings
(``plateau_max`` -> infinity) and (b) with every packing at ``sigma2_nmax``
(``plateau_max`` -> 1); ``X_sys`` = max |X - X'| over (a), (b), ``s_sys`` =
sqrt(max (s - s')^2 + sys(s_RCP)^2). While ``sigma2_nmax`` is absent the window ``sigma2``
is used and the growth systematic is 0 (the provenance says so). A packing without a
finite positive density is left out of the fit (warning, recorded), but never out of its
line's phi range.

Integration limits
------------------
- phi_RLP of a line (``phi_rlp``): ``lowest``, the lowest phi of ALL packings of the line,
  whatever their fit status; ``theory``, Z/(Z + 2 sqrt 3); ``extrapolated``, phi_RLP(Gamma ->
  0) of ``rlp.csv`` (a line with no fit there falls back to ``lowest``, recorded).
- phi_RCP (``phi_rcp_source``): ``value`` (config ``phi_rcp``) or ``mu0`` (mean phi of the
  mu = 0 packings; ``value`` when there are none, recorded). The paper's Fig. 1c has every
  line reach phi_RCP at its dense end with X -> 0 (its smallest X), the frictionless line
  included, whose packings all sit at phi ~ phi_RCP. So a line whose phi_RLP is not below
  phi_RCP takes as its own phi_RCP its densest packing (``phi_rcp_source`` = ``densest``):
  it is integrated over the span of its packings and s = s(phi_RCP) at its dense end. A
  line whose packings all share one phi is the RCP point itself: one row with X NaN and
  s = s(phi_RCP) (``degenerate``).
- The frictionless packings (mu = 0) are the RCP state, not a line: their phi spans a few
  1e-3 (0.6359-0.6402 in version 3), too little to integrate Eq. (1) across. They give one
  row at their mean phi with s = s(phi_RCP) and X NaN (``phi_rcp_source`` = ``rcp_state``),
  still enter the sigma2 fit, and the provenance's ``rcp_state`` records their sigma2 and
  d(1/X)/dphi = 1/(phi^2 sigma2): X -> 0 at a finite phi_RCP (the paper) needs sigma2 -> 0
  there, which is the test.

Homogeneity, and which phi
--------------------------
With packings.csv given, its ``homogeneous`` judgement (``analysis.fluctuations.homogeneous``:
the plateau no more than ``homogeneity_sigma`` errors above that of an exactly extensive
packing in the same box) decides, by ``heterogeneous``, whether a heterogeneous packing is
left out of the EOS, fits and phi ranges alike (``exclude``), or kept (``keep``). Either way
the EOS is made the other way too, and the change is ``X_hom``, ``s_hom``. The phi of every
row is the packings' phi at their jammed pressure, where sigma2 is measured, not phi_J
(provenance ``phi_used``; ``phi_minus_phi_J`` gives the gap per line).

The gas
-------
sigma2 depends on the gas the packings were compressed from (phi_i), not on (phi, Z) alone.
One shape ln sigma2_0(phi) with one offset per phi_i is fitted
(``analysis.eos.fit_log_sigma2_offsets``) and the EOS of each gas is integrated on the same
grids; ``X_gas``, ``s_gas`` = max over gases |X_g - X|, |s_g - s|. The provenance's
``sigma2_gas`` has the offsets, the nested tests (``analysis.eos.gas_dependence_test``) and
each gas's X at every line's phi_RCP.

Output
------
``table`` with ``EOS_COLUMNS``: X in units of V_g/lambda, s in lambda, on a grid from
phi_RLP to max(largest phi of the line, phi_RCP) for every Z(mu) line, lines in ascending
mu. ``extrapolated`` marks grid points outside the phi range of the line's fitted packings
(the sigma2 model is extrapolated there). X is infinite at phi_RLP, where X_err is NaN.
X_err, s_err are bootstrap half-widths of the central 68 % interval
(``analysis.eos.bootstrap_sigma2``), conditional on phi_RLP and phi_RCP; s_err includes the
statistical error of s(phi_RCP). X_sys, s_sys: the non-extensive packings at sigma2_nmax
against their window sigma2 (s_sys with the systematic error of s(phi_RCP)). X_form, s_form:
the form of the sigma2 model, a choice, not a measurement: max |X(form) - X| over the other
``sigma2_model`` at the same degree and the same model at ``degree`` + 1
(``alternative_forms``; an alternative that fails is left out and named in the provenance;
NaN where none is left). X_gas, s_gas: the gas (above; NaN with one gas).
``provenance`` records the fits, the limits and where they came from, every packing left
out of the fit, and the settings (``config``).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from scipy import interpolate

import analysis
from analysis import eos
from analysis.settings import ConfigSection
from analysis.tables import EQUATION_OF_STATE, STATE_POINT_COLUMNS

log = logging.getLogger(__name__)

FLUCTUATION_COLUMNS = [*STATE_POINT_COLUMNS, "phi", "Z", "sigma2", "sigma2_err"]
RLP_COLUMNS = ["mu", "phi_rlp", "method"]
#: The table's columns, declared (with units and descriptions) in ``analysis.tables``.
EOS_COLUMNS = EQUATION_OF_STATE.names()
#: fit_status values of a packing whose window fit is extensive ("ok" is the older name).
EXTENSIVE_STATUSES = ("extensive", "ok")
RCP_STATE = "rcp_state"
#: The column that names the gas a packing was compressed from.
GAS_COLUMN = "phi_i"
PHI_RLP_MODES = ("lowest", "theory", "extrapolated")
PHI_RCP_SOURCES = ("value", "mu0")
HETEROGENEOUS_RULES = ("exclude", "keep")
#: The columns of packings.csv the homogeneity rule and the phi statement read.
PACKING_COLUMNS = [*STATE_POINT_COLUMNS, "homogeneous", "phi_J"]
#: The columns the homogeneity systematic adds to each row (not made by ``_compute``).
HOM_COLUMNS = ("X_hom", "s_hom")
#: Which phi the equation of state uses, stated in its provenance.
PHI_USED = (
    "phi: each packing's volume fraction at its jammed pressure (p* ~ 1e-7-1e-6), the "
    "configuration whose Voronoi volumes give sigma2; not phi_J, its p -> 0 limit "
    "(rule jamming_point), which lies below it by phi_minus_phi_J (per line, below)"
)


@dataclass(frozen=True)
class EOSSettings(ConfigSection):
    """The ``equation_of_state`` config keys the equation of state takes (the schema,
    workflow/schemas/config.schema.yaml, describes, bounds and defaults each; the other keys
    of the section belong to rules ``s_rcp`` and ``rlp``). No defaults here: build it with
    ``from_config`` from the validated section."""

    SECTION = "equation_of_state"

    sigma2_model: str
    degree: int
    phi_rlp: str
    phi_rcp_source: str
    phi_rcp: float
    n_grid: int
    n_boot: int
    seed: int
    plateau_max: float
    heterogeneous: str
    collapse_alpha: float

    def __post_init__(self):
        for key, allowed in (("sigma2_model", eos.SIGMA2_MODELS), ("phi_rlp", PHI_RLP_MODES),
                             ("phi_rcp_source", PHI_RCP_SOURCES),
                             ("heterogeneous", HETEROGENEOUS_RULES)):  # fmt: skip
            if getattr(self, key) not in allowed:
                raise ValueError(
                    f"equation_of_state.{key} = {getattr(self, key)!r}: not one of {allowed}"
                )

    def replace(self, **changes) -> EOSSettings:
        return type(self)(**{**asdict(self), **changes})


@dataclass(frozen=True)
class EOSResult:
    """``table``: {column: (rows,) array} with ``EOS_COLUMNS`` (units in the module
    docstring); ``provenance``: a JSON-ready dict (fits, limits, tests, settings)."""

    table: dict[str, np.ndarray]
    provenance: dict[str, Any]


class NothingToIntegrate(ValueError):
    """No Z(mu) line has a fluctuation density and a range [phi_RLP, phi] to integrate."""


# --------------------------------------------------------------------------- columns
def _columns(table: Mapping[str, Any]) -> dict[str, np.ndarray]:
    return {str(k): np.asarray(table[k]) for k in table}


def require_columns(table: Mapping[str, Any], columns, name: str) -> None:
    """Raise naming ``name`` (a file or table) and the columns it lacks."""
    missing = [c for c in columns if c not in table]
    if missing:
        raise ValueError(f"{name}: missing columns {missing} (has {list(table)})")


def _positive(*arrays):
    ok = np.ones(len(arrays[0]), dtype=bool)
    for a in arrays:
        a = np.asarray(a, dtype=float)
        ok &= np.isfinite(a) & (a > 0)
    return ok


def _nanmean(x) -> float:
    """Mean of the finite-or-infinite entries, NaN skipped (NaN when there are none)."""
    x = np.asarray(x, dtype=float)
    nan = np.isnan(x)
    count = x.size - int(nan.sum())
    return float(np.where(nan, 0.0, x).sum() / count) if count else math.nan


def _nanstd(x, ddof=1) -> float:
    """Standard deviation of the entries, NaN skipped (NaN with ddof or fewer)."""
    x = np.asarray(x, dtype=float)
    nan = np.isnan(x)
    count = x.size - int(nan.sum())
    if count <= ddof:
        return math.nan
    mean = np.where(nan, 0.0, x).sum() / count
    return float(np.sqrt(np.where(nan, 0.0, (mean - x) ** 2).sum() / (count - ddof)))


def _native(value):
    return value.item() if isinstance(value, np.generic) else value


# --------------------------------------------------------------------------- the density
def fluctuation_density_used(table: Mapping[str, Any], plateau_max: float):
    """The density entering Eq. (1) per packing and its alternative for the growth systematic.

    table : the fluctuation-density columns (a mapping of column -> (n,) array). A packing
    is non-extensive when its fit_status is not extensive or its plateau exceeds
    ``plateau_max`` (see the module docstring).

    Returns (sigma2, sigma2_err, sigma2_alt, non_extensive, note, sigma2_all_nmax): (n,)
    arrays (NaN where a packing has none), a boolean (n,) mask, a sentence for the
    provenance, and the density of every packing read at n ~ N/10 (``sigma2_nmax`` where
    finite and positive: the choice ``plateau_max`` -> 1; the window fit ``sigma2_alt`` is
    the choice ``plateau_max`` -> infinity for the packings whose fit passed).
    """
    s2 = np.asarray(table["sigma2"], dtype=float)
    s2e = np.asarray(table["sigma2_err"], dtype=float)
    if "fit_status" in table:
        status = np.asarray(table["fit_status"]).astype(str)
        non_ext = ~np.isin(status, EXTENSIVE_STATUSES)
    else:
        non_ext = np.zeros(len(s2), dtype=bool)
    if "plateau" in table:
        non_ext |= np.asarray(table["plateau"], dtype=float) > plateau_max
    if "sigma2_nmax" not in table:
        note = (
            "sigma2_nmax absent: non-extensive packings enter with their window sigma2; "
            "growth systematic not assessed (0)"
        )
        return s2, s2e, s2.copy(), non_ext, note, s2.copy()
    nmax = np.asarray(table["sigma2_nmax"], dtype=float)
    nmax_err = np.asarray(table["sigma2_nmax_err"], dtype=float) if "sigma2_nmax_err" in table \
        else s2e  # fmt: skip
    nmax_err = np.where(_positive(nmax_err), nmax_err, s2e)
    take = non_ext & _positive(nmax)
    used = np.where(take, nmax, s2)
    used_err = np.where(take, nmax_err, s2e)
    # the other end of the window: the window fit where it exists, else no systematic
    alt = np.where(take & _positive(s2), s2, used)
    all_nmax = np.where(_positive(nmax), nmax, used)
    note = (
        f"{int(take.sum())} non-extensive packings enter with sigma2_nmax (n ~ N/10); "
        "systematic: the larger change of the EOS with their window sigma2 instead, or with "
        "every packing at sigma2_nmax (the range of plateau_max)"
    )
    return used, used_err, alt, non_ext, note, all_nmax


def alternative_forms(sigma2_model: str, degree: int) -> list[tuple[str, int]]:
    """The sigma2 forms whose spread is X_form, s_form: the other model at ``degree``, and
    ``sigma2_model`` at ``degree`` + 1."""
    other = next(m for m in eos.SIGMA2_MODELS if m != sigma2_model)
    return [(other, int(degree)), (sigma2_model, int(degree) + 1)]


# --------------------------------------------------------------------------- limits
def _phi_rlp_line(mode, mu, all_phi, Z, rlp):
    """(phi_RLP, source) of one line from all its packings' phi."""
    lowest = float(np.nanmin(all_phi))
    if mode == "lowest":
        return lowest, "lowest"
    if mode == "theory":
        return float(eos.phi_rlp_theory(Z)), "theory"
    rows = np.flatnonzero(rlp["mu"].astype(float) == mu) if rlp is not None else []
    if not len(rows):
        log.warning("mu=%g: not in rlp.csv; phi_RLP from the lowest packing", mu)
        return lowest, "lowest (not in rlp.csv)"
    value, method = float(rlp["phi_rlp"][rows[0]]), rlp["method"][rows[0]]
    if not math.isfinite(value):
        log.warning("mu=%g: no rlp fit (%s); phi_RLP from the lowest packing", mu, method)
        return lowest, f"lowest (rlp.csv: {method})"
    return value, "extrapolated"


def _phi_rcp(mode, cols, phi_rcp):
    if mode == "mu0":
        phi0 = cols["phi"].astype(float)[cols["mu"].astype(float) == 0]
        phi0 = phi0[~np.isnan(phi0)]
        if phi0.size:
            return _nanmean(phi0), f"mu0: mean phi of {phi0.size} mu=0 packings"
        log.warning("phi_rcp_source is 'mu0' but there is no mu = 0 packing: phi_RCP = %g",
                    phi_rcp)  # fmt: skip
        return float(phi_rcp), "value (no mu = 0 packing for mu0)"
    return float(phi_rcp), "value"


def _check_model_on_grid(values, info, cfg, what: str) -> None:
    """The sigma2 model must be finite and > 0 on the line's whole grid, [phi_RLP, phi_RCP]:
    name the config keys when a too flexible form leaves it there (values: (..., G))."""
    bad = ~np.all(np.isfinite(values) & (values > 0), axis=-1)
    if np.any(bad):
        n_bad = int(np.sum(bad))
        raise ValueError(
            f"equation_of_state: line mu={info['mu']:g}: {what}"
            f"{f' ({n_bad} of {bad.size})' if bad.ndim else ''} of the sigma2 model "
            f"(sigma2_model={cfg['sigma2_model']}, degree={cfg['degree']}) is not finite and "
            f"positive on [phi_RLP, phi_RCP] = [{info['phi_rlp']:.4f}, {info['phi_rcp']:.4f}]:"
            f" the form is too flexible for the line's {info['n_fitted']} packings; lower "
            "equation_of_state.degree or use sigma2_model: collapse"
        )


# --------------------------------------------------------------------------- systematics
def _gas_systematic(cols, idx, used, used_err, line, sub, grids, rcps, cfg) -> dict:
    """The EOS of each gas and the test of (phi, Z) -> sigma2 (``analysis.eos``).

    One shape ln sigma2_0(phi) with one offset c_g per gas (phi_i) is fitted to the packings
    of the fit (``fit_log_sigma2_offsets``, the configured degree); the EOS of gas g is
    integrated on every line's grid with sigma2_g = e^{c_g} sigma2_0. Returns ``per_gas``
    (a list over gases of the per-line (1/X, ds) of ``eos_on_grid``, None where a line has no
    grid) and ``record`` (offsets, nested tests, X of each gas at each line's phi_RCP).
    With one gas there is nothing to compare (``per_gas`` empty).
    """
    if GAS_COLUMN not in cols:
        return {"per_gas": [], "record": {"note": f"no {GAS_COLUMN} column"}}
    group = cols[GAS_COLUMN].astype(float)[idx]
    phi = cols["phi"].astype(float)[idx]
    if np.unique(group).size < 2:
        return {"per_gas": [], "record": {"note": "one gas: no gas systematic"}}
    record = eos.gas_dependence_test(phi, used[idx], used_err[idx], group, line, cfg["degree"])
    fit = eos.fit_log_sigma2_offsets(phi, used[idx], used_err[idx], group, cfg["degree"])
    try:
        per_gas, at_rcp = _per_gas_eos(fit, sub, grids, rcps, cfg)
    except ValueError as err:  # a gas's curve not finite and positive on some grid
        log.warning("gas systematic not assessed: %s", err)
        record["failed"] = str(err)
        return {"per_gas": [], "record": record}
    record["X_at_phi_rcp_per_gas"] = dict(zip(record["labels"], at_rcp, strict=True))
    record["rule"] = (
        "X_gas, s_gas = max over gases of |X_g - X|, |s_g - s|; the EOS of gas g uses "
        "sigma2_g = exp(c_g) sigma2_0(phi), one shape and one offset per phi_i"
    )
    return {"per_gas": per_gas, "record": record}


def _per_gas_eos(fit, sub, grids, rcps, cfg):
    """Per gas, the per-line (1/X, ds) of sigma2_g = e^{c_g} sigma2_0, and X at phi_RCP."""
    per_gas, at_rcp = [], []
    with np.errstate(over="ignore", divide="ignore"):
        for c in fit["offsets"]:
            out, xs = [], []
            for info, grid, rcp in zip(sub, grids, rcps, strict=True):
                if grid is None:
                    out.append(None)
                    continue
                values = np.exp(c) * fit["shape"](grid)
                _check_model_on_grid(values, info, cfg, "the gas-offset fit")
                out.append(eos.eos_on_grid(grid, values, rcp))
                k = int(np.argmin(np.abs(grid - rcp)))
                xs.append({"mu": info["mu"], "X_at_phi_rcp": float(1.0 / out[-1][0][k])})
            per_gas.append(out)
            at_rcp.append(xs)
    return per_gas, at_rcp


def _rcp_state(cols, ok, used, used_err, fits, sub) -> dict | None:
    """The mu = 0 packings as the RCP state: phi, sigma2 and d(1/X)/dphi there.

    Eq. (1) gives d(1/X)/dphi = 1/(phi^2 sigma2): X can reach 0 at a finite phi_RCP only if
    the integral diverges there, which needs sigma2 -> 0 as phi -> phi_RCP. The measured
    sigma2 of the RCP packings is the direct test: ``sigma2`` is their weighted mean with
    ``sigma2_err`` = max(1/sqrt(sum w), scatter / sqrt(n)) (V_g^2 per particle).
    """
    m = (cols["mu"].astype(float) == 0.0) & ok
    if not m.any():
        return None
    phi = cols["phi"].astype(float)[m]
    s2, e = used[m], used_err[m]
    w = 1.0 / e**2
    mean = float(np.sum(w * s2) / np.sum(w))
    err = float(1.0 / np.sqrt(np.sum(w)))
    if m.sum() > 1:
        err = max(err, float(np.std(s2, ddof=1) / np.sqrt(m.sum())))
    phi_m = float(phi.mean())
    phi_e = float(phi.std(ddof=1) / np.sqrt(phi.size)) if phi.size > 1 else float("nan")
    j = next((k for k, info in enumerate(sub) if info["mu"] == 0.0), None)
    model = float(fits[j](phi_m)) if j is not None and j < len(fits) else float("nan")
    return {
        "n": int(m.sum()),
        "phi": phi_m,
        "phi_err": phi_e,
        "sigma2": mean,
        "sigma2_err": err,
        "sigma2_model": model,
        "inv_X_slope": 1.0 / (phi_m**2 * mean),
        "inv_X_slope_err": err / (phi_m**2 * mean**2),
        "rule": "X -> 0 at phi_RCP needs sigma2 -> 0 there (Eq. 1); sigma2 = weighted mean "
        "of the mu = 0 packings, err = max(1/sqrt(sum w), std/sqrt(n)); inv_X_slope = "
        "d(1/X)/dphi = 1/(phi^2 sigma2) in 1/V_g",
    }


def _integrate(lines, grids, phi, s2, s2e, line, cfg, phi_rcps, rng=None):
    """Central X, ds per line (and bootstrap replicas when rng is given)."""
    n_lines = len(lines)
    fits = eos.fit_sigma2_model(phi, s2, s2e, line, cfg["sigma2_model"], cfg["degree"], n_lines)
    out = []
    for k, grid in enumerate(grids):
        if grid is None:
            out.append(None)
            continue
        with np.errstate(over="ignore"):  # an overflow is reported by the check
            on_grid = fits[k](grid)
        _check_model_on_grid(on_grid, lines[k], cfg, "the fit")
        out.append(eos.eos_on_grid(grid, on_grid, phi_rcps[k]))
    boot = None
    if rng is not None and cfg["n_boot"] > 0:
        boot = eos.bootstrap_sigma2(
            phi, s2, s2e, line, grids, cfg["sigma2_model"], cfg["degree"], cfg["n_boot"], rng
        )
        for k, values in enumerate(boot):
            if values is not None:
                _check_model_on_grid(values, lines[k], cfg, "a bootstrap refit")
    return fits, out, boot


# --------------------------------------------------------------------------- the class
def _judge_packings(cols, packings, name) -> dict[str, np.ndarray]:
    """packings.csv's ``homogeneous`` and ``phi_J`` for each fluctuation row, matched on the
    state-point columns (NaN for a row packings.csv lacks, or when it is not given)."""
    n = len(cols["phi"])
    out = {"homogeneous": np.full(n, np.nan), "phi_J": np.full(n, np.nan)}
    if packings is None:
        return out
    require_columns(packings, PACKING_COLUMNS, name)
    pk = _columns(packings)

    def key(table, i):
        return tuple(str(_native(table[c][i])) for c in STATE_POINT_COLUMNS)

    where = {key(pk, i): i for i in range(len(pk["phi_J"]))}
    for r in range(n):
        i = where.get(key(cols, r))
        if i is not None:
            out["homogeneous"][r] = float(pk["homogeneous"][i])
            out["phi_J"][r] = float(pk["phi_J"][i])
    return out


def _hom_systematic(table, other, any_het: bool) -> dict[str, np.ndarray]:
    """X_hom, s_hom of ``table``'s rows against ``other`` (the EOS the other way round),
    interpolated in phi within each line; 0 (X finite) when no packing is heterogeneous."""
    X = np.asarray(table["X"], dtype=float)
    s = np.asarray(table["s"], dtype=float)
    if not any_het:
        return {"X_hom": np.where(np.isfinite(X), 0.0, np.nan), "s_hom": np.zeros(s.size)}
    x_hom, s_hom = np.full(X.size, np.nan), np.full(s.size, np.nan)
    if other is None:
        return {"X_hom": x_hom, "s_hom": s_hom}
    mu = np.asarray(table["mu"], dtype=float)
    phi = np.asarray(table["phi"], dtype=float)
    o_mu = np.asarray(other["mu"], dtype=float)
    for m in np.unique(mu):
        rows, o = np.flatnonzero(mu == m), np.flatnonzero(o_mu == m)
        if not o.size:
            continue
        o_phi, order = np.unique(np.asarray(other["phi"], dtype=float)[o], return_index=True)
        inside = (phi[rows] >= o_phi[0] - 1e-12) & (phi[rows] <= o_phi[-1] + 1e-12)
        r = rows[inside]
        if o_phi.size == 1:  # a single-row line (the RCP point): compared where phi agrees
            s_hom[r] = np.abs(s[r] - np.asarray(other["s"], dtype=float)[o][order[0]])
            continue
        # 1/X and s are monotone and smooth in phi (1/X through phi_RLP, where it is 0):
        # a monotone cubic (PCHIP) between the other table's grid nodes
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_o = 1.0 / np.asarray(other["X"], dtype=float)[o][order]
            x_o = 1.0 / interpolate.PchipInterpolator(o_phi, inv_o)(phi[r])
            x_hom[r] = np.abs(X[r] - x_o)
        s_o = interpolate.PchipInterpolator(o_phi, np.asarray(other["s"], dtype=float)[o][order])
        s_hom[r] = np.abs(s[r] - s_o(phi[r]))
    return {"X_hom": x_hom, "s_hom": s_hom}


def _phi_minus_phi_j(cols, judged, used) -> list[dict]:
    """Per line, the mean and the largest phi - phi_J of the packings used (NaN phi_J
    skipped): how far the EOS's phi sits above the jamming point."""
    mu = cols["mu"].astype(float)
    gap = cols["phi"].astype(float) - judged["phi_J"][used]
    out = []
    for m in np.unique(mu):
        g = gap[(mu == m) & np.isfinite(gap)]
        out.append({"mu": float(m), "n": int(g.size),
                    "mean": float(g.mean()) if g.size else None,
                    "max": float(g.max()) if g.size else None})  # fmt: skip
    return out


class EquationOfState:
    """X(phi) and s(phi) per Z(mu) line from per-packing fluctuation densities.

    ``EquationOfState(settings).compute(fluctuation_density, s_rcp, rlp)`` returns an
    ``EOSResult`` (module docstring: inputs, rules, output columns and units).
    """

    def __init__(self, settings: EOSSettings | Mapping[str, Any]):
        self.settings = EOSSettings.from_config(settings)

    def compute(
        self,
        fluctuations: Mapping[str, Any],
        s_rcp: Mapping[str, Any],
        rlp: Mapping[str, Any] | None = None,
        *,
        packings: Mapping[str, Any] | None = None,
        names=("fluctuation_density.csv", "rlp.csv", "packings.csv"),
    ) -> EOSResult:
        """fluctuations: the fluctuation_density columns; s_rcp: the ``s_rcp.json`` record;
        rlp: the rlp columns (needed when phi_rlp is ``extrapolated``); packings: the
        packings.csv columns ``PACKING_COLUMNS`` (its ``homogeneous`` judgement and phi_J;
        without it no packing is judged, and the provenance says so); names: how the
        tables are named in errors. Raises ``NothingToIntegrate`` when no packing has a
        finite positive density.

        The homogeneity rule (``heterogeneous``): the EOS of the packings it keeps, and
        ``X_hom``, ``s_hom`` = |X - X'|, |s - s'| against the EOS X', s' made the other
        way (heterogeneous packings kept instead of left out, or the reverse), X', s'
        interpolated in phi onto this table's rows of the same line (NaN where that line
        has no EOS the other way, or outside its phi range); 0 where no packing is
        heterogeneous."""
        st = self.settings
        require_columns(fluctuations, FLUCTUATION_COLUMNS, names[0])
        cols = _columns(fluctuations)
        judged = _judge_packings(cols, packings, names[2])
        het = judged["homogeneous"] == 0.0
        # the rows each rule keeps; the EOS is made by the setting's rule, and by the other
        # one for X_hom, s_hom
        rows = {"exclude": ~het, "keep": np.ones_like(het)}
        used = rows[st.heterogeneous]
        main = {k: v[used] for k, v in cols.items()}
        result = self._compute(main, s_rcp, rlp, names)
        other = None
        if het.any():
            (other_rule,) = set(HETEROGENEOUS_RULES) - {st.heterogeneous}
            try:
                other = self._compute({k: v[rows[other_rule]] for k, v in cols.items()},
                                      s_rcp, rlp, names)  # fmt: skip
            except NothingToIntegrate as err:
                log.warning("no EOS the other way round for X_hom: %s", err)
        table = {**result.table, **_hom_systematic(result.table, other.table if other else None,
                                                   bool(het.any()))}  # fmt: skip
        result = EOSResult({c: table[c] for c in EOS_COLUMNS}, result.provenance)
        hom_ids = [{c: _native(cols[c][i]) for c in STATE_POINT_COLUMNS}
                   for i in np.flatnonzero(het)]  # fmt: skip
        result.provenance["homogeneity"] = {
            "rule": (
                "packings.csv homogeneous (analysis.fluctuations.homogeneous): plateau <= "
                "plateau_reference(N) + homogeneity_sigma * plateau_err"
            ),
            "heterogeneous": st.heterogeneous,
            "judged": packings is not None,
            "heterogeneous_packings": hom_ids,
            "not_judged": int(np.isnan(judged["homogeneous"]).sum()),
            "systematic": "X_hom, s_hom: |change| against the EOS made the other way",
        }
        result.provenance["phi_used"] = PHI_USED
        result.provenance["phi_minus_phi_J"] = _phi_minus_phi_j(main, judged, used)
        if hom_ids:
            log.info("%d heterogeneous packing(s) %s: %s", len(hom_ids),
                     "kept" if st.heterogeneous == "keep" else "left out", hom_ids)  # fmt: skip
        return result

    def _compute(self, cols, s_rcp, rlp, names) -> EOSResult:
        """The equation of state of the packings in ``cols`` (column arrays)."""
        st = self.settings
        cfg = st.as_dict()
        if st.phi_rlp == "extrapolated":
            if rlp is None:
                raise ValueError("phi_rlp is 'extrapolated' but no rlp table was given")
            require_columns(rlp, RLP_COLUMNS, names[1])
            rlp = _columns(rlp)
        finite = np.isfinite(cols["phi"].astype(float))
        cols = {k: v[finite] for k, v in cols.items()}
        phi_all = cols["phi"].astype(float)
        Z_all = cols["Z"].astype(float)
        mu_all = cols["mu"].astype(float)
        used, used_err, alt, non_ext, density_note, all_nmax = fluctuation_density_used(
            cols, st.plateau_max
        )
        ok = _positive(used, used_err) & np.isfinite(Z_all)
        dropped = [{c: _native(cols[c][i]) for c in STATE_POINT_COLUMNS}
                   for i in np.flatnonzero(~ok)]  # fmt: skip
        for rec in dropped:
            log.warning("packing %s: no finite positive fluctuation density, left out of the "
                        "fit (its phi still counts for phi_RLP)", rec)  # fmt: skip
        if not ok.any():
            raise NothingToIntegrate(
                f"{names[0]}: no packing has a finite sigma2 (all {len(dropped)} left out: no "
                "extensive fluctuation regime was found; larger packings are needed)"
            )
        phi_rcp_global, phi_rcp_src = _phi_rcp(st.phi_rcp_source, cols, st.phi_rcp)

        # Lines: one per mu, from ALL packings (phi_RLP, Z); the fit uses those with a density.
        lines = []
        for mu in np.unique(mu_all[~np.isnan(mu_all)]):
            rows = np.flatnonzero(mu_all == mu)
            fit_rows = rows[ok[rows]]
            phi = phi_all[rows]
            Z = _nanmean(Z_all[rows])
            rlp_k, rlp_src = _phi_rlp_line(st.phi_rlp, float(mu), phi, Z, rlp)
            info = {
                "mu": float(mu),
                "Z": Z,
                "Z_err": float(_nanstd(Z_all[rows]) / np.sqrt(rows.size))
                if rows.size > 1
                else None,
                "n_packings": int(rows.size),
                "n_fitted": int(fit_rows.size),
                "n_non_extensive": int(non_ext[rows].sum()),
                "phi_min": float(phi.min()),
                "phi_max": float(phi.max()),
                "phi_fit_min": float(phi_all[fit_rows].min()) if fit_rows.size else math.nan,
                "phi_fit_max": float(phi_all[fit_rows].max()) if fit_rows.size else math.nan,
                "phi_rlp": rlp_k,
                "phi_rlp_source": rlp_src,
                "phi_rcp": phi_rcp_global,
                "phi_rcp_source": phi_rcp_src,
            }
            info["n_below_phi_rlp"] = int((phi < rlp_k - 1e-12).sum())
            if info["n_below_phi_rlp"]:
                log.warning("line mu=%g: %d packings lie below phi_RLP=%.4f (%s)", mu,
                            info["n_below_phi_rlp"], rlp_k, rlp_src)  # fmt: skip
            if float(mu) == 0.0:
                # The frictionless packings are the RCP state (the paper: X -> 0 there), not
                # a line to integrate: their phi spans only a few 1e-3.
                info["phi_rcp"], info["phi_rcp_source"] = _nanmean(phi), RCP_STATE
                log.info("mu=0: the RCP state point, phi = %.4f (%d packings): one row with "
                         "s = s(phi_RCP)", info["phi_rcp"], rows.size)  # fmt: skip
            elif rlp_k >= phi_rcp_global:
                if info["phi_max"] > rlp_k:
                    info["phi_rcp"], info["phi_rcp_source"] = info["phi_max"], "densest"
                    log.info("line mu=%g: phi_RLP=%.4f >= phi_RCP=%.4f: its own phi_RCP is "
                             "its densest packing, %.4f", mu, rlp_k, phi_rcp_global,
                             info["phi_max"])  # fmt: skip
                else:
                    info["phi_rcp"], info["phi_rcp_source"] = info["phi_max"], "degenerate"
                    log.warning("line mu=%g: every packing at phi=%.4f >= phi_RLP: the RCP "
                                "point, one row with s = s(phi_RCP)", mu,
                                info["phi_max"])  # fmt: skip
            if st.sigma2_model == "per_line" and not fit_rows.size:
                info["skipped"] = "per_line model and no packing with a fluctuation density"
                log.warning("line mu=%g skipped: %s", mu, info["skipped"])
            lines.append((info, fit_rows))

        fitted = [k for k, (info, _) in enumerate(lines) if "skipped" not in info]
        # per_line fits only the lines that have packings; collapse fits all lines at once
        idx = np.concatenate([lines[k][1] for k in fitted])
        line = np.concatenate([np.full(lines[k][1].size, j) for j, k in enumerate(fitted)])
        sub = [lines[k][0] for k in fitted]
        grids = [
            None
            if info["phi_rcp_source"] in ("degenerate", RCP_STATE)
            else eos.eos_grid(info["phi_rlp"], info["phi_max"], info["phi_rcp"], st.n_grid)
            for info in sub
        ]
        rcps = [info["phi_rcp"] for info in sub]
        rng = np.random.default_rng(st.seed)
        fit_args = (phi_all[idx], used[idx], used_err[idx], line)
        fits, central, boot = _integrate(sub, grids, *fit_args, cfg, rcps, rng)
        collapse = eos.collapse_test(*fit_args, st.degree, st.collapse_alpha)
        for row in collapse["lines"]:
            row["mu"] = sub[row.pop("line")]["mu"]
        log.info("Fig. 1b collapse test: chi2/dof %.2f one curve, %.2f per line, p = %.2g "
                 "(%.2g with errors scaled): %s",
                 collapse["chi2_dof_collapse"], collapse["chi2_dof_per_line"],
                 collapse["p_value"], collapse["p_value_scaled"],
                 collapse["verdict"])  # fmt: skip
        # window: the EOS with the other readings of sigma2 (see fluctuation_density_used)
        shifted = [
            _integrate(sub, grids, phi_all[idx], a[idx], used_err[idx], line, cfg, rcps)[1]
            for a in (alt, all_nmax)
            if np.any(a[idx] != used[idx])
        ]
        # gas: one ln sigma2 offset per phi_i on one shape; the EOS of each gas
        gas = _gas_systematic(cols, idx, used, used_err, line, sub, grids, rcps, cfg)
        forms, forms_failed = {}, {}
        for m, d in alternative_forms(st.sigma2_model, st.degree):
            try:
                other = {**cfg, "sigma2_model": m, "degree": d}
                forms[(m, d)] = _integrate(sub, grids, *fit_args, other, rcps)[1]
            except ValueError as err:
                forms_failed[f"{m}, degree {d}"] = str(err)
                log.warning("sigma2 form %s, degree %d left out of X_form: %s", m, d, err)
        s0, s0_stat = float(s_rcp["value"]), float(s_rcp["stat_err"])
        s0_sys = float(s_rcp["sys_err"]) if math.isfinite(float(s_rcp["sys_err"])) else 0.0
        s_rcp_boot = s0 + s0_stat * rng.standard_normal(st.n_boot)

        parts = []
        for j, (info, grid) in enumerate(zip(sub, grids, strict=True)):
            if grid is None:  # the RCP point
                phi_point = info["phi_rcp"] if info["phi_rcp_source"] == RCP_STATE else \
                    info["phi_max"]  # fmt: skip
                nan = np.array([np.nan])
                block = {"phi": np.array([phi_point]), "X": nan, "X_err": nan, "X_sys": nan,
                         "s": np.array([s0]), "s_err": np.array([s0_stat]),
                         "s_sys": np.array([s0_sys]), "X_form": nan, "s_form": np.zeros(1),
                         "X_gas": nan, "s_gas": np.zeros(1),
                         "extrapolated": np.zeros(1, dtype=bool)}  # fmt: skip
            else:
                block = self._line_block(j, info, grid, central, boot, shifted, forms, gas,
                                         s0, s0_sys, s_rcp_boot)  # fmt: skip
                if st.sigma2_model == "per_line":
                    info["fit"] = fits[j].as_dict()
                log.info(
                    "line mu=%g Z=%.3f: %d packings (%d fitted), phi in [%.4f, %.4f], "
                    "phi_RLP=%.4f (%s), phi_RCP=%.4f (%s)",
                    info["mu"], info["Z"], info["n_packings"], info["n_fitted"],
                    info["phi_min"], info["phi_max"], info["phi_rlp"], info["phi_rlp_source"],
                    info["phi_rcp"], info["phi_rcp_source"],
                )  # fmt: skip
            n = block["phi"].size
            for k in ("mu", "Z", "phi_rlp", "phi_rcp"):
                block[k] = np.full(n, float(info[k]))
            for k in ("phi_rlp_source", "phi_rcp_source"):
                block[k] = np.full(n, info[k], dtype=object)
            parts.append(block)
        table = {c: np.concatenate([p[c] for p in parts]) for c in EOS_COLUMNS
                 if c not in HOM_COLUMNS}  # fmt: skip

        provenance = {
            "step": "equation_of_state",
            "analysis_version": analysis.__version__,
            "units": {**EQUATION_OF_STATE.units(), "sigma2": "V_g^2 per particle"},
            "equations": {
                "compactivity": "1/X = int_{phi_RLP}^{phi} dphi' / (phi'^2 sigma2(phi'))  (Eq. 1)",
                "entropy": "s - s(phi_RCP) = int_{phi}^{phi_RCP} dphi' / (X(phi') phi'^2)  (Eq. 2)",
                "quadrature": "scipy.integrate.cumulative_simpson on the table's phi grid",
            },
            "config": cfg,
            "phi_rcp": {"value": phi_rcp_global, "source": phi_rcp_src},
            "s_rcp": dict(s_rcp),
            "fluctuation_density": density_note,
            "errors": (
                "bootstrap: packings resampled within each line and sigma2 perturbed by its "
                "error (lognormal); X_err, s_err = half the central 68% interval; conditional "
                "on phi_RLP, phi_RCP; s_err includes stat_err of s(phi_RCP). X_sys, s_sys: "
                "non-extensive packings at sigma2_nmax against their window sigma2, or every "
                "packing at sigma2_nmax (the larger change: the range of plateau_max); s_sys "
                "adds sys_err of s(phi_RCP) in quadrature (0 where not assessed). X_form, "
                "s_form: max |difference| from the alternative sigma2 forms (sigma2_forms). "
                "X_gas, s_gas: max |difference| from the EOS of each gas (sigma2_gas)"
            ),
            "sigma2_forms": {
                "used": [f"{m}, degree {d}" for m, d in forms],
                "failed": forms_failed,
            },
            "fit_collapse": fits[0].as_dict()
            if st.sigma2_model == "collapse" and fits
            else None,  # fmt: skip
            "sigma2_collapse": collapse,
            "sigma2_gas": gas["record"],
            "rcp_state": _rcp_state(cols, ok, used, used_err, fits, sub),
            "lines": [info for info, _ in lines],
            "packings_not_fitted": dropped,
        }
        log.info("phi_RCP = %.4f (%s); s(phi_RCP) = %.4g +- %.2g (%s)", phi_rcp_global,
                 phi_rcp_src, s0, s0_stat, s_rcp["source"])  # fmt: skip
        return EOSResult(table, provenance)

    def _line_block(self, j, info, grid, central, boot, shifted, forms, gas, s0, s0_sys,
                    s_rcp_boot) -> dict[str, np.ndarray]:  # fmt: skip
        """The columns of line j on its grid: X, s and their errors (module docstring)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_x, ds = central[j]
            X = 1.0 / inv_x
            if boot is not None:
                inv_b, ds_b = eos.eos_on_grid(grid, boot[j], info["phi_rcp"])
                X_err = eos.robust_sd(np.where(inv_b > 0, 1.0 / inv_b, np.nan))
                s_err = eos.robust_sd(s_rcp_boot[:, None] + ds_b)
                X_err[0] = np.nan  # X = inf at phi_RLP
            else:
                X_err = s_err = np.full(grid.size, np.nan)
            if shifted:
                X_sys = np.max([np.abs(X - 1.0 / sh[j][0]) for sh in shifted], axis=0)
                X_sys[0] = np.nan
                ds_sys = np.max([np.abs(ds - sh[j][1]) for sh in shifted], axis=0)
                s_sys = np.hypot(ds_sys, s0_sys)
            else:
                X_sys = np.where(np.isfinite(X), 0.0, np.nan)
                s_sys = np.full(grid.size, s0_sys)
            if forms:
                X_form = np.max([np.abs(X - 1.0 / f[j][0]) for f in forms.values()], axis=0)
                s_form = np.max([np.abs(ds - f[j][1]) for f in forms.values()], axis=0)
                X_form[0] = np.nan  # X = inf at phi_RLP
            else:
                X_form = s_form = np.full(grid.size, np.nan)
            if gas["per_gas"]:
                X_gas = np.max([np.abs(X - 1.0 / g[j][0]) for g in gas["per_gas"]], axis=0)
                s_gas = np.max([np.abs(ds - g[j][1]) for g in gas["per_gas"]], axis=0)
                X_gas[0] = np.nan
            else:
                X_gas = s_gas = np.full(grid.size, np.nan)
        lo = info["phi_fit_min"] if math.isfinite(info["phi_fit_min"]) else np.inf
        hi = info["phi_fit_max"] if math.isfinite(info["phi_fit_max"]) else -np.inf
        return {"phi": grid, "X": X, "X_err": X_err, "X_sys": X_sys, "s": s0 + ds,
                "s_err": s_err, "s_sys": s_sys, "X_form": X_form, "s_form": s_form,
                "X_gas": X_gas, "s_gas": s_gas,
                "extrapolated": (grid < lo - 1e-12) | (grid > hi + 1e-12)}  # fmt: skip
