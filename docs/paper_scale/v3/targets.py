"""The per-packing targets of the campaign, in the groups that run.sh makes in turn.

    python3 docs/paper_scale/v3/targets.py CAMPAIGN_FILE RESULTS_DIR OUT_DIR

Writes OUT_DIR/group1.txt ... group5.txt, each the space-separated outputs of rules
characterise, fluctuations, homogeneity and shannon of its state points under RESULTS_DIR:

1. mu = inf, seed 1;  2. mu = 0 at phi_i = 0.4, seed 1 (RCP and s(phi_RCP));  3. mu = 0.3,
seed 1;  4. mu = 0.1, seed 1, and the further seeds of mu = inf;  5. everything else (mu = 1,
the dense mu = 0 packings, the other seeds),

so that whole frictional Z lines finish first (docs/paper_scale/v3/README.md). The dense
mu = 0 packings come last: they are the slowest (15-20 min each at N = 10^4) and all jam at
RCP, which the phi_i = 0.4 ones already give.
"""

import math
import sys
from pathlib import Path

from finished_lines import STEPS, load_campaign

from analysis.campaign import state_points

GROUPS = [
    lambda v: v["mu"] == math.inf and v["seed"] == 1,
    lambda v: v["mu"] == 0 and v["phi_i"] == 0.4 and v["seed"] == 1,
    lambda v: v["mu"] == 0.3 and v["seed"] == 1,
    lambda v: (v["mu"] == 0.1 and v["seed"] == 1) or v["mu"] == math.inf,
    lambda v: True,
]


def main(campaign_file: str, results_dir: str, out_dir: str) -> None:
    sps = state_points(load_campaign(campaign_file)[1])
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    placed = set()
    for k, member in enumerate(GROUPS, start=1):
        group = [sp for sp, v in sps.items() if member(v) and sp not in placed]
        placed.update(group)
        targets = [
            f"{results_dir}/{step}/{sp}/{name}" for sp in group for step, name in STEPS.items()
        ]
        (out / f"group{k}.txt").write_text(" ".join(targets))
        print(f"group {k}: {len(group)} state points")
    if len(placed) != len(sps):
        sys.exit(f"{len(sps) - len(placed)} state points of {campaign_file} are in no group")


if __name__ == "__main__":
    main(*sys.argv[1:4])
