"""Config validation and the sweep: good configs pass with defaults, bad ones name the key."""

import copy
import math
import os
import time
from pathlib import Path

import pytest
import yaml

from analysis.campaign import (
    LAMMPS_XMU_MAX,
    ConfigError,
    packing_params,
    state_point_id,
    state_points,
    state_points_stamp,
    validate_config,
)
from analysis.io import STAMP_EPOCH

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def config():
    """config.yaml with the schema's defaults filled in (it holds only the user's keys)."""
    with open(ROOT / "config.yaml") as fh:
        return validate_config(yaml.safe_load(fh))


def test_default_config_is_valid_and_complete(config):
    validate_config(config)
    assert config["sweep"]["N"] > 0
    assert math.isinf(max(config["sweep"]["mu"]))


def test_defaults_are_filled():
    cfg = validate_config({"sweep": {"mu": [0.0]}})
    assert cfg["material"]["shear_modulus"] == pytest.approx(2.9e10)
    assert cfg["material"]["diameter"] == pytest.approx(1e-4)
    assert cfg["sweep"]["N"] == 3000
    assert cfg["jamming"]["p_max"] == pytest.approx(2e-6)
    assert cfg["lammps"]["executable"] == "lmp"


@pytest.mark.parametrize(
    "edit, key, rule",
    [
        (lambda c: c["sweep"].__setitem__("mu", [0.1, -1.0]), "sweep.mu[1]", "minimum"),
        (lambda c: c["sweep"].__setitem__("phi_i", [0.7]), "sweep.phi_i[0]", "maximum"),
        (
            lambda c: c.update(
                sweep=dict(c["sweep"], phi_i=[0.4, 0.62]), protocol=dict(c["protocol"], gas="rest")
            ),
            "sweep.phi_i",
            "phi_i <= 0.6 for the gas at rest",
        ),
        (lambda c: c["material"].__setitem__("diamter", 1e-4), "material", "unknown key"),
        (lambda c: c.__setitem__("sweeps", {}), "<top level>", "unknown key"),
        (lambda c: c["sweep"].__setitem__("N", "many"), "sweep.N", "type"),
        (
            lambda c: c["material"].__setitem__("shear_modulus", "2.9e10"),
            "material.shear_modulus",
            "type",
        ),
        (
            lambda c: c["material"].__setitem__("poisson_ratio", 0.5),
            "material.poisson_ratio",
            "exclusiveMaximum",
        ),
        (lambda c: c["sweep"].__setitem__("Gamma", []), "sweep.Gamma", "minItems"),
        (lambda c: c["jamming"].__setitem__("p_min", 1e-5), "jamming.p_min", "p_min < p_max"),
        (
            lambda c: c["protocol"].__setitem__(
                "timestep_by_Gamma",
                [{"Gamma": 1e-4, "timestep": 0.5}, {"Gamma": 1e-4, "timestep": 0.3}],
            ),
            "protocol.timestep_by_Gamma",
            "one timestep per Gamma",
        ),
        (
            lambda c: c["protocol"].__setitem__(
                "timestep_by_Gamma", [{"Gamma": 1e-4, "timestep": 3.0}]
            ),
            "protocol.timestep_by_Gamma[0].timestep",
            "maximum",
        ),
    ],
)
def test_bad_config_names_key_and_rule(config, edit, key, rule):
    bad = copy.deepcopy(config)
    edit(bad)
    with pytest.raises(ConfigError) as err:
        validate_config(bad)
    msg = str(err.value)
    assert f"'{key}'" in msg
    assert rule in msg


def test_sweep_is_cartesian_product_with_parameter_ids(config):
    config["sweep"].update(
        N=500, mu=[0.0, float("inf")], Gamma=[1e-4, 1e-5], phi_i=[0.4], seeds=[1, 2]
    )
    validate_config(config)
    sps = state_points(config)
    assert len(sps) == 2 * 2 * 1 * 2
    assert "muinf_Gamma1e-05_phii0.4_N500_seed2" in sps
    assert sps["mu0_Gamma0.0001_phii0.4_N500_seed1"] == {
        "mu": 0.0,
        "Gamma": 1e-4,
        "phi_i": 0.4,
        "N": 500,
        "seed": 1,
    }
    assert state_point_id(0.25, 3e-6, 0.55, 10000, 3) == "mu0.25_Gamma3e-06_phii0.55_N10000_seed3"


def test_infinite_friction_maps_to_lammps_cap(config):
    validate_config(config)
    sp = {"mu": float("inf"), "Gamma": 1e-5, "phi_i": 0.4, "N": 100, "seed": 1}
    p = packing_params(config, sp)
    assert p["deck"]["mu"] == LAMMPS_XMU_MAX
    assert math.isinf(p["state_point"]["mu"])
    # the contact and rattler criteria are not LAMMPS parameters (rule characterise)
    assert "analysis" not in p and "force_tol" not in p["deck"]


def test_packing_params_change_only_with_physics(config):
    validate_config(config)
    sp = {"mu": 0.5, "Gamma": 1e-5, "phi_i": 0.4, "N": 100, "seed": 1}
    a = packing_params(config, sp)
    other = copy.deepcopy(config)
    other["lammps"]["mpi_ranks"] = 4  # how it runs, not what it computes
    other["meso"] = {}
    assert packing_params(other, sp) == a
    other["material"]["shear_modulus"] = 3.0e10
    assert packing_params(other, sp) != a


def test_fluid_times_split_at_fluid_phi_start(config):
    """Below fluid_phi_start the fluid is sampled over fluid_sample_time and never compressed;
    above it the deck gets the short compression and the short dense stretch (as its
    fluid_sample_time), and only those packings change when those keys change."""
    proto = config["protocol"]
    assert proto["gas"] == "fluid" and proto["fluid_phi_start"] == 0.45
    loose = {"mu": 0.5, "Gamma": 1e-5, "phi_i": 0.4, "N": 100, "seed": 1}
    at_start = dict(loose, phi_i=0.45)
    dense = dict(loose, phi_i=0.6)
    for sp in (loose, at_start):
        deck = packing_params(config, sp)["deck"]
        assert deck["fluid_sample_time"] == proto["fluid_sample_time"] == 10
        assert "fluid_compress_time" not in deck
    deck = packing_params(config, dense)["deck"]
    assert deck["fluid_compress_time"] == proto["fluid_compress_time"] == 0.2
    assert deck["fluid_sample_time"] == proto["fluid_dense_sample_time"] == 0.2
    before = {k: packing_params(config, sp) for k, sp in (("loose", loose), ("dense", dense))}
    other = copy.deepcopy(config)
    other["protocol"].update(fluid_compress_time=1.0, fluid_dense_sample_time=1.0)
    assert packing_params(other, loose) == before["loose"]
    assert packing_params(other, dense)["deck"]["fluid_sample_time"] == 1.0
    other["protocol"]["gas"] = "rest"
    assert not {k for k in packing_params(other, dense)["deck"] if k.startswith("fluid")}


def test_timestep_by_Gamma_overrides_only_its_rate(config):
    """Only the packings at the listed Gamma get its timestep (and so rerun)."""
    fast = {"mu": 0.5, "Gamma": 1e-4, "phi_i": 0.4, "N": 100, "seed": 1}
    slow = dict(fast, Gamma=1e-5)
    before = {g: packing_params(config, sp) for g, sp in (("fast", fast), ("slow", slow))}
    other = copy.deepcopy(config)
    other["protocol"]["timestep_by_Gamma"] = [{"Gamma": 1.0e-4, "timestep": 0.25}]
    validate_config(other)
    assert packing_params(other, fast)["deck"]["dt_t0"] == 0.25
    assert packing_params(other, slow) == before["slow"]
    assert before["fast"]["deck"]["dt_t0"] == config["protocol"]["timestep"]


def test_timestep_by_Gamma_mu_min_overrides_only_its_frictions(config):
    """An entry with mu_min reaches only the packings at its Gamma with mu >= mu_min; of
    several matching entries the largest mu_min wins; a repeated (Gamma, mu_min) is an
    error that names the key."""
    other = copy.deepcopy(config)
    other["protocol"]["timestep_by_Gamma"] = [
        {"Gamma": 1.0e-5, "timestep": 0.8},
        {"Gamma": 1.0e-5, "mu_min": 1.0, "timestep": 0.5},
        {"Gamma": 1.0e-5, "mu_min": 2.0, "timestep": 0.25},
    ]
    validate_config(other)
    point = {"Gamma": 1e-5, "phi_i": 0.4, "N": 100, "seed": 1}
    dt = {
        mu: packing_params(other, dict(point, mu=mu))["deck"]["dt_t0"]
        for mu in (0.3, 1.0, 2.0, math.inf)
    }
    assert dt == {0.3: 0.8, 1.0: 0.5, 2.0: 0.25, math.inf: 0.25}
    fast = dict(point, Gamma=1e-4, mu=math.inf)
    assert packing_params(other, fast) == packing_params(config, fast)
    other["protocol"]["timestep_by_Gamma"].append({"Gamma": 1.0e-5, "mu_min": 1.0, "timestep": 0.4})
    with pytest.raises(ConfigError, match=r"protocol\.timestep_by_Gamma.*mu_min 1"):
        validate_config(other)


def test_all_config_files_are_valid():
    for path in [ROOT / "config.yaml", *sorted((ROOT / "config").glob("*.yaml"))]:
        with open(path) as fh:
            validate_config(yaml.safe_load(fh))


def _walk(schema, path=""):
    for key, sub in schema.get("properties", {}).items():
        yield f"{path}{key}", sub, key in schema.get("required", [])
        if sub.get("type") == "object":
            yield from _walk(sub, f"{path}{key}.")
        if sub.get("type") == "array" and sub.get("items", {}).get("type") == "object":
            yield from _walk(sub["items"], f"{path}{key}[].")


def test_schema_describes_defaults_and_bounds_every_key():
    from analysis.campaign import load_schema

    schema = load_schema()
    assert schema["additionalProperties"] is False
    problems = []
    for key, sub, required in _walk(schema):
        if not sub.get("description"):
            problems.append(f"{key}: no description")
        if "default" not in sub and not required:
            problems.append(f"{key}: no default")
        kind = sub.get("type")
        if isinstance(kind, list):  # e.g. [number, "null"]
            kind = next(k for k in kind if k != "null")
        if kind == "object" and sub.get("additionalProperties", True) is not False:
            problems.append(f"{key}: object without additionalProperties: false")
        # friction is the one quantity allowed to be infinite (mu = .inf)
        upper = {"maximum", "exclusiveMaximum"} & set(sub) or key.endswith(".mu")
        if kind in ("number", "integer") and not (
            {"minimum", "exclusiveMinimum"} & set(sub) and upper
        ):
            problems.append(f"{key}: {kind} without lower and upper bound")
        items = sub.get("items", {})
        if (
            kind == "array"
            and items.get("type") in ("number", "integer")
            and not ({"minimum", "exclusiveMinimum"} & set(items))
        ):
            problems.append(f"{key}: array of {items['type']} without a lower bound")
    assert not problems, "\n".join(problems)


def test_extra_sweeps_add_state_points_once():
    cfg = validate_config(
        {
            "sweep": {
                "N": 500,
                "mu": [0.0, float("inf")],
                "Gamma": [1e-4],
                "phi_i": [0.4],
                "seeds": [1],
                "extra": [{"mu": [0.0], "Gamma": [1e-4, 1e-5], "phi_i": [0.4], "seeds": [1, 2]}],
            }
        }
    )
    sps = state_points(cfg)
    assert len(sps) == 2 + 4 - 1  # mu0_Gamma1e-4_seed1 is in both products
    assert "mu0_Gamma1e-05_phii0.4_N500_seed2" in sps
    assert list(sps)[:2] == [
        "mu0_Gamma0.0001_phii0.4_N500_seed1",
        "muinf_Gamma0.0001_phii0.4_N500_seed1",
    ]
    bad = {"sweep": {"extra": [{"mu": [-1.0], "Gamma": [1e-4], "phi_i": [0.4], "seeds": [1]}]}}
    with pytest.raises(ConfigError, match=r"sweep\.extra\[0\]\.mu\[0\]"):
        validate_config(bad)


def test_state_points_stamp_is_rewritten_and_dated_now_only_when_the_set_changes(tmp_path):
    """First written dated 1970 (nothing to compare with); the same set in another order (or
    a fresh clone, which re-parses the workflow) leaves it alone; an added state point
    rewrites it dated now, so that the rules tabulating all state points rerun."""
    ids = ["muinf_Gamma0.0001_phii0.4_N500_seed1", "mu0_Gamma0.0001_phii0.4_N500_seed1"]
    stamp = state_points_stamp(tmp_path, ids)
    assert stamp == tmp_path / "campaign" / "state_points.txt"
    assert stamp.read_text().splitlines() == sorted(ids)
    assert stamp.stat().st_mtime == STAMP_EPOCH
    state_points_stamp(tmp_path, ids[::-1])
    assert stamp.stat().st_mtime == STAMP_EPOCH
    before = time.time()
    state_points_stamp(tmp_path, [*ids, "mu0_Gamma0.0001_phii0.4_N500_seed2"])
    assert len(stamp.read_text().splitlines()) == 3
    assert stamp.stat().st_mtime >= before - 1
    os.utime(stamp, (STAMP_EPOCH, STAMP_EPOCH))
    state_points_stamp(tmp_path, ids)  # a state point removed: the tables shrink
    assert stamp.read_text().splitlines() == sorted(ids)
    assert stamp.stat().st_mtime >= before - 1
    assert list((tmp_path / "campaign").iterdir()) == [stamp]  # no temporary file left
