"""Step ``deck_defaults``: the ``index`` defaults of the LAMMPS decks, from the schema.

The workflow passes every deck variable by ``-var``; the decks keep ``variable <name> index
<value>`` lines only so that they can be run by hand, as LAMMPS users expect
(``lmp -in jam.in``). Those values are generated here, not kept in sync by hand: they are
what the workflow passes for the schema's default state point (``schema_index_defaults``:
``analysis.campaign.packing_params`` for jam.in, ``gas_params`` for gas.in).

``render_index_defaults`` sets each value; a value the deck already spells (numerically
equal, or the same text) keeps its spelling and its alignment, so a deck whose defaults are
the schema's is left byte-identical (its sha256, which stamps every packing, unchanged).
Rule ``deck_defaults`` writes the decks; ``tests/unit/test_defaults.py`` checks that the
committed decks are what it writes. Of jamming_point.in, the values that are config
defaults (``analysis.steps.jamming_point.LADDER_SETTINGS``) are generated; its other index
values stand for a packing's contact law (its summary.json) and its own constants (the
Hertz first guess, the step fractions), not for config defaults.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from analysis.io import atomic_output
from analysis.steps.packing import DECK, GAS_DECK, var_value

_INDEX = re.compile(r"^(variable\s+(\w+)\s+index\s+)(\S+)", re.MULTILINE)


def schema_index_defaults() -> dict[str, dict[str, Any]]:
    """{deck file name: {variable: value}}: the -var values of the schema's default state
    point, jam.in's (the packing's deck params) and gas.in's (the gas's), and the ladder
    settings jamming_point.in takes from config ``jamming_point`` (``LADDER_SETTINGS``)."""
    from analysis.campaign import gas_params, packing_params, state_points, validate_config
    from analysis.steps.jamming_point import DECK as LADDER_DECK
    from analysis.steps.jamming_point import LADDER_SETTINGS

    config = validate_config({})
    first = next(iter(state_points(config).values()))
    ladder = config["jamming_point"]
    return {
        DECK.name: packing_params(config, first)["deck"],
        GAS_DECK.name: gas_params(config, first)["gas"],
        LADDER_DECK.name: {k: ladder[k] for k in LADDER_SETTINGS},
    }


def _same(text: str, value: Any) -> bool:
    """Whether the deck's index value ``text`` already is ``value``: both read as
    ``analysis.steps.packing.var_value``, numbers equal to 1e-12 relative, else the same
    text."""
    a, b = var_value(text), var_value(value)
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-12)
    return a == b


def _spell(value: Any) -> str:
    """As ``analysis.steps.packing.lammps_command`` passes it by -var (a flag as 0 or 1)."""
    if isinstance(value, bool):
        return str(int(value))
    return repr(value) if isinstance(value, float) else str(value)


def render_index_defaults(text: str, values: Mapping[str, Any], name: str) -> str:
    """``text`` (a deck) with the value of each ``variable <k> index <v>`` line set to
    ``values[k]``; lines of other variables are kept. Raises ``ValueError`` naming the deck
    and every key of ``values`` without an index line."""
    missing = sorted(set(values) - {m.group(2) for m in _INDEX.finditer(text)})
    if missing:
        raise ValueError(f"{name}: -var keys without an index default: {missing}")

    out = []
    for line in text.splitlines(keepends=True):
        m = _INDEX.match(line)
        if not m or m.group(2) not in values or _same(m.group(3), values[m.group(2)]):
            out.append(line)
            continue
        new, rest = m.group(1) + _spell(values[m.group(2)]), line[m.end() :]
        # keep the comment column: take the change in length out of the blanks that follow
        shift = len(new) - m.end()
        if shift > 0 and rest.startswith(" " * (shift + 1)):
            rest = rest[shift:]
        elif shift < 0 and rest.startswith(" "):
            rest = " " * -shift + rest
        out.append(new + rest)
    return "".join(out)


def deck_defaults(decks, texts: Mapping[str, str] | None = None) -> None:
    """Step ``deck_defaults``: write each deck of ``decks`` (paths named jam.in or gas.in)
    with the schema's index defaults. ``texts``: {name: the deck's text as it was} (the rule
    reads it before Snakemake removes its outputs); default: read from ``decks``."""
    values = schema_index_defaults()
    for path in map(Path, decks):
        text = texts[path.name] if texts is not None else path.read_text()
        new = render_index_defaults(text, values[path.name], path.name)
        with atomic_output(path, checksum=False) as tmp:
            Path(tmp).write_text(new)
