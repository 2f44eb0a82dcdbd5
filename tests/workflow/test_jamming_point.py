"""The jamming point p -> 0 (analysis.jamming_point, step jamming_point) and the loose-end
knobs of the compression (jam.in section 3): analytic cases, then tiny real runs."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from analysis.campaign import packing_params, state_points, validate_config
from analysis.fluctuations import homogeneous
from analysis.io import read_json, read_lammps_dump
from analysis.jamming_point import fit_ladder, jamming_bracket, jamming_point, power_law_limit
from analysis.packing import coordination_rules
from analysis.steps.jamming_point import jamming_point as jamming_point_step
from analysis.steps.packing import packing

ROOT = Path(__file__).resolve().parents[2]


# ---- analytic ------------------------------------------------------------------------


def test_hertz_ladder_gives_its_limits_exactly():
    p = np.geomspace(1e-5, 1e-7, 5)
    phi = 0.555 + 2.0 * p ** (2 / 3)
    z = 3.9 + 5.0 * p ** (1 / 3)
    fit = jamming_point(p, phi, {"Z": z})
    assert fit["phi_J"] == pytest.approx(0.555, abs=1e-12)
    assert fit["phi_J_c"] == pytest.approx(2.0, rel=1e-8)
    assert fit["Z_J"] == pytest.approx(3.9, abs=1e-10)
    assert fit["phi_J_sys"] == pytest.approx(0.0, abs=1e-12)  # leave-one-out: no change
    assert fit["phi_exponent_free"] == pytest.approx(2 / 3, abs=1e-3)
    assert fit["phi_J_free"] == pytest.approx(0.555, abs=1e-7)
    assert "5 unloading rungs" in fit["method"]


def test_ladder_error_covers_the_truth_and_too_few_rungs_is_nan():
    rng = np.random.default_rng(2)
    p = np.geomspace(1e-5, 1e-7, 6)
    hits = []
    for _ in range(200):
        phi = 0.55 + 2.0 * p ** (2 / 3) + 2e-6 * rng.standard_normal(p.size)
        f = power_law_limit(p, phi, 2 / 3)
        hits.append(abs(f["limit"] - 0.55) < f["limit_err"])
    assert 0.55 < np.mean(hits) < 0.85
    fit = jamming_point(p[:2], 0.55 + p[:2] ** (2 / 3))
    assert math.isnan(fit["phi_J"]) and fit["method"].startswith("no fit: 2")


def test_both_rattler_rules_on_a_chain_and_a_cluster():
    # a tetrahedron (each grain 3 contacts) plus a pendant grain with one contact
    pairs = np.array([[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3], [3, 4]])
    z = coordination_rules(pairs, 6)  # grain 5 has no contact
    assert z["Z_rattler2"] == pytest.approx(3.0)  # the pendant and the lone grain go
    assert z["rattler_fraction_rattler2"] == pytest.approx(2 / 6)
    assert math.isnan(z["Z_rattler4"]) and z["rattler_fraction_rattler4"] == 1.0


def test_homogeneity_rule_against_the_extensive_plateau():
    out = homogeneous([0.90, 1.30, 1.30, 0.60, np.nan], [0.1, 0.1, 0.2, 0.1, 0.1], 10_000, 2.0)
    assert out[:4].tolist() == [1.0, 0.0, 1.0, 1.0] and math.isnan(out[4])


# ---- tiny real runs -------------------------------------------------------------------


def tiny_config(compression=None, **sweep):
    with open(ROOT / "config.yaml") as fh:
        cfg = yaml.safe_load(fh)
    cfg["sweep"].update(
        {"N": 200, "mu": [float("inf")], "Gamma": [1e-4], "phi_i": [0.3], "seeds": [5], **sweep}
    )
    cfg["jamming"] = {"max_refinements": 200}
    if compression:
        cfg["compression"] = compression
    return validate_config(cfg)


def make(tmp, compression=None, **sweep):
    cfg = tiny_config(compression, **sweep)
    ((sp_id, sp),) = state_points(cfg).items()
    s = packing(tmp / "out", tmp / "work", sp_id, packing_params(cfg, sp), cfg["lammps"])
    return cfg, sp_id, s, tmp / "out"


@pytest.fixture(scope="module")
def plain(tmp_path_factory):
    return make(tmp_path_factory.mktemp("plain"))


def test_knobs_off_leave_the_deck_variables_as_without_them():
    cfg = tiny_config()
    ((_, sp),) = state_points(cfg).items()
    deck = packing_params(cfg, sp)["deck"]
    assert not {"compress_drag", "ke_cap", "friction_phi"} & set(deck)
    on = tiny_config({"drag_collision_times": 3, "ke_cap": 1e-4, "friction_phi": 0.5})
    deck = packing_params(on, next(iter(state_points(on).values())))["deck"]
    assert (deck["compress_drag"], deck["ke_cap"], deck["friction_phi"]) == (3, 1e-4, 0.5)


def _compression_ke(out):
    th = pd.read_csv(out / "thermo.csv")
    return th[(th["phi"] > 0.35) & (th["phi"] < 0.5)]["estar"].mean()


def test_drag_during_compression_takes_out_kinetic_energy(plain, tmp_path):
    cfg, sp_id, s, out = plain
    _, _, s_drag, out_drag = make(tmp_path, {"drag_collision_times": 1.0})
    assert _compression_ke(out_drag) < 0.5 * _compression_ke(out)  # measured: 0.35
    assert 0.52 < s_drag["phi_lammps"] < 0.62


def test_kinetic_energy_cap_holds_the_deformation(plain, tmp_path):
    cfg, sp_id, s, out = plain
    cap = 1e-4
    _, _, s_cap, out_cap = make(tmp_path, {"ke_cap": cap})
    th = pd.read_csv(out_cap / "thermo.csv")
    held = (th["phi"].diff() == 0) & (th["phi"] < 0.5)
    assert held.sum() > 10  # fixed-volume stretches inside the compression
    assert s_cap["md_steps"] > s["md_steps"]  # holding costs steps
    # e* = E_kin/(N V_g G) is kept at the cap, ke_cap (6/pi) p_max in the gas (the
    # pressure is below p_max there), while the uncapped compression goes well above it
    lim = cap * 6 / np.pi * cfg["jamming"]["p_max"]
    plain_th = pd.read_csv(out / "thermo.csv")
    assert plain_th[plain_th["phi"] < 0.5]["estar"].max() > 5 * lim
    assert th[th["phi"] < 0.5]["estar"].max() < 1.5 * lim


def test_late_friction_switches_on_at_its_phi(plain, tmp_path, capfd):
    import re

    _, _, s_plain, _ = plain
    cfg, sp_id, s, out = make(tmp_path, {"friction_phi": 0.5})
    screen = capfd.readouterr().out  # the LAMMPS screen output of the packing step
    on = [float(x) for x in re.findall(r"FRICTION ON: xmu = \S+ from phi = ([0-9.]+)", screen)]
    assert len(on) == 1 and 0.5 <= on[0] < 0.501  # once, at the first check past 0.5
    assert s["phi_lammps"] != s_plain["phi_lammps"]  # another packing
    _, con = read_lammps_dump(out / "contacts.dump")
    assert (con["ft"] > 0).mean() > 0.5  # and it is frictional


def run_ladder(plain, tmp_path, settings=None, deck=None) -> dict:
    """The jamming_point step on the tiny packing of ``plain``, in tmp_path (jp.json,
    ladder.csv, work/): the config's ladder settings unless ``settings``, the packing's
    force tolerance with the < 2 contacts rattler rule, the deck of the repository unless
    ``deck``. Returns the record."""
    cfg, sp_id, _, out = plain
    crit = {"force_tol": cfg["jamming"]["force_tol"], "min_contacts": 2}
    return jamming_point_step(
        out / "final.restart", out / "summary.json", tmp_path / "jp.json",
        tmp_path / "ladder.csv", sp=sp_id,
        settings=settings if settings is not None else copy.deepcopy(cfg["jamming_point"]),
        criteria=crit, lammps=cfg["lammps"], work_dir=tmp_path / "work",
        **({"deck": deck} if deck is not None else {}),
    )  # fmt: skip


def test_jamming_point_of_a_tiny_frictional_packing(plain, tmp_path):
    cfg, sp_id, s, out = plain
    # a loading branch to 1e-5 first (the default has none)
    settings = {**copy.deepcopy(cfg["jamming_point"]), "p_stop": 3e-8, "rungs_per_decade": 3,
                "p_top": 1e-5}  # fmt: skip
    rec = run_ladder(plain, tmp_path, settings)
    lad = pd.read_csv(tmp_path / "ladder.csv")
    # rung 0 is the packing itself, restored with its tangential contact history: the same
    # pressure and the same (small) net force as when it was jammed
    r0 = lad.iloc[0]
    assert r0["phi"] == pytest.approx(s["phi_lammps"], rel=1e-9)
    assert r0["pstar"] == pytest.approx(s["pstar"], rel=1e-3)
    assert r0["fstar"] == pytest.approx(s["net_force_star"], rel=1e-2)
    assert set(lad["branch"]) == {"load", "unload"} and lad["pstar"].max() > 3e-6
    unload = lad[lad["branch"] == "unload"]
    assert unload["pstar"].is_monotonic_decreasing and unload["phi"].is_monotonic_decreasing
    assert rec["n_rungs"] >= 3 and rec["phi_J"] < unload["phi"].min()
    assert s["phi_lammps"] - rec["phi_J"] < 2e-3
    assert abs(rec["phi_exponent_free"] - 2 / 3) < 0.25  # Hertz, not imposed
    assert 3.3 < rec["Z_J"] <= unload["Z"].max() + 1e-9
    assert rec["phi_J_err"] < 1e-4 and rec["jamming_point_wall_s"] > 0
    assert not (tmp_path / "work").exists()


def test_unjamming_above_the_extrapolation_widens_the_systematic():
    p = np.geomspace(1e-5, 1e-6, 4)
    lad = pd.DataFrame({"branch": "unload", "pstar": np.append(p, 1e-10),
                        "phi": np.append(0.58 + 2 * p ** (2 / 3), 0.5802),
                        "settled": True, "Z": 4.0, "Z_rattler2": 4.0,
                        "Z_rattler4": np.nan})  # fmt: skip
    lad["jammed"] = lad["pstar"] >= 1e-9
    fit = fit_ladder(lad, min_rungs=3)
    assert fit["phi_J"] == pytest.approx(0.58, abs=1e-10) and fit["phi_unjammed"] == 0.5802
    assert fit["phi_J_sys"] == pytest.approx(2e-4, rel=1e-6) and "unjammed" in fit["method"]


def test_too_few_rungs_bracket_phi_J_between_the_last_jammed_and_the_unjammed_rung():
    """Two settled unloading rungs (a packing that unjams within two rungs of its own
    pressure, as mu = 0.3 at Gamma = 1e-5 from a dilute gas did): no fit, but phi_J lies
    between the lowest jammed rung and the rung that unjammed, and Z_J is undefined."""
    assert jamming_bracket(0.5745, 0.5743) == pytest.approx({"phi_J": 0.5744, "phi_J_sys": 1e-4})
    assert np.isnan(jamming_bracket(0.5743, 0.5745)["phi_J"])  # unjammed above jammed
    assert np.isnan(jamming_bracket(0.5745, np.nan)["phi_J"])  # never unjammed
    lad = pd.DataFrame({"branch": ["load", "unload", "unload", "unload"],
                        "pstar": [8e-6, 3.9e-6, 1.9e-6, 2e-10],
                        "phi": [0.57504, 0.57466, 0.57447, 0.57437],
                        "settled": True, "Z": [4.85, 4.75, 4.66, 2.65],
                        "Z_rattler2": [4.85, 4.75, 4.66, 2.65],
                        "Z_rattler4": np.nan})  # fmt: skip
    lad["jammed"] = lad["pstar"] >= 1e-9
    fit = fit_ladder(lad, min_rungs=3)
    assert fit["phi_J"] == pytest.approx((0.57447 + 0.57437) / 2, abs=1e-12)
    assert fit["phi_J_sys"] == pytest.approx(5e-5, rel=1e-6) and "bracketed" in fit["method"]
    assert np.isnan(fit["Z_J"]) and np.isnan(fit["phi_J_err"])


def test_a_ladder_whose_first_dilation_unjams_brackets_phi_J_from_its_top_rung():
    """A frictionless packing that rearranged denser while loaded: the first dilation from
    the top rung unjams it (as mu = 0 at N = 10^4, Gamma = 1e-5 did). phi_J lies between
    the unjammed rung and the top rung it was dilated from."""
    lad = pd.DataFrame({"branch": ["load", "load", "unload"],
                        "pstar": [3.0e-7, 7.9e-6, 2.0e-10],
                        "phi": [0.63639, 0.63928, 0.63758],
                        "settled": True, "Z": [5.99, 6.19, 0.1],
                        "Z_rattler2": [5.99, 6.19, 0.1],
                        "Z_rattler4": [5.99, 6.19, np.nan]})  # fmt: skip
    lad["jammed"] = lad["pstar"] >= 1e-9
    fit = fit_ladder(lad, min_rungs=3)
    assert fit["phi_J"] == pytest.approx((0.63928 + 0.63758) / 2, abs=1e-12)
    assert fit["phi_J_sys"] == pytest.approx(0.00085, rel=1e-6) and "top rung" in fit["method"]
    assert np.isnan(fit["Z_J"])


def edited_deck(tmp_path, old: str, new: str):
    """A copy of lammps_inputs/jamming_point.in in tmp_path with the line ``old`` (which
    must be there) replaced by ``new``."""
    text = (ROOT / "lammps_inputs" / "jamming_point.in").read_text()
    assert old in text
    deck = tmp_path / "jamming_point.in"
    deck.write_text(text.replace(old, new))
    return deck


def test_an_unjamming_dilation_is_bisected_back_from_the_last_jammed_rung(plain, tmp_path):
    """The tiny packing's ladder with every unloading step 30 times its Hertz estimate (capped
    at max_dphi): each dilation overshoots into the unjammed state. The deck reads the last
    jammed rung's restart again and halves the dilation until the jammed and unjammed rungs
    are at most bisect_dphi = 1e-4 apart, so phi_J is bracketed to that step."""
    cfg, sp_id, s, out = plain
    deck = edited_deck(tmp_path, "variable unload_fraction index 0.6 ",
                       "variable unload_fraction index 30 ")  # fmt: skip
    rec = run_ladder(plain, tmp_path, deck=deck)
    lad = pd.read_csv(tmp_path / "ladder.csv")
    unload = lad[lad["branch"] == "unload"]
    unjammed, jammed = unload[~unload["jammed"]], unload[unload["jammed"]]
    # at least one overshoot was undone: a jammed rung after an unjammed one, denser than it
    first_unjammed = unjammed.index[0]
    after = lad.loc[first_unjammed + 1 :]
    assert len(unjammed) >= 1 and after["jammed"].any()
    assert after[after["jammed"]]["phi"].iloc[0] > lad.loc[first_unjammed, "phi"]
    # the ladder ends on an unjammed rung within bisect_dphi of the lowest jammed rung
    # (or at p_stop); phi_J is bracketed there, above the densest unjammed rung
    lowest = min(jammed["phi"].min(), lad[lad["jammed"]]["phi"].min())
    assert rec["phi_unjammed"] == pytest.approx(unjammed["phi"].max())
    assert rec["ladder_stop"] in ("unjammed", "p_stop") and rec["bisection_complete"]
    if rec["ladder_stop"] == "unjammed":
        assert not lad["jammed"].iloc[-1] and lowest - rec["phi_unjammed"] <= 1e-4 + 1e-9
    else:
        assert unload["pstar"].min() <= 1e-7
    assert rec["phi_unjammed"] - 1e-9 <= rec["phi_J"] <= lowest + 1e-9


def test_a_packing_made_below_p_stop_still_gets_its_limit(plain, tmp_path):
    """p_stop far above the packing's pressure: every rung is below it, so a ladder that
    ended at p_stop would stop after one unloading rung, too few for the fits and with no
    unjammed bound (phi_J NaN). It goes on dilating until it has min_rungs settled
    unloading rungs or unjams, and phi_J is defined, below the packing's phi."""
    cfg, sp_id, s, out = plain
    settings = {**copy.deepcopy(cfg["jamming_point"]), "p_stop": 1.0}
    assert s["pstar"] < settings["p_stop"]
    rec = run_ladder(plain, tmp_path, settings)
    lad = pd.read_csv(tmp_path / "ladder.csv")
    unload = lad[(lad["branch"] == "unload") & lad["jammed"] & lad["settled"]]
    assert len(unload) >= settings["min_rungs"] or not lad["jammed"].all()
    # and the record says which: at p_stop on the min_rungs-th settled rung, or unjammed
    if rec["ladder_stop"] == "p_stop":
        assert len(unload) == settings["min_rungs"] and lad["jammed"].all()
    else:
        assert rec["ladder_stop"] == "unjammed" and not lad["jammed"].iloc[-1]
    assert np.isfinite(rec["phi_J"]) and rec["phi_J"] <= s["phi_lammps"]


def test_a_ladder_cut_at_max_rungs_says_so(plain, tmp_path, caplog):
    """The deck with max_rungs = 2: the ladder ends at rung 2, jammed, with two unloading
    rungs (fewer than min_rungs = 3, so p_stop cannot have ended it); the record's
    ladder_stop is max_rungs and the step warns."""
    cfg, sp_id, s, out = plain
    deck = edited_deck(tmp_path, "variable max_rungs    index 40\n",
                       "variable max_rungs    index 2\n")  # fmt: skip
    settings = copy.deepcopy(cfg["jamming_point"])
    rec = run_ladder(plain, tmp_path, settings, deck=deck)
    lad = pd.read_csv(tmp_path / "ladder.csv")
    assert lad["rung"].tolist() == [0, 1, 2] and lad["jammed"].all()
    assert (lad["branch"] == "unload").sum() == 2 < settings["min_rungs"]
    assert rec["ladder_stop"] == "max_rungs" and rec["bisection_complete"] is True
    assert read_json(tmp_path / "jp.json")["ladder_stop"] == "max_rungs"
    assert "max_rungs" in caplog.text and sp_id in caplog.text


def test_a_ladder_deck_edit_reruns_the_ladders_made_with_the_old_deck(tmp_path):
    """Rule jamming_point's deck input is a content stamp: written at the epoch when nothing
    is out of date (a fresh clone reruns nothing), dated now when a ladder was made with
    another deck (Snakemake then reruns it)."""
    import time

    from analysis.io import STAMP_EPOCH, atomic_write_json
    from analysis.steps.jamming_point import DECK, deck_sha256, ladder_deck_stamp

    deck, res = tmp_path / "jamming_point.in", tmp_path / "results"
    deck.write_text(DECK.read_text())
    assert ladder_deck_stamp(res, deck).stat().st_mtime == STAMP_EPOCH
    atomic_write_json({"deck_sha256": deck_sha256(deck)}, res / "jamming_point" / "a" /
                      "jamming_point.json")  # fmt: skip
    assert ladder_deck_stamp(res, deck).stat().st_mtime == STAMP_EPOCH  # same text: kept
    deck.write_text(deck.read_text() + "# an edit\n")
    stamp = ladder_deck_stamp(res, deck)
    assert stamp.stat().st_mtime > time.time() - 60
    assert stamp.read_text().split()[0] == deck_sha256(deck)


def test_the_default_ladder_decompresses_the_packing_as_made(plain, tmp_path):
    """p_top = 0 (the default): no loading branch, which would compact a loose frictional
    packing; rung 0 is the packing, every later rung a dilation of it, and phi_J lies
    below the packing's phi."""
    cfg, sp_id, s, out = plain
    assert cfg["jamming_point"]["p_top"] == 0
    rec = run_ladder(plain, tmp_path)
    lad = pd.read_csv(tmp_path / "ladder.csv")
    assert list(lad["branch"]) == ["load"] + ["unload"] * (len(lad) - 1)
    assert lad["phi"].iloc[0] == pytest.approx(s["phi_lammps"], rel=1e-9)
    jammed = lad[lad["jammed"]]
    assert jammed["phi"].is_monotonic_decreasing and jammed["phi"].max() <= s["phi_lammps"]
    assert rec["phi_J"] <= s["phi_lammps"] and s["phi_lammps"] - rec["phi_J"] < 2e-3
