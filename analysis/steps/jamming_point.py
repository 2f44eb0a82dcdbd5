"""Step ``jamming_point``: phi_J and Z_J of one packing as p -> 0 (``analysis.jamming_point``).

Runs ``lammps_inputs/jamming_point.in`` on the packing's ``final.restart`` (the jammed state
written by jam.in, with the tangential contact history of every contact; a dump would lose
it), in a fresh work folder ``<results>/work/jamming_point/{sp}``: rung 0 is the packing as
jammed; a loading branch to ``jamming_point.p_top`` (none by default, p_top = 0); then an
unloading branch of affine dilations, each relaxed at fixed volume to rest, down to
p* <= ``p_stop`` or until the packing unjams (p* < ``p_floor``; an unjamming dilation wider
than 1e-4 in phi is bisected, ``run_ladder``). For every rung the contact dump gives Z under the
packing's rattler rule (``Z``) and under both rules (``Z_rattler2``, ``Z_rattler4``), with
the characterise step's force threshold.

Outputs
-------
- ``ladder.csv``: one row per rung: ``rung``, ``branch`` (load | unload), ``phi``,
  ``pstar``, ``estar``, ``fstar``, ``step``, ``settled`` (at rest by the jamming criteria),
  ``jammed`` (p* >= p_floor), ``n_contacts`` (force-carrying), ``Z``, ``Z_rattler2``,
  ``Z_rattler4``.
- ``jamming_point.json``: ``analysis.jamming_point.ladder_record``: ``sp``, the fits over
  the settled, jammed unloading rungs (``phi_J``, ``phi_J_err``, ``phi_J_sys``,
  ``phi_J_free``, ``phi_exponent_free``, ``Z_J``..., ``Z_rattler4_J``...), the unjammed
  bound ``phi_unjammed`` (the rung that unjammed, NaN if none; an extrapolated phi_J below
  it has the gap added to ``phi_J_sys``), ``jamming_point_wall_s`` (LAMMPS ladder),
  ``md_steps``, the settings and criteria, ``ladder_stop`` (why the ladder ended:
  "p_stop", "max_rungs" (logged as a warning), "unjammed", or "max_bisections";
  ``analysis.jamming_point.LADDER_STOPS``), ``bisection_complete`` (False when the ladder
  still asked for a bisection after ``MAX_BISECTIONS``, ``ladder_stop`` = "max_bisections";
  ``run_ladder``), ``deck_sha256`` and ``versions``.

Z of a rung, the fits and the record are the core's (``analysis.jamming_point``); this
step runs LAMMPS, reads the rungs and writes.

With ``jamming_point.enabled: false`` the record holds NaNs and LAMMPS is not run.
"""

from __future__ import annotations

import hashlib
import logging
import os
import shutil
import time
from pathlib import Path
from typing import Any

import pandas as pd

from analysis.io import (
    atomic_write_csv,
    atomic_write_json,
    read_json,
    read_lammps_dump,
    versions,
    write_stamp,
)
from analysis.jamming_point import LADDER_STOPS, ladder_record, nan_record, rung_coordination

log = logging.getLogger("analysis.steps.jamming_point")

DECK = Path(__file__).resolve().parents[2] / "lammps_inputs" / "jamming_point.in"
#: Most LAMMPS runs a ladder's bisections add (each halves an unjamming dilation, from at
#: most max_dphi ~ 2e-3 down to bisect_dphi = 1e-4: about 5; the deck's max_rungs also
#: bounds them).
MAX_BISECTIONS = 20
#: What a run of the deck writes in ladder_stop.txt: why it ended (the ``LADDER_STOPS`` the
#: deck decides, or "bisect": a bisection is due, bisect.txt holds its -var values).
DECK_STOPS = (*(k for k in LADDER_STOPS if k != "max_bisections"), "bisect")


class JammingPointFailed(RuntimeError):
    """The ladder of a packing could not be run."""


def ladder_z(contacts_dump, n_particles: int, force_tol: float, min_contacts: int) -> dict:
    """Z of one rung's contact dump (ids 1..N): ``analysis.jamming_point.rung_coordination``."""
    _, con = read_lammps_dump(contacts_dump)
    ids = con[["id1", "id2"]].to_numpy() if len(con) else []
    fn = con["fn"].to_numpy() if len(con) else []
    try:
        return rung_coordination(ids, fn, n_particles, force_tol, min_contacts)
    except ValueError as err:
        raise JammingPointFailed(f"{contacts_dump}: {err}") from None


def read_ladder(folder, n_particles: int, force_tol: float, min_contacts: int, p_floor: float):
    """``ladder.txt`` and the rung contact dumps of a finished ladder as a DataFrame."""
    folder = Path(folder)
    df = pd.read_csv(folder / "ladder.txt", sep=r"\s+")
    rows = []
    for rec in df.to_dict("records"):
        k = int(rec["rung"])
        rows.append({**rec, **ladder_z(folder / f"contacts.{k}.dump", n_particles, force_tol,
                                       min_contacts)})  # fmt: skip
    out = pd.DataFrame(rows)
    out["settled"] = out["settled"].astype(float) > 0.5
    out["jammed"] = out["pstar"] >= p_floor
    return out


#: The keys of config ``jamming_point`` that jamming_point.in takes as they are (-var of
#: the same name; their index defaults in the deck are generated, rule deck_defaults).
LADDER_SETTINGS = ("relax_steps", "max_relax", "max_relax_load", "max_load_rungs", "p_top",
                   "p_stop", "min_rungs", "p_floor", "rungs_per_decade")  # fmt: skip


def ladder_variables(pk: dict, settings: dict[str, Any]) -> dict[str, Any]:
    """The -var values of jamming_point.in: the packing's deck and contact law (its
    summary.json ``pk``) and the ladder's settings (config ``jamming_point``)."""
    deck_params, lmp = pk["params"]["deck"], pk["lammps"]
    return {
        "restart_file": "final.restart",
        "outdir": ".",
        "N": int(pk["N"]),
        "d": deck_params["d"],
        "G": deck_params["G"],
        "rho": deck_params["rho"],
        "Kn": lmp["Kn"],
        "Kt": lmp["Kt"],
        "gamn": lmp["gamma_n"],
        "gamt": lmp["gamma_t"],
        "xmu": lmp["xmu"],
        "dt_t0": settings.get("timestep") or deck_params["dt_t0"],
        "skin_d": deck_params["skin_d"],
        "relax_damp": deck_params["relax_damp"],
        "check_every": deck_params["check_every"],
        "ke_tol": deck_params["ke_tol"],
        "f_tol": deck_params["f_tol"],
        **{k: settings[k] for k in LADDER_SETTINGS},
    }


def run_ladder(
    work: Path, restart, deck_vars: dict, lammps: dict, *, sp: str, deck: Path
) -> tuple[float, str]:
    """Run jamming_point.in on ``restart`` in a fresh ``work`` folder, and again for each
    bisection it asks for (``bisect.txt``: the -var values of a run resumed from the last
    jammed rung, ``jammed.restart``), at most ``MAX_BISECTIONS`` times. Returns the wall
    time (s) of all runs and why the ladder ended (``LADDER_STOPS``): the reason the last
    run wrote in ladder_stop.txt (a warning when it is "max_rungs"), or "max_bisections"
    when the last run still asked for a bisection (its unjamming dilation is wider than
    bisect_dphi; the ladder is kept as it is, with a warning). Raises
    ``JammingPointFailed`` when LAMMPS fails, did not restore the contact history, or
    wrote no reason."""
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    shutil.copyfile(deck, work / "jamming_point.in")
    shutil.copyfile(restart, work / "final.restart")
    env = dict(os.environ, OMP_NUM_THREADS=str(lammps["omp_threads"]))
    t0 = time.time()
    resume: dict[str, str] = {}
    for run in range(MAX_BISECTIONS + 1):
        _run_deck(work, run, {**deck_vars, **resume}, lammps, env, sp)
        stop = _deck_stop(work, sp)
        bisect = work / "bisect.txt"
        if not bisect.is_file():
            if stop == "max_rungs":
                log.warning("%s: the ladder ended at the deck's max_rungs, neither at p_stop "
                            "nor unjammed (a bisection may have been cut short)", sp)  # fmt: skip
            return time.time() - t0, stop
        words = bisect.read_text().split()
        bisect.unlink()
        resume = dict(zip(words[::2], words[1::2], strict=True))
        resume["restart_file"] = "jammed.restart"
    log.warning("%s: the ladder still asked for a bisection after MAX_BISECTIONS = %d: "
                "stopped there, bisection incomplete", sp, MAX_BISECTIONS)  # fmt: skip
    return time.time() - t0, "max_bisections"


def _deck_stop(work: Path, sp: str) -> str:
    """The reason (``DECK_STOPS``) that the run of the deck just ended in ``work`` wrote in
    ladder_stop.txt; the file is removed. ``JammingPointFailed`` without one."""
    path = work / "ladder_stop.txt"
    stop = path.read_text().strip() if path.is_file() else ""
    if stop not in DECK_STOPS:
        raise JammingPointFailed(f"{sp}: jamming_point.in wrote no reason in {path} "
                                 f"(got {stop!r}; expected one of {DECK_STOPS})")  # fmt: skip
    path.unlink()
    return stop


def _run_deck(work: Path, run: int, run_vars: dict, lammps: dict, env: dict, sp: str) -> None:
    """Run ``run`` of jamming_point.in in ``work`` (one MPI rank, log ``log.<run>.lammps``).
    Raises ``JammingPointFailed`` when LAMMPS fails or did not restore the contact history
    of ``run_vars["restart_file"]``."""
    from analysis.steps.packing import lammps_command, run_lammps

    cmd = lammps_command(run_vars, {**lammps, "mpi_ranks": 1}, Path("jamming_point.in"), {})
    log_file = work / f"log.{run}.lammps"
    rc = run_lammps([*cmd, "-log", log_file.name, "-screen", "none"], env, work)
    text = log_file.read_text(errors="replace") if log_file.is_file() else ""
    if rc != 0:
        raise JammingPointFailed(
            f"{sp}: jamming_point.in exited with status {rc} (log: {log_file})"
        )
    if "Unused restart file" in text:
        # the contact history of the restart was not attached to the pair style
        raise JammingPointFailed(
            f"{sp}: LAMMPS did not restore the tangential contact history of "
            f"{run_vars['restart_file']} (fix NEIGH_HISTORY id mismatch, see {log_file})"
        )


def deck_sha256(deck: Path = DECK) -> str:
    """sha256 of the ladder deck's text: the ``deck_sha256`` of every jamming_point.json."""
    return hashlib.sha256(Path(deck).read_text().encode()).hexdigest()


def ladder_deck_stamp(results_dir, deck: Path = DECK) -> Path:
    """``{results_dir}/deck/jamming_point.sha256``, rule jamming_point's input in place of
    the deck's date (as ``analysis.steps.packing.deck_stamp`` is the packing rule's).

    Rewritten only when the deck's text changes; then dated now if some
    ``{results_dir}/jamming_point/*/jamming_point.json`` was made with another deck (or
    names none: made before the records carried it), so that those ladders rerun, else
    ``STAMP_EPOCH``. Called when the workflow is parsed."""
    digest = deck_sha256(deck)
    stamp = Path(results_dir) / "deck" / "jamming_point.sha256"

    def other_deck() -> bool:
        for path in (Path(results_dir) / "jamming_point").glob("*/jamming_point.json"):
            try:
                if read_json(path).get("deck_sha256") != digest:
                    return True
            except (OSError, ValueError):
                return True  # unreadable: let Snakemake decide by date
        return False

    write_stamp(stamp, f"{digest}  {Path(deck).name}\n", other_deck)
    return stamp


def jamming_point(
    restart,
    summary,
    record,
    ladder,
    *,
    sp: str,
    settings: dict[str, Any],
    criteria: dict[str, Any],
    lammps: dict[str, Any],
    work_dir,
    deck: Path = DECK,
) -> dict:
    """Step ``jamming_point`` (module docstring). ``settings``: config ``jamming_point``;
    ``criteria``: rule characterise's (force_tol, min_contacts); ``lammps``: config lammps."""
    if not settings["enabled"]:
        rec = nan_record(sp, "not run (jamming_point.enabled is false)")
        atomic_write_csv(pd.DataFrame(columns=["rung"]), ladder, {"step": "jamming_point"})
        atomic_write_json(rec, record)
        return rec
    pk = read_json(summary)
    work = Path(work_dir).resolve()
    wall, stop = run_ladder(work, restart, ladder_variables(pk, settings), lammps, sp=sp,
                            deck=deck)  # fmt: skip
    table = read_ladder(
        work, int(pk["N"]), criteria["force_tol"], criteria["min_contacts"], settings["p_floor"]
    )
    rec = ladder_record(sp, table, min_rungs=settings["min_rungs"], wall_s=wall,
                        settings=settings, criteria=criteria, ladder_stop=stop)  # fmt: skip
    rec["deck_sha256"] = deck_sha256(deck)
    rec["versions"] = versions()
    atomic_write_csv(table, ladder, {"step": "jamming_point", "sp": sp, "restart": str(restart)})
    atomic_write_json(rec, record)
    shutil.rmtree(work, ignore_errors=True)
    log.info("%s: phi_J = %.5f +- %.5f (sys %.5f; exponent free %.5f), Z_J = %.3f over %d rungs "
             "in %.0f s (ended: %s)", sp, rec["phi_J"], rec["phi_J_err"], rec["phi_J_sys"],
             rec["phi_J_free"], rec["Z_J"], rec["n_rungs"], wall, stop)  # fmt: skip
    return rec
