"""The packing step: dump reading, summary, failures, resume (tiny real LAMMPS runs)."""

import copy
import json
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from analysis.campaign import gas_id, gas_params, packing_params, state_points, validate_config
from analysis.io import STAMP_EPOCH, DumpFormatError, read_lammps_dump, read_packing, read_summary
from analysis.packing import characterise, net_normal_force
from analysis.steps.characterise import characterise as characterise_step
from analysis.steps.characterise import characterise_criteria
from analysis.steps.packing import (
    DECK,
    GAS_DECK,
    PackingFailed,
    deck_sha256,
    deck_stamp,
    gas,
    gas_stamp,
    lammps_command,
    newest_checkpoint,
    packing,
    packings_table,
    params_stamp,
    read_progress,
)

ROOT = Path(__file__).resolve().parents[2]
TINY = ROOT / "tests" / "data" / "packing_tiny"


def tiny_config(**sweep):
    with open(ROOT / "config.yaml") as fh:
        cfg = yaml.safe_load(fh)
    cfg["sweep"].update(
        {"N": 200, "mu": [0.0], "Gamma": [1e-4], "phi_i": [0.4], "seeds": [3], **sweep}
    )
    return validate_config(cfg)


def regenerate_tiny():  # pragma: no cover - documentation of tests/data/packing_tiny
    cfg = tiny_config(N=250, mu=[0.5], seeds=[7])
    ((sp_id, sp),) = state_points(cfg).items()
    packing(TINY, "/tmp/work_tiny", sp_id, packing_params(cfg, sp), cfg["lammps"])


def test_read_tiny_packing():
    pk = read_packing(TINY)
    summary = read_summary(TINY)
    assert pk.N == summary["N"] == 250
    assert np.all(np.diff(pk.ids) > 0)
    assert len(pk.contacts) == summary["n_contacts"] or summary["n_contacts"] <= len(pk.contacts)
    assert np.all(pk.contacts[:, 0] < pk.contacts[:, 1])
    assert len(np.unique(pk.contacts, axis=0)) == len(pk.contacts)
    # LAMMPS' overlapping pairs are exactly the geometric pairs with negative gap
    from analysis.packing import geometric_contacts

    pairs, gap = geometric_contacts(pk, gap_tol=0.0)
    overl = {tuple(p) for p, g in zip(pairs, gap, strict=True) if g < 0}
    assert overl == {tuple(p) for p in pk.contacts}
    # forces: all normal forces positive; Coulomb condition |f_t| <= mu f_n
    assert np.all(pk.normal_force > 0)
    assert np.all(pk.tangential_force <= 0.5 * pk.normal_force * (1 + 1e-9))
    jam = validate_config({})["jamming"]
    again = characterise(pk, force_tol=jam["force_tol"], gap_tol=jam["gap_tol"], min_contacts=2)
    assert again["phi"] == pytest.approx(summary["phi"], rel=1e-12)
    assert again["Z"] == pytest.approx(summary["Z"], rel=1e-12)


def test_dump_reader_errors(tmp_path):
    bad = tmp_path / "final.dump"
    bad.write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp pp pp\n"
        "0 1\n0 1\n0 1\nITEM: ATOMS id x y z radius\n1 0 0 0 0.1\n"
    )
    with pytest.raises(DumpFormatError, match="announces 3 rows, found 1"):
        read_lammps_dump(bad)
    with pytest.raises(FileNotFoundError, match="nothing.dump"):
        read_lammps_dump(tmp_path / "nothing.dump")
    (tmp_path / "x.dump").write_text("hello\n")
    with pytest.raises(DumpFormatError, match="not a LAMMPS text dump"):
        read_lammps_dump(tmp_path / "x.dump")


def test_lammps_command_mpi_and_omp():
    lmp = {"executable": "lmp", "mpiexec": "mpiexec", "mpi_ranks": 4, "omp_threads": 2}
    cmd = lammps_command({"N": 10, "mu": 0.5}, lmp, Path("jam.in"), {"outdir": "o"})
    assert Path(cmd[0]).name == "mpiexec" and cmd[1:3] == ["-n", "4"]
    assert Path(cmd[3]).name == "lmp" and cmd[4:8] == ["-sf", "omp", "-pk", "omp"]
    assert cmd[cmd.index("N") - 1] == "-var" and cmd[cmd.index("N") + 1] == "10"
    assert cmd[cmd.index("mu") + 1] == "0.5"


FAKE_LMP = textwrap.dedent("""\
    import sys
    log = sys.argv[sys.argv.index("-log") + 1]
    with open(log, "w") as fh:
        fh.write("LAMMPS (fake)\\nNOT JAMMED: step budget 1000 exhausted while compressing\\n")
    sys.exit(3)
""")


def test_failed_state_point_is_named_and_leaves_no_output(tmp_path):
    fake = tmp_path / "fake_lmp.py"
    fake.write_text(FAKE_LMP)
    cfg = tiny_config()
    cfg["lammps"]["executable"] = f"{sys.executable} {fake}"
    ((sp_id, sp),) = state_points(cfg).items()
    out = tmp_path / "out"
    with pytest.raises(PackingFailed) as err:
        packing(out, tmp_path / "work", sp_id, packing_params(cfg, sp), cfg["lammps"])
    msg = str(err.value)
    assert sp_id in msg and "step budget" in msg
    assert not out.exists()


def test_lost_atoms_names_the_timestep_keys(tmp_path):
    """LAMMPS' own "Lost atoms" error: the message names the state point, the timestep it
    ran at and the config keys that change it."""
    fake = tmp_path / "fake_lmp.py"
    fake.write_text(
        FAKE_LMP.replace("NOT JAMMED: step budget 1000 exhausted while compressing",
                         "ERROR: Lost atoms: original 200 current 35").replace("exit(3)", "exit(1)")
    )  # fmt: skip
    cfg = tiny_config()
    cfg["lammps"]["executable"] = f"{sys.executable} {fake}"
    ((sp_id, sp),) = state_points(cfg).items()
    params = packing_params(cfg, sp)
    with pytest.raises(PackingFailed) as err:
        packing(tmp_path / "out", tmp_path / "work", sp_id, params, cfg["lammps"])
    msg = str(err.value)
    assert sp_id in msg and "Lost atoms: original 200 current 35" in msg
    assert f"dt = {params['deck']['dt_t0']} t0" in msg and "protocol.timestep_by_Gamma" in msg


def test_step_budget_failure_with_real_lammps(tmp_path):
    cfg = tiny_config()
    cfg["jamming"]["max_steps"] = 1000  # far too few to jam from phi_i = 0.4
    ((sp_id, sp),) = state_points(cfg).items()
    with pytest.raises(PackingFailed, match="step budget"):
        packing(tmp_path / "out", tmp_path / "work", sp_id, packing_params(cfg, sp), cfg["lammps"])
    assert not (tmp_path / "out" / "summary.json").exists()


def characterised(out, cfg, sp_id) -> dict:
    """The record of rule characterise for the packing in out (written beside out)."""
    out = Path(out)
    files = (out / "final.dump", out / "contacts.dump", out / "summary.json")
    return characterise_step(
        *files, out.parent / "characterise.json", characterise_criteria(cfg, sp_id)
    )


@pytest.fixture(scope="module")
def frictionless_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("run")
    cfg = tiny_config()
    ((sp_id, sp),) = state_points(cfg).items()
    packing(tmp / "out", tmp / "work", sp_id, packing_params(cfg, sp), cfg["lammps"])
    return tmp, cfg, sp_id, sp, characterised(tmp / "out", cfg, sp_id)


def test_frictionless_tiny_packing_is_jammed(frictionless_run):
    tmp, cfg, sp_id, sp, s = frictionless_run
    assert s["id"] == sp_id
    assert 0.62 < s["phi"] < 0.66  # RCP within finite-size scatter at N = 200
    assert 5.7 < s["Z"] < 6.3  # isostatic frictionless
    assert cfg["jamming"]["p_min"] <= s["pstar"] <= cfg["jamming"]["p_max"]
    assert s["kinetic_energy_star"] < cfg["jamming"]["ke_tol"] * s["pstar"]
    # in force balance: the deck's <|F_i|> is the contacts' (mu = 0: normal forces only)
    pk = read_packing(tmp / "out")
    mean_f = np.linalg.norm(net_normal_force(pk), axis=1).mean()
    G = cfg["material"]["shear_modulus"]
    assert s["net_force_star"] == pytest.approx(mean_f / (G * pk.mean_diameter**2), rel=0.05)
    assert s["net_force_star"] < cfg["jamming"]["f_tol"] * s["pstar"]
    assert s["mean_overlap"] < 1e-3
    assert s["lammps"]["version"].startswith("22 Jul 2025")
    assert s["params"]["deck"]["G"] == cfg["material"]["shear_modulus"]
    files = sorted(p.name for p in (tmp / "out").iterdir() if p.suffix != ".sha256")
    assert files == ["contacts.dump", "final.dump", "final.restart", "summary.json", "thermo.csv"]
    # every output has its checksum sidecar (analysis.io)
    assert all((tmp / "out" / f"{name}.sha256").is_file() for name in files)
    assert not (tmp / "work").exists()  # checkpoints removed after success
    thermo = pd.read_csv(tmp / "out" / "thermo.csv")
    assert list(thermo.columns) == ["step", "time", "phi", "pstar", "estar"]
    assert thermo["step"].is_monotonic_increasing
    assert thermo["phi"].iloc[0] == pytest.approx(0.4)
    assert thermo["phi"].iloc[-1] == pytest.approx(s["phi"], rel=1e-6)


def test_summary_names_the_deck_of_the_stamp(frictionless_run):
    tmp, cfg, sp_id, sp, s = frictionless_run
    digest = deck_sha256(DECK)
    assert s["lammps"]["deck_sha256"] == digest
    assert deck_stamp(tmp / "results", DECK).read_text().split()[0] == digest


def test_deck_stamp_follows_the_text_of_the_deck_and_its_includes(tmp_path):
    """Rewritten only when a file's text changes; dated 1970 unless a packing of the
    results_dir was made with another deck, then now."""
    deck_dir, results = tmp_path / "decks", tmp_path / "results"
    deck_dir.mkdir()
    (deck_dir / "jam.in").write_text("run 0\n")
    (deck_dir / "gas_agitate.in").write_text("fix agitate all langevin 1 1 1 1\n")
    (deck_dir / "gas_fluid.in").write_text("velocity all create 1 1\n")
    deck = deck_dir / "jam.in"
    stamp = deck_stamp(results, deck)
    first = deck_sha256(deck)
    assert stamp == results / "deck" / "deck.sha256"
    # the packing's deck is jam.in and the include it reads; the gas files are the gas's
    assert stamp.read_text() == f"{first}  jam.in gas_agitate.in\n"
    assert stamp.stat().st_mtime == STAMP_EPOCH  # no packing yet
    # a fresh clone: same text, new dates -> the stamp is left alone
    os.utime(deck_dir / "jam.in")
    os.utime(deck_dir / "gas_agitate.in")
    deck_stamp(results, deck)
    assert stamp.stat().st_mtime == STAMP_EPOCH
    # a packing made with this deck, then an edit of a gas file: not the packing's deck
    made = results / "packing" / "mu0_Gamma1e-05_phii0.4_N10_seed1"
    made.mkdir(parents=True)
    (made / "summary.json").write_text(json.dumps({"lammps": {"deck_sha256": first}}))
    (deck_dir / "gas_fluid.in").write_text("velocity all create 3 1\n")
    deck_stamp(results, deck)
    assert stamp.read_text().split()[0] == first and stamp.stat().st_mtime == STAMP_EPOCH
    # an edit of its include: the packing is out of date
    (deck_dir / "gas_agitate.in").write_text("fix agitate all langevin 2 2 1 1\n")
    before = time.time()
    deck_stamp(results, deck)
    assert stamp.read_text().split()[0] == deck_sha256(deck) != first
    assert stamp.stat().st_mtime >= before - 1
    # the edit undone: every packing is again up to date with the deck
    (deck_dir / "gas_agitate.in").write_text("fix agitate all langevin 1 1 1 1\n")
    deck_stamp(results, deck)
    assert stamp.read_text().split()[0] == first and stamp.stat().st_mtime == STAMP_EPOCH


def test_params_stamp_is_dated_now_only_when_a_made_packing_has_other_params(tmp_path):
    """Rewritten only when the params change; dated now only if the packing exists and its
    summary.json records other params than the deck will get (deck index defaults filled in,
    so a -var that is no longer passed where it sat at its default is no change)."""
    cfg = tiny_config(mu=[float("inf")])
    ((sp_id, sp),) = state_points(cfg).items()
    params = packing_params(cfg, sp)
    results = tmp_path / "results"
    stamp = params_stamp(results, sp_id, params)
    assert stamp == results / "campaign" / "params" / f"{sp_id}.json"
    assert json.loads(stamp.read_text())["state_point"]["mu"] == "inf"
    assert stamp.stat().st_mtime == STAMP_EPOCH  # no packing yet
    # a packing made with these params (as summary.json writes them: inf as "inf"), and the
    # stamp lost (a results_dir from before the stamp): written dated 1970
    made = results / "packing" / sp_id
    made.mkdir(parents=True)
    recorded = copy.deepcopy(params)
    recorded["state_point"]["mu"] = "inf"
    recorded["deck"]["fluid_compress_time"] = 10  # not passed at phi_i = 0.4: the deck's index
    (made / "summary.json").write_text(json.dumps({"params": recorded}))
    stamp.unlink()
    params_stamp(results, sp_id, params)
    assert stamp.stat().st_mtime == STAMP_EPOCH
    # a fresh clone: same params -> left alone
    params_stamp(results, sp_id, params)
    assert stamp.stat().st_mtime == STAMP_EPOCH
    # an edited material key: the packing is out of date
    other = copy.deepcopy(cfg)
    other["material"]["restitution"] = 0.9
    before = time.time()
    params_stamp(results, sp_id, packing_params(other, sp))
    assert json.loads(stamp.read_text())["deck"]["e_rest"] == 0.9
    assert stamp.stat().st_mtime >= before - 1
    # undone before the packing was remade: up to date again
    params_stamp(results, sp_id, params)
    assert stamp.stat().st_mtime == STAMP_EPOCH
    # a -var at another value than the deck's default where it was not passed: out of date
    recorded["deck"]["fluid_compress_time"] = 5
    (made / "summary.json").write_text(json.dumps({"params": recorded}))
    stamp.unlink()
    params_stamp(results, sp_id, params)
    assert stamp.stat().st_mtime >= before - 1


def test_same_seed_same_packing(frictionless_run, tmp_path):
    tmp, cfg, sp_id, sp, s = frictionless_run
    packing(tmp_path / "out", tmp_path / "work", sp_id, packing_params(cfg, sp), cfg["lammps"])
    again = characterised(tmp_path / "out", cfg, sp_id)
    assert again["phi"] == s["phi"] and again["Z"] == s["Z"] and again["md_steps"] == s["md_steps"]
    a = (tmp / "out" / "final.dump").read_text()
    b = (tmp_path / "out" / "final.dump").read_text()
    assert a == b


def test_interrupted_run_resumes_from_checkpoint(tmp_path):
    cfg = tiny_config(mu=[float("inf")], Gamma=[1e-5])
    cfg["protocol"]["checkpoint_every"] = 2000
    ((sp_id, sp),) = state_points(cfg).items()
    params = packing_params(cfg, sp)
    work, out = tmp_path / "work", tmp_path / "out"
    code = (
        "import json, sys; from analysis.steps.packing import packing; "
        f"packing({str(out)!r}, {str(work)!r}, {sp_id!r}, json.loads(sys.argv[1]), "
        "json.loads(sys.argv[2]))"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code, json.dumps(params), json.dumps(cfg["lammps"])],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    deadline = time.time() + 60
    while time.time() < deadline and (newest_checkpoint(work) or (0,))[0] < 3:
        time.sleep(0.05)
    assert newest_checkpoint(work)[0] >= 3, "no checkpoint written"
    os.killpg(proc.pid, 9)
    proc.wait()
    assert not (out / "summary.json").exists()
    s = packing(out, work, sp_id, params, cfg["lammps"])
    assert s["resumed"] is True and s["attempts"] == 2
    s = characterised(out, cfg, sp_id)
    assert 0.52 < s["phi"] < 0.62 and 3.8 < s["Z"] < 4.8


def test_changed_parameters_do_not_resume(tmp_path):
    cfg = tiny_config()
    ((sp_id, sp),) = state_points(cfg).items()
    work = tmp_path / "work"
    work.mkdir()
    (work / "params.json").write_text(json.dumps({"params": "old"}))
    (work / "ckpt0.restart").write_text("stale")
    (work / "ckpt0.state").write_text("variable stage string compress\n# complete checkpoint 5\n")
    assert newest_checkpoint(work) == (5, "ckpt0.restart", "ckpt0.state")
    s = packing(tmp_path / "out", work, sp_id, packing_params(cfg, sp), cfg["lammps"])
    assert s["resumed"] is False and s["attempts"] == 1


def test_incomplete_checkpoint_slot_is_not_used(tmp_path):
    """A kill while a checkpoint is written leaves its slot incomplete: the other is used."""
    (tmp_path / "ckpt0.restart").write_text("x")
    (tmp_path / "ckpt0.state").write_text("variable nck equal 4\n# complete checkpoint 4\n")
    (tmp_path / "ckpt1.restart").write_text("half")
    (tmp_path / "ckpt1.state").write_text("# writing checkpoint 5\n")
    assert newest_checkpoint(tmp_path) == (4, "ckpt0.restart", "ckpt0.state")
    (tmp_path / "ckpt1.state").write_text("variable nck equal 5\n# complete checkpoint 5\n")
    assert newest_checkpoint(tmp_path) == (5, "ckpt1.restart", "ckpt1.state")


def test_packings_table(tmp_path):
    record = tmp_path / "characterise.json"
    cfg = tiny_config(N=250, mu=[0.5], seeds=[7])
    ((sp_id, _),) = state_points(cfg).items()
    files = (TINY / "final.dump", TINY / "contacts.dump", TINY / "summary.json")
    s = characterise_step(*files, record, characterise_criteria(cfg, sp_id))
    assert s["Z"] == pytest.approx(read_summary(TINY)["Z"], rel=1e-12)
    packings_table([record], tmp_path / "packings.csv")
    df = pd.read_csv(tmp_path / "packings.csv")
    for col in [
        "mu",
        "Gamma",
        "phi_i",
        "N",
        "seed",
        "phi",
        "Z",
        "z",
        "pressure",
        "rattler_fraction",
    ]:
        assert col in df.columns
    assert df.loc[0, "N"] == 250
    assert df.loc[0, "pressure"] == pytest.approx(read_summary(TINY)["pstar"] * 2.9e10)
    assert (tmp_path / "packings.csv.provenance.json").is_file()
    # With a homogeneity record made before plateau_err existed: NaN there, the rest kept.
    hom = tmp_path / "homogeneity.json"
    old_record = {"sp": sp_id, "S_kmin": 0.01, "S_kmin_err": 0.001, "Q6": 0.02, "plateau": 1.1,
                  "gas": "fluid", "gas_S_kmin": 0.04, "gas_S_kmin_sd": 0.005, "gas_Q6": 0.01,
                  "gas_Q6_sd": 0.001, "gas_snapshots": 10}  # fmt: skip
    hom.write_text(json.dumps(old_record))
    packings_table([record], tmp_path / "packings.csv", homogeneity=[hom])
    row = pd.read_csv(tmp_path / "packings.csv").iloc[0]
    assert row["plateau"] == 1.1 and np.isnan(row["plateau_err"])


def test_progress_reader_drops_repeated_headers(tmp_path):
    p = tmp_path / "progress.csv"
    p.write_text(
        "step,time,phi,pstar,estar\n0,0,0.4,0,0\n100,1,0.41,0,0\n"
        "step,time,phi,pstar,estar\n100,1,0.41,0,0\n200,2,0.42,1e-9,0\n"
    )
    df = read_progress(p)
    assert df["step"].tolist() == [0, 100, 200]


def test_copy_of_config_is_not_mutated_by_params():
    cfg = tiny_config()
    before = copy.deepcopy(cfg)
    packing_params(cfg, next(iter(state_points(cfg).values())))
    assert cfg == before


def test_two_mpi_ranks(tmp_path):
    cfg = tiny_config(mu=[0.5])
    cfg["lammps"]["mpi_ranks"] = 2
    ((sp_id, sp),) = state_points(cfg).items()
    s = packing(tmp_path / "out", tmp_path / "work", sp_id, packing_params(cfg, sp), cfg["lammps"])
    assert " -n 2 " in s["lammps"]["command"] and "mpiexec" in s["lammps"]["command"]
    pk = read_packing(tmp_path / "out")
    assert pk.N == 200
    # contacts across the rank boundary are listed once
    assert len(np.unique(pk.contacts, axis=0)) == len(pk.contacts)
    s = characterised(tmp_path / "out", cfg, sp_id)
    assert 0.55 < s["phi"] < 0.66 and 3.5 < s["Z"] < 5.5


def test_hot_gas_start(tmp_path, frictionless_run):
    _, cfg, sp_id, sp, cold = frictionless_run
    hot_cfg = copy.deepcopy(cfg)
    hot_cfg["protocol"]["gas_speed"] = 0.3
    params = packing_params(hot_cfg, sp)
    assert params["deck"]["gas_speed"] == 0.3
    packing(tmp_path / "out", tmp_path / "work", sp_id, params, cfg["lammps"])
    hot = characterised(tmp_path / "out", hot_cfg, sp_id)
    # a different trajectory to a jammed state of the same kind
    assert hot["md_steps"] != cold["md_steps"]
    assert 0.62 < hot["phi"] < 0.66 and 5.7 < hot["Z"] < 6.3
    thermo = pd.read_csv(tmp_path / "out" / "thermo.csv")
    assert thermo["estar"].iloc[1] > 0  # the gas moves before any contact forms


def test_gas_stamp_follows_the_gas_and_not_the_packing_deck(tmp_path):
    """The gas's stamp holds its params, the LAMMPS launch and the sha256 of gas.in and its
    includes: rewritten (dated now, as the gas exists) by an edit of a gas file or key, left
    alone by an edit of jam.in or of a key the gas does not read (friction, rate, jamming)."""
    decks, results = tmp_path / "decks", tmp_path / "results"
    decks.mkdir()
    for name in ("jam.in", "gas.in", "gas_fluid.in", "gas_rest.in", "gas_agitated.in"):
        (decks / name).write_text((DECK.parent / name).read_text())
    cfg = tiny_config(mu=[0.0, 1.0], Gamma=[1e-4, 1e-5])
    sps = list(state_points(cfg).values())
    assert len({gas_id(cfg, sp) for sp in sps}) == 1  # four packings, one gas
    gid, params = gas_id(cfg, sps[0]), gas_params(cfg, sps[0])
    assert gid == "fluid_phii0.4_N200_seed3"
    assert all(gas_params(cfg, sp) == params for sp in sps)
    assert "mu" not in params["gas"] and "Gamma" not in params["gas"]
    other = copy.deepcopy(cfg)
    other["jamming"]["p_max"] = 1e-5
    other["protocol"]["timestep"] = 1.0
    other["protocol"]["gas"] = "agitated"  # the agitated protocol starts from the fluid
    assert gas_params(other, sps[0]) == params
    stamp = gas_stamp(results, gid, params, cfg["lammps"], decks / "gas.in")
    assert stamp == results / "gas" / gid / "stamp.json"
    assert stamp.stat().st_mtime == STAMP_EPOCH  # no gas yet
    (stamp.parent / "gas.json").write_text(json.dumps({"stamp": json.loads(stamp.read_text())}))
    (decks / "jam.in").write_text("run 0\n")  # the packing deck: not the gas's
    gas_stamp(results, gid, params, cfg["lammps"], decks / "gas.in")
    assert stamp.stat().st_mtime == STAMP_EPOCH
    before = time.time()
    (decks / "gas_fluid.in").write_text("run 1\n")  # a gas include
    gas_stamp(results, gid, params, cfg["lammps"], decks / "gas.in")
    assert stamp.stat().st_mtime >= before - 1
    (decks / "gas_fluid.in").write_text((DECK.parent / "gas_fluid.in").read_text())
    gas_stamp(results, gid, params, cfg["lammps"], decks / "gas.in")
    assert stamp.stat().st_mtime == STAMP_EPOCH
    hotter = copy.deepcopy(cfg)
    hotter["protocol"]["fluid_speed"] = 2.0  # a gas key
    gas_stamp(results, gid, gas_params(hotter, sps[0]), cfg["lammps"], decks / "gas.in")
    assert stamp.stat().st_mtime >= before - 1


def test_shared_gas_gives_the_packing_of_one_run(tmp_path):
    """Step gas writes one gas (restart file, S_kmin and Q6 of its snapshots); a packing
    compressed from it is, to the last bit, the packing that makes its gas in its own LAMMPS
    run (jam.in including gas.in, as the one deck before the gas step), and two packings of
    other friction share it."""
    cfg = tiny_config(mu=[0.0, float("inf")])
    cfg["protocol"]["fluid_time"] = 10
    sps = state_points(cfg)
    (gid,) = {gas_id(cfg, sp) for sp in sps.values()}
    first = next(iter(sps.values()))
    rec = gas(tmp_path / "gas" / gid, tmp_path / "work" / "gas", gid, gas_params(cfg, first),
              cfg["lammps"], GAS_DECK)  # fmt: skip
    gas_files = sorted(p.name for p in (tmp_path / "gas" / gid).iterdir())
    assert gas_files == ["gas.json", "gas.json.sha256", "gas.restart", "gas.restart.sha256"]
    assert rec["structure"]["snapshots"] == 10 and 0 < rec["structure"]["S_kmin"] < 0.1
    assert 0 < rec["structure"]["Q6"] < 0.2
    assert not (tmp_path / "work" / "gas").exists()
    shared = {}
    for sp_id, sp in sps.items():
        out = tmp_path / "shared" / sp_id
        shared[sp_id] = packing(out, tmp_path / "work" / sp_id, sp_id, packing_params(cfg, sp),
                                cfg["lammps"], gas=tmp_path / "gas" / gid)  # fmt: skip
        assert shared[sp_id]["gas"]["id"] == gid
        assert shared[sp_id]["gas"]["S_kmin"] == rec["structure"]["S_kmin"]
    frictionless, frictional = (characterised(tmp_path / "shared" / k, cfg, k) for k in sps)
    assert 0.62 < frictionless["phi"] < 0.66 and 5.7 < frictionless["Z"] < 6.3
    assert frictional["phi"] < frictionless["phi"] and frictional["Z"] < 5.0
    sp_id, sp = next(iter(sps.items()))
    one = packing(tmp_path / "one", tmp_path / "work" / "one", sp_id, packing_params(cfg, sp),
                  cfg["lammps"])  # fmt: skip
    for name in ("final.dump", "contacts.dump", "thermo.csv"):
        assert (tmp_path / "one" / name).read_bytes() == (
            tmp_path / "shared" / sp_id / name
        ).read_bytes(), name
    assert one["checksums"] == shared[sp_id]["checksums"]
    assert one["md_steps"] == shared[sp_id]["md_steps"]
    assert one["gas"]["S_kmin"] == rec["structure"]["S_kmin"]
    # a gas.json that does not match its restart file is refused
    (tmp_path / "gas" / gid / "gas.restart").write_bytes(b"other")
    with pytest.raises(PackingFailed, match="not the file its gas.json records"):
        packing(tmp_path / "again", tmp_path / "work" / "again", sp_id,
                packing_params(cfg, sp), cfg["lammps"], gas=tmp_path / "gas" / gid)  # fmt: skip
