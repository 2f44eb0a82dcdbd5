"""A campaign's record: its tables, figures and manifest, kept in the repository.

Rule campaign_record. A campaign folder (``campaigns/<name>/``) holds the current version of
one campaign only: ``tables/`` (every table of ``results_dir/tables`` with its provenance;
``fluctuations.csv``, the one large table, xz-compressed, which pandas reads as it is) and
``manifest.yaml``: the config files that made it, the commit of the checkout that recorded
it, the packings, every table with its sha256, the figures, and the earlier versions cited
by the commit where git still has them. The figures (fig1, phase_diagram, rlp) go beside
the campaign's study pages. ``publish`` (rule studies) copies the pages, the figures and the
record from results_dir/studies into the repository's docs and campaign folders.
"""

from __future__ import annotations

import lzma
import shutil
import subprocess
from pathlib import Path

import pandas as pd
import yaml

from analysis.io import atomic_output, is_sidecar, sha256_file

#: Tables committed compressed (name: the suffix pandas reads).
COMPRESSED = {"fluctuations.csv": ".xz"}
#: The README's figure is stored at this size (pixels) and palette.
FIG1_SIZE, FIG1_COLOURS = (1500, 900), 128


def git_commit(cwd=".") -> str:
    """The checkout's commit (``git describe --always --dirty``), or "unknown" outside git."""
    try:
        out = subprocess.run(
            ["git", "describe", "--always", "--dirty"], cwd=cwd, capture_output=True, text=True
        )
    except OSError:
        return "unknown"
    return out.stdout.strip() if out.returncode == 0 else "unknown"


def copy_tables(tables, record_tables) -> list[Path]:
    """Copy every csv and json of ``tables`` into ``record_tables`` (compressed where
    ``COMPRESSED`` says), remove what the campaign no longer has; the files written."""
    src, dst = Path(tables), Path(record_tables)
    if not (src / "packings.csv").is_file():
        raise FileNotFoundError(f"{src}/packings.csv: no campaign tables here")
    dst.mkdir(parents=True, exist_ok=True)
    written = []
    for path in sorted([*src.glob("*.csv"), *src.glob("*.json")]):
        target = dst / (path.name + COMPRESSED.get(path.name, ""))
        with atomic_output(target, checksum=False) as tmp:
            if target.suffix == ".xz":
                with lzma.open(tmp, "wb", preset=9 | lzma.PRESET_EXTREME) as out:
                    out.write(path.read_bytes())
            else:
                shutil.copyfile(path, tmp)
        written.append(target)
    for stale in set(dst.iterdir()) - set(written):
        stale.unlink()
    return written


def copy_figures(figures: dict, docs_dir) -> list[Path]:
    """Copy {name: png} into ``docs_dir/<name>.png``; fig1 resized to ``FIG1_SIZE``."""
    from PIL import Image

    out = []
    for name, png in figures.items():
        target = Path(docs_dir) / f"{name}.png"
        with atomic_output(target, checksum=False) as tmp:
            if name == "fig1":
                image = Image.open(png).convert("RGB").resize(FIG1_SIZE)
                image.quantize(FIG1_COLOURS).save(tmp, format="png", optimize=True)
            else:
                shutil.copyfile(png, tmp)
        out.append(target)
    return out


def in_checkout(path, root=".") -> str:
    """``path`` relative to the checkout ``root`` when it lies inside it (a manifest names
    the config files as the repository holds them, not where one machine keeps them)."""
    path, root = Path(path).resolve(), Path(root).resolve()
    return str(path.relative_to(root)) if path.is_relative_to(root) else str(path)


def manifest(name, record_dir, configfiles, commit, figures=(), previous=(), pages=()) -> dict:
    """The manifest of the campaign folder ``record_dir`` (its ``tables/`` as they are);
    ``pages`` and ``figures`` are the docs files its publication writes."""
    tables = Path(record_dir) / "tables"
    packings = pd.read_csv(tables / "packings.csv")
    return {
        "campaign": name,
        "config": [in_checkout(c) for c in configfiles],
        "recorded_at_commit": commit,
        "packings": int(len(packings)),
        "N": sorted(int(n) for n in packings["N"].unique()),
        "tables": {p.name: sha256_file(p) for p in sorted(tables.iterdir()) if not is_sidecar(p)},
        "pages": [str(f) for f in pages],
        "figures": [str(f) for f in figures],
        "previous_versions": list(previous),
    }


def write_manifest(record: dict, path) -> None:
    """``record`` as YAML to ``path``, whole or not at all."""
    with atomic_output(Path(path), checksum=False) as tmp:
        Path(tmp).write_text(yaml.safe_dump(record, sort_keys=False, width=88))


def campaign_record(tables, record_dir, docs_dir, figures: dict, configfiles, previous=(),
                    name=None, published_docs=None, commit=None, pages=()) -> None:  # fmt: skip
    """Record the finished campaign of ``tables`` in ``record_dir`` (tables and
    manifest.yaml) and its ``figures`` ({name: png}) in ``docs_dir``.

    name: the campaign's name (default: the folder's); published_docs: the docs folder the
    manifest names for the figures and pages (None: ``docs_dir``; "": none, the campaign
    publishes no docs, so the manifest lists none); commit: the code's commit (default:
    ``git_commit()`` of the working directory); pages: the names of the study pages that rule
    studies publishes beside the figures (listed in the manifest, so that the next
    publication removes those it no longer makes).
    """
    record_dir = Path(record_dir)
    copy_tables(tables, record_dir / "tables")
    figs = copy_figures(figures, docs_dir)
    if published_docs == "":
        figs, pages = [], []
    elif published_docs:
        figs = [Path(published_docs) / f.name for f in figs]
    commit = commit or git_commit()
    pages = [Path(published_docs or docs_dir) / p for p in pages]
    record = manifest(name or record_dir.name, record_dir, configfiles, commit, figs, previous,
                      pages)  # fmt: skip
    write_manifest(record, record_dir / "manifest.yaml")


def listed_docs(record_dir) -> set[str]:
    """Names of the docs files (pages and figures) that the manifest in ``record_dir``
    lists: what the campaign's last publication wrote (empty when there is none)."""
    path = Path(record_dir) / "manifest.yaml"
    if not path.is_file():
        return set()
    m = yaml.safe_load(path.read_text()) or {}
    return {Path(f).name for f in [*(m.get("pages") or []), *(m.get("figures") or [])]}


def publish(files, record, docs_dir="", record_dir="") -> list[Path]:
    """Copy ``files`` (pages and figures) into ``docs_dir`` and the campaign folder
    ``record`` (manifest.yaml, tables/) into ``record_dir``, keeping only the current
    version in both: the tables it no longer has, and the docs files that the previous
    manifest of ``record_dir`` lists and this publication does not make, are removed
    (hand-written pages are never listed, so never touched). An empty folder name
    publishes nothing there. The files written."""
    out = []
    if docs_dir and record_dir:
        for stale in listed_docs(record_dir) - {Path(f).name for f in files}:
            (Path(docs_dir) / stale).unlink(missing_ok=True)
    if docs_dir:
        for f in map(Path, files):
            target = Path(docs_dir) / f.name
            with atomic_output(target, checksum=False) as tmp:
                shutil.copyfile(f, tmp)
            out.append(target)
    if record_dir:
        src, dst = Path(record), Path(record_dir)
        (dst / "tables").mkdir(parents=True, exist_ok=True)
        # the tables the manifest lists, no more: the results_dir's checksum sidecars and
        # Snakemake's marker of a directory output (.snakemake_timestamp) stay there
        listed = yaml.safe_load((src / "manifest.yaml").read_text())["tables"]
        tables = [src / "tables" / name for name in sorted(listed)]
        names = {p.name for p in tables}
        for stale in [p for p in (dst / "tables").iterdir() if p.name not in names]:
            stale.unlink()
        for f in [*tables, src / "manifest.yaml"]:
            target = dst / f.relative_to(src)
            with atomic_output(target, checksum=False) as tmp:
                shutil.copyfile(f, tmp)
            out.append(target)
    return out
