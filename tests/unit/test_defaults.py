"""One home for every default: the config schema.

- The schema's defaults are the default campaign: an empty config validates to the same
  sweep as ``config.yaml``.
- ``config.yaml`` holds only what a user changes (the sweep, results_dir), and the settings
  objects the steps receive hold the schema's defaults.
- The ``index`` defaults of ``lammps_inputs/jam.in`` and ``gas.in`` (kept for standalone
  LAMMPS use) are generated from the schema by rule ``deck_defaults``: the committed decks
  are what it writes.
- No step module carries its own table of defaults.
"""

from __future__ import annotations

import copy
import dataclasses
import importlib
import pkgutil
from pathlib import Path

import pytest
import yaml

import analysis.steps
from analysis.campaign import (
    load_schema,
    state_points,
    validate_config,
)
from analysis.steps.deck_defaults import render_index_defaults, schema_index_defaults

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


@pytest.mark.parametrize("name", ["jam.in", "gas.in", "jamming_point.in"])
def test_the_decks_index_defaults_are_what_rule_deck_defaults_writes(name):
    """The index defaults of jam.in and gas.in are generated from the schema (rule
    deck_defaults): the committed deck is what the rule writes, an index default for every
    -var the workflow passes, each equal to the schema's default state point's value."""
    text = (DECK.parent / name).read_text()
    values = schema_index_defaults()[name]
    assert render_index_defaults(text, values, name) == text, (
        f"lammps_inputs/{name} is not what rule deck_defaults writes: run "
        "`snakemake deck_defaults --cores 1` from the repository"
    )


def test_render_index_defaults_sets_a_changed_default_and_names_missing_ones():
    deck = (
        "variable N            index 3000       # number of grains\n"
        "variable skin_d       index 0.1        # skin\n"
        "variable Gamma        index 1.0e-4     # rate\n"
        "variable gas         index fluid      # rest | fluid\n"
    )
    same = {"N": 3000, "skin_d": 0.1, "Gamma": 1e-4, "gas": "fluid"}
    assert render_index_defaults(deck, same, "d.in") == deck  # equal values keep their text
    out = render_index_defaults(deck, {**same, "skin_d": 0.25, "gas": "rest"}, "d.in")
    assert out.splitlines()[1] == "variable skin_d       index 0.25       # skin"
    assert out.splitlines()[3] == "variable gas         index rest       # rest | fluid"
    assert out.splitlines()[0] == deck.splitlines()[0]
    with pytest.raises(ValueError, match=r"d.in: .*\['dt_t0'\]"):
        render_index_defaults(deck, {**same, "dt_t0": 0.5}, "d.in")


def test_a_deck_value_is_compared_as_packing_reads_it():
    """render_index_defaults reads both sides as analysis.steps.packing.var_value does: a
    flag True is the deck's 1, numbers agree to 1e-12, a number and a word differ."""
    deck = "variable flag index 1\nvariable x index 2.0e-4\n"
    assert render_index_defaults(deck, {"flag": True, "x": 2e-4 * (1 + 1e-14)}, "d.in") == deck
    out = render_index_defaults(deck, {"flag": "on", "x": "2.0e-4"}, "d.in")
    assert out == "variable flag index on\nvariable x index 2.0e-4\n"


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
