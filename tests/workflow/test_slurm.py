"""Campaigns on a real SLURM cluster through profiles/slurm (docs/cluster.md).

Run with ``python3 -m pytest -m slurm tests/workflow/test_slurm.py`` on a cluster:
``.ci/slurm.sh up`` brings up a one-node one on this machine, and .ci/run does so in CI.
Skipped where ``sinfo`` fails; excluded from a plain ``pytest`` run (pyproject.toml), since
they submit jobs.

Each campaign runs in its own copy of the checkout with the command of docs/cluster.md,
``snakemake --profile profiles/slurm --configfile ...``, under a timeout: a hang fails.
The measured job counts and wall times are printed (``-s``) and written to
``$SLURM_TEST_REPORT`` when it is set.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
CHECK = "config/cluster_check.yaml"
RESULTS = "results_cluster_check"
#: packings.csv columns that depend on how a packing was run, not on what it is
RUN_COLUMNS = ["wall_time_s", "jamming_point_wall_s", "attempts", "resumed"]
#: a packing of CHECK's sweep
SP0 = "mu0_Gamma0.0001_phii0.4_N200_seed1"
#: The gas of SP0 (rule gas: one per N, phi_i and seed, shared by every mu and Gamma).
GAS0 = "fluid_phii0.4_N200_seed1"
MEASURED: dict[str, dict] = {}
#: seconds a campaign may take before the test interrupts it and fails (a hang never ends;
#: a campaign here takes a few minutes on two idle cores)
TIMEOUT = float(os.environ.get("SLURM_TEST_TIMEOUT", 900))


def _sinfo_ok() -> bool:
    try:
        return subprocess.run(["sinfo", "-h"], capture_output=True, timeout=20).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


pytestmark = [
    pytest.mark.slurm,
    pytest.mark.skipif(not _sinfo_ok(), reason="no SLURM cluster reachable (sinfo fails)"),
]


def checkout(folder: Path, extra: dict | None = None) -> Path:
    """A copy of the workflow in ``folder`` (as a clone would be), with ``extra.yaml``
    merged over the check campaign when given."""
    folder.mkdir(parents=True)
    for name in ("Snakefile", "config.yaml"):
        shutil.copy(ROOT / name, folder / name)
    for part in ("workflow", "lammps_inputs", "profiles", "config"):
        shutil.copytree(ROOT / part, folder / part)
    if extra is not None:
        (folder / "extra.yaml").write_text(yaml.safe_dump(extra))
    return folder


def start(folder: Path, *args: str, nice: int = 0) -> subprocess.Popen:
    """Snakemake in ``folder``, in its own session, its output in ``folder/run.log``."""
    cmd = (["nice", "-n", str(nice)] if nice else []) + [*SNAKEMAKE, *args]
    log = open(folder / "run.log", "w")  # noqa: SIM115 -- closed with the process
    proc = subprocess.Popen(
        cmd, cwd=folder, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
    )
    proc.started = time.time()
    proc.folder = folder
    return proc


def finish(proc: subprocess.Popen, timeout: float) -> float:
    """Wait for ``proc`` at most ``timeout`` s, then interrupt it (SIGINT, as Ctrl-C: the head
    job cancels its SLURM jobs; SIGTERM would wait for them) and fail; its wall time."""
    if getattr(proc, "wall", None) is not None:
        return proc.wall
    try:
        rc = proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=120)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
        log = (proc.folder / "run.log").read_text(errors="replace")[-4000:]
        pytest.fail(f"campaign in {proc.folder} still running after {timeout} s:\n{log}")
    proc.wall = time.time() - proc.started
    log = (proc.folder / "run.log").read_text(errors="replace")
    assert rc == 0, f"campaign in {proc.folder} failed ({rc}):\n{log[-6000:]}"
    return proc.wall


def on_slurm(folder: Path, *targets: str, extra: bool = False) -> subprocess.Popen:
    """The command of docs/cluster.md (with extra.yaml after the check campaign)."""
    configs = [CHECK, "extra.yaml"] if extra else [CHECK]
    return start(folder, *targets, "--profile", "profiles/slurm", "--configfile", *configs)


def locally(folder: Path, *targets: str, extra: bool = False) -> subprocess.Popen:
    configs = [CHECK, "extra.yaml"] if extra else [CHECK]
    return start(folder, *targets, "--cores", "2", "--configfile", *configs, nice=5)


def slurm_jobs(folder: Path) -> list[dict]:
    """The SLURM jobs the campaign submitted, in order, from the head log's lines
    ``Job 9 has been submitted with SLURM jobid 8 (log: .../slurm_logs/rule_<rule>/...)``."""
    out = []
    for line in (folder / "run.log").read_text(errors="replace").splitlines():
        if "submitted with SLURM jobid " in line:
            jobid = line.split("submitted with SLURM jobid ")[1].split()[0]
            rule = line.split("/slurm_logs/rule_")[1].split("/")[0]
            out.append({"rule": rule, "jobid": jobid})
    return out


def submitted(folder: Path, rule: str | None = None) -> list[str]:
    """The SLURM job ids of the campaign (of ``rule``'s jobs), in order of submission."""
    return [j["jobid"] for j in slurm_jobs(folder) if rule in (None, j["rule"])]


def processes_of(folder: Path, jobids=()) -> list[str]:
    """Live processes that belong to the campaign in ``folder``: working directory inside it,
    or SLURM_JOB_ID one of ``jobids``."""
    here, found = str(folder.resolve()), []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit() or int(proc.name) == os.getpid():
            continue
        try:
            if (proc / "stat").read_text().split(")")[-1].split()[0] == "Z":
                continue
            cwd = os.readlink(proc / "cwd")
            env = (proc / "environ").read_bytes().split(b"\0")
            cmd = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        job = next((e[13:].decode() for e in env if e.startswith(b"SLURM_JOB_ID=")), None)
        if cwd == here or cwd.startswith(here + "/") or (job is not None and job in jobids):
            found.append(f"{proc.name} (job {job}, cwd {cwd}): {cmd}")
    return found


def assert_no_processes(folder: Path, jobids, within: float = 60.0) -> None:
    deadline = time.time() + within
    while (left := processes_of(folder, set(jobids))) and time.time() < deadline:
        time.sleep(1)
    assert not left, "processes left:\n" + "\n".join(left)
    assert not [j for j in jobids if _running(j)], [state(j) for j in jobids]


def _running(jobid: str) -> bool:
    return state(jobid) in ("PENDING", "RUNNING", "COMPLETING", "CONFIGURING", "SUSPENDED")


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def same_packings(a: Path, b: Path, sps) -> None:
    """Same final.dump (sha256) and packings.csv apart from how the packings were run."""
    for sp in sps:
        for name in ("final.dump", "contacts.dump"):
            f = f"{RESULTS}/packing/{sp}/{name}"
            assert sha256(a / f) == sha256(b / f), f
    ta = pd.read_csv(a / f"{RESULTS}/tables/packings.csv").drop(columns=RUN_COLUMNS)
    tb = pd.read_csv(b / f"{RESULTS}/tables/packings.csv").drop(columns=RUN_COLUMNS)
    pd.testing.assert_frame_equal(ta, tb)


def same_packing(a: Path, b: Path, sp: str, attempts: int) -> None:
    """``b``'s packing ``sp``, made in ``attempts`` attempts, each resuming from the newest
    checkpoint, is bit-identical to ``a``'s, made in one; so are its summary's results."""
    for name in ("final.dump", "contacts.dump"):
        f = f"{RESULTS}/packing/{sp}/{name}"
        assert sha256(a / f) == sha256(b / f), f
    sa, sb = (json.loads((x / f"{RESULTS}/packing/{sp}/summary.json").read_text()) for x in (a, b))
    assert sa["attempts"] == 1 and not sa["resumed"]
    assert sb["attempts"] == attempts and sb["resumed"], (sb["attempts"], sb["resumed"])
    for key in ("pressure", "pstar", "md_steps", "refinements", "phi_lammps", "checksums"):
        assert sa[key] == sb[key], key


def record(name: str, **numbers) -> None:
    MEASURED[name] = numbers
    print(f"\n[slurm] {name}: {numbers}")
    if os.environ.get("SLURM_TEST_REPORT"):
        Path(os.environ["SLURM_TEST_REPORT"]).write_text(json.dumps(MEASURED, indent=2))


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The check campaign run locally (``--cores 2``, every table and figure), started in the
    background at once: test a runs its SLURM campaign beside it. ``finish`` it to use it."""
    return locally(checkout(tmp_path_factory.mktemp("local") / "checkout"))


def test_campaign_equals_a_local_run(reference, tmp_path):
    """a, e: the check campaign through the profile gives the local run's packings (sha256)
    and tables; it is nine SLURM jobs; no process of it is left when it ends."""
    folder = checkout(tmp_path / "checkout")
    wall = finish(on_slurm(folder), timeout=TIMEOUT)
    local_wall = finish(reference, timeout=TIMEOUT)
    reference = reference.folder
    jobs = slurm_jobs(folder)
    by_rule = {r: sum(j["rule"] == r for j in jobs) for r in sorted({j["rule"] for j in jobs})}
    record("campaign", wall_s=round(wall, 1), local_wall_s=round(local_wall, 1),
           slurm_jobs=len(jobs), by_rule=by_rule)  # fmt: skip
    # LAMMPS (one shared gas, two packings and their jamming points) and the per-packing
    # analysis are jobs; the tables and figures run in the head job (cluster.smk)
    assert by_rule == {"fluctuations": 2, "gas": 1, "jamming_point": 2, "packing": 2, "shannon": 2}
    same_packings(reference, folder, [SP0, SP0.replace("mu0", "muinf")])
    ours = folder / RESULTS / "tables"
    for table in sorted((reference / RESULTS / "tables").glob("*.csv")):
        if table.name != "packings.csv":
            pd.testing.assert_frame_equal(pd.read_csv(table), pd.read_csv(ours / table.name))
    assert (folder / RESULTS / "figures/fig1.png").stat().st_size > 10_000
    assert_no_processes(folder, [j["jobid"] for j in jobs], within=30)


def _wait_for(path: Path, text: str, timeout: float, proc: subprocess.Popen) -> None:
    deadline = time.time() + timeout
    while text not in (path.read_text(errors="replace") if path.is_file() else ""):
        if proc.poll() is not None or time.time() > deadline:
            os.killpg(proc.pid, signal.SIGTERM)
            pytest.fail(f"{text!r} never appeared in {path}")
        time.sleep(0.5)


def test_scancel_of_a_packing_resubmits_and_resumes(reference, tmp_path):
    """b, e: scancel of a running packing: its processes are gone, the campaign goes on by
    resubmission (retries: 1) and the packing resumes from its checkpoint, bit-identical."""
    folder = checkout(tmp_path / "checkout", {"sweep": {"mu": [0.0]}})
    proc = on_slurm(folder, f"{RESULTS}/packing/{SP0}/summary.json", extra=True)
    _wait_for(folder / f"{RESULTS}/logs/packing/{SP0}.log", "CHECKPOINT 3", TIMEOUT, proc)
    (first,) = submitted(folder, "packing")
    subprocess.run(["scancel", first], check=True, timeout=30)
    cancelled = time.time()
    assert_no_processes_of_job(first, within=60)
    gone = round(time.time() - cancelled, 1)
    wall = finish(proc, timeout=TIMEOUT)
    ids = submitted(folder, "packing")
    assert len(ids) == 2 and ids[0] == first, ids
    finish(reference, timeout=TIMEOUT)
    same_packing(reference.folder, folder, SP0, attempts=2)
    record("scancel", wall_s=round(wall, 1), slurm_jobs=len(submitted(folder)),
           processes_gone_after_s=gone)  # fmt: skip
    assert_no_processes(folder, submitted(folder), within=30)


def assert_no_processes_of_job(jobid: str, within: float) -> None:
    deadline = time.time() + within
    while (left := processes_of(Path("/nonexistent"), {jobid})) and time.time() < deadline:
        time.sleep(1)
    assert not left, f"processes of cancelled job {jobid} left:\n" + "\n".join(left)


def test_packing_over_its_time_limit_resumes(tmp_path):
    """c: a packing longer than its 1-minute limit is killed by SLURM (TIMEOUT) and submitted
    again (the profile's retries: 1); the retry, whose limit the test raises to 10 minutes
    (as an administrator may), resumes from the newest checkpoint, and the packing is the one
    of an uninterrupted local run."""
    # the gas at rest (random points freed of overlaps): the compression, checkpointed every
    # 2000 MD steps, starts at once, so that the first minute ends past a checkpoint. At
    # Gamma = 1e-5 the packing took 51 s on an idle core here and ended within its limit on a
    # CI machine; at 1e-6 it is about 450 segments, some 5 minutes, on any machine well past
    # the limit and the up to 30 s slurmctld takes to enforce it (the test took 729 s here
    # beside a campaign at load 6).
    extra = {
        "sweep": {"N": 500, "mu": [0.0], "Gamma": [1.0e-6]},
        "protocol": {"gas": "rest"},
        "lammps": {"runtime_minutes": 1},
    }
    sp = "mu0_Gamma1e-06_phii0.4_N500_seed1"
    target = f"{RESULTS}/packing/{sp}/summary.json"
    local = locally(checkout(tmp_path / "local", extra), target, extra=True)
    folder = checkout(tmp_path / "checkout", extra)
    slurm = on_slurm(folder, target, extra=True)
    deadline = time.time() + TIMEOUT
    while len(ids := submitted(folder, "packing")) < 2 and slurm.poll() is None:
        if time.time() > deadline:
            break
        time.sleep(1)
    states = []
    if len(ids) == 2:
        subprocess.run(["scontrol", "update", f"JobId={ids[1]}", "TimeLimit=10"], check=True,
                       timeout=30)  # fmt: skip
        states.append(state(ids[0]))  # now: squeue forgets it MinJobAge after its end
    wall = finish(slurm, timeout=max(deadline - time.time(), 1))
    local_wall = finish(local, timeout=TIMEOUT)
    states += [state(j) for j in ids[1:]]
    record("time_limit", wall_s=round(wall, 1), local_wall_s=round(local_wall, 1),
           slurm_jobs=len(submitted(folder)), states=states)  # fmt: skip
    assert len(ids) == 2, f"packing jobs {ids}: the packing ended within its limit ({wall:.0f} s)"
    assert states == ["TIMEOUT", "COMPLETED"], f"not one time-out: {states}"
    same_packing(tmp_path / "local", folder, sp, attempts=2)
    assert_no_processes(folder, submitted(folder), within=30)


def state(jobid: str) -> str:
    """The job's state as squeue shows it (finished jobs stay MinJobAge = 300 s)."""
    out = subprocess.run(["squeue", "-h", "-t", "all", "-o", "%T", "-j", jobid],
                         capture_output=True, text=True, timeout=30)  # fmt: skip
    return out.stdout.strip()


def test_two_mpi_ranks_through_srun(tmp_path):
    """d: lammps.mpi_ranks = 2 with mpiexec "srun --mpi=pmi2": each segment is one LAMMPS
    run on a 2-process grid in one 2-task job, not two one-rank runs (nor a hang)."""
    extra = {
        "sweep": {"mu": [0.0]},
        "protocol": {"checkpoint_every": 10000},
        "lammps": {"mpi_ranks": 2, "mpiexec": "srun --mpi=pmi2"},
    }
    folder = checkout(tmp_path / "checkout", extra)
    wall = finish(on_slurm(folder, f"{RESULTS}/packing/{SP0}/summary.json", extra=True), TIMEOUT)
    ids = submitted(folder)
    assert len(submitted(folder, "gas")) == 1 and len(submitted(folder, "packing")) == 1, ids
    # the gas and the packing: each LAMMPS run of either on a 2-process grid
    log = "\n".join(
        (folder / RESULTS / "logs" / rule / f"{name}.log").read_text(errors="replace")
        for rule, name in (("gas", GAS0), ("packing", SP0))
    )
    grids = [ln.split("MPI processor grid")[0].split() for ln in log.splitlines() if
             "MPI processor grid" in ln]  # fmt: skip
    record("mpi", wall_s=round(wall, 1), lammps_runs=len(grids))
    assert grids and all(int(g[0]) * int(g[2]) * int(g[4]) == 2 for g in grids), grids
    assert "with 2 MPI tasks" in log and "with 1 MPI tasks" not in log
    summary = json.loads((folder / f"{RESULTS}/packing/{SP0}/summary.json").read_text())
    assert summary["lammps"]["command"].startswith("srun --mpi=pmi2 -n 2 "), summary["lammps"]
    assert_no_processes(folder, ids, within=30)


def _nodes() -> set[str]:
    out = subprocess.run(["sinfo", "-h", "-N", "-o", "%N"], capture_output=True, text=True,
                         timeout=30)  # fmt: skip
    return set(out.stdout.split())


def test_jobs_spread_over_two_nodes(tmp_path):
    """On a cluster of two nodes of one CPU each (``SLURM_NODES=2 .ci/slurm.sh up``): the two
    packings of the check campaign run at once, one on each node."""
    if len(_nodes()) < 2:
        pytest.skip("a one-node cluster")
    folder = checkout(tmp_path / "checkout")
    targets = [f"{RESULTS}/packing/{sp}/summary.json" for sp in (SP0, SP0.replace("mu0", "muinf"))]
    wall = finish(on_slurm(folder, *targets), TIMEOUT)
    ids = submitted(folder)
    nodes = {}
    for j in ids:
        out = subprocess.run(["squeue", "-h", "-t", "all", "-o", "%N", "-j", j],
                             capture_output=True, text=True, timeout=30)  # fmt: skip
        nodes[j] = out.stdout.strip()
    record("two_nodes", wall_s=round(wall, 1), slurm_jobs=len(ids), nodes=nodes)
    assert len(ids) == 2 and len(set(nodes.values())) == 2, nodes
    assert_no_processes(folder, ids, within=30)
