"""The conda environment of the rules lists no dependency of its own: it pip-installs the
checkout, so pyproject.toml is the one list."""

import tomllib
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
ENV = ROOT / "workflow" / "envs" / "jammed.yaml"


def test_conda_env_installs_this_project_and_nothing_else():
    deps = yaml.safe_load(ENV.read_text())["dependencies"]
    conda = [d for d in deps if isinstance(d, str)]
    pip = next(d["pip"] for d in deps if isinstance(d, dict))
    assert [c.split("=")[0] for c in conda] == ["python", "pip"]
    assert len(pip) == 1 and pip[0].startswith("-e ")
    # conda runs pip from the environment file's folder: the path is the checkout
    project = (ENV.parent / pip[0].split(maxsplit=1)[1]).resolve()
    meta = tomllib.loads((project / "pyproject.toml").read_text())["project"]
    assert project == ROOT and meta["name"] == "jammed-entropy"
    assert any(d.startswith("lammps[mpi]==") for d in meta["dependencies"])


def test_every_rule_with_software_names_the_one_env():
    envs = set()
    for smk in (ROOT / "workflow" / "rules").glob("*.smk"):
        lines = smk.read_text().splitlines()
        envs |= {
            lines[i + 1].strip().strip('"') for i, ln in enumerate(lines) if ln.strip() == "conda:"
        }
    assert envs == {"../envs/jammed.yaml"}
    assert sorted(p.name for p in ENV.parent.iterdir()) == ["jammed.yaml"]
