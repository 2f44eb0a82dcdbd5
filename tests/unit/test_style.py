"""The checks this ecosystem's users run, held by the test suite: ruff on the package."""

import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PATHS = ["analysis", "tests", "workflow/scripts", "benchmarks"]


def ruff(tool, *args):
    exe = tool("ruff")
    assert exe, "ruff is not installed (pip install -e '.[test]')"
    return subprocess.run([exe, *args, *PATHS], cwd=ROOT, capture_output=True, text=True)


def test_ruff_lint(tool):
    proc = ruff(tool, "check")
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_ruff_format(tool):
    proc = ruff(tool, "format", "--check")
    assert proc.returncode == 0, proc.stdout + proc.stderr
