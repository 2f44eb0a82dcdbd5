"""The table declarations of analysis/tables.py: the steps' check, the provenance units, the
report captions and docs/columns.md (rule column_reference)."""

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from analysis.io import provenance_path, write_table
from analysis.tables import EQUATION_OF_STATE, TABLES, Column, column_reference

ROOT = Path(__file__).resolve().parents[2]


def test_a_missing_or_undeclared_column_names_the_table_and_the_column(tmp_path):
    df = pd.DataFrame({c: [1.0] for c in EQUATION_OF_STATE.names()})
    out = tmp_path / "equation_of_state.csv"
    with pytest.raises(ValueError, match=r"equation_of_state.csv: missing column\(s\) \['X_gas'\]"):
        write_table(df.drop(columns="X_gas"), out, "equation_of_state")
    with pytest.raises(ValueError, match=r"undeclared column\(s\) \['bogus'\]"):
        write_table(df.assign(bogus=1), out, "equation_of_state")
    assert not out.exists()  # nothing written
    write_table(df, out, "equation_of_state", {"step": "x"})
    prov = json.loads(provenance_path(out).read_text())
    assert prov["units"]["X"] == "V_g/lambda" and prov["units"]["s"] == "lambda"
    assert "phi" not in prov["units"] and prov["step"] == "x"


def test_optional_columns_may_be_absent_from_older_records():
    entropy = TABLES["shannon_entropy"]
    required = [c.name for c in entropy.columns if not c.optional]
    entropy.check(required)
    with pytest.raises(ValueError, match="missing"):
        entropy.check(required[1:])


def test_descriptions_are_plain_text():
    with pytest.raises(ValueError, match="markup"):
        Column("x", "", "a | b")


def test_committed_column_reference_and_captions_are_generated():
    assert (ROOT / "docs" / "columns.md").read_text() == column_reference()
    for t in TABLES.values():
        path = ROOT / "workflow" / "report" / f"{t.name}.rst"
        assert path.is_file() == t.report, t.name
        if t.report:
            assert path.read_text() == t.caption(), t.name


def test_rule_column_reference_writes_the_committed_page(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "column_reference", "--cores", "1",
         "--snakefile", str(ROOT / "Snakefile"), "--directory", str(tmp_path)],
        capture_output=True, text=True,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (tmp_path / "docs" / "columns.md").read_text() == (ROOT / "docs/columns.md").read_text()
    caption = (tmp_path / "workflow" / "report" / "equation_of_state.rst").read_text()
    assert caption == (ROOT / "workflow/report/equation_of_state.rst").read_text()
