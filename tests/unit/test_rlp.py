"""phi_RLP without a fixed exponent (analysis.rlp) and the step rlp."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis.campaign import load_schema
from analysis.rlp import (
    RLP_COLUMNS,
    fit_beta_free,
    knob_points,
    packing_scatter,
    plateau,
    refuse_above_looser,
    rlp_limit,
    rlp_table,
)
from analysis.steps.rlp import rlp

#: The rlp_* keys of the equation_of_state section at their schema defaults.
PROPS = load_schema()["properties"]["equation_of_state"]["properties"]
KW = {
    "min_points": PROPS["rlp_plateau_points"]["default"],
    "sigma": PROPS["rlp_sigma"]["default"],
    "n_free": PROPS["rlp_n_free"]["default"],
}
GAMMAS = np.array([1e-3, 1e-4, 1e-5, 1e-6, 1e-7])


def law(g, limit=0.55, a=0.3, beta=0.3):
    return limit + a * np.asarray(g) ** beta


def test_no_fixed_exponent_in_the_schema():
    assert not [k for k in PROPS if k in ("rlp_beta", "rlp_beta_sys")]


def test_free_exponent_recovers_known_limit_and_exponent_within_error():
    rng = np.random.default_rng(0)
    g = np.repeat(GAMMAS, 3)
    hits, beta_hits = [], []
    for _ in range(100):
        phi = law(g) + 1e-3 * rng.standard_normal(g.size)
        fit = fit_beta_free(g, phi, n_free=4)
        assert fit["ok"] and fit["dof"] == g.size - 3
        hits.append(abs(fit["phi_rlp"] - 0.55) < fit["phi_rlp_err"])
        beta_hits.append(abs(fit["beta"] - 0.3) < fit["beta_err"])
    assert 0.5 < np.mean(hits) < 0.9  # about 68 % inside one error
    assert 0.5 < np.mean(beta_hits) < 0.9


def test_free_exponent_needs_four_rates():
    fit = fit_beta_free([1e-4, 1e-5, 1e-6], law([1e-4, 1e-5, 1e-6]), n_free=4)
    assert not fit["ok"] and "3 distinct" in fit["why"] and math.isnan(fit["phi_rlp"])


def test_knob_points_standard_error_over_seeds():
    x, y, e, n = knob_points([1, 1, 1, 2], [0.5, 0.6, 0.7, 0.4])
    assert list(x) == [1, 2] and list(n) == [3, 1]
    assert y[0] == pytest.approx(0.6) and e[0] == pytest.approx(0.1 / math.sqrt(3))
    assert math.isnan(e[1])  # one seed, no stated error


def test_plateau_of_the_slowest_rates():
    # level at 0.57 for the three slowest rates, rising above them
    x = GAMMAS
    y = np.array([0.62, 0.59, 0.5702, 0.5698, 0.5700])
    e = np.full(5, 1e-3)
    pl = plateau(x, y, e, min_points=3, sigma=2.0)
    assert pl["found"] and pl["n_points"] == 3 and pl["x_range"] == (1e-7, 1e-5)
    assert pl["value"] == pytest.approx(0.57, abs=1e-4)
    assert pl["err"] == pytest.approx(1e-3 / math.sqrt(3))
    # still falling by more than the errors: no plateau
    assert not plateau(x, law(x), e, min_points=3, sigma=2.0)["found"]
    # a point without an error cannot join
    e2 = e.copy()
    e2[3] = np.nan
    assert not plateau(x, y, e2, min_points=3)["found"]


def test_rlp_limit_prefers_the_plateau_then_beta_free_then_none():
    rng = np.random.default_rng(3)
    g = np.repeat(GAMMAS, 3)
    flat = np.where(g <= 1e-5, 0.57, law(g, 0.57)) + 5e-4 * rng.standard_normal(g.size)
    r = rlp_limit(g, flat, **KW)
    assert r["rule"] == "plateau" and abs(r["phi_rlp"] - 0.57) < 3 * r["phi_rlp_err"]
    falling = law(g) + 1e-3 * rng.standard_normal(g.size)
    r = rlp_limit(g, falling, **KW)
    assert r["rule"] == "beta_free" and abs(r["phi_rlp"] - 0.55) < 4 * r["phi_rlp_err"]
    assert math.isfinite(r["beta_err"])
    r = rlp_limit([1e-4, 1e-5], [0.6, 0.58], **KW)
    assert r["rule"] == "none" and math.isnan(r["phi_rlp"]) and "no limit" in r["method"]


def test_refusal_above_a_looser_packing():
    assert refuse_above_looser(0.575, 0.001, [0.58, 0.570], 2.0) == (True, 0.570)
    assert refuse_above_looser(0.575, 0.003, [0.58, 0.570], 2.0) == (False, 0.570)
    # the seed scatter of one packing widens the band
    assert refuse_above_looser(0.575, 0.001, [0.58, 0.570], 2.0, 0.003) == (False, 0.570)
    assert packing_scatter([1, 1, 2, 2], [0.5, 0.6, 0.3, 0.4]) == pytest.approx(math.sqrt(0.005))
    rng = np.random.default_rng(4)
    g = np.repeat(GAMMAS, 3)
    y = np.where(g <= 1e-5, 0.57, law(g, 0.57)) + 5e-4 * rng.standard_normal(g.size)
    r = rlp_limit(g, y, y_all=np.append(y, 0.55), **KW)  # another protocol made 0.55
    assert (
        r["refused"]
        and math.isnan(r["phi_rlp"])
        and r["phi_rlp_fit"] == pytest.approx(0.57, abs=2e-3)
    )
    assert r["method"].startswith("refused") and r["phi_loosest"] == 0.55


def packings(with_phi_j=False):
    rows = []
    for mu, limit in ((np.inf, 0.55), (0.3, 0.58)):
        for g in GAMMAS:
            for seed in (1, 2, 3):
                for phi_i in (0.4, 0.55):
                    phi = law(g, limit) + (phi_i - 0.4) + 1e-3 * (seed - 2)
                    rows.append({"mu": mu, "Gamma": g, "phi_i": phi_i, "Z": 4.2, "phi": phi,
                                 "phi_J": phi - 1e-3, "phi_J_err": 1e-5,
                                 "phi_J_sys": 1e-5})  # fmt: skip
    rows.append({"mu": 0.0, "Gamma": 1e-5, "phi_i": 0.4, "phi": 0.637, "Z": 6.0,
                 "phi_J": 0.636, "phi_J_err": 1e-5, "phi_J_sys": 1e-5})  # fmt: skip
    df = pd.DataFrame(rows)
    return df if with_phi_j else df.drop(columns=["phi_J", "phi_J_err", "phi_J_sys"])


def test_step_table_and_figure(tmp_path):
    df = rlp_table(packings(), **KW)
    assert list(df.columns) == RLP_COLUMNS
    t = df.set_index("mu")
    assert t.loc[np.inf, "rule"] == "beta_free" and t.loc[np.inf, "quantity"] == "phi"
    assert abs(t.loc[np.inf, "phi_rlp"] - 0.55) < 4 * t.loc[np.inf, "phi_rlp_err"]
    assert t.loc[np.inf, "phi_i"] == 0.4 and t.loc[np.inf, "n_packings"] == 15
    assert t.loc[0.0, "rule"] == "none" and math.isnan(t.loc[0.0, "phi_rlp"])
    tj = rlp_table(packings(with_phi_j=True), **KW).set_index("mu")
    assert tj.loc[np.inf, "quantity"] == "phi_J"
    assert tj.loc[np.inf, "phi_rlp"] == pytest.approx(t.loc[np.inf, "phi_rlp"] - 1e-3, abs=2e-3)
    path = tmp_path / "packings.csv"
    packings().to_csv(path, index=False)
    rlp(path, tmp_path / "rlp.csv", tmp_path / "rlp.png", **KW)
    out = pd.read_csv(tmp_path / "rlp.csv")
    assert len(out) == 3 and set(out["rule"]) <= {"plateau", "beta_free", "none"}
    assert (tmp_path / "rlp.png").stat().st_size > 5000
