"""Steps ``equation_of_state``, ``fig1c`` and ``fig1d``: X(phi), Eq. (1), and s(phi), Eq. (2).

Input: ``fluctuation_density.csv`` (one row per packing: state-point columns, ``phi``, ``Z``,
``sigma2`` = var(W_n)/n in V_g^2 per particle, ``sigma2_err``) and, when
``s_rcp_source == "shannon"``, ``shannon_entropy.csv`` (state-point columns, ``s``, ``s_err``).

Output: ``equation_of_state.csv`` with columns ``mu, Z, phi, X, X_err, s, s_err,
extrapolated``: X in units of V_g/lambda, s in units of lambda, on a grid from phi_RLP to
max(largest phi of the line, phi_RCP) for every Z(mu) line; ``extrapolated`` marks grid points
outside the phi range of the line's packings (the sigma2 model is extrapolated there). X is
infinite at phi_RLP, where X_err is NaN. Errors are bootstrap half-widths of the central 68 %
interval (see ``analysis.eos.bootstrap_sigma2``), conditional on phi_RLP and phi_RCP; s_err
includes the uncertainty of s(phi_RCP). The provenance JSON beside the table records the
fits (coefficients, covariance, chi2/dof), phi_RLP / phi_RCP / s(phi_RCP) used and where they
came from, and every dropped packing or skipped line.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pandas as pd

import analysis
from analysis import eos
from analysis.io import STATE_POINT_COLUMNS, atomic_savefig, atomic_write_csv

log = logging.getLogger(__name__)

FLUCTUATION_COLUMNS = [*STATE_POINT_COLUMNS, "phi", "Z", "sigma2", "sigma2_err"]
SHANNON_COLUMNS = ["mu", "s", "s_err"]
EOS_COLUMNS = ["mu", "Z", "phi", "X", "X_err", "s", "s_err", "extrapolated"]

PHI_RLP_CHOICES = ("lowest", "theory")
PHI_RCP_SOURCES = ("value", "mu0")
S_RCP_SOURCES = ("shannon", "value")

DEFAULTS = dict(
    sigma2_model="collapse",
    degree=1,
    phi_rlp="lowest",
    phi_rcp_source="value",
    phi_rcp=0.634,
    s_rcp_source="shannon",
    s_rcp=1.1,
    s_rcp_err=0.0,
    n_grid=201,
    n_boot=200,
    seed=1,
)


def _check_choice(key, value, choices):
    if value not in choices:
        raise ValueError(f"equation_of_state.{key} = {value!r}; expected one of {choices}")


def _check_config(cfg: dict) -> None:
    unknown = set(cfg) - set(DEFAULTS)
    if unknown:
        raise ValueError(f"unknown equation_of_state keys: {sorted(unknown)}")
    _check_choice("sigma2_model", cfg["sigma2_model"], eos.SIGMA2_MODELS)
    _check_choice("phi_rlp", cfg["phi_rlp"], PHI_RLP_CHOICES)
    _check_choice("phi_rcp_source", cfg["phi_rcp_source"], PHI_RCP_SOURCES)
    _check_choice("s_rcp_source", cfg["s_rcp_source"], S_RCP_SOURCES)
    for key, lo in (("degree", 0), ("n_grid", 5), ("n_boot", 0)):
        v = cfg[key]
        if isinstance(v, bool) or int(v) != v or v < lo:
            raise ValueError(f"equation_of_state.{key} must be an integer >= {lo}, got {v!r}")
    if not 0.0 < float(cfg["phi_rcp"]) < 1.0:
        raise ValueError(f"equation_of_state.phi_rcp must lie in (0, 1), got {cfg['phi_rcp']}")
    if not (np.isfinite(cfg["s_rcp"]) and cfg["s_rcp_err"] >= 0):
        raise ValueError("equation_of_state.s_rcp must be finite and s_rcp_err >= 0")


def _require_columns(df: pd.DataFrame, columns, name: str) -> None:
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{name}: missing columns {missing} (has {list(df.columns)})")


def _s_rcp(shannon: pd.DataFrame | None, cfg: dict, name: str) -> dict:
    """s(phi_RCP): mean Shannon s over mu = 0 packings if finite, else the config value."""
    fallback = {
        "s_rcp": float(cfg["s_rcp"]),
        "s_rcp_err": float(cfg["s_rcp_err"]),
        "source": "config value equation_of_state.s_rcp",
    }
    if cfg["s_rcp_source"] == "value":
        return fallback
    if shannon is None:
        log.warning("s_rcp_source is 'shannon' but no Shannon table given: using s_rcp=%g",
                    cfg["s_rcp"])  # fmt: skip
        return {**fallback, "source": fallback["source"] + " (no Shannon table)"}
    _require_columns(shannon, SHANNON_COLUMNS, name)
    rcp = shannon[(shannon["mu"] == 0) & np.isfinite(shannon["s"])]
    if rcp.empty:
        log.warning("%s has no finite s at mu = 0: using s_rcp=%g", name, cfg["s_rcp"])
        return {**fallback, "source": fallback["source"] + f" ({name}: no finite s at mu=0)"}
    s = rcp["s"].to_numpy(float)
    err = rcp["s_err"].to_numpy(float)
    n = s.size
    # Error of the mean: the larger of the propagated per-packing errors and the scatter.
    se_prop = np.sqrt(np.nansum(err**2)) / n
    se_scatter = s.std(ddof=1) / np.sqrt(n) if n > 1 else 0.0
    return {
        "s_rcp": float(s.mean()),
        "s_rcp_err": float(max(se_prop, se_scatter)),
        "source": f"mean s over {n} mu=0 packings of {name}",
    }


def compute_equation_of_state(
    fluctuations: pd.DataFrame,
    shannon: pd.DataFrame | None = None,
    *,
    names=("fluctuation_density.csv", "shannon_entropy.csv"),
    **config,
):
    """X(phi) and s(phi) per Z(mu) line from per-packing fluctuation densities (tables in memory).

    ``config`` takes the ``equation_of_state`` keys (see ``DEFAULTS`` and the config schema).
    Returns (eos table with ``EOS_COLUMNS``, provenance dict).
    """
    cfg = {**DEFAULTS, **config}
    _check_config(cfg)
    _require_columns(fluctuations, FLUCTUATION_COLUMNS, names[0])
    df = fluctuations.copy()
    ok = (
        np.isfinite(df["sigma2"])
        & np.isfinite(df["sigma2_err"])
        & (df["sigma2"] > 0)
        & (df["sigma2_err"] > 0)
        & np.isfinite(df["phi"])
        & np.isfinite(df["Z"])
    )
    dropped = df.loc[~ok, STATE_POINT_COLUMNS].to_dict("records")
    for rec in dropped:
        log.warning("dropping packing %s: no finite positive sigma2 / sigma2_err / phi / Z", rec)
    df = df[ok].reset_index(drop=True)
    if df.empty:
        raise NothingToIntegrate(
            f"{names[0]}: no packing has a finite sigma2 (all {len(dropped)} dropped: no "
            "extensive fluctuation regime was found; larger packings are needed)"
        )

    # phi_RCP
    if cfg["phi_rcp_source"] == "mu0":
        phi0 = fluctuations.loc[fluctuations["mu"] == 0, "phi"].dropna()
        if phi0.empty:
            raise ValueError(f"phi_rcp_source is 'mu0' but {names[0]} has no mu = 0 packing")
        phi_rcp = float(phi0.mean())
        phi_rcp_src = f"mean phi of {phi0.size} mu=0 packings"
    else:
        phi_rcp = float(cfg["phi_rcp"])
        phi_rcp_src = "config value equation_of_state.phi_rcp"
    s_rcp = _s_rcp(shannon, cfg, names[1])

    # Lines: one per mu; Z is the mean Z of the line's packings.
    lines = []
    for mu, grp in df.groupby("mu", sort=True):
        Z = float(grp["Z"].mean())
        phi_lo, phi_hi = float(grp["phi"].min()), float(grp["phi"].max())
        rlp = phi_lo if cfg["phi_rlp"] == "lowest" else float(eos.phi_rlp_theory(Z))
        info = {
            "mu": float(mu),
            "Z": Z,
            "Z_err": float(grp["Z"].std(ddof=1) / np.sqrt(len(grp))) if len(grp) > 1 else None,
            "n_packings": int(len(grp)),
            "phi_min": phi_lo,
            "phi_max": phi_hi,
            "phi_rlp": rlp,
        }
        if rlp >= phi_rcp:
            log.warning(
                "line mu=%g (Z=%.3f): phi_RLP=%.4f >= phi_RCP=%.4f, no range to integrate; "
                "its packings still enter a collapse fit",
                mu, Z, rlp, phi_rcp,
            )  # fmt: skip
            info["skipped"] = "phi_RLP >= phi_RCP"
        else:
            below = int((grp["phi"] < rlp).sum())
            if below:
                log.warning("line mu=%g: %d packings lie below phi_RLP=%.4f", mu, below, rlp)
            info["n_below_phi_rlp"] = below
        lines.append((info, grp.index.to_numpy()))
    if all("skipped" in info for info, _ in lines):
        raise NothingToIntegrate(
            f"every Z(mu) line has phi_RLP >= phi_RCP = {phi_rcp:.4f} "
            f"(phi_rlp = {cfg['phi_rlp']!r}); nothing to integrate"
        )

    # Packings of all lines with their line index; skipped lines have no grid.
    idx = np.concatenate([ix for _, ix in lines])
    line = np.concatenate([np.full(ix.size, k) for k, (_, ix) in enumerate(lines)])
    phi = df["phi"].to_numpy(float)[idx]
    s2 = df["sigma2"].to_numpy(float)[idx]
    s2e = df["sigma2_err"].to_numpy(float)[idx]
    fits = eos.fit_sigma2_model(phi, s2, s2e, line, cfg["sigma2_model"], cfg["degree"])
    grids = [
        None
        if "skipped" in info
        else eos.eos_grid(info["phi_rlp"], info["phi_max"], phi_rcp, cfg["n_grid"])
        for info, _ in lines
    ]

    rng = np.random.default_rng(cfg["seed"])
    boot = eos.bootstrap_sigma2(
        phi, s2, s2e, line, grids, cfg["sigma2_model"], cfg["degree"], cfg["n_boot"], rng
    )
    s_rcp_boot = s_rcp["s_rcp"] + s_rcp["s_rcp_err"] * rng.standard_normal(cfg["n_boot"])

    tables = []
    with np.errstate(divide="ignore"):
        for k, ((info, _), grid) in enumerate(zip(lines, grids, strict=True)):
            if grid is None:
                continue
            inv_x, ds = eos.eos_on_grid(grid, fits[k](grid), phi_rcp)
            X = 1.0 / inv_x
            if cfg["n_boot"] > 0:
                inv_b, ds_b = eos.eos_on_grid(grid, boot[k], phi_rcp)
                X_err = eos.robust_sd(np.where(inv_b > 0, 1.0 / inv_b, np.nan))
                s_err = eos.robust_sd(s_rcp_boot[:, None] + ds_b)
                X_err[0] = np.nan  # X = inf at phi_RLP
            else:
                X_err = s_err = np.full(grid.size, np.nan)
            tables.append(
                pd.DataFrame(
                    {
                        "mu": info["mu"],
                        "Z": info["Z"],
                        "phi": grid,
                        "X": X,
                        "X_err": X_err,
                        "s": s_rcp["s_rcp"] + ds,
                        "s_err": s_err,
                        "extrapolated": (grid < info["phi_min"] - 1e-12)
                        | (grid > info["phi_max"] + 1e-12),
                    }
                )
            )
            if cfg["sigma2_model"] == "per_line":
                info["fit"] = fits[k].as_dict()
            log.info(
                "line mu=%g Z=%.3f: %d packings, phi in [%.4f, %.4f], phi_RLP=%.4f",
                info["mu"], info["Z"], info["n_packings"], info["phi_min"], info["phi_max"],
                info["phi_rlp"],
            )  # fmt: skip
    table = pd.concat(tables, ignore_index=True)[EOS_COLUMNS]

    provenance = {
        "step": "equation_of_state",
        "analysis_version": analysis.__version__,
        "units": {"X": "V_g / lambda", "s": "lambda", "sigma2": "V_g^2 per particle"},
        "equations": {
            "compactivity": "1/X = int_{phi_RLP}^{phi} dphi' / (phi'^2 sigma2(phi'))  (Eq. 1)",
            "entropy": "s - s(phi_RCP) = int_{phi}^{phi_RCP} dphi' / (X(phi') phi'^2)  (Eq. 2)",
            "quadrature": "scipy.integrate.cumulative_simpson on the table's phi grid",
        },
        "config": cfg,
        "phi_rcp": {"value": phi_rcp, "source": phi_rcp_src},
        "s_rcp": s_rcp,
        "errors": (
            "bootstrap: packings resampled within each line and sigma2 perturbed by sigma2_err "
            "(lognormal); X_err, s_err = half the central 68% interval; conditional on phi_RLP, "
            "phi_RCP; s_err includes s_rcp_err"
        ),
        "fit_collapse": fits[0].as_dict() if cfg["sigma2_model"] == "collapse" else None,
        "lines": [info for info, _ in lines],
        "dropped_packings": dropped,
    }
    if cfg["sigma2_model"] == "collapse":
        f = fits[0]
        log.info(
            "collapse fit: degree %d, coef %s, chi2/dof = %.3g (%d dof)",
            f.degree, np.array2string(f.coef, precision=4), f.chi2_dof, f.dof,
        )  # fmt: skip
    log.info("phi_RCP = %.4f (%s); s(phi_RCP) = %.4g +- %.2g (%s)", phi_rcp, phi_rcp_src,
             s_rcp["s_rcp"], s_rcp["s_rcp_err"], s_rcp["source"])  # fmt: skip
    return table, provenance


def equation_of_state(fluctuations, table, *, shannon=None, **config) -> None:
    """Step ``equation_of_state``: read the fluctuation (and Shannon) tables, write the EOS table.

    fluctuations : path of ``fluctuation_density.csv``.
    table : path of the output ``equation_of_state.csv`` (provenance JSON beside it).
    shannon : path of ``shannon_entropy.csv`` or None; used when s_rcp_source == "shannon".
    config : the ``equation_of_state`` config section.
    """
    fluctuations = Path(fluctuations)
    if not fluctuations.is_file():
        raise FileNotFoundError(f"fluctuation table not found: {fluctuations}")
    flu = pd.read_csv(fluctuations)
    shan = None
    if shannon is not None and Path(shannon).is_file():
        shan = pd.read_csv(shannon)
    elif shannon is not None:
        log.warning("Shannon table %s does not exist", shannon)
    try:
        eos_df, prov = compute_equation_of_state(
            flu, shan, names=(str(fluctuations), str(shannon)), **config
        )
    except NothingToIntegrate as err:
        # A campaign whose packings are too small for an extensive regime still completes:
        # the table is written empty (header only) and says why, and the log warns.
        log.warning("equation of state not computed: %s", err)
        eos_df = pd.DataFrame(columns=EOS_COLUMNS)
        prov = {"step": "equation_of_state", "empty_reason": str(err), "config": dict(config)}
    prov["inputs"] = {"fluctuations": str(fluctuations), "shannon": shannon and str(shannon)}
    atomic_write_csv(eos_df, table, prov)
    log.info("wrote %s (%d rows, %d lines)", table, len(eos_df), eos_df["mu"].nunique())


class NothingToIntegrate(ValueError):
    """No Z(mu) line has a fluctuation density and a range [phi_RLP, phi] to integrate."""


def _figure(table, figure, plot):
    from matplotlib.figure import Figure

    from analysis.plots.eos import plot_compactivity, plot_entropy

    eos_df = pd.read_csv(table)
    _require_columns(eos_df, EOS_COLUMNS[:-1], str(table))
    fig = Figure(figsize=(4.5, 3.6), layout="constrained")
    ax = fig.add_subplot()
    {"compactivity": plot_compactivity, "entropy": plot_entropy}[plot](ax, eos_df)
    atomic_savefig(fig, figure, dpi=200)
    log.info("wrote %s", figure)


def fig1c(table, figure) -> None:
    """Step ``fig1c``: phi against X (log axis), one curve per Z, from ``equation_of_state.csv``."""
    _figure(table, figure, "compactivity")


def fig1d(table, figure) -> None:
    """Step ``fig1d``: s against phi, one curve per Z, from ``equation_of_state.csv``."""
    _figure(table, figure, "entropy")
