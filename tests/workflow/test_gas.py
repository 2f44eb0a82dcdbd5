"""The initial gas (protocol.gas, lammps_inputs/gas_*.in): tiny real LAMMPS runs.

- fluid at phi_i = 0.55, above the freezing density 0.494: built at fluid_phi_start and
  compressed without friction, it must stay an amorphous, homogeneous fluid (Q6 far below
  FCC's 0.5745, S(k_min) far below the ~1 of random points) and then jam; its S_kmin and
  Q6 are recorded in summary.json and reach packings.csv through the homogeneity step.
- agitated: the Langevin thermostat holds the grains at agitate_speed during the first
  compression and is off afterwards.
"""

import copy
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from analysis.campaign import packing_params, state_points, validate_config
from analysis.io import read_json
from analysis.steps.characterise import characterise, characterise_criteria
from analysis.steps.homogeneity import homogeneity
from analysis.steps.packing import packing, packings_table

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.workflow


def _config(gas: str, phi_i: float, **protocol) -> dict:
    with open(ROOT / "config.yaml") as fh:
        cfg = yaml.safe_load(fh)
    cfg["sweep"].update({"N": 300, "mu": [0.0], "Gamma": [1e-3], "phi_i": [phi_i], "seeds": [2]})
    # A short equilibration (units of d / fluid_speed) keeps the runs to seconds; above
    # fluid_phi_start the compression and stretch are the schema's (0.2 + 0.2 d / v).
    cfg["protocol"] = {"gas": gas, "fluid_time": 10, **protocol}
    return validate_config(cfg)


def _run(tmp_path, cfg):
    ((sp_id, sp),) = state_points(cfg).items()
    params = packing_params(cfg, sp)
    out = tmp_path / "packing" / sp_id
    packing(out, tmp_path / "work", sp_id, params, cfg["lammps"])
    # the packing's record with its characterisation (rule characterise)
    summary = characterise(out / "final.dump", out / "contacts.dump", out / "summary.json",
                           out.parent / f"{sp_id}.characterise.json",
                           characterise_criteria(cfg, sp_id))  # fmt: skip
    return sp_id, out, summary


def test_fluid_gas_above_freezing(tmp_path):
    cfg = _config("fluid", 0.55)
    sp_id, out, s = _run(tmp_path, cfg)
    gas = s["gas"]
    assert gas["snapshots"] == cfg["protocol"]["gas_snapshots"] == 10
    assert len(gas["per_snapshot"]) == 10
    # Amorphous: FCC has Q6 = 0.5745; a 300-grain fluid has ~0.02 (random points) to
    # ~0.1 (dense-fluid local order). Homogeneous: random points have S(k_min) ~ 1, the
    # hard-sphere fluid at 0.55 ~0.014 at these wave vectors (Percus-Yevick).
    assert 0 < gas["Q6"] < 0.2
    assert 0 < gas["S_kmin"] < 0.1
    assert max(r["Q6"] for r in gas["per_snapshot"]) < 0.25
    # then it jams, denser than the fluid it came from (frictionless: near RCP)
    assert 0.60 < s["phi"] < 0.66 and 5.5 < s["Z"] < 6.5
    assert s["params"]["deck"]["gas"] == "fluid"

    # homogeneity step: the packing's own S_kmin and Q6, the plateau of the fluctuation
    # record, the gas columns; then merged into packings.csv
    density = tmp_path / "density.json"
    density.write_text(json.dumps({"plateau": 1.07, "plateau_err": 0.12}))
    record = tmp_path / "homogeneity.json"
    homogeneity(out / "final.dump", out / "contacts.dump", out / "summary.json", density, record)
    rec = read_json(record)
    assert rec["sp"] == sp_id and rec["n_k"] == 61
    assert 0 < rec["S_kmin"] < 0.1 and 0 < rec["Q6"] < 0.2
    assert rec["plateau"] == 1.07 and rec["plateau_err"] == 0.12
    assert rec["gas"] == "fluid" and rec["gas_S_kmin"] == pytest.approx(gas["S_kmin"])
    assert rec["gas_snapshots"] == 10
    density.write_text(json.dumps({}))  # a record without a plateau gives NaN
    homogeneity(out / "final.dump", out / "contacts.dump", out / "summary.json", density, record)
    assert np.isnan(read_json(record)["plateau"]) and np.isnan(read_json(record)["plateau_err"])

    table = tmp_path / "packings.csv"
    packings_table([out.parent / f"{sp_id}.characterise.json"], table, homogeneity=[record])
    row = pd.read_csv(table).iloc[0]
    assert row["id"] == sp_id
    assert row["S_kmin"] == pytest.approx(rec["S_kmin"]) and row["gas"] == "fluid"
    assert row["gas_Q6"] == pytest.approx(gas["Q6"])


def test_fluid_gas_at_the_densest_phi_i(tmp_path):
    # phi_i = 0.62, the schema's maximum for the fluid (the gas at rest stops at 0.6): the
    # fluid compressed from 0.45 in 0.2 d/v is freed of its overlaps at rest, stays
    # amorphous (Q6 far below FCC's 0.5745; 0.043 at N = 300) and jams, frictionless, as
    # an isostatic packing denser than the gas.
    cfg = _config("fluid", 0.62)
    assert packing_params(cfg, next(iter(state_points(cfg).values())))["deck"][
        "fluid_compress_time"
    ] == pytest.approx(0.2)
    _, out, s = _run(tmp_path, cfg)
    assert s["gas"]["snapshots"] == 10 and 0 < s["gas"]["Q6"] < 0.2
    assert 0 < s["gas"]["S_kmin"] < 0.1
    assert 0.62 < s["phi"] < 0.66 and 5.5 < s["Z"] < 6.5
    with pytest.raises(Exception, match="phi_i <= 0.6 for the gas at rest"):
        _config("rest", 0.62)


def test_rest_gas_is_random_points(tmp_path):
    # gas = rest must reach the deck although the deck's own default is the fluid: one
    # configuration of random points with the overlaps removed (S(k_min) 0.2 at N = 200,
    # where k_min d ~ 1; 0.73 at N = 10^4), not the fluid (below 0.1 in the test above),
    # and no fluid stage in the LAMMPS log.
    cfg = _config("rest", 0.4)
    cfg["sweep"].update({"N": 200, "Gamma": [1e-4], "seeds": [3]})
    cfg = validate_config(cfg)
    assert packing_params(cfg, next(iter(state_points(cfg).values())))["deck"]["gas"] == "rest"
    _, out, s = _run(tmp_path, cfg)
    assert s["params"]["deck"]["gas"] == "rest"
    assert s["gas"]["snapshots"] == 1
    assert s["gas"]["S_kmin"] > 0.15
    logs = "".join(p.read_text() for p in (tmp_path / "work").rglob("log.lammps*"))
    assert "FLUID" not in logs and s["phi"] > 0.6


def test_agitated_compression(tmp_path):
    # Thermostat at 0.3 m/s, damping time 10 t0 (far shorter than the ~1000 t0 between
    # dissipative collisions): translations and spins at k T = m v^2 per degree of freedom,
    # e* = E_kin / (N V_g G) = 3 rho v^2 / G, while the compression from phi_i = 0.4 is
    # still a gas; without the thermostat the compression starts from the fluid at rest.
    v = 0.3
    cfg = _config("agitated", 0.4, agitate_speed=v, agitate_damping_time=10)
    cfg["sweep"]["Gamma"] = [1e-4]
    cfg = validate_config(cfg)
    _, out, s = _run(tmp_path / "agitated", cfg)
    mat = cfg["material"]
    e_target = 3 * mat["density"] * v**2 / mat["shear_modulus"]
    assert s["params"]["deck"]["agitate_speed"] == v

    def first_compression(thermo):
        # rows while phi grows, up to the first relaxation at fixed volume
        grows = thermo["phi"].diff().fillna(1) > 0
        end = grows.idxmin() if not grows.all() else len(thermo)
        return thermo.loc[: end - 1], thermo.loc[end:]

    hot, after = first_compression(pd.read_csv(out / "thermo.csv"))
    gas = hot[(hot["phi"] > 0.42) & (hot["phi"] < 0.5)]
    assert len(gas) >= 5
    assert np.median(gas["estar"]) == pytest.approx(e_target, rel=0.3)
    # off once the pressure first exceeded p_max: the gas left to itself cools (inelastic
    # collisions, then the drag of the refinement) and comes to rest
    assert after["estar"].min() < 0.01 * e_target
    assert s["kinetic_energy_star"] < 1e-3 * e_target

    fluid = copy.deepcopy(cfg)
    fluid["protocol"]["gas"] = "fluid"
    _, out_f, s_f = _run(tmp_path / "fluid", validate_config(fluid))
    assert "agitate_speed" not in s_f["params"]["deck"]
    cold, _ = first_compression(pd.read_csv(out_f / "thermo.csv"))
    cold_gas = cold[(cold["phi"] > 0.42) & (cold["phi"] < 0.5)]
    assert np.median(cold_gas["estar"]) < 0.1 * e_target
