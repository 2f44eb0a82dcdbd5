"""The tests in this folder run snakemake or LAMMPS: each carries the ``workflow`` marker
(``pytest -m "not workflow"`` runs the unit tests alone, in tests/unit)."""

import pytest


def pytest_collection_modifyitems(config, items):
    here = str(__file__).rsplit("/", 1)[0]
    for item in items:
        if str(item.fspath).startswith(here + "/"):
            item.add_marker(pytest.mark.workflow)
