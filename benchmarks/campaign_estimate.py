"""Core-hours of a campaign config, projected from measured unit costs (BENCHMARKS.md).

    python3 benchmarks/campaign_estimate.py config/paper.yaml [CONFIG ...]

Each config is read as Snakemake reads it (config.yaml, then the file, merged with
``snakemake.utils.update_config``) and validated; ``analysis.studies.cost.estimate_campaign``
counts its gases and packings and sums the unit costs below. Prints per rule the jobs and
core-hours, and the wall time on 2 cores (core-hours / 2: every rule is one core per job).

The unit costs are measurements, each with its source; the estimate is as good as they are
(they were taken on a loaded 2-core machine, so CPU times are inflated by shared caches;
BENCHMARKS.md: within about a factor 2).
"""

from __future__ import annotations

import sys

from snakemake.utils import update_config

from analysis.campaign import check_config_files, load_config_file, validate_config
from analysis.studies.cost import UnitCosts, estimate_campaign

#: Per job at N = 10^4, core-seconds.
UNITS = UnitCosts(
    N=10_000,
    # version 3 (docs/paper_scale/cost.md, BENCHMARKS.md "What config/paper.yaml and
    # version 3 would cost now"): a fluid gas 0.017 core-h at 1.0 t0
    gas_s=0.017 * 3600,
    gas_dt=1.0,
    # version 3: a packing after its gas, 0.064 / 0.033 / 0.043 core-h at Gamma = 1e-6 /
    # 1e-5 (1.0 t0) / 1e-4 (0.5 t0), over its mix of frictions (mu = 0 costs ~2.3x)
    packing_s={1e-6: 0.064 * 3600, 1e-5: 0.033 * 3600, 1e-4: 0.043 * 3600},
    packing_dt={1e-6: 1.0, 1e-5: 1.0, 1e-4: 0.5},
    per_packing_s={
        # version 4 seed 1: the p -> 0 ladder, median wall 27 s (load 4-6 on 2 cores)
        "jamming_point": 27.0,
        # the Shannon step with today's defaults costs 23.9 / 54.3 of version 3's in the
        # step benchmark (BENCHMARKS.md, "Per N = 10^4 packing"); version 3's in-campaign
        # Shannon was 0.029 core-h, so 0.029 h x 23.9 / 54.3
        "shannon": 0.029 * 3600 * 23.9 / 54.3,
        # version 3: fluctuations 0.0036 core-h per packing
        "fluctuations": 0.0036 * 3600,
    },
    source="unit costs of benchmarks/campaign_estimate.py (version 3 and 4 measurements)",
)


def load(path) -> dict:
    config = check_config_files("config.yaml")  # {} when absent
    update_config(config, load_config_file(path))  # checked as it is read
    return validate_config(config)


def main(paths) -> None:
    for path in paths:
        est = estimate_campaign(load(path), UNITS)
        total = est.core_h.iloc[-1]
        print(f"\n## {path}\n")
        print(est.to_markdown(index=False, floatfmt=".3g"))
        print(f"\n{total:.1f} core-hours: {total / 2:.1f} h on 2 cores")


if __name__ == "__main__":
    main(sys.argv[1:] or ["config/paper.yaml"])
