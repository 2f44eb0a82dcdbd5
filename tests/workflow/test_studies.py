"""The studies of analysis/studies/ (rules of workflow/rules/studies.smk).

Pages made from tables are rebuilt from the committed campaign folders and must equal the
committed pages of docs/paper_scale (the rule's own output); the studies of per-packing
outputs run on the tiny packing of tests/data.
"""

import json
import lzma
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from analysis.campaign import validate_config
from analysis.io import read_json, sha256_file
from analysis.steps.characterise import characterise
from analysis.steps.fluctuations import fluctuations
from analysis.steps.homogeneity import homogeneity
from analysis.steps.packing import packings_table
from analysis.studies import (
    comparison,
    cost,
    crystallinity,
    force_balance,
    history,
    n5e4,
    n_stability,
    physics,
    protocol_study,
    record,
    seeds,
    shannon_calibration,
    shannon_convergence,
    shannon_intensivity,
    sigma2_form,
    status,
)

ROOT = Path(__file__).resolve().parents[2]
CAMPAIGNS = ROOT / "campaigns"
PAGES = ROOT / "docs" / "paper_scale"
TINY = ROOT / "tests" / "data" / "packing_tiny"
SP = "mu0.5_Gamma0.0001_phii0.4_N250_seed7"


def tables(name: str) -> Path:
    return CAMPAIGNS / name / "tables"


# ------------------------------------------------------------------ campaign folders
@pytest.mark.parametrize("manifest", sorted(CAMPAIGNS.glob("*/manifest.yaml")), ids=str)
def test_every_manifest_lists_its_tables_and_their_sha256(manifest):
    m = yaml.safe_load(manifest.read_text())
    folder = manifest.parent / "tables"
    assert m["tables"] == {p.name: sha256_file(p) for p in sorted(folder.iterdir())}
    assert m["packings"] == len(pd.read_csv(folder / "packings.csv"))
    assert all((ROOT / c).is_file() for c in m["config"]), m["config"]
    assert all((ROOT / f).is_file() for f in m["figures"]), m["figures"]


def test_studies_import_the_core_never_the_steps():
    import ast

    for path in (ROOT / "analysis" / "studies").glob("*.py"):
        tree = ast.parse(path.read_text())
        names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
        names += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
        assert not [m for m in names if m.startswith("analysis.steps")], path.name
        assert "sys" not in names, path.name  # no sys.path edits, no argv


def test_docs_holds_no_code():
    code = [p for p in (ROOT / "docs").rglob("*") if p.suffix in (".py", ".sh")]
    assert not code


def test_record_copies_tables_compressed_and_writes_the_manifest(tmp_path):
    src = tmp_path / "results" / "tables"
    shutil.copytree(tables("paper_scale"), src)
    with lzma.open(src / "fluctuations.csv.xz") as fh:  # the results_dir has it plain
        (src / "fluctuations.csv").write_bytes(fh.read())
    (src / "fluctuations.csv.xz").unlink()
    figs = tmp_path / "figures"
    figs.mkdir()
    for name in ("fig1", "phase_diagram", "rlp"):
        shutil.copy(PAGES / f"{name}.png", figs / f"{name}.png")
    rec = tmp_path / "campaigns" / "c"
    (rec / "tables").mkdir(parents=True)
    (rec / "tables" / "stale.csv").write_text("x\n1\n")  # an earlier version's table
    pngs = {n: figs / f"{n}.png" for n in ("fig1", "phase_diagram", "rlp")}
    record.campaign_record(src, rec, tmp_path / "docs", pngs, ["config.yaml"], ["v1: abc"])
    m = yaml.safe_load((rec / "manifest.yaml").read_text())
    assert set(m["tables"]) == {p.name for p in tables("paper_scale").iterdir()}
    assert not (rec / "tables" / "stale.csv").exists()
    with lzma.open(rec / "tables" / "fluctuations.csv.xz") as fh:
        assert fh.read() == (src / "fluctuations.csv").read_bytes()
    assert m["packings"] == 70 and m["N"] == [10000] and m["previous_versions"] == ["v1: abc"]
    from PIL import Image

    assert Image.open(tmp_path / "docs" / "fig1.png").size == record.FIG1_SIZE
    # rule studies publishes the record into the repository's campaign folder
    repo = tmp_path / "repo"
    (repo / "campaign" / "tables").mkdir(parents=True)
    (repo / "campaign" / "tables" / "old.csv").write_text("x\n")
    (rec / "tables" / ".snakemake_timestamp").write_text("")  # a directory output's marker
    out = record.publish([tmp_path / "docs" / "fig1.png"], rec, repo / "docs", repo / "campaign")
    fig1 = (tmp_path / "docs" / "fig1.png").read_bytes()
    assert (repo / "docs" / "fig1.png").read_bytes() == fig1
    assert sorted(p.name for p in (repo / "campaign" / "tables").iterdir()) == sorted(m["tables"])
    assert (repo / "campaign" / "manifest.yaml").read_text() == (rec / "manifest.yaml").read_text()
    assert len(out) == 2 + len(m["tables"])
    assert record.publish([tmp_path / "docs" / "fig1.png"], rec) == []  # nowhere to publish


def test_publish_removes_the_pages_the_previous_version_made_and_no_longer_makes(tmp_path):
    src = tmp_path / "results" / "tables"
    src.mkdir(parents=True)
    shutil.copy(tables("paper_scale") / "packings.csv", src / "packings.csv")
    made, repo = tmp_path / "made", tmp_path / "repo"
    made.mkdir()
    (repo / "docs").mkdir(parents=True)
    (repo / "docs" / "README.md").write_text("hand-written\n")
    for version, pages in ((1, ["physics.md", "seeds.md"]), (2, ["physics.md", "cost.md"])):
        for page in pages:
            (made / page).write_text(f"version {version}: {page}\n")
        rec = tmp_path / f"record{version}"
        record.campaign_record(src, rec, made, {}, ["config.yaml"], pages=pages,
                               published_docs="docs/paper_scale", commit="abc")  # fmt: skip
        manifest = yaml.safe_load((rec / "manifest.yaml").read_text())
        assert manifest["pages"] == [f"docs/paper_scale/{p}" for p in pages]
        record.publish([made / p for p in pages], rec, repo / "docs", repo / "campaign")
    docs = sorted(p.name for p in (repo / "docs").iterdir())
    assert docs == ["README.md", "cost.md", "physics.md"]  # seeds.md (version 1 only) gone
    assert (repo / "docs" / "physics.md").read_text() == "version 2: physics.md\n"
    assert record.listed_docs(repo / "campaign") == {"physics.md", "cost.md"}
    # a campaign that publishes no docs (studies.docs_dir empty) lists none
    record.campaign_record(src, tmp_path / "bare", made, {}, ["config.yaml"], pages=pages,
                           published_docs="", commit="abc")  # fmt: skip
    bare = yaml.safe_load((tmp_path / "bare" / "manifest.yaml").read_text())
    assert bare["pages"] == [] and bare["figures"] == []
    assert record.in_checkout(ROOT / "config" / "paper.yaml", ROOT) == "config/paper.yaml"
    assert record.in_checkout(tmp_path / "x.yaml", ROOT) == str((tmp_path / "x.yaml").resolve())


# ------------------------------------------------------------------ pages from tables
PAGE_RENDERS = {
    "physics": lambda: physics.render(tables("paper_scale"), "paper_scale"),
    "history": lambda: history.render(tables("paper_scale"), name="paper_scale"),
    "sigma2_form": lambda: sigma2_form.render(tables("paper_scale"), "paper_scale"),
    "n_stability": lambda: n_stability.render(
        tables("paper_scale"), tables("paper_scale_n3000"), ("paper_scale", "paper_scale_n3000")
    ),
    "seeds": lambda: seeds.render(
        tables("paper_scale_seeds"), CAMPAIGNS / "paper_scale_seeds/reference/rlp.csv"
    ),
    "seeds_physics": lambda: physics.render(tables("paper_scale_seeds"), "paper_scale_seeds"),
    "n5e4": lambda: n5e4.render(
        [tables(n) for n in ("paper_scale_n5e4", "paper_scale_seeds", "paper_scale_n3000")]
    ),  # fmt: skip
    "n5e4_line": lambda: n5e4.render(
        [tables(n) for n in ("paper_scale_n5e4_line", "paper_scale_seeds", "paper_scale_n3000")]
    ),  # fmt: skip
}


def test_comparison_page_counts_tests_only_and_lists_the_rest(tmp_path):
    from analysis.comparison import COMPARISON_COLUMNS

    rows = [
        ("phi_RCP", 0.64, 0.005, 0.6381, 0.0003, float("nan"), -0.0019, -0.39, True, "test", ""),
        ("Z at mu = inf", 4, 0.05, 4.221, 0.030, float("nan"), 0.221, 3.8, False, "test", ""),
        ("s(phi_RCP), grown", 1.1, 0.05, float("nan"), float("nan"), float("nan"),
         float("nan"), float("nan"), False, "test", "no value"),
        ("X = inf at each line's loosest packing", float("inf"), 0, float("inf"), 0, 0, 0, 0,
         True, "by_construction", "cannot fail: phi_rlp = lowest"),
    ]  # fmt: skip
    pd.DataFrame(rows, columns=COMPARISON_COLUMNS).to_csv(tmp_path / "paper_comparison.csv")
    page = comparison.render(tmp_path, "c")
    assert "**1 of 2 tests agree**" in page  # the row without a value is not counted
    assert "1 rows hold by construction and are not counted" in page
    tests = page.split("## Tests")[1].split("## Rows")[0]
    assert "| phi_RCP " in tests and "-0.4 sigma" in tests and "| no value " in tests
    assert "X = inf" not in tests  # listed below, not among the tests
    assert "- X = inf at each line's loosest packing: inf" in page
    assert "cannot fail: phi_rlp = lowest" in page
    pd.DataFrame(rows, columns=COMPARISON_COLUMNS).drop(columns="kind").to_csv(
        tmp_path / "paper_comparison.csv"
    )
    with pytest.raises(ValueError, match="paper_comparison.csv has no column kind"):
        comparison.render(tmp_path, "c")


@pytest.mark.parametrize("page", PAGE_RENDERS)
def test_page_from_committed_tables_is_the_committed_page(page):
    assert PAGE_RENDERS[page]().rstrip("\n") + "\n" == (PAGES / f"{page}.md").read_text()


def test_physics_page_states_the_mu0_criterion_from_the_table():
    pk = pd.read_csv(tables("paper_scale") / "packings.csv")
    mu0 = pk[pk.mu == 0]
    inside = int((mu0.phi.between(*physics.MU0_PHI) & mu0.Z.between(*physics.MU0_Z)).sum())
    page = physics.render(tables("paper_scale"), "paper_scale")
    assert f"Met: phi **{'yes' if mu0.phi.between(*physics.MU0_PHI).all() else 'no'}**" in page
    assert f"{inside} of {len(mu0)}" in page or inside == len(mu0)


def test_n5e4_page_puts_one_state_point_at_each_n():
    text = n5e4.render([tables("paper_scale_n5e4"), tables("paper_scale_n3000")])
    rows = [r for r in text.splitlines()[2:] if r.startswith("|")]
    ns = sorted({int(r.split("|")[5]) for r in rows})
    assert ns == [3000, 50000] and len(rows) == 4  # two state points at two N


def test_missing_table_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="packings.csv: table missing"):
        physics.render(tmp_path, "empty")


def test_eos_systematics_default_treatment_is_the_campaign_eos(tmp_path, monkeypatch):
    import analysis.studies
    from analysis.studies import eos_systematics

    calls = []

    frame = analysis.studies.equation_of_state_frame

    def eos(*args, **kwargs):
        out = frame(*args, **kwargs)
        calls.append(out[0])
        return out

    monkeypatch.setattr(eos_systematics, "equation_of_state_frame", eos)
    out, fig = tmp_path / "t.md", tmp_path / "f.png"
    eos_systematics.study_eos_systematics(tables("paper_scale"), out, fig)
    assert fig.stat().st_size > 10_000 and len(calls) == 4
    assert out.read_text().count("\n## ") == 4  # treatments A-D
    # treatment C (every packing, non-extensive ones at n ~ N/10) is what the step computes
    # from the campaign's tables: its X(phi) is the committed recomputed equation_of_state.csv
    committed = pd.read_csv(CAMPAIGNS / "paper_scale" / "recomputed" / "equation_of_state.csv")
    c = calls[2]
    assert len(c) == len(committed)
    np.testing.assert_allclose(c["phi"], committed["phi"], rtol=1e-9)
    np.testing.assert_allclose(c["X"], committed["X"], rtol=1e-6)


# ------------------------------------------------------------------ pages from packings
@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """A results_dir with the tiny packing through characterise, fluctuations, homogeneity
    and packings_table (the real steps)."""
    root = tmp_path_factory.mktemp("results")
    pk = root / "packing" / SP
    shutil.copytree(TINY, pk)
    char = root / "characterise" / SP / "characterise.json"
    criteria = {"force_tol": 1e-6, "gap_tol": 1e-3, "min_contacts": 2}
    characterise(pk / "final.dump", pk / "contacts.dump", pk / "summary.json", char, criteria)
    fl = root / "fluctuations" / SP
    section = {"n_max_fraction": 0.2, "n_lo": 4}
    cfg = validate_config({"sweep": {"N": 250}, "fluctuations": section})["fluctuations"]
    fluctuations(pk / "final.dump", pk / "contacts.dump", char, fl / "clusters.csv",
                 fl / "density.json", fl / "cluster_volumes.csv", cfg)  # fmt: skip
    hom = root / "homogeneity" / SP / "homogeneity.json"
    homogeneity(pk / "final.dump", pk / "contacts.dump", char, fl / "density.json", hom)
    packings_table([char], root / "tables" / "packings.csv", homogeneity=[hom])
    return root


def test_status_page_of_the_tiny_packing(results):
    text = status.render(results, "tiny")
    char = read_json(results / "characterise" / SP / "characterise.json")
    assert text.startswith("# Finished packings of tiny: 1")
    assert f"{char['phi']:.4g}" in text and "mu = 0: 0 of 0" in text


def test_crystallinity_of_a_random_packing_and_of_a_crystal(results):
    text = crystallinity.render(results, "tiny")
    row = [r for r in text.splitlines() if r.startswith(f"| {SP}")]
    assert len(row) == 1
    frac = float(text.split("| 0.4 | 1 | ")[1].split("-")[0]) / 100
    assert frac < 0.1  # a jammed random packing has few solid-like grains
    # an FCC crystal (4 x 4 x 4 cells, spacing a): every grain solid-like, one crystallite
    a, n = 1.0, 4
    cell = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.array([[i, j, k] for i in range(n) for j in range(n) for k in range(n)])
    pos = (grid[:, None, :] + cell[None]).reshape(-1, 3) * a
    frac, largest = crystallinity.solid_like(pos, np.full(3, n * a))
    assert frac == 1.0 and largest == len(pos)


def test_force_balance_page_reads_the_characterised_mu0_packings(results, tmp_path):
    # the study takes the packings named mu0_*; the tiny packing (mu = 0.5) under such a
    # name checks the page, and its normal forces alone do not balance (friction does)
    root = tmp_path / "r"
    name = SP.replace("mu0.5", "mu0")
    shutil.copytree(results / "packing" / SP, root / "packing" / name)
    shutil.copytree(results / "characterise" / SP, root / "characterise" / name)
    text = force_balance.render(root, "tiny")
    line = next(r for r in text.splitlines() if r.startswith(f"| {name}"))
    cells = [c.strip() for c in line.split("|")[1:-1]]
    char = read_json(root / "characterise" / name / "characterise.json")
    assert float(cells[4]) == pytest.approx(char["Z"], rel=1e-3)
    assert 0.05 < float(cells[5]) < 2  # median |F_i| / <f_n> of the non-rattlers


def test_cost_page_totals_the_benchmark_files(results, tmp_path):
    root = tmp_path / "r"
    bench = root / "benchmarks" / "packing"
    bench.mkdir(parents=True)
    head = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
    for seed, (wall, cpu) in enumerate([(3600.0, 3000.0), (7200.0, 7000.0)], start=1):
        sp = SP.replace("seed7", f"seed{seed}")
        (bench / f"{sp}.tsv").write_text(head + f"{wall}\t0:00:00\t1\t1\t1\t1\t0\t0\t90\t{cpu}\n")
    text = cost.render([root])
    assert " ".join(text.splitlines()[-1].split()) == "| packing | 2 | 3 | 2.78 |"
    per, tot = cost.cost_tables(cost.read_benchmarks(root))
    assert tot.wall_total_h.iloc[0] == pytest.approx(3.0)
    assert tot.cpu_total_h.iloc[0] == pytest.approx(10000 / 3600)


def test_analysis_share_is_the_analysis_cpu_over_the_packing_cpu(tmp_path):
    head = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
    for rule, cpus in {"packing": (1000.0, 2000.0), "fluctuations": (30.0, 40.0),
                       "shannon": (70.0, 260.0)}.items():  # fmt: skip
        folder = tmp_path / "benchmarks" / rule
        folder.mkdir(parents=True)
        for seed, cpu in enumerate(cpus, start=1):
            sp = SP.replace("seed7", f"seed{seed}")
            (folder / f"{sp}.tsv").write_text(
                head + f"{cpu}\t0:00:00\t1\t1\t1\t1\t0\t0\t90\t{cpu}\n"
            )
    share = cost.analysis_share(cost.read_benchmarks(tmp_path))
    assert share.packings.tolist() == [2]
    assert share.analysis_share_median.iloc[0] == pytest.approx((0.1 + 0.15) / 2)
    assert share.analysis_share_max.iloc[0] == pytest.approx(0.15)
    assert "analysis_share_median" in cost.render([tmp_path])


def test_protocol_rows_of_the_tiny_packing(results, tmp_path):
    table, rows = tmp_path / "rows.csv", tmp_path / "rows.md"
    protocol_study.study_protocol_study({"tiny": str(results)}, None, table, rows)
    df = pd.read_csv(table)
    assert list(df.columns) == protocol_study.COLUMNS and len(df) == 1
    r = df.iloc[0]
    clusters = pd.read_csv(results / "fluctuations" / SP / "clusters.csv").set_index("n")
    assert r.var_n_10 == pytest.approx(clusters.var_W[10] / 10, rel=1e-5)
    assert np.isnan(r.var_n_300)  # beyond this packing's largest cluster
    assert r.protocol.startswith("tiny_mu0.5_Gamma0.0001") and r.restitution > 0
    summary = json.loads((TINY / "summary.json").read_text())
    assert r.restitution == summary["params"]["deck"]["e_rest"]
    assert rows.read_text().startswith("| tiny_")
    protocol_study.study_protocol_study({"tiny": str(results)}, [0.0], table, rows)
    assert len(pd.read_csv(table)) == 0  # --mu 0 keeps none of a mu = 0.5 run


def test_shannon_calibration_same_s_on_every_grid(results, tmp_path):
    section = {"n_max": 9, "m": 40_000, "m_systematics": 20_000, "s_n": 7, "s_window": [7, 9]}
    cfg = validate_config({"shannon": section})["shannon"]
    table, out = tmp_path / "cal.csv", tmp_path / "cal.md"
    folders = [results / "packing" / SP]
    shannon_calibration.study_shannon_calibration(folders, cfg, table, out)
    df = pd.read_csv(table)
    assert sorted(df.b.unique()) == list(shannon_calibration.COARSE)
    one = df[df.sp == SP].drop_duplicates("b")
    assert np.ptp(one.s) == 0  # the blocks change the error, not s
    assert (one.s_err > 0).all() and 0.3 < one.s.iloc[0] < 3
    assert "needs >= 3 replicas" in out.read_text()


def test_shannon_intensivity_rows_and_the_intensive_stand_in(results, tmp_path):
    """The intensivity study: both rules for each case (the stand-in at each size, N =
    4 c^3, then the tiny packing), n = 1..n_max; a single grain is one class; the increments
    of the stand-in do not depend on N (within 4 errors at n <= 6, where both boxes resolve
    the clusters); the same call gives the same table."""
    cfg = validate_config({"shannon": {"n_max": 9, "s_n": 7, "s_window": [7, 9]}})["shannon"]
    folder = str(results / "packing" / SP)
    table, again = tmp_path / "int.csv", tmp_path / "int2.csv"
    for out in (table, again):
        shannon_intensivity.study_shannon_intensivity([folder], [500, 2048], 20_000, cfg, out)
    assert table.read_bytes() == again.read_bytes()
    df = pd.read_csv(table)
    assert list(dict.fromkeys(df.case)) == ["jittered FCC N~500", "jittered FCC N~2048", folder]
    assert sorted(df.N.unique()) == [250, 500, 2048]
    for (_, rule), g in df.groupby(["case", "rule"]):
        assert rule in ("random_point", "grown") and list(g.n) == list(range(1, 10))
    assert np.allclose(df[df.n == 1].H, 0.0) and (df[df.n == 1].classes == 1).all()
    fcc = df[df.case.str.startswith("jittered") & df.n.between(3, 6)]
    small, large = (fcc[fcc.N == n].set_index(["rule", "n"]) for n in (500, 2048))
    gap = (small.dH - large.dH).abs() / np.hypot(small.dH_err, large.dH_err)
    assert (gap < 4).all(), gap


def test_shannon_convergence_rows_of_the_tiny_packing(results, tmp_path):
    """The convergence study on the tiny packing: the primary reading at each snapshot up
    to m_max (one stream: the first snapshot's clusters are the larger one's first draws),
    the three alternative readings at m_readings, the m_big rows at n = 9, 10 only."""
    cfg = validate_config({})["shannon"]
    table = tmp_path / "conv.csv"
    item = {"folder": str(results / "packing" / SP), "m_max": 30_000, "n_max": 10,
            "m_readings": 5000, "m_big": 40_000}  # fmt: skip
    shannon_convergence.study_shannon_convergence([item], cfg, table)
    df = pd.read_csv(table)
    primary = df[(df.rule == "random_point") & (df.network == "voronoi") & (df.min_face_area == 0)]
    assert sorted(primary[primary.n == 5].m.unique()) == [10_000, 30_000]
    assert sorted(primary[primary.n == 9].m.unique()) == [10_000, 30_000, 40_000]
    assert sorted(primary[primary.m == 40_000].n) == [9, 10]
    assert sorted(primary[primary.m == 30_000].n) == list(range(1, 11))
    other = df[df.m == 5000]
    assert set(zip(other.rule, other.network, strict=True)) == {
        ("random_point", "voronoi"),
        ("random_point", "contact"),
        ("deterministic", "voronoi"),
    }
    one = primary[primary.n == 1]
    assert np.allclose(one.H, 0.0) and (one.classes == 1).all()  # a single grain: one class
    # more draws see at least as many classes at every n
    small, large = (primary[primary.m == m].set_index("n") for m in (10_000, 30_000))
    assert (large.classes >= small.classes).all()
    assert (df.packing == SP).all() and (df.N == 250).all()


def test_shannon_calibration_summary_recovers_a_linear_trend():
    phi = np.array([0.60, 0.61, 0.62, 0.63, 0.64])
    r = np.array([0.01, -0.02, 0.0, 0.02, -0.01])  # orthogonal to 1 and phi
    df = pd.DataFrame({"b": 2, "phi": phi, "s": 1.0 + 2.0 * (phi - 0.62) + r, "s_err": 0.01})
    out = shannon_calibration.summary(df).iloc[0]
    assert out.slope == pytest.approx(2.0) and out.s_mean == pytest.approx(1.0)
    assert out.resid_sd == pytest.approx(np.sqrt(np.sum(r**2) / 3))
    assert out.resid_ratio == pytest.approx(out.resid_sd / 0.01)
    with pytest.raises(ValueError, match="replicas"):
        shannon_calibration.summary(df.iloc[:2])


# ------------------------------------------------------------------ the rules
def _snakemake(*args):
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=ROOT,
                          capture_output=True, text=True)  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout + proc.stderr


@pytest.mark.workflow
def test_target_studies_plans_every_page_and_the_record(tmp_path):
    out = _snakemake("studies", "-n", "--configfile", "config/paper_scale.yaml",
                     "--config", f"results_dir={tmp_path}")  # fmt: skip
    jobs = {ln.split()[0] for ln in out.splitlines() if ln.startswith(("study_", "campaign_"))}
    assert jobs == {
        "campaign_record", "study_physics", "study_history", "study_sigma2_form",
        "study_n_stability", "study_seeds", "study_seeds_physics", "study_n5e4",
        "study_crystallinity", "study_force_balance", "study_status", "study_cost",
        "study_comparison",
    }  # fmt: skip


@pytest.mark.workflow
def test_rule_rebuilds_a_committed_page_from_the_committed_tables(tmp_path):
    shutil.copytree(tables("paper_scale"), tmp_path / "tables")
    over = tmp_path / "over.yaml"
    studies = {"tables_dir": str(tmp_path / "tables")}
    over.write_text(yaml.safe_dump({"results_dir": str(tmp_path / "results"), "studies": studies}))
    page = tmp_path / "results" / "studies" / "physics.md"
    _snakemake("--cores", "1", "--configfile", "config/paper_scale.yaml", str(over), "--",
               str(page))  # fmt: skip
    assert page.read_text() == (PAGES / "physics.md").read_text()
