#!/bin/bash
# Collect a finished campaign's committed record into docs/paper_scale/ (issue 12, item 7):
#   docs/paper_scale/collect.sh RESULTS_DIR [OUT_DIR]
# (OUT_DIR, default docs/paper_scale, for a record kept beside it, e.g. docs/paper_scale/v3/)
# Copies every table of RESULTS_DIR/tables with its provenance (no dumps) to
# docs/paper_scale/tables/ (fluctuations.csv xz-compressed), the figures fig1, phase_diagram and rlp, and writes
# physics.md (physics.py), crystallinity.md (crystallinity.py), force_balance.md
# (force_balance.py), history.md (history.py), n_stability.md (n_stability.py),
# sigma2_form.md (sigma2_form.py) and cost.md (benchmarks/campaign_cost.py). Run from the
# repository root.
set -euo pipefail
results=${1:?usage: docs/paper_scale/collect.sh RESULTS_DIR [OUT_DIR]}
out=${2:-docs/paper_scale}
here=docs/paper_scale
test -f "$results/tables/paper_comparison.csv" || { echo "$results: campaign not finished (no tables/paper_comparison.csv)" >&2; exit 1; }
mkdir -p "$out/tables"
cp "$results"/tables/*.csv "$results"/tables/*.json "$out/tables/"
# var(W_n) per packing and n is the one large table (8.7 MB at 70 packings of 10^4 grains):
# committed xz-compressed, 1.6 MB where gzip -9 gives 2.3 (pandas reads fluctuations.csv.xz
# as it is)
xz -9e -f "$out/tables/fluctuations.csv"
for fig in phase_diagram rlp; do cp "$results/figures/$fig.png" "$out/$fig.png"; done
# fig1 is the README's figure: resized as docs/fig1.png is (docs/README.md)
python3 -c "from PIL import Image; Image.open('$results/figures/fig1.png').convert('RGB').resize((1500, 900)).quantize(128).save('$out/fig1.png', optimize=True)"
# write NAME.md from a script's stdout, whole or not at all: render NAME SCRIPT ARGS...
render() { local name=$1; shift; python3 "$@" > "$out/$name.md.tmp" && mv "$out/$name.md.tmp" "$out/$name.md"; }
render physics "$here/physics.py" "$results"
render crystallinity "$here/crystallinity.py" "$results"
render force_balance "$here/force_balance.py" "$results"
# history.md over the campaign alone: the further seeds of history_seeds/ and the
# N = 5 x 10^4 line of n5e4/line/ were made beside version 2, whose dense fluid (phi_i > 0.45,
# 10 + 10 d/v) is not this campaign's (v2/history.md and v2/n_stability_5e4.md use them)
render history "$here/history.py" "$results"
# n_stability.md against the N = 3000 rerun of n3000/ (its README: how it was made)
render n_stability "$here/n_stability.py" "$results" "$here/n3000"
render sigma2_form "$here/sigma2_form.py" "$results"
render cost benchmarks/campaign_cost.py "$results"
echo "collected $results into $out"
