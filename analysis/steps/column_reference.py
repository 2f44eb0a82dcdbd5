"""Step ``column_reference``: docs/columns.md and the report captions of the tables
(workflow/report/<table>.rst), from the table declarations of ``analysis.tables``."""

from __future__ import annotations

from pathlib import Path

from analysis.io import atomic_output
from analysis.tables import TABLES
from analysis.tables import column_reference as reference


def _write(text: str, path) -> None:
    with atomic_output(Path(path), checksum=False) as tmp:
        Path(tmp).write_text(text)


def column_reference(columns, captions=()) -> None:
    """Write the column reference to ``columns`` and each caption in ``captions`` (a
    ``<table>.rst`` path: ``TABLES[<table>].caption()``)."""
    _write(reference(), columns)
    for path in captions:
        _write(TABLES[Path(path).stem].caption(), path)
