"""Rule `shannon`: H(n) and s of one packing's Voronoi cluster classes."""

from pathlib import Path

from analysis.steps import redirect_log
from analysis.steps.shannon import shannon

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    shannon(
        Path(sm.input.final).parent,
        sm.output.H,
        sm.output.entropy,
        **{k: sm.params[k] for k in sm.params.keys()},
    )
