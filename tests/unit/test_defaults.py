"""One home for every default: the config schema.

- The schema's defaults are the default campaign: an empty config validates to the same
  sweep as ``config.yaml``.
- ``config.yaml`` holds only what a user changes (the sweep, results_dir), and the settings
  objects the steps receive hold the schema's defaults.
- The ``index`` defaults of ``lammps_inputs/jam.in`` (kept for standalone LAMMPS use) equal
  what the workflow passes for the schema's default state point.
- No step module carries its own table of defaults.
"""

from __future__ import annotations

import copy
import dataclasses
import importlib
import math
import pkgutil
from pathlib import Path

import yaml

import analysis.steps
from analysis.campaign import (
    gas_params,
    load_schema,
    packing_params,
    state_points,
    validate_config,
)
from analysis.steps.packing import deck_index_defaults

ROOT = Path(__file__).resolve().parents[2]
DECK = ROOT / "lammps_inputs" / "jam.in"


def _default_config() -> dict:
    return validate_config({})


def _user_config() -> dict:
    return yaml.safe_load((ROOT / "config.yaml").read_text())


def test_schema_defaults_are_the_default_campaign():
    from_schema = _default_config()
    from_file = validate_config(copy.deepcopy(_user_config()))
    assert from_schema == from_file
    assert list(state_points(from_schema)) == list(state_points(from_file))
    assert len(state_points(from_schema)) == 10


def test_config_yaml_holds_only_what_a_user_changes():
    """config.yaml holds the sweep and results_dir; every other default is the schema's."""
    assert set(_user_config()) <= {"results_dir", "sweep"}


def test_steps_receive_the_schema_defaults():
    """The rules pass a config section whole; its settings object, built from the validated
    empty config, holds the schema's defaults and nothing of its own."""
    from analysis.equation_of_state import EOSSettings
    from analysis.fluctuations import FluctuationSettings
    from analysis.shannon import ShannonSettings

    schema = load_schema()["properties"]
    for section, settings in {
        "equation_of_state": EOSSettings,
        "fluctuations": FluctuationSettings,
        "shannon": ShannonSettings,
    }.items():
        built = dataclasses.asdict(settings.from_config(_default_config()[section]))
        built = {k: list(v) if isinstance(v, tuple) else v for k, v in built.items()}
        defaults = {k: p["default"] for k, p in schema[section]["properties"].items()}
        assert built == {k: defaults[k] for k in built}, section


def _equal(deck_value: str, value) -> bool:
    if isinstance(value, bool):
        return int(deck_value) == int(value)
    try:
        return math.isclose(float(deck_value), float(value), rel_tol=1e-12)
    except ValueError:
        return deck_value == str(value)


def test_deck_index_defaults_equal_the_schema():
    config = _default_config()
    first = next(iter(state_points(config).values()))
    passed = packing_params(config, first)["deck"]
    index = deck_index_defaults(DECK)
    missing = sorted(set(passed) - set(index))
    assert not missing, f"-var keys without an index default in jam.in: {missing}"
    wrong = {k: (index[k], v) for k, v in passed.items() if not _equal(index[k], v)}
    assert not wrong, f"jam.in index default != schema default (deck, schema): {wrong}"


def test_gas_deck_index_defaults_equal_the_schema():
    """lammps_inputs/gas.in (rule gas) has an index default for every -var of the gas, equal
    to what the workflow passes for the schema's default state point."""
    config = _default_config()
    passed = gas_params(config, next(iter(state_points(config).values())))["gas"]
    index = deck_index_defaults(DECK.with_name("gas.in"))
    assert not sorted(set(passed) - set(index))
    wrong = {k: (index[k], v) for k, v in passed.items() if not _equal(index[k], v)}
    assert not wrong, f"gas.in index default != schema default (deck, schema): {wrong}"


def test_every_schema_key_has_a_default_and_a_description():
    def walk(node, path):
        for key, sub in node.get("properties", {}).items():
            where = f"{path}.{key}" if path else key
            if where != "external_packings":
                assert "default" in sub, f"{where}: no default in the schema"
            assert sub.get("description"), f"{where}: no description in the schema"
            if sub.get("type") == "object":
                walk(sub, where)

    walk(load_schema(), "")


def test_no_step_module_keeps_its_own_defaults():
    for info in pkgutil.iter_modules(analysis.steps.__path__):
        module = importlib.import_module(f"analysis.steps.{info.name}")
        assert not hasattr(module, "DEFAULTS"), f"analysis.steps.{info.name}.DEFAULTS"
