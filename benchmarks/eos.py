"""Benchmark of analysis.equation_of_state (no I/O): fits, grids and bootstrap.

Paper-sized campaign: 5 Z(mu) lines x 20 packings, n_grid = 201, n_boot = 200 (defaults).
Run: python benchmarks/eos.py
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from analysis.campaign import load_schema
from analysis.equation_of_state import EOSSettings, EquationOfState

PROPS = load_schema()["properties"]["equation_of_state"]["properties"]
SETTINGS = EOSSettings.from_config({k: prop["default"] for k, prop in PROPS.items()})
S_RCP = {"value": 1.1, "stat_err": 0.0, "sys_err": float("nan"), "source": "value"}


def table(n_lines=5, n_per_line=20, seed=0):
    rng = np.random.default_rng(seed)
    rows = []
    for k in range(n_lines):
        Z = 4.0 + 2.0 * k / n_lines
        lo = Z / (Z + 2 * np.sqrt(3)) + 0.01
        for j, phi in enumerate(rng.uniform(lo, 0.64, n_per_line)):
            s2 = 0.01 * np.exp(-30 * (phi - 0.6) + 0.05 * rng.standard_normal())
            rows.append(dict(mu=10.0**-k, Gamma=1e-3, phi_i=0.4, N=10000, seed=j, phi=phi, Z=Z,
                             sigma2=s2, sigma2_err=0.05 * s2))  # fmt: skip
    return pd.DataFrame(rows)


if __name__ == "__main__":
    flu = table()
    for model in ("collapse", "per_line"):
        EquationOfState(SETTINGS.replace(sigma2_model=model, n_boot=5)).compute(flu, S_RCP)
        t = time.perf_counter()
        EquationOfState(SETTINGS.replace(sigma2_model=model, n_boot=200)).compute(flu, S_RCP)
        dt = time.perf_counter() - t
        print(f"{model:9s}: 5 lines x 20 packings, n_grid 201, n_boot 200: {dt:.2f} s")
