#!/bin/bash
# The v3 campaign in the order that finishes whole mu lines first (README.md):
#   docs/paper_scale/v3/run.sh RESULTS_DIR
# Run from the repository root of a clone. The first call makes groups 1-4 of targets.py,
# 1-3 at Snakemake's highest priority (-P) and 4 filling the cores beside them; the second
# makes the rest and every table.
set -euo pipefail
R=${1:?usage: docs/paper_scale/v3/run.sh RESULTS_DIR}
G=$(mktemp -d)
python3 docs/paper_scale/v3/targets.py config/paper_scale.yaml "$R" "$G"
g() { cat "$G/group$1.txt"; }
OPTS=(--keep-going --rerun-incomplete --cores 2 --configfile config/paper_scale.yaml
    --config "results_dir=$R")
set -x
# shellcheck disable=SC2046  # each group is a list of paths without spaces
python3 -m snakemake $(g 1) $(g 2) $(g 3) $(g 4) -P $(g 1) $(g 2) $(g 3) "${OPTS[@]}"
python3 -m snakemake "${OPTS[@]}"
