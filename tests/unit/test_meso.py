"""Tests of the mesoscopic Z-ensemble theory (analysis.meso) and its step and figures."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import optimize

from analysis import meso
from analysis.campaign import validate_config

A = 2.0 * math.sqrt(3.0)

#: The schema default of meso.normalisation.
NORM = validate_config({})["meso"]["normalisation"]


def dense_trapezoid(X, Z, h_z, log_c, n=400_001):
    """Independent reference: phi and s_meso by a dense trapezoid in z, exponent shifted by
    its maximum over the grid (no break points, no analytic peak location)."""
    z = np.linspace(Z, 6.0, n)
    f = z * math.log(h_z) - A / (z * X)
    fmax = f.max()
    e = np.exp(f - fmax)
    J = np.trapezoid(e, z)
    mean_w = np.trapezoid(A / z * e, z) / J
    return 1.0 / (1.0 + mean_w), mean_w / X + log_c + fmax + math.log(J)


# ------------------------------------------------------------------------- X -> infinity
@pytest.mark.parametrize("Z", [4.0, 5.0, 5.5])
@pytest.mark.parametrize("h_z", [0.01, 0.2])
def test_loose_limit_is_weighted_mean_of_inverse_z(Z, h_z):
    phi_inf, s_inf = meso.meso_state([1e6, np.inf], Z, h_z, NORM)
    exact = 1.0 / (1.0 + A * meso.mean_inverse_z_loose(Z, h_z))  # closed form with E1
    assert phi_inf[1] == pytest.approx(exact, rel=1e-10)
    assert phi_inf[0] == pytest.approx(exact, rel=1e-5)
    # the <z>/(<z> + 2 sqrt 3) form is an upper bound (Jensen), close but not exact
    approx = meso.phi_loose_mean_z(Z, h_z)
    assert approx > exact
    assert approx - exact < 5e-3
    assert s_inf[1] == pytest.approx(meso.s_loose_limit(Z, h_z, NORM), rel=1e-10)


def test_mean_z_of_weight_matches_quadrature():
    Z, h_z = 4.0, 0.01
    z = np.linspace(Z, 6, 200_001)
    g = h_z**z
    assert meso.mean_z_loose(Z, h_z) == pytest.approx(
        np.trapezoid(z * g, z) / np.trapezoid(g, z), rel=1e-8
    )
    assert meso.mean_z_loose(Z, h_z) == pytest.approx(Z + 1 / math.log(1 / h_z), abs=1e-3)


@pytest.mark.parametrize("Z", [4.0, 5.0])
def test_loose_limit_tends_to_Z_over_Z_plus_2sqrt3_as_h_vanishes(Z):
    target = Z / (Z + A)
    errors = [abs(meso.phi_meso(np.inf, Z, h) - target) for h in (1e-2, 1e-4, 1e-8, 1e-16)]
    assert np.all(np.diff(errors) < 0)
    assert errors[-1] < 2e-3
    assert meso.phi_meso(np.inf, 4.0, 1e-300) == pytest.approx(0.5359, abs=2e-3)


def test_Z6_is_the_frictionless_single_state():
    X = np.logspace(-6, 6, 7)
    phi, s = meso.meso_state(X, 6.0, 0.01, NORM)
    assert np.allclose(phi, 6 / (6 + A))
    assert np.allclose(s, 0.0)  # one state, g(6) h_z = 1, under the "states" normalisation
    assert meso.phi_loose_limit(6.0, 0.01) == pytest.approx(6 / (6 + A))
    # the continuum over one cell [6 - h_z, 6] holds about one state too
    assert meso.s_meso(np.inf, 6.0 - 0.01, 0.01, NORM) == pytest.approx(0.0, abs=0.05)


# ---------------------------------------------------------------------------- X -> 0
@pytest.mark.parametrize("Z", [4.0, 5.0, 5.5, 6.0])
def test_dense_limit_phi_rcp_for_every_Z(Z):
    phi = meso.phi_meso([1e-6], Z, 0.01)[0]
    assert phi == pytest.approx(0.634, abs=5e-4)
    assert phi == pytest.approx(6 / (6 + A), abs=1e-5)


@pytest.mark.parametrize("Z", [4.0, 5.0, 5.5])
def test_dense_limit_entropy_goes_as_log_X(Z):
    X = np.logspace(-6, -5, 3)
    s = meso.s_meso(X, Z, 0.01, NORM)
    slope = np.diff(s) / np.diff(np.log(X))
    assert slope == pytest.approx(1.0, abs=5e-3)
    assert s == pytest.approx(meso.s_dense_asymptote(X, 0.01, NORM), abs=1e-3)


# ---------------------------------------------------------------------- monotonicity
@pytest.mark.parametrize("Z", [4.0, 4.5, 5.0, 5.5, 5.9])
def test_entropy_decreases_monotonically_with_phi(Z):
    X = np.logspace(-6, 6, 241)
    phi, s = meso.meso_state(X, Z, 0.01, NORM)
    # as X grows: phi falls and s rises, so ds/dphi < 0 along the line
    dphi, ds = np.diff(phi), np.diff(s)
    assert np.all(dphi <= 1e-15)
    # where the predicted step |dphi|/(X phi^2) rises above round-off of s (~1e-14),
    # s must rise strictly; beyond X ~ 1e2 both curves are flat to machine precision
    predicted = -dphi / (X[1:] * phi[1:] ** 2)
    resolved = predicted > 1e-11
    assert resolved.sum() > 100
    assert np.all(ds[resolved] > 0)
    assert np.all(ds > -1e-13)


def test_thermodynamic_relation_ds_dphi():
    """ds/dphi = -1/(X phi^2) (from ds = d<w>/X); checked by centred differences."""
    Z, h = 4.0, 0.01
    for X in (1e-3, 0.03, 0.1):
        eps = 1e-4
        (p1, p2), (s1, s2) = meso.meso_state([X * (1 - eps), X * (1 + eps)], Z, h, NORM)
        phi = meso.phi_meso(X, Z, h)
        assert (s2 - s1) / (p2 - p1) == pytest.approx(-1.0 / (X * phi**2), rel=1e-4)


# -------------------------------------------------------------------- quadrature accuracy
@pytest.mark.parametrize("X", [3e-3, 0.02, 0.035, 0.1, 1.0, 30.0])
@pytest.mark.parametrize("Z", [4.0, 5.0])
def test_quadrature_matches_dense_trapezoid(X, Z):
    h = 0.01
    phi, s = meso.meso_state(X, Z, h, NORM)
    phi_ref, s_ref = dense_trapezoid(X, Z, h, meso.log_normalisation(Z, h, NORM))
    assert phi == pytest.approx(phi_ref, rel=1e-9)
    assert s == pytest.approx(s_ref, abs=1e-7)


def test_quadrature_finite_across_the_whole_range():
    X = np.logspace(-6, 6, 121)
    for Z in (4.0, 5.0, 5.5, 5.999, 6.0):
        for h in (1e-6, 0.01, 0.9):
            phi, s = meso.meso_state(X, Z, h, NORM)
            assert np.all(np.isfinite(phi)) and np.all(np.isfinite(s))
            assert np.all((phi > 0.5) & (phi <= meso.PHI_RCP + 1e-12))


def test_quadrature_matches_laplace_expansion_at_tiny_X():
    """At X = 1e-6 the peak at z = 6 is ~1e-5 wide; compare with the expansion
    <w> = w(6) + X / (1 - L X/|w'(6)|) (first order)."""
    h = 0.01
    L = math.log(1 / h)
    X = 1e-6
    phi = meso.phi_meso(X, 4.0, h)
    mean_w = 1 / 6 * A + X / (1 - L * X / meso.W_SLOPE_RCP)
    assert 1 / phi - 1 == pytest.approx(mean_w, abs=1e-10)


# ---------------------------------------------------------------------- normalisation C
@pytest.mark.parametrize("h_z", [1e-2, 1e-3, 3e-2])
@pytest.mark.parametrize("Z", [4.0, 5.0])
def test_states_normalisation_reproduces_derived_zero_crossing(h_z, Z):
    x_star, dphi_star = meso.zero_crossing(h_z, NORM)
    root = optimize.brentq(lambda lx: meso.s_meso(math.exp(lx), Z, h_z, NORM), -20, 5, xtol=1e-12)
    X0 = math.exp(root)
    # leading order in L X / |w'(6)| = h ln(1/h)/e
    tol = 2 * h_z * math.log(1 / h_z)
    assert X0 == pytest.approx(x_star, rel=tol)
    assert meso.PHI_RCP - meso.phi_meso(X0, Z, h_z) == pytest.approx(dphi_star, rel=tol)
    # dphi* is proportional to h_z with the derived constant A/((6+A)^2 e)
    assert dphi_star / h_z == pytest.approx(A / ((6 + A) ** 2 * math.e), rel=1e-12)


def test_zero_crossing_close_to_rcp_for_paper_h():
    x_star, dphi_star = meso.zero_crossing(0.01, NORM)
    assert dphi_star < 2e-4  # "vanishes very close to phi_RCP = 0.634"
    assert meso.PHI_RCP - dphi_star == pytest.approx(0.634, abs=1e-3)


def test_alternative_normalisations_break_the_paper_facts():
    h = 0.01
    # C = 1: never vanishes
    assert meso.s_loose_limit(4.0, h, "paper") < -15
    # normalised: s <= 0, reaching 0 only at X = inf
    assert meso.s_loose_limit(4.0, h, "normalised") == pytest.approx(0.0, abs=1e-12)
    assert np.all(meso.s_meso(np.logspace(-3, 3, 13), 4.0, h, "normalised") < 0)
    # g(6) = 1: crossing distance does not scale with h_z
    d1 = meso.zero_crossing(1e-2, "unit_at_rcp")[1]
    d2 = meso.zero_crossing(1e-3, "unit_at_rcp")[1]
    assert d1 == pytest.approx(d2)
    # normalisation shifts s by ln C only, and leaves phi alone
    X = np.logspace(-4, 2, 7)
    pa, sa = meso.meso_state(X, 4.5, h, "paper")
    pb, sb = meso.meso_state(X, 4.5, h, "states")
    assert np.allclose(pa, pb)
    assert np.allclose(sb - sa, 7 * math.log(1 / h))


# ---------------------------------------------------------------------- bad parameters
@pytest.mark.parametrize("h_z", [0.0, 1.0, -0.1, 2.0, float("nan")])
def test_bad_h_rejected(h_z):
    with pytest.raises(ValueError, match="h_z"):
        meso.meso_state([1.0], 4.0, h_z, NORM)


@pytest.mark.parametrize("Z", [3.99, 6.01, 0.0, float("nan")])
def test_bad_Z_rejected(Z):
    with pytest.raises(ValueError, match="Z"):
        meso.meso_state([1.0], Z, 0.01, NORM)


def test_bad_X_and_normalisation_rejected():
    with pytest.raises(ValueError, match="X"):
        meso.meso_state([0.0, 1.0], 4.0, 0.01, NORM)
    with pytest.raises(ValueError, match="normalisation"):
        meso.meso_state([1.0], 4.0, 0.01, "bogus")


def test_shape_is_preserved():
    phi, s = meso.meso_state(np.ones((2, 3)), 4.5, 0.01, NORM)
    assert phi.shape == (2, 3) and s.shape == (2, 3)


# ------------------------------------------------------------------------ step and figures
def nontrivial_png(path) -> bool:
    import matplotlib.image as mpimg

    img = mpimg.imread(path)[..., :3]
    rgb = (img.reshape(-1, 3) * 255).astype(np.int64)
    colours = np.unique(rgb[:, 0] << 16 | rgb[:, 1] << 8 | rgb[:, 2])
    dark = (img.mean(axis=2) < 0.5).mean()
    return img.shape[0] > 100 and len(colours) > 20 and 0.001 < dark < 0.5


def test_meso_step_writes_table(tmp_path):
    from analysis.steps import meso as step

    out = tmp_path / "tables" / "meso.csv"
    step.meso(out, Z=[4, 5, 6], h_z=0.01, X_min=1e-4, X_max=1e2, n_X=7, normalisation="states")
    df = pd.read_csv(out)
    assert list(df.columns) == ["Z", "h_z", "X", "phi", "s_meso"]
    assert len(df) == 21
    assert np.allclose(df.loc[df.Z == 6, "phi"], meso.PHI_RCP)
    assert (tmp_path / "tables" / "meso.csv.provenance.json").is_file()


def test_cross_key_rule_meso_X_window():
    """X_min < X_max is a cross-key rule of analysis.campaign, not re-checked by the step."""
    from analysis.campaign import CROSS_KEY_RULES, _rule_meso_X_window

    assert _rule_meso_X_window in CROSS_KEY_RULES
    assert _rule_meso_X_window({"meso": {"X_min": 1e-3, "X_max": 1e3}}) == []
    bad = _rule_meso_X_window({"meso": {"X_min": 1.0, "X_max": 0.1}})
    assert len(bad) == 1 and "meso.X_min" in bad[0]


def test_meso_figures_are_nontrivial(tmp_path):
    from analysis.steps import meso as step

    table = tmp_path / "meso.csv"
    from analysis.io import atomic_write_json

    step.meso(table, Z=[4, 5.5, 6], h_z=0.01, X_min=1e-5, X_max=1e3, n_X=25, normalisation="states")
    s_rcp = tmp_path / "s_rcp.json"
    atomic_write_json({"value": 1.1, "stat_err": 0.1, "sys_err": float("nan"),
                       "source": "value", "packings": []}, s_rcp)  # fmt: skip
    step.fig1e(table, s_rcp, tmp_path / "fig1e.png")
    step.fig1f(table, tmp_path / "fig1f.png")
    assert nontrivial_png(tmp_path / "fig1e.png")
    assert nontrivial_png(tmp_path / "fig1f.png")


def test_plot_rejects_bad_table():
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from analysis.plots.meso import plot_meso_eos

    ax = Figure().add_subplot()
    with pytest.raises(ValueError, match="missing columns"):
        plot_meso_eos(ax, pd.DataFrame({"Z": [4.0], "X": [1.0]}))


# ------------------------------------------------------------------------- config schema
@pytest.mark.parametrize(
    "section, ok",
    [
        ({}, True),
        ({"Z": [4, 5.5, 6], "h_z": 0.5, "normalisation": "paper"}, True),
        ({"h_z": 1.0}, False),
        ({"h_z": 0.0}, False),
        ({"Z": [3.9]}, False),
        ({"Z": [6.1]}, False),
        ({"Z": []}, False),
        ({"normalisation": "bogus"}, False),
        ({"n_X": 1}, False),
        ({"unknown": 1}, False),
    ],
)
def test_schema_bounds_meso_section(section, ok):
    from pathlib import Path

    import jsonschema
    import yaml

    schema_path = Path(__file__).parents[2] / "workflow" / "schemas" / "config.schema.yaml"
    meso_schema = yaml.safe_load(schema_path.read_text())["properties"]["meso"]
    errors = list(jsonschema.Draft202012Validator(meso_schema).iter_errors(section))
    assert (not errors) == ok
    # the schema defaults are the paper's values and the derived normalisation
    defaults = {k: v["default"] for k, v in meso_schema["properties"].items()}
    assert defaults["Z"] == [4.0, 4.5, 5.0, 5.5, 6.0] and defaults["h_z"] == 0.01
    assert defaults["normalisation"] == "states"
