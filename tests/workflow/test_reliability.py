"""Reliability table, as tests: what a hostile but fair user tries, and what each
gets. docs/reliability.md lists the same cases; every row there is one test here.

Interruptions (tiny real LAMMPS runs, N = 150, mu = 1, a checkpoint every 2000 steps):
kill -9 or SIGINT of the whole process tree during the compression, during a relaxation and
late in the refinement, then a plain rerun, must give the uninterrupted packing to the last
bit (final.dump, contacts.dump, thermo.csv and every number of summary.json but the wall
time). One owner per state point: a second process is refused with the owner's PID, and
LAMMPS dies with its wrapper. A cut newest restart file falls back to the previous
checkpoint; LAMMPS killed by a signal is reported by that signal.

Configs (limits before any file), packing files (imports), and damaged outputs of a finished
one-packing campaign (remade under Snakemake with only what depends on them).
"""

from __future__ import annotations

import copy
import gzip
import json
import lzma
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from analysis.campaign import (
    ConfigError,
    check_programs,
    gas_id,
    gas_params,
    load_config_file,
    packing_params,
    state_points,
    validate_config,
)
from analysis.steps.packing import PackingFailed, gas, packing
from tests.packing_writers import write_csv, write_data, write_xyz
from tests.processes import default_sigint

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.workflow


def small_config():
    with open(ROOT / "config.yaml") as fh:
        cfg = yaml.safe_load(fh)
    cfg["sweep"].update({"N": 150, "mu": [1.0], "Gamma": [1e-4], "phi_i": [0.4], "seeds": [3]})
    cfg.setdefault("protocol", {})["checkpoint_every"] = 2000
    return validate_config(cfg)


CFG = small_config()
((SP_ID, SP),) = state_points(CFG).items()
PARAMS = packing_params(CFG, SP)

RUN = (
    "import json, sys; from analysis.steps.packing import packing; "
    "packing(sys.argv[1], sys.argv[2], sys.argv[3], json.loads(sys.argv[4]), "
    "json.loads(sys.argv[5]))"
)


def start(out: Path, work: Path, gas_dir: Path | None = None) -> subprocess.Popen:
    """The packing step in a child process (its own session), screen output piped; with
    gas_dir, compressed from that gas (step gas)."""
    args = [str(out), str(work), SP_ID, json.dumps(PARAMS), json.dumps(CFG["lammps"])]
    run = RUN if gas_dir is None else RUN[:-1] + f", gas={str(gas_dir)!r})"
    return subprocess.Popen(
        [sys.executable, "-u", "-c", run, *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
        preexec_fn=default_sigint,
        cwd=ROOT,
    )


def children(pid: int) -> list[int]:
    """Every descendant of pid (the guard, the lmp console script, the LAMMPS binary)."""
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except OSError:
        return []
    kids = [int(p) for p in text.split()]
    return kids + [g for k in kids for g in children(k)]


def alive(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def interrupt_at(
    out: Path, work: Path, marker: str, count: int, sig: int, gas_dir: Path | None = None
) -> list[int]:
    """Run the step until the count-th screen line starting with marker, then send sig to
    its whole process group; return the PIDs of its LAMMPS children at that moment."""
    proc = start(out, work, gas_dir)
    seen = 0
    lammps = []
    for line in proc.stdout:
        if line.startswith(marker):
            seen += 1
            if seen == count:
                lammps = children(proc.pid)
                os.killpg(proc.pid, sig)
                break
    proc.stdout.close()
    proc.wait(timeout=60)
    assert seen == count, f"marker {marker!r} seen {seen} times, not {count}"
    return lammps


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("reference")
    summary = packing(tmp / "out", tmp / "work", SP_ID, PARAMS, CFG["lammps"])
    return tmp / "out", summary


#: Every number of the packing's summary.json but the wall time (the files are compared too).
COMPARED = ["pstar", "kinetic_energy_star", "pressure", "md_steps", "refinements", "phi_lammps"]
COMPARED += ["checksums"]


def assert_same_packing(out: Path, ref_out: Path, summary: dict, ref: dict) -> None:
    for name in ("final.dump", "contacts.dump", "thermo.csv"):
        assert (out / name).read_bytes() == (ref_out / name).read_bytes(), name
    for key in COMPARED:
        assert summary[key] == ref[key], key
    # the LAMMPS constants and version; the command differs only in the segment's log name
    drop = {"command"}
    assert {k: v for k, v in summary["lammps"].items() if k not in drop} == {
        k: v for k, v in ref["lammps"].items() if k not in drop
    }


@pytest.mark.parametrize(
    ("sig", "stops"),
    [
        (signal.SIGKILL, [("COMPRESS 0", 2)]),  # inside a compression chunk
        (signal.SIGKILL, [("RELAX 3", 1)]),  # inside a relaxation
        (signal.SIGKILL, [("RELAXED 9", 1)]),  # late in the refinement, before a checkpoint
        (signal.SIGINT, [("COMPRESS 0", 2)]),
        (signal.SIGINT, [("RELAX 3", 1)]),
        (signal.SIGINT, [("RELAXED 9", 1)]),
        (signal.SIGKILL, [("COMPRESS 0", 3), ("RELAX 5", 1), ("RELAX 9", 1)]),  # three times
    ],
    ids=[
        "kill9-compress",
        "kill9-relax",
        "kill9-late",
        "sigint-compress",
        "sigint-relax",
        "sigint-late",
        "kill9-three-times",
    ],
)
def test_interrupted_packing_is_the_uninterrupted_packing(tmp_path, reference, sig, stops):
    ref_out, ref = reference
    out, work = tmp_path / "out", tmp_path / "work"
    for marker, count in stops:
        lammps = interrupt_at(out, work, marker, count, sig)
        assert lammps, "no LAMMPS child seen"
        deadline = time.time() + 10
        while any(alive(p) for p in lammps) and time.time() < deadline:
            time.sleep(0.05)
        assert not any(alive(p) for p in lammps), "LAMMPS outlived the interrupted step"
        assert not (out / "summary.json").exists()
    summary = packing(out, work, SP_ID, PARAMS, CFG["lammps"])
    assert_same_packing(out, ref_out, summary, ref)
    assert summary["attempts"] == len(stops) + 1 and summary["resumed"] is True
    assert ref["attempts"] == 1 and ref["resumed"] is False
    # wall time sums the attempts; simulation time continues across them
    assert summary["wall_time_s"] == pytest.approx(
        sum(a["wall_time_s"] for a in summary["attempt_log"])
    )
    thermo = pd.read_csv(out / "thermo.csv")
    dt = CFG["protocol"]["timestep"] * summary["lammps"]["t0"]
    assert thermo["time"].to_numpy() == pytest.approx(thermo["step"].to_numpy() * dt, rel=1e-9)


def test_interrupted_packing_from_a_shared_gas_is_the_one_run_packing(tmp_path, reference):
    """The gas made once by step gas, the packing compressed from it killed (-9) in a
    relaxation and rerun: the packing whose gas was made in its own run, to the last bit."""
    ref_out, ref = reference
    gid = gas_id(CFG, SP)
    gas(tmp_path / "gas" / gid, tmp_path / "gas_work", gid, gas_params(CFG, SP), CFG["lammps"])
    out, work = tmp_path / "out", tmp_path / "work"
    assert interrupt_at(out, work, "RELAX 3", 1, signal.SIGKILL, tmp_path / "gas" / gid)
    assert not (out / "summary.json").exists()
    summary = packing(out, work, SP_ID, PARAMS, CFG["lammps"], gas=tmp_path / "gas" / gid)
    for name in ("final.dump", "contacts.dump", "thermo.csv"):
        assert (out / name).read_bytes() == (ref_out / name).read_bytes(), name
    for key in COMPARED:
        assert summary[key] == ref[key], key
    assert summary["resumed"] is True and summary["gas"]["id"] == gid
    assert summary["gas"]["S_kmin"] == ref["gas"]["S_kmin"]


def test_second_process_on_a_state_point_is_refused(tmp_path):
    out, work = tmp_path / "out", tmp_path / "work"
    proc = start(out, work)
    try:
        for line in proc.stdout:
            if line.startswith("CHECKPOINT 2"):
                break
        with pytest.raises(PackingFailed) as err:
            packing(out, work, SP_ID, PARAMS, CFG["lammps"])
        msg = str(err.value)
        assert SP_ID in msg and f"PID {proc.pid}" in msg
        assert work.is_dir() and any(work.glob("ckpt*.restart")), "the owner's work was touched"
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.stdout.close()
        proc.wait()


def test_lammps_dies_with_its_wrapper(tmp_path):
    """kill -9 of the Python wrapper alone (as when the Snakemake job dies): no orphan."""
    proc = start(tmp_path / "out", tmp_path / "work")
    for line in proc.stdout:
        if line.startswith("COMPRESS 0"):
            break
    lammps = children(proc.pid)
    assert len(lammps) >= 2  # the guard and LAMMPS (and the console script, if any)
    os.kill(proc.pid, signal.SIGKILL)
    proc.stdout.close()
    proc.wait()
    deadline = time.time() + 10
    while any(alive(p) for p in lammps) and time.time() < deadline:
        time.sleep(0.05)
    assert not any(alive(p) for p in lammps)


def test_scheduler_keys_do_not_discard_checkpoints(tmp_path, reference):
    """Raising runtime_minutes or mem_mb after a time-out continues from the checkpoints."""
    ref_out, ref = reference
    out, work = tmp_path / "out", tmp_path / "work"
    interrupt_at(out, work, "RELAX 3", 1, signal.SIGKILL)
    lammps = dict(CFG["lammps"], runtime_minutes=600, mem_mb=8000)
    summary = packing(out, work, SP_ID, PARAMS, lammps)
    assert summary["resumed"] is True
    assert_same_packing(out, ref_out, summary, ref)


# --------------------------------------------------------------------------- bad configs
def _set(path: str, value):
    """An edit of the user's config: set the key a.b.c (creating sections) to value."""

    def edit(cfg):
        *heads, last = path.split(".")
        node = cfg
        for h in heads:
            node = node.setdefault(h, {})
        node[last] = value

    return edit


def _sets(**edits):
    """Several edits at once: _sets(lammps__mpi_ranks=2) sets lammps.mpi_ranks."""

    def edit(cfg):
        for key, value in edits.items():
            _set(key.replace("__", "."), value)(cfg)

    return edit


def _ext(change):
    """One external_packings entry, changed (a None value removes the key)."""
    entry = {"name": "a", "path": "a.csv", "format": "csv", "gap_tol": 0.01} | change
    return _set("external_packings", [{k: v for k, v in entry.items() if v is not None}])


NAN, INF = float("nan"), float("inf")

#: (what a user tries, the edit, the key the refusal must name). Each is refused by
#: validate_config, which the Snakefile runs before any job (test_workflow checks that).
BAD_CONFIGS = [
    ("NaN compression rate", _set("sweep.Gamma", [NAN]), "sweep.Gamma[0]"),
    ("infinite compression rate", _set("sweep.Gamma", [INF]), "sweep.Gamma[0]"),
    ("zero compression rate", _set("sweep.Gamma", [0.0]), "sweep.Gamma[0]"),
    ("NaN friction", _set("sweep.mu", [NAN]), "sweep.mu[0]"),
    ("negative friction", _set("sweep.mu", [0.0, -0.5]), "sweep.mu[1]"),
    ("empty friction list", _set("sweep.mu", []), "sweep.mu"),
    ("repeated friction", _set("sweep.mu", [1.0, 1.0]), "sweep.mu"),
    ("NaN diameter", _set("material.diameter", NAN), "material.diameter"),
    ("infinite diameter", _set("material.diameter", INF), "material.diameter"),
    ("negative shear modulus", _set("material.shear_modulus", -1.0), "material.shear_modulus"),
    ("Poisson ratio 0.5", _set("material.poisson_ratio", 0.5), "material.poisson_ratio"),
    ("restitution 0", _set("material.restitution", 0.0), "material.restitution"),
    ("NaN p_min", _set("jamming.p_min", NAN), "jamming.p_min"),
    ("p_min above p_max", _set("jamming.p_min", 1e-5), "jamming.p_min"),
    ("NaN ke_tol", _set("jamming.ke_tol", NAN), "jamming.ke_tol"),
    ("NaN timestep", _set("protocol.timestep", NAN), "protocol.timestep"),
    ("infinite relax damping", _set("protocol.relax_damping_time", INF), "protocol"),
    ("gas denser than can be built", _set("sweep.phi_i", [0.64]), "sweep.phi_i[0]"),
    ("gas above RCP", _set("sweep.phi_i", [0.7]), "sweep.phi_i[0]"),
    ("N too small", _set("sweep.N", 3), "sweep.N"),
    ("N not a number", _set("sweep.N", "many"), "sweep.N"),
    ("N fractional", _set("sweep.N", 300.5), "sweep.N"),
    ("seed 0", _set("sweep.seeds", [0]), "sweep.seeds[0]"),
    ("repeated seed", _set("sweep.seeds", [1, 1]), "sweep.seeds"),
    ("misspelt key", _set("material.diamter", 1e-4), "material"),
    ("unknown section", _set("sweeps", {}), "<top level>"),
    ("meso X_min above X_max", _sets(meso__X_min=1e5, meso__X_max=1e2), "meso.X_min"),
    ("meso X_min = X_max", _set("meso.X_max", 1e-6), "meso.X_min"),
    ("shannon n_min = n_max", _set("shannon.n_min", 12), "shannon.n_min"),
    ("shannon n_max above N", _sets(sweep__N=32, shannon__n_max=40), "shannon.n_min"),
    ("missing LAMMPS", _set("lammps.executable", "lmp_that_does_not_exist"), "lammps.executable"),
    ("empty LAMMPS", _set("lammps.executable", ""), "lammps.executable"),
    ("no mpiexec, 2 ranks", _sets(lammps__mpi_ranks=2, lammps__mpiexec="no_mpi"), "lammps.mpiexec"),
    ("empty mpiexec, 2 ranks", _sets(lammps__mpi_ranks=2, lammps__mpiexec=""), "lammps.mpiexec"),
    ("unbalanced quote in executable", _set("lammps.executable", "'lmp"), "lammps.executable"),
    ("zero MPI ranks", _set("lammps.mpi_ranks", 0), "lammps.mpi_ranks"),
    ("results_dir with braces", _set("results_dir", "res{sp}"), "results_dir"),
    ("empty results_dir", _set("results_dir", ""), "results_dir"),
    ("results_dir under a file", _set("results_dir", "/dev/null/results"), "results_dir"),
    ("NaN fluctuation gap_tol", _set("fluctuations.gap_tol", NAN), "fluctuations.gap_tol"),
    ("external: no path", _ext({"path": None}), "external_packings[0]"),
    ("external: NaN mu", _ext({"mu": NAN}), "external_packings[0].mu"),
    ("external: bad format", _ext({"format": "pdb"}), "external_packings[0].format"),
    ("external: NaN gap_tol", _ext({"gap_tol": NAN}), "external_packings[0].gap_tol"),
    ("external: bad name", _ext({"name": "a/b"}), "external_packings[0].name"),
    ("external: a folder as path", _ext({"path": "tests"}), "external_packings[0].path"),
    ("results_dir with a newline", _set("results_dir", "res\nults"), "results_dir"),
    ("results_dir with a tab", _set("results_dir", "res\tults"), "results_dir"),
    ("LAMMPS with a newline", _set("lammps.executable", "lmp\n"), "lammps.executable"),
    ("sweep above the cap", _sets(sweep__seeds=list(range(1, 2001)),
                                  sweep__Gamma=[1e-3, 1e-4, 1e-5]), "sweep"),
    ("cap below the sweep", _set("sweep.max_state_points", 1), "sweep"),
]  # fmt: skip


def user_config():
    with open(ROOT / "config.yaml") as fh:
        return yaml.safe_load(fh)


@pytest.mark.parametrize(("what", "edit", "key"), BAD_CONFIGS, ids=[b[0] for b in BAD_CONFIGS])
def test_bad_config_is_refused_naming_the_key(what, edit, key):
    cfg = user_config()
    edit(cfg)
    with pytest.raises(ConfigError) as err:
        check_programs(validate_config(cfg))  # as the Snakefile and its onstart do
    assert f"config key '{key}" in str(err.value), str(err.value)


def test_a_sweep_above_the_cap_is_refused_before_any_file_and_the_cap_can_be_raised(tmp_path):
    """10^6 state points: refused from the list lengths (no product built, nothing written)."""
    cfg = user_config()
    cfg["results_dir"] = str(tmp_path / "results")
    cfg["sweep"].update(mu=[k / 100 for k in range(100)], seeds=list(range(1, 10001)),
                        Gamma=[1e-4], phi_i=[0.4])  # fmt: skip
    with pytest.raises(ConfigError, match="1000000 state points, above sweep.max_state_points"):
        validate_config(cfg)
    assert not (tmp_path / "results").exists()
    cfg = user_config()
    cfg["sweep"].update(mu=[0.0, 1.0], Gamma=[1e-4], phi_i=[0.4], seeds=list(range(1, 7501)))
    with pytest.raises(ConfigError, match="15000 state points"):
        validate_config(copy.deepcopy(cfg))
    cfg["sweep"]["max_state_points"] = 20000
    assert len(state_points(validate_config(cfg))) == 15000


#: A 1 KB YAML alias bomb: 10 levels of 10 aliases, 10^10 values once expanded.
ALIAS_BOMB = "a0: &a0 [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n" + "".join(
    f"a{k}: &a{k} [{', '.join([f'*a{k - 1}'] * 10)}]\n" for k in range(1, 10)
)


def test_a_yaml_alias_bomb_is_refused_before_validation(tmp_path):
    path = tmp_path / "config.yaml"
    path.write_text(ALIAS_BOMB + "sweep:\n  mu: *a9\n")
    with pytest.raises(ConfigError, match=f"^{path}:.*YAML aliases"):
        load_config_file(path)
    # loaded by Snakemake (shared references, cheap) and handed to the validator
    bomb = yaml.safe_load(ALIAS_BOMB)
    cfg = user_config()
    cfg["sweep"]["mu"] = bomb["a9"]
    with pytest.raises(ConfigError, match="more than 100000 values"):
        validate_config(cfg)


def test_error_messages_quote_a_few_hundred_characters_of_a_value():
    cfg = user_config()
    cfg["sweep"]["mu"] = ["x" * 5000] + [k / 1000 for k in range(900)]
    with pytest.raises(ConfigError) as err:
        validate_config(cfg)
    assert max(len(line) for line in str(err.value).splitlines()) < 500, str(err.value)[:1000]
    cfg["sweep"]["mu"] = ["x"] + [0.5] * 50_000  # uniqueItems would compare it pair by pair
    with pytest.raises(ConfigError, match="config key 'sweep.mu': a list of more than 1000"):
        validate_config(cfg)
    cfg = user_config()
    cfg["results_dir"] = "r{" + "y" * 100_000
    with pytest.raises(ConfigError) as err:
        validate_config(cfg)
    assert len(str(err.value)) < 1000


def test_a_duplicate_key_is_refused_naming_both_lines(tmp_path):
    path = tmp_path / "config.yaml"
    path.write_text("sweep:\n  N: 300\n  mu: [0.0]\n  N: 500\n")
    with pytest.raises(ConfigError) as err:
        load_config_file(path)
    assert str(err.value).startswith(f"{path}:4: key 'N' given twice (lines 2 and 4)")


def test_use_yte_is_refused_in_a_config_file(tmp_path):
    path = tmp_path / "config.yaml"
    path.write_text('__use_yte__: true\nresults_dir: ?"res" + str(1)\n')
    with pytest.raises(ConfigError, match=f"^{path}: sets __use_yte__"):
        load_config_file(path)


def test_an_empty_config_file_is_the_defaults(tmp_path):
    path = tmp_path / "config.yaml"
    path.write_text("")
    assert validate_config(load_config_file(path)) == validate_config({})
    path.write_text("- a\n- b\n")
    with pytest.raises(ConfigError, match=f"^{path}: a campaign config must be a mapping"):
        load_config_file(path)


def _dry_run(folder: Path, *args) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--snakefile",
         str(ROOT / "Snakefile"), "--directory", str(folder), *args],
        capture_output=True, text=True, env=env,
    )  # fmt: skip


def test_snakemake_refuses_use_yte_in_config_yaml_and_in_a_configfile(tmp_path):
    """config.yaml is checked before Snakemake reads it: its template never runs. A
    --configfile is read (and a template in it evaluated) by Snakemake before the workflow
    starts; the workflow then refuses it (docs/reliability.md: configs are trusted input)."""
    proof = tmp_path / "ran"
    template = f'__use_yte__: true\nresults_dir: ?open("{proof}", "w").write("x") and "r"\n'
    (tmp_path / "config.yaml").write_text(template)
    proc = _dry_run(tmp_path)
    assert proc.returncode != 0 and "sets __use_yte__" in proc.stderr + proc.stdout
    assert not proof.exists(), "the template in config.yaml was evaluated"
    (tmp_path / "config.yaml").write_text("")
    (tmp_path / "extra.yaml").write_text(template)
    proc = _dry_run(tmp_path, "--configfile", str(tmp_path / "extra.yaml"))
    out = proc.stderr + proc.stdout
    assert proc.returncode != 0 and f"{tmp_path / 'extra.yaml'}: sets __use_yte__" in out
    assert not (tmp_path / "r").exists(), "a job was planned from a templated config"


def test_snakemake_runs_the_defaults_for_an_empty_config_yaml(tmp_path):
    (tmp_path / "config.yaml").write_text("")
    proc = _dry_run(tmp_path, "--config", f"results_dir={tmp_path / 'res'}")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    n = len(state_points(validate_config({})))
    line = next(ln for ln in out.splitlines() if ln.strip().startswith("packing "))
    assert int(line.split()[-1]) == n


@pytest.mark.parametrize(
    ("args", "needles"),
    [
        (["--configfile", "missing.yaml"], ["No such file or directory", "missing.yaml"]),
        (["--config", "lammps.executable=foo"], ["Invalid config definition", "identifier"]),
    ],
    ids=["missing-configfile", "dotted-config-key"],
)
def test_snakemake_refuses_its_own_command_line_errors_naming_them(tmp_path, args, needles):
    """Snakemake parses these before the workflow's code runs (docs/reliability.md, "Not
    guaranteed"): its traceback stays, but its last line names the file or the entry, and
    nothing is written."""
    (tmp_path / "config.yaml").write_text(f"results_dir: {tmp_path / 'res'}\n")
    proc = _dry_run(tmp_path, *args)
    assert proc.returncode != 0
    # Snakemake prints the traceback on stdout, its profile notice on stderr
    last = [ln for ln in proc.stdout.splitlines() if ln.strip()][-1]
    assert all(n in last for n in needles), proc.stdout[-2000:] + proc.stderr[-2000:]
    assert not (tmp_path / "res").exists()


def test_read_only_results_dir_is_refused(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    cfg = user_config()
    cfg["results_dir"] = str(ro / "results")
    try:
        if os.access(ro, os.W_OK):
            pytest.skip("running as a user who may write anywhere")
        with pytest.raises(ConfigError, match="config key 'results_dir'"):
            validate_config(cfg)
    finally:
        ro.chmod(0o755)


def test_close_sweep_values_keep_distinct_state_points():
    """mu = 1 and 1.0000001 printed alike with %g: ids are exact where %g is not."""
    cfg = user_config()
    cfg["sweep"]["mu"] = [1.0, 1.0000001]
    ids = list(state_points(validate_config(cfg)))
    assert len(ids) == 2 * len(cfg["sweep"]["Gamma"]) and len(set(ids)) == len(ids)
    assert ids[0].startswith("mu1_") and "mu1.0000001_" in ids[-1]


def test_infinite_friction_is_allowed():
    cfg = user_config()
    cfg["sweep"]["mu"] = [0.0, INF]
    assert "muinf_" in list(state_points(validate_config(cfg)))[-1]


@pytest.mark.parametrize(
    ("text", "line"),
    [("sweep:\n  N: 300\n  mu: [0.0, 1\n", 4), ("sweep:\n\tN: 300\n", 2), ("a: b: c\n", 1)],
)
def test_yaml_error_names_file_and_line(tmp_path, text, line):
    path = tmp_path / "campaign.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_config_file(path)
    assert str(err.value).startswith(f"{path}:{line}:"), str(err.value)


# --------------------------------------------------------------------------- bad packing files
def _lines(text: str) -> list[str]:
    return text.splitlines()


def _first_row(lines: list[str], fmt: str) -> int:
    """Index of the first particle row of a good file of format fmt."""
    if fmt == "csv":
        return next(k for k, ln in enumerate(lines) if ln.startswith("id,")) + 1
    if fmt == "xyz":
        return 2
    if fmt == "lammps-data":
        return next(k for k, ln in enumerate(lines) if ln.startswith("Atoms")) + 2
    return next(k for k, ln in enumerate(lines) if ln.startswith("ITEM: ATOMS")) + 1


def _cut_in_row(fmt):
    def edit(text):
        lines = _lines(text)
        return "\n".join(lines[:-1] + [lines[-1][: len(lines[-1]) // 2]]) + "\n"

    return edit


def _short_row(fmt, drop=2):
    sep = "," if fmt == "csv" else " "

    def edit(text):
        lines = _lines(text)
        k = _first_row(lines, fmt) + 5
        lines[k] = sep.join(lines[k].split(sep)[:-drop])
        return "\n".join(lines) + "\n"

    return edit


def _rows_kept(fmt, n):
    def edit(text):
        lines = _lines(text)
        return "\n".join(lines[: _first_row(lines, fmt) + n]) + "\n"

    return edit


def _halve_radii(text):
    out = []
    for ln in _lines(text):
        parts = ln.split(",")
        if len(parts) == 5 and not ln.startswith("id"):
            parts[4] = repr(float(parts[4]) / 2)
        out.append(",".join(parts))
    return "\n".join(out) + "\n"


def _csv_value(row, col, value):
    def edit(text):
        lines = _lines(text)
        k = _first_row(lines, "csv") + row
        parts = lines[k].split(",")
        parts[col] = value
        lines[k] = ",".join(parts)
        return "\n".join(lines) + "\n"

    return edit


def _scale_radius(row, factor):
    """csv: the radius of one row times factor (a mildly polydisperse packing)."""

    def edit(text):
        lines = _lines(text)
        k = _first_row(lines, "csv") + row
        parts = lines[k].split(",")
        parts[4] = repr(float(parts[4]) * factor)
        lines[k] = ",".join(parts)
        return "\n".join(lines) + "\n"

    return edit


def _scale_dump_radius(row, factor):
    def edit(text):
        lines = _lines(text)
        k = _first_row(lines, "lammps-dump") + row
        parts = lines[k].split()
        parts[4] = repr(float(parts[4]) * factor)
        lines[k] = " ".join(parts)
        return "\n".join(lines) + "\n"

    return edit


def _with_diameter(factor):
    """csv: a diameter column beside the radius, factor x radius (2 would agree)."""

    def edit(text):
        out = []
        for ln in _lines(text):
            if ln.startswith("id,"):
                ln += ",diameter"
            elif not ln.startswith("#"):
                ln += "," + repr(factor * float(ln.split(",")[4]))
            out.append(ln)
        return "\n".join(out) + "\n"

    return edit


def _replace(old, new):
    return lambda text: text.replace(old, new, 1)


def _no_count(text):
    return text.replace("# N: 250\n", "")


def _empty_dump(text):
    return _rows_kept("lammps-dump", 0)(text).replace("ATOMS\n250", "ATOMS\n0")


#: (what a user tries, format, edit of a good file of the tiny jammed packing, text the
#: refusal must contain besides the file name).
BAD_PACKING_FILES = [
    ("csv cut inside a row", "csv", _cut_in_row("csv"), "line"),
    ("csv cut at a row boundary (# N: declared)", "csv", _rows_kept("csv", 150), "announces 250"),
    ("csv short row", "csv", _short_row("csv"), "line"),
    ("csv non-numeric value", "csv", _csv_value(3, 2, "abc"), "line"),
    ("csv NaN position", "csv", _csv_value(3, 2, "nan"), "non-finite"),
    ("csv negative radius", "csv", _csv_value(3, 4, "-1e-5"), "non-positive radius"),
    ("csv duplicate id", "csv", _csv_value(3, 0, "1"), "duplicate"),
    ("csv particle outside the box", "csv", _csv_value(3, 1, "1.0"), "outside the box"),
    ("csv without box_hi", "csv", _replace("# box_hi", "# box_top"), "box_hi"),
    ("csv without a z column", "csv", _replace("id,x,y,z", "id,x,y,w"), "missing column"),
    ("csv with no rows", "csv", _rows_kept("csv", 0), "no particles"),
    ("csv radii halved", "csv", _halve_radii, "volume fraction"),
    ("csv of 3 particles", "csv", lambda t: _rows_kept("csv", 3)(_no_count(t)), "3 particles"),
    ("empty csv", "csv", lambda t: "", "box_lo"),
    ("xyz with 0 particles", "xyz", lambda t: "0\n" + _lines(t)[1] + "\n", "no particles"),
    ("xyz count above rows", "xyz", _replace("250\n", "251\n"), "announces 251"),
    ("xyz cut inside a row", "xyz", _cut_in_row("xyz"), "line"),
    ("xyz tilted cell", "xyz", lambda t: t.replace(' 0 0 0 ', ' 1e-6 0 0 ', 1), "orthorhombic"),
    ("lammps-data with 0 atoms", "lammps-data", _replace("250 atoms", "0 atoms"), "no particles"),
    ("data count above rows", "lammps-data", _replace("250 atoms", "260 atoms"), "260 atoms"),
    ("lammps-data short row", "lammps-data", _short_row("lammps-data", drop=6), "line"),
    ("lammps-dump cut inside a row", "lammps-dump", _cut_in_row("lammps-dump"), "line"),
    ("lammps-dump short row", "lammps-dump", _short_row("lammps-dump"), "line"),
    ("dump cut at a row boundary", "lammps-dump", _rows_kept("lammps-dump", 200), "announces 250"),
    ("dump without box", "lammps-dump", _replace("ITEM: BOX BOUNDS pp pp pp", "ITEM: BOX"), "BOX"),
    ("lammps-dump without radius", "lammps-dump", _replace("radius", "mass"), "radius"),
    ("dump with 0 atoms", "lammps-dump", _empty_dump, "no particles"),
    ("not a dump at all", "lammps-dump", lambda t: "hello\n", "not a LAMMPS text dump"),
    ("dump with walls (ff ff ff)", "lammps-dump", _replace("pp pp pp", "ff ff ff"),
     "BOX BOUNDS ff ff ff: the box is not periodic"),
    ("dump with one wall (pp pp fm)", "lammps-dump", _replace("pp pp pp", "pp pp fm"),
     "not periodic"),
    ("xyz with walls (pbc F)", "xyz", _replace("Origin=", 'pbc="T T F" Origin='),
     'pbc="T T F" is not periodic'),
    ("csv gzipped", "csv", lambda t: gzip.compress(t.encode()), "gzip-compressed"),
    ("dump gzipped", "lammps-dump", lambda t: gzip.compress(t.encode()), "gzip-compressed"),
    ("xz-compressed xyz", "xyz", lambda t: lzma.compress(t.encode()), "xz-compressed"),
    ("binary garbage", "csv", lambda t: bytes(range(256)) * 4, "is not UTF-8 text"),
    ("Latin-1 bytes in a data file", "lammps-data",
     lambda t: t.replace("atoms", "atoms # \xe9", 1).encode("latin-1"), "is not UTF-8 text"),
    ("csv polydisperse (1%)", "csv", _scale_radius(7, 1.01), "polydisperse: diameters from"),
    ("dump polydisperse (0.1%)", "lammps-dump", _scale_dump_radius(3, 0.999), "spread"),
    ("csv radius and diameter disagree", "csv", _with_diameter(2.2),
     "radius and diameter columns disagree"),
]  # fmt: skip


def good_files(tmp_path):
    """The committed tiny jammed packing (N = 250) written in every format."""
    from analysis.external import write_packing_dump
    from analysis.io import read_packing

    pk = read_packing(ROOT / "tests" / "data" / "packing_tiny")
    writers = {
        "csv": lambda p, path: write_csv(p, path, count=True),
        "xyz": write_xyz,
        "lammps-data": write_data,
        "lammps-dump": write_packing_dump,
    }
    out = {}
    for fmt, write in writers.items():
        path = tmp_path / f"good.{fmt}"
        write(pk, path)
        out[fmt] = path.read_text()
    return out


def test_good_files_are_imported(tmp_path):
    from analysis.steps.import_packing import import_packing

    for fmt, text in good_files(tmp_path).items():
        src = tmp_path / f"in.{fmt}"
        src.write_text(text)
        out = tmp_path / fmt
        entry = {"name": "x", "path": str(src), "format": fmt, "gap_tol": 1e-3}
        entry = validate_config({"external_packings": [entry]})["external_packings"][0]
        import_packing(src, out / "final.dump", out / "contacts.dump", out / "summary.json",
                       entry=entry)  # fmt: skip
        assert (out / "summary.json").is_file()


@pytest.mark.parametrize("fmt", ["csv", "xyz", "lammps-data", "lammps-dump"])
def test_a_utf8_bom_is_read(tmp_path, fmt):
    from analysis.external import read_external

    src = tmp_path / f"bom.{fmt}"
    src.write_bytes(b"\xef\xbb\xbf" + good_files(tmp_path)[fmt].encode())
    assert read_external(src, fmt, overlap_tol=0.01).N == 250


def test_agreeing_radius_and_diameter_columns_are_read(tmp_path):
    from analysis.external import read_external

    src = tmp_path / "both.csv"
    src.write_text(_with_diameter(2.0)(good_files(tmp_path)["csv"]))
    assert read_external(src, "csv", overlap_tol=0.01).N == 250


def test_a_folder_as_the_packing_path_is_refused_naming_it(tmp_path):
    from analysis.external import ExternalPackingError, read_external

    folder = tmp_path / "packings"
    folder.mkdir()
    for fmt in ("csv", "lammps-dump"):
        with pytest.raises(ExternalPackingError, match=f"^{folder}: is a folder"):
            read_external(folder, fmt, overlap_tol=0.01)


@pytest.mark.parametrize(
    ("what", "fmt", "edit", "needle"), BAD_PACKING_FILES, ids=[b[0] for b in BAD_PACKING_FILES]
)
def test_bad_packing_file_is_refused_naming_the_file(tmp_path, what, fmt, edit, needle):
    from analysis.external import ExternalPackingError
    from analysis.steps.import_packing import import_packing

    src = tmp_path / f"bad {fmt}.{fmt.split('-')[-1]}"  # a space in the name, too
    bad = edit(good_files(tmp_path)[fmt])
    src.write_bytes(bad) if isinstance(bad, bytes) else src.write_text(bad)
    entry = {"name": "x", "path": str(src), "format": fmt, "gap_tol": 1e-3}
    entry = validate_config({"external_packings": [entry]})["external_packings"][0]
    out = tmp_path / "out"
    with pytest.raises(ExternalPackingError) as err:
        import_packing(src, out / "final.dump", out / "contacts.dump", out / "summary.json",
                       entry=entry)  # fmt: skip
    msg = str(err.value)
    assert msg.startswith(str(src)) and needle in msg, msg
    assert not out.exists()


# --------------------------------------------------------------------------- corrupt outputs
@pytest.mark.parametrize(
    "damage",
    [
        lambda b: b[: len(b) // 2],  # truncated (disk full, copy cut)
        lambda b: b[:-40],  # cut inside the last row
        lambda b: b.replace(b"e-05", b"e-06", 1),  # one number edited, same length
        lambda b: b"",  # emptied
    ],
    ids=["truncated", "cut-in-row", "edited", "empty"],
)
@pytest.mark.parametrize("name", ["final.dump", "contacts.dump"])
def test_corrupt_packing_file_names_file_and_recovery(tmp_path, damage, name):
    from analysis.io import CorruptPackingError, read_packing, read_packing_files
    from analysis.steps.characterise import characterise
    from analysis.steps.import_packing import import_packing

    src = tmp_path / "good.csv"
    src.write_text(good_files(tmp_path)["csv"])
    folder = tmp_path / "packing" / "ext_x"
    entry = {"name": "x", "path": str(src), "format": "csv", "gap_tol": 1e-3}
    entry = validate_config({"external_packings": [entry]})["external_packings"][0]
    files = (folder / "final.dump", folder / "contacts.dump", folder / "summary.json")
    import_packing(src, *files, entry=entry)
    read_packing(folder)  # intact
    path = folder / name
    path.write_bytes(damage(path.read_bytes()))
    for read in (
        lambda: read_packing(folder),
        lambda: read_packing_files(files[0], files[1]),
        lambda: characterise(*files, tmp_path / "c.json", {"force_tol": 1e-6, "gap_tol": 1e-3,
                                                           "min_contacts": 2}),
    ):  # fmt: skip
        with pytest.raises(CorruptPackingError) as err:
            read()
        msg = str(err.value)
        assert msg.startswith(str(path)) and "checksum" in msg
        assert f"delete the folder {folder}" in msg and "run the workflow again" in msg


def test_a_bad_input_file_fails_its_step_with_the_message_and_no_traceback(tmp_path):
    """redirect_log: a user error (file or key named) exits 1 with its message alone."""
    log = tmp_path / "step.log"
    code = (
        "from analysis.steps import redirect_log\n"
        "from analysis.external import ExternalPackingError\n"
        f"with redirect_log({str(log)!r}):\n"
        "    raise ExternalPackingError('data/p.csv, line 7: 3 values, expected 4')\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 1
    assert proc.stderr.strip() == "ExternalPackingError: data/p.csv, line 7: 3 values, expected 4"
    assert "Traceback" not in proc.stderr + log.read_text()
    assert "data/p.csv, line 7" in log.read_text()


# --------------------------------------------------------------------------- checkpoints
def _slots(work: Path) -> list[tuple[int, Path]]:
    """(K, restart file) of the complete checkpoints of a work folder, newest first."""
    from analysis.steps.packing import CHECKPOINT_SLOTS, _complete_k

    out = []
    for slot in CHECKPOINT_SLOTS:
        state = work / f"{slot}.state"
        if state.is_file() and (work / f"{slot}.restart").is_file():
            k = _complete_k(state)
            if k is not None:
                out.append((k, work / f"{slot}.restart"))
    return sorted(out, reverse=True)


def test_newest_checkpoint_verifies_and_falls_back(tmp_path):
    from analysis.steps.packing import newest_checkpoint

    work = tmp_path
    for k, slot in ((4, "ckpt0"), (5, "ckpt1")):
        (work / f"{slot}.restart").write_bytes(os.urandom(4096))
        (work / f"{slot}.state").write_text(f"variable nck equal {k}\n# complete checkpoint {k}\n")
    assert newest_checkpoint(work) == (5, "ckpt1.restart", "ckpt1.state")  # recorded now
    assert newest_checkpoint(work)[0] == 5  # verified
    restart = work / "ckpt1.restart"
    restart.write_bytes(restart.read_bytes()[:1000])  # cut by a crash or a full disk
    assert newest_checkpoint(work) == (4, "ckpt0.restart", "ckpt0.state")
    assert (work / "ckpt1.restart.bad").is_file() and not restart.exists()
    (work / "ckpt0.restart").write_bytes(b"")
    assert newest_checkpoint(work) is None  # nothing intact: start from the gas


def test_a_cut_newest_restart_file_falls_back_to_the_previous_checkpoint(
    tmp_path, reference, caplog
):
    """kill -9, then the newest complete restart file is cut (as by a crash before the page
    cache reached the disk): the resume uses the previous checkpoint, same packing."""
    ref_out, ref = reference
    out, work = tmp_path / "out", tmp_path / "work"
    interrupt_at(out, work, "RELAX 3", 1, signal.SIGKILL)
    (k_new, newest), (k_old, _) = _slots(work)
    assert k_new == k_old + 1
    newest.write_bytes(newest.read_bytes()[: newest.stat().st_size // 2])
    with caplog.at_level("WARNING"):
        summary = packing(out, work, SP_ID, PARAMS, CFG["lammps"])
    assert f"checkpoint {k_new}" in caplog.text and "falling back" in caplog.text
    assert summary["attempt_log"][-1]["resumed_from_checkpoint"] == k_old
    assert_same_packing(out, ref_out, summary, ref)


def test_kill_while_lammps_writes_a_checkpoint_resumes_the_same_packing(tmp_path, reference):
    ref_out, ref = reference
    out, work = tmp_path / "out", tmp_path / "work"
    interrupt_at(out, work, "# writing checkpoint 3", 1, signal.SIGKILL)
    summary = packing(out, work, SP_ID, PARAMS, CFG["lammps"])
    assert summary["resumed"] is True
    assert_same_packing(out, ref_out, summary, ref)


# --------------------------------------------------------------------------- signals
@pytest.mark.parametrize(
    ("status", "text"),
    [
        (-9, "killed by signal 9 (SIGKILL)"),  # subprocess: killed by a signal
        (137, "killed by signal 9 (SIGKILL)"),  # a shell, mpiexec, the guard: 128 + N
        (247, "killed by signal 9 (SIGKILL)"),  # the lmp console script: 256 - N
        (143, "killed by signal 15 (SIGTERM)"),
        (241, "killed by signal 15 (SIGTERM)"),
        (1, "exited with status 1"),
        (7, "exited with status 7"),
    ],
)
def test_exit_status_names_the_signal(status, text):
    from analysis.steps.packing import exit_text

    assert exit_text(status) == text


def test_lammps_killed_by_a_signal_is_reported_as_killed_by_that_signal(tmp_path):
    """kill -9 of the LAMMPS binary alone (the OOM killer, a user): the step fails with
    'killed by signal 9 (SIGKILL)', not the wrapper's 'status 247'."""
    proc = start(tmp_path / "out", tmp_path / "work")
    text = []
    for line in proc.stdout:
        text.append(line)
        if line.startswith("COMPRESS 0"):
            break
    kids = children(proc.pid)
    leaves = [k for k in kids if not children(k)]  # the LAMMPS binary
    assert leaves
    for pid in leaves:
        os.kill(pid, signal.SIGKILL)
    text += proc.stdout.read()
    proc.stdout.close()
    proc.wait(timeout=60)
    out = "".join(text)
    assert proc.returncode != 0
    assert f"state point {SP_ID}: LAMMPS killed by signal 9 (SIGKILL)" in out, out[-2000:]
    assert "status 247" not in out


# --------------------------------------------------------------------------- outputs that last
WF_SP = "mu1_Gamma0.0001_phii0.4_N150_seed3"


def _smk(folder: Path, *args, target: str = "results/tables/packings.csv") -> str:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "1", "--snakefile", str(ROOT / "Snakefile"),
         "--directory", str(folder), *args, target],
        capture_output=True, text=True, env=env,
    )  # fmt: skip
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-4000:]
    return out


def planned(out: str) -> dict[str, int]:
    """{rule: count} of a dry run's job table (empty when there is nothing to do)."""
    if "Nothing to be done" in out:
        return {}
    lines = out[out.index("Job stats:") :].splitlines()[3:]
    jobs = {}
    for line in lines:
        words = line.split()
        if len(words) != 2 or words[0] == "total":
            break
        jobs[words[0]] = int(words[1])
    return jobs


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    """A finished one-packing campaign up to packings.csv (packing, characterise,
    fluctuations, homogeneity, packings_table), with its .snakemake/ metadata."""
    folder = tmp_path_factory.mktemp("campaign")
    cfg = user_config()
    cfg["sweep"].update({"N": 150, "mu": [1.0], "Gamma": [1e-4], "phi_i": [0.4], "seeds": [3]})
    cfg["protocol"] = {"checkpoint_every": 2000}
    (folder / "config.yaml").write_text(yaml.safe_dump(cfg))
    _smk(folder)
    _smk(folder, target=FLUCTUATION_TABLE)
    assert planned(_smk(folder, "-n")) == {}
    return folder


#: A table rule's output over the per-packing files of every state point.
FLUCTUATION_TABLE = "results/tables/fluctuations.csv"


def _copy(campaign: Path, tmp_path: Path) -> Path:
    import shutil

    dest = tmp_path / "c"
    shutil.copytree(campaign, dest, symlinks=True)  # dates kept (copy2)
    return dest


def _cut_keeping_date(path: Path) -> None:
    st = path.stat()
    path.write_bytes(path.read_bytes()[: st.st_size // 2])
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))


ANALYSIS = {"fluctuations": 1, "homogeneity": 1, "packings_table": 1}
#: A remade packing: its characterisation, its jamming point and the analysis after it.
REMADE_PACKING = {"packing": 1, "characterise": 1, "jamming_point": 1, **ANALYSIS}


@pytest.mark.parametrize(
    ("damage", "file", "jobs"),
    [
        ("delete", f"characterise/{WF_SP}/characterise.json", {"characterise": 1, **ANALYSIS}),
        ("delete", f"packing/{WF_SP}/contacts.dump",
         REMADE_PACKING),
        ("delete", f"packing/{WF_SP}/thermo.csv", REMADE_PACKING),
        ("cut", f"packing/{WF_SP}/summary.json", REMADE_PACKING),
        ("cut", f"packing/{WF_SP}/thermo.csv", REMADE_PACKING),
        ("cut", f"characterise/{WF_SP}/characterise.json", {"characterise": 1, **ANALYSIS}),
        ("cut", f"fluctuations/{WF_SP}/density.json",
         {"fluctuations": 1, "homogeneity": 1, "packings_table": 1}),
        ("cut", "tables/packings.csv", {"packings_table": 1}),
    ],
    ids=["deleted-characterise", "deleted-contacts", "deleted-thermo", "cut-summary", "cut-thermo",
         "cut-characterise", "cut-density", "cut-packings-table"],
)  # fmt: skip
def test_a_damaged_output_is_remade_with_only_what_depends_on_it(
    campaign, tmp_path, damage, file, jobs
):
    folder = _copy(campaign, tmp_path)
    path = folder / "results" / file
    _cut_keeping_date(path) if damage == "cut" else path.unlink()
    out = _smk(folder, "-n")
    assert f"checksum check: results/{file}:" in out
    assert planned(out) == jobs, out[-3000:]
    if damage == "cut":
        assert path.with_name(path.name + ".corrupt").is_file() and not path.exists()


@pytest.mark.parametrize("damage", ["delete", "cut"])
def test_a_damaged_file_only_a_table_rule_reads_is_remade_with_the_table(
    campaign, tmp_path, damage
):
    """fluctuations/{sp}/clusters.csv is read only by rule fluctuation_tables: its damage
    remakes it (rule fluctuations) and the table, nothing else."""
    folder = _copy(campaign, tmp_path)
    assert planned(_smk(folder, "-n", target=FLUCTUATION_TABLE)) == {}
    file = f"fluctuations/{WF_SP}/clusters.csv"
    path = folder / "results" / file
    _cut_keeping_date(path) if damage == "cut" else path.unlink()
    out = _smk(folder, "-n", target=FLUCTUATION_TABLE)
    assert f"checksum check: results/{file}:" in out
    assert planned(out) == {"fluctuations": 1, "fluctuation_tables": 1}, out[-3000:]


def test_a_deleted_characterisation_is_remade_whole_and_then_nothing_is_left(campaign, tmp_path):
    folder = _copy(campaign, tmp_path)
    path = folder / "results" / "characterise" / WF_SP / "characterise.json"
    before = read_json_file(path)
    path.unlink()
    _smk(folder)
    # compared as JSON text: NaN (e.g. Z_rattler4 of a packing emptied by the < 4 rule) is
    # not equal to itself as a float
    assert json.dumps(read_json_file(path), sort_keys=True) == json.dumps(before, sort_keys=True)
    assert planned(_smk(folder, "-n")) == {}


def read_json_file(path: Path) -> dict:
    from analysis.io import read_json

    rec = read_json(path)
    rec.pop("versions", None)
    return rec
