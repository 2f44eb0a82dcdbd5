"""The loose-end study table and figure (analysis.steps.protocol_study) on small folders."""

from __future__ import annotations

import json

import pandas as pd
import pytest
import yaml

from analysis.steps.protocol_study import STUDY_COLUMNS, protocol_study


def test_table_from_tables_and_from_summaries(tmp_path):
    a = tmp_path / "a"
    (a / "tables").mkdir(parents=True)
    pd.DataFrame({"id": ["x1", "x2"], "seed": [1, 2], "Gamma": 1e-5, "phi_i": 0.25, "N": 2000,
                  "phi": [0.57, 0.572], "phi_J": [0.5696, 0.5716], "phi_J_err": 1e-5,
                  "phi_J_sys": 1e-5, "md_steps": 200000, "wall_time_s": 100.0,
                  "jamming_point_wall_s": 10.0}).to_csv(a / "tables" / "packings.csv")  # fmt: skip
    (a / "benchmarks" / "packing").mkdir(parents=True)
    (a / "benchmarks" / "packing" / "x1.tsv").write_text("s\tcpu_time\n100\t55.5\n")
    b = tmp_path / "b" / "packing" / "y"
    b.mkdir(parents=True)
    summary = {"id": "y", "seed": 3, "Gamma": 1e-6, "phi_i": 0.15, "N": 2000, "md_steps": 10,
               "wall_time_s": 5.0, "phi_lammps": 0.565}  # fmt: skip
    (b / "summary.json").write_text(json.dumps(summary))
    study = tmp_path / "study.yaml"
    study.write_text(yaml.safe_dump([
        {"knob": "drag", "value": 3, "results_dir": str(a)},
        {"knob": "phi_i", "value_column": "phi_i", "results_dir": str(tmp_path / "b")},
        {"knob": "none yet", "value": 1, "results_dir": str(tmp_path / "c")},
    ]))  # fmt: skip
    df = protocol_study(study, tmp_path / "t.csv", tmp_path / "f.png")
    assert list(df.columns) == STUDY_COLUMNS and len(df) == 3
    assert df["knob"].tolist() == ["drag", "drag", "phi_i"] and df["value"].tolist()[2] == 0.15
    assert df["cpu_s"].iloc[0] == 55.5 and pd.isna(df["cpu_s"].iloc[1])
    assert df["cost_core_s"].iloc[0] == pytest.approx(200000 * 2000 * 0.13e-6)
    assert df["wall_s"].iloc[0] == 110.0 and df["phi"].iloc[2] == 0.565
    assert (tmp_path / "f.png").stat().st_size > 5000
