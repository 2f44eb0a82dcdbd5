"""The ladder's bisection limit and the reason it ended (step jamming_point,
``run_ladder``) without LAMMPS: a fake ``run_lammps`` plays the deck's part (the log file,
``ladder_stop.txt``, and ``bisect.txt`` while a bisection is due); the reasons the real
deck writes; and the record of a ladder by the way it ended (``ladder_record``)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import analysis.steps.packing as packing_step
from analysis.jamming_point import LADDER_STOPS, ladder_record
from analysis.steps.jamming_point import (
    DECK,
    DECK_STOPS,
    MAX_BISECTIONS,
    JammingPointFailed,
    run_ladder,
)

LAMMPS = {"mpi_ranks": 1, "omp_threads": 1, "executable": "lmp", "mpiexec": "mpiexec"}
BISECT = "k0 3 resume_phi 0.6 c0 1.5 phi_prev0 0.61 p_prev0 1e-06\n"


def fake_deck(monkeypatch, bisections: int, stop: str | None = "p_stop") -> list[list[str]]:
    """Replace LAMMPS by a deck that asks for ``bisections`` bisections (ladder_stop.txt
    "bisect"), then ends for the reason ``stop`` (None: writes none); returns the list the
    commands of its runs are appended to."""
    runs: list[list[str]] = []

    def run_lammps(cmd, env, cwd, poll_s=0.5):
        runs.append(cmd)
        (cwd / cmd[cmd.index("-log") + 1]).write_text("LAMMPS (fake)\n")
        if len(runs) <= bisections:
            (cwd / "bisect.txt").write_text(BISECT)
            (cwd / "ladder_stop.txt").write_text("bisect\n")
        elif stop is not None:
            (cwd / "ladder_stop.txt").write_text(f"{stop}\n")
        return 0

    monkeypatch.setattr(packing_step, "run_lammps", run_lammps)
    return runs


def ladder(tmp_path, bisections: int, monkeypatch, stop: str | None = "p_stop"):
    runs = fake_deck(monkeypatch, bisections, stop)
    (tmp_path / "final.restart").write_text("restart")
    (tmp_path / "jamming_point.in").write_text("# deck")
    out = run_ladder(tmp_path / "work", tmp_path / "final.restart", {"N": 10}, LAMMPS,
                     sp="sp1", deck=tmp_path / "jamming_point.in")  # fmt: skip
    return out, runs


def test_a_ladder_that_stops_asking_for_bisections_is_complete(tmp_path, monkeypatch):
    (wall, stop), runs = ladder(tmp_path, 2, monkeypatch)
    assert stop == "p_stop" and wall >= 0
    assert len(runs) == 3
    # the runs after the first resume from the last jammed rung with the deck's values
    for cmd in runs[1:]:
        assert "jammed.restart" in cmd and "resume_phi" in cmd and "0.6" in cmd
    assert "jammed.restart" not in runs[0]


def test_a_ladder_still_bisecting_at_the_limit_says_it_is_incomplete(tmp_path, monkeypatch, caplog):
    (_, stop), runs = ladder(tmp_path, MAX_BISECTIONS + 5, monkeypatch)
    assert stop == "max_bisections"
    assert len(runs) == MAX_BISECTIONS + 1  # the first run and MAX_BISECTIONS bisections
    assert "bisection incomplete" in caplog.text and "sp1" in caplog.text
    # exactly at the limit: the last bisection's run ends the ladder, complete
    (_, stop), runs = ladder(tmp_path, MAX_BISECTIONS, monkeypatch, stop="unjammed")
    assert stop == "unjammed" and len(runs) == MAX_BISECTIONS + 1


@pytest.mark.parametrize("stop", ["p_stop", "unjammed", "max_rungs"])
def test_the_reason_of_the_last_run_is_returned_and_max_rungs_warned(
    tmp_path, monkeypatch, caplog, stop
):
    (_, got), runs = ladder(tmp_path, 1, monkeypatch, stop=stop)
    assert got == stop and len(runs) == 2
    assert ("max_rungs" in caplog.text) is (stop == "max_rungs")
    assert not (tmp_path / "work" / "ladder_stop.txt").exists()  # read, then removed


def test_a_deck_that_writes_no_reason_fails(tmp_path, monkeypatch):
    with pytest.raises(JammingPointFailed, match="sp1.*ladder_stop.txt"):
        ladder(tmp_path, 0, monkeypatch, stop=None)
    with pytest.raises(JammingPointFailed, match="'done'"):
        ladder(tmp_path, 0, monkeypatch, stop="done")


def test_the_deck_writes_every_reason_the_step_reads():
    """jamming_point.in sets ``stop`` to each of ``DECK_STOPS`` on its way to ``label done``
    and writes it there to ladder_stop.txt; its max_rungs ends are the ones it announces."""
    text = Path(DECK).read_text()
    assert set(re.findall(r"variable stop string (\w+)", text)) == set(DECK_STOPS)
    done = text[text.index("label done") :]
    assert 'print "${stop}" file ${outdir}/ladder_stop.txt' in done
    max_rungs_ends = [line for line in text.splitlines() if "${k} >= ${max_rungs}" in line]
    assert len(max_rungs_ends) == 2
    assert all("'LADDER: max_rungs reached'" in line and "variable stop string max_rungs" in line
               for line in max_rungs_ends)  # fmt: skip
    assert set(DECK_STOPS) - {"bisect"} | {"max_bisections"} == set(LADDER_STOPS)


def rungs() -> dict[str, np.ndarray]:
    """A Hertz ladder of five settled, jammed unloading rungs and one unjammed rung."""
    p = np.array([1e-5, 4e-6, 1.6e-6, 6e-7, 2.5e-7, 1e-9])
    phi = 0.64 + 0.1 * p ** (2 / 3)
    Z = 4.0 + 3.0 * p ** (1 / 3)
    return {
        "branch": np.array(["unload"] * 6),
        "pstar": p,
        "phi": phi,
        "settled": np.ones(6, dtype=bool),
        "jammed": p >= 1e-8,
        "step": np.arange(6) * 1000,
        "Z": Z,
        "Z_rattler2": Z,
        "Z_rattler4": Z,
    }


@pytest.mark.parametrize("stop", list(LADDER_STOPS))
def test_the_record_says_why_the_ladder_ended_and_whether_the_bisection_is_complete(stop):
    kwargs = dict(min_rungs=3, wall_s=1.0, settings={}, criteria={})
    rec = ladder_record("sp1", rungs(), ladder_stop=stop, **kwargs)
    bisected = stop != "max_bisections"
    assert rec["ladder_stop"] == stop and rec["bisection_complete"] is bisected
    assert ("bisection incomplete" in rec["method"]) is not bisected
    # the fits are the same either way
    ref = ladder_record("sp1", rungs(), ladder_stop="p_stop", **kwargs)
    assert rec["phi_J"] == ref["phi_J"] and rec["phi_unjammed"] == ref["phi_unjammed"]
    with pytest.raises(ValueError, match="bisect"):
        ladder_record("sp1", rungs(), ladder_stop="bisect", **kwargs)
