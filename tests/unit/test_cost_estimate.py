"""analysis.studies.cost.estimate_campaign: counting and scaling of the projected cost."""

import pytest

from analysis.campaign import validate_config
from analysis.studies.cost import UnitCosts, estimate_campaign

UNITS = UnitCosts(
    N=1000,
    gas_s=36.0,
    gas_dt=1.0,
    packing_s={1e-4: 72.0, 1e-5: 360.0},
    packing_dt={1e-4: 0.5, 1e-5: 1.0},
    per_packing_s={"shannon": 18.0, "fluctuations": 3.6},
)


def config(gas_dt=1.0, **sweep):
    base = {"N": 1000, "mu": [0.0, 1.0], "Gamma": [1e-4, 1e-5], "phi_i": [0.4], "seeds": [1, 2]}
    proto = {"timestep": 1.0, "gas_timestep": gas_dt}
    return validate_config({"sweep": base | sweep, "protocol": proto})


def core_h(est, rule):
    return est.set_index("rule").loc[rule]


def test_gases_once_per_phi_i_and_seed_and_packings_by_gamma_and_dt():
    est = estimate_campaign(config(), UNITS)
    gas, pack = core_h(est, "gas"), core_h(est, "packing")
    assert gas.jobs == 2  # 2 seeds x 1 phi_i, shared by both mu and both Gamma
    assert gas.core_h == pytest.approx(2 * 36 / 3600)
    half = core_h(estimate_campaign(config(gas_dt=0.5), UNITS), "gas")
    assert half.core_h == pytest.approx(2 * gas.core_h)  # twice the steps at 0.5 t0
    # 4 packings per Gamma; at 1e-4 measured at 0.5 t0, run here at 1.0 t0: half the steps
    assert pack.jobs == 8
    assert pack.core_h == pytest.approx((4 * 72 * 0.5 + 4 * 360) / 3600)
    assert core_h(est, "shannon").core_h == pytest.approx(8 * 18 / 3600)
    assert core_h(est, "total").core_h == pytest.approx(est.core_h.iloc[:-1].sum())


def test_lammps_and_fluctuations_scale_with_n_and_shannon_does_not():
    small, big = estimate_campaign(config(), UNITS), estimate_campaign(config(N=4000), UNITS)
    for rule in ("gas", "packing", "fluctuations"):
        assert core_h(big, rule).core_h == pytest.approx(4 * core_h(small, rule).core_h)
    assert core_h(big, "shannon").core_h == pytest.approx(core_h(small, "shannon").core_h)


def test_timestep_by_gamma_and_mu_enters_the_packing_cost():
    cfg = config(mu=[1.0], Gamma=[1e-5], seeds=[1])
    cfg["protocol"]["timestep_by_Gamma"] = [{"Gamma": 1e-5, "mu_min": 1.0, "timestep": 0.25}]
    assert core_h(estimate_campaign(cfg, UNITS), "packing").core_h == pytest.approx(360 * 4 / 3600)


def test_a_rate_with_no_measured_cost_is_refused_by_name():
    with pytest.raises(ValueError, match="Gamma = 3e-05"):
        estimate_campaign(config(Gamma=[3e-5]), UNITS)
