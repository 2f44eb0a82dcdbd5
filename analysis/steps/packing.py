"""Steps ``packing`` (run LAMMPS for one state point) and ``packings_table``.

``packing`` renders the LAMMPS command for ``lammps_inputs/jam.in`` (every tunable passed
with ``-var``), runs it with the MPI ranks and OpenMP threads of the config, streams the
LAMMPS screen output (progress: step, phi, p*, e*) into the rule's log, and on success
moves the outputs into place with their checksums in ``summary.json``. The contact network,
Z and the rattlers are rule ``characterise`` (``analysis.steps.characterise``).

Resume is exact. LAMMPS runs in segments: every segment starts from the newest complete
checkpoint of the work folder (``<results>/work/packing/{sp}``), runs one stage (the gas;
checkpoint_every steps of compression; stop-and-relax cycles until checkpoint_every steps
have passed), writes the next
checkpoint (restart file + loop state, slot ``ckpt<K mod 2>``) and ends. An uninterrupted
packing therefore passes through the same restart files as one killed at any point and
resumed, and both give the same packing to the last bit (tests/workflow/test_reliability.py).

- The work folder belongs to one process: ``<work>.lock`` is held (``flock``) for the whole
  step, and a second process on the same state point is refused with the owner's PID.
- LAMMPS dies with its wrapper (``analysis.steps.guard`` kills LAMMPS' process group when
  the wrapper dies), and the wrapper stops LAMMPS and fails when its own parent (Snakemake)
  is gone.
- ``params.json`` stamps the work folder with what determines the packing (parameters, deck
  and LAMMPS launch, without the scheduler-only keys ``SCHEDULER_KEYS``); a rerun with other
  parameters starts afresh, a rerun with the same ones continues.
- ``attempts.json`` records each attempt (wall time, checkpoint resumed from), so that the
  summary's ``wall_time_s`` sums all attempts, with ``attempts`` and ``resumed``.
- Outputs are written to ``staging/`` and moved into place only when the packing is complete,
  so a crashed, interrupted or non-jammed run never leaves files that look finished.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import logging
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pandas as pd

from analysis.campaign import resolve_program
from analysis.io import (
    STATE_POINT_COLUMNS,
    atomic_output,
    atomic_write_csv,
    atomic_write_json,
    clean_json,
    install_file,
    read_json,
    read_packing,
    sha256_file,
    versions,
    write_stamp,
    write_table,
)
from analysis.steps.homogeneity import gas_dumps_structure
from analysis.tables import CHARACTERISED_COLUMNS, HOMOGENEITY_COLUMNS

log = logging.getLogger("analysis.steps.packing")

DECK = Path(__file__).resolve().parents[2] / "lammps_inputs" / "jam.in"
#: The gas deck (step ``gas``), beside jam.in.
GAS_DECK = DECK.with_name("gas.in")
#: What each deck reads beside itself: jam.in given a gas file, and gas.in.
JAM_INCLUDES = ("gas_agitate.in",)
GAS_INCLUDES = ("gas_rest.in", "gas_fluid.in", "gas_agitated.in")
#: final.restart: the jammed state with its contact history (rule jamming_point).
OUTPUT_FILES = ("final.dump", "contacts.dump", "final.restart")
GAS_FILES = ("gas.restart", "gas.json")
#: lammps keys that only ask the scheduler for resources: not part of the resume stamp, so
#: that raising runtime_minutes after a time-out continues from the checkpoints.
SCHEDULER_KEYS = ("runtime_minutes", "mem_mb")
EXIT_REASONS = {
    3: "step budget exhausted before jamming",
    4: "stop-and-relax refinement did not converge",
    5: "initial gas could not be prepared",
    6: "atoms were lost",
}


class PackingFailed(RuntimeError):
    """A state point did not produce a jammed packing."""


def lammps_command(
    deck_vars: dict[str, Any], lammps: dict[str, Any], deck: Path, extra_vars: dict[str, Any]
) -> list[str]:
    """The command line: ``[mpiexec -n R] lmp [-sf omp -pk omp T] -in deck -var k v ...``.

    A bare program name (``lmp``, ``mpiexec``) is taken from the folder of this Python's own
    console scripts when it is there (the lammps and mpich wheels install them beside
    ``python``), so the workflow finds them in a virtual environment that is not activated.
    """
    cmd = []
    if lammps["mpi_ranks"] > 1:
        cmd += resolve_program(lammps["mpiexec"]) + ["-n", str(lammps["mpi_ranks"])]
    cmd += resolve_program(lammps["executable"])
    if lammps["omp_threads"] > 1:
        cmd += ["-sf", "omp", "-pk", "omp", str(lammps["omp_threads"])]
    cmd += ["-in", str(deck), "-nocite"]
    for key, value in {**deck_vars, **extra_vars}.items():
        cmd += ["-var", key, repr(value) if isinstance(value, float) else str(value)]
    return cmd


CHECKPOINT_SLOTS = ("ckpt0", "ckpt1")
_COMPLETE = re.compile(r"^# complete checkpoint (\d+)")


def _checkpoint_files(work: Path, slot: str) -> tuple[Path, Path, Path]:
    """(restart, state, record) of a checkpoint slot; the record holds ``K sha_restart
    sha_state`` of the checkpoint the slot held when it was last verified."""
    return work / f"{slot}.restart", work / f"{slot}.state", work / f"{slot}.sha256"


def _complete_k(state: Path) -> int | None:
    """K of a state file that ends with ``# complete checkpoint K``, else None."""
    lines = state.read_text(errors="replace").splitlines()
    m = _COMPLETE.match(lines[-1]) if lines else None
    return int(m.group(1)) if m else None


def newest_checkpoint(work: Path) -> tuple[int, str, str] | None:
    """(K, restart file, state file) of the newest complete, intact checkpoint in ``work``,
    or None (start from the gas).

    A slot is complete when its state file ends with ``# complete checkpoint K`` (jam.in
    writes that line after the restart file and the state). The first time a complete
    checkpoint is seen (right after the segment that wrote it), the SHA-256 of its two
    files is recorded in ``<slot>.sha256``; later calls verify them, and a checkpoint
    whose files no longer match (a restart file cut by a crash, a full disk or an edit)
    is set aside (renamed ``*.bad``) and the older slot is used: the resume then replays
    one more segment and gives the same packing. File names are relative to ``work``,
    where LAMMPS runs.
    """
    for k, slot in _complete_checkpoints(work):
        restart, state, record = _checkpoint_files(work, slot)
        if _intact(k, restart, state, record):
            return k, restart.name, state.name
        log.warning(
            "checkpoint %d (%s) differs from its checksum (%s): set aside, falling back to "
            "the previous checkpoint",
            k,
            restart,
            record,
        )
        for path in (restart, state, record):
            os.replace(path, path.with_name(path.name + ".bad"))
    return None


def _complete_checkpoints(work: Path) -> list[tuple[int, str]]:
    """(K, slot) of the complete checkpoints in ``work`` (restart and state file present,
    the state ending with ``# complete checkpoint K``), newest first."""
    found = []
    for slot in CHECKPOINT_SLOTS:
        restart, state, _ = _checkpoint_files(work, slot)
        if not (state.is_file() and restart.is_file()):
            continue
        k = _complete_k(state)
        if k is not None:
            found.append((k, slot))
    return sorted(found, reverse=True)


def _intact(k: int, restart: Path, state: Path, record: Path) -> bool:
    """Whether checkpoint K's files match its record ``K sha_restart sha_state``; a
    checkpoint not seen yet (no record, or a stale one of another K) is recorded now and
    counts as intact."""
    sums = f"{k} {sha256_file(restart)} {sha256_file(state)}"
    try:
        recorded = record.read_text().strip()
    except OSError:
        recorded = ""
    if recorded.split(" ", 1)[0] != str(k):  # not seen yet (or a stale record): record
        with atomic_output(record, checksum=False) as tmp:
            tmp.write_text(sums + "\n")
        return True
    return recorded == sums


def resume_stamp(params: dict[str, Any], lammps: dict[str, Any], deck_hash: str) -> dict:
    """What a work folder's checkpoints depend on: the deck parameters, the deck, the LAMMPS
    launch (without ``SCHEDULER_KEYS``). The analysis settings are not part of it."""
    launch = {k: v for k, v in lammps.items() if k not in SCHEDULER_KEYS}
    physics = {k: v for k, v in params.items() if k != "analysis"}
    return json.loads(
        json.dumps({"params": physics, "lammps": launch, "deck_sha256": deck_hash}, default=str)
    )


def _prepare_work(work: Path, stamp: dict) -> tuple[int, str, str] | None:
    """Make the work folder (we hold its lock); return the checkpoint to resume from."""
    stamp_file = work / "params.json"
    if work.exists():
        try:
            same = json.loads(stamp_file.read_text()) == stamp
        except (OSError, ValueError):
            same = False
        if not same:
            log.info("work folder %s has other parameters: starting afresh", work)
            shutil.rmtree(work)
    work.mkdir(parents=True, exist_ok=True)
    (work / "staging").mkdir(exist_ok=True)
    stamp_file.write_text(json.dumps(stamp, indent=2))
    return newest_checkpoint(work)


@contextlib.contextmanager
def work_lock(work: Path, sp_id: str):
    """Hold ``<work>.lock`` (``flock``) for the lifetime of the body; refuse if held.

    The lock file stays (removing it would let two processes lock two different files).
    """
    lock_path = work.with_name(work.name + ".lock")
    lock_path.parent.mkdir(parents=True, exist_ok=True)
    fh = open(lock_path, "a+")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        fh.seek(0)
        owner = fh.read().strip() or "unknown"
        fh.close()
        raise PackingFailed(
            f"state point {sp_id}: its work folder {work} is in use by another process "
            f"({owner}); wait for that run to finish or stop it, then run again"
        ) from None
    try:
        fh.seek(0)
        fh.truncate()
        fh.write(f"PID {os.getpid()} on {os.uname().nodename}\n")
        fh.flush()
        yield
    finally:
        fh.seek(0)
        fh.truncate()
        fcntl.flock(fh, fcntl.LOCK_UN)
        fh.close()


def exit_signal(returncode: int) -> int | None:
    """The signal that killed LAMMPS, from its exit status, or None.

    ``subprocess`` gives -N for a process killed by signal N; a shell, ``mpiexec`` or the
    guard report it as 128 + N; the ``lmp`` console script of the lammps wheel passes
    Python's -N on as exit status 256 - N (so SIGKILL appears as 247). LAMMPS itself exits
    with 0, 1 or the deck's codes (3-6)."""
    if returncode < 0:
        return -returncode
    if 128 < returncode < 128 + 64:
        return returncode - 128
    if 256 - 64 <= returncode < 256:
        return 256 - returncode
    return None


def exit_text(returncode: int) -> str:
    """'killed by signal 9 (SIGKILL)' or 'exited with status N'."""
    sig = exit_signal(returncode)
    if sig is None:
        return f"exited with status {returncode}"
    try:
        name = signal.Signals(sig).name
    except ValueError:
        name = "unknown signal"
    return f"killed by signal {sig} ({name})"


def run_lammps(cmd: list[str], env: dict, cwd: Path, poll_s: float = 0.5) -> int:
    """Run one LAMMPS segment; its screen output goes to our stdout (the rule's log).

    LAMMPS runs under ``analysis.steps.guard``, which kills its whole process group when
    this process dies (kill -9 included); this process stops it when its own parent
    (Snakemake) is gone or when it is interrupted, so that no LAMMPS outlives its job.
    Returns LAMMPS' exit status, or -N when it was killed by signal N (``exit_signal``).
    """
    parent = os.getppid()
    sys.stdout.flush()
    guarded = [sys.executable, "-m", "analysis.steps.guard", *cmd]
    proc = subprocess.Popen(guarded, stdout=sys.stdout, stderr=subprocess.STDOUT, env=env, cwd=cwd)
    try:
        while True:
            try:
                rc = proc.wait(timeout=poll_s)
                sig = exit_signal(rc)
                return rc if sig is None else -sig
            except subprocess.TimeoutExpired:
                if os.getppid() != parent:
                    raise PackingFailed("the parent process (Snakemake) is gone") from None
    finally:
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def _read_attempts(work: Path) -> list[dict]:
    try:
        return json.loads((work / "attempts.json").read_text())
    except (OSError, ValueError):
        return []


def read_final_state(path: Path) -> dict[str, float]:
    """Parse the ``key value`` lines that jam.in prints when the packing is jammed."""
    out = {}
    for line in Path(path).read_text().splitlines():
        key, _, value = line.partition(" ")
        out[key] = float(value)
    return out


def read_progress(path: Path) -> pd.DataFrame:
    """The progress lines of all attempts (header lines repeated by resumes dropped)."""
    rows = [
        line for line in Path(path).read_text().splitlines() if line and not line.startswith("step")
    ]
    df = pd.DataFrame(
        [r.split(",") for r in rows], columns=["step", "time", "phi", "pstar", "estar"]
    ).astype(float)
    df["step"] = df["step"].astype(int)
    # A resume replays steps after its checkpoint: keep the latest record of each step.
    return df.drop_duplicates("step", keep="last").sort_values("step").reset_index(drop=True)


def _failure_reason(lammps_log: Path, returncode: int) -> str:
    text = lammps_log.read_text(errors="replace") if lammps_log.is_file() else ""
    lines = [
        ln
        for ln in text.splitlines()
        if ln.startswith(("NOT JAMMED", "GAS FAILED", "ATOMS LOST", "ERROR"))
    ]
    detail = lines[-1] if lines else "no message in the LAMMPS log"
    reason = EXIT_REASONS.get(returncode, f"LAMMPS {exit_text(returncode)}")
    return f"{reason}: {detail}"


#: What a packing that lost atoms asks of the user (LAMMPS loses a grain that moves more
#: than the neighbour skin between two list builds, or leaves the box, in one step).
LOST_ATOMS_HINT = (
    ". Grains moved too far in one step at dt = {dt} t0: give this state point a smaller "
    "timestep (config key protocol.timestep, or a protocol.timestep_by_Gamma entry with its "
    "Gamma and mu_min)"
)


def _lost(reason: str) -> bool:
    """Whether a failure reason (``_failure_reason``) says that LAMMPS lost atoms."""
    return reason.startswith(EXIT_REASONS[6]) or "Lost atoms" in reason


def lammps_version(lammps_log: Path) -> str:
    m = re.search(r"^LAMMPS \((.+)\)", lammps_log.read_text(errors="replace"), re.M)
    return m.group(1) if m else "unknown"


def deck_files(deck: Path = DECK, includes: tuple[str, ...] | None = None) -> dict[str, str]:
    """{file name: text} of the deck and of the include files beside it that it reads, the
    deck first: ``JAM_INCLUDES`` for jam.in, ``GAS_INCLUDES`` for gas.in (default by the
    deck's name; ``includes`` names them otherwise; files that do not exist are skipped)."""
    deck = Path(deck)
    if includes is None:
        includes = GAS_INCLUDES if deck.name == GAS_DECK.name else JAM_INCLUDES
    files = {deck.name: deck.read_text()}
    beside = [deck.parent / n for n in includes]
    files.update({p.name: p.read_text() for p in beside if p.is_file()})
    return files


def one_run_deck_files(deck: Path = DECK) -> dict[str, str]:
    """The files of a packing that makes its own gas (no gas file): jam.in, its includes,
    gas.in and the gas includes."""
    files = deck_files(deck)
    files.update(deck_files(Path(deck).with_name(GAS_DECK.name), GAS_INCLUDES))
    return files


def deck_sha256(deck: Path = DECK, files: dict[str, str] | None = None) -> str:
    """sha256 of the deck's text and its includes' (``deck_files``, or ``files`` already
    read), concatenated in order: the ``deck_sha256`` of every summary.json, gas.json and
    resume stamp."""
    files = deck_files(deck) if files is None else files
    return hashlib.sha256("".join(files.values()).encode()).hexdigest()


def deck_stamp(results_dir, deck: Path = DECK) -> Path:
    """``{results_dir}/deck/deck.sha256``, the packing rule's input in place of the deck's date.

    It holds ``deck_sha256(deck)`` and is rewritten only when the text of the deck or of its
    includes changes. A rewritten stamp is dated now if some ``summary.json`` under
    ``{results_dir}/packing`` names another ``deck_sha256`` (those packings, and with them
    every packing older than the stamp, rerun), else ``STAMP_EPOCH`` (every packing is
    up to date with the deck). So Snakemake reruns the packings after an edit of the deck,
    and not after a fresh clone, which dates every file of the checkout now (Snakemake
    compares modification times). Called when the workflow is parsed, dry runs included.
    """
    files = deck_files(deck)
    digest = deck_sha256(files=files)
    stamp = Path(results_dir) / "deck" / "deck.sha256"
    text = f"{digest}  {' '.join(files)}\n"
    packings = Path(results_dir) / "packing"
    write_stamp(stamp, text, lambda: _packings_of_another_deck(packings, digest))
    return stamp


def deck_index_defaults(deck: Path = DECK) -> dict[str, str]:
    """``{name: value}`` of the deck's ``variable <name> index <value>`` lines: what LAMMPS
    uses for a ``-var`` the workflow does not pass (values as written in the deck)."""
    pattern = re.compile(r"^variable\s+(\w+)\s+index\s+(\S+)", re.MULTILINE)
    return dict(pattern.findall(Path(deck).read_text()))


def var_value(value) -> float | str:
    """A deck variable's value as the workflow compares it: a float where it is a number
    (``1``, ``1.0``, ``1e0`` and ``True`` are all 1.0), else its text. The one reading of a
    value, by ``effective_params`` and ``analysis.steps.deck_defaults``."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return str(value)


def effective_params(params: dict[str, Any], index: dict[str, str]) -> dict[str, Any]:
    """``params`` (``packing_params``, or a summary.json's ``params``) as LAMMPS sees them: the
    state point, and every deck variable with the deck's ``index`` default for those not
    passed, as floats where they are numbers. Two packings with equal effective params ran
    the same deck on the same -var values."""
    deck = {**index, **params["deck"]}
    return {
        "state_point": {k: var_value(v) for k, v in params["state_point"].items()},
        "deck": {k: var_value(v) for k, v in deck.items()},
    }


def params_stamp(results_dir, sp_id: str, params: dict[str, Any], deck: Path = DECK) -> Path:
    """``{results_dir}/campaign/params/{sp_id}.json``, an input of rule ``packing``: the
    packing's ``params`` (``analysis.campaign.packing_params``), rewritten only when they change.

    Snakemake learns that a rule's ``params:`` changed only from its metadata in
    ``.snakemake/`` of the checkout, so from a fresh clone an edited protocol or material
    key reran no packing. A rewritten stamp is dated now if the packing exists and its
    summary.json records other params (compared as ``effective_params``, so that a -var no
    longer passed where it never acted, at its deck default, is no change); else
    ``STAMP_EPOCH``. Called when the workflow is parsed, dry runs included.
    """
    stamp = Path(results_dir) / "campaign" / "params" / f"{sp_id}.json"
    text = json.dumps(clean_json(params), sort_keys=True, indent=1) + "\n"
    summary = Path(results_dir) / "packing" / sp_id / "summary.json"

    def made_with_other_params() -> bool:
        if not summary.is_file():
            return False  # nothing to compare with: the packing is made anyway
        try:
            made = read_json(summary)["params"]
        except (OSError, ValueError, KeyError):
            return True  # unreadable: rerun it
        index = deck_index_defaults(deck)
        return effective_params(made, index) != effective_params(clean_json(params), index)

    write_stamp(stamp, text, made_with_other_params)
    return stamp


def _packings_of_another_deck(packing_dir: Path, digest: str) -> bool:
    for summary in packing_dir.glob("*/summary.json"):
        try:
            made_with = read_json(summary).get("lammps", {}).get("deck_sha256")
        except (OSError, ValueError):
            return True  # unreadable: let Snakemake decide by date
        if made_with not in (None, digest):  # None: an imported packing, made elsewhere
            return True
    return False


def packing(
    out_dir,
    work_dir,
    sp_id: str,
    params: dict[str, Any],
    lammps: dict[str, Any],
    config_snapshot: dict[str, Any] | None = None,
    deck: Path = DECK,
    gas=None,
) -> dict[str, Any]:
    """Make one jammed packing; write ``final.dump``, ``contacts.dump``, ``thermo.csv``,
    ``summary.json`` into ``out_dir``. Raises ``PackingFailed`` naming the state point.

    gas : the folder of step ``gas`` (``gas.restart``, ``gas.json``) to compress, shared by
        every packing of its (N, phi_i, seed); None makes the gas in the packing's own first
        LAMMPS segment (jam.in including gas.in), as one deck did before the gas step.
    """
    out_dir, work = Path(out_dir).resolve(), Path(work_dir).resolve()
    gas = None if gas is None else Path(gas).resolve()
    with work_lock(work, sp_id):
        return _packing_locked(out_dir, work, sp_id, params, lammps, config_snapshot, deck, gas)


def _read_gas(gas: Path, sp_id: str) -> tuple[dict, str]:
    """The gas record (gas.json) and the sha256 of gas.restart, checked against each other."""
    for name in GAS_FILES:
        if not (gas / name).is_file():
            raise PackingFailed(f"state point {sp_id}: no {name} in the gas folder {gas}")
    record = read_json(gas / "gas.json")
    digest = sha256_file(gas / "gas.restart")
    if record.get("checksums", {}).get("gas.restart") != digest:
        raise PackingFailed(
            f"state point {sp_id}: {gas / 'gas.restart'} is not the file its gas.json records"
        )
    return record, digest


def _packing_locked(out_dir, work, sp_id, params, lammps, config_snapshot, deck, gas):
    """``packing`` under its work lock: prepare (or resume), run the segments, summarise,
    install the outputs."""
    ckpt, attempts, gas_record = _prepare_packing(work, sp_id, params, lammps, deck, gas)
    cmd, first_log = _run_segments(work, sp_id, params, lammps, gas, ckpt, attempts)
    summary = _packing_summary(work, sp_id, params, gas_record, deck, attempts, cmd, first_log,
                               config_snapshot)  # fmt: skip
    _install_packing(work, out_dir, sp_id, summary)
    return summary


def _prepare_packing(work, sp_id, params, lammps, deck, gas):
    """The work folder of one packing, fresh or resumed: its newest checkpoint (None: start
    afresh), the attempts so far with this one appended (also in attempts.json, so that a
    killed attempt is counted) and the gas record (None without a shared gas)."""
    files = deck_files(deck) if gas is not None else one_run_deck_files(deck)
    deck_hash = deck_sha256(files=files)
    deck_text = files.pop(Path(deck).name)
    includes = files
    stamp = resume_stamp(params, lammps, deck_hash)
    gas_record = None
    if gas is not None:
        gas_record, gas_sha = _read_gas(gas, sp_id)
        stamp["gas_sha256"] = gas_sha  # a remade gas starts the packing afresh
    ckpt = _prepare_work(work, stamp)
    # LAMMPS re-reads its input file at every `jump SELF`: run a private copy, so that an
    # edit of lammps_inputs/ while a campaign runs cannot reach a running packing.
    (work / "jam.in").write_text(deck_text)
    for name, text in includes.items():
        (work / name).write_text(text)
    if gas is not None and not ckpt:
        shutil.copyfile(gas / "gas.restart", work / "gas.restart")
    attempts = _read_attempts(work)
    attempts.append({"resumed_from_checkpoint": ckpt[0] if ckpt else None, "wall_time_s": 0.0})
    (work / "attempts.json").write_text(json.dumps(attempts, indent=2))  # counted if killed
    if ckpt:
        log.info("%s: resuming from checkpoint %d (%s)", sp_id, ckpt[0], ckpt[1])
    return ckpt, attempts, gas_record


def _run_segments(work, sp_id, params, lammps, gas, ckpt, attempts):
    """Run jam.in segment after segment until LAMMPS writes the jammed packing into
    ``staging/``; the wall time of this attempt (``attempts[-1]``) is kept up to date in
    attempts.json. Returns the last LAMMPS command and the first segment's log."""
    attempt = attempts[-1]
    env = dict(os.environ, OMP_NUM_THREADS=str(lammps["omp_threads"]))
    t_start = time.time()
    first_log = None
    # Every LAMMPS run starts from a checkpoint (or the gas) and ends at the next one; paths
    # are relative to the work folder, so spaces in them never reach a LAMMPS command line.
    while True:
        cmd, lammps_log = _segment_command(work, sp_id, params, lammps, gas, ckpt)
        returncode = run_lammps(cmd, env, work)
        attempt["wall_time_s"] = time.time() - t_start
        (work / "attempts.json").write_text(json.dumps(attempts, indent=2))
        first_log = first_log or lammps_log
        if returncode != 0:
            reason = _failure_reason(lammps_log, returncode)
            raise PackingFailed(
                f"state point {sp_id}: {reason} (LAMMPS log: {lammps_log})"
                + (LOST_ATOMS_HINT.format(dt=params["deck"]["dt_t0"]) if _lost(reason) else "")
            )
        if (work / "staging" / "final_state.txt").is_file():
            return cmd, first_log
        new = newest_checkpoint(work)
        if new is None or (ckpt is not None and new[0] <= ckpt[0]):
            raise PackingFailed(
                f"state point {sp_id}: LAMMPS ended without a new checkpoint or a jammed "
                f"packing (LAMMPS log: {lammps_log})"
            )
        ckpt = new


def _segment_command(work, sp_id, params, lammps, gas, ckpt) -> tuple[list[str], Path]:
    """The LAMMPS command of the next segment (resumed from ``ckpt``, or from the gas when
    it is None) and its log file ``log.lammps.<segment>`` in ``work``."""
    segment = len(list(work.glob("log.lammps.*")))
    lammps_log = work / f"log.lammps.{segment}"
    extra = {
        "outdir": "staging",
        "workdir": ".",
        "segmented": 1,
        "restart": 1 if ckpt else 0,
        "resume": ckpt[1] if ckpt else "none",
        "resume_state": ckpt[2] if ckpt else "none",
        "gas_file": "gas.restart" if gas is not None else "none",
    }
    cmd = lammps_command(params["deck"], lammps, Path("jam.in"), extra)
    cmd += ["-log", lammps_log.name]
    log.info("%s: segment %d: %s", sp_id, segment, shlex.join(cmd))
    return cmd, lammps_log


def _read_staging(staging: Path, sp_id: str, params) -> dict[str, float]:
    """The final state LAMMPS wrote into ``staging/``, checked: every output file there and
    the state point's N atoms in final.dump."""
    for name in (*OUTPUT_FILES, "final_state.txt"):
        if not (staging / name).is_file():
            raise PackingFailed(f"state point {sp_id}: LAMMPS finished without {name}")
    final = read_final_state(staging / "final_state.txt")
    pk = read_packing(staging, verify=False)
    sp = params["state_point"]
    if pk.N != sp["N"]:
        raise PackingFailed(f"state point {sp_id}: {pk.N} atoms in final.dump, expected {sp['N']}")
    return final


#: The units of summary.json's quantities (its ``"units"``).
SUMMARY_UNITS = {
    "pressure": "Pa",
    "pstar": "p/G",
    "kinetic_energy_star": "E_kin/(N V_g G)",
    "net_force_star": "<|F_i|>/(G d^2), mean net force on a grain",
}


def _packing_summary(work, sp_id, params, gas_record, deck, attempts, cmd, first_log,
                     config_snapshot) -> dict:  # fmt: skip
    """``summary.json`` of a finished packing, from ``staging/`` and the attempts."""
    staging = work / "staging"
    final = _read_staging(staging, sp_id, params)
    sp = params["state_point"]
    return {
        **{k: sp[k] for k in STATE_POINT_COLUMNS},
        "xmu": params["deck"]["mu"],
        "id": sp_id,
        **_jammed_state(final, params["deck"]["G"]),
        "gas": (
            _gas_summary(gas_record) if gas_record is not None else _own_gas_summary(work, deck)
        ),
        "wall_time_s": sum(a["wall_time_s"] for a in attempts),
        "attempts": len(attempts),
        "resumed": any(a["resumed_from_checkpoint"] is not None for a in attempts),
        "segments": len(list(work.glob("log.lammps.*"))),
        "units": dict(SUMMARY_UNITS),
        "lammps": _lammps_summary(final, first_log, deck, cmd),
        "attempt_log": attempts,
        "checksums": {name: sha256_file(staging / name) for name in OUTPUT_FILES},
        "params": params,
        "versions": versions(),
        "config": config_snapshot or {},
    }


def _jammed_state(final: dict[str, float], material_G: float) -> dict:
    """The jammed state of summary.json from jam.in's final state (``read_final_state``):
    pressure = p* G (Pa, G the material's shear modulus), p*, e*, f* (``SUMMARY_UNITS``),
    the MD steps, the refinements and LAMMPS' phi."""
    return {
        "pressure": final["pstar"] * material_G,
        "pstar": final["pstar"],
        "kinetic_energy_star": final["estar"],
        "net_force_star": final["fstar"],
        "md_steps": int(final["step"]),
        "refinements": int(final["refinements"]),
        "phi_lammps": final["phi"],
    }


def _lammps_summary(final: dict[str, float], first_log: Path, deck: Path, cmd) -> dict:
    """summary.json's ``"lammps"``: the version (from the first segment's log), the deck's
    sha256, the contact law jam.in ran (its final state) and the last segment's command."""
    return {
        "version": lammps_version(first_log),
        # jam.in and its include, as deck.sha256 (the gas's deck is under "gas")
        "deck_sha256": deck_sha256(deck),
        "Kn": final["Kn"],
        "Kt": final["Kt"],
        "gamma_n": final["gamma_n"],
        "gamma_t": final["gamma_t"],
        "t0": final["t0"],
        "xmu": final["xmu"],
        "command": shlex.join(cmd),
    }


def _install_packing(work, out_dir, sp_id, summary) -> None:
    """thermo.csv and the output files of ``staging/`` into ``out_dir``, summary.json last;
    then the work folder goes."""
    staging = work / "staging"
    out_dir.mkdir(parents=True, exist_ok=True)
    atomic_write_csv(read_progress(work / "progress.csv"), out_dir / "thermo.csv", sidecar=False)
    for name in OUTPUT_FILES:
        install_file(staging / name, out_dir / name)
    atomic_write_json(summary, out_dir / "summary.json")
    shutil.rmtree(work, ignore_errors=True)
    log.info(
        "%s: jammed at phi = %.4f, p* = %.2e in %.1f s (%d attempt(s))",
        sp_id,
        summary["phi_lammps"],
        summary["pstar"],
        summary["wall_time_s"],
        summary["attempts"],
    )


def _gas_summary(record: dict) -> dict:
    """The summary.json ``"gas"`` of a packing compressed from a shared gas: the gas's
    structure (S_kmin, Q6 over its snapshots, as ``gas_dumps_structure``), its id and checksum."""
    return {
        **record["structure"],
        "id": record["id"],
        "sha256": record["checksums"]["gas.restart"],
        "deck_sha256": record["lammps"]["deck_sha256"],
    }


def _own_gas_summary(work: Path, deck: Path) -> dict:
    """The summary.json ``"gas"`` of a packing that made its own gas: the structure of the
    snapshots in its work folder and the sha256 of the gas deck it ran."""
    gas_deck = Path(deck).with_name(GAS_DECK.name)
    return {
        **gas_dumps_structure(work.glob("gas.*.dump")),
        "deck_sha256": deck_sha256(gas_deck, deck_files(gas_deck, GAS_INCLUDES)),
    }


def gas_stamp_text(params: dict[str, Any], lammps: dict[str, Any], deck: Path = GAS_DECK) -> str:
    """What a gas depends on, as the text of its stamp: the gas.in -var values
    (``analysis.campaign.gas_params``), the LAMMPS launch without ``SCHEDULER_KEYS``, and the
    sha256 of gas.in and its includes (not of jam.in: an edit of the compression or the
    refinement never remakes a gas)."""
    stamp = resume_stamp(params, lammps, deck_sha256(deck, deck_files(deck, GAS_INCLUDES)))
    return json.dumps(clean_json(stamp), sort_keys=True, indent=1) + "\n"


def gas_stamp(results_dir, gas_id: str, params, lammps, deck: Path = GAS_DECK) -> Path:
    """``{results_dir}/gas/{gas_id}/stamp.json``, an input of rule ``gas``: ``gas_stamp_text``,
    rewritten only when it changes. A rewritten stamp is dated now if the gas exists and its
    gas.json records another stamp (the gas, and the packings compressed from it, rerun),
    else ``STAMP_EPOCH``. Called when the workflow is parsed, dry runs included."""
    stamp = Path(results_dir) / "gas" / gas_id / "stamp.json"
    text = gas_stamp_text(params, lammps, deck)
    record = stamp.with_name("gas.json")

    def made_otherwise() -> bool:
        if not record.is_file():
            return False
        try:
            return read_json(record)["stamp"] != json.loads(text)
        except (OSError, ValueError, KeyError):
            return True

    write_stamp(stamp, text, made_otherwise)
    return stamp


def gas(out_dir, work_dir, gas_id: str, params, lammps, deck: Path = GAS_DECK) -> dict:
    """Step ``gas``: make one initial gas with lammps_inputs/gas.in; write ``gas.restart``
    (LAMMPS restart file, read by every packing compressed from it) and ``gas.json`` (its
    params, stamp, structure: S_kmin and Q6 of the gas snapshots, ``gas_dumps_structure``;
    checksum, LAMMPS version and command, wall time) into ``out_dir``.

    One LAMMPS run in ``work_dir`` (no checkpoints: a gas costs minutes; an interrupted gas
    is made again from the start, the same gas). Raises ``PackingFailed`` naming the gas.
    """
    out_dir, work = Path(out_dir).resolve(), Path(work_dir).resolve()
    with work_lock(work, gas_id):
        cmd, wall, digest = _run_gas(work, gas_id, params, lammps, deck)
        restart = work / "staging" / "gas.restart"
        record = {
            "id": gas_id,
            "params": params,
            "stamp": json.loads(gas_stamp_text(params, lammps, deck)),
            "structure": gas_dumps_structure(work.glob("gas.*.dump")),
            "checksums": {"gas.restart": sha256_file(restart)},
            "wall_time_s": wall,
            "lammps": {
                "version": lammps_version(work / "log.lammps"),
                "deck_sha256": digest,
                "command": shlex.join(cmd),
            },
            "versions": versions(),
        }
        out_dir.mkdir(parents=True, exist_ok=True)
        install_file(restart, out_dir / "gas.restart")
        atomic_write_json(record, out_dir / "gas.json")
        shutil.rmtree(work, ignore_errors=True)
        log.info("%s: gas made in %.1f s", gas_id, wall)
        return record


def _run_gas(work: Path, gas_id: str, params, lammps, deck: Path) -> tuple[list[str], float, str]:
    """Run gas.in once in a fresh ``work`` (we hold its lock), writing
    ``staging/gas.restart``; (the command, its wall time in s, the sha256 of gas.in and its
    includes). Raises ``PackingFailed`` naming the gas when LAMMPS fails or writes no gas."""
    files = deck_files(deck, GAS_INCLUDES)
    digest = deck_sha256(files=files)
    if work.exists():
        shutil.rmtree(work)
    (work / "staging").mkdir(parents=True)
    for name, text in files.items():
        (work / name).write_text(text)
    extra = {"outdir": "staging", "workdir": ".", "gas_out": "gas.restart", "gas_write": 1}
    cmd = lammps_command(params["gas"], lammps, Path(Path(deck).name), extra)
    cmd += ["-log", "log.lammps"]
    log.info("%s: %s", gas_id, shlex.join(cmd))
    env = dict(os.environ, OMP_NUM_THREADS=str(lammps["omp_threads"]))
    t_start = time.time()
    returncode = run_lammps(cmd, env, work)
    wall = time.time() - t_start
    lammps_log = work / "log.lammps"
    if returncode != 0 or not (work / "staging" / "gas.restart").is_file():
        raise PackingFailed(
            f"gas {gas_id}: {_failure_reason(lammps_log, returncode or 5)}"
            f" (LAMMPS log: {lammps_log})"
        )
    return cmd, wall, digest


def packings_table(records, table, homogeneity=(), jamming_point=(), homogeneity_sigma=2.0):
    """Step ``packings_table``: one row per packing (``CHARACTERISED_COLUMNS``, then the
    ``HOMOGENEITY_COLUMNS`` of the ``homogeneity`` records, then the
    ``JAMMING_POINT_COLUMNS`` of the ``jamming_point`` records, then ``homogeneous``),
    sorted by state point.

    records : the ``characterise.json`` of every state point (the packing's summary with its
        characterisation, ``analysis.steps.characterise``); its Z under both rattler rules
        are ``Z_rattler2`` and ``Z_rattler4``.
    jamming_point : the ``jamming_point.json`` of the sweep packings (rule jamming_point):
        phi_J, Z_J with errors (NaN for packings without one, e.g. imported ones).
    homogeneity_sigma : the homogeneity rule ``analysis.fluctuations.homogeneous``:
        ``homogeneous`` is 1 unless plateau > plateau_reference(N) + homogeneity_sigma *
        plateau_err (empty without a plateau); recorded, not yet read by the equation of
        state.
    """
    from analysis.fluctuations import homogeneous

    df = _packing_rows(records)
    if homogeneity:
        df = df.merge(_homogeneity_rows(homogeneity), on="id", how="left", validate="1:1")
    df = df.merge(_jamming_point_rows(jamming_point), on="id", how="left", validate="1:1")
    if "plateau" in df:
        df["homogeneous"] = homogeneous(
            df["plateau"], df["plateau_err"], df["N"], homogeneity_sigma
        )
    else:
        df["homogeneous"] = float("nan")
    provenance = _packings_provenance(records, homogeneity, jamming_point, homogeneity_sigma)
    write_table(df, table, "packings", provenance)


def _packing_rows(records) -> pd.DataFrame:
    """The ``CHARACTERISED_COLUMNS`` of the ``characterise.json`` records (NaN for a key a record
    lacks), sorted by state point."""
    df = pd.DataFrame([read_json(f) for f in records])
    for col in CHARACTERISED_COLUMNS:
        if col not in df:
            df[col] = float("nan")
    return df[CHARACTERISED_COLUMNS].sort_values(STATE_POINT_COLUMNS, kind="stable")


def _homogeneity_rows(homogeneity) -> pd.DataFrame:
    """``id`` and the ``HOMOGENEITY_COLUMNS`` of the ``homogeneity.json`` records."""
    hom = pd.DataFrame([read_json(f) for f in homogeneity]).rename(columns={"sp": "id"})
    if "plateau_err" not in hom:  # homogeneity records made before it existed
        hom["plateau_err"] = float("nan")
    return hom[["id", *HOMOGENEITY_COLUMNS]]


def _jamming_point_rows(jamming_point) -> pd.DataFrame:
    """``id`` (str) and the ``JAMMING_POINT_COLUMNS`` of the ``jamming_point.json`` records
    (NaN for a key a record lacks; no rows without records)."""
    from analysis.jamming_point import JAMMING_POINT_COLUMNS

    jp = pd.DataFrame([read_json(f) for f in jamming_point]).rename(columns={"sp": "id"})
    for col in JAMMING_POINT_COLUMNS:
        if col not in jp:
            jp[col] = float("nan")
    jp["id"] = jp["id"].astype(str) if "id" in jp else pd.Series(dtype=str)
    return jp[["id", *JAMMING_POINT_COLUMNS]]


def _packings_provenance(records, homogeneity, jamming_point, homogeneity_sigma) -> dict:
    """packings.csv's provenance: versions, the input records and the homogeneity rule."""
    return {
        "versions": versions(),
        "records": [str(f) for f in records],
        "homogeneity": [str(f) for f in homogeneity],
        "jamming_point": [str(f) for f in jamming_point],
        "homogeneous_rule": (
            "homogeneous = plateau <= plateau_reference(N) + "
            f"{homogeneity_sigma:g} plateau_err (analysis.fluctuations.homogeneous)"
        ),
    }


def phase_diagram(packings_csv, out_png) -> None:
    """Figure: phi against Z for all packings with the RLP and RCP lines."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from analysis.io import atomic_savefig
    from analysis.plots.packings import plot_phase_diagram

    df = pd.read_csv(packings_csv)
    fig, ax = plt.subplots(figsize=(5, 4), constrained_layout=True)
    plot_phase_diagram(ax, df)
    atomic_savefig(fig, out_png, dpi=150)
    plt.close(fig)
