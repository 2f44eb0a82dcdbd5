"""The tests in this folder run snakemake or LAMMPS: each carries the ``workflow`` marker
(``pytest -m "not workflow"`` runs the unit tests alone, in tests/unit)."""

from pathlib import Path

import pytest

HERE = Path(__file__).parent


def pytest_collection_modifyitems(config, items):
    for item in items:
        if HERE in Path(item.path).parents:
            item.add_marker(pytest.mark.workflow)
