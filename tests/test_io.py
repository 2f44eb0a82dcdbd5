"""Atomic outputs and JSON records."""

import math

import pandas as pd
import pytest

from analysis.io import atomic_output, atomic_write_csv, atomic_write_json, read_json


def test_atomic_output_is_whole_or_absent(tmp_path):
    target = tmp_path / "sub" / "table.csv"
    atomic_write_csv(pd.DataFrame({"a": [1, 2]}), target)
    before = target.read_text()
    with pytest.raises(RuntimeError), atomic_output(target) as tmp:
        tmp.write_text("half a tab")
        raise RuntimeError("crash while writing")
    assert target.read_text() == before  # the complete old output survives
    assert [p.name for p in target.parent.iterdir()] == ["table.csv", "table.csv.provenance.json"]


def test_json_round_trip_keeps_infinities(tmp_path):
    rec = {"mu": math.inf, "x": [1.0, -math.inf], "nested": {"v": math.nan}}
    atomic_write_json(rec, tmp_path / "r.json")
    assert '"inf"' in (tmp_path / "r.json").read_text()  # standard JSON on disk
    back = read_json(tmp_path / "r.json")
    assert back["mu"] == math.inf and back["x"][1] == -math.inf
    assert math.isnan(back["nested"]["v"])


def test_table_provenance_has_versions(tmp_path):
    atomic_write_csv(pd.DataFrame({"a": [1]}), tmp_path / "t.csv", {"step": "x"})
    prov = read_json(tmp_path / "t.csv.provenance.json")
    assert prov["step"] == "x" and prov["versions"]["lammps"] != "not installed"
