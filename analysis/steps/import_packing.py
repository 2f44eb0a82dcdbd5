"""Step ``import_packing``: a packing made elsewhere -> a packing folder ``ext_{name}``.

The folder ``results/packing/ext_{name}/`` has the layout of the LAMMPS packings:

- ``final.dump``: LAMMPS ``dump custom`` text, ``id x y z radius ix iy iz``;
- ``contacts.dump``: LAMMPS ``dump local`` text, ``id1 id2 fn ft``: geometric contacts (surface
  gap <= gap_tol mean diameters), fn = ft = 0 (no forces are known);
- ``summary.json``: state point (``mu`` as given or NaN; ``Gamma``, ``phi_i``, ``seed`` NaN;
  ``N``), ``id`` (``ext_{name}``), ``phi_external``, ``label``, provenance (source path,
  sha256, format, versions) and the checksums of the two dumps. Z, z and the rattlers come
  from rule ``characterise``, as for every packing.

``external_state_points(config)`` gives the ``ext_{name}`` ids the workflow adds to its state
points, so every downstream stage runs on imported packings unchanged.
"""

from __future__ import annotations

import logging
import math
import re
from pathlib import Path

from analysis.external import (
    FORMATS,
    ExternalPackingError,
    check_plausible,
    read_external,
    write_contacts_dump,
    write_packing_dump,
)
from analysis.io import atomic_output, atomic_write_json, sha256_file, versions
from analysis.packing import Packing, geometric_contacts, volume_fraction

log = logging.getLogger(__name__)

PREFIX = "ext_"
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
ENTRY_KEYS = {"name", "path", "format", "gap_tol", "mu", "label", "overlap_tol"}


def _entries(config) -> list[dict]:
    entries = (config or {}).get("external_packings") or []
    if not isinstance(entries, list):
        raise ValueError("config key 'external_packings' must be a list of entries")
    seen = set()
    for k, e in enumerate(entries):
        where = f"external_packings[{k}]"
        if not isinstance(e, dict):
            raise ValueError(f"{where} must be a mapping with name, path, format, gap_tol")
        missing = [key for key in ("name", "path", "format", "gap_tol") if key not in e]
        if missing:
            raise ValueError(f"{where}: missing key(s) {missing}")
        unknown = set(e) - ENTRY_KEYS
        if unknown:
            raise ValueError(f"{where}: unknown key(s) {sorted(unknown)}")
        if not NAME_RE.match(str(e["name"])):
            raise ValueError(f"{where}: name {e['name']!r} must match {NAME_RE.pattern}")
        if e["name"] in seen:
            raise ValueError(f"{where}: duplicate name {e['name']!r}")
        if e["format"] not in FORMATS:
            raise ValueError(f"{where}: format {e['format']!r} not one of {FORMATS}")
        seen.add(e["name"])
    return entries


def external_state_points(config) -> list[str]:
    """State-point ids ``ext_{name}`` of the ``external_packings`` entries of ``config``."""
    return [PREFIX + str(e["name"]) for e in _entries(config)]


def external_entry(config, sp: str) -> dict:
    """The ``external_packings`` entry behind state point ``sp`` (``ext_{name}``)."""
    for e in _entries(config):
        if PREFIX + str(e["name"]) == sp:
            return e
    raise KeyError(f"no external_packings entry for state point {sp!r}")


def import_packing(source, dump, contacts, summary, entry: dict) -> None:
    """Step ``import_packing``: read ``source`` (``entry["format"]``), write the three files.

    entry : the validated ``external_packings`` entry (name, path, format, gap_tol,
        overlap_tol, mu, label): geometric contact when the surface gap is <= gap_tol mean
        diameters; the file is refused when a pair overlaps by more than overlap_tol d, or
        when it cannot be a jammed packing (``analysis.external.check_plausible``).

    The contact network, Z and rattlers are computed by rule ``characterise``, as for every
    packing (with this entry's gap_tol).
    """
    source = Path(source)
    gap_tol, overlap_tol = entry["gap_tol"], entry["overlap_tol"]
    packing = read_external(source, entry["format"], overlap_tol=overlap_tol)
    pairs, gap = geometric_contacts(packing, gap_tol)
    check_plausible(source, packing, len(pairs), gap_tol)
    log.info(
        "%s: N=%d, %d geometric contacts (gap <= %g d)", source, packing.N, len(pairs), gap_tol
    )
    record = _summary(source, entry, packing)
    if not math.isfinite(record["phi_external"]):
        raise ExternalPackingError(f"{source}: volume fraction is not finite")
    with atomic_output(dump) as tmp:
        write_packing_dump(packing, tmp)
    with atomic_output(contacts) as tmp:
        write_contacts_dump(packing, pairs, tmp)
    record["checksums"] = {"final.dump": sha256_file(dump), "contacts.dump": sha256_file(contacts)}
    atomic_write_json(record, summary)


def _summary(source: Path, entry: dict, packing: Packing) -> dict:
    """summary.json of the imported packing, without the checksums of the dumps: the state
    point (``mu`` as the entry gives it, else NaN; ``Gamma``, ``phi_i``, ``seed`` NaN; ``N``),
    ``id``, ``phi_external`` (``analysis.packing.volume_fraction``), ``label`` (the file's
    stem unless given), ``source`` and the provenance of ``source``."""
    gap_tol, overlap_tol = entry["gap_tol"], entry["overlap_tol"]
    nan = float("nan")
    mu = nan if entry["mu"] is None else float(entry["mu"])
    record = {"mu": mu, "Gamma": nan, "phi_i": nan, "N": packing.N, "seed": nan}
    record["id"] = PREFIX + str(entry["name"])
    record["phi_external"] = volume_fraction(packing.radii, packing.box_length)
    record["label"] = entry["label"] if entry["label"] is not None else source.stem
    record["source"] = "external"
    record["provenance"] = {
        "source_path": str(source.resolve()),
        "sha256": sha256_file(source),
        "format": entry["format"],
        "gap_tol": gap_tol,
        "overlap_tol": overlap_tol,
        "contacts": f"geometric, surface gap <= {gap_tol:g} d; fn = ft = 0 (no forces)",
        "versions": versions(),
    }
    return record
