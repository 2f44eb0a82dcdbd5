"""Benchmark of the mesoscopic theory core (analysis.meso) and the `meso` table.

    python benchmarks/meso.py

Times the default table (5 Z x 481 X from 1e-6 to 1e6, h_z = 0.01) and reports the
accuracy against a dense trapezoid (400,001 nodes) at a few moderate X.
"""

from __future__ import annotations

import math
import time

import numpy as np

from analysis import meso
from analysis.campaign import validate_config
from analysis.meso import meso_table

NORM = validate_config({})["meso"]["normalisation"]


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def trapezoid(X, Z, h, n=400_001):
    z = np.linspace(Z, 6.0, n)
    f = z * math.log(h) - meso.A_W / (z * X)
    e = np.exp(f - f.max())
    J = np.trapezoid(e, z)
    w = np.trapezoid(meso.A_W / z * e, z) / J
    return 1 / (1 + w), w / X + meso.log_normalisation(Z, h, NORM) + f.max() + math.log(J)


def main():
    Z = [4.0, 4.5, 5.0, 5.5, 6.0]
    t = best_of(lambda: meso_table(Z, 0.01, 1e-6, 1e6, 481, NORM))
    n_eval = 4 * 481  # Z = 6 is closed form
    print(f"meso table, 5 Z x 481 X: {t:.3f} s  ({t / n_eval * 1e6:.0f} us per (Z, X) point)")
    worst_phi = worst_s = 0.0
    for X in (3e-3, 0.03, 0.3, 3.0):
        for z in (4.0, 5.0):
            phi, s = meso.meso_state(X, z, 0.01, NORM)
            pr, sr = trapezoid(X, z, 0.01)
            worst_phi = max(worst_phi, abs(phi - pr) / pr)
            worst_s = max(worst_s, abs(s - sr))
    print(f"vs dense trapezoid: max rel err phi {worst_phi:.1e}, max abs err s {worst_s:.1e}")


if __name__ == "__main__":
    main()
