"""Shared fixtures."""

import shutil
import sys
from pathlib import Path

import pytest


def _tool(name: str) -> str | None:
    """The console script installed beside this Python (a venv's own), else the PATH one."""
    here = Path(sys.executable).parent / name
    return str(here) if here.is_file() else shutil.which(name)


@pytest.fixture
def tool():
    """``tool("ruff")``: path of a console script of the test environment."""
    return _tool
