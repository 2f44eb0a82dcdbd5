"""Readers of packings made elsewhere: round trips per format, clear errors, import step."""

from __future__ import annotations

import json

import numpy as np
import pytest

from analysis.campaign import validate_config
from analysis.external import ExternalPackingError, read_external, write_packing_dump
from analysis.io import read_packing, read_summary, versions
from analysis.packing import Packing
from analysis.steps.characterise import characterise, characterise_criteria
from analysis.steps.import_packing import (
    external_entry,
    external_state_points,
    import_packing,
)
from tests.packing_writers import g17, write_csv, write_data, write_xyz

D = 1.0e-4


def small_packing(seed=0, side=3) -> Packing:
    """A side^3 simple-cubic crystal of equal touching-ish spheres, jittered, box off the
    origin."""
    rng = np.random.default_rng(seed)
    a = 1.05 * D
    g = np.arange(side) * a
    pos = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T + 0.5 * a
    pos += rng.uniform(-0.01, 0.01, pos.shape) * D
    lo = np.array([-1e-4, 2e-4, 0.0])
    rad = np.full(len(pos), D / 2)  # equal spheres: polydisperse files are refused
    return Packing(pos + lo, rad, lo, np.full(3, side * a), ids=np.arange(101, 101 + side**3))


WRITERS = {
    "csv": write_csv,
    "xyz": write_xyz,
    "lammps-data": write_data,
    "lammps-dump": lambda p, path: write_packing_dump(p, path),
}


@pytest.mark.parametrize("fmt", list(WRITERS))
def test_round_trip(fmt, tmp_path):
    p = small_packing()
    path = tmp_path / f"p.{fmt}"
    WRITERS[fmt](p, path)
    q = read_external(path, fmt, entry()["overlap_tol"])
    np.testing.assert_allclose(q.positions, p.positions, rtol=0, atol=1e-18)
    np.testing.assert_allclose(q.radii, p.radii, rtol=1e-15)
    np.testing.assert_allclose(q.box_lo, p.box_lo, rtol=1e-15)
    np.testing.assert_allclose(q.box_length, p.box_length, rtol=1e-15)
    if fmt != "xyz":  # XYZ carries no ids: 1..N
        np.testing.assert_array_equal(q.ids, p.ids)
    assert len(q.contacts) == 0


def test_csv_diameter_and_row_order(tmp_path):
    p = small_packing()
    path = tmp_path / "p.csv"
    write_csv(p, path, diameter=True)
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:3] + lines[3:][::-1]) + "\n")  # rows reversed
    q = read_external(path, "csv", entry()["overlap_tol"])
    np.testing.assert_allclose(q.radii, p.radii, rtol=1e-15)
    np.testing.assert_array_equal(q.ids, p.ids)


def test_unwrapped_dump_is_wrapped(tmp_path):
    p = small_packing()
    path = tmp_path / "u.dump"
    write_packing_dump(p, path)
    text = path.read_text().replace("ITEM: ATOMS id x y z", "ITEM: ATOMS id xu yu zu")
    rows = text.splitlines()
    k = rows.index(next(r for r in rows if r.startswith("ITEM: ATOMS"))) + 1
    parts = rows[k].split()
    parts[1] = g17(float(parts[1]) + 2 * p.box_length[0])
    rows[k] = " ".join(parts)
    path.write_text("\n".join(rows) + "\n")
    q = read_external(path, "lammps-dump", entry()["overlap_tol"])
    np.testing.assert_allclose(q.positions, p.positions, rtol=0, atol=1e-15)


def test_errors_name_file_and_problem(tmp_path):
    p = small_packing()
    path = tmp_path / "bad.csv"
    write_csv(p, path)
    good = path.read_text()

    path.write_text(good.replace("# box_hi", "# nothing"))
    with pytest.raises(ExternalPackingError, match=r"bad\.csv.*box_hi"):
        read_external(path, "csv", entry()["overlap_tol"])

    path.write_text(good.replace("id,x,y,z,radius", "id,x,y,q,radius"))
    with pytest.raises(ExternalPackingError, match=r"bad\.csv.*missing column.*'z'"):
        read_external(path, "csv", entry()["overlap_tol"])

    lines = good.splitlines()
    row = lines[5].split(",")
    row[1] = g17(float(row[1]) + 10 * D)  # far outside the box
    path.write_text("\n".join([*lines[:5], ",".join(row), *lines[6:]]) + "\n")
    with pytest.raises(ExternalPackingError, match=r"bad\.csv.*outside the box"):
        read_external(path, "csv", entry()["overlap_tol"])

    row = lines[5].split(",")
    other = lines[6].split(",")
    row[1:4] = other[1:4]
    row[1] = g17(float(row[1]) + 0.2 * D)  # 0.8 d overlap with the next particle
    path.write_text("\n".join([*lines[:5], ",".join(row), *lines[6:]]) + "\n")
    with pytest.raises(ExternalPackingError, match=r"bad\.csv.*overlap by more than"):
        read_external(path, "csv", entry()["overlap_tol"])


def test_xyz_and_data_count_errors(tmp_path):
    p = small_packing()
    xyz = tmp_path / "bad.xyz"
    write_xyz(p, xyz)
    xyz.write_text(xyz.read_text().replace(f"{p.N}\n", f"{p.N + 1}\n", 1))
    with pytest.raises(ExternalPackingError, match=r"bad\.xyz.*announces 28"):
        read_external(xyz, "xyz", entry()["overlap_tol"])
    data = tmp_path / "bad.data"
    write_data(p, data)
    data.write_text(data.read_text().replace("27 atoms", "30 atoms"))
    with pytest.raises(ExternalPackingError, match=r"bad\.data.*30 atoms.*27 rows"):
        read_external(data, "lammps-data", entry()["overlap_tol"])
    with pytest.raises(ExternalPackingError, match="unknown format"):
        read_external(data, "pdb", entry()["overlap_tol"])


def entry(**change):
    """A validated external_packings entry (schema defaults filled)."""
    e = {"name": "mine", "path": "mine.csv", "format": "csv", "gap_tol": 0.1}
    cfg = validate_config({"external_packings": [e | change]})
    return cfg["external_packings"][0]


def test_import_step_writes_packing_folder(tmp_path):
    p = small_packing(side=4)
    src = tmp_path / "mine.csv"
    write_csv(p, src, count=True)
    out = tmp_path / "packing" / "ext_mine"
    import_packing(
        src, out / "final.dump", out / "contacts.dump", out / "summary.json",
        entry=entry(mu=0.3, label="test"),
    )  # fmt: skip
    q = read_packing(out)
    np.testing.assert_allclose(q.positions, p.positions, rtol=0, atol=1e-18)
    np.testing.assert_allclose(q.radii, p.radii, rtol=1e-15)
    # Simple cubic with gap 0.05 d +- jitter: each particle has its 6 neighbours.
    assert len(q.contacts) == 3 * 64
    assert np.all(q.normal_force == 0) and np.all(q.tangential_force == 0)
    s = read_summary(out)
    assert s["mu"] == 0.3 and np.isnan(s["Gamma"]) and np.isnan(s["seed"]) and s["N"] == 64
    assert s["id"] == "ext_mine"
    cfg = validate_config({"external_packings": [entry(mu=0.3)]})
    criteria = characterise_criteria(cfg, "ext_mine")
    assert criteria["gap_tol"] == 0.1 and criteria["min_contacts"] == 2
    s = characterise(out / "final.dump", out / "contacts.dump", out / "summary.json",
                     tmp_path / "characterise.json", criteria)  # fmt: skip
    assert s["phi"] == pytest.approx(np.sum(4 / 3 * np.pi * p.radii**3) / p.volume)
    assert s["Z"] == pytest.approx(6.0)
    prov = json.loads((out / "summary.json").read_text())["provenance"]
    assert prov["format"] == "csv" and len(prov["sha256"]) == 64
    assert prov["versions"] == versions()  # the one home of the provenance versions


def test_state_points_from_config():
    cfg = {"external_packings": [
        {"name": "tomo1", "path": "a.csv", "format": "csv", "gap_tol": 0.01},
        {"name": "gen.b", "path": "b.dump", "format": "lammps-dump", "gap_tol": 0.0, "mu": 1},
    ]}  # fmt: skip
    assert external_state_points(cfg) == ["ext_tomo1", "ext_gen.b"]
    assert external_entry(cfg, "ext_gen.b")["mu"] == 1
    assert external_state_points({}) == []
    bad = {"external_packings": [{"name": "x", "path": "a", "format": "pdb", "gap_tol": 0}]}
    with pytest.raises(ValueError, match=r"external_packings\[0\].*format"):
        external_state_points(bad)
    dup = {"external_packings": [cfg["external_packings"][0]] * 2}
    with pytest.raises(ValueError, match="duplicate name"):
        external_state_points(dup)
