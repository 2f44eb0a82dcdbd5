"""Workflow-level checks: lint, dry runs (default and SLURM profile), bad config, tiny run."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from analysis.io import read_json
from tests.processes import default_sigint

ROOT = Path(__file__).resolve().parents[2]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]

pytestmark = pytest.mark.workflow


def smk(*args, cwd=ROOT, check=True):
    proc = subprocess.run([*SNAKEMAKE, *args], cwd=cwd, capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


def test_lint():
    proc = smk("--lint", check=False)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_snakefmt_on_rules(tool):
    rules = [str(ROOT / "Snakefile"), *map(str, sorted((ROOT / "workflow/rules").glob("*.smk")))]
    proc = subprocess.run(
        [tool("snakefmt") or "snakefmt", "--check", *rules], capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_dry_run_default_campaign():
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    sw = cfg["sweep"]
    n_packings = len(sw["mu"]) * len(sw["Gamma"]) * len(sw["phi_i"]) * len(sw["seeds"])
    proc = smk("-n", "--cores", "2", "--forceall")
    out = proc.stdout + proc.stderr
    line = next(ln for ln in out.splitlines() if ln.strip().startswith("packing "))
    assert int(line.split()[-1]) == n_packings


def test_dry_run_slurm_profile():
    proc = smk("-n", "--profile", "profiles/slurm", "--forceall")
    assert "packing" in proc.stdout + proc.stderr


def test_dry_run_paper_campaign():
    smk("-n", "--cores", "2", "--forceall", "--configfile", "config/paper.yaml")


def test_dry_run_paper_scale_campaign():
    """config/paper_scale.yaml: 60 packings of the product plus 10 replicas (sweep.extra)."""
    proc = smk("-n", "--cores", "2", "--forceall", "--configfile", "config/paper_scale.yaml")
    out = proc.stdout + proc.stderr
    line = next(ln for ln in out.splitlines() if ln.strip().startswith("packing "))
    assert int(line.split()[-1]) == 5 * 3 * 4 + 5 * 2


def test_bad_config_stops_before_any_job(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("sweep:\n  mu: [0.0, -0.5]\n  phi_i: [0.7]\n")
    proc = smk("-n", "--cores", "1", "--configfile", str(bad), check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "sweep.mu[1]" in out and "minimum" in out
    assert "sweep.phi_i[0]" in out and "maximum" in out
    assert "Job stats" not in out


def tiny_campaign(tmp_path, **sweep):
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["sweep"].update(
        {
            "N": 200,
            "mu": [0.0, float("inf")],
            "Gamma": [1e-4],
            "phi_i": [0.4],
            "seeds": [1],
            **sweep,
        }
    )
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(cfg))
    return cfg


def test_tiny_end_to_end_campaign(tmp_path):
    tiny_campaign(tmp_path)
    proc = smk("--cores", "2", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(tmp_path))
    assert "Comparison with the paper" in proc.stdout + proc.stderr
    table = pd.read_csv(tmp_path / "results/tables/packings.csv")
    assert len(table) == 2
    frictionless = table[table["mu"] == 0].iloc[0]
    rough = table[table["mu"] == float("inf")].iloc[0]
    assert frictionless["phi"] > rough["phi"]
    assert frictionless["Z"] > rough["Z"]
    assert 5.7 < frictionless["Z"] < 6.3
    for fig in ["phase_diagram", "fig1b", "fig1c", "fig1d", "fig1e", "fig1f", "fig1", "shannon"]:
        assert (tmp_path / f"results/figures/{fig}.png").stat().st_size > 10_000, fig
    for name in [
        "fluctuations",
        "fluctuation_density",
        "equation_of_state",
        "shannon",
        "shannon_entropy",
        "meso",
        "paper_comparison",
    ]:
        path = tmp_path / f"results/tables/{name}.csv"
        assert (
            path.is_file() and (tmp_path / f"results/tables/{name}.csv.provenance.json").is_file()
        ), name
    fd = pd.read_csv(tmp_path / "results/tables/fluctuation_density.csv")
    assert sorted(fd["mu"]) == [0.0, float("inf")]
    # The EOS leaves out the packings packings.csv judges heterogeneous (a tiny packing's
    # plateau is noisy, so either may be), and says which; one packing per Z line: the
    # collapse test is recorded, and says it cannot decide.
    prov = read_json(tmp_path / "results/tables/equation_of_state.csv.provenance.json")
    heterogeneous = table[table["homogeneous"] == 0]
    left_out = prov["homogeneity"]["heterogeneous_packings"]
    assert sorted(p["mu"] for p in left_out) == sorted(heterogeneous["mu"])
    kept = set(table["mu"]) - set(heterogeneous["mu"])
    collapse = prov["sigma2_collapse"]
    assert collapse["n_lines"] == len(kept) >= 1
    if len(kept) == 2:
        assert collapse["delta_dof"] == 0
    assert collapse["collapses"] is None
    sh = pd.read_csv(tmp_path / "results/tables/shannon_entropy.csv")
    assert len(sh[sh["primary"]]) == 2  # one primary reading per packing, then the other rules
    assert set(sh.groupby(["mu", "Gamma", "phi_i", "N", "seed"]).size()) == {len(sh) // 2}
    comparison = pd.read_csv(tmp_path / "results/tables/paper_comparison.csv")
    assert "phi_RCP (mean phi, mu = 0)" in set(comparison["quantity"])
    # The HTML report collects every captioned figure and table.
    smk(
        "--snakefile",
        str(ROOT / "Snakefile"),
        "--directory",
        str(tmp_path),
        "--report",
        str(tmp_path / "report.html"),
    )
    html = (tmp_path / "report.html").read_text(errors="replace")
    for name in ["fig1.png", "phase_diagram.png", "paper_comparison.csv", "meso.csv"]:
        assert name in html, name
    # Editing the sweep reruns exactly what changed: one added seed -> one packing per mu.
    tiny_campaign(tmp_path, seeds=[1, 2])
    proc = smk(
        "-n", "--cores", "2", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(tmp_path)
    )
    out = proc.stdout + proc.stderr
    line = next(ln for ln in out.splitlines() if ln.strip().startswith("packing "))
    assert int(line.split()[-1]) == 2
    # A changed material constant reruns every packing.
    cfg = tiny_campaign(tmp_path)
    cfg["material"] = {"shear_modulus": 3.0e10}
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(cfg))
    proc = smk(
        "-n", "--cores", "2", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(tmp_path)
    )
    out = proc.stdout + proc.stderr
    line = next(ln for ln in out.splitlines() if ln.strip().startswith("packing "))
    assert int(line.split()[-1]) == 2


def _packings_campaign(folder: Path) -> Path:
    """A one-packing campaign in a folder whose path and results_dir contain spaces."""
    folder.mkdir(parents=True)
    cfg = {
        "results_dir": "my results",
        "sweep": {"N": 150, "mu": [1.0], "Gamma": [1e-4], "phi_i": [0.4], "seeds": [1]},
        "protocol": {"checkpoint_every": 2000},
    }
    (folder / "config.yaml").write_text(yaml.safe_dump(cfg))
    return folder


def _start(folder: Path) -> subprocess.Popen:
    """Start Snakemake in its own process group, as a terminal starts it."""
    cmd = [*SNAKEMAKE, "--cores", "1", "--snakefile", str(ROOT / "Snakefile")]
    cmd += ["--directory", str(folder), "my results/tables/packings.csv"]
    return subprocess.Popen(
        cmd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
        preexec_fn=default_sigint,
    )


def test_ctrl_c_then_plain_rerun_gives_the_same_packing(tmp_path):
    """A real SIGINT to the process group (Ctrl-C) while LAMMPS runs, then a plain rerun
    (the workflow profile's rerun-incomplete is found): the packing resumes and equals the
    uninterrupted one; paths with spaces work."""
    import signal
    import time

    ref = _packings_campaign(tmp_path / "uninterrupted run")
    assert _start(ref).wait() == 0
    run = _packings_campaign(tmp_path / "interrupted run")
    proc = _start(run)
    log = run / "my results/logs/packing/mu1_Gamma0.0001_phii0.4_N150_seed1.log"
    deadline = time.time() + 300
    while time.time() < deadline and "CHECKPOINT 3" not in (
        log.read_text(errors="replace") if log.is_file() else ""
    ):
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGINT)
    assert proc.wait(timeout=120) != 0
    assert not (run / "my results/tables/packings.csv").exists()
    assert _start(run).wait() == 0
    a = pd.read_csv(ref / "my results/tables/packings.csv")
    b = pd.read_csv(run / "my results/tables/packings.csv")
    assert b.loc[0, "resumed"] and b.loc[0, "attempts"] == 2
    same = ["phi", "Z", "z", "pressure", "rattler_fraction", "pstar", "md_steps", "id"]
    pd.testing.assert_frame_equal(a[same], b[same])
    for name in ("final.dump", "contacts.dump"):
        sp = "mu1_Gamma0.0001_phii0.4_N150_seed1"
        f = f"my results/packing/{sp}/{name}"
        assert (ref / f).read_bytes() == (run / f).read_bytes(), name
    # The contact and rattler criteria rerun rule characterise, never LAMMPS.
    cfg = yaml.safe_load((run / "config.yaml").read_text())
    cfg["jamming"] = {"force_tol": 1e-5, "gap_tol": 2e-3, "rattler_min_contacts_frictional": 3}
    (run / "config.yaml").write_text(yaml.safe_dump(cfg))
    proc = smk("-n", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(run),
               "my results/tables/packings.csv")  # fmt: skip
    jobs = [ln.split()[0] for ln in (proc.stdout + proc.stderr).splitlines() if ln.strip()]
    assert "characterise" in jobs and "packings_table" in jobs and "packing" not in jobs


def test_a_fresh_clone_resumes_and_an_edited_deck_reruns(tmp_path):
    """A new checkout (every file dated now, no .snakemake/) finds a finished campaign up to
    date; an edit of a gas include file remakes the gas and its packing, one of jam.in only
    the packing, undoing either does not; an added seed is made (with its gas)."""
    campaign = _packings_campaign(tmp_path / "campaign")
    assert _start(campaign).wait() == 0
    clone = tmp_path / "clone"
    clone.mkdir()
    shutil.copy(ROOT / "Snakefile", clone)  # shutil.copy dates the copies now, as git does
    for part in ("workflow", "lammps_inputs", "profiles"):
        shutil.copytree(ROOT / part, clone / part, copy_function=shutil.copy)
    shutil.rmtree(campaign / ".snakemake")
    target = "my results/tables/packings.csv"

    def planned() -> list[str]:
        proc = smk("-n", "--snakefile", str(clone / "Snakefile"), "--directory", str(campaign),
                   target)  # fmt: skip
        out = proc.stdout + proc.stderr
        return [ln.split()[1].rstrip(":") for ln in out.splitlines() if ln.startswith("rule ")]

    assert planned() == []
    gas = clone / "lammps_inputs" / "gas_fluid.in"
    text = gas.read_text()
    gas.write_text(text + "# an edit\n")
    assert {"gas", "packing"} <= set(planned())  # the gas is remade, then its packing
    gas.write_text(text)
    assert planned() == []
    # An edit of the packing's deck reruns the packing from the gas it has: no gas is remade.
    deck = clone / "lammps_inputs" / "jam.in"
    text = deck.read_text()
    deck.write_text(text + "# an edit\n")
    assert "packing" in planned() and "gas" not in planned()
    deck.write_text(text)
    assert planned() == []
    # An edited material key reruns the packings, with no .snakemake/ to hold the params
    # (analysis.steps.packing.params_stamp); undone before they rerun, nothing is planned.
    config_text = (campaign / "config.yaml").read_text()
    cfg = yaml.safe_load(config_text)
    cfg.setdefault("material", {})["restitution"] = 0.5  # acts from the compression on
    (campaign / "config.yaml").write_text(yaml.safe_dump(cfg))
    assert "packing" in planned() and "gas" not in planned()
    (campaign / "config.yaml").write_text(config_text)
    assert planned() == []
    # An added seed: its packing is made and the table redone, with no .snakemake/ to say
    # that the table's inputs changed (analysis.campaign.state_points_stamp).
    cfg = yaml.safe_load((campaign / "config.yaml").read_text())
    cfg["sweep"]["seeds"] = [1, 2]
    (campaign / "config.yaml").write_text(yaml.safe_dump(cfg))
    assert sorted(planned()) == ["characterise", "fluctuations", "gas", "homogeneity",
                                 "jamming_point", "packing", "packings_table"]  # fmt: skip
