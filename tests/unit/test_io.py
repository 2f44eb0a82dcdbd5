"""Atomic outputs and JSON records."""

import gzip
import math
import os
import subprocess

import pandas as pd
import pytest

from analysis.io import (
    CorruptOutputError,
    DumpFormatError,
    atomic_output,
    atomic_write_csv,
    atomic_write_json,
    check_results,
    checksum_stamp,
    read_json,
    read_table,
    read_text,
    recorded_sha256,
    sha256_file,
    sidecar_path,
)


def test_atomic_output_is_whole_or_absent(tmp_path):
    target = tmp_path / "sub" / "table.csv"
    atomic_write_csv(pd.DataFrame({"a": [1, 2]}), target)
    before = target.read_text()
    with pytest.raises(RuntimeError), atomic_output(target) as tmp:
        tmp.write_text("half a tab")
        raise RuntimeError("crash while writing")
    assert target.read_text() == before  # the complete old output survives
    names = sorted(p.name for p in target.parent.iterdir())
    assert names == ["table.csv", "table.csv.provenance.json", "table.csv.sha256"]
    assert recorded_sha256(target) == sha256_file(target)  # the sidecar of the old output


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


# --------------------------------------------------------------------------- checksums
def test_every_output_has_a_sidecar_that_sha256sum_checks(tmp_path):
    atomic_write_json({"a": 1}, tmp_path / "r.json")
    atomic_write_csv(pd.DataFrame({"a": [1, 2]}), tmp_path / "t.csv", {"step": "x"})
    for name in ("r.json", "t.csv"):
        proc = subprocess.run(["sha256sum", "-c", f"{name}.sha256"], cwd=tmp_path,
                              capture_output=True, text=True)  # fmt: skip
        assert proc.returncode == 0 and f"{name}: OK" in proc.stdout
    # the provenance record is the table's, not an output of its own
    assert not sidecar_path(tmp_path / "t.csv.provenance.json").exists()


@pytest.mark.parametrize(
    "damage",
    [lambda t: t[: len(t) // 2], lambda t: t.replace("1", "2", 1), lambda t: ""],
    ids=["cut", "edited", "emptied"],
)
def test_a_damaged_record_or_table_is_named_not_a_traceback(tmp_path, damage):
    rec, tab = tmp_path / "summary.json", tmp_path / "packings.csv"
    atomic_write_json({"phi": 0.64, "Z": 4.1, "n": [1, 2, 3]}, rec)
    atomic_write_csv(pd.DataFrame({"phi": [0.64, 0.63], "Z": [4.1, 4.2]}), tab)
    for path, read in ((rec, read_json), (tab, read_table)):
        stat = path.stat()
        path.write_text(damage(path.read_text()))
        os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # old date kept
        with pytest.raises(CorruptOutputError) as err:
            read(path)
        assert str(err.value).startswith(f"{path}: content differs from the checksum")


def test_a_cut_json_without_a_sidecar_names_the_file_and_line(tmp_path):
    path = tmp_path / "characterise.json"
    path.write_text('{\n  "phi": 0.64,\n  "Z": ')
    with pytest.raises(DumpFormatError) as err:
        read_json(path)
    assert str(err.value).startswith(f"{path}, line 3 column") and "not valid JSON" in str(
        err.value
    )
    bad = tmp_path / "t.csv"
    bad.write_text('a,b\n1,"2\n')
    with pytest.raises(DumpFormatError, match="not a readable CSV table"):
        read_table(bad)


def test_check_results_moves_a_corrupt_file_aside_and_redates_its_sidecar(tmp_path):
    keep, cut, gone = (tmp_path / "tables" / n for n in ("a.csv", "b.csv", "c.json"))
    for path in (keep, cut):
        atomic_write_csv(pd.DataFrame({"x": range(50)}), path, sidecar=False)
    atomic_write_json({"x": 1}, gone)
    for path in (keep, cut, gone):
        os.utime(sidecar_path(path), (1e9, 1e9))  # written long ago
    cut.write_text(cut.read_text()[:40])
    gone.unlink()
    problems = check_results(tmp_path)
    assert len(problems) == 2
    assert any(p.startswith(f"{cut}: differs from its checksum") for p in problems)
    assert any(p.startswith(f"{gone}: missing") for p in problems)
    assert not cut.exists() and (tmp_path / "tables" / "b.csv.corrupt").is_file()
    for path in (cut, gone):  # re-dated, with a new content: the readers rerun
        assert sidecar_path(path).stat().st_mtime > 1e9 + 1
        assert recorded_sha256(path) is None
    assert sidecar_path(keep).stat().st_mtime == 1e9 and keep.is_file()
    assert check_results(tmp_path) == []  # reported once; the notes keep the rerun planned


def test_checksum_stamp_adopts_an_old_file_and_waits_for_a_new_one(tmp_path):
    old, new = tmp_path / "old.json", tmp_path / "new.json"
    old.write_text("{}\n")
    os.utime(old, (1e9, 1e9))
    assert checksum_stamp(old) == str(sidecar_path(old))
    assert recorded_sha256(old) == sha256_file(old)
    assert sidecar_path(old).stat().st_mtime == 1e9  # dated as the file: nothing reruns
    checksum_stamp(new)
    assert sidecar_path(new).read_text() == "" and sidecar_path(new).stat().st_mtime == 0
    atomic_write_json({}, new)  # its writer replaces the placeholder
    assert recorded_sha256(new) == sha256_file(new)


def test_read_text_drops_a_bom_and_names_compressed_or_binary_files(tmp_path):
    bom = tmp_path / "bom.txt"
    bom.write_bytes(b"\xef\xbb\xbfid,x\n")
    assert read_text(bom) == "id,x\n"
    gz = tmp_path / "p.csv.gz"
    gz.write_bytes(gzip.compress(b"id,x\n"))
    with pytest.raises(DumpFormatError, match=f"^{gz}: a gzip-compressed file"):
        read_text(gz)
    binary = tmp_path / "p.csv"
    binary.write_bytes(b"id,x\n1,\xff\xfe\n")
    with pytest.raises(DumpFormatError, match=f"^{binary}, line 2: byte 0xff"):
        read_text(binary)
    with pytest.raises(DumpFormatError, match="is a folder"):
        read_text(tmp_path)


def test_a_step_refuses_an_input_cut_after_the_workflow_was_parsed(tmp_path):
    from analysis.steps import step_inputs

    rec = tmp_path / "characterise.json"
    atomic_write_json({"Z": 4.0}, rec)
    assert step_inputs({"summary": str(rec), "summary_stamp": str(sidecar_path(rec))}) == {
        "summary": str(rec)
    }
    rec.write_text('{"Z": 4')
    with pytest.raises(CorruptOutputError, match=f"^{rec}: content differs"):
        step_inputs({"records": [str(rec)]})
