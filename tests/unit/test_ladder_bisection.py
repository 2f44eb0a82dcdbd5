"""The ladder's bisection limit (step jamming_point, ``run_ladder``) without LAMMPS: a fake
``run_lammps`` plays the deck's part (the log file, and ``bisect.txt`` while a bisection is
due); and the record of a ladder whose bisection was cut short (``ladder_record``)."""

from __future__ import annotations

import numpy as np
import pytest

import analysis.steps.packing as packing_step
from analysis.jamming_point import ladder_record
from analysis.steps.jamming_point import MAX_BISECTIONS, run_ladder

LAMMPS = {"mpi_ranks": 1, "omp_threads": 1, "executable": "lmp", "mpiexec": "mpiexec"}
BISECT = "k0 3 resume_phi 0.6 c0 1.5 phi_prev0 0.61 p_prev0 1e-06\n"


def fake_deck(monkeypatch, bisections: int) -> list[list[str]]:
    """Replace LAMMPS by a deck that asks for ``bisections`` bisections, then ends; returns
    the list the commands of its runs are appended to."""
    runs: list[list[str]] = []

    def run_lammps(cmd, env, cwd, poll_s=0.5):
        runs.append(cmd)
        (cwd / cmd[cmd.index("-log") + 1]).write_text("LAMMPS (fake)\n")
        if len(runs) <= bisections:
            (cwd / "bisect.txt").write_text(BISECT)
        return 0

    monkeypatch.setattr(packing_step, "run_lammps", run_lammps)
    return runs


def ladder(tmp_path, bisections: int, monkeypatch):
    runs = fake_deck(monkeypatch, bisections)
    (tmp_path / "final.restart").write_text("restart")
    (tmp_path / "jamming_point.in").write_text("# deck")
    out = run_ladder(tmp_path / "work", tmp_path / "final.restart", {"N": 10}, LAMMPS,
                     sp="sp1", deck=tmp_path / "jamming_point.in")  # fmt: skip
    return out, runs


def test_a_ladder_that_stops_asking_for_bisections_is_complete(tmp_path, monkeypatch):
    (wall, complete), runs = ladder(tmp_path, 2, monkeypatch)
    assert complete is True and wall >= 0
    assert len(runs) == 3
    # the runs after the first resume from the last jammed rung with the deck's values
    for cmd in runs[1:]:
        assert "jammed.restart" in cmd and "resume_phi" in cmd and "0.6" in cmd
    assert "jammed.restart" not in runs[0]


def test_a_ladder_still_bisecting_at_the_limit_says_it_is_incomplete(tmp_path, monkeypatch, caplog):
    (_, complete), runs = ladder(tmp_path, MAX_BISECTIONS + 5, monkeypatch)
    assert complete is False
    assert len(runs) == MAX_BISECTIONS + 1  # the first run and MAX_BISECTIONS bisections
    assert "bisection incomplete" in caplog.text and "sp1" in caplog.text
    # exactly at the limit: the last bisection's run ends the ladder, complete
    (_, complete), runs = ladder(tmp_path, MAX_BISECTIONS, monkeypatch)
    assert complete is True and len(runs) == MAX_BISECTIONS + 1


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


@pytest.mark.parametrize("bisected", [True, False])
def test_the_record_says_whether_the_bisection_is_complete(bisected):
    kwargs = dict(min_rungs=3, wall_s=1.0, settings={}, criteria={})
    rec = ladder_record("sp1", rungs(), bisected=bisected, **kwargs)
    assert rec["bisection_complete"] is bisected
    assert ("bisection incomplete" in rec["method"]) is not bisected
    # the fits are the same either way
    default = ladder_record("sp1", rungs(), **kwargs)
    assert default["bisection_complete"] is True
    assert rec["phi_J"] == default["phi_J"] and rec["phi_unjammed"] == default["phi_unjammed"]
