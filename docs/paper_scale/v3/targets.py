"""The per-packing targets of the campaign, in the groups that run.sh makes in turn.

    python3 docs/paper_scale/v3/targets.py CAMPAIGN_FILE RESULTS_DIR OUT_DIR

Writes OUT_DIR/group1.txt ... group5.txt, each the space-separated outputs of rules
characterise, fluctuations, homogeneity and shannon of its state points under RESULTS_DIR:

1. mu = inf, seed 1;  2. mu = 0, seed 1;  3. mu = 0.3, every seed, and the further seeds of
mu = inf and 0;  4. mu = 0.1, every seed;  5. mu = 1, every seed.

so that whole mu lines finish first (docs/paper_scale/v3/README.md). Groups 1-3 hold the
lines that matter most: both ends of the phase diagram (mu = inf and the RCP line mu = 0,
which also gives s(phi_RCP)) and one intermediate friction.
"""

import math
import sys
from pathlib import Path

from finished_lines import STEPS, load_campaign

from analysis.campaign import state_points


def _is(mu: float, value: float) -> bool:
    return (math.isinf(mu) and math.isinf(value)) or mu == value


GROUPS = [
    lambda v: _is(v["mu"], math.inf) and v["seed"] == 1,
    lambda v: _is(v["mu"], 0.0) and v["seed"] == 1,
    lambda v: _is(v["mu"], 0.3) or (v["seed"] > 1 and (_is(v["mu"], math.inf) or v["mu"] == 0)),
    lambda v: _is(v["mu"], 0.1),
    lambda v: _is(v["mu"], 1.0),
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
