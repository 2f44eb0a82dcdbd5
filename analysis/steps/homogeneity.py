"""Step ``homogeneity``: structural homogeneity of one packing and of its initial gas.

For the jammed packing (``final.dump``) and for the configurations of its initial gas that
the deck dumped while preparing it (``gas.<step>.dump``, lammps_inputs/gas_*.in; their
statistics are stored by the ``packing`` step in ``summary.json`` under ``"gas"``):

- ``S_kmin``: the static structure factor S(k) = |sum_j exp(i k.r_j)|^2 / N averaged over
  every box wave vector with 0 < |k| <= 3 (2 pi / L), one of each +-k pair (61 vectors
  for a cubic box), ``analysis.structure.s_kmin``;
- ``Q6``: the global Steinhardt order of the 12 nearest neighbours (freud
  ``Steinhardt(6).order``, ``analysis.structure.q6_global``): 0.5745 for FCC, ~0.01-0.03
  for an amorphous packing of 10^3-10^4 grains;
- ``plateau``: var(W_n)/n at n = N/10 over var(W_n)/n at n = N/100 for clusters grown on
  the contact network, from the fluctuation stage's record (``density.json``, key
  ``plateau``; NaN where that record has none), and its jackknife error ``plateau_err``.

Output ``homogeneity.json``: ``sp``, ``S_kmin``, ``S_kmin_err`` (standard error of the mean
over the vectors), ``n_k``, ``Q6``, ``plateau``, ``plateau_err``, and ``gas_S_kmin``,
``gas_S_kmin_sd``, ``gas_Q6``, ``gas_Q6_sd``, ``gas_snapshots``, ``gas`` (the protocol's gas)
from the summary. All dimensionless.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path
from typing import Any

import numpy as np

from analysis.io import atomic_write_json, read_json, read_lammps_dump, versions
from analysis.structure import K_MAX_UNITS, Q6_NEIGHBOURS, configuration_structure, gas_structure

log = logging.getLogger("analysis.steps.homogeneity")

#: Global Q6 above which a configuration is flagged as (partly) crystalline in the log
#: (the target: the fluid above freezing keeps Q6 < 0.05). For N of a few hundred the
#: amorphous floor itself is ~0.05-0.1 (Q6 ~ N^-1/2), so this is a warning, not a failure.
Q6_AMORPHOUS_MAX = 0.05


def _positions(dump) -> tuple[np.ndarray, np.ndarray]:
    """Centres (N, 3) and box lengths (3,) of the last frame of a LAMMPS atom dump."""
    header, atoms = read_lammps_dump(dump)
    return atoms[["x", "y", "z"]].to_numpy(), np.asarray(header["box_length"])


def gas_dumps_structure(dumps) -> dict[str, Any]:
    """``analysis.structure.gas_structure`` of the gas snapshots ``dumps`` (files
    ``gas.<step>.dump``). Called by the ``packing`` and ``gas`` steps on the dumps of their
    work folder."""
    return gas_structure((int(Path(p).name.split(".")[1]), *_positions(p)) for p in dumps)


def homogeneity(dump, contacts, summary, density, record) -> None:
    """Step ``homogeneity``: write ``record`` (json) for one packing.

    Inputs are the packing's named files (``contacts`` is not read: S and Q6 need only the
    centres; ``summary`` is the packing record of rule characterise, which carries the
    summary's ``"gas"``) and the fluctuation record ``density`` for the plateau ratio.
    """
    state = read_json(summary)
    rec: dict[str, Any] = {"sp": state["id"], **configuration_structure(*_positions(dump))}
    fluct = read_json(density)
    for key in ("plateau", "plateau_err"):
        rec[key] = float(fluct[key]) if key in fluct else math.nan
    rec.update(_gas_columns(state))
    rec["provenance"] = {
        "inputs": {
            "dump": str(dump),
            "contacts": str(contacts),
            "summary": str(summary),
            "density": str(density),
        },
        "k_max_units": K_MAX_UNITS,
        "q6_neighbours": Q6_NEIGHBOURS,
        "versions": versions(),
    }
    _log_record(rec)
    atomic_write_json(rec, record)


def _gas_columns(state: dict) -> dict[str, Any]:
    """The ``gas*`` columns of the record from the packing record ``state``: ``gas`` (the
    protocol's gas, deck param ``gas``; "rest" when the deck params name none, "external"
    for an imported packing, which has no params) and the gas's statistics of the
    summary's ``"gas"`` (``gas_dumps_structure``; NaN, and 0 snapshots, when it has none)."""
    gas = state.get("gas") or {}  # packings made before the gas was recorded have none
    deck = state.get("params", {}).get("deck", {})
    return {
        "gas": deck.get("gas", "rest") if "params" in state else "external",
        "gas_S_kmin": gas.get("S_kmin", math.nan),
        "gas_S_kmin_sd": gas.get("S_kmin_sd", math.nan),
        "gas_Q6": gas.get("Q6", math.nan),
        "gas_Q6_sd": gas.get("Q6_sd", math.nan),
        "gas_snapshots": gas.get("snapshots", 0),
    }


def _log_record(rec: dict[str, Any]) -> None:
    """Log the record; warn when the packing's or the gas's Q6 exceeds Q6_AMORPHOUS_MAX."""
    log.info(
        "%s: S_kmin = %.4g +- %.2g over %d vectors, Q6 = %.4f, plateau = %.3f +- %.2g; "
        "gas (%s): S_kmin = %.4g, Q6 = %.4f over %d snapshot(s)",
        rec["sp"],
        rec["S_kmin"],
        rec["S_kmin_err"],
        rec["n_k"],
        rec["Q6"],
        rec["plateau"],
        rec["plateau_err"],
        rec["gas"],
        rec["gas_S_kmin"],
        rec["gas_Q6"],
        rec["gas_snapshots"],
    )
    for what, q6 in (("packing", rec["Q6"]), ("gas", rec["gas_Q6"])):
        if q6 > Q6_AMORPHOUS_MAX:
            log.warning("%s: %s Q6 = %.3f > %.2f: crystalline order?", rec["sp"], what, q6,
                        Q6_AMORPHOUS_MAX)  # fmt: skip
